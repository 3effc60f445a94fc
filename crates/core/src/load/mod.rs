//! Reading ontology files into the write path: Turtle and N-Triples (oxttl), RDF/XML (Protégé's
//! and the Ontologenius-flavoured dialect: `dialect`'s pre-pass makes it standard RDF/XML,
//! then oxrdfxml reads it, `xml_triples`), each statement mapped by the naming policy of
//! [`crate::vocab`] to a [`Stmt`](crate::kb::Stmt), in the load's [`Dialect`] (`mode`).

mod dialect;
mod entities;
mod imports;
mod map;
mod mode;
mod names;
pub(crate) mod raw;
mod rewrite;
mod xml_grammar;
mod xml_triples;

use crate::kb::KbError;
use crate::kb::write::Edit;
use crate::vocab::{Interner, TermId};
pub use mode::Dialect;
pub use raw::{ParseError, RawTerm, RawTriple};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a load read, and what it made of it.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LoadReport {
    /// The files read, in order.
    pub files: Vec<PathBuf>,
    /// How the load met names: [`Dialect::Standard`] or [`Dialect::Ontologenius`].
    pub dialect: Dialect,
    /// Why: asked for, or the document that showed the dialect and how.
    pub dialect_reason: String,
    /// Triples kept (every triple the parsers produced that could be a statement).
    pub statements: usize,
    /// Triples left out, by predicate's local name: only those that cannot be statements (a
    /// literal subject).
    pub ignored: BTreeMap<String, usize>,
    /// Names met by their local name onto a term of another spelling (a dialect name onto an
    /// IRI; in Ontologenius' dialect, an IRI onto another), with how many times.
    pub merged: BTreeMap<String, usize>,
    /// In Ontologenius' dialect, each term's IRI → the other IRIs the load wrote it with.
    pub merged_iris: BTreeMap<String, Vec<String>>,
    /// `owl:imports` followed: the imported IRI and the local file read for it.
    pub imports_followed: Vec<(String, PathBuf)>,
    /// `owl:imports` no local file was found for (nothing is downloaded), each with the file
    /// that imports it: `IRI (imported by FILE)`.
    pub imports_missing: Vec<String>,
    /// The geometry read and the spatial facts derived, once loaded into an agent (`None`
    /// before, and for beliefs without geometry).
    pub space: Option<crate::space::SpaceReport>,
    /// What the load read otherwise than written, each in a sentence (a property declared both
    /// an annotation and a relation, a name several terms already had…).
    pub warnings: Vec<String>,
}

/// A document given as text (a request's inline document), in a load.
#[derive(Debug, Clone, Copy)]
pub struct Text<'a> {
    /// Its name in messages (`scene.ttl`).
    pub name: &'a str,
    /// Its format, as an extension: `ttl`, `nt`, `owl`…
    pub extension: &'a str,
    /// Its content.
    pub text: &'a str,
}

/// What one load reads, and how: files (or directories) and inline documents, read as one
/// batch whose names meet across all of them.
#[derive(Clone, Copy)]
pub struct Sources<'a> {
    /// Files or directories.
    pub paths: &'a [PathBuf],
    /// Documents given as text, read after the files.
    pub texts: &'a [Text<'a>],
    /// How names meet.
    pub dialect: Dialect,
    /// The files imports may be followed to (their real paths); `None`: any.
    pub allowed: Option<&'a dyn Fn(&Path) -> bool>,
    /// The terms the agent loaded into already has (`None`: a new agent); in Ontologenius'
    /// dialect a name meets them first.
    pub known: Option<&'a dyn Fn(TermId) -> bool>,
}

impl<'a> Sources<'a> {
    /// The files of `paths`, the dialect detected, imports followed anywhere.
    pub fn files(paths: &'a [PathBuf]) -> Sources<'a> {
        Sources {
            paths,
            texts: &[],
            dialect: Dialect::Auto,
            allowed: None,
            known: None,
        }
    }

    /// The same sources read in `dialect`.
    pub fn in_dialect(self, dialect: Dialect) -> Sources<'a> {
        Sources { dialect, ..self }
    }
}

/// Extensions read when a directory is given.
const EXTENSIONS: &[&str] = &["owl", "rdf", "xml", "ttl", "nt"];

/// Expands directories (their files with a known extension, sorted; not recursive). XML
/// catalogs (Protégé's `catalog-v001.xml`: where imports are, not data) are left out of a
/// directory; imports read them.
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
                        && !imports::is_catalog(p)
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

