//! A REG request and its compiled, validated form.

use super::RegError;
use super::index::{DEFAULT_PROPERTY_COST, RegIndex};
use super::matcher::{Pattern, Pred, Slot};
use crate::grammar::unsayable::is_unsayable;
use crate::kb::change::{Triple, Value};
use crate::kb::snapshot::Snapshot;
use crate::vocab::Name;
use crate::vocab::{Named, TermId, Vocab, classify};
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

/// Per-hearer costs.
#[derive(Debug, Clone, PartialEq)]
pub struct CostProfile {
    /// Cost of a property (inherited by its sub-properties); default 1.
    pub property_costs: BTreeMap<String, f64>,
    /// Properties this hearer cannot use (with their sub-properties).
    pub unusable: Vec<String>,
    /// Extra cost of a soft difference (default 1).
    pub soft_extra: f64,
    /// Cost of a typing triple (default 1).
    pub typing: f64,
}

impl Default for CostProfile {
    fn default() -> Self {
        CostProfile {
            property_costs: BTreeMap::new(),
            unusable: Vec::new(),
            soft_extra: 1.0,
            typing: 1.0,
        }
    }
}

/// Limits of one search: the search stops at the first one reached and answers with
/// `budget_exhausted` (and its best partial expression). By default a search may expand
/// [`super::DEFAULT_MAX_NODES`] nodes, with no deadline.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Maximum number of nodes expanded (`None`: unbounded, which a caller must choose).
    pub max_nodes: Option<usize>,
    /// Wall-clock deadline.
    pub deadline: Option<Instant>,
    /// Set by the caller to stop the search (client gone, shutdown).
    pub cancel: Option<crate::Cancel>,
}

impl Default for Budget {
    fn default() -> Budget {
        Budget {
            max_nodes: Some(super::DEFAULT_MAX_NODES),
            deadline: None,
            cancel: None,
        }
    }
}

/// How the search tests whether a reference singles out its target.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum GoalTest {
    /// The bitset matcher on the interned index (the default).
    #[default]
    Index,
    /// One SPARQL query per node through oxigraph's evaluator: the thesis' architecture, kept
    /// as a baseline for benchmarks.
    Sparql,
}

/// A REG request, by names.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RegRequest {
    /// The entity to refer to.
    pub target: String,
    /// Implicit facts, with variables (`?0` is the target) and constants.
    pub context: Vec<Triple>,
    /// Variable → entity, for the context's variables (`?0` may be omitted).
    pub symbols: BTreeMap<String, String>,
    /// Usable property roots (empty: all properties), each with its sub-properties, except
    /// those a person never says (`grammar::unsayable`), which are usable only when
    /// named here themselves.
    pub usable: Vec<String>,
    /// The hearer's costs.
    pub costs: CostProfile,
    /// Require every variable to have a single binding.
    pub complete: bool,
    /// Label language (default: the agent's working language).
    pub language: Option<String>,
    /// Node and time limits.
    pub budget: Budget,
    /// Compare entities on lifted super-properties too (not the thesis' reading).
    pub lifted: bool,
    /// How goal tests are run.
    pub goal_test: GoalTest,
    /// Answer without the expression (no triples, entities or text): the verdict, the cost,
    /// the distractors and the counters — what a planner weighs a state by. The search is the
    /// same; only its reading is skipped.
    pub brief: bool,
    /// Which expression: the cheapest (the default), what people would say, what this agent
    /// would say. The cost answered is always the hearer's.
    pub style: super::style::Style,
}

impl RegRequest {
    /// A request for one target with defaults.
    pub fn new(target: impl Into<String>) -> RegRequest {
        RegRequest {
            target: target.into(),
            ..RegRequest::default()
        }
    }
}

/// A request resolved against a snapshot.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    /// The target.
    pub target: TermId,
    /// The context as patterns.
    pub context: Vec<Pattern>,
    /// Entity of each context variable, by position: `?0` (the target), then the request's
    /// variables in the order of their numbers (dense: a request may skip numbers).
    pub var_entities: Vec<Option<TermId>>,
    /// Variable names as given, by index.
    pub var_names: Vec<Option<Name>>,
    /// The number the first landmark variable is named with: one more than the largest
    /// number the request used.
    pub next_var_number: usize,
    /// Cost of each usable property (absent: unusable).
    pub property_cost: Arc<FxHashMap<TermId, f64>>,
    /// Typing cost.
    pub typing_cost: f64,
    /// Soft-difference extra.
    pub soft_extra: f64,
    /// Completeness required.
    pub complete: bool,
    /// Lifted properties allowed.
    pub lifted: bool,
    /// Every cost at its default and the direct reading: pair rows can be shared across
    /// requests on the same snapshot.
    pub default_costs: bool,
    /// The default usable properties and the direct reading, whatever their costs: pair rows
    /// can be the shared ones with the problem's costs.
    pub default_usable: bool,
    /// How goal tests are run.
    pub goal_test: GoalTest,
    /// Budget.
    pub budget: Budget,
    /// The cheapest transition (for the heuristic).
    pub min_step: f64,
    /// The cheapest usable property (infinite when none is usable).
    pub cheapest_property: f64,
    /// Answer without the expression (see [`RegRequest::brief`]).
    pub brief: bool,
}

