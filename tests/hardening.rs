//! No request can crash, stall or half-do the service: the attacks and mistakes that once did,
//! each against a real `kbreg serve`, each answered with a clear status
//! while the server stays up, applies nothing it did not acknowledge, and stops working on
//! what nobody waits for.

use std::time::{Duration, Instant};
mod support;
use kbreg_server::pb;
use pb::agents_client::AgentsClient;
use pb::belief_diff_client::BeliefDiffClient;
use pb::facts_client::FactsClient;
use pb::reg_client::RegClient;
use pb::sparql_client::SparqlClient;
use support::Server;
use tonic::transport::Channel;
use tonic::{Code, Request};

fn with_timeout<T>(message: T, timeout: Duration) -> Request<T> {
    let mut r = Request::new(message);
    r.set_timeout(timeout);
    r
}

fn query(agent: &str, text: &str) -> pb::QueryRequest {
    pb::QueryRequest {
        agent: agent.into(),
        query: text.into(),
        ..Default::default()
    }
}

fn add(s: &str, p: &str, o: &str) -> pb::Change {
    pb::Change {
        kind: Some(pb::change::Kind::Add(pb::Triple {
            subject: s.into(),
            predicate: p.into(),
            object: Some(pb::Value {
                kind: Some(pb::value::Kind::Entity(o.into())),
            }),
        })),
    }
}

async fn version(ch: &Channel, agent: &str) -> u64 {
    AgentsClient::new(ch.clone())
        .get_agent(pb::GetAgentRequest { name: agent.into() })
        .await
        .unwrap()
        .into_inner()
        .version
}

async fn create(ch: &Channel, name: &str, ttl: String) -> Result<pb::AgentInfo, tonic::Status> {
    let r = AgentsClient::new(ch.clone())
        .create_agent(pb::CreateAgentRequest {
            name: name.into(),
            documents: vec![pb::Document {
                name: format!("{name}.ttl"),
                content: ttl,
                ..Default::default()
            }],
            ..Default::default()
        })
        .await?;
    Ok(r.into_inner().agent.unwrap())
}

/// The call failed on its deadline: the server said so, or the client's timer fired first.
fn failed_on_deadline(e: &tonic::Status) -> bool {
    e.code() == Code::DeadlineExceeded
        || e.code() == Code::Cancelled && e.message().contains("Timeout expired")
}

/// Waits until the server's CPU use stays flat (its work stopped), or panics after `within`.
fn work_stops(server: &Server, within: Duration) {
    let start = Instant::now();
    loop {
        let before = server.cpu_seconds();
        std::thread::sleep(Duration::from_millis(500));
        let used = server.cpu_seconds() - before;
        if used < 0.1 {
            return;
        }
        assert!(
            start.elapsed() < within,
            "the server still works ({used:.2} CPU s per 0.5 s) {within:?} after nobody waits"
        );
    }
}

const PREFIXES: &str = "@prefix : <http://kbreg.org/onto#> .\n\
                        @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n\
                        @prefix owl: <http://www.w3.org/2002/07/owl#> .\n";

#[tokio::test(flavor = "multi_thread")]
async fn deeply_nested_requests_are_refused_and_the_server_stays_up() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut sparql = SparqlClient::new(ch.clone());
    let parens = format!("ASK {{ FILTER({}1{}) }}", "(".repeat(860), ")".repeat(860));
    let groups = format!("ASK {}{}", "{".repeat(870), "}".repeat(870));
    let mut subs = String::from("?s ?p ?o");
    for _ in 0..700 {
        subs = format!("SELECT * {{ {subs} }}");
    }
    for text in [parens.clone(), groups, format!("ASK {{ {subs} }}")] {
        let e = sparql.query(query("robot", &text)).await.unwrap_err();
        assert_eq!(e.code(), Code::InvalidArgument, "{e:?}");
        assert!(e.message().contains("nested too deeply") && e.message().contains("64"));
    }
    let e = sparql
        .update(pb::SparqlUpdateRequest {
            agent: "robot".into(),
            update: format!(
                "INSERT {{ :a :b :c }} WHERE {{ FILTER({}1{}) }}",
                "(".repeat(900),
                ")".repeat(900)
            ),
        })
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::InvalidArgument, "{e:?}");
    let r = sparql.query(query("robot", "ASK { ?s ?p ?o }")).await;
    assert!(r.is_ok(), "still up");
}

