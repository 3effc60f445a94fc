//! The HTTP listener's JSON API and the workbench page end to end, on `kbreg serve --http`:
//! calls answered as gRPC answers them, bad input as 4xx naming the bad part, the dialogue
//! of an interpretation, the agents' versions as server-sent events, tokens, and the page's
//! assets (no token needed, a content security policy).

mod support;
use kbreg_server::pb;
use pb::reg_client::RegClient;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};
use support::http::{Reply, http_addr};
use support::{Server, TempDir, ent};

/// A JSON API call: its status and body as JSON (null when the body is not JSON).
fn call(s: &Server, method: &str, body: &Value) -> (u16, Value) {
    let r = post(s, method, &[], &body.to_string());
    (
        r.status,
        serde_json::from_str(&r.body).unwrap_or(Value::Null),
    )
}

fn post(s: &Server, method: &str, headers: &[(&str, &str)], body: &str) -> Reply {
    let mut all = vec![("Content-Type", "application/json")];
    all.extend_from_slice(headers);
    s.request(
        "POST",
        &format!("/api/kbreg.v1.{method}"),
        &all,
        body.as_bytes(),
    )
}

/// The error message of a JSON error answer, checked to have `status` and `code`.
fn refusal(s: &Server, method: &str, body: &Value, status: u16, code: &str) -> String {
    let (got, answer) = call(s, method, body);
    assert_eq!(got, status, "{answer}");
    assert_eq!(answer["code"], code, "{answer}");
    answer["message"].as_str().unwrap().to_string()
}

