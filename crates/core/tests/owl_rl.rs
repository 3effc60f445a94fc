//! The `owl-rl` profile: each OWL 2 RL rule on individuals, incremental under additions and
//! removals (a property test against recomputation from scratch), explanations and reported
//! inconsistencies.

use kbreg_core::kb::asserted::Asserted;
use kbreg_core::reason::explain::{Rule, explain_fact, explain_type};
use kbreg_core::reason::profile::Profile;
use kbreg_core::reason::rl::clash::inconsistencies;
use kbreg_core::{Agent, Change, Snapshot, Triple, Value, World, sparql};
use proptest::prelude::*;
use std::sync::Arc;

const SCHEMA: &str = r#"
@prefix : <http://example.org/t#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .
:Agent a owl:Class . :Robot rdfs:subClassOf :Agent . :Human rdfs:subClassOf :Agent .
:Object a owl:Class . :Cup rdfs:subClassOf :Object . :Box rdfs:subClassOf :Object .
:Red a owl:Class . :Place a owl:Class .
:RedThing a owl:Class . :Holder a owl:Class . :RedCup a owl:Class . :CupOrBox a owl:Class .
:Tidy a owl:Class . :Single a owl:Class . :Primary a owl:Class .
:Human owl:disjointWith :Robot .
:holds a owl:ObjectProperty ; rdfs:domain :Agent ; rdfs:range :Object .
:grasps rdfs:subPropertyOf :holds .
:isIn a owl:ObjectProperty ; rdfs:range :Place .
:hasSerial a owl:DatatypeProperty , owl:FunctionalProperty .
:hasTag a owl:ObjectProperty , owl:InverseFunctionalProperty .
:hasOwner a owl:ObjectProperty , owl:FunctionalProperty .
:hasColor a owl:ObjectProperty .
:hasPart a owl:ObjectProperty .
:near a owl:ObjectProperty , owl:SymmetricProperty , owl:TransitiveProperty .
:closeTo rdfs:subPropertyOf :near .
:above a owl:ObjectProperty , owl:TransitiveProperty ; owl:inverseOf :below .
:grandPartOf owl:propertyChainAxiom ( :hasPart :hasPart ) .
:RedThing owl:equivalentClass [ a owl:Restriction ; owl:onProperty :hasColor ; owl:hasValue :red ] .
:Holder owl:equivalentClass [ a owl:Restriction ; owl:onProperty :holds ; owl:someValuesFrom :Cup ] .
:RedCup owl:equivalentClass [ owl:intersectionOf ( :Cup :RedThing ) ] .
:CupOrBox owl:equivalentClass [ owl:unionOf ( :Cup :Box ) ] .
:Tidy rdfs:subClassOf [ a owl:Restriction ; owl:onProperty :hasPart ; owl:allValuesFrom :Box ] .
:Single rdfs:subClassOf [ a owl:Restriction ; owl:onProperty :hasPart ; owl:maxCardinality "1"^^xsd:nonNegativeInteger ] .
:Primary owl:equivalentClass [ owl:oneOf ( :red :green ) ] .
:Place owl:hasKey ( :isIn ) .
"#;

fn agent(w: &World, name: &str) -> Arc<Agent> {
    agent_as(w, name, Profile::OwlRl)
}

fn agent_as(w: &World, name: &str, profile: Profile) -> Arc<Agent> {
    let a = w
        .create_agent_as(name, profile, vec![], &Default::default())
        .unwrap();
    a.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
    a
}

fn add(s: &str, p: &str, o: &str) -> Change {
    Change::Add(Triple::new(s, p, o))
}

fn rm(s: &str, p: &str, o: &str) -> Change {
    Change::Remove(Triple::new(s, p, o))
}

fn id(kb: &Snapshot, name: &str) -> kbreg_core::TermId {
    kb.find(name).unwrap_or_else(|| panic!("no {name}"))
}

fn is_a(kb: &Snapshot, i: &str, c: &str) -> bool {
    match (kb.find(i), kb.find(c)) {
        (Some(i), Some(c)) => kb.has_type(i, c),
        _ => false,
    }
}

