//! `POST /api/kbreg.v1.Reg/ReferStream`: the streaming call in newline-delimited JSON. The
//! body is one `ReferPlanRequest` per line (proto3 JSON mapping; blank lines skipped), read as
//! it arrives; the answer is one `ReferPlanResponse` per line, in order, each sent when it is
//! ready — a planner that sends states as it expands them reads their answers as they come.
//! The first error ends the stream with a last line `{"code": …, "message": "requests[4]: …"}`
//! (the status is 200 by then: the line is the error). A line longer than the server's
//! message limit is an error naming it.

use super::api::{failure, failure_as, is_json};
use crate::auth::Grant;
use crate::service::{Shared, pb, plan};
use axum::body::{Body, Bytes};
use axum::extract::{Extension, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use futures_util::StreamExt as _;
use std::sync::Arc;
use tonic::{Code, Status};

/// The gRPC method this route serves.
const METHOD: &str = "/kbreg.v1.Reg/ReferStream";

/// True for `application/x-ndjson` (and JSON, which one message on one line is).
fn is_ndjson(headers: &HeaderMap) -> bool {
    let media = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.split(';').next())
        .map(str::trim)
        .unwrap_or("");
    media.eq_ignore_ascii_case("application/x-ndjson") || is_json(headers)
}

/// Splits a body into its lines as they arrive: each non-blank line decoded as a request,
/// a line over `limit` bytes (or a body that breaks off) an error.
struct Lines<S> {
    body: S,
    buffer: Vec<u8>,
    /// How much of `buffer` is known to hold no line end.
    scanned: usize,
    limit: usize,
    ended: bool,
}

impl<S> Lines<S>
where
    S: futures_core::Stream<Item = Result<Bytes, axum::Error>> + Unpin,
{
    /// The next complete line (with its end), or what remains at the end of the body.
    async fn next_line(&mut self) -> Option<Result<Vec<u8>, Status>> {
        loop {
            // bytes already looked at hold no line end: each byte is looked at once
            let end = self.buffer[self.scanned..]
                .iter()
                .position(|&b| b == b'\n')
                .map(|at| at + self.scanned);
            self.scanned = end.unwrap_or(self.buffer.len());
            if end.unwrap_or(self.buffer.len()) > self.limit {
                return Some(Err(Status::resource_exhausted(format!(
                    "a line is longer than the message limit ({} bytes)",
                    self.limit
                ))));
            }
            if let Some(end) = end {
                let line: Vec<u8> = self.buffer.drain(..=end).collect();
                self.scanned = 0;
                return Some(Ok(line));
            }
            if self.ended {
                self.scanned = 0;
                let rest = std::mem::take(&mut self.buffer);
                return (!rest.is_empty()).then_some(Ok(rest));
            }
            match self.body.next().await {
                Some(Ok(chunk)) => self.buffer.extend_from_slice(&chunk),
                Some(Err(e)) => {
                    self.ended = true;
                    return Some(Err(Status::cancelled(format!("the body broke off: {e}"))));
                }
                None => self.ended = true,
            }
        }
    }
}

fn decode(line: &[u8]) -> Result<pb::ReferPlanRequest, Status> {
    serde_json::from_slice(line)
        .map_err(|e| Status::invalid_argument(format!("not a kbreg.v1.ReferPlanRequest: {e}")))
}

/// One answer line.
fn line(answer: Result<pb::ReferPlanResponse, Status>) -> Bytes {
    let value = match answer {
        Ok(message) => serde_json::to_value(&message).unwrap_or_else(|e| {
            serde_json::json!({ "code": "INTERNAL", "message": format!("cannot write JSON: {e}") })
        }),
        Err(s) => serde_json::json!({
            "code": super::api::code_name(s.code()),
            "message": crate::service::clip(s.message()),
        }),
    };
    let mut text = value.to_string();
    text.push('\n');
    Bytes::from(text)
}

/// `POST /api/kbreg.v1.Reg/ReferStream`.
pub(super) async fn refer_stream(
    State(core): State<Shared>,
    headers: HeaderMap,
    grant: Option<Extension<Arc<Grant>>>,
    body: Body,
) -> Response {
    if !is_ndjson(&headers) {
        return failure_as(
            StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Code::InvalidArgument,
            "the body must be one JSON request per line: send \
             `Content-Type: application/x-ndjson`",
        );
    }
    let grant = grant.map(|Extension(g)| g);
    if let Some(g) = &grant
        && let Some(role) = crate::auth::grpc::needs(METHOD)
        && let Some(why) = g.role_refusal(role)
    {
        return failure(Code::PermissionDenied, &why);
    }
    let lines = Lines {
        body: body.into_data_stream(),
        buffer: Vec::new(),
        scanned: 0,
        limit: core.config().max_message_bytes,
        ended: false,
    };
    let requests = futures_util::stream::unfold(lines, |mut lines| async move {
        loop {
            match lines.next_line().await? {
                Ok(text) if text.iter().all(u8::is_ascii_whitespace) => continue,
                Ok(text) => return Some((decode(&text), lines)),
                Err(e) => {
                    // nothing is read after a broken line
                    lines.ended = true;
                    lines.buffer.clear();
                    lines.scanned = 0;
                    return Some((Err(e), lines));
                }
            }
        }
    });
    let answers = plan::answers(&core, requests, grant, None)
        .map(|answer| Ok::<_, std::convert::Infallible>(line(answer)));
    (
        [
            (header::CONTENT_TYPE, "application/x-ndjson"),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        Body::from_stream(answers),
    )
        .into_response()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines_of(chunks: &[&'static str], limit: usize) -> Vec<Result<String, String>> {
        let body = futures_util::stream::iter(
            chunks
                .iter()
                .map(|c| Ok::<_, axum::Error>(Bytes::from_static(c.as_bytes())))
                .collect::<Vec<_>>(),
        );
        let mut lines = Lines {
            body,
            buffer: Vec::new(),
            scanned: 0,
            limit,
            ended: false,
        };
        let runtime = tokio::runtime::Builder::new_current_thread()
            .build()
            .unwrap();
        runtime.block_on(async {
            let mut out = Vec::new();
            while let Some(l) = lines.next_line().await {
                let failed = l.is_err();
                out.push(
                    l.map(|b| String::from_utf8(b).unwrap())
                        .map_err(|s| s.message().to_string()),
                );
                if failed {
                    break;
                }
            }
            out
        })
    }

    #[test]
    fn lines_are_cut_where_they_end_not_where_chunks_do() {
        let got = lines_of(&["{\"a\"", ":1}\n{\"b\":2}\n", "{\"c\":3}"], 100);
        let want = ["{\"a\":1}\n", "{\"b\":2}\n", "{\"c\":3}"];
        assert_eq!(got, want.map(|w| Ok(w.to_string())));
    }

    #[test]
    fn a_line_over_the_limit_is_an_error() {
        let got = lines_of(&["{\"a\":1}\n", "0123456789", "0123456789"], 12);
        assert_eq!(got[0], Ok("{\"a\":1}\n".to_string()));
        assert!(got[1].as_ref().unwrap_err().contains("12 bytes"), "{got:?}");
        // a long line that arrives with its end in one chunk is too long all the same
        let got = lines_of(&["{\"a\":1}\n01234567890123456789\n{\"b\":2}\n"], 12);
        assert_eq!(got.len(), 2, "{got:?}");
        assert!(got[1].as_ref().unwrap_err().contains("12 bytes"), "{got:?}");
    }
}
