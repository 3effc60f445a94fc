//! Reasoning rules, incremental maintenance, atomicity, forks and overlays.

use kbreg_core::kb::snapshot::{ANY_DIRECT, ASSERTED, DIRECT, INHERITED};
use kbreg_core::reason::explain::{Rule, explain_fact, explain_type};
use kbreg_core::{Change, Snapshot, Triple, World};
use proptest::prelude::*;

const SCHEMA: &str = r#"
@prefix : <http://example.org/t#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:Object a owl:Class . :Container rdfs:subClassOf :Object . :Cup rdfs:subClassOf :Container .
:Pen rdfs:subClassOf :Object .
:isIn a owl:ObjectProperty, owl:TransitiveProperty ; owl:inverseOf :hasIn .
:isInContainer rdfs:subPropertyOf :isIn ; owl:inverseOf :containerHasIn .
:isInBag rdfs:subPropertyOf :isIn .
:containerHasIn rdfs:subPropertyOf :hasIn .
:isOnTopOf a owl:ObjectProperty ; owl:inverseOf :isUnder .
:isUnder a owl:ObjectProperty .
:nextTo a owl:ObjectProperty, owl:SymmetricProperty .
:hasColor a owl:ObjectProperty .
:hasText a owl:DatatypeProperty .
:isAbove a owl:ObjectProperty, owl:TransitiveProperty .
:grandParentOf a owl:ObjectProperty ; owl:propertyChainAxiom ( :parentOf :parentOf ) .
:parentOf a owl:ObjectProperty .
"#;

fn world() -> (World, std::sync::Arc<kbreg_core::Agent>) {
    let w = World::new();
    let a = w.create_agent("robot").unwrap();
    a.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
    (w, a)
}

fn add(s: &str, p: &str, o: &str) -> Change {
    Change::Add(Triple::new(s, p, o))
}

fn rm(s: &str, p: &str, o: &str) -> Change {
    Change::Remove(Triple::new(s, p, o))
}

fn flags(kb: &Snapshot, s: &str, p: &str, o: &str) -> u8 {
    match (kb.find(s), kb.find(p), kb.find(o)) {
        (Some(s), Some(p), Some(o)) => kb.fact_flags(s, p, o),
        _ => 0,
    }
}

fn holds(kb: &Snapshot, s: &str, p: &str, o: &str) -> bool {
    flags(kb, s, p, o) != 0
}

fn has_type(kb: &Snapshot, i: &str, c: &str) -> bool {
    kb.has_type(kb.find(i).unwrap(), kb.find(c).unwrap())
}

#[test]
fn types_are_inherited_and_retracted() {
    let (_w, a) = world();
    a.apply(&[add("cup_1", "isA", "Cup")]).unwrap();
    let kb = a.snapshot();
    assert!(has_type(&kb, "cup_1", "Container"));
    assert!(has_type(&kb, "cup_1", "Object"));
    let obj = kb.find("Object").unwrap();
    assert_eq!(kb.instances(obj), &[kb.find("cup_1").unwrap()]);
    let proof = explain_type(&kb, kb.find("cup_1").unwrap(), obj).unwrap();
    assert_eq!(proof.rule, Rule::SubClass);
    a.apply(&[rm("cup_1", "isA", "Cup")]).unwrap();
    let kb = a.snapshot();
    assert!(!has_type(&kb, "cup_1", "Object"));
    assert!(kb.instances(obj).is_empty());
}

#[test]
fn facts_are_visible_under_super_properties_but_not_direct() {
    let (_w, a) = world();
    a.apply(&[add("pen", "isInContainer", "cup")]).unwrap();
    let kb = a.snapshot();
    assert_eq!(
        flags(&kb, "pen", "isInContainer", "cup"),
        ASSERTED | DIRECT | 4
    );
    let lifted = flags(&kb, "pen", "isIn", "cup");
    assert!(
        lifted != 0 && lifted & DIRECT == 0,
        "isIn is lifted, not direct"
    );
    // the declared inverse of the sub-property is direct; the super-inverse is lifted
    assert!(flags(&kb, "cup", "containerHasIn", "pen") & DIRECT != 0);
    let has_in = flags(&kb, "cup", "hasIn", "pen");
    assert!(has_in != 0 && has_in & DIRECT == 0);
}

