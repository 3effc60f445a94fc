//! The SPARQL 1.1 Protocol endpoint (`kbreg serve --http ADDR`): every standard RDF tool can
//! query the agents' beliefs over HTTP.
//!
//! - `/agents/{name}/sparql` — one agent: its beliefs (inferred facts included) are the
//!   default graph, also named `http://kbreg.org/agent/{name}`; queries by `GET` or `POST`,
//!   updates by `POST` through the library's write path (`kbreg_core::sparql::update`, reasoning
//!   kept consistent, one new version per request);
//! - `/sparql` — the dataset: every agent (forks included) is a named graph
//!   `http://kbreg.org/agent/{name}` and the default graph is empty (name graphs with `GRAPH`,
//!   `FROM` or `default-graph-uri`); read-only, an update there is 403;
//! - `/api/…` — the JSON API (`api`): the gRPC API's unary calls in JSON, `ReferStream` as
//!   newline-delimited JSON (`stream`), the prefixes, the
//!   agents' versions as server-sent events, the geometry an agent holds (`space`);
//! - `/` in a browser, `/workbench/…` — the workbench page (`workbench`), embedded.
//!
//! The endpoint serves the gRPC service's [`Core`](crate::service::Core): an update through
//! one is seen by the other. Requests are read by `protocol`, result formats chosen by
//! `negotiate`, errors answered by `error`. The library's work runs on tokio's blocking
//! pool; a panic there is a 500, never a dropped connection.

mod api;
mod description;
mod error;
mod guard;
mod negotiate;
mod protocol;
mod space;
mod stream;
mod workbench;

pub use guard::Policy;

use crate::auth::Grant;
use crate::service::{Call, Shared};
use axum::Router;
use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, Extension, Path, State};
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, Uri, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use error::Problem;
use kbreg_core::Snapshot;
use kbreg_core::sparql::{self, QueryOutcome, agent_graph_iri};
use protocol::Operation;
use std::future::Future;
use std::sync::Arc;

/// The routes over the shared state, behind the `Host`/`Origin` checks and time limit of
/// `policy`.
pub fn router(core: Shared, policy: Policy) -> Router {
    let limit = core.config().max_message_bytes;
    let sparql = || {
        get(endpoint)
            .post(endpoint)
            .fallback(|method: Method| async move {
                Problem::new(
                    StatusCode::METHOD_NOT_ALLOWED,
                    format!("{method} is not a SPARQL Protocol method here: use GET or POST"),
                )
            })
    };
    Router::new()
        .route("/", get(index))
        .route("/sparql", sparql())
        .route("/agents/{name}/sparql", sparql())
        .route("/api/prefixes", get(api::prefixes))
        .route("/api/events", get(api::events))
        .route("/api/space", post(space::space))
        .route("/api/kbreg.v1.Reg/ReferStream", post(stream::refer_stream))
        .route(
            "/api/{service}/{method}",
            post(api::call).fallback(|method: Method| async move {
                Problem::new(
                    StatusCode::METHOD_NOT_ALLOWED,
                    format!("{method}: JSON API calls are POSTs of the request message"),
                )
            }),
        )
        .fallback(|uri: Uri| async move {
            Problem::new(
                StatusCode::NOT_FOUND,
                format!("no such endpoint {uri}: use /sparql or /agents/NAME/sparql"),
            )
        })
        .layer(DefaultBodyLimit::max(limit))
        .layer(axum::middleware::from_fn_with_state(
            Arc::new(core.config().access.clone()),
            crate::auth::http::authenticate,
        ))
        .with_state(core)
        // the page's assets hold no data: served before authentication, after the guard
        .layer(axum::middleware::from_fn(workbench::assets))
        .layer(axum::middleware::from_fn_with_state(
            Arc::new(policy),
            guard::guard,
        ))
}

/// How long a client may take to send a request's headers.
const HEADER_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(10);

/// The largest request head (request line and headers: a URL carrying a query included).
const MAX_HEAD_BYTES: usize = 64 * 1024;

