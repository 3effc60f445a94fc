//! The mixed soak's write pattern in process, without a server: writes that each name 20 new
//! objects and take back those of the fifth write before, on the sorting scene. Prints the
//! world's term table (terms in use, retired not yet freed) every 2,000 writes: with names
//! reclaimed it stays near the agent's own size.
//!
//! `cargo run --release -p kbreg-core --example name_churn [WRITES]` (default 14,000, about
//! the soak's 10 minutes).

use kbreg_core::{Change, Triple, World};
use std::path::PathBuf;
use std::time::Instant;

fn main() {
    let writes: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(14_000);
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let world = World::new();
    let agent = world
        .create_agent_from(
            "robot",
            &[root.join("ontologies/common/tabletop.ttl")],
            &[root.join("ontologies/sorting")],
        )
        .expect("the sorting scene loads");
    let declared = "@prefix : <http://kbreg.org/onto#> .\n\
        @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
        :isOnTopOf a owl:ObjectProperty .\n :table_1 a owl:NamedIndividual .\n";
    agent.load_text(declared, "ttl", "declared.ttl").unwrap();
    let batch = |i: usize| {
        (0..20).map(move |k| Triple::new(format!("soak_{i}_{k}"), "isOnTopOf", "table_1"))
    };
    let terms = world.terms();
    println!("writes  terms in use  retired  slots  ms");
    let started = Instant::now();
    println!(
        "{:>6}  {:>12}  {:>7}  {:>5}  {:>4}",
        0,
        terms.live(),
        terms.retired(),
        terms.len(),
        0
    );
    for i in 1..=writes {
        let mut changes: Vec<Change> = batch(i).map(Change::Add).collect();
        if i > 5 {
            changes.extend(batch(i - 5).map(Change::Remove));
        }
        agent.apply(&changes).expect("the write applies");
        if i % 2_000 == 0 || i == writes {
            println!(
                "{i:>6}  {:>12}  {:>7}  {:>5}  {:>4}",
                terms.live(),
                terms.retired(),
                terms.len(),
                started.elapsed().as_millis()
            );
        }
    }
}
