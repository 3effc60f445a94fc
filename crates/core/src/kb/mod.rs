//! Agents' beliefs: a world of named agents, each a sequence of immutable snapshots written
//! through one path, with forks, overlays and belief differences.

pub mod asserted;
pub mod change;
pub mod describe;
pub mod diff;
pub mod habits;
pub mod journal;
pub mod schema;
pub mod snapshot;
pub(crate) mod sweep;
pub(crate) mod table;
pub(crate) mod write;

use crate::load;
use crate::reason::profile::Profile;
use asserted::Asserted;
use change::Change;
use journal::{Delta, Entry, Journal, JournalError};
use schema::Schema;
use snapshot::{OverlayOrigin, Snapshot};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, OnceLock, RwLock, RwLockReadGuard};

pub use crate::vocab::{Interner, TermId};
pub use sweep::SweepReport;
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
    /// The world's journal could not make the change durable; nothing was published.
    #[error("the change was not made durable and was not applied: {0}")]
    Journal(JournalError),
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

/// What a world and its agents share to make changes durable: the journal (when there is
/// one) and the gate through which every change passes from its journal record to its
/// publication, so that a store can take a consistent cut ([`World::cut`]).
#[derive(Default)]
struct Durability {
    journal: OnceLock<Arc<dyn Journal>>,
    gate: RwLock<()>,
    /// The world's agents, for the sweeps of its term table (see [`sweep`]).
    agents: OnceLock<std::sync::Weak<sweep::Agents>>,
}

impl std::fmt::Debug for Durability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let journal = if self.journal.get().is_some() {
            "a journal"
        } else {
            "no journal"
        };
        f.write_str(journal)
    }
}

impl Durability {
    /// Takes the gate and, when there is a journal, records a change in it through `record`
    /// (which builds the entry only then). The caller publishes the change before dropping the
    /// returned guard.
    fn record(
        &self,
        terms: &Interner,
        record: impl FnOnce(&dyn Journal, &Interner) -> Result<(), JournalError>,
    ) -> Result<RwLockReadGuard<'_, ()>, KbError> {
        let gate = crate::sync::read(&self.gate);
        if let Some(journal) = self.journal.get() {
            record(&**journal, terms).map_err(KbError::Journal)?;
        }
        Ok(gate)
    }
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
    /// Set (under the writer lock) when the agent is deleted: later writes through a handle
    /// taken before are refused rather than journaled for an agent that no longer exists.
    deleted: AtomicBool,
    durability: Arc<Durability>,
}

