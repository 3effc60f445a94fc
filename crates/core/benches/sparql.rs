//! SPARQL on kbreg against oxigraph itself: a planner's typical queries (an entity's facts,
//! the objects of a class with where they are, a join over three relations, a property path,
//! an aggregate) over the same triples — everything a kbreg agent exposes, copied into an
//! in-memory `oxigraph::store::Store` — evaluated by the same spareval, at the apartment's
//! size and on a synthetic apartment of about a million triples. Each query is parsed,
//! evaluated and its solutions collected as terms, both sides alike; the two alternate, and
//! the figures are medians. Both must return the same number of rows.
//!
//! `cargo bench -p kbreg-core --bench sparql` prints the table. Options after `--`:
//! `--save FILE` records the figures as JSON (a baseline); `--check FILE` compares this run's
//! kbreg/oxigraph ratios with a recorded baseline and names every query whose ratio got more
//! than 20 % worse (ratios, not times: the two engines share the machine's load). The
//! environment variable `KBREG_SPARQL_SCALES` (default `1,506`: the apartment and about a million triples) chooses the synthetic sizes.

use kbreg_core::sparql::{QueryOutcome, query};
use kbreg_core::{Snapshot, World};
use oxigraph::sparql::{QueryResults, SparqlEvaluator};
use oxigraph::store::Store;
use oxrdf::{GraphNameRef, Term};
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

const PREFIXES: &str = "PREFIX : <http://kbreg.org/onto#> \
    PREFIX rdf: <http://www.w3.org/1999/02/22-rdf-syntax-ns#> \
    PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#> ";

/// The queries: (name, body). `TARGET` is replaced by an object's IRI.
const QUERIES: &[(&str, &str)] = &[
    ("an entity's facts", "SELECT ?p ?o WHERE { TARGET ?p ?o }"),
    (
        "a class with where its objects are",
        "SELECT ?x ?r ?c WHERE { ?x a :Cup ; :isInRoom ?r . OPTIONAL { ?x :isInContainer ?c } }",
    ),
    (
        "a join over three relations",
        "SELECT ?x ?y ?r WHERE { ?x :isOnTopOf ?y . ?y :isInRoom ?r . ?x :hasColor :white }",
    ),
    (
        "a property path",
        "SELECT ?x ?c WHERE { ?x a/rdfs:subClassOf* :Pickable ; :isInContainer+ ?c }",
    ),
    (
        "an aggregate",
        "SELECT ?c (COUNT(?x) AS ?n) WHERE { ?x :hasColor ?c } GROUP BY ?c ORDER BY DESC(?n)",
    ),
];

/// How much a ratio may grow over the baseline's before the check names it.
const TOLERANCE: f64 = 1.2;

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// kbreg: parse, evaluate, collect the rows.
fn on_kbreg(kb: &Snapshot, q: &str) -> usize {
    match query(kb, q).expect("kbreg evaluates the query") {
        QueryOutcome::Solutions { rows, .. } => rows.len(),
        other => panic!("not solutions: {other:?}"),
    }
}

/// oxigraph: parse, evaluate, collect the rows as kbreg does.
fn on_oxigraph(store: &Store, q: &str) -> usize {
    let prepared = SparqlEvaluator::new()
        .parse_query(q)
        .expect("oxigraph parses the query");
    match prepared
        .on_store(store)
        .execute()
        .expect("oxigraph evaluates")
    {
        QueryResults::Solutions(s) => {
            let vars = s.variables().to_vec();
            let rows: Vec<Vec<Option<Term>>> = s
                .map(|sol| {
                    let sol = sol.expect("a solution");
                    vars.iter().map(|v| sol.get(v).cloned()).collect()
                })
                .collect();
            rows.len()
        }
        _ => panic!("not solutions"),
    }
}

/// Everything the agent exposes, in an oxigraph store.
fn copy_into_oxigraph(kb: &Snapshot) -> (Store, usize) {
    let QueryOutcome::Graph(all) =
        query(kb, "CONSTRUCT { ?s ?p ?o } WHERE { ?s ?p ?o }").expect("the full scan")
    else {
        panic!("not a graph")
    };
    let store = Store::new().expect("an in-memory store");
    store
        .extend(
            all.iter()
                .map(|t| t.as_ref().in_graph(GraphNameRef::DefaultGraph).into_owned()),
        )
        .expect("loaded");
    assert_eq!(
        store.len().expect("a count"),
        all.len(),
        "every triple is in the store"
    );
    (store, all.len())
}

/// Median time of each engine on one query, alternating A B A B; with the row counts.
fn time_pair(
    kb: &Snapshot,
    store: &Store,
    q: &str,
    budget: Duration,
) -> (Duration, Duration, usize, usize) {
    let (rows_k, rows_o) = (on_kbreg(kb, q), on_oxigraph(store, q));
    let (mut tk, mut to) = (Vec::new(), Vec::new());
    let start = Instant::now();
    while tk.len() < 11 || (start.elapsed() < budget && tk.len() < 201) {
        let t = Instant::now();
        std::hint::black_box(on_kbreg(kb, q));
        tk.push(t.elapsed());
        let t = Instant::now();
        std::hint::black_box(on_oxigraph(store, q));
        to.push(t.elapsed());
    }
    (median(tk), median(to), rows_k, rows_o)
}

