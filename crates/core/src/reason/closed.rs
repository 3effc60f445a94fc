//! Ontologenius' "anonymous classes": a named class defined by an equivalence is recognised
//! closed-world, over what the agent knows (the `ontologenius` profile). `p only C` holds of
//! an individual with at least one value of p, all known to be Cs; `not C` of one not known
//! to be a C; `p min n`, `max n`, `exactly n` count its distinct known values (equal
//! individuals counted once); a datatype is matched by its local name, as Ontologenius does.
//!
//! Such a recognition is not monotone (one more value breaks an `only`), so it stays out of
//! DRed: the classes recognised are kept in `Entity::closed_types`, an input of the other
//! rules like an assertion, and re-evaluated after every write for the individuals it wrote
//! and those that reach them, until nothing changes. When the definitions are stratified (no
//! class depends on its own negation through another individual), this is the one
//! closed-world model, the one a recomputation from scratch finds.

use super::rl::axioms::{Axioms, Expr};
use super::rl::{equals, literal_in};
use super::{Atom, insert_atoms, retract};
use crate::kb::snapshot::{Entity, Snapshot};
use crate::kb::table::{Journal, Table};
use crate::vocab::TermId;
use rustc_hash::FxHashSet;

/// The most rounds of re-evaluation after one write (a definition that depends on its own
/// negation could flip for ever).
const MAX_ROUNDS: usize = 32;

/// The individuals whose closed-world recognition a write may have changed: `own` for a change
/// in their own record, `values` for a change that also matters to the individuals whose values
/// they are (re-evaluated as far back as the definitions look).
#[derive(Debug, Default)]
pub(crate) struct Dirty {
    pub(crate) own: FxHashSet<TermId>,
    pub(crate) values: FxHashSet<TermId>,
}

impl Dirty {
    /// Every individual (after the rules changed).
    pub(crate) fn all(kb: &Snapshot) -> Dirty {
        Dirty {
            own: kb.individuals().collect(),
            values: FxHashSet::default(),
        }
    }

    /// What the records a journal holds changed, as the definitions read them: a record new, or
    /// made an individual, is re-evaluated itself (`not C` may hold of it); a change of the facts
    /// or classes a definition reads is re-evaluated with the individuals it is a value of.
    /// Changes no definition reads (facts with other properties, instance lists, labels) leave
    /// every recognition as it was.
    pub(crate) fn of(reads: &Reads, journal: &Journal<Entity>, now: &Table<Entity>) -> Dirty {
        let mut dirty = Dirty::default();
        for (id, before, after) in now.changed_since(journal) {
            match (before, after) {
                (Some(b), Some(a)) if b.individual == a.individual => {
                    if reads.differ(b, a) {
                        dirty.values.insert(id);
                    }
                }
                _ => {
                    dirty.own.insert(id);
                }
            }
        }
        dirty
    }

    /// Marks the individuals whose facts or classes a definition reads lost a support among
    /// `atoms` (over-deleted by DRed: re-derived, they look unchanged, yet may now hold only by
    /// a closed-world class's own consequences).
    pub(crate) fn add_atoms(&mut self, reads: &Reads, atoms: &[Atom]) {
        for a in atoms {
            let read = if a.is_type() {
                reads.classes.binary_search(&a.o).is_ok()
            } else {
                reads.props.contains(&a.p)
            };
            if read {
                self.values.insert(a.s);
            }
        }
    }

    /// The terms to re-evaluate: the own ones, and those that reach a changed value through at
    /// most `hops` facts; individuals, and terms that hold closed-world classes from when they
    /// were (those are taken back).
    fn individuals(self, kb: &Snapshot, hops: usize) -> Vec<TermId> {
        let mut all = reach(kb, self.values, hops);
        all.extend(self.own);
        let mut ids: Vec<TermId> = all
            .into_iter()
            .filter(|x| {
                let e = kb.entity(*x);
                (e.individual || !e.closed_types.is_empty()) && !kb.terms.is_literal(*x)
            })
            .collect();
        ids.sort_unstable();
        ids
    }
}

