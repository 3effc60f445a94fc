//! Belief difference: the signed facts one agent holds and another does not.

use super::snapshot::Snapshot;
use crate::vocab::TermId;
use std::collections::BTreeSet;

/// A fact as the diff compares it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Fact {
    /// `s p o` (visible: asserted or inferred).
    Relation(TermId, TermId, TermId),
    /// `i isA c` (inherited types included).
    Type(TermId, TermId),
}

/// One line of a difference: `+` when only the first agent holds it, `-` when only the second.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Signed {
    /// True when the fact is in the first snapshot only.
    pub only_in_first: bool,
    /// The fact.
    pub fact: Fact,
}

fn facts_of(kb: &Snapshot, id: TermId, out: &mut BTreeSet<Fact>) {
    let ent = kb.entity(id);
    out.extend(ent.out.iter().map(|e| Fact::Relation(id, e.p, e.o)));
    out.extend(ent.types.iter().map(|c| Fact::Type(id, *c)));
}

/// The difference between `a` and `b`, for one entity (facts whose subject it is) or for all.
/// Ids are shared by every agent of a world, so facts compare directly.
pub fn diff(a: &Snapshot, b: &Snapshot, entity: Option<TermId>) -> Vec<Signed> {
    let mut fa = BTreeSet::new();
    let mut fb = BTreeSet::new();
    match entity {
        Some(id) => {
            facts_of(a, id, &mut fa);
            facts_of(b, id, &mut fb);
        }
        None => {
            for (id, _) in a.entities() {
                facts_of(a, id, &mut fa);
            }
            for (id, _) in b.entities() {
                facts_of(b, id, &mut fb);
            }
        }
    }
    let plus = fa.difference(&fb).map(|f| Signed {
        only_in_first: true,
        fact: *f,
    });
    let minus = fb.difference(&fa).map(|f| Signed {
        only_in_first: false,
        fact: *f,
    });
    plus.chain(minus).collect()
}