/// Long flat requests of a few kB: a 1,532-step path, 4,382 `!`, 2,976 `+`, 2,039 `||`,
/// 1,024 UNIONs, 1,219 OPTIONALs (once each aborted the whole server with a stack overflow).
fn long_flat_bodies() -> Vec<String> {
    let rep = |s: &str, sep: &str, n: usize| vec![s; n].join(sep);
    vec![
        format!("?s {} ?o", rep(":p", "/", 1532)),
        format!("FILTER({}true)", "!".repeat(4382)),
        format!("FILTER({} > 0)", rep("1", "+", 2976)),
        format!("FILTER({})", rep("true", "||", 2039)),
        rep("{ ?s ?p ?o }", " UNION ", 1024),
        format!("?s ?p ?o {}", rep("OPTIONAL { ?s ?p ?o }", " ", 1219)),
    ]
}

#[tokio::test(flavor = "multi_thread")]
async fn long_flat_requests_are_refused_and_the_server_stays_up() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut sparql = SparqlClient::new(ch.clone());
    let bound = |e: &tonic::Status| {
        e.code() == Code::InvalidArgument
            && ["nested too deeply", "too long", "too large"]
                .iter()
                .any(|w| e.message().contains(w))
    };
    for body in long_flat_bodies() {
        let e = sparql
            .query(query("robot", &format!("ASK {{ {body} }}")))
            .await
            .unwrap_err();
        assert!(bound(&e), "{e:?}");
        let e = sparql
            .update(pb::SparqlUpdateRequest {
                agent: "robot".into(),
                update: format!("INSERT {{ :a :b :c }} WHERE {{ {body} }}"),
            })
            .await
            .unwrap_err();
        assert!(bound(&e), "{e:?}");
    }
    assert_eq!(version(&ch, "robot").await, 1, "nothing applied");
    let r = sparql.query(query("robot", "ASK { ?s ?p ?o }")).await;
    assert!(r.is_ok(), "still up");
}

#[tokio::test(flavor = "multi_thread")]
async fn the_billion_laughs_is_refused_before_it_expands() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut doc =
        String::from("<?xml version=\"1.0\"?>\n<!DOCTYPE rdf:RDF [\n<!ENTITY l0 \"lol\">\n");
    for i in 1..10 {
        doc.push_str(&format!(
            "<!ENTITY l{i} \"{}\">\n",
            format!("&l{};", i - 1).repeat(10)
        ));
    }
    doc.push_str("]>\n<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\"/>\n");
    assert!(doc.len() < 700);
    let e = AgentsClient::new(ch.clone())
        .create_agent(pb::CreateAgentRequest {
            name: "laughs".into(),
            documents: vec![pb::Document {
                name: "laughs.owl".into(),
                content: doc,
                ..Default::default()
            }],
            ..Default::default()
        })
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::InvalidArgument);
    assert!(
        e.message().contains("documents[0]") && e.message().contains("entity"),
        "{e:?}"
    );
    let names = AgentsClient::new(ch)
        .list_agents(pb::ListAgentsRequest {})
        .await
        .unwrap()
        .into_inner()
        .agents;
    assert!(
        names.iter().all(|a| a.name != "laughs"),
        "no agent half-made"
    );
}

#[tokio::test(flavor = "multi_thread")]
async fn a_query_past_its_deadline_stops_and_others_are_served() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut sparql = SparqlClient::new(ch.clone());
    let cartesian = "SELECT (COUNT(*) AS ?n) WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i }";
    for _ in 0..20 {
        let e = sparql
            .query(with_timeout(
                query("robot", cartesian),
                Duration::from_millis(200),
            ))
            .await
            .unwrap_err();
        // the server's answer, or the client's own timer if that came first
        assert!(failed_on_deadline(&e), "{e:?}");
    }
    work_stops(&server, Duration::from_secs(10));
    let ok = sparql
        .query(with_timeout(
            query("robot", "ASK { ?s a :Cube }"),
            Duration::from_secs(10),
        ))
        .await;
    assert!(ok.is_ok(), "{ok:?}");
}

#[tokio::test(flavor = "multi_thread")]
async fn the_server_limit_stops_a_query_without_a_deadline() {
    let server = Server::start(&["--query-timeout", "1"]);
    let ch = server.channel().await;
    let cartesian = "SELECT (COUNT(*) AS ?n) WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i }";
    let start = Instant::now();
    let e = SparqlClient::new(ch)
        .query(query("robot", cartesian))
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::DeadlineExceeded, "{e:?}");
    assert!(start.elapsed() < Duration::from_secs(5));
    work_stops(&server, Duration::from_secs(5));
}

