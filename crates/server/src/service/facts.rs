//! `kbreg.v1.Facts`: atomic updates (with an optional expected version) and descriptions.

use super::convert::{self, value_pb};
use super::error;
use super::pb::{self, facts_server::Facts};
use super::{Call, Core, Shared, handle, handle_write, view};
use kbreg_core::Snapshot;
use kbreg_core::kb::describe::{RelationLine, describe as describe_entity, why_relation, why_type};
use tonic::{Request, Response, Status};

/// The Facts service.
pub(super) struct Service(pub Shared);

fn update(core: &Core, r: pb::UpdateRequest, call: &Call) -> Result<pb::UpdateResponse, Status> {
    let agent = core.world.agent(&r.agent).map_err(error::kb)?;
    let changes = convert::changes(&r.changes, "changes")?;
    let version = agent
        .apply_with(&changes, &call.write_options(r.expected_version))
        .map_err(|e| error::batch(e, "changes"))?;
    tracing::debug!(agent = %r.agent, version, changes = changes.len(), "update");
    Ok(pb::UpdateResponse { version })
}

fn relation(kb: &Snapshot, r: &RelationLine) -> pb::RelationFact {
    pb::RelationFact {
        subject: kb.name(r.s).to_string(),
        predicate: kb.name(r.p).to_string(),
        object: Some(value_pb(kb, r.o)),
        asserted: r.asserted,
        direct: r.direct,
        why: why_relation(kb, r),
    }
}

fn describe(core: &Core, r: pb::DescribeRequest, _: &Call) -> Result<pb::DescribeResponse, Status> {
    let kb = view(
        core,
        &r.agent,
        r.overlay.as_ref(),
        r.expected_version,
        "overlay",
    )?;
    let id = kb
        .require(r.entity.trim())
        .map_err(|e| error::at("entity", error::kb(e)))?;
    let d = describe_entity(&kb, id);
    Ok(pb::DescribeResponse {
        version: kb.version(),
        entity: kb.name(id).to_string(),
        types: d
            .types
            .iter()
            .map(|t| pb::TypeFact {
                class_name: kb.name(t.class).to_string(),
                asserted: t.asserted,
                why: why_type(&kb, id, t),
            })
            .collect(),
        outgoing: d.outgoing.iter().map(|r| relation(&kb, r)).collect(),
        incoming: d.incoming.iter().map(|r| relation(&kb, r)).collect(),
        labels: d
            .labels
            .iter()
            .map(|l| pb::Label {
                text: l.text.to_string(),
                language: l.lang.to_string(),
            })
            .collect(),
    })
}

#[tonic::async_trait]
impl Facts for Service {
    async fn update(
        &self,
        request: Request<pb::UpdateRequest>,
    ) -> Result<Response<pb::UpdateResponse>, Status> {
        handle_write(&self.0, request, update).await
    }

    async fn describe(
        &self,
        request: Request<pb::DescribeRequest>,
    ) -> Result<Response<pb::DescribeResponse>, Status> {
        handle(&self.0, request, describe).await
    }
}
