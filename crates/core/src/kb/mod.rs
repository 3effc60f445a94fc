//! Agents' beliefs: a world of named agents, each a sequence of immutable snapshots written
//! through one path, with forks, overlays and belief differences.

pub mod change;
pub mod describe;
pub mod diff;
pub mod schema;
pub mod snapshot;
pub(crate) mod table;
pub(crate) mod write;

use crate::load;
use change::Change;
use snapshot::{OverlayOrigin, Snapshot};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, RwLock};

pub use crate::vocab::{Interner, TermId};
pub use write::{Edit, Origin, Stmt, Strictness};

/// What can go wrong in the knowledge base. Every message names the culprit.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum KbError {
    /// No agent of that name.
    #[error("unknown agent `{0}`")]
    UnknownAgent(String),
    /// An agent of that name exists already.
    #[error("agent `{0}` already exists")]
    AgentExists(String),
    /// An agent name that cannot be used.
    #[error("invalid agent name `{0}`: use letters, digits, `_` and `-`")]
    BadAgentName(String),
    /// An element of a batch is wrong; nothing of the batch was applied.
    #[error("{origin}: {message}")]
    BadStatement {
        /// Which element: a change of a batch by position, or a file and line.
        origin: write::Origin,
        /// What is wrong with it.
        message: String,
    },
    /// A file could not be read or parsed; nothing was loaded.
    #[error("{path}:{line}: {message}")]
    Load {
        /// The file.
        path: String,
        /// 1-based line (0 when unknown).
        line: u32,
        /// The cause.
        message: String,
    },
    /// The agent changed since the version the caller expected.
    #[error("agent `{agent}` is at version {actual}, not the expected {expected}")]
    VersionConflict {
        /// Agent.
        agent: String,
        /// The version the caller expected.
        expected: u64,
        /// The agent's version.
        actual: u64,
    },
    /// The write was cancelled (its deadline passed, its client went away, the server is
    /// stopping) before its commit point: nothing of it was applied.
    #[error("the write to agent `{0}` was cancelled before it was applied: nothing changed")]
    Cancelled(String),
    /// The write reached its commit point too close to its caller's deadline for the
    /// acknowledgement to arrive in time (see [`crate::Cancel::with_commit_deadline`]):
    /// nothing of it was applied.
    #[error(
        "the write to agent `{0}` was ready too close to its deadline to be acknowledged in \
         time: nothing changed (give it a longer deadline)"
    )]
    TooLate(String),
    /// A bare name that is the local name of several IRIs the agent knows.
    #[error(
        "`{name}` is ambiguous in agent `{agent}`: it is the local name of {}; write the full \
         IRI (or a CURIE)",
        candidates.iter().map(|c| format!("<{c}>")).collect::<Vec<_>>().join(" and ")
    )]
    AmbiguousName {
        /// Agent.
        agent: String,
        /// The name as given.
        name: String,
        /// The IRIs it may stand for, sorted.
        candidates: Vec<String>,
    },
    /// An entity the agent knows nothing of.
    #[error("agent `{agent}` knows no entity `{entity}`")]
    UnknownEntity {
        /// Agent.
        agent: String,
        /// Entity name.
        entity: String,
    },
}

/// How a write is carried out: the version it expects, and the flag that may cancel it up to
/// its commit point (see [`crate::Cancel`]).
#[derive(Debug, Clone, Default)]
pub struct WriteOptions {
    /// Refuse the write (version conflict) unless the agent is at this version.
    pub expected_version: Option<u64>,
    /// Abandon the write, applying nothing, if this is cancelled before the commit point.
    pub cancel: Option<crate::Cancel>,
}

/// The error of a write `cancel` stopped at its commit point.
fn abandoned(cancel: &crate::Cancel, agent: &str) -> KbError {
    if cancel.missed_commit_deadline() {
        KbError::TooLate(agent.to_string())
    } else {
        KbError::Cancelled(agent.to_string())
    }
}

