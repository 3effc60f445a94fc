//! REG requests decoded from bytes (target, context triples, symbols, costs, usable
//! properties, a node budget) on a small scene and on an overlay of it: an answer or a clear
//! error, never a panic.
#![no_main]
use kbreg_core::reg::{Budget, RegRequest};
use kbreg_core::{Change, RegEngine, Triple, Value, World};
use libfuzzer_sys::fuzz_target;
use std::sync::{Arc, LazyLock};

const SCENE: &str = "@prefix : <http://kbreg.org/onto#> .\n\
    @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
    @prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
    :isOn a owl:ObjectProperty ; owl:inverseOf :supports .\n\
    :isNextTo a owl:ObjectProperty, owl:SymmetricProperty, owl:TransitiveProperty .\n\
    :Cube rdfs:label \"cube\"@en .\n:Table rdfs:label \"table\"@en .\n\
    :red rdfs:label \"red\"@en .\n:blue rdfs:label \"blue\"@en .\n\
    :t1 a :Table .\n:t2 a :Table ; :hasColor :red .\n\
    :c1 a :Cube ; :isOn :t1 ; :hasColor :red .\n:c2 a :Cube ; :isOn :t2 ; :isNextTo :c1 .\n\
    :c3 a :Cube ; :isOn :t2 ; :hasColor :blue ; :hasSize 3 .\n";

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
    let mut lines = text.lines();
    let Some(target) = lines.next() else {
        return;
    };
    let mut req = RegRequest::new(target);
    req.budget = Budget {
        max_nodes: Some(2_000),
        ..Budget::default()
    };
    let mut overlay = Vec::new();
    for line in lines {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["ctx", s, p, o] => req.context.push(Triple::new(*s, *p, *o)),
            ["sym", v, e] => {
                req.symbols.insert((*v).to_string(), (*e).to_string());
            }
            ["cost", p, c] => {
                if let Ok(c) = c.parse() {
                    req.costs.property_costs.insert((*p).to_string(), c);
                }
            }
            ["unusable", p] => req.costs.unusable.push((*p).to_string()),
            ["usable", p] => req.usable.push((*p).to_string()),
            ["soft", x] => req.costs.soft_extra = x.parse().unwrap_or(1.0),
            ["typing", x] => req.costs.typing = x.parse().unwrap_or(1.0),
            ["complete"] => req.complete = true,
            ["lifted"] => req.lifted = true,
            ["lang", l] => req.language = Some((*l).to_string()),
            ["add", s, p, o] => overlay.push(Change::Add(Triple::new(*s, *p, *o))),
            ["replace", s, p, o] => overlay.push(Change::Replace {
                subject: (*s).to_string(),
                predicate: (*p).to_string(),
                values: vec![Value::parse(o)],
            }),
            _ => {}
        }
    }
    let engine = RegEngine::new();
    let kb = WORLD.agent("a").expect("the agent").snapshot();
    let _ = engine.refer(&kb, &req);
    if let Ok(planned) = kb.overlay(&overlay) {
        let _ = engine.refer(&Arc::new(planned), &req);
    }
});
