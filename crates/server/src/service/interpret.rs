//! `kbreg.v1.Interpret`: a description interpreted in the speaker's beliefs (or an overlay of
//! them), and the replies of a clarification dialogue, whose context travels in the request
//! and the answer (the server keeps nothing). With `learn`, and through `Learn`, the speaker's
//! habits learn from what it said (see `learn`).

use super::convert::{answer_pb, reg_request, triple_pb, triples};
use super::error::{self, invalid};
use super::pb::{self, interpret_server::Interpret};
use super::{Call, Core, Shared, handle, handle_write, view};
use kbreg_core::Snapshot;
use kbreg_core::understand::{
    Answer, Description, Dialogue, InterpretRequest, Interpretation, Options, Outcome, Reply,
    UnderstandError,
};
use std::sync::Arc;
use tonic::{Request, Response, Status};

/// The Interpret service.
pub(super) struct Service(pub Shared);

/// The default number of candidates a question names.
const MAX_ALTERNATIVES: usize = 4;

/// An interpretation error: the library's message names the field.
fn understand(e: UnderstandError) -> Status {
    match e {
        UnderstandError::Kb(k) => error::kb(k),
        UnderstandError::Reg(r) => error::at("clarify.reg", error::reg(r)),
        UnderstandError::Invalid(m) => Status::invalid_argument(m),
    }
}

/// The reading options of a request: its language and its clarification options (a REG
/// template, whose context must be empty, and the most alternatives).
fn options(
    language: &str,
    hearer: &str,
    o: Option<&pb::ClarifyOptions>,
    call: &Call,
) -> Result<Options, Status> {
    let reg = o.and_then(|o| o.reg.as_ref());
    if let Some(r) = reg {
        if !r.context.is_empty() {
            return Err(invalid(
                "clarify.reg.context",
                "must be empty: the description is the context",
            ));
        }
        if !r.symbols.is_empty() {
            return Err(invalid(
                "clarify.reg.symbols",
                "must be empty: the description's variables are bound by the interpreter",
            ));
        }
    }
    let clarify = reg_request("", reg, "clarify.reg", call.budget())?;
    let max_alternatives = o
        .and_then(|o| o.max_alternatives)
        .map_or(MAX_ALTERNATIVES, |n| {
            usize::try_from(n).unwrap_or(usize::MAX)
        });
    Ok(Options {
        language: Some(language.trim().to_string()).filter(|l| !l.is_empty()),
        clarify,
        max_alternatives,
        hearer: Some(hearer.trim().to_string()).filter(|h| !h.is_empty()),
    })
}

/// What both calls carry besides their own part: the speaker, the state, how to read.
trait Reading {
    fn agent(&self) -> &str;
    fn overlay(&self) -> Option<&pb::Overlay>;
    fn expected_version(&self) -> Option<u64>;
    fn language(&self) -> &str;
    fn hearer(&self) -> &str;
    fn clarify(&self) -> Option<&pb::ClarifyOptions>;
}

macro_rules! reading {
    ($request:ty) => {
        impl Reading for $request {
            fn agent(&self) -> &str {
                &self.agent
            }
            fn overlay(&self) -> Option<&pb::Overlay> {
                self.overlay.as_ref()
            }
            fn expected_version(&self) -> Option<u64> {
                self.expected_version
            }
            fn language(&self) -> &str {
                &self.language
            }
            fn hearer(&self) -> &str {
                &self.hearer
            }
            fn clarify(&self) -> Option<&pb::ClarifyOptions> {
                self.clarify.as_ref()
            }
        }
    };
}
reading!(pb::InterpretRequest);
reading!(pb::ReplyRequest);

/// The speaker's beliefs a request reads, and how it reads them.
fn prepare(core: &Core, r: &impl Reading, call: &Call) -> Result<(Arc<Snapshot>, Options), Status> {
    let kb = view(
        core,
        r.agent(),
        r.overlay(),
        r.expected_version(),
        "overlay",
    )?;
    Ok((kb, options(r.language(), r.hearer(), r.clarify(), call)?))
}

fn interpret(
    core: &Core,
    r: pb::InterpretRequest,
    call: &Call,
) -> Result<pb::InterpretResponse, Status> {
    use pb::interpret_request::Description as D;
    let description = match &r.description {
        None => {
            return Err(invalid(
                "description",
                "is missing (set `text` or `triples`)",
            ));
        }
        Some(D::Text(t)) if t.trim().is_empty() => return Err(invalid("text", "is empty")),
        Some(D::Text(t)) => Description::Text(t.clone()),
        Some(D::Triples(ts)) => Description::Triples(triples(&ts.triples, "triples")?),
    };
    if r.learn && r.overlay.as_ref().is_some_and(|o| !o.changes.is_empty()) {
        return Err(invalid(
            "learn",
            "cannot go with an overlay: habits are learned from what the speaker said of its \
             own beliefs, not of a hypothetical state",
        ));
    }
    let (kb, options) = prepare(core, &r, call)?;
    let req = InterpretRequest {
        description,
        options,
    };
    let heard = core
        .interpreter
        .interpret(&core.engine, &kb, &req)
        .map_err(understand)?;
    let mut answer = response(&heard);
    if r.learn {
        answer.learned_version =
            super::learn::from_interpretation(core, &r.agent, &kb, &heard, call)?;
    }
    Ok(answer)
}

