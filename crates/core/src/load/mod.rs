//! Reading ontology files into the write path: Turtle, N-Triples, RDF/XML (Protégé's and the
//! Ontologenius-flavoured dialect), each statement mapped by the naming policy of
//! [`crate::vocab`] to a [`Stmt`].

mod entities;
mod map;
pub(crate) mod raw;
pub(crate) mod rdfxml;

use crate::kb::KbError;
use crate::kb::write::Edit;
use crate::vocab::Interner;
use raw::{RawTerm, RawTriple};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a load read, and what it made of it.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LoadReport {
    /// The files read, in order.
    pub files: Vec<PathBuf>,
    /// Triples kept (every triple the parsers produced that could be a statement).
    pub statements: usize,
    /// Triples left out, by predicate's local name: only those that cannot be statements (a
    /// literal subject).
    pub ignored: BTreeMap<String, usize>,
    /// Dialect names (relative, or under an undeclared prefix) that met a term of another
    /// namespace by their local name, with how many times.
    pub merged: BTreeMap<String, usize>,
}

/// Extensions read when a directory is given.
const EXTENSIONS: &[&str] = &["owl", "rdf", "xml", "ttl", "nt"];

/// Expands directories (their files with a known extension, sorted; not recursive).
pub fn expand_paths(paths: &[PathBuf]) -> Result<Vec<PathBuf>, KbError> {
    let mut files = Vec::new();
    for path in paths {
        let err = |message: String| KbError::Load {
            path: path.display().to_string(),
            line: 0,
            message,
        };
        if path.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(path)
                .map_err(|e| err(e.to_string()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.is_file()
                        && p.extension()
                            .and_then(|x| x.to_str())
                            .is_some_and(|x| EXTENSIONS.contains(&x))
                })
                .collect();
            inside.sort();
            files.extend(inside);
        } else if path.is_file() {
            files.push(path.clone());
        } else {
            return Err(err("no such file or directory".into()));
        }
    }
    Ok(files)
}

/// Reads files (or directories) into edits for one atomic batch.
pub fn read_files(terms: &Interner, paths: &[PathBuf]) -> Result<(Vec<Edit>, LoadReport), KbError> {
    let mut report = LoadReport::default();
    let mut parsed = Vec::new();
    for file in expand_paths(paths)? {
        parsed.push((file.display().to_string(), parse_file(&file)?));
        report.files.push(file);
    }
    let mut edits = Vec::new();
    map_parsed(terms, &parsed, &mut edits, &mut report);
    Ok((edits, report))
}

/// Reads text (in the format named by `extension`: `ttl`, `nt`, `owl`…) into edits.
pub fn read_text(
    terms: &Interner,
    text: &str,
    extension: &str,
    name: &str,
) -> Result<(Vec<Edit>, LoadReport), KbError> {
    let parsed = parse_text(text, extension).map_err(|e| KbError::Load {
        path: name.to_string(),
        line: e.line,
        message: e.message,
    })?;
    let mut report = LoadReport::default();
    let mut edits = Vec::new();
    map_parsed(
        terms,
        &[(name.to_string(), parsed)],
        &mut edits,
        &mut report,
    );
    Ok((edits, report))
}

/// The edits (all additions) of triples a SPARQL update names, mapped as a document `doc`'s.
pub(crate) fn map_update(terms: &Interner, triples: &[RawTriple], doc: &str) -> Vec<Edit> {
    let mut edits = Vec::new();
    let docs = [map::Document {
        triples,
        prefixes: &[],
        name: doc.into(),
    }];
    map::map_documents(terms, &docs, &mut edits, &mut LoadReport::default());
    edits
}

fn map_parsed(
    terms: &Interner,
    parsed: &[(String, Parsed)],
    edits: &mut Vec<Edit>,
    report: &mut LoadReport,
) {
    let docs: Vec<map::Document<'_>> = parsed
        .iter()
        .map(|(name, p)| map::Document {
            triples: &p.triples,
            prefixes: &p.prefixes,
            name: name.as_str().into(),
        })
        .collect();
    map::map_documents(terms, &docs, edits, report);
}

