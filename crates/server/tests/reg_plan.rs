//! The plan-level REG calls end to end: `ReferPlan` (many hypothetical states, each with its
//! targets, in one request) and `ReferStream` (the same as a stream), held to what `ReferBatch`
//! answers state by state; errors naming the state and target; access limits per message;
//! deadlines that stop a plan and a stream.

mod support;
use kbreg_server::pb;
use kbreg_server::tls::client::{self, Bearer};
use pb::agents_client::AgentsClient;
use pb::reg_client::RegClient;
use std::time::{Duration, Instant};
use support::{Server, TempDir, assert_status, ent, hard_scene};
use tonic::Code;
use tonic::transport::{Channel, Endpoint};

/// Cube `Cn` moved to `area`.
fn moved(cube: &str, area: &str) -> pb::Change {
    pb::Change {
        kind: Some(pb::change::Kind::Replace(pb::ReplaceValues {
            subject: cube.into(),
            predicate: "isInArea".into(),
            values: vec![ent(area).unwrap()],
        })),
    }
}

fn targets(names: &[&str]) -> Vec<pb::BatchTarget> {
    names
        .iter()
        .map(|t| pb::BatchTarget {
            target: t.to_string(),
            options: None,
        })
        .collect()
}

/// Forty planned states of the sorting table (enough for the server to spread them over its
/// cores): state `i` moves a few cubes between the areas, and asks for three cubes.
fn states() -> Vec<pb::PlanState> {
    let areas = ["area_red", "area_black", "area_green"];
    let cubes = ["C1", "C2", "C3", "C4", "C5", "C6", "C7"];
    (0..40)
        .map(|i| pb::PlanState {
            overlay: (i % 5 != 0).then(|| pb::Overlay {
                changes: (0..(i % 4))
                    .map(|k| {
                        moved(
                            cubes[(i + k) % cubes.len()],
                            areas[(i + 2 * k) % areas.len()],
                        )
                    })
                    .collect(),
            }),
            targets: targets(&[cubes[i % 7], cubes[(i + 3) % 7], "C4"]),
        })
        .collect()
}

fn plan(states: Vec<pb::PlanState>, brief: bool) -> pb::ReferPlanRequest {
    pb::ReferPlanRequest {
        agent: "human_0".into(),
        states,
        brief,
        ..Default::default()
    }
}

async fn batch_of(reg: &mut RegClient<Channel>, state: &pb::PlanState) -> pb::ReferBatchResponse {
    reg.refer_batch(pb::ReferBatchRequest {
        agent: "human_0".into(),
        targets: state.targets.clone(),
        overlay: state.overlay.clone(),
        ..Default::default()
    })
    .await
    .unwrap()
    .into_inner()
}

#[tokio::test]
async fn a_plan_answers_each_state_as_a_batch_on_it_would() {
    let server = Server::start(&[]);
    let mut reg = RegClient::new(server.channel().await);
    let full = reg
        .refer_plan(plan(states(), false))
        .await
        .unwrap()
        .into_inner();
    let brief = reg
        .refer_plan(plan(states(), true))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(full.states.len(), 40);
    let mut texts = std::collections::BTreeSet::new();
    let mut failures = 0;
    for (i, state) in states().iter().enumerate() {
        let alone = batch_of(&mut reg, state).await;
        assert_eq!(full.version, alone.version);
        let got = &full.states[i];
        assert_eq!(got.answers, alone.answers, "state {i}");
        assert_eq!(
            (got.total_cost, got.all_succeeded),
            (alone.total_cost, alone.all_succeeded)
        );
        // brief: the same verdicts and costs, no expression
        let short = &brief.states[i];
        assert_eq!(short.total_cost, got.total_cost);
        for (s, a) in short.answers.iter().zip(&got.answers) {
            assert_eq!(
                (&s.target, s.success, s.cost, &s.distractors),
                (&a.target, a.success, a.cost, &a.distractors)
            );
            assert!(s.triples.is_empty() && s.text.is_empty() && s.entities.is_empty());
            texts.insert(a.text.clone());
            failures += usize::from(!a.success);
        }
    }
    // the states differ: the overlays change what the words must say
    assert!(texts.len() > 3, "{texts:?}");
    assert!(failures < 120, "some targets must be referable");
}

