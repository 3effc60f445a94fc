//! A call as the adapters run it: its deadline, the flag that stops its work, the blocking-pool
//! hop, and the calls in flight (so that shutdown can stop them).

use super::admission::{Admission, Lane, LaneLimits, Refused};
use crate::net::Arrival;
use kbreg_core::reg::Budget;
use kbreg_core::{Cancel, WriteOptions};
use std::collections::HashMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};
use tonic::Request;

/// The least time a write leaves between its commit and its client's deadline.
pub(super) const COMMIT_MARGIN: Duration = Duration::from_millis(25);

/// When a call must be answered: its client's `grpc-timeout`, or the server's limit.
#[derive(Debug, Clone, Copy)]
pub struct Deadline {
    /// A write commits only before this (the timeout less a fifth of it, and at least
    /// `COMMIT_MARGIN`, 25 ms): the acknowledgement must reach the client before its own timer
    /// fires, or it would see a failure for a write that was applied. A write with a shorter
    /// deadline than the margin never commits.
    pub commit: Instant,
    /// The search stops here (80% of the timeout), leaving time to send the partial answer.
    pub search: Instant,
    /// The call gives up with DEADLINE_EXCEEDED here (90%), before the client does.
    pub reply: Instant,
    /// The timeout.
    pub timeout: Duration,
}

impl Deadline {
    /// The deadline of a call that starts now and may last `timeout`.
    pub fn after(timeout: Duration) -> Deadline {
        let now = Instant::now();
        let margin = timeout.mul_f64(0.2).max(COMMIT_MARGIN);
        Deadline {
            commit: now + timeout.saturating_sub(margin),
            search: now + timeout.mul_f64(0.8),
            reply: now + timeout.mul_f64(0.9),
            timeout,
        }
    }

    /// What remains of the timeout a gRPC client set, if any: counted from the request's
    /// [`Arrival`], so that the call's reply point comes before tonic answers the client
    /// CANCELLED ("Timeout expired") on its own timer.
    pub fn requested<T>(req: &Request<T>) -> Option<Duration> {
        let text = req.metadata().get("grpc-timeout")?.to_str().ok()?;
        let timeout = parse_timeout(text)?;
        let waited = req
            .extensions()
            .get::<Arrival>()
            .map_or(Duration::ZERO, |a| a.0.elapsed());
        Some(timeout.saturating_sub(waited))
    }
}

/// What a call's work knows of the call: when it must be done, and the flag that stops it
/// (set at the deadline, when the client goes away, or at shutdown). For a write the flag is
/// also its commit point: a write is either applied and acknowledged, or not applied.
#[derive(Debug, Clone)]
pub struct Call {
    /// The deadline.
    pub deadline: Deadline,
    /// The flag that stops the work.
    pub cancel: Cancel,
    reg_max_nodes: usize,
    lane: Lane,
}

impl Call {
    /// The same call as a write: it gives up as soon as it could no longer commit
    /// ([`Deadline::commit`]), so that its client hears the server's DEADLINE_EXCEEDED rather
    /// than its own timer, which would leave the outcome in doubt.
    pub fn as_write(mut self) -> Call {
        self.deadline.reply = self.deadline.reply.min(self.deadline.commit);
        self.lane = Lane::Write;
        self
    }

    /// A call that starts now and may last `timeout`, its REG searches limited to
    /// `reg_max_nodes` nodes.
    pub fn new(timeout: Duration, reg_max_nodes: usize) -> Call {
        let deadline = Deadline::after(timeout);
        Call {
            deadline,
            cancel: Cancel::with_commit_deadline(deadline.commit),
            reg_max_nodes,
            lane: Lane::Read,
        }
    }

    /// The same call with its REG searches limited to at most `max_nodes` nodes.
    pub fn with_reg_nodes_at_most(&self, max_nodes: usize) -> Call {
        let mut call = self.clone();
        call.reg_max_nodes = call.reg_max_nodes.min(max_nodes);
        call
    }

    /// The budget of a REG search of this call: its deadline, its flag, the server's node limit.
    pub fn budget(&self) -> Budget {
        Budget {
            max_nodes: Some(self.reg_max_nodes),
            deadline: Some(self.deadline.search),
            cancel: Some(self.cancel.clone()),
        }
    }

    /// The options of a write of this call, expecting `expected_version` if given.
    pub fn write_options(&self, expected_version: Option<u64>) -> WriteOptions {
        WriteOptions {
            expected_version,
            cancel: Some(self.cancel.clone()),
        }
    }
}

/// Parses a `grpc-timeout` value: at most 8 digits and a unit (`H M S m u n`).
pub(super) fn parse_timeout(text: &str) -> Option<Duration> {
    let unit = text.chars().last()?;
    let digits = &text[..text.len() - unit.len_utf8()];
    if digits.is_empty() || digits.len() > 8 {
        return None;
    }
    let n: u64 = digits.parse().ok()?;
    Some(match unit {
        'H' => Duration::from_secs(n * 3600),
        'M' => Duration::from_secs(n * 60),
        'S' => Duration::from_secs(n),
        'm' => Duration::from_millis(n),
        'u' => Duration::from_micros(n),
        'n' => Duration::from_nanos(n),
        _ => return None,
    })
}