#[tokio::test]
async fn refer_answers_what_grpc_answers() {
    let s = Server::start_with_http(&[]);
    let overlay = json!({"changes": [{"replace": {"subject": "C8", "predicate": "isInArea",
        "values": [{"entity": "area_red"}]}}]});
    let r = post(
        &s,
        "Reg/Refer",
        &[],
        &json!({"agent": "human_0", "target": "C2", "overlay": overlay}).to_string(),
    );
    assert_eq!(r.status, 200, "{r:?}");
    assert_eq!(r.content_type(), "application/json");
    let timing = r.header("server-timing").expect("the call's time");
    assert!(timing.starts_with("call;dur="), "{timing}");
    let answer: Value = serde_json::from_str(&r.body).unwrap();
    let mut grpc = RegClient::new(s.channel().await);
    let expected = grpc
        .refer(pb::ReferRequest {
            agent: "human_0".into(),
            target: "C2".into(),
            overlay: Some(pb::Overlay {
                changes: vec![pb::Change {
                    kind: Some(pb::change::Kind::Replace(pb::ReplaceValues {
                        subject: "C8".into(),
                        predicate: "isInArea".into(),
                        values: ent("area_red").into_iter().collect(),
                    })),
                }],
            }),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    let a = &answer["answer"];
    assert_eq!(a["text"], expected.text);
    assert_eq!(a["text"], "the cube with the digit 1 in the red area");
    assert_eq!(a["cost"], expected.cost);
    assert_eq!(a["success"], true);
    // proto3 JSON: 64-bit integers as strings, every field present
    assert_eq!(a["nodes"], expected.nodes.to_string());
    assert_eq!(a["distractors"], json!([]));
    assert_eq!(answer["version"], "1");
}

#[test]
fn next_best_expressions_through_a_cursor() {
    let s = Server::start_with_http(&[]);
    let (status, first) = call(
        &s,
        "Reg/Refer",
        &json!({"agent": "human_0", "target": "C2", "keepCursor": true}),
    );
    assert_eq!(status, 200, "{first}");
    let cursor = first["cursor"].as_str().unwrap();
    assert!(!cursor.is_empty());
    let (status, next) = call(&s, "Reg/Next", &json!({ "cursor": cursor }));
    assert_eq!(status, 200, "{next}");
    let (a, b) = (&first["answer"], &next["answer"]);
    assert_ne!(a["text"], b["text"]);
    assert!(b["cost"].as_f64() >= a["cost"].as_f64(), "{a} then {b}");
    let message = refusal(&s, "Reg/Next", &json!({"cursor": "nope"}), 404, "NOT_FOUND");
    assert!(message.contains("cursor"), "{message}");
}

#[test]
fn an_ambiguous_description_and_its_reply() {
    let s = Server::start_with_http(&[]);
    let (status, heard) = call(
        &s,
        "Interpret/Interpret",
        &json!({"agent": "human_0", "text": "the red cube with the digit 1"}),
    );
    assert_eq!(status, 200, "{heard}");
    assert_eq!(heard["outcome"], "OUTCOME_AMBIGUOUS");
    let question = heard["question"].as_str().unwrap();
    assert!(question.starts_with("Do you mean"), "{question}");
    let (status, replied) = call(
        &s,
        "Interpret/Reply",
        &json!({"agent": "human_0", "context": heard["context"], "text": "the one in the red area"}),
    );
    assert_eq!(status, 200, "{replied}");
    assert_eq!(replied["outcome"], "OUTCOME_RESOLVED");
    assert_eq!(replied["candidates"][0]["entity"], "C2");
    // pointing at a candidate
    let (_, pointed) = call(
        &s,
        "Interpret/Reply",
        &json!({"agent": "human_0", "context": heard["context"], "entity": "C11"}),
    );
    assert_eq!(pointed["candidates"][0]["entity"], "C11", "{pointed}");
}

#[test]
fn diff_describe_and_writes_go_through_the_service() {
    let s = Server::start_with_http(&[]);
    let (status, written) = call(
        &s,
        "Facts/Update",
        &json!({"agent": "robot", "changes": [
            {"replace": {"subject": "C8", "predicate": "isInArea", "values": [{"entity": "area_red"}]}}]}),
    );
    assert_eq!(status, 200, "{written}");
    assert_eq!(written["version"], "2");
    let (status, d) = call(
        &s,
        "BeliefDiff/Diff",
        &json!({"first": "robot", "second": "human_0"}),
    );
    assert_eq!(status, 200, "{d}");
    assert_eq!(d["firstVersion"], "2");
    let fact =
        |area: &str| json!({"subject": "C8", "predicate": "isInArea", "object": {"entity": area}});
    assert!(
        d["onlyInFirst"]
            .as_array()
            .unwrap()
            .contains(&fact("area_red")),
        "{d}"
    );
    assert!(
        d["onlyInSecond"]
            .as_array()
            .unwrap()
            .contains(&fact("area_black")),
        "{d}"
    );
    let (_, described) = call(
        &s,
        "Facts/Describe",
        &json!({"agent": "robot", "entity": "C8"}),
    );
    let outgoing = described["outgoing"].as_array().unwrap();
    let in_area = outgoing
        .iter()
        .find(|f| f["predicate"] == "isInArea")
        .unwrap();
    assert_eq!(in_area["object"], json!({"entity": "area_red"}));
    assert_eq!(in_area["asserted"], true);
    assert_eq!(in_area["direct"], true);
    // the SPARQL endpoint sees the write
    let r = s.get(
        "/agents/robot/sparql?query=ASK%20%7B%20%3AC8%20%3AisInArea%20%3Aarea_red%20%7D",
        None,
    );
    assert!(r.boolean());
}

#[test]
fn bad_input_is_a_4xx_naming_the_bad_part() {
    let s = Server::start_with_http(&[]);
    let m = refusal(
        &s,
        "Reg/Refer",
        &json!({"agent": "human_0", "tagret": "C2"}),
        400,
        "INVALID_ARGUMENT",
    );
    assert!(m.contains("unknown field `tagret`"), "{m}");
    let m = refusal(
        &s,
        "Reg/Refer",
        &json!({"agent": "human_0", "target": ""}),
        400,
        "INVALID_ARGUMENT",
    );
    assert_eq!(m, "target: is empty");
    let m = refusal(
        &s,
        "Reg/Refer",
        &json!({"agent": "nobody", "target": "C2"}),
        404,
        "NOT_FOUND",
    );
    assert!(m.contains("nobody"), "{m}");
    let m = refusal(
        &s,
        "Reg/Refer",
        &json!({"agent": "human_0", "target": "C2", "overlay": {"changes": [
            {"add": {"subject": "C8", "predicate": "noSuchProperty", "object": {"entity": "area_red"}}}]}}),
        400,
        "INVALID_ARGUMENT",
    );
    assert!(m.starts_with("overlay.changes[0]"), "{m}");
    assert!(m.contains("noSuchProperty"), "{m}");
    let m = refusal(
        &s,
        "Reg/Refer",
        &json!({"agent": "human_0", "target": 7}),
        400,
        "INVALID_ARGUMENT",
    );
    assert!(m.contains("invalid type"), "{m}");
    let m = refusal(
        &s,
        "Reg/Refer",
        &json!({"agent": "human_0", "target": "C2", "expectedVersion": "9"}),
        409,
        "FAILED_PRECONDITION",
    );
    assert!(m.contains('9'), "{m}");
    // not JSON at all, and JSON of the wrong shape
    let r = post(&s, "Reg/Refer", &[], "{\"agent\": ");
    assert_eq!(r.status, 400, "{r:?}");
    assert!(r.body.contains("EOF while parsing"), "{}", r.body);
    let r = post(&s, "Reg/Refer", &[], "[1, 2]");
    assert_eq!(r.status, 400, "{r:?}");
    // no such method, another package (ReferStream has a route of its own: NDJSON)
    let m = refusal(&s, "Reg/Guess", &json!({}), 404, "NOT_FOUND");
    assert!(m.contains("Reg/Guess") && m.contains("Reg/Refer"), "{m}");
    let r = s.request(
        "POST",
        "/api/grpc.health.v1.Health/Check",
        &[("Content-Type", "application/json")],
        b"{}",
    );
    assert_eq!(r.status, 404, "{r:?}");
    // not JSON by its Content-Type (a form could post text/plain), and GET
    let r = s.post(
        "/api/kbreg.v1.Reg/Refer",
        "text/plain",
        "{\"agent\":\"human_0\",\"target\":\"C2\"}",
    );
    assert_eq!(r.status, 415, "{r:?}");
    assert!(r.body.contains("application/json"), "{}", r.body);
    let r = s.get("/api/kbreg.v1.Reg/Refer", None);
    assert_eq!(r.status, 405, "{r:?}");
    assert!(r.body.contains("POST"), "{}", r.body);
}

#[test]
fn cross_origin_calls_are_refused() {
    let s = Server::start_with_http(&[]);
    let body = json!({"agent": "human_0", "changes": []}).to_string();
    let r = post(
        &s,
        "Facts/Update",
        &[("Origin", "http://evil.example")],
        &body,
    );
    assert_eq!(r.status, 403, "{r:?}");
    let own = format!("http://{}", http_addr(&s));
    let r = post(&s, "Facts/Update", &[("Origin", &own)], &body);
    assert_eq!(r.status, 200, "{r:?}");
}

#[test]
fn prefixes_are_the_known_ones_and_the_documents() {
    let s = Server::start_with_http(&[]);
    let doc = "@prefix ex: <http://example.org/lab#> .\nex:cup a ex:Cup .\n";
    let (status, created) = call(
        &s,
        "Agents/CreateAgent",
        &json!({"name": "lab", "documents": [{"name": "lab.ttl", "content": doc}]}),
    );
    assert_eq!(status, 200, "{created}");
    let r = s.get("/api/prefixes", None);
    assert_eq!(r.status, 200, "{r:?}");
    let p: Value = serde_json::from_str(&r.body).unwrap();
    assert_eq!(p["known"]["rdfs"], "http://www.w3.org/2000/01/rdf-schema#");
    assert_eq!(p["known"][""], "http://kbreg.org/onto#");
    assert_eq!(p["declared"]["ex"], "http://example.org/lab#");
}

/// An open event stream: the `data` of each event, as JSON.
struct Events {
    lines: BufReader<TcpStream>,
}

impl Events {
    fn open(s: &Server, token: Option<&str>) -> Events {
        let addr = http_addr(s);
        let mut stream = TcpStream::connect(addr).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(10)))
            .unwrap();
        let auth = token.map_or(String::new(), |t| format!("Authorization: Bearer {t}\r\n"));
        write!(
            stream,
            "GET /api/events HTTP/1.1\r\nHost: {addr}\r\nAccept: text/event-stream\r\n{auth}\r\n"
        )
        .unwrap();
        let mut lines = BufReader::new(stream);
        let mut status = String::new();
        lines.read_line(&mut status).unwrap();
        assert!(status.contains(" 200 "), "{status}");
        let mut events = Events { lines };
        let head = events.until_blank();
        assert!(head.contains("text/event-stream"), "{head}");
        events
    }

    /// Lines up to a blank one (chunk-size lines of the chunked body included).
    fn until_blank(&mut self) -> String {
        let mut block = String::new();
        loop {
            let mut line = String::new();
            self.lines.read_line(&mut line).expect("the stream goes on");
            if line == "\r\n" || line == "\n" {
                return block;
            }
            block.push_str(&line);
        }
    }

    /// The next `agents` event's data.
    fn next(&mut self) -> Value {
        loop {
            let block = self.until_blank();
            if let Some(data) = block.lines().find_map(|l| l.strip_prefix("data: ")) {
                return serde_json::from_str(data).unwrap();
            }
        }
    }
}