#[tokio::test(flavor = "multi_thread")]
async fn large_results_are_refused_as_they_grow() {
    let server = Server::start(&["--max-message-mib", "1"]);
    let ch = server.channel().await;
    let mut ttl = String::from(PREFIXES);
    for i in 0..4000 {
        ttl.push_str(&format!(":n{i} :p :n{} .\n", i + 1));
    }
    create(&ch, "chain", ttl).await.unwrap();
    let mut sparql = SparqlClient::new(ch);
    let e = sparql
        .query(query("chain", "SELECT * WHERE { ?a :p ?b . ?c :p ?d }"))
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::ResourceExhausted, "{e:?}");
    assert!(e.message().contains("LIMIT"), "{e:?}");
    let ok = sparql
        .query(query(
            "chain",
            "SELECT * WHERE { ?a :p ?b . ?c :p ?d } LIMIT 10",
        ))
        .await;
    assert!(ok.is_ok(), "{ok:?}");
}

/// A target whose search needs 2^24 nodes: 24 distractors each lack one of its 24 values.
fn explosive_scene() -> String {
    let mut ttl = String::from(PREFIXES);
    ttl.push_str(":Box rdfs:label \"box\"@en .\n:p a owl:ObjectProperty .\n");
    for v in 0..24 {
        ttl.push_str(&format!(":v{v} rdfs:label \"v{v}\"@en .\n:x :p :v{v} .\n"));
    }
    ttl.push_str(":x a :Box .\n");
    for d in 0..24 {
        ttl.push_str(&format!(":d{d} a :Box .\n"));
        for v in (0..24).filter(|v| *v != d) {
            ttl.push_str(&format!(":d{d} :p :v{v} .\n"));
        }
    }
    ttl
}

#[tokio::test(flavor = "multi_thread")]
async fn a_search_without_a_deadline_is_bounded_and_a_cancelled_one_stops() {
    let server = Server::start(&["--reg-max-nodes", "2000"]);
    let ch = server.channel().await;
    create(&ch, "boxes", explosive_scene()).await.unwrap();
    let refer = |max_nodes: Option<u64>| pb::ReferRequest {
        agent: "boxes".into(),
        target: "x".into(),
        options: Some(pb::RegOptions {
            max_nodes,
            ..Default::default()
        }),
        ..Default::default()
    };
    let mut reg = RegClient::new(ch.clone());
    let a = reg
        .refer(refer(None))
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    assert!(a.success || a.budget_exhausted, "{a:?}");
    assert!(
        a.nodes <= 2001,
        "the server's node budget applies: {}",
        a.nodes
    );
    // a client asking for more than the server allows gets the server's limit
    let a = reg
        .refer(refer(Some(1_000_000)))
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    assert!(a.nodes <= 2001, "{}", a.nodes);

    // without a node limit, a client that goes away stops the search
    let server = Server::start(&["--reg-max-nodes", "100000000", "--query-timeout", "600"]);
    let ch = server.channel().await;
    create(&ch, "boxes", explosive_scene()).await.unwrap();
    let mut reg = RegClient::new(ch.clone());
    let call = tokio::spawn(async move { reg.refer(refer(None)).await });
    tokio::time::sleep(Duration::from_millis(700)).await;
    call.abort();
    let _ = call.await;
    work_stops(&server, Duration::from_secs(10));
}

#[tokio::test(flavor = "multi_thread")]
async fn a_write_answered_deadline_exceeded_is_never_applied() {
    let server = Server::start(&["--query-timeout", "120"]);
    let ch = server.channel().await;
    let start = version(&ch, "robot").await;
    let changes: Vec<pb::Change> = (0..40_000)
        .map(|i| add(&format!("crate_{i}"), "isOnTopOf", "table_1"))
        .collect();
    let mut facts = FactsClient::new(ch.clone());
    let e = facts
        .update(with_timeout(
            pb::UpdateRequest {
                agent: "robot".into(),
                changes: changes.clone(),
                ..Default::default()
            },
            Duration::from_millis(20),
        ))
        .await
        .unwrap_err();
    assert!(failed_on_deadline(&e), "{e:?}");
    // once applied ~5 s after the failure; now never
    for _ in 0..6 {
        tokio::time::sleep(Duration::from_millis(500)).await;
        assert_eq!(version(&ch, "robot").await, start);
    }
    // the same batch with time enough is applied, in one version ("enough": 40k changes take
    // a few seconds in a debug build, many more on a busy machine; the property under test is
    // the failed write above, not this one's speed)
    let r = facts
        .update(with_timeout(
            pb::UpdateRequest {
                agent: "robot".into(),
                changes,
                ..Default::default()
            },
            Duration::from_secs(120),
        ))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(r.version, start + 1);
}

