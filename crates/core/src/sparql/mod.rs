//! SPARQL 1.1 over snapshots: queries over one agent or over several agents as named graphs,
//! and SPARQL Update through the knowledge base's one write path.
//!
//! Every local name `X` is the IRI `http://kbreg.org/onto#X`; the prefixes of
//! [`crate::vocab::PREFIXES`] (`:`, `onto:`, `rdf:`, `rdfs:`, `owl:`, `xsd:`) are known without
//! declaration. A snapshot exposes its visible relation facts (asserted, inferred, lifted to
//! super-properties), the types of its individuals, their labels and its schema (the `dataset`
//! module says exactly which triples).

mod bounds;
pub(crate) mod dataset;
mod lookups;
pub(crate) mod results;
mod size;
pub(crate) mod stack;
mod syntax;
mod table;
pub(crate) mod terms;
mod update;

pub use bounds::{MAX_NESTING, MAX_WEIGHT};
use dataset::KbDataset;
pub use dataset::{AGENT_NS, agent_graph_iri};
pub use size::MAX_PATTERNS;
#[doc(hidden)]
pub use stack::on_callers_stack;

/// A request's weight: its terms and operators outside `DATA` and `VALUES` blocks (see
/// [`MAX_WEIGHT`]); an error when it is refused unparsed.
pub fn weight(text: &str) -> Result<usize, SparqlError> {
    Ok(bounds::check(text)?.weight)
}
pub use results::{ResultFormat, display_term, write_results};
pub use syntax::SyntaxError;
pub use table::write as write_table;
pub use terms::{AmbiguousName, from_rdf_literal, term_of};
pub use update::{MAX_CHANGES, update, update_with};

use crate::kb::KbError;
use crate::kb::snapshot::Snapshot;
use oxrdf::{GraphName, NamedNode, NamedOrBlankNode};
use spareval::{QueryEvaluator, QueryResults};
use spargebra::SparqlParser;
use std::fmt;
use std::sync::LazyLock;

/// What can go wrong with a SPARQL request.
#[derive(Debug, thiserror::Error)]
pub enum SparqlError {
    /// The text is not SPARQL: where, and what could have come there.
    #[error("SPARQL syntax error {0}")]
    Syntax(SyntaxError),
    /// The query could not be evaluated.
    #[error("SPARQL evaluation error: {0}")]
    Evaluation(#[from] spareval::QueryEvaluationError),
    /// The dataset the request names cannot be built (a bad graph IRI, graphs of two worlds).
    #[error("invalid dataset: {0}")]
    Dataset(String),
    /// The knowledge base refused an update.
    #[error(transparent)]
    Kb(#[from] KbError),
    /// The request nests brackets deeper than the parser can safely go; refused unparsed.
    #[error(
        "SPARQL request nested too deeply: more than {limit} levels of (), {{}}, [] or ! \
         (line {line}, column {column})"
    )]
    TooDeep {
        /// The limit ([`MAX_NESTING`]).
        limit: usize,
        /// 1-based line where the limit is crossed.
        line: usize,
        /// 1-based column where the limit is crossed.
        column: usize,
    },
    /// The request has more terms and operators (outside `DATA` and `VALUES` blocks) than
    /// [`MAX_WEIGHT`]: each deepens the trees its evaluation walks. Refused unparsed.
    #[error(
        "SPARQL request too long: more than {limit} terms and operators outside DATA and \
         VALUES blocks (line {line}, column {column}); split it, or send its data as \
         INSERT DATA or VALUES"
    )]
    TooComplex {
        /// The limit ([`MAX_WEIGHT`]).
        limit: usize,
        /// 1-based line where the limit is crossed.
        line: usize,
        /// 1-based column where the limit is crossed.
        column: usize,
    },
    /// The request has more triple patterns and property path steps than [`MAX_PATTERNS`]:
    /// planning it would take seconds that nothing can interrupt.
    #[error(
        "SPARQL request too large: {patterns} triple patterns and property path steps, at \
         most {limit} (planning time grows with the cube of their number); split it into \
         several requests"
    )]
    TooManyPatterns {
        /// What the request has.
        patterns: usize,
        /// The limit ([`MAX_PATTERNS`]).
        limit: usize,
    },
    /// An update's `WHERE` clauses yield more distinct triples to change than
    /// [`MAX_CHANGES`]; nothing was applied.
    #[error(
        "the update would insert or delete more than {limit} distinct triples: nothing was \
         applied; narrow its WHERE clause or split it"
    )]
    TooManyChanges {
        /// The limit ([`MAX_CHANGES`]).
        limit: usize,
    },
    /// The system could not give the request what it needs to run (a thread).
    #[error("no resources for this SPARQL request: {0}")]
    Resources(String),
    /// The result grew past the caller's bound before it was complete.
    #[error("the result is larger than {limit} bytes: add a LIMIT (or select fewer variables)")]
    TooLarge {
        /// The bound, in bytes of terms' text.
        limit: usize,
    },
    /// A well-formed request kbreg does not support (names the operation).
    #[error("unsupported SPARQL: {0}")]
    Unsupported(String),
}

