//! Access control on the SPARQL endpoint: a middleware authenticates every request
//! (`Authorization: Bearer TOKEN`, else 401 with `WWW-Authenticate: Bearer`) and hands the
//! grant to the endpoint in the request's extensions; the endpoint checks it against what the
//! request turns out to be ([`check`]: a query needs `read`, an update `write`, on an agent the
//! token may touch) once it has read it, else 403.

use super::{Access, Denied, Grant, Role};
use axum::extract::{Request, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::sync::Arc;

/// The middleware: 401 without a valid token; the grant (if any) goes into the extensions.
pub async fn authenticate(
    State(access): State<Arc<Access>>,
    mut request: Request,
    next: Next,
) -> Response {
    let value = request
        .headers()
        .get(header::AUTHORIZATION)
        .map(HeaderValue::as_bytes);
    match access.authenticate(value) {
        Ok(Some(grant)) => {
            request.extensions_mut().insert(grant);
            next.run(request).await
        }
        Ok(None) => next.run(request).await,
        Err(Denied::Unauthenticated(why) | Denied::Forbidden(why)) => {
            let mut response = (StatusCode::UNAUTHORIZED, format!("{why}\n")).into_response();
            response.headers_mut().insert(
                header::WWW_AUTHENTICATE,
                HeaderValue::from_static("Bearer realm=\"kbreg\""),
            );
            response
        }
    }
}

/// Why a request may not be served (403 and a message), if it may not: an update needs the
/// write role; a request on the dataset (every agent) needs a token that is not limited to
/// some agents.
pub fn check(
    grant: Option<&Grant>,
    agent: Option<&str>,
    update: bool,
) -> Result<(), (StatusCode, String)> {
    let Some(grant) = grant else { return Ok(()) };
    let role = if update { Role::Write } else { Role::Read };
    let why = grant.role_refusal(role).or_else(|| match agent {
        Some(agent) => grant.agent_refusal([agent]),
        None => grant.agents.is_some().then(|| {
            format!(
                "token `{}` is limited to some agents: query /agents/NAME/sparql",
                grant.name
            )
        }),
    });
    match why {
        Some(why) => {
            tracing::info!(token = %grant.name, "http request refused: {why}");
            Err((StatusCode::FORBIDDEN, why))
        }
        None => Ok(()),
    }
}
