//! `kbreg.v1.BeliefDiff`: the facts one agent holds and another does not.

use super::convert::{entity_pb, value_pb};
use super::error;
use super::pb::{self, belief_diff_server::BeliefDiff};
use super::{Call, Core, Shared, handle, view};
use kbreg_core::Snapshot;
use kbreg_core::kb::diff::{Fact, diff};
use prost::Message;
use tonic::{Request, Response, Status};

/// The BeliefDiff service.
pub(super) struct Service(pub Shared);

fn triple(kb: &Snapshot, f: &Fact) -> pb::Triple {
    match *f {
        Fact::Relation(s, p, o) => pb::Triple {
            subject: kb.name(s).to_string(),
            predicate: kb.name(p).to_string(),
            object: Some(value_pb(kb, o)),
        },
        Fact::Type(i, c) => pb::Triple {
            subject: kb.name(i).to_string(),
            predicate: "isA".to_string(),
            object: entity_pb(&kb.name(c)),
        },
    }
}

/// Facts sort by subject, predicate and object text.
fn sort_key(t: &pb::Triple) -> (String, String, String) {
    let object = match t.object.as_ref().and_then(|o| o.kind.as_ref()) {
        Some(pb::value::Kind::Entity(e)) => e.clone(),
        Some(pb::value::Kind::Literal(l)) => l.value.clone(),
        None => String::new(),
    };
    (t.subject.clone(), t.predicate.clone(), object)
}

fn compare(core: &Core, r: pb::DiffRequest, call: &Call) -> Result<pb::DiffResponse, Status> {
    let a = view(
        core,
        &r.first,
        r.first_overlay.as_ref(),
        None,
        "first_overlay",
    )
    .map_err(|e| error::at("first", e))?;
    let b = view(
        core,
        &r.second,
        r.second_overlay.as_ref(),
        None,
        "second_overlay",
    )
    .map_err(|e| error::at("second", e))?;
    let entity = match r.entity.trim() {
        "" => None,
        name => Some(a.require(name).or_else(|_| b.require(name)).map_err(|_| {
            Status::not_found(format!(
                "entity: neither `{}` nor `{}` knows `{name}`",
                r.first, r.second
            ))
        })?),
    };
    // the answer is built only as far as it can be sent
    let max = core.config.max_message_bytes;
    let (mut first, mut second, mut bytes) = (Vec::new(), Vec::new(), 0usize);
    for (i, signed) in diff(&a, &b, entity).into_iter().enumerate() {
        if i % 4096 == 0 && call.cancel.is_cancelled() {
            return Err(Status::cancelled("the diff was stopped"));
        }
        let (side, kb) = if signed.only_in_first {
            (&mut first, &a)
        } else {
            (&mut second, &b)
        };
        let t = triple(kb, &signed.fact);
        bytes = bytes.saturating_add(t.encoded_len() + 4);
        if bytes > max {
            return Err(Status::resource_exhausted(format!(
                "the difference is larger than the message limit ({max} bytes): name an \
                 `entity`, or compare smaller states"
            )));
        }
        side.push(t);
    }
    first.sort_by_key(sort_key);
    second.sort_by_key(sort_key);
    Ok(pb::DiffResponse {
        first_version: a.version(),
        second_version: b.version(),
        only_in_first: first,
        only_in_second: second,
    })
}

#[tonic::async_trait]
impl BeliefDiff for Service {
    async fn diff(
        &self,
        request: Request<pb::DiffRequest>,
    ) -> Result<Response<pb::DiffResponse>, Status> {
        handle(&self.0, request, compare).await
    }
}
