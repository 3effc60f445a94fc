//! Any text as a SPARQL query and as an update over a small scene, both bounded (a
//! cancellation flag set by a watchdog after 200 ms, results bounded in bytes): an answer
//! or an error, never a panic, a stack overflow or unbounded work.
#![no_main]
use kbreg_core::{Cancel, World, WriteOptions, sparql};
use libfuzzer_sys::fuzz_target;
use std::sync::LazyLock;

const SCENE: &str = "@prefix : <http://kbreg.org/onto#> .\n\
    @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
    @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
    :isIn a owl:ObjectProperty, owl:TransitiveProperty ; owl:inverseOf :hasIn .\n\
    :Cube rdfs:subClassOf :Object ; rdfs:label \"cube\"@en .\n\
    :c1 a :Cube ; :isIn :box ; :hasWeight 3 .\n:c2 a :Cube ; :isIn :c1 .\n_:b :isIn :box .\n";

static WORLD: LazyLock<World> = LazyLock::new(|| {
    let w = World::new();
    w.create_agent("a")
        .and_then(|a| a.load_text(SCENE, "ttl", "scene.ttl"))
        .expect("the scene loads");
    w
});

/// A flag that cancels itself after a while (the fuzzer must not hang on a slow query).
fn watchdog() -> Cancel {
    let c = Cancel::new();
    let d = c.clone();
    std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(200));
        d.cancel();
    });
    c
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let agent = WORLD.agent("a").expect("the agent");
    let _ = sparql::Query::parse(text).and_then(|q| {
        q.with_cancel(watchdog())
            .with_max_bytes(1 << 20)
            .run(&agent.snapshot())
    });
    let options = WriteOptions {
        expected_version: None,
        cancel: Some(watchdog()),
    };
    let _ = sparql::update_with(&agent, text, &options);
});
