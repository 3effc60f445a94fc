//! The SPARQL 1.1 Protocol's requests: which operation a request asks for, read from its
//! method, URL parameters, `Content-Type` and body.
//!
//! - query: `GET ?query=…`, `POST` a form (`application/x-www-form-urlencoded`, `query=…`)
//!   or `POST` the query itself (`application/sparql-query`); `default-graph-uri` and
//!   `named-graph-uri` (any number) in the URL or the form;
//! - update: `POST` a form (`update=…`) or the update itself (`application/sparql-update`);
//!   `using-graph-uri` and `using-named-graph-uri` likewise.
//!
//! Exactly one `query` or one `update`; text in UTF-8 (a `charset` other than UTF-8 is 415).

use super::error::Problem;
use axum::http::{HeaderMap, Method, StatusCode, header};
use percent_encoding::percent_decode_str;

/// What a request asks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Operation {
    /// A query, with the protocol's dataset (empty lists: the endpoint's own).
    Query {
        /// The query text.
        text: String,
        /// `default-graph-uri` values.
        default_graphs: Vec<String>,
        /// `named-graph-uri` values.
        named_graphs: Vec<String>,
    },
    /// An update, with the protocol's `USING` graphs.
    Update {
        /// The update text.
        text: String,
        /// `using-graph-uri` and `using-named-graph-uri` values.
        using_graphs: Vec<String>,
    },
}

const FORM: &str = "application/x-www-form-urlencoded";
const QUERY: &str = "application/sparql-query";
const UPDATE: &str = "application/sparql-update";

/// Decodes `application/x-www-form-urlencoded` text (a URL's query string or a form body).
pub(super) fn decode_form(text: &str, what: &str) -> Result<Vec<(String, String)>, Problem> {
    let decode = |s: &str| {
        percent_decode_str(&s.replace('+', " "))
            .decode_utf8()
            .map(|c| c.into_owned())
            .map_err(|_| Problem::bad_request(format!("{what} is not percent-encoded UTF-8")))
    };
    text.split('&')
        .filter(|pair| !pair.is_empty())
        .map(|pair| {
            let (k, v) = pair.split_once('=').unwrap_or((pair, ""));
            Ok((decode(k)?, decode(v)?))
        })
        .collect()
}

/// The media type of a body (lower case, without parameters); a charset other than UTF-8 is
/// refused.
fn content_type(headers: &HeaderMap) -> Result<String, Problem> {
    let offered = format!("use {FORM}, {QUERY} or {UPDATE}");
    let Some(value) = headers.get(header::CONTENT_TYPE) else {
        return Err(Problem::media_type(format!(
            "a POST needs a Content-Type: {offered}"
        )));
    };
    let value = value
        .to_str()
        .map_err(|_| Problem::media_type("the Content-Type is not ASCII"))?;
    let mut parts = value.split(';');
    let essence = parts.next().unwrap_or("").trim().to_ascii_lowercase();
    for param in parts {
        let Some((name, v)) = param.split_once('=') else {
            continue;
        };
        let v = v.trim().trim_matches('"').to_ascii_lowercase();
        if name.trim().eq_ignore_ascii_case("charset") && v != "utf-8" && v != "utf8" {
            return Err(Problem::media_type(format!(
                "charset {v} is not supported: send UTF-8"
            )));
        }
    }
    if [FORM, QUERY, UPDATE].contains(&essence.as_str()) {
        Ok(essence)
    } else {
        Err(Problem::media_type(format!(
            "Content-Type {essence} is not a SPARQL request: {offered}"
        )))
    }
}

fn utf8(body: &[u8]) -> Result<String, Problem> {
    String::from_utf8(body.to_vec()).map_err(|_| Problem::bad_request("the body is not UTF-8"))
}

fn values(params: &[(String, String)], name: &str) -> Vec<String> {
    params
        .iter()
        .filter(|(k, _)| k == name)
        .map(|(_, v)| v.clone())
        .collect()
}

