//! The durability hook: every change to a world's agents — a write, a fork, a creation, a
//! deletion — is handed to the world's [`Journal`] (when it has one) after the change is built
//! and validated and before it is published, under the agent's writer lock. A journal error
//! ([`JournalError`], the journal's own typed error inside) aborts the change: nothing is
//! published and the caller gets [`KbError::Journal`].
//!
//! A write is journaled as a [`Delta`]: the asserted statements it added and removed,
//! computed from the two snapshots (only the records the write copied are compared, so the
//! cost follows the write, not the agent), with the habits' tallies it changed. Inferences
//! are not journaled: they follow from the asserted statements and are rebuilt on restart
//! ([`super::asserted`]).
//!
//! [`KbError::Journal`]: super::KbError::Journal

use super::habits::Habits;
use super::snapshot::{Entity, Snapshot};
use super::write::Stmt;
use crate::reason::profile::Profile;
use crate::vocab::{Interner, TermId};
use std::error::Error;
use std::fmt;
use std::sync::Arc;

/// Where a world's changes are made durable. Implemented by a store; the core knows nothing
/// of files.
pub trait Journal: Send + Sync {
    /// Makes `entry` durable before returning `Ok`. `terms` is the world's term table: every
    /// id in the entry is interned there. Called with the agent's writer lock held and before
    /// the change is visible to anyone; an `Err` aborts the change.
    fn commit(&self, terms: &Interner, entry: &Entry<'_>) -> Result<(), JournalError>;
}

/// Why a journal could not make a change durable: the journal's own error (a store's typed
/// error, with its sources), shared so that every writer it refuses can hold it. It reads as
/// its whole chain of causes (`cannot write log-3.kbreg: No space left on device`), because
/// the core passes it on as text (a gRPC status); [`JournalError::cause`] gives the typed
/// error back.
#[derive(Debug, Clone)]
pub struct JournalError(Arc<dyn Error + Send + Sync + 'static>);

impl JournalError {
    /// Wraps a journal's error (or a message: `JournalError::new("disk full")`).
    pub fn new(cause: impl Into<Box<dyn Error + Send + Sync + 'static>>) -> JournalError {
        JournalError(Arc::from(cause.into()))
    }

    /// The journal's error, to inspect or downcast (`cause().downcast_ref::<StoreError>()`).
    pub fn cause(&self) -> &(dyn Error + Send + Sync + 'static) {
        &*self.0
    }
}

impl fmt::Display for JournalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)?;
        let mut source = self.0.source();
        while let Some(s) = source {
            write!(f, ": {s}")?;
            source = s.source();
        }
        Ok(())
    }
}

/// Its text holds its causes: no further source.
impl Error for JournalError {}

/// Two journal errors are equal when they say the same (the errors they wrap need not be
/// comparable).
impl PartialEq for JournalError {
    fn eq(&self, other: &JournalError) -> bool {
        self.to_string() == other.to_string()
    }
}

impl Eq for JournalError {}

/// One change of a world, as a journal receives it.
#[derive(Debug)]
pub enum Entry<'a> {
    /// A new agent with its whole (asserted) content: [`statements`] lists it.
    Create(&'a Snapshot),
    /// A new agent `agent` that starts as a copy of `source` (at `source.version()`).
    Fork {
        /// The agent copied, as it is at this moment.
        source: &'a Snapshot,
        /// The new agent's name.
        agent: &'a str,
    },
    /// A write: the agent's asserted state moves to `version` by `delta`.
    Write {
        /// The agent written.
        agent: &'a str,
        /// The version the write publishes (the previous one plus one).
        version: u64,
        /// What changed.
        delta: &'a Delta,
    },
    /// An agent deleted.
    Delete {
        /// The agent.
        agent: &'a str,
    },
}

/// The asserted statements a write added and removed (inferences excluded), the new
/// working language and profile when they changed, and the habits' changes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Delta {
    /// Statements asserted by the write, sorted.
    pub added: Vec<Stmt>,
    /// Statements no longer asserted, sorted.
    pub removed: Vec<Stmt>,
    /// The new working language, when the write changed it.
    pub language: Option<Arc<str>>,
    /// The new reasoning profile, when the write changed it.
    pub profile: Option<Profile>,
    /// The habits' tallies the write changed, at their new values, and the new count of
    /// descriptions ([`Habits::changes_from`]), when it changed the habits.
    pub habits: Option<Habits>,
}

