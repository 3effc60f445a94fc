//! The tables of a search, handed from one search to the next on the same thread: a planner
//! asks thousands of questions, and most of a small search's cost would otherwise be growing
//! and freeing the same vectors and maps.

use super::bits::Bits;
use super::evals::Arenas;
use super::matcher::LocalBits;
use super::pairs::Differences;
use super::search::{Entry, Key, Node};
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

/// A search's growable tables.
#[derive(Default)]
pub(crate) struct Buffers {
    pub keys: Vec<Key>,
    pub key_ids: FxHashMap<Key, u32>,
    pub nodes: Vec<Node>,
    pub by_set: FxHashMap<u64, u32>,
    pub sets: Vec<u32>,
    pub heap: BinaryHeap<Reverse<Entry>>,
    pub scratch: Vec<(u32, f64)>,
    pub child_set: Vec<u32>,
    pub members: Vec<usize>,
    pub pairs: Differences,
    pub local_bits: LocalBits,
    pub arenas: Arenas,
    /// The lower bound's ways out, by cost: (cost, which way).
    pub ways: Vec<(f64, usize)>,
    /// The lower bound's ways out beyond the target's candidates: (cost, who is not ruled
    /// out by it; `None`: nobody).
    pub extra_ways: Vec<(f64, Option<Arc<Bits>>)>,
}

const KEEP: usize = 4;

thread_local! {
    static POOL: RefCell<Vec<Buffers>> = const { RefCell::new(Vec::new()) };
}

impl Buffers {
    /// Empty tables, reusing a previous search's capacity when there is one.
    pub(crate) fn take() -> Buffers {
        POOL.with(|p| p.borrow_mut().pop())
            .unwrap_or_else(|| Buffers {
                keys: Vec::with_capacity(32),
                key_ids: FxHashMap::with_capacity_and_hasher(32, Default::default()),
                nodes: Vec::with_capacity(32),
                by_set: FxHashMap::with_capacity_and_hasher(32, Default::default()),
                sets: Vec::with_capacity(128),
                heap: BinaryHeap::with_capacity(32),
                scratch: Vec::with_capacity(32),
                members: Vec::with_capacity(32),
                ..Buffers::default()
            })
    }

    /// Clears the tables and keeps them for the next search of this thread.
    pub(crate) fn give(mut self) {
        self.keys.clear();
        self.key_ids.clear();
        self.nodes.clear();
        self.by_set.clear();
        self.sets.clear();
        self.heap.clear();
        self.scratch.clear();
        self.child_set.clear();
        self.members.clear();
        self.pairs.clear();
        self.local_bits.clear();
        self.arenas.clear();
        self.ways.clear();
        self.extra_ways.clear();
        // a search that grew very large does not pin its memory
        if self.nodes.capacity() > 4096
            || self.sets.capacity() > 65536
            || self.arenas.bits_kept() > 4096
        {
            return;
        }
        POOL.with(|p| {
            let mut p = p.borrow_mut();
            if p.len() < KEEP {
                p.push(self);
            }
        });
    }
}