/// Forty clients write with tight deadlines while others read: the final state is exactly
/// what was acknowledged, and nothing the server refused (once, 72% of the writes answered
/// DEADLINE_EXCEEDED were applied anyway). A write whose client gave up on its own timer
/// before any answer came is in doubt, as after a network failure: it is all there or not
/// at all. `KBREG_LOAD_SECONDS` sets the duration (`.ci/run`: 60 s).
#[tokio::test(flavor = "multi_thread")]
async fn under_forty_clients_with_tight_deadlines_only_acknowledged_writes_exist() {
    let server = Server::start(&[]);
    let seconds: u64 = std::env::var("KBREG_LOAD_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4);
    let until = Instant::now() + Duration::from_secs(seconds);
    let mut tasks = Vec::new();
    for c in 0..40 {
        // forty clients, forty connections (h2 closes a connection whose client resets
        // streams in bulk, as forty clients timing out on one connection would)
        let ch = server.channel().await;
        tasks.push(tokio::spawn(async move { load_client(ch, c, until).await }));
    }
    let mut outcomes = Outcomes::default();
    for t in tasks {
        let o = t.await.unwrap();
        outcomes.acked.extend(o.acked);
        outcomes.refused.extend(o.refused);
        outcomes.in_doubt.extend(o.in_doubt);
    }
    assert!(
        !outcomes.acked.is_empty() && !outcomes.refused.is_empty(),
        "{outcomes:?}"
    );
    let ch = server.channel().await;
    let present = subjects_on_table(&ch).await;
    fn facts((name, n): &(String, usize)) -> impl Iterator<Item = String> + '_ {
        (0..*n).map(move |k| format!("{name}_{k}"))
    }
    for w in &outcomes.acked {
        assert!(
            facts(w).all(|f| present.contains(&f)),
            "acknowledged {} is missing",
            w.0
        );
    }
    for w in &outcomes.refused {
        assert!(
            facts(w).all(|f| !present.contains(&f)),
            "refused {} was applied",
            w.0
        );
    }
    let mut doubtful_applied = 0;
    for w in &outcomes.in_doubt {
        let there = facts(w).filter(|f| present.contains(f)).count();
        assert!(there == 0 || there == w.1, "{} is half applied", w.0);
        doubtful_applied += usize::from(there > 0);
    }
    let known: usize = outcomes
        .acked
        .iter()
        .chain(&outcomes.in_doubt)
        .map(|w| w.1)
        .sum();
    assert!(present.len() <= known, "facts nobody wrote");
    eprintln!(
        "{} writes acknowledged, {} refused on their deadline (none applied), {} in doubt on \
         the client's own timer ({} of them applied)",
        outcomes.acked.len(),
        outcomes.refused.len(),
        outcomes.in_doubt.len(),
        doubtful_applied
    );
}

/// What one load client saw of its writes: (name, number of facts).
#[derive(Debug, Default)]
struct Outcomes {
    acked: Vec<(String, usize)>,
    refused: Vec<(String, usize)>,
    in_doubt: Vec<(String, usize)>,
}

/// Writes of 1–200 facts (with 5–125 ms deadlines for even clients, 5 s for odd ones), a query
/// and a REG call every third write.
async fn load_client(ch: Channel, c: usize, until: Instant) -> Outcomes {
    let mut facts = FactsClient::new(ch.clone());
    let mut sparql = SparqlClient::new(ch.clone());
    let mut reg = RegClient::new(ch);
    let mut seen = Outcomes::default();
    let mut i = 0;
    while Instant::now() < until {
        i += 1;
        let name = format!("w{c}_{i}");
        let n = 1 + (c * 37 + i * 11) % 200;
        let changes: Vec<pb::Change> = (0..n)
            .map(|k| add(&format!("{name}_{k}"), "isOnTopOf", "table_1"))
            .collect();
        // half the clients with tight deadlines, half with time enough
        let deadline = if c.is_multiple_of(2) {
            Duration::from_millis(5 + ((c * 7 + i * 13) % 120) as u64)
        } else {
            Duration::from_secs(5)
        };
        let request = pb::UpdateRequest {
            agent: "robot".into(),
            changes,
            ..Default::default()
        };
        match facts.update(with_timeout(request, deadline)).await {
            Ok(_) => seen.acked.push((name, n)),
            Err(e) if e.code() == Code::DeadlineExceeded => seen.refused.push((name, n)),
            Err(e) if failed_on_deadline(&e) => seen.in_doubt.push((name, n)),
            Err(e) => panic!("{e:?}"),
        }
        if i % 3 == 0 {
            let _ = sparql
                .query(query("robot", "ASK { ?s :isOnTopOf :table_1 }"))
                .await;
            let _ = reg
                .refer(pb::ReferRequest {
                    agent: "human_0".into(),
                    target: "C2".into(),
                    ..Default::default()
                })
                .await;
        }
    }
    seen
}

