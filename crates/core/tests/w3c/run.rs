//! Running one test of the suite on an engine: its category, its verdict, and for a failure
//! the likely cause (a diagnosis for the report only: the verdict is always strict).

use crate::engine::{Engine, dataset_graphs, is_ordered};
use crate::manifest::{Case, Kind, Suite};
use crate::results::{Results, canonical_literals, diff, isomorphic, parse_csv, read_graph};
use kbreg_core::sparql::{ResultFormat, write_results};
use oxrdf::{Graph, Literal, NamedNode, Term};
use sparesults::QueryResultsFormat;

/// The groups the summary counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Category {
    /// `mf:QueryEvaluationTest` outside the result-format folders.
    QueryEvaluation,
    /// `mf:UpdateEvaluationTest`.
    UpdateEvaluation,
    /// Positive and negative query syntax tests.
    QuerySyntax,
    /// Positive and negative update syntax tests.
    UpdateSyntax,
    /// `csv-tsv-res/` and `json-res/`: results written with `write_results`.
    ResultFormats,
    /// Protocol, graph store protocol and service description tests (HTTP exchanges).
    Protocol,
}

impl Category {
    /// The category of a test.
    pub(crate) fn of(case: &Case) -> Category {
        let results_folder = matches!(case.folder.as_str(), "csv-tsv-res" | "json-res");
        match case.kind {
            Kind::QueryEvaluation if results_folder => Category::ResultFormats,
            Kind::CsvResultFormat => Category::ResultFormats,
            Kind::QueryEvaluation => Category::QueryEvaluation,
            Kind::UpdateEvaluation => Category::UpdateEvaluation,
            Kind::PositiveQuerySyntax | Kind::NegativeQuerySyntax => Category::QuerySyntax,
            Kind::PositiveUpdateSyntax | Kind::NegativeUpdateSyntax => Category::UpdateSyntax,
            Kind::Other => Category::Protocol,
        }
    }

    /// Its name in the summary.
    pub(crate) fn label(self) -> &'static str {
        match self {
            Category::QueryEvaluation => "query evaluation",
            Category::UpdateEvaluation => "update evaluation",
            Category::QuerySyntax => "query syntax",
            Category::UpdateSyntax => "update syntax",
            Category::ResultFormats => "result formats",
            Category::Protocol => "protocol",
        }
    }
}

/// Why a test failed: a short cause shared by similar failures, and the particulars.
#[derive(Debug, Clone)]
pub(crate) struct Failure {
    /// The cause, grouped in the summary.
    pub cause: String,
    /// What exactly differed, or the error's text.
    pub detail: String,
}

impl Failure {
    fn new(cause: impl Into<String>, detail: impl Into<String>) -> Failure {
        Failure {
            cause: cause.into(),
            detail: detail.into(),
        }
    }

    /// An engine's error: the cause is its text up to the first particular (a quoted name,
    /// a position, a file).
    fn error(message: String) -> Failure {
        Failure::new(error_family(&message), message)
    }
}

/// An error message less its particulars: quoted names and IRIs become `…`, numbers `N`,
/// and it stops at its first line and 100 characters, so that like errors group together.
fn particulars_out(message: &str) -> String {
    let mut out = String::new();
    let mut closing: Option<char> = None;
    for c in message.chars().take_while(|c| *c != '\n') {
        match closing {
            Some(end) if c == end => closing = None,
            Some(_) => {}
            None => match c {
                '`' | '"' => {
                    closing = Some(c);
                    out.push('…');
                }
                '<' => {
                    closing = Some('>');
                    out.push('…');
                }
                c if c.is_ascii_digit() => {
                    if !out.ends_with('N') {
                        out.push('N');
                    }
                }
                c => out.push(c),
            },
        }
    }
    out.chars().take(100).collect()
}

fn error_family(message: &str) -> String {
    format!("error: {}", particulars_out(message))
}

fn read_text(file: Option<&std::path::Path>, what: &str) -> Result<String, Failure> {
    let file = file.ok_or_else(|| Failure::new("harness", format!("the test names no {what}")))?;
    std::fs::read_to_string(file)
        .map_err(|e| Failure::new("harness", format!("{}: {e}", file.display())))
}

