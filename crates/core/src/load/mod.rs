//! Reading ontology files into the write path: Turtle, N-Triples, RDF/XML (Protégé's and the
//! Ontologenius-flavoured dialect), each statement mapped by the naming policy of
//! [`crate::vocab`] to a [`Stmt`].

mod entities;
pub(crate) mod raw;
pub(crate) mod rdfxml;

use crate::kb::KbError;
use crate::kb::change::ontologenius_literal;
use crate::kb::schema::PropertyKind;
use crate::kb::snapshot::Label;
use crate::kb::write::{Edit, Origin, Stmt};
use crate::vocab::{Interner, Literal, Named, TermId, Vocab, classify, normalize_datatype};
use raw::{RawTerm, RawTriple};
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What a load read.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LoadReport {
    /// The files read, in order.
    pub files: Vec<PathBuf>,
    /// Statements understood.
    pub statements: usize,
    /// Statements ignored (vocabulary kbreg does not reason with), by predicate.
    pub ignored: BTreeMap<String, usize>,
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
    let mut edits = Vec::new();
    for file in expand_paths(paths)? {
        let raw = parse_file(&file)?;
        let name: Arc<str> = file.display().to_string().into();
        map_triples(terms, &raw, &name, &mut edits, &mut report);
        report.files.push(file);
    }
    Ok((edits, report))
}

/// Reads text (in the format named by `extension`: `ttl`, `nt`, `owl`…) into edits.
pub fn read_text(
    terms: &Interner,
    text: &str,
    extension: &str,
    name: &str,
) -> Result<(Vec<Edit>, LoadReport), KbError> {
    let raw = parse_text(text, extension).map_err(|e| KbError::Load {
        path: name.to_string(),
        line: e.line,
        message: e.message,
    })?;
    let mut report = LoadReport::default();
    let mut edits = Vec::new();
    map_triples(terms, &raw, &name.into(), &mut edits, &mut report);
    Ok((edits, report))
}

