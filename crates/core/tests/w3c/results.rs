//! Query results as the suite compares them: reading the expected files (`.srx`, `.srj`,
//! `.tsv`, result sets and graphs in Turtle or RDF/XML, `.csv` rows) and comparing strictly:
//! IRIs, strings and language tags term for term, blank nodes up to one consistent renaming
//! over the whole result (a bijection, found by backtracking), rows in order only when the
//! query orders them. Typed literals are compared after the canonicalisation oxigraph's store
//! applies (`"1.0"^^xsd:decimal` is `"1"^^xsd:decimal`, `"1.0E6"^^xsd:double` is
//! `"1000000"^^xsd:double`), to both sides alike, as oxigraph's own test suite does.

use kbreg_core::sparql::QueryOutcome;
use oxigraph::io::{RdfFormat, RdfParser};
use oxigraph::store::Store;
use oxrdf::graph::CanonicalizationAlgorithm;
use oxrdf::{
    BlankNode, Graph, GraphNameRef, Literal, NamedNodeRef, QuadRef, Term, TermRef, Triple,
};
use sparesults::{QueryResultsFormat, QueryResultsParser, SliceQueryResultsParserOutput};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

const RS: &str = "http://www.w3.org/2001/sw/DataAccess/tests/result-set#";
const RDF_TYPE: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#type";

/// One solution: `(variable, value)` for its bound variables, sorted by variable.
pub(crate) type Row = Vec<(String, Term)>;

/// A query's result, in the form the comparison works on.
#[derive(Debug, Clone)]
pub(crate) enum Results {
    /// `SELECT`: the variables (sorted) and the solutions.
    Solutions {
        /// Projected variables, sorted.
        variables: Vec<String>,
        /// Solutions, in the order given.
        rows: Vec<Row>,
    },
    /// `ASK`.
    Boolean(bool),
    /// `CONSTRUCT`, `DESCRIBE`, or a graph after an update.
    Graph(Graph),
}

impl Results {
    /// The variables and rows of solutions (`None` for a boolean or a graph).
    pub(crate) fn solutions(&self) -> Option<(&[String], &[Row])> {
        match self {
            Results::Solutions { variables, rows } => Some((variables, rows)),
            _ => None,
        }
    }

    /// A query outcome of kbreg's API.
    pub(crate) fn from_outcome(outcome: &QueryOutcome) -> Results {
        match outcome {
            QueryOutcome::Solutions { variables, rows } => {
                let rows = rows
                    .iter()
                    .map(|row| {
                        let mut r: Row = variables
                            .iter()
                            .zip(row)
                            .filter_map(|(v, t)| t.clone().map(|t| (v.clone(), t)))
                            .collect();
                        r.sort_by(|a, b| a.0.cmp(&b.0));
                        r
                    })
                    .collect();
                let mut variables = variables.clone();
                variables.sort();
                Results::Solutions { variables, rows }
            }
            QueryOutcome::Boolean(b) => Results::Boolean(*b),
            QueryOutcome::Graph(triples) => Results::Graph(triples.iter().collect()),
        }
    }

    /// Results in one of the SPARQL results formats.
    pub(crate) fn parse(bytes: &[u8], format: QueryResultsFormat) -> Result<Results, String> {
        let parsed = QueryResultsParser::from_format(format)
            .for_slice(bytes)
            .map_err(|e| e.to_string())?;
        match parsed {
            SliceQueryResultsParserOutput::Boolean(b) => Ok(Results::Boolean(b)),
            SliceQueryResultsParserOutput::Solutions(solutions) => {
                let variables: Vec<String> = solutions
                    .variables()
                    .iter()
                    .map(|v| v.as_str().to_string())
                    .collect();
                let mut rows = Vec::new();
                for s in solutions {
                    let s = s.map_err(|e| e.to_string())?;
                    let mut r: Row = s
                        .iter()
                        .map(|(v, t)| (v.as_str().to_string(), t.clone()))
                        .collect();
                    r.sort_by(|a, b| a.0.cmp(&b.0));
                    rows.push(r);
                }
                let mut variables = variables;
                variables.sort();
                Ok(Results::Solutions { variables, rows })
            }
        }
    }

