//! The world's side of reclaiming terms (see `vocab::interner::reclaim` for why it is safe):
//! every term a snapshot names, and the sweep that collects those of every agent's current
//! snapshot while no change can be published, retires the rest and moves the current
//! snapshots to the new epoch.

use super::snapshot::{Entity, Snapshot};
use super::{Agent, Durability, World};
use crate::vocab::{Interner, TermId};
use std::collections::BTreeMap;
use std::sync::{Arc, RwLock, Weak};

/// The agents of a world, by name.
pub(super) type Agents = RwLock<BTreeMap<String, Arc<Agent>>>;

/// What a sweep did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SweepReport {
    /// Terms retired: no agent's current snapshot, open write or overlay names them. They are
    /// freed once no older snapshot lives (at once when none does).
    pub retired: usize,
    /// Terms in use after it (retired ones not yet freed included).
    pub live: usize,
}

impl Entity {
    fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        self.asserted_types
            .iter()
            .chain(&self.types)
            .chain(&self.direct_types)
            .chain(&self.closed_types)
            .chain(&self.instances)
            .for_each(|x| f(*x));
        for e in &self.out {
            f(e.p);
            f(e.o);
        }
        for (a, b) in self.inc.iter().chain(&self.extra) {
            f(*a);
            f(*b);
        }
    }
}

impl Snapshot {
    /// Every term this snapshot names: its records and everything in them, its schema, its
    /// geometry, the edges a batch keeps aside (none in a published snapshot).
    pub(crate) fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        for (id, e) in self.entities.iter() {
            f(id);
            e.visit_terms(f);
        }
        self.schema.visit_terms(f);
        self.space.visit_terms(f);
        for (id, pending) in &self.pending_inc {
            f(*id);
            for (a, b) in pending.added.iter().chain(&pending.removed) {
                f(*a);
                f(*b);
            }
        }
    }
}

impl Durability {
    /// Sweeps the term table when it grew by a quarter since the last sweep. Called by a
    /// write after its publication, outside the gate.
    pub(super) fn sweep_if_due(&self, terms: &Interner) {
        if terms.sweep_due() {
            self.sweep(terms);
        }
    }

    /// Sweeps the term table: with no change between its journal record and its
    /// publication (the gate's write side), every term of every agent's current snapshot is
    /// collected, the others retired (see [`Interner::sweep`]), and the current snapshots
    /// replaced by copies in the new epoch, under new content stamps (so that nothing cached
    /// for a stamp of the old epoch is read with the new one).
    fn sweep(&self, terms: &Interner) -> SweepReport {
        let Some(agents) = self.agents.get().and_then(Weak::upgrade) else {
            return SweepReport {
                retired: 0,
                live: terms.live(),
            };
        };
        let ended = {
            let _gate = crate::sync::write(&self.gate);
            let agents: Vec<Arc<Agent>> = crate::sync::read(&agents).values().cloned().collect();
            let mut live = vec![false; terms.len()];
            let snapshots: Vec<Arc<Snapshot>> = agents.iter().map(|a| a.snapshot()).collect();
            for s in &snapshots {
                s.visit_terms(&mut |id| {
                    if let Some(l) = live.get_mut(id.index()) {
                        *l = true;
                    }
                });
            }
            let sweep = terms.sweep(&live);
            // agents that shared a stamp (a fork and its source) share the new one
            let mut stamps = BTreeMap::new();
            for (agent, old) in agents.iter().zip(snapshots) {
                let mut moved = (*old).clone();
                moved.epoch = sweep.begun.clone();
                moved.stamp = *stamps
                    .entry(old.stamp)
                    .or_insert_with(super::snapshot::next_stamp);
                *crate::sync::write(&agent.current) = Arc::new(moved);
            }
            (sweep.ended, sweep.retired)
        };
        let (ended, retired) = ended;
        drop(ended);
        terms.free_retired();
        SweepReport {
            retired,
            live: terms.live(),
        }
    }
}

