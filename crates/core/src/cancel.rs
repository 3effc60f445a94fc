//! Stopping work in progress from outside, and deciding a write's outcome once.
//!
//! A [`Cancel`] is a flag the caller sets, checked by the SPARQL evaluator between solutions
//! and by the REG search between nodes. For a write it is also the *commit point*: the write
//! path calls [`Cancel::try_commit`] after validating and building the next version and before
//! publishing it, and the caller's [`Cancel::cancel`] and that commit race on one atomic state.
//! Exactly one wins: either the write is published and `cancel` reports it came too late (the
//! caller must then report success), or the write is abandoned, nothing is applied, and the
//! caller may report the deadline or the cancellation. A write reported as failed never
//! happens; an acknowledged one did.
//!
//! The core has no clock thread and no runtime: adapters call `cancel` when the client's
//! deadline passes, when the client goes away, or at shutdown.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::time::Instant;

const LIVE: u8 = 0;
const CANCELLED: u8 = 1;
const COMMITTED: u8 = 2;
/// Cancelled by [`Cancel::try_commit`] itself, past the commit deadline.
const LATE: u8 = 3;

/// A shared cancellation flag and commit decision; clones share it.
#[derive(Clone, Default)]
pub struct Cancel(Arc<Inner>);

#[derive(Default)]
struct Inner {
    state: AtomicU8,
    /// The same flag in the form spareval checks.
    token: spareval::CancellationToken,
    /// No write commits after this instant (the caller needs the rest to deliver its answer).
    commit_by: Option<Instant>,
}

impl Cancel {
    /// A flag not yet set.
    pub fn new() -> Cancel {
        Cancel::default()
    }

    /// A flag not yet set, whose writes may commit only until `commit_by`: past it,
    /// [`Cancel::try_commit`] cancels instead. An adapter sets it some time before the
    /// client's deadline, so that an acknowledgement reaches the client before the client
    /// gives up on its own.
    pub fn with_commit_deadline(commit_by: Instant) -> Cancel {
        Cancel(Arc::new(Inner {
            commit_by: Some(commit_by),
            ..Inner::default()
        }))
    }

    /// Stops the work: every holder sees [`Cancel::is_cancelled`] at its next check. Returns
    /// false when a write had already committed: then it is applied, and must be reported so.
    pub fn cancel(&self) -> bool {
        let won = self
            .0
            .state
            .compare_exchange(LIVE, CANCELLED, Ordering::AcqRel, Ordering::Acquire)
            .map_or_else(|now| now == CANCELLED, |_| true);
        if won {
            self.0.token.cancel();
        }
        won
    }

    /// True once [`Cancel::cancel`] won (or a commit came past its deadline).
    pub fn is_cancelled(&self) -> bool {
        matches!(self.0.state.load(Ordering::Acquire), CANCELLED | LATE)
    }

    /// True when a write was abandoned because it reached its commit point past the commit
    /// deadline (see [`Cancel::with_commit_deadline`]).
    pub fn missed_commit_deadline(&self) -> bool {
        self.0.state.load(Ordering::Acquire) == LATE
    }

    /// The commit point of a write: true when the write may be published (nothing cancelled
    /// it, and from now on nothing can), false when it was cancelled and must be abandoned.
    pub fn try_commit(&self) -> bool {
        if self.0.commit_by.is_some_and(|by| Instant::now() > by) {
            let late =
                self.0
                    .state
                    .compare_exchange(LIVE, LATE, Ordering::AcqRel, Ordering::Acquire);
            if late.is_ok() {
                self.0.token.cancel();
            }
            return late.is_err_and(|now| now == COMMITTED);
        }
        self.0
            .state
            .compare_exchange(LIVE, COMMITTED, Ordering::AcqRel, Ordering::Acquire)
            .map_or_else(|now| now == COMMITTED, |_| true)
    }

    /// The same flag as spareval's token.
    pub(crate) fn token(&self) -> spareval::CancellationToken {
        self.0.token.clone()
    }
}

impl std::fmt::Debug for Cancel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let state = match self.0.state.load(Ordering::Acquire) {
            LIVE => "live",
            CANCELLED => "cancelled",
            LATE => "late",
            _ => "committed",
        };
        f.debug_tuple("Cancel").field(&state).finish()
    }
}

impl PartialEq for Cancel {
    /// Flags compare by state, not identity (a request's equality ignores who may cancel it).
    fn eq(&self, other: &Cancel) -> bool {
        self.0.state.load(Ordering::Acquire) == other.0.state.load(Ordering::Acquire)
    }
}

#[cfg(test)]
mod tests {
    use super::Cancel;
    use std::time::Instant;

    #[test]
    fn cancel_and_commit_decide_once() {
        let c = Cancel::new();
        assert!(c.try_commit());
        assert!(!c.cancel(), "too late: the write is applied");
        assert!(!c.is_cancelled());
        assert!(c.try_commit());

        let c = Cancel::new();
        assert!(c.cancel());
        assert!(c.is_cancelled() && c.token().is_cancelled());
        assert!(!c.try_commit(), "abandoned: nothing is applied");
        assert!(c.cancel());
    }

    #[test]
    fn no_commit_after_the_commit_deadline() {
        let c = Cancel::with_commit_deadline(Instant::now());
        std::thread::sleep(std::time::Duration::from_millis(2));
        assert!(!c.try_commit());
        assert!(c.is_cancelled() && c.missed_commit_deadline());
        let c = Cancel::with_commit_deadline(Instant::now() + std::time::Duration::from_secs(60));
        assert!(c.try_commit());
    }

    #[test]
    fn racing_threads_agree_on_one_outcome() {
        for _ in 0..200 {
            let c = Cancel::new();
            let other = c.clone();
            let t = std::thread::spawn(move || other.try_commit());
            let cancelled = c.cancel();
            let committed = t.join().unwrap();
            assert_ne!(cancelled, committed);
        }
    }
}
