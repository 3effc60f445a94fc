//! Snapshots as an RDF dataset for spareval: which triples a snapshot exposes, and how a
//! triple pattern finds them through the snapshot's indexes.
//!
//! A snapshot exposes:
//! - every visible relation fact (asserted, inferred, lifted to super-properties) `s p o`;
//! - `i rdf:type C` for every type of an individual (inherited included) and
//!   `i rdf:type owl:NamedIndividual` for every individual;
//! - `t rdfs:label "text"@lang` (a plain string when the label has no language);
//! - the schema: `C a owl:Class`, `C rdfs:subClassOf D` (asserted parents),
//!   `p a owl:ObjectProperty|owl:DatatypeProperty`, `p rdfs:subPropertyOf q`,
//!   `p owl:inverseOf q` (as declared), `p a owl:SymmetricProperty|owl:TransitiveProperty`.
//!
//! Property chains are not exposed (they would need RDF lists of blank nodes).
//!
//! Lookups: a bound subject reads the subject's record; else a bound object reads the
//! object's incoming edges (or a class's `instances` for `?x a C`, the schema for
//! `?x rdfs:subClassOf C`); else a bound predicate scans the records with `out_with(p)`;
//! a fully unbound pattern scans everything.

use super::SparqlError;
use super::terms::{KbTerm, TermMap, Voc};
use crate::kb::schema::PropertyKind;
use crate::kb::snapshot::{Edge, Entity, Snapshot};
use crate::num::u32_of;
use crate::vocab::{Interner, KB_NS, OWL, RDF, RDFS, TermId, XSD};
use oxrdf::Term;
use spareval::{InternalQuad, QueryableDataset};
use std::convert::Infallible;
use std::sync::{Arc, LazyLock};

/// Namespace of the agents' graph IRIs.
pub const AGENT_NS: &str = "http://kbreg.org/agent/";

/// The IRI of the named graph holding agent `name`'s beliefs.
pub fn agent_graph_iri(name: &str) -> String {
    format!("{AGENT_NS}{name}")
}

type Triples<'a> = Box<dyn Iterator<Item = [KbTerm; 3]> + 'a>;

fn none<'a>() -> Triples<'a> {
    Box::new(std::iter::empty())
}

fn one<'a>(t: [KbTerm; 3]) -> Triples<'a> {
    Box::new(std::iter::once(t))
}

/// Keeps the triples whose object is `o` (all when unbound).
fn with_object<'a>(it: Triples<'a>, o: Option<KbTerm>) -> Triples<'a> {
    match o {
        None => it,
        Some(o) => Box::new(it.filter(move |t| t[2] == o)),
    }
}

const TYPE: KbTerm = KbTerm::Vocab(Voc::Type);

/// One snapshot as a graph.
#[derive(Clone, Copy)]
struct View<'a> {
    kb: &'a Snapshot,
    map: TermMap<'a>,
}

