//! What the harness asks of a SPARQL engine, and the test setup both engines share.

use crate::manifest::{Case, NamedGraph, Suite};
use kbreg_core::sparql::QueryOutcome;
use oxrdf::Graph;
use spargebra::SparqlParser;
use spargebra::algebra::GraphPattern;

/// One SPARQL implementation under test.
pub(crate) trait Engine {
    /// A name for the summary.
    fn name(&self) -> &'static str;

    /// Builds the test's dataset (default graph from `case.data`, the named graphs given)
    /// and runs the query `text` on it.
    fn query(&self, case: &Case, named: &[NamedGraph], text: &str) -> Result<QueryOutcome, String>;

    /// Loads `case.data` as the default graph, runs the update `text`, and returns the
    /// default graph afterwards.
    fn update(&self, case: &Case, text: &str) -> Result<Graph, String>;

    /// The default graph as the engine holds it after loading `case.data`, when it can tell
    /// (for the diagnosis of a failure: was the data kept as written?).
    fn loaded(&self, _case: &Case) -> Option<Graph> {
        None
    }

    /// Whether the engine accepts `text` as a query (`base`: the IRI it was published under,
    /// for engines that take one); the error's text when it does not.
    fn parses_query(&self, text: &str, base: &str) -> Result<(), String>;

    /// Whether the engine accepts `text` as an update request.
    fn parses_update(&self, text: &str, base: &str) -> Result<(), String>;
}

fn parsed(text: &str, base: Option<&str>) -> Option<spargebra::Query> {
    let parser = match base {
        Some(b) => SparqlParser::new().with_base_iri(b).ok()?,
        None => SparqlParser::new(),
    };
    parser.parse_query(text).ok()
}

/// True when the query orders its solutions (a top-level `ORDER BY`, not a subquery's):
/// only then are rows compared in order.
pub(crate) fn is_ordered(text: &str, base: Option<&str>) -> bool {
    let Some(spargebra::Query::Select { pattern, .. }) = parsed(text, base) else {
        return false;
    };
    let mut node = &pattern;
    let mut projected = false;
    loop {
        node = match node {
            GraphPattern::OrderBy { .. } => return true,
            GraphPattern::Project { inner, .. } if !projected => {
                projected = true;
                inner
            }
            GraphPattern::Slice { inner, .. }
            | GraphPattern::Distinct { inner }
            | GraphPattern::Reduced { inner }
            | GraphPattern::Extend { inner, .. } => inner,
            _ => return false,
        }
    }
}

/// The named graphs of a query's dataset: the test's `qt:graphData`, and the suite's files
/// that the query's `FROM` / `FROM NAMED` name (resolved against the query's IRI), as the
/// suite intends; each graph once.
pub(crate) fn dataset_graphs(suite: &Suite, case: &Case, text: &str) -> Vec<NamedGraph> {
    let mut graphs = case.graph_data.clone();
    let dataset = parsed(text, case.query_iri.as_deref()).and_then(|q| q.dataset().cloned());
    if let Some(dataset) = dataset {
        let named = dataset.named.unwrap_or_default();
        for iri in dataset.default.iter().chain(&named) {
            if let Some(file) = suite.local(iri.as_str()) {
                graphs.push(NamedGraph {
                    iri: iri.as_str().to_string(),
                    file,
                });
            }
        }
    }
    let mut seen = Vec::new();
    graphs.retain(|g| {
        let fresh = !seen.contains(&g.iri);
        seen.push(g.iri.clone());
        fresh
    });
    graphs
}
