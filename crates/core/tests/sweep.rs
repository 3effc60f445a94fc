//! Reclaiming names: a world whose writes keep naming new objects and taking them back stays
//! its size, and nothing that can still read a name loses it — a snapshot or an overlay held
//! across sweeps answers as before, current snapshots answer as before, readers and writers
//! racing sweeps always read the names they found.

use kbreg_core::reg::{RegEngine, RegRequest};
use kbreg_core::sparql::{self, QueryOutcome};
use kbreg_core::vocab::Literal;
use kbreg_core::{Agent, Change, Snapshot, Triple, Value, World};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// The sorting scene (geometry, spatial facts) as agent `human_0`.
fn scene() -> (World, Arc<Agent>) {
    let world = World::new();
    let common = [root().join("ontologies/common/tabletop.ttl")];
    let own = [root().join("ontologies/sorting")];
    let agent = world.create_agent_from("human_0", &common, &own).unwrap();
    let declared = "@prefix : <http://kbreg.org/onto#> .\n\
        @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
        :hasText a owl:DatatypeProperty .\n :isOnTopOf a owl:ObjectProperty .\n";
    agent.load_text(declared, "ttl", "declared.ttl").unwrap();
    (world, agent)
}

/// The facts of a new object `name`: a type, a relation, a literal only it has.
fn facts(name: &str) -> Vec<Triple> {
    vec![
        Triple::new(name, "isA", "Cube"),
        Triple::new(name, "isOnTopOf", "table_1"),
        Triple::with_value(
            name,
            "hasText",
            Value::Literal(Literal::string(&format!("note of {name}"))),
        ),
    ]
}

fn add(names: &[String]) -> Vec<Change> {
    names
        .iter()
        .flat_map(|n| facts(n))
        .map(Change::Add)
        .collect()
}

fn remove(names: &[String]) -> Vec<Change> {
    names
        .iter()
        .flat_map(|n| facts(n))
        .map(Change::Remove)
        .collect()
}

fn batch(round: usize, tag: &str) -> Vec<String> {
    (0..20).map(|i| format!("{tag}_{round}_{i}")).collect()
}

