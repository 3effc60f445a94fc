//! A persistent, copy-on-write table indexed by [`TermId`]: the structure that makes forks
//! and overlays cheap.
//!
//! Two levels: a vector of shared chunks of 64 shared records. Cloning a table copies one
//! pointer per chunk; changing a record copies that record and its chunk, nothing else.
//!
//! A table can also keep a *journal* of what a stretch of writes touched (the record each id
//! held before its first write in the stretch), so that a writer learns which records changed
//! at the cost of what it wrote, without cloning the table to compare against.

use crate::vocab::TermId;
use rustc_hash::FxHashMap;
use std::sync::Arc;

const CHUNK_BITS: usize = 6;
const CHUNK: usize = 1 << CHUNK_BITS;

type Chunk<T> = [Option<Arc<T>>; CHUNK];

/// A copy-on-write map from dense ids to records.
#[derive(Debug)]
pub(crate) struct Table<T> {
    chunks: Vec<Option<Arc<Chunk<T>>>>,
    /// While a journal is open: each id written since, with the record it held before.
    journal: Option<FxHashMap<TermId, Option<Arc<T>>>>,
}

/// The records a stretch of writes touched, each with what it held before (see
/// [`Table::open_journal`]).
pub(crate) type Journal<T> = FxHashMap<TermId, Option<Arc<T>>>;

impl<T> Clone for Table<T> {
    /// A copy of the records; an open journal stays with the original.
    fn clone(&self) -> Self {
        Table {
            chunks: self.chunks.clone(),
            journal: None,
        }
    }
}

impl<T> Default for Table<T> {
    fn default() -> Self {
        Table {
            chunks: Vec::new(),
            journal: None,
        }
    }
}

impl<T: Clone + Default> Table<T> {
    /// The record of an id, if any.
    #[inline]
    pub(crate) fn get(&self, id: TermId) -> Option<&T> {
        let i = id.index();
        self.chunks
            .get(i >> CHUNK_BITS)?
            .as_ref()?
            .get(i & (CHUNK - 1))?
            .as_deref()
    }

    /// The record of an id for writing, created empty when absent. Copies on write.
    pub(crate) fn get_mut(&mut self, id: TermId) -> &mut T {
        let i = id.index();
        let c = i >> CHUNK_BITS;
        if self.chunks.len() <= c {
            self.chunks.resize_with(c + 1, || None);
        }
        let chunk = self.chunks[c].get_or_insert_with(|| Arc::new(std::array::from_fn(|_| None)));
        let slot = &mut Arc::make_mut(chunk)[i & (CHUNK - 1)];
        if let Some(journal) = &mut self.journal {
            journal.entry(id).or_insert_with(|| slot.clone());
        }
        Arc::make_mut(slot.get_or_insert_with(|| Arc::new(T::default())))
    }

    /// Starts recording which ids the following writes touch (a journal already open is
    /// discarded).
    pub(crate) fn open_journal(&mut self) {
        self.journal = Some(FxHashMap::default());
    }

    /// Ends the journal: every id written since [`Table::open_journal`], with the record it
    /// held before (`None` when it had none). Empty when no journal was open.
    pub(crate) fn close_journal(&mut self) -> Journal<T> {
        self.journal.take().unwrap_or_default()
    }

