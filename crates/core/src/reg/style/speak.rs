//! The human styles' expression: the search under people's costs, what people add, the
//! hearer's cost (see the parent module).

use super::features::{Feature, Features, Situation, features};
use super::kinds::Kind;
use super::memo::{Memo, Scope, same_arc};
use super::model::{HumanModel, Role, keys};
use crate::kb::snapshot::Snapshot;
use crate::reg::answer::Found;
use crate::reg::bits::Bits;
use crate::reg::index::RegIndex;
use crate::reg::matcher::{Matcher, Pattern, Pred, Slot};
use crate::reg::problem::{Problem, RegRequest};
use crate::reg::search::{Key, Search};
use crate::reg::{RegAnswer, RegError};
use crate::vocab::TermId;
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::sync::Arc;

/// The cost of a word for people: each triple said.
const WORD: f64 = 1.0;
/// The least probability a cost is taken from (a kind never said costs at most 1 − ln 0.01).
const FLOOR: f64 = 0.01;

/// Who is speaking: people, or one agent.
struct Speaker {
    /// The model of people (`None`: the shipped one).
    model: Option<Arc<HumanModel>>,
    /// The agent's habits, if any.
    habits: Option<Arc<super::Habits>>,
}

/// What a speaker's probabilities were computed from: the beliefs (their names), the model,
/// the habits.
struct SpeakerScope {
    stamp: u64,
    model: Option<Arc<HumanModel>>,
    habits: Option<Arc<super::Habits>>,
}

impl Scope for SpeakerScope {
    fn same(&self, other: &SpeakerScope) -> bool {
        self.stamp == other.stamp
            && same_arc(&self.model, &other.model)
            && same_arc(&self.habits, &other.habits)
    }
}

/// A feature as far as how often it is said goes (its keys are made of these).
type SaidKey = (Role, Situation, Kind, TermId, Option<TermId>);

impl Speaker {
    fn model(&self) -> &HumanModel {
        self.model
            .as_deref()
            .unwrap_or_else(|| HumanModel::shipped())
    }

    /// How often this speaker says the feature, kept per thread for the beliefs.
    fn probability(&self, kb: &Snapshot, role: Role, f: &Feature) -> f64 {
        thread_local! {
            static MEMO: RefCell<Memo<SpeakerScope, SaidKey, f64>> = RefCell::default();
        }
        let scope = SpeakerScope {
            stamp: kb.stamp(),
            model: self.model.clone(),
            habits: self.habits.clone(),
        };
        let key = (role, f.situation, f.kind, f.p, f.class);
        MEMO.with(|memo| {
            memo.borrow_mut().get_or(scope, key, || {
                self.model()
                    .probability(&keys(kb, role, f), self.habits.as_deref())
            })
        })
    }

    /// True when people (this agent) mention the feature more often than not.
    fn says(&self, kb: &Snapshot, role: Role, f: &Feature) -> bool {
        self.probability(kb, role, f) > 0.5
    }

    /// What each usable property costs people: a word, plus the model's spread × −ln of how
    /// often its kind is mentioned when it is useful.
    fn costs(&self, kb: &Snapshot, usable: &FxHashMap<TermId, f64>) -> FxHashMap<TermId, f64> {
        usable
            .keys()
            .map(|&p| {
                let kind = Kind::of_property(kb, p, None);
                let role = if kind.is_relation() {
                    Role::Relation
                } else {
                    Role::Target
                };
                let f = Feature {
                    p,
                    o: p,
                    class: None,
                    kind,
                    situation: Situation::Useful,
                };
                let prob = self.probability(kb, role, &f).max(FLOOR);
                (p, WORD - self.model().spread * prob.ln())
            })
            .collect()
    }
}

/// People's costs under the shipped model: the same for every request on a snapshot with the
/// same usable properties, so kept on the thread for the last snapshot (by its stamp).
fn shipped_costs(
    kb: &Snapshot,
    speaker: &Speaker,
    usable: &FxHashMap<TermId, f64>,
) -> Arc<FxHashMap<TermId, f64>> {
    type Memo = Vec<(u64, Vec<TermId>, Arc<FxHashMap<TermId, f64>>)>;
    thread_local! {
        static MEMO: std::cell::RefCell<Memo> = const { std::cell::RefCell::new(Vec::new()) };
    }
    let mut keys: Vec<TermId> = usable.keys().copied().collect();
    keys.sort_unstable();
    MEMO.with(|memo| {
        let mut memo = memo.borrow_mut();
        if let Some((_, _, costs)) = memo
            .iter()
            .find(|(stamp, k, _)| *stamp == kb.stamp() && *k == keys)
        {
            return Arc::clone(costs);
        }
        let costs = Arc::new(speaker.costs(kb, usable));
        if memo.len() >= 8 {
            memo.remove(0);
        }
        memo.push((kb.stamp(), keys, Arc::clone(&costs)));
        costs
    })
}