    /// The expected results of a test, from its file (by extension); `base` is the IRI the
    /// file was published under. Returns the results and whether their order is given (an
    /// RDF result set with `rs:index` on every solution).
    pub(crate) fn read_expected(file: &Path, base: &str) -> Result<(Results, bool), String> {
        let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let ext = file.extension().and_then(|x| x.to_str()).unwrap_or("");
        let format = match ext {
            "srx" => Some(QueryResultsFormat::Xml),
            "srj" => Some(QueryResultsFormat::Json),
            "tsv" => Some(QueryResultsFormat::Tsv),
            _ => None,
        };
        if let Some(format) = format {
            return Results::parse(&bytes, format)
                .map(|r| (r, false))
                .map_err(|e| format!("{}: {e}", file.display()));
        }
        let graph = read_graph(file, base)?;
        Ok(from_result_graph(graph))
    }
}

/// An RDF file (Turtle, N-Triples or RDF/XML, by extension) as a graph, relative IRIs
/// resolved against `base`.
pub(crate) fn read_graph(file: &Path, base: &str) -> Result<Graph, String> {
    let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let format = match file.extension().and_then(|x| x.to_str()) {
        Some("rdf" | "owl" | "xml") => RdfFormat::RdfXml,
        Some("nt") => RdfFormat::NTriples,
        _ => RdfFormat::Turtle,
    };
    let parser = RdfParser::from_format(format)
        .with_base_iri(base)
        .map_err(|e| format!("{base}: {e}"))?;
    let mut graph = Graph::new();
    for quad in parser.for_slice(&bytes) {
        let quad = quad.map_err(|e| format!("{}: {e}", file.display()))?;
        graph.insert(quad.as_ref());
    }
    Ok(graph)
}

fn rs(local: &str) -> String {
    format!("{RS}{local}")
}

/// A graph that holds an `rs:ResultSet` as solutions or a boolean; any other graph as itself.
fn from_result_graph(graph: Graph) -> (Results, bool) {
    let (ty, result_set) = (rs("ResultSet"), NamedNodeRef::new_unchecked(RDF_TYPE));
    let Some(set) =
        graph.subject_for_predicate_object(result_set, NamedNodeRef::new_unchecked(&ty))
    else {
        return (Results::Graph(graph), false);
    };
    let p = |l: &str| rs(l);
    if let Some(TermRef::Literal(b)) =
        graph.object_for_subject_predicate(set, NamedNodeRef::new_unchecked(&p("boolean")))
    {
        return (Results::Boolean(b.value() == "true"), false);
    }
    let mut variables: Vec<String> = graph
        .objects_for_subject_predicate(set, NamedNodeRef::new_unchecked(&p("resultVariable")))
        .filter_map(|t| match t {
            TermRef::Literal(l) => Some(l.value().to_string()),
            _ => None,
        })
        .collect();
    variables.sort();
    let mut rows: Vec<(Option<u64>, Row)> = Vec::new();
    for solution in
        graph.objects_for_subject_predicate(set, NamedNodeRef::new_unchecked(&p("solution")))
    {
        let TermRef::BlankNode(solution) = solution else {
            continue;
        };
        let index = match graph
            .object_for_subject_predicate(solution, NamedNodeRef::new_unchecked(&p("index")))
        {
            Some(TermRef::Literal(l)) => l.value().parse().ok(),
            _ => None,
        };
        let mut row: Row = Vec::new();
        for binding in graph
            .objects_for_subject_predicate(solution, NamedNodeRef::new_unchecked(&p("binding")))
        {
            let TermRef::BlankNode(binding) = binding else {
                continue;
            };
            let var = graph
                .object_for_subject_predicate(binding, NamedNodeRef::new_unchecked(&p("variable")));
            let value = graph
                .object_for_subject_predicate(binding, NamedNodeRef::new_unchecked(&p("value")));
            if let (Some(TermRef::Literal(var)), Some(value)) = (var, value) {
                row.push((var.value().to_string(), value.into_owned()));
            }
        }
        row.sort_by(|a, b| a.0.cmp(&b.0));
        rows.push((index, row));
    }
    let ordered = !rows.is_empty() && rows.iter().all(|(i, _)| i.is_some());
    if ordered {
        rows.sort_by_key(|(i, _)| *i);
    }
    let rows = rows.into_iter().map(|(_, r)| r).collect();
    (Results::Solutions { variables, rows }, ordered)
}