/// The load clients' subjects now on `table_1`.
async fn subjects_on_table(ch: &Channel) -> std::collections::BTreeSet<String> {
    let rows = SparqlClient::new(ch.clone())
        .query(query(
            "robot",
            "SELECT ?s WHERE { ?s :isOnTopOf :table_1 \
             FILTER(STRSTARTS(STR(?s), 'http://kbreg.org/onto#w')) }",
        ))
        .await
        .unwrap()
        .into_inner();
    match rows.result.unwrap() {
        pb::query_response::Result::Solutions(s) => {
            s.rows.iter().map(|r| r.values[0].name.clone()).collect()
        }
        other => panic!("{other:?}"),
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn two_replacements_of_one_key_name_both_changes() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let replace = |area: &str| pb::Change {
        kind: Some(pb::change::Kind::Replace(pb::ReplaceValues {
            subject: "C8".into(),
            predicate: "isInArea".into(),
            values: vec![pb::Value {
                kind: Some(pb::value::Kind::Entity(area.into())),
            }],
        })),
    };
    let e = FactsClient::new(ch)
        .update(pb::UpdateRequest {
            agent: "robot".into(),
            changes: vec![
                add("C1", "isInArea", "area_red"),
                replace("area_red"),
                replace("area_black"),
            ],
            ..Default::default()
        })
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::InvalidArgument);
    assert!(
        e.message().starts_with("changes[2]") && e.message().contains("change #1"),
        "{e:?}"
    );
}

#[tokio::test(flavor = "multi_thread")]
async fn next_after_the_last_alternative_says_exhausted() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut reg = RegClient::new(ch);
    let first = reg
        .refer(pb::ReferRequest {
            agent: "human_0".into(),
            target: "C4".into(),
            keep_cursor: true,
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert!(first.answer.unwrap().success);
    let mut exhausted = false;
    for _ in 0..50 {
        let next = reg
            .next(pb::NextRequest {
                cursor: first.cursor.clone(),
                ..Default::default()
            })
            .await
            .unwrap()
            .into_inner()
            .answer
            .unwrap();
        if !next.success {
            assert!(next.exhausted && !next.budget_exhausted, "{next:?}");
            exhausted = true;
            break;
        }
    }
    assert!(exhausted, "the alternatives end");
}

#[tokio::test(flavor = "multi_thread")]
async fn no_server_side_file_is_read_unless_allowed_and_then_only_there() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut agents = AgentsClient::new(ch);
    for path in ["/proc/self/environ", "../../etc", "/etc/passwd"] {
        let e = agents
            .create_agent(pb::CreateAgentRequest {
                name: "snoop".into(),
                paths: vec![path.into()],
                ..Default::default()
            })
            .await
            .unwrap_err();
        assert_eq!(e.code(), Code::PermissionDenied, "{e:?}");
        assert!(
            !e.message().contains("SHELL") && !e.message().contains("root"),
            "{e:?}"
        );
    }
    let root = env!("CARGO_MANIFEST_DIR");
    let allowed = format!("{root}/ontologies/examples");
    let server = Server::start(&["--allow-load", &allowed]);
    let mut agents = AgentsClient::new(server.channel().await);
    let ok = agents
        .create_agent(pb::CreateAgentRequest {
            name: "keys".into(),
            paths: vec![format!("{allowed}/keys.ttl")],
            ..Default::default()
        })
        .await;
    assert!(ok.is_ok(), "{ok:?}");
    for path in [
        format!("{allowed}/../common/tabletop.ttl"),
        "/proc/self/environ".into(),
        format!("{root}/ontologies"),
    ] {
        let e = agents
            .create_agent(pb::CreateAgentRequest {
                name: "outside".into(),
                paths: vec![path.clone()],
                ..Default::default()
            })
            .await
            .unwrap_err();
        assert_eq!(e.code(), Code::PermissionDenied, "{path}: {e:?}");
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn errors_quoting_huge_names_are_clipped() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let huge = "n".repeat(1 << 20);
    let e = RegClient::new(ch.clone())
        .refer(pb::ReferRequest {
            agent: "human_0".into(),
            target: huge.clone(),
            ..Default::default()
        })
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::NotFound, "{:?}", e.code());
    assert!(
        e.message().len() < 3000 && e.message().starts_with("target"),
        "{}",
        e.message().len()
    );
    let e = FactsClient::new(ch)
        .update(pb::UpdateRequest {
            agent: "robot".into(),
            changes: vec![add("C1", &huge, "C2")],
            ..Default::default()
        })
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::InvalidArgument, "{:?}", e.code());
    assert!(e.message().len() < 3000);
}

