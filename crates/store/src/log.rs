//! The write-ahead log: segment files of frames, appended with *group commit*. A writer
//! queues its record, and whichever writer finds no write in progress writes everything
//! queued in one `write` and one `fdatasync`, then wakes the others whose records that
//! covered: with 16 writers, one disk flush acknowledges many writes. A record is
//! acknowledged only once flushed. After a failed write or flush the log cuts the file back
//! to its last flushed length and refuses every later record (a failed flush cannot be
//! retried safely): the server must be restarted.
//!
//! Each segment has its own numbering of terms ([`Numbering`]), empty when the segment
//! starts: a record is encoded under the log's lock, so that the definitions of the store
//! ids it is the first to use are in front of it, in its frame, and the ids follow the order
//! of the log. Ids given to records that never reach the disk are taken back.

use crate::frame;
use crate::record::{self, Prefix};
use crate::terms::{Numbering, Translate};
use kbreg_core::kb::journal::Entry;
use kbreg_core::vocab::{Interner, TermData};
use rustc_hash::FxHashSet;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};

/// A segment's file name.
pub(crate) fn segment_path(dir: &Path, n: u64) -> PathBuf {
    dir.join(format!("log-{n:020}.kbreg"))
}

/// Flushes a directory, so that files created or renamed in it survive a crash.
pub(crate) fn sync_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    File::open(dir)?.sync_all()?;
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

/// Creates segment `n` (its header flushed, the directory too) and opens it for appending.
pub(crate) fn create_segment(dir: &Path, n: u64) -> std::io::Result<File> {
    let path = segment_path(dir, n);
    let mut file = OpenOptions::new()
        .create_new(true)
        .append(true)
        .open(&path)?;
    file.write_all(&frame::header(frame::LOG_MAGIC, n))?;
    file.sync_all()?;
    sync_dir(dir)?;
    Ok(file)
}

/// The log of an open store.
pub(crate) struct Log {
    dir: PathBuf,
    state: Mutex<State>,
    flushed: Condvar,
}

struct State {
    file: Arc<File>,
    segment: u64,
    /// Bytes of the segment known to be on disk.
    len: u64,
    /// Frames queued for the next write.
    queued: Vec<u8>,
    /// Records numbered from 1: the last queued, and the last flushed.
    last_queued: u64,
    last_flushed: u64,
    /// A writer is writing and flushing.
    flushing: bool,
    /// The segment's numbering of terms.
    numbering: Numbering,
    /// The terms numbered by queued records not yet on disk (the latest ids, in order).
    unflushed: Vec<TermData>,
    /// The prefixes the store holds (a checkpoint or a live segment has them), and those that
    /// queued records declare and that are not yet on disk.
    prefixes: FxHashSet<Prefix>,
    unflushed_prefixes: Vec<Prefix>,
    /// Set after a failed write: every later record is refused with it.
    failed: Option<String>,
    /// Log bytes since the last checkpoint.
    since_checkpoint: u64,
    /// Flushes done, and the records they made durable.
    flushes: u64,
}

/// Where a log opened on disk stands.
pub(crate) struct Position {
    pub(crate) file: File,
    pub(crate) segment: u64,
    pub(crate) len: u64,
    /// The numbering the segment's records so far made.
    pub(crate) numbering: Numbering,
    /// The prefixes the store holds.
    pub(crate) prefixes: Vec<Prefix>,
    pub(crate) since_checkpoint: u64,
}

