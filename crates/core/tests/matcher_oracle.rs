//! The fast matcher is only worth having if it is provably the same as SPARQL: on random
//! knowledge bases and random references, every variable's bindings equal what oxigraph
//! answers for the same query over the same (materialised) triples.

use kbreg_core::reg::RegIndex;
use kbreg_core::reg::matcher::{Matcher, Pattern, Pred, Slot};
use kbreg_core::vocab::KB_NS;
use kbreg_core::{Change, Triple, World};
use oxigraph::model::{GraphName, NamedNode, Quad};
use oxigraph::sparql::{QueryResults, SparqlEvaluator};
use oxigraph::store::Store;
use proptest::prelude::*;
use std::collections::BTreeSet;

const SCHEMA: &str = r#"
@prefix : <http://kbreg.org/onto#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:A a owl:Class . :B rdfs:subClassOf :A . :C rdfs:subClassOf :A . :D rdfs:subClassOf :B .
:p a owl:ObjectProperty . :q rdfs:subPropertyOf :p . :r a owl:ObjectProperty ; owl:inverseOf :s .
:t a owl:ObjectProperty, owl:SymmetricProperty .
"#;

const CLASSES: [&str; 4] = ["A", "B", "C", "D"];
const PROPS: [&str; 5] = ["p", "q", "r", "s", "t"];
const N: usize = 8;

#[derive(Debug, Clone)]
enum Gen {
    Type(usize, usize),
    Rel(usize, usize, usize),
}

/// Random types (individual, class) and relations (subject, property, object).
type RandomKb = (Vec<(usize, usize)>, Vec<(usize, usize, usize)>);

fn arb_kb() -> impl Strategy<Value = RandomKb> {
    (
        proptest::collection::vec((0..N, 0..4usize), N..2 * N),
        proptest::collection::vec((0..N, 0..5usize, 0..N), 0..24),
    )
}

/// A pattern over variables 0..3 and constants e0..e7.
fn arb_query() -> impl Strategy<Value = Vec<Gen>> {
    proptest::collection::vec(
        prop_oneof![
            (0..3usize, 0..4usize).prop_map(|(v, c)| Gen::Type(v, c)),
            (0..3 + N, 0..5usize, 0..3 + N).prop_map(|(s, p, o)| Gen::Rel(s, p, o)),
        ],
        1..5,
    )
}

fn slot_text(i: usize) -> String {
    if i < 3 {
        format!("?v{i}")
    } else {
        format!("<{KB_NS}e{}>", i - 3)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn matcher_equals_sparql((types, rels) in arb_kb(), query in arb_query()) {
        let w = World::new();
        let a = w.create_agent("h").unwrap();
        a.load_text(SCHEMA, "ttl", "schema.ttl").unwrap();
        let mut changes: Vec<Change> = types.iter().map(|(i, c)| Change::Add(Triple::new(format!("e{i}"), "isA", CLASSES[*c]))).collect();
        changes.extend(rels.iter().map(|(s, p, o)| Change::Add(Triple::new(format!("e{s}"), PROPS[*p], format!("e{o}")))));
        a.apply(&changes).unwrap();
        let kb = a.snapshot();
        let index = RegIndex::build(&kb, "en");
        // oracle store: the visible triples and inferred types
        let store = Store::new().unwrap();
        let iri = |id| NamedNode::new(format!("{KB_NS}{}", kb.name(id))).unwrap();
        let rdf_type = NamedNode::new("http://www.w3.org/1999/02/22-rdf-syntax-ns#type").unwrap();
        for (id, e) in kb.entities() {
            for x in &e.out {
                store.insert(&Quad::new(iri(id), iri(x.p), iri(x.o), GraphName::DefaultGraph)).unwrap();
            }
            for c in &e.types {
                store.insert(&Quad::new(iri(id), rdf_type.clone(), iri(*c), GraphName::DefaultGraph)).unwrap();
            }
        }
        // the reference, both ways
        let id_of = |i: usize| kb.find(&format!("e{}", i - 3));
        let mut patterns = Vec::new();
        let mut bgp = Vec::new();
        let mut used = BTreeSet::new();
        let mut unknown_constant = false;
        for g in &query {
            match g {
                Gen::Type(v, c) => {
                    used.insert(*v);
                    patterns.push(Pattern { s: Slot::Var(*v), p: Pred::Type(kb.find(CLASSES[*c]).unwrap()), o: Slot::Var(*v) });
                    bgp.push(format!("?v{v} a <{KB_NS}{}> .", CLASSES[*c]));
                }
                Gen::Rel(s, p, o) => {
                    let slot = |i: usize| if i < 3 { Some(Slot::Var(i)) } else { id_of(i).map(Slot::Const) };
                    let (Some(ss), Some(os)) = (slot(*s), slot(*o)) else { unknown_constant = true; continue };
                    for i in [*s, *o] { if i < 3 { used.insert(i); } }
                    patterns.push(Pattern { s: ss, p: Pred::Prop(kb.find(PROPS[*p]).unwrap()), o: os });
                    bgp.push(format!("{} <{KB_NS}{}> {} .", slot_text(*s), PROPS[*p], slot_text(*o)));
                }
            }
        }
        prop_assume!(!unknown_constant && !used.is_empty());
        // Type patterns use the class in the object slot
        for pat in patterns.iter_mut() {
            if let Pred::Type(c) = pat.p { pat.o = Slot::Const(c); }
        }
        let m = Matcher::new(&kb, &index);
        let mut domains = m.unary_domains(3, &patterns);
        m.project(&mut domains, &patterns);
        for v in &used {
            let q = format!("SELECT DISTINCT ?v{v} WHERE {{ {} }}", bgp.join(" "));
            let mut expected = BTreeSet::new();
            if let QueryResults::Solutions(sols) = SparqlEvaluator::new().parse_query(&q).unwrap().on_store(&store).execute().unwrap() {
                for s in sols {
                    let s = s.unwrap();
                    if let Some(oxigraph::model::Term::NamedNode(n)) = s.get(format!("v{v}").as_str()) {
                        expected.insert(n.as_str().trim_start_matches(KB_NS).to_string());
                    }
                }
            }
            let got: BTreeSet<String> = domains[*v]
                .iter()
                .map(|x| kb.name(index.universe[x]).to_string())
                .collect();
            prop_assert_eq!(&got, &expected, "query {} var ?v{}", q, v);
        }
    }
}
