//! Materialised, incremental reasoning over an agent's relations and types.
//!
//! Two layers of facts are kept: **D**, the *direct* facts (asserted, or inferred as an inverse,
//! a symmetric twin, a transitive or chain consequence), and **C**, the *visible* facts (D plus
//! everything lifted to super-properties). The rules:
//!
//! | premises | conclusion |
//! |---|---|
//! | asserted, or derived from geometry by [`crate::space`] (s p o) | D(s p o) |
//! | D(s p o) | C(s p o) |
//! | D(s p o), q a declared inverse of p | D(o q s) |
//! | D(s p o), p declares none, q inherited from a super-property | D'(o q s), D' ⊆ D, not inverted again |
//! | D(s p o), p symmetric | D(o p s) |
//! | C(s p x), C(x p o), p transitive | D(s p o) |
//! | C(s p1 x1) … C(xn-1 pn o), p ← p1∘…∘pn | D(s p o) |
//! | C(s p o), p ⊑ q | C(s q o) |
//! | C(s q o), q inverse of q' | C(o q' s) |
//! | C(s q o), q symmetric | C(o q s) |
//!
//! The effective inverse of a property is its declared one, else the one of its nearest
//! super-properties; an inverse obtained through such an inherited inverse is marked
//! [`INHERITED`] (direct for REG) and does not itself invert again (that would only give back
//! the original fact lifted to a super-property). Additions are forward-chained; removals use DRed (over-delete everything
//! that depended on the removed facts, then re-derive what still has a derivation), so a fact
//! with two derivations survives losing one. In the `core` profile, types are the upward
//! closure of asserted types; the other profiles ([`profile`]) add the rules of [`rl`], whose
//! type atoms go through the same forward chaining and DRed.

pub(crate) mod closed;
pub mod dictionary;
pub mod explain;
pub mod profile;
pub mod rl;

use crate::kb::snapshot::{
    ANY_DIRECT, ASSERTED, DIRECT, Edge, INHERITED, PREMISES, Snapshot, VISIBLE,
};
use crate::vocab::{TermId, Voc};
use rustc_hash::FxHashSet;

/// The atom layer of a type, T(x, C): x is a C, by assertion, a rule or inheritance (never a
/// flag of a stored fact).
pub(crate) const TYPE: u8 = 16;
/// The atom layer of a direct type, TD(x, C): x is asserted a C, or a rule concludes it.
pub(crate) const TYPE_DIRECT: u8 = 32;

/// An entity's incoming edges are sorted in a vector; past this many, the changes of a batch
/// to them are kept aside and merged once (see `Snapshot::add_incoming`).
const CROWDED: usize = 256;

/// A reasoning atom: a fact in layer D (direct) or C (visible).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Atom {
    pub layer: u8,
    pub s: TermId,
    pub p: TermId,
    pub o: TermId,
}

impl Atom {
    pub(crate) fn d(s: TermId, p: TermId, o: TermId) -> Atom {
        Atom {
            layer: DIRECT,
            s,
            p,
            o,
        }
    }
    pub(crate) fn inherited(s: TermId, p: TermId, o: TermId) -> Atom {
        Atom {
            layer: INHERITED,
            s,
            p,
            o,
        }
    }
    pub(crate) fn c(s: TermId, p: TermId, o: TermId) -> Atom {
        Atom {
            layer: VISIBLE,
            s,
            p,
            o,
        }
    }
    pub(crate) fn layered(layer: u8, s: TermId, p: TermId, o: TermId) -> Atom {
        Atom { layer, s, p, o }
    }
    /// T(x, c).
    pub(crate) fn t(x: TermId, c: TermId) -> Atom {
        Atom::layered(TYPE, x, Voc::Type.id(), c)
    }
    /// TD(x, c).
    pub(crate) fn td(x: TermId, c: TermId) -> Atom {
        Atom::layered(TYPE_DIRECT, x, Voc::Type.id(), c)
    }
    /// True for T and TD atoms.
    pub(crate) fn is_type(&self) -> bool {
        self.layer & (TYPE | TYPE_DIRECT) != 0
    }
}

/// Low-level fact storage on a snapshot under construction.
impl Snapshot {
    pub(crate) fn set_bits(&mut self, s: TermId, p: TermId, o: TermId, bits: u8) {
        let ent = self.entities.get_mut(s);
        match ent.edge_index(p, o) {
            Ok(i) => {
                let old = ent.out[i].flags;
                ent.out[i].flags |= bits;
                let new = ent.out[i].flags;
                self.count(old, new);
            }
            Err(i) => {
                ent.out.insert(i, Edge { p, o, flags: bits });
                self.add_incoming(o, (p, s));
                self.count(0, bits);
            }
        }
    }