fn holds(kb: &Snapshot, s: &str, p: &str, o: &str) -> bool {
    let p = if p == "sameAs" {
        kb.schema().same_as()
    } else {
        kb.find(p)
    };
    match (kb.find(s), p, kb.find(o)) {
        (Some(s), Some(p), Some(o)) => kb.holds(s, p, o),
        _ => false,
    }
}

#[test]
fn domain_and_range_type_both_ends_through_sub_properties() {
    let w = World::new();
    let a = agent(&w, "r");
    a.apply(&[add("pepper", "grasps", "cup_1")]).unwrap();
    let kb = a.snapshot();
    assert!(is_a(&kb, "pepper", "Agent"));
    assert!(is_a(&kb, "cup_1", "Object"));
    let proof = explain_type(&kb, id(&kb, "pepper"), id(&kb, "Agent")).unwrap();
    assert_eq!(proof.rule, Rule::Domain);
    a.apply(&[rm("pepper", "grasps", "cup_1")]).unwrap();
    let kb = a.snapshot();
    assert!(!is_a(&kb, "pepper", "Agent"));
    assert!(!is_a(&kb, "cup_1", "Object"));
}

#[test]
fn same_individuals_share_facts_and_types_until_they_are_not() {
    let w = World::new();
    let a = agent(&w, "r");
    a.apply(&[
        add("cup_1", "isA", "Cup"),
        add("cup_1", "hasColor", "red"),
        add("table", "hasPart", "cup_1"),
        add("mug", "owl:sameAs", "cup_1"),
    ])
    .unwrap();
    let kb = a.snapshot();
    assert!(is_a(&kb, "mug", "Cup"));
    assert!(is_a(&kb, "mug", "RedCup"));
    assert!(holds(&kb, "mug", "hasColor", "red"));
    assert!(holds(&kb, "table", "hasPart", "mug"));
    assert!(holds(&kb, "cup_1", "sameAs", "mug"));
    let proof = explain_fact(&kb, id(&kb, "mug"), id(&kb, "hasColor"), id(&kb, "red")).unwrap();
    assert_eq!(proof.rule, Rule::SameAs);
    // SPARQL sees the entailed facts, and the asserted sameAs once
    let rows = |q: &str| match sparql::query(&kb, q).unwrap() {
        sparql::QueryOutcome::Solutions { rows, .. } => rows.len(),
        _ => unreachable!(),
    };
    let prefix = "PREFIX t: <http://example.org/t#> PREFIX owl: <http://www.w3.org/2002/07/owl#> ";
    assert_eq!(
        rows(&format!("{prefix} SELECT ?x WHERE {{ ?x owl:sameAs ?y }}")),
        2
    );
    assert_eq!(
        rows(&format!(
            "{prefix} SELECT ?c WHERE {{ :mug t:hasColor ?c }}"
        )),
        1
    );
    a.apply(&[rm("mug", "owl:sameAs", "cup_1")]).unwrap();
    let kb = a.snapshot();
    assert!(!is_a(&kb, "mug", "Cup"));
    assert!(!holds(&kb, "mug", "hasColor", "red"));
    assert!(!holds(&kb, "table", "hasPart", "mug"));
}

#[test]
fn functional_inverse_functional_and_keys_make_individuals_the_same() {
    let w = World::new();
    let a = agent(&w, "r");
    a.apply(&[
        add("cup_1", "hasOwner", "bob"),
        add("cup_1", "hasOwner", "robert"),
        add("cup_1", "hasTag", "tag_7"),
        add("cup_2", "hasTag", "tag_7"),
        add("kitchen", "isA", "Place"),
        add("cuisine", "isA", "Place"),
        add("kitchen", "isIn", "house"),
        add("cuisine", "isIn", "house"),
    ])
    .unwrap();
    let kb = a.snapshot();
    assert!(holds(&kb, "bob", "sameAs", "robert"));
    assert!(holds(&kb, "robert", "sameAs", "bob"));
    assert!(holds(&kb, "cup_1", "sameAs", "cup_2"));
    assert!(holds(&kb, "kitchen", "sameAs", "cuisine"));
    let same = kb.schema().same_as().unwrap();
    let proof = explain_fact(&kb, id(&kb, "bob"), same, id(&kb, "robert")).unwrap();
    assert!(
        matches!(proof.rule, Rule::Functional | Rule::Symmetric),
        "{proof:?}"
    );
    // the equality spreads: cup_2 has cup_1's owners
    assert!(holds(&kb, "cup_2", "hasOwner", "bob"));
    a.apply(&[rm("cup_2", "hasTag", "tag_7")]).unwrap();
    let kb = a.snapshot();
    assert!(!holds(&kb, "cup_1", "sameAs", "cup_2"));
    assert!(!holds(&kb, "cup_2", "hasOwner", "bob"));
}

