//! Locks that ignore poisoning, in one place.
//!
//! A lock is poisoned when a thread panicked while holding it. Every critical section of
//! kbreg leaves its data consistent at each step (a snapshot is published by one pointer
//! swap; caches and tables are only ever extended by complete entries), so the data behind a
//! poisoned lock is still valid: the next caller takes it as it is instead of panicking in
//! turn, and one panicking request (caught and reported by the adapters) cannot take the
//! service down with it.

use std::sync::{Mutex, MutexGuard, RwLock, RwLockReadGuard, RwLockWriteGuard};

/// Locks a mutex, poisoned or not.
pub fn lock<T: ?Sized>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Takes a read lock, poisoned or not.
pub fn read<T: ?Sized>(l: &RwLock<T>) -> RwLockReadGuard<'_, T> {
    l.read().unwrap_or_else(|e| e.into_inner())
}

/// Takes a write lock, poisoned or not.
pub fn write<T: ?Sized>(l: &RwLock<T>) -> RwLockWriteGuard<'_, T> {
    l.write().unwrap_or_else(|e| e.into_inner())
}
