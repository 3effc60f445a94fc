//! What REG derives once per snapshot (and caches by content stamp): the dense numbering of
//! individuals its bitsets use, which individuals are nameable and which classes are usable,
//! and memo tables filled on first use (profiles, candidates, typing classes, unary bitsets,
//! neighbour lists, the holders of each property, property words).
//!
//! An overlay's index is *derived* from its base's ([`RegIndex::derive`]): the numbering, the
//! names and every memo entry that does not depend on a record the delta wrote are the base's
//! own (looked up there, computed there when missing); only the entries that read a written
//! record are the overlay's. Which entries read which record:
//!
//! | memo | key | reads the records of |
//! |---|---|---|
//! | profile, typing classes | entity `e` | `e` (its facts, their flags, its asserted types) |
//! | description (candidates, who has each, who holds its property) | entity `e` | `e`, each candidate's value, the holders of each candidate's property |
//! | unary bitset | `isA c`, `(p, c)`, `(c, p)` | `c` (a class's record holds its instances; an entity's its incoming and outgoing facts) |
//! | neighbour list | (`p`, direction, `y`) | `y` |
//! | holders of `p` | `p` | every individual: the base's set, re-read at the written ones |
//!
//! Everything else (which terms are individuals, labels, the schema) must be unchanged for a
//! derivation; an overlay that changes them gets an index of its own.

use super::bits::Bits;
use super::matcher::{Pred, Slot};
use super::pairs::Described;
use super::realise::PropertyWords;
use crate::grammar::nouns;
use crate::grammar::unsayable::{is_unsayable, names_model_parts};
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::{Arc, OnceLock, RwLock};

/// The properties an individual has, each with all its values (sub-properties included) and
/// whether the individual uses it directly. Sorted by property.
pub(crate) type Profile = Arc<[ProfileEntry]>;

/// One property of a [`Profile`].
#[derive(Debug, Clone)]
pub struct ProfileEntry {
    /// The property.
    pub p: TermId,
    /// Its values (individuals and literals).
    pub values: Box<[TermId]>,
    /// Used directly (asserted, inverse, symmetric, transitive, chain), not only lifted.
    pub direct: bool,
}

/// The neighbours of every individual through one property in one direction (see
/// [`RegIndex::neighbours`]).
pub(crate) type Neighbours = Arc<NeighbourTable>;

/// Neighbour lists by dense index: a published snapshot's table holds every individual's in
/// one array, built on first use; a derived index's table reads its base's for every
/// individual the delta did not write, and computes its own only for those it wrote.
#[derive(Debug)]
pub struct NeighbourTable {
    p: TermId,
    forward: bool,
    own: Own,
}

/// One individual's neighbours, by dense index.
type List = Box<[u32]>;

/// Every individual's neighbours in one array: `y`'s are `targets[offsets[y]..offsets[y + 1]]`.
#[derive(Debug)]
struct Csr {
    offsets: Box<[u32]>,
    targets: Box<[u32]>,
}

impl Csr {
    /// The neighbours of `y`.
    #[inline]
    fn list(&self, y: usize) -> &[u32] {
        &self.targets[self.offsets[y] as usize..self.offsets[y + 1] as usize]
    }
}

/// The lists a [`NeighbourTable`] computes itself.
#[derive(Debug)]
enum Own {
    /// Every individual's (an index of its own).
    All(OnceLock<Csr>),
    /// Only the written individuals' (by dense index, sorted); the others are the base's,
    /// read on the base's snapshot.
    Touched {
        base: Neighbours,
        base_kb: Arc<Snapshot>,
        lists: Box<[(usize, OnceLock<List>)]>,
        /// The written individuals (those of `lists`), as a set.
        written: Arc<Bits>,
    },
}

