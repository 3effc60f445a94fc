//! The JSON API of the HTTP listener, which the workbench page speaks (and any script may):
//!
//! - `POST /api/kbreg.v1.SERVICE/METHOD` — a unary gRPC call in the proto3 JSON mapping
//!   (`/api/kbreg.v1.Reg/Refer` with `{"agent":"human_0","target":"C2"}`), answered by the
//!   method a gRPC call reaches ([`crate::service::json`]), with the time it took in a
//!   `Server-Timing` header;
//! - `GET /api/prefixes` — the prefixes queries know without declaring them, and those the
//!   loaded documents declared;
//! - `GET /api/events` — server-sent events: the agents and their versions, sent at once and
//!   again whenever one changes (a write, a new or deleted agent), so that a page follows
//!   what planners and perception do.
//!
//! The listener's guard and authentication come first; a call needs the role its gRPC method
//! needs, and its agents are checked as on gRPC. Errors are JSON, `{"code": "INVALID_ARGUMENT",
//! "message": "target: is empty"}`, with the HTTP status of the gRPC code.

use super::error::Problem;
use crate::auth::Grant;
use crate::service::Shared;
use crate::service::json::{self, JsonError};
use axum::body::{Body, Bytes};
use axum::extract::{Extension, Path, State};
use axum::http::{HeaderMap, HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tonic::Code;

/// The HTTP status of a gRPC code (as gRPC–HTTP gateways map them).
fn status_of(code: Code) -> StatusCode {
    match code {
        Code::Ok => StatusCode::OK,
        Code::InvalidArgument | Code::OutOfRange => StatusCode::BAD_REQUEST,
        Code::Unauthenticated => StatusCode::UNAUTHORIZED,
        Code::PermissionDenied => StatusCode::FORBIDDEN,
        Code::NotFound => StatusCode::NOT_FOUND,
        Code::AlreadyExists | Code::Aborted | Code::FailedPrecondition => StatusCode::CONFLICT,
        Code::ResourceExhausted => StatusCode::TOO_MANY_REQUESTS,
        Code::Unimplemented => StatusCode::NOT_IMPLEMENTED,
        Code::DeadlineExceeded | Code::Cancelled | Code::Unavailable => {
            StatusCode::SERVICE_UNAVAILABLE
        }
        Code::Unknown | Code::Internal | Code::DataLoss => StatusCode::INTERNAL_SERVER_ERROR,
    }
}

/// The gRPC code's name as the proto3 JSON mapping writes it.
pub(super) fn code_name(code: Code) -> &'static str {
    match code {
        Code::Ok => "OK",
        Code::Cancelled => "CANCELLED",
        Code::Unknown => "UNKNOWN",
        Code::InvalidArgument => "INVALID_ARGUMENT",
        Code::DeadlineExceeded => "DEADLINE_EXCEEDED",
        Code::NotFound => "NOT_FOUND",
        Code::AlreadyExists => "ALREADY_EXISTS",
        Code::PermissionDenied => "PERMISSION_DENIED",
        Code::ResourceExhausted => "RESOURCE_EXHAUSTED",
        Code::FailedPrecondition => "FAILED_PRECONDITION",
        Code::Aborted => "ABORTED",
        Code::OutOfRange => "OUT_OF_RANGE",
        Code::Unimplemented => "UNIMPLEMENTED",
        Code::Internal => "INTERNAL",
        Code::Unavailable => "UNAVAILABLE",
        Code::DataLoss => "DATA_LOSS",
        Code::Unauthenticated => "UNAUTHENTICATED",
    }
}

/// A JSON error answer with the status of its code.
pub(super) fn failure(code: Code, message: &str) -> Response {
    failure_as(status_of(code), code, message)
}

