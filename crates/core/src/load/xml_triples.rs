//! RDF/XML read by oxrdfxml: the pre-pass's standard document ([`super::dialect`]) parsed in
//! lenient mode, and its triples as the loader's [`RawTriple`]s.
//!
//! * **Names**: IRIs as oxrdfxml gives them. A document without a base keeps its relative
//!   references as written (`table_O_1`, `#x`); under a relative base (`xml:base="bedroom"`)
//!   they resolve as RFC 3986 says (`#x` is `bedroom#x`, `table_O_1` stays itself); names
//!   under an undeclared prefix are the text `prefix:local`. None of these is an absolute IRI,
//!   so each meets a term by its local name ([`crate::vocab`]).
//! * **Probabilities**: a statement whose property element carried `onto:probability` is
//!   reified (under a blank node, unless the element had an `rdf:ID`), and the reification
//!   says `ontologenius#probability "p"^^xsd:double`.
//! * **Blank nodes**: `rdf:nodeID` labels as written; the parser's own blank nodes get the
//!   labels `1`, `2`, … in order of appearance (never an XML name, so never a `nodeID`).
//! * **Order and lines**: see [`super::xml_order`]; every triple carries the line its
//!   element starts on. A parse error names the line of the tag (or the text) the parser had
//!   just read when it failed, in the file as written.

use super::Parsed;
use super::dialect::{self, BARE_NS, PROBABILITY_ID, Prepared};
use super::raw::{ParseError, RawTerm, RawTriple};
use super::xml_order;
use oxrdf::vocab::{rdf, xsd};
use oxrdf::{BlankNode, Literal, NamedNode, NamedOrBlankNode, Term, Triple};
use oxrdfxml::RdfXmlParser;
use rustc_hash::FxHashMap;
use std::ops::Range;

/// Ontologenius' probability of a statement: the predicate kbreg keeps it under.
const PROBABILITY: &str = "ontologenius#probability";

/// Parses RDF/XML text, Protégé's or in the Ontologenius dialect (see the module doc).
pub(crate) fn parse(text: &str) -> Result<Parsed, ParseError> {
    let prepared = dialect::prepare(text)?;
    let read = read(&prepared)?;
    let order = xml_order::place(&prepared, &read);
    let mut slots: Vec<Option<Triple>> = read.triples.into_iter().map(Some).collect();
    let mut blanks = Labels::default();
    let triples = order
        .into_iter()
        .filter_map(|(i, line)| Some(blanks.raw(slots[i].take()?, line)))
        .collect();
    Ok(Parsed {
        triples,
        prefixes: prepared.prefixes,
    })
}

/// What oxrdfxml read of a prepared document.
pub(crate) struct Read {
    /// Its triples, event by event, each event's in the order the parser made them (with a
    /// lifted probability after its reification's `rdf:object`).
    pub(crate) triples: Vec<Triple>,
    /// The events that made triples.
    pub(crate) runs: Vec<Run>,
}

/// The triples oxrdfxml made on reading one event (or both events of an empty element).
pub(crate) struct Run {
    /// The offset of the prepared text the parser stood at after the event.
    pub(crate) position: usize,
    /// Where its triples are in [`Read::triples`].
    pub(crate) range: Range<usize>,
}

/// Every triple of the prepared document, by the event that made it.
fn read(prepared: &Prepared) -> Result<Read, ParseError> {
    let mut parser = RdfXmlParser::new().lenient().for_slice(&prepared.text);
    let mut read = Read {
        triples: Vec::new(),
        runs: Vec::new(),
    };
    while let Some(next) = parser.next() {
        let position = usize::try_from(parser.buffer_position()).unwrap_or(usize::MAX);
        let triple = next.map_err(|e| ParseError {
            line: prepared.line_at(position),
            message: e.to_string(),
        })?;
        if read.runs.last().is_none_or(|run| run.position != position) {
            finish_run(prepared, &mut read);
            let at = read.triples.len();
            read.runs.push(Run {
                position,
                range: at..at,
            });
        }
        read.triples.push(triple);
    }
    finish_run(prepared, &mut read);
    Ok(read)
}

/// Completes the last run, the last triples read: in the order the parser made them (it hands
/// them over last first), with its element's probability said.
fn finish_run(prepared: &Prepared, read: &mut Read) {
    let Some(run) = read.runs.last_mut() else {
        return;
    };
    run.range.end = read.triples.len();
    let tail = &mut read.triples[run.range.clone()];
    tail.reverse();
    let probability = xml_order::element_of(prepared, run.position)
        .and_then(|e| prepared.elements[e].probability.as_deref());
    if let Some(p) = probability
        && let Some((at, triple)) = say_probability(tail, p)
    {
        read.triples.insert(run.range.start + at, triple);
        run.range.end += 1;
    }
}

/// The triple that says probability `p` of the statement reified in `triples` (the first
/// `rdf:object` names the reification), and where it goes; the pre-pass's own `rdf:ID`
/// becomes a blank node.
fn say_probability(triples: &mut [Triple], p: &str) -> Option<(usize, Triple)> {
    let at = triples.iter().position(|t| t.predicate == rdf::OBJECT)?;
    let node = triples[at].subject.clone();
    let marker = matches!(&node, NamedOrBlankNode::NamedNode(n)
        if n.as_str().rsplit_once('#').is_some_and(|(_, id)| id.starts_with(PROBABILITY_ID)));
    let node = if marker {
        let blank = NamedOrBlankNode::from(BlankNode::default());
        for t in triples.iter_mut().filter(|t| t.subject == node) {
            t.subject = blank.clone();
        }
        blank
    } else {
        node
    };
    let probability = Triple::new(
        node,
        NamedNode::new_unchecked(PROBABILITY),
        Literal::new_typed_literal(p, xsd::DOUBLE),
    );
    Some((at + 1, probability))
}

/// The labels of one document's blank nodes.
#[derive(Default)]
struct Labels {
    /// The parser's blank nodes → their labels here.
    anonymous: FxHashMap<u128, String>,
}

impl Labels {
    /// A triple as a [`RawTriple`] read on `line`.
    fn raw(&mut self, t: Triple, line: u32) -> RawTriple {
        RawTriple {
            subject: match t.subject {
                NamedOrBlankNode::NamedNode(n) => RawTerm::Iri(name(n)),
                NamedOrBlankNode::BlankNode(b) => self.blank(b),
            },
            predicate: name(t.predicate),
            object: match t.object {
                Term::NamedNode(n) => RawTerm::Iri(name(n)),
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

    /// A blank node: an `rdf:nodeID` as written, else the next number.
    fn blank(&mut self, b: BlankNode) -> RawTerm {
        let Some(id) = b.as_ref().unique_id() else {
            return RawTerm::Blank(b.into_string());
        };
        let next = self.anonymous.len() + 1;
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
