//! The lookups a snapshot's own indexes lack, for the patterns whose subject is unbound: the
//! triples it keeps as asserted (`Stmt::Plain`: declarations, restrictions, annotations…) by
//! predicate and by object, and the subjects of each property's facts.
//!
//! A snapshot keeps both by subject only (each entity's `extra` and `out`), so `?x a :Cup`
//! or `?x :isOn :table` would read every entity to learn that no plain triple matches (in a
//! goal test of a few patterns that scan was most of the cost), and `?x :hasColor ?c` every
//! entity for the few with a colour. The index is built in one pass on first use, once per
//! content (snapshots are immutable; the content stamp names it), and kept for the few
//! snapshots queried last.

use crate::kb::snapshot::Snapshot;
use crate::sync::lock;
use crate::vocab::TermId;
use rustc_hash::FxHashMap;
use std::sync::{Arc, Mutex};

/// One snapshot's plain triples (without those the reasoner's own triples already yield) and
/// its facts' subjects by property.
#[derive(Debug, Default)]
pub(crate) struct Lookups {
    /// Property → the subjects of its visible facts, in id order.
    subjects: FxHashMap<TermId, Arc<[TermId]>>,
    /// Predicate → (object, subject), sorted.
    by_predicate: FxHashMap<TermId, Arc<[(TermId, TermId)]>>,
    /// Object → (predicate, subject), sorted.
    by_object: FxHashMap<TermId, Arc<[(TermId, TermId)]>>,
}

/// The snapshots whose index is kept (the ones queried last, the most recent first).
const KEEP: usize = 4;

static CACHE: Mutex<Vec<(u64, Arc<Lookups>)>> = Mutex::new(Vec::new());

impl Lookups {
    /// The lookups of a snapshot, built on first use.
    pub(crate) fn of(kb: &Snapshot) -> Arc<Lookups> {
        let stamp = kb.stamp();
        {
            let mut cache = lock(&CACHE);
            if let Some(at) = cache.iter().position(|(s, _)| *s == stamp) {
                let hit = cache.remove(at);
                let index = Arc::clone(&hit.1);
                cache.insert(0, hit);
                return index;
            }
        }
        // built outside the lock: another thread may build the same one meanwhile
        let index = Arc::new(Lookups::build(kb));
        let mut cache = lock(&CACHE);
        if !cache.iter().any(|(s, _)| *s == stamp) {
            cache.insert(0, (stamp, Arc::clone(&index)));
            cache.truncate(KEEP);
        }
        index
    }

    fn build(kb: &Snapshot) -> Lookups {
        let mut by_predicate: FxHashMap<TermId, Vec<(TermId, TermId)>> = FxHashMap::default();
        let mut by_object: FxHashMap<TermId, Vec<(TermId, TermId)>> = FxHashMap::default();
        let mut subjects: FxHashMap<TermId, Vec<TermId>> = FxHashMap::default();
        for (s, ent) in kb.entities() {
            for (i, e) in ent.out.iter().enumerate() {
                // `out` is sorted by property: one entry per property
                if i == 0 || ent.out[i - 1].p != e.p {
                    subjects.entry(e.p).or_default().push(s);
                }
            }
            for &(p, o) in &ent.extra {
                if !kb.yields_plain(s, p, o) {
                    by_predicate.entry(p).or_default().push((o, s));
                    by_object.entry(o).or_default().push((p, s));
                }
            }
        }
        let sorted = |m: FxHashMap<TermId, Vec<(TermId, TermId)>>| {
            m.into_iter()
                .map(|(k, mut v)| {
                    v.sort_unstable();
                    (k, Arc::from(v))
                })
                .collect()
        };
        Lookups {
            // the entities are read in id order
            subjects: subjects
                .into_iter()
                .map(|(p, v)| (p, Arc::from(v)))
                .collect(),
            by_predicate: sorted(by_predicate),
            by_object: sorted(by_object),
        }
    }

    /// The subjects of the facts with property `p`, in id order.
    pub(crate) fn subjects(&self, p: TermId) -> Arc<[TermId]> {
        self.subjects
            .get(&p)
            .cloned()
            .unwrap_or_else(|| Arc::new([]))
    }

