//! Names and terms: the naming policy, the well-known vocabulary and the interner.
//!
//! **A term is its IRI.** Whatever IRI a file or a request used is the term's identity, and
//! every answer gives it back (SPARQL, serialisations, `convert`). Blank nodes are terms too,
//! under labels unique in the world. Local names stay the friendly way in: wherever a name is
//! expected (the facts API, the console, REG requests, `:X` in SPARQL), a bare name resolves to
//! the one IRI with that local name (the text after the last `#`, `/` or `:`); two IRIs with one
//! local name make the bare name ambiguous, an error listing both. Full IRIs and CURIEs of
//! declared prefixes are accepted wherever a name is.
//!
//! **Ontologenius' dialect** writes names that are not absolute IRIs: relative to a relative
//! `xml:base` (`bedroom#room_B_table_0`), or under a prefix nobody declared
//! (`expe_ontologies:isOnTopOf`). Such a name meets by its local name, as Ontologenius does:
//! it is the one term of the world (or of the same load) with that local name when there is
//! one, else the new term `http://kbreg.org/onto#NAME` ([`kb_iri`]). A name counts as absolute
//! when it starts with a scheme kbreg knows (`http:`, `https:`, `urn:`, `file:`…), or any scheme
//! followed by `//` (see [`is_absolute`]); anything else is dialect. A load in Ontologenius'
//! dialect meets *every* name by its local name, IRIs too ([`crate::load::Dialect`]).
//! `http://kbreg.org/onto#` is also the namespace of names minted by the API, and the `:`
//! prefix of SPARQL.

pub(crate) mod interner;
mod name;

pub(crate) use interner::Epoch;
pub use interner::{Interner, NameError, NameReader, Stage, Tentative};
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
    ("space", crate::space::NS),
];

/// The SPARQL prologue declaring [`PREFIXES`].
pub fn sparql_prologue() -> String {
    PREFIXES
        .iter()
        .map(|(p, ns)| format!("PREFIX {p}: <{ns}>\n"))
        .collect()
}

/// An interned term: an IRI, a blank node or a literal. Cheap to copy and compare.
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
    /// A class, property, individual or vocabulary term, by IRI.
    Iri(Arc<str>),
    /// A blank node, by a label unique in the world.
    Blank(Arc<str>),
    /// A literal value.
    Literal(Literal),
}

