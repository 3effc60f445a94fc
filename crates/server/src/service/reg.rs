//! `kbreg.v1.Reg`: refer, refer-batch, rank and next (through expiring cursors), on an agent
//! or an overlay, each search bounded by the call's deadline; the plan calls are in `plan`.

use super::convert::{answer_pb, reg_request};
use super::error::{self, invalid};
use super::pb::{self, reg_server::Reg};
use super::{Call, Core, Shared, handle, handle_small_first, plan, view};
use kbreg_core::Snapshot;
use kbreg_core::reg::{BatchError, RegRequest};
use prost::Message;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use tonic::{Request, Response, Status};

/// The Reg service.
pub(super) struct Service(pub Shared);

/// A request for `target` sent as `field`, with its options sent as `options_field`; the
/// target must be known to the hearer.
fn request(
    kb: &Snapshot,
    target: &str,
    field: &str,
    options: Option<&pb::RegOptions>,
    options_field: &str,
    call: &Call,
) -> Result<RegRequest, Status> {
    let target = target.trim();
    if target.is_empty() {
        return Err(invalid(field, "is empty"));
    }
    kb.require(target)
        .map_err(|e| error::at(field, error::kb(e)))?;
    reg_request(target, options, options_field, call.budget())
}

/// The error of a batch, attributed to the request that caused it (`targets[3]: …`).
fn locate(e: BatchError, field: &str) -> Status {
    error::at(&format!("{field}[{}]", e.index), error::reg(e.error))
}

/// Overlay changes a `Refer` may carry and still be tried on the receiving worker: building
/// the overlay is part of the work.
const SMALL_OVERLAY: usize = 64;

/// A `Refer` tried on the receiving worker first: one that keeps no cursor (a cursor's search
/// goes on with the budget it started with) and carries a small overlay.
fn small_refer(r: &pb::ReferRequest) -> bool {
    !r.keep_cursor
        && r.overlay
            .as_ref()
            .is_none_or(|o| o.changes.len() <= SMALL_OVERLAY)
}

/// True when the search stopped at its node budget.
fn out_of_nodes(r: &pb::ReferResponse) -> bool {
    r.answer.as_ref().is_some_and(|a| a.budget_exhausted)
}

fn refer(core: &Core, r: pb::ReferRequest, call: &Call) -> Result<pb::ReferResponse, Status> {
    let kb = view(
        core,
        &r.agent,
        r.overlay.as_ref(),
        r.expected_version,
        "overlay",
    )?;
    let req = request(
        &kb,
        &r.target,
        "target",
        r.options.as_ref(),
        "options",
        call,
    )?;
    // a cursor gives the next-best expressions, which are the optimal style's; without one,
    // the engine answers in the request's style
    let (answer, cursor, cursor_ttl_ms) = if r.keep_cursor {
        let mut search = core
            .engine
            .cursor(Arc::clone(&kb), &req)
            .map_err(|e| error::at("options", error::reg(e)))?;
        let answer = answer_pb(&search.next_answer());
        let ttl = millis(core.cursors.ttl());
        (answer, core.cursors.open(search, kb.version())?, ttl)
    } else {
        let answer = core
            .engine
            .refer(&kb, &req)
            .map_err(|e| error::at("options", error::reg(e)))?;
        (answer_pb(&answer), String::new(), 0)
    };
    Ok(pb::ReferResponse {
        version: kb.version(),
        answer: Some(answer),
        cursor,
        cursor_ttl_ms,
    })
}

/// The requests of a batch's `targets` (sent under `field`), each with its own options or
/// the batch's `defaults`.
pub(super) fn batch_requests(
    kb: &Snapshot,
    targets: &[pb::BatchTarget],
    defaults: Option<&pb::RegOptions>,
    field: &str,
    call: &Call,
) -> Result<Vec<RegRequest>, Status> {
    targets
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let at = format!("{field}[{i}]");
            let (options, options_field) = match &t.options {
                Some(o) => (Some(o), format!("{at}.options")),
                None => (defaults, "defaults".to_string()),
            };
            request(
                kb,
                &t.target,
                &format!("{at}.target"),
                options,
                &options_field,
                call,
            )
        })
        .collect()
}

