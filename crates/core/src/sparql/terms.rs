//! The internal term of the SPARQL layer and its two-way mapping to RDF terms.
//!
//! Every RDF term has exactly one internal form, so that the derived equality of [`KbTerm`]
//! is RDF term equality (what spareval requires):
//! - an IRI `http://kbreg.org/onto#NAME` whose (percent-decoded) name is interned, or a
//!   literal that is interned, is always [`KbTerm::Id`];
//! - the vocabulary IRIs the knowledge base exposes are always [`KbTerm::Vocab`];
//! - the IRI of a named graph of the dataset is always [`KbTerm::Graph`];
//! - anything else (a label literal nobody interned, an IRI the knowledge base does not know,
//!   a computed value) is [`KbTerm::Other`].
//!
//! Ids interned after the dataset was built are treated as unknown, so a term that appears in
//! the interner during a query keeps the form it had when the query started.

use crate::kb::snapshot::Label;
use crate::num::u32_of;
use crate::vocab::{Interner, KB_NS, Literal as KbLiteral, RDF, TermData, TermId, XSD};
use oxrdf::{Literal, NamedNode, Term};
use std::sync::Arc;

/// The internal form of an RDF term during query evaluation.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum KbTerm {
    /// An interned local name or literal.
    Id(TermId),
    /// A well-known vocabulary IRI.
    Vocab(Voc),
    /// The IRI of the named graph at this index of the dataset.
    Graph(u32),
    /// Any other term.
    Other(Arc<Term>),
}

/// The vocabulary IRIs that appear in the triples the knowledge base exposes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Voc {
    /// `rdf:type`
    Type,
    /// `rdfs:label`
    Label,
    /// `rdfs:subClassOf`
    SubClassOf,
    /// `rdfs:subPropertyOf`
    SubPropertyOf,
    /// `owl:inverseOf`
    InverseOf,
    /// `owl:Class`
    Class,
    /// `owl:ObjectProperty`
    ObjectProperty,
    /// `owl:DatatypeProperty`
    DatatypeProperty,
    /// `owl:SymmetricProperty`
    SymmetricProperty,
    /// `owl:TransitiveProperty`
    TransitiveProperty,
    /// `owl:NamedIndividual`
    NamedIndividual,
}

impl Voc {
    const ALL: [Voc; 11] = [
        Voc::Type,
        Voc::Label,
        Voc::SubClassOf,
        Voc::SubPropertyOf,
        Voc::InverseOf,
        Voc::Class,
        Voc::ObjectProperty,
        Voc::DatatypeProperty,
        Voc::SymmetricProperty,
        Voc::TransitiveProperty,
        Voc::NamedIndividual,
    ];

    /// The full IRI.
    pub fn iri(self) -> &'static str {
        match self {
            Voc::Type => "http://www.w3.org/1999/02/22-rdf-syntax-ns#type",
            Voc::Label => "http://www.w3.org/2000/01/rdf-schema#label",
            Voc::SubClassOf => "http://www.w3.org/2000/01/rdf-schema#subClassOf",
            Voc::SubPropertyOf => "http://www.w3.org/2000/01/rdf-schema#subPropertyOf",
            Voc::InverseOf => "http://www.w3.org/2002/07/owl#inverseOf",
            Voc::Class => "http://www.w3.org/2002/07/owl#Class",
            Voc::ObjectProperty => "http://www.w3.org/2002/07/owl#ObjectProperty",
            Voc::DatatypeProperty => "http://www.w3.org/2002/07/owl#DatatypeProperty",
            Voc::SymmetricProperty => "http://www.w3.org/2002/07/owl#SymmetricProperty",
            Voc::TransitiveProperty => "http://www.w3.org/2002/07/owl#TransitiveProperty",
            Voc::NamedIndividual => "http://www.w3.org/2002/07/owl#NamedIndividual",
        }
    }

    /// The vocabulary term of a full IRI.
    pub fn from_iri(iri: &str) -> Option<Voc> {
        Voc::ALL.into_iter().find(|v| v.iri() == iri)
    }
}

fn escaped(c: char) -> bool {
    matches!(
        c,
        '\0'..=' ' | '\u{7f}' | '<' | '>' | '"' | '{' | '}' | '|' | '\\' | '^' | '`' | '%' | '#'
    )
}

/// The IRI under which a local name is exposed: `http://kbreg.org/onto#NAME`, with the
/// characters an IRI cannot hold (and `%`) percent-encoded.
pub fn name_iri(name: &str) -> String {
    let mut iri = String::with_capacity(KB_NS.len() + name.len());
    iri.push_str(KB_NS);
    if !name.chars().any(escaped) {
        iri.push_str(name);
        return iri;
    }
    for c in name.chars() {
        if escaped(c) {
            let mut buf = [0u8; 4];
            for b in c.encode_utf8(&mut buf).bytes() {
                iri.push_str(&format!("%{b:02X}"));
            }
        } else {
            iri.push(c);
        }
    }
    iri
}

