//! Names and terms: the local-name policy, the well-known vocabulary and the interner.
//!
//! kbreg follows Ontologenius: every class, property and individual is identified by its
//! *local name* (the text after the last `#`, `/` or `:` of whatever IRI a file used). The same
//! local name under two namespaces is one term. Each local name `X` is exposed to SPARQL as the
//! IRI `http://kbreg.org/onto#X` (prefix `:` and `onto:`). The RDF, RDFS, OWL and XSD vocabularies
//! keep their own IRIs and are not interned as terms.

mod interner;
mod name;

pub use interner::{Interner, NameReader, Stage, Tentative};
pub use name::Name;
use std::fmt;
use std::sync::Arc;

/// Namespace under which every local name is exposed as an IRI.
pub const KB_NS: &str = "http://kbreg.org/onto#";
/// The RDF namespace.
pub const RDF: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
/// The RDFS namespace.
pub const RDFS: &str = "http://www.w3.org/2000/01/rdf-schema#";
/// The OWL namespace.
pub const OWL: &str = "http://www.w3.org/2002/07/owl#";
/// The XSD namespace.
pub const XSD: &str = "http://www.w3.org/2001/XMLSchema#";

/// Prefixes known to queries without declaration.
pub const PREFIXES: &[(&str, &str)] = &[
    ("", KB_NS),
    ("onto", KB_NS),
    ("rdf", RDF),
    ("rdfs", RDFS),
    ("owl", OWL),
    ("xsd", XSD),
];

/// The SPARQL prologue declaring [`PREFIXES`].
pub fn sparql_prologue() -> String {
    PREFIXES
        .iter()
        .map(|(p, ns)| format!("PREFIX {p}: <{ns}>\n"))
        .collect()
}

/// An interned term: a local name or a literal. Cheap to copy and compare.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TermId(pub u32);

impl TermId {
    /// The id as an index.
    #[inline]
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The id at a position of the interner's table (a world holds fewer than 2^32 terms).
    #[inline]
    pub fn from_index(i: usize) -> TermId {
        TermId(crate::num::u32_of(i, "terms"))
    }
}

/// What a [`TermId`] stands for.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum TermData {
    /// A class, property or individual, by local name.
    Name(Arc<str>),
    /// A literal value.
    Literal(Literal),
}

/// A literal: lexical form and either a datatype or a language.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Literal {
    /// Lexical form.
    pub value: Arc<str>,
    /// Datatype IRI (full), `xsd:string` when plain.
    pub datatype: Arc<str>,
    /// Language tag for `rdf:langString` literals.
    pub lang: Option<Arc<str>>,
}

impl Literal {
    /// A plain string literal.
    pub fn string(value: &str) -> Self {
        Literal {
            value: value.into(),
            datatype: format!("{XSD}string").into(),
            lang: None,
        }
    }

    /// A literal of a datatype given by full IRI.
    pub fn typed(value: &str, datatype: &str) -> Self {
        Literal {
            value: value.into(),
            datatype: datatype.into(),
            lang: None,
        }
    }

    /// The datatype's local name (`int`, `string`…).
    pub fn datatype_name(&self) -> &str {
        local_name(&self.datatype)
    }
}

impl fmt::Display for Literal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.value)
    }
}

/// The well-known vocabulary kbreg understands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Vocab {
    /// `rdf:type`
    Type,
    /// `rdfs:subClassOf`
    SubClassOf,
    /// `rdfs:subPropertyOf`
    SubPropertyOf,
    /// `owl:inverseOf`
    InverseOf,
    /// `rdfs:label`
    Label,
    /// `owl:propertyChainAxiom`
    PropertyChain,
    /// `owl:Class` / `rdfs:Class`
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
    /// `owl:Thing`, `owl:topObjectProperty` and the like: implicit roots, ignored.
    Top,
    /// `rdf:first`
    First,
    /// `rdf:rest`
    Rest,
    /// `rdf:nil`
    Nil,
    /// Any other RDF/RDFS/OWL/XSD term: understood as vocabulary, not as a local name.
    Other,
}

/// How an IRI found in a file is understood.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Named<'a> {
    /// A well-known vocabulary term.
    Vocab(Vocab),
    /// A term of the knowledge base, by local name.
    Local(&'a str),
}

