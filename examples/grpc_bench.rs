//! REG over gRPC on loopback: round-trip latency (p50/p99) for one apartment target and for a
//! batch of ten, on the agent and on an overlay; REG per second through the plan calls
//! (`ReferPlan`, `ReferStream`) on one connection; and throughput with 16 concurrent clients.
//!
//! ```sh
//! cargo build --release --examples
//! target/release/kbreg serve --addr 127.0.0.1:50051 &
//! target/release/examples/grpc_bench --addr 127.0.0.1:50051
//! ```
//!
//! It loads the apartment (the repository's `corpora/sarthou_apartment`) into an agent
//! `bench_apartment` (replaced if present) through the server's file loading.

use std::path::PathBuf;
use std::time::{Duration, Instant};
use tonic::transport::Channel;

use kbreg_core::corpus::plan;
use kbreg_server::pb;

use pb::agents_client::AgentsClient;
use pb::reg_client::RegClient;

const AGENT: &str = "bench_apartment";
const TARGET: &str = "cup_O_2";

struct Args {
    addr: String,
    calls: usize,
    seconds: f64,
    /// Run only the plan-call figures (for profiling them).
    plan_only: bool,
}

fn args() -> Args {
    let mut a = Args {
        addr: "127.0.0.1:50051".into(),
        calls: 2000,
        seconds: 5.0,
        plan_only: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "--plan-only" {
            a.plan_only = true;
            continue;
        }
        let value = it.next().unwrap_or_default();
        match flag.as_str() {
            "--addr" => a.addr = value,
            "--calls" => a.calls = value.parse().unwrap_or(a.calls),
            "--seconds" => a.seconds = value.parse().unwrap_or(a.seconds),
            _ => {
                eprintln!(
                    "usage: grpc_bench [--addr HOST:PORT] [--calls N] [--seconds S] [--plan-only]"
                );
                std::process::exit(2);
            }
        }
    }
    a
}

fn percentiles(mut us: Vec<f64>) -> (f64, f64, usize) {
    us.sort_by(f64::total_cmp);
    // q ∈ [0, 1]: the index is in range (and a float-to-integer cast saturates)
    #[allow(clippy::cast_possible_truncation)]
    let at = |q: f64| us[((us.len() as f64 - 1.0) * q).round() as usize];
    (at(0.5), at(0.99), us.len())
}

fn report(what: &str, us: Vec<f64>) {
    let (p50, p99, n) = percentiles(us);
    println!("{what:<44} p50 {p50:>8.1} µs   p99 {p99:>8.1} µs   ({n} calls)");
}

fn refer(overlay: bool) -> pb::ReferRequest {
    pb::ReferRequest {
        agent: AGENT.into(),
        target: TARGET.into(),
        overlay: overlay.then(|| pb::Overlay {
            changes: vec![pb::Change {
                kind: Some(pb::change::Kind::Replace(pb::ReplaceValues {
                    subject: "room_B_cube_0".into(),
                    predicate: "hasColor".into(),
                    values: vec![pb::Value {
                        kind: Some(pb::value::Kind::Entity("green".into())),
                    }],
                })),
            }],
        }),
        ..Default::default()
    }
}

fn batch() -> pb::ReferBatchRequest {
    pb::ReferBatchRequest {
        agent: AGENT.into(),
        targets: plan::CUPS
            .iter()
            .map(|t| pb::BatchTarget {
                target: t.to_string(),
                options: None,
            })
            .collect(),
        ..Default::default()
    }
}

/// A plan's states: state `i` repaints one object of the apartment (a planner's
/// one-change state) and asks for the ten cups of [`plan::CUPS`].
fn plan_request(states: usize, brief: bool) -> pb::ReferPlanRequest {
    pb::ReferPlanRequest {
        agent: AGENT.into(),
        states: (0..states)
            .map(|i| pb::PlanState {
                overlay: refer(true).overlay.map(|mut o| {
                    if let Some(pb::change::Kind::Replace(r)) = &mut o.changes[0].kind {
                        let (subject, colour) = plan::repaint(i);
                        r.subject = subject.to_string();
                        r.values[0].kind = Some(pb::value::Kind::Entity(colour.to_string()));
                    }
                    o
                }),
                targets: batch().targets,
            })
            .collect(),
        brief,
        ..Default::default()
    }
}

