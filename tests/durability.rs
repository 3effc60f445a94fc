//! Every acknowledged write survives `kill -9`: a client streams writes (fact updates, SPARQL
//! updates, agent creations and forks) from several tasks and logs each acknowledged one;
//! the server is killed with SIGKILL at a random moment and restarted on the same data
//! directory; every acknowledged write must be there, the write in flight at the kill either
//! whole or absent, and versions must continue. Between the writes, overlay queries and
//! refused writes name fresh terms that the server gives back (their ids are reused by the
//! next names): none of them may appear after a restart. `KBREG_KILL_ROUNDS` kill points (2
//! by default; `.ci/run` asks for more), the random seed printed. (A kill cannot lose the page
//! cache: `crates/store/tests/crash.rs` crashes the store at every call instead.)
//!
//! Then the operator's side: a damaged last record refuses the start and names `kbreg repair`,
//! which keeps what it can and moves versions past the lost one; a dump cut short is refused
//! by `kbreg restore`, which leaves no directory behind.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::{Arc, Mutex};
use std::time::{Duration, SystemTime};
mod support;
use kbreg_server::pb;
use pb::agents_client::AgentsClient;
use pb::facts_client::FactsClient;
use pb::sparql_client::SparqlClient;
use support::{Server, TempDir};
use tonic::transport::Channel;

const WRITERS: usize = 4;

/// What the client knows of one agent it writes.
#[derive(Debug, Clone, Default)]
struct Known {
    /// Markers whose write was acknowledged.
    acked: BTreeSet<String>,
    /// The marker of a write sent but not acknowledged (the kill came first).
    in_flight: Option<String>,
    /// The version the agent was created (or forked) at.
    created_at: u64,
    /// The version the last acknowledged write returned.
    last_version: u64,
}

#[derive(Default)]
struct Log {
    agents: BTreeMap<String, Known>,
    /// Forks acknowledged: name → the markers its source had acknowledged then.
    forks: BTreeMap<String, BTreeSet<String>>,
}

/// A small deterministic generator (xorshift), seeded from the clock and printed.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n
    }
}

fn entity(name: &str) -> Option<pb::Value> {
    Some(pb::Value {
        kind: Some(pb::value::Kind::Entity(name.into())),
    })
}

fn add(s: &str, p: &str, o: &str) -> pb::Change {
    pb::Change {
        kind: Some(pb::change::Kind::Add(pb::Triple {
            subject: s.into(),
            predicate: p.into(),
            object: entity(o),
        })),
    }
}

/// The markers an agent holds in `area_red`, and those typed `Cube` (after checking that it
/// holds no name a server gave back).
async fn markers(ch: &Channel, agent: &str) -> (BTreeSet<String>, BTreeSet<String>) {
    let mut sparql = SparqlClient::new(ch.clone());
    let mut select = async |q: &str| -> BTreeSet<String> {
        let r = sparql
            .query(pb::QueryRequest {
                agent: agent.into(),
                query: q.into(),
                ..Default::default()
            })
            .await
            .unwrap_or_else(|e| panic!("query on {agent}: {e}"))
            .into_inner();
        let Some(pb::query_response::Result::Solutions(s)) = r.result else {
            panic!("not solutions")
        };
        s.rows
            .into_iter()
            .map(|row| row.values[0].name.clone())
            .filter(|n| n.starts_with("m_") || n.starts_with("ghost_"))
            .collect()
    };
    let ghosts = select("SELECT DISTINCT ?x WHERE { { ?x ?p ?o } UNION { ?s ?p ?x } }").await;
    let ghosts: Vec<_> = ghosts.iter().filter(|n| n.starts_with("ghost_")).collect();
    assert!(
        ghosts.is_empty(),
        "{agent}: names given back came back: {ghosts:?}"
    );
    let red = select("SELECT ?x WHERE { ?x :isInArea :area_red }").await;
    let cubes = select("SELECT ?x WHERE { ?x a :Cube }").await;
    (red, cubes)
}

async fn version(ch: &Channel, agent: &str) -> Option<u64> {
    AgentsClient::new(ch.clone())
        .get_agent(pb::GetAgentRequest { name: agent.into() })
        .await
        .ok()
        .map(|r| r.into_inner().version)
}