impl World {
    /// Reclaims the terms no agent names any more (a write runs it by itself once the table
    /// grew by a quarter): retired now, freed once no snapshot older than the sweep lives.
    /// Snapshots handed out before still read every name they hold.
    pub fn sweep(&self) -> SweepReport {
        self.durability.sweep(&self.terms)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reason::profile::Profile;
    use rustc_hash::FxHashSet;
    use std::path::PathBuf;

    /// Every id written anywhere in a snapshot, read off its `Debug` form (which prints every
    /// field, so a field the visitor forgot shows here), the term table's and epoch's left out.
    fn every_id_printed(kb: &Snapshot) -> FxHashSet<TermId> {
        let text = format!("{kb:?}");
        text.match_indices("TermId(")
            .filter_map(|(at, m)| {
                let rest = &text[at + m.len()..];
                rest[..rest.find(')')?].parse().ok().map(TermId)
            })
            .collect()
    }

    /// The visitor names every id of a snapshot, but the core's vocabulary, which sweeps
    /// keep anyway: on geometry (SOMA and KnowRob patterns, spatial facts, viewpoints) and on
    /// the rules beyond `core` (class expressions, SWRL).
    #[test]
    fn the_visitor_names_every_id_a_snapshot_holds() {
        let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
        let world = World::new();
        for (name, common, file) in [
            (
                "human_0",
                vec![root.join("ontologies/scalise/common_ground.ttl")],
                "ontologies/scalise/configurations/configuration_01.ttl",
            ),
            (
                "robot",
                vec![],
                "ontologies/knowrob_map/ccrl2_semantic_map.owl",
            ),
        ] {
            world
                .create_agent_from(name, &common, &[root.join(file)])
                .unwrap();
        }
        let rules = "@prefix : <http://kbreg.org/onto#> .\n\
            @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
            @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
            @prefix swrl: <http://www.w3.org/2003/11/swrl#> .\n\
            :Full owl:equivalentClass [ a owl:Restriction ; owl:onProperty :holds ; \
               owl:someValuesFrom :Thing1 ] .\n\
            :Red owl:equivalentClass [ a owl:Restriction ; owl:onProperty :colour ; \
               owl:hasValue :red ] .\n\
            :Pair owl:equivalentClass [ owl:oneOf ( :a :b ) ] .\n\
            :holds rdfs:domain :Holder ; rdfs:range :Held ; a owl:FunctionalProperty .\n\
            :a :holds :t ; :colour :red .\n :t a :Thing1 .\n\
            :r a swrl:Imp ; swrl:body ( [ a swrl:ClassAtom ; swrl:classPredicate :Red ; \
               swrl:argument1 :x ] ) ; swrl:head ( [ a swrl:ClassAtom ; \
               swrl:classPredicate :Marked ; swrl:argument1 :x ] ) .\n";
        for profile in [Profile::OwlRl, Profile::Ontologenius] {
            let name = format!("rules_{}", profile.name());
            let agent = world
                .create_agent_as(&name, profile, vec![], &Default::default())
                .unwrap();
            agent.load_text(rules, "ttl", "rules.ttl").unwrap();
        }
        let kb = |name: &str| world.agent(name).unwrap().snapshot();
        assert!(!kb("human_0").space().is_empty() && !kb("robot").space().is_empty());
        assert!(kb("rules_owl-rl").schema.rl.is_some());
        for name in world.agent_names() {
            let kb = kb(&name);
            let mut visited = FxHashSet::default();
            kb.visit_terms(&mut |id| {
                visited.insert(id);
            });
            let missed: Vec<_> = every_id_printed(&kb)
                .into_iter()
                .filter(|id| !visited.contains(id))
                .filter(|id| {
                    id.index() >= crate::vocab::Voc::ALL.len()
                        && !crate::vocab::interner::reclaim::kept(&kb.terms.get(*id))
                })
                .map(|id| kb.terms.get(id))
                .collect();
            assert!(missed.is_empty(), "{name}: not visited: {missed:?}");
            assert!(visited.len() > 20, "{name}: {} terms", visited.len());
        }
    }

    /// A sweep collects every agent's terms: with agents that use every kind of term, it
    /// retires only those none of them names.
    #[test]
    fn a_sweep_retires_what_no_agent_names() {
        let world = World::new();
        let a = world.create_agent("a").unwrap();
        let text = "@prefix : <http://kbreg.org/onto#> .\n:cup :isIn :box ; :note \"a\" .\n";
        a.load_text(text, "ttl", "cup.ttl").unwrap();
        let stray = world.terms().iri("http://example.org/stray");
        assert_eq!(world.sweep().retired, 1);
        assert_eq!(&*world.terms().display(stray), "");
        assert!(a.snapshot().require("cup").is_ok());
    }
}