#[test]
fn inverse_declared_on_a_super_property_is_inherited() {
    let (_w, a) = world();
    a.apply(&[add("pen", "isInBag", "bag")]).unwrap();
    let kb = a.snapshot();
    assert!(flags(&kb, "bag", "hasIn", "pen") & INHERITED != 0);
    // its inverse is only the original lifted to isIn, not a new direct fact
    let back = flags(&kb, "pen", "isIn", "bag");
    assert!(
        back != 0 && back & ANY_DIRECT == 0,
        "isIn is lifted: {back}"
    );
    let proof = explain_fact(
        &kb,
        kb.find("bag").unwrap(),
        kb.find("hasIn").unwrap(),
        kb.find("pen").unwrap(),
    )
    .unwrap();
    assert_eq!(proof.rule, Rule::Inverse);
    assert!(proof.premises[0].is_asserted());
}

#[test]
fn inverse_and_symmetric_twins() {
    let (_w, a) = world();
    a.apply(&[add("cube", "isOnTopOf", "table"), add("a", "nextTo", "b")])
        .unwrap();
    let kb = a.snapshot();
    assert!(holds(&kb, "table", "isUnder", "cube"));
    assert!(holds(&kb, "b", "nextTo", "a"));
    a.apply(&[rm("cube", "isOnTopOf", "table"), rm("a", "nextTo", "b")])
        .unwrap();
    let kb = a.snapshot();
    assert!(!holds(&kb, "table", "isUnder", "cube"));
    assert!(!holds(&kb, "b", "nextTo", "a"));
}

#[test]
fn transitive_closure_and_deletion() {
    let (_w, a) = world();
    a.apply(&[
        add("a", "isAbove", "b"),
        add("b", "isAbove", "c"),
        add("c", "isAbove", "d"),
    ])
    .unwrap();
    let kb = a.snapshot();
    assert!(holds(&kb, "a", "isAbove", "d"));
    let proof = explain_fact(
        &kb,
        kb.find("a").unwrap(),
        kb.find("isAbove").unwrap(),
        kb.find("d").unwrap(),
    )
    .unwrap();
    assert_eq!(proof.rule, Rule::Transitive);
    a.apply(&[rm("b", "isAbove", "c")]).unwrap();
    let kb = a.snapshot();
    assert!(!holds(&kb, "a", "isAbove", "c"));
    assert!(!holds(&kb, "a", "isAbove", "d"));
    assert!(holds(&kb, "c", "isAbove", "d"));
}

#[test]
fn a_fact_with_two_derivations_survives_losing_one() {
    let (_w, a) = world();
    a.apply(&[
        add("a", "isAbove", "b"),
        add("b", "isAbove", "c"),
        add("a", "isAbove", "c"),
    ])
    .unwrap();
    a.apply(&[rm("a", "isAbove", "c")]).unwrap();
    let kb = a.snapshot();
    let f = flags(&kb, "a", "isAbove", "c");
    assert!(
        f & DIRECT != 0 && f & ASSERTED == 0,
        "still derived by transitivity"
    );
    // and an inverse asserted both ways
    a.apply(&[add("x", "isOnTopOf", "y"), add("y", "isUnder", "x")])
        .unwrap();
    a.apply(&[rm("y", "isUnder", "x")]).unwrap();
    assert!(holds(&a.snapshot(), "y", "isUnder", "x"));
}

#[test]
fn transitivity_over_sub_properties() {
    let (_w, a) = world();
    a.apply(&[
        add("pen", "isInContainer", "box"),
        add("box", "isInBag", "bag"),
    ])
    .unwrap();
    let kb = a.snapshot();
    assert!(flags(&kb, "pen", "isIn", "bag") & DIRECT != 0);
    a.apply(&[rm("box", "isInBag", "bag")]).unwrap();
    assert!(!holds(&a.snapshot(), "pen", "isIn", "bag"));
}

