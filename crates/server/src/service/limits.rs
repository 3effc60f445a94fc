//! Size limits and the corrections a response gets on its way out.
//!
//! Requests and answers are bounded by `Config::max_message_bytes`. tonic reports an
//! oversized message as `OUT_OF_RANGE`, where the gRPC specification asks for
//! `RESOURCE_EXHAUSTED`, and a request that is not valid protobuf as `INTERNAL`, where it is the
//! client's `INVALID_ARGUMENT`: the layer of this module corrects both codes (the messages are
//! kept). It also clips every status message to [`MAX_MESSAGE`] bytes: an error quoting a
//! megabyte-long name would otherwise exceed the client's header limit, and the client would
//! see only a reset stream. Answers that the services build are checked with [`check_answer`].

use tonic::Status;
use tonic::codegen::http;

/// The longest status message sent (percent-encoded), in bytes.
pub(super) const MAX_MESSAGE: usize = 2048;

fn correct(mut res: http::Response<tonic::body::Body>) -> http::Response<tonic::body::Body> {
    let headers = res.headers_mut();
    let message = headers
        .get("grpc-message")
        .and_then(|m| m.to_str().ok())
        .map(|m| m.replace("%20", " "))
        .unwrap_or_default();
    let code = headers.get("grpc-status").and_then(|s| s.to_str().ok());
    let corrected = match code {
        Some("11") if message.contains("decoded message length too large") => Some("8"),
        Some("13") if message.contains("failed to decode Protobuf message") => Some("3"),
        _ => None,
    };
    if let Some(code) = corrected {
        headers.insert("grpc-status", http::HeaderValue::from_static(code));
    }
    if let Some(clipped) = headers
        .get("grpc-message")
        .and_then(|m| clip_encoded(m.as_bytes()))
    {
        headers.insert("grpc-message", clipped);
    }
    res
}

/// A percent-encoded message cut to [`MAX_MESSAGE`] bytes (never inside an escape), with an
/// encoded "…" after it; `None` when it is short enough.
fn clip_encoded(message: &[u8]) -> Option<http::HeaderValue> {
    if message.len() <= MAX_MESSAGE {
        return None;
    }
    let mut end = MAX_MESSAGE;
    // an escape is `%XX`: do not cut one in two
    for back in 1..=2 {
        if message[end - back] == b'%' {
            end -= back;
            break;
        }
    }
    let mut clipped = message[..end].to_vec();
    clipped.extend_from_slice(b"%E2%80%A6");
    http::HeaderValue::from_bytes(&clipped).ok()
}

/// The layer that corrects codes and clips messages (see the module's documentation).
pub(super) fn response_layer() -> tower::util::MapResponseLayer<
    fn(http::Response<tonic::body::Body>) -> http::Response<tonic::body::Body>,
> {
    tower::util::MapResponseLayer::new(correct)
}

/// `RESOURCE_EXHAUSTED` when an answer would exceed the message limit.
pub(super) fn check_answer(encoded_len: usize, max: usize, hint: &str) -> Result<(), Status> {
    if encoded_len > max {
        Err(Status::resource_exhausted(format!(
            "the answer is {encoded_len} bytes, over the server's limit of {max} bytes; {hint}"
        )))
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_messages_are_clipped_outside_escapes() {
        assert!(clip_encoded(b"short").is_none());
        let long = "a%20".repeat(1000);
        let clipped = clip_encoded(long.as_bytes()).unwrap();
        let text = clipped.to_str().unwrap();
        assert!(text.len() <= MAX_MESSAGE + 9);
        assert!(text.ends_with("%E2%80%A6"));
        let body = &text[..text.len() - 9];
        assert!(
            !body.ends_with('%') && !body[..body.len() - 1].ends_with('%'),
            "{body}"
        );
    }
}
