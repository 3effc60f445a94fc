//! The uniform-cost search over references (A* with an admissible heuristic, evaluated
//! lazily), resumable for the next-best expression.
//!
//! A node is a *set* of chosen triples (two orders of the same additions are one node, kept at
//! its cheapest cost). Transitions: typing first (most specific usable class of an untyped
//! variable), then hard and soft differences between each entity of the node and each of its
//! remaining distractors. A triple several distractors justify costs its cheapest
//! justification. A node is evaluated (goal test, estimate) when first popped, then queued
//! again at its own estimate; its children are queued at max(g, its estimate). Ties break on
//! (estimate, larger g, fewer distractors left, fewer triples, generation order), which is
//! deterministic for a given knowledge base.

use super::answer::{self, Found};
use super::bits::Bits;
use super::evals::{Eval, Span};
use super::index::RegIndex;
use super::matcher::{Matcher, Pattern, Pred, Since, Slot};
use super::pairs::{Among, SPARSE};
use super::problem::{GoalTest, Problem, RegRequest};
use super::scratch::Buffers;
use super::{RegAnswer, RegError};
use crate::kb::snapshot::Snapshot;
use crate::num::u32_of;
use crate::vocab::TermId;
use std::cmp::Reverse;
use std::hash::{Hash, Hasher};
use std::sync::Arc;
use std::time::Instant;

/// A chosen triple: subject, property (`None` for `isA`), object (the class for `isA`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Key {
    pub s: TermId,
    pub p: Option<TermId>,
    pub o: TermId,
}

#[derive(Debug)]
pub(crate) struct Node {
    parent: u32,
    triple: u32,
    g: f64,
    /// Where the node's sorted set of triple ids lies in the set arena.
    set_start: u32,
    set_len: u32,
    /// Next node whose set has the same hash.
    next_same: u32,
    closed: bool,
    eval: Option<Eval>,
}

/// A queue entry, its order packed into integers (costs are non-negative, so their bit
/// patterns order as the numbers do): the estimate f, then — on equal estimates — the node
/// further along (larger g: it is nearer a goal), then the one with fewer distractors left,
/// then the smaller reference, then generation order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Entry {
    /// f's bits, then g's bits inverted.
    costs: u128,
    /// The target's remaining distractors (0 while the node is not evaluated), then the
    /// number of triples.
    sizes: u64,
    seq: u32,
    node: u32,
}

impl Entry {
    fn new(f: f64, g: f64, left: u32, len: u32, seq: u32, node: u32) -> Entry {
        debug_assert!(f >= 0.0 && g >= 0.0, "costs are positive");
        Entry {
            costs: (u128::from(f.to_bits()) << 64) | u128::from(!g.to_bits()),
            sizes: (u64::from(left) << 32) | u64::from(len),
            seq,
            node,
        }
    }

    /// The estimate f.
    fn f(&self) -> f64 {
        f64::from_bits((self.costs >> 64) as u64)
    }
}

const ROOT: u32 = u32::MAX;
/// Node ids and set offsets are `u32`: a search stops (budget exhausted) well before either
/// arena reaches 2^32 entries, whatever its budget says.
const ARENA_LIMIT: usize = 1 << 31;

fn set_hash(set: &[u32]) -> u64 {
    let mut h = rustc_hash::FxHasher::default();
    set.hash(&mut h);
    h.finish()
}

fn pattern(k: Key, vars: &[TermId]) -> Pattern {
    let slot = |e: TermId| match vars.iter().position(|v| *v == e) {
        Some(i) => Slot::Var(i),
        None => Slot::Const(e),
    };
    match k.p {
        None => Pattern {
            s: slot(k.s),
            p: Pred::Type(k.o),
            o: Slot::Const(k.o),
        },
        Some(p) => Pattern {
            s: slot(k.s),
            p: Pred::Prop(p),
            o: slot(k.o),
        },
    }
}

/// True when an entity becomes a variable (a landmark) rather than a constant.
fn is_variable_entity(_kb: &Snapshot, index: &RegIndex, e: TermId) -> bool {
    index.dense(e).is_some() && !index.is_nameable(e)
}

fn is_typed(patterns: &[Pattern], v: usize) -> bool {
    patterns
        .iter()
        .any(|p| p.s == Slot::Var(v) && matches!(p.p, Pred::Type(_)))
}

