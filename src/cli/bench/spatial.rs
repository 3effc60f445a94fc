//! `kbreg bench spatial`: the spatial derivation's speed — a kitchen-sized room of 50 objects
//! and a synthetic room of 1,000, from scratch and after one object moved, in every agent's
//! viewpoint — and REG on a real KnowRob semantic map (`ontologies/knowrob_map/`, loaded as
//! it comes): every drawer, door and handle referred to in words, each text read back by the
//! interpreter on the same beliefs, and REG on a planner's state that moves one object
//! against REG on the agent.

use super::report::{self, ratio, us};
use super::{Ctx, Outcome, check, instances, load, measure_rows, requests};
use anyhow::Context as _;
use kbreg_core::corpus::measure::{self, Summary};
use kbreg_core::corpus::room;
use kbreg_core::reg::{RegAnswer, RegEngine};
use kbreg_core::understand::{InterpretRequest, Interpreter, Outcome as Understood};
use kbreg_core::vocab::Literal;
use kbreg_core::{Change, Snapshot, Value, World, space};
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

/// The agents the rooms are loaded into: each derives the facts in its own viewpoint.
const AGENTS: [&str; 2] = ["robot", "human_0"];

/// The map, in the bundled ontologies.
const MAP: &str = "knowrob_map/ccrl2_semantic_map.owl";

/// The classes whose instances are referred to.
const TARGET_CLASSES: [&str; 3] = ["Drawer", "Door", "Handle"];

/// Timed repetitions of each derivation figure.
const RUNS: usize = 51;

/// The goals the figures are checked against (µs).
struct Goals {
    scratch: f64,
    moved: f64,
}

