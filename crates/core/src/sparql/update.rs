//! SPARQL 1.1 Update through the knowledge base's one write path.
//!
//! `INSERT DATA`, `DELETE DATA` and `DELETE/INSERT … WHERE` (and `DELETE WHERE`) on the
//! agent's own graph. The operations of a request are applied in order, each to the private
//! result of the previous ones (so a later `WHERE` sees earlier changes), and the final state
//! is published once: one request, one atomic step, one new version. A bad triple anywhere
//! leaves the agent untouched. Deleting a triple that is only inferred is skipped.

use super::SparqlError;
use super::dataset::KbDataset;
use super::terms::{from_rdf_literal, iri_name};
use crate::kb::change::{Triple, Value};
use crate::kb::snapshot::Snapshot;
use crate::kb::write::{self, Edit, Origin, Strictness};
use crate::kb::{Agent, WriteOptions};
use crate::vocab::{KB_NS, local_name};
use oxrdf::{GraphName, NamedNode, NamedOrBlankNode, Term};
use spareval::{DeleteInsertQuad, QueryEvaluator};
use spargebra::term::{GraphName as SparGraphName, GraphNamePattern};
use spargebra::{GraphUpdateOperation, Update};
use std::sync::Arc;

/// Runs a SPARQL Update request on an agent; returns the agent's version afterwards (one more
/// than before when the request changed anything, unchanged otherwise).
pub fn update(agent: &Agent, text: &str) -> Result<u64, SparqlError> {
    update_with(agent, text, &WriteOptions::default())
}

/// [`update`] under `options`: an expected version, and a flag that cancels the evaluation of
/// its `WHERE` clauses and, up to the commit point, the write itself.
pub fn update_with(agent: &Agent, text: &str, options: &WriteOptions) -> Result<u64, SparqlError> {
    super::nesting::check(text)?;
    let request = super::parser()
        .parse_update(text)
        .map_err(SparqlError::Syntax)?;
    check_supported(&request)?;
    agent.write_derived(options, |base| {
        let mut current: Option<Snapshot> = None;
        for (i, op) in request.operations.iter().enumerate() {
            let kb = current.as_ref().unwrap_or(base);
            let edits = operation_edits(kb, op, i, &request, options.cancel.as_ref())?;
            if !edits.is_empty() {
                current = Some(write::apply(kb, edits, Strictness::Update)?);
            }
        }
        Ok(current.unwrap_or_else(|| base.clone()))
    })
}

fn unsupported(what: &str) -> SparqlError {
    SparqlError::Unsupported(format!(
        "{what}: kbreg updates only the agent's own (default) graph with INSERT DATA, \
         DELETE DATA and DELETE/INSERT … WHERE"
    ))
}

