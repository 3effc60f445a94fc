//! The differences between an entity and its distractors, computed from bitsets so that their
//! cost follows the entity's candidates, not the number of distractors or of individuals.
//!
//! For an entity `a`, its *candidates* are the (property, value) pairs it uses (on usable
//! properties). A distractor `b` lacking candidate `(p, o)` is told apart by it: *hard* when
//! `b` has `p` with other values (cost C(p)), *soft* when `b` has no `p` at all (C(p) + extra).
//! With, for each candidate, the set of individuals that have `(p, o)` and the set that have
//! some `p` (the index's unary bitsets and holders), the cheapest justification of a candidate
//! against a set of distractors is two bitset tests.

use super::bits::Bits;
use super::index::RegIndex;
use super::matcher::{Pred, Slot};
use super::problem::Problem;
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// A triple `(a p o)` the entity could be described by.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cand {
    /// Property.
    pub p: TermId,
    /// Value.
    pub o: TermId,
    /// C(p).
    pub cost: f64,
    /// The value is an individual without a name: it would become a landmark variable.
    pub landmark: bool,
}

/// A set of distractors, as a bitset or (when it has few members) as their list.
#[derive(Clone, Copy)]
pub(crate) enum Among<'a> {
    /// Many.
    Dense(&'a Bits),
    /// Few, by dense index.
    Sparse(&'a [usize]),
}

/// Below this many members, a set of distractors is walked rather than scanned word by word.
pub(crate) const SPARSE: usize = 16;

/// One entity's candidates, with who has each and who has its property.
#[derive(Debug)]
pub(crate) struct Described {
    pub cands: Arc<[Cand]>,
    /// For each candidate `(p, o)`: the individuals with the fact (with the fact to
    /// themselves, when `o` is the entity).
    have: Vec<Arc<Bits>>,
    /// For each candidate: the individuals with some fact on `p`.
    holders: Vec<Arc<Bits>>,
}

impl Described {
    /// The description under the default costs (every property 1, direct facts only).
    pub(crate) fn with_default_costs(kb: &Snapshot, index: &RegIndex, a: TermId) -> Described {
        let cands = compute_cands(kb, index, &index.default_costs(kb), false, a);
        Described::new(kb, index, a, cands)
    }

    /// The same candidates and sets under other costs of the same properties.
    fn recosted(&self, costs: &FxHashMap<TermId, f64>) -> Described {
        let cands: Vec<Cand> = self
            .cands
            .iter()
            .map(|c| Cand {
                cost: costs.get(&c.p).copied().unwrap_or(c.cost),
                ..*c
            })
            .collect();
        Described {
            cands: cands.into(),
            have: self.have.clone(),
            holders: self.holders.clone(),
        }
    }

    fn new(kb: &Snapshot, index: &RegIndex, entity: TermId, cands: Arc<[Cand]>) -> Described {
        let (have, holders) = cands.iter().map(|c| sets(kb, index, entity, c)).unzip();
        Described {
            cands,
            have,
            holders,
        }
    }

    /// This description of `entity`, made on another snapshot, on `kb`: the same candidates
    /// (the entity's own facts are unchanged), each `suspect` one's sets read again on `kb`,
    /// the others shared.
    pub(crate) fn reread(
        &self,
        kb: &Snapshot,
        index: &RegIndex,
        entity: TermId,
        suspect: impl Fn(&Cand) -> bool,
    ) -> Described {
        let (have, holders) = self
            .cands
            .iter()
            .enumerate()
            .map(|(i, c)| {
                if suspect(c) {
                    sets(kb, index, entity, c)
                } else {
                    (self.have[i].clone(), self.holders[i].clone())
                }
            })
            .unzip();
        Described {
            cands: self.cands.clone(),
            have,
            holders,
        }
    }

    /// True when this description of `entity` (made on another snapshot) holds on `kb` too,
    /// given that only the individuals in `written` (dense indices) may have other facts there
    /// and that `suspect` names every candidate whose sets may differ: each suspect's "who has
    /// it" and "who holds its property" are checked at the written individuals only.
    pub(crate) fn holds_on(
        &self,
        kb: &Snapshot,
        index: &RegIndex,
        entity: TermId,
        written: &Bits,
        suspect: impl Fn(&Cand) -> bool,
    ) -> bool {
        self.cands
            .iter()
            .enumerate()
            .filter(|(_, c)| suspect(c))
            .all(|(i, c)| {
                written.iter().all(|d| {
                    let u = index.universe[d];
                    let o = if c.o == entity { u } else { c.o };
                    let holds = !kb.entity(u).out_with(c.p).is_empty();
                    self.holders[i].get(d) == holds && self.have[i].get(d) == kb.holds(u, c.p, o)
                })
            })
    }

    /// The cheapest justification of candidate `i` against distractors `d`: C(p) when some
    /// distractor has `p` with other values, C(p) + `soft_extra` when some has no `p`, none
    /// when every distractor has the fact.
    #[inline]
    pub(crate) fn cost_against(&self, i: usize, d: Among<'_>, soft_extra: f64) -> Option<f64> {
        let (have, holders, cost) = (&self.have[i], &self.holders[i], self.cands[i].cost);
        let (hard, soft) = match d {
            Among::Dense(d) => {
                let hard = d.any_and_not(holders, have);
                (hard, !hard && d.any_not(holders))
            }
            Among::Sparse(d) => {
                let hard = d.iter().any(|x| holders.get(*x) && !have.get(*x));
                (hard, !hard && d.iter().any(|x| !holders.get(*x)))
            }
        };
        if hard {
            Some(cost)
        } else if soft {
            Some(cost + soft_extra)
        } else {
            None
        }
    }

    /// The individuals with candidate `i`.
    #[inline]
    pub(crate) fn have_bits(&self, i: usize) -> &Bits {
        &self.have[i]
    }
}

/// For candidate `c` of `entity`: the individuals with the fact (with the fact to
/// themselves, when `c.o` is the entity) and those with some fact on its property.
fn sets(kb: &Snapshot, index: &RegIndex, entity: TermId, c: &Cand) -> (Arc<Bits>, Arc<Bits>) {
    let holders = index.holders(kb, c.p);
    let have = if c.o == entity {
        // `(e p e)` is the pattern `(?v p ?v)`: a binding keeps it when it has the fact to
        // itself
        let mut loops = Bits::empty(index.len());
        for x in holders.iter() {
            let e = index.universe[x];
            if kb.holds(e, c.p, e) {
                loops.set(x);
            }
        }
        Arc::new(loops)
    } else {
        index.unary_bits(kb, (Pred::Prop(c.p), Slot::Const(c.o), true))
    };
    (have, holders)
}

/// Per-search front of the entities' descriptions. The candidates come from the
/// snapshot-wide memo when the request has the default costs (they depend on the costs, not
/// only on the beliefs), else from the search itself.
#[derive(Debug, Default)]
pub(crate) struct Differences {
    tables: Vec<(TermId, Arc<Described>)>,
}

impl Differences {
    /// Forgets every entry, keeping the capacity.
    pub(crate) fn clear(&mut self) {
        self.tables.clear();
    }

    /// The description of an entity.
    #[inline]
    pub(crate) fn of(
        &mut self,
        kb: &Snapshot,
        index: &RegIndex,
        problem: &Problem,
        a: TermId,
    ) -> &Described {
        // most calls ask for the entity of the previous one
        let at = match self.tables.last() {
            Some((e, _)) if *e == a => self.tables.len() - 1,
            _ => self.find_or_add(kb, index, problem, a),
        };
        &self.tables[at].1
    }

    /// The position of `a`'s entry, moved last (where [`Differences::of`] looks first).
    #[cold]
    fn find_or_add(
        &mut self,
        kb: &Snapshot,
        index: &RegIndex,
        problem: &Problem,
        a: TermId,
    ) -> usize {
        match self.tables.iter().position(|(e, _)| *e == a) {
            Some(at) => {
                let t = self.tables.remove(at);
                self.tables.push(t);
            }
            None => {
                let described = if problem.default_costs {
                    index.default_described(kb, a)
                } else if problem.default_usable {
                    Arc::new(
                        index
                            .default_described(kb, a)
                            .recosted(&problem.property_cost),
                    )
                } else {
                    let cands = compute_cands(kb, index, &problem.property_cost, problem.lifted, a);
                    Arc::new(Described::new(kb, index, a, cands))
                };
                self.tables.push((a, described));
            }
        }
        self.tables.len() - 1
    }
}

/// The candidates of `a` under property costs (absent: unusable), on direct facts only
/// unless `lifted`.
pub(crate) fn compute_cands(
    kb: &Snapshot,
    index: &RegIndex,
    costs: &FxHashMap<TermId, f64>,
    lifted: bool,
    a: TermId,
) -> Arc<[Cand]> {
    let profile = index.profile(kb, a);
    let mut out = Vec::with_capacity(profile.len() + 4);
    for entry in profile.iter().filter(|e| e.direct || lifted) {
        let Some(&cost) = costs.get(&entry.p) else {
            continue;
        };
        for o in entry.values.iter() {
            out.push(Cand {
                p: entry.p,
                o: *o,
                cost,
                landmark: index.dense(*o).is_some() && !index.is_nameable(*o),
            });
        }
    }
    out.into()
}
