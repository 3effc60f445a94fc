//! REG on the apartment: per-object median time over repeated runs (after warm-up), max,
//! time per node, and the 77 objects together. `cargo bench --bench reg`.

use kbreg_core::World;
use kbreg_core::reg::{RegEngine, RegRequest};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn main() {
    let files = kbreg_core::corpus::apartment_files_in(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../.."
    )));
    let w = World::new();
    let a = w.create_agent_from("robot", &[], &files).unwrap();
    let mut kb = a.snapshot();
    let object = kb.find("Object").unwrap();
    let mut targets: Vec<String> = kb
        .instances(object)
        .iter()
        .map(|i| kb.name(*i).to_string())
        .collect();
    targets.sort();
    // the apartment's objects by name (a synthetic world numbers its terms anew)
    let apartment_objects = targets.clone();
    // profiling aid: the synthetic apartment ×k instead (its scaling targets)
    let scaled = std::env::var("KBREG_BENCH_SCALE")
        .ok()
        .and_then(|k| k.parse::<usize>().ok());
    let synthetic_world = World::new();
    // profiling aid: another knowledge base (its individuals are the targets)
    if let Ok(file) = std::env::var("KBREG_BENCH_LOAD") {
        let agent = synthetic_world.create_agent("loaded").unwrap();
        agent.load(&[PathBuf::from(file)]).unwrap();
        kb = agent.snapshot();
        targets = kb.individuals().map(|i| kb.name(i).to_string()).collect();
    } else if let Some(k) = scaled {
        let base = w.create_agent_from("base", &[], &files[..1]).unwrap();
        let ttl = kbreg_core::corpus::synth::replicate(&base.snapshot(), &kb, k)
            .doc
            .to_turtle();
        let agent = synthetic_world.create_agent("synthetic").unwrap();
        agent.load_text(&ttl, "ttl", "synthetic").unwrap();
        targets = kbreg_core::corpus::synth::targets(&targets, k);
        kb = agent.snapshot();
    }
    let engine = RegEngine::new();
    // profiling aid: each target in its planned state (an overlay) instead
    let planned = std::env::var("KBREG_BENCH_OVERLAY").is_ok().then(|| {
        kbreg_core::corpus::synth::planned_states(&kb, &apartment_objects, scaled.unwrap_or(1))
    });
    // profiling aid: the requests in another style (`human`, `adapted`: the agent's habits)
    let style = match std::env::var("KBREG_BENCH_STYLE").as_deref() {
        Ok("human") => kbreg_core::reg::Style::human(),
        Ok("adapted") => kbreg_core::reg::Style::Adapted,
        _ => kbreg_core::reg::Style::Optimal,
    };
    let reqs: Vec<RegRequest> = targets
        .iter()
        .map(|t| RegRequest {
            style: style.clone(),
            ..RegRequest::new(t.as_str())
        })
        .collect();
    let runs = 200;
    if let Ok(only) = std::env::var("KBREG_BENCH_ONLY") {
        // profiling aid: one target (or `all` of them), many times
        let chosen = if only == "all" {
            reqs.clone()
        } else {
            vec![RegRequest::new(only.as_str())]
        };
        let states: Vec<std::sync::Arc<kbreg_core::Snapshot>> = chosen
            .iter()
            .map(|req| match &planned {
                Some(states) => {
                    let state = states.iter().find(|s| s.target == req.target).unwrap();
                    std::sync::Arc::new(kb.overlay(&state.delta).unwrap())
                }
                None => kb.clone(),
            })
            .collect();
        let t = Instant::now();
        let iters: usize = std::env::var("KBREG_BENCH_ITERS")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(100_000);
        for _ in 0..iters {
            for (req, kb) in chosen.iter().zip(&states) {
                std::hint::black_box(engine.refer(kb, req).unwrap());
            }
        }
        println!(
            "{only}: {:.2} µs",
            t.elapsed().as_secs_f64() * 1e6 / iters as f64
        );
        return;
    }
    let mut rows = Vec::new();
    for req in &reqs {
        let first = engine.refer(&kb, req).unwrap();
        let mut times: Vec<Duration> = (0..runs)
            .map(|_| {
                let t = Instant::now();
                let ans = engine.refer(&kb, req).unwrap();
                let d = t.elapsed();
                std::hint::black_box(ans);
                d
            })
            .collect();
        times.sort();
        rows.push((
            times[runs / 2],
            first.nodes,
            first.expression.triples.len(),
            req.target.clone(),
        ));
    }
    let all = {
        let mut v: Vec<Duration> = (0..50)
            .map(|_| {
                let t = Instant::now();
                for r in &reqs {
                    std::hint::black_box(engine.refer(&kb, r).unwrap());
                }
                t.elapsed()
            })
            .collect();
        v.sort();
        v[25]
    };
    // an overlay REG: the planner's hypothetical state (index built afresh)
    let delta = [kbreg_core::Change::Replace {
        subject: "room_B_cube_0".into(),
        predicate: "hasColor".into(),
        values: vec![kbreg_core::Value::entity("red")],
    }];
    let mut ov: Vec<Duration> = (0..200)
        .map(|_| {
            let t = Instant::now();
            let o = std::sync::Arc::new(kb.overlay(&delta).unwrap());
            std::hint::black_box(engine.refer(&o, &RegRequest::new("room_B_cube_1")).unwrap());
            t.elapsed()
        })
        .collect();
    ov.sort();
    let mut idx: Vec<Duration> = (0..200)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(kbreg_core::reg::RegIndex::build(&kb, "en"));
            t.elapsed()
        })
        .collect();
    idx.sort();
    rows.sort();
    let us = |d: Duration| d.as_secs_f64() * 1e6;
    // p ∈ [0, 1]: the index is in range (and a float-to-integer cast saturates)
    #[allow(clippy::cast_possible_truncation)]
    let pct = |p: f64| us(rows[((rows.len() as f64 - 1.0) * p).round() as usize].0);
    let nodes: usize = rows.iter().map(|r| r.1).sum();
    let total: f64 = rows.iter().map(|r| us(r.0)).sum();
    println!(
        "apartment, {} objects, median of {runs} runs each",
        rows.len()
    );
    if std::env::var("KBREG_BENCH_ROWS").is_ok() {
        for r in &rows {
            println!(
                "{:>8.2} µs {:>3} nodes {} triples {}",
                us(r.0),
                r.1,
                r.2,
                r.3
            );
        }
    }
    println!(
        "overlay (1 replace) + REG: {:.1} µs; of which REG index build {:.1} µs",
        us(ov[100]),
        us(idx[100])
    );
    println!(
        "fastest: {} {:.2} µs ({} nodes)",
        rows[0].3,
        us(rows[0].0),
        rows[0].1
    );
    println!(
        "p50 {:.1} µs  p75 {:.1} µs  p90 {:.1} µs  max {:.1} µs ({})  mean nodes {:.1}  {:.2} µs/node  all 77 together {:.0} µs",
        pct(0.5),
        pct(0.75),
        pct(0.9),
        us(rows.last().unwrap().0),
        rows.last().unwrap().3,
        nodes as f64 / rows.len() as f64,
        total / nodes as f64,
        us(all)
    );
}
