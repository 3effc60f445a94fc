//! `kbreg reg`: referring expressions from the command line, as text or JSON lines.

use super::LoadArgs;
use kbreg_core::reg::style::{self, Habits, Style};
use kbreg_core::reg::{Budget, RegAnswer, RegEngine, RegRequest};
use kbreg_core::{Snapshot, Triple};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Arguments of `kbreg reg`.
#[derive(clap::Args, Debug)]
pub(super) struct RegArgs {
    #[command(flatten)]
    load: LoadArgs,
    /// The entity to refer to.
    #[arg(long, conflicts_with = "all", required_unless_present = "all")]
    target: Option<String>,
    /// Refer to every individual of this class (by inference), one after the other;
    /// `owl:Thing`: every individual.
    #[arg(long)]
    all: Option<String>,
    /// A context triple `S P O` (variables `?0` = target, `?1`…).
    #[arg(long)]
    context: Vec<String>,
    /// A context variable binding `?1=ID`.
    #[arg(long)]
    symbol: Vec<String>,
    /// A usable property root (default: all properties).
    #[arg(long)]
    usable: Vec<String>,
    /// A property cost `PROP=X`.
    #[arg(long)]
    cost: Vec<String>,
    /// A property the hearer cannot use.
    #[arg(long)]
    unusable: Vec<String>,
    /// Extra cost of a soft difference.
    #[arg(long, default_value_t = 1.0)]
    soft_extra: f64,
    /// Cost of a typing triple.
    #[arg(long, default_value_t = 1.0)]
    typing_cost: f64,
    /// Require every variable to be unique.
    #[arg(long)]
    complete: bool,
    /// Maximum nodes expanded per target (`0`: no limit); a target that needs more is
    /// answered `budget_exhausted` with its best partial expression.
    #[arg(long, default_value_t = kbreg_core::reg::DEFAULT_MAX_NODES)]
    max_nodes: usize,
    /// Seconds each target's search may take (`0`: no limit).
    #[arg(long, default_value_t = 10.0, value_name = "SECONDS")]
    timeout: f64,
    /// Label language (default: en).
    #[arg(long)]
    lang: Option<String>,
    /// Compare entities on lifted super-properties too.
    #[arg(long)]
    lifted: bool,
    /// Which expression: the cheapest (`optimal`), what people would say (`human`), what the
    /// speaker would say (`adapted`: by the habits of `--habits` and `--heard`). The cost
    /// shown is the hearer's either way.
    #[arg(long, value_enum, default_value_t = StyleArg::Optimal)]
    style: StyleArg,
    /// `--style adapted`: the speaker's habits (the text of `Habits::to_text`: a line
    /// `descriptions N`, then `key used seen` per tally).
    #[arg(long, value_name = "FILE")]
    habits: Option<std::path::PathBuf>,
    /// `--style adapted`: a description the speaker gave, `TARGET=WORDS` (`b1=the ball`),
    /// learned before answering (added to `--habits`), as a server's `Interpret/Learn`
    /// learns it.
    #[arg(long, value_name = "TARGET=WORDS")]
    heard: Vec<String>,
    /// One JSON object per target per line.
    #[arg(long)]
    json: bool,
}

/// The styles of `--style`.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum StyleArg {
    /// The cheapest expression for the hearer.
    Optimal,
    /// What people would say (kbreg's model of people).
    Human,
    /// What one speaker would say (`--habits`, `--heard`).
    Adapted,
}

fn split_pair<'a>(s: &'a str, what: &str) -> anyhow::Result<(&'a str, &'a str)> {
    s.split_once('=')
        .map(|(a, b)| (a.trim(), b.trim()))
        .ok_or_else(|| anyhow::anyhow!("{what} `{s}` must look like NAME=VALUE"))
}

impl RegArgs {
    fn style(&self) -> anyhow::Result<Style> {
        let learns = self.habits.is_some() || !self.heard.is_empty();
        Ok(match (self.style, learns) {
            (StyleArg::Optimal, false) => Style::Optimal,
            (StyleArg::Human, false) => Style::human(),
            (StyleArg::Adapted, true) => Style::Adapted,
            (StyleArg::Adapted, false) => {
                anyhow::bail!("--style adapted needs --habits FILE or --heard TARGET=WORDS")
            }
            (_, true) => anyhow::bail!("--habits and --heard go with --style adapted"),
        })
    }