#[tokio::test(flavor = "multi_thread")]
async fn idle_connections_are_closed_and_the_excess_refused() {
    use std::io::Read;
    let server = Server::start(&["--max-connections", "8", "--idle-timeout", "1"]);
    let addr = server.grpc.clone();
    // more idle connections than allowed
    let mut idle: Vec<std::net::TcpStream> = (0..20)
        .map(|_| std::net::TcpStream::connect(&addr).unwrap())
        .collect();
    std::thread::sleep(Duration::from_millis(1600));
    for s in &mut idle {
        s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let mut b = [0u8; 64];
        // closed by the server: end of stream (or a reset), never a hang
        loop {
            match s.read(&mut b) {
                Ok(0) | Err(_) => break,
                Ok(_) => {} // the HTTP/2 preface or a GOAWAY
            }
        }
    }
    let ch = server.channel().await;
    let r = SparqlClient::new(ch)
        .query(query("robot", "ASK { ?s ?p ?o }"))
        .await;
    assert!(r.is_ok(), "{r:?}");
}

#[tokio::test(flavor = "multi_thread")]
async fn sigterm_stops_a_server_busy_with_a_runaway_query() {
    let mut server = Server::start(&["--query-timeout", "600"]);
    let ch = server.channel().await;
    let mut sparql = SparqlClient::new(ch);
    let cartesian = "SELECT (COUNT(*) AS ?n) WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i . ?j ?k ?l }";
    let call = tokio::spawn(async move { sparql.query(query("robot", cartesian)).await });
    tokio::time::sleep(Duration::from_millis(500)).await;
    let status = server.terminate(Duration::from_secs(15));
    assert!(
        status.is_some_and(|s| s.success()),
        "exits on SIGTERM: {status:?}"
    );
    let r = call.await.unwrap();
    assert!(r.is_err());
}

#[tokio::test(flavor = "multi_thread")]
async fn undecodable_protobuf_is_invalid_argument() {
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut grpc = tonic::client::Grpc::new(ch);
    grpc.ready().await.unwrap();
    let path = tonic::codegen::http::uri::PathAndQuery::from_static("/kbreg.v1.Sparql/Query");
    // field 1 (agent, a string) with a length running past the end
    let garbage = vec![0x0a, 0xff, 0xff, 0x01, b'x'];
    let e = grpc
        .unary::<Vec<u8>, Vec<u8>, _>(Request::new(garbage), path, RawCodec)
        .await
        .unwrap_err();
    assert_eq!(e.code(), Code::InvalidArgument, "{e:?}");
}

/// Sends and receives raw bytes (to send what no generated client would).
#[derive(Debug, Clone, Copy, Default)]
struct RawCodec;

impl tonic::codec::Codec for RawCodec {
    type Encode = Vec<u8>;
    type Decode = Vec<u8>;
    type Encoder = RawCodec;
    type Decoder = RawCodec;
    fn encoder(&mut self) -> RawCodec {
        RawCodec
    }
    fn decoder(&mut self) -> RawCodec {
        RawCodec
    }
}

impl tonic::codec::Encoder for RawCodec {
    type Item = Vec<u8>;
    type Error = tonic::Status;
    fn encode(
        &mut self,
        item: Vec<u8>,
        dst: &mut tonic::codec::EncodeBuf<'_>,
    ) -> Result<(), tonic::Status> {
        use bytes::BufMut;
        dst.put_slice(&item);
        Ok(())
    }
}