/// Every triple SPARQL sees, as text, sorted.
fn triples(kb: &Snapshot) -> Vec<String> {
    let QueryOutcome::Solutions { rows, .. } =
        sparql::query(kb, "SELECT ?s ?p ?o WHERE { ?s ?p ?o }").unwrap()
    else {
        panic!("a SELECT answers solutions")
    };
    let mut out: Vec<String> = rows
        .iter()
        .map(|r| {
            r.iter()
                .map(|t| t.as_ref().map_or("-".to_string(), ToString::to_string))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect();
    out.sort();
    out
}

/// Each record's id with its name.
fn names(kb: &Snapshot) -> Vec<(u32, String)> {
    kb.entities()
        .map(|(id, _)| (id.0, format!("{:?}", kb.terms().get(id))))
        .collect()
}

fn expression(kb: &Arc<Snapshot>, target: &str) -> String {
    let answer = RegEngine::new()
        .refer(kb, &RegRequest::new(target))
        .unwrap();
    answer.expression.text.clone()
}

/// Writes that name 20 new objects each and take back those of the fifth write before
/// (the mixed soak's pattern) leave the table its size.
#[test]
fn names_written_and_taken_back_are_reclaimed() {
    let (world, agent) = scene();
    let start = world.terms().live();
    for round in 0..400 {
        let mut changes = add(&batch(round, "churn"));
        if round >= 5 {
            changes.extend(remove(&batch(round - 5, "churn")));
        }
        agent.apply(&changes).unwrap();
    }
    let live = world.terms().live();
    // 400 × 20 objects and their notes named; 100 objects are live at the end
    assert!(
        live < start + 2_500,
        "{live} terms in use, {start} at the start: the names taken back stay"
    );
    for round in 395..400 {
        let name = format!("churn_{round}_0");
        assert!(agent.snapshot().require(&name).is_ok(), "{name} is live");
    }
    assert!(world.terms().find_name("churn_10_0").is_none());
}

/// A snapshot held across sweeps reads every name it holds, though every one of its objects
/// was taken back, swept and their slots offered to new names; once it drops they are freed.
#[test]
fn a_snapshot_held_across_sweeps_keeps_every_name() {
    let (world, agent) = scene();
    let old_names = batch(0, "old");
    agent.apply(&add(&old_names)).unwrap();
    let held = agent.snapshot();
    let before = (triples(&held), names(&held));
    agent.apply(&remove(&old_names)).unwrap();
    let report = world.sweep();
    assert!(
        report.retired >= 40,
        "{report:?}: the old objects and notes"
    );
    // new names, which would take freed slots
    for round in 1..5 {
        agent.apply(&add(&batch(round, "new"))).unwrap();
        world.sweep();
    }
    assert_eq!((triples(&held), names(&held)), before);
    assert!(held.require("old_0_3").is_ok(), "found by name too");
    drop(held);
    world.sweep();
    world.sweep();
    assert!(world.terms().find_name("old_0_3").is_none());
    assert_eq!(world.terms().retired(), 0, "nothing older is held");
}

/// An overlay naming new things and built on an old snapshot answers the same after sweeps.
#[test]
fn an_overlay_held_across_sweeps_keeps_its_names() {
    let (world, agent) = scene();
    agent.apply(&add(&batch(0, "base"))).unwrap();
    let base = agent.snapshot();
    let overlay = base
        .overlay(&[
            Change::Add(Triple::new("ghost", "isOnTopOf", "base_0_1")),
            Change::Add(Triple::new("ghost", "isA", "Cube")),
        ])
        .unwrap();
    let before = triples(&overlay);
    agent.apply(&remove(&batch(0, "base"))).unwrap();
    for round in 1..4 {
        agent.apply(&add(&batch(round, "other"))).unwrap();
        world.sweep();
    }
    assert_eq!(triples(&overlay), before);
    assert!(overlay.require("ghost").is_ok());
    drop((overlay, base));
    world.sweep();
    assert!(world.terms().find_name("ghost").is_none());
    assert!(world.terms().find_name("base_0_1").is_none());
}

/// Sweeps change no answer about the current beliefs: queries, descriptions, REG.
#[test]
fn sweeps_change_no_answer() {
    let (world, agent) = scene();
    let kb = agent.snapshot();
    let cubes: Vec<String> = kb
        .entities()
        .filter(|(id, _)| kb.is_individual(*id))
        .map(|(id, _)| kb.terms().display(id).to_string())
        .filter(|n| n.starts_with('C') && n.len() <= 3)
        .collect();
    assert!(!cubes.is_empty(), "the scene has cubes");
    let said =
        |kb: &Arc<Snapshot>| -> Vec<String> { cubes.iter().map(|c| expression(kb, c)).collect() };
    let before = (triples(&kb), said(&kb));
    drop(kb);
    for round in 0..6 {
        agent.apply(&add(&batch(round, "tmp"))).unwrap();
        agent.apply(&remove(&batch(round, "tmp"))).unwrap();
        assert!(world.sweep().retired > 0);
    }
    let now = agent.snapshot();
    assert_eq!((triples(&now), said(&now)), before);
}

/// Readers and writers racing sweeps: every name a reader finds on its snapshot stays that
/// name while it holds the snapshot, and writes never lose a name.
#[test]
fn readers_and_writers_racing_sweeps_keep_their_names() {
    let (world, agent) = scene();
    let stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let writers: Vec<_> = (0..2)
            .map(|w| {
                let agent = &agent;
                s.spawn(move || {
                    for round in 0..60 {
                        let tag = format!("w{w}");
                        let mut changes = add(&batch(round, &tag));
                        if round >= 3 {
                            changes.extend(remove(&batch(round - 3, &tag)));
                        }
                        agent.apply(&changes).unwrap();
                    }
                })
            })
            .collect();
        for _ in 0..2 {
            s.spawn(|| {
                while !stop.load(Ordering::Relaxed) {
                    let kb = agent.snapshot();
                    let seen = names(&kb);
                    let found: Vec<_> = ["w0_1_1", "w1_2_2", "C1"]
                        .iter()
                        .filter_map(|n| kb.terms().find_name(n).map(|id| (id, *n)))
                        .collect();
                    std::thread::yield_now();
                    assert_eq!(names(&kb), seen, "a held snapshot's names changed");
                    for (id, n) in found {
                        assert_eq!(&*kb.terms().display(id), n, "a name changed");
                    }
                }
            });
        }
        s.spawn(|| {
            while !stop.load(Ordering::Relaxed) {
                world.sweep();
                std::thread::yield_now();
            }
        });
        for w in writers {
            w.join().unwrap();
        }
        stop.store(true, Ordering::Relaxed);
    });
    let kb = agent.snapshot();
    for w in 0..2 {
        for round in 57..60 {
            for i in 0..20 {
                let name = format!("w{w}_{round}_{i}");
                let id = kb.require(&name).unwrap();
                assert_eq!(&*kb.terms().display(id), name);
            }
        }
    }
    world.sweep();
    assert!(world.terms().find_name("w0_10_0").is_none());
}

