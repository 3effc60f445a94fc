//! `kbreg bench human`: the human styles against people's descriptions (GRE3D3, TUNA −LOC
//! per domain), cross-validated, with the protocol, the goals and paired bootstraps; and the
//! time of `human` against `optimal` on the apartment, in the same run.

use super::{Ctx, Outcome, apartment_files, instances, load};
use anyhow::Context as _;
use kbreg_core::corpus::human::{self, CaseSet, SetReport};
use kbreg_core::reg::style::Style;
use kbreg_core::reg::{RegEngine, RegRequest};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// Paired-bootstrap resamples.
const RESAMPLES: usize = 2000;

/// The goals of Dice (`human`, `adapted`) per set, and the anchors they were set above.
const GOALS: &[(&str, f64, f64, &str)] = &[
    (
        "GRE3D3",
        0.78,
        0.93,
        "ceiling 0.793 (best speaker-independent choice per scene); speaker-dependent SVMs 0.922",
    ),
    ("TUNA −LOC furniture", 0.76, 0.80, "ceiling 0.781"),
    ("TUNA −LOC people", 0.70, 0.75, "ceiling 0.718"),
];

/// The case sets found in the bundled ontologies and corpora.
pub(super) fn sets(ctx: &Ctx) -> anyhow::Result<Vec<CaseSet>> {
    let gold = ctx
        .gold
        .clone()
        .context("no GRE3D3 descriptions (corpora/gre3d3/gre3d3_gold.jsonl; --gold FILE)")?;
    let mut out = vec![
        human::gre3d3_cases(&ctx.ontologies.join("gre3d3"), &gold).map_err(anyhow::Error::msg)?,
    ];
    let trials = gold
        .parent()
        .and_then(Path::parent)
        .map(|c| c.join("tuna/tuna_singular.jsonl"))
        .filter(|p| p.exists());
    if let Some(trials) = trials {
        for domain in ["furniture", "people"] {
            out.push(
                human::tuna_cases(&ctx.ontologies.join("tuna"), &trials, domain)
                    .map_err(anyhow::Error::msg)?,
            );
        }
    }
    Ok(out)
}