impl tonic::codec::Decoder for RawCodec {
    type Item = Vec<u8>;
    type Error = tonic::Status;
    fn decode(
        &mut self,
        src: &mut tonic::codec::DecodeBuf<'_>,
    ) -> Result<Option<Vec<u8>>, tonic::Status> {
        use bytes::Buf;
        let mut out = vec![0; src.remaining()];
        src.copy_to_slice(&mut out);
        Ok(Some(out))
    }
}

/// Slow queries fill the read lane (`--max-calls 2`: two run, eight wait): one more is
/// refused at once with RESOURCE_EXHAUSTED, while an agent's version (a cheap call) and a
/// write (its own lane) answer at once.
#[tokio::test(flavor = "multi_thread")]
async fn slow_queries_fill_their_lane_and_cheap_calls_and_writes_go_on() {
    let server = Server::start(&["--max-calls", "2", "--query-timeout", "600"]);
    let ch = server.channel().await;
    let cartesian = "SELECT (COUNT(*) AS ?n) WHERE { ?a ?b ?c . ?d ?e ?f . ?g ?h ?i . ?j ?k ?l }";
    let slow = |ch: Channel| async move {
        SparqlClient::new(ch)
            .query(with_timeout(
                query("robot", cartesian),
                Duration::from_secs(30),
            ))
            .await
    };
    let mut running = Vec::new();
    for _ in 0..10 {
        running.push(tokio::spawn(slow(ch.clone())));
        tokio::time::sleep(Duration::from_millis(20)).await;
    }
    tokio::time::sleep(Duration::from_millis(500)).await;
    let start = Instant::now();
    let e = slow(ch.clone()).await.unwrap_err();
    assert_eq!(e.code(), Code::ResourceExhausted, "{e:?}");
    assert!(e.message().contains("busy"), "{e:?}");
    assert!(
        start.elapsed() < Duration::from_secs(3),
        "{:?}",
        start.elapsed()
    );
    let start = Instant::now();
    let before = version(&ch, "robot").await;
    let written = FactsClient::new(ch.clone())
        .update(with_timeout(
            pb::UpdateRequest {
                agent: "robot".into(),
                changes: vec![add("cube_lane", "isOnTopOf", "table_1")],
                ..Default::default()
            },
            Duration::from_secs(10),
        ))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(written.version, before + 1);
    assert!(
        start.elapsed() < Duration::from_secs(5),
        "{:?}",
        start.elapsed()
    );
    for call in running {
        call.abort();
    }
}