    pub(crate) fn clear_bits(&mut self, s: TermId, p: TermId, o: TermId, bits: u8) {
        if self.fact_flags(s, p, o) & bits == 0 {
            return;
        }
        let ent = self.entities.get_mut(s);
        let Ok(i) = ent.edge_index(p, o) else { return };
        let old = ent.out[i].flags;
        let new = old & !bits;
        if new == 0 {
            ent.out.remove(i);
            self.remove_incoming(o, (p, s));
        } else {
            ent.out[i].flags = new;
        }
        self.count(old, new);
    }

    /// Records the incoming edge `e` = (p, s) of `o`: at once in a small `inc`, aside in a
    /// crowded one until [`Snapshot::merge_pending_incoming`].
    fn add_incoming(&mut self, o: TermId, e: (TermId, TermId)) {
        if let Some(d) = self.pending_inc.get_mut(&o) {
            // back in `inc` if it was removed there earlier in the batch
            if !d.removed.remove(&e) {
                d.added.insert(e);
            }
            return;
        }
        let inc = &mut self.entities.get_mut(o).inc;
        if inc.len() < CROWDED {
            let j = inc.binary_search(&e).unwrap_or_else(|j| j);
            inc.insert(j, e);
        } else {
            self.pending_inc.entry(o).or_default().added.insert(e);
        }
    }

    /// Forgets the incoming edge `e` of `o` (see [`Snapshot::add_incoming`]).
    fn remove_incoming(&mut self, o: TermId, e: (TermId, TermId)) {
        if let Some(d) = self.pending_inc.get_mut(&o) {
            if !d.added.remove(&e) {
                d.removed.insert(e);
            }
            return;
        }
        let inc = &mut self.entities.get_mut(o).inc;
        if inc.len() < CROWDED {
            if let Ok(j) = inc.binary_search(&e) {
                inc.remove(j);
            }
        } else {
            self.pending_inc.entry(o).or_default().removed.insert(e);
        }
    }

    /// Merges the incoming edges kept aside into the sorted `inc` of their entities: the last
    /// step of every batch, before the snapshot is returned.
    pub(crate) fn merge_pending_incoming(&mut self) {
        for (o, d) in std::mem::take(&mut self.pending_inc) {
            let inc = &mut self.entities.get_mut(o).inc;
            if !d.removed.is_empty() {
                inc.retain(|e| !d.removed.contains(e));
            }
            if !d.added.is_empty() {
                inc.extend(d.added);
                inc.sort_unstable();
            }
        }
    }

    fn count(&mut self, old: u8, new: u8) {
        let delta = |bit: u8| (new & bit != 0) as isize - (old & bit != 0) as isize;
        self.asserted_count = (self.asserted_count as isize + delta(ASSERTED)) as usize;
        self.visible_count = (self.visible_count as isize + delta(VISIBLE)) as usize;
    }

    fn has_atom(&self, a: Atom) -> bool {
        match a.layer {
            TYPE => self.has_type(a.s, a.o),
            TYPE_DIRECT => self.entity(a.s).direct_types.binary_search(&a.o).is_ok(),
            layer => self.fact_flags(a.s, a.p, a.o) & layer != 0,
        }
    }
}

/// Bulk changes: a batch's atoms set (or cleared) per record in one merge, not one sorted
/// insertion (a shift of the record's tail) each, so that a batch giving one entity many facts,
/// types or instances is linear in its size.
impl Snapshot {
    /// Sets the atoms of `atoms` (none held yet, no duplicates).
    fn set_atoms(&mut self, atoms: &[Atom]) {
        let mut facts = Vec::new();
        let mut types = Vec::new();
        let mut direct = Vec::new();
        for a in atoms {
            match a.layer {
                TYPE => types.push((a.s, a.o)),
                TYPE_DIRECT => direct.push((a.s, a.o)),
                layer => facts.push((a.s, a.p, a.o, layer)),
            }
        }
        facts.sort_unstable();
        self.set_facts(&facts);
        self.add_types(&mut types);
        direct.sort_unstable();
        for (x, cs) in runs(&direct) {
            merge_sorted(&mut self.entities.get_mut(x).direct_types, cs);
        }
    }

