//! The SPARQL 1.1 Protocol endpoint end to end: `kbreg serve --http 127.0.0.1:0` driven by
//! curl-like requests (hand-written HTTP/1.1 over a `TcpStream`: a request line, a few
//! headers, `Connection: close`, read to the end — no client library needed for that), the
//! W3C protocol cases that apply, content negotiation, the two-agent dataset, and updates
//! seen across HTTP and gRPC.

use percent_encoding::{NON_ALPHANUMERIC, utf8_percent_encode};

mod support;
use support::Server;
use support::http::{Reply, http_addr, request};

use kbreg_server::pb;

fn enc(s: &str) -> String {
    utf8_percent_encode(s, NON_ALPHANUMERIC).to_string()
}

fn query_url(endpoint: &str, query: &str) -> String {
    format!("{endpoint}?query={}", enc(query))
}

const ROBOT: &str = "/agents/robot/sparql";
const HUMAN: &str = "/agents/human_0/sparql";
const KASEI_DATA0: &str = "http%3A%2F%2Fkasei.us%2F2009%2F09%2Fsparql%2Fdata%2Fdata0.rdf";

// ------------------------------------------------------------ W3C protocol cases
//
// From the SPARQL 1.1 protocol tests' manifest (protocol/manifest.ttl), with `/sparql/`
// replaced by an agent's endpoint. Verbatim unless a comment says what changed.

#[test]
fn w3c_query_via_get_form_post_and_direct_post() {
    let s = Server::start_with_http(&[]);
    // query_get
    let r = s.get(
        &format!("{ROBOT}?query=ASK%20%7B%7D&default-graph-uri={KASEI_DATA0}"),
        None,
    );
    assert!(r.boolean());
    // query_post_form
    let r = s.post(
        &format!("{ROBOT}?default-graph-uri={KASEI_DATA0}"),
        "application/x-www-form-urlencoded",
        "query=ASK%20%7B%7D",
    );
    assert!(r.boolean());
    // query_post_direct
    let r = s.post(ROBOT, "application/sparql-query", "ASK {}");
    assert!(r.boolean());
}

#[test]
fn w3c_content_types() {
    let s = Server::start_with_http(&[]);
    let at = format!("{ROBOT}?default-graph-uri={KASEI_DATA0}");
    // query_content_type_select: one of XML, JSON, CSV, TSV
    let r = s.post(&at, "application/sparql-query", "SELECT (1 AS ?value) {}");
    assert_eq!(r.status, 200);
    assert_eq!(r.content_type(), "application/sparql-results+json");
    assert!(r.body.contains("\"value\""), "{}", r.body);
    // query_content_type_ask: XML or JSON
    let r = s.post(&at, "application/sparql-query", "ASK {}");
    assert!(r.boolean());
    // query_content_type_describe: an RDF format
    let r = s.post(
        &at,
        "application/sparql-query",
        "DESCRIBE <http://example.org/>",
    );
    assert_eq!((r.status, r.content_type()), (200, "text/turtle"), "{r:?}");
    // query_content_type_construct, with absolute IRIs: kbreg gives queries no base IRI, so
    // the manifest's `<s> <p>` is a syntax error here
    let r = s.post(
        &at,
        "application/sparql-query",
        "CONSTRUCT { <http://example.org/s> <http://example.org/p> 1 } WHERE {}",
    );
    assert_eq!((r.status, r.content_type()), (200, "text/turtle"), "{r:?}");
    assert!(
        r.body
            .contains("<http://example.org/s> <http://example.org/p> 1"),
        "{}",
        r.body
    );
}

/// The W3C data files: one triple each, `dataN.rdf a foaf:Document`.
fn kasei_files() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("kbreg-http-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for n in 1..=3 {
        std::fs::write(
            dir.join(format!("data{n}.nt")),
            format!(
                "<http://kasei.us/2009/09/sparql/data/data{n}.rdf> \
                 <http://www.w3.org/1999/02/22-rdf-syntax-ns#type> \
                 <http://xmlns.com/foaf/0.1/Document> .\n"
            ),
        )
        .unwrap();
    }
    dir
}