/// Why a call's work gave no result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stopped {
    /// Its deadline passed before it committed (it was cancelled; nothing applied).
    Deadline(Duration),
    /// The server is shutting down.
    ShuttingDown,
    /// Its lane was full (see `admission`): it never started.
    Busy(LaneLimits),
    /// It panicked (`"panicked"`) or its task was lost: a bug, logged.
    Crashed(&'static str),
}

/// Runs a call's work on the blocking pool (the library is synchronous and CPU-bound), once
/// its lane admits it (at once, or in order until its deadline; a full lane refuses it at
/// once: [`Stopped::Busy`]), and decides its outcome once:
/// - at the deadline's reply point the call's flag is cancelled; if that comes before the
///   work's commit point, the call stops with [`Stopped::Deadline`] and the work stops too,
///   applying nothing; if the work had committed, the call waits for it and returns its result;
/// - if the caller goes away (this future is dropped: the client cancelled or disconnected),
///   the flag is cancelled the same way;
/// - at shutdown every call in flight is cancelled ([`Inflight::cancel_all`]);
/// - a panic is caught and reported as [`Stopped::Crashed`].
pub(super) async fn run<T: Send + 'static>(
    inflight: &Inflight,
    admission: &Admission,
    call: Call,
    work: impl FnOnce(&Call) -> T + Send + 'static,
) -> Result<T, Stopped> {
    let Some(registered) = inflight.register(&call.cancel) else {
        return Err(Stopped::ShuttingDown);
    };
    let turn = match admission.admit(call.lane, call.deadline.reply).await {
        Ok(turn) => turn,
        Err(Refused::Busy(limits)) => return Err(Stopped::Busy(limits)),
        Err(Refused::Deadline) => {
            call.cancel.cancel();
            return Err(Stopped::Deadline(call.deadline.timeout));
        }
    };
    let cancel_on_drop = CancelOnDrop::new(call.cancel.clone());
    let (cancel, deadline) = (call.cancel.clone(), call.deadline);
    // the turn goes with the work: a call given up at its deadline keeps its slot until its
    // work has stopped
    let mut task = tokio::task::spawn_blocking(move || {
        let _turn = turn;
        work(&call)
    });
    let joined = tokio::select! {
        joined = &mut task => joined,
        () = tokio::time::sleep_until(deadline.reply.into()) => {
            if cancel.cancel() {
                drop(registered);
                cancel_on_drop.disarm();
                return Err(Stopped::Deadline(deadline.timeout));
            }
            // the work committed first: its result is the call's
            task.await
        }
    };
    drop(registered);
    cancel_on_drop.disarm();
    joined.map_err(|e| {
        let what = if e.is_panic() {
            "panicked"
        } else {
            "was cancelled"
        };
        tracing::error!("a request {what}: {e}");
        Stopped::Crashed(what)
    })
}

/// The flags of the calls running now.
#[derive(Debug, Default)]
pub(super) struct Inflight {
    calls: Mutex<HashMap<u64, Cancel>>,
    next: AtomicU64,
    closed: AtomicBool,
}

impl Inflight {
    /// Registers a call's flag until the returned guard drops; `None` once shut down.
    pub(super) fn register(&self, cancel: &Cancel) -> Option<Registered<'_>> {
        let id = self.next.fetch_add(1, Ordering::Relaxed);
        let mut calls = kbreg_core::sync::lock(&self.calls);
        if self.closed.load(Ordering::Acquire) {
            return None;
        }
        calls.insert(id, cancel.clone());
        Some(Registered { inflight: self, id })
    }

    /// True once [`Inflight::cancel_all`] has run: no call may start.
    pub(super) fn is_closed(&self) -> bool {
        self.closed.load(Ordering::Acquire)
    }

    /// Cancels every call in flight and refuses new ones.
    pub(super) fn cancel_all(&self) {
        let calls = {
            let mut calls = kbreg_core::sync::lock(&self.calls);
            self.closed.store(true, Ordering::Release);
            std::mem::take(&mut *calls)
        };
        for cancel in calls.values() {
            cancel.cancel();
        }
    }
}

/// A registered call; unregisters on drop.
pub(super) struct Registered<'a> {
    inflight: &'a Inflight,
    id: u64,
}

impl Drop for Registered<'_> {
    fn drop(&mut self) {
        kbreg_core::sync::lock(&self.inflight.calls).remove(&self.id);
    }
}

/// Cancels a call's flag when dropped before [`CancelOnDrop::disarm`]: a handler future is
/// dropped when its client cancels or disconnects, and its blocking work must stop then.
pub(super) struct CancelOnDrop(Option<Cancel>);

impl CancelOnDrop {
    /// A guard over `cancel`.
    pub(super) fn new(cancel: Cancel) -> CancelOnDrop {
        CancelOnDrop(Some(cancel))
    }

    /// The call ended normally: nothing to cancel.
    pub(super) fn disarm(mut self) {
        self.0 = None;
    }
}

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        if let Some(cancel) = self.0.take() {
            cancel.cancel();
        }
    }
}