impl SparqlError {
    /// True when the request stopped because its [`crate::Cancel`] was set (evaluation or
    /// commit), not because of anything in it.
    pub fn is_cancelled(&self) -> bool {
        matches!(
            self,
            SparqlError::Evaluation(spareval::QueryEvaluationError::Cancelled)
                | SparqlError::Kb(KbError::Cancelled(_))
        )
    }
}

/// The parser's error about `text`, as a person reads it.
fn syntax(error: &spargebra::SparqlSyntaxError, text: &str) -> SparqlError {
    SparqlError::Syntax(SyntaxError::new(error, text))
}

/// The parser with kbreg's prefixes declared.
/// The base of relative IRIs in requests, as in loaded Turtle: `<#cup>` is the kbreg name
/// `cup` (a `BASE` in the request replaces it).
pub const REQUEST_BASE: &str = "http://kbreg.org/onto";

/// The parser with kbreg's prefixes declared and [`REQUEST_BASE`] as base.
fn parser() -> SparqlParser {
    static PARSER: LazyLock<SparqlParser> = LazyLock::new(|| {
        crate::vocab::PREFIXES
            .iter()
            .fold(SparqlParser::new(), |parser, (prefix, ns)| {
                parser
                    .with_prefix(*prefix, *ns)
                    .expect("the vocabulary namespaces are valid IRIs")
            })
            .with_base_iri(REQUEST_BASE)
            .expect("the request base is a valid IRI")
    });
    PARSER.clone()
}

/// The result of a query.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum QueryOutcome {
    /// `SELECT`: the projected variables (without `?`) and one row of values per solution.
    Solutions {
        /// Variable names, in projection order.
        variables: Vec<String>,
        /// Values in variable order; `None` when unbound.
        rows: Vec<Vec<Option<oxrdf::Term>>>,
    },
    /// `ASK`.
    Boolean(bool),
    /// `CONSTRUCT` and `DESCRIBE`.
    Graph(Vec<oxrdf::Triple>),
}

/// The evaluator of a request, stopped by `cancel`.
fn evaluator(cancel: Option<&crate::Cancel>) -> QueryEvaluator {
    let mut evaluator = QueryEvaluator::new();
    if let Some(c) = cancel {
        evaluator = evaluator.with_cancellation_token(c.token());
    }
    evaluator
}

/// A parsed query, reusable across snapshots. Everything that walks its tree (evaluating,
/// cloning, printing, dropping) runs on a stack sized for its weight.
pub struct Query {
    inner: spargebra::Query,
    weight: usize,
    cancel: Option<crate::Cancel>,
    max_bytes: Option<usize>,
}

impl Query {
    /// Parses a query (the kbreg prefixes need no declaration).
    pub fn parse(text: &str) -> Result<Query, SparqlError> {
        let weight = bounds::check(text)?.weight;
        let inner = stack::run(weight, || {
            let query = parser().parse_query(text).map_err(|e| syntax(&e, text))?;
            size::check(size::of_query(&query))?;
            Ok(query)
        })?;
        Ok(Query {
            inner,
            weight,
            cancel: None,
            max_bytes: None,
        })
    }

    /// The same query, stopped with [`SparqlError::TooLarge`] as soon as its result's terms
    /// hold more than `max_bytes` bytes of text: a result too large to send is never built
    /// whole.
    pub fn with_max_bytes(mut self, max_bytes: usize) -> Query {
        self.max_bytes = Some(max_bytes);
        self
    }

    /// The same query, stopped (with [`SparqlError::Evaluation`], cancelled) as soon as
    /// `cancel` is set while it runs.
    pub fn with_cancel(mut self, cancel: crate::Cancel) -> Query {
        self.cancel = Some(cancel);
        self
    }