/// The expression of a human style for one request (`req.style` is not optimal).
pub(crate) fn refer(
    kb: &Arc<Snapshot>,
    index: Arc<RegIndex>,
    req: &RegRequest,
) -> Result<RegAnswer, RegError> {
    let hearer = Problem::compile(kb, &index, req)?;
    let (model, habits) = match &req.style {
        super::Style::Human { model, habits } => (model.clone(), habits.clone()),
        // the habits the agent keeps; none yet: what people say
        super::Style::Adapted => (None, Some(kb.habits().clone()).filter(|h| !h.is_empty())),
        super::Style::Optimal => unreachable!("the optimal style is the search's own"),
    };
    let shipped = model.is_none() && habits.is_none();
    let speaker = Speaker { model, habits };
    let costs = if shipped {
        shipped_costs(kb, &speaker, &hearer.property_cost)
    } else {
        Arc::new(speaker.costs(kb, &hearer.property_cost))
    };
    let people = hearer.clone().with_costs(costs, WORD, 0.0);
    // what is said is the draft below: of the search's answer only the verdict is read
    let mut brief = people.clone();
    brief.brief = true;
    let mut search = Search::with_problem(kb.clone(), index.clone(), brief);
    let chosen = search.next_answer();
    let Some((keys, vars, _)) = search.last_reference() else {
        // named by its label, or nothing matched at all: the search's own answer, in full
        return Ok(Search::with_problem(kb.clone(), index.clone(), people).next_answer());
    };
    let mut draft = Draft {
        kb,
        index: &index,
        hearer: &hearer,
        keys,
        vars,
    };
    if chosen.success {
        draft.elaborate(&speaker);
    }
    let cost = draft.hearer_cost();
    let proj = draft.projections(draft.keys.len());
    let reading = draft.reading_order();
    let mut answer = Found {
        kb,
        index: &index,
        problem: &hearer,
        keys: &reading,
        vars: &draft.vars,
        proj: &proj,
        cost,
        success: chosen.success,
        nodes: chosen.nodes,
        budget_exhausted: chosen.budget_exhausted,
    }
    .answer();
    answer.exhausted = chosen.exhausted;
    Ok(answer)
}

/// What an entity's features were computed from: the index (of one snapshot, in one
/// language) and the usable properties.
struct FeatureScope {
    index: Arc<RegIndex>,
    usable: Arc<FxHashMap<TermId, f64>>,
}

impl Scope for FeatureScope {
    fn same(&self, other: &FeatureScope) -> bool {
        Arc::ptr_eq(&self.index, &other.index) && Arc::ptr_eq(&self.usable, &other.usable)
    }
}

/// An expression being elaborated: its triples in the order chosen, its variables' entities.
struct Draft<'a> {
    kb: &'a Snapshot,
    index: &'a Arc<RegIndex>,
    hearer: &'a Problem,
    keys: Vec<Key>,
    vars: Vec<TermId>,
}