/// A resumable REG search on one snapshot.
pub struct Search {
    kb: Arc<Snapshot>,
    index: Arc<RegIndex>,
    problem: Problem,
    /// The growable tables (handed to the next search of this thread when dropped).
    b: Buffers,
    seq: u32,
    expanded: usize,
    returned: Vec<Box<[u32]>>,
    best_partial: Option<(usize, f64, u32)>,
    /// Distractors of the target that no reference can rule out (no usable difference): once
    /// one is known, success is impossible and the search looks for the cheapest reference
    /// that rules out all the others (the best partial).
    hopeless: Bits,
    /// Scratch sets: a variable's distractors, the target's distractors still left.
    left: Bits,
    /// Every individual.
    full: Bits,
    /// Scratch: the distractors no way rules out.
    stuck: Bits,
    /// The context holds of the entities themselves (see [`Search::lower_bound`]).
    identity_context: bool,
    /// Some individual that can become a landmark has a fact towards the target that no
    /// candidate of the target mirrors (see [`Search::loose_incoming`]).
    loose: bool,
    named_pending: bool,
    budget_exhausted: bool,
    /// False: a plain uniform-cost search (the heuristic only prunes dead ends), the
    /// reference the tests hold the guided search to.
    guided: bool,
    /// The node of the last expression answered.
    last: Option<u32>,
}

impl Drop for Search {
    fn drop(&mut self) {
        std::mem::take(&mut self.b).give();
    }
}

impl std::fmt::Debug for Search {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Search({} nodes)", self.b.nodes.len())
    }
}

impl Search {
    /// Prepares a search (validates the request).
    pub fn new(
        kb: Arc<Snapshot>,
        index: Arc<RegIndex>,
        req: &RegRequest,
    ) -> Result<Search, RegError> {
        Search::prepare(kb, index, req, true)
    }

    /// The reference the tests hold the search to: plain uniform-cost (no heuristic beyond
    /// dead ends) and no unreferability decided beforehand.
    #[cfg(test)]
    pub(crate) fn plain(
        kb: Arc<Snapshot>,
        index: Arc<RegIndex>,
        req: &RegRequest,
    ) -> Result<Search, RegError> {
        let mut s = Search::prepare(kb, index, req, false)?;
        s.guided = false;
        Ok(s)
    }

    /// A search, with the target's inseparable distractors decided first when `decide`.
    fn prepare(
        kb: Arc<Snapshot>,
        index: Arc<RegIndex>,
        req: &RegRequest,
        decide: bool,
    ) -> Result<Search, RegError> {
        let problem = Problem::compile(&kb, &index, req)?;
        Ok(Search::of_problem(kb, index, problem, decide))
    }

    /// A search for a problem already compiled (another style's costs).
    pub(crate) fn with_problem(
        kb: Arc<Snapshot>,
        index: Arc<RegIndex>,
        problem: Problem,
    ) -> Search {
        Search::of_problem(kb, index, problem, true)
    }

    fn of_problem(
        kb: Arc<Snapshot>,
        index: Arc<RegIndex>,
        problem: Problem,
        decide: bool,
    ) -> Search {
        let index_len = index.len();
        let named_pending = index.is_nameable(problem.target);
        let hopeless = Bits::empty(index.len());
        let b = Buffers::take();
        let mut s = Search {
            kb,
            index,
            problem,
            b,
            seq: 0,
            expanded: 0,
            returned: Vec::new(),
            best_partial: None,
            hopeless,
            left: Bits::empty(0),
            full: Bits::full(index_len),
            stuck: Bits::empty(0),
            identity_context: false,
            loose: true,
            named_pending,
            budget_exhausted: false,
            guided: true,
            last: None,
        };
        s.identity_context = s.problem.var_entities.iter().all(Option::is_some)
            && s.problem.context_holds(&s.kb, |e| e);
        s.loose = s.loose_incoming();
        if decide && !s.named_pending {
            let matcher = Matcher::with_local(&s.kb, &s.index, &s.b.local_bits);
            s.hopeless = super::inseparable::inseparable(
                &s.kb,
                &s.index,
                &matcher,
                &s.problem,
                &mut s.b.pairs,
            );
        }
        s.push_node(ROOT, ROOT, 0.0, 0.0, &[], set_hash(&[]));
        s
    }

