//! kbreg's RDF/XML reading (the dialect pre-pass, then oxrdfxml in lenient mode) against a
//! plain oxrdfxml reading, statement by statement, on every RDF/XML file the repository holds
//! and, with `$KBREG_CORPORA`, on the real ontologies (SOMA/DUL, KnowRob, Ontologenius).
//!
//! Two readings of a file agree when they give the same multiset of statements, blank nodes
//! compared by the shape of their statements (each label replaced by `_`). On a standard file
//! they must agree. An Ontologenius-dialect file is not RDF/XML as it stands: the plain reading
//! is given the file with its undeclared prefixes declared as themselves and its
//! `onto:probability` attributes taken out (this test's own small rewrite, independent of the
//! pre-pass), and kbreg must give exactly those statements plus, for each probability taken
//! out, the reification that says it (`rdf:Statement`, its subject, predicate and object, and
//! `ontologenius#probability`), never a fact about the object. Names that are not absolute
//! IRIs (kbreg keeps them as the file wrote them, to meet other names by local name) are
//! resolved as a standard reader would before comparing.

use kbreg_core::load::{RawTerm, RawTriple, parse_file};
use oxigraph::io::{RdfFormat, RdfParser};
use oxigraph::model::{NamedOrBlankNode, Term};
use std::collections::{BTreeMap, BTreeSet};
use std::io::Write as _;
use std::path::{Path, PathBuf};

type Statement = (String, String, String);

fn rdfxml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rdfxml_files(&p, out);
        } else if p
            .extension()
            .is_some_and(|x| x == "owl" || x == "rdf" || x == "xml")
            && !p.ends_with("catalog-v001.xml")
        {
            out.push(p);
        }
    }
}

fn literal(value: &str, datatype: Option<&str>, lang: Option<&str>) -> String {
    match (lang, datatype) {
        (Some(l), _) => format!("{value:?}@{}", l.to_ascii_lowercase()),
        (None, Some(d)) if d != "http://www.w3.org/2001/XMLSchema#string" => {
            format!("{value:?}^^<{d}>")
        }
        _ => format!("{value:?}"),
    }
}

/// `iri` resolved against `base` (a `file:` IRI) when it is relative: kbreg keeps a name that
/// is not an absolute IRI as written (the dialect rule), oxrdfxml resolves most. Only the two
/// shapes the corpora use: `#local` and `document#local`.
fn resolved(iri: &str, base: &str) -> String {
    let absolute = iri
        .split_once(':')
        .is_some_and(|(scheme, _)| !scheme.is_empty() && !scheme.contains(['/', '#']));
    if absolute {
        iri.to_string()
    } else if iri.starts_with('#') {
        format!("{base}{iri}")
    } else {
        let dir = base.rsplit_once('/').map_or(base, |(d, _)| d);
        format!("{dir}/{iri}")
    }
}

fn kbreg_term(t: &RawTerm, base: &str) -> String {
    match t {
        RawTerm::Iri(i) => format!("<{}>", resolved(i, base)),
        RawTerm::Blank(_) => "_".into(),
        RawTerm::Literal {
            value,
            datatype,
            lang,
        } => literal(value, datatype.as_deref(), lang.as_deref()),
    }
}

/// A statement of kbreg's, its names resolved against the document (both readings are:
/// where the document's own base is relative, oxrdfxml keeps some names relative too).
fn kbreg_statement(t: &RawTriple, base: &str) -> Statement {
    (
        kbreg_term(&t.subject, base),
        format!("<{}>", resolved(&t.predicate, base)),
        kbreg_term(&t.object, base),
    )
}

fn base_of(path: &Path) -> String {
    format!("file://{}", path.canonicalize().unwrap().display())
}

fn reference_term(t: &Term, base: &str) -> String {
    match t {
        Term::NamedNode(n) => format!("<{}>", resolved(n.as_str(), base)),
        Term::BlankNode(_) => "_".into(),
        Term::Literal(l) => literal(
            l.value(),
            Some(l.datatype().as_str()).filter(|_| l.language().is_none()),
            l.language(),
        ),
        #[allow(unreachable_patterns)] // RDF 1.2 triple terms, behind a feature
        _ => "?".into(),
    }
}

