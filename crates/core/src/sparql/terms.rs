//! The internal term of the SPARQL layer and its two-way mapping to RDF terms.
//!
//! Every RDF term has exactly one internal form, so that the derived equality of [`KbTerm`]
//! is RDF term equality (what spareval requires):
//! - an interned IRI, blank node or literal is always [`KbTerm::Id`] (the vocabulary the
//!   snapshots expose, `rdf:type` and the like, has fixed ids: [`crate::vocab::Voc`]);
//! - the IRI of a named graph of the dataset is always [`KbTerm::Graph`];
//! - anything else (a label literal nobody interned, an IRI the knowledge base does not know,
//!   a computed value) is [`KbTerm::Other`].
//!
//! A bare name in a query, `:X` (`http://kbreg.org/onto#X`), that is no term's IRI stands for
//! the one term whose local name is `X` (the friendly way in to ontologies with IRIs of their
//! own); when several terms have that local name it is an error listing them.
//!
//! Ids interned after the dataset was built are treated as unknown, so a term that appears in
//! the interner during a query keeps the form it had when the query started.

use crate::kb::snapshot::Label;
use crate::num::u32_of;
use crate::vocab::{Interner, KB_NS, Literal as KbLiteral, NameError, RDF, TermData, TermId, XSD};
use oxrdf::{BlankNode, Literal, NamedNode, Term};
use std::sync::Arc;

/// The internal form of an RDF term during query evaluation.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) enum KbTerm {
    /// An interned IRI, blank node or literal.
    Id(TermId),
    /// The IRI of the named graph at this index of the dataset.
    Graph(u32),
    /// Any other term.
    Other(Arc<Term>),
}

/// A bare name of a query that is the local name of several terms.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "`:{name}` is ambiguous: it is the local name of {}; write the full IRI",
    iris.iter().map(|i| format!("<{i}>")).collect::<Vec<_>>().join(" and ")
)]
pub struct AmbiguousName {
    /// The local name.
    pub name: String,
    /// The IRIs it may stand for.
    pub iris: Vec<String>,
}

/// A knowledge-base literal as an RDF literal.
pub(crate) fn to_rdf_literal(l: &KbLiteral) -> Literal {
    match &l.lang {
        Some(lang) => Literal::new_language_tagged_literal_unchecked(&*l.value, &**lang),
        None if l.datatype.strip_prefix(XSD) == Some("string") => {
            Literal::new_simple_literal(&*l.value)
        }
        None => Literal::new_typed_literal(&*l.value, NamedNode::new_unchecked(&*l.datatype)),
    }
}

/// An RDF literal as a knowledge-base literal (language tags as given).
pub fn from_rdf_literal(l: &Literal) -> KbLiteral {
    match l.language() {
        Some(lang) => KbLiteral {
            value: l.value().into(),
            datatype: format!("{RDF}langString").into(),
            lang: Some(lang.into()),
        },
        None => KbLiteral::typed(l.value(), l.datatype().as_str()),
    }
}

/// A label as a knowledge-base literal (a plain string when it has no language).
pub(crate) fn label_literal(l: &Label) -> KbLiteral {
    if l.lang.is_empty() {
        KbLiteral::string(&l.text)
    } else {
        KbLiteral {
            value: l.text.clone(),
            datatype: format!("{RDF}langString").into(),
            lang: Some(l.lang.clone()),
        }
    }
}

/// Maps terms both ways against a world's interner, as it was when the mapper was made.
#[derive(Clone, Copy)]
pub(crate) struct TermMap<'a> {
    terms: &'a Interner,
    limit: u32,
    graphs: &'a [String],
    /// The beliefs whose terms a bare name means first (the query's agent), if any.
    names: Option<&'a crate::kb::snapshot::Snapshot>,
}

impl<'a> TermMap<'a> {
    /// A mapper over an interner, with the IRIs of the named graphs (index = graph number).
    pub(crate) fn new(terms: &'a Interner, graphs: &'a [String]) -> Self {
        TermMap {
            terms,
            limit: u32_of(terms.len(), "terms"),
            graphs,
            names: None,
        }
    }

    /// The same mapper, a bare name `:X` meaning the term `kb` has with that local name (so
    /// that another agent's `:isUnder` is not this one's), as [`crate::Snapshot::find`].
    pub(crate) fn naming_by(self, kb: &'a crate::kb::snapshot::Snapshot) -> Self {
        TermMap {
            names: Some(kb),
            ..self
        }
    }

    fn known(&self, data: &TermData) -> Option<TermId> {
        self.terms.find(data).filter(|id| id.0 < self.limit)
    }

    /// The internal form of a literal known by its knowledge-base form.
    fn literal(&self, lit: KbLiteral) -> KbTerm {
        match self.known(&TermData::Literal(lit.clone())) {
            Some(id) => KbTerm::Id(id),
            None => KbTerm::Other(Arc::new(to_rdf_literal(&lit).into())),
        }
    }

