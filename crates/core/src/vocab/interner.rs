//! The world's term table: interns names and literals to dense [`TermId`]s, shared by every
//! agent of a world so that an id means the same term in every agent, fork and overlay.
//!
//! Terms are *permanent* once a published write uses them. Terms that only a hypothetical
//! state or a refused write named are *tentative*: they are interned while a [`Stage`] is
//! open on the thread, and given back when nothing holds them any more — when the stage
//! drops without [`Stage::commit`], or when the last clone of the overlay that kept them
//! ([`Stage::keep`], a [`Tentative`]) drops. Their ids are reused. So a planner sending
//! thousands of overlays with fresh names, or a client whose writes are refused, does not
//! grow the table for ever.
//!
//! Permanent terms no agent uses any more are reclaimed by a sweep ([`reclaim`]): a stage
//! *pins* every term it looks up or interns until it ends, and a term the sweep retires is
//! freed only once every snapshot older than the sweep is gone; looking a retired term up
//! takes it back.

use super::{KB_NS, Literal, TermData, TermId, Voc, display_name, is_absolute, local_name};
use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::fmt;
use std::sync::{Arc, RwLock};

pub(crate) mod reclaim;
pub(crate) use reclaim::Epoch;

/// The world's term table.
pub struct Interner {
    inner: RwLock<InternerInner>,
    reclaim: reclaim::Reclaim,
}

impl Default for Interner {
    fn default() -> Interner {
        let mut inner = InternerInner::default();
        // the vocabulary the snapshots expose has a fixed id in every world
        for v in Voc::ALL {
            let data = TermData::Iri(v.iri().into());
            let id = TermId::from_index(inner.terms.len());
            inner.shown.push(shown(&data));
            inner.terms.push(data.clone());
            inner.index.insert(data, id);
            debug_assert_eq!(id, v.id());
        }
        Interner {
            inner: RwLock::new(inner),
            reclaim: reclaim::Reclaim::default(),
        }
    }
}

#[derive(Default)]
struct InternerInner {
    terms: Vec<TermData>,
    /// How each term is shown (see [`NameReader::display`]), made once.
    shown: Vec<Arc<str>>,
    index: FxHashMap<TermData, TermId>,
    /// IRI terms by local name (vocabulary namespaces left out): how a bare name resolves.
    locals: FxHashMap<Arc<str>, Vec<TermId>>,
    /// Prefixes the loaded documents declared, for CURIEs in names.
    prefixes: FxHashMap<Arc<str>, Arc<str>>,
    /// IRIs that name documents (ontology headers, imports): found by IRI only, never by a
    /// bare local name (`…/files/attribute` is no rival of the class `…/attribute#attribute`).
    documents: rustc_hash::FxHashSet<Arc<str>>,
    /// Tentative terms, with how many stages or overlays hold each.
    tentative: FxHashMap<TermId, u32>,
    /// Slots of given-back terms, reused first.
    free: Vec<TermId>,
}

impl InternerInner {
    fn index_local(&mut self, data: &TermData, id: TermId) {
        if let TermData::Iri(iri) = data
            && self.documents.contains(iri)
        {
            return;
        }
        if let Some(key) = local_key(data) {
            self.locals.entry(key).or_default().push(id);
        }
    }

    /// Gives a term's slot back: its name is no longer found, the slot is reused first.
    fn free_slot(&mut self, id: TermId) {
        let data = std::mem::replace(&mut self.terms[id.index()], TermData::Blank("".into()));
        self.shown[id.index()] = "".into();
        self.unindex_local(&data, id);
        self.index.remove(&data);
        self.free.push(id);
    }

    fn unindex_local(&mut self, data: &TermData, id: TermId) {
        if let Some(key) = local_key(data)
            && let Some(ids) = self.locals.get_mut(&key)
        {
            ids.retain(|i| *i != id);
            if ids.is_empty() {
                self.locals.remove(&key);
            }
        }
    }
}