fn invalid(msg: impl Into<String>) -> RegError {
    RegError::Invalid(msg.into())
}

fn check_cost(what: &str, x: f64) -> Result<f64, RegError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(invalid(format!(
            "{what} must be a positive number, got {x}"
        )))
    }
}

/// The number of a variable `?n` (below 2³², so that the landmarks' numbers that follow the
/// largest never wrap).
fn var_index(name: &str) -> Option<u32> {
    name.strip_prefix('?')?
        .parse::<u32>()
        .ok()
        .filter(|n| *n < u32::MAX)
}

impl Problem {
    /// Validates and compiles a request.
    pub(crate) fn compile(
        kb: &Snapshot,
        index: &RegIndex,
        req: &RegRequest,
    ) -> Result<Problem, RegError> {
        // an individual's equals are one referent, said as their representative
        let target = kb.representative(kb.require(&req.target)?);
        if !kb.is_individual(target) {
            return Err(invalid(format!(
                "target `{}` is not an individual",
                req.target
            )));
        }
        let typing_cost = check_cost("the typing cost", req.costs.typing)?;
        if !(req.costs.soft_extra.is_finite() && req.costs.soft_extra >= 0.0) {
            return Err(invalid(format!(
                "the soft-difference extra cost must be a number ≥ 0, got {}",
                req.costs.soft_extra
            )));
        }
        let default_profile = req.usable.is_empty()
            && req.costs.property_costs.is_empty()
            && req.costs.unusable.is_empty();
        let property_cost = if default_profile {
            index.default_costs(kb)
        } else {
            Arc::new(property_costs(kb, req)?)
        };
        // the context's variables, numbered densely in the order of their numbers (a request
        // may skip numbers: `?0` and `?7`; the names stay as given)
        let mut numbered = Vec::with_capacity(req.symbols.len());
        for (var, entity) in &req.symbols {
            let n = var_index(var)
                .ok_or_else(|| invalid(format!("symbol `{var}` is not a variable like ?1")))?;
            let id = kb.representative(kb.require(entity)?);
            if n == 0 && id != target {
                return Err(invalid(format!(
                    "symbol ?0 is bound to `{entity}` but the target is `{}`",
                    req.target
                )));
            }
            if n != 0 {
                numbered.push((n, var.as_str(), id));
            }
        }
        numbered.sort_unstable();
        let mut var_entities: Vec<Option<TermId>> = vec![Some(target)];
        let mut var_names = vec![Some(variable(0))];
        let mut slots = FxHashMap::default();
        for (_, name, id) in &numbered {
            slots.insert(*name, var_entities.len());
            var_entities.push(Some(*id));
            var_names.push(Some((*name).into()));
        }
        let next_var_number = numbered.last().map_or(1, |(n, ..)| *n as usize + 1);
        let mut context = Vec::new();
        for t in &req.context {
            context.push(compile_context(kb, t, &slots)?);
        }
        let default_usable = !req.lifted && {
            let defaults = index.default_costs(kb);
            default_profile
                || (property_cost.len() == defaults.len()
                    && property_cost.keys().all(|p| defaults.contains_key(p)))
        };
        let cheapest_property = if default_profile {
            (!property_cost.is_empty()).then_some(DEFAULT_PROPERTY_COST)
        } else {
            property_cost.values().copied().reduce(f64::min)
        };
        let min_step = cheapest_property.map_or(typing_cost, |c| c.min(typing_cost));
        Ok(Problem {
            target,
            context,
            var_entities,
            var_names,
            next_var_number,
            property_cost,
            typing_cost,
            soft_extra: req.costs.soft_extra,
            complete: req.complete,
            lifted: req.lifted,
            default_costs: default_profile
                && req.costs.soft_extra == 1.0
                && req.costs.typing == 1.0
                && !req.lifted,
            default_usable,
            goal_test: req.goal_test,
            budget: req.budget.clone(),
            min_step,
            cheapest_property: cheapest_property.unwrap_or(f64::INFINITY),
            brief: req.brief,
        })
    }
}

impl Problem {
    /// The same problem under other costs: `property_cost` (absent: unusable), `typing`,
    /// `soft_extra` (all checked positive, the extra ≥ 0, by the caller).
    pub(crate) fn with_costs(
        self,
        property_cost: Arc<FxHashMap<TermId, f64>>,
        typing: f64,
        soft_extra: f64,
    ) -> Problem {
        let cheapest_property = property_cost.values().copied().reduce(f64::min);
        Problem {
            min_step: cheapest_property.map_or(typing, |c| c.min(typing)),
            cheapest_property: cheapest_property.unwrap_or(f64::INFINITY),
            property_cost,
            typing_cost: typing,
            soft_extra,
            default_costs: false,
            ..self
        }
    }