    /// Sets `bits` on the facts (s, p, o, bits), sorted: a subject's new edges are merged
    /// into its sorted `out` at once.
    pub(crate) fn set_facts(&mut self, facts: &[(TermId, TermId, TermId, u8)]) {
        let mut fresh: Vec<Edge> = Vec::new();
        let mut i = 0;
        while i < facts.len() {
            let s = facts[i].0;
            let end = i + facts[i..].partition_point(|f| f.0 == s);
            fresh.clear();
            let (mut asserted, mut visible) = (0, 0);
            let ent = self.entities.get_mut(s);
            for &(_, p, o, bits) in &facts[i..end] {
                match ent.edge_index(p, o) {
                    Ok(k) => {
                        let old = ent.out[k].flags;
                        ent.out[k].flags |= bits;
                        tally(old, ent.out[k].flags, &mut asserted, &mut visible);
                    }
                    Err(_) => match fresh.last_mut() {
                        Some(e) if (e.p, e.o) == (p, o) => e.flags |= bits,
                        _ => fresh.push(Edge { p, o, flags: bits }),
                    },
                }
            }
            if fresh.len() <= MERGE_AT {
                for e in &fresh {
                    let at = ent.edge_index(e.p, e.o).unwrap_or_else(|at| at);
                    ent.out.insert(at, *e);
                }
            } else {
                let old = std::mem::take(&mut ent.out);
                ent.out = merge_edges(old, &fresh);
            }
            for e in &fresh {
                tally(0, e.flags, &mut asserted, &mut visible);
                self.add_incoming(e.o, (e.p, s));
            }
            self.shift_counts(asserted, visible);
            i = end;
        }
    }

    /// Adds the types (x, c): each individual's new classes, and each class's new instances,
    /// merged once.
    fn add_types(&mut self, types: &mut [(TermId, TermId)]) {
        types.sort_unstable();
        for (x, cs) in runs(types) {
            merge_sorted(&mut self.entities.get_mut(x).types, cs);
        }
        types.sort_unstable_by_key(|&(x, c)| (c, x));
        let by_class: Vec<(TermId, TermId)> = types.iter().map(|&(x, c)| (c, x)).collect();
        for (c, xs) in runs(&by_class) {
            merge_sorted(&mut self.entities.get_mut(c).instances, xs);
        }
    }

    /// Clears the atoms of `atoms` (sorted, held): one pass over each record they touch.
    fn clear_atoms(&mut self, atoms: &[Atom]) {
        let mut facts = Vec::new();
        let mut types = Vec::new();
        let mut direct = Vec::new();
        for a in atoms {
            match a.layer {
                TYPE => types.push((a.s, a.o)),
                TYPE_DIRECT => direct.push((a.s, a.o)),
                layer => facts.push((a.s, a.p, a.o, layer)),
            }
        }
        facts.sort_unstable();
        self.clear_facts(&facts);
        types.sort_unstable();
        types.dedup();
        types.retain(|&(x, c)| self.has_type(x, c));
        for (x, cs) in runs(&types) {
            remove_all(&mut self.entities.get_mut(x).types, cs);
        }
        let mut by_class: Vec<(TermId, TermId)> = types.iter().map(|&(x, c)| (c, x)).collect();
        by_class.sort_unstable();
        for (c, xs) in runs(&by_class) {
            remove_all(&mut self.entities.get_mut(c).instances, xs);
        }
        direct.sort_unstable();
        for (x, cs) in runs(&direct) {
            remove_all(&mut self.entities.get_mut(x).direct_types, cs);
        }
    }

    /// Clears `bits` from the facts (s, p, o, bits), sorted: one pass over each subject's
    /// `out`.
    pub(crate) fn clear_facts(&mut self, facts: &[(TermId, TermId, TermId, u8)]) {
        let mut i = 0;
        let mut gone = Vec::new();
        while i < facts.len() {
            let s = facts[i].0;
            let end = i + facts[i..].partition_point(|f| f.0 == s);
            let (mut asserted, mut visible) = (0, 0);
            let ent = self.entities.get_mut(s);
            gone.clear();
            for &(_, p, o, bits) in &facts[i..end] {
                if let Ok(k) = ent.edge_index(p, o) {
                    let old = ent.out[k].flags;
                    ent.out[k].flags &= !bits;
                    tally(old, ent.out[k].flags, &mut asserted, &mut visible);
                    if ent.out[k].flags == 0 && old != 0 {
                        gone.push((p, o));
                    }
                }
            }
            if !gone.is_empty() {
                ent.out.retain(|e| e.flags != 0);
            }
            for &(p, o) in &gone {
                self.remove_incoming(o, (p, s));
            }
            self.shift_counts(asserted, visible);
            i = end;
        }
    }

    fn shift_counts(&mut self, asserted: isize, visible: isize) {
        self.asserted_count = (self.asserted_count as isize + asserted) as usize;
        self.visible_count = (self.visible_count as isize + visible) as usize;
    }
}

/// Up to this many new entries are inserted one by one; more are merged.
const MERGE_AT: usize = 8;