    /// The speaker's habits: `--habits`, then what `--heard` teaches, written to the agent.
    fn learn(&self, agent: &kbreg_core::Agent, engine: &RegEngine) -> anyhow::Result<()> {
        if let Some(path) = &self.habits {
            let text = std::fs::read_to_string(path)
                .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
            let habits =
                Habits::from_text(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
            agent.set_habits(habits, &Default::default())?;
        }
        let kb = agent.snapshot();
        let interpreter = kbreg_core::understand::Interpreter::new();
        let mut said = Vec::new();
        for h in &self.heard {
            let (target, words) = split_pair(h, "--heard")?;
            said.push(
                interpreter
                    .heard(engine, &kb, target, words, None)
                    .map_err(|e| anyhow::anyhow!("--heard `{h}`: {e}"))?,
            );
        }
        agent.learn(&style::learned(engine, &kb, &said), &Default::default())?;
        Ok(())
    }

    fn request(&self, target: &str) -> anyhow::Result<RegRequest> {
        let mut req = RegRequest::new(target);
        for c in &self.context {
            req.context
                .push(Triple::parse(c).map_err(anyhow::Error::msg)?);
        }
        for s in &self.symbol {
            let (v, e) = split_pair(s, "symbol")?;
            req.symbols.insert(v.to_string(), e.to_string());
        }
        for c in &self.cost {
            let (p, x) = split_pair(c, "cost")?;
            let x: f64 = x
                .parse()
                .map_err(|_| anyhow::anyhow!("cost `{c}`: `{x}` is not a number"))?;
            req.costs.property_costs.insert(p.to_string(), x);
        }
        req.usable = self.usable.clone();
        req.costs.unusable = self.unusable.clone();
        req.costs.soft_extra = self.soft_extra;
        req.costs.typing = self.typing_cost;
        req.complete = self.complete;
        req.language = self.lang.clone();
        req.lifted = self.lifted;
        req.style = self.style()?;
        req.budget = Budget {
            max_nodes: (self.max_nodes > 0).then_some(self.max_nodes),
            deadline: (self.timeout > 0.0 && self.timeout.is_finite())
                .then(|| Instant::now() + Duration::from_secs_f64(self.timeout)),
            cancel: None,
        };
        Ok(req)
    }
}

/// The targets: `--target`, or every individual of `--all`'s class (`owl:Thing`: every
/// individual). A class without individuals is an error that says what it has instead.
fn targets(kb: &Snapshot, args: &RegArgs) -> anyhow::Result<Vec<String>> {
    if let Some(t) = &args.target {
        return Ok(vec![t.clone()]);
    }
    let class = args.all.as_deref().unwrap_or_default();
    let class_id = kb.find(class).filter(|c| kb.schema().is_class(*c));
    let individuals: Vec<kbreg_core::TermId> = match class_id {
        Some(c) => kb.instances(c).to_vec(),
        None if is_thing(class) => kb.individuals().collect(),
        None => anyhow::bail!("unknown class `{class}`"),
    };
    if individuals.is_empty() {
        let subclasses = class_id.map_or(0, |c| {
            kb.schema()
                .classes()
                .filter(|(d, _)| *d != c && kb.schema().is_sub_class(*d, c))
                .count()
        });
        let what = if subclasses > 0 {
            format!(
                " (it has {subclasses} subclasses, but REG refers to individuals, and none is a \
                 `{class}`: add some, or refer to one with --target)"
            )
        } else {
            String::new()
        };
        anyhow::bail!("no individual of `{class}` to refer to{what}");
    }
    let mut names: Vec<String> = individuals
        .iter()
        .map(|i| kb.name(*i).to_string())
        .collect();
    names.sort();
    Ok(names)
}

/// `owl:Thing`, however it is written: the class of every individual.
fn is_thing(class: &str) -> bool {
    matches!(
        class,
        "Thing" | "owl:Thing" | "http://www.w3.org/2002/07/owl#Thing"
    )
}

fn print_line(a: &RegAnswer, micros: f64) {
    let e = &a.expression;
    let triples: Vec<String> = e.triples.iter().map(|t| t.pattern.join(" ")).collect();
    if a.success {
        println!(
            "{}: \"{}\" cost {} [{}] ({} nodes, {micros:.1} µs)",
            a.target,
            e.text,
            e.cost,
            triples.join(", "),
            a.nodes
        );
    } else {
        println!(
            "{}: FAILED{} — distractors {:?}; best partial \"{}\" [{}] ({} nodes)",
            a.target,
            if a.budget_exhausted {
                " (budget exhausted)"
            } else {
                ""
            },
            e.distractors,
            e.text,
            triples.join(", "),
            a.nodes
        );
    }
}

fn json_line(a: &RegAnswer, micros: f64) -> serde_json::Value {
    let e = &a.expression;
    serde_json::json!({
        "target": a.target,
        "success": a.success,
        "cost": e.cost,
        "triples": e.triples.iter().map(|t| t.pattern.clone()).collect::<Vec<_>>(),
        "concrete": e.triples.iter().map(|t| t.concrete.clone()).collect::<Vec<_>>(),
        "entities": e.entities,
        "text": e.text,
        "nodes": a.nodes,
        "distractors": if a.success { Vec::new() } else { e.distractors.clone() },
        "partial": if a.success { serde_json::Value::Null } else {
            serde_json::json!({"triples": e.triples.iter().map(|t| t.pattern.clone()).collect::<Vec<_>>(), "cost": e.cost, "text": e.text})
        },
        "budget_exhausted": a.budget_exhausted,
        "named": a.named,
        "version": a.version,
        "micros": micros,
    })
}

/// Runs `kbreg reg`.
pub(super) fn run(args: RegArgs) -> anyhow::Result<ExitCode> {
    let (_world, agent) = args.load.world()?;
    let engine = RegEngine::new();
    if args.style()? == Style::Adapted {
        args.learn(&agent, &engine)?;
    }
    let kb: Arc<Snapshot> = agent.snapshot();
    let mut failures = 0;
    let language = args.lang.as_deref().unwrap_or(kb.language());
    if !kbreg_core::reg::writes_sentences_in(language) {
        eprintln!(
            "kbreg writes English sentences only: the expressions below are chosen among the \
             `{language}` labels, their texts left empty"
        );
    }
    for target in targets(&kb, &args)? {
        let req = args.request(&target)?;
        let start = Instant::now();
        let answer = engine.refer(&kb, &req)?;
        let micros = start.elapsed().as_secs_f64() * 1e6;
        failures += usize::from(!answer.success);
        if args.json {
            println!("{}", json_line(&answer, micros));
        } else {
            print_line(&answer, micros);
        }
    }
    Ok(if failures > 0 && args.target.is_some() {
        ExitCode::from(2)
    } else {
        ExitCode::SUCCESS
    })
}
