//! oxigraph (the same spargebra/spareval kbreg evaluates with, over its own store) as the
//! reference engine: run through the same harness, it shows what a conforming store scores,
//! so a failure of kbreg's is kbreg's and not the harness'. Data are read with their
//! published IRI as base, queries and updates too, as oxigraph's own test suite does.

use crate::engine::Engine;
use crate::manifest::{Case, NamedGraph, Suite};
use kbreg_core::sparql::QueryOutcome;
use oxigraph::io::{RdfFormat, RdfParser};
use oxigraph::sparql::{QueryResults, SparqlEvaluator};
use oxigraph::store::Store;
use oxrdf::{Graph, GraphName, GraphNameRef, NamedNode};
use std::path::Path;

/// oxigraph's in-memory store.
pub(crate) struct Reference<'s> {
    /// The suite, to give each file its published IRI.
    pub suite: &'s Suite,
}

fn format_of(file: &Path) -> RdfFormat {
    match file.extension().and_then(|x| x.to_str()) {
        Some("rdf" | "owl" | "xml") => RdfFormat::RdfXml,
        Some("nt") => RdfFormat::NTriples,
        _ => RdfFormat::Turtle,
    }
}

impl Reference<'_> {
    fn load(&self, store: &Store, file: &Path, graph: GraphName) -> Result<(), String> {
        let base = self.suite.published(file);
        let parser = RdfParser::from_format(format_of(file))
            .with_base_iri(&base)
            .map_err(|e| e.to_string())?
            .with_default_graph(graph);
        let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        store
            .load_from_reader(parser, bytes.as_slice())
            .map_err(|e| format!("load: {e}"))
    }

    fn store_with(&self, case: &Case, named: &[NamedGraph]) -> Result<Store, String> {
        let store = Store::new().map_err(|e| e.to_string())?;
        for file in &case.data {
            self.load(&store, file, GraphName::DefaultGraph)?;
        }
        for g in named {
            let name = NamedNode::new(&g.iri).map_err(|e| e.to_string())?;
            self.load(&store, &g.file, name.into())?;
        }
        Ok(store)
    }

    fn evaluator(base: Option<&str>) -> Result<SparqlEvaluator, String> {
        let evaluator = SparqlEvaluator::new();
        match base {
            Some(b) => evaluator.with_base_iri(b).map_err(|e| e.to_string()),
            None => Ok(evaluator),
        }
    }
}

impl Engine for Reference<'_> {
    fn name(&self) -> &'static str {
        "oxigraph (reference)"
    }

    fn query(&self, case: &Case, named: &[NamedGraph], text: &str) -> Result<QueryOutcome, String> {
        let store = self.store_with(case, named)?;
        let prepared = Self::evaluator(case.query_iri.as_deref())?
            .parse_query(text)
            .map_err(|e| format!("query: {e}"))?;
        let results = prepared
            .on_store(&store)
            .execute()
            .map_err(|e| format!("query: {e}"))?;
        let err = |e: oxigraph::sparql::QueryEvaluationError| format!("query: {e}");
        Ok(match results {
            QueryResults::Solutions(solutions) => {
                let variables: Vec<oxrdf::Variable> = solutions.variables().to_vec();
                let mut rows = Vec::new();
                for s in solutions {
                    let s = s.map_err(err)?;
                    rows.push(variables.iter().map(|v| s.get(v).cloned()).collect());
                }
                QueryOutcome::Solutions {
                    variables: variables.iter().map(|v| v.as_str().to_string()).collect(),
                    rows,
                }
            }
            QueryResults::Boolean(b) => QueryOutcome::Boolean(b),
            QueryResults::Graph(triples) => {
                QueryOutcome::Graph(triples.collect::<Result<Vec<_>, _>>().map_err(err)?)
            }
        })
    }

    fn update(&self, case: &Case, text: &str) -> Result<Graph, String> {
        let store = self.store_with(case, &[])?;
        Self::evaluator(case.request_iri.as_deref())?
            .parse_update(text)
            .map_err(|e| format!("update: {e}"))?
            .on_store(&store)
            .execute()
            .map_err(|e| format!("update: {e}"))?;
        let mut graph = Graph::new();
        for quad in store.quads_for_pattern(None, None, None, Some(GraphNameRef::DefaultGraph)) {
            let quad = quad.map_err(|e| e.to_string())?;
            graph.insert(quad.as_ref());
        }
        Ok(graph)
    }

    fn parses_query(&self, text: &str, base: &str) -> Result<(), String> {
        Self::evaluator(Some(base))?
            .parse_query(text)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    fn parses_update(&self, text: &str, base: &str) -> Result<(), String> {
        Self::evaluator(Some(base))?
            .parse_update(text)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }
}
