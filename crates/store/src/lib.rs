//! kbreg's durable store: every change of a [`World`] is written to a checksummed
//! write-ahead log and flushed to disk before it is published (the world's
//! [`Journal`]); the log is folded into a checkpoint when it grows; a restart reads the
//! latest checkpoint and the log after it and rebuilds every agent, forks included, at its
//! version, every inference re-materialised.
//!
//! The store names terms by text, never by the interner's ids (which the interner reuses):
//! each log segment and each checkpoint numbers the terms it writes by their text, and a
//! restart maps those numbers back to text and to fresh interner ids.
//!
//! A data directory holds `LOCK` (one process at a time), `checkpoint-N.kbreg` (the state
//! that log segments below `N` held) and `log-N.kbreg` segments. See [`Store::open`],
//! [`Store::checkpoint`], and [`dump`] for TriG dumps and restores.

mod checkpoint;
mod codec;
pub mod dump;
mod frame;
mod lock;
mod log;
mod record;
mod recover;
mod terms;

use kbreg_core::World;
use kbreg_core::kb::journal::{Entry, Journal};
use kbreg_core::vocab::Interner;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Why a store could not be opened, read or written. The message names the directory, and
/// for damage the file and the byte.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StoreError(pub String);

impl fmt::Display for StoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StoreError {}

/// The log grows to at least this many bytes before it is folded into a checkpoint.
pub const MIN_CHECKPOINT_LOG: u64 = 64 << 20;

/// An open store: the journal of one world.
pub struct Store {
    dir: PathBuf,
    log: log::Log,
    _lock: lock::DirLock,
    /// One checkpoint at a time.
    checkpointing: Mutex<()>,
    /// The size of the last checkpoint: the log may grow as large before the next one.
    checkpoint_size: AtomicU64,
}

impl fmt::Debug for Store {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Store({})", self.dir.display())
    }
}

/// What opening a store found.
#[derive(Debug, Clone)]
pub struct OpenReport {
    /// The directory held no store: a new one was created.
    pub created: bool,
    /// Agents restored.
    pub agents: usize,
    /// Asserted statements restored, over all agents.
    pub statements: usize,
    /// Log records replayed after the checkpoint, and their bytes.
    pub log_records: u64,
    /// Bytes of those records.
    pub log_bytes: u64,
    /// An unfinished last write set aside (never acknowledged): its offset and length in
    /// the last log segment.
    pub discarded: Option<(PathBuf, u64, u64)>,
    /// Time to read the files.
    pub read_time: Duration,
    /// Time to rebuild the agents (re-materialising their inferences).
    pub rebuild_time: Duration,
}

/// What a checkpoint wrote.
#[derive(Debug, Clone)]
pub struct CheckpointReport {
    /// Agents written.
    pub agents: usize,
    /// The checkpoint's size in bytes.
    pub bytes: u64,
    /// Time from the cut to the checkpoint in place.
    pub time: Duration,
}

fn damaged_message(dir: &Path, e: recover::ReadError) -> StoreError {
    StoreError(match e {
        recover::ReadError::Vanished => format!(
            "{}: files vanished while the store was read (is another process using it?)",
            dir.display()
        ),
        recover::ReadError::Unreadable(m) => m,
        recover::ReadError::Damaged { file, at, why } => format!(
            "the store in {} is damaged and was not loaded: {} at byte {at}: {why}. Nothing was \
             changed; restore it from a dump (`kbreg restore`) or move it aside",
            dir.display(),
            file.display()
        ),
    })
}

/// Reads a store without opening it for writing (a running server may be writing it): the
/// state at a cut of its log. Retries when a checkpoint replaces files under it.
/// Its terms are in the returned interner.
pub(crate) fn read_consistent(dir: &Path) -> Result<(recover::Recovered, Interner), StoreError> {
    for _ in 0..20 {
        let terms = Interner::new();
        match recover::read(dir, &terms) {
            Err(recover::ReadError::Vanished) => continue,
            other => {
                return other
                    .map(|r| (r, terms))
                    .map_err(|e| damaged_message(dir, e));
            }
        }
    }
    Err(damaged_message(dir, recover::ReadError::Vanished))
}