fn version_of(event: &Value, agent: &str) -> u64 {
    event["agents"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["name"] == agent)
        .and_then(|a| a["version"].as_u64())
        .unwrap_or_else(|| panic!("{agent} in {event}"))
}

#[test]
fn the_event_stream_follows_writes_and_ends_at_shutdown() {
    let mut s = Server::start_with_http(&[]);
    let mut events = Events::open(&s, None);
    let first = events.next();
    assert_eq!(version_of(&first, "human_0"), 1, "{first}");
    let update = "INSERT DATA { :C8 :isInArea :area_red }";
    let r = s.post(
        "/agents/human_0/sparql",
        "application/sparql-update",
        update,
    );
    assert_eq!(r.status, 200, "{r:?}");
    let started = Instant::now();
    let second = events.next();
    assert_eq!(version_of(&second, "human_0"), 2, "{second}");
    assert_eq!(version_of(&second, "robot"), 1, "{second}");
    assert!(started.elapsed() < Duration::from_secs(2));
    let (_, _) = call(
        &s,
        "Agents/CreateAgent",
        &json!({"name": "plan", "forkOf": "robot"}),
    );
    let third = events.next();
    assert_eq!(version_of(&third, "plan"), 1, "{third}");
    // an open stream does not hold the server up
    assert!(s.stop(Duration::from_secs(5)), "stops within 5 s");
}