    /// True when every context pattern holds once each variable's entity is mapped by
    /// `image` (the identity: the context is true of the entities themselves).
    pub(crate) fn context_holds(&self, kb: &Snapshot, image: impl Fn(TermId) -> TermId) -> bool {
        let slot = |s: Slot| match s {
            Slot::Var(i) => self.var_entities.get(i).copied().flatten().map(&image),
            Slot::Const(c) => Some(c),
        };
        self.context
            .iter()
            .all(|pat| match (slot(pat.s), slot(pat.o)) {
                (Some(s), Some(o)) => match pat.p {
                    Pred::Type(c) => kb.has_type(s, c),
                    Pred::Prop(p) => kb.holds(s, p, o),
                },
                _ => false,
            })
    }
}

fn property_costs(kb: &Snapshot, req: &RegRequest) -> Result<FxHashMap<TermId, f64>, RegError> {
    let schema = kb.schema();
    let known = |name: &str| -> Result<TermId, RegError> {
        kb.find(name)
            .filter(|p| schema.is_property(*p))
            .ok_or_else(|| invalid(format!("unknown property `{name}`")))
    };
    let roots = req
        .usable
        .iter()
        .map(|n| known(n))
        .collect::<Result<Vec<_>, _>>()?;
    let unusable = req
        .costs
        .unusable
        .iter()
        .map(|n| known(n))
        .collect::<Result<Vec<_>, _>>()?;
    let mut given = FxHashMap::default();
    for (name, cost) in &req.costs.property_costs {
        given.insert(
            known(name)?,
            check_cost(&format!("the cost of `{name}`"), *cost)?,
        );
    }
    let mut costs = FxHashMap::default();
    for (p, info) in schema.properties() {
        let anc = &info.ancestors;
        if !roots.is_empty() && !roots.iter().any(|r| anc.binary_search(r).is_ok()) {
            continue;
        }
        if unusable.iter().any(|u| anc.binary_search(u).is_ok())
            || (is_unsayable(kb, p) && !roots.contains(&p))
        {
            continue;
        }
        costs.insert(p, nearest_cost(schema, p, &given));
    }
    Ok(costs)
}

/// The cost given for a property, else for its nearest super-property, else 1.
fn nearest_cost(
    schema: &crate::kb::schema::Schema,
    p: TermId,
    given: &FxHashMap<TermId, f64>,
) -> f64 {
    schema
        .nearest_property_values(p, |q| given.get(&q).copied())
        .into_iter()
        .reduce(f64::min)
        .unwrap_or(1.0)
}

/// A context triple as a pattern; `slots` gives each bound variable's position (`?0`, the
/// target, is position 0).
fn compile_context(
    kb: &Snapshot,
    t: &Triple,
    slots: &FxHashMap<&str, usize>,
) -> Result<Pattern, RegError> {
    let slot = |name: &str| -> Result<Slot, RegError> {
        if name.starts_with('?') {
            let n = var_index(name)
                .ok_or_else(|| invalid(format!("`{name}` is not a variable like ?1")))?;
            let position = if n == 0 {
                Some(0)
            } else {
                slots.get(name).copied()
            };
            let Some(i) = position else {
                return Err(invalid(format!(
                    "context variable `{name}` in {t} is not bound in the symbol table"
                )));
            };
            Ok(Slot::Var(i))
        } else {
            Ok(Slot::Const(kb.require(name)?))
        }
    };
    let s = slot(&t.subject)?;
    let is_type = t.predicate == "isA"
        || t.predicate == "a"
        || classify(&t.predicate) == Named::Vocab(Vocab::Type);
    if is_type {
        let Value::Entity(c) = &t.object else {
            return Err(invalid(format!("the class in {t} must be an entity")));
        };
        let class = kb
            .find(c)
            .filter(|c| kb.schema().is_class(*c))
            .ok_or_else(|| invalid(format!("unknown class `{c}` in context {t}")))?;
        return Ok(Pattern {
            s,
            p: Pred::Type(class),
            o: Slot::Const(class),
        });
    }
    let p = kb
        .find(&t.predicate)
        .filter(|p| kb.schema().is_property(*p))
        .ok_or_else(|| invalid(format!("unknown property `{}` in context {t}", t.predicate)))?;
    let o = match &t.object {
        Value::Entity(n) => slot(n)?,
        Value::Literal(l) => Slot::Const(
            kb.terms()
                .find(&crate::vocab::TermData::Literal(l.clone()))
                .ok_or_else(|| invalid(format!("no entity has the literal {t}")))?,
        ),
    };
    Ok(Pattern {
        s,
        p: Pred::Prop(p),
        o,
    })
}

/// The name of variable `i` (`?0`, `?1`…), shared for the first few.
pub(crate) fn variable(i: usize) -> Name {
    static FIRST: std::sync::LazyLock<Vec<Name>> =
        std::sync::LazyLock::new(|| (0..32).map(|i| Name::from(format!("?{i}"))).collect());
    match FIRST.get(i) {
        Some(n) => n.clone(),
        None => Name::from(format!("?{i}")),
    }
}