#[test]
fn w3c_dataset_cases_on_the_dataset_endpoint() {
    // The manifest's graphs data1.rdf…data3.rdf are agents data1…data3 here (graph IRIs
    // http://kbreg.org/agent/dataN), and the resource IRIs are kbreg's (the naming policy
    // keeps local names: <…/data/data1.rdf> is `data1.rdf`).
    let dir = kasei_files();
    let agents: Vec<String> = (1..=3)
        .map(|n| format!("data{n}={}", dir.join(format!("data{n}.nt")).display()))
        .collect();
    let mut args = Vec::new();
    for a in &agents {
        args.extend(["--agent", a.as_str()]);
    }
    let s = Server::start_with_http(&args);
    let g = |n: u8| enc(&format!("http://kbreg.org/agent/data{n}"));
    let doc = |n: u8| format!("<http://kbreg.org/onto#data{n}.rdf>");
    let both_typed = format!("ASK {{ {} a ?type . {} a ?type . }}", doc(1), doc(2));
    let in_named = format!(
        "ASK {{ GRAPH ?g1 {{ {} a ?type }} GRAPH ?g2 {{ {} a ?type }} }}",
        doc(1),
        doc(2)
    );
    // query_dataset_default_graphs_get
    let r = s.get(
        &format!(
            "/sparql?query={}&default-graph-uri={}&default-graph-uri={}",
            enc(&both_typed),
            g(1),
            g(2)
        ),
        None,
    );
    assert!(r.boolean());
    // without the default graphs, the dataset's default graph is empty
    assert!(!s.get(&query_url("/sparql", &both_typed), None).boolean());
    // query_dataset_default_graphs_post
    let r = s.post(
        &format!(
            "/sparql?default-graph-uri={}&default-graph-uri={}",
            g(1),
            g(2)
        ),
        "application/sparql-query",
        &both_typed,
    );
    assert!(r.boolean());
    // query_dataset_named_graphs_post and _get
    let at = format!("/sparql?named-graph-uri={}&named-graph-uri={}", g(1), g(2));
    assert!(s.post(&at, "application/sparql-query", &in_named).boolean());
    let r = s.get(&format!("{at}&query={}", enc(&in_named)), None);
    assert!(r.boolean());
    // query_dataset_full
    let full = format!(
        "ASK {{\n  {} a ?type\n  GRAPH ?g1 {{ {} a ?type }}\n  GRAPH ?g2 {{ {} a ?type }}\n}}",
        doc(3),
        doc(1),
        doc(2)
    );
    let r = s.post(
        &format!(
            "/sparql?default-graph-uri={}&named-graph-uri={}&named-graph-uri={}",
            g(3),
            g(1),
            g(2)
        ),
        "application/sparql-query",
        &full,
    );
    assert!(r.boolean());
    // query_multiple_dataset: the protocol's dataset wins over the query's FROM
    let from = format!(
        "ASK FROM <http://kbreg.org/agent/data3> {{ GRAPH ?g1 {{ {} a ?type }} GRAPH ?g2 {{ {} a ?type }} }}",
        doc(1),
        doc(2)
    );
    assert!(s.post(&at, "application/sparql-query", &from).boolean());
    // with the protocol naming only data1, GRAPH ?g2 finds no data2
    let only_one = format!("/sparql?named-graph-uri={}", g(1));
    assert!(
        !s.post(&only_one, "application/sparql-query", &in_named)
            .boolean()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn w3c_updates_by_form_and_directly() {
    let s = Server::start_with_http(&[]);
    // update_post_form and update_post_direct, with INSERT DATA for the manifest's CLEAR ALL
    // (then the manifest's CLEAR ALL itself, below)
    let r = s.post(
        ROBOT,
        "application/x-www-form-urlencoded",
        &format!("update={}", enc("INSERT DATA { :C1 :isOnTopOf :C2 }")),
    );
    assert_eq!(r.status, 200, "{r:?}");
    let v1: u64 = r.header("kbreg-version").unwrap().parse().unwrap();
    let r = s.post(
        ROBOT,
        "application/sparql-update",
        "INSERT DATA { :C3 :isOnTopOf :C4 }",
    );
    assert_eq!(r.status, 200, "{r:?}");
    assert_eq!(r.header("kbreg-version"), Some(&*(v1 + 1).to_string()));
    // the reasoner ran: the inverse is there
    let r = s.get(
        &query_url(ROBOT, "ASK { :C2 :isUnder :C1 . :C4 :isUnder :C3 }"),
        None,
    );
    assert!(r.boolean());
    // the manifest's own update, verbatim: the agent's graph is emptied
    let r = s.post(
        ROBOT,
        "application/x-www-form-urlencoded",
        "update=CLEAR+ALL",
    );
    assert_eq!(r.status, 200, "{r:?}");
    assert_eq!(r.header("kbreg-version"), Some(&*(v1 + 2).to_string()));
    assert!(!s.get(&query_url(ROBOT, "ASK { ?s ?p ?o }"), None).boolean());
    // a named graph is not the agent's: refused as unsupported, with a 400
    let r = s.post(
        ROBOT,
        "application/x-www-form-urlencoded",
        "update=CLEAR+GRAPH+%3Chttp%3A%2F%2Fexample.org%2Fg%3E",
    );
    assert_eq!(r.status, 400);
    assert!(r.body.contains("unsupported SPARQL: CLEAR"), "{}", r.body);
    // update_dataset_*: using-graph-uri is refused (an update reads the agent's own graph)
    let r = s.post(
        &format!("{ROBOT}?using-graph-uri={KASEI_DATA0}"),
        "application/sparql-update",
        "INSERT DATA { :C5 :isOnTopOf :C6 }",
    );
    assert_eq!(r.status, 400);
    assert!(r.body.contains("using-graph-uri"), "{}", r.body);
}

#[test]
fn w3c_bad_requests() {
    let s = Server::start_with_http(&[]);
    let status = |r: Reply| r.status;
    // bad_query_method
    let r = s.request(
        "PUT",
        &format!("{ROBOT}?query=ASK%20%7B%7D&default-graph-uri={KASEI_DATA0}"),
        &[("Content-Type", "application/x-www-form-urlencoded")],
        b"",
    );
    assert_eq!(r.status, 405);
    assert_eq!(r.header("allow"), Some("GET,HEAD,POST"));
    // bad_multiple_queries
    let r = s.get(
        &format!("{ROBOT}?query=ASK%20%7B%7D&query=SELECT%20%2A%20%7B%7D"),
        None,
    );
    assert_eq!(status(r), 400);
    // bad_query_wrong_media_type, bad_query_missing_form_type, bad_query_missing_direct_type
    assert_eq!(status(s.post(ROBOT, "text/plain", "ASK {}")), 415);
    assert_eq!(
        status(s.request("POST", ROBOT, &[], b"query=ASK%20%7B%7D")),
        415
    );
    assert_eq!(status(s.request("POST", ROBOT, &[], b"ASK {}")), 415);
    // bad_query_non_utf8 and bad_update_non_utf8
    let utf16: Vec<u8> = "ASK {}".encode_utf16().flat_map(u16::to_le_bytes).collect();
    let r = s.request(
        "POST",
        ROBOT,
        &[("Content-Type", "application/sparql-query; charset=UTF-16")],
        &utf16,
    );
    assert_eq!(status(r), 415);
    let utf16: Vec<u8> = "CLEAR NAMED"
        .encode_utf16()
        .flat_map(u16::to_le_bytes)
        .collect();
    let r = s.request(
        "POST",
        ROBOT,
        &[("Content-Type", "application/sparql-update; charset=UTF-16")],
        &utf16,
    );
    assert_eq!(status(r), 415);
    // bad_query_syntax: the parser's message, with the position
    let r = s.get(&format!("{ROBOT}?query=ASK%20%7B"), None);
    assert_eq!(r.status, 400);
    assert!(
        r.body.starts_with("SPARQL syntax error at line 1, column "),
        "{}",
        r.body
    );
    // bad_update_get
    assert_eq!(
        status(s.get(&format!("{ROBOT}?update=CLEAR%20ALL"), None)),
        400
    );
    // bad_multiple_updates
    let form = "application/x-www-form-urlencoded";
    let r = s.post(ROBOT, form, "update=CLEAR%20NAMED&update=CLEAR%20DEFAULT");
    assert_eq!(status(r), 400);
    // bad_update_wrong_media_type, bad_update_missing_form_type
    assert_eq!(status(s.post(ROBOT, "text/plain", "CLEAR NAMED")), 415);
    assert_eq!(
        status(s.request("POST", ROBOT, &[], b"update=CLEAR%20NAMED")),
        415
    );
    // bad_update_syntax
    let r = s.post(ROBOT, form, "update=CLEAR%20XYZ");
    assert_eq!(r.status, 400);
    assert!(
        r.body.starts_with("SPARQL syntax error at line 1, column "),
        "{}",
        r.body
    );
    // bad_update_dataset_conflict
    let r = s.post(
        &format!("{ROBOT}?using-named-graph-uri=http%3A%2F%2Fexample%2Fpeople"),
        "application/sparql-update",
        "PREFIX foaf:  <http://xmlns.com/foaf/0.1/>\nWITH <http://example/addresses>\n\
         DELETE { ?person foaf:givenName 'Bill' }\nINSERT { ?person foaf:givenName 'William' }\n\
         WHERE {\n    ?person foaf:givenName 'Bill'\n}",
    );
    assert_eq!(status(r), 400);
}

// ------------------------------------------------------------ content negotiation

#[test]
fn content_negotiation_of_every_format() {
    let s = Server::start_with_http(&[]);
    let select = query_url(
        ROBOT,
        "SELECT ?c WHERE { ?c :isInArea :area_red } ORDER BY ?c LIMIT 2",
    );
    let cases = [
        (None, "application/sparql-results+json", "\"bindings\""),
        (
            Some("*/*"),
            "application/sparql-results+json",
            "\"bindings\"",
        ),
        (
            Some("application/sparql-results+xml"),
            "application/sparql-results+xml",
            "<sparql",
        ),
        (Some("application/json"), "application/json", "\"bindings\""),
        (
            Some("text/csv"),
            "text/csv",
            "c\r\nhttp://kbreg.org/onto#C1",
        ),
        (
            Some("text/tab-separated-values"),
            "text/tab-separated-values",
            "?c\n<http://kbreg.org/onto#C1>",
        ),
        (Some("text/plain"), "text/plain", "2 rows"),
        (
            Some("text/csv;q=0.5, application/sparql-results+xml;q=0.9"),
            "application/sparql-results+xml",
            "<sparql",
        ),
    ];
    for (accept, media_type, content) in cases {
        let r = s.get(&select, accept);
        assert_eq!(r.status, 200, "{accept:?}: {r:?}");
        assert_eq!(r.content_type(), media_type, "{accept:?}");
        assert!(r.body.contains(content), "{accept:?}: {}", r.body);
        assert_eq!(r.header("vary"), Some("accept"));
    }
    let construct = query_url(
        ROBOT,
        "CONSTRUCT { :C1 ?p ?o } WHERE { :C1 ?p ?o . FILTER(?p = :isInArea) }",
    );
    let r = s.get(&construct, None);
    assert_eq!(r.content_type(), "text/turtle");
    assert!(r.body.contains(":C1 :isInArea :area_red"), "{}", r.body);
    let r = s.get(&construct, Some("application/n-triples"));
    assert_eq!(r.content_type(), "application/n-triples");
    assert!(
        r.body
            .contains("<http://kbreg.org/onto#C1> <http://kbreg.org/onto#isInArea> <http://kbreg.org/onto#area_red> ."),
        "{}",
        r.body
    );
    let r = s.get(&construct, Some("application/turtle,text/turtle"));
    assert_eq!(r.content_type(), "text/turtle");
    let r = s.get(&construct, Some("application/x-turtle"));
    assert_eq!(r.content_type(), "application/x-turtle");
    // 406 when nothing on offer is acceptable
    let r = s.get(&select, Some("text/turtle"));
    assert_eq!(r.status, 406);
    assert!(
        r.body.contains("application/sparql-results+json"),
        "{}",
        r.body
    );
    let r = s.get(&construct, Some("application/sparql-results+json"));
    assert_eq!(r.status, 406);
    assert!(r.body.contains("text/turtle"), "{}", r.body);
    // a version header on agent answers
    let r = s.get(&select, None);
    assert!(r.header("kbreg-version").is_some());
}

// ------------------------------------------------------------ the dataset of agents

#[test]
fn the_dataset_compares_two_agents_and_sees_forks() {
    let s = Server::start_with_http(&[]);
    // the human does not see C8 move to the red area
    let r = s.post(
        ROBOT,
        "application/sparql-update",
        "DELETE DATA { :C8 :isInArea :area_black } ; INSERT DATA { :C8 :isInArea :area_red }",
    );
    assert_eq!(r.status, 200, "{r:?}");
    let differ = "SELECT ?c ?robot ?human WHERE {
        GRAPH <http://kbreg.org/agent/robot> { ?c :isInArea ?robot }
        GRAPH <http://kbreg.org/agent/human_0> { ?c :isInArea ?human }
        FILTER(?robot != ?human) }";
    let r = s.get(&query_url("/sparql", differ), Some("text/csv"));
    assert_eq!(r.status, 200, "{r:?}");
    assert_eq!(
        r.body,
        "c,robot,human\r\nhttp://kbreg.org/onto#C8,http://kbreg.org/onto#area_red,http://kbreg.org/onto#area_black\r\n"
    );
    // GRAPH ?g ranges over the agents
    let r = s.post(
        "/sparql",
        "application/x-www-form-urlencoded",
        &format!(
            "query={}",
            enc("SELECT ?g WHERE { GRAPH ?g { :C8 :isInArea :area_black } }")
        ),
    );
    assert!(
        r.body.contains("http://kbreg.org/agent/human_0"),
        "{}",
        r.body
    );
    assert!(
        !r.body.contains("http://kbreg.org/agent/robot"),
        "{}",
        r.body
    );
    // updates at the dataset endpoint are refused
    let r = s.post(
        "/sparql",
        "application/sparql-update",
        "INSERT DATA { :C1 :isOnTopOf :C2 }",
    );
    assert_eq!(r.status, 403);
    assert!(r.body.contains("/agents/NAME/sparql"), "{}", r.body);
}

#[tokio::test]
async fn a_fork_made_through_grpc_is_a_named_graph() {
    let s = Server::start_with_http(&[]);
    let mut agents = pb::agents_client::AgentsClient::new(s.channel().await);
    agents
        .create_agent(pb::CreateAgentRequest {
            name: "plan".into(),
            fork_of: "human_0".into(),
            ..Default::default()
        })
        .await
        .unwrap();
    let http = http_addr(&s).to_string();
    let r = tokio::task::spawn_blocking(move || {
        request(
            &http,
            "GET",
            &query_url(
                "/sparql",
                "SELECT ?g WHERE { GRAPH ?g { :C1 a :Cube } } ORDER BY ?g",
            ),
            &[("Accept", "text/csv")],
            b"",
        )
    })
    .await
    .unwrap();
    assert_eq!(
        r.body,
        "g\r\nhttp://kbreg.org/agent/human_0\r\nhttp://kbreg.org/agent/plan\r\nhttp://kbreg.org/agent/robot\r\n"
    );
    // and has its own endpoint
    let http = http_addr(&s).to_string();
    let r = tokio::task::spawn_blocking(move || {
        request(
            &http,
            "GET",
            &query_url("/agents/plan/sparql", "ASK { :C1 a :Cube }"),
            &[],
            b"",
        )
    })
    .await
    .unwrap();
    assert!(r.boolean());
}

#[test]
fn unknown_agents_and_paths_are_404() {
    let s = Server::start_with_http(&[]);
    let r = s.get(&query_url("/agents/nobody/sparql", "ASK {}"), None);
    assert_eq!(r.status, 404);
    assert_eq!(r.body, "unknown agent `nobody`\n");
    let r = s.post(
        "/agents/nobody/sparql",
        "application/sparql-update",
        "INSERT DATA {}",
    );
    assert_eq!(r.status, 404);
    let r = s.get("/agents/robot", None);
    assert_eq!(r.status, 404);
    assert!(r.body.contains("/agents/NAME/sparql"), "{}", r.body);
    // the index lists the endpoints
    let r = s.get("/", None);
    assert!(r.body.contains("/agents/human_0/sparql"), "{}", r.body);
    // a refused change (a class used as a property) is a 400 naming the term
    let r = s.post(
        HUMAN,
        "application/sparql-update",
        "INSERT DATA { :C1 :Cube :C2 }",
    );
    assert_eq!(r.status, 400, "{r:?}");
    assert!(r.body.contains("Cube"), "{}", r.body);
    // as in RDF stores, a new property is declared on first use
    let r = s.post(
        HUMAN,
        "application/sparql-update",
        "INSERT DATA { :C1 :noSuchPropertyYet :C2 }",
    );
    assert_eq!(r.status, 200, "{r:?}");
}

// ------------------------------------------------------------ HTTP and gRPC see each other

#[tokio::test]
async fn updates_over_http_are_seen_by_grpc_and_the_reverse() {
    let s = Server::start_with_http(&[]);
    let ch = s.channel().await;
    let mut sparql = pb::sparql_client::SparqlClient::new(ch.clone());
    let mut facts = pb::facts_client::FactsClient::new(ch);
    let http = http_addr(&s).to_string();
    let post = move |body: &'static str| {
        let http = http.clone();
        async move {
            tokio::task::spawn_blocking(move || {
                request(
                    &http,
                    "POST",
                    HUMAN,
                    &[("Content-Type", "application/sparql-update")],
                    body.as_bytes(),
                )
            })
            .await
            .unwrap()
        }
    };
    // HTTP → gRPC
    let r = post("INSERT DATA { :C1 :isOnTopOf :C2 }").await;
    assert_eq!(r.status, 200, "{r:?}");
    let version: u64 = r.header("kbreg-version").unwrap().parse().unwrap();
    let ask = |q: &str| pb::QueryRequest {
        agent: "human_0".into(),
        query: q.into(),
        ..Default::default()
    };
    let a = sparql
        .query(ask("ASK { :C2 :isUnder :C1 }"))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(a.version, version);
    assert_eq!(a.result, Some(pb::query_response::Result::Boolean(true)));
    // gRPC → HTTP
    let change = pb::Change {
        kind: Some(pb::change::Kind::Add(pb::Triple {
            subject: "C3".into(),
            predicate: "isOnTopOf".into(),
            object: Some(pb::Value {
                kind: Some(pb::value::Kind::Entity("C4".into())),
            }),
        })),
    };
    let v = facts
        .update(pb::UpdateRequest {
            agent: "human_0".into(),
            changes: vec![change],
            expected_version: Some(version),
        })
        .await
        .unwrap()
        .into_inner()
        .version;
    let http = http_addr(&s).to_string();
    let r = tokio::task::spawn_blocking(move || {
        request(
            &http,
            "GET",
            &query_url(HUMAN, "ASK { :C4 :isUnder :C3 }"),
            &[],
            b"",
        )
    })
    .await
    .unwrap();
    assert!(r.boolean());
    assert_eq!(r.header("kbreg-version"), Some(&*v.to_string()));
}