/// The answers to a batch's requests on `kb` (errors attributed under `field`), with their
/// summed cost and whether all succeeded.
pub(super) fn batch_answers(
    core: &Core,
    kb: &Arc<Snapshot>,
    reqs: &[RegRequest],
    field: &str,
    sent: &AtomicUsize,
) -> Result<pb::StateAnswers, Status> {
    let (answers, total_cost) = core.engine.batch(kb, reqs).map_err(|e| locate(e, field))?;
    let max = core.config.max_message_bytes;
    let mut encoded = Vec::with_capacity(answers.len());
    for a in &answers {
        let answer = answer_pb(a);
        // each answer's bytes, with its field's tag and length
        let bytes = answer.encoded_len() + 8;
        if sent.fetch_add(bytes, Ordering::Relaxed) + bytes > max {
            return Err(Status::resource_exhausted(format!(
                "{field}: the answers reach the server's message limit of {max} bytes here; \
                 ask for fewer targets or states per call, or `brief` answers (a \
                 ReferStream sends one message per state)"
            )));
        }
        encoded.push(answer);
    }
    Ok(pb::StateAnswers {
        all_succeeded: answers.iter().all(|a| a.success),
        answers: encoded,
        total_cost,
    })
}

fn batch(
    core: &Core,
    r: pb::ReferBatchRequest,
    call: &Call,
) -> Result<pb::ReferBatchResponse, Status> {
    let kb = view(
        core,
        &r.agent,
        r.overlay.as_ref(),
        r.expected_version,
        "overlay",
    )?;
    let reqs = batch_requests(&kb, &r.targets, r.defaults.as_ref(), "targets", call)?;
    let state = batch_answers(core, &kb, &reqs, "targets", &AtomicUsize::new(0))?;
    Ok(pb::ReferBatchResponse {
        version: kb.version(),
        answers: state.answers,
        total_cost: state.total_cost,
        all_succeeded: state.all_succeeded,
    })
}

fn rank(core: &Core, r: pb::RankRequest, call: &Call) -> Result<pb::RankResponse, Status> {
    let kb = view(
        core,
        &r.agent,
        r.overlay.as_ref(),
        r.expected_version,
        "overlay",
    )?;
    let reqs = r
        .candidates
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let field = format!("candidates[{i}]");
            request(&kb, c, &field, r.options.as_ref(), "options", call)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let answers = core
        .engine
        .rank(&kb, &reqs)
        .map_err(|e| locate(e, "candidates"))?;
    Ok(pb::RankResponse {
        version: kb.version(),
        answers: answers.iter().map(answer_pb).collect(),
    })
}

fn next(core: &Core, r: pb::NextRequest, call: &Call) -> Result<pb::ReferResponse, Status> {
    if r.cursor.trim().is_empty() {
        return Err(invalid("cursor", "is empty"));
    }
    let (search, version) = core.cursors.resume(r.cursor.trim())?;
    let mut search = search.lock().map_err(|_| {
        Status::failed_precondition(
            "cursor: an earlier call on this cursor failed; send the Refer again",
        )
    })?;
    let max_nodes = r.max_nodes.map(|n| {
        search
            .nodes_expanded()
            .saturating_add(usize::try_from(n).unwrap_or(usize::MAX))
    });
    let mut budget = call.budget();
    budget.max_nodes = max_nodes;
    search.set_budget(budget);
    let answer = answer_pb(&search.next_answer());
    Ok(pb::ReferResponse {
        version,
        answer: Some(answer),
        cursor: r.cursor,
        cursor_ttl_ms: millis(core.cursors.ttl()),
    })
}

#[tonic::async_trait]
impl Reg for Service {
    async fn refer(
        &self,
        request: Request<pb::ReferRequest>,
    ) -> Result<Response<pb::ReferResponse>, Status> {
        handle_small_first(&self.0, request, small_refer, out_of_nodes, refer).await
    }

    async fn refer_batch(
        &self,
        request: Request<pb::ReferBatchRequest>,
    ) -> Result<Response<pb::ReferBatchResponse>, Status> {
        handle(&self.0, request, batch).await
    }

    async fn refer_plan(
        &self,
        request: Request<pb::ReferPlanRequest>,
    ) -> Result<Response<pb::ReferPlanResponse>, Status> {
        handle(&self.0, request, plan::plan).await
    }

    type ReferStreamStream = plan::ResponseStream;

    async fn refer_stream(
        &self,
        request: Request<tonic::Streaming<pb::ReferPlanRequest>>,
    ) -> Result<Response<Self::ReferStreamStream>, Status> {
        plan::stream(&self.0, request)
    }

    async fn rank(
        &self,
        request: Request<pb::RankRequest>,
    ) -> Result<Response<pb::RankResponse>, Status> {
        handle(&self.0, request, rank).await
    }

    async fn next(
        &self,
        request: Request<pb::NextRequest>,
    ) -> Result<Response<pb::ReferResponse>, Status> {
        handle(&self.0, request, next).await
    }
}

/// A duration in whole milliseconds, saturating (a TTL of 584 million years is "forever").
fn millis(d: std::time::Duration) -> u64 {
    u64::try_from(d.as_millis()).unwrap_or(u64::MAX)
}
