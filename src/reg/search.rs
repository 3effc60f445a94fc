//! The uniform-cost search over references (A* with an admissible heuristic, evaluated
//! lazily), resumable for the next-best expression.
//!
//! A node is a *set* of chosen triples (two orders of the same additions are one node, kept at
//! its cheapest cost). Transitions: typing first (most specific usable class of an untyped
//! variable), then hard and soft differences between each entity of the node and each of its
//! remaining distractors. A triple several distractors justify costs its cheapest
//! justification. Ties break on (cost, number of triples, order of generation), which is
//! deterministic for a given knowledge base.

use super::bits::Bits;
use super::index::RegIndex;
use super::matcher::{Matcher, Pattern, Pred, Slot, UnaryCache};
use super::problem::{Problem, RegRequest};
use super::realise::{self, Reading};
use super::{ExprTriple, Expression, RegAnswer, RegError};
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;
use rustc_hash::{FxHashMap, FxHashSet};
use std::cell::RefCell;
use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeMap, BinaryHeap};
use std::sync::Arc;
use std::time::Instant;

/// A chosen triple: subject, property (`None` for `isA`), object (the class for `isA`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct Key {
    pub s: TermId,
    pub p: Option<TermId>,
    pub o: TermId,
}

/// A difference between an entity and a distractor.
#[derive(Debug, Clone, Copy)]
struct Diff {
    p: TermId,
    o: TermId,
    hard: bool,
}

#[derive(Debug)]
struct Node {
    parent: u32,
    triple: u32,
    g: f64,
    set: Box<[u32]>,
    closed: bool,
    eval: Option<Eval>,
}

#[derive(Debug)]
struct Eval {
    /// Entity of each variable.
    vars: Vec<TermId>,
    /// Unary domains of each variable (kept for the children's incremental match).
    unary: Vec<Bits>,
    /// Exact projections.
    proj: Vec<Bits>,
    /// Variables still to be typed, in order.
    pending: Vec<usize>,
    goal: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    f: f64,
    len: u32,
    seq: u64,
    node: u32,
}

impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        self.f
            .total_cmp(&other.f)
            .then(self.len.cmp(&other.len))
            .then(self.seq.cmp(&other.seq))
    }
}

const ROOT: u32 = u32::MAX;

/// The usable properties an entity uses, each with all its values.
type Profile = Arc<[(TermId, Vec<TermId>)]>;

/// A resumable REG search on one snapshot.
pub struct Search {
    kb: Arc<Snapshot>,
    index: Arc<RegIndex>,
    problem: Problem,
    keys: Vec<Key>,
    key_ids: FxHashMap<Key, u32>,
    nodes: Vec<Node>,
    by_set: FxHashMap<Box<[u32]>, u32>,
    heap: BinaryHeap<Reverse<Entry>>,
    seq: u64,
    expanded: usize,
    returned: Vec<Box<[u32]>>,
    best_partial: Option<(usize, f64, u32)>,
    diffs: FxHashMap<(TermId, TermId), Arc<[Diff]>>,
    profiles: FxHashMap<TermId, Profile>,
    classes: FxHashMap<TermId, Arc<[TermId]>>,
    unary_cache: UnaryCache,
    named_pending: bool,
    budget_exhausted: bool,
    started: Instant,
}

impl std::fmt::Debug for Search {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Search({} nodes)", self.nodes.len())
    }
}

