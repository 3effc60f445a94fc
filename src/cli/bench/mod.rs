//! `kbreg bench`: REG on the bundled corpora (the apartment, GRE3D3, Li–Scalise scene 1) and
//! on synthetic apartments, with the SPARQL goal-test baseline, markdown and JSON reports and
//! the distribution plot.

mod human;
mod kitchen;
mod machine;
mod overlay;
mod plot;
mod progress;
mod report;
mod spatial;
mod understand;
mod writes;

use anyhow::Context as _;
use kbreg_core::corpus::gre3d3;
use kbreg_core::corpus::measure::{self, Measured, Settings, Summary};
use kbreg_core::corpus::synth;
use kbreg_core::reg::{RegEngine, RegIndex, RegRequest};
use kbreg_core::{Snapshot, World};
use machine::Machine;
use plot::Bar;
use progress::Progress;
use report::{ratio, us};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Which benchmark.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Corpus {
    /// The three-room apartment: REG for each of its 77 objects.
    Apartment,
    /// The 20 GRE3D3 scenes, compared with the corpus' 630 human descriptions.
    Gre3d3,
    /// Li–Scalise scene 1: 15 cubes, 10 referable.
    Scalise,
    /// A SOMA-typed kitchen map: every drawer, door and handle, success or proven failure.
    Kitchen,
    /// Synthetic apartments of ×1, ×10, ×100 the size.
    Scaling,
    /// People's own descriptions and instructions, interpreted in their scenes and scored
    /// against the object meant.
    Understand,
    /// The human styles against people's descriptions (GRE3D3, TUNA −LOC), cross-validated,
    /// against `optimal` and the Incremental Algorithm.
    Human,
    /// Spatial facts from geometry (rooms of 50 and 1,000 objects, from scratch and after a
    /// move), and REG on a real KnowRob map: every drawer, door and handle, read back.
    Spatial,
    /// REG on the agent and on a planner's hypothetical state of it, at each scaling size.
    Overlay,
    /// Write batches of 10k–80k facts on one object: applied, as an overlay, taken back.
    Writes,
    /// All of the above but `writes`, as a BENCHMARKS.md document.
    All,
}

/// A baseline to time against.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Baseline {
    /// Every goal test as a SPARQL query through oxigraph's evaluator (the thesis' design).
    Sparql,
}

/// Arguments of `kbreg bench`.
#[derive(clap::Args, Debug)]
pub(super) struct BenchArgs {
    /// The benchmark to run.
    #[arg(value_enum)]
    corpus: Corpus,
    /// Also write every figure as JSON to this file.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the time distribution (thesis Figure 3.6) as SVG to this file, and as PNG beside
    /// it. With `all`: one per benchmark, `NAME-apartment.svg`, `NAME-gre3d3.svg`… beside the
    /// given path; with `scaling`: the largest size's.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Also time the same searches with this goal test (answers must be identical).
    #[arg(long, value_enum)]
    baseline: Option<Baseline>,
    /// Untimed calls per target first.
    #[arg(long, default_value_t = 3)]
    warmup: usize,
    /// At least this many timed calls per target (and mode).
    #[arg(long, default_value_t = 11)]
    min_runs: usize,
    /// At most this many timed calls per target (and mode).
    #[arg(long, default_value_t = 201)]
    max_runs: usize,
    /// Past `--min-runs`, stop timing a target once its calls took this long (ms).
    #[arg(long, default_value_t = 100.0)]
    budget_ms: f64,
    /// Sizes of the synthetic apartments (`scaling`).
    #[arg(long, value_delimiter = ',', default_values_t = vec![1usize, 10, 100])]
    scales: Vec<usize>,
    /// With `--baseline`, time the baseline on synthetic apartments up to this size only
    /// (a SPARQL-mode search of the hardest ×100 targets takes seconds).
    #[arg(long, default_value_t = 10)]
    baseline_max_scale: usize,
    /// The bundled ontologies (default: `./ontologies`, else the source tree's).
    #[arg(long)]
    ontologies: Option<PathBuf>,
    /// GRE3D3 human descriptions (default: the source tree's vendored
    /// `corpora/gre3d3/gre3d3_gold.jsonl`).
    #[arg(long)]
    gold: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    no_progress: bool,
    /// `human`: also fit the population model on every description and write it to this file
    /// (the shipped `crates/core/data/human_model.json`).
    #[arg(long)]
    write_model: Option<PathBuf>,
    /// `understand`: write the development split's utterances that were not understood
    /// correctly to this file (one per line, tab-separated).
    #[arg(long)]
    failures: Option<PathBuf>,
}