/// The local name exposed as `iri`, if `iri` is the canonical IRI of some name.
pub fn iri_name(iri: &str) -> Option<std::borrow::Cow<'_, str>> {
    let rest = iri.strip_prefix(KB_NS)?;
    if rest.is_empty() {
        return None;
    }
    if !rest.contains('%') {
        return (!rest.chars().any(escaped)).then_some(rest.into());
    }
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = rest.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let name = String::from_utf8(out).ok()?;
    (!name.contains('#') && name_iri(&name) == iri).then_some(name.into())
}

/// A knowledge-base literal as an RDF literal.
pub fn to_rdf_literal(l: &KbLiteral) -> Literal {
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
pub fn label_literal(l: &Label) -> KbLiteral {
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
pub struct TermMap<'a> {
    terms: &'a Interner,
    limit: u32,
    graphs: &'a [String],
}

impl<'a> TermMap<'a> {
    /// A mapper over an interner, with the IRIs of the named graphs (index = graph number).
    pub fn new(terms: &'a Interner, graphs: &'a [String]) -> Self {
        TermMap {
            terms,
            limit: u32_of(terms.len(), "terms"),
            graphs,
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
    pub fn label(&self, l: &Label) -> KbTerm {
        self.literal(label_literal(l))
    }

    /// The internal form of an RDF term.
    pub fn internalize(&self, term: Term) -> KbTerm {
        match &term {
            Term::NamedNode(n) => {
                let iri = n.as_str();
                if let Some(name) = iri_name(iri) {
                    if let Some(id) = self.known(&TermData::Name(name.as_ref().into())) {
                        return KbTerm::Id(id);
                    }
                } else if let Some(v) = Voc::from_iri(iri) {
                    return KbTerm::Vocab(v);
                } else if let Some(i) = self.graphs.iter().position(|g| g == iri) {
                    return KbTerm::Graph(u32_of(i, "graphs"));
                }
            }
            Term::Literal(l) => return self.literal(from_rdf_literal(l)),
            Term::BlankNode(_) => {}
        }
        KbTerm::Other(Arc::new(term))
    }

    /// The RDF term of an internal one.
    pub fn externalize(&self, term: &KbTerm) -> Term {
        match term {
            KbTerm::Id(id) => match self.terms.get(*id) {
                TermData::Name(n) => NamedNode::new_unchecked(name_iri(&n)).into(),
                TermData::Literal(l) => to_rdf_literal(&l).into(),
            },
            KbTerm::Vocab(v) => NamedNode::new_unchecked(v.iri()).into(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_through_iris() {
        for name in ["cup_1", "a b", "100%", "é/x", "a:b"] {
            let iri = name_iri(name);
            assert!(oxrdf::NamedNode::new(&iri).is_ok(), "{iri}");
            assert_eq!(iri_name(&iri).as_deref(), Some(name));
        }
        // non-canonical spellings are other IRIs, not the same name
        assert_eq!(iri_name(&format!("{KB_NS}%61")), None);
        assert_eq!(iri_name(&format!("{KB_NS}a%2")), None);
        assert_eq!(iri_name("http://example.org/x#cup"), None);
    }

    #[test]
    fn each_term_has_one_internal_form() {
        let terms = Interner::new();
        let cup = terms.name("cup");
        let five = terms.literal(KbLiteral::typed("5", &format!("{XSD}int")));
        let hello = terms.literal(KbLiteral::string("hello"));
        let graphs = vec!["http://kbreg.org/agent/robot".to_string()];
        let map = TermMap::new(&terms, &graphs);
        terms.name("late");
        for t in [
            KbTerm::Id(cup),
            KbTerm::Id(five),
            KbTerm::Id(hello),
            KbTerm::Vocab(Voc::Type),
            KbTerm::Graph(0),
        ] {
            assert_eq!(map.internalize(map.externalize(&t)), t);
        }
        // a name interned after the mapper was made stays "other"
        let late_iri: Term = NamedNode::new_unchecked(name_iri("late")).into();
        assert!(matches!(map.internalize(late_iri), KbTerm::Other(_)));
        // labels canonicalise like any literal
        let label = Label {
            lang: "".into(),
            text: "hello".into(),
        };
        assert_eq!(map.label(&label), KbTerm::Id(hello));
        let fr = Label {
            lang: "fr".into(),
            text: "tasse".into(),
        };
        let t = map.label(&fr);
        assert_eq!(map.internalize(map.externalize(&t)), t);
    }
}