/// Adds the change of one edge's flags from `old` to `new` to the asserted and visible counts.
fn tally(old: u8, new: u8, asserted: &mut isize, visible: &mut isize) {
    let delta = |bit: u8| (new & bit != 0) as isize - (old & bit != 0) as isize;
    *asserted += delta(ASSERTED);
    *visible += delta(VISIBLE);
}

/// The runs of pairs (sorted) sharing their first element: (first, the seconds).
fn runs(pairs: &[(TermId, TermId)]) -> impl Iterator<Item = (TermId, Vec<TermId>)> + '_ {
    pairs.chunk_by(|a, b| a.0 == b.0).map(|run| {
        let mut seconds: Vec<TermId> = run.iter().map(|p| p.1).collect();
        seconds.dedup();
        (run[0].0, seconds)
    })
}

/// `v` (sorted, no duplicates) with the entries of `new` (sorted) it lacks.
fn merge_sorted(v: &mut Vec<TermId>, new: Vec<TermId>) {
    if new.len() <= MERGE_AT {
        for x in new {
            insert_sorted(v, x);
        }
        return;
    }
    let old = std::mem::take(v);
    let mut out = Vec::with_capacity(old.len() + new.len());
    let (mut a, mut b) = (old.into_iter().peekable(), new.into_iter().peekable());
    loop {
        let next = match (a.peek(), b.peek()) {
            (Some(x), Some(y)) if x < y => a.next(),
            (Some(x), Some(y)) if x > y => b.next(),
            (Some(_), Some(_)) => {
                b.next();
                a.next()
            }
            (Some(_), None) => a.next(),
            (None, Some(_)) => b.next(),
            (None, None) => break,
        };
        out.extend(next);
    }
    *v = out;
}

/// `v` (sorted) without the entries of `gone` (sorted).
fn remove_all(v: &mut Vec<TermId>, gone: Vec<TermId>) {
    if gone.len() <= MERGE_AT {
        for x in gone {
            remove_sorted(v, x);
        }
        return;
    }
    v.retain(|x| gone.binary_search(x).is_err());
}

/// The edges of `old` and of `fresh` (both sorted by property and object, none in both), sorted.
fn merge_edges(old: Vec<Edge>, fresh: &[Edge]) -> Vec<Edge> {
    let mut out = Vec::with_capacity(old.len() + fresh.len());
    let mut new = fresh.iter().copied().peekable();
    for e in old {
        while let Some(n) = new.next_if(|n| (n.p, n.o) < (e.p, e.o)) {
            out.push(n);
        }
        out.push(e);
    }
    out.extend(new);
    out
}

fn insert_sorted(v: &mut Vec<TermId>, x: TermId) {
    if let Err(i) = v.binary_search(&x) {
        v.insert(i, x);
    }
}

fn remove_sorted(v: &mut Vec<TermId>, x: TermId) {
    if let Ok(i) = v.binary_search(&x) {
        v.remove(i);
    }
}

/// The conclusions that use `a` as a premise: `core`'s rules, then those of the profile.
fn consequences(kb: &Snapshot, a: Atom, want: Want, out: &mut Vec<Atom>) {
    let rl = kb.schema.rl();
    if a.is_type() {
        if let Some(ax) = rl {
            rl::type_consequences(kb, ax, a, out);
        }
        return;
    }
    core_consequences(kb, a, want, out);
    if let Some(ax) = rl {
        if a.layer == VISIBLE {
            rl::visible_consequences(kb, ax, a, out);
        } else {
            rl::direct_consequences(kb, ax, a, out);
        }
    }
}

/// True when transitivity may conclude `x p x` (prp-trp in `owl-rl`, `owl:sameAs` aside).
#[inline]
fn transitive_loops(kb: &Snapshot, p: TermId) -> bool {
    kb.schema
        .rl()
        .is_some_and(|ax| ax.rules.transitive_loops && ax.same_as != Some(p))
}

/// Which conclusions a caller wants: those not yet held (forward chaining), or those held
/// (DRed's over-deletion). Rules may give others too; the caller filters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Want {
    Absent,
    Present,
}

/// Transitivity from C(s p o): D(s p x) for each x with C(o p x), the D facts `s p ·` of `want`
/// found by one merge of the two sorted fact lists (not a lookup per x).
fn transitive_objects(kb: &Snapshot, a: Atom, want: Want, loops: bool, out: &mut Vec<Atom>) {
    let theirs = kb.entity(a.o).out_with(a.p);
    let mine = kb.entity(a.s).out_with(a.p);
    let mut j = 0;
    for e in theirs {
        let x = e.o;
        if !loops && x == a.s {
            continue;
        }
        while j < mine.len() && mine[j].o < x {
            j += 1;
        }
        let held = j < mine.len() && mine[j].o == x && mine[j].flags & DIRECT != 0;
        if held == (want == Want::Present) {
            out.push(Atom::d(a.s, a.p, x));
        }
    }
}

