//! Reclaiming the permanent terms no agent uses any more, without ever freeing one that
//! something can still read.
//!
//! A term id can be held by:
//! - **an agent's current snapshot**: a sweep collects every id of every agent's current
//!   snapshot (`kb::sweep`) and retires only the others;
//! - **a write or an overlay being built**: its [`Stage`](super::Stage) *pins* every term it
//!   looks up or interns, existing ones too, until it ends, and a sweep never retires a
//!   pinned term; a write publishes before its stage ends, so its terms are then in a current
//!   snapshot;
//! - **an older snapshot, and whatever a reader looked up while holding one**: every snapshot
//!   holds the [`Epoch`] it was built in (a write's successor its base's), and a term retired
//!   by the sweep that ended epoch `k` is freed only when epoch `k` is gone — when every
//!   snapshot of epoch `k` or earlier is dropped (an epoch holds the next one, so an earlier
//!   one keeps it). A reader takes its snapshot before it looks names up, so a sweep that
//!   retires a term it found comes after its snapshot's epoch began;
//! - **a term retired but not yet freed, found again**: looking it up or interning it takes
//!   it back (under the table's lock, which the freeing takes too).
//!
//! The vocabulary the core names itself (`Voc`, and the RDF, RDFS, OWL, XSD, SWRL and
//! `http://kbreg.org/space#` namespaces) is never retired: the reasoner and the spatial
//! derivation keep such ids in structures built once per schema.

use super::{Interner, InternerInner, STAGES, TermData, TermId};
use crate::vocab::Voc;
use rustc_hash::FxHashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// A sweep runs once the table holds this many terms more than after the last one (and a
/// quarter more).
const MIN_GROWTH: usize = 1024;

/// The ids of epochs that are gone, by the sweep that retired them, waiting to be freed at
/// the next write to the table.
type Gone = Arc<Mutex<Vec<(u64, Vec<TermId>)>>>;

/// The reclaiming side of an interner.
#[derive(Default)]
pub(super) struct Reclaim {
    state: Mutex<State>,
    /// How many terms are retired: a lookup outside a stage reads only this when it is 0.
    retired: AtomicUsize,
    gone: Gone,
    /// The epoch new snapshots begin in (made at the first call).
    current: Mutex<Option<Arc<Epoch>>>,
}

#[derive(Default)]
struct State {
    /// Terms the open stages looked up or interned, with how many stages pin each.
    pins: FxHashMap<TermId, u32>,
    /// Retired terms, with the sweep that retired them.
    retired: FxHashMap<TermId, u64>,
    /// Sweeps so far.
    sweeps: u64,
    /// Terms the last sweep kept (in use, not retired).
    swept_at: usize,
}

/// A stretch of time between two sweeps. A snapshot holds the epoch it was built in; the
/// terms the sweep that ends an epoch retires are freed when the epoch is gone.
pub(crate) struct Epoch {
    /// The sweep that ends it (and its number).
    sweep: u64,
    /// The terms that sweep retired.
    retired: Mutex<Vec<TermId>>,
    /// The epoch after it, kept alive by it.
    next: Mutex<Option<Arc<Epoch>>>,
    gone: Gone,
}

impl Epoch {
    fn new(sweep: u64, gone: Gone) -> Epoch {
        Epoch {
            sweep,
            retired: Mutex::new(Vec::new()),
            next: Mutex::new(None),
            gone,
        }
    }

    fn hand_over(&self) {
        let ids = std::mem::take(&mut *crate::sync::lock(&self.retired));
        if !ids.is_empty() {
            crate::sync::lock(&self.gone).push((self.sweep, ids));
        }
    }
}

impl std::fmt::Debug for Epoch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Epoch({})", self.sweep)
    }
}

impl Drop for Epoch {
    fn drop(&mut self) {
        self.hand_over();
        // the epochs only this one kept, one after the other (a chain can be long)
        let mut next = crate::sync::lock(&self.next).take();
        while let Some(epoch) = next {
            let Some(epoch) = Arc::into_inner(epoch) else {
                break;
            };
            next = crate::sync::lock(&epoch.next).take();
        }
    }
}

/// What a sweep did: the epoch it ended (freeing its terms once dropped by everyone) and the
/// one it began.
pub(crate) struct Sweep {
    /// The epoch the sweep ended.
    pub ended: Arc<Epoch>,
    /// The epoch it began, for the agents' current snapshots.
    pub begun: Arc<Epoch>,
    /// How many terms it retired.
    pub retired: usize,
}

/// True for the vocabulary the core names itself (never retired).
pub(crate) fn kept(data: &TermData) -> bool {
    use crate::reason::rl::words::{SWRL, SWRLB};
    let TermData::Iri(iri) = data else {
        return false;
    };
    matches!(crate::vocab::classify(iri), crate::vocab::Named::Vocab(_))
        || [SWRL, SWRLB, crate::space::NS]
            .iter()
            .any(|ns| iri.starts_with(ns))
}

