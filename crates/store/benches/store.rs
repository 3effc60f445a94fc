//! The store's figures: write throughput and latency with 1 and 16 writers, durable vs in
//! memory; restart time (from the log, and from a checkpoint) and store size at 100k and 1M
//! asserted facts. `cargo bench -p kbreg-store --bench store [-- --quick]`; the machine may be
//! busy: each figure is a median, said so.

use kbreg_core::{Agent, Change, Triple, World};
use kbreg_store::Store;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

const SCHEMA: &str = "@prefix : <http://kbreg.org/onto#> . @prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:Object a owl:Class . :Cube rdfs:subClassOf :Object . :Area rdfs:subClassOf :Object .
:isIn a owl:ObjectProperty ; owl:inverseOf :hasIn . :isInArea rdfs:subPropertyOf :isIn .
:isNextTo a owl:ObjectProperty, owl:SymmetricProperty . :isOnTopOf a owl:ObjectProperty ; owl:inverseOf :isUnder .
:area_red a :Area .";

fn scratch(what: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("kbreg-store-bench-{what}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort_unstable();
    v[v.len() / 2]
}

fn dir_size(dir: &Path) -> u64 {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum()
}

/// `writers` threads, each writing `per_writer` one-fact batches to its own agent; returns
/// (writes per second, median latency).
fn throughput(world: &World, writers: usize, per_writer: usize) -> (f64, Duration) {
    let base = world.create_agent("base").unwrap();
    base.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
    let agents: Vec<Arc<Agent>> = (0..writers)
        .map(|k| world.fork("base", &format!("w{k}")).unwrap())
        .collect();
    let started = Instant::now();
    let latencies: Vec<Duration> = std::thread::scope(|s| {
        let handles: Vec<_> = agents
            .iter()
            .enumerate()
            .map(|(k, a)| {
                s.spawn(move || {
                    (0..per_writer)
                        .map(|i| {
                            let t = Instant::now();
                            a.apply(&[Change::Add(Triple::new(
                                format!("c_{k}_{i}"),
                                "isInArea",
                                "area_red",
                            ))])
                            .unwrap();
                            t.elapsed()
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    let rate = (writers * per_writer) as f64 / started.elapsed().as_secs_f64();
    for k in 0..writers {
        world.delete_agent(&format!("w{k}")).unwrap();
    }
    world.delete_agent("base").unwrap();
    (rate, median(latencies))
}

fn writes(quick: bool) {
    println!("## Writes (one fact per write, each writer on its own agent)\n");
    println!("| writers | mode | writes/s | median latency |");
    println!("|---|---|---|---|");
    for writers in [1, 16] {
        let per = if quick {
            100
        } else if writers == 1 {
            400
        } else {
            150
        };
        let mem = throughput(&World::new(), writers, per);
        let dir = scratch("writes");
        let (world, store, _) = Store::open(&dir).unwrap();
        let durable = throughput(&world, writers, per);
        let (flushes, records) = store.flush_counts();
        drop((world, store));
        let _ = std::fs::remove_dir_all(&dir);
        for (mode, (rate, lat)) in [("in memory", mem), ("durable", durable)] {
            println!("| {writers} | {mode} | {rate:.0} | {lat:.2?} |");
        }
        println!(
            "| {writers} | added by durability | | {:.2?} ({flushes} flushes for {records} records) |",
            durable.1.saturating_sub(mem.1)
        );
    }
    println!();
}

/// An agent with `facts` asserted relations over facts/5 entities, written in batches of
/// 10,000 facts (so the log holds them as the service would).
fn fill(world: &World, facts: usize) {
    let a = world.create_agent("robot").unwrap();
    a.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
    let entities = facts / 5;
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let props = ["isInArea", "isIn", "isNextTo", "isOnTopOf"];
    let mut batch = Vec::with_capacity(10_000);
    for i in 0..facts {
        let s = i % entities;
        let p = props[usize::try_from(next() % 4).unwrap()];
        let o = usize::try_from(next()).unwrap() % entities;
        batch.push(Change::Add(Triple::new(
            format!("e{s}"),
            p,
            format!("e{o}"),
        )));
        if i < entities {
            batch.push(Change::Add(Triple::new(format!("e{i}"), "isA", "Cube")));
        }
        if batch.len() >= 10_000 {
            a.apply(&batch).unwrap();
            batch.clear();
        }
    }
    a.apply(&batch).unwrap();
}

fn restarts(sizes: &[usize]) {
    println!("## Restart and size (one agent; release build; one run each)\n");
    println!(
        "| asserted facts | visible facts | fill | log | restart from the log | checkpoint | checkpoint size | restart from the checkpoint |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for &facts in sizes {
        let dir = scratch("restart");
        let t = Instant::now();
        let visible = {
            let (world, _store, _) = Store::open(&dir).unwrap();
            fill(&world, facts);
            world.agent("robot").unwrap().snapshot().visible_count()
        };
        let fill_time = t.elapsed();
        let log = dir_size(&dir);
        let t = Instant::now();
        let (world, store, report) = Store::open(&dir).unwrap();
        let from_log = t.elapsed();
        assert_eq!(report.agents, 1);
        let r = store.checkpoint(&world).unwrap();
        drop((world, store));
        let t = Instant::now();
        let (world, _store, report) = Store::open(&dir).unwrap();
        let from_checkpoint = t.elapsed();
        assert_eq!(
            world.agent("robot").unwrap().snapshot().visible_count(),
            visible
        );
        println!(
            "| {facts} | {visible} | {fill_time:.2?} | {:.1} MiB | {from_log:.2?} | {:.2?} | {:.1} MiB | {from_checkpoint:.2?} (read {:.2?}, rebuild {:.2?}) |",
            log as f64 / (1 << 20) as f64,
            r.time,
            r.bytes as f64 / (1 << 20) as f64,
            report.read_time,
            report.rebuild_time,
        );
        drop(world);
        let _ = std::fs::remove_dir_all(&dir);
    }
    println!();
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    println!(
        "# kbreg-store figures ({} cores; medians; the machine may be shared)\n",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    writes(quick);
    restarts(if quick {
        &[10_000]
    } else {
        &[100_000, 1_000_000]
    });
}