fn harness(e: String) -> Failure {
    Failure::new("harness: expected result unreadable", e)
}

/// Runs one (not skipped) test.
pub(crate) fn run(engine: &dyn Engine, suite: &Suite, case: &Case) -> Result<(), Failure> {
    match (Category::of(case), case.kind) {
        (Category::QueryEvaluation, _) => query_evaluation(engine, suite, case),
        (Category::ResultFormats, _) => result_format(engine, suite, case),
        (Category::UpdateEvaluation, _) => update_evaluation(engine, suite, case),
        (Category::QuerySyntax | Category::UpdateSyntax, kind) => {
            let file = case.action.as_deref().unwrap_or(suite_root());
            let text = read_text(case.action.as_deref(), "query or update")?;
            let base = suite.published(file);
            let parsed = if Category::of(case) == Category::QuerySyntax {
                engine.parses_query(&text, &base)
            } else {
                engine.parses_update(&text, &base)
            };
            syntax(
                parsed,
                matches!(kind, Kind::PositiveQuerySyntax | Kind::PositiveUpdateSyntax),
            )
        }
        _ => Err(Failure::new(
            "not run: no runner for this kind of test",
            case.iri.clone(),
        )),
    }
}

fn suite_root() -> &'static std::path::Path {
    std::path::Path::new("")
}

fn syntax(parsed: Result<(), String>, positive: bool) -> Result<(), Failure> {
    match (parsed, positive) {
        (Ok(()), true) | (Err(_), false) => Ok(()),
        (Err(e), true) => Err(Failure::new(
            format!("valid text rejected: {}", particulars_out(&e)),
            e,
        )),
        (Ok(()), false) => Err(Failure::new("invalid text accepted", "")),
    }
}

fn expected_of(suite: &Suite, case: &Case) -> Result<(Results, bool), Failure> {
    let file = case
        .result
        .as_deref()
        .ok_or_else(|| Failure::new("harness", "the test names no result"))?;
    Results::read_expected(file, &suite.published(file)).map_err(harness)
}

fn query_evaluation(engine: &dyn Engine, suite: &Suite, case: &Case) -> Result<(), Failure> {
    let text = read_text(case.query.as_deref(), "query")?;
    let (expected, ordered_by_index) = expected_of(suite, case)?;
    let ordered = ordered_by_index || is_ordered(&text, case.query_iri.as_deref());
    let named = dataset_graphs(suite, case, &text);
    let outcome = engine.query(case, &named, &text).map_err(Failure::error)?;
    compare(&expected, &Results::from_outcome(&outcome), ordered)
        .map_err(|f| with_load_diagnosis(f, engine, suite, case))
}

fn update_evaluation(engine: &dyn Engine, suite: &Suite, case: &Case) -> Result<(), Failure> {
    if !case.graph_data.is_empty() || !case.result_graph_data.is_empty() {
        return Err(Failure::new(
            "harness: an update test with named graphs (the harness loads only the default graph)",
            "list it in skip.txt with the reason",
        ));
    }
    let text = read_text(case.request.as_deref(), "update request")?;
    let expected = match &case.result {
        Some(file) => read_graph(file, &suite.published(file)).map_err(harness)?,
        None => Graph::new(),
    };
    let actual = engine.update(case, &text).map_err(Failure::error)?;
    compare(&Results::Graph(expected), &Results::Graph(actual), false)
        .map_err(|f| with_load_diagnosis(f, engine, suite, case))
}