impl NeighbourTable {
    /// The neighbours of `y` on `kb`, as dense indices of individuals in increasing order.
    fn compute(&self, kb: &Snapshot, index: &RegIndex, y: usize, out: &mut Vec<u32>) {
        let e = index.universe[y];
        let dense = |id: TermId| {
            index
                .dense(id)
                .map(|d| crate::num::u32_of(d, "individuals"))
        };
        if self.forward {
            out.extend(kb.subjects(self.p, e).filter_map(dense));
        } else {
            out.extend(kb.objects(e, self.p).filter_map(dense));
        }
    }

    /// Every individual's neighbours.
    fn build(&self, kb: &Snapshot, index: &RegIndex) -> Csr {
        let mut offsets = Vec::with_capacity(index.len() + 1);
        let mut targets = Vec::new();
        offsets.push(0);
        for y in 0..index.len() {
            self.compute(kb, index, y, &mut targets);
            offsets.push(crate::num::u32_of(targets.len(), "neighbour lists"));
        }
        Csr {
            offsets: offsets.into(),
            targets: targets.into(),
        }
    }

    /// The union of the entries of the individuals in `domain`, added to `out` (the hot loop
    /// of the matcher's semi-joins: one pass over the words, the lists read in place).
    pub(crate) fn union_into(
        &self,
        kb: &Snapshot,
        index: &RegIndex,
        domain: &Bits,
        out: &mut Bits,
    ) {
        let words = out.words_mut();
        let mut add = |list: &[u32]| {
            for &z in list {
                words[(z / 64) as usize] |= 1 << (z % 64);
            }
        };
        // the lists read in place: this table's own, or its base's but at the written
        // individuals (a derivation of a derivation reads entry by entry)
        let (csr, written) = match &self.own {
            Own::All(csr) => (Some(csr.get_or_init(|| self.build(kb, index))), None),
            Own::Touched {
                base,
                base_kb,
                written,
                ..
            } => match &base.own {
                Own::All(csr) => (
                    Some(csr.get_or_init(|| base.build(base_kb, index))),
                    Some(&**written),
                ),
                Own::Touched { .. } => (None, None),
            },
        };
        for (i, w) in domain.words().iter().enumerate() {
            let mut w = *w;
            while w != 0 {
                let y = i * 64 + w.trailing_zeros() as usize;
                w &= w - 1;
                match csr {
                    Some(c) if written.is_none_or(|t| !t.get(y)) => add(c.list(y)),
                    _ => add(self.get(kb, index, y)),
                }
            }
        }
    }

    /// Entry `y` (a dense index): forward, the subjects of (p, y); backward, the objects of
    /// (y, p) — as dense indices of individuals, in increasing order.
    #[inline]
    pub fn get<'t>(&'t self, kb: &Snapshot, index: &RegIndex, y: usize) -> &'t [u32] {
        match &self.own {
            Own::All(csr) => csr.get_or_init(|| self.build(kb, index)).list(y),
            Own::Touched {
                base,
                base_kb,
                lists,
                ..
            } => match lists.binary_search_by_key(&y, |(d, _)| *d) {
                Ok(at) => lists[at].1.get_or_init(|| {
                    let mut out = Vec::new();
                    self.compute(kb, index, y, &mut out);
                    out.into()
                }),
                Err(_) => base.get(base_kb, index, y),
            },
        }
    }
}

/// A memo table shared by the searches on one snapshot.
#[derive(Debug)]
struct Memo<K, V>(RwLock<FxHashMap<K, V>>);

impl<K: std::hash::Hash + Eq, V: Clone> Memo<K, V> {
    fn new() -> Self {
        Memo(RwLock::new(FxHashMap::default()))
    }

    fn get_or(&self, k: K, make: impl FnOnce() -> V) -> V {
        if let Some(v) = crate::sync::read(&self.0).get(&k) {
            return v.clone();
        }
        let v = make();
        crate::sync::write(&self.0).insert(k, v.clone());
        v
    }
}

/// The cost of every property under the default profile.
pub(crate) const DEFAULT_PROPERTY_COST: f64 = 1.0;