impl Interner {
    /// The epoch snapshots built now begin in.
    pub(crate) fn epoch(&self) -> Arc<Epoch> {
        let mut current = crate::sync::lock(&self.reclaim.current);
        current
            .get_or_insert_with(|| Arc::new(Epoch::new(0, self.reclaim.gone.clone())))
            .clone()
    }

    /// A term was found or interned (the caller holds the table's lock): pinned when a
    /// stage is open on the thread, taken back when it was retired.
    pub(super) fn touch(&self, id: TermId) {
        let fresh_pin = STAGES.with(|s| match s.borrow().last() {
            Some(open) if open.interner == self.address() => !open.pinned.contains(&id),
            _ => false,
        });
        if !fresh_pin && self.reclaim.retired.load(Ordering::Acquire) == 0 {
            return;
        }
        let mut state = crate::sync::lock(&self.reclaim.state);
        if state.retired.remove(&id).is_some() {
            self.reclaim.retired.fetch_sub(1, Ordering::AcqRel);
        }
        if fresh_pin {
            STAGES.with(|s| {
                if let Some(open) = s.borrow_mut().last_mut() {
                    open.pinned.insert(id);
                }
            });
            *state.pins.entry(id).or_default() += 1;
        }
    }

    /// Takes a stage's pins back.
    pub(super) fn unpin(&self, pinned: &rustc_hash::FxHashSet<TermId>) {
        if pinned.is_empty() {
            return;
        }
        let mut state = crate::sync::lock(&self.reclaim.state);
        for id in pinned {
            if let Some(n) = state.pins.get_mut(id) {
                *n -= 1;
                if *n == 0 {
                    state.pins.remove(id);
                }
            }
        }
    }

    /// Frees the retired terms of the epochs that are gone (the caller holds the write
    /// lock), unless they were taken back since.
    pub(super) fn free_gone(&self, w: &mut InternerInner) {
        let gone = std::mem::take(&mut *crate::sync::lock(&self.reclaim.gone));
        if gone.is_empty() {
            return;
        }
        let mut state = crate::sync::lock(&self.reclaim.state);
        for (sweep, ids) in gone {
            for id in ids {
                if state.retired.get(&id) == Some(&sweep) {
                    state.retired.remove(&id);
                    w.free_slot(id);
                }
            }
        }
        self.reclaim
            .retired
            .store(state.retired.len(), Ordering::Release);
    }

    /// Frees what the epochs that are gone retired (see the module's documentation).
    pub(crate) fn free_retired(&self) {
        let mut w = crate::sync::write(&self.inner);
        self.free_gone(&mut w);
    }

    /// True when the terms in use and not retired grew by a quarter (and at least 1,024)
    /// since the last sweep kept its own: retired terms an older snapshot still holds do
    /// not count, so they call for no new sweep.
    pub(crate) fn sweep_due(&self) -> bool {
        let r = self.read();
        let state = crate::sync::lock(&self.reclaim.state);
        let kept = r.terms.len() - r.free.len() - state.retired.len();
        kept >= state.swept_at + (state.swept_at / 4).max(MIN_GROWTH)
    }

    /// Retires every term that is not `live` (by index; ids beyond it count as live), nor
    /// tentative, pinned, retired already or the core's vocabulary, and takes back the live
    /// ones that were retired. The caller collected `live` from every agent's current
    /// snapshot while no snapshot could be published, and re-tags those snapshots with the
    /// returned epoch.
    pub(crate) fn sweep(&self, live: &[bool]) -> Sweep {
        let mut w = crate::sync::write(&self.inner);
        self.free_gone(&mut w);
        let mut state = crate::sync::lock(&self.reclaim.state);
        let sweep = state.sweeps;
        state.sweeps += 1;
        let is_live = |id: TermId| live.get(id.index()).copied().unwrap_or(true);
        state.retired.retain(|id, _| !is_live(*id));
        let mut free = vec![false; w.terms.len()];
        for id in &w.free {
            free[id.index()] = true;
        }
        let mut retired = Vec::new();
        for (i, data) in w.terms.iter().enumerate().skip(Voc::ALL.len()) {
            let id = TermId::from_index(i);
            if free[i]
                || is_live(id)
                || w.tentative.contains_key(&id)
                || state.pins.contains_key(&id)
                || state.retired.contains_key(&id)
                || kept(data)
            {
                continue;
            }
            retired.push(id);
        }
        for id in &retired {
            state.retired.insert(*id, sweep);
        }
        self.reclaim
            .retired
            .store(state.retired.len(), Ordering::Release);
        state.swept_at = w.terms.len() - w.free.len() - state.retired.len();
        let gone = &self.reclaim.gone;
        let begun = Arc::new(Epoch::new(sweep + 1, gone.clone()));
        let ended = crate::sync::lock(&self.reclaim.current)
            .replace(begun.clone())
            .unwrap_or_else(|| Arc::new(Epoch::new(sweep, gone.clone())));
        let count = retired.len();
        *crate::sync::lock(&ended.retired) = retired;
        *crate::sync::lock(&ended.next) = Some(begun.clone());
        Sweep {
            ended,
            begun,
            retired: count,
        }
    }

