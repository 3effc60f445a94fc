//! Long flat SPARQL: the bytes choose constructs that parse into trees as deep as the request
//! is long (a path `:p/:p/…`, runs of `!`, `+`, `||`, `&&`, FILTERs, UNIONs, OPTIONALs, MINUS,
//! BINDs, nested groups) and how many times each repeats, up to tens of thousands. Each
//! request runs as a query and as an update's `WHERE` on a thread with the 2 MiB stack of the
//! server's blocking pool: a bounded refusal or an answer, never a stack overflow (which
//! would abort the process) or unbounded work.
#![no_main]
use kbreg_core::{World, WriteOptions, sparql};
use kbreg_fuzz::cancel_after;
use libfuzzer_sys::fuzz_target;
use std::sync::LazyLock;

const SCENE: &str = "@prefix : <http://kbreg.org/onto#> .\n\
    @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
    :p a owl:ObjectProperty . :c1 :p :c2 . :c2 :p :c3 . :c3 :p :c1 .\n";

static WORLD: LazyLock<World> = LazyLock::new(|| {
    let w = World::new();
    w.create_agent("a")
        .and_then(|a| a.load_text(SCENE, "ttl", "scene.ttl"))
        .expect("the scene loads");
    w
});

/// One construct, repeated: (what comes before the repeated part, the part, what comes after
/// it, once per repetition).
fn construct(kind: u8, n: usize) -> String {
    let r = |s: &str| s.repeat(n);
    match kind % 14 {
        0 => format!("SELECT * WHERE {{ ?s :p{} ?o }}", r("/:p")),
        1 => format!("SELECT * WHERE {{ ?s {}:p ?o }}", r("!")),
        2 => format!("SELECT * WHERE {{ ?s :p{} ?o }}", r("+")),
        3 => format!("SELECT * WHERE {{ ?s :p ?o FILTER(?o{}) }}", r(" || ?o")),
        4 => format!(
            "SELECT * WHERE {{ ?s :p ?o FILTER(true{}) }}",
            r(" && true")
        ),
        5 => format!("SELECT * WHERE {{ ?s :p ?o {}}}", r("FILTER(?o != :c9) ")),
        6 => format!(
            "SELECT * WHERE {{ {{ ?s :p ?o }}{} }}",
            r(" UNION { ?s :p ?o }")
        ),
        7 => format!(
            "SELECT * WHERE {{ ?s :p ?o {}}}",
            r("OPTIONAL { ?s :p ?x } ")
        ),
        8 => format!("SELECT * WHERE {{ ?s :p ?o {}}}", r("MINUS { ?s :p :c9 } ")),
        9 => {
            let binds: String = (0..n).map(|i| format!("BIND(1 AS ?b{i}) ")).collect();
            format!("SELECT * WHERE {{ ?s :p ?o {binds}}}")
        }
        10 => format!("SELECT * WHERE {{ ?s :p{} ?o }}", r("|:p")),
        11 => format!(
            "SELECT * WHERE {{ ?s :p ?o FILTER({}1{}) }}",
            r("-"),
            r(" + 1")
        ),
        12 => format!(
            "SELECT * WHERE {{ ?s :p ?o FILTER(?o IN (:c1{})) }}",
            r(", :c1")
        ),
        _ => format!("SELECT * WHERE {{ ?s :p ?o . {}}}", r("?s :p ?o . ")),
    }
}

fuzz_target!(|data: &[u8]| {
    let [kind, hi, lo, rest @ ..] = data else {
        return;
    };
    // up to 65,535 repetitions, and a second construct mixed in from the rest
    let n = usize::from(u16::from_be_bytes([*hi, *lo]));
    let mut text = construct(*kind, n);
    if let [k2, m, ..] = rest {
        let inner = construct(*k2, usize::from(*m) * 64);
        // the second construct's group as a subquery inside the first's
        if let Some(at) = text.rfind('}') {
            text.insert_str(at, &format!(" {{ {inner} }} "));
        }
    }
    let update = text.replacen("SELECT *", "INSERT { :c1 :p :c2 }", 1);
    let agent = WORLD.agent("a").expect("the agent");
    let kb = agent.snapshot();
    let worker = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let cancel = cancel_after(500);
            let _ = sparql::Query::parse(&text).and_then(|q| {
                q.with_cancel(cancel.clone())
                    .with_max_bytes(1 << 20)
                    .run(&kb)
            });
            let fork = WORLD.fork("a", "f").expect("the fork");
            let before = fork.version();
            let options = WriteOptions {
                expected_version: None,
                cancel: Some(cancel),
            };
            if sparql::update_with(&fork, &update, &options).is_err() {
                assert_eq!(fork.version(), before, "a failed update changes nothing");
            }
            WORLD.delete_agent("f").expect("the fork goes");
        })
        .expect("a thread");
    if let Err(panic) = worker.join() {
        std::panic::resume_unwind(panic);
    }
});