/// Names a fresh term in an overlay query and in a refused write (both given back by the
/// server); false when the server is gone.
async fn name_and_give_back(ch: &Channel, agent: &str, ghost: &str) -> bool {
    let gone = |s: &tonic::Status| {
        matches!(
            s.code(),
            tonic::Code::Unavailable | tonic::Code::Unknown | tonic::Code::Cancelled
        )
    };
    let overlay = SparqlClient::new(ch.clone())
        .query(pb::QueryRequest {
            agent: agent.into(),
            query: format!("ASK {{ :{ghost} :isInArea :area_red }}"),
            overlay: Some(pb::Overlay {
                changes: vec![add(ghost, "isInArea", "area_red")],
            }),
            ..Default::default()
        })
        .await;
    if overlay.as_ref().is_err_and(gone) {
        return false;
    }
    let refused = FactsClient::new(ch.clone())
        .update(pb::UpdateRequest {
            agent: agent.into(),
            changes: vec![
                add(&format!("{ghost}_w"), "isInArea", "area_red"),
                add(&format!("{ghost}_w"), "noSuchProperty", "area_red"),
            ],
            expected_version: None,
        })
        .await;
    match refused {
        Ok(_) => panic!("a write with an unknown property was accepted"),
        Err(s) => !gone(&s),
    }
}

/// One writer: creates its agent (round 0), then writes until the server dies.
async fn writer(ch: Channel, k: usize, round: usize, log: Arc<Mutex<Log>>) {
    let mut facts = FactsClient::new(ch.clone());
    let mut sparql = SparqlClient::new(ch.clone());
    let mut agents = AgentsClient::new(ch.clone());
    let agent = format!("w{k}");
    if round == 0 {
        let req = if k.is_multiple_of(2) {
            pb::CreateAgentRequest {
                name: agent.clone(),
                fork_of: "robot".into(),
                ..Default::default()
            }
        } else {
            pb::CreateAgentRequest {
                name: agent.clone(),
                paths: vec![
                    concat!(
                        env!("CARGO_MANIFEST_DIR"),
                        "/ontologies/common/tabletop.ttl"
                    )
                    .into(),
                    concat!(env!("CARGO_MANIFEST_DIR"), "/ontologies/sorting/table.ttl").into(),
                ],
                ..Default::default()
            }
        };
        let Ok(r) = agents.create_agent(req).await else {
            return;
        };
        let v = r.into_inner().agent.unwrap().version;
        log.lock().unwrap().agents.insert(
            agent.clone(),
            Known {
                created_at: v,
                last_version: v,
                ..Known::default()
            },
        );
    }
    for i in 0.. {
        let marker = format!("m_{round}_{k}_{i}");
        if !log.lock().unwrap().agents.contains_key(&agent) {
            return;
        }
        let ghost = format!("ghost_{round}_{k}_{i}");
        if i % 3 == 1 && !name_and_give_back(&ch, &agent, &ghost).await {
            return;
        }
        if i % 7 == 3 {
            let fork = format!("f_{round}_{k}_{i}");
            let req = pb::CreateAgentRequest {
                name: fork.clone(),
                fork_of: agent.clone(),
                ..Default::default()
            };
            if agents.create_agent(req).await.is_err() {
                return;
            }
            let mut l = log.lock().unwrap();
            let source = l.agents[&agent].acked.clone();
            l.forks.insert(fork, source);
            continue;
        }
        log.lock()
            .unwrap()
            .agents
            .get_mut(&agent)
            .unwrap()
            .in_flight = Some(marker.clone());
        let version = if i % 2 == 0 {
            facts
                .update(pb::UpdateRequest {
                    agent: agent.clone(),
                    changes: vec![
                        add(&marker, "isInArea", "area_red"),
                        add(&marker, "isA", "Cube"),
                    ],
                    expected_version: None,
                })
                .await
                .map(|r| r.into_inner().version)
        } else {
            sparql
                .update(pb::SparqlUpdateRequest {
                    agent: agent.clone(),
                    update: format!("INSERT DATA {{ :{marker} :isInArea :area_red ; a :Cube }}"),
                })
                .await
                .map(|r| r.into_inner().version)
        };
        let Ok(version) = version else { return };
        let mut l = log.lock().unwrap();
        let known = l.agents.get_mut(&agent).unwrap();
        assert_eq!(
            version,
            known.last_version + 1,
            "{agent}: one version per write"
        );
        known.last_version = version;
        known.acked.insert(marker);
        known.in_flight = None;
    }
}