/// Reads files (or directories) into edits for one atomic batch, following their
/// `owl:imports` to local files (the importing file's directory, a Protégé catalog, the files
/// of the same load; nothing is downloaded); the dialect is detected.
pub fn read_files(terms: &Interner, paths: &[PathBuf]) -> Result<(Vec<Edit>, LoadReport), KbError> {
    read(terms, &Sources::files(paths))
}

/// [`read_files`], following imports only to files `allowed` accepts (their real paths): a
/// server confines what a client's load may read.
pub fn read_files_within(
    terms: &Interner,
    paths: &[PathBuf],
    allowed: &dyn Fn(&Path) -> bool,
) -> Result<(Vec<Edit>, LoadReport), KbError> {
    read(
        terms,
        &Sources {
            allowed: Some(allowed),
            ..Sources::files(paths)
        },
    )
}

/// Reads text in the format named by `extension` (`ttl`, `nt`: Turtle, N-Triples; `owl`,
/// `rdf`, `xml`: RDF/XML) into edits; any other format is refused, not guessed. The dialect
/// is detected.
pub fn read_text(
    terms: &Interner,
    text: &str,
    extension: &str,
    name: &str,
) -> Result<(Vec<Edit>, LoadReport), KbError> {
    let extension = extension.trim().to_ascii_lowercase();
    if !EXTENSIONS.contains(&extension.as_str()) {
        return Err(KbError::Load {
            path: name.to_string(),
            line: 0,
            message: format!(
                "unknown format `{extension}`: kbreg reads ttl, nt (Turtle, N-Triples) and owl, \
                 rdf, xml (RDF/XML)"
            ),
        });
    }
    let extension = extension.as_str();
    let texts = [Text {
        name,
        extension,
        text,
    }];
    read(
        terms,
        &Sources {
            texts: &texts,
            ..Sources::files(&[])
        },
    )
}

/// Reads every source of one load into edits for one atomic batch: the files, the imports
/// they name (see [`read_files`]), the texts; the dialect is settled (asked for, or detected:
/// one document in Ontologenius' dialect puts the whole load in it), then the names of all of
/// them meet together.
pub fn read(terms: &Interner, sources: &Sources<'_>) -> Result<(Vec<Edit>, LoadReport), KbError> {
    let anywhere = |_: &Path| true;
    let allowed = sources.allowed.unwrap_or(&anywhere);
    let mut batch = Batch::default();
    for file in expand_paths(sources.paths)? {
        batch.add(file, None)?;
    }
    while let Some((iri, from)) = batch.pending.pop_front() {
        if batch.headers.contains(&iri) {
            continue; // one of this load's files
        }
        let local = imports::candidates(&iri, &from).into_iter().find(|c| {
            c.canonicalize()
                .is_ok_and(|real| real.is_file() && allowed(&real))
        });
        match local {
            Some(file) if batch.was_read(&file) => {}
            Some(file) => {
                batch
                    .report
                    .imports_followed
                    .push((iri.clone(), file.clone()));
                batch.add(file, Some((iri, from)))?;
            }
            None => {
                let missing = format!("{iri} (imported by {})", from.display());
                if !batch.report.imports_missing.contains(&missing) {
                    batch.report.imports_missing.push(missing);
                }
            }
        }
    }
    let mut text_imports = Vec::new();
    for text in sources.texts {
        let parsed = parse_text(text.text, text.extension).map_err(|e| KbError::Load {
            path: text.name.to_string(),
            line: e.line,
            message: e.message,
        })?;
        let (imports, names) = imports::imports_and_headers(&parsed.triples);
        batch.headers.extend(names);
        text_imports.extend(imports.into_iter().map(|iri| (iri, text.name)));
        batch.parsed.push((text.name.to_string(), parsed));
    }
    // a document sent as text has no directory to find its imports in: unless the load holds
    // them, they are missing
    for (iri, name) in text_imports {
        let missing = format!("{iri} (imported by {name}; send the imported document with it)");
        if !batch.headers.contains(&iri) && !batch.report.imports_missing.contains(&missing) {
            batch.report.imports_missing.push(missing);
        }
    }
    let (dialect, reason) = match sources.dialect {
        Dialect::Auto => batch
            .parsed
            .iter()
            .find_map(|(name, p)| mode::evidence(p).map(|why| format!("{name} {why}")))
            .map_or((Dialect::Standard, String::new()), |why| {
                (Dialect::Ontologenius, format!("detected: {why}"))
            }),
        asked => (asked, "asked for".to_string()),
    };
    batch.report.dialect = dialect;
    batch.report.dialect_reason = reason;
    let mut edits = Vec::new();
    let nothing = |_: TermId| false;
    let docs: Vec<map::Document<'_>> = batch
        .parsed
        .iter()
        .map(|(name, p)| map::Document {
            triples: &p.triples,
            prefixes: &p.prefixes,
            name: name.as_str().into(),
        })
        .collect();
    map::map_documents(
        terms,
        &docs,
        dialect == Dialect::Ontologenius,
        sources.known.unwrap_or(&nothing),
        &mut edits,
        &mut batch.report,
    );
    Ok((edits, batch.report))
}

