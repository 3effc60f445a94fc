//! REG at the rate a planner asks for it, in the library (no wire): a plan's states, each
//! the apartment with one of its objects repainted (a planner's one-change state), each asked for the
//! same ten cups, one `Snapshot::overlay` and one `RegEngine::batch` per state, on one
//! thread. Prints REG per second and where a state's time goes (overlay, searches).
//! `cargo bench -p kbreg-core --bench plan` (`KBREG_PLAN_STATES` sets the number of states;
//! `KBREG_PLAN_OVERLAYS_ONLY` skips the agent's run, for profiling).

use kbreg_core::corpus::plan;
use kbreg_core::reg::{RegEngine, RegRequest};
use kbreg_core::{Change, Value, World};
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

fn main() {
    let files = kbreg_core::corpus::apartment_files_in(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../.."
    )));
    let world = World::new();
    let kb = world
        .create_agent_from("robot", &[], &files)
        .unwrap()
        .snapshot();
    let states: usize = std::env::var("KBREG_PLAN_STATES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(2000);
    let deltas: Vec<Vec<Change>> = (0..states)
        .map(|i| {
            let (subject, colour) = plan::repaint(i);
            vec![Change::Replace {
                subject: subject.into(),
                predicate: "hasColor".into(),
                values: vec![Value::entity(colour)],
            }]
        })
        .collect();
    let reqs: Vec<RegRequest> = plan::CUPS.iter().map(|t| RegRequest::new(*t)).collect();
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
    let searches = (states * plan::CUPS.len()) as f64;
    println!(
        "{states} states x {} targets: {:.0} REG/s on one thread ({succeeded} of {searches} referable)",
        plan::CUPS.len(),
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
