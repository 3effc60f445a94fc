//! `restore` checks a dump against its header and refuses what does not match, leaving
//! nothing behind: a dump cut at any line (a statement boundary included), a version that is
//! not a number, an agent the header does not list, a header cut short. What it accepts
//! restores to the same agents, from TriG or N-Quads, for every ontology the repository holds.

mod common;

use common::{SCENE, TempDir, repo, state};
use kbreg_store::dump::{self, Format, RestoreError};
use kbreg_store::{Store, StoreError};
use std::path::{Path, PathBuf};

/// A few statements of each kind: a schema, typed individuals, relations, a label, a literal,
/// a blank node.
const SMALL: &str =
    "@prefix : <http://kbreg.org/onto#> . @prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:Object a owl:Class . :Cube rdfs:subClassOf :Object . :C1 a :Cube ; rdfs:label \"cube one\"@en .
:isIn a owl:ObjectProperty ; owl:inverseOf :hasIn . :isOn rdfs:subPropertyOf :isIn .
:C1 :isOn :C2 . :C2 a :Cube ; :isIn :box . :box :weight 3 . _:b :isIn :box .";

/// A store with the scene (or [`SMALL`]) in `robot`, a fork `human` with a French label, a
/// language with a space in it, and an empty agent; its dump in `format`.
fn dumped(dir: &Path, format: Format, scene: bool) -> String {
    let (world, _store, _) = Store::open(dir).unwrap();
    if scene {
        let scene: Vec<PathBuf> = SCENE.iter().map(|p| repo(p)).collect();
        world.create_agent_from("robot", &[], &scene).unwrap();
    } else {
        let robot = world.create_agent("robot").unwrap();
        robot.load_text(SMALL, "ttl", "small.ttl").unwrap();
    }
    let human = world.fork("robot", "human").unwrap();
    kbreg_core::sparql::update(&human, "INSERT DATA { :C1 rdfs:label \"le cube\"@fr }").unwrap();
    human.set_language("fr CA").unwrap();
    human.learn(&habits(), &Default::default()).unwrap();
    world.create_agent("empty").unwrap();
    drop((world, _store));
    let mut out = Vec::new();
    dump::dump(dir, format, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

/// What the fork `human` was heard to say.
fn habits() -> kbreg_core::kb::habits::Habits {
    kbreg_core::kb::habits::Habits::from_text(
        "descriptions 3\ntarget/colour/useful 2 3\ntarget/colour/useful/hasColor 2 3\n",
    )
    .unwrap()
}

fn restored_state(dir: &Path) -> std::collections::BTreeMap<String, common::Held> {
    let (world, _store, _) = Store::open(dir).unwrap();
    state(&world)
}

/// The directory holds nothing, and nothing was left beside it.
fn left_nothing(dir: &Path) {
    assert!(!dir.exists(), "{} was made", dir.display());
    let parent = dir.parent().unwrap();
    let name = dir.file_name().unwrap().to_string_lossy();
    for e in std::fs::read_dir(parent).unwrap() {
        let e = e.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!e.contains(&*name), "{e} left behind");
    }
}

#[test]
fn a_dump_restores_whole_from_trig_and_nquads() {
    for format in [Format::TriG, Format::NQuads] {
        let dir = TempDir::new();
        let text = dumped(&dir.0, format, true);
        let copy = TempDir::new();
        let report = dump::restore(&copy.0, &text, "dump").unwrap();
        assert_eq!(report.agents.len(), 3);
        assert!(
            restored_state(&copy.0) == restored_state(&dir.0),
            "{format:?}"
        );
        let (world, _s, _) = Store::open(&copy.0).unwrap();
        assert_eq!(world.agent("human").unwrap().snapshot().language(), "fr CA");
        assert_eq!(
            **world.agent("human").unwrap().snapshot().habits(),
            habits()
        );
        assert!(world.agent("robot").unwrap().snapshot().habits().is_empty());
    }
    // into an empty directory that exists
    let dir = TempDir::new();
    let text = dumped(&dir.0, Format::TriG, true);
    let copy = TempDir::new();
    std::fs::create_dir_all(&copy.0).unwrap();
    dump::restore(&copy.0, &text, "dump").unwrap();
    assert!(restored_state(&copy.0) == restored_state(&dir.0));
}

#[test]
fn a_dump_cut_at_any_line_is_refused_and_leaves_nothing() {
    let dir = TempDir::new();
    for format in [Format::TriG, Format::NQuads] {
        let _ = std::fs::remove_dir_all(&dir.0);
        let text = dumped(&dir.0, format, false);
        let ends: Vec<usize> = text.match_indices('\n').map(|(i, _)| i + 1).collect();
        let mut refused = 0;
        for &end in &ends[..ends.len() - 1] {
            let cut = &text[..end];
            // a TriG dump's last lines close the graph: the cut must drop a statement
            if cut.trim_end().ends_with('}') && !text[end..].contains(" .") {
                continue;
            }
            let copy = TempDir::new();
            let err = dump::restore(&copy.0, cut, "cut.trig")
                .err()
                .unwrap_or_else(|| panic!("{format:?} cut after byte {end} restored"));
            assert!(matches!(err, StoreError::Restore(_)), "{err}");
            left_nothing(&copy.0);
            refused += 1;
        }
        println!("{format:?}: {refused} cuts refused");
        assert!(refused > 20, "{format:?}: {refused}");
    }
}

fn refused(text: &str) -> RestoreError {
    let copy = TempDir::new();
    let err = dump::restore(&copy.0, text, "dump.trig").unwrap_err();
    left_nothing(&copy.0);
    match err {
        StoreError::Restore(e) => e,
        other => panic!("{other}"),
    }
}

#[test]
fn a_header_that_does_not_match_is_refused() {
    let dir = TempDir::new();
    let text = dumped(&dir.0, Format::TriG, true);
    let line = |name: &str| {
        text.lines()
            .find(|l| l.starts_with(&format!("# agent {name} ")))
            .unwrap()
            .to_string()
    };
    // a version that is not a number
    let robot = line("robot");
    let bad = text.replace(&robot, &robot.replace("version ", "version x"));
    let e = refused(&bad);
    assert!(matches!(e, RestoreError::Header { line: 4, .. }), "{e}");
    assert!(e.to_string().contains("is not a number"), "{e}");
    // no version at all
    let v = robot.split(' ').nth(4).unwrap();
    let e = refused(&text.replace(&robot, &robot.replace(&format!("version {v} "), "")));
    assert!(e.to_string().contains("has no version"), "{e}");
    // an agent missing from the header: its graph is refused, and the count is off
    let e = refused(&text.replace(&format!("{}\n", line("human")), ""));
    assert!(matches!(e, RestoreError::Header { line: 1, .. }), "{e}");
    let without_human: String = text
        .lines()
        .filter(|l| *l != line("human") && !l.starts_with("# habits human "))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = refused(&without_human.replace(": 3 agents", ": 2 agents"));
    assert!(
        matches!(e, RestoreError::Graph { ref why, .. } if why.contains("`human`, which the header does not list")),
        "{e}"
    );
    // a statement count that does not match what the graph holds
    let e = refused(&text.replace(&robot, &robot.replace("statements ", "statements 1")));
    assert!(
        matches!(e, RestoreError::Count { ref agent, .. } if agent == "robot"),
        "{e}"
    );
    // habits of an agent the header does not list, or that do not read
    let e = refused(&text.replace("# habits human ", "# habits nobody "));
    assert!(
        e.to_string().contains("`nobody`, which is not listed"),
        "{e}"
    );
    let e = refused(&text.replace("colour/useful 2 3", "colour/useful 4 3"));
    assert!(e.to_string().contains("is not `key used seen`"), "{e}");
    // not a dump
    let e = refused("<http://a> <http://b> <http://c> <http://kbreg.org/agent/x> .\n");
    assert!(e.to_string().contains("not a kbreg dump"), "{e}");
}

/// A state with its blank nodes' labels taken out (a load labels them afresh), as a
/// multiset of statements.
fn without_blank_labels(
    state: std::collections::BTreeMap<String, common::Held>,
) -> Vec<(String, String, usize, Vec<String>)> {
    state
        .into_iter()
        .map(|(name, held)| {
            let mut quads: Vec<String> = held
                .quads
                .iter()
                .map(|q| {
                    q.split(' ')
                        .map(|w| if w.starts_with("_:") { "_:" } else { w })
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .collect();
            quads.sort();
            (name, held.header, held.visible, quads)
        })
        .collect()
}

#[test]
fn an_ontology_of_each_kind_the_repository_holds_restores_to_the_same_agent() {
    // the smallest file of each folder: Turtle, RDF/XML, Ontologenius' dialect
    let mut smallest: std::collections::BTreeMap<PathBuf, (u64, PathBuf)> = Default::default();
    for dir in ["ontologies", "corpora"] {
        let mut stack = vec![repo(dir)];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    stack.push(p);
                } else if p.extension().is_some_and(|x| x == "ttl" || x == "owl") {
                    let size = p.metadata().unwrap().len();
                    let entry = smallest.entry(d.clone()).or_insert((size, p.clone()));
                    if size < entry.0 {
                        *entry = (size, p);
                    }
                }
            }
        }
    }
    let dir = TempDir::new();
    let (world, store, _) = Store::open(&dir.0).unwrap();
    let mut loaded = Vec::new();
    for (_, file) in smallest.values() {
        let name = format!("a{}", loaded.len());
        // a file that does not load alone (an import it needs) is not this test's
        if world
            .create_agent_from(&name, &[], std::slice::from_ref(file))
            .is_ok()
        {
            loaded.push(file.clone());
        }
    }
    assert!(loaded.len() >= 8, "{loaded:?}");
    let before = without_blank_labels(state(&world));
    drop((world, store));
    let mut text = Vec::new();
    dump::dump(&dir.0, Format::TriG, &mut text).unwrap();
    let copy = TempDir::new();
    dump::restore(&copy.0, &String::from_utf8(text).unwrap(), "all.trig").unwrap();
    let after = without_blank_labels(restored_state(&copy.0));
    for (b, a) in before.iter().zip(&after) {
        let file = &loaded[b.0[1..].parse::<usize>().unwrap()];
        assert!(b == a, "{}: {b:?}\nrestored as\n{a:?}", file.display());
    }
    assert_eq!(before.len(), after.len());
}