#[derive(Clone)]
struct Ctx {
    settings: Settings,
    ontologies: PathBuf,
    gold: Option<PathBuf>,
    progress: bool,
    scales: Vec<usize>,
    baseline_max_scale: usize,
}

/// What one benchmark produced.
struct Outcome {
    markdown: String,
    json: serde_json::Value,
    plot: Option<(String, String, Vec<Bar>)>,
}

fn source_tree() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn locate_ontologies(given: Option<&Path>) -> anyhow::Result<PathBuf> {
    if let Some(p) = given {
        return Ok(p.to_path_buf());
    }
    for dir in [
        PathBuf::from("ontologies"),
        source_tree().join("ontologies"),
    ] {
        if dir.join("apartment").is_dir() {
            return Ok(dir);
        }
    }
    anyhow::bail!(
        "cannot find the bundled ontologies: run from the source tree or pass --ontologies DIR"
    )
}

fn locate_gold(given: Option<&Path>) -> Option<PathBuf> {
    if let Some(p) = given {
        return Some(p.to_path_buf());
    }
    let p = source_tree().join("corpora/gre3d3/gre3d3_gold.jsonl");
    p.is_file().then_some(p)
}

/// The apartment's bundled files, in load order.
fn apartment_files(dir: &Path) -> Vec<PathBuf> {
    [
        "00_expe_ontology.ttl",
        "01_living_room.ttl",
        "02_office.ttl",
        "03_bedroom.ttl",
    ]
    .iter()
    .map(|f| dir.join("apartment").join(f))
    .collect()
}

fn scalise_files(dir: &Path) -> Vec<PathBuf> {
    ["common_ground.ttl", "scene_1.ttl"]
        .iter()
        .map(|f| dir.join("scalise").join(f))
        .collect()
}

/// Names of the instances of a class, sorted (digits compared as numbers: cube2 < cube10).
fn instances(kb: &Snapshot, class: &str) -> anyhow::Result<Vec<String>> {
    let c = kb
        .find(class)
        .with_context(|| format!("no class `{class}`"))?;
    let mut names: Vec<String> = kb
        .instances(c)
        .iter()
        .map(|i| kb.name(*i).to_string())
        .collect();
    names.sort_by_key(|n| natural_key(n));
    Ok(names)
}

/// A default request for each target.
fn requests(targets: &[String]) -> Vec<RegRequest> {
    targets
        .iter()
        .map(|t| RegRequest::new(t.as_str()))
        .collect()
}

fn natural_key(s: &str) -> (String, u64, String) {
    let digits = s.len() - s.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (stem, num) = s.split_at(s.len() - digits);
    (stem.to_string(), num.parse().unwrap_or(0), s.to_string())
}

fn load(agent: &str, files: &[PathBuf]) -> anyhow::Result<(World, Arc<Snapshot>)> {
    let world = World::new();
    let a = world
        .create_agent_from(agent, &[], files)
        .with_context(|| format!("loading {files:?}"))?;
    let kb = a.snapshot();
    Ok((world, kb))
}

fn measure_rows(
    ctx: &Ctx,
    label: &str,
    kb: &Arc<Snapshot>,
    reqs: &[RegRequest],
) -> anyhow::Result<Vec<Measured>> {
    // One engine per knowledge base: its index cache is keyed by agent name and version.
    let engine = RegEngine::new();
    let mut bar = Progress::new(label, ctx.progress);
    let rows = measure::measure_all(&engine, kb, reqs, &ctx.settings, &mut |d, t, cur| {
        bar.update(d, t, cur)
    })?;
    Ok(rows)
}

fn bars(rows: &[Measured]) -> Vec<Bar> {
    rows.iter()
        .map(|r| Bar {
            label: r.answer.target.to_string(),
            micros: r.time.micros(),
            length: r.length(),
            success: r.answer.success,
        })
        .collect()
}