/// A unary pattern's key: `(Type(c), Const(c), _)` for the instances of `c`, `(Prop(p),
/// Const(c), true)` for the subjects of (p, c), `(Prop(p), Const(c), false)` for the objects
/// of (c, p).
pub(crate) type UnaryKey = (Pred, Slot, bool);

#[derive(Debug)]
struct Memos {
    profiles: Memo<TermId, Profile>,
    classes: Memo<TermId, Arc<[TermId]>>,
    unary: Memo<UnaryKey, Arc<Bits>>,
    neighbours: Memo<(TermId, bool), Neighbours>,
    holders: Memo<TermId, Arc<Bits>>,
    words: Memo<TermId, Arc<PropertyWords>>,
    described: Memo<TermId, Arc<Described>>,
    default_costs: OnceLock<Arc<FxHashMap<TermId, f64>>>,
}

impl Memos {
    fn new() -> Memos {
        Memos {
            profiles: Memo::new(),
            classes: Memo::new(),
            unary: Memo::new(),
            neighbours: Memo::new(),
            holders: Memo::new(),
            words: Memo::new(),
            described: Memo::new(),
            default_costs: OnceLock::new(),
        }
    }
}

/// What a derived index reads from its base.
#[derive(Debug)]
struct Layer {
    base: Arc<RegIndex>,
    /// The snapshot the base index is of (whole-universe entries are computed on it).
    base_kb: Arc<Snapshot>,
    /// The terms whose records the delta wrote.
    touched: FxHashSet<TermId>,
    /// The same, for individuals, by dense index.
    touched_dense: Arc<Bits>,
    /// The properties some written individual gained or lost altogether (whose holders
    /// differ from the base's).
    held_differently: FxHashSet<TermId>,
}

/// The distinct properties of an entity's facts, in order.
fn properties_of(e: &crate::kb::snapshot::Entity) -> impl Iterator<Item = TermId> + '_ {
    e.out
        .iter()
        .enumerate()
        .filter(|(i, edge)| *i == 0 || e.out[i - 1].p != edge.p)
        .map(|(_, edge)| edge.p)
}

/// Per-snapshot REG data.
#[derive(Debug)]
pub struct RegIndex {
    /// Individuals, by dense index.
    pub universe: Arc<[TermId]>,
    /// `TermId.index()` → dense index + 1 (0: not an individual).
    dense: Arc<[u32]>,
    /// Individuals with a label no other individual carries, in the working language.
    pub nameable: Arc<FxHashMap<TermId, Arc<str>>>,
    /// Classes with a label no other class carries, or a word of their name no other class
    /// is said by (see `class_words`).
    pub usable_classes: Arc<FxHashMap<TermId, Arc<str>>>,
    /// The language the labels were read in.
    pub language: Arc<str>,
    memos: Memos,
    layer: Option<Layer>,
}

/// The labels unique to one term of a kind, in a language: the smallest when there are several.
fn unique_labels(table: FxHashMap<&str, (TermId, usize)>) -> FxHashMap<TermId, Arc<str>> {
    let mut out: FxHashMap<TermId, Arc<str>> = FxHashMap::default();
    for (text, (id, n)) in table {
        if n == 1 {
            let keep = out.get(&id).is_none_or(|old| text < &**old);
            if keep {
                out.insert(id, text.into());
            }
        }
    }
    out
}

/// True when the classes of `kb` are said by their names where no label names them: when
/// fewer than half of the classes its individuals are asserted in have a label in
/// `language` (a map typed with SOMA or KnowRob, which label almost nothing). An ontology
/// that labels the classes of its individuals has chosen what is said (the thesis' corpora
/// leave classes such as `FoodContainer` unlabelled on purpose: they are not said).
fn says_names(kb: &Snapshot, language: &str) -> bool {
    let mut classes = FxHashSet::default();
    for id in kb.individuals() {
        classes.extend(kb.entity(id).asserted_types.iter().copied());
    }
    let labelled = classes
        .iter()
        .filter(|c| kb.labels(**c).iter().any(|l| &*l.lang == language))
        .count();
    2 * labelled < classes.len()
}