    /// How many terms are retired and not yet freed (some snapshot older than their sweep
    /// lives).
    pub fn retired(&self) -> usize {
        self.reclaim.retired.load(Ordering::Acquire)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn named(i: &Interner, name: &str) -> TermId {
        i.iri(&crate::vocab::kb_iri(name))
    }

    /// Nothing of the table is live: every term not pinned, tentative or vocabulary goes.
    fn sweep_all(i: &Interner) -> Sweep {
        i.sweep(&vec![false; i.len()])
    }

    #[test]
    fn a_retired_term_is_freed_only_when_its_epoch_is_gone() {
        let i = Arc::new(Interner::new());
        let x = named(&i, "x");
        let held = i.epoch();
        let sweep = sweep_all(&i);
        assert_eq!(sweep.retired, 1);
        drop(sweep);
        i.free_retired();
        assert_eq!(&*i.display(x), "x", "an older epoch is held");
        assert_eq!(i.retired(), 1);
        drop(held);
        i.free_retired();
        assert_eq!(i.retired(), 0);
        assert_eq!(i.live(), Voc::ALL.len());
        let y = named(&i, "y");
        assert_eq!(y, x, "the slot is reused");
        assert_eq!(i.resolve("x"), Err(crate::vocab::NameError::Unknown));
    }

    #[test]
    fn looking_a_retired_term_up_takes_it_back() {
        let i = Arc::new(Interner::new());
        let x = named(&i, "x");
        let held = i.epoch();
        let first = sweep_all(&i);
        assert_eq!(i.find_name("x"), Some(x));
        assert_eq!(i.retired(), 0);
        // retired again by a later sweep: the first epoch's end does not free it
        let later = i.epoch();
        let second = sweep_all(&i);
        assert_eq!(second.retired, 1);
        drop((first, held));
        i.free_retired();
        assert_eq!(&*i.display(x), "x");
        drop((second, later));
        i.free_retired();
        assert_eq!(i.find_name("x"), None);
    }

    #[test]
    fn a_stage_pins_every_term_it_finds_until_it_ends() {
        let i = Arc::new(Interner::new());
        let x = named(&i, "x");
        let stage = i.stage();
        assert_eq!(i.resolve("x"), Ok(x));
        let fresh = named(&i, "fresh");
        assert_eq!(sweep_all(&i).retired, 0, "found and made by an open stage");
        stage.commit();
        assert_eq!(sweep_all(&i).retired, 2);
        i.free_retired();
        assert_eq!(i.live(), Voc::ALL.len());
        assert!(fresh.index() >= Voc::ALL.len());
    }

    #[test]
    fn a_sweep_is_due_when_the_kept_terms_grew_by_a_quarter() {
        let i = Arc::new(Interner::new());
        for n in 0..4_000 {
            named(&i, &format!("kept_{n}"));
        }
        assert!(i.sweep_due(), "never swept");
        let mut live = vec![false; i.len()];
        live.iter_mut()
            .take(Voc::ALL.len() + 3_000)
            .for_each(|l| *l = true);
        let held = i.epoch();
        let _ = i.sweep(&live);
        assert_eq!(i.retired(), 1_000);
        // the 1,000 retired terms an old snapshot holds are no growth
        assert!(!i.sweep_due());
        for n in 0..1_023 {
            named(&i, &format!("new_{n}"));
        }
        assert!(!i.sweep_due(), "3,000 kept + 1,023: not yet");
        named(&i, "one_more");
        assert!(i.sweep_due());
        drop(held);
    }

    #[test]
    fn the_vocabulary_is_never_retired() {
        let i = Arc::new(Interner::new());
        i.iri(&format!("{}hasKey", crate::vocab::OWL));
        i.iri(&format!("{}Imp", crate::reason::rl::words::SWRL));
        i.iri(&format!("{}isAbove", crate::space::NS));
        assert_eq!(sweep_all(&i).retired, 0);
    }

    #[test]
    fn a_long_chain_of_epochs_ends_without_recursion() {
        let i = Arc::new(Interner::new());
        let held = i.epoch();
        for n in 0..100_000 {
            named(&i, &format!("t{}", n % 4));
            let _ = sweep_all(&i);
        }
        // the 100,000 epochs end one after the other when the first is dropped
        drop(held);
        i.free_retired();
        assert_eq!(i.retired(), 0);
        assert_eq!(i.live(), Voc::ALL.len());
    }
}