/// The local name an IRI term is found by, if any (not for the RDF/RDFS/OWL/XSD vocabulary).
fn local_key(data: &TermData) -> Option<Arc<str>> {
    let TermData::Iri(iri) = data else {
        return None;
    };
    if matches!(super::classify(iri), super::Named::Vocab(_)) {
        return None;
    }
    Some(display_name(iri).into())
}

/// Why a name does not resolve to one term.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum NameError {
    /// No term has that IRI or local name.
    Unknown,
    /// Several IRIs have that local name (sorted).
    Ambiguous(Vec<String>),
}

/// Reads names from an [`Interner`] under one lock.
pub struct NameReader<'a>(std::sync::RwLockReadGuard<'a, InternerInner>);

impl NameReader<'_> {
    /// How an id is shown: an IRI's local name, a blank node as `_:label`, a literal's
    /// lexical form.
    pub fn display(&self, id: TermId) -> Arc<str> {
        self.0.shown[id.index()].clone()
    }
}

/// How a term is shown: an IRI's local name, a blank node as `_:label`, a literal's lexical
/// form.
fn shown(data: &TermData) -> Arc<str> {
    match data {
        TermData::Iri(i) => display_name(i).into(),
        TermData::Blank(b) => format!("_:{b}").into(),
        TermData::Literal(l) => l.value.clone(),
    }
}

impl fmt::Debug for Interner {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Interner({} terms)", self.len())
    }
}

/// A stage open on a thread.
struct Open {
    /// The interner's address.
    interner: usize,
    /// The tentative terms it made (one hold on each).
    made: Vec<TermId>,
    /// Every term it looked up or interned, pinned (one pin on each) until it ends.
    pinned: rustc_hash::FxHashSet<TermId>,
}