/// One agent: its current snapshot and the lock that serialises its writers.
#[derive(Debug)]
pub struct Agent {
    name: String,
    current: RwLock<Arc<Snapshot>>,
    writer: Mutex<()>,
}

impl Agent {
    fn new(snapshot: Snapshot) -> Agent {
        Agent {
            name: snapshot.agent.to_string(),
            current: RwLock::new(Arc::new(snapshot)),
            writer: Mutex::new(()),
        }
    }

    /// The agent's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The current snapshot: a consistent view that later writes do not change.
    pub fn snapshot(&self) -> Arc<Snapshot> {
        crate::sync::read(&self.current).clone()
    }

    /// The current version.
    pub fn version(&self) -> u64 {
        self.snapshot().version
    }

    /// Applies an atomic batch of changes; returns the new version.
    pub fn apply(&self, changes: &[Change]) -> Result<u64, KbError> {
        self.apply_expecting(changes, None)
    }

    /// Applies a batch if the agent is still at `expected` (when given).
    pub fn apply_expecting(
        &self,
        changes: &[Change],
        expected: Option<u64>,
    ) -> Result<u64, KbError> {
        let options = WriteOptions {
            expected_version: expected,
            cancel: None,
        };
        self.apply_with(changes, &options)
    }

    /// Applies a batch under `options` (expected version, cancellation).
    pub fn apply_with(&self, changes: &[Change], options: &WriteOptions) -> Result<u64, KbError> {
        self.write(options, Strictness::Strict, |kb| {
            write::resolve_changes(kb, changes)
        })
    }

    /// Loads files (or directories of files) as one atomic batch.
    pub fn load(&self, paths: &[PathBuf]) -> Result<load::LoadReport, KbError> {
        let snap = self.snapshot();
        let stage = snap.terms().stage();
        let (edits, report) = load::read_files(snap.terms(), paths)?;
        self.write(&WriteOptions::default(), Strictness::Lenient, |_| Ok(edits))?;
        stage.commit();
        Ok(report)
    }

    /// Loads ontology text (format named by an extension: `ttl`, `nt`, `owl`) as one batch.
    pub fn load_text(
        &self,
        text: &str,
        extension: &str,
        name: &str,
    ) -> Result<load::LoadReport, KbError> {
        let snap = self.snapshot();
        let stage = snap.terms().stage();
        let (edits, report) = load::read_text(snap.terms(), text, extension, name)?;
        self.write(&WriteOptions::default(), Strictness::Lenient, |_| Ok(edits))?;
        stage.commit();
        Ok(report)
    }

    /// Applies already resolved edits (documents read beforehand) under `options`.
    pub fn apply_edits(
        &self,
        edits: Vec<Edit>,
        strictness: Strictness,
        options: &WriteOptions,
    ) -> Result<u64, KbError> {
        self.write(options, strictness, |_| Ok(edits))
    }

    /// Publishes, as one new version, a snapshot derived from the current one under the writer
    /// lock. `build` receives the current snapshot and returns its successor, computed with
    /// [`write::apply`] (possibly several times, each on the previous private result, as SPARQL
    /// Update does for the operations of one request). Nothing is published when `build` fails
    /// or changes nothing; otherwise the version advances by exactly one.
    pub(crate) fn write_derived<E: From<KbError>>(
        &self,
        options: &WriteOptions,
        build: impl FnOnce(&Snapshot) -> Result<Snapshot, E>,
    ) -> Result<u64, E> {
        let _w = crate::sync::lock(&self.writer);
        let base = self.snapshot();
        self.check_expected(&base, options)?;
        let stage = base.terms.stage();
        let mut next = build(&base)?;
        if next.version != base.version {
            next.version = base.version + 1;
        }
        let version = self.commit(&base, next, options)?;
        stage.commit();
        Ok(version)
    }