#[test]
fn class_expressions_are_recognised_and_their_members_follow_them() {
    let w = World::new();
    let a = agent(&w, "r");
    a.apply(&[
        add("cup_1", "isA", "Cup"),
        add("cup_1", "hasColor", "red"),
        add("pepper", "holds", "cup_1"),
        add("shelf", "isA", "Tidy"),
        add("shelf", "hasPart", "thing_1"),
        add("drawer", "isA", "Single"),
        add("drawer", "hasPart", "knob_a"),
        add("drawer", "hasPart", "knob_b"),
    ])
    .unwrap();
    let kb = a.snapshot();
    assert!(is_a(&kb, "cup_1", "RedThing"), "cls-hv2");
    assert!(is_a(&kb, "cup_1", "RedCup"), "cls-int1");
    assert!(is_a(&kb, "cup_1", "CupOrBox"), "scm-uni");
    assert!(is_a(&kb, "pepper", "Holder"), "cls-svf1");
    assert!(is_a(&kb, "thing_1", "Box"), "cls-avf");
    assert!(holds(&kb, "knob_a", "sameAs", "knob_b"), "cls-maxc2");
    assert!(is_a(&kb, "red", "Primary"), "cls-oo");
    let proof = explain_type(&kb, id(&kb, "pepper"), id(&kb, "Holder")).unwrap();
    assert_eq!(proof.rule, Rule::SubClass);
    assert_eq!(proof.premises[0].rule, Rule::SomeValues);
    // a member of RedThing has its value (cls-hv1)
    a.apply(&[add("apple", "isA", "RedThing")]).unwrap();
    assert!(holds(&a.snapshot(), "apple", "hasColor", "red"));
    a.apply(&[rm("cup_1", "hasColor", "red")]).unwrap();
    let kb = a.snapshot();
    assert!(!is_a(&kb, "cup_1", "RedCup"));
    assert!(is_a(&kb, "cup_1", "CupOrBox"));
}

#[test]
fn inconsistencies_are_reported_not_refused() {
    let w = World::new();
    let a = agent(&w, "r");
    a.apply(&[add("pepper", "isA", "Robot"), add("pepper", "isA", "Human")])
        .unwrap();
    let serial = |v: &str| {
        Change::Add(Triple {
            subject: "cup_1".into(),
            predicate: "hasSerial".into(),
            object: Value::parse(&format!("\"{v}\"")),
        })
    };
    a.apply(&[serial("x"), serial("y")]).unwrap();
    let kb = a.snapshot();
    let found = inconsistencies(&kb, 100);
    let rules: Vec<&str> = found.iter().map(|i| i.rule).collect();
    assert!(rules.contains(&"cax-dw"), "{found:?}");
    assert!(rules.contains(&"prp-fp"), "{found:?}");
    let dw = found.iter().find(|i| i.rule == "cax-dw").unwrap();
    assert!(dw.message.contains("pepper"), "{}", dw.message);
    assert_eq!(dw.premises.len(), 2);
}

#[test]
fn the_core_profile_reasons_as_before() {
    let w = World::new();
    let a = w.create_agent("core").unwrap();
    a.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
    a.apply(&[
        add("pepper", "grasps", "cup_1"),
        add("mug", "owl:sameAs", "cup_1"),
    ])
    .unwrap();
    let kb = a.snapshot();
    assert!(!is_a(&kb, "pepper", "Agent"));
    assert!(kb.schema().same_as().is_none());
    assert!(inconsistencies(&kb, 10).is_empty());
    // switching profiles re-materialises
    a.set_profile(Profile::OwlRl).unwrap();
    let kb = a.snapshot();
    assert_eq!(kb.profile(), Profile::OwlRl);
    assert!(is_a(&kb, "pepper", "Agent"));
    assert!(holds(&kb, "mug", "sameAs", "cup_1"));
    a.set_profile(Profile::Core).unwrap();
    assert!(!is_a(&a.snapshot(), "pepper", "Agent"));
}

