//! Stopping work in progress from outside: a flag the caller sets, checked by the SPARQL
//! evaluator between solutions and by the REG search between nodes.
//!
//! The core has no clock thread and no runtime: an adapter sets the flag when the client's
//! deadline passes, when the client goes away, or at shutdown. Work that sees it stops with
//! [`crate::SparqlError::Evaluation`] (cancelled) or an answer marked `budget_exhausted`.

/// A shared cancellation flag; clones share it.
#[derive(Clone, Default)]
pub struct Cancel(spareval::CancellationToken);

impl Cancel {
    /// A flag not yet set.
    pub fn new() -> Cancel {
        Cancel::default()
    }

    /// Sets the flag: every holder's work stops at its next check.
    pub fn cancel(&self) {
        self.0.cancel();
    }

    /// True once [`Cancel::cancel`] was called on this flag or a clone.
    pub fn is_cancelled(&self) -> bool {
        self.0.is_cancelled()
    }

    /// The same flag as spareval's token.
    pub(crate) fn token(&self) -> spareval::CancellationToken {
        self.0.clone()
    }
}

impl std::fmt::Debug for Cancel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Cancel").field(&self.is_cancelled()).finish()
    }
}

impl PartialEq for Cancel {
    /// Flags compare by state, not identity (a request's equality ignores who may cancel it).
    fn eq(&self, other: &Cancel) -> bool {
        self.is_cancelled() == other.is_cancelled()
    }
}