/// CSV results (`text/csv`, RFC 4180) as solutions: a field `_:x` is a blank node, any other
/// non-empty field a plain literal (CSV keeps no more), an empty field unbound.
pub(crate) fn parse_csv(text: &str) -> Result<Results, String> {
    let records = csv_records(text)?;
    let mut records = records.into_iter();
    let mut variables = records.next().ok_or("no header line")?;
    let header = variables.clone();
    let mut rows = Vec::new();
    for record in records {
        if record.len() != header.len() {
            return Err(format!(
                "a row of {} fields under a header of {}",
                record.len(),
                header.len()
            ));
        }
        let mut row: Row = header
            .iter()
            .zip(record)
            .filter(|(_, f)| !f.is_empty())
            .map(|(v, f)| {
                let term = match f.strip_prefix("_:") {
                    Some(label) => Term::from(BlankNode::new_unchecked(label)),
                    None => Term::from(Literal::new_simple_literal(f)),
                };
                (v.clone(), term)
            })
            .collect();
        row.sort_by(|a, b| a.0.cmp(&b.0));
        rows.push(row);
    }
    variables.sort();
    Ok(Results::Solutions { variables, rows })
}

fn csv_records(text: &str) -> Result<Vec<Vec<String>>, String> {
    let mut records = Vec::new();
    let mut record = Vec::new();
    let mut field = String::new();
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    let mut any = false;
    while let Some(c) = chars.next() {
        any = true;
        if quoted {
            match c {
                '"' if chars.peek() == Some(&'"') => {
                    chars.next();
                    field.push('"');
                }
                '"' => quoted = false,
                c => field.push(c),
            }
            continue;
        }
        match c {
            '"' => quoted = true,
            ',' => record.push(std::mem::take(&mut field)),
            '\r' if chars.peek() == Some(&'\n') => {}
            '\n' => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
                any = false;
            }
            c => field.push(c),
        }
    }
    if quoted {
        return Err("an unterminated quoted field".into());
    }
    if any {
        record.push(field);
        records.push(record);
    }
    Ok(records)
}

/// A bijection between the blank nodes of the expected and of the actual results.
#[derive(Clone, Default)]
struct Renaming {
    forward: HashMap<String, String>,
    backward: HashMap<String, String>,
}

impl Renaming {
    /// True when `expected` and `actual` are one term under this renaming (extended if
    /// needed; unchanged when false).
    fn matches(&mut self, expected: &Term, actual: &Term) -> bool {
        match (expected, actual) {
            (Term::BlankNode(e), Term::BlankNode(a)) => {
                match (self.forward.get(e.as_str()), self.backward.get(a.as_str())) {
                    (Some(x), Some(y)) => x == a.as_str() && y == e.as_str(),
                    (None, None) => {
                        self.forward.insert(e.as_str().into(), a.as_str().into());
                        self.backward.insert(a.as_str().into(), e.as_str().into());
                        true
                    }
                    _ => false,
                }
            }
            (e, a) => e == a,
        }
    }

    fn rows(&mut self, expected: &Row, actual: &Row) -> bool {
        if expected.len() != actual.len() {
            return false;
        }
        let saved = self.clone();
        let ok = expected
            .iter()
            .zip(actual)
            .all(|((ve, te), (va, ta))| ve == va && self.matches(te, ta));
        if !ok {
            *self = saved;
        }
        ok
    }
}

