//! The world's term table: interns names and literals to dense [`TermId`]s, shared by every
//! agent of a world so that an id means the same term in every agent, fork and overlay.
//!
//! Terms are *permanent* once a published write uses them. Terms that only a hypothetical
//! state or a refused write named are *tentative*: they are interned while a [`Stage`] is
//! open on the thread, and given back when nothing holds them any more — when the stage
//! drops without [`Stage::commit`], or when the last clone of the overlay that kept them
//! ([`Stage::keep`], a [`Tentative`]) drops. Their ids are reused. So a planner sending
//! thousands of overlays with fresh names, or a client whose writes are refused, does not
//! grow the table for ever. Permanent terms are never reclaimed (a world's table is bounded
//! by the distinct names its published writes ever used).

use super::{Literal, TermData, TermId};
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::fmt;
use std::sync::{Arc, RwLock};

/// The world's term table.
#[derive(Default)]
pub struct Interner {
    inner: RwLock<InternerInner>,
}

#[derive(Default)]
struct InternerInner {
    terms: Vec<TermData>,
    index: FxHashMap<TermData, TermId>,
    /// Tentative terms, with how many stages or overlays hold each.
    tentative: FxHashMap<TermId, u32>,
    /// Slots of given-back terms, reused first.
    free: Vec<TermId>,
}

/// Reads names from an [`Interner`] under one lock.
pub struct NameReader<'a>(std::sync::RwLockReadGuard<'a, InternerInner>);

impl NameReader<'_> {
    /// The local name of an id (for a literal, its lexical form).
    pub fn display(&self, id: TermId) -> Arc<str> {
        match &self.0.terms[id.index()] {
            TermData::Name(n) => n.clone(),
            TermData::Literal(l) => l.value.clone(),
        }
    }
}

impl fmt::Debug for Interner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Interner({} terms)", self.len())
    }
}

thread_local! {
    /// The stages open on this thread, innermost last: (interner address, terms it made).
    static STAGES: RefCell<Vec<(usize, Vec<TermId>)>> = const { RefCell::new(Vec::new()) };
}

impl Interner {
    /// An empty interner.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of slots (the bound of every id; given-back slots included).
    pub fn len(&self) -> usize {
        self.read().terms.len()
    }

    /// Number of terms in use (permanent and tentative).
    pub fn live(&self) -> usize {
        let r = self.read();
        r.terms.len() - r.free.len()
    }

    /// True when nothing is interned yet.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn read(&self) -> std::sync::RwLockReadGuard<'_, InternerInner> {
        crate::sync::read(&self.inner)
    }

    fn address(&self) -> usize {
        std::ptr::from_ref(self) as usize
    }

    /// Interns a term, returning its id: tentatively while a [`Stage`] of this interner is
    /// open on the thread, permanently otherwise.
    pub fn intern(&self, data: TermData) -> TermId {
        let staged = STAGES.with(|s| s.borrow().last().is_some_and(|(a, _)| *a == self.address()));
        if !staged {
            let r = self.read();
            if let Some(id) = r.index.get(&data)
                && !r.tentative.contains_key(id)
            {
                return *id;
            }
        }
        let mut w = crate::sync::write(&self.inner);
        let id = match w.index.get(&data) {
            Some(id) => *id,
            None => {
                let id = match w.free.pop() {
                    Some(id) => {
                        w.terms[id.index()] = data.clone();
                        id
                    }
                    None => {
                        let id = TermId::from_index(w.terms.len());
                        w.terms.push(data.clone());
                        id
                    }
                };
                w.index.insert(data, id);
                if staged {
                    w.tentative.insert(id, 0);
                }
                id
            }
        };
        if staged {
            if let Some(holders) = w.tentative.get_mut(&id) {
                *holders += 1;
                STAGES.with(|s| {
                    if let Some((_, made)) = s.borrow_mut().last_mut() {
                        made.push(id);
                    }
                });
            }
        } else {
            // a permanent use makes a tentative term permanent
            w.tentative.remove(&id);
        }
        id
    }

    /// Interns a local name.
    pub fn name(&self, name: &str) -> TermId {
        self.intern(TermData::Name(name.into()))
    }

    /// Interns a literal.
    pub fn literal(&self, lit: Literal) -> TermId {
        self.intern(TermData::Literal(lit))
    }

    /// The id of a local name, if interned.
    pub fn find_name(&self, name: &str) -> Option<TermId> {
        self.read().index.get(&TermData::Name(name.into())).copied()
    }

    /// The id of a term, if interned.
    pub fn find(&self, data: &TermData) -> Option<TermId> {
        self.read().index.get(data).copied()
    }

    /// What an id stands for.
    pub fn get(&self, id: TermId) -> TermData {
        self.read().terms[id.index()].clone()
    }

    /// The local name of an id (for a literal, its lexical form).
    pub fn display(&self, id: TermId) -> Arc<str> {
        self.names().display(id)
    }

    /// A view for reading many names under one lock (writers wait while it lives).
    pub fn names(&self) -> NameReader<'_> {
        NameReader(self.read())
    }

    /// True when the id is a literal.
    pub fn is_literal(&self, id: TermId) -> bool {
        matches!(self.read().terms[id.index()], TermData::Literal(_))
    }

    /// Opens a stage on this thread: the terms interned until it ends are tentative (see the
    /// module's documentation). Stages nest; each keeps what was interned while it was the
    /// innermost.
    pub fn stage(self: &Arc<Interner>) -> Stage {
        STAGES.with(|s| s.borrow_mut().push((self.address(), Vec::new())));
        Stage {
            interner: Arc::clone(self),
            open: true,
        }
    }

    /// Makes tentative terms permanent.
    fn make_permanent(&self, ids: &[TermId]) {
        if ids.is_empty() {
            return;
        }
        let mut w = crate::sync::write(&self.inner);
        for id in ids {
            w.tentative.remove(id);
        }
    }

    /// Gives back one hold on each tentative term; a term nothing holds is freed.
    fn release(&self, ids: &[TermId]) {
        if ids.is_empty() {
            return;
        }
        let mut w = crate::sync::write(&self.inner);
        for id in ids {
            let Some(holders) = w.tentative.get_mut(id) else {
                continue; // made permanent since
            };
            *holders -= 1;
            if *holders == 0 {
                w.tentative.remove(id);
                let data = std::mem::replace(&mut w.terms[id.index()], TermData::Name("".into()));
                w.index.remove(&data);
                w.free.push(*id);
            }
        }
    }
}