/// Parses one file by its extension (or, failing that, by its first bytes).
pub fn parse_file(path: &Path) -> Result<Vec<RawTriple>, KbError> {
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
pub fn parse_text(text: &str, extension: &str) -> Result<Vec<RawTriple>, raw::ParseError> {
    let xml = match extension {
        "owl" | "rdf" | "xml" => true,
        "ttl" | "nt" => false,
        _ => text.trim_start().starts_with('<') && !text.trim_start().starts_with("<http"),
    };
    if xml {
        rdfxml::parse(text)
    } else {
        parse_turtle(text)
    }
}

fn parse_turtle(text: &str) -> Result<Vec<RawTriple>, raw::ParseError> {
    let mut parser = oxttl::TurtleParser::new()
        .with_base_iri("http://kbreg.org/onto")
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
    Ok(out)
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

/// A subject or object after the naming policy.
enum Mapped {
    Term(TermId),
    Vocab(Vocab),
    Blank,
}

fn map_term(terms: &Interner, t: &RawTerm) -> Mapped {
    match t {
        RawTerm::Iri(iri) => {
            if let Some(lit) = ontologenius_literal(iri) {
                return Mapped::Term(terms.literal(lit));
            }
            match classify(iri) {
                Named::Local(n) if !n.is_empty() => Mapped::Term(terms.name(n)),
                Named::Local(_) => Mapped::Blank,
                Named::Vocab(v) => Mapped::Vocab(v),
            }
        }
        RawTerm::Blank(_) => Mapped::Blank,
        RawTerm::Literal {
            value,
            datatype,
            lang,
        } => Mapped::Term(terms.literal(literal(value, datatype.as_deref(), lang.as_deref()))),
    }
}

fn literal(value: &str, datatype: Option<&str>, lang: Option<&str>) -> Literal {
    match (lang, datatype) {
        (Some(lang), _) => Literal {
            value: value.into(),
            datatype: format!("{}langString", crate::vocab::RDF).into(),
            lang: Some(lang.to_lowercase().into()),
        },
        (None, Some(dt)) => Literal::typed(value, &normalize_datatype(dt)),
        (None, None) => Literal::string(value),
    }
}

fn map_triples(
    terms: &Interner,
    triples: &[RawTriple],
    file: &Arc<str>,
    edits: &mut Vec<Edit>,
    report: &mut LoadReport,
) {
    // rdf:first / rdf:rest cells, for property chains.
    let mut first: FxHashMap<&str, &RawTerm> = FxHashMap::default();
    let mut rest: FxHashMap<&str, &RawTerm> = FxHashMap::default();
    for t in triples {
        if let RawTerm::Blank(b) = &t.subject {
            match classify(&t.predicate) {
                Named::Vocab(Vocab::First) => {
                    first.insert(b, &t.object);
                }
                Named::Vocab(Vocab::Rest) => {
                    rest.insert(b, &t.object);
                }
                _ => {}
            }
        }
    }
    let list = |head: &RawTerm| -> Option<Vec<TermId>> {
        let mut items = Vec::new();
        let mut cur = head;
        for _ in 0..64 {
            match cur {
                RawTerm::Blank(b) => {
                    match map_term(terms, first.get(b.as_str())?) {
                        Mapped::Term(id) => items.push(id),
                        _ => return None,
                    }
                    cur = rest.get(b.as_str())?;
                }
                RawTerm::Iri(i) if classify(i) == Named::Vocab(Vocab::Nil) => return Some(items),
                _ => return None,
            }
        }
        None
    };
    for t in triples {
        let origin = Origin::File(file.clone(), t.line);
        let pred = classify(&t.predicate);
        let stmt = match (map_term(terms, &t.subject), &pred) {
            (Mapped::Term(s), Named::Vocab(Vocab::PropertyChain)) => {
                list(&t.object).map(|c| Stmt::Chain(s, c))
            }
            (Mapped::Term(s), _) => map_statement(terms, s, &pred, &t.object),
            _ => None,
        };
        match stmt {
            Some(stmt) => {
                report.statements += 1;
                edits.push(Edit {
                    add: true,
                    stmt,
                    origin,
                });
            }
            None => {
                let key = match pred {
                    Named::Local(p) => p.to_string(),
                    Named::Vocab(_) => crate::vocab::local_name(&t.predicate).to_string(),
                };
                *report.ignored.entry(key).or_default() += 1;
            }
        }
    }
}

fn map_statement(terms: &Interner, s: TermId, pred: &Named<'_>, object: &RawTerm) -> Option<Stmt> {
    let o = map_term(terms, object);
    match (pred, o) {
        (Named::Local(p), Mapped::Term(o)) => Some(Stmt::Relation(s, terms.name(p), o)),
        (Named::Vocab(Vocab::Type), Mapped::Term(c)) => Some(Stmt::Type(s, c)),
        (Named::Vocab(Vocab::Type), Mapped::Vocab(v)) => match v {
            Vocab::Class => Some(Stmt::Class(s)),
            Vocab::ObjectProperty => Some(Stmt::Property(s, PropertyKind::Object)),
            Vocab::DatatypeProperty => Some(Stmt::Property(s, PropertyKind::Data)),
            Vocab::SymmetricProperty => Some(Stmt::Symmetric(s)),
            Vocab::TransitiveProperty => Some(Stmt::Transitive(s)),
            Vocab::NamedIndividual => Some(Stmt::Individual(s)),
            _ => None,
        },
        (Named::Vocab(Vocab::SubClassOf), Mapped::Term(c)) => Some(Stmt::SubClass(s, c)),
        (Named::Vocab(Vocab::SubClassOf), Mapped::Vocab(Vocab::Top)) => Some(Stmt::Class(s)),
        (Named::Vocab(Vocab::SubPropertyOf), Mapped::Term(q)) => Some(Stmt::SubProperty(s, q)),
        (Named::Vocab(Vocab::InverseOf), Mapped::Term(q)) => Some(Stmt::Inverse(s, q)),
        (Named::Vocab(Vocab::Label), Mapped::Term(_)) => match object {
            RawTerm::Literal { value, lang, .. } => Some(Stmt::Label(
                s,
                Label {
                    lang: lang
                        .as_deref()
                        .map(str::to_lowercase)
                        .unwrap_or_default()
                        .into(),
                    text: value.as_str().into(),
                },
            )),
            _ => None,
        },
        _ => None,
    }
}
