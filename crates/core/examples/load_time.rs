//! Load time of ontology files: for each file, the median of repeated parses (the reader
//! alone: `load::parse_file`) and of repeated loads into a fresh agent (parse, mapping,
//! reasoning; its imports not followed), with the triples read.
//!
//! `cargo run --release -p kbreg-core --example load_time -- [--runs N] FILE...`
//! (`--runs 1`: one parse and one load of each file, for timing the whole process from
//! outside, e.g. with `farm-bench`).

use kbreg_core::World;
use kbreg_core::load::parse_file;
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> Duration {
    median(
        (0..runs)
            .map(|_| {
                let start = Instant::now();
                std::hint::black_box(f());
                start.elapsed()
            })
            .collect(),
    )
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut runs = 15;
    if let Some(i) = args.iter().position(|a| a == "--runs") {
        runs = args
            .get(i + 1)
            .and_then(|n| n.parse().ok())
            .expect("--runs N");
        args.drain(i..i + 2);
    }
    println!("| file | KiB | triples | parse (median of {runs}) | load into an agent |");
    println!("|---|---|---|---|---|");
    for file in args.iter().map(PathBuf::from) {
        let kib = std::fs::metadata(&file).map_or(0, |m| m.len() / 1024);
        let triples = match parse_file(&file) {
            Ok(parsed) => parsed.triples.len(),
            Err(e) => {
                println!("| {} | {kib} | {e} | | |", file.display());
                continue;
            }
        };
        let parse = time(runs, || parse_file(&file).map(|p| p.triples.len()));
        let text = std::fs::read_to_string(&file).expect("read");
        let extension = file
            .extension()
            .map_or(String::new(), |e| e.to_string_lossy().into_owned());
        let load = time(runs, || {
            let world = World::new();
            let agent = world.create_agent("a").expect("agent");
            agent
                .load_text(&text, &extension, "file")
                .map(|_| agent.version())
        });
        let name = file.file_name().map_or(file.display().to_string(), |n| {
            n.to_string_lossy().into_owned()
        });
        println!(
            "| {name} | {kib} | {triples} | {:.2} ms | {:.2} ms |",
            parse.as_secs_f64() * 1e3,
            load.as_secs_f64() * 1e3
        );
    }
}