    /// Nodes expanded so far.
    pub fn nodes_expanded(&self) -> usize {
        self.expanded
    }

    /// Replaces the budget for the following calls of [`Search::next_answer`] and clears the
    /// budget-exhausted mark: a cursor resumed by a later request runs under that request's
    /// deadline. `max_nodes` counts every node the search has expanded, so pass
    /// `nodes_expanded() + n` to allow `n` more.
    pub fn set_budget(&mut self, budget: super::Budget) {
        self.problem.budget = budget;
        self.budget_exhausted = false;
    }

    /// A new node for `set` (whose hash is `hash`), queued at `f`.
    fn push_node(&mut self, parent: u32, triple: u32, g: f64, f: f64, set: &[u32], hash: u64) {
        let id = u32_of(self.b.nodes.len(), "search nodes");
        let next_same = self.b.by_set.insert(hash, id).unwrap_or(ROOT);
        let set_start = u32_of(self.b.sets.len(), "search sets");
        self.b.sets.extend_from_slice(set);
        self.b.nodes.push(Node {
            parent,
            triple,
            g,
            set_start,
            set_len: u32_of(set.len(), "triples of a node"),
            next_same,
            closed: false,
            eval: None,
        });
        self.push_entry(id, f, u32_of(set.len(), "triples of a node"));
    }

    /// The sorted triple ids of a node.
    #[inline]
    fn set_of(&self, id: usize) -> &[u32] {
        let n = &self.b.nodes[id];
        &self.b.sets[n.set_start as usize..(n.set_start + n.set_len) as usize]
    }

    /// The node whose set is `set` (whose hash is `hash`), if any.
    fn find_set(&self, set: &[u32], hash: u64) -> Option<u32> {
        let mut cur = *self.b.by_set.get(&hash)?;
        while cur != ROOT {
            if self.set_of(cur as usize) == set {
                return Some(cur);
            }
            cur = self.b.nodes[cur as usize].next_same;
        }
        None
    }

    fn push_entry(&mut self, node: u32, f: f64, len: u32) {
        self.seq += 1;
        let n = &self.b.nodes[node as usize];
        let g = n.g;
        let left = n.eval.map_or(0, |e| {
            let first = if e.proj.len() > 0 { e.proj } else { e.unary };
            self.b
                .arenas
                .bits(first)
                .first()
                .map_or(0, |p| u32_of(p.count(), "distractors"))
        });
        self.b
            .heap
            .push(Reverse(Entry::new(f, g, left, len, self.seq, node)));
    }

    fn key_id(&mut self, k: Key) -> u32 {
        let next = u32_of(self.b.keys.len(), "triple keys");
        let id = *self.b.key_ids.entry(k).or_insert(next);
        if id == next {
            self.b.keys.push(k);
        }
        id
    }

    fn out_of_budget(&self) -> bool {
        let b = &self.problem.budget;
        b.max_nodes.is_some_and(|m| self.expanded >= m)
            || b.deadline.is_some_and(|d| Instant::now() >= d)
            || b.cancel.as_ref().is_some_and(crate::Cancel::is_cancelled)
            || self.b.nodes.len().max(self.b.sets.len()) >= ARENA_LIMIT
    }

    /// The next answer: the optimal expression first, then the next-best different ones
    /// (never a superset of one already returned). A failure when none is left.
    pub fn next_answer(&mut self) -> RegAnswer {
        if self.named_pending {
            self.named_pending = false;
            return self.named_answer();
        }
        while let Some(Reverse(entry)) = self.b.heap.pop() {
            let id = entry.node as usize;
            if self.b.nodes[id].closed || entry.f() < self.b.nodes[id].g {
                continue;
            }
            if self.b.nodes[id].eval.is_none() {
                self.evaluate(id);
                let eval = self.b.nodes[id].eval.expect("evaluated");
                if eval.goal {
                    let success = self.b.arenas.bits(eval.proj)[0].count() == 1;
                    if self.is_superset_of_returned(id) {
                        self.b.nodes[id].closed = true;
                        continue;
                    }
                    self.b.nodes[id].closed = true;
                    self.returned.push(self.set_of(id).into());
                    return self.answer(id, success);
                }
                let h = self.heuristic(id);
                if h.is_infinite() {
                    self.b.nodes[id].closed = true;
                    continue;
                }
                // queued again at its own estimate, unless the parent's already covered it
                let f = self.b.nodes[id].g + h;
                if f > entry.f() {
                    let len = self.b.nodes[id].set_len;
                    self.push_entry(entry.node, f, len);
                    continue;
                }
            }
            if self.out_of_budget() {
                self.budget_exhausted = true;
                self.b.heap.push(Reverse(entry));
                break;
            }
            self.expand(id);
        }
        self.failure()
    }

