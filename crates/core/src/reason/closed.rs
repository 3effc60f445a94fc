//! Ontologenius' "anonymous classes": a named class defined by an equivalence is recognised
//! closed-world, over what the agent knows (the `ontologenius` profile). `p only C` holds of
//! an individual with at least one value of p, all known to be Cs; `not C` of one not known
//! to be a C; `p min n`, `max n`, `exactly n` count its distinct known values (equal
//! individuals counted once); a datatype is matched by its local name, as Ontologenius does.
//!
//! Such a recognition is not monotone (one more value breaks an `only`), so it stays out of
//! DRed: the classes recognised are kept in `Entity::closed_types`, an input of the other
//! rules like an assertion, and re-evaluated after every write for the individuals it wrote
//! and those that reach them, until nothing changes (a round that would find again exactly
//! the classes held, on facts none of them supports, is skipped). When the definitions are
//! stratified (no
//! class depends on its own negation through another individual), this is the one
//! closed-world model, the one a recomputation from scratch finds.

use super::rl::axioms::{Axioms, Expr};
use super::rl::{equals, literal_in};
use super::{Atom, dependents, insert_atoms, retract};
use crate::kb::snapshot::{DIRECT, Entity, PREMISES, Snapshot, VISIBLE};
use crate::kb::table::{Journal, Table};
use crate::vocab::TermId;
use rustc_hash::FxHashSet;

/// The most rounds of re-evaluation after one write (a definition that depends on its own
/// negation could flip for ever).
const MAX_ROUNDS: usize = 32;

/// The individuals whose closed-world recognition a write may have changed: `own` for a change
/// that matters to them alone (a new record, a fact or class read of the individual evaluated),
/// `values` for one that also matters to the individuals whose values they are (re-evaluated as
/// far back as the definitions look).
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
                (Some(b), Some(a)) if b.individual == a.individual => match reads.differ(b, a) {
                    Some(true) => {
                        dirty.values.insert(id);
                    }
                    Some(false) => {
                        dirty.own.insert(id);
                    }
                    None => {}
                },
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
            match reads.concerns(a) {
                Some(true) => self.values.insert(a.s),
                Some(false) => self.own.insert(a.s),
                None => false,
            };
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
/// `owl:sameAs`, for equal values counted once) and membership of the named classes they name:
/// `props` and `classes` (with the defined classes) of any individual, `far_props` and
/// `far_classes` of the individuals an evaluated one's facts lead to (a change there concerns
/// those it is a value of too).
pub(crate) struct Reads {
    props: FxHashSet<TermId>,
    classes: Vec<TermId>,
    far_props: FxHashSet<TermId>,
    far_classes: Vec<TermId>,
    /// The classes named inside the definitions (a defined class's own membership aside),
    /// sorted.
    named: Vec<TermId>,
}

impl Reads {
    pub(crate) fn of(ax: &Axioms) -> Reads {
        let mut walk = Walk::default();
        for (_, def) in &ax.definitions {
            walk.expr(ax, *def, 0, 0);
        }
        let sorted = |mut v: Vec<TermId>| {
            v.sort_unstable();
            v.dedup();
            v
        };
        let far = |reads: &[(TermId, usize)]| -> Vec<TermId> {
            reads.iter().filter(|r| r.1 > 0).map(|r| r.0).collect()
        };
        let named = sorted(walk.classes.iter().map(|r| r.0).collect());
        let mut classes = named.clone();
        classes.extend(ax.definitions.iter().map(|(c, _)| *c));
        let mut props: FxHashSet<TermId> = walk.props.iter().map(|r| r.0).collect();
        let mut far_props: FxHashSet<TermId> = far(&walk.props).into_iter().collect();
        props.extend(ax.same_as);
        far_props.extend(ax.same_as);
        Reads {
            props,
            classes: sorted(classes),
            far_props,
            far_classes: sorted(far(&walk.classes)),
            named,
        }
    }

    /// True when a definition reads the atom: a fact with a property it restricts, or a
    /// membership of a class it names.
    fn atom(&self, a: &Atom) -> bool {
        if a.is_type() {
            self.named.binary_search(&a.o).is_ok()
        } else {
            self.props.contains(&a.p)
        }
    }

    /// Whom a change of the atom may concern: `Some(false)` the individual alone, `Some(true)`
    /// also those its facts lead from, `None` no one.
    fn concerns(&self, a: &Atom) -> Option<bool> {
        let (near, far) = if a.is_type() {
            let has = |v: &[TermId]| v.binary_search(&a.o).is_ok();
            (has(&self.classes), has(&self.far_classes))
        } else {
            (self.props.contains(&a.p), self.far_props.contains(&a.p))
        };
        (near || far).then_some(far)
    }