fn settings_line(s: &Settings) -> String {
    format!(
        "Each target: {} warm-up call(s), then timed calls of `RegEngine::refer` until at least {} and \
         either {} calls or {} per target; the figure is the median. Times include compiling the \
         request and the search, not loading or indexing (the index is cached per version).",
        s.warmup,
        s.min_runs,
        s.max_runs,
        us(s.budget.as_secs_f64() * 1e6)
    )
}

/// The outcome of a benchmark over a corpus' targets: its report, every target's figures as
/// JSON, and the plot of their times under `title` and `subtitle`.
fn targets_outcome(
    markdown: String,
    rows: &[Measured],
    summary: &Summary,
    title: &str,
    subtitle: String,
) -> Outcome {
    Outcome {
        markdown,
        json: summary_json(rows, summary),
        plot: Some((title.into(), subtitle, bars(rows))),
    }
}

fn summary_json(rows: &[Measured], summary: &Summary) -> serde_json::Value {
    serde_json::json!({
        "summary": summary,
        "targets": rows.iter().map(report::row_json).collect::<Vec<_>>(),
    })
}

fn check(met: bool) -> &'static str {
    if met { "met" } else { "not met" }
}

fn run_apartment(ctx: &Ctx) -> anyhow::Result<Outcome> {
    let files = apartment_files(&ctx.ontologies);
    let (_w, kb) = load("robot", &files)?;
    let reqs = requests(&instances(&kb, "Object")?);
    let rows = measure_rows(ctx, "apartment", &kb, &reqs)?;
    let s = Summary::of(&rows);
    let mut md = String::new();
    let _ = writeln!(md, "## Apartment (Buisan, Sarthou et al., RO-MAN 2020)\n");
    let _ = writeln!(
        md,
        "`ontologies/apartment/` (converted from `sarthou_apartment/ontology/`, see its PROVENANCE.md): \
         {} asserted and {} visible relation facts; REG for each of the {} instances of `Object`, \
         default costs (every property and typing 1).\n",
        kb.asserted_count(),
        kb.visible_count(),
        reqs.len()
    );
    md.push_str(&report::summary_table(&s));
    md.push('\n');
    md.push_str(&report::length_distribution(&rows));
    md.push_str(" (Thesis: 41.6%, 32.5%, 6, 49.4%.)\n\n");
    md.push_str(
        "| figure | thesis (i7-7700, C++ with an in-process ontology) | this run | goal | |\n",
    );
    md.push_str("|---|---:|---:|---:|---|\n");
    let _ = writeln!(
        md,
        "| median | 357 µs | {} | ≤ 5 µs | {} |",
        us(s.p50_us),
        check(s.p50_us <= 5.0)
    );
    let _ = writeln!(md, "| 75% under | 772 µs | {} | | |", us(s.p75_us));
    let _ = writeln!(
        md,
        "| max | 4.33 ms | {} | ≤ 150 µs | {} |",
        us(s.max_us),
        check(s.max_us <= 150.0)
    );
    let _ = writeln!(
        md,
        "| mean nodes expanded | 10.6 | {:.1} | | |",
        s.mean_nodes
    );
    let _ = writeln!(
        md,
        "| time per node | 67 µs | {} | ≤ 1 µs | {} |",
        us(s.us_per_node),
        check(s.us_per_node <= 1.0)
    );
    let _ = writeln!(
        md,
        "| all {} objects, each once | — | {} | < 1 ms | {} |",
        s.targets,
        us(s.total_us),
        check(s.total_us < 1000.0)
    );
    if let Some(b) = &s.baseline {
        let _ = writeln!(
            md,
            "| speed-up over the SPARQL goal test (ratio of the sums) | — | {} | ≥ 50× | {} |",
            ratio(b.ratio_total),
            check(b.ratio_total >= 50.0)
        );
    }
    md.push_str("\n<details><summary>Every object</summary>\n\n");
    md.push_str(&report::targets_table(&rows, &|r| {
        r.answer.target.to_string()
    }));
    md.push_str("\n</details>\n");
    let subtitle = format!(
        "median of repeated runs, sorted; p50 {}, max {}, {} objects",
        us(s.p50_us),
        us(s.max_us),
        s.targets
    );
    Ok(targets_outcome(
        md,
        &rows,
        &s,
        "Apartment: REG time per object",
        subtitle,
    ))
}