    fn heuristic(&self, id: usize) -> f64 {
        self.b.nodes[id].eval.map_or(0.0, |e| e.h)
    }

    fn is_superset_of_returned(&self, id: usize) -> bool {
        let set = self.set_of(id);
        self.returned
            .iter()
            .any(|r| r.iter().all(|t| set.binary_search(t).is_ok()))
    }

    /// The chosen triples of a node in path order (root first).
    fn path(&self, id: usize) -> Vec<Key> {
        let mut out = Vec::with_capacity(self.b.nodes[id].set_len as usize);
        let mut cur = u32_of(id, "search nodes");
        while cur != ROOT {
            let n = &self.b.nodes[cur as usize];
            if n.triple != ROOT {
                out.push(self.b.keys[n.triple as usize]);
            }
            cur = n.parent;
        }
        out.reverse();
        out
    }

    fn evaluate(&mut self, id: usize) {
        let (vars, patterns, unary) = self.reference(id);
        let a = &self.b.arenas;
        let ctx_vars = self.problem.var_entities.len();
        let pats = a.patterns(patterns);
        let mut untyped =
            (0..vars.len()).filter(|v| (*v == 0 || *v >= ctx_vars) && !is_typed(pats, *v));
        let pending = untyped.next();
        let pending_count = pending.map_or(0, |_| 1 + untyped.count());
        let mut eval = Eval {
            vars,
            patterns,
            unary,
            proj: Span::default(),
            pending,
            goal: false,
            h: pending_count as f64 * self.problem.typing_cost,
        };
        // the projections are only needed once every variable is typed
        if pending.is_none() {
            self.project(id, &mut eval);
            self.conclude(id, &mut eval, ctx_vars);
        }
        self.b.nodes[id].eval = Some(eval);
    }

    /// The reference of a node in the arenas: its variables, its patterns and their unary
    /// domains. Incremental: the parent's, plus the one new triple.
    fn reference(&mut self, id: usize) -> (Span, Span, Span) {
        let parent = self.b.nodes[id].parent;
        let matcher = Matcher::with_local(&self.kb, &self.index, &self.b.local_bits);
        let a = &mut self.b.arenas;
        let full = &self.full;
        match self.b.nodes.get(parent as usize).and_then(|p| p.eval) {
            Some(pe) => {
                let k = self.b.keys[self.b.nodes[id].triple as usize];
                let landmark = k.p.is_some()
                    && is_variable_entity(&self.kb, &self.index, k.o)
                    && !a.vars(pe.vars).contains(&k.o);
                let vars = a.copy_vars(pe.vars, landmark.then_some(k.o));
                let new = pattern(k, a.vars(vars));
                let patterns = a.copy_patterns(pe.patterns, [new]);
                let unary = a.copy_bits(pe.unary, vars.len(), full);
                matcher.apply_unary(&new, a.bits_mut(unary));
                (vars, patterns, unary)
            }
            None => {
                // the root (every other node's parent was evaluated before it was expanded):
                // the context's variables and patterns
                debug_assert_eq!(parent, ROOT);
                let vars = a.push_vars(
                    self.problem
                        .var_entities
                        .iter()
                        .map(|v| v.unwrap_or(TermId(u32::MAX))),
                );
                let patterns =
                    a.copy_patterns(Span::default(), self.problem.context.iter().copied());
                let unary = a.copy_bits(Span::default(), vars.len(), full);
                for pat in &self.problem.context {
                    matcher.apply_unary(pat, a.bits_mut(unary));
                }
                (vars, patterns, unary)
            }
        }
    }