#[test]
fn property_chains() {
    let (_w, a) = world();
    a.apply(&[add("ann", "parentOf", "bea"), add("bea", "parentOf", "cid")])
        .unwrap();
    assert!(holds(&a.snapshot(), "ann", "grandParentOf", "cid"));
    a.apply(&[rm("ann", "parentOf", "bea")]).unwrap();
    assert!(!holds(&a.snapshot(), "ann", "grandParentOf", "cid"));
}

#[test]
fn batches_are_atomic_and_name_the_bad_element() {
    let (_w, a) = world();
    let v = a.version();
    let err = a
        .apply(&[add("pen", "isOnTopOf", "table"), add("pen", "Cup", "table")])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("change #1") && err.contains("`Cup` is a class"),
        "{err}"
    );
    assert_eq!(a.version(), v);
    assert!(!holds(&a.snapshot(), "pen", "isOnTopOf", "table"));
    let err = a.apply(&[add("pen", "isOntopOf", "table")]).unwrap_err();
    assert!(err.to_string().contains("unknown property `isOntopOf`"));
    let err = a.apply(&[add("pen", "isA", "Cupp")]).unwrap_err();
    assert!(err.to_string().contains("unknown class `Cupp`"));
}

#[test]
fn removing_an_inferred_fact_is_refused() {
    let (_w, a) = world();
    a.apply(&[add("cube", "isOnTopOf", "table")]).unwrap();
    let err = a.apply(&[rm("table", "isUnder", "cube")]).unwrap_err();
    assert!(err.to_string().contains("inferred"), "{err}");
}

#[test]
fn replace_values_and_versions() {
    let (_w, a) = world();
    let v0 = a.version();
    a.apply(&[add("cube", "isOnTopOf", "red_area")]).unwrap();
    let v1 = a.version();
    assert!(v1 > v0);
    a.apply(&[Change::Replace {
        subject: "cube".into(),
        predicate: "isOnTopOf".into(),
        values: vec![kbreg_core::Value::entity("black_area")],
    }])
    .unwrap();
    let kb = a.snapshot();
    assert!(kb.version() > v1);
    assert!(!holds(&kb, "cube", "isOnTopOf", "red_area"));
    assert!(!holds(&kb, "red_area", "isUnder", "cube"));
    assert!(holds(&kb, "black_area", "isUnder", "cube"));
    let err = a
        .apply_expecting(&[add("a", "nextTo", "b")], Some(v1))
        .unwrap_err();
    assert!(matches!(err, kbreg_core::KbError::VersionConflict { .. }));
}

#[test]
fn forks_are_independent_both_ways() {
    let (w, a) = world();
    a.apply(&[add("cube", "isOnTopOf", "table")]).unwrap();
    let f = w.fork("robot", "plan").unwrap();
    f.apply(&[
        rm("cube", "isOnTopOf", "table"),
        add("cube", "isOnTopOf", "box"),
    ])
    .unwrap();
    assert!(holds(&a.snapshot(), "cube", "isOnTopOf", "table"));
    assert!(!holds(&a.snapshot(), "cube", "isOnTopOf", "box"));
    a.apply(&[add("pen", "nextTo", "cube")]).unwrap();
    assert!(!holds(&f.snapshot(), "pen", "nextTo", "cube"));
    assert!(holds(&f.snapshot(), "box", "isUnder", "cube"));
}

#[test]
fn overlays_equal_a_fork_with_the_delta_and_write_nothing() {
    let (w, a) = world();
    a.apply(&[add("cube", "isOnTopOf", "table"), add("a", "isAbove", "b")])
        .unwrap();
    let delta = [
        rm("cube", "isOnTopOf", "table"),
        add("cube", "isOnTopOf", "box"),
        add("b", "isAbove", "c"),
    ];
    let base = a.snapshot();
    let over = base.overlay(&delta).unwrap();
    assert_eq!(over.version(), base.version());
    assert!(over.overlay_origin().is_some());
    let f = w.fork("robot", "f").unwrap();
    f.apply(&delta).unwrap();
    assert_eq!(state(&over), state(&f.snapshot()));
    assert_eq!(state(&a.snapshot()), state(&base));
}