impl TermData {
    /// The IRI, for an IRI term.
    pub fn iri(&self) -> Option<&str> {
        match self {
            TermData::Iri(i) => Some(i),
            _ => None,
        }
    }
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

/// How an IRI found in a file or a request is understood.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Named<'a> {
    /// A well-known vocabulary term.
    Vocab(Vocab),
    /// A term of the knowledge base, as written (an absolute IRI, a dialect name, a bare
    /// local name or a CURIE: see [`Interner::resolve`]).
    Local(&'a str),
}

/// The schemes that make a name an absolute IRI (anything else is the dialect's).
const SCHEMES: &[&str] = &[
    "http", "https", "urn", "file", "tag", "mailto", "ftp", "data", "uuid", "did", "ni", "ws",
    "wss",
];

/// True when `iri` is an absolute IRI (see the module's documentation), false for the
/// dialect's relative names and undeclared prefixes, and for bare names. An IRI is absolute
/// when its scheme is one of the well-known ones, or when an authority follows any valid
/// scheme (`package://knowrob/owl/knowrob.owl`, `ros://…`): no prefixed name is written
/// `prefix://`.
pub fn is_absolute(iri: &str) -> bool {
    iri.split_once(':').is_some_and(|(scheme, rest)| {
        SCHEMES.iter().any(|s| s.eq_ignore_ascii_case(scheme))
            || (rest.starts_with("//") && is_scheme(scheme))
    })
}

/// RFC 3986's `scheme`: a letter, then letters, digits, `+`, `-` and `.`.
fn is_scheme(text: &str) -> bool {
    let mut chars = text.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
}

/// The characters a name cannot hold in an IRI (and `%`): percent-encoded by [`kb_iri`].
fn escaped(c: char) -> bool {
    matches!(
        c,
        '\0'..=' ' | '\u{7f}' | '<' | '>' | '"' | '{' | '}' | '|' | '\\' | '^' | '`' | '%' | '#'
    )
}

/// The IRI of a name minted by kbreg: `http://kbreg.org/onto#NAME`, with the characters an
/// IRI cannot hold (and `%`) percent-encoded.
pub fn kb_iri(name: &str) -> String {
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

/// The local name of an IRI, percent-decoded under kbreg's namespace (the inverse of
/// [`kb_iri`]).
pub fn display_name(iri: &str) -> std::borrow::Cow<'_, str> {
    match iri.strip_prefix(KB_NS) {
        Some(rest) if rest.contains('%') => percent_decoded(rest).map_or(rest.into(), Into::into),
        Some(rest) => rest.into(),
        None => local_name(iri).into(),
    }
}

fn percent_decoded(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The vocabulary terms that the snapshots expose as triples of their own (the rest of the
/// vocabulary appears only in what files asserted). Each has a fixed id in every world: the
/// interner holds them first, in this order.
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
}

impl Voc {
    /// Every one, in id order.
    pub const ALL: [Voc; 5] = [
        Voc::Type,
        Voc::Label,
        Voc::SubClassOf,
        Voc::SubPropertyOf,
        Voc::InverseOf,
    ];

    /// The full IRI.
    pub fn iri(self) -> &'static str {
        match self {
            Voc::Type => "http://www.w3.org/1999/02/22-rdf-syntax-ns#type",
            Voc::Label => "http://www.w3.org/2000/01/rdf-schema#label",
            Voc::SubClassOf => "http://www.w3.org/2000/01/rdf-schema#subClassOf",
            Voc::SubPropertyOf => "http://www.w3.org/2000/01/rdf-schema#subPropertyOf",
            Voc::InverseOf => "http://www.w3.org/2002/07/owl#inverseOf",
        }
    }

    /// Its id, the same in every world.
    pub fn id(self) -> TermId {
        TermId(self as u32)
    }

    /// The vocabulary term of an id, if it is one.
    pub fn of_id(id: TermId) -> Option<Voc> {
        Voc::ALL.get(id.index()).copied()
    }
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

/// Classifies an IRI (or a name, or dialect IRI text) as vocabulary or a term of the
/// knowledge base. The dialect's spellings of OWL's roots (`expe_ontologies#Thing`) are the
/// roots.
pub fn classify(iri: &str) -> Named<'_> {
    if let Some(full) = vocab_iri(iri) {
        return Named::Vocab(vocab_term(&full));
    }
    if !is_absolute(iri)
        && matches!(
            local_name(iri),
            "topObjectProperty" | "topDataProperty" | "Thing"
        )
    {
        return Named::Vocab(Vocab::Top);
    }
    Named::Local(iri)
}

/// The full IRI of a vocabulary term written `rdf:x`, `rdfs:x`, `owl:x` or `xsd:x`, or as a
/// full IRI already.
pub fn vocab_iri(text: &str) -> Option<String> {
    for ns in [RDF, RDFS, OWL, XSD] {
        if text.starts_with(ns) {
            return Some(text.to_string());
        }
    }
    PREFIXES[2..].iter().find_map(|(prefix, ns)| {
        text.strip_prefix(prefix)
            .and_then(|r| r.strip_prefix(':'))
            .map(|name| format!("{ns}{name}"))
    })
}

/// The vocabulary term of a full RDF/RDFS/OWL/XSD IRI (each in its own namespace:
/// `rdfs:type` is not `rdf:type`).
fn vocab_term(iri: &str) -> Vocab {
    let in_ns = |ns: &str| iri.strip_prefix(ns);
    if let Some(name) = in_ns(RDF) {
        return match name {
            "type" => Vocab::Type,
            "first" => Vocab::First,
            "rest" => Vocab::Rest,
            "nil" => Vocab::Nil,
            _ => Vocab::Other,
        };
    }
    if let Some(name) = in_ns(RDFS) {
        return match name {
            "subClassOf" => Vocab::SubClassOf,
            "subPropertyOf" => Vocab::SubPropertyOf,
            "label" => Vocab::Label,
            "Class" => Vocab::Class,
            _ => Vocab::Other,
        };
    }
    if let Some(name) = in_ns(OWL) {
        return match name {
            "inverseOf" => Vocab::InverseOf,
            "propertyChainAxiom" => Vocab::PropertyChain,
            "Class" => Vocab::Class,
            "ObjectProperty" => Vocab::ObjectProperty,
            "DatatypeProperty" => Vocab::DatatypeProperty,
            "SymmetricProperty" => Vocab::SymmetricProperty,
            "TransitiveProperty" => Vocab::TransitiveProperty,
            "NamedIndividual" => Vocab::NamedIndividual,
            "Thing" | "topObjectProperty" | "topDataProperty" => Vocab::Top,
            _ => Vocab::Other,
        };
    }
    Vocab::Other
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
        assert_eq!(
            classify("living_room#box_l_0"),
            Named::Local("living_room#box_l_0")
        );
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
        let a = i.iri(&kb_iri("cup"));
        assert_eq!(i.iri(&kb_iri("cup")), a);
        assert_ne!(i.literal(Literal::string("cup")), a);
        assert_eq!(&*i.display(a), "cup");
    }

    #[test]
    fn names_round_trip_through_kb_iris() {
        for name in ["cup_1", "a b", "100%", "é/x", "a:b"] {
            let iri = kb_iri(name);
            assert!(oxrdf::NamedNode::new(&iri).is_ok(), "{iri}");
            assert_eq!(display_name(&iri), name);
        }
        assert_eq!(display_name("http://example.org/x#cup"), "cup");
    }

    #[test]
    fn absolute_iris_and_dialect_names() {
        for a in [
            "http://x/y",
            "https://a#b",
            "urn:x:y",
            "file:///tmp/a.owl#c",
            "package://knowrob/owl/knowrob.owl",
        ] {
            assert!(is_absolute(a), "{a}");
        }
        for d in [
            "bedroom#room_B_table_0",
            "expe_ontologies:isOnTopOf",
            "cup",
            "#b2",
            "expe_ontologies:isOnTopOf",
            "a b://c",
        ] {
            assert!(!is_absolute(d), "{d}");
        }
    }
}