fn lock(m: &Mutex<State>) -> MutexGuard<'_, State> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl Log {
    pub(crate) fn new(dir: &Path, at: Position) -> Log {
        Log {
            dir: dir.to_path_buf(),
            state: Mutex::new(State {
                file: Arc::new(at.file),
                segment: at.segment,
                len: at.len,
                queued: Vec::new(),
                last_queued: 0,
                last_flushed: 0,
                flushing: false,
                numbering: at.numbering,
                unflushed: Vec::new(),
                prefixes: at.prefixes.into_iter().collect(),
                unflushed_prefixes: Vec::new(),
                failed: None,
                since_checkpoint: at.since_checkpoint,
                flushes: 0,
            }),
            flushed: Condvar::new(),
        }
    }

    /// Appends a journal entry and returns once it is on disk. `terms` is the world's
    /// interner: the entry's ids are translated to store ids, new ones defined in front of
    /// the record. A record that cannot be queued leaves the numbering as it was.
    pub(crate) fn append(&self, terms: &Interner, entry: &Entry<'_>) -> Result<(), String> {
        let mut st = lock(&self.state);
        if let Some(f) = &st.failed {
            return Err(f.clone());
        }
        let mut translate = Translate::new(&mut st.numbering, terms);
        let body = record::entry(entry, &mut |id| translate.id(id));
        let (first, new) = translate.finish();
        let declared: Vec<Prefix> = terms
            .prefixes()
            .into_iter()
            .filter(|p| !st.prefixes.contains(p))
            .collect();
        let defs = record::definitions(first, &new, &declared);
        let State {
            queued, numbering, ..
        } = &mut *st;
        if let Err(e) = frame::put(queued, &[&defs, &body]) {
            numbering.forget(&new);
            return Err(e);
        }
        st.unflushed.extend(new);
        st.prefixes.extend(declared.iter().cloned());
        st.unflushed_prefixes.extend(declared);
        st.last_queued += 1;
        let mine = st.last_queued;
        loop {
            if st.last_flushed >= mine {
                return Ok(());
            }
            if let Some(f) = &st.failed {
                return Err(f.clone());
            }
            if st.flushing {
                st = self.flushed.wait(st).unwrap_or_else(|e| e.into_inner());
                continue;
            }
            // this writer flushes everything queued so far, its own record included
            st.flushing = true;
            let batch = std::mem::take(&mut st.queued);
            let upto = st.last_queued;
            let defined = (st.unflushed.len(), st.unflushed_prefixes.len());
            let (file, at, segment) = (st.file.clone(), st.len, st.segment);
            drop(st);
            let written = (&*file).write_all(&batch).and_then(|()| file.sync_data());
            st = lock(&self.state);
            st.flushing = false;
            match written {
                Ok(()) => {
                    st.last_flushed = upto;
                    st.unflushed.drain(..defined.0);
                    st.unflushed_prefixes.drain(..defined.1);
                    st.flushes += 1;
                    st.len += batch.len() as u64;
                    st.since_checkpoint += batch.len() as u64;
                }
                Err(e) => {
                    // nothing queued will reach the disk: its ids are taken back
                    let State {
                        numbering,
                        unflushed,
                        prefixes,
                        unflushed_prefixes,
                        queued,
                        ..
                    } = &mut *st;
                    numbering.forget(unflushed);
                    unflushed.clear();
                    for p in unflushed_prefixes.drain(..) {
                        prefixes.remove(&p);
                    }
                    queued.clear();
                    let path = segment_path(&self.dir, segment);
                    let undone = file.set_len(at).and_then(|()| file.sync_all());
                    let undone = match undone {
                        Ok(()) => String::new(),
                        Err(u) => format!(" (and cutting it back failed: {u})"),
                    };
                    st.failed = Some(format!(
                        "the store could not write {}: {e}{undone}; it refuses writes until \
                         the server is restarted",
                        path.display()
                    ));
                }
            }
            self.flushed.notify_all();
        }
    }

    /// Starts segment `current + 1` (no record may be in flight: the world's cut holds its
    /// gate) and returns its number.
    pub(crate) fn rotate(&self) -> Result<u64, String> {
        let mut st = lock(&self.state);
        if let Some(f) = &st.failed {
            return Err(f.clone());
        }
        debug_assert!(!st.flushing && st.queued.is_empty());
        let n = st.segment + 1;
        let file = create_segment(&self.dir, n).map_err(|e| {
            format!(
                "cannot create {}: {e}",
                segment_path(&self.dir, n).display()
            )
        })?;
        st.file = Arc::new(file);
        st.segment = n;
        // the new segment numbers terms afresh (the checkpoint has its own numbering)
        st.numbering = Numbering::default();
        st.unflushed.clear();
        st.len = frame::HEADER as u64;
        st.since_checkpoint = 0;
        Ok(n)
    }

    /// (flushes, records flushed) since the log was opened: how many writes each flush
    /// acknowledged.
    pub(crate) fn flush_counts(&self) -> (u64, u64) {
        let st = lock(&self.state);
        (st.flushes, st.last_flushed)
    }

    /// How many terms the current segment's numbering holds, and how many of them wait
    /// for a flush.
    #[cfg(test)]
    pub(crate) fn numbered(&self) -> (u64, usize) {
        let st = lock(&self.state);
        (st.numbering.len(), st.unflushed.len())
    }

    /// Log bytes written since the last checkpoint.
    pub(crate) fn since_checkpoint(&self) -> u64 {
        lock(&self.state).since_checkpoint
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kbreg_core::World;

    fn scratch(what: &str) -> PathBuf {
        let p = std::env::temp_dir().join(format!("kbreg-log-{what}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&p);
        std::fs::create_dir_all(&p).unwrap();
        p
    }

    fn log_on(dir: &Path, file: File) -> Log {
        Log::new(
            dir,
            Position {
                file,
                segment: 0,
                len: frame::HEADER as u64,
                numbering: Numbering::default(),
                prefixes: Vec::new(),
                since_checkpoint: 0,
            },
        )
    }

    #[test]
    fn a_failed_append_takes_its_term_ids_back() {
        let world = World::new();
        let a = world.create_agent("robot").unwrap();
        a.load_text("<x> <p> <y> . <y> <p> <z> .", "nt", "t.nt")
            .unwrap();
        let snap = a.snapshot();
        let entry = Entry::Create(&snap);
        let dir = scratch("fail");
        drop(create_segment(&dir, 0).unwrap());
        // a file the log cannot write: the flush fails
        let read_only = File::open(segment_path(&dir, 0)).unwrap();
        let log = log_on(&dir, read_only);
        assert!(log.append(world.terms(), &entry).is_err());
        assert_eq!(log.numbered(), (0, 0), "the numbering is as it was");
        assert!(
            log.append(world.terms(), &entry).is_err(),
            "and stays refused"
        );
        // a log that can write keeps the ids it gave
        let ok = log_on(
            &dir,
            OpenOptions::new()
                .append(true)
                .open(segment_path(&dir, 0))
                .unwrap(),
        );
        ok.append(world.terms(), &entry).unwrap();
        assert_eq!(ok.numbered(), (4, 0), "x, p, y, z, each once");
        ok.append(world.terms(), &Entry::Create(&snap)).unwrap();
        assert_eq!(ok.numbered(), (4, 0), "known terms are not defined again");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