/// The words of the classes no label names in `language` (see [`crate::grammar::nouns`]):
/// their `skos:prefLabel`, else their head noun phrase when no other class is said by it,
/// else all the words of their name when no other class is; `taken` are the labels of the
/// labelled classes.
fn class_words(
    kb: &Snapshot,
    classes: &[TermId],
    language: &str,
    mut taken: FxHashSet<String>,
) -> Vec<(TermId, Arc<str>)> {
    let candidates: Vec<(TermId, Vec<String>)> = classes
        .iter()
        .filter(|c| kb.terms().iri_of(**c).is_some())
        .filter_map(|&c| {
            let preferred = pref_label(kb, c, language).map(|l| vec![l]);
            let name = kb.name(c);
            let from_name = || nouns::from_name(&name).filter(|_| !names_model_parts(&name));
            Some((c, preferred.or_else(from_name)?))
        })
        .collect();
    let mut out: Vec<(TermId, Arc<str>)> = Vec::new();
    let mut left: Vec<&(TermId, Vec<String>)> = candidates.iter().collect();
    for choice in 0..2 {
        let mut counts: FxHashMap<&str, usize> = FxHashMap::default();
        for (_, words) in &left {
            if let Some(w) = words.get(choice) {
                *counts.entry(w).or_default() += 1;
            }
        }
        let (mut rest, start) = (Vec::new(), out.len());
        for entry @ (c, words) in left {
            match words.get(choice) {
                Some(w) if counts[w.as_str()] == 1 && !taken.contains(w.as_str()) => {
                    out.push((*c, Arc::from(w.as_str())))
                }
                _ => rest.push(entry),
            }
        }
        taken.extend(out[start..].iter().map(|(_, w)| w.to_string()));
        left = rest;
    }
    out
}

/// A class's `skos:prefLabel` in a language.
fn pref_label(kb: &Snapshot, c: TermId, language: &str) -> Option<String> {
    kb.entity(c).out.iter().find_map(|edge| {
        if &*kb.name(edge.p) != "prefLabel" {
            return None;
        }
        match kb.terms().get(edge.o) {
            crate::vocab::TermData::Literal(l) if l.lang.as_deref() == Some(language) => {
                Some(l.value.to_string())
            }
            _ => None,
        }
    })
}

impl RegIndex {
    /// Builds the index of a snapshot for a language.
    pub fn build(kb: &Snapshot, language: &str) -> RegIndex {
        // equal individuals are one referent: their representative
        let universe: Vec<TermId> = match kb.schema().same_as() {
            None => kb.individuals().collect(),
            Some(_) => kb
                .individuals()
                .filter(|x| kb.representative(*x) == *x)
                .collect(),
        };
        let max = universe.last().map(|t| t.index() + 1).unwrap_or(0);
        let mut dense = vec![0u32; max];
        for (i, t) in universe.iter().enumerate() {
            dense[t.index()] = crate::num::u32_of(i + 1, "individuals");
        }
        let mut ind_labels: FxHashMap<&str, (TermId, usize)> = FxHashMap::default();
        let mut class_labels: FxHashMap<&str, (TermId, usize)> = FxHashMap::default();
        let mut unlabelled_classes = Vec::new();
        for (id, e) in kb.entities() {
            let table = if kb.schema().is_class(id) {
                &mut class_labels
            } else if e.individual {
                &mut ind_labels
            } else {
                continue;
            };
            let mut seen: Vec<&str> = Vec::new();
            for l in e.labels.iter().filter(|l| &*l.lang == language) {
                if seen.contains(&&*l.text) {
                    continue;
                }
                seen.push(&l.text);
                let entry = table.entry(&l.text).or_insert((id, 0));
                entry.1 += 1;
            }
            if seen.is_empty() && kb.schema().is_class(id) {
                unlabelled_classes.push(id);
            }
        }
        let mut usable_classes = unique_labels(class_labels.clone());
        if says_names(kb, language) {
            let taken = class_labels.keys().map(|l| l.to_string()).collect();
            usable_classes.extend(class_words(kb, &unlabelled_classes, language, taken));
        }
        RegIndex {
            universe: universe.into(),
            dense: dense.into(),
            nameable: Arc::new(unique_labels(ind_labels)),
            usable_classes: Arc::new(usable_classes),
            language: language.into(),
            memos: Memos::new(),
            layer: None,
        }
    }

