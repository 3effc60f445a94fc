//! The gRPC service end to end: the `kbreg serve` binary on a free loopback port, driven by the
//! generated tonic clients.

use std::path::PathBuf;
use std::time::{Duration, Instant};
mod support;
use support::{Server, assert_status, ent, hard_scene, triple};
use tonic::transport::Channel;
use tonic::{Code, Request};

use kbreg_server::pb;

use pb::agents_client::AgentsClient;
use pb::belief_diff_client::BeliefDiffClient;
use pb::facts_client::FactsClient;
use pb::reg_client::RegClient;
use pb::sparql_client::SparqlClient;

struct Clients {
    agents: AgentsClient<Channel>,
    facts: FactsClient<Channel>,
    sparql: SparqlClient<Channel>,
    diff: BeliefDiffClient<Channel>,
    reg: RegClient<Channel>,
}

async fn clients(server: &Server) -> Clients {
    let ch = server.channel().await;
    Clients {
        agents: AgentsClient::new(ch.clone()),
        facts: FactsClient::new(ch.clone()),
        sparql: SparqlClient::new(ch.clone()),
        diff: BeliefDiffClient::new(ch.clone()),
        reg: RegClient::new(ch),
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn document(path: &str) -> pb::Document {
    pb::Document {
        name: path.to_string(),
        format: String::new(),
        content: std::fs::read_to_string(root().join(path)).unwrap(),
    }
}

fn text_document(name: &str, content: String) -> pb::Document {
    pb::Document {
        name: name.to_string(),
        format: "ttl".into(),
        content,
    }
}

/// The common ground and the table of the sorting task, as documents.
fn table_documents() -> Vec<pb::Document> {
    vec![
        document("ontologies/common/tabletop.ttl"),
        document("ontologies/sorting/table.ttl"),
    ]
}

fn add(s: &str, p: &str, o: &str) -> pb::Change {
    pb::Change {
        kind: Some(pb::change::Kind::Add(triple(s, p, o))),
    }
}

fn replace(s: &str, p: &str, values: &[&str]) -> pb::Change {
    pb::Change {
        kind: Some(pb::change::Kind::Replace(pb::ReplaceValues {
            subject: s.into(),
            predicate: p.into(),
            values: values.iter().map(|v| ent(v).unwrap()).collect(),
        })),
    }
}

fn overlay(changes: Vec<pb::Change>) -> Option<pb::Overlay> {
    Some(pb::Overlay { changes })
}

fn refer(agent: &str, target: &str) -> pb::ReferRequest {
    pb::ReferRequest {
        agent: agent.into(),
        target: target.into(),
        ..Default::default()
    }
}

fn patterns(a: &pb::RegAnswer) -> Vec<String> {
    a.triples
        .iter()
        .map(|t| format!("{} {} {}", t.subject, t.predicate, t.object))
        .collect()
}

async fn create(c: &mut Clients, name: &str, documents: Vec<pb::Document>) -> pb::AgentInfo {
    c.agents
        .create_agent(pb::CreateAgentRequest {
            name: name.into(),
            documents,
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner()
        .agent
        .unwrap()
}

#[tokio::test]
async fn agents_are_created_forked_loaded_listed_and_deleted() {
    let ontologies = root().join("ontologies").display().to_string();
    let server = Server::start(&["--allow-load", &ontologies]);
    let mut c = clients(&server).await;
    let names =
        |l: pb::ListAgentsResponse| l.agents.into_iter().map(|a| a.name).collect::<Vec<_>>();
    let list = c
        .agents
        .list_agents(pb::ListAgentsRequest {})
        .await
        .unwrap();
    assert_eq!(names(list.into_inner()), ["human_0", "robot"]);

    let empty = create(&mut c, "empty", vec![]).await;
    assert_eq!(empty.version, 0);
    let paths = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "from_paths".into(),
            paths: vec![
                root().join("ontologies/common").display().to_string(),
                root()
                    .join("ontologies/examples/keys.ttl")
                    .display()
                    .to_string(),
            ],
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(paths.loaded.unwrap().sources.len(), 2);
    assert!(paths.agent.unwrap().asserted_facts > 0);

    let fork = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "fork".into(),
            fork_of: "human_0".into(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner()
        .agent
        .unwrap();
    let human = c
        .agents
        .get_agent(pb::GetAgentRequest {
            name: "human_0".into(),
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(fork.asserted_facts, human.asserted_facts);

    let loaded = c
        .agents
        .load(pb::LoadRequest {
            agent: "empty".into(),
            documents: table_documents(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(loaded.agent.unwrap().version, 1, "one load, one version");
    assert_eq!(loaded.loaded.unwrap().sources.len(), 2);

    c.agents
        .delete_agent(pb::DeleteAgentRequest {
            name: "fork".into(),
        })
        .await
        .unwrap();
    let list = c
        .agents
        .list_agents(pb::ListAgentsRequest {})
        .await
        .unwrap();
    assert_eq!(
        names(list.into_inner()),
        ["empty", "from_paths", "human_0", "robot"]
    );

    // errors
    let again = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "robot".into(),
            ..Default::default()
        })
        .await;
    assert_status(again, Code::AlreadyExists, &["robot"]);
    let bad = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "a b".into(),
            ..Default::default()
        })
        .await;
    assert_status(bad, Code::InvalidArgument, &["a b"]);
    let both = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "x".into(),
            fork_of: "robot".into(),
            paths: vec!["a.ttl".into()],
            ..Default::default()
        })
        .await;
    assert_status(both, Code::InvalidArgument, &["fork_of"]);
    let broken = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "broken".into(),
            documents: vec![text_document("broken.ttl", ":a :b".into())],
            ..Default::default()
        })
        .await;
    assert_status(
        broken,
        Code::InvalidArgument,
        &["documents[0]", "broken.ttl"],
    );
    let missing = c
        .agents
        .load(pb::LoadRequest {
            agent: "robot".into(),
            paths: vec!["/nonexistent/scene.ttl".into()],
            ..Default::default()
        })
        .await;
    assert_status(
        missing,
        Code::PermissionDenied,
        &["paths[0]", "/nonexistent/scene.ttl", "--allow-load"],
    );
    let gone = c
        .agents
        .delete_agent(pb::DeleteAgentRequest {
            name: "fork".into(),
        })
        .await;
    assert_status(gone, Code::NotFound, &["fork"]);
    let list = c
        .agents
        .list_agents(pb::ListAgentsRequest {})
        .await
        .unwrap();
    assert!(!names(list.into_inner()).contains(&"broken".to_string()));
}

#[tokio::test]
async fn updates_are_atomic_and_checked_against_the_expected_version() {
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    let v0 = c
        .agents
        .get_agent(pb::GetAgentRequest {
            name: "robot".into(),
        })
        .await
        .unwrap()
        .into_inner()
        .version;
    let update = |changes, expected_version| pb::UpdateRequest {
        agent: "robot".into(),
        changes,
        expected_version,
    };
    let v1 = c
        .facts
        .update(update(
            vec![
                replace("C1", "isInArea", &["area_black"]),
                add("C13", "isA", "Cube"),
            ],
            Some(v0),
        ))
        .await
        .unwrap()
        .into_inner()
        .version;
    assert_eq!(v1, v0 + 1);
    // the second change is bad: nothing of the batch is applied
    let bad = c
        .facts
        .update(update(
            vec![add("C14", "isA", "Cube"), add("C14", "isOnTop", "table_1")],
            None,
        ))
        .await;
    assert_status(bad, Code::InvalidArgument, &["changes[1]", "isOnTop"]);
    let d = c
        .facts
        .describe(pb::DescribeRequest {
            agent: "robot".into(),
            entity: "C14".into(),
            ..Default::default()
        })
        .await;
    assert_status(d, Code::NotFound, &["entity", "C14"]);
    let stale = c
        .facts
        .update(update(vec![add("C15", "isA", "Cube")], Some(v0)))
        .await;
    assert_status(stale, Code::FailedPrecondition, &["robot", "expected"]);
    let empty = c
        .facts
        .update(update(vec![pb::Change { kind: None }], None))
        .await;
    assert_status(empty, Code::InvalidArgument, &["changes[0]"]);
    let unknown = c
        .facts
        .update(pb::UpdateRequest {
            agent: "nobody".into(),
            ..Default::default()
        })
        .await;
    assert_status(unknown, Code::NotFound, &["nobody"]);
    // reads can be pinned to a version too
    let pinned = c
        .reg
        .refer(pb::ReferRequest {
            expected_version: Some(v0),
            ..refer("robot", "C12")
        })
        .await;
    assert_status(pinned, Code::FailedPrecondition, &["expected"]);
}

#[tokio::test]
async fn overlay_reads_equal_fork_reads_and_write_nothing() {
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    let changes = vec![
        replace("C4", "isInArea", &["area_black"]),
        add("C13", "isA", "Cube"),
        add("C13", "hasColor", "yellow"),
        add("C13", "isInArea", "area_red"),
    ];
    c.agents
        .create_agent(pb::CreateAgentRequest {
            name: "planned".into(),
            fork_of: "human_0".into(),
            ..Default::default()
        })
        .await
        .unwrap();
    c.facts
        .update(pb::UpdateRequest {
            agent: "planned".into(),
            changes: changes.clone(),
            expected_version: None,
        })
        .await
        .unwrap();
    let before = c
        .agents
        .get_agent(pb::GetAgentRequest {
            name: "human_0".into(),
        })
        .await
        .unwrap()
        .into_inner();
    for target in ["C4", "C13", "C1"] {
        let forked = c
            .reg
            .refer(refer("planned", target))
            .await
            .unwrap()
            .into_inner();
        let overlaid = c
            .reg
            .refer(pb::ReferRequest {
                overlay: overlay(changes.clone()),
                ..refer("human_0", target)
            })
            .await
            .unwrap()
            .into_inner();
        assert_eq!(forked.answer, overlaid.answer, "{target}");
        assert_eq!(overlaid.version, before.version);
    }
    let yellow = c
        .reg
        .refer(refer("planned", "C4"))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(
        yellow.answer.unwrap().text,
        "the yellow cube in the black area"
    );
    for entity in ["C4", "area_black"] {
        let describe = |agent: &str, overlay| pb::DescribeRequest {
            agent: agent.into(),
            entity: entity.into(),
            overlay,
            expected_version: None,
        };
        let a = c
            .facts
            .describe(describe("planned", None))
            .await
            .unwrap()
            .into_inner();
        let b = c
            .facts
            .describe(describe("human_0", overlay(changes.clone())))
            .await
            .unwrap()
            .into_inner();
        assert_eq!(
            (a.types, a.outgoing, a.incoming),
            (b.types, b.outgoing, b.incoming)
        );
    }
    let q = "SELECT ?c ?a WHERE { ?c a :Cube ; :isInArea ?a } ORDER BY ?c";
    let query = |agent: &str, overlay| pb::QueryRequest {
        agent: agent.into(),
        query: q.into(),
        overlay,
        ..Default::default()
    };
    let a = c
        .sparql
        .query(query("planned", None))
        .await
        .unwrap()
        .into_inner();
    let b = c
        .sparql
        .query(query("human_0", overlay(changes.clone())))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(a.result, b.result);
    let d = c
        .diff
        .diff(pb::DiffRequest {
            first: "planned".into(),
            second: "human_0".into(),
            second_overlay: overlay(changes.clone()),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert!(
        d.only_in_first.is_empty() && d.only_in_second.is_empty(),
        "{d:?}"
    );
    let after = c
        .agents
        .get_agent(pb::GetAgentRequest {
            name: "human_0".into(),
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(after, before, "overlays write nothing");
    let bad = c
        .reg
        .refer(pb::ReferRequest {
            overlay: overlay(vec![add("C1", "", "x")]),
            ..refer("human_0", "C1")
        })
        .await;
    assert_status(
        bad,
        Code::InvalidArgument,
        &["overlay.changes[0].add.predicate"],
    );
    let bad = c
        .reg
        .refer(pb::ReferRequest {
            overlay: overlay(vec![add("C1", "isOnTop", "table_1")]),
            ..refer("human_0", "C1")
        })
        .await;
    assert_status(
        bad,
        Code::InvalidArgument,
        &["overlay.changes[0]", "isOnTop"],
    );
}

#[tokio::test]
async fn descriptions_and_belief_differences() {
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    let d = c
        .facts
        .describe(pb::DescribeRequest {
            agent: "human_0".into(),
            entity: "C1".into(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    let ty = |name: &str| d.types.iter().find(|t| t.class_name == name).cloned();
    assert!(ty("Cube").unwrap().asserted);
    assert!(!ty("Pickable").unwrap().asserted);
    let rel = |lines: &[pb::RelationFact], p: &str| {
        lines.iter().find(|r| r.predicate == p).cloned().unwrap()
    };
    let area = rel(&d.outgoing, "isInArea");
    assert!(area.asserted && area.direct);
    assert_eq!(area.object, ent("area_red"));
    let lifted = rel(&d.outgoing, "isIn");
    assert!(!lifted.asserted && !lifted.direct);
    let inverse = rel(&d.incoming, "hasIn");
    assert_eq!(inverse.subject, "area_red");
    assert!(!inverse.asserted);

    // the robot sees C1 move, the human does not
    c.facts
        .update(pb::UpdateRequest {
            agent: "robot".into(),
            changes: vec![replace("C1", "isInArea", &["area_white"])],
            expected_version: None,
        })
        .await
        .unwrap();
    let diff = c
        .diff
        .diff(pb::DiffRequest {
            first: "robot".into(),
            second: "human_0".into(),
            entity: "C1".into(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    let show = |ts: &[pb::Triple]| {
        ts.iter()
            .map(|t| match t.object.as_ref().and_then(|o| o.kind.clone()) {
                Some(pb::value::Kind::Entity(e)) => format!("{} {} {e}", t.subject, t.predicate),
                other => format!("{} {} {other:?}", t.subject, t.predicate),
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(
        show(&diff.only_in_first),
        [
            "C1 GeometricalRelation area_white",
            "C1 VisualRelation area_white",
            "C1 isIn area_white",
            "C1 isInArea area_white"
        ]
    );
    assert_eq!(
        show(&diff.only_in_second),
        [
            "C1 GeometricalRelation area_red",
            "C1 VisualRelation area_red",
            "C1 isIn area_red",
            "C1 isInArea area_red"
        ]
    );
    let unknown = c
        .diff
        .diff(pb::DiffRequest {
            first: "robot".into(),
            second: "human_0".into(),
            entity: "C99".into(),
            ..Default::default()
        })
        .await;
    assert_status(unknown, Code::NotFound, &["entity", "C99"]);
    let unknown = c
        .diff
        .diff(pb::DiffRequest {
            first: "robot".into(),
            second: "nobody".into(),
            ..Default::default()
        })
        .await;
    assert_status(unknown, Code::NotFound, &["second", "nobody"]);
}

#[tokio::test]
async fn sparql_queries_and_updates() {
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    let query = |q: &str, format: pb::ResultFormat| pb::QueryRequest {
        agent: "human_0".into(),
        query: q.into(),
        format: format as i32,
        ..Default::default()
    };
    let red = "SELECT ?c WHERE { ?c :isIn :area_red } ORDER BY ?c";
    let a = c
        .sparql
        .query(query(red, pb::ResultFormat::Json))
        .await
        .unwrap()
        .into_inner();
    let Some(pb::query_response::Result::Solutions(s)) = &a.result else {
        panic!("solutions expected: {a:?}")
    };
    assert_eq!(s.variables, ["c"]);
    let names: Vec<&str> = s.rows.iter().map(|r| r.values[0].name.as_str()).collect();
    assert_eq!(names, ["C1", "C10", "C2", "C3"]);
    assert_eq!(a.media_type, "application/sparql-results+json");
    assert!(String::from_utf8_lossy(&a.serialized).contains("\"bindings\""));
    let ask = c
        .sparql
        .query(query(
            "ASK { :C2 :hasDigit ?d . ?d rdfs:label \"1\"@en }",
            pb::ResultFormat::Unspecified,
        ))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(ask.result, Some(pb::query_response::Result::Boolean(true)));
    let graph = c
        .sparql
        .query(query(
            "CONSTRUCT { ?c :inRed true } WHERE { ?c :isInArea :area_red }",
            pb::ResultFormat::Turtle,
        ))
        .await
        .unwrap()
        .into_inner();
    let Some(pb::query_response::Result::Graph(g)) = &graph.result else {
        panic!("graph expected")
    };
    assert_eq!(g.triples.len(), 4);
    assert_eq!(graph.media_type, "text/turtle");

    let v = c
        .sparql
        .update(pb::SparqlUpdateRequest {
            agent: "human_0".into(),
            update: "DELETE { :C1 :isInArea ?a } INSERT { :C1 :isInArea :area_black } WHERE { :C1 :isInArea ?a }".into(),
        })
        .await
        .unwrap()
        .into_inner()
        .version;
    let a = c
        .sparql
        .query(query(red, pb::ResultFormat::Unspecified))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(a.version, v);
    let Some(pb::query_response::Result::Solutions(s)) = &a.result else {
        panic!()
    };
    assert_eq!(s.rows.len(), 3);

    let syntax = c
        .sparql
        .query(query(
            "SELECT ?x WHERE { ?x a }",
            pb::ResultFormat::Unspecified,
        ))
        .await;
    assert_status(syntax, Code::InvalidArgument, &["query", "syntax"]);
    let format = c.sparql.query(query(red, pb::ResultFormat::Turtle)).await;
    assert_status(format, Code::InvalidArgument, &["format"]);
    let unsupported = c
        .sparql
        .update(pb::SparqlUpdateRequest {
            agent: "human_0".into(),
            update: "CLEAR GRAPH <http://example.org/g>".into(),
        })
        .await;
    assert_status(unsupported, Code::InvalidArgument, &["CLEAR"]);
}

#[tokio::test]
async fn refer_batch_rank_and_next_through_cursors() {
    let server = Server::start(&["--cursor-ttl", "0.5"]);
    let mut c = clients(&server).await;
    let yellow = c
        .reg
        .refer(refer("human_0", "C4"))
        .await
        .unwrap()
        .into_inner();
    let a = yellow.answer.unwrap();
    assert!(a.success);
    assert_eq!(a.text, "the yellow cube");
    assert_eq!(patterns(&a), ["?0 isA Cube", "?0 hasColor yellow"]);
    assert_eq!(a.triples[1].subject_entity, "C4");
    assert_eq!(a.cost, 2.0);
    assert!(yellow.cursor.is_empty());

    let named = c
        .reg
        .refer(refer("human_0", "area_red"))
        .await
        .unwrap()
        .into_inner();
    let named = named.answer.unwrap();
    assert!(named.success && named.named);
    assert_eq!((named.text.as_str(), named.cost), ("the red area", 0.0));

    let batch = c
        .reg
        .refer_batch(pb::ReferBatchRequest {
            agent: "human_0".into(),
            targets: ["C4", "C3", "C7"]
                .iter()
                .map(|t| pb::BatchTarget {
                    target: t.to_string(),
                    options: None,
                })
                .collect(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(batch.answers.len(), 3);
    let sum: f64 = batch.answers.iter().map(|a| a.cost).sum();
    assert_eq!(batch.total_cost, sum);
    assert!(batch.all_succeeded);

    let rank = c
        .reg
        .rank(pb::RankRequest {
            agent: "human_0".into(),
            candidates: vec!["C3".into(), "C4".into(), "C1".into()],
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(rank.answers[0].target, "C1", "ties break by name");
    assert_eq!(rank.answers[2].target, "C3");
    assert!(rank.answers.windows(2).all(|w| w[0].cost <= w[1].cost));

    // the next-best expressions, then the cursor expires
    let first = c
        .reg
        .refer(pb::ReferRequest {
            keep_cursor: true,
            ..refer("human_0", "C2")
        })
        .await
        .unwrap()
        .into_inner();
    assert!(!first.cursor.is_empty());
    assert_eq!(first.cursor_ttl_ms, 500);
    let best = first.answer.unwrap();
    let next = c
        .reg
        .next(pb::NextRequest {
            cursor: first.cursor.clone(),
            max_nodes: None,
        })
        .await
        .unwrap()
        .into_inner();
    let second = next.answer.unwrap();
    assert!(second.success);
    assert!(second.cost >= best.cost);
    assert_ne!(patterns(&second), patterns(&best));
    assert_eq!(next.version, first.version);
    tokio::time::sleep(Duration::from_millis(700)).await;
    let expired = c
        .reg
        .next(pb::NextRequest {
            cursor: first.cursor.clone(),
            max_nodes: None,
        })
        .await;
    assert_status(expired, Code::NotFound, &["cursor", "expired"]);
    let none = c.reg.next(pb::NextRequest::default()).await;
    assert_status(none, Code::InvalidArgument, &["cursor"]);
}

#[tokio::test]
async fn every_error_names_its_field_or_entity() {
    let server = Server::start(&["--max-cursors", "2", "--max-message-mib", "1"]);
    let mut c = clients(&server).await;
    let unknown = c.reg.refer(refer("nobody", "C1")).await;
    assert_status(unknown, Code::NotFound, &["unknown agent `nobody`"]);
    let target = c.reg.refer(refer("human_0", "C99")).await;
    assert_status(target, Code::NotFound, &["target", "C99"]);
    let empty = c.reg.refer(refer("human_0", "")).await;
    assert_status(empty, Code::InvalidArgument, &["target"]);
    let options = |o: pb::RegOptions| pb::ReferRequest {
        options: Some(o),
        ..refer("human_0", "C1")
    };
    let context = c
        .reg
        .refer(options(pb::RegOptions {
            context: vec![triple("?0", "isOnTop", "table_1")],
            ..Default::default()
        }))
        .await;
    assert_status(context, Code::InvalidArgument, &["options", "isOnTop"]);
    let context = c
        .reg
        .refer(options(pb::RegOptions {
            context: vec![
                triple("?0", "isInArea", "area_red"),
                pb::Triple {
                    object: None,
                    ..triple("?0", "hasColor", "")
                },
            ],
            ..Default::default()
        }))
        .await;
    assert_status(
        context,
        Code::InvalidArgument,
        &["options.context[1].object"],
    );
    let symbol = c
        .reg
        .refer(options(pb::RegOptions {
            context: vec![triple("?0", "isInArea", "?1")],
            symbols: [("?1".to_string(), "area_nowhere".to_string())].into(),
            ..Default::default()
        }))
        .await;
    assert_status(symbol, Code::NotFound, &["area_nowhere"]);
    // a variable number past 2^32 - 2 is refused (one such request once aborted the server)
    let number = c
        .reg
        .refer(options(pb::RegOptions {
            context: vec![triple("?0", "isInArea", "?99999999994")],
            symbols: [("?99999999994".to_string(), "area_red".to_string())].into(),
            ..Default::default()
        }))
        .await;
    assert_status(number, Code::InvalidArgument, &["?99999999994"]);
    let cost = c
        .reg
        .refer(options(pb::RegOptions {
            typing_cost: Some(-1.0),
            ..Default::default()
        }))
        .await;
    assert_status(cost, Code::InvalidArgument, &["options", "typing cost"]);
    let property = c
        .reg
        .refer(options(pb::RegOptions {
            property_costs: [("hasColour".to_string(), 2.0)].into(),
            ..Default::default()
        }))
        .await;
    assert_status(property, Code::InvalidArgument, &["hasColour"]);
    let batch = c
        .reg
        .refer_batch(pb::ReferBatchRequest {
            agent: "human_0".into(),
            targets: vec![
                pb::BatchTarget {
                    target: "C1".into(),
                    options: None,
                },
                pb::BatchTarget {
                    target: "C2".into(),
                    options: Some(pb::RegOptions {
                        usable_properties: vec!["hasShade".into()],
                        ..Default::default()
                    }),
                },
            ],
            ..Default::default()
        })
        .await;
    assert_status(batch, Code::InvalidArgument, &["targets[1]", "hasShade"]);
    let batch = c
        .reg
        .refer_batch(pb::ReferBatchRequest {
            agent: "human_0".into(),
            targets: vec![pb::BatchTarget {
                target: "C77".into(),
                options: None,
            }],
            ..Default::default()
        })
        .await;
    assert_status(batch, Code::NotFound, &["targets[0].target", "C77"]);
    let rank = c
        .reg
        .rank(pb::RankRequest {
            agent: "human_0".into(),
            candidates: vec!["C1".into(), "C88".into()],
            ..Default::default()
        })
        .await;
    assert_status(rank, Code::NotFound, &["candidates[1]", "C88"]);
    let literal_target = c.reg.refer(refer("human_0", "Cube")).await;
    assert_status(
        literal_target,
        Code::InvalidArgument,
        &["Cube", "not an individual"],
    );

    // resource limits: the cursor table, the message size
    for _ in 0..2 {
        c.reg
            .refer(pb::ReferRequest {
                keep_cursor: true,
                ..refer("human_0", "C1")
            })
            .await
            .unwrap();
    }
    let full = c
        .reg
        .refer(pb::ReferRequest {
            keep_cursor: true,
            ..refer("human_0", "C1")
        })
        .await;
    assert_status(full, Code::ResourceExhausted, &["keep_cursor", "cursors"]);
    let big = c
        .agents
        .load(pb::LoadRequest {
            agent: "human_0".into(),
            documents: vec![text_document("big.ttl", "#".repeat(2 << 20))],
            ..Default::default()
        })
        .await;
    assert_status(big, Code::ResourceExhausted, &["too large"]);
    // the server is still up
    c.reg.refer(refer("human_0", "C12")).await.unwrap();
}

/// Forty cubes with forty attributes (named values: no landmarks): `X0` has every attribute
/// at `v0`, and each `Xi` differs from it in attribute `p<i>` alone. Singling out `X0` needs
/// thirty-nine attributes, and the search meets the cheaper subsets first: it would run for a
/// very long time, one cheap node after the other.
#[tokio::test]
async fn the_deadline_bounds_the_search() {
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    create(
        &mut c,
        "hard",
        vec![
            document("ontologies/common/tabletop.ttl"),
            text_document("hard.ttl", hard_scene()),
        ],
    )
    .await;
    let started = Instant::now();
    let mut req = Request::new(refer("hard", "X0"));
    req.set_timeout(Duration::from_millis(300));
    match c.reg.refer(req).await {
        Ok(r) => {
            let a = r.into_inner().answer.unwrap();
            assert!(!a.success && a.budget_exhausted, "{a:?}");
            assert!(!a.distractors.is_empty());
            eprintln!("deadline: budget exhausted after {} nodes", a.nodes);
        }
        Err(s) => {
            assert_eq!(s.code(), Code::DeadlineExceeded, "{}", s.message());
            eprintln!("deadline: {}", s.message());
        }
    }
    assert!(
        started.elapsed() < Duration::from_secs(2),
        "{:?}",
        started.elapsed()
    );
    let bounded = c
        .reg
        .refer(pb::ReferRequest {
            options: Some(pb::RegOptions {
                max_nodes: Some(50),
                ..Default::default()
            }),
            ..refer("hard", "X0")
        })
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    assert!(bounded.budget_exhausted && bounded.nodes <= 51);
}

#[tokio::test]
async fn health_and_reflection_v1_and_v1alpha() {
    use tonic_health::pb::health_check_response::ServingStatus;
    use tonic_health::pb::{HealthCheckRequest, health_client::HealthClient};
    let server = Server::start(&[]);
    let ch = server.channel().await;
    let mut health = HealthClient::new(ch.clone());
    for service in ["", "kbreg.v1.Reg", "kbreg.v1.Agents"] {
        let status = health
            .check(HealthCheckRequest {
                service: service.into(),
            })
            .await
            .unwrap()
            .into_inner()
            .status;
        assert_eq!(status, ServingStatus::Serving as i32, "{service}");
    }

    let expected = [
        "grpc.health.v1.Health",
        "kbreg.v1.Agents",
        "kbreg.v1.BeliefDiff",
        "kbreg.v1.Facts",
        "kbreg.v1.Reg",
        "kbreg.v1.Sparql",
    ];
    {
        use tonic_reflection::pb::v1::ServerReflectionRequest;
        use tonic_reflection::pb::v1::server_reflection_client::ServerReflectionClient;
        use tonic_reflection::pb::v1::server_reflection_request::MessageRequest;
        use tonic_reflection::pb::v1::server_reflection_response::MessageResponse;
        let mut client = ServerReflectionClient::new(ch.clone());
        let requests = vec![
            ServerReflectionRequest {
                host: String::new(),
                message_request: Some(MessageRequest::ListServices(String::new())),
            },
            ServerReflectionRequest {
                host: String::new(),
                message_request: Some(MessageRequest::FileContainingSymbol("kbreg.v1.Reg".into())),
            },
        ];
        let mut stream = client
            .server_reflection_info(tokio_stream::iter(requests))
            .await
            .unwrap()
            .into_inner();
        let Some(MessageResponse::ListServicesResponse(list)) =
            stream.message().await.unwrap().unwrap().message_response
        else {
            panic!("a service list")
        };
        let names: Vec<String> = list.service.into_iter().map(|s| s.name).collect();
        for e in expected {
            assert!(names.iter().any(|n| n == e), "{e} in {names:?}");
        }
        let Some(MessageResponse::FileDescriptorResponse(files)) =
            stream.message().await.unwrap().unwrap().message_response
        else {
            panic!("a file descriptor")
        };
        assert!(!files.file_descriptor_proto.is_empty());
    }
    {
        use tonic_reflection::pb::v1alpha::ServerReflectionRequest;
        use tonic_reflection::pb::v1alpha::server_reflection_client::ServerReflectionClient;
        use tonic_reflection::pb::v1alpha::server_reflection_request::MessageRequest;
        use tonic_reflection::pb::v1alpha::server_reflection_response::MessageResponse;
        let mut client = ServerReflectionClient::new(ch);
        let requests = vec![ServerReflectionRequest {
            host: String::new(),
            message_request: Some(MessageRequest::ListServices(String::new())),
        }];
        let mut stream = client
            .server_reflection_info(tokio_stream::iter(requests))
            .await
            .unwrap()
            .into_inner();
        let Some(MessageResponse::ListServicesResponse(list)) =
            stream.message().await.unwrap().unwrap().message_response
        else {
            panic!("a service list")
        };
        let names: Vec<String> = list.service.into_iter().map(|s| s.name).collect();
        assert!(names.iter().any(|n| n == "kbreg.v1.Reg"), "{names:?}");
    }
}

/// The concurrency scene: twins `A` and `B` that every update moves together (a REG that saw
/// half an update could tell them apart), distinct cubes `K0`…`K3`, and a tag that every update
/// changes (so that every update makes a version).
fn concurrency_scene() -> String {
    let mut s = String::from(
        "@prefix : <http://kbreg.org/onto#> .\n@prefix owl: <http://www.w3.org/2002/07/owl#> .\n\
         :hasTag a owl:DatatypeProperty .\n:tracker a :Object .\n\
         :A a :Cube ; :hasColor :blue ; :isInArea :area_red .\n\
         :B a :Cube ; :hasColor :blue ; :isInArea :area_red .\n",
    );
    for (i, colour) in ["red", "green", "yellow", "white"].iter().enumerate() {
        s.push_str(&format!(
            ":K{i} a :Cube ; :hasColor :{colour} ; :isInArea :area_white .\n"
        ));
    }
    s
}

const AREAS: [&str; 3] = ["area_red", "area_white", "area_black"];

/// The `n`-th update of client `client`.
fn concurrent_update(client: usize, n: usize) -> Vec<pb::Change> {
    let area = AREAS[(client + n) % 3];
    let other = AREAS[(client * 7 + n) % 3];
    vec![
        replace("A", "isInArea", &[area]),
        replace("B", "isInArea", &[area]),
        replace(&format!("K{}", n % 4), "isInArea", &[other]),
        pb::Change {
            kind: Some(pb::change::Kind::Replace(pb::ReplaceValues {
                subject: "tracker".into(),
                predicate: "hasTag".into(),
                values: vec![pb::Value {
                    kind: Some(pb::value::Kind::Literal(pb::Literal {
                        value: format!("{client}-{n}"),
                        ..Default::default()
                    })),
                }],
            })),
        },
    ]
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn thirty_two_clients_mix_reg_and_updates_without_error() {
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    let mut docs = table_documents();
    docs.push(text_document("concurrency.ttl", concurrency_scene()));
    let start = create(&mut c, "shared", docs.clone()).await.version;
    let until = Instant::now() + Duration::from_secs(2);
    let mut tasks = Vec::new();
    for client in 0..32 {
        let ch = server.channel().await;
        tasks.push(tokio::spawn(async move {
            let mut reg = RegClient::new(ch.clone());
            let mut facts = FactsClient::new(ch);
            let (mut updates, mut errors, mut calls) = (Vec::new(), Vec::new(), 0usize);
            let mut n = 0;
            while Instant::now() < until {
                n += 1;
                calls += 1;
                if (client + n) % 4 == 0 {
                    let changes = concurrent_update(client, n);
                    match facts
                        .update(pb::UpdateRequest {
                            agent: "shared".into(),
                            changes: changes.clone(),
                            expected_version: None,
                        })
                        .await
                    {
                        Ok(r) => updates.push((r.into_inner().version, changes)),
                        Err(s) => errors.push(format!("update: {s}")),
                    }
                } else if n % 2 == 0 {
                    match reg.refer(refer("shared", "A")).await {
                        Ok(r) => {
                            let a = r.into_inner().answer.unwrap();
                            if a.success || a.distractors != ["B"] {
                                errors.push(format!("saw half an update: {a:?}"));
                            }
                        }
                        Err(s) => errors.push(format!("refer: {s}")),
                    }
                } else {
                    let targets = ["K0", "K1", "K2", "K3"]
                        .iter()
                        .map(|t| pb::BatchTarget {
                            target: t.to_string(),
                            options: None,
                        })
                        .collect();
                    match reg
                        .refer_batch(pb::ReferBatchRequest {
                            agent: "shared".into(),
                            targets,
                            overlay: overlay(vec![replace("K0", "isInArea", &["area_black"])]),
                            ..Default::default()
                        })
                        .await
                    {
                        Ok(r) if r.get_ref().all_succeeded => {}
                        Ok(r) => errors.push(format!("batch failed: {:?}", r.into_inner())),
                        Err(s) => errors.push(format!("batch: {s}")),
                    }
                }
            }
            (updates, errors, calls)
        }));
    }
    let (mut updates, mut errors, mut calls) = (Vec::new(), Vec::new(), 0);
    for t in tasks {
        let (u, e, n) = t.await.unwrap();
        updates.extend(u);
        errors.extend(e);
        calls += n;
    }
    assert!(
        errors.is_empty(),
        "{} errors, first: {:?}",
        errors.len(),
        errors.first()
    );
    assert!(
        updates.len() > 10 && calls > 100,
        "{} updates, {calls} calls",
        updates.len()
    );
    // every update made exactly one version: they were serialised
    updates.sort_by_key(|(v, _)| *v);
    let versions: Vec<u64> = updates.iter().map(|(v, _)| *v).collect();
    let expected: Vec<u64> = (start + 1..=start + updates.len() as u64).collect();
    assert_eq!(versions, expected);
    // the final state is the sequential replay of the updates in version order
    create(&mut c, "replay", docs).await;
    for (_, changes) in updates {
        c.facts
            .update(pb::UpdateRequest {
                agent: "replay".into(),
                changes,
                expected_version: None,
            })
            .await
            .unwrap();
    }
    let d = c
        .diff
        .diff(pb::DiffRequest {
            first: "shared".into(),
            second: "replay".into(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert!(
        d.only_in_first.is_empty() && d.only_in_second.is_empty(),
        "{d:?}"
    );
    eprintln!(
        "concurrency: {calls} calls by 32 clients in 2 s, {} versions",
        versions.len()
    );
}

#[tokio::test]
async fn searches_past_the_inline_budget_get_their_whole_budget() {
    // a small Refer runs first on the receiving worker with 256 nodes at most; one that needs
    // more (this handle: 506 nodes, proven unreferable) is run again with the full budget
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    create(
        &mut c,
        "kitchen",
        vec![document("ontologies/kitchen/kitchen.ttl")],
    )
    .await;
    let refer = |target: &str| pb::ReferRequest {
        agent: "kitchen".into(),
        target: target.into(),
        ..Default::default()
    };
    let big = c
        .reg
        .refer(refer("sink_area_left_bottom_drawer_handle"))
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    let world = kbreg_core::World::new();
    let agent = world
        .create_agent_from(
            "kitchen",
            &[],
            &[root().join("ontologies/kitchen/kitchen.ttl")],
        )
        .unwrap();
    let expected = kbreg_core::RegEngine::new()
        .refer(
            &agent.snapshot(),
            &kbreg_core::reg::RegRequest::new("sink_area_left_bottom_drawer_handle"),
        )
        .unwrap();
    assert!(
        expected.nodes > kbreg_server::service::INLINE_REG_NODES,
        "the case must need more than the inline budget: {} nodes",
        expected.nodes
    );
    assert!(!big.budget_exhausted, "{big:?}");
    assert_eq!(big.nodes, expected.nodes as u64);
    assert_eq!(big.success, expected.success);
    assert_eq!(big.distractors.len(), expected.expression.distractors.len());
    // a small one answers as the library does
    let small = c
        .reg
        .refer(refer("oven_door"))
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    assert!(small.success && !small.budget_exhausted);
    assert_eq!(small.text, "the door of the oven");
}

/// Ontologenius' dialect through gRPC: detected on its launch set (or asked for), said in the
/// summary with the names merged and the property read as a relation; a bad dialect is an
/// error naming the field; imports an inline document cannot follow are listed; query rows give
/// IRIs of other namespaces whole.
#[tokio::test]
async fn ontologenius_dialect_through_create_agent_and_load() {
    let launch = root().join("corpora/ontologenius");
    let server = Server::start(&["--allow-load", &launch.display().to_string()]);
    let mut c = clients(&server).await;
    let path = |f: &str| launch.join(f).display().to_string();
    let created = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "onto".into(),
            paths: [
                "attribute.owl",
                "positionProperty.owl",
                "test_individuals.owl",
            ]
            .map(path)
            .to_vec(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    let loaded = created.loaded.unwrap();
    assert_eq!(loaded.dialect, "ontologenius");
    assert!(
        loaded.dialect_reason.contains("ontologenius#"),
        "{loaded:?}"
    );
    assert!(
        loaded.merged_iris.iter().any(|m| m.ends_with("objects#Affair <- https://github.com/sarthou/ontologenius/blob/master/files/attribute#Affair")),
        "{:?}",
        loaded.merged_iris
    );
    assert!(
        loaded.warnings.iter().any(|w| w.contains("`isOn`")),
        "{loaded:?}"
    );
    let rows = c
        .sparql
        .query(pb::QueryRequest {
            agent: "onto".into(),
            query: "SELECT ?p WHERE { :blue_cube ?p :green_cube } ORDER BY ?p".into(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    let Some(pb::query_response::Result::Solutions(s)) = rows.result else {
        panic!("solutions expected")
    };
    let terms: Vec<_> = s.rows.iter().map(|r| r.values[0].clone()).collect();
    let ns = "https://github.com/sarthou/ontologenius/blob/master/files/position_property#";
    let iri = |local: &str| Some(pb::term::Kind::Iri(format!("{ns}{local}")));
    assert_eq!(terms.len(), 2, "{terms:?}");
    assert_eq!(terms[0].kind, iri("isPositioned"));
    assert_eq!(
        terms[1].kind,
        iri("isUnder"),
        "the inverse of a merged isOn"
    );
    let green = &terms[1];
    assert_eq!(
        green.name, "",
        "the short name is for kbreg's own names only"
    );

    let standard = c
        .agents
        .load(pb::LoadRequest {
            agent: "onto".into(),
            documents: vec![pb::Document {
                name: "extra.ttl".into(),
                format: String::new(),
                content: "<http://example.org/a#x> a <http://example.org/a#Thing2> .".into(),
            }],
            dialect: "standard".into(),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert_eq!(standard.loaded.unwrap().dialect, "standard");
    let bad = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "bad".into(),
            dialect: "klingon".into(),
            ..Default::default()
        })
        .await;
    assert_status(bad, Code::InvalidArgument, &["dialect", "klingon"]);
    let importing = c
        .agents
        .create_agent(pb::CreateAgentRequest {
            name: "importing".into(),
            documents: vec![pb::Document {
                name: "scene.ttl".into(),
                format: String::new(),
                content: "<http://example.org/scene> a <http://www.w3.org/2002/07/owl#Ontology> ; \
                          <http://www.w3.org/2002/07/owl#imports> <http://example.org/common> ."
                    .into(),
            }],
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    let missing = importing.loaded.unwrap().imports_missing;
    assert_eq!(missing.len(), 1, "{missing:?}");
    assert!(
        missing[0].contains("http://example.org/common") && missing[0].contains("scene.ttl"),
        "{missing:?}"
    );
}

/// Two cubes on a table in the SOMA pattern, seen by `watcher` from the table's near edge.
fn posed_scene() -> String {
    let object = |name: &str, at: [f64; 3], size: f64| {
        format!(
            ":{name} a :Cube ; soma:hasLocalization [ a soma:Localization ; soma:hasSpaceRegion :{name}_pose ] ;\n  \
             soma:hasShape [ a soma:Shape ; dul:hasRegion [ a soma:BoxShape ; soma:hasDepth {size} ; soma:hasWidth {size} ; soma:hasHeight {size} ] ] .\n\
             :{name}_pose a soma:6DPose ; knowrob:translation \"{} {} {}\" ; knowrob:quaternion \"0 0 0 1\" .\n",
            at[0], at[1], at[2]
        )
    };
    let mut t = String::from(
        "@prefix : <http://example.org/lab#> .\n\
         @prefix soma: <http://www.ease-crc.org/ont/SOMA.owl#> .\n\
         @prefix dul: <http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#> .\n\
         @prefix knowrob: <http://knowrob.org/kb/knowrob.owl#> .\n\
         :watcher a dul:PhysicalAgent ; soma:hasLocalization [ a soma:Localization ; soma:hasSpaceRegion :watcher_pose ] .\n\
         :watcher_pose a soma:6DPose ; knowrob:translation \"-1 0 1.6\" ; knowrob:quaternion \"0 0 0 1\" .\n\
         :cup a :Cup .\n",
    );
    t += &object("table", [0.0, 0.0, 0.4], 0.8);
    t += &object("cube_a", [0.0, 0.3, 0.825], 0.05);
    t += &object("cube_b", [0.0, -0.3, 0.825], 0.05);
    t
}

fn place(subject: &str, translation: &[f64], rotation: &[f64]) -> pb::Change {
    pb::Change {
        kind: Some(pb::change::Kind::Place(pb::Place {
            subject: subject.into(),
            translation: translation.to_vec(),
            rotation: rotation.to_vec(),
        })),
    }
}

#[tokio::test]
async fn objects_are_placed_by_pose_in_overlays_and_updates() {
    let server = Server::start(&[]);
    let mut c = clients(&server).await;
    create(
        &mut c,
        "watcher",
        vec![text_document("lab.ttl", posed_scene())],
    )
    .await;
    let ask = |overlay| pb::QueryRequest {
        agent: "watcher".into(),
        query: "PREFIX lab: <http://example.org/lab#> ASK { lab:cube_a space:leftmostRank 1 }"
            .into(),
        overlay,
        ..Default::default()
    };
    let answer = |r: pb::QueryResponse| r.result;
    let yes = Some(pb::query_response::Result::Boolean(true));
    let no = Some(pb::query_response::Result::Boolean(false));
    assert_eq!(
        answer(c.sparql.query(ask(None)).await.unwrap().into_inner()),
        yes
    );
    // a planned "place": cube_a to the other side of cube_b, nothing written
    let swapped = overlay(vec![place("cube_a", &[0.0, -0.35, 0.825], &[])]);
    let planned = c.sparql.query(ask(swapped)).await.unwrap().into_inner();
    assert_eq!(answer(planned), no);
    assert_eq!(
        answer(c.sparql.query(ask(None)).await.unwrap().into_inner()),
        yes
    );
    // perception writes it, with a rotation
    c.facts
        .update(pb::UpdateRequest {
            agent: "watcher".into(),
            changes: vec![place("cube_a", &[0.0, -0.35, 0.825], &[0.0, 0.0, 0.0, 1.0])],
            expected_version: None,
        })
        .await
        .unwrap();
    assert_eq!(
        answer(c.sparql.query(ask(None)).await.unwrap().into_inner()),
        no
    );
    // bad places name their field or the object, and change nothing
    for (change, words) in [
        (
            place("cube_a", &[0.0, 1.0], &[]),
            &["changes[1].place.translation", "three"][..],
        ),
        (
            place("cube_a", &[0.0; 3], &[0.0, 0.0, 1.0]),
            &["changes[1].place.rotation"],
        ),
        (
            place("cube_a", &[f64::INFINITY, 0.0, 0.0], &[]),
            &["finite"],
        ),
        (
            place("cup", &[0.0; 3], &[]),
            &["changes[1]", "`cup` has no pose"],
        ),
        (place("", &[0.0; 3], &[]), &["changes[1].place.subject"]),
    ] {
        let r = c
            .facts
            .update(pb::UpdateRequest {
                agent: "watcher".into(),
                changes: vec![place("cube_b", &[0.0, 0.9, 0.825], &[]), change],
                expected_version: None,
            })
            .await;
        assert_status(r, Code::InvalidArgument, words);
    }
    let unmoved = pb::QueryRequest {
        query:
            "PREFIX lab: <http://example.org/lab#> PREFIX kr: <http://knowrob.org/kb/knowrob.owl#> \
                ASK { lab:cube_b_pose kr:translation \"0 -0.3 0.825\" }"
                .into(),
        ..ask(None)
    };
    assert_eq!(
        answer(c.sparql.query(unmoved).await.unwrap().into_inner()),
        yes
    );
}
