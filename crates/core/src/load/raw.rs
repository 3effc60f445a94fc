//! Raw statements as parsers produce them, before the naming policy is applied.
//!
//! Every parser (Turtle, N-Triples, RDF/XML, Ontologenius-flavoured RDF/XML) yields
//! [`RawTriple`]s. IRIs are kept as the text the parser could resolve them to (possibly
//! relative, possibly `prefix:local` when a prefix was never declared); the vocabulary
//! module later maps each to a well-known term or to a local name.

/// A subject or object as written in a file.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum RawTerm {
    /// An IRI, or the best text a tolerant parser could make of one.
    Iri(String),
    /// A blank node, by a label unique within one parsed file.
    Blank(String),
    /// A literal: lexical form, datatype IRI text (if any), language tag (if any).
    Literal {
        /// Lexical form.
        value: String,
        /// Datatype IRI text as written (`http://www.w3.org/2001/XMLSchema#int`, `int`, `float#float`…).
        datatype: Option<String>,
        /// Language tag, lower-cased.
        lang: Option<String>,
    },
}

/// One statement with the line it starts on (1-based; 0 when unknown).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawTriple {
    /// Subject: an IRI or a blank node.
    pub subject: RawTerm,
    /// Predicate IRI text.
    pub predicate: String,
    /// Object: IRI, blank node or literal.
    pub object: RawTerm,
    /// Line of the file where the statement was read.
    pub line: u32,
}

/// A parse failure with its position.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParseError {
    /// 1-based line of the failure (0 when unknown).
    pub line: u32,
    /// What went wrong, in words.
    pub message: String,
}
