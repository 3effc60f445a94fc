//! The figures of the reasoning profiles: the OWL 2 RL closure of SOMA (all its RDF/XML
//! modules) alone and with the bundled kitchen map, the memory the materialised closure takes,
//! the time of one fact added or removed on an agent of 100,000 facts, in each profile, and
//! REG on the bundled apartment and kitchen under each profile.
//!
//! `cargo run --release -p kbreg-core --example owl_rl_bench -- [--runs N] [--profile P] [closure|facts|reg]`
//! (SOMA is read from `$KBREG_CORPORA/real_ontologies/soma_rdfxml`; without it, no closure;
//! `closure`, `facts` or `reg` runs one part only).
//!
//! The closure is what switching a loaded agent to a profile costs: its rules read from the
//! schema, then every inference re-materialised (`Agent::set_profile`, on a fresh fork each
//! run). A fact's addition or removal is one `Agent::apply` of one change (validation,
//! reasoning, publication), alternately adding and removing facts of a random individual.

use kbreg_core::kb::snapshot::Snapshot;
use kbreg_core::reason::profile::Profile;
use kbreg_core::reg::{RegEngine, RegRequest};
use kbreg_core::{Change, Triple, World};
use std::path::PathBuf;
use std::time::{Duration, Instant};

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

/// The sample below which `per_cent` of the samples lie.
fn percentile(mut samples: Vec<Duration>, per_cent: usize) -> Duration {
    samples.sort();
    samples[(samples.len() - 1) * per_cent / 100]
}

fn ms(d: Duration) -> String {
    format!("{:.2} ms", d.as_secs_f64() * 1e3)
}

fn us(d: Duration) -> String {
    format!("{:.1} µs", d.as_secs_f64() * 1e6)
}

/// Bytes of the materialised beliefs: every fact (asserted and inferred), incoming edge,
/// type, direct type and instance entry, as the snapshot's records store them.
fn closure_bytes(kb: &Snapshot) -> usize {
    use std::mem::size_of;
    kb.entities()
        .map(|(_, e)| {
            e.out.len() * size_of::<kbreg_core::kb::snapshot::Edge>()
                + e.inc.len() * 8
                + (e.types.len() + e.direct_types.len() + e.closed_types.len()) * 4
                + e.instances.len() * 4
        })
        .sum()
}

fn types(kb: &Snapshot) -> usize {
    kb.entities().map(|(_, e)| e.types.len()).sum()
}

fn closure(runs: usize, name: &str, files: &[PathBuf]) {
    let world = World::new();
    let base = world
        .create_agent_reporting("base", &[], files)
        .expect("load")
        .0;
    let core = base.snapshot();
    let mut samples = Vec::new();
    for i in 0..runs {
        let agent = world.fork("base", &format!("run{i}")).expect("fork");
        let start = Instant::now();
        agent.set_profile(Profile::OwlRl).expect("profile");
        samples.push(start.elapsed());
        if i + 1 < runs {
            world.delete_agent(&format!("run{i}")).expect("delete");
        }
    }
    let last = format!("run{}", runs - 1);
    let rl = world.agent(&last).expect("agent").snapshot();
    // the same re-materialisation under `core`, for comparison
    let mut core_samples = Vec::new();
    for i in 0..runs {
        let agent = world.fork(&last, &format!("core{i}")).expect("fork");
        let start = Instant::now();
        agent.set_profile(Profile::Core).expect("profile");
        core_samples.push(start.elapsed());
    }
    let read = rl.schema().read_axioms().cloned().unwrap_or_default();
    let used: usize = read.used.values().sum();
    let left: usize = read.left_out.values().sum();
    println!(
        "| {name} | {} | {} → {} | {} → {} | {} → {} KiB | {used} used, {left} left out | {} | {} |",
        core.asserted_count() + core.plain_count(),
        core.visible_count(),
        rl.visible_count(),
        types(&core),
        types(&rl),
        closure_bytes(&core) / 1024,
        closure_bytes(&rl) / 1024,
        ms(median(samples)),
        ms(median(core_samples)),
    );
}