fn state(kb: &Snapshot) -> Vec<(String, String, String, u8)> {
    let mut v: Vec<_> = kb
        .entities()
        .flat_map(|(id, e)| {
            e.out.iter().map(move |x| {
                (
                    kb.name(id).to_string(),
                    kb.name(x.p).to_string(),
                    kb.name(x.o).to_string(),
                    x.flags,
                )
            })
        })
        .collect();
    for (id, e) in kb.entities() {
        for t in &e.types {
            v.push((
                kb.name(id).to_string(),
                "isA".into(),
                kb.name(*t).to_string(),
                0,
            ));
        }
    }
    v.sort();
    v
}

fn arb_fact() -> impl Strategy<Value = (usize, usize, usize)> {
    (0..5usize, 0..7usize, 0..5usize)
}

const PROPS: [&str; 7] = [
    "isIn",
    "isInContainer",
    "isInBag",
    "isOnTopOf",
    "nextTo",
    "isAbove",
    "parentOf",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Incremental maintenance equals recomputing from the asserted facts alone.
    #[test]
    fn incremental_equals_from_scratch(ops in proptest::collection::vec((any::<bool>(), arb_fact()), 1..40)) {
        let (w, a) = world();
        for (is_add, (s, p, o)) in &ops {
            let t = Triple::new(format!("e{s}"), PROPS[*p], format!("e{o}"));
            let c = if *is_add { Change::Add(t) } else { Change::Remove(t) };
            let _ = a.apply(&[c]);
        }
        let kb = a.snapshot();
        let fresh = w.create_agent("fresh").unwrap();
        fresh.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
        let asserted: Vec<Change> = kb.entities().flat_map(|(id, e)| {
            e.out.iter().filter(|x| x.asserted()).map(move |x| (id, x.p, x.o))
        }).map(|(s, p, o)| add(&kb.name(s), &kb.name(p), &kb.name(o))).collect();
        fresh.apply(&asserted).unwrap();
        prop_assert_eq!(state(&kb), state(&fresh.snapshot()));
        prop_assert_eq!(kb.visible_count(), fresh.snapshot().visible_count());
    }
}

/// Every entity's incoming edges are exactly the outgoing edges pointing at it.
fn incoming_mirrors_outgoing(kb: &Snapshot) -> bool {
    let mut from_out: Vec<(u32, u32, u32)> = kb
        .entities()
        .flat_map(|(s, e)| e.out.iter().map(move |x| (x.o.0, x.p.0, s.0)))
        .collect();
    let mut from_inc: Vec<(u32, u32, u32)> = kb
        .entities()
        .flat_map(|(o, e)| e.inc.iter().map(move |(p, s)| (o.0, p.0, s.0)))
        .collect();
    from_out.sort_unstable();
    from_inc.sort_unstable();
    from_out == from_inc && kb.entities().all(|(_, e)| e.inc.is_sorted())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// The same with hundreds of subjects pointing at a few objects through the property
    /// hierarchy, in batches: their incoming edges are merged in bulk at the end of a batch
    /// (more than 256 to one object), and must come out as if inserted one by one.
    #[test]
    fn crowded_objects_in_batches_equal_from_scratch(
        batches in proptest::collection::vec(
            proptest::collection::vec((any::<bool>(), 0..400usize, 0..7usize, 0..3usize), 1..300),
            1..6,
        )
    ) {
        let (w, a) = world();
        for batch in &batches {
            let changes: Vec<Change> = batch.iter().map(|(is_add, s, p, o)| {
                let t = Triple::new(format!("s{s}"), PROPS[*p], format!("e{o}"));
                if *is_add { Change::Add(t) } else { Change::Remove(t) }
            }).collect();
            let _ = a.apply(&changes);
            prop_assert!(incoming_mirrors_outgoing(&a.snapshot()));
        }
        let kb = a.snapshot();
        let fresh = w.create_agent("fresh").unwrap();
        fresh.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
        let asserted: Vec<Change> = kb.entities().flat_map(|(id, e)| {
            e.out.iter().filter(|x| x.asserted()).map(move |x| (id, x.p, x.o))
        }).map(|(s, p, o)| add(&kb.name(s), &kb.name(p), &kb.name(o))).collect();
        fresh.apply(&asserted).unwrap();
        prop_assert_eq!(state(&kb), state(&fresh.snapshot()));
        prop_assert!(incoming_mirrors_outgoing(&fresh.snapshot()));
    }
}