/// After a restart: every acknowledged write is there, the one in flight whole or absent,
/// nothing else, and versions continue.
async fn check(ch: &Channel, log: &mut Log) {
    for (agent, known) in &mut log.agents {
        let (red, cubes) = markers(ch, agent).await;
        assert_eq!(red, cubes, "{agent}: a write is all or nothing");
        let mut expected = known.acked.clone();
        if let Some(m) = known.in_flight.take()
            && red.contains(&m)
        {
            // written and flushed, but the acknowledgement was lost with the server
            expected.insert(m);
            known.last_version += 1;
        }
        assert_eq!(red, expected, "{agent}: exactly the acknowledged writes");
        known.acked = expected;
        let v = version(ch, agent).await.unwrap();
        assert_eq!(v, known.last_version, "{agent}: the version where it was");
        assert_eq!(v, known.created_at + known.acked.len() as u64, "{agent}");
    }
    for (fork, source) in &log.forks {
        let (red, _) = markers(ch, fork).await;
        assert_eq!(&red, source, "fork {fork} holds what its source held");
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn acknowledged_writes_survive_kill_9() {
    let rounds: usize = std::env::var("KBREG_KILL_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    let now = SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .unwrap();
    let seed = (now.as_secs() << 32) ^ u64::from(now.subsec_nanos()) | 1;
    let mut rng = Rng(seed);
    println!("seed {seed}, {rounds} kill points");
    let dir = TempDir::new("kill9");
    let log = Arc::new(Mutex::new(Log::default()));
    let mut total = 0;
    for round in 0..rounds {
        let server = Server::start_on(&dir.0, &[]);
        let ch = server.channel().await;
        let mut known = std::mem::take(&mut *log.lock().unwrap());
        check(&ch, &mut known).await;
        *log.lock().unwrap() = known;
        // versions continue: the next write gets the next version
        let tasks: Vec<_> = (0..WRITERS)
            .map(|k| tokio::spawn(writer(ch.clone(), k, round, log.clone())))
            .collect();
        let delay = 300 + rng.below(1200);
        tokio::time::sleep(Duration::from_millis(delay)).await;
        server.kill();
        for t in tasks {
            t.await.unwrap();
        }
        let l = log.lock().unwrap();
        let acked: usize = l.agents.values().map(|k| k.acked.len()).sum();
        println!(
            "round {round}: killed after {delay} ms; {} acknowledged writes so far, {} forks",
            acked,
            l.forks.len()
        );
        assert!(acked > total, "round {round} acknowledged some writes");
        total = acked;
    }
    let server = Server::start_on(&dir.0, &[]);
    let ch = server.channel().await;
    let mut known = std::mem::take(&mut *log.lock().unwrap());
    check(&ch, &mut known).await;
    println!("{total} acknowledged writes, all present after {rounds} kills");
}

/// `kbreg ARGS`: (success, stderr).
fn kbreg(args: &[&str]) -> (bool, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_kbreg"))
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("kbreg runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_damaged_store_is_refused_then_repaired_and_a_cut_dump_is_not_restored() {
    let dir = TempDir::new("repair");
    let data = dir.0.to_str().unwrap();
    let server = Server::start_on(&dir.0, &[]);
    let ch = server.channel().await;
    let mut facts = FactsClient::new(ch.clone());
    let mut last = 0;
    for i in 0..3 {
        last = facts
            .update(pb::UpdateRequest {
                agent: "robot".into(),
                changes: vec![add(&format!("m_{i}"), "isInArea", "area_red")],
                expected_version: None,
            })
            .await
            .unwrap()
            .into_inner()
            .version;
    }
    server.kill();
    // a flipped byte in the last (acknowledged) record
    let seg = dir.0.join("log-00000000000000000000.kbreg");
    let mut bytes = std::fs::read(&seg).unwrap();
    let n = bytes.len();
    bytes[n - 3] ^= 0x20;
    std::fs::write(&seg, &bytes).unwrap();
    let (ok, err) = kbreg(&["serve", "--data", data, "--addr", "127.0.0.1:0"]);
    assert!(!ok, "a damaged store was served");
    for part in [
        "is damaged and was not loaded",
        "may be a write that was acknowledged",
        "kbreg repair --data",
    ] {
        assert!(err.contains(part), "{part}: {err}");
    }
    let (ok, err) = kbreg(&["repair", "--data", data]);
    assert!(ok, "{err}");
    assert!(err.contains("moved up by 2"), "{err}");
    let server = Server::start_on(&dir.0, &[]);
    let ch = server.channel().await;
    assert_eq!(
        version(&ch, "robot").await,
        Some(last - 1 + 2),
        "past the lost version"
    );
    let (red, _) = markers(&ch, "robot").await;
    assert_eq!(red, ["m_0", "m_1"].map(String::from).into());
    // a dump beside the running server, cut at a statement boundary: refused, nothing made
    let nq = dir.0.join("dump.nq");
    let (ok, err) = kbreg(&[
        "dump",
        "--data",
        data,
        "--format",
        "nquads",
        "--out",
        nq.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    drop(server);
    let text = std::fs::read_to_string(&nq).unwrap();
    let cut = dir.0.join("cut.nq");
    let without_last = text.trim_end().rsplit_once('\n').unwrap().0;
    std::fs::write(&cut, format!("{without_last}\n")).unwrap();
    let copy = dir.0.join("copy");
    let (ok, err) = kbreg(&[
        "restore",
        "--data",
        copy.to_str().unwrap(),
        cut.to_str().unwrap(),
    ]);
    assert!(!ok, "a cut dump was restored");
    assert!(err.contains("the dump is incomplete"), "{err}");
    assert!(!copy.exists());
    let (ok, err) = kbreg(&[
        "restore",
        "--data",
        copy.to_str().unwrap(),
        nq.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        err.contains(&format!("restored agent robot at version {}", last + 1)),
        "{err}"
    );
}

/// The predicates of the adapted style's expression for `b1` on `agent`.
async fn adapted(ch: &Channel, agent: &str) -> Vec<String> {
    let answer = pb::reg_client::RegClient::new(ch.clone())
        .refer(pb::ReferRequest {
            agent: agent.into(),
            target: "b1".into(),
            options: Some(pb::RegOptions {
                style: pb::RegStyle::Adapted.into(),
                ..Default::default()
            }),
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner()
        .answer
        .unwrap();
    answer.triples.iter().map(|t| t.predicate.clone()).collect()
}

/// Each agent's version and the descriptions its habits were learned from.
async fn habits(ch: &Channel, agents: &[&str]) -> Vec<(u64, u64)> {
    let mut out = Vec::new();
    for a in agents {
        let info = AgentsClient::new(ch.clone())
            .get_agent(pb::GetAgentRequest { name: (*a).into() })
            .await
            .unwrap()
            .into_inner();
        out.push((info.version, info.habit_descriptions));
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn learned_habits_survive_kill_9_and_checkpoints_and_travel_with_forks() {
    use pb::interpret_client::InterpretClient;
    let dir = TempDir::new("habits");
    let server = Server::start_on(&dir.0, &[]);
    let ch = server.channel().await;
    let scene = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("ontologies/gre3d3/scene_07.ttl"),
    )
    .unwrap();
    AgentsClient::new(ch.clone())
        .create_agent(pb::CreateAgentRequest {
            name: "participant".into(),
            documents: vec![pb::Document {
                name: "scene_07.ttl".into(),
                content: scene,
                ..Default::default()
            }],
            ..Default::default()
        })
        .await
        .unwrap();
    // people name the colour; this speaker does not
    assert_eq!(adapted(&ch, "participant").await, ["isA", "hasColor"]);
    let the_ball = pb::HeardDescription {
        target: "b1".into(),
        description: Some(pb::heard_description::Description::Text("the ball".into())),
        ..Default::default()
    };
    let mut heard = InterpretClient::new(ch.clone());
    heard
        .learn(pb::LearnRequest {
            agent: "participant".into(),
            descriptions: vec![the_ball; 4],
            ..Default::default()
        })
        .await
        .unwrap();
    AgentsClient::new(ch.clone())
        .create_agent(pb::CreateAgentRequest {
            name: "copy".into(),
            fork_of: "participant".into(),
            ..Default::default()
        })
        .await
        .unwrap();
    // one more, learned from an interpretation, after the fork
    let r = heard
        .interpret(pb::InterpretRequest {
            agent: "participant".into(),
            description: Some(pb::interpret_request::Description::Text("the ball".into())),
            learn: true,
            ..Default::default()
        })
        .await
        .unwrap()
        .into_inner();
    assert!(r.learned_version.is_some(), "{}", r.message);
    let agents = ["participant", "copy"];
    let before = habits(&ch, &agents).await;
    assert_eq!(before.iter().map(|h| h.1).collect::<Vec<_>>(), [5, 4]);
    assert_eq!(adapted(&ch, "participant").await, ["isA"]);
    // from the log, then from the checkpoint a clean stop writes
    server.kill();
    let mut server = Server::start_on(&dir.0, &[]);
    let ch = server.channel().await;
    assert_eq!(habits(&ch, &agents).await, before, "after kill -9");
    for agent in agents {
        assert_eq!(adapted(&ch, agent).await, ["isA"], "{agent}");
    }
    assert!(server.terminate(Duration::from_secs(20)).is_some());
    let checkpoints = std::fs::read_dir(&dir.0)
        .unwrap()
        .filter(|e| {
            let name = e.as_ref().unwrap().file_name();
            name.to_string_lossy().starts_with("checkpoint-")
        })
        .count();
    assert!(checkpoints > 0, "a clean stop writes a checkpoint");
    let server = Server::start_on(&dir.0, &[]);
    let ch = server.channel().await;
    assert_eq!(habits(&ch, &agents).await, before, "after a checkpoint");
    assert_eq!(adapted(&ch, "copy").await, ["isA"]);
}
