//! The write-ahead log: segment files of frames, appended with *group commit*. A writer
//! queues its record, and whichever writer finds no write in progress writes everything
//! queued in one `write` and one `fdatasync`, then wakes the others whose records that
//! covered: with 16 writers, one disk flush acknowledges many writes. A record is
//! acknowledged only once flushed. After a failed write or flush the log cuts the file back
//! to its last flushed length and refuses every later record (a failed flush cannot be
//! retried safely): the server must be restarted.

use crate::frame;
use crate::record;
use kbreg_core::vocab::{Interner, TermData, TermId};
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
    /// Terms of the world's table already in the store (log or checkpoint).
    terms_logged: usize,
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
    pub(crate) terms_logged: usize,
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
                terms_logged: at.terms_logged,
                failed: None,
                since_checkpoint: at.since_checkpoint,
                flushes: 0,
            }),
            flushed: Condvar::new(),
        }
    }

    /// Appends a record and returns once it is on disk. Terms interned since the last record
    /// go first, so that every id the record names is in the store's table.
    pub(crate) fn append(&self, terms: &Interner, payload: &[u8]) -> Result<(), String> {
        let mut st = lock(&self.state);
        if let Some(f) = &st.failed {
            return Err(f.clone());
        }
        let n = terms.len();
        if n > st.terms_logged {
            let new: Vec<TermData> = (st.terms_logged..n)
                .map(|i| terms.get(TermId::from_index(i)))
                .collect();
            let rec = record::terms(st.terms_logged, &new);
            frame::put(&mut st.queued, &rec);
            st.terms_logged = n;
        }
        frame::put(&mut st.queued, payload);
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
            let (file, at, segment) = (st.file.clone(), st.len, st.segment);
            drop(st);
            let written = (&*file).write_all(&batch).and_then(|()| file.sync_data());
            st = lock(&self.state);
            st.flushing = false;
            match written {
                Ok(()) => {
                    st.last_flushed = upto;
                    st.flushes += 1;
                    st.len += batch.len() as u64;
                    st.since_checkpoint += batch.len() as u64;
                }
                Err(e) => {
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

    /// Log bytes written since the last checkpoint.
    pub(crate) fn since_checkpoint(&self) -> u64 {
        lock(&self.state).since_checkpoint
    }
}
