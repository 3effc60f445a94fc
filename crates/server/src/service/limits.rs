//! Size limits. Requests and answers are bounded by `Config::max_message_bytes`; tonic reports
//! an oversized message as `OUT_OF_RANGE`, where the gRPC specification asks for
//! `RESOURCE_EXHAUSTED`: this layer corrects the code (the message, which gives the size and
//! the limit, is kept). Answers that the services build are checked with [`check_answer`].

use tonic::Status;
use tonic::codegen::http;

fn correct(mut res: http::Response<tonic::body::Body>) -> http::Response<tonic::body::Body> {
    let headers = res.headers_mut();
    let oversized = headers.get("grpc-status").is_some_and(|s| s == "11")
        && headers
            .get("grpc-message")
            .and_then(|m| m.to_str().ok())
            .is_some_and(|m| {
                m.replace("%20", " ")
                    .contains("decoded message length too large")
            });
    if oversized {
        headers.insert("grpc-status", http::HeaderValue::from_static("8"));
    }
    res
}

/// The layer that reports oversized requests as `RESOURCE_EXHAUSTED`.
pub fn size_errors_layer() -> tower::util::MapResponseLayer<
    fn(http::Response<tonic::body::Body>) -> http::Response<tonic::body::Body>,
> {
    tower::util::MapResponseLayer::new(correct)
}

/// `RESOURCE_EXHAUSTED` when an answer would exceed the message limit.
pub fn check_answer(encoded_len: usize, max: usize, hint: &str) -> Result<(), Status> {
    if encoded_len > max {
        Err(Status::resource_exhausted(format!(
            "the answer is {encoded_len} bytes, over the server's limit of {max} bytes; {hint}"
        )))
    } else {
        Ok(())
    }
}