/// What a parser read of one document.
#[derive(Debug, Default)]
pub struct Parsed {
    /// The triples, in order.
    pub triples: Vec<RawTriple>,
    /// The prefixes it declared, `(prefix, namespace)`.
    pub prefixes: Vec<(String, String)>,
}

/// Parses one file by its extension (or, failing that, by its first bytes).
pub fn parse_file(path: &Path) -> Result<Parsed, KbError> {
    let text = std::fs::read_to_string(path).map_err(|e| KbError::Load {
        path: path.display().to_string(),
        line: 0,
        message: e.to_string(),
    })?;
    parse_text(
        &text,
        path.extension().and_then(|e| e.to_str()).unwrap_or(""),
    )
    .map_err(|e| KbError::Load {
        path: path.display().to_string(),
        line: e.line,
        message: e.message,
    })
}

/// Parses text given a format hint (a file extension).
pub fn parse_text(text: &str, extension: &str) -> Result<Parsed, raw::ParseError> {
    let xml = match extension {
        "owl" | "rdf" | "xml" => true,
        "ttl" | "nt" => false,
        _ => text.trim_start().starts_with('<') && !text.trim_start().starts_with("<http"),
    };
    if xml {
        Ok(Parsed {
            prefixes: rdfxml::namespace_declarations(text),
            triples: rdfxml::parse(text)?,
        })
    } else {
        parse_turtle(text)
    }
}

/// The base of relative IRIs in Turtle (`<#x>` is `http://kbreg.org/onto#x`, a kbreg name).
const TURTLE_BASE: &str = "http://kbreg.org/onto";

fn parse_turtle(text: &str) -> Result<Parsed, raw::ParseError> {
    let mut parser = oxttl::TurtleParser::new()
        .with_base_iri(TURTLE_BASE)
        .map_err(|e| raw::ParseError {
            line: 0,
            message: e.to_string(),
        })?
        .low_level();
    let mut out = Vec::new();
    // Fed line by line, so that each statement carries the line on which it ended.
    let lines = text.split_inclusive('\n');
    let mut line = 0u32;
    for chunk in lines {
        line += 1;
        parser.extend_from_slice(chunk.as_bytes());
        drain_turtle(&mut parser, line, &mut out)?;
    }
    parser.end();
    drain_turtle(&mut parser, line, &mut out)?;
    let prefixes = parser
        .prefixes()
        .map(|(p, ns)| (p.to_string(), ns.to_string()))
        .collect();
    Ok(Parsed {
        triples: out,
        prefixes,
    })
}

fn drain_turtle(
    parser: &mut oxttl::turtle::LowLevelTurtleParser,
    line: u32,
    out: &mut Vec<RawTriple>,
) -> Result<(), raw::ParseError> {
    while let Some(t) = parser.parse_next() {
        let t = t.map_err(|e| raw::ParseError {
            line: u32::try_from(e.location().start.line + 1).unwrap_or(u32::MAX),
            message: e.message().to_string(),
        })?;
        out.push(RawTriple {
            subject: match t.subject {
                oxrdf::NamedOrBlankNode::NamedNode(n) => RawTerm::Iri(n.into_string()),
                oxrdf::NamedOrBlankNode::BlankNode(b) => RawTerm::Blank(b.into_string()),
            },
            predicate: t.predicate.into_string(),
            object: match t.object {
                oxrdf::Term::NamedNode(n) => RawTerm::Iri(n.into_string()),
                oxrdf::Term::BlankNode(b) => RawTerm::Blank(b.into_string()),
                oxrdf::Term::Literal(l) => {
                    let (value, datatype, lang) = l.destruct();
                    RawTerm::Literal {
                        value,
                        datatype: datatype.map(|d| d.into_string()),
                        lang,
                    }
                }
            },
            line,
        });
    }
    Ok(())
}