/// The operation a request asks for; `None` for a `GET` with no parameter at all, which asks
/// for the endpoint's service description.
pub(super) fn operation(
    method: &Method,
    query_string: Option<&str>,
    headers: &HeaderMap,
    body: &[u8],
) -> Result<Option<Operation>, Problem> {
    let mut params = decode_form(query_string.unwrap_or(""), "the URL's query string")?;
    let direct = if method == Method::GET || method == Method::HEAD {
        if params.iter().any(|(k, _)| k == "update") {
            return Err(Problem::bad_request(
                "an update must be sent with POST (a form or application/sparql-update)",
            ));
        }
        None
    } else if method == Method::POST {
        match content_type(headers)?.as_str() {
            FORM => {
                params.extend(decode_form(&utf8(body)?, "the form")?);
                None
            }
            QUERY => Some(("query", utf8(body)?)),
            _ => Some(("update", utf8(body)?)),
        }
    } else {
        return Err(Problem::new(
            StatusCode::METHOD_NOT_ALLOWED,
            format!("{method} is not a SPARQL Protocol method: use GET or POST"),
        ));
    };
    let mut queries = values(&params, "query");
    let mut updates = values(&params, "update");
    match direct {
        Some(("query", text)) => queries.push(text),
        Some((_, text)) => updates.push(text),
        None => {}
    }
    let dataset = [
        values(&params, "default-graph-uri"),
        values(&params, "named-graph-uri"),
    ];
    let using: Vec<String> = ["using-graph-uri", "using-named-graph-uri"]
        .iter()
        .flat_map(|p| values(&params, p))
        .collect();
    match (queries.len(), updates.len()) {
        (0, 0) if (method == Method::GET || method == Method::HEAD) && params.is_empty() => {
            Ok(None)
        }
        (0, 0) => Err(Problem::bad_request(
            "no `query` or `update` parameter (and no application/sparql-query or \
             application/sparql-update body)",
        )),
        (1, 0) if !using.is_empty() => Err(Problem::bad_request(
            "using-graph-uri and using-named-graph-uri apply to updates; a query takes \
             default-graph-uri and named-graph-uri",
        )),
        (1, 0) => {
            let [default_graphs, named_graphs] = dataset;
            Ok(Some(Operation::Query {
                text: queries.remove(0),
                default_graphs,
                named_graphs,
            }))
        }
        (0, 1) if dataset.iter().any(|d| !d.is_empty()) => Err(Problem::bad_request(
            "default-graph-uri and named-graph-uri apply to queries; an update takes \
             using-graph-uri and using-named-graph-uri",
        )),
        (0, 1) => Ok(Some(Operation::Update {
            text: updates.remove(0),
            using_graphs: using,
        })),
        (q, 0) => Err(Problem::bad_request(format!(
            "{q} queries in one request: send one"
        ))),
        (0, u) => Err(Problem::bad_request(format!(
            "{u} updates in one request: send one"
        ))),
        _ => Err(Problem::bad_request(
            "both a query and an update in one request: send one",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use axum::http::HeaderValue;

    fn typed(t: &str) -> HeaderMap {
        let mut h = HeaderMap::new();
        h.insert(header::CONTENT_TYPE, HeaderValue::from_str(t).unwrap());
        h
    }

    fn query(text: &str) -> Operation {
        Operation::Query {
            text: text.into(),
            default_graphs: vec![],
            named_graphs: vec![],
        }
    }

    #[test]
    fn the_three_ways_of_asking_a_query() {
        let none = HeaderMap::new();
        let op = operation(&Method::GET, Some("query=ASK%20%7B%7D"), &none, b"").unwrap();
        assert_eq!(op, Some(query("ASK {}")));
        let op = operation(&Method::POST, None, &typed(FORM), b"query=ASK+%7B%7D").unwrap();
        assert_eq!(op, Some(query("ASK {}")));
        let op = operation(&Method::POST, None, &typed(QUERY), b"ASK {}").unwrap();
        assert_eq!(op, Some(query("ASK {}")));
    }

    #[test]
    fn dataset_parameters_come_from_the_url_and_the_form() {
        let op = operation(
            &Method::POST,
            Some("default-graph-uri=http%3A%2F%2Fa&named-graph-uri=http%3A%2F%2Fb"),
            &typed("application/x-www-form-urlencoded; charset=UTF-8"),
            b"query=ASK%20%7B%7D&named-graph-uri=http%3A%2F%2Fc",
        )
        .unwrap();
        assert_eq!(
            op,
            Some(Operation::Query {
                text: "ASK {}".into(),
                default_graphs: vec!["http://a".into()],
                named_graphs: vec!["http://b".into(), "http://c".into()],
            })
        );
    }

    #[test]
    fn updates_by_form_or_directly() {
        let op = operation(&Method::POST, None, &typed(FORM), b"update=CLEAR+ALL").unwrap();
        let want = Some(Operation::Update {
            text: "CLEAR ALL".into(),
            using_graphs: vec![],
        });
        assert_eq!(op, want);
        let op = operation(&Method::POST, None, &typed(UPDATE), b"CLEAR ALL").unwrap();
        assert_eq!(op, want);
    }

    #[test]
    fn bad_requests_are_refused_with_their_status() {
        let none = HeaderMap::new();
        let status = |r: Result<Option<Operation>, Problem>| r.unwrap_err().status;
        // two queries, an update by GET
        let r = operation(
            &Method::GET,
            Some("query=ASK%7B%7D&query=ASK%7B%7D"),
            &none,
            b"",
        );
        assert_eq!(status(r), StatusCode::BAD_REQUEST);
        let r = operation(&Method::GET, Some("update=CLEAR%20ALL"), &none, b"");
        assert_eq!(status(r), StatusCode::BAD_REQUEST);
        // a GET with nothing asks for the service description; a POST with nothing is a 400
        assert_eq!(operation(&Method::GET, None, &none, b""), Ok(None));
        let r = operation(&Method::POST, None, &typed(FORM), b"");
        assert_eq!(status(r), StatusCode::BAD_REQUEST);
        // the wrong media type, none, UTF-16
        let r = operation(&Method::POST, None, &typed("text/plain"), b"ASK {}");
        assert_eq!(status(r), StatusCode::UNSUPPORTED_MEDIA_TYPE);
        let r = operation(&Method::POST, None, &none, b"query=ASK%20%7B%7D");
        assert_eq!(status(r), StatusCode::UNSUPPORTED_MEDIA_TYPE);
        let r = operation(
            &Method::POST,
            None,
            &typed("application/sparql-query; charset=UTF-16"),
            b"ASK {}",
        );
        assert_eq!(status(r), StatusCode::UNSUPPORTED_MEDIA_TYPE);
        // a body that is not UTF-8, a broken escape, a method the protocol lacks
        let r = operation(&Method::POST, None, &typed(QUERY), &[0xff, 0xfe]);
        assert_eq!(status(r), StatusCode::BAD_REQUEST);
        let r = operation(&Method::GET, Some("query=%FF"), &none, b"");
        assert_eq!(status(r), StatusCode::BAD_REQUEST);
        let r = operation(&Method::PUT, Some("query=ASK%7B%7D"), &none, b"");
        assert_eq!(status(r), StatusCode::METHOD_NOT_ALLOWED);
        // dataset parameters of the other operation
        let r = operation(
            &Method::POST,
            Some("using-named-graph-uri=http%3A%2F%2Fexample%2Fpeople"),
            &typed(QUERY),
            b"ASK {}",
        );
        assert_eq!(status(r), StatusCode::BAD_REQUEST);
        let r = operation(
            &Method::POST,
            Some("default-graph-uri=http%3A%2F%2Fa"),
            &typed(UPDATE),
            b"INSERT DATA {}",
        );
        assert_eq!(status(r), StatusCode::BAD_REQUEST);
    }
}
