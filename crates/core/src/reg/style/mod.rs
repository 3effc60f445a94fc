//! How a referring expression is chosen: the cheapest one (the *optimal* style, the search of
//! [`crate::reg`] as it is), what people would say (*human*), or what this person would say
//! (*adapted*: the human model continued by the agent's own [`Habits`], which agents keep and
//! learn from the descriptions they are heard to give: [`learned`], [`crate::Agent::learn`]).
//!
//! The human styles keep the search and change what it weighs, then add what people add:
//!
//! 1. **Content people prefer.** The search runs on the hearer's beliefs and usable properties
//!    with each property costing what its kind costs people: 1 (a word) plus a fraction (the model's
//!    `spread`) of −ln of how often people mention that kind of feature when it is useful but not needed ([`model`]; colour
//!    is cheap, location dear, a relation dearer than an attribute), typing 1, no extra for a
//!    soft difference. The result is the description people would choose among those that
//!    single the target out.
//! 2. **Over-specification.** Each attribute of the target and of its landmarks that people
//!    mention more often than not in its situation ([`features`]: needed, useful, idle) is
//!    added, and each relation of the target people add (with its landmark's type and the
//!    landmark's attributes people mention). Facts of the target only narrow the reference: the
//!    expression still refers, and stays complete when asked (a new landmark that would not be
//!    unique is left out).
//! 3. **The hearer's cost.** The answer's cost is the hearer's: every triple in the order it
//!    was chosen, charged as the optimal search charges it (the typing cost; C(p), plus the
//!    soft extra when it is only a soft difference against its subject's remaining
//!    distractors), an over-specified triple at C(p). A planner can compare it with the
//!    optimal cost.
//!
//! Adjectives are said in English's order (size, age, shape, colour, material…).

pub mod features;
pub mod kinds;
pub mod learn;
mod memo;
pub mod model;
mod speak;

pub use crate::kb::habits::{Habits, Tally};
use crate::kb::snapshot::Snapshot;
use crate::reg::problem::Problem;
use crate::reg::{RegEngine, RegError, RegRequest};
pub use features::incremental;
pub use kinds::Kind;
pub use learn::Said;
pub use model::{HumanModel, Observation, Provenance, Role, SPREADS, tally};
pub(crate) use speak::refer;
use std::sync::Arc;

/// Which expression to give.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Style {
    /// The cheapest expression for the hearer (the planner's default).
    #[default]
    Optimal,
    /// What people would say, by a model of people (the shipped one when `None`), continued
    /// by an agent's habits when given: what this agent would say (the *adapted* style).
    Human {
        /// The model of people (`None`: [`HumanModel::shipped`]).
        model: Option<Arc<HumanModel>>,
        /// The agent's habits.
        habits: Option<Arc<Habits>>,
    },
    /// What the agent whose beliefs the request reads would say: the shipped model of people
    /// continued by the habits that agent keeps ([`Snapshot::habits`]; with none yet, what
    /// people would say). What a server serves as `adapted`.
    Adapted,
}

impl Style {
    /// What people would say, by the shipped model.
    pub fn human() -> Style {
        Style::Human {
            model: None,
            habits: None,
        }
    }

    /// What an agent of these habits would say (see [`Style::Adapted`] for the habits the
    /// agent keeps).
    pub fn adapted(habits: Arc<Habits>) -> Style {
        Style::Human {
            model: None,
            habits: Some(habits),
        }
    }

    /// The style's name (`optimal`, `human`, `adapted`).
    pub fn name(&self) -> &'static str {
        match self {
            Style::Optimal => "optimal",
            Style::Human { habits: None, .. } => "human",
            Style::Human {
                habits: Some(_), ..
            }
            | Style::Adapted => "adapted",
        }
    }
}

/// What a description tells of its speaker (see [`learn`]), on the speaker's beliefs with
/// every property usable.
pub fn observations(engine: &RegEngine, kb: &Snapshot, said: &Said) -> Vec<Observation> {
    let index = engine.index(kb, kb.language());
    learn::observe(kb, &index, &index.default_costs(kb), said)
}

/// What descriptions teach of their speaker, on the speaker's beliefs: the tallies of their
/// [`observations`], one description each, to add to the speaker's habits
/// ([`crate::Agent::learn`]).
pub fn learned(engine: &RegEngine, kb: &Snapshot, said: &[Said]) -> Habits {
    let mut habits = Habits::default();
    for s in said {
        tally(&mut habits, &observations(engine, kb, s));
    }
    habits
}

/// What a description tells of its speaker, on the properties `req` makes usable (and in its
/// language): what a hearer of that request could have been told.
pub fn observations_for(
    engine: &RegEngine,
    kb: &Snapshot,
    req: &RegRequest,
    said: &Said,
) -> Result<Vec<Observation>, RegError> {
    let index = engine.index(kb, super::request_language(kb, req));
    let problem = Problem::compile(kb, &index, req)?;
    Ok(learn::observe(kb, &index, &problem.property_cost, said))
}

/// The properties `req` makes usable on `kb`, with their hearer's costs.
pub fn usable_properties(
    engine: &RegEngine,
    kb: &Snapshot,
    req: &RegRequest,
) -> Result<Arc<rustc_hash::FxHashMap<crate::vocab::TermId, f64>>, RegError> {
    let index = engine.index(kb, super::request_language(kb, req));
    Ok(Problem::compile(kb, &index, req)?.property_cost)
}