    /// The exact projections of a typed node's reference, by the request's goal test. The
    /// bitset matcher starts from the nearest ancestor's projections (a reference only gains
    /// patterns down the path, so its projections only shrink), narrowed by the node's unary
    /// domains, and revises first what that narrowing and the later patterns touch.
    fn project(&mut self, id: usize, eval: &mut Eval) {
        let a = &mut self.b.arenas;
        eval.proj = a.copy_bits(eval.unary, eval.vars.len(), &self.full);
        match self.problem.goal_test {
            GoalTest::Index => {
                let mut cur = self.b.nodes[id].parent;
                let since = loop {
                    let Some(node) = self.b.nodes.get(cur as usize) else {
                        break None;
                    };
                    match node.eval {
                        Some(e) if e.proj.len() > 0 => {
                            let changed = a.narrow_by(eval.proj, e.proj);
                            let new_vars = (e.proj.len()..eval.vars.len())
                                .fold(0u64, |m, v| if v < 64 { m | 1 << v } else { m });
                            break Some(Since {
                                patterns: e.patterns.len(),
                                changed: changed | new_vars,
                            });
                        }
                        _ => cur = node.parent,
                    }
                };
                let matcher = Matcher::with_local(&self.kb, &self.index, &self.b.local_bits);
                let (patterns, proj) = a.patterns_and_bits(eval.patterns, eval.proj);
                matcher.project_since(proj, patterns, since);
            }
            GoalTest::Sparql => {
                let proj = super::sparql_goal::project(
                    &self.kb,
                    &self.index,
                    eval.vars.len(),
                    a.patterns(eval.patterns),
                );
                a.bits_mut(eval.proj).clone_from_slice(&proj);
            }
        }
    }

    /// Goal or not, the best partial so far, and the bound on the cost still needed.
    fn conclude(&mut self, id: usize, eval: &mut Eval, ctx_vars: usize) {
        let arenas = std::mem::take(&mut self.b.arenas);
        let vars = arenas.vars(eval.vars);
        let proj = arenas.bits(eval.proj);
        let target_ok = self
            .index
            .dense(self.problem.target)
            .is_some_and(|d| proj[0].get(d));
        eval.goal = target_ok
            && proj[0].count_and_not_up_to(&self.hopeless, 2) == 1
            && (!self.problem.complete || proj.iter().skip(1).all(|d| d.count_up_to(2) <= 1));
        let distractors = proj[0].count().saturating_sub(target_ok as usize);
        let g = self.b.nodes[id].g;
        let better = self
            .best_partial
            .is_none_or(|(d, c, _)| (distractors, g) < (d, c));
        if better && target_ok {
            self.best_partial = Some((distractors, g, u32_of(id, "search nodes")));
        }
        if !eval.goal {
            let patterns = arenas.patterns(eval.patterns);
            eval.h = self.lower_bound(vars, patterns, proj, ctx_vars);
            if !self.guided && eval.h.is_finite() {
                eval.h = 0.0;
            }
        }
        self.b.arenas = arenas;
    }

    /// True unless every fact `(l p target)` that a future landmark `l` could add as
    /// `(?l p ?0)` is mirrored by a candidate `(target q l)` of the target, no dearer, that
    /// every individual with it also has the other way (an inverse, a symmetric property):
    /// then ruling a distractor out through `l` is never cheaper than by the target's own
    /// candidate. With a loose incoming fact, a distractor that has every candidate of the
    /// target may still be ruled out (through a landmark pointing back at the target).
    fn loose_incoming(&mut self) -> bool {
        const MANY: usize = 256;
        let (kb, index, problem) = (&*self.kb, &*self.index, &self.problem);
        let target = problem.target;
        let inc = &kb.entity(target).inc;
        if inc.len() > MANY {
            return true;
        }
        let is_var = |e: TermId| index.dense(e).is_some() && !index.is_nameable(e);
        let mine = self.b.pairs.of(kb, index, problem, target).cands.clone();
        for &(p, l) in inc.iter().filter(|(_, l)| is_var(*l) && *l != target) {
            let theirs = self.b.pairs.of(kb, index, problem, l);
            let Some(cost) = theirs
                .cands
                .iter()
                .find(|c| c.p == p && c.o == target)
                .map(|c| c.cost)
            else {
                continue;
            };
            let towards = index.unary_bits(kb, (Pred::Prop(p), Slot::Const(l), false));
            let mirrored = mine.iter().any(|c| {
                c.o == l
                    && c.cost <= cost
                    && index
                        .unary_bits(kb, (Pred::Prop(c.p), Slot::Const(l), true))
                        .is_subset(&towards)
            });
            if !mirrored {
                return true;
            }
        }
        false
    }