impl Store {
    /// Opens (or creates) the store in `dir` and rebuilds its world; the world's later
    /// changes are journaled in the store. Refuses a damaged store, naming the file and the
    /// byte, and a directory another process holds.
    pub fn open(dir: &Path) -> Result<(World, Arc<Store>, OpenReport), StoreError> {
        let err = |m: String| StoreError(m);
        std::fs::create_dir_all(dir)
            .map_err(|e| err(format!("cannot create {}: {e}", dir.display())))?;
        let lock = lock::DirLock::take(dir).map_err(err)?;
        let started = Instant::now();
        let world = World::new();
        let r = recover::read(dir, world.terms()).map_err(|e| damaged_message(dir, e))?;
        let read_time = started.elapsed();
        let created = r.checkpoint == 0 && r.segments.is_empty();
        let io = |what: &str, p: &Path, e: std::io::Error| {
            err(format!("cannot {what} {}: {e}", p.display()))
        };
        // set aside the unfinished write, and the files a newer checkpoint holds
        let discarded = match (r.torn, r.segments.last()) {
            (Some((at, len)), Some(&s)) => {
                let path = log::segment_path(dir, s);
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&path)
                    .map_err(|e| io("open", &path, e))?;
                f.set_len(at)
                    .and_then(|()| f.sync_all())
                    .map_err(|e| io("truncate", &path, e))?;
                Some((path, at, len))
            }
            _ => None,
        };
        for stale in &r.stale {
            std::fs::remove_file(stale).map_err(|e| io("remove", stale, e))?;
        }
        let file_of = |n: u64| -> Result<std::fs::File, StoreError> {
            let path = log::segment_path(dir, n);
            std::fs::OpenOptions::new()
                .append(true)
                .open(&path)
                .map_err(|e| io("open", &path, e))
        };
        let (file, segment, len) = match r.segments.last() {
            Some(&s) => (file_of(s)?, s, r.last_end),
            None => {
                let f = log::create_segment(dir, r.checkpoint)
                    .map_err(|e| io("create", &log::segment_path(dir, r.checkpoint), e))?;
                (f, r.checkpoint, frame::HEADER as u64)
            }
        };
        let started = Instant::now();
        rebuild(&world, &r).map_err(|m| {
            damaged_message(
                dir,
                recover::ReadError::Damaged {
                    file: dir.to_path_buf(),
                    at: 0,
                    why: m,
                },
            )
        })?;
        let rebuild_time = started.elapsed();
        let checkpoint_size = std::fs::metadata(checkpoint::path(dir, r.checkpoint))
            .map(|m| m.len())
            .unwrap_or(0);
        let store = Arc::new(Store {
            dir: dir.to_path_buf(),
            log: log::Log::new(
                dir,
                log::Position {
                    file,
                    segment,
                    len,
                    numbering: terms::Numbering::of(r.tail_terms.iter().cloned()),
                    prefixes: r.prefixes.clone(),
                    since_checkpoint: r.log_bytes,
                },
            ),
            _lock: lock,
            checkpointing: Mutex::new(()),
            checkpoint_size: AtomicU64::new(checkpoint_size),
        });
        world.set_journal(store.clone());
        let report = OpenReport {
            created,
            agents: r.agents.len(),
            statements: r.agents.values().map(|a| a.stmts.len()).sum(),
            log_records: r.records,
            log_bytes: r.log_bytes,
            discarded,
            read_time,
            rebuild_time,
        };
        Ok((world, store, report))
    }

    /// The data directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Flushes done since the store was opened, and the records (writes, creations, forks,
    /// deletions, term additions) they made durable: group commit at work when the second is
    /// larger.
    pub fn flush_counts(&self) -> (u64, u64) {
        self.log.flush_counts()
    }

    /// True when the log has grown enough since the last checkpoint (past
    /// [`MIN_CHECKPOINT_LOG`] and past the last checkpoint's size) that folding it would
    /// shorten the next restart.
    pub fn checkpoint_due(&self) -> bool {
        let log = self.log.since_checkpoint();
        log >= MIN_CHECKPOINT_LOG && log >= self.checkpoint_size.load(Ordering::Relaxed)
    }

    /// Writes a checkpoint of `world` (the world this store journals) and deletes the log
    /// it replaces. Writes wait only for the cut (no change in flight, a new log segment
    /// started); the checkpoint is written while they go on.
    pub fn checkpoint(&self, world: &World) -> Result<CheckpointReport, StoreError> {
        let _one = self.checkpointing.lock().unwrap_or_else(|e| e.into_inner());
        let started = Instant::now();
        let (agents, cut) = world.cut(|| self.log.rotate());
        let n = cut.map_err(StoreError)?;
        let bytes = checkpoint::write(&self.dir, n, world.terms(), &agents).map_err(|e| {
            StoreError(format!(
                "cannot write checkpoint {}: {e}",
                checkpoint::path(&self.dir, n).display()
            ))
        })?;
        self.checkpoint_size.store(bytes, Ordering::Relaxed);
        // the checkpoint is in place: what it holds need not be read again
        for stale in recover::held_by(&self.dir, n) {
            let _ = std::fs::remove_file(stale);
        }
        let _ = log::sync_dir(&self.dir);
        Ok(CheckpointReport {
            agents: agents.len(),
            bytes,
            time: started.elapsed(),
        })
    }
}

impl Journal for Store {
    fn commit(&self, terms: &Interner, entry: &Entry<'_>) -> Result<(), String> {
        self.log.append(terms, entry)
    }
}

/// Rebuilds every agent a store read into `world` (whose interner the reading used), in
/// parallel.
fn rebuild(world: &World, r: &recover::Recovered) -> Result<(), String> {
    for (prefix, namespace) in &r.prefixes {
        world.terms().declare_prefix(prefix, namespace);
    }
    let agents: Vec<_> = r.agents.values().collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = agents.len().div_ceil(threads).max(1);
    std::thread::scope(|s| {
        let workers: Vec<_> = agents
            .chunks(chunk)
            .map(|part| {
                s.spawn(move || {
                    for a in part {
                        world.restore(a).map_err(|e| e.to_string())?;
                    }
                    Ok::<(), String>(())
                })
            })
            .collect();
        workers.into_iter().try_for_each(|w| {
            w.join()
                .unwrap_or_else(|_| Err("a rebuild panicked".into()))
        })
    })
}