thread_local! {
    /// The stages open on this thread, innermost last.
    static STAGES: RefCell<Vec<Open>> = const { RefCell::new(Vec::new()) };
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

    /// True when a stage of this interner is the innermost open on the thread.
    fn staged(&self) -> bool {
        STAGES.with(|s| {
            s.borrow()
                .last()
                .is_some_and(|o| o.interner == self.address())
        })
    }

    /// Interns a term, returning its id: tentatively while a [`Stage`] of this interner is
    /// open on the thread, permanently otherwise.
    pub fn intern(&self, data: TermData) -> TermId {
        let staged = self.staged();
        if !staged {
            let r = self.read();
            if let Some(id) = r.index.get(&data)
                && !r.tentative.contains_key(id)
            {
                self.touch(*id);
                return *id;
            }
        }
        let mut w = crate::sync::write(&self.inner);
        self.free_gone(&mut w);
        let id = match w.index.get(&data) {
            Some(id) => *id,
            None => {
                let id = match w.free.pop() {
                    Some(id) => {
                        w.terms[id.index()] = data.clone();
                        w.shown[id.index()] = shown(&data);
                        id
                    }
                    None => {
                        let id = TermId::from_index(w.terms.len());
                        w.terms.push(data.clone());
                        w.shown.push(shown(&data));
                        id
                    }
                };
                w.index_local(&data, id);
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
                    if let Some(open) = s.borrow_mut().last_mut() {
                        open.made.push(id);
                    }
                });
            }
        } else {
            // a permanent use makes a tentative term permanent
            w.tentative.remove(&id);
        }
        self.touch(id);
        id
    }

    /// Interns an IRI.
    pub fn iri(&self, iri: &str) -> TermId {
        self.intern(TermData::Iri(iri.into()))
    }

    /// Interns a blank node by its world-unique label.
    pub fn blank(&self, label: &str) -> TermId {
        self.intern(TermData::Blank(label.into()))
    }

    /// Interns a literal.
    pub fn literal(&self, lit: Literal) -> TermId {
        self.intern(TermData::Literal(lit))
    }

    /// The term a name stands for: an absolute IRI as it is, a CURIE of a declared prefix
    /// expanded, a `_:label` blank node, else a bare local name (or a dialect name, by its
    /// local name) — which must be the local name of exactly one IRI term.
    pub fn resolve(&self, name: &str) -> Result<TermId, NameError> {
        let r = self.read();
        let found = Self::resolve_in(&r, name)?;
        Ok(self.found(r, &[found])[0])
    }

    /// Terms a lookup found under `r`: pinned (see [`Interner::touch`]); while a stage is
    /// open, a tentative one is interned again, so that the stage holds it too (another
    /// overlay's term stays while this write or overlay uses it, and becomes permanent with
    /// the write).
    fn found(
        &self,
        r: std::sync::RwLockReadGuard<'_, InternerInner>,
        ids: &[TermId],
    ) -> Vec<TermId> {
        if self.staged() && ids.iter().any(|id| r.tentative.contains_key(id)) {
            let data: Vec<TermData> = ids.iter().map(|id| r.terms[id.index()].clone()).collect();
            drop(r);
            return data.into_iter().map(|d| self.intern(d)).collect();
        }
        for id in ids {
            self.touch(*id);
        }
        ids.to_vec()
    }

    fn resolve_in(r: &InternerInner, name: &str) -> Result<TermId, NameError> {
        let exact = |iri: &str| r.index.get(&TermData::Iri(iri.into())).copied();
        if let Some(label) = name.strip_prefix("_:") {
            return r
                .index
                .get(&TermData::Blank(label.into()))
                .copied()
                .ok_or(NameError::Unknown);
        }
        if is_absolute(name) {
            return exact(name).ok_or(NameError::Unknown);
        }
        if let Some((prefix, rest)) = name.split_once(':')
            && let Some(ns) = r.prefixes.get(prefix)
            && let Some(id) = exact(&format!("{ns}{rest}"))
        {
            return Ok(id);
        }
        let local = local_name(name);
        match r.locals.get(local).map(Vec::as_slice) {
            None | Some([]) => Err(NameError::Unknown),
            Some([one]) => Ok(*one),
            Some(many) => {
                // a name minted by kbreg wins over no one: it is the dialect's own
                if let Some(id) = exact(&super::kb_iri(local)) {
                    return Ok(id);
                }
                let mut iris: Vec<String> = many
                    .iter()
                    .filter_map(|id| r.terms[id.index()].iri().map(str::to_string))
                    .collect();
                iris.sort();
                Err(NameError::Ambiguous(iris))
            }
        }
    }

    /// Every term a name may stand for: the one of an absolute IRI, of a CURIE or of a blank
    /// node label, else every IRI term with that local name (sorted by id).
    pub fn candidates(&self, name: &str) -> Vec<TermId> {
        let r = self.read();
        let ids = Self::candidates_in(&r, name);
        self.found(r, &ids)
    }

    fn candidates_in(r: &InternerInner, name: &str) -> Vec<TermId> {
        let exact = |data: TermData| r.index.get(&data).copied().into_iter().collect::<Vec<_>>();
        if let Some(label) = name.strip_prefix("_:") {
            return exact(TermData::Blank(label.into()));
        }
        if is_absolute(name) {
            return exact(TermData::Iri(name.into()));
        }
        if let Some((prefix, rest)) = name.split_once(':')
            && let Some(ns) = r.prefixes.get(prefix)
        {
            let found = exact(TermData::Iri(format!("{ns}{rest}").into()));
            if !found.is_empty() {
                return found;
            }
        }
        let mut ids = r.locals.get(local_name(name)).cloned().unwrap_or_default();
        ids.sort_unstable();
        ids
    }

    /// The term of a name (see [`Interner::resolve`]), interning `http://kbreg.org/onto#NAME`
    /// for a bare or dialect name no term has, and an absolute IRI as it is.
    pub fn resolve_or_mint(&self, name: &str) -> Result<TermId, NameError> {
        match self.resolve(name) {
            Err(NameError::Unknown) if is_absolute(name) => Ok(self.iri(name)),
            Err(NameError::Unknown) if !name.starts_with("_:") => {
                Ok(self.iri(&super::kb_iri(local_name(name))))
            }
            other => other,
        }
    }

    /// The id of a name, when it resolves to one term (see [`Interner::resolve`]).
    pub fn find_name(&self, name: &str) -> Option<TermId> {
        self.resolve(name).ok()
    }

    /// Records a prefix a document declared, for CURIEs in names (the first binding of a
    /// prefix stays).
    pub fn declare_prefix(&self, prefix: &str, namespace: &str) {
        if prefix.is_empty() || !is_absolute(namespace) || namespace == KB_NS {
            return;
        }
        let mut w = crate::sync::write(&self.inner);
        w.prefixes
            .entry(prefix.into())
            .or_insert_with(|| namespace.into());
    }

    /// Records that an IRI term names a document (an ontology, an import): from now on it is
    /// found by its IRI only, never by its local name.
    pub fn mark_document(&self, id: TermId) {
        let mut w = crate::sync::write(&self.inner);
        let data = w.terms[id.index()].clone();
        if let TermData::Iri(iri) = &data
            && w.documents.insert(iri.clone())
        {
            w.unindex_local(&data, id);
        }
    }

    /// True when an IRI names a document (see [`Interner::mark_document`]).
    pub fn is_document(&self, iri: &str) -> bool {
        self.read().documents.contains(iri)
    }

    /// The prefixes documents declared, sorted.
    pub fn prefixes(&self) -> Vec<(String, String)> {
        let mut v: Vec<(String, String)> = self
            .read()
            .prefixes
            .iter()
            .map(|(p, n)| (p.to_string(), n.to_string()))
            .collect();
        v.sort();
        v
    }

    /// The full IRI of an IRI term.
    pub fn iri_of(&self, id: TermId) -> Option<Arc<str>> {
        match &self.read().terms[id.index()] {
            TermData::Iri(i) => Some(i.clone()),
            _ => None,
        }
    }

    /// The id of a term, if interned.
    pub fn find(&self, data: &TermData) -> Option<TermId> {
        let r = self.read();
        let id = r.index.get(data).copied()?;
        Some(self.found(r, &[id])[0])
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
        STAGES.with(|s| {
            s.borrow_mut().push(Open {
                interner: self.address(),
                made: Vec::new(),
                pinned: rustc_hash::FxHashSet::default(),
            });
        });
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
                w.free_slot(*id);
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

    /// Ends the stage: what it pinned is unpinned; returns the tentative terms it made.
    fn close(&mut self) -> Vec<TermId> {
        self.open = false;
        let address = self.interner.address();
        let open = STAGES.with(|s| {
            let mut stages = s.borrow_mut();
            let at = stages.iter().rposition(|o| o.interner == address);
            at.map(|i| stages.remove(i))
        });
        let Some(open) = open else {
            return Vec::new();
        };
        self.interner.unpin(&open.pinned);
        open.made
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

    impl Interner {
        fn iri_named(&self, name: &str) -> TermId {
            self.iri(&crate::vocab::kb_iri(name))
        }
    }

    #[test]
    fn names_resolve_by_iri_curie_or_unique_local_name() {
        let i = Arc::new(Interner::new());
        let dul = i.iri("http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#Collection");
        let sumo = i.iri("http://www.ontologyportal.org/SUMO.owl#Collection");
        let cup = i.iri("http://example.org/kitchen#Cup");
        i.declare_prefix(
            "dul",
            "http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#",
        );
        assert_eq!(i.resolve("Cup"), Ok(cup));
        assert_eq!(i.resolve("http://example.org/kitchen#Cup"), Ok(cup));
        assert_eq!(
            i.resolve("kitchen#Cup"),
            Ok(cup),
            "a dialect name meets by local name"
        );
        assert_eq!(i.resolve("dul:Collection"), Ok(dul));
        let Err(NameError::Ambiguous(both)) = i.resolve("Collection") else {
            panic!()
        };
        assert_eq!(both.len(), 2);
        assert!(both.iter().any(|b| b.contains("SUMO")));
        assert_eq!(i.resolve("Mug"), Err(NameError::Unknown));
        let mug = i.resolve_or_mint("Mug").unwrap();
        assert_eq!(i.iri_of(mug).as_deref(), Some("http://kbreg.org/onto#Mug"));
        assert_eq!(i.resolve("Mug"), Ok(mug));
        assert_ne!(sumo, dul);
        // the vocabulary is not found by bare names
        assert_eq!(i.resolve("type"), Err(NameError::Unknown));
        assert_eq!(Voc::of_id(i.iri(Voc::Label.iri())), Some(Voc::Label));
    }

    #[test]
    fn a_dropped_stage_gives_its_terms_back_and_their_slots_are_reused() {
        let i = Arc::new(Interner::new());
        let vocabulary = i.live();
        let cup = i.iri_named("cup");
        {
            let _stage = i.stage();
            assert_eq!(
                i.iri_named("cup"),
                cup,
                "existing terms are found, not made"
            );
            i.iri_named("fresh_1");
            i.iri_named("fresh_2");
            assert_eq!(i.live(), vocabulary + 3);
        }
        assert_eq!(i.live(), vocabulary + 1);
        assert_eq!(i.find_name("fresh_1"), None);
        let again = i.iri_named("other");
        assert!(again.index() < vocabulary + 3, "a freed slot is reused");
        assert_eq!(i.len(), vocabulary + 3);
        assert_eq!(&*i.display(cup), "cup");
    }

    #[test]
    fn committed_and_kept_terms_stay() {
        let i = Arc::new(Interner::new());
        let stage = i.stage();
        let a = i.iri_named("a");
        stage.commit();
        let stage = i.stage();
        let b = i.iri_named("b");
        let kept = stage.keep().expect("made a term");
        assert_eq!(i.live(), Voc::ALL.len() + 2);
        // a permanent use of a kept term makes it permanent
        let stage = i.stage();
        assert_eq!(i.iri_named("b"), b);
        drop(stage);
        assert_eq!(i.find_name("b"), Some(b), "still held by the overlay");
        drop(kept);
        assert_eq!(i.find_name("b"), None);
        assert_eq!(i.find_name("a"), Some(a));
    }

    #[test]
    fn a_stage_that_finds_a_tentative_term_holds_it() {
        let i = Arc::new(Interner::new());
        let s1 = i.stage();
        let x = i.iri_named("x");
        let k1 = s1.keep().unwrap();
        let s2 = i.stage();
        assert_eq!(i.resolve("x"), Ok(x));
        let k2 = s2.keep().expect("holds what it found");
        drop(k1);
        assert_eq!(
            i.find_name("x"),
            Some(x),
            "the second overlay still reads it"
        );
        drop(k2);
        assert_eq!(i.find_name("x"), None);
        // a write that found an overlay's term and committed made it permanent
        let s1 = i.stage();
        let y = i.iri_named("y");
        let kept = s1.keep().unwrap();
        let write = i.stage();
        assert_eq!(i.candidates("y"), vec![y]);
        write.commit();
        drop(kept);
        assert_eq!(i.find_name("y"), Some(y));
    }

    #[test]
    fn two_holders_of_one_tentative_term() {
        let i = Arc::new(Interner::new());
        let s1 = i.stage();
        let x = i.iri_named("x");
        let k1 = s1.keep().unwrap();
        let s2 = i.stage();
        assert_eq!(i.iri_named("x"), x);
        let k2 = s2.keep().unwrap();
        drop(k1);
        assert_eq!(i.find_name("x"), Some(x));
        drop(k2);
        assert_eq!(i.find_name("x"), None);
        // outside any stage interning is permanent
        let y = i.iri_named("y");
        let s = i.stage();
        drop(s);
        assert_eq!(i.find_name("y"), Some(y));
    }
}