    /// True for `CONSTRUCT` and `DESCRIBE`, whose result is a graph.
    pub fn returns_graph(&self) -> bool {
        matches!(
            self.inner,
            spargebra::Query::Construct { .. } | spargebra::Query::Describe { .. }
        )
    }

    /// Runs the query with one snapshot (or overlay) as the default graph.
    pub fn run(&self, kb: &Snapshot) -> Result<QueryOutcome, SparqlError> {
        self.evaluate(KbDataset::single(kb), &[], &[])
    }

    /// Runs the query over several agents: an optional default graph and named graphs
    /// `(graph IRI, snapshot)` (see [`agent_graph_iri`]). Non-empty `default_graph_uris` /
    /// `named_graph_uris` (the SPARQL Protocol's parameters) replace the query's `FROM` /
    /// `FROM NAMED`: the default graph is then the merge of the listed graphs.
    pub fn run_graphs(
        &self,
        default: Option<&Snapshot>,
        named: &[(String, &Snapshot)],
        default_graph_uris: &[String],
        named_graph_uris: &[String],
    ) -> Result<QueryOutcome, SparqlError> {
        let graphs: Vec<String> = named.iter().map(|(g, _)| g.clone()).collect();
        let snaps: Vec<&Snapshot> = named.iter().map(|(_, kb)| *kb).collect();
        let dataset = KbDataset::new(default, &snaps, &graphs)?;
        self.evaluate(dataset, default_graph_uris, named_graph_uris)
    }

    fn evaluate(
        &self,
        dataset: KbDataset<'_>,
        default_graph_uris: &[String],
        named_graph_uris: &[String],
    ) -> Result<QueryOutcome, SparqlError> {
        let dataset = dataset.with_cancel(self.cancel.as_ref());
        stack::run(self.weight, || {
            self.evaluate_here(dataset, default_graph_uris, named_graph_uris)
                .map_err(|e| cancelled_or(e, self.cancel.as_ref()))
        })
    }

    fn evaluate_here(
        &self,
        dataset: KbDataset<'_>,
        default_graph_uris: &[String],
        named_graph_uris: &[String],
    ) -> Result<QueryOutcome, SparqlError> {
        let evaluator = evaluator(self.cancel.as_ref());
        let resolved = dataset.resolve_template(&self.inner)?;
        let mut prepared = evaluator.prepare(resolved.as_ref().unwrap_or(&self.inner));
        if !default_graph_uris.is_empty() || !named_graph_uris.is_empty() {
            let spec = prepared.dataset_mut();
            spec.set_default_graph(
                iris(default_graph_uris)?
                    .into_iter()
                    .map(GraphName::from)
                    .collect(),
            );
            spec.set_available_named_graphs(
                iris(named_graph_uris)?
                    .into_iter()
                    .map(NamedOrBlankNode::from)
                    .collect(),
            );
        }
        let mut size = ResultSize::new(self.max_bytes);
        match prepared.execute(dataset).map_err(SparqlError::Evaluation)? {
            QueryResults::Solutions(solutions) => {
                let variables: Vec<oxrdf::Variable> = solutions.variables().to_vec();
                let mut rows = Vec::new();
                for solution in solutions {
                    alive(self.cancel.as_ref())?;
                    let solution = solution.map_err(SparqlError::Evaluation)?;
                    let row: Vec<Option<oxrdf::Term>> =
                        variables.iter().map(|v| solution.get(v).cloned()).collect();
                    size.add(row.iter().flatten())?;
                    rows.push(row);
                }
                Ok(QueryOutcome::Solutions {
                    variables: variables.iter().map(|v| v.as_str().to_string()).collect(),
                    rows,
                })
            }
            QueryResults::Boolean(b) => Ok(QueryOutcome::Boolean(b)),
            QueryResults::Graph(triples) => {
                let mut out = Vec::new();
                for t in triples {
                    alive(self.cancel.as_ref())?;
                    let t = t.map_err(SparqlError::Evaluation)?;
                    let subject = oxrdf::Term::from(t.subject.clone());
                    let predicate = oxrdf::Term::from(t.predicate.clone());
                    size.add([&subject, &predicate, &t.object])?;
                    out.push(t);
                }
                Ok(QueryOutcome::Graph(out))
            }
        }
    }
}

impl fmt::Display for Query {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text =
            stack::run(self.weight, || Ok(self.inner.to_string())).map_err(|_| fmt::Error)?;
        f.write_str(&text)
    }
}

