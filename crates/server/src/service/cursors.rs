//! REG cursors: searches kept open between a Refer and the Next calls that ask for the
//! next-best expressions. A cursor expires some time after its last use; the table is bounded.

use kbreg_core::reg::Search;
use std::collections::HashMap;
use std::hash::{BuildHasher, RandomState};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};
use tonic::Status;

/// An open search. `Search` is `Send` but not `Sync`: one Next at a time holds the lock.
pub(super) type OpenSearch = Arc<Mutex<Search>>;

struct Entry {
    search: OpenSearch,
    version: u64,
    expires: Instant,
}

/// The table of open cursors.
pub(super) struct Cursors {
    ttl: Duration,
    max: usize,
    counter: AtomicU64,
    salt: RandomState,
    open: Mutex<HashMap<String, Entry>>,
}

impl Cursors {
    /// An empty table.
    pub(super) fn new(ttl: Duration, max: usize) -> Cursors {
        Cursors {
            ttl,
            max,
            counter: AtomicU64::new(0),
            salt: RandomState::new(),
            open: Mutex::new(HashMap::new()),
        }
    }

    /// How long a cursor lives after its last use.
    pub(super) fn ttl(&self) -> Duration {
        self.ttl
    }

    /// Keeps a search computed on agent version `version`; returns its cursor id.
    /// `RESOURCE_EXHAUSTED` when the table is full of live cursors.
    pub(super) fn open(&self, search: Search, version: u64) -> Result<String, Status> {
        let now = Instant::now();
        let mut open = kbreg_core::sync::lock(&self.open);
        open.retain(|_, e| e.expires > now);
        if open.len() >= self.max {
            return Err(Status::resource_exhausted(format!(
                "keep_cursor: {} cursors are open, the limit; let some expire ({} s after last use) \
                 or ask without keep_cursor",
                open.len(),
                self.ttl.as_secs_f64()
            )));
        }
        let n = self.counter.fetch_add(1, Ordering::Relaxed);
        let id = format!("{n:x}-{:016x}", self.salt.hash_one(n));
        open.insert(
            id.clone(),
            Entry {
                search: Arc::new(Mutex::new(search)),
                version,
                expires: now + self.ttl,
            },
        );
        Ok(id)
    }

    /// The search of a live cursor and the version it runs on; its life starts again.
    /// `NOT_FOUND` when the cursor is unknown or has expired.
    pub(super) fn resume(&self, id: &str) -> Result<(OpenSearch, u64), Status> {
        let now = Instant::now();
        let mut open = kbreg_core::sync::lock(&self.open);
        match open.get_mut(id) {
            Some(e) if e.expires > now => {
                e.expires = now + self.ttl;
                Ok((e.search.clone(), e.version))
            }
            _ => {
                open.remove(id);
                Err(Status::not_found(format!(
                    "cursor: `{id}` is unknown or has expired (cursors expire {} s after their \
                     last use); send the Refer again with keep_cursor",
                    self.ttl.as_secs_f64()
                )))
            }
        }
    }
}
