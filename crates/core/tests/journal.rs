//! The durability hook: every change reaches the journal before it is published, the
//! journaled deltas fold into exactly the agents' asserted states, and an agent rebuilt from
//! its asserted state equals the live one (every inference, flag, type and version); a
//! journal that fails aborts the change.

use kbreg_core::kb::asserted::Asserted;
use kbreg_core::kb::journal::{Entry, Journal, JournalError};
use kbreg_core::vocab::{Interner, Literal, TermId};
use kbreg_core::{Change, KbError, Snapshot, Triple, Value, World};
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

const SCHEMA: &str = r#"
@prefix : <http://example.org/t#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:Object a owl:Class . :Container rdfs:subClassOf :Object . :Cup rdfs:subClassOf :Container .
:isIn a owl:ObjectProperty, owl:TransitiveProperty ; owl:inverseOf :hasIn .
:isInContainer rdfs:subPropertyOf :isIn .
:nextTo a owl:ObjectProperty, owl:SymmetricProperty .
:hasText a owl:DatatypeProperty .
:grandParentOf a owl:ObjectProperty ; owl:propertyChainAxiom ( :parentOf :parentOf ) .
:parentOf a owl:ObjectProperty .
:cup_0 a :Cup ; rdfs:label "the cup"@en .
"#;

/// A journal that folds what it receives into asserted states, as a store does at startup;
/// it can be told to fail.
#[derive(Default)]
struct Folding {
    agents: Mutex<BTreeMap<String, Asserted>>,
    fail: AtomicBool,
}

impl Journal for Folding {
    fn commit(&self, _: &Interner, entry: &Entry<'_>) -> Result<(), JournalError> {
        if self.fail.load(Ordering::Relaxed) {
            return Err(JournalError::new("disk full"));
        }
        let mut agents = self.agents.lock().unwrap();
        match entry {
            Entry::Create(s) => {
                agents.insert(s.agent().to_string(), Asserted::of(s));
            }
            Entry::Fork { source, agent } => {
                let mut copy = agents[source.agent()].clone();
                assert_eq!(
                    copy.version,
                    source.version(),
                    "a fork copies the journaled source"
                );
                copy.agent = agent.to_string();
                agents.insert(agent.to_string(), copy);
            }
            Entry::Write {
                agent,
                version,
                delta,
            } => agents
                .get_mut(*agent)
                .unwrap()
                .apply(*version, delta)
                .map_err(JournalError::new)?,
            Entry::Delete { agent } => {
                agents.remove(*agent);
            }
        }
        Ok(())
    }
}

fn journaled_world() -> (World, Arc<Folding>) {
    let world = World::new();
    let journal = Arc::new(Folding::default());
    assert!(world.set_journal(journal.clone()));
    let robot = world.create_agent("robot").unwrap();
    robot.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
    (world, journal)
}

/// Everything a snapshot holds, inferences included, by name.
fn contents(kb: &Snapshot) -> Vec<String> {
    let mut out = vec![
        format!("version {} language {}", kb.version(), kb.language()),
        format!("axioms {:?}", kb.schema().axioms()),
        format!("counts {} {}", kb.asserted_count(), kb.visible_count()),
    ];
    // a record emptied by removals is the same as no record
    let empty = |e: &kbreg_core::kb::snapshot::Entity| {
        !e.individual
            && e.asserted_types.is_empty()
            && e.types.is_empty()
            && e.out.is_empty()
            && e.inc.is_empty()
            && e.labels.is_empty()
            && e.instances.is_empty()
    };
    for (id, e) in kb.entities().filter(|(_, e)| !empty(e)) {
        let n = |t: &TermId| kb.name(*t);
        out.push(format!(
            "{} ind={} asserted={:?} types={:?} labels={:?} out={:?} inc={:?} inst={:?}",
            n(&id),
            e.individual,
            e.asserted_types.iter().map(n).collect::<Vec<_>>(),
            e.types.iter().map(n).collect::<Vec<_>>(),
            e.labels,
            e.out
                .iter()
                .map(|x| (n(&x.p), n(&x.o), x.flags))
                .collect::<Vec<_>>(),
            e.inc.iter().map(|(p, s)| (n(p), n(s))).collect::<Vec<_>>(),
            e.instances.iter().map(n).collect::<Vec<_>>(),
        ));
    }
    out
}

/// The journal's fold equals each agent's asserted state, and a world rebuilt from it (terms
/// interned in the same order) equals the live one.
fn check_rebuild(world: &World, journal: &Folding) {
    let folded = journal.agents.lock().unwrap().clone();
    assert_eq!(
        folded.keys().cloned().collect::<Vec<_>>(),
        world.agent_names()
    );
    let rebuilt = World::new();
    for i in 0..world.terms().len() {
        let id = TermId::from_index(i);
        assert_eq!(rebuilt.terms().intern(world.terms().get(id)), id);
    }
    for (name, asserted) in &folded {
        let live = world.agent(name).unwrap().snapshot();
        assert_eq!(asserted, &Asserted::of(&live), "fold of {name}");
        let again = rebuilt.restore(asserted).unwrap().snapshot();
        assert_eq!(contents(&again), contents(&live), "rebuild of {name}");
    }
}