#[test]
fn head_requests_and_the_body_limit() {
    let s = Server::start_with_http(&["--max-message-mib", "1"]);
    let r = s.request("HEAD", &query_url(ROBOT, "ASK {}"), &[], b"");
    assert_eq!(r.status, 200);
    assert_eq!(r.content_type(), "application/sparql-results+json");
    assert!(r.body.is_empty());
    let big = format!("ASK {{}}{}", " ".repeat((1 << 20) + 1024));
    let r = s.post(ROBOT, "application/sparql-query", &big);
    assert_eq!(r.status, 413, "{r:?}");
}

// ------------------------------------------------------------ hardening: malformed and hostile requests

#[test]
fn cross_origin_browser_requests_and_foreign_hosts_are_refused() {
    let s = Server::start_with_http(&[]);
    let addr = http_addr(&s).to_string();
    let form = "update=INSERT DATA { :C1 :isOnTopOf :C2 }";
    // a form on any web page posting to the loopback endpoint
    let r = s.request(
        "POST",
        ROBOT,
        &[
            ("Content-Type", "application/x-www-form-urlencoded"),
            ("Origin", "http://evil.example"),
        ],
        form.as_bytes(),
    );
    assert_eq!(r.status, 403, "{r:?}");
    assert!(r.body.contains("cross-origin"), "{}", r.body);
    // a page whose name resolves to 127.0.0.1 (DNS rebinding) names its own host
    let r = request(
        &addr,
        "GET",
        &query_url(ROBOT, "ASK {}"),
        &[("Host", "evil.example")],
        b"",
    );
    assert_eq!(r.status, 421, "{r:?}");
    assert!(
        !s.get(&query_url(ROBOT, "ASK { :C1 :isOnTopOf :C2 }"), None)
            .boolean()
    );
    // the same origin, and no origin at all (every SPARQL client), are served
    let same = format!("http://{addr}");
    let r = s.request(
        "POST",
        ROBOT,
        &[
            ("Content-Type", "application/x-www-form-urlencoded"),
            ("Origin", &same),
        ],
        form.as_bytes(),
    );
    assert_eq!(r.status, 200, "{r:?}");
    let r = request(
        &addr,
        "GET",
        &query_url(ROBOT, "ASK {}"),
        &[("Host", "localhost")],
        b"",
    );
    assert_eq!(r.status, 200, "{r:?}");
    // a browser that sends no Origin: its form posts and cross-site requests are refused
    let other = "INSERT DATA { :C3 :isOnTopOf :C4 }";
    let browser_form = [
        ("Content-Type", "application/x-www-form-urlencoded"),
        ("User-Agent", "Mozilla/5.0 (X11; Linux x86_64)"),
    ];
    let referred_form = [
        ("Content-Type", "text/plain"),
        ("Referer", "http://evil.example/page"),
    ];
    for headers in [&browser_form[..], &referred_form[..]] {
        let r = s.request("POST", ROBOT, headers, format!("update={other}").as_bytes());
        assert_eq!(r.status, 403, "{r:?}");
        assert!(r.body.contains("without `Origin`"), "{}", r.body);
    }
    let r = request(
        &addr,
        "GET",
        &query_url(ROBOT, "ASK {}"),
        &[
            ("Sec-Fetch-Site", "cross-site"),
            ("Sec-Fetch-Mode", "no-cors"),
        ],
        b"",
    );
    assert_eq!(r.status, 403, "{r:?}");
    assert!(r.body.contains("cross-site request"), "{}", r.body);
    assert!(
        !s.get(&query_url(ROBOT, "ASK { :C3 :isOnTopOf :C4 }"), None)
            .boolean()
    );
    // a SPARQL client's form post (no browser headers, no Origin) is served
    let r = s.request(
        "POST",
        ROBOT,
        &[
            ("Content-Type", "application/x-www-form-urlencoded"),
            ("User-Agent", "sparqlwrapper 2.0.0"),
        ],
        format!("update={other}").as_bytes(),
    );
    assert_eq!(r.status, 200, "{r:?}");
}

