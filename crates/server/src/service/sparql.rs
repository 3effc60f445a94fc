//! `kbreg.v1.Sparql`: SPARQL 1.1 query (typed rows, optionally a W3C serialisation) on an agent
//! or an overlay, and SPARQL Update through the write path.

use super::convert::literal_pb;
use super::error::{self, invalid};
use super::limits::check_answer;
use super::pb::{self, sparql_server::Sparql};
use super::{Call, Core, Shared, handle, handle_write, view};
use kbreg_core::sparql::{self as kbsparql, QueryOutcome, ResultFormat};
use prost::Message;
use tonic::{Request, Response, Status};

/// The Sparql service.
pub(super) struct Service(pub Shared);

fn term(t: &oxrdf::Term) -> pb::Term {
    use pb::term::Kind;
    match t {
        // the short name only where it is the whole identity (kbreg's namespace): an IRI of
        // another namespace is given whole, so that two ontologies' `Cup`s stay apart
        oxrdf::Term::NamedNode(n) => pb::Term {
            name: if n.as_str().starts_with(kbreg_core::vocab::KB_NS) {
                kbreg_core::vocab::display_name(n.as_str()).into_owned()
            } else {
                String::new()
            },
            kind: Some(Kind::Iri(n.as_str().to_string())),
        },
        oxrdf::Term::BlankNode(b) => pb::Term {
            kind: Some(Kind::BlankNode(b.as_str().to_string())),
            name: String::new(),
        },
        oxrdf::Term::Literal(l) => pb::Term {
            kind: Some(Kind::Literal(literal_pb(&kbsparql::from_rdf_literal(l)))),
            name: String::new(),
        },
        #[allow(unreachable_patterns)]
        other => pb::Term {
            kind: Some(Kind::Iri(other.to_string())),
            name: String::new(),
        },
    }
}

fn format(f: i32) -> Result<Option<ResultFormat>, Status> {
    use pb::ResultFormat as F;
    Ok(match F::try_from(f) {
        Ok(F::Unspecified) => None,
        Ok(F::Json) => Some(ResultFormat::Json),
        Ok(F::Xml) => Some(ResultFormat::Xml),
        Ok(F::Csv) => Some(ResultFormat::Csv),
        Ok(F::Tsv) => Some(ResultFormat::Tsv),
        Ok(F::Turtle) => Some(ResultFormat::Turtle),
        Ok(F::NTriples) => Some(ResultFormat::NTriples),
        Err(_) => return Err(invalid("format", &format!("unknown result format {f}"))),
    })
}

fn result(outcome: &QueryOutcome) -> pb::query_response::Result {
    use pb::query_response::Result as R;
    match outcome {
        QueryOutcome::Solutions { variables, rows } => R::Solutions(pb::Solutions {
            variables: variables.clone(),
            rows: rows
                .iter()
                .map(|row| pb::Row {
                    values: row
                        .iter()
                        .map(|v| v.as_ref().map(term).unwrap_or_default())
                        .collect(),
                })
                .collect(),
        }),
        QueryOutcome::Boolean(b) => R::Boolean(*b),
        QueryOutcome::Graph(triples) => R::Graph(pb::Graph {
            triples: triples
                .iter()
                .map(|t| pb::RdfTriple {
                    subject: Some(term(&t.subject.clone().into())),
                    predicate: Some(term(&t.predicate.clone().into())),
                    object: Some(term(&t.object)),
                })
                .collect(),
        }),
    }
}

fn query(core: &Core, r: pb::QueryRequest, call: &Call) -> Result<pb::QueryResponse, Status> {
    let format = format(r.format)?;
    let kb = view(
        core,
        &r.agent,
        r.overlay.as_ref(),
        r.expected_version,
        "overlay",
    )?;
    let outcome = kbsparql::Query::parse(&r.query)
        .and_then(|q| {
            q.with_cancel(call.cancel.clone())
                .with_max_bytes(core.config.max_message_bytes)
                .run(&kb)
        })
        .map_err(|e| error::at("query", error::sparql(e)))?;
    let mut answer = pb::QueryResponse {
        version: kb.version(),
        result: Some(result(&outcome)),
        ..Default::default()
    };
    if let Some(f) = format {
        let mut out = Vec::new();
        kbsparql::write_results(&outcome, f, &mut out)
            .map_err(|e| invalid("format", &e.to_string()))?;
        answer.serialized = out;
        answer.media_type = f.media_type().to_string();
    }
    let max = core.config.max_message_bytes;
    check_answer(answer.encoded_len(), max, "add a LIMIT to the query")?;
    Ok(answer)
}

fn update(
    core: &Core,
    r: pb::SparqlUpdateRequest,
    call: &Call,
) -> Result<pb::SparqlUpdateResponse, Status> {
    let agent = core.world.agent(&r.agent).map_err(error::kb)?;
    let version = kbsparql::update_with(&agent, &r.update, &call.write_options(None))
        .map_err(|e| error::at("update", error::sparql(e)))?;
    tracing::debug!(agent = %r.agent, version, "sparql update");
    Ok(pb::SparqlUpdateResponse { version })
}

#[tonic::async_trait]
impl Sparql for Service {
    async fn query(
        &self,
        request: Request<pb::QueryRequest>,
    ) -> Result<Response<pb::QueryResponse>, Status> {
        handle(&self.0, request, query).await
    }

    async fn update(
        &self,
        request: Request<pb::SparqlUpdateRequest>,
    ) -> Result<Response<pb::SparqlUpdateResponse>, Status> {
        handle_write(&self.0, request, update).await
    }
}