    /// An admissible bound on the cost still needed by a complete, non-goal node: the dearest
    /// of the remaining distractors' cheapest ways out (each needs at least one new triple).
    ///
    /// A distractor `b` that a solution binds to `?0` while every other variable keeps its own
    /// entity (an *identity* solution; with the target alone, every distractor) survives any
    /// triple added at the other variables or below them (they are facts of those entities):
    /// only a new triple at the target that `b` lacks — C(p), plus a typing when its value
    /// becomes a new landmark — or a triple from another variable's entity to the target that
    /// `b` lacks (C(p)) rules it out; when some individual that could become a landmark has a
    /// fact towards the target that the target does not mirror, also a new landmark pointing
    /// back (two triples and a typing). Any other distractor may be ruled out by refining a
    /// variable, which costs at least the cheapest step. A distractor with no way out at all is
    /// left out of the bound (the search may still rule out the others: the best partial).
    fn lower_bound(
        &mut self,
        vars: &[TermId],
        patterns: &[Pattern],
        proj: &[Bits],
        ctx_vars: usize,
    ) -> f64 {
        let step = self.problem.min_step;
        if self.problem.complete && proj.iter().skip(1).any(|d| d.count() > 1) {
            return step;
        }
        let others = vars.len() > 1 || ctx_vars > 1;
        if others && !self.identity_context {
            return step;
        }
        let target = self.problem.target;
        let matcher = Matcher::with_local(&self.kb, &self.index, &self.b.local_bits);
        let (kb, index, problem) = (&*self.kb, &*self.index, &self.problem);
        let mut left = std::mem::take(&mut self.left);
        left.clone_from(&proj[0]);
        left.and_not(&self.hopeless);
        if let Some(d) = index.dense(target) {
            left.clear(d);
        }
        let typing = problem.typing_cost;
        // the ways out besides the target's own candidates: (cost, who is not ruled out by
        // it), `None` for a way that rules out every distractor
        let mut extra = std::mem::take(&mut self.b.extra_ways);
        extra.clear();
        if self.loose {
            // a new landmark pointing back at the target: a triple to it, its typing, the
            // triple back
            let cmin = problem.cheapest_property;
            extra.push((2.0 * cmin + typing, None));
        }
        if others {
            for pat in patterns {
                let key = match (pat.s, pat.p, pat.o) {
                    (Slot::Var(0), Pred::Prop(p), Slot::Var(v)) if v != 0 => (p, vars[v], true),
                    (Slot::Var(v), Pred::Prop(p), Slot::Var(0)) if v != 0 => (p, vars[v], false),
                    _ => continue,
                };
                left.and_with(&matcher.unary_set((Pred::Prop(key.0), Slot::Const(key.1), key.2)));
            }
            for &e in vars.iter().skip(1) {
                let theirs = self.b.pairs.of(kb, index, problem, e);
                for c in theirs.cands.iter().filter(|c| c.o == target) {
                    let objects = (Pred::Prop(c.p), Slot::Const(e), false);
                    extra.push((c.cost, Some(matcher.unary_set(objects))));
                }
            }
        }
        let described = self.b.pairs.of(kb, index, problem, target);
        let n = described.cands.len();
        // every way by its cost: the target's candidate `i < n`, else `extra[i - n]`
        let mut ways = std::mem::take(&mut self.b.ways);
        ways.clear();
        for (i, c) in described.cands.iter().enumerate() {
            let typed = if c.landmark && !vars.contains(&c.o) {
                typing
            } else {
                0.0
            };
            ways.push((c.cost + typed, i));
        }
        ways.extend(extra.iter().enumerate().map(|(i, (v, _))| (*v, n + i)));
        ways.sort_by(|a, b| a.0.total_cmp(&b.0));
        let have = |i: usize| -> Option<&Bits> {
            match i.checked_sub(n) {
                None => Some(described.have_bits(i)),
                Some(j) => extra[j].1.as_deref(),
            }
        };
        {
            // a distractor with no way out is never ruled out here (one the decision did not
            // catch: e.g. without the other typing class of the target); it does not bound
            // the others
            let stuck = &mut self.stuck;
            stuck.clone_from(&left);
            for &(_, i) in &ways {
                match have(i) {
                    Some(h) => {
                        stuck.and_with(h);
                    }
                    None => stuck.clear_all(),
                }
            }
            left.and_not(stuck);
        }
        let mut bound = step;
        if left.count_up_to(SPARSE + 1) <= SPARSE {
            // each distractor's cheapest way out; the bound is the dearest of them
            for x in left.iter() {
                if let Some((v, _)) = ways
                    .iter()
                    .find(|(_, i)| have(*i).is_none_or(|h| !h.get(x)))
                {
                    bound = bound.max(*v);
                }
            }
        } else {
            // the distractors each way leaves, cheapest first: the bound is the cost at which
            // none is left
            for &(v, i) in &ways {
                match have(i) {
                    Some(h) => {
                        left.and_with(h);
                    }
                    None => left.clear_all(),
                }
                if left.is_empty() {
                    bound = v;
                    break;
                }
            }
        }
        self.b.ways = ways;
        self.b.extra_ways = extra;
        self.left = left;
        bound.max(step)
    }