/// The local name of an IRI: the text after the last `#`, else after the last `/`, else after
/// the last `:` (the Ontologenius reading of `prefix:name` with an undeclared prefix).
pub fn local_name(iri: &str) -> &str {
    if let Some(i) = iri.rfind('#') {
        return &iri[i + 1..];
    }
    if let Some(i) = iri.rfind('/') {
        return &iri[i + 1..];
    }
    if let Some(i) = iri.rfind(':') {
        return &iri[i + 1..];
    }
    iri
}

/// Classifies an IRI (or Ontologenius IRI text) as vocabulary or local name.
pub fn classify(iri: &str) -> Named<'_> {
    for ns in [RDF, RDFS, OWL, XSD] {
        if let Some(name) = iri.strip_prefix(ns) {
            return Named::Vocab(vocab_term(name));
        }
    }
    for (prefix, _) in &PREFIXES[2..] {
        if let Some(name) = iri.strip_prefix(prefix).and_then(|r| r.strip_prefix(':')) {
            return Named::Vocab(vocab_term(name));
        }
    }
    let name = local_name(iri);
    if matches!(name, "topObjectProperty" | "topDataProperty" | "Thing") {
        return Named::Vocab(Vocab::Top);
    }
    Named::Local(name)
}

fn vocab_term(name: &str) -> Vocab {
    match name {
        "type" => Vocab::Type,
        "subClassOf" => Vocab::SubClassOf,
        "subPropertyOf" => Vocab::SubPropertyOf,
        "inverseOf" => Vocab::InverseOf,
        "label" => Vocab::Label,
        "propertyChainAxiom" => Vocab::PropertyChain,
        "Class" => Vocab::Class,
        "ObjectProperty" => Vocab::ObjectProperty,
        "DatatypeProperty" => Vocab::DatatypeProperty,
        "SymmetricProperty" => Vocab::SymmetricProperty,
        "TransitiveProperty" => Vocab::TransitiveProperty,
        "NamedIndividual" => Vocab::NamedIndividual,
        "Thing" | "topObjectProperty" | "topDataProperty" => Vocab::Top,
        "first" => Vocab::First,
        "rest" => Vocab::Rest,
        "nil" => Vocab::Nil,
        _ => Vocab::Other,
    }
}

/// Maps an Ontologenius datatype text (`int`, `float#float`, `rdf#int`, `real`, full XSD IRIs)
/// to a full XSD datatype IRI.
pub fn normalize_datatype(datatype: &str) -> String {
    let name = local_name(datatype);
    let name = if name.is_empty() {
        // `int#` style: the part before '#'
        datatype.trim_end_matches('#')
    } else {
        name
    };
    if datatype.starts_with(RDF) {
        return datatype.to_string();
    }
    let xsd = match name {
        "real" => "double",
        "" => "string",
        other => other,
    };
    format!("{XSD}{xsd}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_names_follow_ontologenius() {
        assert_eq!(local_name("expe_ontologies#Cup"), "Cup");
        assert_eq!(local_name("expe_ontologies:isOnTopOf"), "isOnTopOf");
        assert_eq!(local_name("http://example.org/a/b"), "b");
        assert_eq!(local_name("bedroom#room_B_table_0"), "room_B_table_0");
    }

    #[test]
    fn vocabulary_is_recognised_under_iri_and_prefix() {
        assert_eq!(
            classify("http://www.w3.org/1999/02/22-rdf-syntax-ns#type"),
            Named::Vocab(Vocab::Type)
        );
        assert_eq!(classify("rdfs:subClassOf"), Named::Vocab(Vocab::SubClassOf));
        assert_eq!(
            classify("expe_ontologies#topDataProperty"),
            Named::Vocab(Vocab::Top)
        );
        assert_eq!(classify("living_room#box_l_0"), Named::Local("box_l_0"));
    }

    #[test]
    fn datatypes_are_normalised() {
        assert_eq!(normalize_datatype("float#float"), format!("{XSD}float"));
        assert_eq!(normalize_datatype("rdf#int"), format!("{XSD}int"));
        assert_eq!(
            normalize_datatype(&format!("{OWL}real")),
            format!("{XSD}double")
        );
        assert_eq!(
            normalize_datatype(&format!("{XSD}string")),
            format!("{XSD}string")
        );
    }

    #[test]
    fn interning_is_idempotent() {
        let i = Interner::new();
        let a = i.name("cup");
        assert_eq!(i.name("cup"), a);
        assert_ne!(i.literal(Literal::string("cup")), a);
        assert_eq!(&*i.display(a), "cup");
    }
}