/// Serves the endpoint on `listener` until `shutdown` resolves, then lets the requests in
/// progress finish (they are cancelled by the service's shutdown).
pub async fn serve(
    core: Shared,
    listener: impl Into<crate::tls::Listener>,
    policy: Policy,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    use hyper_util::rt::{TokioIo, TokioTimer};
    use hyper_util::service::TowerToHyperService;
    let listener = listener.into();
    let header_timeout = HEADER_TIMEOUT.min(listener.limits().idle_timeout);
    let app = router(core, policy);
    let graceful = hyper_util::server::graceful::GracefulShutdown::new();
    tokio::pin!(shutdown);
    loop {
        let (io, _) = tokio::select! {
            accepted = listener.accept() => accepted,
            () = &mut shutdown => break,
        };
        // every request counts on its connection (see `net`)
        let peer = crate::net::PeerInfo {
            remote: None,
            activity: Arc::clone(io.activity()),
        };
        let service = tower::ServiceBuilder::new()
            .map_response(|r: Response<_>| r.map(axum::body::Body::new))
            .layer(crate::net::TrackLayer)
            .map_request(move |mut r: axum::http::Request<hyper::body::Incoming>| {
                r.extensions_mut().insert(peer.clone());
                r
            })
            .service(app.clone());
        let connection = hyper::server::conn::http1::Builder::new()
            .timer(TokioTimer::new())
            .header_read_timeout(header_timeout)
            .max_buf_size(MAX_HEAD_BYTES)
            .serve_connection(TokioIo::new(io), TowerToHyperService::new(service));
        let connection = graceful.watch(connection);
        tokio::spawn(async move {
            if let Err(e) = connection.await {
                tracing::debug!("http connection: {e}");
            }
        });
    }
    graceful.shutdown().await;
    Ok(())
}

async fn index(State(core): State<Shared>, grant: Option<Extension<Arc<Grant>>>) -> String {
    let mut text = String::from(
        "kbreg SPARQL 1.1 Protocol endpoint\n\n/sparql  every agent as a named graph \
         (read-only)\n",
    );
    let names = core.world().agent_names().into_iter();
    for name in names.filter(|n| crate::auth::grpc::visible(grant.as_deref().map(|g| &**g), n)) {
        text.push_str(&format!(
            "/agents/{name}/sparql  graph <{}>\n",
            agent_graph_iri(&name)
        ));
    }
    text
}

/// `/sparql` (no agent) and `/agents/{name}/sparql`.
async fn endpoint(
    State(core): State<Shared>,
    agent: Option<Path<String>>,
    method: Method,
    uri: Uri,
    headers: HeaderMap,
    grant: Option<Extension<Arc<Grant>>>,
    body: Bytes,
) -> Response {
    let agent = agent.map(|Path(name)| name);
    let op = match protocol::operation(&method, uri.query(), &headers, &body) {
        Ok(op) => op,
        Err(p) => return p.into_response(),
    };
    // the token is checked before the agent is looked up: a token limited to some agents
    // learns nothing of the others, not even whether they exist
    let update = matches!(op, Some(Operation::Update { .. }));
    let grant = grant.as_deref().map(|g| &**g);
    if let Err((status, why)) = crate::auth::http::check(grant, agent.as_deref(), update) {
        return Problem::new(status, why).into_response();
    }
    if let Some(name) = &agent
        && let Err(e) = core.world().agent(name)
    {
        return Problem::from(e).into_response();
    }
    let Some(op) = op else {
        return describe(&core, agent.as_deref(), &uri, &headers);
    };
    let accept = headers
        .get(header::ACCEPT)
        .and_then(|v| v.to_str().ok())
        .map(str::to_string);
    let shared = Arc::clone(&core);
    let work = move |call: &Call| match agent {
        Some(name) => on_agent(&shared, &name, op, accept.as_deref(), call),
        None => on_dataset(&shared, op, accept.as_deref(), call),
    };
    match core.run_call(core.call(None), work).await {
        Ok(Ok(response)) => response,
        Ok(Err(problem)) => problem.into_response(),
        Err(stopped) => Problem::from(stopped).into_response(),
    }
}