/// Runs the benchmark; with `write_model`, also fits the population model on every
/// description of every set and writes it there (what kbreg ships).
pub(super) fn run(ctx: &Ctx, write_model: Option<&Path>) -> anyhow::Result<Outcome> {
    let engine = RegEngine::new();
    let sets = sets(ctx)?;
    let mut md = String::new();
    let _ = writeln!(md, "## Speaking like people: the human styles\n");
    let _ = writeln!(
        md,
        "Each description becomes an attribute set (GRE3D3: `tg:colour=red`, `rel:on-top-of`, \
         `lm:type=cube`…; TUNA: its annotated attributes without `x-`/`y-dimension`) and so does \
         each system's expression for the scene's target. Scores are averaged over descriptions: \
         **Dice** 2|A∩B|/(|A|+|B|), **MASI** (Jaccard × monotonicity), **exact** match.\n\n\
         Systems: **optimal** (the search, the corpus' hearer costs); **IA** (the Incremental \
         Algorithm, preference order = kinds by how often the training folds mention them; \
         GRE3D3 without relations); **human** (the model fitted on the training folds only: \
         its tallies, and its preference weight (spread) chosen among {spreads:?} by a \
         cross-validation inside the training folds); **adapted** (the same model continued by the speaker's habits, learned from the \
         speaker's *other* descriptions of the set: leave one description out within each \
         speaker, i.e. 10-fold for GRE3D3's 10 descriptions per speaker). Paired bootstrap: \
         {RESAMPLES} resamples of descriptions, p = share with a Dice difference ≤ 0.\n",
        spreads = kbreg_core::reg::style::SPREADS
    );
    let mut reports: Vec<SetReport> = Vec::new();
    for set in &sets {
        let started = Instant::now();
        let r = human::compare(&engine, set, RESAMPLES).map_err(anyhow::Error::msg)?;
        let _ = writeln!(
            md,
            "### {} ({} descriptions; {})\n",
            r.name, r.descriptions, r.protocol
        );
        let _ = writeln!(md, "| system | Dice | MASI | exact |\n|---|---|---|---|");
        for s in &r.scores {
            let _ = writeln!(
                md,
                "| {} | {:.3} | {:.3} | {:.1} % |",
                s.system,
                s.dice,
                s.masi,
                100.0 * s.exact
            );
        }
        let _ = writeln!(md);
        for p in &r.paired {
            let _ = writeln!(
                md,
                "- {} vs {}: Dice {:+.3}, p = {:.4}",
                p.a, p.b, p.difference, p.p
            );
        }
        let _ = writeln!(
            md,
            "- IA preference (last fold): {}\n- spread chosen per fold: {:?}\n- time: {:.1} s\n",
            r.ia_order.join(" > "),
            r.spreads,
            started.elapsed().as_secs_f64()
        );
        reports.push(r);
    }
    let _ = writeln!(
        md,
        "### Goals\n\n| set | human Dice (goal) | adapted Dice (goal) | anchors |\n|---|---|---|---|"
    );
    for (name, h, a, anchor) in GOALS {
        let Some(r) = reports.iter().find(|r| r.name == *name) else {
            continue;
        };
        let dice = |s: &str| {
            r.scores
                .iter()
                .find(|x| x.system == s)
                .map_or(0.0, |x| x.dice)
        };
        let mark = |got: f64, goal: f64| if got >= goal { "met" } else { "not met" };
        let _ = writeln!(
            md,
            "| {name} | {:.3} (≥ {h}: {}) | {:.3} (≥ {a}: {}) | {anchor} |",
            dice("human"),
            mark(dice("human"), *h),
            dice("adapted"),
            mark(dice("adapted"), *a)
        );
    }
    let _ = writeln!(md);
    md.push_str(&apartment_times(ctx, &engine)?);
    if let Some(path) = write_model {
        let refs: Vec<&CaseSet> = sets.iter().collect();
        let model = human::fit(
            &engine,
            &refs,
            "kbreg bench human --write-model crates/core/data/human_model.json",
        )
        .map_err(anyhow::Error::msg)?;
        std::fs::write(path, model.to_json()).with_context(|| path.display().to_string())?;
        eprintln!("wrote {}", path.display());
    }
    let json = serde_json::to_value(&reports)?;
    Ok(Outcome {
        markdown: md,
        json,
        plot: None,
    })
}

/// The median time of `runs` calls of each request, summed over the requests (µs).
fn time_all(
    engine: &RegEngine,
    kb: &std::sync::Arc<kbreg_core::Snapshot>,
    reqs: &[RegRequest],
) -> anyhow::Result<f64> {
    const RUNS: usize = 7;
    let mut total = 0.0;
    for r in reqs {
        engine.refer(kb, r)?;
        let mut t: Vec<f64> = (0..RUNS)
            .map(|_| {
                let s = Instant::now();
                let a = engine.refer(kb, r);
                std::hint::black_box(a).ok();
                s.elapsed().as_secs_f64() * 1e6
            })
            .collect();
        t.sort_by(f64::total_cmp);
        total += t[RUNS / 2];
    }
    Ok(total)
}

fn apartment_times(ctx: &Ctx, engine: &RegEngine) -> anyhow::Result<String> {
    let (_w, kb) = load("robot", &apartment_files(&ctx.ontologies))?;
    let targets = instances(&kb, "Object")?;
    let optimal: Vec<RegRequest> = targets
        .iter()
        .map(|t| RegRequest::new(t.as_str()))
        .collect();
    let people: Vec<RegRequest> = optimal
        .iter()
        .map(|r| RegRequest {
            style: Style::human(),
            ..r.clone()
        })
        .collect();
    let o = time_all(engine, &kb, &optimal)?;
    let h = time_all(engine, &kb, &people)?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "### Time on the apartment (same run)\n\n{} objects, default costs, the shipped model for \
         `human`; the median of 7 calls per object, summed: optimal {:.0} µs, human {:.0} µs \
         ({:.2}×; goal ≤ 2×).\n",
        targets.len(),
        o,
        h,
        h / o.max(1e-9)
    );
    Ok(md)
}
