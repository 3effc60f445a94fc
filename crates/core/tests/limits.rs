//! Bounded input in the core: documents and requests that once crashed or exhausted the
//! process are refused with a clear error, and nothing of them is stored.

use kbreg_core::World;

/// The 621-byte "billion laughs": nine nested entities, never referenced, once made the loader
/// allocate 4.8 GB and abort.
fn laughs(referenced: bool) -> String {
    let mut doc =
        String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE rdf:RDF [\n<!ENTITY l0 \"lollollol\">\n");
    for i in 1..10 {
        doc.push_str(&format!(
            "<!ENTITY l{i} \"{}\">\n",
            format!("&l{};", i - 1).repeat(10)
        ));
    }
    doc.push_str("]>\n<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\" xmlns:rdfs=\"http://www.w3.org/2000/01/rdf-schema#\">\n");
    if referenced {
        doc.push_str("<rdf:Description rdf:about=\"http://x/a\"><rdfs:label>&l9;</rdfs:label></rdf:Description>\n");
    }
    doc.push_str("</rdf:RDF>\n");
    doc
}

#[test]
fn nested_entity_declarations_are_refused_before_they_expand() {
    for referenced in [false, true] {
        let doc = laughs(referenced);
        assert!(doc.len() < 1000, "{}", doc.len());
        let w = World::new();
        let a = w.create_agent("a").unwrap();
        let err = a.load_text(&doc, "owl", "laughs.owl").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("laughs.owl:"), "{msg}");
        assert!(
            msg.contains("entity `l4`") && msg.contains("65536"),
            "{msg}"
        );
        assert_eq!(a.version(), 0, "nothing stored");
    }
}

#[test]
fn many_references_to_a_large_entity_are_bounded_too() {
    let big = "x".repeat(60_000);
    let refs = "&big;".repeat(400); // 24 MB once expanded
    let doc = format!(
        "<?xml version=\"1.0\"?>\n<!DOCTYPE rdf:RDF [ <!ENTITY big \"{big}\"> ]>\n\
         <rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\" \
         xmlns:rdfs=\"http://www.w3.org/2000/01/rdf-schema#\">\n\
         <rdf:Description rdf:about=\"http://x/a\"><rdfs:label>{refs}</rdfs:label></rdf:Description>\n\
         </rdf:RDF>\n"
    );
    let w = World::new();
    let a = w.create_agent("a").unwrap();
    let err = a.load_text(&doc, "owl", "refs.owl").unwrap_err();
    assert!(
        err.to_string().contains("expand the document by more than"),
        "{err}"
    );
    // a few references stay fine
    let doc = doc.replace(&refs, "&big;&big;");
    a.load_text(&doc, "owl", "refs.owl").unwrap();
    assert_eq!(a.version(), 1);
}

#[test]
fn two_replacements_of_one_key_in_a_batch_are_an_error_naming_both() {
    use kbreg_core::{Change, Value};
    let w = World::new();
    let a = w.create_agent("a").unwrap();
    a.load_text(
        "@prefix : <http://kbreg.org/onto#> .\n:C8 :isInArea :area_black .\n:area_red a :Area .\n",
        "ttl",
        "scene.ttl",
    )
    .unwrap();
    let replace = |area: &str| Change::Replace {
        subject: "C8".into(),
        predicate: "isInArea".into(),
        values: vec![Value::entity(area)],
    };
    let batch = [
        replace("area_red"),
        replace("area_black"),
        replace("area_red"),
    ];
    let version = a.version();
    let err = a.apply(&batch[..2]).unwrap_err();
    assert!(matches!(
        &err,
        kbreg_core::KbError::BadStatement {
            origin: kbreg_core::kb::Origin::Change(1),
            ..
        }
    ));
    assert!(err.to_string().contains("change #0"), "{err}");
    assert_eq!(a.version(), version);
    let err = a.snapshot().overlay(&batch).unwrap_err();
    assert!(err.to_string().contains("change #0"), "{err}");
    // one replace per key is fine, and so are replacements of two keys
    a.apply(&batch[..1]).unwrap();
}

/// Hypothetical states and refused writes that name new entities once grew the world's term
/// table for ever (500 overlays with fresh names: RSS 11 → 493 MB in the server).
#[test]
fn overlays_and_refused_writes_give_their_new_names_back() {
    use kbreg_core::{Change, RegEngine, RegRequest, Triple, Value};
    use std::sync::Arc;
    let w = World::new();
    let a = w.create_agent("a").unwrap();
    a.load_text(
        "@prefix : <http://kbreg.org/onto#> .\n@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
         :Cube rdfs:label \"cube\"@en .\n:Table rdfs:label \"table\"@en .\n:c1 a :Cube ; :isOn :t .\n:c2 a :Cube .\n:t a :Table .\n",
        "ttl",
        "scene.ttl",
    )
    .unwrap();
    let live = w.terms().live();
    let engine = RegEngine::new();
    for i in 0..500 {
        let kb = a.snapshot();
        let delta = [
            Change::Add(Triple::new(format!("fresh_{i}"), "isA", "Cube")),
            Change::Replace {
                subject: "c2".into(),
                predicate: "isOn".into(),
                values: vec![Value::entity(format!("table_{i}"))],
            },
        ];
        let planned = Arc::new(kb.overlay(&delta).unwrap());
        assert!(planned.find(&format!("fresh_{i}")).is_some());
        let answer = engine.refer(&planned, &RegRequest::new("c1")).unwrap();
        assert!(answer.success);
        // an overlay on the overlay keeps both sets of names while it lives
        let deeper = planned
            .overlay(&[Change::Add(Triple::new(
                format!("deeper_{i}"),
                "isA",
                "Cube",
            ))])
            .unwrap();
        drop(planned);
        assert!(deeper.find(&format!("fresh_{i}")).is_some());
        drop(deeper);
        // a refused write (an unknown property) names new entities too
        let refused = a.apply(&[
            Change::Add(Triple::new(format!("ghost_{i}"), "isA", "Cube")),
            Change::Add(Triple::new(format!("ghost_{i}"), "noSuchProperty", "t")),
        ]);
        assert!(refused.is_err());
    }
    assert_eq!(w.terms().live(), live, "every new name was given back");
    assert!(
        w.terms().len() <= live + 8,
        "slots are reused: {}",
        w.terms().len()
    );
    // a published write keeps its names
    a.apply(&[Change::Add(Triple::new("kept", "isA", "Cube"))])
        .unwrap();
    assert_eq!(w.terms().live(), live + 1);
    assert!(a.snapshot().find("kept").is_some());
}