/// Result-format tests: the query's outcome written with kbreg's `write_results` in the
/// expected file's format, read back (CSV: as plain strings, all CSV keeps) and compared.
fn result_format(engine: &dyn Engine, suite: &Suite, case: &Case) -> Result<(), Failure> {
    let text = read_text(case.query.as_deref(), "query")?;
    let file = case
        .result
        .as_deref()
        .ok_or_else(|| Failure::new("harness", "the test names no result"))?;
    let ext = file.extension().and_then(|x| x.to_str()).unwrap_or("");
    let (format, parse_format) = match ext {
        "csv" => (ResultFormat::Csv, None),
        "tsv" => (ResultFormat::Tsv, Some(QueryResultsFormat::Tsv)),
        "srj" => (ResultFormat::Json, Some(QueryResultsFormat::Json)),
        "srx" => (ResultFormat::Xml, Some(QueryResultsFormat::Xml)),
        other => return Err(Failure::new("harness", format!("result format `{other}`"))),
    };
    let expected = match parse_format {
        None => std::fs::read_to_string(file)
            .map_err(|e| e.to_string())
            .and_then(|t| parse_csv(&t))
            .map_err(harness)?,
        Some(_) => {
            Results::read_expected(file, &suite.published(file))
                .map_err(harness)?
                .0
        }
    };
    let named = dataset_graphs(suite, case, &text);
    let outcome = engine.query(case, &named, &text).map_err(Failure::error)?;
    let mut written = Vec::new();
    write_results(&outcome, format, &mut written)
        .map_err(|e| Failure::new("write_results failed", e.to_string()))?;
    let actual = match parse_format {
        None => std::str::from_utf8(&written)
            .map_err(|e| e.to_string())
            .and_then(parse_csv),
        Some(f) => Results::parse(&written, f),
    }
    .map_err(|e| Failure::new("written results unreadable", e))?;
    compare(
        &expected,
        &actual,
        is_ordered(&text, case.query_iri.as_deref()),
    )
}

fn compare(expected: &Results, actual: &Results, ordered: bool) -> Result<(), Failure> {
    let (expected, actual) = (canonical_literals(expected), canonical_literals(actual));
    if isomorphic(&expected, &actual, ordered) {
        return Ok(());
    }
    Err(Failure::new(
        diagnose(&expected, &actual, ordered),
        diff(&expected, &actual),
    ))
}

/// Typing triples kbreg adds to what the data asserted.
const INVENTED: [&str; 4] = [
    "http://www.w3.org/2002/07/owl#NamedIndividual",
    "http://www.w3.org/2002/07/owl#Class",
    "http://www.w3.org/2002/07/owl#ObjectProperty",
    "http://www.w3.org/2002/07/owl#DatatypeProperty",
];

fn local_name(iri: &str) -> &str {
    iri.rsplit(['#', '/']).next().unwrap_or(iri)
}

/// A term with its IRI reduced to the local name (and datatypes kept), to see whether two
/// results differ only by namespace.
fn by_local_name(term: &Term) -> Term {
    match term {
        Term::NamedNode(n) => {
            NamedNode::new_unchecked(format!("local:{}", local_name(n.as_str()))).into()
        }
        Term::Literal(l) => match l.language() {
            Some(_) => l.clone().into(),
            None => Literal::new_typed_literal(l.value(), l.datatype().into_owned()).into(),
        },
        other => other.clone(),
    }
}

/// True for an invented type, by its IRI or (in a result seen by local name) its local name.
fn invented(term: &Term) -> bool {
    let Term::NamedNode(n) = term else {
        return false;
    };
    INVENTED
        .iter()
        .any(|i| *i == n.as_str() || n.as_str().strip_prefix("local:") == Some(local_name(i)))
}

/// `results` seen by local name, less (when `drop_invented`) the rows and triples that bind
/// an invented type `expected` does not hold.
fn loosened(results: &Results, expected: &Results, drop_invented: bool) -> Results {
    let expected_terms: Vec<Term> = match expected {
        Results::Solutions { rows, .. } => rows.iter().flatten().map(|(_, t)| t.clone()).collect(),
        Results::Graph(g) => g.iter().map(|t| t.object.into_owned()).collect(),
        Results::Boolean(_) => Vec::new(),
    };
    results.map_terms(
        |t| !(drop_invented && invented(t) && !expected_terms.contains(t)),
        by_local_name,
    )
}

fn has_blank_nodes(results: &Results) -> bool {
    match results {
        Results::Solutions { rows, .. } => rows.iter().flatten().any(|(_, t)| t.is_blank_node()),
        Results::Graph(g) => g
            .iter()
            .any(|t| t.subject.is_blank_node() || t.object.is_blank_node()),
        Results::Boolean(_) => false,
    }
}