#[derive(Debug, Clone)]
enum Op {
    /// Add the objects of batch `n`.
    Add(usize),
    /// Take back those of batch `n`.
    Remove(usize),
    /// Hold the current snapshot.
    Hold,
    /// Hold an overlay on the current snapshot naming a new object after batch `n`.
    Overlay(usize),
    /// Drop the `n`-th held state (modulo how many are held).
    Release(usize),
    Sweep,
}

fn op() -> impl proptest::strategy::Strategy<Value = Op> {
    use proptest::prelude::*;
    prop_oneof![
        (0..6usize).prop_map(Op::Add),
        (0..6usize).prop_map(Op::Remove),
        Just(Op::Hold),
        (0..6usize).prop_map(Op::Overlay),
        (0..8usize).prop_map(Op::Release),
        Just(Op::Sweep),
    ]
}

/// A held state's triples and names, as read when it was taken.
type Seen = Vec<String>;
type Names = Vec<(u32, String)>;

fn small(n: usize) -> Vec<String> {
    (0..3).map(|i| format!("obj_{n}_{i}")).collect()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Any sequence of writes, held snapshots and overlays, drops and sweeps: every state
    /// held reads its triples and names as when it was taken, and once nothing is held and
    /// two sweeps ran, the table holds only what the agent names (and the vocabulary).
    #[test]
    fn held_states_keep_their_names_whatever_the_sweeps(ops in proptest::collection::vec(op(), 1..40)) {
        let world = World::new();
        let agent = world.create_agent("robot").unwrap();
        let declared = "@prefix : <http://kbreg.org/onto#> .\n\
            @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
            :hasText a owl:DatatypeProperty .\n :isOnTopOf a owl:ObjectProperty .\n\
            :table_1 a owl:NamedIndividual .\n :Cube a owl:Class .\n";
        agent.load_text(declared, "ttl", "declared.ttl").unwrap();
        let empty = world.terms().live();
        let mut held: Vec<(Snapshot, Seen, Names)> = Vec::new();
        for op in ops {
            match op {
                Op::Add(n) => { let _ = agent.apply(&add(&small(n))); }
                Op::Remove(n) => { let _ = agent.apply(&remove(&small(n))); }
                Op::Hold => {
                    let kb = (*agent.snapshot()).clone();
                    let seen = (triples(&kb), names(&kb));
                    held.push((kb, seen.0, seen.1));
                }
                Op::Overlay(n) => {
                    let ghost = format!("ghost_{n}");
                    let kb = agent
                        .snapshot()
                        .overlay(&add(std::slice::from_ref(&ghost)))
                        .unwrap();
                    let seen = (triples(&kb), names(&kb));
                    held.push((kb, seen.0, seen.1));
                }
                Op::Release(i) => {
                    if !held.is_empty() {
                        let at = i % held.len();
                        held.remove(at);
                    }
                }
                Op::Sweep => { world.sweep(); }
            }
            for (kb, t, n) in &held {
                proptest::prop_assert_eq!(&triples(kb), t);
                proptest::prop_assert_eq!(&names(kb), n);
            }
        }
        drop(held);
        world.sweep();
        world.sweep();
        let kb = agent.snapshot();
        let mut used = std::collections::BTreeSet::new();
        for (id, e) in kb.entities() {
            used.insert(id);
            used.extend(e.out.iter().flat_map(|x| [x.p, x.o]));
            used.extend(e.types.iter().copied());
        }
        let live = world.terms().live();
        proptest::prop_assert!(live <= empty + used.len(), "{} live, {} empty, {} used", live, empty, used.len());
        proptest::prop_assert_eq!(world.terms().retired(), 0);
    }
}