/// The conclusions of `core`'s rules that use `a` as a premise, given the facts of `kb`.
fn core_consequences(kb: &Snapshot, a: Atom, want: Want, out: &mut Vec<Atom>) {
    let Some(info) = kb.schema.property(a.p) else {
        return;
    };
    let object_is_entity = !kb.terms.is_literal(a.o);
    if a.layer == INHERITED {
        out.push(Atom::c(a.s, a.p, a.o));
        return;
    }
    if a.layer == DIRECT {
        out.push(Atom::c(a.s, a.p, a.o));
        if object_is_entity {
            if info.inverses.is_empty() {
                let inherited = info.effective_inverses.iter();
                out.extend(inherited.map(|q| Atom::inherited(a.o, *q, a.s)));
            } else {
                out.extend(info.inverses.iter().map(|q| Atom::d(a.o, *q, a.s)));
            }
            if info.symmetric {
                out.push(Atom::d(a.o, a.p, a.s));
            }
        }
        return;
    }
    out.extend(info.parents.iter().map(|q| Atom::c(a.s, *q, a.o)));
    if object_is_entity {
        out.extend(info.inverses.iter().map(|q| Atom::c(a.o, *q, a.s)));
        if info.symmetric {
            out.push(Atom::c(a.o, a.p, a.s));
        }
        if info.transitive {
            // no `x p x` from transitivity (with symmetry, every `a p b` would give one):
            // Ontologenius never adds them, and REG would say "the cube next to the cube";
            // OWL 2 RL does (prp-trp), but for owl:sameAs (eq-ref is left out)
            let loops = transitive_loops(kb, a.p);
            transitive_objects(kb, a, want, loops, out);
            // with symmetry, `y p o` for `y p s` is the twin of `o p y`, which the twin
            // `o p s` gives as above: a clique grows in one pass, not k times over
            if !info.symmetric {
                out.extend(
                    kb.subjects(a.p, a.s)
                        .filter(|y| loops || *y != a.o)
                        .map(|y| Atom::d(y, a.p, a.o)),
                );
            }
        }
    }
    for (r, chain) in &info.in_chains {
        for (i, link) in chain.iter().enumerate() {
            if *link != a.p {
                continue;
            }
            let starts = walk(kb, a.s, chain[..i].iter().rev(), false);
            let ends = walk(kb, a.o, chain[i + 1..].iter(), true);
            for s in &starts {
                out.extend(ends.iter().map(|o| Atom::d(*s, *r, *o)));
            }
        }
    }
}

/// The nodes reached from `from` along a sequence of properties (forward along facts, or
/// backward when `forward` is false).
fn walk<'a>(
    kb: &Snapshot,
    from: TermId,
    props: impl Iterator<Item = &'a TermId>,
    forward: bool,
) -> Vec<TermId> {
    let mut nodes = vec![from];
    for p in props {
        let mut next: Vec<TermId> = nodes
            .iter()
            .flat_map(|n| {
                if forward {
                    kb.objects(*n, *p).collect::<Vec<_>>()
                } else {
                    kb.subjects(*p, *n).collect::<Vec<_>>()
                }
            })
            .collect();
        next.sort_unstable();
        next.dedup();
        nodes = next;
    }
    nodes
}

/// True when `a` follows in one step from the facts of `kb` (or is asserted).
fn derivable(kb: &Snapshot, a: Atom) -> bool {
    let rl = kb.schema.rl();
    if a.is_type() {
        return rl.is_some_and(|ax| rl::type_derivable(kb, ax, a));
    }
    core_derivable(kb, a)
        || a.layer != VISIBLE && rl.is_some_and(|ax| rl::relation_derivable(kb, ax, a))
}