/// How the engine's default graph departs from the test's data files (by local name: the
/// namespace is diagnosed apart), or `None` when it holds them exactly (or cannot tell).
fn load_departures(engine: &dyn Engine, suite: &Suite, case: &Case) -> Option<String> {
    let loaded = engine.loaded(case)?;
    let mut written = Graph::new();
    for file in &case.data {
        for t in read_graph(file, &suite.published(file)).ok()?.iter() {
            written.insert(t);
        }
    }
    let renamed = renamed_into(&loaded, &written, KBREG_NS);
    let written = Results::Graph(written);
    let (w, l) = (
        loosened(&written, &written, false),
        loosened(&Results::Graph(loaded), &written, false),
    );
    let (Results::Graph(w), Results::Graph(l)) = (&w, &l) else {
        return None;
    };
    let kept_by_name = isomorphic(
        &Results::Graph(w.clone()),
        &Results::Graph(l.clone()),
        false,
    );
    if kept_by_name && !renamed {
        return None;
    }
    let typing = l
        .iter()
        .filter(|t| !w.contains(*t))
        .filter(|t| invented(&t.object.into_owned()))
        .count();
    let blank = |t: &oxrdf::TripleRef<'_>| t.subject.is_blank_node() || t.object.is_blank_node();
    let missing: Vec<_> = w.iter().filter(|t| !l.contains(*t)).collect();
    let missing_blank = missing.iter().filter(|t| blank(t)).count();
    let added = l.iter().filter(|t| !w.contains(*t)).count() - typing;
    let mut parts = Vec::new();
    if renamed {
        parts.push("IRIs renamed into kbreg's namespace");
    }
    if typing > 0 {
        parts.push("invented typing");
    }
    if missing_blank > 0 {
        parts.push("blank nodes dropped");
    }
    if missing.len() > missing_blank {
        parts.push("triples changed or dropped");
    }
    if added > 0 && missing.len() == missing_blank {
        parts.push("triples added");
    }
    Some(parts.join(", "))
}

/// kbreg's namespace for the names it reads.
const KBREG_NS: &str = "http://kbreg.org/onto#";

/// True when `loaded` holds IRIs in `ns` that `written` does not: terms renamed on the way in.
fn renamed_into(loaded: &Graph, written: &Graph, ns: &str) -> bool {
    let in_ns = |g: &Graph| -> Vec<String> {
        let mut v: Vec<String> = g
            .iter()
            .flat_map(|t| {
                [
                    t.subject.to_string(),
                    t.predicate.to_string(),
                    t.object.to_string(),
                ]
            })
            .filter(|iri| iri.starts_with(&format!("<{ns}")))
            .collect();
        v.sort();
        v.dedup();
        v
    };
    let written = in_ns(written);
    in_ns(loaded).iter().any(|iri| !written.contains(iri))
}

/// A failure's cause refined by what the engine made of the test's data: a result that
/// differs because the data were not kept as written says so.
fn with_load_diagnosis(f: Failure, engine: &dyn Engine, suite: &Suite, case: &Case) -> Failure {
    match load_departures(engine, suite, case) {
        Some(load) if !f.cause.starts_with("IRIs differ") => Failure {
            cause: format!("data not kept as loaded ({load})"),
            detail: format!("{}; {}", f.cause, f.detail),
        },
        _ => f,
    }
}

/// The likeliest reason two results differ, among kbreg's known departures.
fn diagnose(expected: &Results, actual: &Results, ordered: bool) -> String {
    let by_name = |e: &Results, a: &Results| isomorphic(e, a, ordered);
    let expected_local = loosened(expected, expected, false);
    if by_name(&expected_local, &loosened(actual, expected, false)) {
        return "IRIs differ, same results by local name".into();
    }
    if by_name(&expected_local, &loosened(actual, expected, true)) {
        return "invented typing (owl:NamedIndividual, owl:Class…) in the results".into();
    }
    if has_blank_nodes(expected) && !has_blank_nodes(actual) {
        return "blank nodes missing".into();
    }
    "different results".into()
}
