//! RDF/XML read by oxrdfxml: the pre-pass's standard document ([`super::dialect`]) parsed in
//! lenient mode, and its triples as the loader's [`RawTriple`]s, in the order the parser
//! gives them.
//!
//! * **Names**: IRIs as oxrdfxml gives them. A document without a base keeps its relative
//!   references as written (`table_O_1`, `#x`); under a relative base (`xml:base="bedroom"`)
//!   they resolve as RFC 3986 says (`#x` is `bedroom#x`, `table_O_1` stays itself); names
//!   under an undeclared prefix are the text `prefix:local`. None of these is an absolute IRI,
//!   so each meets a term by its local name ([`crate::vocab`]).
//! * **Probabilities**: a statement whose property element carried `onto:probability` is
//!   reified (under a blank node, unless the element had an `rdf:ID`), and right after the
//!   reification's `rdf:object` comes `ontologenius#probability "p"^^xsd:double`.
//! * **Blank nodes**: `rdf:nodeID` labels as written; the parser's own blank nodes get the
//!   labels `1`, `2`, … in order of appearance (never an XML name, so never a `nodeID`).
//! * **Lines**: a triple carries the line of the tag (or the text) the parser had just read
//!   when it made the triple, in the file as written (a start or end tag: the line its element
//!   starts on); so does a parse error.

use super::Parsed;
use super::dialect::{self, BARE_NS, PROBABILITY_ID, Prepared};
use super::raw::{ParseError, RawTerm, RawTriple};
use oxrdf::vocab::{rdf, xsd};
use oxrdf::{BlankNode, NamedNode, NamedOrBlankNode, Term, Triple};
use oxrdfxml::RdfXmlParser;
use rustc_hash::FxHashMap;

/// Ontologenius' probability of a statement: the predicate kbreg keeps it under.
const PROBABILITY: &str = "ontologenius#probability";

/// Parses RDF/XML text, Protégé's or in the Ontologenius dialect (see the module doc).
pub(crate) fn parse(text: &str) -> Result<Parsed, ParseError> {
    let prepared = dialect::prepare(text)?;
    let mut parser = RdfXmlParser::new().lenient().for_slice(&prepared.text);
    let mut terms = Terms {
        lifted: !prepared.probabilities.is_empty(),
        ..Terms::default()
    };
    let mut triples = Vec::new();
    while let Some(next) = parser.next() {
        let position = usize::try_from(parser.buffer_position()).unwrap_or(usize::MAX);
        let line = prepared.line_at(position);
        let triple = next.map_err(|e| ParseError {
            line,
            message: e.to_string(),
        })?;
        let probability = probability_of(&prepared, &triple).cloned();
        let raw = terms.raw(triple, line);
        let said = probability.map(|p| RawTriple {
            subject: raw.subject.clone(),
            predicate: PROBABILITY.to_owned(),
            object: RawTerm::Literal {
                value: p,
                datatype: Some(xsd::DOUBLE.as_str().to_owned()),
                lang: None,
            },
            line,
        });
        triples.push(raw);
        triples.extend(said);
    }
    Ok(Parsed {
        triples,
        prefixes: prepared.prefixes,
    })
}

/// The probability lifted off the property element whose statement `triple` reifies, if it
/// is that reification's `rdf:object` (its subject's `rdf:ID` is among the lifted ones).
fn probability_of<'p>(prepared: &'p Prepared, triple: &Triple) -> Option<&'p String> {
    if triple.predicate != rdf::OBJECT || prepared.probabilities.is_empty() {
        return None;
    }
    let NamedOrBlankNode::NamedNode(node) = &triple.subject else {
        return None;
    };
    let (_, id) = node.as_str().rsplit_once('#')?;
    prepared.probabilities.get(id)
}

/// The labels of one document's blank nodes.
#[derive(Default)]
struct Terms {
    /// The parser's blank nodes → their labels here.
    anonymous: FxHashMap<u128, String>,
    /// The reifications the pre-pass named ([`PROBABILITY_ID`]) → their blank labels.
    made: FxHashMap<String, String>,
    /// The pre-pass lifted a probability: names may be its reifications.
    lifted: bool,
}

impl Terms {
    /// A triple as a [`RawTriple`] read on `line`.
    fn raw(&mut self, t: Triple, line: u32) -> RawTriple {
        RawTriple {
            subject: match t.subject {
                NamedOrBlankNode::NamedNode(n) => self.named(n),
                NamedOrBlankNode::BlankNode(b) => self.blank(b),
            },
            predicate: name(t.predicate),
            object: match t.object {
                Term::NamedNode(n) => self.named(n),
                Term::BlankNode(b) => self.blank(b),
                Term::Literal(l) => {
                    let (value, datatype, lang) = l.destruct();
                    RawTerm::Literal {
                        value,
                        datatype: datatype.map(NamedNode::into_string),
                        // `xml:lang=""` says no language (oxrdfxml keeps it as an empty tag)
                        lang: lang.filter(|l| !l.is_empty()),
                    }
                }
                #[allow(unreachable_patterns)] // RDF 1.2 triple terms, behind a feature
                _ => RawTerm::Literal {
                    value: String::new(),
                    datatype: None,
                    lang: None,
                },
            },
            line,
        }
    }

    /// A named node; a reification the pre-pass named is a blank node of its own.
    fn named(&mut self, n: NamedNode) -> RawTerm {
        let made = self.lifted
            && n.as_str()
                .rsplit_once('#')
                .is_some_and(|(_, id)| id.starts_with(PROBABILITY_ID));
        if !made {
            return RawTerm::Iri(name(n));
        }
        let next = self.anonymous.len() + self.made.len() + 1;
        let label = self
            .made
            .entry(n.into_string())
            .or_insert_with(|| next.to_string());
        RawTerm::Blank(label.clone())
    }

    /// A blank node: an `rdf:nodeID` as written, else the next number.
    fn blank(&mut self, b: BlankNode) -> RawTerm {
        let Some(id) = b.as_ref().unique_id() else {
            return RawTerm::Blank(b.into_string());
        };
        let next = self.anonymous.len() + self.made.len() + 1;
        let label = self.anonymous.entry(id).or_insert_with(|| next.to_string());
        RawTerm::Blank(label.clone())
    }
}

/// An IRI's text, a bare name without the pre-pass's namespace.
fn name(n: NamedNode) -> String {
    let iri = n.into_string();
    match iri.strip_prefix(BARE_NS) {
        Some(bare) => bare.to_owned(),
        None => iri,
    }
}