fn reply(core: &Core, r: pb::ReplyRequest, call: &Call) -> Result<pb::InterpretResponse, Status> {
    use pb::reply_request::Answer as A;
    let answer = match &r.answer {
        None => return Err(invalid("answer", "is missing (set `text` or `entity`)")),
        Some(A::Text(t)) if t.trim().is_empty() => return Err(invalid("text", "is empty")),
        Some(A::Entity(e)) if e.trim().is_empty() => return Err(invalid("entity", "is empty")),
        Some(A::Text(t)) => Answer::Text(t.clone()),
        Some(A::Entity(e)) => Answer::Entity(e.trim().to_string()),
    };
    let Some(context) = &r.context else {
        return Err(invalid(
            "context",
            "is missing (send the context of the last answer)",
        ));
    };
    let context = Dialogue {
        triples: triples(&context.triples, "context.triples")?,
        candidates: context.candidates.clone(),
        turn: context.turn,
    };
    let (kb, options) = prepare(core, &r, call)?;
    let req = Reply {
        context,
        answer,
        options,
    };
    let heard = core
        .interpreter
        .reply(&core.engine, &kb, &req)
        .map_err(understand)?;
    Ok(response(&heard))
}

/// An interpretation, as sent back.
fn response(i: &Interpretation) -> pb::InterpretResponse {
    let outcome = match i.outcome {
        Outcome::Resolved => pb::Outcome::Resolved,
        Outcome::Ambiguous => pb::Outcome::Ambiguous,
        Outcome::Nothing => pb::Outcome::Nothing,
    };
    pb::InterpretResponse {
        version: i.version,
        outcome: outcome.into(),
        candidates: i
            .candidates
            .iter()
            .map(|c| pb::Candidate {
                entity: c.entity.to_string(),
                bindings: c
                    .bindings
                    .iter()
                    .map(|(v, e)| (v.clone(), e.to_string()))
                    .collect(),
                expression: c.expression.as_ref().map(answer_pb),
            })
            .collect(),
        question: i.question.clone(),
        understood: i.understood.iter().map(triple_pb).collect(),
        indefinite: i.indefinite,
        unread: i
            .unread
            .iter()
            .map(|u| pb::UnreadWord {
                word: u.word.clone(),
                offset: u32::try_from(u.offset).unwrap_or(u32::MAX),
                unknown: u.unknown,
            })
            .collect(),
        unmatched: i.unmatched.clone(),
        closest: i.closest.iter().map(ToString::to_string).collect(),
        context: Some(pb::DialogueContext {
            triples: i.context.triples.iter().map(triple_pb).collect(),
            candidates: i.context.candidates.clone(),
            turn: i.context.turn,
        }),
        message: i.message.clone(),
        learned_version: None,
    }
}

#[tonic::async_trait]
impl Interpret for Service {
    async fn interpret(
        &self,
        request: Request<pb::InterpretRequest>,
    ) -> Result<Response<pb::InterpretResponse>, Status> {
        if request.get_ref().learn {
            // learning writes the speaker's habits
            crate::auth::grpc::require_role(&request, crate::auth::Role::Write)?;
            return handle_write(&self.0, request, interpret).await;
        }
        handle(&self.0, request, interpret).await
    }

    async fn learn(
        &self,
        request: Request<pb::LearnRequest>,
    ) -> Result<Response<pb::LearnResponse>, Status> {
        handle_write(&self.0, request, super::learn::learn).await
    }

    async fn reply(
        &self,
        request: Request<pb::ReplyRequest>,
    ) -> Result<Response<pb::InterpretResponse>, Status> {
        handle(&self.0, request, reply).await
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clarification_options_keep_their_context_to_the_interpreter() {
        let o = pb::ClarifyOptions {
            reg: Some(pb::RegOptions {
                context: vec![pb::Triple {
                    subject: "?0".into(),
                    predicate: "isIn".into(),
                    object: None,
                }],
                ..Default::default()
            }),
            max_alternatives: Some(2),
        };
        let call = Call::new(std::time::Duration::from_secs(1), 1000);
        let e = options("", "", Some(&o), &call).unwrap_err();
        assert_eq!(
            e.message(),
            "clarify.reg.context: must be empty: the description is the context"
        );
        let o = options(" en ", " human_0 ", None, &call).unwrap();
        assert_eq!(o.max_alternatives, MAX_ALTERNATIVES);
        assert_eq!(o.language.as_deref(), Some("en"));
        assert_eq!(o.hearer.as_deref(), Some("human_0"));
    }
}