fn has_blank(row: &Row) -> bool {
    row.iter().any(|(_, t)| t.is_blank_node())
}

/// Matches the unordered rows `expected[i..]` against the unused `actual` rows; at most
/// `budget` steps (a suite's results are small; a runaway search counts as no match).
fn match_unordered(
    expected: &[&Row],
    actual: &[&Row],
    used: &mut Vec<bool>,
    renaming: &mut Renaming,
    budget: &mut usize,
) -> bool {
    let Some((first, rest)) = expected.split_first() else {
        return true;
    };
    for (j, candidate) in actual.iter().enumerate() {
        if used[j] {
            continue;
        }
        if *budget == 0 {
            return false;
        }
        *budget -= 1;
        let saved = renaming.clone();
        if renaming.rows(first, candidate) {
            used[j] = true;
            if match_unordered(rest, actual, used, renaming, budget) {
                return true;
            }
            used[j] = false;
        }
        *renaming = saved;
    }
    false
}

fn rows_isomorphic(expected: &[Row], actual: &[Row], ordered: bool) -> bool {
    if expected.len() != actual.len() {
        return false;
    }
    if ordered {
        let mut renaming = Renaming::default();
        return expected
            .iter()
            .zip(actual)
            .all(|(e, a)| renaming.rows(e, a));
    }
    // rows without blank nodes must agree as multisets; the others up to one renaming
    let key = |r: &Row| format!("{r:?}");
    let mut ground_e: Vec<String> = expected.iter().filter(|r| !has_blank(r)).map(key).collect();
    let mut ground_a: Vec<String> = actual.iter().filter(|r| !has_blank(r)).map(key).collect();
    ground_e.sort();
    ground_a.sort();
    if ground_e != ground_a {
        return false;
    }
    let blank_e: Vec<&Row> = expected.iter().filter(|r| has_blank(r)).collect();
    let blank_a: Vec<&Row> = actual.iter().filter(|r| has_blank(r)).collect();
    let mut used = vec![false; blank_a.len()];
    let mut budget = 1_000_000;
    match_unordered(
        &blank_e,
        &blank_a,
        &mut used,
        &mut Renaming::default(),
        &mut budget,
    )
}

fn canonical(graph: &Graph) -> Graph {
    let mut g = graph.clone();
    g.canonicalize(CanonicalizationAlgorithm::Unstable);
    g
}

const XSD_STRING: &str = "http://www.w3.org/2001/XMLSchema#string";

/// `term` as oxigraph's store gives it back (its canonical lexical form for the XSD types it
/// knows; any other term unchanged).
fn canonical_term(term: &Term) -> Term {
    let Term::Literal(l) = term else {
        return term.clone();
    };
    if l.language().is_some() || l.datatype().as_str() == XSD_STRING {
        return term.clone();
    }
    let Ok(store) = Store::new() else {
        return term.clone();
    };
    let node = NamedNodeRef::new_unchecked("urn:w3c-harness:n");
    let quad = QuadRef::new(node, node, l.as_ref(), GraphNameRef::DefaultGraph);
    if store.insert(quad).is_err() {
        return term.clone();
    }
    store
        .quads_for_pattern(None, None, None, None)
        .next()
        .and_then(Result::ok)
        .map_or_else(|| term.clone(), |q| q.object)
}

/// The results with every typed literal in oxigraph's canonical form.
pub(crate) fn canonical_literals(results: &Results) -> Results {
    results.map_terms(|_| true, canonical_term)
}