/// An agent of `facts` relation facts over individuals of a small schema with domains,
/// ranges, class expressions, equalities and a functional property.
fn big_agent(world: &World, profile: Profile, facts: usize) -> std::sync::Arc<kbreg_core::Agent> {
    const SCHEMA: &str = r#"
@prefix : <http://kbreg.org/onto#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:Object a owl:Class . :Cup rdfs:subClassOf :Object . :Place a owl:Class . :Agent a owl:Class .
:Red a owl:Class .
:isIn a owl:ObjectProperty ; rdfs:range :Place ; owl:inverseOf :hasIn .
:isOn a owl:ObjectProperty , owl:TransitiveProperty ; rdfs:domain :Object .
:nextTo a owl:ObjectProperty , owl:SymmetricProperty .
:holds a owl:ObjectProperty ; rdfs:domain :Agent ; rdfs:range :Object .
:hasColor a owl:ObjectProperty .
:hasTag a owl:ObjectProperty , owl:InverseFunctionalProperty .
:RedThing a owl:Class ; owl:equivalentClass [ a owl:Restriction ; owl:onProperty :hasColor ; owl:hasValue :red ] .
:Holder a owl:Class ; owl:equivalentClass [ a owl:Restriction ; owl:onProperty :holds ; owl:someValuesFrom :Cup ] .
"#;
    let agent = world
        .create_agent_as(
            &format!("big_{profile}"),
            profile,
            vec![],
            &Default::default(),
        )
        .expect("agent");
    agent
        .load_text(SCHEMA, "ttl", "schema.ttl")
        .expect("schema");
    let n = facts / 5;
    let props = ["isIn", "isOn", "nextTo", "holds", "hasColor"];
    let mut batch = Vec::with_capacity(10_000);
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut next = |m: usize| {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        usize::try_from(rng % m as u64).expect("below m")
    };
    for i in 0..facts {
        let p = props[i % props.len()];
        let s = next(n);
        let o = match p {
            "hasColor" => ["red", "green", "blue"][next(3)].to_string(),
            "isIn" => format!("place{}", next(n / 50 + 1)),
            "isOn" => format!("x{}", (s + 1 + next(3)) % n),
            _ => format!("x{}", next(n)),
        };
        batch.push(Change::Add(Triple::new(format!("x{s}"), p, o.as_str())));
        if i % 5 == 0 {
            batch.push(Change::Add(Triple::new(format!("x{s}"), "isA", "Cup")));
        }
        if batch.len() >= 10_000 {
            agent.apply(&batch).expect("facts");
            batch.clear();
        }
    }
    agent.apply(&batch).expect("facts");
    agent
}

/// One fact of `property` added to, then removed from, a random individual, `runs` times.
fn one_fact(runs: usize, profile: Profile, property: &str) {
    let world = World::new();
    let start = Instant::now();
    let agent = big_agent(&world, profile, 100_000);
    let load = start.elapsed();
    let kb = agent.snapshot();
    let n = 20_000;
    let mut adds = Vec::with_capacity(runs);
    let mut removes = Vec::with_capacity(runs);
    for i in 0..runs {
        let t = Triple::new(
            format!("x{}", (i * 7919) % n),
            property,
            format!("y{i}").as_str(),
        );
        let start = Instant::now();
        agent.apply(&[Change::Add(t.clone())]).expect("add");
        adds.push(start.elapsed());
        let start = Instant::now();
        agent.apply(&[Change::Remove(t)]).expect("remove");
        removes.push(start.elapsed());
    }
    println!(
        "| {profile} | `{property}` | {} | {} | {} KiB | {} | {} ({} p90) | {} ({} p90) |",
        kb.asserted_count(),
        kb.visible_count(),
        closure_bytes(&kb) / 1024,
        ms(load),
        us(median(adds.clone())),
        us(percentile(adds, 90)),
        us(median(removes.clone())),
        us(percentile(removes, 90)),
    );
}