    fn expand(&mut self, id: usize) {
        self.b.nodes[id].closed = true;
        self.expanded += 1;
        let eval = self.b.nodes[id].eval.expect("evaluated before expansion");
        let mut children = std::mem::take(&mut self.b.scratch);
        children.clear();
        if let Some(v) = eval.pending {
            let e = self.b.arenas.vars(eval.vars)[v];
            for c in self.index.typing_classes(&self.kb, e).iter() {
                let k = self.key_id(Key {
                    s: e,
                    p: None,
                    o: *c,
                });
                children.push((k, self.problem.typing_cost));
            }
        } else {
            self.differences(id, &eval, &mut children);
        }
        // a triple several distractors justify costs its cheapest justification
        children.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        children.dedup_by_key(|c| c.0);
        let g = self.b.nodes[id].g;
        // a goal below a child is below this node: it costs at least this node's estimate
        let f = g + eval.h;
        let mut set = std::mem::take(&mut self.b.child_set);
        for &(t, cost) in &children {
            set.clear();
            set.extend_from_slice(self.set_of(id));
            let at = set.binary_search(&t).unwrap_or_else(|i| i);
            set.insert(at, t);
            let child_g = g + cost;
            let hash = set_hash(&set);
            match self.find_set(&set, hash) {
                Some(existing) => {
                    let n = &mut self.b.nodes[existing as usize];
                    if !n.closed && child_g < n.g {
                        n.g = child_g;
                        n.parent = u32_of(id, "search nodes");
                        n.triple = t;
                        n.eval = None;
                        let len = n.set_len;
                        self.push_entry(existing, child_g.max(f), len);
                    }
                }
                None => self.push_node(
                    u32_of(id, "search nodes"),
                    t,
                    child_g,
                    child_g.max(f),
                    &set,
                    hash,
                ),
            }
        }
        self.b.child_set = set;
        self.b.scratch = children;
    }

    fn differences(&mut self, id: usize, eval: &Eval, children: &mut Vec<(u32, f64)>) {
        let arenas = std::mem::take(&mut self.b.arenas);
        let mut pairs = std::mem::take(&mut self.b.pairs);
        let mut others = std::mem::take(&mut self.left);
        let mut members = std::mem::take(&mut self.b.members);
        let soft_extra = self.problem.soft_extra;
        let vars = arenas.vars(eval.vars);
        for (v, proj) in arenas.bits(eval.proj).iter().enumerate() {
            let e = vars[v];
            if e.0 == u32::MAX {
                continue;
            }
            let (kb, index, problem) = (&*self.kb, &*self.index, &self.problem);
            // the distractors of this variable: its bindings but its own entity
            others.clone_from(proj);
            if let Some(d) = index.dense(e) {
                others.clear(d);
            }
            if others.is_empty() {
                continue;
            }
            members.clear();
            if others.count_up_to(SPARSE + 1) <= SPARSE {
                members.extend(others.iter());
            }
            let among = if members.is_empty() {
                Among::Dense(&others)
            } else {
                Among::Sparse(&members)
            };
            let described = pairs.of(kb, index, problem, e);
            for i in 0..described.cands.len() {
                let Some(cost) = described.cost_against(i, among, soft_extra) else {
                    continue;
                };
                let c = described.cands[i];
                let k = self.key_id(Key {
                    s: e,
                    p: Some(c.p),
                    o: c.o,
                });
                let set = self.set_of(id);
                if set.binary_search(&k).is_ok() || self.inverse_present(e, c.p, c.o, set) {
                    continue;
                }
                children.push((k, cost));
            }
        }
        self.b.arenas = arenas;
        self.b.pairs = pairs;
        self.left = others;
        self.b.members = members;
    }