#[derive(Debug, Clone)]
enum Op {
    Add(usize, usize, usize),
    Remove(usize, usize, usize),
    Type(usize, bool),
    Sparql(usize, usize),
    Schema(bool),
    Fork,
    Delete,
    Language,
}

const PROPS: [&str; 5] = ["isIn", "isInContainer", "nextTo", "parentOf", "hasText"];
const CLASSES: [&str; 3] = ["Cup", "Container", "Object"];

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        6 => (0..6usize, 0..PROPS.len(), 0..6usize).prop_map(|(s, p, o)| Op::Add(s, p, o)),
        3 => (0..6usize, 0..PROPS.len(), 0..6usize).prop_map(|(s, p, o)| Op::Remove(s, p, o)),
        2 => (0..6usize, any::<bool>()).prop_map(|(i, add)| Op::Type(i, add)),
        2 => (0..6usize, 0..6usize).prop_map(|(s, o)| Op::Sparql(s, o)),
        1 => any::<bool>().prop_map(Op::Schema),
        1 => Just(Op::Fork),
        1 => Just(Op::Delete),
        1 => Just(Op::Language),
    ]
}

fn run(world: &World, ops: &[Op]) {
    let mut forks = 0;
    for (k, op) in ops.iter().enumerate() {
        let names = world.agent_names();
        let agent = world.agent(&names[k % names.len()]).unwrap();
        let item = |i: usize| format!("item_{i}");
        let triple = |s: usize, p: usize, o: usize| {
            if PROPS[p] == "hasText" {
                Triple::with_value(
                    item(s),
                    "hasText",
                    Value::Literal(Literal::string(&format!("text {o}"))),
                )
            } else {
                Triple::new(item(s), PROPS[p], item(o))
            }
        };
        // errors (removing an inferred fact, an unknown agent) are part of the game
        let _ = match op {
            Op::Add(s, p, o) => agent.apply(&[Change::Add(triple(*s, *p, *o))]).map(|_| ()),
            Op::Remove(s, p, o) => agent
                .apply(&[Change::Remove(triple(*s, *p, *o))])
                .map(|_| ()),
            Op::Type(i, add) => {
                let t = Triple::new(item(*i), "isA", CLASSES[i % 3]);
                let c = if *add { Change::Add(t) } else { Change::Remove(t) };
                agent.apply(&[c]).map(|_| ())
            }
            Op::Sparql(s, o) => kbreg_core::sparql::update(
                &agent,
                &format!(
                    "PREFIX : <http://kbreg.org/onto#> DELETE {{ ?x :nextTo ?y }} WHERE {{ ?x :nextTo ?y }} ; \
                     INSERT DATA {{ :item_{s} :nextTo :item_{o} . :item_{s} :isIn :item_{o} }}"
                ),
            )
            .map(|_| ())
            .map_err(|e| KbError::Journal(JournalError::new(e.to_string()))),
            Op::Schema(add) => {
                let t = Triple::new("isInContainer", "rdfs:subPropertyOf", "nextTo");
                let c = if *add { Change::Add(t) } else { Change::Remove(t) };
                agent.apply(&[c]).map(|_| ())
            }
            Op::Fork => {
                forks += 1;
                world.fork(agent.name(), &format!("fork_{forks}")).map(|_| ())
            }
            Op::Delete if names.len() > 1 => world.delete_agent(agent.name()),
            Op::Delete => Ok(()),
            Op::Language => agent.set_language(["en", "fr"][k % 2]).map(|_| ()),
        };
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn journaled_deltas_rebuild_every_agent(ops in prop::collection::vec(op(), 1..40)) {
        let (world, journal) = journaled_world();
        run(&world, &ops);
        check_rebuild(&world, &journal);
    }
}

#[test]
fn the_bundled_scene_rebuilds_from_its_journal() {
    let (world, journal) = journaled_world();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../ontologies/sorting");
    let common = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../ontologies/common/tabletop.ttl"
    );
    world
        .create_agent_from("human_0", &[common.into()], &[dir.into()])
        .unwrap();
    world.fork("human_0", "plan").unwrap();
    let plan = world.agent("plan").unwrap();
    plan.apply(&[
        Change::Remove(Triple::new("C8", "isInArea", "area_black")),
        Change::Add(Triple::new("C8", "isInArea", "area_red")),
    ])
    .unwrap();
    check_rebuild(&world, &journal);
}