    /// The index of `kb`, an overlay of `base_kb` whose delta wrote the records of `touched`,
    /// derived from `base` (the index of `base_kb` in the same language): `None` when the
    /// delta changed what a derivation shares (the schema, which terms are individuals, a
    /// label).
    pub(crate) fn derive(
        base: Arc<RegIndex>,
        base_kb: &Arc<Snapshot>,
        kb: &Snapshot,
        touched: Vec<TermId>,
    ) -> Option<RegIndex> {
        if !Arc::ptr_eq(&base_kb.schema, &kb.schema) {
            return None;
        }
        let same = kb.schema().same_as();
        let mut touched_dense = Bits::empty(base.len());
        let mut held_differently = FxHashSet::default();
        for t in &touched {
            let (was, is) = (base_kb.entity(*t), kb.entity(*t));
            if was.individual != is.individual || was.labels != is.labels {
                return None;
            }
            if let Some(same) = same
                && was.out_with(same) != is.out_with(same)
            {
                return None;
            }
            if let Some(d) = base.dense(*t) {
                touched_dense.set(d);
                let (mut before, mut after) =
                    (properties_of(was).peekable(), properties_of(is).peekable());
                // both in order: a merge finds the properties only one side has
                loop {
                    match (before.peek(), after.peek()) {
                        (Some(a), Some(b)) if a == b => {
                            before.next();
                            after.next();
                        }
                        (Some(a), Some(b)) if a < b => held_differently.extend(before.next()),
                        (Some(_), Some(_)) | (None, Some(_)) => {
                            held_differently.extend(after.next())
                        }
                        (Some(_), None) => held_differently.extend(before.next()),
                        (None, None) => break,
                    }
                }
            }
        }
        Some(RegIndex {
            universe: base.universe.clone(),
            dense: base.dense.clone(),
            nameable: base.nameable.clone(),
            usable_classes: base.usable_classes.clone(),
            language: base.language.clone(),
            memos: Memos::new(),
            layer: Some(Layer {
                base,
                base_kb: base_kb.clone(),
                touched: touched.into_iter().collect(),
                touched_dense: Arc::new(touched_dense),
                held_differently,
            }),
        })
    }

    /// The base index when the entry of `e` is the base's (the delta did not write `e`).
    #[inline]
    fn base_for(&self, e: TermId) -> Option<&RegIndex> {
        self.layer
            .as_ref()
            .filter(|l| !l.touched.contains(&e))
            .map(|l| &*l.base)
    }

    /// The description of an individual under the default costs (memoised): a derived
    /// index shares its base's unless the delta wrote the individual, or changed who has one
    /// of its candidates or who holds one of their properties (possible only when it wrote
    /// the candidate's value or changed who holds the property, and only at the individuals
    /// it wrote: checked there). Then only those candidates' sets are read again.
    pub(crate) fn default_described(&self, kb: &Snapshot, e: TermId) -> Arc<Described> {
        if let Some(l) = &self.layer
            && !l.touched.contains(&e)
        {
            let theirs = l.base.default_described(&l.base_kb, e);
            let suspect = |c: &super::pairs::Cand| {
                l.touched.contains(&c.o) || l.held_differently.contains(&c.p)
            };
            if theirs.holds_on(kb, self, e, &l.touched_dense, suspect) {
                return theirs;
            }
            return self
                .memos
                .described
                .get_or(e, || Arc::new(theirs.reread(kb, self, e, suspect)));
        }
        self.memos
            .described
            .get_or(e, || Arc::new(Described::with_default_costs(kb, self, e)))
    }