/// A JSON error answer: `{"code": …, "message": …}`, the message clipped.
pub(super) fn failure_as(status: StatusCode, code: Code, message: &str) -> Response {
    let problem = Problem::new(status, message);
    let body = serde_json::json!({ "code": code_name(code), "message": problem.message });
    (
        problem.status,
        [(header::CONTENT_TYPE, "application/json")],
        body.to_string(),
    )
        .into_response()
}

/// True when the request says its body is JSON (UTF-8, the only charset JSON has).
pub(super) fn is_json(headers: &HeaderMap) -> bool {
    let Some(value) = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
    else {
        return false;
    };
    let mut parts = value.split(';').map(str::trim);
    let media = parts.next().unwrap_or("");
    media.eq_ignore_ascii_case("application/json")
        && parts.all(|p| {
            p.split_once('=').is_none_or(|(k, v)| {
                !k.trim().eq_ignore_ascii_case("charset")
                    || v.trim().trim_matches('"').eq_ignore_ascii_case("utf-8")
            })
        })
}

/// `POST /api/{service}/{method}`.
pub(super) async fn call(
    State(core): State<Shared>,
    Path((service, method)): Path<(String, String)>,
    headers: HeaderMap,
    grant: Option<Extension<Arc<Grant>>>,
    body: Bytes,
) -> Response {
    let Some(service) = service.strip_prefix("kbreg.v1.") else {
        return failure(
            Code::NotFound,
            &format!(
                "no such API `{}`: calls are /api/kbreg.v1.SERVICE/METHOD",
                crate::service::clip(&service)
            ),
        );
    };
    let name = format!("{service}/{method}");
    if !json::METHODS.contains(&name.as_str()) {
        return failure(
            Code::NotFound,
            &format!(
                "no unary method kbreg.v1.{} (the JSON API has {})",
                crate::service::clip(&name),
                json::METHODS.join(", ")
            ),
        );
    }
    if !is_json(&headers) {
        return failure_as(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Code::InvalidArgument,
            "the body must be JSON: send `Content-Type: application/json`",
        );
    }
    let grant = grant.map(|Extension(g)| g);
    if let Some(g) = &grant
        && let Some(role) = crate::auth::grpc::needs(&format!("/kbreg.v1.{name}"))
        && let Some(why) = g.role_refusal(role)
    {
        tracing::info!(token = %g.name, method = %name, "json call refused: {why}");
        return failure(Code::PermissionDenied, &why);
    }
    let started = Instant::now();
    let outcome = json::call(&core, &name, &body, grant).await;
    let took = started.elapsed();
    let mut response = match outcome {
        Ok(answer) => ([(header::CONTENT_TYPE, "application/json")], answer).into_response(),
        Err(JsonError::Status(s)) => failure(s.code(), s.message()),
        Err(JsonError::Body(why)) => failure(
            Code::InvalidArgument,
            &format!("the body is not a kbreg.v1.{name} request: {why}"),
        ),
        Err(JsonError::UnknownMethod(m)) => {
            failure(Code::NotFound, &format!("no unary method kbreg.v1.{m}"))
        }
    };
    if let Ok(timing) = HeaderValue::from_str(&format!("call;dur={:.3}", took.as_secs_f64() * 1e3))
    {
        response.headers_mut().insert("server-timing", timing);
    }
    response
}

/// `GET /api/prefixes`: `{"known": {"rdf": IRI, …}, "declared": {"dul": IRI, …}}` — the
/// prefixes every query knows, and those loaded documents declared (a query must declare
/// these).
pub(super) async fn prefixes(State(core): State<Shared>) -> Response {
    let known: serde_json::Map<String, serde_json::Value> = kbreg_core::vocab::PREFIXES
        .iter()
        .map(|(p, ns)| (p.to_string(), (*ns).into()))
        .collect();
    let declared: serde_json::Map<String, serde_json::Value> = core
        .world()
        .terms()
        .prefixes()
        .into_iter()
        .filter(|(p, _)| !known.contains_key(p))
        .map(|(p, ns)| (p, ns.into()))
        .collect();
    let body = serde_json::json!({ "known": known, "declared": declared });
    (
        [(header::CONTENT_TYPE, "application/json")],
        body.to_string(),
    )
        .into_response()
}

