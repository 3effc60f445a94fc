//! The differences between two entities, computed once per search: they do not change while
//! it runs. For an entity `a`, its *candidates* are the (property, value) pairs it uses (on
//! usable properties); for a pair (a, b), the *row* lists the candidates b lacks, each with
//! its cost against b: C(p) for a hard difference (b has p, other values), C(p) + extra for a
//! soft one (b has no p at all).

use super::index::RegIndex;
use super::lazy::LazyTable;
use super::problem::Problem;
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;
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

/// The candidates of `a` that `b` lacks: (candidate index, cost against b).
pub(crate) type Row = Box<[(u32, f64)]>;

/// Everything about one entity `a`: its candidates, and its row against each individual `b`
/// (by dense index), each row computed when first needed.
#[derive(Debug)]
pub(crate) struct PairTable {
    pub cands: Arc<[Cand]>,
    rows: LazyTable<Row>,
}

impl PairTable {
    /// The row of the pair (a, b), `b` by dense index.
    #[inline]
    pub fn row(
        &self,
        kb: &Snapshot,
        index: &RegIndex,
        problem: &Problem,
        b: usize,
    ) -> &[(u32, f64)] {
        self.rows.get_or_init(b, || {
            compute_row(kb, problem, &self.cands, index.universe[b])
        })
    }

    fn new(kb: &Snapshot, index: &RegIndex, problem: &Problem, a: TermId) -> PairTable {
        PairTable {
            cands: compute_cands(kb, index, problem, a),
            rows: LazyTable::new(index.len()),
        }
    }
}

/// Per-search front of the pair tables: those of the snapshot-wide memo when the request has
/// the default costs (the rows depend on the costs, not only on the beliefs), else the
/// search's own.
#[derive(Debug, Default)]
pub(crate) struct Differences {
    tables: Vec<(TermId, Arc<PairTable>)>,
}

impl Differences {
    /// Forgets every entry, keeping the capacity.
    pub fn clear(&mut self) {
        self.tables.clear();
    }

    /// The table of an entity.
    #[inline]
    pub fn table(
        &mut self,
        kb: &Snapshot,
        index: &RegIndex,
        problem: &Problem,
        a: TermId,
    ) -> &PairTable {
        // most calls ask for the entity of the previous one
        let at = match self.tables.last() {
            Some((e, _)) if *e == a => self.tables.len() - 1,
            _ => self.find_or_add(kb, index, problem, a),
        };
        &self.tables[at].1
    }

    /// The position of `a`'s table, moved last (where [`Differences::table`] looks first).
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
                let make = || Arc::new(PairTable::new(kb, index, problem, a));
                let t = if problem.default_costs {
                    index.pair_table(a, make)
                } else {
                    make()
                };
                self.tables.push((a, t));
            }
        }
        self.tables.len() - 1
    }
}

fn compute_cands(kb: &Snapshot, index: &RegIndex, problem: &Problem, a: TermId) -> Arc<[Cand]> {
    let profile = index.profile(kb, a);
    let mut out = Vec::with_capacity(profile.len() + 4);
    for entry in profile.iter().filter(|e| e.direct || problem.lifted) {
        let Some(&cost) = problem.property_cost.get(&entry.p) else {
            continue;
        };
        for o in entry.values.iter() {
            out.push(Cand {
                p: entry.p,
                o: *o,
                cost,
                landmark: kb.is_individual(*o) && !index.is_nameable(*o),
            });
        }
    }
    out.into()
}

/// Both sorted by (property, value): one merge, no lookups.
fn compute_row(kb: &Snapshot, problem: &Problem, cands: &[Cand], b: TermId) -> Row {
    let bout = &kb.entity(b).out;
    let mut out = Vec::new();
    let mut j = 0;
    for (i, c) in cands.iter().enumerate() {
        while j < bout.len() && (bout[j].p, bout[j].o) < (c.p, c.o) {
            j += 1;
        }
        let here = bout.get(j).is_some_and(|e| e.p == c.p);
        if here && bout[j].o == c.o {
            continue;
        }
        let hard = here || (j > 0 && bout[j - 1].p == c.p);
        let cost = if hard {
            c.cost
        } else {
            c.cost + problem.soft_extra
        };
        out.push((crate::num::u32_of(i, "candidates"), cost));
    }
    out.into()
}
