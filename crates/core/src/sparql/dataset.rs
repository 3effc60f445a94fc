//! Snapshots as an RDF dataset for spareval: which triples a snapshot exposes, and how a
//! triple pattern finds them through the snapshot's indexes.
//!
//! A snapshot exposes what was asserted, and what the reasoner derives from it, nothing else:
//! - every visible relation fact (asserted, inferred, lifted to super-properties) `s p o`;
//! - `i rdf:type C` for every class of an individual (inherited included);
//! - `t rdfs:label "text"@lang` (a plain string when the label has no language);
//! - the schema axioms as asserted: `C rdfs:subClassOf D`, `p rdfs:subPropertyOf q`,
//!   `p owl:inverseOf q`;
//! - every other asserted triple as it was written (`Stmt::Plain`), once (an `owl:sameAs`
//!   or a typing by a class expression that a profile reasons with is one of the facts and
//!   types above): declarations
//!   (`C a owl:Class`, `i a owl:NamedIndividual`), restrictions and class expressions,
//!   domain and range, annotations, property chains' lists, the ontology header. A class or
//!   property the loader declared on first use is not typed `owl:Class`: nobody asserted it.
//!
//! Lookups: a bound subject reads the subject's record; else a bound object reads the
//! object's incoming edges (or a class's `instances` for `?x a C`, the schema for
//! `?x rdfs:subClassOf C`); else a bound predicate scans the records with `out_with(p)`;
//! a fully unbound pattern scans everything.

use super::SparqlError;
use super::lookups::Lookups;
use super::terms::{AmbiguousName, KbTerm, TermMap};
use crate::Cancel;
use crate::kb::snapshot::{Edge, Entity, Snapshot};
use crate::num::u32_of;
use crate::vocab::{Interner, KB_NS, OWL, RDF, RDFS, TermId, Voc, XSD};
use oxrdf::Term;
use spareval::{InternalQuad, QueryableDataset};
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

const TYPE: KbTerm = KbTerm::Id(TermId(Voc::Type as u32));

/// One snapshot as a graph.
#[derive(Clone, Copy)]
struct View<'a> {
    kb: &'a Snapshot,
    map: TermMap<'a>,
    cancel: Option<&'a Cancel>,
}

/// Entities a scan reads between two looks at the cancellation flag.
const SCAN_CHECK: usize = 256;

