//! Microbenchmarks of the hot paths (divan): the matcher on a 3-pattern reference, one full
//! REG (the difference computation and the search) on a simple and on the hardest apartment
//! object, the same with the SPARQL goal test, an overlay REG, and a fork.
//!
//! `cargo bench --bench micro` (add `-- refer` to run only the benches whose name matches).

use kbreg_core::reg::matcher::{LocalBits, Matcher, Pattern, Pred, Slot};
use kbreg_core::reg::{GoalTest, RegAnswer, RegEngine, RegIndex, RegRequest};
use kbreg_core::{Change, Snapshot, Value, World};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock};

fn main() {
    divan::main();
}

struct Apartment {
    world: World,
    kb: Arc<Snapshot>,
    engine: RegEngine,
    index: Arc<RegIndex>,
}

static APARTMENT: LazyLock<Apartment> = LazyLock::new(|| {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../ontologies/apartment"
    ));
    let world = World::new();
    let kb = world
        .create_agent_from("robot", &[], &[dir])
        .unwrap()
        .snapshot();
    let engine = RegEngine::new();
    let index = engine.index(&kb, "en");
    Apartment {
        world,
        kb,
        engine,
        index,
    }
});

/// `?0 isA Cup . ?0 isInContainer ?1 . ?1 isA Drawer` ("the cup in the drawer").
fn cup_in_drawer(kb: &Snapshot) -> [Pattern; 3] {
    let id = |n: &str| kb.find(n).unwrap();
    [
        Pattern {
            s: Slot::Var(0),
            p: Pred::Type(id("Cup")),
            o: Slot::Const(id("Cup")),
        },
        Pattern {
            s: Slot::Var(0),
            p: Pred::Prop(id("isInContainer")),
            o: Slot::Var(1),
        },
        Pattern {
            s: Slot::Var(1),
            p: Pred::Type(id("Drawer")),
            o: Slot::Const(id("Drawer")),
        },
    ]
}

/// The matcher on a fresh REG index (the first goal test on a new snapshot: every unary
/// bitset is built).
#[divan::bench]
fn matcher_3_patterns_cold(b: divan::Bencher) {
    let a = &*APARTMENT;
    let pats = cup_in_drawer(&a.kb);
    b.with_inputs(|| RegIndex::build(&a.kb, "en"))
        .bench_local_values(|index| {
            let m = Matcher::new(&a.kb, &index);
            let mut domains = m.unary_domains(2, divan::black_box(&pats));
            m.project(&mut domains, &pats);
            domains[0].count()
        });
}

/// The matcher with the unary bitsets at hand (the later goal tests of a search).
#[divan::bench]
fn matcher_3_patterns_warm(b: divan::Bencher) {
    let a = &*APARTMENT;
    let pats = cup_in_drawer(&a.kb);
    let local = LocalBits::default();
    let m = Matcher::with_local(&a.kb, &a.index, &local);
    m.unary_domains(2, &pats);
    b.bench_local(|| {
        let mut domains = m.unary_domains(2, divan::black_box(&pats));
        m.project(&mut domains, &pats);
        domains[0].count()
    });
}

/// One full REG: `couch_l_0` (1 node, "the couch"), `cup_O_0` (5 nodes) and the hardest
/// object, `room_B_book_0` (6 triples).
#[divan::bench(args = ["couch_l_0", "cup_O_0", "room_B_book_0"])]
fn refer(target: &str) -> RegAnswer {
    let a = &*APARTMENT;
    a.engine
        .refer(&a.kb, &RegRequest::new(divan::black_box(target)))
        .unwrap()
}

/// The same with every goal test run as SPARQL (the baseline of `kbreg bench --baseline sparql`).
#[divan::bench(args = ["couch_l_0", "cup_O_0", "room_B_book_0"], sample_count = 20)]
fn refer_sparql_goal_test(target: &str) -> RegAnswer {
    let a = &*APARTMENT;
    let mut req = RegRequest::new(divan::black_box(target));
    req.goal_test = GoalTest::Sparql;
    a.engine.refer(&a.kb, &req).unwrap()
}

fn planner_delta() -> [Change; 1] {
    [Change::Replace {
        subject: "cup_O_0".into(),
        predicate: "isInContainer".into(),
        values: vec![Value::entity("box_O_5")],
    }]
}

/// A planner's hypothetical state: the overlay (the cup moved into the box) and REG on it
/// (the overlay's REG index is built afresh).
#[divan::bench]
fn overlay_then_refer() -> RegAnswer {
    let a = &*APARTMENT;
    let over = Arc::new(a.kb.overlay(&planner_delta()).unwrap());
    a.engine.refer(&over, &RegRequest::new("cup_O_0")).unwrap()
}

/// The overlay alone.
#[divan::bench]
fn overlay_only() -> Snapshot {
    APARTMENT
        .kb
        .overlay(divan::black_box(&planner_delta()))
        .unwrap()
}

static FORKS: AtomicUsize = AtomicUsize::new(0);

/// A fork of the apartment agent (a new agent sharing the records copy-on-write).
#[divan::bench]
fn fork(b: divan::Bencher) {
    let a = &*APARTMENT;
    b.with_inputs(|| format!("fork{}", FORKS.fetch_add(1, Ordering::Relaxed)))
        .bench_local_values(|name| a.world.fork("robot", &name).unwrap());
}