    fn inverse_present(&self, s: TermId, p: TermId, o: TermId, set: &[u32]) -> bool {
        let Some(info) = self.kb.schema().property(p) else {
            return false;
        };
        info.inverses
            .iter()
            .chain(&info.effective_inverses)
            .any(|q| {
                self.b
                    .key_ids
                    .get(&Key {
                        s: o,
                        p: Some(*q),
                        o: s,
                    })
                    .is_some_and(|k| set.binary_search(k).is_ok())
            })
    }

    fn named_answer(&self) -> RegAnswer {
        answer::named(&self.kb, &self.index, self.problem.target)
    }

    fn failure(&mut self) -> RegAnswer {
        let mut answer = match self.best_partial {
            Some((_, _, id)) => self.answer(id as usize, false),
            None => answer::untyped(
                &self.kb,
                &self.index,
                self.problem.target,
                self.expanded,
                self.budget_exhausted,
            ),
        };
        answer.exhausted = !self.budget_exhausted;
        answer
    }

    /// The triples (in path order) and the variables' entities of the last expression
    /// answered, and the problem it answered; `None` before any (or after a named target).
    pub(crate) fn last_reference(&self) -> Option<(Vec<Key>, Vec<TermId>, &Problem)> {
        let id = self.last? as usize;
        let eval = self.b.nodes[id].eval?;
        Some((
            self.path(id),
            self.b.arenas.vars(eval.vars).to_vec(),
            &self.problem,
        ))
    }

    fn answer(&mut self, id: usize, success: bool) -> RegAnswer {
        self.last = Some(u32_of(id, "search nodes"));
        let keys = self.path(id);
        let eval = self.b.nodes[id].eval.expect("evaluated");
        Found {
            kb: &self.kb,
            index: &self.index,
            problem: &self.problem,
            keys: &keys,
            vars: self.b.arenas.vars(eval.vars),
            proj: self.b.arenas.bits(eval.proj),
            cost: self.b.nodes[id].g,
            success,
            nodes: self.expanded,
            budget_exhausted: self.budget_exhausted,
        }
        .answer()
    }
}

#[cfg(test)]
mod tests {
    use super::Search;
    use crate::World;
    use crate::reg::{RegEngine, RegRequest};

    /// The heuristic never overestimates: on every apartment object, with the default costs
    /// and with soft differences made dearer than hard ones, the guided search finds the cost
    /// of the plain uniform-cost search (room_B_chair_1 is a case where a bound taken from a
    /// soft difference overestimates, and the cheapest expression is lost).
    #[test]
    fn guided_search_finds_the_plain_ucs_cost() {
        let dir = std::path::PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../ontologies/apartment"
        ));
        let w = World::new();
        let agent = w.create_agent_from("robot", &[], &[dir]).unwrap();
        let kb = agent.snapshot();
        let engine = RegEngine::new();
        let object = kb.find("Object").unwrap();
        let mut checked = 0;
        for extra in [1.0, 2.5] {
            for t in kb.instances(object).iter() {
                let mut req = RegRequest::new(&*kb.name(*t));
                req.costs.soft_extra = extra;
                let guided = engine.refer(&kb, &req).unwrap();
                let index = engine.index(&kb, "en");
                let plain = Search::plain(kb.clone(), index, &req)
                    .unwrap()
                    .next_answer();
                assert_eq!(guided.success, plain.success, "{}", guided.target);
                assert_eq!(
                    guided.cost(),
                    plain.cost(),
                    "{}: {:?} against {:?}",
                    guided.target,
                    guided.expression.text,
                    plain.expression.text
                );
                checked += 1;
            }
        }
        assert_eq!(checked, 2 * 77);
    }
}
