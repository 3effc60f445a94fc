//! Placeholder until the tolerant RDF/XML parser lands.
use super::raw::{ParseError, RawTriple};
/// Parses RDF/XML text.
pub fn parse(_text: &str) -> Result<Vec<RawTriple>, ParseError> {
    Err(ParseError {
        line: 0,
        message: "RDF/XML not yet supported".into(),
    })
}