/// True when `a` follows in one step by `core`'s rules (or is asserted).
fn core_derivable(kb: &Snapshot, a: Atom) -> bool {
    let flags = kb.fact_flags(a.s, a.p, a.o);
    let Some(info) = kb.schema.property(a.p) else {
        return a.layer == DIRECT && flags & PREMISES != 0
            || a.layer == VISIBLE && flags & ANY_DIRECT != 0;
    };
    if a.layer == INHERITED {
        return info
            .inherited_inverse_of
            .iter()
            .any(|q| kb.fact_flags(a.o, *q, a.s) & DIRECT != 0);
    }
    if a.layer == DIRECT {
        if flags & PREMISES != 0 {
            return true;
        }
        if info
            .inverses
            .iter()
            .any(|q| kb.fact_flags(a.o, *q, a.s) & DIRECT != 0)
        {
            return true;
        }
        if info.symmetric && kb.fact_flags(a.o, a.p, a.s) & DIRECT != 0 {
            return true;
        }
        if info.transitive
            && (a.s != a.o || transitive_loops(kb, a.p))
            && kb.objects(a.s, a.p).any(|x| kb.holds(x, a.p, a.o))
        {
            return true;
        }
        return info
            .chains
            .iter()
            .any(|chain| walk(kb, a.s, chain.iter(), true).contains(&a.o));
    }
    flags & ANY_DIRECT != 0
        || info.children.iter().any(|c| kb.holds(a.s, *c, a.o))
        || info.inverses.iter().any(|q| kb.holds(a.o, *q, a.s))
        || info.symmetric && kb.holds(a.o, a.p, a.s)
}

/// Forward-chains from new atoms until nothing new follows, in rounds: the atoms of a round
/// (none held before, with the visible twin of each symmetric fact, so that the visible facts
/// stay symmetric at every step, which transitivity's one-sided join relies on) are set
/// together, then their consequences are drawn against a state that holds at least what held
/// then; those not held make the next round. A join finds each pair of its premises from
/// whichever was set last (both, when they came in one round). Setting a round at once
/// merges each record's new entries in one pass.
pub(crate) fn insert_atoms(kb: &mut Snapshot, work: Vec<Atom>) {
    let mut round = fresh_atoms(kb, work.into_iter().collect());
    let mut buf = Vec::new();
    while !round.is_empty() {
        kb.set_atoms(&round);
        let mut next: FxHashSet<Atom> = FxHashSet::default();
        for a in &round {
            buf.clear();
            consequences(kb, *a, Want::Absent, &mut buf);
            next.extend(buf.iter().copied().filter(|c| !kb.has_atom(*c)));
        }
        round = fresh_atoms(kb, next);
    }
}

/// The atoms of `candidates` not held yet, and the visible twins of the symmetric ones,
/// sorted.
fn fresh_atoms(kb: &Snapshot, mut candidates: FxHashSet<Atom>) -> Vec<Atom> {
    let twins: Vec<Atom> = candidates
        .iter()
        .filter_map(|a| visible_twin(kb, *a))
        .collect();
    candidates.extend(twins);
    let mut atoms: Vec<Atom> = candidates
        .into_iter()
        .filter(|a| !kb.has_atom(*a))
        .collect();
    atoms.sort_unstable();
    atoms
}

/// C(o p s) for C(s p o) of a symmetric property.
fn visible_twin(kb: &Snapshot, a: Atom) -> Option<Atom> {
    (a.layer == VISIBLE
        && kb.schema.property(a.p).is_some_and(|i| i.symmetric)
        && !kb.terms.is_literal(a.o))
    .then(|| Atom::c(a.o, a.p, a.s))
}

/// Asserts relation facts and materialises what follows.
pub(crate) fn add_facts(kb: &mut Snapshot, facts: &[(TermId, TermId, TermId)]) {
    add_premises(kb, facts, ASSERTED);
}

/// Retracts asserted relation facts and exactly what no longer follows (DRed).
pub(crate) fn remove_facts(kb: &mut Snapshot, facts: &[(TermId, TermId, TermId)]) {
    remove_premises(kb, facts, ASSERTED);
}

/// Gives relation facts a premise (`bit`: asserted, or derived from geometry) and
/// materialises what follows.
pub(crate) fn add_premises(kb: &mut Snapshot, facts: &[(TermId, TermId, TermId)], bit: u8) {
    let mut bits: Vec<_> = facts.iter().map(|&(s, p, o)| (s, p, o, bit)).collect();
    bits.sort_unstable();
    kb.set_facts(&bits);
    let work = facts.iter().map(|&(s, p, o)| Atom::d(s, p, o)).collect();
    // `set_bits` marked the facts as present; the D atoms are inserted below.
    insert_atoms(kb, work);
}

/// Takes a premise (`bit`) from relation facts and retracts exactly what no longer follows
/// (DRed): a fact that keeps another premise or derivation stays.
pub(crate) fn remove_premises(kb: &mut Snapshot, facts: &[(TermId, TermId, TermId)], bit: u8) {
    let mut premises: Vec<_> = facts.iter().map(|&(s, p, o)| (s, p, o, bit)).collect();
    premises.sort_unstable();
    kb.clear_facts(&premises);
    let seeds = facts.iter().map(|&(s, p, o)| Atom::d(s, p, o)).collect();
    retract(kb, seeds);
}