    /// Every property a person can say (see `grammar::unsayable`) at cost 1: the
    /// cost map of a request with the default profile.
    pub fn default_costs(&self, kb: &Snapshot) -> Arc<FxHashMap<TermId, f64>> {
        if let Some(l) = &self.layer {
            return l.base.default_costs(kb);
        }
        self.memos
            .default_costs
            .get_or_init(|| {
                let all = kb.schema().properties();
                Arc::new(
                    all.filter(|(p, _)| !is_unsayable(kb, *p))
                        .map(|(p, _)| (p, DEFAULT_PROPERTY_COST))
                        .collect(),
                )
            })
            .clone()
    }

    /// The profile of an individual (memoised for this snapshot).
    pub fn profile(&self, kb: &Snapshot, e: TermId) -> Profile {
        if let Some(base) = self.base_for(e) {
            return base.profile(kb, e);
        }
        self.memos.profiles.get_or(e, || {
            let ent = kb.entity(e);
            // a profile beyond `core` may conclude `x p x` (transitivity): nothing to say
            let no_loops = kb.schema().rl().is_some();
            let mut out: Vec<ProfileEntry> = Vec::new();
            for edge in &ent.out {
                if !(self.dense(edge.o).is_some() || kb.is_literal(edge.o))
                    || no_loops && edge.o == e
                {
                    continue;
                }
                match out.last_mut() {
                    Some(last) if last.p == edge.p => last.direct |= edge.direct(),
                    _ => out.push(ProfileEntry {
                        p: edge.p,
                        values: Box::new([]),
                        direct: edge.direct(),
                    }),
                }
            }
            for entry in &mut out {
                entry.values = ent
                    .out_with(entry.p)
                    .iter()
                    .map(|x| x.o)
                    .filter(|o| self.dense(*o).is_some() || kb.is_literal(*o))
                    .filter(|o| !no_loops || *o != e)
                    .collect();
            }
            out.into()
        })
    }

    /// The most specific usable classes of an individual: walk up from its asserted types and
    /// stop at the first level that has usable classes (memoised).
    pub fn typing_classes(&self, kb: &Snapshot, e: TermId) -> Arc<[TermId]> {
        if let Some(base) = self.base_for(e) {
            return base.typing_classes(kb, e);
        }
        self.memos.classes.get_or(e, || {
            let schema = kb.schema();
            let mut level: Vec<TermId> = kb.entity(e).asserted_types.clone();
            let mut seen: FxHashSet<TermId> = FxHashSet::default();
            let mut found = Vec::new();
            while !level.is_empty() {
                found = level
                    .iter()
                    .copied()
                    .filter(|c| self.usable_classes.contains_key(c))
                    .collect();
                if !found.is_empty() {
                    break;
                }
                level = level
                    .iter()
                    .filter(|c| seen.insert(**c))
                    .flat_map(|c| {
                        schema
                            .class(*c)
                            .map(|i| i.parents.clone())
                            .unwrap_or_default()
                    })
                    .collect();
            }
            found.sort_unstable();
            found.dedup();
            found.into()
        })
    }

    /// The bitset of a unary pattern: instances of a class, subjects of (p, c) (`subject`
    /// true) or objects of (c, p) (memoised).
    pub fn unary_bits(&self, kb: &Snapshot, key: UnaryKey) -> Arc<Bits> {
        let constant = match key {
            (Pred::Type(c), _, _) | (_, Slot::Const(c), _) => Some(c),
            _ => None,
        };
        if let Some(base) = constant.and_then(|c| self.base_for(c)) {
            return base.unary_bits(kb, key);
        }
        self.memos.unary.get_or(key, || {
            Arc::new(match key {
                (Pred::Type(c), _, _) => self.bits_of(kb.instances(c).iter().copied()),
                (Pred::Prop(p), Slot::Const(c), true) => self.bits_of(kb.subjects(p, c)),
                (Pred::Prop(p), Slot::Const(c), false) => self.bits_of(kb.objects(c, p)),
                _ => Bits::empty(self.len()),
            })
        })
    }