fn run_gre3d3(ctx: &Ctx) -> anyhow::Result<Outcome> {
    let dir = ctx.ontologies.join("gre3d3");
    let entries = gre3d3::read_targets(&dir.join("targets.json")).map_err(anyhow::Error::msg)?;
    let mut rows = Vec::new();
    let mut bar = Progress::new("gre3d3", ctx.progress);
    for (i, e) in entries.iter().enumerate() {
        bar.update(i, entries.len(), &e.file);
        let agent = format!("scene_{:02}", e.scene);
        let (_w, kb) = load(&agent, &[dir.join(&e.file)])?;
        let engine = RegEngine::new();
        rows.push(measure::measure_one(
            &engine,
            &kb,
            &gre3d3::request(&e.target),
            &ctx.settings,
        )?);
    }
    bar.update(entries.len(), entries.len(), "");
    let mut s = Summary::of(&rows);
    if let Some(e) = entries
        .iter()
        .zip(&rows)
        .find(|(_, r)| r.time.micros() == s.max_us)
        .map(|(e, _)| e)
    {
        s.max_target = format!("scene {}: {}", e.scene, e.target);
    }
    let ours: BTreeMap<u32, gre3d3::AttributeSet> = entries
        .iter()
        .zip(&rows)
        .map(|(e, r)| (e.scene, gre3d3::answer_attributes(&r.answer)))
        .collect();
    let gold = match &ctx.gold {
        Some(p) => Some(gre3d3::read_gold(p).map_err(anyhow::Error::msg)?),
        None => None,
    };
    let human = gold.as_ref().map(|g| gre3d3::compare(&ours, g));
    let mut md = String::new();
    let _ = writeln!(md, "## GRE3D3 (Viethen & Dale 2008)\n");
    let _ = writeln!(
        md,
        "`ontologies/gre3d3/scene_NN.ttl` (written by `kbreg convert-gre3d3`, see its PROVENANCE.md), \
         one agent per scene. Costs: typing, colour and size 1; location and spatial relations {}.\n",
        gre3d3::RELATION_COST
    );
    md.push_str(&report::summary_table(&s));
    if let Some(r19) = entries.iter().zip(&rows).find(|(e, _)| e.scene == 19) {
        let _ = write!(
            md,
            "\nScene 19: \"{}\" in {} (thesis: \"the small green cube\", 0.87 ms for the ontology-based \
             UCS engine on an i7-7700; Longest-First 109 ms with length 3).",
            r19.1.answer.expression.text,
            us(r19.1.time.micros())
        );
        if let Some(g) = &gold {
            let (size_first, colour_first) = gre3d3::size_colour_order(g);
            let _ = write!(
                md,
                " The adjective order is the realiser's (colour, then size); the corpus' people put \
                 size first in {size_first} of the {} descriptions that name both.",
                size_first + colour_first
            );
        }
        md.push('\n');
    }
    md.push('\n');
    let by_scene: BTreeMap<u32, &gre3d3::SceneScore> = human
        .iter()
        .flat_map(|h| h.scenes.iter().map(|s| (s.scene, s)))
        .collect();
    let baseline = rows.iter().any(|r| r.baseline.is_some());
    md.push_str("| scene | schema | target | expression | cost | nodes | time |");
    if baseline {
        md.push_str(" SPARQL | ratio |");
    }
    md.push_str(" our attribute set | humans | mean Dice | exact | humans' most frequent set |\n");
    md.push_str("|---:|:-:|---|---|---:|---:|---:|");
    if baseline {
        md.push_str("---:|---:|");
    }
    md.push_str("---|---:|---:|---:|---|\n");
    for (e, r) in entries.iter().zip(&rows) {
        let a = &r.answer;
        let _ = write!(
            md,
            "| {} | {} | `{}` | \"{}\" | {} | {} | {} |",
            e.scene,
            e.schema,
            e.target,
            a.expression.text,
            a.expression.cost,
            a.nodes,
            us(r.time.micros())
        );
        if let Some(b) = r.baseline {
            let _ = write!(
                md,
                " {} | {} |",
                us(b.micros()),
                ratio(r.ratio().unwrap_or(0.0))
            );
        }
        let set: Vec<String> = ours[&e.scene].iter().cloned().collect();
        match by_scene.get(&e.scene) {
            Some(h) => {
                let _ = writeln!(
                    md,
                    " {} | {} | {:.3} | {:.1}% | {} ({}) |",
                    set.join(" "),
                    h.descriptions,
                    h.mean_dice,
                    100.0 * h.exact_share,
                    h.most_frequent.0.join(" "),
                    h.most_frequent.1
                );
            }
            None => {
                let _ = writeln!(md, " {} | — | — | — | — |", set.join(" "));
            }
        }
    }
    match &human {
        Some(h) => {
            let _ = writeln!(
                md,
                "\nAgainst the {} human descriptions (`gre3d3_gold.jsonl`; sets of attribute–value pairs \
                 `tg:`/`lm:` for target and landmark, `rel:` for relations): **mean Dice {:.3}**, \
                 **{:.1}% matched exactly**. This is the baseline of a later human-likeness mode: \
                 people over-specify (colour in 491 of 630 descriptions), the cost-optimal search does not.",
                h.descriptions,
                h.mean_dice,
                100.0 * h.exact_share
            );
        }
        None => md.push_str(
            "\nHuman comparison skipped: `gre3d3_gold.jsonl` not found (pass `--gold FILE`).\n",
        ),
    }
    let json = serde_json::json!({
        "summary": s,
        "scenes": entries.iter().zip(&rows).map(|(e, r)| {
            let mut v = report::row_json(r);
            v["scene"] = e.scene.into();
            v["schema"] = e.schema.clone().into();
            v["attributes"] = serde_json::json!(ours[&e.scene]);
            v
        }).collect::<Vec<_>>(),
        "human": human,
    });
    let plot_bars = entries
        .iter()
        .zip(&rows)
        .map(|(e, r)| Bar {
            label: format!("scene {}", e.scene),
            micros: r.time.micros(),
            length: r.length(),
            success: r.answer.success,
        })
        .collect();
    Ok(Outcome {
        markdown: md,
        json,
        plot: Some((
            "GRE3D3: REG time per scene".into(),
            format!("median of repeated runs, sorted; p50 {}", us(s.p50_us)),
            plot_bars,
        )),
    })
}