/// What the definitions read of a record: the facts with the properties they restrict (and
/// `owl:sameAs`, for equal values counted once) and membership of the named classes they name.
pub(crate) struct Reads {
    props: FxHashSet<TermId>,
    classes: Vec<TermId>,
}

impl Reads {
    pub(crate) fn of(ax: &Axioms) -> Reads {
        let mut props = FxHashSet::default();
        let mut classes = Vec::new();
        for (c, def) in &ax.definitions {
            classes.push(*c);
            named_in(ax, *def, &mut classes, 0);
            properties_in(ax, *def, &mut props, 0);
        }
        props.extend(ax.same_as);
        classes.sort_unstable();
        classes.dedup();
        Reads { props, classes }
    }

    /// True when two records of one term differ in what the definitions read.
    fn differ(&self, a: &Entity, b: &Entity) -> bool {
        self.props.iter().any(|p| a.out_with(*p) != b.out_with(*p))
            || self.classes.iter().any(|c| {
                a.types.binary_search(c).is_ok() != b.types.binary_search(c).is_ok()
                    || a.closed_types.contains(c) != b.closed_types.contains(c)
            })
    }
}

/// Re-evaluates the definitions for the `dirty` individuals (and, round after round, the
/// individuals the changes reach) until nothing changes. Each round takes back the classes it
/// re-evaluates (with what followed from them) before recognising again, stratum by stratum, so
/// that a class never holds by its own consequences.
pub(crate) fn settle(kb: &mut Snapshot, ax: &Axioms, reads: &Reads, mut dirty: Dirty) {
    if ax.definitions.is_empty() {
        return;
    }
    let hops = ax
        .definitions
        .iter()
        .map(|(_, d)| depth(ax, *d, 0))
        .max()
        .unwrap_or(0);
    let strata = strata(ax);
    for _ in 0..MAX_ROUNDS {
        let ids = std::mem::take(&mut dirty).individuals(kb, hops);
        if ids.is_empty() {
            return;
        }
        kb.entities.open_journal();
        let mut taken = Vec::new();
        for x in &ids {
            let closed = std::mem::take(&mut kb.entities.get_mut(*x).closed_types);
            taken.extend(closed.into_iter().map(|c| Atom::td(*x, c)));
        }
        retract(kb, taken);
        for stratum in &strata {
            let mut added = Vec::new();
            for x in ids.iter().filter(|x| kb.entity(**x).individual) {
                for (c, def) in stratum {
                    if holds(kb, ax, *x, *def, 0) {
                        added.push((*x, *c));
                    }
                }
            }
            added.sort_unstable();
            added.dedup();
            for (x, c) in &added {
                let closed = &mut kb.entities.get_mut(*x).closed_types;
                if let Err(i) = closed.binary_search(c) {
                    closed.insert(i, *c);
                }
            }
            insert_atoms(kb, added.iter().map(|(x, c)| Atom::td(*x, *c)).collect());
        }
        let journal = kb.entities.close_journal();
        dirty = Dirty::of(reads, &journal, &kb.entities);
    }
}