#[tokio::test]
async fn a_plan_names_the_first_bad_state_and_writes_nothing() {
    let server = Server::start(&[]);
    let mut reg = RegClient::new(server.channel().await);
    let before = reg
        .refer_plan(plan(states(), false))
        .await
        .unwrap()
        .into_inner();
    let mut bad = states();
    bad[21].targets[1].target = "C99".into();
    bad[33].targets[0].target = "C98".into();
    let r = reg.refer_plan(plan(bad, false)).await;
    assert_status(r, Code::NotFound, &["states[21].targets[1].target", "C99"]);

    let mut bad = states();
    bad[7].overlay = Some(pb::Overlay {
        changes: vec![moved("C1", "area_red"), moved("C1", "area_black")],
    });
    let r = reg.refer_plan(plan(bad, false)).await;
    assert_status(r, Code::InvalidArgument, &["states[7].overlay.changes"]);

    let r = reg
        .refer_plan(pb::ReferPlanRequest {
            expected_version: Some(999_999),
            ..plan(states(), false)
        })
        .await;
    assert_status(r, Code::FailedPrecondition, &["999999"]);

    // nothing of the overlays was written
    let after = reg
        .refer_plan(plan(states(), false))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(after, before);
}

#[tokio::test]
async fn a_stream_answers_every_message_in_order_and_ends_at_the_first_error() {
    let server = Server::start(&[]);
    let mut reg = RegClient::new(server.channel().await);
    let all = states();
    let messages: Vec<pb::ReferPlanRequest> =
        all.chunks(10).map(|c| plan(c.to_vec(), false)).collect();
    let mut answers = reg
        .refer_stream(tokio_stream::iter(messages.clone()))
        .await
        .unwrap()
        .into_inner();
    let mut got = Vec::new();
    while let Some(m) = answers.message().await.unwrap() {
        got.push(m);
    }
    assert_eq!(got.len(), 4);
    for (message, answer) in messages.into_iter().zip(got) {
        let alone = reg.refer_plan(message).await.unwrap().into_inner();
        assert_eq!(answer, alone);
    }

    let mut broken: Vec<pb::ReferPlanRequest> =
        all.chunks(10).map(|c| plan(c.to_vec(), true)).collect();
    broken[2].states[4].targets[0].target = "nobody".into();
    let mut answers = reg
        .refer_stream(tokio_stream::iter(broken))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(answers.message().await.unwrap().unwrap().states.len(), 10);
    assert_eq!(answers.message().await.unwrap().unwrap().states.len(), 10);
    let end = answers.message().await;
    assert_status(
        end,
        Code::NotFound,
        &["requests[2]: states[4].targets[0].target", "nobody"],
    );
}

#[tokio::test]
async fn a_token_limited_to_one_agent_reads_no_other_through_a_stream() {
    let dir = TempDir::new("plan-access");
    std::fs::create_dir_all(&dir.0).unwrap();
    let tokens = dir.0.join("tokens");
    std::fs::write(&tokens, "robotic read robot robotic-0123456789abcdef\n").unwrap();
    let server = Server::start(&["--tokens", tokens.to_str().unwrap()]);
    let endpoint = Endpoint::from_shared(format!("http://{}", server.grpc)).unwrap();
    let limited = client::connect(
        endpoint,
        None,
        Bearer::new(Some("robotic-0123456789abcdef")).unwrap(),
    )
    .await
    .unwrap();
    let mut reg = RegClient::new(limited);
    let on = |agent: &str| pb::ReferPlanRequest {
        agent: agent.into(),
        ..plan(states()[..2].to_vec(), true)
    };
    assert_eq!(
        reg.refer_plan(on("robot"))
            .await
            .unwrap()
            .into_inner()
            .states
            .len(),
        2
    );
    assert_status(
        reg.refer_plan(on("human_0")).await,
        Code::PermissionDenied,
        &["human_0"],
    );
    let mut answers = reg
        .refer_stream(tokio_stream::iter(vec![on("robot"), on("human_0")]))
        .await
        .unwrap()
        .into_inner();
    assert_eq!(answers.message().await.unwrap().unwrap().states.len(), 2);
    assert_status(
        answers.message().await,
        Code::PermissionDenied,
        &["requests[1]", "human_0"],
    );
}

