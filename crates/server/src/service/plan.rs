//! `ReferPlan` and `ReferStream`: a plan's worth of REG per call — many hypothetical states,
//! each with its targets. Every state of a request is read on the same snapshot of the agent;
//! the states are spread over the machine's cores (each state's overlay is built, its REG
//! index derived once from the agent's, and its targets searched on one thread).

use super::call::Deadline;
use super::error;
use super::pb;
use super::reg::{batch_answers, batch_requests};
use super::{Call, Core, Shared, run, snapshot, with_overlay};
use crate::auth::grpc::{authorize_message, grant};
use futures_util::{FutureExt as _, StreamExt as _};
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;
use tonic::{Request, Response, Status, Streaming};

/// The answers of a `ReferStream`, one message per request message.
pub(crate) type ResponseStream =
    Pin<Box<dyn futures_core::Stream<Item = Result<pb::ReferPlanResponse, Status>> + Send>>;

/// States a thread takes on before another thread is worth starting (a thread costs some
/// tens of µs; a state of one target on the apartment, some µs).
const STATES_PER_THREAD: usize = 16;

/// The answers to a plan request: one entry per state, in order.
pub(crate) fn plan(
    core: &Core,
    r: pb::ReferPlanRequest,
    call: &Call,
) -> Result<pb::ReferPlanResponse, Status> {
    let base = snapshot(core, &r.agent, r.expected_version)?;
    // the answers' bytes so far: the states stop at the message limit, not after all the work
    let sent = AtomicUsize::new(0);
    let states = spread(&r.states, |i, state| {
        if call.cancel.is_cancelled() {
            // the call is over (deadline, client gone, shutdown): `run` answers for it
            return Err(Status::cancelled("the call was stopped"));
        }
        let field = format!("states[{i}]");
        let kb = with_overlay(
            Arc::clone(&base),
            state.overlay.as_ref(),
            &format!("{field}.overlay"),
        )?;
        let targets = format!("{field}.targets");
        let mut reqs = batch_requests(&kb, &state.targets, r.defaults.as_ref(), &targets, call)?;
        for req in &mut reqs {
            req.brief = r.brief;
        }
        batch_answers(core, &kb, &reqs, &targets, &sent)
    })?;
    Ok(pb::ReferPlanResponse {
        version: base.version(),
        states,
    })
}

/// `work` on every item, spread over the machine's cores; the answers in item order, or the
/// error of the first failing item, whatever the threads' timing: items are taken in order,
/// so every item before a failing one has been taken on (and finishes) when it fails; after
/// a failure no thread takes a new item, and answers past the first failure are dropped.
fn spread<T: Sync, A: Send>(
    items: &[T],
    work: impl Fn(usize, &T) -> Result<A, Status> + Sync,
) -> Result<Vec<A>, Status> {
    let threads = cores().min(items.len().div_ceil(STATES_PER_THREAD)).max(1);
    if threads == 1 {
        return items.iter().enumerate().map(|(i, t)| work(i, t)).collect();
    }
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let worker = || {
        let mut done = Vec::new();
        while !failed.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(item) = items.get(i) else { break };
            let answer = work(i, item);
            if answer.is_err() {
                failed.store(true, Ordering::Relaxed);
            }
            done.push((i, answer));
        }
        done
    };
    let mut done: Vec<(usize, Result<A, Status>)> = std::thread::scope(|scope| {
        let others: Vec<_> = (1..threads).map(|_| scope.spawn(worker)).collect();
        let mut done = worker();
        for other in others {
            match other.join() {
                Ok(theirs) => done.extend(theirs),
                // a panic in `work`: raised again here, where `run` reports it
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        done
    });
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, answer)| answer).collect()
}

/// The cores this process may use.
fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, usize::from))
}

/// A `ReferStream`: each request message is answered as a `ReferPlan` call whose deadline is
/// what remains of the stream's (the client's deadline bounds the whole stream; the server's
/// call limit bounds each message). As many messages as the machine has cores are worked on
/// at once, their answers sent in order. The first error ends the stream, naming the message
/// (`requests[4]: …`).
pub(crate) fn stream(
    core: &Shared,
    request: Request<Streaming<pb::ReferPlanRequest>>,
) -> Result<Response<ResponseStream>, Status> {
    let ends = Deadline::requested(&request).map(|t| Instant::now() + t);
    let grant = grant(&request);
    Ok(Response::new(answers(
        core,
        request.into_inner(),
        grant,
        ends,
    )))
}

/// The answers of a stream of plan requests, whatever carries it (gRPC, or the HTTP
/// listener's newline-delimited JSON): each message checked against `grant`, answered with
/// what remains until `ends`, in order; the first error (a message that could not be read
/// included) ends the stream, naming the message.
pub(crate) fn answers(
    core: &Shared,
    messages: impl futures_core::Stream<Item = Result<pb::ReferPlanRequest, Status>> + Send + 'static,
    grant: Option<Arc<crate::auth::Grant>>,
    ends: Option<Instant>,
) -> ResponseStream {
    let core = Arc::clone(core);
    let answers = messages
        .enumerate()
        .map(move |(i, message)| {
            let (core, grant) = (Arc::clone(&core), grant.clone());
            async move {
                let message = message?;
                authorize_message(grant.as_deref(), &message)?;
                let remaining = ends.map(|at| at.saturating_duration_since(Instant::now()));
                let call = core.call(remaining);
                let shared = Arc::clone(&core);
                run(&core, call, move |call| plan(&shared, message, call)).await
            }
            .map(move |answer| answer.map_err(|s| error::at(&format!("requests[{i}]"), s)))
        })
        .buffered(cores())
        // the first error is sent, then the stream ends
        .scan(false, |ended, answer| {
            let send = !*ended;
            *ended |= answer.is_err();
            std::future::ready(send.then_some(answer))
        });
    Box::pin(answers)
}