/// The held atoms among `seeds` and every held atom that uses one of them as a premise,
/// directly or not, looking past the atoms `follow` accepts: with every atom followed, what
/// DRed over-deletes when the seeds lose a premise (a superset of what rests on them alone).
fn dependents(kb: &Snapshot, seeds: Vec<Atom>, follow: impl Fn(&Atom) -> bool) -> FxHashSet<Atom> {
    let mut marked: FxHashSet<Atom> = FxHashSet::default();
    let mut work = Vec::new();
    for a in seeds {
        if kb.has_atom(a) && marked.insert(a) {
            work.push(a);
        }
    }
    let mut buf = Vec::new();
    while let Some(a) = work.pop() {
        if !follow(&a) {
            continue;
        }
        buf.clear();
        consequences(kb, a, Want::Present, &mut buf);
        for c in &buf {
            if kb.has_atom(*c) && marked.insert(*c) {
                work.push(*c);
            }
        }
    }
    marked
}

/// DRed from atoms that lost a premise: over-deletes everything that used them as a
/// premise, then re-derives what still follows from what is left. Returns the atoms
/// over-deleted, sorted (those re-derived among them look unchanged, yet lost a support).
fn retract(kb: &mut Snapshot, seeds: Vec<Atom>) -> Vec<Atom> {
    let mut marked: Vec<Atom> = dependents(kb, seeds, |_| true).into_iter().collect();
    marked.sort_unstable();
    kb.clear_atoms(&marked);
    let rederived: Vec<Atom> = marked
        .iter()
        .copied()
        .filter(|a| derivable(kb, *a))
        .collect();
    insert_atoms(kb, rederived);
    marked
}

/// The asserted changes of a batch the reasoner follows, already applied to the snapshot's
/// records except for the relations' `ASSERTED` flags.
#[derive(Debug, Default)]
pub(crate) struct Update {
    /// Relations no longer asserted, and newly asserted.
    pub removed: Vec<(TermId, TermId, TermId)>,
    pub added: Vec<(TermId, TermId, TermId)>,
    /// Asserted types (individual, class) taken away, and added.
    pub untyped: Vec<(TermId, TermId)>,
    pub typed: Vec<(TermId, TermId)>,
    /// Triples kept as asserted (s, p, o) taken away, and added.
    pub plain_removed: Vec<(TermId, TermId, TermId)>,
    pub plain_added: Vec<(TermId, TermId, TermId)>,
}

/// Prepares `kb`, a clone of the snapshot a write starts from, before the write changes any
/// record: the closed-world recognition that [`update`] ends with re-evaluates what the write
/// touched, so the records it touches are journaled from here.
pub(crate) fn begin_write(kb: &mut Snapshot) {
    if kb
        .schema
        .rl
        .as_ref()
        .is_some_and(|ax| ax.rules.closed_world)
    {
        kb.entities.open_journal();
    }
}

/// Maintains the inferences of `kb` under a batch's asserted changes: DRed for what was taken
/// away, then forward chaining for what was added (after [`begin_write`], before the write
/// changed any record).
pub(crate) fn update(kb: &mut Snapshot, u: &Update) {
    let Some(ax) = kb.schema.rl.clone() else {
        remove_facts(kb, &u.removed);
        add_facts(kb, &u.added);
        let mut typed: Vec<TermId> = u.untyped.iter().chain(&u.typed).map(|t| t.0).collect();
        typed.sort_unstable();
        typed.dedup();
        refresh_types(kb, &typed);
        return;
    };
    let mut premises: Vec<_> = u
        .removed
        .iter()
        .map(|&(s, p, o)| (s, p, o, ASSERTED))
        .collect();
    premises.sort_unstable();
    kb.clear_facts(&premises);
    let mut seeds: Vec<Atom> = u
        .removed
        .iter()
        .map(|&(s, p, o)| Atom::d(s, p, o))
        .collect();
    seeds.extend(u.untyped.iter().map(|(x, c)| Atom::td(*x, *c)));
    let input = |&(s, p, o): &(TermId, TermId, TermId)| rl::input_atom(kb, &ax, s, p, o);
    seeds.extend(u.plain_removed.iter().filter_map(input));
    let over_deleted = retract(kb, seeds);
    let mut bits: Vec<_> = u
        .added
        .iter()
        .map(|&(s, p, o)| (s, p, o, ASSERTED))
        .collect();
    bits.sort_unstable();
    kb.set_facts(&bits);
    let mut work: Vec<Atom> = u.added.iter().map(|&(s, p, o)| Atom::d(s, p, o)).collect();
    work.extend(u.typed.iter().map(|(x, c)| Atom::td(*x, *c)));
    let input = |&(s, p, o): &(TermId, TermId, TermId)| rl::input_atom(kb, &ax, s, p, o);
    work.extend(u.plain_added.iter().filter_map(input));
    insert_atoms(kb, work);
    if ax.rules.closed_world {
        let journal = kb.entities.close_journal();
        let reads = closed::Reads::of(&ax);
        let mut dirty = closed::Dirty::of(&reads, &journal, &kb.entities);
        drop(journal);
        dirty.add_atoms(&reads, &over_deleted);
        closed::settle(kb, &ax, &reads, dirty);
    }
}