impl<'a> View<'a> {
    /// Every entity, for the lookups that scan them all: the scan stops early once the
    /// request is cancelled (the lookup then ends with [`DatasetError::Cancelled`]), however
    /// few of them match.
    fn entities(self) -> impl Iterator<Item = (TermId, &'a Entity)> + 'a {
        let cancel = self.cancel;
        self.kb
            .entities()
            .enumerate()
            .take_while(move |(i, _)| {
                i % SCAN_CHECK != 0 || !cancel.is_some_and(Cancel::is_cancelled)
            })
            .map(|(_, e)| e)
    }

    /// The triples matching a pattern (`None` = unbound): what the reasoner holds (relations,
    /// types, labels, schema axioms) and the triples kept as asserted (see `Stmt::Plain`).
    fn triples(self, s: Option<&KbTerm>, p: Option<&KbTerm>, o: Option<&KbTerm>) -> Triples<'a> {
        let s = match s {
            None => None,
            Some(KbTerm::Id(s)) => Some(*s),
            Some(_) => return none(),
        };
        let o = o.cloned();
        let p = match p {
            None => None,
            Some(KbTerm::Id(p)) => Some(*p),
            Some(_) => return none(),
        };
        let model: Triples<'a> = match p {
            Some(p) => match Voc::of_id(p) {
                Some(Voc::Type) => self.types(s, o.clone()),
                Some(Voc::Label) => self.labels(s, o.clone()),
                Some(Voc::SubClassOf) => self.sub_classes(s, o.clone()),
                Some(Voc::SubPropertyOf) => self.sub_properties(s, o.clone()),
                Some(Voc::InverseOf) => self.inverses(s, o.clone()),
                None => self.relations(s, Some(p), o.clone()),
            },
            None => Box::new(
                self.relations(s, None, o.clone())
                    .chain(self.types(s, o.clone()))
                    .chain(self.labels(s, o.clone()))
                    .chain(self.sub_classes(s, o.clone()))
                    .chain(self.sub_properties(s, o.clone()))
                    .chain(self.inverses(s, o.clone())),
            ),
        };
        Box::new(model.chain(self.plain(s, p, o)))
    }

    /// The triples kept as asserted, as they were written.
    fn plain(self, s: Option<TermId>, p: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let o = match o {
            None => None,
            Some(KbTerm::Id(o)) => Some(o),
            Some(_) => return none(),
        };
        let kb = self.kb;
        let keep = move |s: TermId, &(q, x): &(TermId, TermId)| {
            p.is_none_or(|p| p == q) && o.is_none_or(|o| o == x) && !kb.yields_plain(s, q, x)
        };
        let fact = |s: TermId| {
            move |&(q, x): &(TermId, TermId)| [KbTerm::Id(s), KbTerm::Id(q), KbTerm::Id(x)]
        };
        match s {
            Some(s) => Box::new(
                kb.entity(s)
                    .extra
                    .iter()
                    .filter(move |e| keep(s, e))
                    .map(fact(s)),
            ),
            None if kb.plain_count() == 0 => none(),
            None => match (p, o) {
                (None, None) => Box::new(self.entities().flat_map(move |(s, ent)| {
                    ent.extra.iter().filter(move |e| keep(s, e)).map(fact(s))
                })),
                _ => Box::new(Lookups::of(kb).matching(p, o).map(|t| t.map(KbTerm::Id))),
            },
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
            (None, None) => match p {
                // only the entities with such facts
                Some(p) => {
                    let cancel = self.cancel;
                    let subjects = Lookups::of(kb).subjects(p);
                    Box::new(
                        (0..subjects.len())
                            .take_while(move |i| {
                                i % SCAN_CHECK != 0 || !cancel.is_some_and(Cancel::is_cancelled)
                            })
                            .flat_map(move |i| {
                                let s = subjects[i];
                                edges(kb.entity(s)).iter().map(move |e| fact(s, e))
                            }),
                    )
                }
                None => Box::new(
                    self.entities()
                        .flat_map(move |(s, ent)| edges(ent).iter().map(move |e| fact(s, e))),
                ),
            },
        }
    }

    /// The classes an entity is an instance of (asserted and inherited). Declarations
    /// (`owl:Class`, `owl:NamedIndividual`…) are the plain triples that asserted them.
    fn entity_types(self, s: TermId) -> impl Iterator<Item = [KbTerm; 3]> + 'a {
        self.kb
            .entity(s)
            .types
            .iter()
            .map(move |c| [KbTerm::Id(s), TYPE, KbTerm::Id(*c)])
    }

    fn types(self, s: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let kb = self.kb;
        match (s, o) {
            (Some(s), Some(KbTerm::Id(c))) if kb.has_type(s, c) => {
                one([KbTerm::Id(s), TYPE, KbTerm::Id(c)])
            }
            (Some(_), Some(_)) => none(),
            (Some(s), None) => Box::new(self.entity_types(s)),
            (None, Some(KbTerm::Id(c))) => Box::new(
                kb.instances(c)
                    .iter()
                    .map(move |i| [KbTerm::Id(*i), TYPE, KbTerm::Id(c)]),
            ),
            (None, Some(_)) => none(),
            (None, None) => Box::new(self.entities().flat_map(move |(s, _)| self.entity_types(s))),
        }
    }

    fn labels(self, s: Option<TermId>, o: Option<KbTerm>) -> Triples<'a> {
        let map = self.map;
        let label = KbTerm::Id(Voc::Label.id());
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
                    Box::new(self.entities().flat_map(move |(s, ent)| {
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
        let sc = |a: TermId, b: TermId| {
            [
                KbTerm::Id(a),
                KbTerm::Id(Voc::SubClassOf.id()),
                KbTerm::Id(b),
            ]
        };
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
                KbTerm::Id(Voc::SubPropertyOf.id()),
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
            [
                KbTerm::Id(a),
                KbTerm::Id(Voc::InverseOf.id()),
                KbTerm::Id(b),
            ]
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
pub(crate) struct KbDataset<'a> {
    default: Option<&'a Snapshot>,
    named: &'a [&'a Snapshot],
    map: TermMap<'a>,
    cancel: Option<&'a Cancel>,
}

/// Why a lookup in a [`KbDataset`] failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum DatasetError {
    /// A bare name the request used stands for several terms.
    #[error(transparent)]
    Ambiguous(#[from] AmbiguousName),
    /// The request was cancelled while a lookup scanned the snapshot.
    #[error("the request was cancelled")]
    Cancelled,
}

static NO_TERMS: LazyLock<Arc<Interner>> = LazyLock::new(Arc::default);

impl<'a> KbDataset<'a> {
    /// A dataset whose default graph is one snapshot.
    pub(crate) fn single(kb: &'a Snapshot) -> KbDataset<'a> {
        KbDataset {
            default: Some(kb),
            named: &[],
            map: TermMap::new(kb.terms(), &[]).naming_by(kb),
            cancel: None,
        }
    }

    /// The same dataset, whose lookups stop when `cancel` is set.
    pub(crate) fn with_cancel(mut self, cancel: Option<&'a Cancel>) -> KbDataset<'a> {
        self.cancel = cancel;
        self
    }

    /// A dataset with an optional default graph and named graphs (`graphs[i]` is the IRI of
    /// `named[i]`). The snapshots must share one interner (be of one world) and the graph IRIs
    /// must be distinct absolute IRIs outside the knowledge base's and the RDF namespaces.
    pub(crate) fn new(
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
        let map = TermMap::new(terms, graphs);
        Ok(KbDataset {
            default,
            named,
            map: default.map_or(map, |kb| map.naming_by(kb)),
            cancel: None,
        })
    }

    /// A CONSTRUCT whose template names terms by bare names (`:x`, see `terms`) with those
    /// names resolved, as the pattern's are (`None`: nothing to resolve). The template is
    /// built into the answer as written, not matched, so it is resolved here.
    pub(crate) fn resolve_template(
        &self,
        query: &spargebra::Query,
    ) -> Result<Option<spargebra::Query>, SparqlError> {
        use spargebra::term::{NamedNodePattern, TermPattern};
        let spargebra::Query::Construct { template, .. } = query else {
            return Ok(None);
        };
        let resolve = |n: &oxrdf::NamedNode| -> Result<Option<oxrdf::NamedNode>, SparqlError> {
            if !n.as_str().starts_with(KB_NS) {
                return Ok(None);
            }
            let internal = self.map.internalize(n.clone().into()).map_err(|e| {
                SparqlError::Evaluation(spareval::QueryEvaluationError::Dataset(Box::new(e)))
            })?;
            Ok(match self.map.externalize(&internal) {
                Term::NamedNode(r) if r != *n => Some(r),
                _ => None,
            })
        };
        let mut changed = false;
        let mut out = template.clone();
        for t in &mut out {
            for term in [&mut t.subject, &mut t.object] {
                if let TermPattern::NamedNode(n) = term
                    && let Some(r) = resolve(n)?
                {
                    *n = r;
                    changed = true;
                }
            }
            if let NamedNodePattern::NamedNode(n) = &mut t.predicate
                && let Some(r) = resolve(n)?
            {
                *n = r;
                changed = true;
            }
        }
        if !changed {
            return Ok(None);
        }
        let mut query = query.clone();
        if let spargebra::Query::Construct { template, .. } = &mut query {
            *template = out;
        }
        Ok(Some(query))
    }

    fn view(&self, kb: &'a Snapshot) -> View<'a> {
        View {
            kb,
            map: self.map,
            cancel: self.cancel,
        }
    }
}

type Quads<'a> = Box<dyn Iterator<Item = Result<InternalQuad<KbTerm>, DatasetError>> + 'a>;

/// The triples as quads of `graph`; a lookup whose scan the cancellation flag stopped ends
/// with an error.
fn quads<'a>(triples: Triples<'a>, graph: Option<KbTerm>, cancel: Option<&'a Cancel>) -> Quads<'a> {
    let stopped = std::iter::once(()).filter_map(move |()| {
        cancel
            .is_some_and(Cancel::is_cancelled)
            .then_some(Err(DatasetError::Cancelled))
    });
    Box::new(
        triples
            .map(move |[subject, predicate, object]| {
                Ok(InternalQuad {
                    subject,
                    predicate,
                    object,
                    graph_name: graph.clone(),
                })
            })
            .chain(stopped),
    )
}

impl<'a> QueryableDataset<'a> for KbDataset<'a> {
    type InternalTerm = KbTerm;
    type Error = DatasetError;

    fn internal_quads_for_pattern(
        &self,
        subject: Option<&KbTerm>,
        predicate: Option<&KbTerm>,
        object: Option<&KbTerm>,
        graph_name: Option<Option<&KbTerm>>,
    ) -> impl Iterator<Item = Result<InternalQuad<KbTerm>, DatasetError>> + use<'a> {
        let cancel = self.cancel;
        let it: Quads<'a> = match graph_name {
            Some(None) => match self.default {
                Some(kb) => quads(
                    self.view(kb).triples(subject, predicate, object),
                    None,
                    cancel,
                ),
                None => Box::new(std::iter::empty()),
            },
            Some(Some(KbTerm::Graph(i))) => match self.named.get(*i as usize) {
                Some(kb) => quads(
                    self.view(kb).triples(subject, predicate, object),
                    Some(KbTerm::Graph(*i)),
                    cancel,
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
                        cancel,
                    )
                }))
            }
        };
        it
    }

    fn internal_named_graphs(
        &self,
    ) -> impl Iterator<Item = Result<KbTerm, DatasetError>> + use<'a> {
        (0..u32_of(self.named.len(), "graphs")).map(|i| Ok(KbTerm::Graph(i)))
    }

    fn contains_internal_graph_name(&self, graph_name: &KbTerm) -> Result<bool, DatasetError> {
        Ok(matches!(graph_name, KbTerm::Graph(i) if (*i as usize) < self.named.len()))
    }

    fn internalize_term(&self, term: Term) -> Result<KbTerm, DatasetError> {
        Ok(self.map.internalize(term)?)
    }

    fn externalize_term(&self, term: KbTerm) -> Result<Term, DatasetError> {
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
            cancel: None,
        };
        let all: Vec<[KbTerm; 3]> = view.triples(None, None, None).collect();
        // 10 facts (with inverses, symmetric twin, lifted and transitive ones), 2 types
        // (asserted and inherited), 3 labels, 3 schema axioms and the 5 declarations as
        // asserted — none invented for the classes and properties only used
        assert_eq!(all.len(), 23);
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
