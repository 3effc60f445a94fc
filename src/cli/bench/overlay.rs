//! `kbreg bench overlay`: REG on the agent and on a planner's hypothetical state of it, at each
//! size of the synthetic apartment, target by target in the same run (so that the ratios
//! compare like with like on a noisy machine).
//!
//! Each target's state is [`synth::planned_states`]'s: one replace-values change to a nearby
//! object. The state's answer must equal the answer on a published agent holding the same
//! beliefs (a fork with the change applied, on its own engine): an overlay's REG index is
//! derived from its base's, and this is where a derivation that forgot a dependency would show.

use super::progress::Progress;
use super::report::{ratio, us};
use super::{Ctx, Outcome, synthetic};
use anyhow::Context as _;
use kbreg_core::corpus::measure::{self, Timing};
use kbreg_core::corpus::synth;
use kbreg_core::reg::{RegAnswer, RegEngine, RegRequest};
use kbreg_core::{Snapshot, World};
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

/// One target on the agent and in its planned state.
struct Pair {
    target: String,
    agent: Timing,
    overlay: Timing,
    /// Median time of `Snapshot::overlay` for the state's delta.
    create_ns: f64,
    answer: RegAnswer,
}

struct Size {
    k: usize,
    individuals: usize,
    pairs: Vec<Pair>,
}

/// The answer without what legitimately differs between an overlay and a published twin.
fn comparable(a: &RegAnswer) -> RegAnswer {
    RegAnswer {
        version: 0,
        ..a.clone()
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// The answer on a published agent holding the overlay's beliefs.
fn published_twin(
    world: &World,
    agent: &str,
    state: &synth::PlannedState,
    req: &RegRequest,
) -> anyhow::Result<RegAnswer> {
    let twin = world.fork(agent, "published_twin")?;
    twin.apply(&state.delta)?;
    let answer = RegEngine::new().refer(&twin.snapshot(), req);
    world.delete_agent("published_twin")?;
    Ok(answer?)
}

fn measure_size(ctx: &Ctx, k: usize, objects: &[String]) -> anyhow::Result<Size> {
    let (world, agent, kb, _) = synthetic(ctx, k)?;
    let states = synth::planned_states(&kb, objects, k);
    let engine = RegEngine::new();
    let mut bar = Progress::new(format!("overlay ×{k}"), ctx.progress);
    let mut pairs = Vec::new();
    for (i, state) in states.iter().enumerate() {
        bar.update(i, states.len(), &state.target);
        let req = RegRequest::new(state.target.as_str());
        let over: Arc<Snapshot> = Arc::new(kb.overlay(&state.delta)?);
        let (_, agent_time) = measure::time_request(&engine, &kb, &req, &ctx.settings)?;
        let (answer, overlay_time) = measure::time_request(&engine, &over, &req, &ctx.settings)?;
        let twin = published_twin(&world, &agent, state, &req)?;
        anyhow::ensure!(
            comparable(&twin) == comparable(&answer),
            "{}: the overlay answers {:?}, a published agent with the same beliefs {:?}",
            state.target,
            answer.expression.text,
            twin.expression.text
        );
        let create_ns = median(
            (0..ctx.settings.min_runs.max(1))
                .map(|_| {
                    let t = Instant::now();
                    std::hint::black_box(kb.overlay(&state.delta).expect("applied above"));
                    t.elapsed().as_nanos() as f64
                })
                .collect(),
        );
        pairs.push(Pair {
            target: state.target.clone(),
            agent: agent_time,
            overlay: overlay_time,
            create_ns,
            answer,
        });
    }
    bar.update(states.len(), states.len(), "");
    Ok(Size {
        k,
        individuals: kb.individuals().count(),
        pairs,
    })
}

fn sum(pairs: &[Pair], f: impl Fn(&Pair) -> f64) -> f64 {
    pairs.iter().map(f).sum()
}

fn max_of(pairs: &[Pair], f: impl Fn(&Pair) -> f64) -> f64 {
    pairs.iter().map(f).fold(0.0, f64::max)
}

/// Runs the overlay benchmark over `ctx.scales`.
pub(super) fn run(ctx: &Ctx, objects: &[String]) -> anyhow::Result<Outcome> {
    let mut sizes = Vec::new();
    for &k in &ctx.scales {
        sizes.push(measure_size(ctx, k, objects).with_context(|| format!("overlay ×{k}"))?);
    }
    let mut md = String::new();
    let _ = writeln!(md, "## Hypothetical states: REG on an overlay\n");
    md.push_str(
        "A planner asks REG in the states it plans, each an overlay of the agent (`Snapshot::overlay`: \
         the agent's beliefs plus a delta, reasoned, never published). For each scaling target, its \
         state is one replace-values change near it (`corpus::synth::planned_states`: the next object \
         of its replica repainted). Each target is timed on the agent and on its state, one after the \
         other in the same run; the overlay is built once and each timed call derives its REG index \
         anew (an overlay's index is never cached), so a call costs what a new planned state costs. \
         Every state's answer is checked identical to the answer on a published agent holding the same \
         beliefs.\n\n",
    );
    md.push_str("| size | individuals | targets | agent p50 | overlay p50 | agent max | overlay max | agent, all once | overlay, all once | ratio of the sums | median ratio | max ratio | overlay creation p50 |\n");
    md.push_str("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let mut json = Vec::new();
    for s in &sizes {
        let p = &s.pairs;
        let ratios: Vec<f64> = p
            .iter()
            .map(|x| x.overlay.median_ns / x.agent.median_ns)
            .collect();
        let agent_sum = sum(p, |x| x.agent.micros());
        let over_sum = sum(p, |x| x.overlay.micros());
        let p50 = |f: &dyn Fn(&Pair) -> f64| median(p.iter().map(f).collect());
        let _ = writeln!(
            md,
            "| ×{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            s.k,
            s.individuals,
            p.len(),
            us(p50(&|x| x.agent.micros())),
            us(p50(&|x| x.overlay.micros())),
            us(max_of(p, |x| x.agent.micros())),
            us(max_of(p, |x| x.overlay.micros())),
            us(agent_sum),
            us(over_sum),
            ratio(over_sum / agent_sum.max(f64::MIN_POSITIVE)),
            ratio(median(ratios.clone())),
            ratio(ratios.iter().copied().fold(0.0, f64::max)),
            us(p50(&|x| x.create_ns / 1e3)),
        );
        json.push(serde_json::json!({
            "scale": s.k,
            "individuals": s.individuals,
            "ratio_of_sums": over_sum / agent_sum.max(f64::MIN_POSITIVE),
            "median_ratio": median(ratios),
            "targets": p.iter().map(|x| serde_json::json!({
                "target": x.target,
                "agent": x.agent,
                "overlay": x.overlay,
                "overlay_creation_ns": x.create_ns,
                "success": x.answer.success,
                "text": x.answer.expression.text,
            })).collect::<Vec<_>>(),
        }));
    }
    Ok(Outcome {
        markdown: md,
        json: serde_json::Value::Array(json),
        plot: None,
    })
}