/// The service description of the endpoint the request reached.
fn describe(core: &Shared, agent: Option<&str>, uri: &Uri, headers: &HeaderMap) -> Response {
    let host = headers
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .unwrap_or("localhost");
    let endpoint = format!("http://{host}{}", uri.path());
    let graphs: Vec<String> = core
        .world()
        .agent_names()
        .iter()
        .map(|n| agent_graph_iri(n))
        .collect();
    (
        [(header::CONTENT_TYPE, "text/turtle; charset=utf-8")],
        description::service_description(&endpoint, agent, &graphs),
    )
        .into_response()
}

/// A request on one agent (on the blocking pool).
fn on_agent(
    core: &Shared,
    name: &str,
    op: Operation,
    accept: Option<&str>,
    call: &Call,
) -> Result<Response, Problem> {
    let agent = core.world().agent(name)?;
    match op {
        Operation::Query {
            text,
            default_graphs,
            named_graphs,
        } => {
            let kb = agent.snapshot();
            let named = [(agent_graph_iri(name), &*kb)];
            let outcome = sparql::Query::parse(&text)?
                .with_cancel(call.cancel.clone())
                .with_max_bytes(core.config().max_message_bytes)
                .run_graphs(Some(&kb), &named, &default_graphs, &named_graphs)?;
            let mut response = answer(&outcome, accept)?;
            set_version(&mut response, kb.version());
            Ok(response)
        }
        Operation::Update { text, using_graphs } => {
            if !using_graphs.is_empty() {
                return Err(Problem::bad_request(
                    "using-graph-uri / using-named-graph-uri are not supported: an update \
                     reads and writes the agent's own graph",
                ));
            }
            let version = sparql::update_with(&agent, &text, &call.write_options(None))?;
            tracing::debug!(agent = name, version, "sparql update over http");
            let mut response = format!("agent `{name}` at version {version}\n").into_response();
            set_version(&mut response, version);
            Ok(response)
        }
    }
}

/// A request on the dataset of every agent (on the blocking pool).
fn on_dataset(
    core: &Shared,
    op: Operation,
    accept: Option<&str>,
    call: &Call,
) -> Result<Response, Problem> {
    let Operation::Query {
        text,
        default_graphs,
        named_graphs,
    } = op
    else {
        return Err(Problem::new(
            StatusCode::FORBIDDEN,
            "the dataset endpoint /sparql is read-only: send an update to \
             /agents/NAME/sparql, where it changes that agent",
        ));
    };
    let world = core.world();
    // an agent deleted between the listing and the lookup is left out
    let snapshots: Vec<(String, Arc<Snapshot>)> = world
        .agent_names()
        .into_iter()
        .filter_map(|n| Some((agent_graph_iri(&n), world.agent(&n).ok()?.snapshot())))
        .collect();
    let named: Vec<(String, &Snapshot)> =
        snapshots.iter().map(|(g, s)| (g.clone(), &**s)).collect();
    let outcome = sparql::Query::parse(&text)?
        .with_cancel(call.cancel.clone())
        .with_max_bytes(core.config().max_message_bytes)
        .run_graphs(None, &named, &default_graphs, &named_graphs)?;
    answer(&outcome, accept)
}

/// The outcome in the format the `Accept` header picks.
fn answer(outcome: &QueryOutcome, accept: Option<&str>) -> Result<Response, Problem> {
    let Some((format, media_type)) = negotiate::choose(accept, outcome) else {
        return Err(Problem::new(
            StatusCode::NOT_ACCEPTABLE,
            format!(
                "nothing acceptable in `Accept: {}`: this result is offered as {}",
                accept.unwrap_or(""),
                negotiate::on_offer(outcome)
            ),
        ));
    };
    let mut body = Vec::new();
    sparql::write_results(outcome, format, &mut body).map_err(|e| {
        Problem::new(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("cannot write the result as {format}: {e}"),
        )
    })?;
    let content_type = if media_type.starts_with("text/") {
        format!("{media_type}; charset=utf-8")
    } else {
        media_type.to_string()
    };
    Ok((
        [
            (header::CONTENT_TYPE, content_type),
            (header::VARY, "accept".to_string()),
        ],
        body,
    )
        .into_response())
}

/// Names the agent version a response was computed on (`kbreg-version`).
fn set_version(response: &mut Response, version: u64) {
    response
        .headers_mut()
        .insert("kbreg-version", HeaderValue::from(version));
}