const READER: &str = "reader-0123456789abcdef";
const LIMITED: &str = "limited-0123456789abcdef";

fn with_tokens(dir: &TempDir) -> Server {
    std::fs::create_dir_all(&dir.0).unwrap();
    let path = dir.0.join("tokens");
    std::fs::write(
        &path,
        format!("viewer read * {READER}\nrobotic write robot {LIMITED}\n"),
    )
    .unwrap();
    Server::start_with_http(&["--tokens", path.to_str().unwrap()])
}

#[test]
fn tokens_guard_the_api_not_the_page() {
    let dir = TempDir::new("http-api-tokens");
    let s = with_tokens(&dir);
    let refer = json!({"agent": "human_0", "target": "C2"}).to_string();
    let r = post(&s, "Reg/Refer", &[], &refer);
    assert_eq!(r.status, 401, "{r:?}");
    let bearer = |t: &str| format!("Bearer {t}");
    let reader = bearer(READER);
    let r = post(&s, "Reg/Refer", &[("Authorization", &reader)], &refer);
    assert_eq!(r.status, 200, "{r:?}");
    // a read token cannot write; a limited one cannot touch another agent
    let write = json!({"agent": "robot", "changes": []}).to_string();
    let r = post(&s, "Facts/Update", &[("Authorization", &reader)], &write);
    assert_eq!(r.status, 403, "{r:?}");
    assert!(r.body.contains("needs write"), "{}", r.body);
    let limited = bearer(LIMITED);
    let r = post(&s, "Reg/Refer", &[("Authorization", &limited)], &refer);
    assert_eq!(r.status, 403, "{r:?}");
    assert!(r.body.contains("human_0"), "{}", r.body);
    let r = post(&s, "Facts/Update", &[("Authorization", &limited)], &write);
    assert_eq!(r.status, 200, "{r:?}");
    // a limited token's events and listing name its agents only
    let mut events = Events::open(&s, Some(LIMITED));
    let agents = events.next();
    assert_eq!(agents["agents"], json!([{"name": "robot", "version": 1}]));
    assert_eq!(s.get("/api/events", None).status, 401);
    assert_eq!(s.get("/api/prefixes", None).status, 401);
    // the page and its assets hold no data: no token needed
    let page = s.get("/", Some("text/html,*/*;q=0.8"));
    assert_eq!(page.status, 200, "{page:?}");
    assert!(page.body.contains("kbreg workbench"));
    assert_eq!(s.get("/workbench/app.js", None).status, 200);
    // scripts and curl still get the endpoint's index, which needs a token
    assert_eq!(s.get("/", None).status, 401);
}

#[test]
fn the_page_is_served_with_its_policy_and_digest() {
    let s = Server::start_with_http(&[]);
    let page = s.get("/", Some("text/html"));
    assert_eq!(page.status, 200);
    assert_eq!(page.content_type(), "text/html");
    let policy = page.header("content-security-policy").unwrap();
    assert!(policy.contains("script-src 'self'"), "{policy}");
    assert!(policy.contains("frame-ancestors 'none'"), "{policy}");
    assert_eq!(page.header("x-content-type-options"), Some("nosniff"));
    assert!(page.body.contains("/workbench/app.js"));
    let script = s.get("/workbench/app.js", None);
    assert_eq!(script.content_type(), "text/javascript");
    let tag = script.header("etag").unwrap().to_string();
    let again = s.request("GET", "/workbench/app.js", &[("If-None-Match", &tag)], b"");
    assert_eq!(again.status, 304);
    assert!(again.body.is_empty());
    assert_eq!(s.get("/workbench/app.css", None).content_type(), "text/css");
    assert_eq!(s.get("/workbench/missing.js", None).status, 404);
    // the plain index for everything but a browser
    let index = s.get("/", None);
    assert!(
        index.body.contains("/agents/human_0/sparql"),
        "{}",
        index.body
    );
}
