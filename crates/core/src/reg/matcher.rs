//! The goal test without SPARQL: which individuals can each variable of a reference bind to?
//!
//! Unary patterns (types, a property towards a constant) become bitsets over the dense
//! individual numbering; binary patterns between variables are propagated by arc consistency,
//! which is exact on tree-shaped references; references with a cycle are settled exactly by
//! `reg::cycles`.

use super::bits::Bits;
use super::index::{Neighbours, RegIndex};
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::sync::Arc;

/// A subject or object of a pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Slot {
    /// A variable, by index (`?0` is 0).
    Var(usize),
    /// A constant entity or literal.
    Const(TermId),
}

/// A pattern's predicate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Pred {
    /// `isA` the class (with inheritance).
    Type(TermId),
    /// The property (visible facts: sub-properties included).
    Prop(TermId),
}

/// One triple pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Pattern {
    /// Subject.
    pub s: Slot,
    /// Predicate.
    pub p: Pred,
    /// Object (ignored for [`Pred::Type`], whose class is in the predicate).
    pub o: Slot,
}

/// A domain and the union of its neighbours through one property in one direction.
type Support = (Bits, Bits);

/// A search-local front for the index's memos of unary bitsets and neighbour tables (no
/// lock, no refcount once fetched).
#[derive(Debug, Default)]
pub struct LocalBits {
    unary: RefCell<FxHashMap<(Pred, Slot, bool), Arc<Bits>>>,
    neighbours: RefCell<FxHashMap<(TermId, bool), Neighbours>>,
    /// Semi-join supports already computed: (property, direction, hash of the domain) → the
    /// domains with that hash and the unions of their neighbours. A search meets the same
    /// domains in node after node.
    supports: RefCell<FxHashMap<(TermId, bool, u64), Vec<Support>>>,
}

impl LocalBits {
    /// Forgets what was fetched (for the next search, on another snapshot maybe).
    pub fn clear(&mut self) {
        self.unary.get_mut().clear();
        self.neighbours.get_mut().clear();
        self.supports.get_mut().clear();
    }
}

/// Matches references on one snapshot (unary bitsets are memoised in the REG index).
pub struct Matcher<'a> {
    kb: &'a Snapshot,
    index: &'a RegIndex,
    local: Option<&'a LocalBits>,
}

