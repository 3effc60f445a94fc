//! The differences between two entities, computed once per search: they do not change while
//! it runs. For an entity `a`, its *candidates* are the (property, value) pairs it uses (on
//! usable properties); for a pair (a, b), the *row* lists the candidates b lacks, each with
//! its cost against b: C(p) for a hard difference (b has p, other values), C(p) + extra for a
//! soft one (b has no p at all).

use super::index::RegIndex;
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

/// A row: where its entries (candidate index, cost against b) lie in the arena.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Row {
    start: u32,
    len: u32,
}

impl Row {
    /// True when b lacks none of a's candidates: nothing tells them apart.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// Per-search memo of candidates and rows (rows live in one arena: no allocation per pair).
#[derive(Debug)]
pub(crate) struct Differences {
    cands: FxHashMap<TermId, Arc<[Cand]>>,
    rows: FxHashMap<(TermId, TermId), Row>,
    arena: Vec<(u16, f64)>,
}

impl Default for Differences {
    fn default() -> Self {
        Differences {
            cands: FxHashMap::with_capacity_and_hasher(8, Default::default()),
            rows: FxHashMap::with_capacity_and_hasher(64, Default::default()),
            arena: Vec::with_capacity(256),
        }
    }
}

impl Differences {
    /// The candidates of an entity.
    pub fn cands(
        &mut self,
        kb: &Snapshot,
        index: &RegIndex,
        problem: &Problem,
        a: TermId,
    ) -> Arc<[Cand]> {
        if let Some(c) = self.cands.get(&a) {
            return c.clone();
        }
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
        let out: Arc<[Cand]> = out.into();
        self.cands.insert(a, out.clone());
        out
    }

    /// The entries of a row: (candidate index, cost against b).
    #[inline]
    pub fn entries(&self, row: Row) -> &[(u16, f64)] {
        &self.arena[row.start as usize..(row.start + row.len) as usize]
    }

    /// The row of the pair (a, b).
    pub fn row(
        &mut self,
        kb: &Snapshot,
        index: &RegIndex,
        problem: &Problem,
        a: TermId,
        b: TermId,
    ) -> Row {
        if let Some(r) = self.rows.get(&(a, b)) {
            return *r;
        }
        let cands = self.cands(kb, index, problem, a);
        // both sorted by (property, value): one merge, no lookups
        let bout = &kb.entity(b).out;
        let start = self.arena.len() as u32;
        let out = &mut self.arena;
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
            out.push((i as u16, cost));
        }
        let row = Row {
            start,
            len: self.arena.len() as u32 - start,
        };
        self.rows.insert((a, b), row);
        row
    }
}
