//! What every HTTP request passes before it reaches the endpoint: the `Host` it names must be
//! one this server answers to (DNS rebinding: a web page that resolves its own name to
//! 127.0.0.1 must not reach a loopback endpoint), a browser's cross-origin request is refused
//! (a form on any web page could otherwise `POST update=…` to the loopback endpoint), and so
//! is a browser's request that names no `Origin` where the browser itself says it comes from
//! another site (`Sec-Fetch-Site`, as an `<img src>` GET does) or that a page could have
//! sent as a form (a `POST` of a form's content type from a client that shows a browser's
//! marks: `Sec-Fetch-*`, `Referer`, a `Mozilla/` user agent); SPARQL clients, which send none
//! of them, are served. The whole request, body included, must complete within the server's
//! time limit.

use super::error::Problem;
use axum::extract::{Request, State};
use axum::http::{StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use std::time::Duration;

/// Which `Host` and `Origin` values the endpoint accepts.
#[derive(Debug, Clone)]
pub struct Policy {
    /// Host names (without port) accepted besides the loopback ones; empty and `public`:
    /// any host.
    pub hosts: Vec<String>,
    /// True when the endpoint listens beyond loopback.
    pub public: bool,
    /// Origins (`scheme://host[:port]`) whose browser requests are accepted besides the
    /// endpoint's own.
    pub origins: Vec<String>,
    /// The longest a request may take, reading its body included.
    pub timeout: Duration,
}

impl Policy {
    fn host_allowed(&self, host: &str) -> bool {
        let name = host_name(host);
        is_loopback_name(name)
            || self.hosts.iter().any(|h| h.eq_ignore_ascii_case(name))
            || (self.public && self.hosts.is_empty())
    }

    /// Same origin (the `Origin`'s authority is the request's `Host`), or listed.
    fn origin_allowed(&self, origin: &str, host: &str) -> bool {
        let authority = origin
            .split_once("://")
            .map_or(origin, |(_, rest)| rest)
            .trim_end_matches('/');
        authority.eq_ignore_ascii_case(host)
            || self
                .origins
                .iter()
                .any(|o| o.trim_end_matches('/').eq_ignore_ascii_case(origin))
    }
}

/// `host[:port]` without the port; IPv6 literals keep their brackets.
fn host_name(host: &str) -> &str {
    if host.starts_with('[') {
        return host
            .split_once(']')
            .map_or(host, |(h, _)| &host[..=h.len()]);
    }
    host.rsplit_once(':').map_or(host, |(h, _)| h)
}

fn is_loopback_name(name: &str) -> bool {
    name.eq_ignore_ascii_case("localhost")
        || name == "[::1]"
        || name
            .parse::<std::net::Ipv4Addr>()
            .is_ok_and(|ip| ip.is_loopback())
}

/// The middleware (see the module's documentation).
pub(super) async fn guard(
    State(policy): State<Arc<Policy>>,
    request: Request,
    next: Next,
) -> Response {
    let headers = request.headers();
    let host = headers
        .get(header::HOST)
        .and_then(|h| h.to_str().ok())
        .or_else(|| request.uri().authority().map(|a| a.as_str()));
    let Some(host) = host.map(str::to_string) else {
        return Problem::bad_request("the request names no Host").into_response();
    };
    if !policy.host_allowed(&host) {
        return Problem::new(
            StatusCode::MISDIRECTED_REQUEST,
            format!(
                "this endpoint does not answer for Host `{}` (start the server with \
                 --http-allow-host to add a name)",
                crate::service::clip(&host)
            ),
        )
        .into_response();
    }
    if let Some(origin) = headers.get(header::ORIGIN).and_then(|o| o.to_str().ok())
        && !policy.origin_allowed(origin, &host)
    {
        return Problem::new(
            StatusCode::FORBIDDEN,
            format!(
                "cross-origin requests are refused (Origin `{}`; start the server with \
                 --http-allow-origin to accept one)",
                crate::service::clip(origin)
            ),
        )
        .into_response();
    }
    if headers.get(header::ORIGIN).is_none()
        && let Some(why) = browser_request_without_origin(&request)
    {
        return Problem::new(
            StatusCode::FORBIDDEN,
            format!(
                "a browser's {why} without `Origin` is refused (a web page could send it; \
                 SPARQL clients send no browser headers)"
            ),
        )
        .into_response();
    }
    match tokio::time::timeout(policy.timeout, next.run(request)).await {
        Ok(response) => response,
        Err(_) => Problem::new(
            StatusCode::REQUEST_TIMEOUT,
            format!(
                "the request did not complete within {} s (its body, or its work, took too long)",
                policy.timeout.as_secs_f64()
            ),
        )
        .into_response(),
    }
}

/// What a request without `Origin` is, when a browser sent it on a page's behalf: a
/// cross-site request (the browser's own `Sec-Fetch-Site`), or a form's `POST` from a client
/// with a browser's marks. `None` for every other request.
fn browser_request_without_origin(request: &Request) -> Option<&'static str> {
    let headers = request.headers();
    let text = |name: &str| headers.get(name).and_then(|v| v.to_str().ok());
    if let Some(site) = text("sec-fetch-site")
        && !site.eq_ignore_ascii_case("same-origin")
        && !site.eq_ignore_ascii_case("none")
    {
        return Some("cross-site request");
    }
    let browser = headers.contains_key("sec-fetch-mode")
        || headers.contains_key("sec-fetch-site")
        || headers.contains_key(header::REFERER)
        || text("user-agent").is_some_and(|ua| ua.starts_with("Mozilla/"));
    let form_type = text("content-type").is_some_and(|t| {
        let t = t.split(';').next().unwrap_or("").trim();
        [
            "application/x-www-form-urlencoded",
            "multipart/form-data",
            "text/plain",
        ]
        .iter()
        .any(|f| t.eq_ignore_ascii_case(f))
    });
    (request.method() == axum::http::Method::POST && form_type && browser).then_some("form POST")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn policy(public: bool, hosts: &[&str]) -> Policy {
        Policy {
            hosts: hosts.iter().map(|h| h.to_string()).collect(),
            public,
            origins: vec!["https://planner.example".into()],
            timeout: Duration::from_secs(1),
        }
    }

    #[test]
    fn loopback_endpoints_answer_only_loopback_names() {
        let p = policy(false, &[]);
        for ok in [
            "localhost",
            "localhost:7878",
            "127.0.0.1:7878",
            "[::1]:7878",
            "LOCALHOST",
        ] {
            assert!(p.host_allowed(ok), "{ok}");
        }
        for bad in [
            "evil.example",
            "evil.example:7878",
            "127.0.0.1.evil.example",
        ] {
            assert!(!p.host_allowed(bad), "{bad}");
        }
        assert!(policy(false, &["robot.local"]).host_allowed("robot.local:7878"));
        assert!(policy(true, &[]).host_allowed("anything:1"));
        assert!(!policy(true, &["robot.local"]).host_allowed("anything:1"));
    }

    #[test]
    fn only_same_or_listed_origins() {
        let p = policy(false, &[]);
        assert!(p.origin_allowed("http://127.0.0.1:7878", "127.0.0.1:7878"));
        assert!(p.origin_allowed("https://planner.example", "127.0.0.1:7878"));
        assert!(!p.origin_allowed("http://evil.example", "127.0.0.1:7878"));
        assert!(!p.origin_allowed("null", "127.0.0.1:7878"));
    }
}
