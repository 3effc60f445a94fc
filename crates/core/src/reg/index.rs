//! What REG derives once per snapshot (and caches by agent version): the dense numbering of
//! individuals its bitsets use, which individuals are nameable and which classes are usable.

use super::bits::Bits;
use super::lazy::LazyTable;
use super::matcher::{Pred, Slot};
use super::pairs::PairTable;
use super::realise::PropertyWords;
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::{Arc, OnceLock, RwLock};

/// The properties an individual has, each with all its values (sub-properties included) and
/// whether the individual uses it directly. Sorted by property.
pub type Profile = Arc<[ProfileEntry]>;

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

/// The neighbours of every individual through one property in one direction, by dense
/// index, each filled on first use (see [`RegIndex::neighbours`]).
pub type Neighbours = Arc<LazyTable<Bits>>;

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
pub const DEFAULT_PROPERTY_COST: f64 = 1.0;

/// Per-snapshot REG data.
#[derive(Debug)]
pub struct RegIndex {
    /// Individuals, by dense index.
    pub universe: Vec<TermId>,
    /// `TermId.index()` → dense index + 1 (0: not an individual).
    dense: Vec<u32>,
    /// Individuals with a label no other individual carries, in the working language.
    pub nameable: FxHashMap<TermId, Arc<str>>,
    /// Classes with a label no other class carries.
    pub usable_classes: FxHashMap<TermId, Arc<str>>,
    /// The language the labels were read in.
    pub language: Arc<str>,
    profiles: Memo<TermId, Profile>,
    classes: Memo<TermId, Arc<[TermId]>>,
    unary: Memo<(Pred, Slot, bool), Arc<Bits>>,
    neighbours: Memo<(TermId, bool), Neighbours>,
    words: Memo<TermId, Arc<PropertyWords>>,
    default_costs: OnceLock<Arc<FxHashMap<TermId, f64>>>,
    pair_tables: Memo<TermId, Arc<PairTable>>,
}

impl RegIndex {
    /// Builds the index of a snapshot for a language.
    pub fn build(kb: &Snapshot, language: &str) -> RegIndex {
        let universe: Vec<TermId> = kb.individuals().collect();
        let max = universe.last().map(|t| t.index() + 1).unwrap_or(0);
        let mut dense = vec![0u32; max];
        for (i, t) in universe.iter().enumerate() {
            dense[t.index()] = crate::num::u32_of(i + 1, "individuals");
        }
        let mut ind_labels: FxHashMap<&str, (TermId, usize)> = FxHashMap::default();
        let mut class_labels: FxHashMap<&str, (TermId, usize)> = FxHashMap::default();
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
        }
        let unique = |table: FxHashMap<&str, (TermId, usize)>| {
            let mut out: FxHashMap<TermId, Arc<str>> = FxHashMap::default();
            for (text, (id, n)) in table {
                if n == 1 {
                    // several unique labels: keep the smallest, for determinism
                    let keep = out.get(&id).is_none_or(|old| text < &**old);
                    if keep {
                        out.insert(id, text.into());
                    }
                }
            }
            out
        };
        RegIndex {
            universe,
            dense,
            nameable: unique(ind_labels),
            usable_classes: unique(class_labels),
            language: language.into(),
            profiles: Memo::new(),
            classes: Memo::new(),
            unary: Memo::new(),
            neighbours: Memo::new(),
            words: Memo::new(),
            default_costs: OnceLock::new(),
            pair_tables: Memo::new(),
        }
    }

    /// The pair table of an entity under the default costs (memoised).
    pub(crate) fn pair_table(
        &self,
        a: TermId,
        make: impl FnOnce() -> Arc<PairTable>,
    ) -> Arc<PairTable> {
        self.pair_tables.get_or(a, make)
    }

    /// Every property cost 1: the cost map of a request with the default profile.
    pub fn default_costs(&self, kb: &Snapshot) -> Arc<FxHashMap<TermId, f64>> {
        self.default_costs
            .get_or_init(|| {
                let all = kb.schema().properties();
                Arc::new(all.map(|(p, _)| (p, DEFAULT_PROPERTY_COST)).collect())
            })
            .clone()
    }

    /// The profile of an individual (memoised for this snapshot).
    pub fn profile(&self, kb: &Snapshot, e: TermId) -> Profile {
        self.profiles.get_or(e, || {
            let ent = kb.entity(e);
            let mut out: Vec<ProfileEntry> = Vec::new();
            for edge in &ent.out {
                if !(kb.is_individual(edge.o) || kb.is_literal(edge.o)) {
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
                    .filter(|o| kb.is_individual(*o) || kb.is_literal(*o))
                    .collect();
            }
            out.into()
        })
    }

    /// The most specific usable classes of an individual: walk up from its asserted types and
    /// stop at the first level that has usable classes (memoised).
    pub fn typing_classes(&self, kb: &Snapshot, e: TermId) -> Arc<[TermId]> {
        self.classes.get_or(e, || {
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
    pub fn unary_bits(&self, kb: &Snapshot, key: (Pred, Slot, bool)) -> Arc<Bits> {
        self.unary.get_or(key, || {
            Arc::new(match key {
                (Pred::Type(c), _, _) => self.bits_of(kb.instances(c).iter().copied()),
                (Pred::Prop(p), Slot::Const(c), true) => self.bits_of(kb.subjects(p, c)),
                (Pred::Prop(p), Slot::Const(c), false) => self.bits_of(kb.objects(c, p)),
                _ => Bits::empty(self.len()),
            })
        })
    }

    /// The neighbour table of property `p`: forward, entry `y` will hold the subjects of
    /// (p, y); backward, the objects of (y, p). Entries are computed by
    /// [`RegIndex::neighbour_bits`] when first needed, so a table costs nothing for the
    /// individuals a search never reaches (an overlay's index is built for one request).
    pub fn neighbours(&self, p: TermId, forward: bool) -> Neighbours {
        self.neighbours
            .get_or((p, forward), || Arc::new(LazyTable::new(self.len())))
    }

    /// Entry `y` (a dense index) of the neighbour table of `p` taken from
    /// [`RegIndex::neighbours`].
    #[inline]
    pub fn neighbour_bits<'t>(
        &self,
        kb: &Snapshot,
        table: &'t Neighbours,
        p: TermId,
        y: usize,
        forward: bool,
    ) -> &'t Bits {
        table.get_or_init(y, || {
            let e = self.universe[y];
            if forward {
                self.bits_of(kb.subjects(p, e))
            } else {
                self.bits_of(kb.objects(e, p))
            }
        })
    }

    /// How a property is said in the index's language (memoised).
    pub fn words(&self, kb: &Snapshot, p: TermId) -> Arc<PropertyWords> {
        self.words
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
}