fn run_scalise(ctx: &Ctx) -> anyhow::Result<Outcome> {
    let files = scalise_files(&ctx.ontologies);
    let (_w, kb) = load("robot", &files)?;
    let reqs = requests(&instances(&kb, "Cube")?);
    let rows = measure_rows(ctx, "scalise", &kb, &reqs)?;
    let s = Summary::of(&rows);
    let failed: Vec<&Measured> = rows.iter().filter(|r| !r.answer.success).collect();
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## Li–Scalise scene 1 (Li et al. 2017; Scalise, Li et al. 2018)\n"
    );
    let _ = writeln!(
        md,
        "`ontologies/scalise/` (the LAAS common ground and `ShenLiScene1.owl`, converted; see its \
         PROVENANCE.md): REG for each of the {} cubes, default costs. **{} of {} referable** \
         (thesis: 10 of 15, the same cubes as Li et al.'s graph-based algorithm, 29.4× faster on \
         average than it; we cannot run that algorithm here).\n",
        reqs.len(),
        s.successes,
        s.targets
    );
    md.push_str(&report::summary_table(&s));
    if !failed.is_empty() {
        let times: Vec<String> = failed
            .iter()
            .map(|r| format!("`{}` {}", r.answer.target, us(r.time.micros())))
            .collect();
        let _ = writeln!(
            md,
            "\nThe {} unreferable cubes are detected as such in: {}.",
            failed.len(),
            times.join(", ")
        );
    }
    md.push('\n');
    md.push_str(&report::targets_table(&rows, &|r| {
        r.answer.target.to_string()
    }));
    let subtitle = format!(
        "median of repeated runs, sorted; {} of {} referable",
        s.successes, s.targets
    );
    Ok(targets_outcome(
        md,
        &rows,
        &s,
        "Li–Scalise scene 1: REG time per cube",
        subtitle,
    ))
}

struct ScaleRow {
    k: usize,
    individuals: usize,
    asserted: usize,
    visible: usize,
    load: Duration,
    index: Duration,
    rows: Vec<Measured>,
    summary: Summary,
}

