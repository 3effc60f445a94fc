//! A table whose entries are computed on first use, shared by the searches on one snapshot
//! without a lock: storage comes in chunks of [`CHUNK`] entries allocated when first touched,
//! so a table over a large world that a search reads sparsely stays small.

use std::sync::OnceLock;

/// Entries per chunk.
const CHUNK: usize = 64;

/// [`CHUNK`] consecutive entries.
type Chunk<T> = Box<[OnceLock<T>]>;

/// `len` entries of `T`, each computed once by the first reader that needs it.
#[derive(Debug)]
pub struct LazyTable<T> {
    chunks: Box<[OnceLock<Chunk<T>>]>,
}

impl<T> LazyTable<T> {
    /// A table of `len` entries, none computed.
    pub fn new(len: usize) -> LazyTable<T> {
        LazyTable {
            chunks: (0..len.div_ceil(CHUNK)).map(|_| OnceLock::new()).collect(),
        }
    }

    /// Entry `i`, computed by `make` if no one has yet. Panics if `i` is out of range.
    #[inline]
    pub fn get_or_init(&self, i: usize, make: impl FnOnce() -> T) -> &T {
        let chunk =
            self.chunks[i / CHUNK].get_or_init(|| (0..CHUNK).map(|_| OnceLock::new()).collect());
        chunk[i % CHUNK].get_or_init(make)
    }
}

#[cfg(test)]
mod tests {
    use super::LazyTable;
    use std::cell::Cell;

    #[test]
    fn entries_are_computed_once_and_chunks_only_when_touched() {
        let t: LazyTable<usize> = LazyTable::new(200);
        let calls = Cell::new(0);
        let make = |v: usize| {
            calls.set(calls.get() + 1);
            v * 2
        };
        assert_eq!(*t.get_or_init(130, || make(130)), 260);
        assert_eq!(*t.get_or_init(130, || make(999)), 260);
        assert_eq!(*t.get_or_init(199, || make(199)), 398);
        assert_eq!(calls.get(), 2);
        let touched = t.chunks.iter().filter(|c| c.get().is_some()).count();
        assert_eq!(touched, 2, "entries 130 and 199 lie in chunks 2 and 3 only");
    }
}