/// The definitions in the order they can be recognised: a class after those its definition
/// names (a cycle of definitions stays in one stratum).
fn strata(ax: &Axioms) -> Vec<Vec<(TermId, TermId)>> {
    let defined: FxHashSet<TermId> = ax.definitions.iter().map(|(c, _)| *c).collect();
    let mut level: rustc_hash::FxHashMap<TermId, usize> = defined.iter().map(|c| (*c, 0)).collect();
    for _ in 0..defined.len() {
        let mut moved = false;
        for (c, def) in &ax.definitions {
            let mut names = Vec::new();
            named_in(ax, *def, &mut names, 0);
            let need = names
                .iter()
                .filter(|n| defined.contains(n) && *n != c)
                .map(|n| level[n] + 1)
                .max()
                .unwrap_or(0);
            if need > level[c] && need <= defined.len() {
                level.insert(*c, need);
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    let top = level.values().copied().max().unwrap_or(0);
    let mut out = vec![Vec::new(); top + 1];
    for (c, def) in &ax.definitions {
        out[level[c]].push((*c, *def));
    }
    out
}

/// The named classes an expression mentions.
fn named_in(ax: &Axioms, e: TermId, out: &mut Vec<TermId>, level: usize) {
    if level > 8 {
        return;
    }
    let Some(expr) = ax.expr(e) else {
        out.push(e);
        return;
    };
    let mut go = |c: &TermId| named_in(ax, *c, out, level + 1);
    match expr {
        Expr::Inter(ms) | Expr::Union(ms) => ms.iter().for_each(go),
        Expr::Complement(c) | Expr::DatatypeComplement(c) => go(c),
        Expr::Some { filler, .. } | Expr::All { filler, .. } => go(filler),
        Expr::Min { filler, .. } | Expr::Max { filler, .. } | Expr::Exact { filler, .. } => {
            filler.iter().for_each(go)
        }
        Expr::OneOf(_) | Expr::Value { .. } => {}
    }
}

/// The properties an expression restricts.
fn properties_in(ax: &Axioms, e: TermId, out: &mut FxHashSet<TermId>, level: usize) {
    if level > 8 {
        return;
    }
    let (p, below): (Option<TermId>, Vec<TermId>) = match ax.expr(e) {
        Some(Expr::Inter(ms) | Expr::Union(ms)) => (None, ms.clone()),
        Some(Expr::Complement(c)) => (None, vec![*c]),
        Some(Expr::Some { p, filler } | Expr::All { p, filler }) => (Some(*p), vec![*filler]),
        Some(
            Expr::Min { p, filler, .. }
            | Expr::Max { p, filler, .. }
            | Expr::Exact { p, filler, .. },
        ) => (Some(*p), filler.iter().copied().collect()),
        Some(Expr::Value { p, .. }) => (Some(*p), Vec::new()),
        Some(Expr::OneOf(_) | Expr::DatatypeComplement(_)) | None => (None, Vec::new()),
    };
    out.extend(p);
    for c in below {
        properties_in(ax, c, out, level + 1);
    }
}

/// The individuals whose recognition may change when the records of `changed` did: them,
/// and those that reach them through `hops` facts.
fn reach(kb: &Snapshot, changed: FxHashSet<TermId>, hops: usize) -> FxHashSet<TermId> {
    let mut all = changed.clone();
    let mut frontier: Vec<TermId> = changed.into_iter().collect();
    for _ in 0..hops {
        let mut next = Vec::new();
        for y in frontier {
            for &(_, s) in &kb.entity(y).inc {
                if all.insert(s) {
                    next.push(s);
                }
            }
        }
        frontier = next;
    }
    all
}

/// How many facts deep a definition looks (its nesting of property restrictions).
fn depth(ax: &Axioms, e: TermId, level: usize) -> usize {
    if level > 8 {
        return level;
    }
    let below = |c: &TermId| depth(ax, *c, level + 1);
    match ax.expr(e) {
        Some(Expr::Inter(ms) | Expr::Union(ms)) => {
            ms.iter().map(|m| depth(ax, *m, level)).max().unwrap_or(0)
        }
        Some(Expr::Complement(c)) => depth(ax, *c, level),
        Some(Expr::Some { filler, .. } | Expr::All { filler, .. }) => 1 + below(filler),
        Some(Expr::Min { filler, .. } | Expr::Max { filler, .. } | Expr::Exact { filler, .. }) => {
            1 + filler.as_ref().map(below).unwrap_or(0)
        }
        Some(Expr::Value { .. }) => 1,
        _ => 0,
    }
}

/// True when `x` is in class or expression `e`, closed-world.
fn holds(kb: &Snapshot, ax: &Axioms, x: TermId, e: TermId, level: usize) -> bool {
    if level > 16 {
        return false;
    }
    let Some(expr) = ax.expr(e) else {
        return kb.has_type(x, e);
    };
    let values = |p: TermId| kb.objects(x, p).collect::<Vec<_>>();
    match expr {
        Expr::Inter(ms) => ms.iter().all(|m| holds(kb, ax, x, *m, level + 1)),
        Expr::Union(ms) => ms.iter().any(|m| holds(kb, ax, x, *m, level + 1)),
        Expr::OneOf(items) => {
            items.contains(&x) || equals(kb, ax, x).iter().any(|y| items.contains(y))
        }
        Expr::Complement(c) => !holds(kb, ax, x, *c, level + 1),
        Expr::DatatypeComplement(_) => false,
        Expr::Some { p, filler } => values(*p).iter().any(|y| fits(kb, ax, *y, *filler, level)),
        Expr::All { p, filler } => {
            let vs = values(*p);
            !vs.is_empty() && vs.iter().all(|y| fits(kb, ax, *y, *filler, level))
        }
        Expr::Value { p, v } => {
            kb.holds(x, *p, *v) || equals(kb, ax, *v).iter().any(|w| kb.holds(x, *p, *w))
        }
        Expr::Min { p, n, filler } => count(kb, ax, &values(*p), *filler, level) >= *n as usize,
        Expr::Max { p, n, filler } => count(kb, ax, &values(*p), *filler, level) <= *n as usize,
        Expr::Exact { p, n, filler } => count(kb, ax, &values(*p), *filler, level) == *n as usize,
    }
}

/// True when a value fits a filler: any for owl:Thing, a literal of the data range, an
/// individual of the class.
fn fits(kb: &Snapshot, ax: &Axioms, y: TermId, filler: TermId, level: usize) -> bool {
    if Some(filler) == ax.thing {
        return true;
    }
    if kb.terms.is_literal(y) {
        return literal_in(kb, ax, y, filler, true, 0);
    }
    holds(kb, ax, y, filler, level + 1)
}

/// The number of distinct values that fit a filler (equal individuals counted once).
fn count(
    kb: &Snapshot,
    ax: &Axioms,
    values: &[TermId],
    filler: Option<TermId>,
    level: usize,
) -> usize {
    let mut seen: FxHashSet<TermId> = FxHashSet::default();
    for y in values {
        if filler.is_some_and(|f| !fits(kb, ax, *y, f, level)) {
            continue;
        }
        let first = equals(kb, ax, *y)
            .into_iter()
            .chain([*y])
            .min()
            .unwrap_or(*y);
        seen.insert(first);
    }
    seen.len()
}

/// The atoms a closed-world recognition of `x` as a `c` reads: for the first of c's
/// definitions that holds, x's facts with the properties it restricts (and their values'
/// classes it names), and x's classes it names.
pub(crate) fn premises(kb: &Snapshot, ax: &Axioms, x: TermId, c: TermId) -> Vec<Atom> {
    let mut out = Vec::new();
    if let Some((_, def)) = ax
        .definitions
        .iter()
        .find(|(d, def)| *d == c && holds(kb, ax, x, *def, 0))
    {
        read_atoms(kb, ax, x, *def, &mut out, 0);
    }
    out.sort_unstable();
    out.dedup();
    out
}

fn read_atoms(kb: &Snapshot, ax: &Axioms, x: TermId, e: TermId, out: &mut Vec<Atom>, level: usize) {
    if level > 8 {
        return;
    }
    let Some(expr) = ax.expr(e) else {
        if kb.has_type(x, e) {
            out.push(Atom::t(x, e));
        }
        return;
    };
    let mut facts = |p: TermId, filler: Option<TermId>| {
        for y in kb.objects(x, p) {
            out.push(super::explain::visible_atom(kb, x, p, y));
            if let Some(f) = filler.filter(|f| ax.expr(*f).is_none() && kb.has_type(y, *f)) {
                out.push(Atom::t(y, f));
            }
        }
    };
    match expr {
        Expr::Inter(ms) | Expr::Union(ms) => {
            for m in ms {
                read_atoms(kb, ax, x, *m, out, level + 1);
            }
        }
        Expr::Complement(c) => read_atoms(kb, ax, x, *c, out, level + 1),
        Expr::Some { p, filler } | Expr::All { p, filler } => facts(*p, Some(*filler)),
        Expr::Min { p, filler, .. }
        | Expr::Max { p, filler, .. }
        | Expr::Exact { p, filler, .. } => facts(*p, *filler),
        Expr::Value { p, .. } => facts(*p, None),
        Expr::OneOf(_) | Expr::DatatypeComplement(_) => {}
    }
}