#[test]
fn a_failing_journal_publishes_nothing() {
    let (world, journal) = journaled_world();
    let robot = world.agent("robot").unwrap();
    let before = robot.snapshot();
    journal.fail.store(true, Ordering::Relaxed);
    let err = robot
        .apply(&[Change::Add(Triple::new("cup_0", "isIn", "box_1"))])
        .unwrap_err();
    assert!(
        matches!(err, KbError::Journal(ref m) if m.to_string() == "disk full"),
        "{err}"
    );
    assert!(err.to_string().contains("was not applied"), "{err}");
    assert_eq!(robot.version(), before.version());
    assert_eq!(robot.snapshot().stamp(), before.stamp());
    let update = kbreg_core::sparql::update(&robot, "INSERT DATA { :cup_0 :isIn :box_2 }");
    assert!(update.is_err());
    assert!(world.fork("robot", "plan").is_err());
    assert!(world.create_agent("human_0").is_err());
    assert!(world.delete_agent("robot").is_err());
    assert!(robot.set_language("fr").is_err());
    assert_eq!(world.agent_names(), vec!["robot"]);
    assert_eq!(robot.version(), before.version());
    journal.fail.store(false, Ordering::Relaxed);
    check_rebuild(&world, &journal);
}

#[test]
fn a_deleted_agent_takes_no_more_writes() {
    let (world, journal) = journaled_world();
    let robot = world.agent("robot").unwrap();
    world.create_agent("human_0").unwrap();
    world.delete_agent("robot").unwrap();
    let err = robot
        .apply(&[Change::Add(Triple::new("cup_0", "isIn", "box_1"))])
        .unwrap_err();
    assert_eq!(err, KbError::UnknownAgent("robot".into()));
    check_rebuild(&world, &journal);
}

#[test]
fn a_cut_sees_every_journaled_change_published() {
    let (world, journal) = journaled_world();
    let robot = world.agent("robot").unwrap();
    std::thread::scope(|s| {
        let writer = s.spawn(|| {
            for i in 0..200 {
                robot
                    .apply(&[Change::Add(Triple::new(
                        "cup_0",
                        "isIn",
                        format!("box_{i}"),
                    ))])
                    .unwrap();
            }
        });
        for _ in 0..50 {
            let (snaps, journaled) = world.cut(|| journal.agents.lock().unwrap()["robot"].version);
            assert_eq!(snaps[0].version(), journaled);
        }
        writer.join().unwrap();
    });
}

/// A term the agent only knew because facts named it is forgotten with the last of them (an
/// agent that adds and takes back facts about ever new objects stays its size); a declared
/// individual stays until its declaration is taken back; the journal rebuilds both alike.
#[test]
fn an_individual_only_named_goes_with_its_last_fact() {
    let (world, journal) = journaled_world();
    let robot = world.agent("robot").unwrap();
    robot
        .load_text(
            "@prefix : <http://kbreg.org/onto#> .\n\
             @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
             :box a owl:NamedIndividual .\n",
            "ttl",
            "box.ttl",
        )
        .unwrap();
    let declaration = || Triple::new("declared", "rdf:type", "owl:NamedIndividual");
    robot.apply(&[Change::Add(declaration())]).unwrap();
    let records = |kb: &Snapshot| kb.entities().count();
    let before = robot.snapshot();
    let facts = |s: &str| {
        vec![
            Triple::new(s, "isIn", "box"),
            Triple::with_value(s, "hasText", Value::Literal(Literal::string("a note"))),
            Triple::new(s, "isA", "Cup"),
        ]
    };
    for name in ["cup_1", "declared"] {
        robot
            .apply(&facts(name).into_iter().map(Change::Add).collect::<Vec<_>>())
            .unwrap();
    }
    let cup = world.terms().find_name("cup_1").unwrap();
    assert!(robot.snapshot().is_individual(cup));
    check_rebuild(&world, &journal);
    for name in ["cup_1", "declared"] {
        robot
            .apply(
                &facts(name)
                    .into_iter()
                    .map(Change::Remove)
                    .collect::<Vec<_>>(),
            )
            .unwrap();
    }
    let after = robot.snapshot();
    assert!(!after.is_individual(cup), "cup_1 is no longer known");
    let declared = world.terms().find_name("declared").unwrap();
    assert!(after.is_individual(declared), "a declaration stays");
    assert_eq!(
        records(&after),
        records(&before),
        "no record is left behind"
    );
    check_rebuild(&world, &journal);
    robot.apply(&[Change::Remove(declaration())]).unwrap();
    assert!(!robot.snapshot().is_individual(declared));
    assert_eq!(records(&robot.snapshot()), records(&before) - 1);
    check_rebuild(&world, &journal);
}