    /// Whom a change of a term's record from `a` to `b` may concern (as [`Reads::concerns`]).
    fn differ(&self, a: &Entity, b: &Entity) -> Option<bool> {
        let props = |ps: &FxHashSet<TermId>| ps.iter().any(|p| a.out_with(*p) != b.out_with(*p));
        let classes = |cs: &[TermId]| {
            cs.iter().any(|c| {
                a.types.binary_search(c).is_ok() != b.types.binary_search(c).is_ok()
                    || a.closed_types.contains(c) != b.closed_types.contains(c)
            })
        };
        if props(&self.far_props) || classes(&self.far_classes) {
            Some(true)
        } else {
            (props(&self.props) || classes(&self.classes)).then_some(false)
        }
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
    let mut strata = None;
    for _ in 0..MAX_ROUNDS {
        let ids = std::mem::take(&mut dirty).individuals(kb, hops);
        if ids.is_empty() || unchanged(kb, ax, reads, &ids) {
            return;
        }
        let strata = strata.get_or_insert_with(|| self::strata(ax));
        kb.entities.open_journal();
        let mut taken = Vec::new();
        for x in &ids {
            let closed = std::mem::take(&mut kb.entities.get_mut(*x).closed_types);
            taken.extend(closed.into_iter().map(|c| Atom::td(*x, c)));
        }
        retract(kb, taken);
        for stratum in strata.iter() {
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

/// True when re-evaluating `ids` would give back exactly the closed-world classes they hold,
/// so that the round may be skipped: evaluated on the current state, each individual is found
/// in the classes it holds (a term no longer an individual in none), and no atom resting on
/// those classes is one a definition reads, but those an input holds anyway (see
/// [`anchored`]).
///
/// Why that is the round's result: taking the classes back removes only atoms that rest on
/// them (DRed's over-deletion), and every read one among those comes back, so every state the round passes
/// through (from the one without them up to the current one, the materialisation being
/// monotone in its inputs) agrees with the current state on what the definitions read;
/// stratum after stratum, each finds the classes found here, which are those held.
fn unchanged(kb: &Snapshot, ax: &Axioms, reads: &Reads, ids: &[TermId]) -> bool {
    let mut held = Vec::new();
    for x in ids {
        let e = kb.entity(*x);
        let mut found: Vec<TermId> = Vec::new();
        if e.individual {
            let defs = ax.definitions.iter();
            found.extend(
                defs.filter(|(_, d)| holds(kb, ax, *x, *d, 0))
                    .map(|(c, _)| *c),
            );
            found.sort_unstable();
            found.dedup();
        }
        if found != e.closed_types {
            return false;
        }
        held.extend(e.closed_types.iter().map(|c| Atom::td(*x, *c)));
    }
    // an anchored atom stays, so what uses it loses no support through it: the atoms that may
    // go are found without looking past one
    let stays = |a: &Atom| anchored(kb, a);
    held.is_empty()
        || !dependents(kb, held, |a| !stays(a))
            .iter()
            .any(|a| reads.atom(a) && !stays(a))
}

/// True when an atom holds by an input that taking closed-world classes back leaves in place,
/// so that DRed gives it back: a fact asserted or derived from geometry (its direct layer, and
/// its visible one when the property is known), or an asserted type.
fn anchored(kb: &Snapshot, a: &Atom) -> bool {
    if a.is_type() {
        return kb.entity(a.s).asserted_types.binary_search(&a.o).is_ok();
    }
    let premised = kb.fact_flags(a.s, a.p, a.o) & PREMISES != 0;
    premised && (a.layer == DIRECT || a.layer == VISIBLE && kb.schema.property(a.p).is_some())
}

/// The definitions in the order they can be recognised: a class after those its definition
/// names (a cycle of definitions stays in one stratum).
fn strata(ax: &Axioms) -> Vec<Vec<(TermId, TermId)>> {
    let defined: FxHashSet<TermId> = ax.definitions.iter().map(|(c, _)| *c).collect();
    let mut level: rustc_hash::FxHashMap<TermId, usize> = defined.iter().map(|c| (*c, 0)).collect();
    for _ in 0..defined.len() {
        let mut moved = false;
        for (c, def) in &ax.definitions {
            let mut walk = Walk::default();
            walk.expr(ax, *def, 0, 0);
            let need = walk
                .classes
                .iter()
                .map(|r| &r.0)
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

/// What expressions read, with how many facts away from the individual they are evaluated
/// on (0: the individual itself): each property they restrict and each named class they name.
#[derive(Default)]
struct Walk {
    props: Vec<(TermId, usize)>,
    classes: Vec<(TermId, usize)>,
}

impl Walk {
    fn expr(&mut self, ax: &Axioms, e: TermId, away: usize, level: usize) {
        if level > 8 {
            return;
        }
        let Some(expr) = ax.expr(e) else {
            self.classes.push((e, away));
            return;
        };
        let next = level + 1;
        match expr {
            Expr::Inter(ms) | Expr::Union(ms) => {
                for m in ms {
                    self.expr(ax, *m, away, next);
                }
            }
            Expr::Complement(c) | Expr::DatatypeComplement(c) => self.expr(ax, *c, away, next),
            Expr::Some { p, filler } | Expr::All { p, filler } => {
                self.props.push((*p, away));
                self.expr(ax, *filler, away + 1, next);
            }
            Expr::Min { p, filler, .. }
            | Expr::Max { p, filler, .. }
            | Expr::Exact { p, filler, .. } => {
                self.props.push((*p, away));
                if let Some(f) = filler {
                    self.expr(ax, *f, away + 1, next);
                }
            }
            Expr::Value { p, .. } => self.props.push((*p, away)),
            Expr::OneOf(_) => {}
        }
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