/// Recomputes the inferred types of individuals (each named once) from their asserted ones and keeps
/// the classes' instance lists in step, each list changed once.
pub(crate) fn refresh_types(kb: &mut Snapshot, ids: &[TermId]) {
    let (mut gained, mut lost) = (Vec::new(), Vec::new());
    for &id in ids {
        let asserted = &kb.entity(id).asserted_types;
        let mut types: Vec<TermId> = asserted
            .iter()
            .flat_map(|c| {
                let anc = kb.schema.class_ancestors(*c);
                if anc.is_empty() {
                    vec![*c]
                } else {
                    anc.to_vec()
                }
            })
            .collect();
        types.sort_unstable();
        types.dedup();
        let old = std::mem::replace(&mut kb.entities.get_mut(id).types, types);
        let types = &kb.entity(id).types;
        lost.extend(
            old.iter()
                .filter(|c| types.binary_search(c).is_err())
                .map(|c| (*c, id)),
        );
        gained.extend(
            types
                .iter()
                .filter(|c| old.binary_search(c).is_err())
                .map(|c| (*c, id)),
        );
    }
    lost.sort_unstable();
    for (c, xs) in runs(&lost) {
        remove_all(&mut kb.entities.get_mut(c).instances, xs);
    }
    gained.sort_unstable();
    for (c, xs) in runs(&gained) {
        merge_sorted(&mut kb.entities.get_mut(c).instances, xs);
    }
}

/// Recomputes every inference from the asserted facts (after a schema change).
pub(crate) fn rematerialise(kb: &mut Snapshot) {
    // everyone is re-evaluated: what a write touched no longer matters
    kb.entities.close_journal();
    let ids: Vec<TermId> = kb.entities.iter().map(|(id, _)| id).collect();
    let mut asserted = Vec::new();
    for id in &ids {
        let ent = kb.entity(*id);
        let needs_reset = !ent.out.is_empty()
            || !ent.inc.is_empty()
            || !ent.instances.is_empty()
            || !ent.direct_types.is_empty()
            || !ent.closed_types.is_empty();
        if !needs_reset {
            continue;
        }
        asserted.extend(
            ent.out
                .iter()
                .filter(|e| e.asserted())
                .map(|e| (*id, e.p, e.o)),
        );
        let ent = kb.entities.get_mut(*id);
        ent.out.clear();
        ent.inc.clear();
        ent.instances.clear();
        ent.direct_types.clear();
        ent.closed_types.clear();
    }
    kb.pending_inc.clear();
    for id in &ids {
        if !kb.entity(*id).types.is_empty() {
            kb.entities.get_mut(*id).types.clear();
        }
    }
    kb.asserted_count = 0;
    kb.visible_count = 0;
    let Some(ax) = kb.schema.rl.clone() else {
        let typed: Vec<TermId> = ids
            .iter()
            .copied()
            .filter(|id| !kb.entity(*id).asserted_types.is_empty())
            .collect();
        refresh_types(kb, &typed);
        add_facts(kb, &asserted);
        return;
    };
    let mut work: Vec<Atom> = rl::axiom_atoms(&ax).collect();
    for id in &ids {
        let ent = kb.entity(*id);
        work.extend(ent.asserted_types.iter().map(|c| Atom::td(*id, *c)));
        let inputs = ent
            .extra
            .iter()
            .filter_map(|(p, o)| rl::input_atom(kb, &ax, *id, *p, *o));
        work.extend(inputs.collect::<Vec<_>>());
    }
    let mut bits: Vec<_> = asserted
        .iter()
        .map(|&(s, p, o)| (s, p, o, ASSERTED))
        .collect();
    bits.sort_unstable();
    kb.set_facts(&bits);
    work.extend(asserted.iter().map(|&(s, p, o)| Atom::d(s, p, o)));
    insert_atoms(kb, work);
    if ax.rules.closed_world {
        let everyone = closed::Dirty::all(kb);
        closed::settle(kb, &ax, &closed::Reads::of(&ax), everyone);
    }
}