fn check_supported(request: &Update) -> Result<(), SparqlError> {
    let named = |g: &GraphNamePattern| !matches!(g, GraphNamePattern::DefaultGraph);
    for op in &request.operations {
        match op {
            GraphUpdateOperation::Load { .. } => return Err(unsupported("LOAD")),
            GraphUpdateOperation::Clear { .. } => return Err(unsupported("CLEAR")),
            GraphUpdateOperation::Create { .. } => return Err(unsupported("CREATE")),
            GraphUpdateOperation::Drop { .. } => return Err(unsupported("DROP")),
            GraphUpdateOperation::InsertData { data } => {
                if data
                    .iter()
                    .any(|q| q.graph_name != SparGraphName::DefaultGraph)
                {
                    return Err(unsupported("INSERT DATA into a named graph"));
                }
            }
            GraphUpdateOperation::DeleteData { data } => {
                if data
                    .iter()
                    .any(|q| q.graph_name != SparGraphName::DefaultGraph)
                {
                    return Err(unsupported("DELETE DATA from a named graph"));
                }
            }
            GraphUpdateOperation::DeleteInsert {
                delete,
                insert,
                using,
                ..
            } => {
                if using.is_some() {
                    return Err(unsupported("USING / USING NAMED"));
                }
                if delete.iter().any(|q| named(&q.graph_name))
                    || insert.iter().any(|q| named(&q.graph_name))
                {
                    return Err(unsupported(
                        "DELETE/INSERT on a named graph (WITH or GRAPH)",
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The edits of one operation, resolved against `kb` (the state after earlier operations).
fn operation_edits(
    kb: &Snapshot,
    op: &GraphUpdateOperation,
    index: usize,
    request: &Update,
    cancel: Option<&crate::Cancel>,
) -> Result<Vec<Edit>, SparqlError> {
    let mut signed: Vec<(bool, NamedOrBlankNode, NamedNode, Term)> = Vec::new();
    match op {
        GraphUpdateOperation::InsertData { data } => {
            for q in data {
                signed.push((
                    true,
                    q.subject.clone(),
                    q.predicate.clone(),
                    q.object.clone(),
                ));
            }
        }
        GraphUpdateOperation::DeleteData { data } => {
            for q in data {
                let object = match &q.object {
                    spargebra::term::GroundTerm::NamedNode(n) => Term::NamedNode(n.clone()),
                    spargebra::term::GroundTerm::Literal(l) => Term::Literal(l.clone()),
                };
                signed.push((false, q.subject.clone().into(), q.predicate.clone(), object));
            }
        }
        GraphUpdateOperation::DeleteInsert {
            delete,
            insert,
            pattern,
            ..
        } => {
            let mut evaluator = QueryEvaluator::new();
            if let Some(c) = cancel {
                evaluator = evaluator.with_cancellation_token(c.token());
            }
            let quads = evaluator
                .prepare_delete_insert(
                    delete.clone(),
                    insert.clone(),
                    request.base_iri.clone(),
                    None,
                    pattern,
                )
                .execute(KbDataset::single(kb))
                .map_err(SparqlError::Evaluation)?;
            let mut inserts = Vec::new();
            for quad in quads {
                let (add, q) = match quad.map_err(SparqlError::Evaluation)? {
                    DeleteInsertQuad::Delete(q) => (false, q),
                    DeleteInsertQuad::Insert(q) => (true, q),
                };
                if q.graph_name != GraphName::DefaultGraph {
                    return Err(unsupported("DELETE/INSERT on a named graph"));
                }
                let t = (add, q.subject, q.predicate, q.object);
                // SPARQL deletes everything before inserting anything
                if add { inserts.push(t) } else { signed.push(t) }
            }
            signed.extend(inserts);
        }
        _ => return Err(unsupported("this operation")),
    }
    let mut edits = Vec::with_capacity(signed.len());
    for (n, (add, s, p, o)) in signed.into_iter().enumerate() {
        let triple = to_triple(&s, &p, &o)?;
        let object = match &triple.object {
            Value::Entity(e) => local_name(e).to_string(),
            literal => literal.to_string(),
        };
        let origin = Origin::File(
            Arc::from(format!(
                "update operation #{index}, triple #{n} ({} {} {object})",
                local_name(&triple.subject),
                local_name(&triple.predicate),
            )),
            0,
        );
        let stmt = write::resolve_triple(kb, &triple, &origin)?;
        edits.push(Edit { add, stmt, origin });
    }
    Ok(edits)
}

/// The text the write path reads for an IRI: a knowledge-base IRI with an encoded name is
/// decoded; any other IRI is given whole (the naming policy keeps its local name).
fn iri_text(iri: &str) -> String {
    match iri_name(iri) {
        Some(name) => format!("{KB_NS}{name}"),
        None => iri.to_string(),
    }
}

fn to_triple(s: &NamedOrBlankNode, p: &NamedNode, o: &Term) -> Result<Triple, SparqlError> {
    let blank = || unsupported("blank nodes in updates");
    let subject = match s {
        NamedOrBlankNode::NamedNode(n) => iri_text(n.as_str()),
        NamedOrBlankNode::BlankNode(_) => return Err(blank()),
    };
    let object = match o {
        Term::NamedNode(n) => Value::Entity(iri_text(n.as_str())),
        Term::Literal(l) => {
            let mut lit = from_rdf_literal(l);
            lit.lang = lit.lang.map(|t| t.to_lowercase().into());
            Value::Literal(lit)
        }
        Term::BlankNode(_) => return Err(blank()),
    };
    Ok(Triple::with_value(subject, iri_text(p.as_str()), object))
}
