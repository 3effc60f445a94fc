//! kbreg through its public API, as a user runs it: test data read from its file by
//! [`Agent::load`] into an agent (one per graph), queries and updates given as text.
//!
//! A request's base IRI (the IRI its file was published under, against which the suite's
//! relative IRIs such as `FROM <data.ttl>` resolve) reaches kbreg the one way its API takes
//! one: as a `BASE` written before the text, which SPARQL defines as the same thing (a `BASE`
//! of the request's own then resolves against it, as it would against the base given).

use crate::engine::Engine;
use crate::manifest::{Case, NamedGraph};
use kbreg_core::sparql::{self, QueryOutcome, SparqlError};
use kbreg_core::{Agent, World};
use oxrdf::Graph;
use std::sync::Arc;

/// kbreg's core library.
pub(crate) struct Kbreg;

/// `text` with `base` as its base IRI.
fn based(text: &str, base: Option<&str>) -> String {
    match base {
        Some(iri) => format!("BASE <{iri}> {text}"),
        None => text.to_string(),
    }
}

fn agent_with(
    world: &World,
    name: &str,
    files: &[std::path::PathBuf],
) -> Result<Arc<Agent>, String> {
    let agent = world
        .create_agent(name)
        .map_err(|e| format!("create agent: {e}"))?;
    if !files.is_empty() {
        agent.load(files).map_err(|e| format!("load: {e}"))?;
    }
    Ok(agent)
}

/// Every triple the agent exposes, as a graph.
fn read_back(agent: &Agent) -> Result<Graph, String> {
    match sparql::query(
        &agent.snapshot(),
        "CONSTRUCT { ?s ?p ?o } WHERE { ?s ?p ?o }",
    ) {
        Ok(QueryOutcome::Graph(triples)) => Ok(triples.iter().collect()),
        Ok(_) => Err("reading back: CONSTRUCT gave no graph".into()),
        Err(e) => Err(format!("reading back: {e}")),
    }
}

impl Engine for Kbreg {
    fn name(&self) -> &'static str {
        "kbreg"
    }

    fn query(&self, case: &Case, named: &[NamedGraph], text: &str) -> Result<QueryOutcome, String> {
        let world = World::new();
        let default = agent_with(&world, "default", &case.data)?.snapshot();
        let mut graphs = Vec::new();
        for (i, g) in named.iter().enumerate() {
            let agent = agent_with(&world, &format!("graph{i}"), std::slice::from_ref(&g.file))?;
            graphs.push((g.iri.clone(), agent.snapshot()));
        }
        let text = &based(text, case.query_iri.as_deref());
        let outcome = if graphs.is_empty() {
            sparql::query(&default, text)
        } else {
            let named: Vec<(String, &kbreg_core::Snapshot)> = graphs
                .iter()
                .map(|(iri, kb)| (iri.clone(), &**kb))
                .collect();
            sparql::query_graphs(Some(&default), &named, text, &[], &[])
        };
        outcome.map_err(|e| format!("query: {e}"))
    }

    fn update(&self, case: &Case, text: &str) -> Result<Graph, String> {
        let world = World::new();
        let agent = agent_with(&world, "default", &case.data)?;
        sparql::update(&agent, &based(text, case.request_iri.as_deref()))
            .map_err(|e| format!("update: {e}"))?;
        read_back(&agent)
    }

    fn loaded(&self, case: &Case) -> Option<Graph> {
        let world = World::new();
        let agent = agent_with(&world, "default", &case.data).ok()?;
        read_back(&agent).ok()
    }

    fn parses_query(&self, text: &str, _base: &str) -> Result<(), String> {
        sparql::Query::parse(text)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    /// kbreg parses an update only to run it: on an empty agent, a syntax error (or a nesting
    /// refusal, which happens before parsing) is a rejection; anything else, an error of
    /// evaluation or support included, means the text parsed.
    fn parses_update(&self, text: &str, base: &str) -> Result<(), String> {
        let world = World::new();
        let agent = world.create_agent("syntax").map_err(|e| e.to_string())?;
        match sparql::update(&agent, &based(text, Some(base))) {
            Err(e @ (SparqlError::Syntax(_) | SparqlError::TooDeep { .. })) => Err(e.to_string()),
            _ => Ok(()),
        }
    }
}