#[tokio::test]
async fn a_plan_and_a_stream_stop_at_their_deadline() {
    let server = Server::start(&[]);
    let channel = server.channel().await;
    AgentsClient::new(channel.clone())
        .create_agent(pb::CreateAgentRequest {
            name: "hard".into(),
            documents: vec![
                pb::Document {
                    name: "tabletop.ttl".into(),
                    format: "ttl".into(),
                    content: include_str!("../../../ontologies/common/tabletop.ttl").into(),
                },
                pb::Document {
                    name: "hard.ttl".into(),
                    format: "ttl".into(),
                    content: hard_scene(),
                },
            ],
            ..Default::default()
        })
        .await
        .unwrap();
    let mut reg = RegClient::new(channel);
    // 64 states whose searches would each run for minutes
    let hard = || pb::ReferPlanRequest {
        agent: "hard".into(),
        states: (0..64)
            .map(|_| pb::PlanState {
                overlay: None,
                targets: targets(&["X0"]),
            })
            .collect(),
        ..Default::default()
    };
    let started = Instant::now();
    let mut req = tonic::Request::new(hard());
    req.set_timeout(Duration::from_millis(300));
    match reg.refer_plan(req).await {
        Ok(r) => {
            let answers: Vec<_> = r
                .into_inner()
                .states
                .into_iter()
                .flat_map(|s| s.answers)
                .collect();
            assert!(answers.iter().all(|a| !a.success && a.budget_exhausted));
        }
        Err(s) => assert_eq!(s.code(), Code::DeadlineExceeded, "{}", s.message()),
    }
    assert!(
        started.elapsed() < Duration::from_secs(3),
        "{:?}",
        started.elapsed()
    );

    let started = Instant::now();
    let mut req = tonic::Request::new(tokio_stream::iter(vec![hard(), hard(), hard()]));
    req.set_timeout(Duration::from_millis(300));
    // each message is answered within what remains of the stream's deadline: with
    // budget-exhausted answers, or the stream ends with DEADLINE_EXCEEDED
    let mut answers = reg.refer_stream(req).await.unwrap().into_inner();
    loop {
        match answers.message().await {
            Ok(Some(m)) => assert!(
                m.states
                    .iter()
                    .flat_map(|s| &s.answers)
                    .all(|a| !a.success && a.budget_exhausted)
            ),
            Ok(None) => break,
            Err(s) => {
                assert_eq!(s.code(), Code::DeadlineExceeded, "{}", s.message());
                break;
            }
        }
    }
    assert!(
        started.elapsed() < Duration::from_secs(3),
        "{:?}",
        started.elapsed()
    );
}

/// A plan whose answers outgrow the message limit stops at the state where they do, with
/// `RESOURCE_EXHAUSTED` naming it, before the states after it are worked on (once every state
/// was answered, in memory, before the oversized answer was refused); `brief` answers fit.
#[tokio::test]
async fn a_plan_stops_where_its_answers_reach_the_message_limit() {
    let server = Server::start(&["--max-message-mib", "1"]);
    let mut reg = RegClient::new(server.channel().await);
    let many: Vec<pb::PlanState> = (0..120).flat_map(|_| states()).collect();
    let r = reg.refer_plan(plan(many.clone(), false)).await;
    let Err(e) = r else {
        panic!("{} states answered within the limit", many.len())
    };
    assert_eq!(e.code(), Code::ResourceExhausted, "{e:?}");
    assert!(e.message().contains("message limit"), "{}", e.message());
    let at: usize = e
        .message()
        .strip_prefix("states[")
        .and_then(|m| m.split(']').next())
        .and_then(|i| i.parse().ok())
        .unwrap_or_else(|| panic!("{}", e.message()));
    assert!(at < many.len() - 1, "{}", e.message());
    let brief = reg.refer_plan(plan(many.clone(), true)).await;
    assert_eq!(
        brief.map(|r| r.into_inner().states.len()).ok(),
        Some(many.len())
    );
}