fn world_of(k: usize) -> (World, Arc<Snapshot>, String) {
    let files = kbreg_core::corpus::apartment_files_in(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../.."
    )));
    let w = World::new();
    let full = w
        .create_agent_from("apartment", &[], &files)
        .unwrap()
        .snapshot();
    if k == 1 {
        return (w, full, "cup_O_0".into());
    }
    let base = w.create_agent_from("base", &[], &files[..1]).unwrap();
    let ttl = kbreg_core::corpus::synth::replicate(&base.snapshot(), &full, k)
        .doc
        .to_turtle();
    let target = kbreg_core::corpus::synth::targets(&["cup_O_0".to_string()], k)[0].clone();
    let synthetic = World::new();
    let agent = synthetic.create_agent("synthetic").unwrap();
    agent.load_text(&ttl, "ttl", "synthetic").unwrap();
    let kb = agent.snapshot();
    (synthetic, kb, target)
}

fn us(d: Duration) -> String {
    let us = d.as_secs_f64() * 1e6;
    if us >= 1000.0 {
        format!("{:.2} ms", us / 1000.0)
    } else {
        format!("{us:.1} µs")
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    // a relative file is the repository root's (cargo runs benches in the package's folder)
    let flag = |name: &str| {
        let i = args.iter().position(|a| a == name)?;
        let file = std::path::PathBuf::from(args.get(i + 1)?);
        let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
        Some(root.join(file).display().to_string())
    };
    let scales: Vec<usize> = std::env::var("KBREG_SPARQL_SCALES")
        .unwrap_or_else(|_| "1,506".into())
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let mut figures = serde_json::Map::new();
    println!("| size | triples | query | rows | kbreg | oxigraph | kbreg / oxigraph |");
    println!("|---|---:|---|---:|---:|---:|---:|");
    for k in scales {
        let (_world, kb, target) = world_of(k);
        let (store, triples) = copy_into_oxigraph(&kb);
        let size = if k == 1 {
            "apartment".to_string()
        } else {
            format!("apartment ×{k}")
        };
        let budget = Duration::from_millis(if k == 1 { 200 } else { 2000 });
        for (name, body) in QUERIES {
            let q = format!(
                "{PREFIXES}{}",
                body.replace("TARGET", &format!("<http://kbreg.org/onto#{target}>"))
            );
            let (tk, to, rows_k, rows_o) = time_pair(&kb, &store, &q, budget);
            assert_eq!(
                rows_k, rows_o,
                "{size}, {name}: the engines disagree on the rows"
            );
            let ratio = tk.as_secs_f64() / to.as_secs_f64();
            println!(
                "| {size} | {triples} | {name} | {rows_k} | {} | {} | {ratio:.2}× |",
                us(tk),
                us(to)
            );
            figures.insert(
                format!("{size}: {name}"),
                serde_json::json!({"kbreg_ns": tk.as_nanos() as f64, "oxigraph_ns": to.as_nanos() as f64, "ratio": ratio, "rows": rows_k}),
            );
        }
    }
    if let Some(file) = flag("--save") {
        let text = serde_json::to_string_pretty(&serde_json::Value::Object(figures.clone()))
            .expect("JSON");
        std::fs::write(&file, text + "\n").expect("the baseline file is written");
        println!("\nbaseline saved to {file}");
    }
    if let Some(file) = flag("--check") {
        check(&figures, &file);
    }
}

/// Names each query whose kbreg/oxigraph ratio grew by more than [`TOLERANCE`] over the
/// baseline's (and those the baseline lacks); never fails the run.
fn check(figures: &serde_json::Map<String, serde_json::Value>, file: &str) {
    let baseline: serde_json::Value = match std::fs::read_to_string(file)
        .map_err(|e| e.to_string())
        .and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string()))
    {
        Ok(v) => v,
        Err(e) => {
            println!("\nbaseline {file} unreadable: {e}");
            return;
        }
    };
    println!("\nagainst the baseline {file} (worse: the ratio grew by more than 20 %):");
    let mut worse = 0;
    for (name, now) in figures {
        let ratio = now["ratio"].as_f64().unwrap_or(f64::NAN);
        match baseline.get(name).and_then(|b| b["ratio"].as_f64()) {
            Some(was) if ratio > was * TOLERANCE => {
                worse += 1;
                println!("- WORSE {name}: {ratio:.2}× (baseline {was:.2}×)");
            }
            Some(_) => {}
            None => println!("- new {name}: {ratio:.2}× (not in the baseline)"),
        }
    }
    if worse == 0 {
        println!("- no figure got more than 20 % worse");
    }
}
