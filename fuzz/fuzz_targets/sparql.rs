//! Any text as a SPARQL query over a small scene and as an update of a fork of it, both bounded (a
//! cancellation flag set by a watchdog after 200 ms, results bounded in bytes): an answer
//! or an error, never a panic, a stack overflow or unbounded work.
#![no_main]
use kbreg_core::{World, WriteOptions, sparql};
use kbreg_fuzz::cancel_after;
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

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let agent = WORLD.agent("a").expect("the agent");
    let _ = sparql::Query::parse(text).and_then(|q| {
        q.with_cancel(cancel_after(200))
            .with_max_bytes(1 << 20)
            .run(&agent.snapshot())
    });
    // the update on a fork, so that every input meets the same scene
    let fork = WORLD.fork("a", "f").expect("the fork");
    let before = fork.version();
    let options = WriteOptions {
        expected_version: None,
        cancel: Some(cancel_after(200)),
    };
    if sparql::update_with(&fork, text, &options).is_err() {
        assert_eq!(fork.version(), before, "a failed update changes nothing");
    }
    WORLD.delete_agent("f").expect("the fork goes");
});
