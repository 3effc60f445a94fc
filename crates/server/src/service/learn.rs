//! `kbreg.v1.Interpret/Learn`, and `Interpret` with `learn`: a speaker's habits learn from the
//! descriptions it gave (what REG's adapted style speaks like). Each call is one write of the
//! agent, through the library's write path (`Agent::learn`): journaled, then published.

use super::convert::triples;
use super::error::{self, invalid};
use super::pb;
use super::{Call, Core};
use kbreg_core::Snapshot;
use kbreg_core::reg::style::{self, Said};
use kbreg_core::understand::{Interpretation, Outcome};
use std::sync::Arc;
use tonic::Status;

/// The most descriptions one Learn call takes (each is read, and observed, in the speaker's
/// beliefs).
pub(super) const MAX_DESCRIPTIONS: usize = 1000;

/// A Learn call: every description read in the speaker's current beliefs, then one write.
pub(super) fn learn(
    core: &Core,
    r: pb::LearnRequest,
    call: &Call,
) -> Result<pb::LearnResponse, Status> {
    if r.descriptions.len() > MAX_DESCRIPTIONS {
        return Err(invalid(
            "descriptions",
            &format!(
                "{} descriptions: at most {MAX_DESCRIPTIONS} a call",
                r.descriptions.len()
            ),
        ));
    }
    let agent = core.world().agent(&r.agent).map_err(error::kb)?;
    let kb = super::snapshot(core, &r.agent, r.expected_version)?;
    let said = r
        .descriptions
        .iter()
        .enumerate()
        .map(|(i, d)| heard(core, &kb, d, &r.language, &format!("descriptions[{i}]")))
        .collect::<Result<Vec<_>, _>>()?;
    let heard = style::learned(&core.engine, &kb, &said);
    let options = call.write_options(r.expected_version);
    let version = if r.forget {
        agent.set_habits(heard, &options)
    } else {
        agent.learn(&heard, &options)
    }
    .map_err(error::kb)?;
    Ok(pb::LearnResponse {
        version,
        descriptions: agent.snapshot().habits().descriptions,
    })
}

/// One description of a Learn call, as what the speaker said of its target.
fn heard(
    core: &Core,
    kb: &Arc<Snapshot>,
    d: &pb::HeardDescription,
    language: &str,
    field: &str,
) -> Result<Said, Status> {
    use pb::heard_description::Description as D;
    let target = d.target.trim();
    if target.is_empty() {
        return Err(invalid(&format!("{field}.target"), "is empty"));
    }
    kb.require(target)
        .map_err(|e| error::at(&format!("{field}.target"), error::kb(e)))?;
    match &d.description {
        None => Err(invalid(field, "is missing (set `text` or `triples`)")),
        Some(D::Text(t)) if t.trim().is_empty() => {
            Err(invalid(&format!("{field}.text"), "is empty"))
        }
        Some(D::Text(t)) => {
            let language = Some(language.trim().to_string()).filter(|l| !l.is_empty());
            core.interpreter
                .heard(&core.engine, kb, target, t, language)
                .map_err(|e| invalid(&format!("{field}.text"), &e.to_string()))
        }
        Some(D::Triples(ts)) => {
            let field = format!("{field}.triples");
            let triples = triples(&ts.triples, &field)?;
            Said::from_triples(
                kb,
                target,
                &triples,
                &d.bindings
                    .iter()
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
            )
            .map_err(|e| error::at(&field, error::reg(e)))
        }
    }
}

/// What an `Interpret` call with `learn` teaches: the description, when it resolved to one
/// entity, learned by the speaker as one write. Returns the agent's version after it (`None`
/// when nothing was learned).
pub(super) fn from_interpretation(
    core: &Core,
    agent: &str,
    kb: &Snapshot,
    heard: &Interpretation,
    call: &Call,
) -> Result<Option<u64>, Status> {
    let Some(c) = heard.candidates.first() else {
        return Ok(None);
    };
    if heard.outcome != Outcome::Resolved {
        return Ok(None);
    }
    let said = match heard.said_of(kb, &c.entity) {
        Some(Ok(said)) => said,
        // what was understood names nothing learnable
        Some(Err(_)) | None => return Ok(None),
    };
    let habits = style::learned(&core.engine, kb, &[said]);
    let agent = core.world().agent(agent).map_err(error::kb)?;
    let version = agent
        .learn(&habits, &call.write_options(None))
        .map_err(error::kb)?;
    Ok(Some(version))
}