    /// The individuals that have at least one fact with property `p` (any object): those a
    /// candidate `(p, o)` tells apart *hard* when they lack it (memoised; a derived index
    /// re-reads only the individuals its delta wrote).
    pub fn holders(&self, kb: &Snapshot, p: TermId) -> Arc<Bits> {
        if let Some(l) = &self.layer
            && !l.held_differently.contains(&p)
        {
            return l.base.holders(&l.base_kb, p);
        }
        self.memos.holders.get_or(p, || {
            let holds = |e: TermId| !kb.entity(e).out_with(p).is_empty();
            let Some(layer) = &self.layer else {
                let mut b = Bits::empty(self.len());
                for (i, e) in self.universe.iter().enumerate() {
                    if holds(*e) {
                        b.set(i);
                    }
                }
                return Arc::new(b);
            };
            let base = layer.base.holders(&layer.base_kb, p);
            let mut b = (*base).clone();
            for d in layer.touched_dense.iter() {
                if holds(self.universe[d]) {
                    b.set(d);
                } else {
                    b.clear(d);
                }
            }
            Arc::new(b)
        })
    }

    /// The neighbour table of property `p`: forward, entry `y` holds the subjects of (p, y);
    /// backward, the objects of (y, p). A table is built on its first read
    /// (`NeighbourTable::get`), in one pass over the individuals.
    pub fn neighbours(&self, p: TermId, forward: bool) -> Neighbours {
        self.memos.neighbours.get_or((p, forward), || {
            let own = match &self.layer {
                None => Own::All(OnceLock::new()),
                Some(l) => Own::Touched {
                    base: l.base.neighbours(p, forward),
                    base_kb: l.base_kb.clone(),
                    lists: l
                        .touched_dense
                        .iter()
                        .map(|d| (d, OnceLock::new()))
                        .collect(),
                    written: l.touched_dense.clone(),
                },
            };
            Arc::new(NeighbourTable { p, forward, own })
        })
    }

    /// How a property is said in the index's language (memoised; labels are never changed
    /// by a derivation's delta).
    pub fn words(&self, kb: &Snapshot, p: TermId) -> Arc<PropertyWords> {
        if let Some(l) = &self.layer {
            return l.base.words(kb, p);
        }
        self.memos
            .words
            .get_or(p, || Arc::new(PropertyWords::of(kb, p, &self.language)))
    }

    /// Number of individuals.
    #[inline]
    pub fn len(&self) -> usize {
        self.universe.len()
    }

    /// True when there is no individual.
    pub fn is_empty(&self) -> bool {
        self.universe.is_empty()
    }

    /// The dense index of an individual.
    #[inline]
    pub fn dense(&self, id: TermId) -> Option<usize> {
        match self.dense.get(id.index()) {
            Some(0) | None => None,
            Some(d) => Some(*d as usize - 1),
        }
    }

    /// A bitset of the given individuals (others ignored).
    pub fn bits_of(&self, ids: impl IntoIterator<Item = TermId>) -> Bits {
        let mut b = Bits::empty(self.len());
        for id in ids {
            if let Some(d) = self.dense(id) {
                b.set(d);
            }
        }
        b
    }

    /// True when the individual is nameable.
    #[inline]
    pub fn is_nameable(&self, id: TermId) -> bool {
        self.nameable.contains_key(&id)
    }

    /// True when this index was derived from a base's (an overlay's).
    pub fn is_derived(&self) -> bool {
        self.layer.is_some()
    }
}