/// The files of one load as they are read, with the imports still to follow.
#[derive(Default)]
struct Batch {
    parsed: Vec<(String, Parsed)>,
    /// Real paths read.
    read: Vec<PathBuf>,
    /// The ontology IRIs the files read name themselves with.
    headers: Vec<String>,
    /// (imported IRI, importing file).
    pending: std::collections::VecDeque<(String, PathBuf)>,
    /// Each imported file, with the IRI it was imported as and the file that imported it.
    imported_by: Vec<(PathBuf, String, PathBuf)>,
    report: LoadReport,
}

impl Batch {
    fn was_read(&self, file: &Path) -> bool {
        file.canonicalize()
            .is_ok_and(|real| self.read.contains(&real))
    }

    /// Reads a file the load names, or one imported (as an IRI, by a file).
    fn add(&mut self, file: PathBuf, imported: Option<(String, PathBuf)>) -> Result<(), KbError> {
        if let Some((iri, by)) = imported {
            self.imported_by.push((file.clone(), iri, by));
        }
        let doc = parse_file(&file).map_err(|e| self.in_chain(e, &file))?;
        let (imports, names) = imports::imports_and_headers(&doc.triples);
        self.headers.extend(names);
        self.pending
            .extend(imports.into_iter().map(|i| (i, file.clone())));
        self.read
            .push(file.canonicalize().unwrap_or_else(|_| file.clone()));
        self.parsed.push((file.display().to_string(), doc));
        self.report.files.push(file);
        Ok(())
    }

    /// An error in an imported file, with the chain of imports that led to it.
    fn in_chain(&self, error: KbError, file: &Path) -> KbError {
        let KbError::Load {
            path,
            line,
            mut message,
        } = error
        else {
            return error;
        };
        let mut chain = Vec::new();
        let mut at = file;
        while let Some((_, iri, by)) = self.imported_by.iter().find(|(f, ..)| f == at) {
            chain.push(format!("imported as <{iri}> by {}", by.display()));
            if chain.len() > self.imported_by.len() {
                break; // a cycle: each file is read once, so it cannot be, but stop anyway
            }
            at = by;
        }
        if !chain.is_empty() {
            message = format!("{message} ({})", chain.join(", "));
        }
        KbError::Load {
            path,
            line,
            message,
        }
    }
}

/// The edits (all additions) of triples a SPARQL update names, mapped as a document `doc`'s.
pub(crate) fn map_update(terms: &Interner, triples: &[RawTriple], doc: &str) -> Vec<Edit> {
    let mut edits = Vec::new();
    let docs = [map::Document {
        triples,
        prefixes: &[],
        name: doc.into(),
    }];
    map::map_documents(
        terms,
        &docs,
        false,
        &|_| false,
        &mut edits,
        &mut LoadReport::default(),
    );
    edits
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
    if let Some(format) = unsupported_format(text) {
        return Err(raw::ParseError {
            line: 1,
            message: format!(
                "this is {format}, which kbreg does not read: convert it to RDF/XML or Turtle \
                 first (e.g. `robot convert --input FILE --output FILE.owl`, or Protégé's \
                 Save as)"
            ),
        });
    }
    let xml = match extension {
        "owl" | "rdf" | "xml" => true,
        "ttl" | "nt" => false,
        _ => text.trim_start().starts_with('<') && !text.trim_start().starts_with("<http"),
    };
    if xml {
        xml_triples::parse(text)
    } else {
        parse_turtle(text)
    }
}

/// The OWL syntaxes that are not RDF, recognised by how they start.
fn unsupported_format(text: &str) -> Option<&'static str> {
    let start = text
        .trim_start_matches('\u{feff}')
        .lines()
        .map(str::trim)
        .find(|l| {
            !l.is_empty()
                && !l.starts_with('#')
                && !l.starts_with("<?xml")
                && !l.starts_with("<!--")
        })?;
    if start.starts_with("Prefix(") || start.starts_with("Ontology(") {
        return Some("OWL functional syntax");
    }
    if start.starts_with("<Ontology") || (start.starts_with("<!DOCTYPE Ontology")) {
        return Some("OWL/XML");
    }
    if start.starts_with("Prefix:") || start.starts_with("Ontology:") {
        return Some("OWL Manchester syntax");
    }
    None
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