/// oxrdfxml's statements of `text` (the file at `path`, or its standard form), or why it
/// cannot read it.
fn reference(path: &Path, text: &str) -> Result<Vec<Statement>, String> {
    let base = base_of(path);
    let parser = RdfParser::from_format(RdfFormat::RdfXml)
        .with_base_iri(base.clone())
        .map_err(|e| e.to_string())?
        .lenient();
    let mut out = Vec::new();
    for quad in parser.for_slice(text) {
        let quad = quad.map_err(|e| e.to_string())?;
        let subject = match &quad.subject {
            NamedOrBlankNode::NamedNode(n) => format!("<{}>", resolved(n.as_str(), &base)),
            _ => "_".into(),
        };
        out.push((
            subject,
            format!("<{}>", resolved(quad.predicate.as_str(), &base)),
            reference_term(&quad.object, &base),
        ));
    }
    Ok(out)
}

fn counts(statements: Vec<Statement>) -> BTreeMap<Statement, usize> {
    let mut m = BTreeMap::new();
    for s in statements {
        *m.entry(s).or_insert(0) += 1;
    }
    m
}

/// How two readings of one file compare.
struct Comparison {
    kbreg: usize,
    reference: usize,
    /// Statements only kbreg gives (with multiplicity), then only oxrdfxml.
    only_kbreg: Vec<Statement>,
    only_reference: Vec<Statement>,
    /// The probabilities the standard form took out.
    probabilities: usize,
}

fn compare(path: &Path) -> Result<Comparison, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let (standard, probabilities) = standard_form(&text);
    let (ours, theirs) = match (parse_file(path), reference(path, &standard)) {
        (Ok(ours), Ok(theirs)) => (ours, theirs),
        // malformed XML (an entity no DOCTYPE declares): refused by both, with its line
        (Err(a), Err(b)) => return Err(format!("neither reads it: kbreg: {a}; oxrdfxml: {b}")),
        (Err(a), Ok(_)) => return Err(format!("kbreg: {a}")),
        (Ok(_), Err(b)) => return Err(format!("oxrdfxml: {b}")),
    };
    let (kbreg, reference) = (ours.triples.len(), theirs.len());
    let base = base_of(path);
    let ours = counts(
        ours.triples
            .iter()
            .map(|t| kbreg_statement(t, &base))
            .collect(),
    );
    let theirs = counts(theirs);
    let difference = |a: &BTreeMap<Statement, usize>, b: &BTreeMap<Statement, usize>| {
        a.iter()
            .flat_map(|(s, n)| {
                std::iter::repeat_n(s.clone(), n.saturating_sub(*b.get(s).unwrap_or(&0)))
            })
            .collect::<Vec<_>>()
    };
    Ok(Comparison {
        kbreg,
        reference,
        only_kbreg: difference(&ours, &theirs),
        only_reference: difference(&theirs, &ours),
        probabilities,
    })
}

/// Whether the statements only kbreg gives are the reifications of `n` probabilities, and
/// nothing else.
fn only_probability_reifications(only_kbreg: &[Statement], n: usize) -> bool {
    const RDF: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
    let with = |predicate: &str| {
        only_kbreg
            .iter()
            .filter(|(s, p, _)| s == "_" && p == &format!("<{predicate}>"))
            .count()
    };
    let probability = only_kbreg
        .iter()
        .filter(|(s, p, o)| {
            s == "_"
                && p.ends_with("ontologenius#probability>")
                && o.ends_with("^^<http://www.w3.org/2001/XMLSchema#double>")
        })
        .count();
    only_kbreg.len() == 5 * n
        && probability == n
        && ["type", "subject", "predicate", "object"]
            .iter()
            .all(|local| with(&format!("{RDF}{local}")) == n)
}