/// Every fact with its flags, every type and every direct type.
fn state(kb: &Snapshot) -> Vec<(String, String, String, u8)> {
    let n = |t| kb.terms().display(t).to_string();
    let mut v: Vec<_> = kb
        .entities()
        .flat_map(|(id, e)| e.out.iter().map(move |x| (n(id), n(x.p), n(x.o), x.flags)))
        .collect();
    for (id, e) in kb.entities() {
        v.extend(e.types.iter().map(|t| (n(id), "a".into(), n(*t), 0)));
        v.extend(
            e.direct_types
                .iter()
                .map(|t| (n(id), "direct".into(), n(*t), 0)),
        );
        v.extend(
            e.instances
                .iter()
                .map(|t| (n(*t), "instance".into(), n(id), 0)),
        );
    }
    v.sort();
    v
}

const INDIVIDUALS: [&str; 6] = ["a", "b", "c", "d", "red", "tag_7"];
const RELATIONS: [&str; 11] = [
    "holds",
    "grasps",
    "hasOwner",
    "hasTag",
    "hasColor",
    "hasPart",
    "isIn",
    "owl:sameAs",
    "near",
    "closeTo",
    "above",
];
const CLASSES: [&str; 6] = ["Cup", "Box", "Tidy", "Single", "Place", "RedThing"];

fn arb_change() -> impl Strategy<Value = Change> {
    arb_change_of(&INDIVIDUALS, &RELATIONS, &CLASSES)
}

/// A fact or a type added or removed, over the given names.
fn arb_change_of(
    individuals: &'static [&'static str],
    relations: &'static [&'static str],
    classes: &'static [&'static str],
) -> impl Strategy<Value = Change> {
    let (ni, nr, nc) = (individuals.len(), relations.len(), classes.len());
    let relation = (any::<bool>(), 0..ni, 0..nr, 0..ni).prop_map(move |(add, s, p, o)| {
        let t = Triple::new(individuals[s], relations[p], individuals[o]);
        if add {
            Change::Add(t)
        } else {
            Change::Remove(t)
        }
    });
    let typing = (any::<bool>(), 0..ni, 0..nc).prop_map(move |(add, s, c)| {
        let t = Triple::new(individuals[s], "isA", classes[c]);
        if add {
            Change::Add(t)
        } else {
            Change::Remove(t)
        }
    });
    prop_oneof![3 => relation, 1 => typing]
}

/// Classes defined by an equivalence, as the `ontologenius` profile recognises them
/// closed-world: a restriction read of the individual's values (`Keeper`), `only` and `not`
/// (`Bare`, `Lonely`), a count (`Pair`), an intersection of defined classes (`RedHolder`), and
/// a defined class whose consequence is a fact another definition reads (`RedThing`).
const CLOSED_SCHEMA: &str = r#"
@prefix : <http://example.org/t#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .
:Object a owl:Class . :Cup rdfs:subClassOf :Object . :Box rdfs:subClassOf :Object .
:Agent a owl:Class .
:holds a owl:ObjectProperty . :hasPart a owl:ObjectProperty . :hasColor a owl:ObjectProperty .
:near a owl:ObjectProperty , owl:SymmetricProperty .
:Holder owl:equivalentClass [ a owl:Restriction ; owl:onProperty :holds ; owl:someValuesFrom :Cup ] .
:Holder rdfs:subClassOf :Agent .
:Keeper owl:equivalentClass [ a owl:Restriction ; owl:onProperty :hasPart ; owl:someValuesFrom
    [ a owl:Restriction ; owl:onProperty :holds ; owl:someValuesFrom :Cup ] ] .
:Bare owl:equivalentClass [ a owl:Restriction ; owl:onProperty :hasPart ; owl:allValuesFrom
    [ owl:complementOf :Holder ] ] .