#[test]
fn bad_escapes_long_urls_and_deep_queries_are_400s() {
    let s = Server::start_with_http(&[]);
    let r = s.post(ROBOT, "application/x-www-form-urlencoded", "query=ASK%ZZ{}");
    assert_eq!(r.status, 400, "{r:?}");
    // a cross-site GET of 6 kB of nested parentheses once crashed the server
    let deep = format!(
        "ASK {{ FILTER({}1{}) }}",
        "(".repeat(3000),
        ")".repeat(3000)
    );
    let r = s.get(&query_url(ROBOT, &deep), None);
    assert_eq!(r.status, 400, "{r:?}");
    assert!(r.body.contains("nested too deeply"), "{}", r.body);
    // a request head over 64 KiB is refused, and the server stays up
    let huge = format!("ASK {{ ?s ?p \"{}\" }}", "x".repeat(100_000));
    let r = s.get(&query_url(ROBOT, &huge), None);
    assert!([400, 414, 431].contains(&r.status), "{r:?}");
    assert!(s.get(&query_url(ROBOT, "ASK {}"), None).boolean());
}

/// A few kB of flat SPARQL by GET without `Origin` (what a web page's `<img src>` sends to a
/// loopback server), by form and by direct POST: each a 400 naming the bound, never a crash.
#[test]
fn long_flat_requests_are_400s_and_the_server_stays_up() {
    let s = Server::start_with_http(&[]);
    let rep = |s: &str, sep: &str, n: usize| vec![s; n].join(sep);
    for body in [
        format!("?s {} ?o", rep(":p", "/", 1532)),
        rep("{ ?s ?p ?o }", " UNION ", 1024),
        format!("FILTER({}true)", "!".repeat(4382)),
    ] {
        let q = format!("ASK {{ {body} }}");
        assert!(q.len() > 4000);
        let u = format!("INSERT {{ :a :b :c }} WHERE {{ {body} }}");
        for r in [
            s.get(&query_url(ROBOT, &q), None),
            s.post(
                ROBOT,
                "application/x-www-form-urlencoded",
                &format!("query={}", enc(&q)),
            ),
            s.post(ROBOT, "application/sparql-query", &q),
            s.post(
                ROBOT,
                "application/x-www-form-urlencoded",
                &format!("update={}", enc(&u)),
            ),
            s.post(ROBOT, "application/sparql-update", &u),
        ] {
            assert_eq!(r.status, 400, "{r:?}");
            assert!(
                ["nested too deeply", "too long", "too large"]
                    .iter()
                    .any(|w| r.body.contains(w)),
                "{}",
                r.body
            );
        }
    }
    assert!(s.get(&query_url(ROBOT, "ASK {}"), None).boolean());
}