    /// The plain triples `(s, p, o)` with an unbound subject and `p` or `o` bound (nothing
    /// when both are unbound: that lookup reads every entity anyway).
    pub(crate) fn matching(&self, p: Option<TermId>, o: Option<TermId>) -> Matches {
        let of = |m: &FxHashMap<TermId, Arc<[(TermId, TermId)]>>, k: TermId| {
            m.get(&k).cloned().unwrap_or_else(|| Arc::new([]))
        };
        let (pairs, bound, by_predicate) = match (p, o) {
            (Some(p), _) => (of(&self.by_predicate, p), p, true),
            (None, Some(o)) => (of(&self.by_object, o), o, false),
            (None, None) => (Arc::from([]), TermId(0), true),
        };
        let range = match (p, o) {
            (Some(_), Some(o)) => key_range(&pairs, o),
            _ => 0..pairs.len(),
        };
        Matches {
            pairs,
            range,
            bound,
            by_predicate,
        }
    }
}

/// The plain triples of one lookup (see [`Lookups::matching`]).
pub(crate) struct Matches {
    pairs: Arc<[(TermId, TermId)]>,
    range: std::ops::Range<usize>,
    /// The predicate, or the object.
    bound: TermId,
    by_predicate: bool,
}

impl Iterator for Matches {
    type Item = [TermId; 3];

    fn next(&mut self) -> Option<[TermId; 3]> {
        let (k, s) = self.pairs[self.range.next()?];
        Some(if self.by_predicate {
            [s, self.bound, k]
        } else {
            [s, k, self.bound]
        })
    }
}

/// The positions of a sorted slice's entries whose first element is `k`.
fn key_range(v: &[(TermId, TermId)], k: TermId) -> std::ops::Range<usize> {
    let start = v.partition_point(|e| e.0 < k);
    start..start + v[start..].partition_point(|e| e.0 == k)
}

#[cfg(test)]
mod tests {
    use crate::kb::World;
    use crate::sparql::{QueryOutcome, query};

    fn subjects(kb: &crate::Snapshot, q: &str) -> usize {
        match query(kb, q).unwrap() {
            QueryOutcome::Solutions { rows, .. } => rows.len(),
            other => panic!("{other:?}"),
        }
    }

    /// A write gives the snapshot a new content stamp, so its plain triples are indexed anew:
    /// a declaration added or taken away shows in the next lookup by predicate and object.
    #[test]
    fn lookups_follow_the_writes() {
        let w = World::new();
        let a = w.create_agent("robot").unwrap();
        a.load_text(
            "@prefix : <http://kbreg.org/onto#> . @prefix owl: <http://www.w3.org/2002/07/owl#> .
             :a a owl:NamedIndividual . :b a owl:NamedIndividual . :a :isOn :b .",
            "ttl",
            "kb.ttl",
        )
        .unwrap();
        let q = "SELECT ?x WHERE { ?x a owl:NamedIndividual }";
        let by_object = "SELECT ?x ?p WHERE { ?x ?p owl:NamedIndividual }";
        assert_eq!(subjects(&a.snapshot(), q), 2);
        assert_eq!(subjects(&a.snapshot(), by_object), 2);
        crate::sparql::update(&a, "INSERT DATA { :c a owl:NamedIndividual }").unwrap();
        assert_eq!(subjects(&a.snapshot(), q), 3);
        assert_eq!(subjects(&a.snapshot(), by_object), 3);
        crate::sparql::update(&a, "DELETE DATA { :a a owl:NamedIndividual }").unwrap();
        assert_eq!(subjects(&a.snapshot(), q), 2);
        // an overlay's content is its own: its lookups are not its base's
        let base = a.snapshot();
        let planned = base
            .overlay(&[crate::Change::Add(crate::Triple::new("b", "isOn", "c"))])
            .unwrap();
        let on = "SELECT ?x WHERE { ?x :isOn ?y }";
        assert_eq!(subjects(&planned, on), 2);
        assert_eq!(subjects(&base, on), 1);
    }
}