/// REG for every object of a scene on an agent under `profile`: the sum of the per-object
/// medians, and how many answers (success and cost) are those of `core`.
fn reg_under(runs: usize, name: &str, files: &[PathBuf], profiles: &[Profile]) {
    let world = World::new();
    world
        .create_agent_reporting("base", &[], files)
        .expect("load");
    let mut core_answers = std::collections::BTreeMap::new();
    for (k, profile) in profiles.iter().enumerate() {
        let agent = world.fork("base", &format!("as_{k}")).expect("fork");
        agent.set_profile(*profile).expect("profile");
        let kb = agent.snapshot();
        // the scene's objects, else (a map typed with SOMA) every individual
        let mut targets: Vec<String> = match kb.find("Object") {
            Some(object) => kb
                .instances(object)
                .iter()
                .map(|i| kb.name(*i).to_string())
                .collect(),
            None => kb.individuals().map(|i| kb.name(i).to_string()).collect(),
        };
        targets.sort();
        let engine = RegEngine::new();
        let mut total = Duration::ZERO;
        let mut answers = std::collections::BTreeMap::new();
        for t in &targets {
            let req = RegRequest::new(t.as_str());
            let first = engine.refer(&kb, &req).expect("reg");
            answers.insert(t.clone(), (first.success, format!("{:.6}", first.cost())));
            let samples = (0..runs.max(11))
                .map(|_| {
                    let start = Instant::now();
                    std::hint::black_box(engine.refer(&kb, &req).expect("reg"));
                    start.elapsed()
                })
                .collect();
            total += median(samples);
        }
        if *profile == Profile::Core {
            core_answers = answers.clone();
        }
        let same = if core_answers.is_empty() {
            "–".to_string()
        } else {
            let n = answers
                .iter()
                .filter(|(t, a)| core_answers.get(*t) == Some(*a))
                .count();
            format!("{n} of {}", answers.len())
        };
        println!(
            "| {name} | {profile} | {} | {} | {} | {same} |",
            targets.len(),
            kb.visible_count(),
            us(total),
        );
    }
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
    let mut profiles = Profile::ALL.to_vec();
    if let Some(i) = args.iter().position(|a| a == "--profile") {
        let name = args.get(i + 1).expect("--profile NAME");
        profiles = vec![name.parse().expect("a profile")];
        args.drain(i..i + 2);
    }
    let part = |name: &str| args.is_empty() || args.iter().any(|a| a == name);
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    match std::env::var("KBREG_CORPORA") {
        _ if !part("closure") => {}
        Ok(corpora) => {
            let soma = PathBuf::from(corpora).join("real_ontologies/soma_rdfxml");
            let kitchen = repo.join("ontologies/kitchen/kitchen.ttl");
            println!(
                "OWL 2 RL closure (`Agent::set_profile(owl-rl)` on a loaded `core` agent, median of {runs}):\n"
            );
            println!(
                "| ontology | triples | facts core → owl-rl | types core → owl-rl | closure memory core → owl-rl | axioms the rules read | owl-rl closure | core, the same re-materialisation |"
            );
            println!("|---|---|---|---|---|---|---|---|");
            closure(runs, "SOMA (14 modules)", std::slice::from_ref(&soma));
            closure(runs, "SOMA + the kitchen map", &[soma, kitchen]);
            println!();
        }
        Err(_) => println!("skipped SOMA: set KBREG_CORPORA to the corpus collection's corpora/\n"),
    }
    if part("reg") {
        println!(
            "REG for every object under each profile (sum of per-object medians of {} calls; answers equal to `core`'s: success and cost):\n",
            runs.max(11)
        );
        println!("| scene | profile | objects | facts | REG, all objects | answers as core |");
        println!("|---|---|---|---|---|---|");
        let mut with_core = profiles.clone();
        if !with_core.contains(&Profile::Core) {
            with_core.insert(0, Profile::Core);
        }
        let apartment = kbreg_core::corpus::apartment_files_in(&repo);
        reg_under(runs, "apartment", &apartment, &with_core);
        let kitchen = repo.join("ontologies/kitchen/kitchen.ttl");
        reg_under(runs, "kitchen", &[kitchen], &with_core);
        println!();
    }
    if !part("facts") {
        return;
    }
    let ops = runs.max(200) * 10;
    println!(
        "One fact added, then removed, on an agent of 100,000 asserted facts (medians of {ops}; `holds` is read by a class definition, `nextTo` by none):\n"
    );
    println!("| profile | property | asserted | visible | closure memory | load | add | remove |");
    println!("|---|---|---|---|---|---|---|---|");
    for profile in profiles {
        for property in ["nextTo", "holds"] {
            one_fact(ops, profile, property);
        }
    }
}
