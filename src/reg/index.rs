//! What REG derives once per snapshot (and caches by agent version): the dense numbering of
//! individuals its bitsets use, which individuals are nameable and which classes are usable.

use super::bits::Bits;
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;
use rustc_hash::FxHashMap;
use std::sync::Arc;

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
}

impl RegIndex {
    /// Builds the index of a snapshot for a language.
    pub fn build(kb: &Snapshot, language: &str) -> RegIndex {
        let universe: Vec<TermId> = kb.individuals().collect();
        let max = universe.last().map(|t| t.index() + 1).unwrap_or(0);
        let mut dense = vec![0u32; max];
        for (i, t) in universe.iter().enumerate() {
            dense[t.index()] = i as u32 + 1;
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
        }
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