/// The apartment's objects (the scaling targets of replica 0).
fn apartment_objects(ctx: &Ctx) -> anyhow::Result<Vec<String>> {
    let files = apartment_files(&ctx.ontologies);
    let (_w, full) = load("robot", &files)?;
    instances(&full, "Object")
}

/// The synthetic apartment ×k loaded as one agent: its world, the agent's name, its snapshot
/// and the load time (parsing, reasoning and publishing the Turtle).
fn synthetic(ctx: &Ctx, k: usize) -> anyhow::Result<(World, String, Arc<Snapshot>, Duration)> {
    let files = apartment_files(&ctx.ontologies);
    let world = World::new();
    let base = world
        .create_agent_from("base", &[], &files[..1])?
        .snapshot();
    let full = world.create_agent_from("robot", &[], &files)?.snapshot();
    let ttl = synth::replicate(&base, &full, k).doc.to_turtle();
    let started = Instant::now();
    let w = World::new();
    let name = format!("synthetic_x{k}");
    let agent = w.create_agent(&name)?;
    agent.load_text(&ttl, "ttl", &format!("synthetic ×{k}"))?;
    let load = started.elapsed();
    let kb = agent.snapshot();
    Ok((w, name, kb, load))
}

fn run_scaling(ctx: &Ctx) -> anyhow::Result<Outcome> {
    let objects = apartment_objects(ctx)?;
    let mut sizes = Vec::new();
    for &k in &ctx.scales {
        let (_w, _, kb, load) = synthetic(ctx, k)?;
        let index = {
            let mut t: Vec<Duration> = (0..3)
                .map(|_| {
                    let s = Instant::now();
                    std::hint::black_box(RegIndex::build(&kb, "en"));
                    s.elapsed()
                })
                .collect();
            t.sort();
            t[1]
        };
        let reqs = requests(&synth::targets(&objects, k));
        let mut sized = ctx.clone();
        sized.settings.baseline &= k <= ctx.baseline_max_scale;
        let rows = measure_rows(&sized, &format!("scaling ×{k}"), &kb, &reqs)?;
        let summary = Summary::of(&rows);
        sizes.push(ScaleRow {
            k,
            individuals: kb.individuals().count(),
            asserted: kb.asserted_count(),
            visible: kb.visible_count(),
            load,
            index,
            rows,
            summary,
        });
    }
    let mut md = String::new();
    let _ = writeln!(md, "## Scaling: synthetic apartments\n");
    md.push_str(
        "The bundled apartment with its rooms replicated k times (`kbreg_core::corpus::synth`): in replica r ≥ 1 \
         every room individual is copied with its types and relations, its colour shifted r places in the \
         rooms' palette and its labels numbered (\"living room 2\"), so that references stay non-trivial. \
         Targets: the 77 objects, object i taken from replica 37·i mod k. Load and index times are for the \
         whole knowledge base (the index is built once per version and cached).\n\n",
    );
    let baseline = sizes.iter().any(|s| s.summary.baseline.is_some());
    if ctx.settings.baseline {
        let _ = writeln!(
            md,
            "The SPARQL baseline is timed up to ×{} (`--baseline-max-scale`).\n",
            ctx.baseline_max_scale
        );
    }
    md.push_str("| size | individuals | asserted facts | visible facts | load | index build | referable | p50 | p90 | max | mean nodes | time per node | p50 growth | max growth |");
    if baseline {
        md.push_str(" SPARQL p50 | ratio of the sums |");
    }
    md.push('\n');
    md.push_str("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    if baseline {
        md.push_str("---:|---:|");
    }
    md.push('\n');
    let first = sizes.first().map(|s| (s.summary.p50_us, s.summary.max_us));
    for s in &sizes {
        let (g50, gmax) = first
            .map(|(p, m)| (s.summary.p50_us / p, s.summary.max_us / m))
            .unwrap_or((1.0, 1.0));
        let _ = write!(
            md,
            "| ×{} | {} | {} | {} | {} | {} | {}/{} | {} | {} | {} (`{}`) | {:.1} | {} | {} | {} |",
            s.k,
            s.individuals,
            s.asserted,
            s.visible,
            us(s.load.as_secs_f64() * 1e6),
            us(s.index.as_secs_f64() * 1e6),
            s.summary.successes,
            s.summary.targets,
            us(s.summary.p50_us),
            us(s.summary.p90_us),
            us(s.summary.max_us),
            s.summary.max_target,
            s.summary.mean_nodes,
            us(s.summary.us_per_node),
            ratio(g50),
            ratio(gmax)
        );
        match &s.summary.baseline {
            Some(b) => {
                let _ = write!(md, " {} | {} |", us(b.p50_us), ratio(b.ratio_total));
            }
            None if baseline => md.push_str(" — | — |"),
            None => {}
        }
        md.push('\n');
    }
    if let (Some(a), Some(b)) = (sizes.first(), sizes.last())
        && b.k > a.k
    {
        let exponent = |y1: f64, y0: f64| (y1 / y0).ln() / ((b.k as f64) / (a.k as f64)).ln();
        let _ = writeln!(
            md,
            "\nFrom ×{} to ×{} ({}× the facts) the median grows {} and the max {}: as size^{:.2} and size^{:.2}.",
            a.k,
            b.k,
            b.asserted / a.asserted.max(1),
            ratio(b.summary.p50_us / a.summary.p50_us),
            ratio(b.summary.max_us / a.summary.max_us),
            exponent(b.summary.p50_us, a.summary.p50_us),
            exponent(b.summary.max_us, a.summary.max_us)
        );
    }
    let json = serde_json::json!(
        sizes
            .iter()
            .map(|s| serde_json::json!({
                "scale": s.k,
                "individuals": s.individuals,
                "asserted": s.asserted,
                "visible": s.visible,
                "load_us": s.load.as_secs_f64() * 1e6,
                "index_build_us": s.index.as_secs_f64() * 1e6,
                "summary": s.summary,
                "targets": s.rows.iter().map(report::row_json).collect::<Vec<_>>(),
            }))
            .collect::<Vec<_>>()
    );
    let plot = sizes.last().map(|s| {
        (
            format!("Synthetic apartment ×{}: REG time per target", s.k),
            format!(
                "median of repeated runs, sorted; p50 {}, max {}",
                us(s.summary.p50_us),
                us(s.summary.max_us)
            ),
            bars(&s.rows),
        )
    });
    Ok(Outcome {
        markdown: md,
        json,
        plot,
    })
}