impl<'a> View<'a> {
    /// The triples matching a pattern (`None` = unbound).
    fn triples(self, s: Option<&KbTerm>, p: Option<&KbTerm>, o: Option<&KbTerm>) -> Triples<'a> {
        let s = match s {
            None => None,
            Some(KbTerm::Id(s)) => Some(*s),
            Some(_) => return none(),
        };
        let o = o.cloned();
        match p {
            Some(KbTerm::Id(p)) => self.relations(s, Some(*p), o),
            Some(KbTerm::Vocab(v)) => match v {
                Voc::Type => self.types(s, o),
                Voc::Label => self.labels(s, o),
                Voc::SubClassOf => self.sub_classes(s, o),
                Voc::SubPropertyOf => self.sub_properties(s, o),
                Voc::InverseOf => self.inverses(s, o),
                _ => none(),
            },
            Some(_) => none(),
            None => Box::new(
                self.relations(s, None, o.clone())
                    .chain(self.types(s, o.clone()))
                    .chain(self.labels(s, o.clone()))
                    .chain(self.sub_classes(s, o.clone()))
                    .chain(self.sub_properties(s, o.clone()))
                    .chain(self.inverses(s, o)),
            ),
        }
    }

    fn relations(self, s: Option<TermId>, p: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let o = match o {
            None => None,
            Some(KbTerm::Id(o)) => Some(o),
            Some(_) => return none(),
        };
        let fact = |s: TermId, e: &Edge| [KbTerm::Id(s), KbTerm::Id(e.p), KbTerm::Id(e.o)];
        let edges = move |ent: &'a Entity| match p {
            Some(p) => ent.out_with(p),
            None => &ent.out[..],
        };
        let kb = self.kb;
        match (s, o) {
            (Some(s), Some(o)) => match p {
                Some(p) if kb.fact_flags(s, p, o) != 0 => {
                    one([KbTerm::Id(s), KbTerm::Id(p), KbTerm::Id(o)])
                }
                Some(_) => none(),
                None => Box::new(
                    kb.entity(s)
                        .out
                        .iter()
                        .filter(move |e| e.o == o)
                        .map(move |e| fact(s, e)),
                ),
            },
            (Some(s), None) => Box::new(edges(kb.entity(s)).iter().map(move |e| fact(s, e))),
            (None, Some(o)) => {
                let ent = kb.entity(o);
                let inc = match p {
                    Some(p) => ent.inc_with(p),
                    None => &ent.inc[..],
                };
                Box::new(
                    inc.iter()
                        .map(move |&(p, s)| [KbTerm::Id(s), KbTerm::Id(p), KbTerm::Id(o)]),
                )
            }
            (None, None) => Box::new(
                kb.entities()
                    .flat_map(move |(s, ent)| edges(ent).iter().map(move |e| fact(s, e))),
            ),
        }
    }

    /// `rdf:type` objects a term has as an entity (its classes, `owl:NamedIndividual`).
    fn entity_types(self, s: TermId) -> impl Iterator<Item = [KbTerm; 3]> + 'a {
        let ent = self.kb.entity(s);
        let named = ent
            .individual
            .then_some(KbTerm::Vocab(Voc::NamedIndividual));
        ent.types
            .iter()
            .map(|c| KbTerm::Id(*c))
            .chain(named)
            .map(move |c| [KbTerm::Id(s), TYPE, c])
    }

    /// `rdf:type` objects a term has in the schema (`owl:Class`, property kinds).
    fn schema_types(self, s: TermId) -> impl Iterator<Item = [KbTerm; 3]> + 'a {
        let class = self.kb.schema().is_class(s).then_some(Voc::Class);
        class
            .into_iter()
            .map(move |c| [KbTerm::Id(s), TYPE, KbTerm::Vocab(c)])
            .chain(self.property_types(s))
    }

    /// `rdf:type` objects a property has (its kind, symmetric, transitive).
    fn property_types(self, p: TermId) -> impl Iterator<Item = [KbTerm; 3]> + 'a {
        let schema = self.kb.schema();
        let mut v = Vec::new();
        if let Some(info) = schema.property(p) {
            v.push(match schema.kind(p) {
                PropertyKind::Object => Voc::ObjectProperty,
                PropertyKind::Data => Voc::DatatypeProperty,
            });
            if info.symmetric {
                v.push(Voc::SymmetricProperty);
            }
            if info.transitive {
                v.push(Voc::TransitiveProperty);
            }
        }
        v.into_iter()
            .map(move |c| [KbTerm::Id(p), TYPE, KbTerm::Vocab(c)])
    }

    fn types(self, s: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let kb = self.kb;
        let schema = kb.schema();
        let decl = move |v: Voc| move |s: TermId| [KbTerm::Id(s), TYPE, KbTerm::Vocab(v)];
        match (s, o) {
            (Some(s), Some(KbTerm::Id(c))) if kb.has_type(s, c) => {
                one([KbTerm::Id(s), TYPE, KbTerm::Id(c)])
            }
            (Some(_), Some(KbTerm::Id(_))) => none(),
            (Some(s), o) => with_object(
                Box::new(self.entity_types(s).chain(self.schema_types(s))),
                o,
            ),
            (None, Some(KbTerm::Id(c))) => Box::new(
                kb.instances(c)
                    .iter()
                    .map(move |i| [KbTerm::Id(*i), TYPE, KbTerm::Id(c)]),
            ),
            (None, Some(KbTerm::Vocab(v))) => match v {
                Voc::NamedIndividual => Box::new(kb.individuals().map(decl(v))),
                Voc::Class => Box::new(schema.classes().map(|(c, _)| c).map(decl(v))),
                Voc::ObjectProperty | Voc::DatatypeProperty => {
                    let kind = if v == Voc::ObjectProperty {
                        PropertyKind::Object
                    } else {
                        PropertyKind::Data
                    };
                    Box::new(
                        schema
                            .properties()
                            .filter(move |(p, _)| schema.kind(*p) == kind)
                            .map(|(p, _)| p)
                            .map(decl(v)),
                    )
                }
                Voc::SymmetricProperty => Box::new(
                    schema
                        .properties()
                        .filter(|(_, i)| i.symmetric)
                        .map(|(p, _)| p)
                        .map(decl(v)),
                ),
                Voc::TransitiveProperty => Box::new(
                    schema
                        .properties()
                        .filter(|(_, i)| i.transitive)
                        .map(|(p, _)| p)
                        .map(decl(v)),
                ),
                _ => none(),
            },
            (None, Some(_)) => none(),
            (None, None) => Box::new(
                kb.entities()
                    .flat_map(move |(s, _)| self.entity_types(s))
                    .chain(schema.classes().map(move |(c, _)| decl(Voc::Class)(c)))
                    .chain(
                        schema
                            .properties()
                            .flat_map(move |(p, _)| self.property_types(p)),
                    ),
            ),
        }
    }

    fn labels(self, s: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let map = self.map;
        let label = KbTerm::Vocab(Voc::Label);
        match s {
            Some(s) => with_object(
                Box::new(
                    self.kb
                        .labels(s)
                        .iter()
                        .map(move |l| [KbTerm::Id(s), label.clone(), map.label(l)]),
                ),
                o,
            ),
            None => {
                // compare texts before building terms
                let text = o.as_ref().map(|o| match map.externalize(o) {
                    Term::Literal(l) => Some(l.value().to_string()),
                    _ => None,
                });
                if text == Some(None) {
                    return none();
                }
                let text = text.flatten();
                with_object(
                    Box::new(self.kb.entities().flat_map(move |(s, ent)| {
                        let text = text.clone();
                        let label = label.clone();
                        ent.labels
                            .iter()
                            .filter(move |l| text.as_deref().is_none_or(|t| *l.text == *t))
                            .map(move |l| [KbTerm::Id(s), label.clone(), map.label(l)])
                    })),
                    o,
                )
            }
        }
    }

    fn sub_classes(self, s: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let schema = self.kb.schema();
        let sc =
            |a: TermId, b: TermId| [KbTerm::Id(a), KbTerm::Vocab(Voc::SubClassOf), KbTerm::Id(b)];
        match (s, o) {
            (Some(c), o) => {
                let parents = schema.class(c).map(|i| &i.parents[..]).unwrap_or(&[]);
                with_object(Box::new(parents.iter().map(move |d| sc(c, *d))), o)
            }
            (None, Some(KbTerm::Id(d))) => {
                let children = schema.class(d).map(|i| &i.children[..]).unwrap_or(&[]);
                Box::new(children.iter().map(move |c| sc(*c, d)))
            }
            (None, Some(_)) => none(),
            (None, None) => Box::new(
                schema
                    .classes()
                    .flat_map(move |(c, i)| i.parents.iter().map(move |d| sc(c, *d))),
            ),
        }
    }

    fn sub_properties(self, s: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let schema = self.kb.schema();
        let sp = |a: TermId, b: TermId| {
            [
                KbTerm::Id(a),
                KbTerm::Vocab(Voc::SubPropertyOf),
                KbTerm::Id(b),
            ]
        };
        match (s, o) {
            (Some(p), o) => {
                let parents = schema.property(p).map(|i| &i.parents[..]).unwrap_or(&[]);
                with_object(Box::new(parents.iter().map(move |q| sp(p, *q))), o)
            }
            (None, Some(KbTerm::Id(q))) => {
                let children = schema.property(q).map(|i| &i.children[..]).unwrap_or(&[]);
                Box::new(children.iter().map(move |p| sp(*p, q)))
            }
            (None, Some(_)) => none(),
            (None, None) => Box::new(
                schema
                    .properties()
                    .flat_map(move |(p, i)| i.parents.iter().map(move |q| sp(p, *q))),
            ),
        }
    }

    fn inverses(self, s: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let declared = &self.kb.schema().axioms().inverses;
        let inv = |&(a, b): &(TermId, TermId)| {
            [KbTerm::Id(a), KbTerm::Vocab(Voc::InverseOf), KbTerm::Id(b)]
        };
        let all: Triples<'a> = match s {
            Some(a) => Box::new(
                declared
                    .range((a, TermId(0))..=(a, TermId(u32::MAX)))
                    .map(inv),
            ),
            None => Box::new(declared.iter().map(inv)),
        };
        with_object(all, o)
    }
}

