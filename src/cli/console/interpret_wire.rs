//! Interpretations ↔ gRPC messages, for the client mode ([`super::remote`]): the answer the
//! server sends rebuilt into the library's, so that both modes print the same report.

use super::wire::answer;
use anyhow::{Result, anyhow};
use kbreg_core::Triple;
use kbreg_core::reg::Name;
use kbreg_core::understand::{Candidate, Dialogue, Interpretation, Outcome, Unread};
use kbreg_server::service::convert::{self, triple_pb};
use kbreg_server::service::pb;

/// A dialogue as a message.
pub(super) fn context_pb(d: &Dialogue) -> pb::DialogueContext {
    pb::DialogueContext {
        triples: d.triples.iter().map(triple_pb).collect(),
        candidates: d.candidates.clone(),
        turn: d.turn,
    }
}

fn triples(ts: &[pb::Triple], field: &str) -> Result<Vec<Triple>> {
    convert::triples(ts, field).map_err(|s| anyhow!("{}", s.message()))
}

/// An interpretation from its message.
pub(super) fn interpretation(r: pb::InterpretResponse) -> Result<Interpretation> {
    let outcome = match pb::Outcome::try_from(r.outcome) {
        Ok(pb::Outcome::Resolved) => Outcome::Resolved,
        Ok(pb::Outcome::Ambiguous) => Outcome::Ambiguous,
        Ok(pb::Outcome::Nothing) => Outcome::Nothing,
        _ => return Err(anyhow!("the server sent outcome {}", r.outcome)),
    };
    let context = r.context.unwrap_or_default();
    Ok(Interpretation {
        outcome,
        understood: triples(&r.understood, "understood")?,
        candidates: r
            .candidates
            .into_iter()
            .map(|c| Candidate {
                entity: Name::from(c.entity),
                bindings: c
                    .bindings
                    .into_iter()
                    .map(|(v, e)| (v, Name::from(e)))
                    .collect(),
                expression: c.expression.map(|a| answer(a, r.version)),
            })
            .collect(),
        question: r.question,
        indefinite: r.indefinite,
        unread: r
            .unread
            .into_iter()
            .map(|u| Unread {
                word: u.word,
                offset: u.offset as usize,
                unknown: u.unknown,
            })
            .collect(),
        unmatched: r.unmatched,
        closest: r.closest.into_iter().map(Name::from).collect(),
        context: Dialogue {
            triples: triples(&context.triples, "context.triples")?,
            candidates: context.candidates,
            turn: context.turn,
        },
        version: r.version,
        message: r.message,
    })
}