impl Draft<'_> {
    /// Adds what people add: attributes of the target and of its landmarks, relations of the
    /// target.
    fn elaborate(&mut self, speaker: &Speaker) {
        let (kb, hearer) = (self.kb, self.hearer);
        let target = hearer.target;
        let landmarks: Vec<TermId> = self.vars[hearer.var_entities.len().min(self.vars.len())..]
            .iter()
            .copied()
            .filter(|v| v.0 != u32::MAX)
            .collect();
        let mine = self.features(target, None);
        self.add_attributes(speaker, &mine.items, Role::Target, target);
        for l in landmarks {
            let theirs = self.features(l, Some(target));
            self.add_attributes(speaker, &theirs.items, Role::Landmark, l);
        }
        for f in mine.items.iter().filter(|f| f.is_relation()) {
            let Some(class) = f.class else { continue };
            if self.says_already(target, f.p, f.o) || !speaker.says(kb, Role::Relation, f) {
                continue;
            }
            let before = (self.keys.len(), self.vars.len());
            self.keys.push(Key {
                s: target,
                p: Some(f.p),
                o: f.o,
            });
            if !self.vars.contains(&f.o) {
                self.vars.push(f.o);
                self.keys.push(Key {
                    s: f.o,
                    p: None,
                    o: class,
                });
                let theirs = self.features(f.o, Some(target));
                self.add_attributes(speaker, &theirs.items, Role::Landmark, f.o);
            }
            if hearer.complete && !self.complete() {
                self.keys.truncate(before.0);
                self.vars.truncate(before.1);
            }
        }
    }

    /// The features of `e` (`exclude` left out of its comparison set), kept per thread for
    /// the index and the usable properties.
    fn features(&self, e: TermId, exclude: Option<TermId>) -> Arc<Features> {
        type FeatureMemo = Memo<FeatureScope, (TermId, Option<TermId>), Arc<Features>>;
        thread_local! {
            static MEMO: RefCell<FeatureMemo> = RefCell::default();
        }
        let scope = FeatureScope {
            index: Arc::clone(self.index),
            usable: Arc::clone(&self.hearer.property_cost),
        };
        MEMO.with(|memo| {
            memo.borrow_mut().get_or(scope, (e, exclude), || {
                Arc::new(features(
                    self.kb,
                    self.index,
                    &self.hearer.property_cost,
                    e,
                    exclude,
                ))
            })
        })
    }

    fn add_attributes(&mut self, speaker: &Speaker, items: &[Feature], role: Role, e: TermId) {
        for f in items.iter().filter(|f| !f.is_relation()) {
            if !self.says_already(e, f.p, f.o) && speaker.says(self.kb, role, f) {
                self.keys.push(Key {
                    s: e,
                    p: Some(f.p),
                    o: f.o,
                });
            }
        }
    }

    /// True when the expression or the context already says `(s p o)`, or its inverse.
    fn says_already(&self, s: TermId, p: TermId, o: TermId) -> bool {
        let schema = self.kb.schema();
        let mirrors: Vec<TermId> = schema
            .property(p)
            .map(|i| {
                let mut m: Vec<TermId> = i
                    .inverses
                    .iter()
                    .chain(&i.effective_inverses)
                    .copied()
                    .collect();
                if i.symmetric {
                    m.push(p);
                }
                m
            })
            .unwrap_or_default();
        let said = |k: &Key| {
            (k.s == s && k.p == Some(p) && k.o == o)
                || (k.s == o && k.o == s && k.p.is_some_and(|q| mirrors.contains(&q)))
        };
        if self.keys.iter().any(said) {
            return true;
        }
        let entity = |slot: Slot| match slot {
            Slot::Var(i) => self.hearer.var_entities.get(i).copied().flatten(),
            Slot::Const(c) => Some(c),
        };
        self.hearer.context.iter().any(|pat| match pat.p {
            Pred::Prop(q) => match (entity(pat.s), entity(pat.o)) {
                (Some(a), Some(b)) => said(&Key {
                    s: a,
                    p: Some(q),
                    o: b,
                }),
                _ => false,
            },
            Pred::Type(_) => false,
        })
    }

    /// The context's patterns and the first `n` triples', over the draft's variables.
    fn patterns(&self, n: usize) -> Vec<Pattern> {
        let slot = |e: TermId| match self.vars.iter().position(|v| *v == e) {
            Some(i) => Slot::Var(i),
            None => Slot::Const(e),
        };
        let mut out = self.hearer.context.clone();
        out.extend(self.keys[..n].iter().map(|k| match k.p {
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
        }));
        out
    }

    /// The bindings of each variable under the context and the first `n` triples.
    fn projections(&self, n: usize) -> Vec<Bits> {
        let matcher = Matcher::new(self.kb, self.index);
        let patterns = self.patterns(n);
        let mut domains = matcher.unary_domains(self.vars.len(), &patterns);
        matcher.project(&mut domains, &patterns);
        domains
    }

    /// True when every variable has one binding.
    fn complete(&self) -> bool {
        self.projections(self.keys.len())
            .iter()
            .all(|d| d.count_up_to(2) <= 1)
    }

    /// The expression's cost under the hearer's costs, its triples in the order chosen.
    fn hearer_cost(&self) -> f64 {
        let (kb, index, hearer) = (self.kb, self.index, self.hearer);
        let mut cost = 0.0;
        for (i, k) in self.keys.iter().enumerate() {
            let Some(p) = k.p else {
                cost += hearer.typing_cost;
                continue;
            };
            let c = hearer.property_cost.get(&p).copied().unwrap_or(1.0);
            let Some(v) = self.vars.iter().position(|x| *x == k.s) else {
                cost += c;
                continue;
            };
            let mut others = self.projections(i).swap_remove(v);
            if let Some(d) = index.dense(k.s) {
                others.clear(d);
            }
            let holders = index.holders(kb, p);
            let have = index.unary_bits(kb, (Pred::Prop(p), Slot::Const(k.o), true));
            let hard = others.any_and_not(&holders, &have);
            let soft = !hard && others.any_not(&holders);
            cost += if soft { c + hearer.soft_extra } else { c };
        }
        cost
    }

    /// The triples as they are read: each entity's adjectives in English's order (the
    /// realiser says them in the order it is given), everything else as chosen.
    fn reading_order(&self) -> Vec<Key> {
        let rank = |k: &Key| -> usize {
            let Some(p) = k.p else { return 0 };
            if self.vars.contains(&k.o) {
                return 9;
            }
            match Kind::of_property(self.kb, p, Some(k.o)) {
                Kind::Size => 1,
                Kind::Age => 2,
                Kind::Shape => 3,
                Kind::Colour => 4,
                Kind::Material => 5,
                _ => 6,
            }
        };
        let mut out = self.keys.clone();
        // a stable sort by subject's first appearance, then rank: typing first
        let first: FxHashMap<TermId, usize> = self
            .keys
            .iter()
            .enumerate()
            .rev()
            .map(|(i, k)| (k.s, i))
            .collect();
        out.sort_by_key(|k| (first.get(&k.s).copied().unwrap_or(0), rank(k)));
        out
    }
}