#[test]
fn an_agents_reasoning_profile_is_restored() {
    use kbreg_core::reason::profile::Profile;
    let dir = TempDir::new();
    {
        let (world, _store, _) = Store::open(&dir.0).unwrap();
        let robot = world.create_agent("robot").unwrap();
        robot.load_text(SMALL, "ttl", "small.ttl").unwrap();
        robot.set_profile(Profile::OwlRl).unwrap();
        world.create_agent("plain").unwrap();
    }
    let mut out = Vec::new();
    dump::dump(&dir.0, Format::TriG, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert!(text.contains(" profile owl-rl "), "{text}");
    let copy = TempDir::new();
    dump::restore(&copy.0, &text, "dump").unwrap();
    let (world, _s, _) = Store::open(&copy.0).unwrap();
    let profile = |a: &str| world.agent(a).unwrap().snapshot().schema().profile();
    assert_eq!(profile("robot"), Profile::OwlRl);
    assert_eq!(profile("plain"), Profile::Core);
    // a profile kbreg does not know is refused, not read as `core`
    let bad = text.replace(" profile owl-rl ", " profile owl-dl ");
    let other = TempDir::new();
    let e = dump::restore(&other.0, &bad, "dump").unwrap_err();
    assert!(e.to_string().contains("owl-dl"), "{e}");
    left_nothing(&other.0);
}