impl Results {
    /// The results with every term (of a graph: subjects and predicates too) mapped by `map`,
    /// less the rows and triples holding a term `keep` refuses.
    pub(crate) fn map_terms(
        &self,
        keep: impl Fn(&Term) -> bool,
        map: impl Fn(&Term) -> Term,
    ) -> Results {
        match self {
            Results::Solutions { variables, rows } => Results::Solutions {
                variables: variables.clone(),
                rows: rows
                    .iter()
                    .filter(|r| r.iter().all(|(_, t)| keep(t)))
                    .map(|r| r.iter().map(|(v, t)| (v.clone(), map(t))).collect())
                    .collect(),
            },
            Results::Graph(g) => Results::Graph(
                g.iter()
                    .filter(|t| {
                        keep(&t.subject.into_owned().into())
                            && keep(&t.predicate.into_owned().into())
                            && keep(&t.object.into_owned())
                    })
                    .map(|t| {
                        // an IRI maps to an IRI, a blank node stays one
                        let subject = match map(&t.subject.into_owned().into()) {
                            Term::NamedNode(n) => n.into(),
                            Term::BlankNode(b) => b.into(),
                            _ => t.subject.into_owned(),
                        };
                        let predicate = match map(&t.predicate.into_owned().into()) {
                            Term::NamedNode(n) => n,
                            _ => t.predicate.into_owned(),
                        };
                        Triple::new(subject, predicate, map(&t.object.into_owned()))
                    })
                    .collect(),
            ),
            Results::Boolean(b) => Results::Boolean(*b),
        }
    }
}

/// True when `actual` is `expected` up to blank node renaming (in order when `ordered`).
pub(crate) fn isomorphic(expected: &Results, actual: &Results, ordered: bool) -> bool {
    if let (Some((ve, re)), Some((va, ra))) = (expected.solutions(), actual.solutions()) {
        return ve == va && rows_isomorphic(re, ra, ordered);
    }
    match (expected, actual) {
        (Results::Boolean(e), Results::Boolean(a)) => e == a,
        (Results::Graph(e), Results::Graph(a)) => {
            e.len() == a.len() && canonical(e) == canonical(a)
        }
        _ => false,
    }
}

fn show_row(row: &Row) -> String {
    let mut s = String::from("{");
    for (v, t) in row {
        let _ = write!(s, " ?{v}={t}");
    }
    s.push_str(" }");
    s
}

/// Appends the first few items only one side holds.
fn list_differences(out: &mut String, expected: Vec<String>, actual: Vec<String>) {
    const SHOWN: usize = 4;
    for (label, side, other) in [
        ("missing", &expected, &actual),
        ("extra  ", &actual, &expected),
    ] {
        for item in side.iter().filter(|k| !other.contains(k)).take(SHOWN) {
            let _ = write!(out, "\n      {label} {item}");
        }
    }
}

/// A few lines saying how `actual` differs from `expected` (for the failure report).
pub(crate) fn diff(expected: &Results, actual: &Results) -> String {
    if let (Some((ve, re)), Some((va, ra))) = (expected.solutions(), actual.solutions()) {
        let mut out = String::new();
        if ve != va {
            let _ = write!(out, "variables {ve:?} expected, {va:?} given; ");
        }
        let _ = write!(out, "{} rows expected, {} given", re.len(), ra.len());
        list_differences(
            &mut out,
            re.iter().map(show_row).collect(),
            ra.iter().map(show_row).collect(),
        );
        return out;
    }
    match (expected, actual) {
        (Results::Graph(e), Results::Graph(a)) => {
            let mut out = format!("{} triples expected, {} given", e.len(), a.len());
            list_differences(
                &mut out,
                e.iter().map(|t| t.to_string()).collect(),
                a.iter().map(|t| t.to_string()).collect(),
            );
            out
        }
        (Results::Boolean(e), Results::Boolean(a)) => format!("{e} expected, {a} given"),
        (e, a) => format!("{} expected, {} given", shape(e), shape(a)),
    }
}

fn shape(r: &Results) -> &'static str {
    match r {
        Results::Solutions { .. } => "solutions",
        Results::Boolean(_) => "a boolean",
        Results::Graph(_) => "a graph",
    }
}