/// A dataset of snapshots: an optional default graph and named graphs, all of one world.
#[derive(Clone, Copy)]
pub struct KbDataset<'a> {
    default: Option<&'a Snapshot>,
    named: &'a [&'a Snapshot],
    map: TermMap<'a>,
}

static NO_TERMS: LazyLock<Arc<Interner>> = LazyLock::new(Arc::default);

impl<'a> KbDataset<'a> {
    /// A dataset whose default graph is one snapshot.
    pub fn single(kb: &'a Snapshot) -> KbDataset<'a> {
        KbDataset {
            default: Some(kb),
            named: &[],
            map: TermMap::new(kb.terms(), &[]),
        }
    }

    /// A dataset with an optional default graph and named graphs (`graphs[i]` is the IRI of
    /// `named[i]`). The snapshots must share one interner (be of one world) and the graph IRIs
    /// must be distinct absolute IRIs outside the knowledge base's and the RDF namespaces.
    pub fn new(
        default: Option<&'a Snapshot>,
        named: &'a [&'a Snapshot],
        graphs: &'a [String],
    ) -> Result<KbDataset<'a>, SparqlError> {
        let bad = |m: String| Err(SparqlError::Dataset(m));
        if graphs.len() != named.len() {
            return bad("one graph IRI is needed per named graph".into());
        }
        let mut all = default.iter().chain(named);
        let terms: &'a Arc<Interner> = match all.next() {
            Some(kb) => kb.terms(),
            None => &NO_TERMS,
        };
        for kb in all {
            if !Arc::ptr_eq(kb.terms(), terms) {
                return bad(format!(
                    "agent `{}` belongs to another world than the other graphs",
                    kb.agent()
                ));
            }
        }
        for (i, g) in graphs.iter().enumerate() {
            if let Err(e) = oxrdf::NamedNode::new(g) {
                return bad(format!("bad graph IRI `{g}`: {e}"));
            }
            if [KB_NS, RDF, RDFS, OWL, XSD]
                .iter()
                .any(|ns| g.starts_with(ns))
            {
                return bad(format!(
                    "graph IRI `{g}` lies in a namespace reserved for terms"
                ));
            }
            if graphs[..i].contains(g) {
                return bad(format!("graph IRI `{g}` is given twice"));
            }
        }
        Ok(KbDataset {
            default,
            named,
            map: TermMap::new(terms, graphs),
        })
    }

    fn view(&self, kb: &'a Snapshot) -> View<'a> {
        View { kb, map: self.map }
    }
}