#[test]
fn belief_difference_between_agents() {
    let (w, robot) = world();
    robot
        .apply(&[add("cube", "isOnTopOf", "table"), add("cube", "isA", "Cup")])
        .unwrap();
    let human = w.fork("robot", "human_0").unwrap();
    human
        .apply(&[
            rm("cube", "isOnTopOf", "table"),
            add("cube", "isOnTopOf", "box"),
        ])
        .unwrap();
    let (r, h) = (robot.snapshot(), human.snapshot());
    let d = kbreg_core::kb::diff::diff(&r, &h, None);
    let id = |n: &str| r.find(n).unwrap();
    use kbreg_core::kb::diff::{Fact, Signed};
    let on = id("isOnTopOf");
    assert!(d.contains(&Signed {
        only_in_first: true,
        fact: Fact::Relation(id("cube"), on, id("table"))
    }));
    assert!(d.contains(&Signed {
        only_in_first: false,
        fact: Fact::Relation(id("cube"), on, id("box"))
    }));
    // inverses differ too, types do not
    assert!(d.contains(&Signed {
        only_in_first: true,
        fact: Fact::Relation(id("table"), id("isUnder"), id("cube"))
    }));
    assert!(!d.iter().any(|s| matches!(s.fact, Fact::Type(..))));
    let only_cube = kbreg_core::kb::diff::diff(&r, &h, Some(id("cube")));
    assert_eq!(only_cube.len(), 2);
}

#[test]
fn descriptions_separate_asserted_from_inferred() {
    let (_w, a) = world();
    a.apply(&[add("cube", "isOnTopOf", "table"), add("cube", "isA", "Cup")])
        .unwrap();
    let kb = a.snapshot();
    let d = kbreg_core::kb::describe::describe(&kb, kb.find("table").unwrap());
    assert_eq!(d.outgoing.len(), 1);
    assert!(!d.outgoing[0].asserted && d.outgoing[0].direct);
    assert_eq!(d.incoming.len(), 1);
    assert!(d.incoming[0].asserted);
    let c = kbreg_core::kb::describe::describe(&kb, kb.find("cube").unwrap());
    assert!(c.types[0].asserted);
    assert!(c.types.iter().filter(|t| !t.asserted).count() >= 2);
}

/// A property both symmetric and transitive relates each thing to the others, never to
/// itself (Ontologenius never adds `x p x`; REG once said "the cube next to the cube").
#[test]
fn symmetric_and_transitive_give_no_self_loops() {
    let w = World::new();
    let a = w.create_agent("a").unwrap();
    a.load_text(
        "@prefix : <http://kbreg.org/onto#> .\n@prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
         :isNextTo a owl:ObjectProperty, owl:SymmetricProperty, owl:TransitiveProperty .\n\
         :a :isNextTo :b .\n:b :isNextTo :c .\n",
        "ttl",
        "row.ttl",
    )
    .unwrap();
    let kb = a.snapshot();
    let next = kb.find("isNextTo").unwrap();
    let id = |n: &str| kb.find(n).unwrap();
    for x in ["a", "b", "c"] {
        assert!(!kb.holds(id(x), next, id(x)), "{x} next to itself");
        for y in ["a", "b", "c"].into_iter().filter(|y| *y != x) {
            assert!(kb.holds(id(x), next, id(y)), "{x} next to {y}");
        }
    }
    // and removing a link keeps it so
    a.apply(&[Change::Remove(Triple::new("b", "isNextTo", "c"))])
        .unwrap();
    let kb = a.snapshot();
    assert!(!kb.holds(id("a"), next, id("a")));
    assert!(!kb.holds(id("a"), next, id("c")));
}