/// How often the event stream looks at the agents' versions.
const EVENT_POLL: Duration = Duration::from_millis(250);

/// The longest the event stream stays silent (a comment line keeps idle-timeouts away).
const EVENT_KEEPALIVE: Duration = Duration::from_secs(15);

/// The agents a grant may see, with their versions, sorted by name.
fn versions(core: &Shared, grant: Option<&Grant>) -> Vec<(String, u64)> {
    let world = core.world();
    world
        .agent_names()
        .into_iter()
        .filter(|n| crate::auth::grpc::visible(grant, n))
        .filter_map(|n| {
            let version = world.agent(&n).ok()?.version();
            Some((n, version))
        })
        .collect()
}

/// One `agents` event.
fn agents_event(agents: &[(String, u64)]) -> Bytes {
    let list: Vec<serde_json::Value> = agents
        .iter()
        .map(|(name, version)| serde_json::json!({ "name": name, "version": version }))
        .collect();
    let data = serde_json::json!({ "agents": list });
    Bytes::from(format!("event: agents\ndata: {data}\n\n"))
}

/// `GET /api/events`: an `agents` event now and after every change; ends at shutdown.
pub(super) async fn events(
    State(core): State<Shared>,
    grant: Option<Extension<Arc<Grant>>>,
) -> Response {
    struct Watch {
        core: Shared,
        grant: Option<Arc<Grant>>,
        last: Option<Vec<(String, u64)>>,
        silent: Duration,
    }
    let start = Watch {
        core,
        grant: grant.map(|Extension(g)| g),
        last: None,
        silent: Duration::ZERO,
    };
    let stream = futures_util::stream::unfold(start, |mut w| async move {
        loop {
            if w.core.is_shutting_down() {
                return None;
            }
            let now = versions(&w.core, w.grant.as_deref());
            if w.last.as_ref() != Some(&now) {
                let event = agents_event(&now);
                w.last = Some(now);
                w.silent = Duration::ZERO;
                return Some((Ok::<_, std::convert::Infallible>(event), w));
            }
            if w.silent >= EVENT_KEEPALIVE {
                w.silent = Duration::ZERO;
                return Some((Ok(Bytes::from_static(b": still here\n\n")), w));
            }
            tokio::time::sleep(EVENT_POLL).await;
            w.silent += EVENT_POLL;
        }
    });
    (
        [
            (header::CONTENT_TYPE, "text/event-stream"),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        Body::from_stream(stream),
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_bodies_are_recognised_by_their_content_type() {
        let with = |v: &str| {
            let mut h = HeaderMap::new();
            h.insert(header::CONTENT_TYPE, HeaderValue::from_str(v).unwrap());
            is_json(&h)
        };
        assert!(with("application/json"));
        assert!(with("Application/JSON; charset=UTF-8"));
        assert!(!with("application/json; charset=latin1"));
        assert!(!with("text/plain"));
        assert!(!with("application/x-www-form-urlencoded"));
        assert!(!is_json(&HeaderMap::new()));
    }

    #[test]
    fn grpc_codes_become_http_statuses() {
        assert_eq!(status_of(Code::InvalidArgument), StatusCode::BAD_REQUEST);
        assert_eq!(status_of(Code::NotFound), StatusCode::NOT_FOUND);
        assert_eq!(status_of(Code::FailedPrecondition), StatusCode::CONFLICT);
        assert_eq!(status_of(Code::PermissionDenied), StatusCode::FORBIDDEN);
        assert_eq!(
            status_of(Code::DeadlineExceeded),
            StatusCode::SERVICE_UNAVAILABLE
        );
        assert_eq!(code_name(Code::InvalidArgument), "INVALID_ARGUMENT");
    }
}