fn median_us(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut samples: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// The derivation's figures on a room of `n` objects, summed over the agents.
struct Derivation {
    objects: usize,
    facts: Vec<usize>,
    scratch_us: f64,
    moved_us: f64,
    viewpoint_us: f64,
}

fn derivation(n: usize) -> anyhow::Result<Derivation> {
    let (text, names) = room::room(n);
    let world = World::new();
    let mut d = Derivation {
        objects: names.len(),
        facts: Vec::new(),
        scratch_us: 0.0,
        moved_us: 0.0,
        viewpoint_us: 0.0,
    };
    let target = &names[names.len() / 2];
    for agent in AGENTS {
        let a = world.create_agent(agent)?;
        a.load_text(&text, "ttl", "room.ttl")?;
        let kb = a.snapshot();
        d.facts.push(kb.space().derived());
        d.scratch_us += median_us(RUNS, || {
            let mut s: Snapshot = (*kb).clone();
            space::maintain_all(&mut s);
            std::hint::black_box(s);
        });
        let id = kb.find(target).context("the moved object")?;
        let at = kb
            .space()
            .placement(id)
            .context("the moved object's place")?
            .pose
            .position;
        let mut i = 0;
        d.moved_us += median_us(RUNS, || {
            i += 1;
            let to = [at.x + 0.03 * f64::from(1 + i % 4), at.y, at.z];
            std::hint::black_box(kb.overlay(&[room::move_to(target, to)]).expect("a move"));
        });
        // the viewer turns: every viewer-relative fact derived again
        let mut turn = 0;
        d.viewpoint_us += median_us(RUNS, || {
            turn += 1;
            let q = if turn % 2 == 0 {
                "0 0 0.7071 0.7071"
            } else {
                "0 0 -0.7071 0.7071"
            };
            let change = Change::Replace {
                subject: "human_0_pose".into(),
                predicate: "quaternion".into(),
                values: vec![Value::Literal(Literal::string(q))],
            };
            std::hint::black_box(kb.overlay(&[change]).expect("a turn"));
        });
    }
    Ok(d)
}

/// One target of the map: its answer, checks and read-back.
struct Spoken {
    target: String,
    answer: RegAnswer,
    agent_us: f64,
    overlay_us: f64,
    /// What is wrong with the text, if anything.
    faults: Vec<String>,
    /// What the interpreter made of the text.
    read_back: String,
}

/// The words a person would not say, which no text may hold.
const PLUMBING: &[&str] = &[
    "localization",
    "pose",
    "translation",
    "quaternion",
    "region",
    "joint",
    "link",
    "matrix",
    "perception",
    "map",
    "associated",
];

fn faults(class: &str, text: &str) -> Vec<String> {
    let mut out = Vec::new();
    if text.chars().any(|c| c.is_ascii_digit()) {
        out.push("a number".to_string());
    }
    let words: Vec<String> = text
        .split(|c: char| !c.is_alphanumeric())
        .map(str::to_lowercase)
        .collect();
    for w in PLUMBING {
        if words.iter().any(|x| x == w) {
            out.push(format!("the word \"{w}\""));
        }
    }
    if !words.iter().any(|x| *x == class.to_lowercase()) {
        out.push(format!("no \"{}\"", class.to_lowercase()));
    }
    out
}

/// The change that moves a KnowRob 1 object by `dx` along x: its perception's matrix's `m03`.
fn nudge(kb: &Snapshot, object: &str, dx: f64) -> anyhow::Result<Change> {
    let x = kb.find(object).context("the moved object")?;
    let acted_on = kb.find("objectActedOn").context("objectActedOn")?;
    let occurs_at = kb.find("eventOccursAt").context("eventOccursAt")?;
    let m03 = kb.find("m03").context("m03")?;
    let perception = kb
        .subjects(acted_on, x)
        .next()
        .context("the object's perception")?;
    let matrix = kb
        .objects(perception, occurs_at)
        .next()
        .context("the perception's matrix")?;
    let now: f64 = kb
        .objects(matrix, m03)
        .next()
        .and_then(|v| kb.name(v).parse().ok())
        .context("the matrix's m03")?;
    Ok(Change::Replace {
        subject: kb.name(matrix).to_string(),
        predicate: "m03".into(),
        values: vec![Value::Literal(Literal::typed(
            &format!("{}", now + dx),
            "http://www.w3.org/2001/XMLSchema#double",
        ))],
    })
}

fn map_reg(ctx: &Ctx) -> anyhow::Result<(String, Vec<Spoken>, Summary, serde_json::Value)> {
    let file = ctx.ontologies.join(MAP);
    let started = Instant::now();
    let (_w, kb) = load("robot", std::slice::from_ref(&file))?;
    let load_time = started.elapsed();
    let mut targets = Vec::new();
    let mut class_of = Vec::new();
    for class in TARGET_CLASSES {
        for t in instances(&kb, class)? {
            class_of.push(class);
            targets.push(t);
        }
    }
    let reqs = requests(&targets);
    let rows = measure_rows(ctx, "map", &kb, &reqs)?;
    let summary = Summary::of(&rows);
    // a planned "place": the first drawer pushed in by 2 cm
    let moved = targets.first().context("no drawer")?;
    let state: Arc<Snapshot> = Arc::new(kb.overlay(&[nudge(&kb, moved, -0.02)?])?);
    let engine = RegEngine::new();
    let interpreter = Interpreter::new();
    let mut spoken = Vec::new();
    for ((row, req), class) in rows.iter().zip(&reqs).zip(&class_of) {
        let (_, t) = measure::time_request(&engine, &state, req, &ctx.settings)?;
        let text = row.answer.expression.text.clone();
        let mut fs = if row.answer.success {
            faults(class, &text)
        } else {
            vec!["not referable".into()]
        };
        let read = interpreter.interpret(&engine, &kb, &InterpretRequest::text(text.clone()))?;
        let read_back = match read.outcome {
            Understood::Resolved => read.candidates[0].entity.to_string(),
            Understood::Ambiguous => format!("ambiguous: {}", read.question),
            Understood::Nothing => "nothing".into(),
        };
        if row.answer.success && *read_back != *row.answer.target {
            fs.push(format!("read back as {read_back}"));
        }
        spoken.push(Spoken {
            target: row.answer.target.to_string(),
            answer: row.answer.clone(),
            agent_us: row.time.micros(),
            overlay_us: t.micros(),
            faults: fs,
            read_back,
        });
    }
    let report = kb
        .space()
        .report(&kb)
        .map(|r| r.to_string())
        .unwrap_or_default();
    let intro = format!(
        "`ontologies/{MAP}` (KnowRob 1's semantic map of the CCRL2 kitchen lab, as it comes: \
         poses as `RotationMatrix3D`s of perceptions, sizes as `widthOfObject`…, no labels; see its \
         PROVENANCE.md), {} individuals, loaded in {}: {report}.\n",
        kb.individuals().count(),
        us(load_time.as_secs_f64() * 1e6),
    );
    let json = serde_json::json!({
        "targets": spoken.iter().map(|s| serde_json::json!({
            "target": s.target, "text": s.answer.expression.text, "success": s.answer.success,
            "agent_us": s.agent_us, "overlay_us": s.overlay_us, "faults": s.faults,
            "read_back": s.read_back,
        })).collect::<Vec<_>>(),
    });
    Ok((intro, spoken, summary, json))
}

/// Runs the spatial benchmark.
pub(super) fn run(ctx: &Ctx) -> anyhow::Result<Outcome> {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "## Space: spatial facts from geometry, and REG on a real map\n"
    );
    let _ = writeln!(
        md,
        "**Derivation.** Synthetic rooms in the SOMA pattern (`corpus::room`: tables with eight \
         objects each, a person at the near side), loaded into {} agents (each derives the facts in \
         its own viewpoint). *From scratch*: `space::maintain_all` on a copy of the loaded beliefs \
         (every object read again and every fact computed; none changes, so the reasoner adds \
         nothing); *one move*: `Snapshot::overlay` moving one object 3–12 cm on its table (the whole \
         write: the change, the geometry read again, its relations with the others and its class's \
         words derived again, the difference through the reasoner); *viewer turns*: an overlay \
         turning `human_0` a quarter turn (every viewer-relative fact derived again). Medians of \
         {RUNS} runs, summed over the agents.\n",
        AGENTS.len()
    );
    let _ = writeln!(
        md,
        "| objects | facts per agent | from scratch, all agents | goal | one move, all agents | goal | viewer turns |"
    );
    let _ = writeln!(md, "|---:|---:|---:|---|---:|---|---:|");
    let mut derivations = Vec::new();
    for (n, goals) in [
        (
            50,
            Goals {
                scratch: 1000.0,
                moved: 50.0,
            },
        ),
        (
            1000,
            Goals {
                scratch: 50_000.0,
                moved: 200.0,
            },
        ),
    ] {
        let d = derivation(n)?;
        let _ = writeln!(
            md,
            "| {} | {} | {} | ≤ {}: {} | {} | ≤ {}: {} | {} |",
            d.objects,
            d.facts
                .iter()
                .map(|f| f.to_string())
                .collect::<Vec<_>>()
                .join(" / "),
            us(d.scratch_us),
            us(goals.scratch),
            check(d.scratch_us <= goals.scratch),
            us(d.moved_us),
            us(goals.moved),
            check(d.moved_us <= goals.moved),
            us(d.viewpoint_us),
        );
        derivations.push(serde_json::json!({
            "objects": d.objects, "facts": d.facts, "scratch_us": d.scratch_us,
            "moved_us": d.moved_us, "viewpoint_us": d.viewpoint_us,
        }));
    }
    let (intro, spoken, s, map_json) = map_reg(ctx)?;
    let _ = writeln!(md, "\n**REG on a real map.** {intro}");
    let _ = writeln!(
        md,
        "Each drawer, door and handle with the default costs and budget; a text must be a success, \
         hold no number and none of the words {}, and hold its class's noun; it is then read back \
         by the interpreter on the same beliefs and must resolve to its target. *Overlay*: the same \
         request on a planner's state pushing the first drawer in by 2 cm.\n",
        PLUMBING
            .iter()
            .map(|w| format!("\"{w}\""))
            .collect::<Vec<_>>()
            .join(", ")
    );
    md.push_str(&report::summary_table(&s));
    let good = spoken.iter().filter(|x| x.faults.is_empty()).count();
    let agent_total: f64 = spoken.iter().map(|x| x.agent_us).sum();
    let overlay_total: f64 = spoken.iter().map(|x| x.overlay_us).sum();
    let slowest = spoken.iter().map(|x| x.agent_us).fold(0.0, f64::max);
    let overlay_ratio = overlay_total / agent_total.max(1e-9);
    let _ = writeln!(
        md,
        "\n{good} of {} said in words and read back to their target: {}; slowest {}: ≤ 10 ms each, {}; \
         all {} once {}: ≤ 100 ms, {}; on the overlay {} in all, {} of the agent's: ≤ 1.3×, {}.\n",
        spoken.len(),
        check(good == spoken.len()),
        us(slowest),
        check(slowest <= 10_000.0),
        spoken.len(),
        us(agent_total),
        check(agent_total <= 100_000.0),
        us(overlay_total),
        ratio(overlay_ratio),
        check(overlay_ratio <= 1.3),
    );
    let _ = writeln!(
        md,
        "| target | text | time | on the overlay | read back | faults |"
    );
    let _ = writeln!(md, "|---|---|---:|---:|---|---|");
    for x in &spoken {
        let _ = writeln!(
            md,
            "| `{}` | {} | {} | {} | `{}` | {} |",
            x.target,
            if x.answer.success {
                format!("\"{}\"", x.answer.expression.text)
            } else {
                "—".into()
            },
            us(x.agent_us),
            us(x.overlay_us),
            x.read_back,
            if x.faults.is_empty() {
                "—".to_string()
            } else {
                x.faults.join("; ")
            },
        );
    }
    Ok(Outcome {
        markdown: md,
        json: serde_json::json!({ "derivation": derivations, "map": map_json }),
        plot: None,
    })
}