impl fmt::Debug for Query {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Query")
            .field("text", &self.to_string())
            .field("weight", &self.weight)
            .field("cancel", &self.cancel)
            .field("max_bytes", &self.max_bytes)
            .finish()
    }
}

impl Clone for Query {
    fn clone(&self) -> Query {
        let inner = stack::run(self.weight, || Ok(self.inner.clone()))
            .expect("a thread to copy a heavy query on");
        Query {
            inner,
            weight: self.weight,
            cancel: self.cancel.clone(),
            max_bytes: self.max_bytes,
        }
    }
}

impl Drop for Query {
    fn drop(&mut self) {
        if stack::fits_inline(self.weight) {
            return;
        }
        let empty = spargebra::Query::Ask {
            dataset: None,
            pattern: spargebra::algebra::GraphPattern::Bgp {
                patterns: Vec::new(),
            },
            base_iri: None,
        };
        // without a thread to drop it on, the tree is leaked rather than the stack overflowed
        let tree = std::mem::ManuallyDrop::new(std::mem::replace(&mut self.inner, empty));
        let _ = stack::run(self.weight, move || {
            drop(std::mem::ManuallyDrop::into_inner(tree));
            Ok(())
        });
    }
}

/// An error once `cancel` is set: for the loops that collect an answer (a solution may come
/// from work in memory, which spareval does not interrupt).
pub(crate) fn alive(cancel: Option<&crate::Cancel>) -> Result<(), SparqlError> {
    if cancel.is_some_and(crate::Cancel::is_cancelled) {
        return Err(SparqlError::Evaluation(
            spareval::QueryEvaluationError::Cancelled,
        ));
    }
    Ok(())
}

/// `e`, or the cancellation that caused it: a lookup the flag stopped fails in its own way.
fn cancelled_or(e: SparqlError, cancel: Option<&crate::Cancel>) -> SparqlError {
    match e {
        SparqlError::Evaluation(_) if cancel.is_some_and(crate::Cancel::is_cancelled) => {
            SparqlError::Evaluation(spareval::QueryEvaluationError::Cancelled)
        }
        e => e,
    }
}

/// The text a result holds so far, against an optional bound.
struct ResultSize {
    bytes: usize,
    limit: Option<usize>,
}

impl ResultSize {
    fn new(limit: Option<usize>) -> ResultSize {
        ResultSize { bytes: 0, limit }
    }

    /// Counts the terms of one row (or triple); an error past the bound.
    fn add<'t>(
        &mut self,
        terms: impl IntoIterator<Item = &'t oxrdf::Term>,
    ) -> Result<(), SparqlError> {
        let Some(limit) = self.limit else {
            return Ok(());
        };
        for t in terms {
            self.bytes = self.bytes.saturating_add(term_bytes(t));
        }
        // each row costs a little framing even when its terms are short
        self.bytes = self.bytes.saturating_add(4);
        if self.bytes > limit {
            return Err(SparqlError::TooLarge { limit });
        }
        Ok(())
    }
}

fn term_bytes(t: &oxrdf::Term) -> usize {
    match t {
        oxrdf::Term::NamedNode(n) => n.as_str().len(),
        oxrdf::Term::BlankNode(b) => b.as_str().len(),
        oxrdf::Term::Literal(l) => l.value().len() + l.datatype().as_str().len(),
        #[allow(unreachable_patterns)]
        _ => 64,
    }
}

fn iris(uris: &[String]) -> Result<Vec<NamedNode>, SparqlError> {
    uris.iter()
        .map(|u| {
            NamedNode::new(u.as_str())
                .map_err(|e| SparqlError::Dataset(format!("bad graph IRI `{u}`: {e}")))
        })
        .collect()
}

/// Parses and runs a query with one snapshot (or overlay) as the default graph.
pub fn query(kb: &Snapshot, text: &str) -> Result<QueryOutcome, SparqlError> {
    Query::parse(text)?.run(kb)
}

/// Parses and runs a query over several agents as named graphs (see [`Query::run_graphs`]).
pub fn query_graphs(
    default: Option<&Snapshot>,
    named: &[(String, &Snapshot)],
    text: &str,
    default_graph_uris: &[String],
    named_graph_uris: &[String],
) -> Result<QueryOutcome, SparqlError> {
    Query::parse(text)?.run_graphs(default, named, default_graph_uris, named_graph_uris)
}