    /// The internal form of a label's literal.
    pub(crate) fn label(&self, l: &Label) -> KbTerm {
        self.literal(label_literal(l))
    }

    /// The internal form of an RDF term; a bare name `:X` that is not a term's IRI stands for
    /// the one term whose local name is `X`.
    pub(crate) fn internalize(&self, term: Term) -> Result<KbTerm, AmbiguousName> {
        match &term {
            Term::NamedNode(n) => {
                let iri = n.as_str();
                let exact = self.known(&TermData::Iri(iri.into()));
                let bare = iri.starts_with(KB_NS);
                if bare && let Some(kb) = self.names {
                    match kb.bare_name(iri) {
                        Ok(Some(id)) if id.0 < self.limit => return Ok(KbTerm::Id(id)),
                        Err(NameError::Ambiguous(iris)) => {
                            return Err(AmbiguousName {
                                name: crate::vocab::display_name(iri).into_owned(),
                                iris,
                            });
                        }
                        _ => {}
                    }
                }
                if let Some(id) = exact {
                    return Ok(KbTerm::Id(id));
                }
                if let Some(i) = self.graphs.iter().position(|g| g == iri) {
                    return Ok(KbTerm::Graph(u32_of(i, "graphs")));
                }
                if bare {
                    let name = crate::vocab::display_name(iri);
                    match self.terms.resolve(&name) {
                        Ok(id) if id.0 < self.limit => return Ok(KbTerm::Id(id)),
                        Err(NameError::Ambiguous(iris)) => {
                            return Err(AmbiguousName {
                                name: name.into_owned(),
                                iris,
                            });
                        }
                        _ => {}
                    }
                }
            }
            Term::Literal(l) => return Ok(self.literal(from_rdf_literal(l))),
            Term::BlankNode(b) => {
                if let Some(id) = self.known(&TermData::Blank(b.as_str().into())) {
                    return Ok(KbTerm::Id(id));
                }
            }
        }
        Ok(KbTerm::Other(Arc::new(term)))
    }

    /// The RDF term of an internal one.
    pub(crate) fn externalize(&self, term: &KbTerm) -> Term {
        match term {
            KbTerm::Id(id) => term_of(&self.terms.get(*id)),
            KbTerm::Graph(i) => NamedNode::new_unchecked(
                self.graphs
                    .get(*i as usize)
                    .map(String::as_str)
                    .unwrap_or(""),
            )
            .into(),
            KbTerm::Other(t) => (**t).clone(),
        }
    }
}

/// The RDF term of an interned one.
pub fn term_of(data: &TermData) -> Term {
    match data {
        TermData::Iri(i) => NamedNode::new_unchecked(&**i).into(),
        TermData::Blank(b) => BlankNode::new_unchecked(&**b).into(),
        TermData::Literal(l) => to_rdf_literal(l).into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vocab::{Voc, kb_iri};

    #[test]
    fn each_term_has_one_internal_form() {
        let terms = Interner::new();
        let cup = terms.iri(&kb_iri("cup"));
        let mug = terms.iri("http://example.org/kitchen#Mug");
        let blank = terms.blank("b1");
        let five = terms.literal(KbLiteral::typed("5", &format!("{XSD}int")));
        let hello = terms.literal(KbLiteral::string("hello"));
        let graphs = vec!["http://kbreg.org/agent/robot".to_string()];
        let map = TermMap::new(&terms, &graphs);
        terms.iri(&kb_iri("late"));
        for t in [
            KbTerm::Id(cup),
            KbTerm::Id(mug),
            KbTerm::Id(blank),
            KbTerm::Id(five),
            KbTerm::Id(hello),
            KbTerm::Id(Voc::Type.id()),
            KbTerm::Graph(0),
        ] {
            assert_eq!(map.internalize(map.externalize(&t)), Ok(t));
        }
        // `:Mug` is the one term whose local name is Mug
        let bare: Term = NamedNode::new_unchecked(kb_iri("Mug")).into();
        assert_eq!(map.internalize(bare), Ok(KbTerm::Id(mug)));
        // a name interned after the mapper was made stays "other"
        let late_iri: Term = NamedNode::new_unchecked(kb_iri("late")).into();
        assert!(matches!(map.internalize(late_iri), Ok(KbTerm::Other(_))));
        // labels canonicalise like any literal
        let label = Label {
            lang: "".into(),
            text: "hello".into(),
        };
        assert_eq!(map.label(&label), KbTerm::Id(hello));
    }

    #[test]
    fn a_bare_name_of_two_iris_is_an_error() {
        let terms = Interner::new();
        terms.iri("http://a.example/x#Collection");
        terms.iri("http://b.example/y#Collection");
        let map = TermMap::new(&terms, &[]);
        let bare: Term = NamedNode::new_unchecked(kb_iri("Collection")).into();
        let e = map.internalize(bare).unwrap_err();
        assert_eq!(e.iris.len(), 2);
        assert!(e.to_string().contains("a.example"), "{e}");
    }
}