    /// The ids of a closed journal whose records differ now from before (by pointer: a record
    /// written is a new one), with both records, in id order.
    pub(crate) fn changed_since<'a>(
        &'a self,
        journal: &'a Journal<T>,
    ) -> impl Iterator<Item = (TermId, Option<&'a T>, Option<&'a T>)> + 'a {
        let mut ids: Vec<TermId> = journal.keys().copied().collect();
        ids.sort_unstable();
        ids.into_iter().filter_map(move |id| {
            let before = journal[&id].as_deref();
            let now = self.get(id);
            let same = match (before, now) {
                (Some(a), Some(b)) => std::ptr::eq(a, b),
                (None, None) => true,
                _ => false,
            };
            (!same).then_some((id, before, now))
        })
    }

    /// Removes the record of an id (nothing when absent), and its chunk when that was the
    /// chunk's last record: a table holds what its records hold, not every id it ever had.
    pub(crate) fn remove(&mut self, id: TermId) {
        let i = id.index();
        let c = i >> CHUNK_BITS;
        let Some(Some(chunk)) = self.chunks.get_mut(c) else {
            return;
        };
        let Some(record) = &chunk[i & (CHUNK - 1)] else {
            return;
        };
        if let Some(journal) = &mut self.journal {
            journal.entry(id).or_insert_with(|| Some(record.clone()));
        }
        Arc::make_mut(chunk)[i & (CHUNK - 1)] = None;
        if chunk.iter().all(Option::is_none) {
            self.chunks[c] = None;
            while self.chunks.last().is_some_and(Option::is_none) {
                self.chunks.pop();
            }
        }
    }

    /// The ids whose records differ between `self` and `other` (a table derived from it),
    /// with both records: shared chunks and shared records are skipped by pointer, so the cost
    /// follows what was copied since the clone, not the table's size.
    pub(crate) fn changed<'a>(
        &'a self,
        other: &'a Table<T>,
    ) -> impl Iterator<Item = (TermId, Option<&'a T>, Option<&'a T>)> + 'a {
        let chunks = self.chunks.len().max(other.chunks.len());
        (0..chunks).flat_map(move |c| {
            let a = self.chunks.get(c).and_then(|x| x.as_ref());
            let b = other.chunks.get(c).and_then(|x| x.as_ref());
            let same = match (a, b) {
                (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                (None, None) => true,
                _ => false,
            };
            let slots = if same { 0 } else { CHUNK };
            (0..slots).filter_map(move |j| {
                let x = a.and_then(|a| a[j].as_ref());
                let y = b.and_then(|b| b[j].as_ref());
                let differ = match (x, y) {
                    (Some(x), Some(y)) => !Arc::ptr_eq(x, y),
                    (None, None) => false,
                    _ => true,
                };
                differ.then(|| {
                    (
                        TermId::from_index((c << CHUNK_BITS) | j),
                        x.map(|r| &**r),
                        y.map(|r| &**r),
                    )
                })
            })
        })
    }

    /// True when two tables share the record of `id` (no copy happened since a clone).
    #[cfg(test)]
    pub(crate) fn shares(&self, other: &Table<T>, id: TermId) -> bool {
        let i = id.index();
        let get = |t: &Table<T>| {
            t.chunks
                .get(i >> CHUNK_BITS)
                .and_then(|c| c.as_ref())
                .and_then(|c| c[i & (CHUNK - 1)].clone())
        };
        match (get(self), get(other)) {
            (Some(a), Some(b)) => Arc::ptr_eq(&a, &b),
            (None, None) => true,
            _ => false,
        }
    }

    /// Every (id, record), in id order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = (TermId, &T)> + '_ {
        self.chunks.iter().enumerate().flat_map(|(c, chunk)| {
            chunk.iter().flat_map(move |chunk| {
                chunk.iter().enumerate().filter_map(move |(j, slot)| {
                    slot.as_deref()
                        .map(|r| (TermId::from_index((c << CHUNK_BITS) | j), r))
                })
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn copy_on_write_keeps_the_original() {
        let mut a: Table<Vec<u32>> = Table::default();
        a.get_mut(TermId(3)).push(1);
        a.get_mut(TermId(700)).push(2);
        let mut b = a.clone();
        b.get_mut(TermId(3)).push(9);
        assert_eq!(a.get(TermId(3)), Some(&vec![1]));
        assert_eq!(b.get(TermId(3)), Some(&vec![1, 9]));
        assert!(a.shares(&b, TermId(700)));
        assert!(!a.shares(&b, TermId(3)));
        assert_eq!(a.get(TermId(4)), None);
        let ids: Vec<u32> = b.iter().map(|(i, _)| i.0).collect();
        assert_eq!(ids, vec![3, 700]);
        let changed: Vec<_> = a.changed(&b).map(|(i, x, y)| (i.0, x, y)).collect();
        assert_eq!(changed, vec![(3, Some(&vec![1]), Some(&vec![1, 9]))]);
        b.get_mut(TermId(5000)).push(4);
        let changed: Vec<u32> = a.changed(&b).map(|(i, ..)| i.0).collect();
        assert_eq!(changed, vec![3, 5000]);
    }

    #[test]
    fn a_journal_names_what_was_written_since_it_opened() {
        let mut a: Table<Vec<u32>> = Table::default();
        a.get_mut(TermId(3)).push(1);
        a.get_mut(TermId(700)).push(2);
        let published = a.clone();
        a.open_journal();
        a.get_mut(TermId(3)).push(9);
        a.get_mut(TermId(3)).push(10);
        a.get_mut(TermId(5000)).push(4);
        let copy = a.clone();
        let journal = a.close_journal();
        let since: Vec<_> = a
            .changed_since(&journal)
            .map(|(i, x, y)| (i.0, x, y))
            .collect();
        let against_clone: Vec<_> = published.changed(&a).map(|(i, x, y)| (i.0, x, y)).collect();
        assert_eq!(since, against_clone);
        assert_eq!(
            since,
            vec![
                (3, Some(&vec![1]), Some(&vec![1, 9, 10])),
                (5000, None, Some(&vec![4]))
            ]
        );
        // the clone took no journal with it, and a closed journal records nothing more
        let mut copy = copy;
        assert!(copy.close_journal().is_empty());
        a.get_mut(TermId(700)).push(5);
        assert!(a.close_journal().is_empty());
    }

    #[test]
    fn a_removed_record_goes_with_its_chunk_and_the_copy_keeps_it() {
        let mut a: Table<Vec<u32>> = Table::default();
        a.get_mut(TermId(3)).push(1);
        a.get_mut(TermId(4)).push(2);
        a.get_mut(TermId(700)).push(3);
        let mut b = a.clone();
        b.remove(TermId(700));
        b.remove(TermId(3));
        b.remove(TermId(9));
        assert_eq!(b.iter().map(|(i, _)| i.0).collect::<Vec<_>>(), vec![4]);
        assert_eq!(b.chunks.len(), 1, "the emptied last chunk is gone");
        assert_eq!(a.get(TermId(700)), Some(&vec![3]));
        let changed: Vec<u32> = a.changed(&b).map(|(i, ..)| i.0).collect();
        assert_eq!(changed, vec![3, 700]);
        b.remove(TermId(4));
        assert!(b.chunks.is_empty());
    }
}
