//! Protocol errors: an HTTP status and a plain-text message (the parser's, for a malformed
//! query or update).
//!
//! | cause | status |
//! |---|---|
//! | malformed query or update (the parser's message, with its position), unsupported SPARQL, bad parameters, bad graph IRI, a refused change | 400 |
//! | the dataset endpoint asked to update | 403 |
//! | unknown agent, unknown path | 404 |
//! | a method the endpoint does not take | 405 |
//! | no acceptable result format | 406 |
//! | a version conflict, an agent name taken | 409 |
//! | a body over the size limit | 413 |
//! | a missing or wrong `Content-Type`, a charset other than UTF-8 | 415 |
//! | a bug (a panic in the library) | 500 |
//! | work stopped at the time limit or by shutdown, no thread for a heavy request | 503 |
//! | a result, or an update's changes, over the server's limit | 507 |

use crate::service::Stopped;
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use kbreg_core::KbError;
use kbreg_core::sparql::SparqlError;

/// A request the endpoint cannot answer, and why.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Problem {
    /// The status to answer with.
    pub status: StatusCode,
    /// What went wrong, for people.
    pub message: String,
    /// Seconds after which the client may try again (`Retry-After`), for a busy server.
    pub retry_after: Option<u32>,
}

impl Problem {
    /// A problem with a status; the message is cut to 2 KiB (it may quote the request).
    pub(super) fn new(status: StatusCode, message: impl Into<String>) -> Problem {
        const MAX: usize = 2048;
        let mut message = message.into();
        if message.len() > MAX {
            let mut at = MAX;
            while !message.is_char_boundary(at) {
                at -= 1;
            }
            message.truncate(at);
            message.push('…');
        }
        Problem {
            status,
            message,
            retry_after: None,
        }
    }

    /// 400 Bad Request.
    pub(super) fn bad_request(message: impl Into<String>) -> Problem {
        Problem::new(StatusCode::BAD_REQUEST, message)
    }

    /// 415 Unsupported Media Type.
    pub(super) fn media_type(message: impl Into<String>) -> Problem {
        Problem::new(StatusCode::UNSUPPORTED_MEDIA_TYPE, message)
    }
}

impl From<KbError> for Problem {
    fn from(e: KbError) -> Problem {
        let status = match &e {
            KbError::UnknownAgent(_) | KbError::UnknownEntity { .. } => StatusCode::NOT_FOUND,
            KbError::AmbiguousName { .. } => StatusCode::BAD_REQUEST,
            KbError::AgentExists(_) | KbError::VersionConflict { .. } => StatusCode::CONFLICT,
            KbError::BadAgentName(_) | KbError::BadStatement { .. } | KbError::Load { .. } => {
                StatusCode::BAD_REQUEST
            }
            KbError::Cancelled(_) | KbError::TooLate(_) | KbError::Journal(_) => {
                StatusCode::SERVICE_UNAVAILABLE
            }
        };
        Problem::new(status, e.to_string())
    }
}

impl From<Stopped> for Problem {
    fn from(stopped: Stopped) -> Problem {
        match stopped {
            Stopped::Deadline(limit) => Problem::new(
                StatusCode::SERVICE_UNAVAILABLE,
                format!(
                    "the request ran longer than the server's limit ({} s, `--query-timeout`) \
                     and was stopped; nothing was applied",
                    limit.as_secs_f64()
                ),
            ),
            Stopped::ShuttingDown => Problem::new(
                StatusCode::SERVICE_UNAVAILABLE,
                "the server is shutting down",
            ),
            Stopped::Busy(limits) => Problem {
                retry_after: Some(1),
                ..Problem::new(
                    StatusCode::SERVICE_UNAVAILABLE,
                    crate::service::busy(limits),
                )
            },
            Stopped::Crashed(what) => Problem::new(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("internal error: the request {what} (a bug, logged by the server)"),
            ),
        }
    }
}

impl From<SparqlError> for Problem {
    fn from(e: SparqlError) -> Problem {
        match e {
            SparqlError::Kb(k) => k.into(),
            e if e.is_cancelled() => Problem::new(
                StatusCode::SERVICE_UNAVAILABLE,
                "the request was cancelled (the server is stopping)",
            ),
            // the request is fine, but what it asks for is more than the server holds
            e @ (SparqlError::TooLarge { .. } | SparqlError::TooManyChanges { .. }) => {
                Problem::new(StatusCode::INSUFFICIENT_STORAGE, e.to_string())
            }
            e @ SparqlError::Resources(_) => {
                Problem::new(StatusCode::SERVICE_UNAVAILABLE, e.to_string())
            }
            other => Problem::bad_request(other.to_string()),
        }
    }
}

impl IntoResponse for Problem {
    fn into_response(self) -> Response {
        let mut body = self.message;
        body.push('\n');
        let mut response = (
            self.status,
            [(header::CONTENT_TYPE, "text/plain; charset=utf-8")],
            body,
        )
            .into_response();
        if let Some(seconds) = self.retry_after {
            response
                .headers_mut()
                .insert(header::RETRY_AFTER, seconds.into());
        }
        response
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_errors_become_statuses() {
        let p: Problem = KbError::UnknownAgent("nobody".into()).into();
        assert_eq!(p.status, StatusCode::NOT_FOUND);
        assert_eq!(p.message, "unknown agent `nobody`");
        let world = kbreg_core::World::new();
        let kb = world.create_agent("a").unwrap().snapshot();
        let err = kbreg_core::sparql::query(&kb, "SELECT ?x WHERE {").unwrap_err();
        assert!(matches!(err, SparqlError::Syntax(_)), "{err:?}");
        let p: Problem = err.into();
        assert_eq!(p.status, StatusCode::BAD_REQUEST);
        assert!(p.message.contains("at line 1, column 18"), "{}", p.message);
        let p: Problem = SparqlError::Kb(KbError::VersionConflict {
            agent: "a".into(),
            expected: 1,
            actual: 2,
        })
        .into();
        assert_eq!(p.status, StatusCode::CONFLICT);
        let p: Problem = SparqlError::TooLarge { limit: 10 }.into();
        assert_eq!(p.status, StatusCode::INSUFFICIENT_STORAGE);
        assert!(p.message.contains("add a LIMIT"), "{}", p.message);
    }
}