:Pair owl:equivalentClass [ a owl:Restriction ; owl:onProperty :near ;
    owl:minCardinality "2"^^xsd:nonNegativeInteger ] .
:Lonely owl:equivalentClass [ owl:complementOf :Pair ] .
:RedThing owl:equivalentClass [ a owl:Restriction ; owl:onProperty :hasColor ; owl:hasValue :red ] .
:RedThing rdfs:subClassOf [ a owl:Restriction ; owl:onProperty :holds ; owl:hasValue :cup ] .
:RedHolder owl:equivalentClass [ owl:intersectionOf ( :Holder :RedThing ) ] .
"#;

/// A closed-world class whose consequence gives back what its definition reads (`RedThing`
/// has the value it is defined by) goes when the fact it rests on does.
#[test]
fn a_closed_world_class_does_not_hold_by_its_own_consequences() {
    let w = World::new();
    let a = w
        .create_agent_as("r", Profile::Ontologenius, vec![], &Default::default())
        .unwrap();
    a.load_text(CLOSED_SCHEMA, "ttl", "schema.ttl").unwrap();
    a.apply(&[add("a", "hasColor", "red"), add("a", "holds", "a")])
        .unwrap();
    let kb = a.snapshot();
    assert!(is_a(&kb, "a", "RedThing"));
    assert!(holds(&kb, "a", "holds", "cup"));
    a.apply(&[rm("a", "hasColor", "red")]).unwrap();
    let kb = a.snapshot();
    assert!(!is_a(&kb, "a", "RedThing"));
    assert!(!holds(&kb, "a", "hasColor", "red"));
    assert!(!holds(&kb, "a", "holds", "cup"));
}

const CLOSED_INDIVIDUALS: [&str; 6] = ["a", "b", "c", "d", "red", "cup"];
const CLOSED_RELATIONS: [&str; 5] = ["holds", "hasPart", "hasColor", "near", "owl:sameAs"];
const CLOSED_CLASSES: [&str; 4] = ["Cup", "Box", "Holder", "Pair"];

/// The agent's beliefs after applying `batches` (a batch refused is skipped), and the same
/// asserted statements restored into a fresh agent, its inferences recomputed from scratch.
fn applied_and_recomputed(
    w: &World,
    a: &Agent,
    batches: &[Vec<Change>],
) -> (Arc<Snapshot>, Arc<Snapshot>) {
    for batch in batches {
        let _ = a.apply(batch);
    }
    let kb = a.snapshot();
    let mut asserted = Asserted::of(&kb);
    asserted.agent = "fresh".into();
    let fresh = w.restore(&asserted).unwrap().snapshot();
    (kb, fresh)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// The closed-world recognition of defined classes, kept up under additions and removals
    /// (in batches), equals its recomputation from the asserted statements alone.
    #[test]
    fn closed_world_incremental_equals_from_scratch(
        batches in proptest::collection::vec(
            proptest::collection::vec(
                arb_change_of(&CLOSED_INDIVIDUALS, &CLOSED_RELATIONS, &CLOSED_CLASSES),
                1..6,
            ),
            1..12,
        )
    ) {
        let w = World::new();
        let a = w
            .create_agent_as("r", Profile::Ontologenius, vec![], &Default::default())
            .unwrap();
        a.load_text(CLOSED_SCHEMA, "ttl", "schema.ttl").unwrap();
        let (kb, fresh) = applied_and_recomputed(&w, &a, &batches);
        prop_assert_eq!(state(&kb), state(&fresh));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// Incremental maintenance under additions and removals (in batches) equals recomputing
    /// every inference from the asserted statements alone, in every profile.
    #[test]
    fn incremental_equals_from_scratch(
        profile in 0..3usize,
        batches in proptest::collection::vec(proptest::collection::vec(arb_change(), 1..6), 1..12)
    ) {
        let w = World::new();
        let a = agent_as(&w, "r", Profile::ALL[profile]);
        let (kb, fresh) = applied_and_recomputed(&w, &a, &batches);
        prop_assert_eq!(state(&kb), state(&fresh));
        prop_assert_eq!(kb.visible_count(), fresh.visible_count());
    }
}