#[test]
fn a_get_without_a_query_describes_the_service() {
    let s = Server::start_with_http(&[]);
    let r = s.get("/sparql", None);
    assert_eq!(r.status, 200, "{r:?}");
    assert_eq!(r.content_type(), "text/turtle");
    assert!(r.body.contains("sd:Service") && r.body.contains("http://kbreg.org/agent/robot"));
    assert!(
        !r.body.contains("SPARQL11Update"),
        "the dataset endpoint is read-only"
    );
    let r = s.get(ROBOT, None);
    assert!(
        r.body.contains("sd:SPARQL11Update") && r.body.contains(ROBOT),
        "{}",
        r.body
    );
}

/// A result over the server's limit is a 507 that says what to do (it was a 400, the client's
/// fault), stopped as it grew; with a LIMIT the same query is answered.
#[test]
fn a_result_over_the_limit_is_a_507() {
    let s = Server::start_with_http(&["--max-message-mib", "1"]);
    let text = "SELECT * WHERE { ?a ?b ?c . ?d ?e ?f }";
    let r = s.get(&query_url(ROBOT, text), None);
    assert_eq!(r.status, 507, "{r:?}");
    assert!(r.body.contains("LIMIT"), "{}", r.body);
    let r = s.get(&query_url(ROBOT, &format!("{text} LIMIT 10")), None);
    assert_eq!(r.status, 200, "{r:?}");
}
