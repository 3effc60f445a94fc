//! A minimal HTTP/1.1 client for the listener's tests: a request line, a few headers,
//! `Connection: close`, read to the end, chunked bodies decoded — no client library needed
//! for loopback requests.

use super::Server;
use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::Duration;

/// The HTTP listener's address of a server started with it.
pub(crate) fn http_addr(s: &Server) -> &str {
    s.http.as_deref().expect("started with --http")
}

impl Server {
    /// One request to the HTTP listener.
    pub(crate) fn request(
        &self,
        method: &str,
        target: &str,
        headers: &[(&str, &str)],
        body: &[u8],
    ) -> Reply {
        request(http_addr(self), method, target, headers, body)
    }

    /// A GET, with an `Accept` when given.
    pub(crate) fn get(&self, target: &str, accept: Option<&str>) -> Reply {
        let headers: Vec<(&str, &str)> = accept.map(|a| ("Accept", a)).into_iter().collect();
        self.request("GET", target, &headers, b"")
    }

    /// A POST of `body` as `content_type`.
    pub(crate) fn post(&self, target: &str, content_type: &str, body: &str) -> Reply {
        self.request(
            "POST",
            target,
            &[("Content-Type", content_type)],
            body.as_bytes(),
        )
    }
}

/// An HTTP answer.
#[derive(Debug)]
pub(crate) struct Reply {
    /// The status code.
    pub status: u16,
    /// The headers, as received.
    pub headers: Vec<(String, String)>,
    /// The body (chunks joined).
    pub body: String,
}

impl Reply {
    /// The first header named `name` (any case).
    pub(crate) fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }

    /// The media type of the body, without parameters.
    pub(crate) fn content_type(&self) -> &str {
        self.header("content-type")
            .unwrap_or("")
            .split(';')
            .next()
            .unwrap_or("")
    }

    /// The boolean of a SPARQL JSON answer.
    pub(crate) fn boolean(&self) -> bool {
        assert_eq!(self.status, 200, "{self:?}");
        assert_eq!(self.content_type(), "application/sparql-results+json");
        match (
            self.body.contains("\"boolean\":true"),
            self.body.contains("\"boolean\":false"),
        ) {
            (true, false) => true,
            (false, true) => false,
            _ => panic!("not a boolean answer: {}", self.body),
        }
    }
}

/// One request on a connection of its own (`Connection: close`), read to the end.
pub(crate) fn request(
    addr: &str,
    method: &str,
    target: &str,
    headers: &[(&str, &str)],
    body: &[u8],
) -> Reply {
    let mut stream = TcpStream::connect(addr).expect("connects");
    stream
        .set_read_timeout(Some(Duration::from_secs(30)))
        .unwrap();
    let mut head = format!("{method} {target} HTTP/1.1\r\nConnection: close\r\n");
    if !headers.iter().any(|(k, _)| k.eq_ignore_ascii_case("host")) {
        head.push_str(&format!("Host: {addr}\r\n"));
    }
    for (k, v) in headers {
        head.push_str(&format!("{k}: {v}\r\n"));
    }
    if !body.is_empty() || method == "POST" {
        head.push_str(&format!("Content-Length: {}\r\n", body.len()));
    }
    head.push_str("\r\n");
    stream.write_all(head.as_bytes()).unwrap();
    // a server refusing the body (413) may answer and close before reading all of it
    let _ = stream.write_all(body);
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).expect("reads the answer");
    let text = String::from_utf8(raw).expect("a UTF-8 answer");
    let (head, body) = text.split_once("\r\n\r\n").expect("a header block");
    let mut lines = head.split("\r\n");
    let status = lines
        .next()
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|s| s.parse().ok())
        .expect("a status line");
    let headers: Vec<(String, String)> = lines
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
        .collect();
    let chunked = headers
        .iter()
        .any(|(k, v)| k.eq_ignore_ascii_case("transfer-encoding") && v.contains("chunked"));
    let body = if chunked {
        dechunk(body)
    } else {
        body.to_string()
    };
    Reply {
        status,
        headers,
        body,
    }
}

fn dechunk(mut body: &str) -> String {
    let mut out = String::new();
    while let Some((size, rest)) = body.split_once("\r\n") {
        let n = usize::from_str_radix(size.trim(), 16).expect("a chunk size");
        if n == 0 {
            break;
        }
        out.push_str(&rest[..n]);
        body = &rest[n + 2..];
    }
    out
}
