//! REG at the rate a planner asks for it, in the library (no wire): a plan's states, each
//! the apartment with one of its objects repainted (a planner's one-change state), each asked for the
//! same ten cups, one `Snapshot::overlay` and one `RegEngine::batch` per state, on one
//! thread. Prints REG per second and where a state's time goes (overlay, searches).
//! `cargo bench -p kbreg-core --bench plan` (`KBREG_PLAN_STATES` sets the number of states;
//! `KBREG_PLAN_OVERLAYS_ONLY` skips the agent's run, for profiling).

use kbreg_core::reg::{RegEngine, RegRequest};
use kbreg_core::{Change, Value, World};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

/// The objects a state repaints (every state changes one existing object).
const REPAINTED: [&str; 5] = [
    "room_B_cube_0",
    "room_B_cube_1",
    "room_B_cup_2",
    "room_B_cup_5",
    "cup_O_3",
];

const TARGETS: [&str; 10] = [
    "room_B_cup_0",
    "room_B_cup_1",
    "room_B_cup_2",
    "room_B_cup_3",
    "room_B_cup_4",
    "room_B_cup_5",
    "room_B_cup_6",
    "cup_O_0",
    "cup_O_2",
    "cup_O_3",
];

fn main() {
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../corpora/sarthou_apartment/ontology"
    ));
    let files: Vec<PathBuf> = kbreg_core::corpus::APARTMENT_FILES
        .iter()
        .map(|f| dir.join(f))
        .collect();
    let world = World::new();
    let kb = world
        .create_agent_from("robot", &[], &files)
        .unwrap()
        .snapshot();
    let states: usize = std::env::var("KBREG_PLAN_STATES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(2000);
    let colours = ["green", "red", "blue", "yellow", "black", "white"];
    let deltas: Vec<Vec<Change>> = (0..states)
        .map(|i| {
            vec![Change::Replace {
                subject: REPAINTED[i % REPAINTED.len()].to_string(),
                predicate: "hasColor".into(),
                values: vec![Value::entity(colours[i % colours.len()])],
            }]
        })
        .collect();
    let reqs: Vec<RegRequest> = TARGETS.iter().map(|t| RegRequest::new(*t)).collect();
    let engine = RegEngine::new();
    // warm-up: the base's index is built and cached
    engine.batch(&kb, &reqs).unwrap();

    let (mut overlay_s, mut search_s) = (0.0, 0.0);
    let all = Instant::now();
    let mut succeeded = 0;
    for delta in &deltas {
        let t = Instant::now();
        let state = Arc::new(kb.overlay(delta).unwrap());
        overlay_s += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let (answers, _) = engine.batch(&state, &reqs).unwrap();
        search_s += t.elapsed().as_secs_f64();
        succeeded += answers.iter().filter(|a| a.success).count();
    }
    let elapsed = all.elapsed().as_secs_f64();
    let searches = (states * TARGETS.len()) as f64;
    println!(
        "{states} states x {} targets: {:.0} REG/s on one thread ({succeeded} of {searches} referable)",
        TARGETS.len(),
        searches / elapsed
    );
    println!(
        "per state: overlay {:.1} µs, index and ten searches {:.1} µs",
        overlay_s / states as f64 * 1e6,
        search_s / states as f64 * 1e6
    );
    // profiling aid: the overlays only
    if std::env::var("KBREG_PLAN_OVERLAYS_ONLY").is_ok() {
        return;
    }
    let t = Instant::now();
    for _ in 0..states {
        engine.batch(&kb, &reqs).unwrap();
    }
    println!(
        "the same ten searches on the agent: {:.1} µs per state",
        t.elapsed().as_secs_f64() / states as f64 * 1e6
    );
}