/// REG per second on one connection through `ReferPlan` and `ReferStream`.
async fn plan_throughput(
    reg: &mut RegClient<Channel>,
    calls: usize,
) -> Result<(), Box<dyn std::error::Error>> {
    const STATES: usize = 1000;
    let rounds = (calls / 200).max(3);
    for brief in [false, true] {
        let request = plan_request(STATES, brief);
        let searches = STATES * plan::CUPS.len();
        let mut rates = Vec::new();
        for _ in 0..rounds {
            let t = Instant::now();
            let r = reg.refer_plan(request.clone()).await?.into_inner();
            rates.push(searches as f64 / t.elapsed().as_secs_f64());
            assert_eq!(r.states.len(), STATES);
        }
        rates.sort_by(f64::total_cmp);
        let what = if brief { "brief" } else { "full answers" };
        println!(
            "ReferPlan, {STATES} states x {} targets ({what}): median {:.0} REG/s ({rounds} calls)",
            plan::CUPS.len(),
            rates[rates.len() / 2]
        );
    }
    // the same states as a stream of 100 messages of 10 states each
    let messages: Vec<_> = (0..100).map(|_| plan_request(10, true)).collect();
    let t = Instant::now();
    let mut answers = reg
        .refer_stream(tokio_stream::iter(messages))
        .await?
        .into_inner();
    let mut searches = 0;
    while let Some(m) = answers.message().await? {
        searches += m.states.iter().map(|s| s.answers.len()).sum::<usize>();
    }
    println!(
        "ReferStream, 100 messages x 10 states x {} targets (brief): {:.0} REG/s",
        plan::CUPS.len(),
        searches as f64 / t.elapsed().as_secs_f64()
    );
    Ok(())
}

async fn load_apartment(channel: Channel) -> Result<(), tonic::Status> {
    let mut agents = AgentsClient::new(channel);
    let _ = agents
        .delete_agent(pb::DeleteAgentRequest { name: AGENT.into() })
        .await;
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("corpora/sarthou_apartment/ontology")
        .canonicalize()
        .map_err(|e| tonic::Status::not_found(format!("the apartment corpus: {e}")))?;
    // sent inline: the server reads no file a client names unless told to (--allow-load)
    let mut documents = Vec::new();
    for f in kbreg_core::corpus::APARTMENT_FILES {
        let content = std::fs::read_to_string(dir.join(f))
            .map_err(|e| tonic::Status::not_found(format!("{f}: {e}")))?;
        documents.push(pb::Document {
            name: f.to_string(),
            content,
            ..Default::default()
        });
    }
    let r = agents
        .create_agent(pb::CreateAgentRequest {
            name: AGENT.into(),
            documents,
            ..Default::default()
        })
        .await?
        .into_inner();
    let info = r.agent.unwrap_or_default();
    println!(
        "agent {AGENT}: {} asserted facts, {} visible",
        info.asserted_facts, info.visible_facts
    );
    Ok(())
}

#[tokio::main]
async fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args();
    let channel = Channel::from_shared(format!("http://{}", args.addr))?
        .connect()
        .await?;
    load_apartment(channel.clone()).await?;
    let mut reg = RegClient::new(channel.clone());
    let first = reg.refer(refer(false)).await?.into_inner();
    let answer = first.answer.unwrap_or_default();
    println!(
        "{TARGET}: \"{}\" cost {} ({} nodes)",
        answer.text, answer.cost, answer.nodes
    );
    if args.plan_only {
        return plan_throughput(&mut reg, args.calls).await;
    }
    for overlay in [false, true] {
        for _ in 0..100 {
            reg.refer(refer(overlay)).await?;
        }
        let mut us = Vec::with_capacity(args.calls);
        for _ in 0..args.calls {
            let t = Instant::now();
            reg.refer(refer(overlay)).await?;
            us.push(t.elapsed().as_secs_f64() * 1e6);
        }
        let what = if overlay {
            "Refer, one target, on an overlay"
        } else {
            "Refer, one target"
        };
        report(what, us);
    }
    let mut us = Vec::new();
    let mut total = 0.0;
    for _ in 0..args.calls / 4 {
        let t = Instant::now();
        total = reg.refer_batch(batch()).await?.into_inner().total_cost;
        us.push(t.elapsed().as_secs_f64() * 1e6);
    }
    report(&format!("ReferBatch, 10 targets (total cost {total})"), us);

    plan_throughput(&mut reg, args.calls).await?;

    // 16 concurrent clients, each on its own connection
    let until = Instant::now() + Duration::from_secs_f64(args.seconds);
    let mut tasks = Vec::new();
    for _ in 0..16 {
        let ch = Channel::from_shared(format!("http://{}", args.addr))?
            .connect()
            .await?;
        tasks.push(tokio::spawn(async move {
            let mut reg = RegClient::new(ch);
            let mut us = Vec::new();
            while Instant::now() < until {
                let t = Instant::now();
                if reg.refer(refer(false)).await.is_err() {
                    return Err(());
                }
                us.push(t.elapsed().as_secs_f64() * 1e6);
            }
            Ok(us)
        }));
    }
    let started = Instant::now();
    let mut all = Vec::new();
    let mut errors = 0;
    for t in tasks {
        match t.await? {
            Ok(us) => all.extend(us),
            Err(()) => errors += 1,
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    println!(
        "16 concurrent clients: {:.0} Refer/s over {elapsed:.1} s, {errors} failed clients",
        all.len() as f64 / elapsed
    );
    report("Refer under that load", all);
    Ok(())
}