/// The terms interned on this thread while it is open are tentative; see [`Interner::stage`].
/// Dropped without [`Stage::commit`] or [`Stage::keep`], it gives them back.
#[must_use = "a stage gives its terms back when dropped"]
pub struct Stage {
    interner: Arc<Interner>,
    open: bool,
}

impl Stage {
    /// Ends the stage; its terms become permanent (a write that used them was published).
    pub fn commit(mut self) {
        let made = self.close();
        self.interner.make_permanent(&made);
    }

    /// Ends the stage; its terms stay tentative, held by the returned guard (an overlay keeps
    /// it for as long as it lives). `None` when the stage made no term.
    pub fn keep(mut self) -> Option<Arc<Tentative>> {
        let made = self.close();
        (!made.is_empty()).then(|| {
            Arc::new(Tentative {
                interner: Arc::clone(&self.interner),
                ids: made,
            })
        })
    }

    fn close(&mut self) -> Vec<TermId> {
        self.open = false;
        let address = self.interner.address();
        STAGES.with(|s| {
            let mut stages = s.borrow_mut();
            let at = stages.iter().rposition(|(a, _)| *a == address);
            at.map(|i| stages.remove(i).1).unwrap_or_default()
        })
    }
}

impl Drop for Stage {
    fn drop(&mut self) {
        if self.open {
            let made = self.close();
            self.interner.release(&made);
        }
    }
}

/// Tentative terms kept alive by a hypothetical state; given back when it drops.
pub struct Tentative {
    interner: Arc<Interner>,
    ids: Vec<TermId>,
}

impl fmt::Debug for Tentative {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Tentative({} terms)", self.ids.len())
    }
}

impl Drop for Tentative {
    fn drop(&mut self) {
        self.interner.release(&self.ids);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dropped_stage_gives_its_terms_back_and_their_slots_are_reused() {
        let i = Arc::new(Interner::new());
        let cup = i.name("cup");
        {
            let _stage = i.stage();
            assert_eq!(i.name("cup"), cup, "existing terms are found, not made");
            i.name("fresh_1");
            i.name("fresh_2");
            assert_eq!(i.live(), 3);
        }
        assert_eq!(i.live(), 1);
        assert_eq!(i.find_name("fresh_1"), None);
        let again = i.name("other");
        assert!(again.index() < 3, "a freed slot is reused");
        assert_eq!(i.len(), 3);
        assert_eq!(&*i.display(cup), "cup");
    }

    #[test]
    fn committed_and_kept_terms_stay() {
        let i = Arc::new(Interner::new());
        let stage = i.stage();
        let a = i.name("a");
        stage.commit();
        let stage = i.stage();
        let b = i.name("b");
        let kept = stage.keep().expect("made a term");
        assert_eq!(i.live(), 2);
        // a permanent use of a kept term makes it permanent
        let stage = i.stage();
        assert_eq!(i.name("b"), b);
        drop(stage);
        assert_eq!(i.find_name("b"), Some(b), "still held by the overlay");
        drop(kept);
        assert_eq!(i.find_name("b"), None);
        assert_eq!(i.find_name("a"), Some(a));
    }

    #[test]
    fn two_holders_of_one_tentative_term() {
        let i = Arc::new(Interner::new());
        let s1 = i.stage();
        let x = i.name("x");
        let k1 = s1.keep().unwrap();
        let s2 = i.stage();
        assert_eq!(i.name("x"), x);
        let k2 = s2.keep().unwrap();
        drop(k1);
        assert_eq!(i.find_name("x"), Some(x));
        drop(k2);
        assert_eq!(i.find_name("x"), None);
        // outside any stage interning is permanent
        let y = i.name("y");
        let s = i.stage();
        drop(s);
        assert_eq!(i.find_name("y"), Some(y));
    }
}