    /// Sets the working language (for labels and realisation).
    pub fn set_language(&self, lang: &str) {
        let _w = crate::sync::lock(&self.writer);
        let mut next = (*self.snapshot()).clone();
        next.language = lang.into();
        next.version += 1;
        next.stamp = snapshot::next_stamp();
        self.publish(next);
    }

    fn write(
        &self,
        options: &WriteOptions,
        strictness: Strictness,
        edits: impl FnOnce(&Snapshot) -> Result<Vec<Edit>, KbError>,
    ) -> Result<u64, KbError> {
        let _w = crate::sync::lock(&self.writer);
        let base = self.snapshot();
        self.check_expected(&base, options)?;
        // names a refused write made are given back
        let stage = base.terms.stage();
        let edits = edits(&base)?;
        let next = write::apply(&base, edits, strictness)?;
        let version = self.commit(&base, next, options)?;
        stage.commit();
        Ok(version)
    }

    fn check_expected(&self, base: &Snapshot, options: &WriteOptions) -> Result<(), KbError> {
        match options.expected_version {
            Some(expected) if expected != base.version => Err(KbError::VersionConflict {
                agent: self.name.clone(),
                expected,
                actual: base.version,
            }),
            _ => Ok(()),
        }
    }

    /// The commit point of every write, under the writer lock: `next` (validated and built
    /// from `base`) is published unless the write was cancelled first; a write that changes
    /// nothing publishes nothing.
    fn commit(
        &self,
        base: &Snapshot,
        next: Snapshot,
        options: &WriteOptions,
    ) -> Result<u64, KbError> {
        if let Some(cancel) = &options.cancel
            && !cancel.try_commit()
        {
            return Err(abandoned(cancel, &self.name));
        }
        let version = next.version;
        if version != base.version {
            self.publish(next);
        }
        Ok(version)
    }

    fn publish(&self, next: Snapshot) {
        *crate::sync::write(&self.current) = Arc::new(next);
    }
}

impl Snapshot {
    /// A hypothetical state: this snapshot plus a delta, with reasoning applied to the delta.
    /// Nothing is written; the result reports this snapshot's version.
    pub fn overlay(&self, delta: &[Change]) -> Result<Snapshot, KbError> {
        // the names only this state uses live as long as it does
        let stage = self.terms.stage();
        let edits = write::resolve_changes(self, delta)?;
        let mut next = write::apply(self, edits, Strictness::Strict)?;
        next.overlay = Some(OverlayOrigin {
            base_version: self.version(),
        });
        next.version = self.version;
        next.tentative.extend(stage.keep());
        Ok(next)
    }

    /// The id of an entity the agent knows, or a clear error.
    pub fn require(&self, name: &str) -> Result<TermId, KbError> {
        match self.lookup(name) {
            Ok(id) if self.knows(id) => Ok(id),
            Err(crate::vocab::NameError::Ambiguous(candidates)) => Err(KbError::AmbiguousName {
                agent: self.agent.to_string(),
                name: name.to_string(),
                candidates,
            }),
            _ => Err(KbError::UnknownEntity {
                agent: self.agent.to_string(),
                entity: name.to_string(),
            }),
        }
    }
}

/// Named agents sharing one term table.
#[derive(Debug, Default)]
pub struct World {
    terms: Arc<Interner>,
    agents: RwLock<BTreeMap<String, Arc<Agent>>>,
}

fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl World {
    /// An empty world.
    pub fn new() -> World {
        World::default()
    }

    /// The shared term table.
    pub fn terms(&self) -> &Arc<Interner> {
        &self.terms
    }

    /// Creates an empty agent.
    pub fn create_agent(&self, name: &str) -> Result<Arc<Agent>, KbError> {
        self.insert(
            Snapshot::empty(name, self.terms.clone()),
            &WriteOptions::default(),
        )
    }

    /// Creates an agent holding `edits` (documents read beforehand with [`load::read_files`]
    /// or [`load::read_text`]), atomically: the agent appears with all of them or not at all,
    /// and not if `options`' flag is cancelled before the commit point.
    pub fn create_agent_with(
        &self,
        name: &str,
        edits: Vec<Edit>,
        options: &WriteOptions,
    ) -> Result<Arc<Agent>, KbError> {
        if !valid_name(name) {
            return Err(KbError::BadAgentName(name.to_string()));
        }
        let stage = self.terms.stage();
        let empty = Snapshot::empty(name, self.terms.clone());
        let snap = write::apply(&empty, edits, Strictness::Lenient)?;
        let agent = self.insert(snap, options)?;
        stage.commit();
        Ok(agent)
    }

    /// Adds an agent: the commit point of creations and forks.
    fn insert(&self, snapshot: Snapshot, options: &WriteOptions) -> Result<Arc<Agent>, KbError> {
        let name = snapshot.agent.to_string();
        if !valid_name(&name) {
            return Err(KbError::BadAgentName(name));
        }
        let mut agents = crate::sync::write(&self.agents);
        if agents.contains_key(&name) {
            return Err(KbError::AgentExists(name));
        }
        if let Some(cancel) = &options.cancel
            && !cancel.try_commit()
        {
            return Err(abandoned(cancel, &name));
        }
        let agent = Arc::new(Agent::new(snapshot));
        agents.insert(name, agent.clone());
        Ok(agent)
    }

    /// Creates an agent from common-ground files and its own files, in one atomic load.
    /// On error no agent is created.
    pub fn create_agent_from(
        &self,
        name: &str,
        common: &[PathBuf],
        own: &[PathBuf],
    ) -> Result<Arc<Agent>, KbError> {
        let paths: Vec<PathBuf> = common.iter().chain(own).cloned().collect();
        let stage = self.terms.stage();
        let (edits, _) = load::read_files(&self.terms, &paths)?;
        let agent = self.create_agent_with(name, edits, &WriteOptions::default())?;
        stage.commit();
        Ok(agent)
    }

    /// The agent of that name.
    pub fn agent(&self, name: &str) -> Result<Arc<Agent>, KbError> {
        crate::sync::read(&self.agents)
            .get(name)
            .cloned()
            .ok_or_else(|| KbError::UnknownAgent(name.to_string()))
    }

    /// Names of all agents, sorted.
    pub fn agent_names(&self) -> Vec<String> {
        crate::sync::read(&self.agents).keys().cloned().collect()
    }

    /// Deletes an agent (snapshots already handed out stay valid).
    pub fn delete_agent(&self, name: &str) -> Result<(), KbError> {
        self.delete_agent_with(name, &WriteOptions::default())
    }

    /// Deletes an agent unless `options`' flag is cancelled first.
    pub fn delete_agent_with(&self, name: &str, options: &WriteOptions) -> Result<(), KbError> {
        let mut agents = crate::sync::write(&self.agents);
        if !agents.contains_key(name) {
            return Err(KbError::UnknownAgent(name.to_string()));
        }
        if let Some(cancel) = &options.cancel
            && !cancel.try_commit()
        {
            return Err(abandoned(cancel, name));
        }
        agents.remove(name);
        Ok(())
    }

    /// A new agent that starts as a copy of `source`'s current beliefs. Costs one pointer per
    /// 64 entities: the records are shared until either side changes them.
    pub fn fork(&self, source: &str, name: &str) -> Result<Arc<Agent>, KbError> {
        self.fork_with(source, name, &WriteOptions::default())
    }

    /// [`World::fork`] unless `options`' flag is cancelled first.
    pub fn fork_with(
        &self,
        source: &str,
        name: &str,
        options: &WriteOptions,
    ) -> Result<Arc<Agent>, KbError> {
        let mut snap = (*self.agent(source)?.snapshot()).clone();
        snap.agent = name.into();
        self.insert(snap, options)
    }
}