impl<'a> Matcher<'a> {
    /// A matcher over a snapshot and its REG index.
    pub fn new(kb: &'a Snapshot, index: &'a RegIndex) -> Matcher<'a> {
        Matcher {
            kb,
            index,
            local: None,
        }
    }

    /// A matcher that also keeps the bitsets it uses in `local` (one per search).
    pub fn with_local(kb: &'a Snapshot, index: &'a RegIndex, local: &'a LocalBits) -> Matcher<'a> {
        Matcher {
            kb,
            index,
            local: Some(local),
        }
    }

    /// Applies `f` to the bitset of a unary pattern key.
    #[inline]
    fn with_bits<R>(&self, key: (Pred, Slot, bool), f: impl FnOnce(&Bits) -> R) -> R {
        let Some(local) = self.local else {
            return f(&self.index.unary_bits(self.kb, key));
        };
        if let Some(b) = local.unary.borrow().get(&key) {
            return f(b);
        }
        let b = self.index.unary_bits(self.kb, key);
        let r = f(&b);
        local.unary.borrow_mut().insert(key, b);
        r
    }

    /// Applies `f` to the neighbour table of a property in one direction (see
    /// [`RegIndex::neighbours`]).
    #[inline]
    fn with_neighbours<R>(&self, p: TermId, forward: bool, f: impl FnOnce(&Neighbours) -> R) -> R {
        let Some(local) = self.local else {
            return f(&self.index.neighbours(p, forward));
        };
        if let Some(t) = local.neighbours.borrow().get(&(p, forward)) {
            return f(t);
        }
        let t = self.index.neighbours(p, forward);
        let r = f(&t);
        local.neighbours.borrow_mut().insert((p, forward), t);
        r
    }

    /// The REG index.
    pub fn index(&self) -> &RegIndex {
        self.index
    }

    /// The bitset of a unary pattern key (see [`RegIndex::unary_bits`]).
    pub(crate) fn unary_set(&self, key: (Pred, Slot, bool)) -> Arc<Bits> {
        let Some(local) = self.local else {
            return self.index.unary_bits(self.kb, key);
        };
        if let Some(b) = local.unary.borrow().get(&key) {
            return b.clone();
        }
        let b = self.index.unary_bits(self.kb, key);
        local.unary.borrow_mut().insert(key, b.clone());
        b
    }

    /// The snapshot.
    pub(crate) fn kb(&self) -> &Snapshot {
        self.kb
    }

    /// The neighbour table of a property in one direction (see [`RegIndex::neighbours`]).
    pub(crate) fn table(&self, p: TermId, forward: bool) -> Neighbours {
        self.with_neighbours(p, forward, Neighbours::clone)
    }

    /// Applies the unary constraint of `pat` on its variable to `domain`, using a cached bitset.
    fn unary_filter(&self, pat: &Pattern, domain: &mut Bits) {
        let key = match (pat.s, pat.p, pat.o) {
            (Slot::Var(_), Pred::Type(c), _) => (Pred::Type(c), Slot::Const(c), true),
            (Slot::Var(_), p, c @ Slot::Const(_)) => (p, c, true),
            (c @ Slot::Const(_), p, Slot::Var(_)) => (p, c, false),
            _ => return,
        };
        self.with_bits(key, |b| domain.and_with(b));
    }

    fn holds(&self, s: TermId, p: Pred, o: TermId) -> bool {
        match p {
            Pred::Type(c) => self.kb.has_type(s, c),
            Pred::Prop(p) => self.kb.holds(s, p, o),
        }
    }

    /// The unary domains of `nvars` variables under `patterns` (binary patterns ignored).
    pub fn unary_domains(&self, nvars: usize, patterns: &[Pattern]) -> Vec<Bits> {
        let mut domains = vec![Bits::full(self.index.len()); nvars];
        for pat in patterns {
            self.apply_unary(pat, &mut domains);
        }
        domains
    }

    /// Narrows `domains` by one pattern's unary part (no-op for binary patterns).
    pub fn apply_unary(&self, pat: &Pattern, domains: &mut [Bits]) {
        match (pat.s, pat.o) {
            (Slot::Var(v), Slot::Var(w)) if v == w => {
                let keep: Vec<usize> = domains[v]
                    .iter()
                    .filter(|x| {
                        let e = self.index.universe[*x];
                        self.holds(e, pat.p, e)
                    })
                    .collect();
                let mut b = Bits::empty(self.index.len());
                keep.into_iter().for_each(|x| b.set(x));
                domains[v] = b;
            }
            (Slot::Var(_), Slot::Var(_)) if !matches!(pat.p, Pred::Type(_)) => {}
            (Slot::Var(v), _) => self.unary_filter(pat, &mut domains[v]),
            (Slot::Const(_), Slot::Var(w)) => self.unary_filter(pat, &mut domains[w]),
            (Slot::Const(s), Slot::Const(o)) => {
                if !self.holds(s, pat.p, o) {
                    domains
                        .iter_mut()
                        .for_each(|d| *d = Bits::empty(self.index.len()));
                }
            }
        }
    }

    /// Exact projections: for each variable, the individuals it binds to in some solution.
    /// `domains` holds the unary domains and is narrowed in place.
    pub fn project(&self, domains: &mut [Bits], patterns: &[Pattern]) {
        self.project_since(domains, patterns, None);
    }

    /// [`Matcher::project`] from domains that were the exact projections of the first
    /// `since.patterns` patterns, narrowed since for the variables in `since.changed`: only
    /// the arcs that read a changed domain or belong to a later pattern are revised first.
    pub(crate) fn project_since(
        &self,
        domains: &mut [Bits],
        patterns: &[Pattern],
        since: Option<Since>,
    ) {
        if domains.iter().any(|d| d.is_empty()) {
            domains.iter_mut().for_each(Bits::clear_all);
            return;
        }
        let binary = || {
            patterns
                .iter()
                .filter_map(|pat| match (pat.s, pat.p, pat.o) {
                    (Slot::Var(v), Pred::Prop(p), Slot::Var(w)) if v != w => Some((v, p, w)),
                    _ => None,
                })
        };
        if binary().next().is_none() {
            return;
        }
        // the arcs to revise first: arc 2i narrows edge i's subject, arc 2i+1 its object
        let first = since.filter(|_| domains.len() <= 64).map(|since| {
            let mut queue = 0u64;
            let edges = patterns.iter().enumerate().filter(|(_, pat)| {
                matches!((pat.s, pat.p, pat.o), (Slot::Var(v), Pred::Prop(_), Slot::Var(w)) if v != w)
            });
            for (i, (at, pat)) in edges.enumerate().take(MAX_ARC_EDGES) {
                let (Slot::Var(v), Slot::Var(w)) = (pat.s, pat.o) else {
                    continue;
                };
                let new = at >= since.patterns;
                if new || since.changed & (1 << w) != 0 {
                    queue |= 1 << (2 * i);
                }
                if new || since.changed & (1 << v) != 0 {
                    queue |= 1 << (2 * i + 1);
                }
            }
            queue
        });
        self.arc_consistency(domains, binary, first);
        if domains.iter().any(|d| d.is_empty()) {
            domains.iter_mut().for_each(Bits::clear_all);
            return;
        }
        if !is_forest(domains.len(), binary()) {
            let edges: Vec<(usize, TermId, usize)> = binary().collect();
            super::cycles::exact_support(self, domains, &edges);
        }
    }

    /// Arc consistency (AC-3) over the binary patterns: each pattern is two arcs (narrow the
    /// subject by the object, and the object by the subject); an arc is revised again only
    /// when the domain it reads has changed since, and never because of its own reverse.
    fn arc_consistency<I>(&self, domains: &mut [Bits], binary: impl Fn() -> I, first: Option<u64>)
    where
        I: Iterator<Item = (usize, TermId, usize)>,
    {
        let mut edges = [(0usize, TermId(0), 0usize); MAX_ARC_EDGES];
        let mut n = 0;
        for e in binary() {
            if n == MAX_ARC_EDGES {
                return self.sweep_to_fixpoint(domains, binary);
            }
            edges[n] = e;
            n += 1;
        }
        let edges = &edges[..n];
        // arc 2i narrows edge i's subject by its object, arc 2i+1 its object by its subject
        let all: u64 = if n == 32 {
            u64::MAX
        } else {
            (1 << (2 * n)) - 1
        };
        let mut queue = first.map_or(all, |q| q & all);
        while queue != 0 {
            let arc = queue.trailing_zeros() as usize;
            queue &= queue - 1;
            let (v, p, w) = edges[arc / 2];
            let forward = arc.is_multiple_of(2);
            if !self.revise(domains, v, p, w, forward) {
                continue;
            }
            let changed = if forward { v } else { w };
            if domains[changed].is_empty() {
                return;
            }
            for (i, &(s, _, o)) in edges.iter().enumerate() {
                // the arcs that read the changed domain, but not this arc's reverse
                if o == changed && 2 * i != arc ^ 1 {
                    queue |= 1 << (2 * i);
                }
                if s == changed && 2 * i + 1 != arc ^ 1 {
                    queue |= 1 << (2 * i + 1);
                }
            }
        }
    }

    /// Arc consistency by revising every arc until nothing changes (for references with more
    /// binary patterns than the worklist holds).
    fn sweep_to_fixpoint<I>(&self, domains: &mut [Bits], binary: impl Fn() -> I)
    where
        I: Iterator<Item = (usize, TermId, usize)>,
    {
        loop {
            let mut changed = false;
            for (v, p, w) in binary() {
                changed |= self.revise(domains, v, p, w, true);
                changed |= self.revise(domains, v, p, w, false);
            }
            if !changed {
                break;
            }
        }
    }

    /// Semi-join of the pattern (v p w): keeps in one side only what has a neighbour on the
    /// other. When the side to narrow is small and the other large, each of its values looks
    /// for a neighbour in the other; otherwise the side is intersected with the other's
    /// *support*, the union of its neighbours (memoised per search by domain).
    fn revise(&self, domains: &mut [Bits], v: usize, p: TermId, w: usize, forward: bool) -> bool {
        let (from, to) = if forward { (v, w) } else { (w, v) };
        if domains[from].count_up_to(FEW) < FEW && domains[to].count_up_to(FEW) >= FEW {
            return self.keep_linked(domains, from, to, p, forward);
        }
        let Some(local) = self.local else {
            let support = self.support(p, forward, &domains[to]);
            return domains[from].and_with(&support);
        };
        let hash = {
            use std::hash::{Hash, Hasher};
            let mut h = rustc_hash::FxHasher::default();
            domains[to].hash(&mut h);
            h.finish()
        };
        let key = (p, forward, hash);
        if let Some(known) = local.supports.borrow().get(&key)
            && let Some((_, support)) = known.iter().find(|(d, _)| *d == domains[to])
        {
            return domains[from].and_with(support);
        }
        let support = self.support(p, forward, &domains[to]);
        let changed = domains[from].and_with(&support);
        local
            .supports
            .borrow_mut()
            .entry(key)
            .or_default()
            .push((domains[to].clone(), support));
        changed
    }

    /// Keeps in `domains[from]` the values with a neighbour in `domains[to]` (see
    /// [`Matcher::revise`]): a forward arc narrows subjects, whose neighbours are their
    /// objects (the backward table), and the other way round.
    fn keep_linked(
        &self,
        domains: &mut [Bits],
        from: usize,
        to: usize,
        p: TermId,
        forward: bool,
    ) -> bool {
        let (kb, index) = (self.kb, self.index);
        let mut changed = false;
        self.with_neighbours(p, !forward, |table| {
            let (narrowed, other) = if from < to {
                let (a, b) = domains.split_at_mut(to);
                (&mut a[from], &b[0])
            } else {
                let (a, b) = domains.split_at_mut(from);
                (&mut b[0], &a[to])
            };
            for (i, word) in narrowed.words_mut().iter_mut().enumerate() {
                let (mut rest, mut keep) = (*word, *word);
                while rest != 0 {
                    let t = rest.trailing_zeros();
                    rest &= rest - 1;
                    let x = i * 64 + t as usize;
                    let linked = table
                        .get(kb, index, x)
                        .iter()
                        .any(|z| other.get(*z as usize));
                    if !linked {
                        keep &= !(1 << t);
                    }
                }
                changed |= keep != *word;
                *word = keep;
            }
        });
        changed
    }

    /// The union of the neighbours of `domain` through `p`: forward, the subjects of (p, y)
    /// for y in it; backward, the objects of (y, p).
    fn support(&self, p: TermId, forward: bool, domain: &Bits) -> Bits {
        let mut support = Bits::empty(self.index.len());
        self.with_neighbours(p, forward, |table| {
            table.union_into(self.kb, self.index, domain, &mut support);
        });
        support
    }
}

/// Below this many values, a side of a pattern is narrowed value by value (see
/// [`Matcher::revise`]).
const FEW: usize = 64;

/// What an incremental projection starts from (see [`Matcher::project_since`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Since {
    /// The domains were exact for this many first patterns.
    pub patterns: usize,
    /// The variables whose domains were narrowed since (bit `v`).
    pub changed: u64,
}

/// Binary patterns the arc-consistency worklist holds (two arcs each, in a 64-bit mask).
const MAX_ARC_EDGES: usize = 32;

/// True when the undirected graph of binary patterns has no cycle (parallel edges count).
fn is_forest(n: usize, edges: impl Iterator<Item = (usize, TermId, usize)>) -> bool {
    let mut parent = [0usize; 64];
    if n > parent.len() {
        return false;
    }
    for (i, p) in parent.iter_mut().enumerate() {
        *p = i;
    }
    fn find(parent: &mut [usize], x: usize) -> usize {
        let mut x = x;
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for (v, _, w) in edges {
        let (a, b) = (find(&mut parent, v), find(&mut parent, w));
        if a == b {
            return false;
        }
        parent[a] = b;
    }
    true
}