impl Delta {
    /// What changed in the asserted state from `base` to `next` (a successor of `base`).
    pub fn between(base: &Snapshot, next: &Snapshot) -> Delta {
        let mut delta = Delta::default();
        if !Arc::ptr_eq(&base.schema, &next.schema) {
            diff_sorted(
                &schema_statements(base),
                &schema_statements(next),
                &mut delta,
            );
        }
        let (mut old, mut new) = (Vec::new(), Vec::new());
        for (id, a, b) in base.entities.changed(&next.entities) {
            old.clear();
            new.clear();
            if let Some(a) = a {
                entity_statements(id, a, &mut old);
            }
            if let Some(b) = b {
                entity_statements(id, b, &mut new);
            }
            diff_sorted(&old, &new, &mut delta);
        }
        delta.added.sort_unstable();
        delta.removed.sort_unstable();
        if base.language != next.language {
            delta.language = Some(next.language.clone());
        }
        if base.schema.profile() != next.schema.profile() {
            delta.profile = Some(next.schema.profile());
        }
        if !Arc::ptr_eq(&base.habits, &next.habits) && base.habits != next.habits {
            delta.habits = Some(next.habits.changes_from(&base.habits));
        }
        delta
    }

    /// True when the write changed nothing that is journaled.
    pub fn is_empty(&self) -> bool {
        self.added.is_empty()
            && self.removed.is_empty()
            && self.language.is_none()
            && self.profile.is_none()
            && self.habits.is_none()
    }
}

/// Adds to `delta` what `new` has and `old` lacks, and the reverse (both sorted).
fn diff_sorted(old: &[Stmt], new: &[Stmt], delta: &mut Delta) {
    let (mut i, mut j) = (0, 0);
    while i < old.len() || j < new.len() {
        match (old.get(i), new.get(j)) {
            (Some(a), Some(b)) if a == b => {
                i += 1;
                j += 1;
            }
            (Some(a), Some(b)) if a < b => {
                delta.removed.push(a.clone());
                i += 1;
            }
            (Some(a), None) => {
                delta.removed.push(a.clone());
                i += 1;
            }
            (_, Some(b)) => {
                delta.added.push(b.clone());
                j += 1;
            }
            (None, None) => break,
        }
    }
}

/// The schema statements of a snapshot (its asserted axioms), sorted.
fn schema_statements(kb: &Snapshot) -> Vec<Stmt> {
    let ax = kb.schema.axioms();
    let mut out: Vec<Stmt> = ax.classes.iter().map(|c| Stmt::Class(*c)).collect();
    out.extend(ax.properties.iter().map(|(p, k)| Stmt::Property(*p, *k)));
    out.extend(ax.sub_classes.iter().map(|(a, b)| Stmt::SubClass(*a, *b)));
    out.extend(
        ax.sub_properties
            .iter()
            .map(|(a, b)| Stmt::SubProperty(*a, *b)),
    );
    out.extend(ax.inverses.iter().map(|(a, b)| Stmt::Inverse(*a, *b)));
    out.extend(ax.symmetric.iter().map(|p| Stmt::Symmetric(*p)));
    out.extend(ax.transitive.iter().map(|p| Stmt::Transitive(*p)));
    out.extend(ax.chains.iter().map(|(p, c)| Stmt::Chain(*p, c.clone())));
    out.sort_unstable();
    out
}

/// The asserted statements about one term, in [`Stmt`] order (its declaration as an
/// individual, asserted types, labels, asserted relations, triples kept as asserted). An
/// individual only named by statements is one again when they are read back.
fn entity_statements(id: TermId, e: &Entity, out: &mut Vec<Stmt>) {
    if e.declared {
        out.push(Stmt::Individual(id));
    }
    out.extend(e.asserted_types.iter().map(|c| Stmt::Type(id, *c)));
    out.extend(e.labels.iter().map(|l| Stmt::Label(id, l.clone())));
    out.extend(
        e.out
            .iter()
            .filter(|e| e.asserted())
            .map(|e| Stmt::Relation(id, e.p, e.o)),
    );
    out.extend(e.extra.iter().map(|(p, o)| Stmt::Plain(id, *p, *o)));
}

/// Every asserted statement of a snapshot: what a store keeps of an agent, and all that a
/// restart needs to rebuild it (with its version and language).
pub fn statements(kb: &Snapshot) -> impl Iterator<Item = Stmt> + '_ {
    schema_statements(kb)
        .into_iter()
        .chain(kb.entities.iter().flat_map(|(id, e)| {
            let mut out = Vec::new();
            entity_statements(id, e, &mut out);
            out
        }))
}