type Quads<'a> = Box<dyn Iterator<Item = Result<InternalQuad<KbTerm>, Infallible>> + 'a>;

fn quads<'a>(triples: Triples<'a>, graph: Option<KbTerm>) -> Quads<'a> {
    Box::new(triples.map(move |[subject, predicate, object]| {
        Ok(InternalQuad {
            subject,
            predicate,
            object,
            graph_name: graph.clone(),
        })
    }))
}

impl<'a> QueryableDataset<'a> for KbDataset<'a> {
    type InternalTerm = KbTerm;
    type Error = Infallible;

    fn internal_quads_for_pattern(
        &self,
        subject: Option<&KbTerm>,
        predicate: Option<&KbTerm>,
        object: Option<&KbTerm>,
        graph_name: Option<Option<&KbTerm>>,
    ) -> impl Iterator<Item = Result<InternalQuad<KbTerm>, Infallible>> + use<'a> {
        let it: Quads<'a> = match graph_name {
            Some(None) => match self.default {
                Some(kb) => quads(self.view(kb).triples(subject, predicate, object), None),
                None => Box::new(std::iter::empty()),
            },
            Some(Some(KbTerm::Graph(i))) => match self.named.get(*i as usize) {
                Some(kb) => quads(
                    self.view(kb).triples(subject, predicate, object),
                    Some(KbTerm::Graph(*i)),
                ),
                None => Box::new(std::iter::empty()),
            },
            Some(Some(_)) => Box::new(std::iter::empty()),
            None => {
                let this = *self;
                let (s, p, o) = (subject.cloned(), predicate.cloned(), object.cloned());
                Box::new(this.named.iter().enumerate().flat_map(move |(i, kb)| {
                    quads(
                        this.view(kb).triples(s.as_ref(), p.as_ref(), o.as_ref()),
                        Some(KbTerm::Graph(u32_of(i, "graphs"))),
                    )
                }))
            }
        };
        it
    }

    fn internal_named_graphs(&self) -> impl Iterator<Item = Result<KbTerm, Infallible>> + use<'a> {
        (0..u32_of(self.named.len(), "graphs")).map(|i| Ok(KbTerm::Graph(i)))
    }

    fn contains_internal_graph_name(&self, graph_name: &KbTerm) -> Result<bool, Infallible> {
        Ok(matches!(graph_name, KbTerm::Graph(i) if (*i as usize) < self.named.len()))
    }

    fn internalize_term(&self, term: Term) -> Result<KbTerm, Infallible> {
        Ok(self.map.internalize(term))
    }

    fn externalize_term(&self, term: KbTerm) -> Result<Term, Infallible> {
        Ok(self.map.externalize(&term))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kb::World;

    const KB: &str = r#"
    @prefix : <http://example.org/t#> .
    @prefix owl: <http://www.w3.org/2002/07/owl#> .
    @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
    :Object a owl:Class . :Cup rdfs:subClassOf :Object . :Cup rdfs:label "cup"@en .
    :isIn a owl:ObjectProperty, owl:TransitiveProperty ; owl:inverseOf :hasIn .
    :isInCup rdfs:subPropertyOf :isIn . :nextTo a owl:SymmetricProperty .
    :hasWeight a owl:DatatypeProperty .
    :cup a :Cup ; rdfs:label "a cup"@en, "cup" ; :hasWeight 3 ; :nextTo :pen .
    :pen :isInCup :cup . :ink :isIn :pen .
    "#;

    fn sorted(mut v: Vec<[KbTerm; 3]>) -> Vec<String> {
        let mut s: Vec<String> = v.drain(..).map(|t| format!("{t:?}")).collect();
        s.sort();
        s
    }

    /// Every index path returns exactly what filtering the full scan returns.
    #[test]
    fn every_lookup_path_agrees_with_the_scan() {
        let w = World::new();
        let a = w.create_agent("robot").unwrap();
        a.load_text(KB, "ttl", "kb.ttl").unwrap();
        let kb = a.snapshot();
        let view = View {
            kb: &kb,
            map: TermMap::new(kb.terms(), &[]),
        };
        let all: Vec<[KbTerm; 3]> = view.triples(None, None, None).collect();
        // 10 facts (with inverses, symmetric twin, lifted and transitive ones), 5 types,
        // 3 labels, 12 schema triples
        assert_eq!(all.len(), 30);
        let distinct = sorted(all.clone());
        let mut dedup = distinct.clone();
        dedup.dedup();
        assert_eq!(distinct, dedup, "the scan repeats a triple");
        let absent = KbTerm::Other(Arc::new(oxrdf::NamedNode::new_unchecked("urn:x").into()));
        for t in all
            .iter()
            .cloned()
            .chain([[absent.clone(), absent.clone(), absent]])
        {
            for mask in 0..8u8 {
                let bound = |i: usize| (mask >> i & 1 == 1).then(|| &t[i]);
                let want: Vec<[KbTerm; 3]> = all
                    .iter()
                    .filter(|u| (0..3).all(|i| bound(i).is_none_or(|b| *b == u[i])))
                    .cloned()
                    .collect();
                let got: Vec<[KbTerm; 3]> = view.triples(bound(0), bound(1), bound(2)).collect();
                assert_eq!(sorted(got), sorted(want), "{t:?} mask {mask}");
            }
        }
    }
}