/// The file as standard RDF/XML, by a rewrite of this test's own: every prefix used in a name
/// and declared nowhere in the file is declared on the root element as itself (`rdf` as the
/// RDF namespace), and every `onto:probability="…"` attribute is taken out (how many were).
fn standard_form(text: &str) -> (String, usize) {
    let declared: BTreeSet<&str> = text
        .split("xmlns:")
        .skip(1)
        .filter_map(|rest| rest.split_once('=').map(|(p, _)| p.trim()))
        .collect();
    let mut used = BTreeSet::new();
    for tag in text.split('<').skip(1) {
        let tag = tag.split('>').next().unwrap_or("");
        if tag.starts_with(['!', '?', '/']) {
            continue;
        }
        for word in tag.split([' ', '\n', '\t', '/']) {
            let name = word.split('=').next().unwrap_or("");
            if let Some((prefix, _)) = name.split_once(':')
                && !prefix.is_empty()
                && !prefix.contains(['"', '\''])
                && !["xmlns", "xml"].contains(&prefix)
                && !declared.contains(prefix)
            {
                used.insert(prefix.to_owned());
            }
        }
    }
    let mut probabilities = 0;
    let mut standard = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(" onto:probability=\"") {
        standard.push_str(&rest[..at]);
        let after = &rest[at + " onto:probability=\"".len()..];
        rest = after.split_once('"').map_or("", |(_, tail)| tail);
        probabilities += 1;
    }
    standard.push_str(rest);
    let declarations: String = used
        .iter()
        .map(|p| {
            let ns = if p == "rdf" {
                "http://www.w3.org/1999/02/22-rdf-syntax-ns#".to_owned()
            } else {
                format!("{p}:")
            };
            format!(" xmlns:{p}=\"{ns}\"")
        })
        .collect();
    if let Some(root) = standard.find("<rdf:RDF") {
        standard.insert_str(root + "<rdf:RDF".len(), &declarations);
    }
    (standard, probabilities)
}

/// A file in the Ontologenius dialect: it uses `onto:` attributes or undeclared prefixes.
fn dialect(path: &Path) -> bool {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    standard_form(&text).0 != text
}

fn say(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// Compares every file; returns the files that differ other than as the dialect says (or
/// that kbreg alone refuses, but for a file whose XML is cut short).
fn compare_all(root: &Path, files: &[PathBuf]) -> Vec<String> {
    let (mut equal, mut as_dialect, mut unreadable, mut wrong) = (0, 0, 0, Vec::new());
    for f in files {
        let name = f.strip_prefix(root).unwrap_or(f).display().to_string();
        match compare(f) {
            Err(e) => {
                unreadable += 1;
                say(&format!("  {name}: not compared ({e})"));
                if e.starts_with("kbreg:") && !e.contains("never closed") {
                    wrong.push(name);
                }
            }
            Ok(c) if c.only_kbreg.is_empty() && c.only_reference.is_empty() => {
                if dialect(f) {
                    as_dialect += 1;
                } else {
                    equal += 1;
                }
            }
            Ok(c)
                if c.only_reference.is_empty()
                    && only_probability_reifications(&c.only_kbreg, c.probabilities) =>
            {
                as_dialect += 1;
                say(&format!(
                    "  {name}: {} onto:probability read as reifications",
                    c.probabilities
                ));
            }
            Ok(c) => {
                say(&format!(
                    "  {name}: kbreg {} statements, oxrdfxml {}; only kbreg {:?}; only oxrdfxml {:?}",
                    c.kbreg,
                    c.reference,
                    c.only_kbreg.iter().take(3).collect::<Vec<_>>(),
                    c.only_reference.iter().take(3).collect::<Vec<_>>(),
                ));
                wrong.push(name);
            }
        }
    }
    say(&format!(
        "rdfxml reference, {}: {} files, {equal} standard with the same statements, \
         {as_dialect} in the dialect read as the dialect says, {} differing, {unreadable} not \
         compared",
        root.display(),
        files.len(),
        wrong.len()
    ));
    wrong
}

#[test]
fn the_repository_files_read_as_plain_oxrdfxml_reads_them() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut files = Vec::new();
    rdfxml_files(&root.join("corpora"), &mut files);
    rdfxml_files(&root.join("ontologies"), &mut files);
    assert!(files.len() >= 20, "found {} files", files.len());
    let differing = compare_all(root, &files);
    assert!(
        differing.is_empty(),
        "files read differently: {differing:?}"
    );
}

#[test]
#[ignore = "needs the corpus collection (KBREG_CORPORA)"]
fn the_real_ontologies_read_as_plain_oxrdfxml_reads_them() {
    let Some(root) = std::env::var_os("KBREG_CORPORA") else {
        panic!(
            "set KBREG_CORPORA to the corpus collection's corpora/ folder (see corpora/README.md; \
             .ci/run does)"
        );
    };
    let root = PathBuf::from(root).join("real_ontologies");
    let mut files = Vec::new();
    rdfxml_files(&root, &mut files);
    assert!(files.len() >= 30, "found {} files", files.len());
    let differing = compare_all(&root, &files);
    assert!(
        differing.is_empty(),
        "files read differently: {differing:?}"
    );
}