impl Agent {
    fn new(snapshot: Snapshot, durability: Arc<Durability>) -> Agent {
        Agent {
            name: snapshot.agent.to_string(),
            current: RwLock::new(Arc::new(snapshot)),
            writer: Mutex::new(()),
            deleted: AtomicBool::new(false),
            durability,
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
        self.load_sources(&load::Sources::files(paths))
    }

    /// Loads files and documents as one atomic batch, in the sources' dialect.
    pub fn load_sources(&self, sources: &load::Sources<'_>) -> Result<load::LoadReport, KbError> {
        let snap = self.snapshot();
        let stage = snap.terms().stage();
        let known = |id| snap.knows(id);
        let sources = load::Sources {
            known: sources.known.or(Some(&known)),
            ..*sources
        };
        let (edits, mut report) = load::read(snap.terms(), &sources)?;
        self.write(&WriteOptions::default(), Strictness::Lenient, |_| Ok(edits))?;
        stage.commit();
        let now = self.snapshot();
        report.space = now.space().report(&now);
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
        let (edits, mut report) = load::read_text(snap.terms(), text, extension, name)?;
        self.write(&WriteOptions::default(), Strictness::Lenient, |_| Ok(edits))?;
        stage.commit();
        let now = self.snapshot();
        report.space = now.space().report(&now);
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

    /// Sets the working language (for labels and realisation); returns the new version.
    pub fn set_language(&self, lang: &str) -> Result<u64, KbError> {
        let _w = crate::sync::lock(&self.writer);
        let base = self.snapshot();
        let mut next = (*base).clone();
        next.language = lang.into();
        next.version += 1;
        next.stamp = snapshot::next_stamp();
        self.commit(&base, next, &WriteOptions::default())
    }

    /// Switches the reasoning profile (see [`crate::reason::profile`]): every inference is
    /// re-materialised under its rules. Returns the new version (the current one when the
    /// profile is already this one).
    pub fn set_profile(&self, profile: Profile) -> Result<u64, KbError> {
        self.set_profile_with(profile, &WriteOptions::default())
    }

    /// [`Agent::set_profile`] under `options` (expected version, cancellation).
    pub fn set_profile_with(
        &self,
        profile: Profile,
        options: &WriteOptions,
    ) -> Result<u64, KbError> {
        let _w = crate::sync::lock(&self.writer);
        let base = self.snapshot();
        self.check_expected(&base, options)?;
        if base.schema.profile() == profile {
            return Ok(base.version);
        }
        let stage = base.terms.stage();
        let next = write::with_profile(&base, profile);
        let version = self.commit(&base, next, options)?;
        stage.commit();
        Ok(version)
    }

    /// Adds what the agent was heard to say (tallies of one or more descriptions, see
    /// [`crate::reg::style::learn`]) to its habits, as a write under `options`: a new version,
    /// journaled, with the same beliefs (and content stamp). Returns the new version (the
    /// current one when `heard` is empty).
    pub fn learn(&self, heard: &habits::Habits, options: &WriteOptions) -> Result<u64, KbError> {
        if heard.is_empty() {
            self.check_expected(&self.snapshot(), options)?;
            return Ok(self.version());
        }
        self.write_habits(options, |h| {
            let mut next = h.clone();
            next.add(heard);
            next
        })
    }

    /// Replaces the agent's habits (with `Habits::default()`: forgets them), as a write under
    /// `options`. Returns the new version (the current one when they are already these).
    pub fn set_habits(
        &self,
        habits: habits::Habits,
        options: &WriteOptions,
    ) -> Result<u64, KbError> {
        self.write_habits(options, |_| habits)
    }

    fn write_habits(
        &self,
        options: &WriteOptions,
        update: impl FnOnce(&habits::Habits) -> habits::Habits,
    ) -> Result<u64, KbError> {
        let _w = crate::sync::lock(&self.writer);
        let base = self.snapshot();
        self.check_expected(&base, options)?;
        let habits = update(&base.habits);
        if habits == *base.habits {
            return Ok(base.version);
        }
        let mut next = (*base).clone();
        next.habits = Arc::new(habits);
        next.version += 1;
        self.commit(&base, next, options)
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
    /// from `base`) is published unless the write was cancelled first — journaled before it
    /// is published (durable before anyone sees it; a journal error publishes nothing). A
    /// write that changes nothing publishes nothing.
    fn commit(
        &self,
        base: &Snapshot,
        next: Snapshot,
        options: &WriteOptions,
    ) -> Result<u64, KbError> {
        let version = next.version;
        if version == base.version {
            return Ok(version);
        }
        if self.deleted.load(Ordering::Acquire) {
            return Err(KbError::UnknownAgent(self.name.clone()));
        }
        if let Some(cancel) = &options.cancel
            && !cancel.try_commit()
        {
            return Err(abandoned(cancel, &self.name));
        }
        let gate = self.durability.record(&base.terms, |journal, terms| {
            let delta = Delta::between(base, &next);
            let entry = Entry::Write {
                agent: &self.name,
                version,
                delta: &delta,
            };
            journal.commit(terms, &entry)
        })?;
        *crate::sync::write(&self.current) = Arc::new(next);
        drop(gate);
        self.durability.sweep_if_due(&base.terms);
        Ok(version)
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
        next.base = Some(Arc::new(self.clone()));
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

/// Named agents sharing one term table, and the journal that makes their changes durable
/// (see [`journal`]).
#[derive(Debug)]
pub struct World {
    terms: Arc<Interner>,
    agents: Arc<sweep::Agents>,
    durability: Arc<Durability>,
    /// Serialises creations, forks and deletions: a name's check, its journal record and its
    /// publication happen together.
    admin: Mutex<()>,
}

fn valid_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl Default for World {
    fn default() -> World {
        let agents = Arc::default();
        let durability = Durability::default();
        let _ = durability.agents.set(Arc::downgrade(&agents));
        World {
            terms: Arc::default(),
            agents,
            durability: Arc::new(durability),
            admin: Mutex::default(),
        }
    }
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

    /// Hands every later change of this world to `journal`, which makes it durable before
    /// it is published. A world has at most one journal: false (and no change) when it
    /// already had one.
    pub fn set_journal(&self, journal: Arc<dyn Journal>) -> bool {
        self.durability.journal.set(journal).is_ok()
    }

    /// Every agent's current snapshot, taken at an instant when no change is between its
    /// journal record and its publication: exactly the state the journal's records so far
    /// describe. `at_cut` runs at that instant (a store starts a new log there); changes wait
    /// while it runs.
    pub fn cut<R>(&self, at_cut: impl FnOnce() -> R) -> (Vec<Arc<Snapshot>>, R) {
        let _gate = crate::sync::write(&self.durability.gate);
        let snapshots = crate::sync::read(&self.agents)
            .values()
            .map(|a| a.snapshot())
            .collect();
        (snapshots, at_cut())
    }

    /// Adds an agent rebuilt from its asserted state, at its version, every inference
    /// re-materialised (a store's restart, a restore). Journaled as a creation when the
    /// world has a journal. The ids of `asserted` are held by no snapshot until it is
    /// published: restores take no part in sweeps, which only a write's commit or
    /// [`World::sweep`] runs, so a recovery restoring agent after agent loses none.
    pub fn restore(&self, asserted: &Asserted) -> Result<Arc<Agent>, KbError> {
        self.insert(asserted.build(self.terms.clone()), &WriteOptions::default())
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
        self.create_agent_as(name, Profile::Core, edits, options)
    }

    /// [`World::create_agent_with`], the agent reasoning with `profile`.
    pub fn create_agent_as(
        &self,
        name: &str,
        profile: Profile,
        edits: Vec<Edit>,
        options: &WriteOptions,
    ) -> Result<Arc<Agent>, KbError> {
        if !valid_name(name) {
            return Err(KbError::BadAgentName(name.to_string()));
        }
        let stage = self.terms.stage();
        let mut empty = Snapshot::empty(name, self.terms.clone());
        if profile != Profile::Core {
            let schema = Schema::build_for(Default::default(), profile, &empty);
            empty.schema = Arc::new(schema);
        }
        let snap = write::apply(&empty, edits, Strictness::Lenient)?;
        let agent = self.insert(snap, options)?;
        stage.commit();
        Ok(agent)
    }

    /// Adds an agent: the commit point of creations.
    fn insert(&self, snapshot: Snapshot, options: &WriteOptions) -> Result<Arc<Agent>, KbError> {
        let _admin = crate::sync::lock(&self.admin);
        self.publish_agent(snapshot, None, options)
    }

    /// The commit point of creations and forks (of `source`, when given), under the admin
    /// lock: the name is checked, the creation journaled, then published.
    fn publish_agent(
        &self,
        snapshot: Snapshot,
        source: Option<&Snapshot>,
        options: &WriteOptions,
    ) -> Result<Arc<Agent>, KbError> {
        let name = snapshot.agent.to_string();
        if !valid_name(&name) {
            return Err(KbError::BadAgentName(name));
        }
        if crate::sync::read(&self.agents).contains_key(&name) {
            return Err(KbError::AgentExists(name));
        }
        if let Some(cancel) = &options.cancel
            && !cancel.try_commit()
        {
            return Err(abandoned(cancel, &name));
        }
        let _gate = self.durability.record(&self.terms, |journal, terms| {
            let entry = match source {
                Some(source) => Entry::Fork {
                    source,
                    agent: &name,
                },
                None => Entry::Create(&snapshot),
            };
            journal.commit(terms, &entry)
        })?;
        let agent = Arc::new(Agent::new(snapshot, self.durability.clone()));
        crate::sync::write(&self.agents).insert(name, agent.clone());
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
        Ok(self.create_agent_reporting(name, common, own)?.0)
    }

    /// [`World::create_agent_from`], with what the load kept, left out, merged and imported.
    pub fn create_agent_reporting(
        &self,
        name: &str,
        common: &[PathBuf],
        own: &[PathBuf],
    ) -> Result<(Arc<Agent>, load::LoadReport), KbError> {
        self.create_agent_reporting_as(name, Profile::Core, common, own)
    }

    /// [`World::create_agent_reporting`], the agent reasoning with `profile` (the report
    /// says what its rules read).
    pub fn create_agent_reporting_as(
        &self,
        name: &str,
        profile: Profile,
        common: &[PathBuf],
        own: &[PathBuf],
    ) -> Result<(Arc<Agent>, load::LoadReport), KbError> {
        let paths: Vec<PathBuf> = common.iter().chain(own).cloned().collect();
        self.create_agent_loading_as(name, profile, &load::Sources::files(&paths))
    }

    /// Creates an agent from files and documents in one atomic load, in the sources'
    /// dialect, with what the load kept, left out, merged and imported. On error no agent is
    /// created.
    pub fn create_agent_loading(
        &self,
        name: &str,
        sources: &load::Sources<'_>,
    ) -> Result<(Arc<Agent>, load::LoadReport), KbError> {
        self.create_agent_loading_as(name, Profile::Core, sources)
    }

    /// [`World::create_agent_loading`], the agent reasoning with `profile`.
    pub fn create_agent_loading_as(
        &self,
        name: &str,
        profile: Profile,
        sources: &load::Sources<'_>,
    ) -> Result<(Arc<Agent>, load::LoadReport), KbError> {
        let stage = self.terms.stage();
        let (edits, mut report) = load::read(&self.terms, sources)?;
        let agent = self.create_agent_as(name, profile, edits, &WriteOptions::default())?;
        stage.commit();
        let now = agent.snapshot();
        report.space = now.space().report(&now);
        Ok((agent, report))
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

    /// Deletes an agent unless `options`' flag is cancelled first (snapshots already handed
    /// out stay valid; writes through handles taken before are refused).
    pub fn delete_agent_with(&self, name: &str, options: &WriteOptions) -> Result<(), KbError> {
        let _admin = crate::sync::lock(&self.admin);
        let agent = self.agent(name)?;
        let _w = crate::sync::lock(&agent.writer);
        if let Some(cancel) = &options.cancel
            && !cancel.try_commit()
        {
            return Err(abandoned(cancel, name));
        }
        let _gate = self.durability.record(&self.terms, |journal, terms| {
            journal.commit(terms, &Entry::Delete { agent: name })
        })?;
        agent.deleted.store(true, Ordering::Release);
        crate::sync::write(&self.agents).remove(name);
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
        let _admin = crate::sync::lock(&self.admin);
        let source = self.agent(source)?;
        // no write of the source between the copy and its journal record
        let _w = crate::sync::lock(&source.writer);
        let base = source.snapshot();
        let mut snap = (*base).clone();
        snap.agent = name.into();
        // the spatial facts are in the viewpoint of the fork's own individual
        if crate::space::renamed(&mut snap) {
            snap.stamp = snapshot::next_stamp();
        }
        self.publish_agent(snap, Some(&base), options)
    }
}