/// Eight clients for `KBREG_SOAK_SECONDS` (default 4; the closing measure is 600 against a
/// release server, `KBREG_SERVER_BIN`): writes that add facts and take back those of the
/// client's fifth write before (the agent stays near its size: what grows is what the server
/// keeps beyond its data), queries, REG calls and whole-agent diffs at once. The server's
/// resident memory, sampled every 250 ms, stays under 100 MB (it once reached 740 MB while a
/// restart held the same data in 30 MB).
#[tokio::test(flavor = "multi_thread")]
async fn a_mixed_soak_with_concurrent_diffs_stays_under_100_mb() {
    let server = Server::start(&[]);
    let seconds: u64 = std::env::var("KBREG_SOAK_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(4);
    let until = Instant::now() + Duration::from_secs(seconds);
    let mut tasks = Vec::new();
    for c in 0..8 {
        let ch = server.channel().await;
        tasks.push(tokio::spawn(async move { soak_client(ch, c, until).await }));
    }
    let (mut peak, mut samples) = (0u64, Vec::new());
    let started = Instant::now();
    while Instant::now() < until {
        tokio::time::sleep(Duration::from_millis(250)).await;
        let rss = server.rss_bytes();
        peak = peak.max(rss);
        if (samples.len() as u64) < started.elapsed().as_secs() / 30 + 1 {
            samples.push((started.elapsed().as_secs(), rss >> 20));
        }
    }
    let mut calls = [0usize; 4];
    for t in tasks {
        let done = t.await.unwrap();
        for (total, n) in calls.iter_mut().zip(done) {
            *total += n;
        }
    }
    let facts = version(&server.channel().await, "robot").await;
    eprintln!(
        "soak {seconds} s: {} writes, {} queries, {} REG calls, {} diffs (robot at version \
         {facts}); RSS peak {} MiB, end {} MiB; (s, MiB) every 30 s: {samples:?}",
        calls[0],
        calls[1],
        calls[2],
        calls[3],
        peak >> 20,
        server.rss_bytes() >> 20
    );
    assert!(calls.iter().all(|n| *n > 0), "{calls:?}");
    assert!(peak < 100 << 20, "RSS peaked at {} MiB", peak >> 20);
}

/// One soak client's calls in turn (write, query, REG, diff): how many of each answered.
async fn soak_client(ch: Channel, c: usize, until: Instant) -> [usize; 4] {
    let mut facts = FactsClient::new(ch.clone());
    let mut sparql = SparqlClient::new(ch.clone());
    let mut reg = RegClient::new(ch.clone());
    let mut diff = BeliefDiffClient::new(ch);
    let mut done = [0usize; 4];
    let mut i = 0usize;
    while Instant::now() < until {
        i += 1;
        let ok = match i % 4 {
            0 => {
                // 20 facts added, those of the fifth write before taken back
                let mut changes: Vec<pb::Change> = (0..20)
                    .map(|k| add(&format!("soak{c}_{i}_{k}"), "isOnTopOf", "table_1"))
                    .collect();
                if i > 20 {
                    changes.extend((0..20).map(|k| pb::Change {
                        kind: Some(pb::change::Kind::Remove(pb::Triple {
                            subject: format!("soak{c}_{}_{k}", i - 20),
                            predicate: "isOnTopOf".into(),
                            object: support::ent("table_1"),
                        })),
                    }));
                }
                let request = pb::UpdateRequest {
                    agent: "robot".into(),
                    changes,
                    ..Default::default()
                };
                facts
                    .update(with_timeout(request, Duration::from_secs(20)))
                    .await
                    .is_ok()
            }
            1 => sparql
                .query(query(
                    "robot",
                    "SELECT (COUNT(*) AS ?n) WHERE { ?s :isOnTopOf :table_1 }",
                ))
                .await
                .is_ok(),
            2 => reg
                .refer(pb::ReferRequest {
                    agent: "human_0".into(),
                    target: format!("C{}", 1 + (c + i) % 7),
                    ..Default::default()
                })
                .await
                .is_ok(),
            _ => diff
                .diff(pb::DiffRequest {
                    first: "robot".into(),
                    second: "human_0".into(),
                    ..Default::default()
                })
                .await
                .is_ok(),
        };
        done[i % 4] += usize::from(ok);
    }
    done
}

/// Silent TCP connections (no request, no handshake) from one peer, four times the listener's
/// limit, do not lock a real client of that peer out for the first-request timeout (once,
/// 512 of them locked every client out for 120 s): a new connection of a peer that has its
/// share open closes that peer's oldest never-used one.
#[tokio::test(flavor = "multi_thread")]
async fn silent_connections_do_not_lock_real_clients_out() {
    let server = Server::start(&["--max-connections", "64", "--first-request-timeout", "60"]);
    let addr = server.grpc.clone();
    let silent: Vec<std::net::TcpStream> = (0..256)
        .filter_map(|_| std::net::TcpStream::connect(&addr).ok())
        .collect();
    assert!(!silent.is_empty());
    let started = Instant::now();
    let ch = tokio::time::timeout(Duration::from_secs(10), server.channel())
        .await
        .expect("a real client connects while silent ones are open");
    let r = SparqlClient::new(ch)
        .query(with_timeout(
            query("robot", "ASK { ?s ?p ?o }"),
            Duration::from_secs(10),
        ))
        .await;
    assert!(r.is_ok(), "{r:?}");
    assert!(
        started.elapsed() < Duration::from_secs(10),
        "{:?}",
        started.elapsed()
    );
    drop(silent);
}

/// The listener's connection limits (`--idle-timeout`, `--max-connections`): slow headers
/// and idle connections are closed, and the endpoint still answers.
#[test]
fn slow_headers_and_idle_connections_are_closed() {
    use std::io::{Read, Write};
    use std::net::TcpStream;
    use support::http::http_addr;
    let s = Server::start_with_http(&["--idle-timeout", "1", "--max-connections", "4"]);
    let addr = http_addr(&s).to_string();
    let mut slow: Vec<TcpStream> = (0..6)
        .map(|_| {
            let mut t = TcpStream::connect(&addr).unwrap();
            t.write_all(b"GET /sparql?query=ASK%20%7B%7D HTTP/1.1\r\nHost: localhost\r\n")
                .unwrap();
            t
        })
        .collect();
    std::thread::sleep(Duration::from_millis(1800));
    for t in &mut slow {
        t.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let mut buf = Vec::new();
        let _ = t.read_to_end(&mut buf); // closed: end of stream or a reset, never a hang
    }
    assert!(
        s.get("/agents/robot/sparql?query=ASK%20%7B%7D", None)
            .boolean()
    );
}