fn corpus_name(c: Corpus) -> &'static str {
    match c {
        Corpus::Apartment => "apartment",
        Corpus::Gre3d3 => "gre3d3",
        Corpus::Scalise => "scalise",
        Corpus::Kitchen => "kitchen",
        Corpus::Scaling => "scaling",
        Corpus::Understand => "understand",
        Corpus::Human => "human",
        Corpus::Spatial => "spatial",
        Corpus::Overlay => "overlay",
        Corpus::Writes => "writes",
        Corpus::All => "all",
    }
}

fn command_line() -> String {
    let mut args: Vec<String> = std::env::args().collect();
    if let Some(first) = args.first_mut() {
        *first = "kbreg".into();
    }
    args.join(" ")
}

fn write_plot(
    path: &Path,
    (title, subtitle, bars): &(String, String, Vec<Bar>),
) -> anyhow::Result<()> {
    let fig = plot::figure(title, subtitle, bars);
    std::fs::write(path, fig.svg()).with_context(|| path.display().to_string())?;
    let png = path.with_extension("png");
    std::fs::write(&png, fig.png()).with_context(|| png.display().to_string())?;
    eprintln!("wrote {} and {}", path.display(), png.display());
    Ok(())
}

/// Runs `kbreg bench`.
pub(super) fn run(args: BenchArgs) -> anyhow::Result<ExitCode> {
    let machine = Machine::detect();
    let ctx = Ctx {
        settings: Settings {
            warmup: args.warmup,
            min_runs: args.min_runs,
            max_runs: args.max_runs,
            budget: Duration::from_secs_f64(args.budget_ms.max(0.0) / 1000.0),
            baseline: args.baseline == Some(Baseline::Sparql),
        },
        ontologies: locate_ontologies(args.ontologies.as_deref())?,
        gold: locate_gold(args.gold.as_deref()),
        progress: !args.no_progress,
        scales: args.scales.clone(),
        baseline_max_scale: args.baseline_max_scale,
    };
    let started = Instant::now();
    let corpora: Vec<Corpus> = match args.corpus {
        Corpus::All => vec![
            Corpus::Apartment,
            Corpus::Gre3d3,
            Corpus::Scalise,
            Corpus::Kitchen,
            Corpus::Scaling,
            Corpus::Overlay,
            Corpus::Understand,
            Corpus::Spatial,
        ],
        c => vec![c],
    };
    let mut outcomes = Vec::new();
    for c in &corpora {
        let outcome = match c {
            Corpus::Apartment => run_apartment(&ctx),
            Corpus::Gre3d3 => run_gre3d3(&ctx),
            Corpus::Scalise => run_scalise(&ctx),
            Corpus::Kitchen => kitchen::run(&ctx),
            Corpus::Scaling => run_scaling(&ctx),
            Corpus::Overlay => overlay::run(&ctx, &apartment_objects(&ctx)?),
            Corpus::Understand => understand::run(&ctx, args.failures.as_deref()),
            Corpus::Human => human::run(&ctx, args.write_model.as_deref()),
            Corpus::Spatial => spatial::run(&ctx),
            Corpus::Writes => writes::run(&ctx),
            Corpus::All => unreachable!("expanded above"),
        }?;
        outcomes.push((*c, outcome));
    }
    // Plot files: the given path for one benchmark; with `all`, `NAME-corpus.svg` beside it.
    let plots: Vec<Option<PathBuf>> = outcomes
        .iter()
        .map(|(c, o)| {
            let path = args.plot.as_ref()?;
            o.plot.as_ref()?;
            if args.corpus != Corpus::All {
                return Some(path.clone());
            }
            let stem = path.file_stem()?.to_string_lossy().to_string();
            Some(path.with_file_name(format!("{stem}-{}.svg", corpus_name(*c))))
        })
        .collect();
    let mut md = String::new();
    if args.corpus == Corpus::All {
        md.push_str("# Benchmarks\n\n");
        md.push_str(
            "REG (referring-expression generation) on the corpora of G. Buisan's thesis (2021, ch. 3–4) \
             and on synthetic apartments. Every figure below was produced by one command on one machine; \
             rerun it to reproduce them (times vary with the machine and its load).\n\n",
        );
        let args: Vec<String> = std::env::args().skip(1).collect();
        let _ = writeln!(
            md,
            "Reproduce (from the repository root): `cargo run --release -- {} > BENCHMARKS.md`\n",
            args.join(" ")
        );
    }
    let _ = writeln!(md, "Command: `{}`\n", command_line());
    let _ = writeln!(md, "{}\n", machine.markdown());
    let _ = writeln!(md, "{}\n", settings_line(&ctx.settings));
    for ((_, o), plot) in outcomes.iter().zip(&plots) {
        md.push_str(&o.markdown);
        if let Some(p) = plot {
            let _ = writeln!(
                md,
                "\n![time per target, sorted, coloured by expression length]({}) ([PNG]({}))",
                p.display(),
                p.with_extension("png").display()
            );
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "Total benchmark time: {:.1} s.",
        started.elapsed().as_secs_f64()
    );
    print!("{md}");
    if let Some(path) = &args.json {
        let mut corpora = serde_json::Map::new();
        for (c, o) in &outcomes {
            corpora.insert(corpus_name(*c).to_string(), o.json.clone());
        }
        let json = serde_json::json!({
            "command": command_line(),
            "machine": machine,
            "settings": {
                "warmup": ctx.settings.warmup,
                "min_runs": ctx.settings.min_runs,
                "max_runs": ctx.settings.max_runs,
                "budget_ms": ctx.settings.budget.as_secs_f64() * 1e3,
                "baseline": ctx.settings.baseline.then_some("sparql"),
            },
            "corpora": corpora,
        });
        std::fs::write(path, serde_json::to_string_pretty(&json)? + "\n")
            .with_context(|| path.display().to_string())?;
        eprintln!("wrote {}", path.display());
    }
    for ((_, o), path) in outcomes.iter().zip(&plots) {
        if let (Some(path), Some(p)) = (path, &o.plot) {
            write_plot(path, p)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