impl Search {
    /// Prepares a search (validates the request).
    pub fn new(
        kb: Arc<Snapshot>,
        index: Arc<RegIndex>,
        req: &RegRequest,
    ) -> Result<Search, RegError> {
        let problem = Problem::compile(&kb, req)?;
        let named_pending = index.is_nameable(problem.target);
        let mut s = Search {
            kb,
            index,
            problem,
            keys: Vec::new(),
            key_ids: FxHashMap::default(),
            nodes: Vec::new(),
            by_set: FxHashMap::default(),
            heap: BinaryHeap::new(),
            seq: 0,
            expanded: 0,
            returned: Vec::new(),
            best_partial: None,
            diffs: FxHashMap::default(),
            profiles: FxHashMap::default(),
            classes: FxHashMap::default(),
            unary_cache: RefCell::new(FxHashMap::default()),
            named_pending,
            budget_exhausted: false,
            started: Instant::now(),
        };
        s.push_node(ROOT, ROOT, 0.0, Box::new([]));
        Ok(s)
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

    fn push_node(&mut self, parent: u32, triple: u32, g: f64, set: Box<[u32]>) {
        let id = self.nodes.len() as u32;
        let len = set.len() as u32;
        self.by_set.insert(set.clone(), id);
        self.nodes.push(Node {
            parent,
            triple,
            g,
            set,
            closed: false,
            eval: None,
        });
        self.push_entry(id, g, len);
    }

    fn push_entry(&mut self, node: u32, f: f64, len: u32) {
        self.seq += 1;
        self.heap.push(Reverse(Entry {
            f,
            len,
            seq: self.seq,
            node,
        }));
    }

    fn key_id(&mut self, k: Key) -> u32 {
        if let Some(id) = self.key_ids.get(&k) {
            return *id;
        }
        let id = self.keys.len() as u32;
        self.keys.push(k);
        self.key_ids.insert(k, id);
        id
    }

    fn out_of_budget(&self) -> bool {
        let b = &self.problem.budget;
        b.max_nodes.is_some_and(|m| self.expanded >= m)
            || b.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// The next answer: the optimal expression first, then the next-best different ones
    /// (never a superset of one already returned). A failure when none is left.
    pub fn next_answer(&mut self) -> RegAnswer {
        if self.named_pending {
            self.named_pending = false;
            return self.named_answer();
        }
        while let Some(Reverse(entry)) = self.heap.pop() {
            let id = entry.node as usize;
            if self.nodes[id].closed || entry.f < self.nodes[id].g {
                continue;
            }
            if self.nodes[id].eval.is_none() {
                self.evaluate(id);
                let eval = self.nodes[id].eval.as_ref().expect("evaluated");
                if eval.goal {
                    if self.is_superset_of_returned(id) {
                        self.nodes[id].closed = true;
                        continue;
                    }
                    self.nodes[id].closed = true;
                    self.returned.push(self.nodes[id].set.clone());
                    return self.answer(id, true);
                }
                let h = self.heuristic(id);
                if h > 0.0 {
                    let len = self.nodes[id].set.len() as u32;
                    self.push_entry(entry.node, self.nodes[id].g + h, len);
                    continue;
                }
            }
            if self.out_of_budget() {
                self.budget_exhausted = true;
                self.heap.push(Reverse(entry));
                break;
            }
            self.expand(id);
        }
        self.failure()
    }

    fn heuristic(&self, id: usize) -> f64 {
        let eval = self.nodes[id].eval.as_ref().expect("evaluated");
        if !eval.pending.is_empty() {
            eval.pending.len() as f64 * self.problem.typing_cost
        } else {
            self.problem.min_step
        }
    }

    fn is_superset_of_returned(&self, id: usize) -> bool {
        let set = &self.nodes[id].set;
        self.returned
            .iter()
            .any(|r| r.iter().all(|t| set.binary_search(t).is_ok()))
    }

    /// The chosen triples of a node in path order (root first).
    fn path(&self, id: usize) -> Vec<u32> {
        let mut out = Vec::new();
        let mut cur = id as u32;
        while cur != ROOT {
            let n = &self.nodes[cur as usize];
            if n.triple != ROOT {
                out.push(n.triple);
            }
            cur = n.parent;
        }
        out.reverse();
        out
    }

    fn is_variable_entity(&self, e: TermId) -> bool {
        self.kb.is_individual(e) && !self.index.is_nameable(e)
    }

    /// Variables of a node: the context's, then each landmark in order of introduction.
    fn variables(&self, path: &[u32]) -> Vec<TermId> {
        let mut vars: Vec<TermId> = self
            .problem
            .var_entities
            .iter()
            .map(|v| v.unwrap_or(TermId(u32::MAX)))
            .collect();
        for t in path {
            let k = self.keys[*t as usize];
            if k.p.is_some() && self.is_variable_entity(k.o) && !vars.contains(&k.o) {
                vars.push(k.o);
            }
        }
        vars
    }

    fn pattern(&self, k: Key, vars: &[TermId]) -> Pattern {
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

    fn evaluate(&mut self, id: usize) {
        let path = self.path(id);
        let vars = self.variables(&path);
        let matcher = Matcher::with_cache(&self.kb, &self.index, &self.unary_cache);
        let mut patterns: Vec<Pattern> = self.problem.context.clone();
        patterns.extend(
            path.iter()
                .map(|t| self.pattern(self.keys[*t as usize], &vars)),
        );
        // Incremental: the parent's unary domains narrowed by the one new triple.
        let parent = self.nodes[id].parent;
        let unary = match self
            .nodes
            .get(parent as usize)
            .and_then(|p| p.eval.as_ref())
        {
            Some(pe) => {
                let mut u = pe.unary.clone();
                u.resize(vars.len(), Bits::full(self.index.len()));
                if let Some(last) = patterns.last() {
                    matcher.apply_unary(last, &mut u);
                }
                u
            }
            None => matcher.unary_domains(vars.len(), &patterns),
        };
        let typed: FxHashSet<usize> = patterns
            .iter()
            .filter_map(|p| match (p.s, p.p) {
                (Slot::Var(v), Pred::Type(_)) => Some(v),
                _ => None,
            })
            .collect();
        let ctx_vars = self.problem.var_entities.len();
        let pending: Vec<usize> = (0..vars.len())
            .filter(|v| (*v == 0 || *v >= ctx_vars) && !typed.contains(v))
            .collect();
        let mut proj = unary.clone();
        let mut goal = false;
        if pending.is_empty() {
            matcher.project(&mut proj, &patterns);
            let target_ok = self
                .index
                .dense(self.problem.target)
                .is_some_and(|d| proj[0].get(d));
            goal = target_ok
                && proj[0].count() == 1
                && (!self.problem.complete || proj.iter().skip(1).all(|d| d.count() <= 1));
            let distractors = proj[0].count().saturating_sub(target_ok as usize);
            let g = self.nodes[id].g;
            let better = self
                .best_partial
                .is_none_or(|(d, c, _)| (distractors, g) < (d, c));
            if better && target_ok {
                self.best_partial = Some((distractors, g, id as u32));
            }
        }
        self.nodes[id].eval = Some(Eval {
            vars,
            unary,
            proj,
            pending,
            goal,
        });
    }

    fn expand(&mut self, id: usize) {
        self.nodes[id].closed = true;
        self.expanded += 1;
        let eval = self.nodes[id]
            .eval
            .take()
            .expect("evaluated before expansion");
        let mut children: BTreeMap<u32, f64> = BTreeMap::new();
        if let Some(&v) = eval.pending.first() {
            let e = eval.vars[v];
            for c in self.most_specific_classes(e).iter() {
                let k = self.key_id(Key {
                    s: e,
                    p: None,
                    o: *c,
                });
                children.insert(k, self.problem.typing_cost);
            }
        } else {
            self.differences(id, &eval, &mut children);
        }
        let g = self.nodes[id].g;
        let parent_set = self.nodes[id].set.clone();
        for (t, cost) in children {
            let mut set: Vec<u32> = parent_set.to_vec();
            let at = set.binary_search(&t).unwrap_or_else(|i| i);
            set.insert(at, t);
            let set: Box<[u32]> = set.into();
            let child_g = g + cost;
            match self.by_set.get(&set).copied() {
                Some(existing) => {
                    let n = &mut self.nodes[existing as usize];
                    if !n.closed && child_g < n.g {
                        n.g = child_g;
                        n.parent = id as u32;
                        n.triple = t;
                        n.eval = None;
                        let len = n.set.len() as u32;
                        self.push_entry(existing, child_g, len);
                    }
                }
                None => self.push_node(id as u32, t, child_g, set),
            }
        }
        self.nodes[id].eval = Some(eval);
    }

    fn differences(&mut self, id: usize, eval: &Eval, children: &mut BTreeMap<u32, f64>) {
        let set = self.nodes[id].set.clone();
        for (v, proj) in eval.proj.iter().enumerate() {
            let e = eval.vars[v];
            if e.0 == u32::MAX {
                continue;
            }
            for x in proj.iter() {
                let b = self.index.universe[x];
                if b == e {
                    continue;
                }
                let diffs = self.diff(e, b);
                for d in diffs.iter() {
                    let Some(&pc) = self.problem.property_cost.get(&d.p) else {
                        continue;
                    };
                    let cost = if d.hard {
                        pc
                    } else {
                        pc + self.problem.soft_extra
                    };
                    let k = self.key_id(Key {
                        s: e,
                        p: Some(d.p),
                        o: d.o,
                    });
                    if set.binary_search(&k).is_ok() || self.inverse_present(e, d.p, d.o, &set) {
                        continue;
                    }
                    let slot = children.entry(k).or_insert(cost);
                    if cost < *slot {
                        *slot = cost;
                    }
                }
            }
        }
    }

    fn inverse_present(&self, s: TermId, p: TermId, o: TermId, set: &[u32]) -> bool {
        let Some(info) = self.kb.schema().property(p) else {
            return false;
        };
        info.inverses
            .iter()
            .chain(&info.effective_inverses)
            .any(|q| {
                self.key_ids
                    .get(&Key {
                        s: o,
                        p: Some(*q),
                        o: s,
                    })
                    .is_some_and(|k| set.binary_search(k).is_ok())
            })
    }

    /// The usable properties `e` uses (directly, unless lifted reading is asked) with all its
    /// values for each (sub-properties included).
    fn profile(&mut self, e: TermId) -> Profile {
        if let Some(p) = self.profiles.get(&e) {
            return p.clone();
        }
        let kb = &self.kb;
        let ent = kb.entity(e);
        let mut props: Vec<TermId> = ent
            .out
            .iter()
            .filter(|x| self.problem.lifted || x.direct())
            .map(|x| x.p)
            .filter(|p| self.problem.property_cost.contains_key(p))
            .collect();
        props.dedup();
        let profile: Profile = props
            .into_iter()
            .map(|p| {
                let values = ent
                    .out_with(p)
                    .iter()
                    .map(|x| x.o)
                    .filter(|o| kb.is_individual(*o) || kb.is_literal(*o))
                    .collect();
                (p, values)
            })
            .collect();
        self.profiles.insert(e, profile.clone());
        profile
    }

    fn diff(&mut self, a: TermId, b: TermId) -> Arc<[Diff]> {
        if let Some(d) = self.diffs.get(&(a, b)) {
            return d.clone();
        }
        let profile = self.profile(a);
        let kb = &self.kb;
        let bent = kb.entity(b);
        let mut out = Vec::new();
        for (p, values) in profile.iter() {
            let b_values = bent.out_with(*p);
            let hard = !b_values.is_empty();
            for o in values {
                if bent.flags(*p, *o) == 0 {
                    out.push(Diff { p: *p, o: *o, hard });
                }
            }
        }
        let d: Arc<[Diff]> = out.into();
        self.diffs.insert((a, b), d.clone());
        d
    }

    /// The most specific usable classes of an individual: walk up from its asserted types and
    /// stop at the first level that has usable classes.
    fn most_specific_classes(&mut self, e: TermId) -> Arc<[TermId]> {
        if let Some(c) = self.classes.get(&e) {
            return c.clone();
        }
        let schema = self.kb.schema();
        let mut level: Vec<TermId> = self.kb.entity(e).asserted_types.clone();
        let mut seen: FxHashSet<TermId> = FxHashSet::default();
        let mut found = Vec::new();
        while !level.is_empty() {
            found = level
                .iter()
                .copied()
                .filter(|c| self.index.usable_classes.contains_key(c))
                .collect();
            if !found.is_empty() {
                break;
            }
            let next: Vec<TermId> = level
                .iter()
                .filter(|c| seen.insert(**c))
                .flat_map(|c| {
                    schema
                        .class(*c)
                        .map(|i| i.parents.clone())
                        .unwrap_or_default()
                })
                .collect();
            level = next;
        }
        found.sort_unstable();
        found.dedup();
        let found: Arc<[TermId]> = found.into();
        self.classes.insert(e, found.clone());
        found
    }

    fn named_answer(&self) -> RegAnswer {
        let target = self.problem.target;
        let label = self
            .index
            .nameable
            .get(&target)
            .map(|l| l.to_string())
            .unwrap_or_default();
        RegAnswer {
            target: self.kb.name(target).to_string(),
            success: true,
            expression: Expression {
                cost: 0.0,
                triples: Vec::new(),
                entities: BTreeMap::from([("?0".to_string(), self.kb.name(target).to_string())]),
                text: label,
                distractors: Vec::new(),
            },
            nodes: 0,
            budget_exhausted: false,
            version: self.kb.version(),
            named: true,
        }
    }

    fn failure(&mut self) -> RegAnswer {
        match self.best_partial {
            Some((_, _, id)) => self.answer(id as usize, false),
            None => {
                let target = self.kb.name(self.problem.target).to_string();
                RegAnswer {
                    target: target.clone(),
                    success: false,
                    expression: Expression {
                        cost: 0.0,
                        triples: Vec::new(),
                        entities: BTreeMap::from([("?0".to_string(), target)]),
                        text: String::new(),
                        distractors: Vec::new(),
                    },
                    nodes: self.expanded,
                    budget_exhausted: self.budget_exhausted,
                    version: self.kb.version(),
                    named: false,
                }
            }
        }
    }

    fn answer(&mut self, id: usize, success: bool) -> RegAnswer {
        let path = self.path(id);
        let eval = self.nodes[id].eval.as_ref().expect("evaluated");
        let keys: Vec<Key> = path.iter().map(|t| self.keys[*t as usize]).collect();
        let reading = Reading::new(
            &self.kb,
            &self.index,
            &self.problem,
            &keys,
            &eval.vars,
            &eval.proj,
        );
        let names = reading.var_names();
        let name_of = |e: TermId| -> String {
            match eval.vars.iter().position(|v| *v == e) {
                Some(i) => names[i].clone(),
                None => self.kb.name(e).to_string(),
            }
        };
        let triples = reading
            .order()
            .into_iter()
            .map(|k| {
                let p = match k.p {
                    None => "isA".to_string(),
                    Some(p) => self.kb.name(p).to_string(),
                };
                ExprTriple {
                    pattern: [name_of(k.s), p.clone(), name_of(k.o)],
                    concrete: [
                        self.kb.name(k.s).to_string(),
                        p,
                        self.kb.name(k.o).to_string(),
                    ],
                }
            })
            .collect();
        let entities = eval
            .vars
            .iter()
            .enumerate()
            .filter(|(_, e)| e.0 != u32::MAX)
            .map(|(i, e)| (names[i].clone(), self.kb.name(*e).to_string()))
            .collect();
        let distractors = eval.proj[0]
            .iter()
            .map(|x| self.index.universe[x])
            .filter(|x| *x != self.problem.target)
            .map(|x| self.kb.name(x).to_string())
            .collect();
        let text = realise::render(&reading);
        let _ = self.started;
        RegAnswer {
            target: self.kb.name(self.problem.target).to_string(),
            success,
            expression: Expression {
                cost: self.nodes[id].g,
                triples,
                entities,
                text,
                distractors,
            },
            nodes: self.expanded,
            budget_exhausted: self.budget_exhausted,
            version: self.kb.version(),
            named: false,
        }
    }
}
