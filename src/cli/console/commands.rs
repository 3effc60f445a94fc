//! Console commands and SPARQL statements: parsing and running them on a backend.

use super::backend::Backend;
use anyhow::{Context, Result, anyhow, bail};
use kbreg_core::reg::{RegRequest, Style};
use kbreg_core::sparql::ResultFormat;
use kbreg_core::understand::{Answer, Dialogue, Outcome as Heard};
use kbreg_core::{Change, Triple};
use std::time::{Duration, Instant};

/// The console's command words, for help and completion.
pub(super) const COMMANDS: &[(&str, &str)] = &[
    ("help", "this list"),
    ("agents", "list the agents"),
    ("use", "use AGENT — switch the current agent"),
    (
        "fork",
        "fork NEW [FROM] — a new agent copying FROM (default: the current one)",
    ),
    ("add", "add S P O — assert a fact in the current agent"),
    ("remove", "remove S P O — retract an asserted fact"),
    (
        "hearer",
        "hearer NAME|none — whom the agent talks to: what \"you\" names in interpret",
    ),
    (
        "place",
        "place OBJECT X Y Z [QX QY QZ QW] — move an object that has a pose (metres)",
    ),
    (
        "describe",
        "describe ENTITY — types, relations both ways, labels, and why",
    ),
    (
        "diff",
        "diff A B [ENTITY] — facts A holds and B does not (+), and the reverse (-)",
    ),
    (
        "reg",
        "reg TARGET [context S P O[, S P O]…] [symbols ?1=ID[, ?2=ID]…] — a referring expression",
    ),
    (
        "style",
        "style optimal|human|adapted — how reg speaks: cheapest, as people, as this agent",
    ),
    (
        "learn",
        "learn TARGET TEXT — the current agent said TEXT of TARGET: its habits learn it",
    ),
    (
        "interpret",
        "interpret TEXT — what the current agent, as speaker, means by TEXT",
    ),
    (
        "reply",
        "reply TEXT|@ENTITY — answer the last interpretation's question (@ points)",
    ),
    (
        "format",
        "format table|json|csv|tsv|xml — how query results are shown",
    ),
    ("time", "time — how long the last command took"),
    ("quit", "quit (or exit)"),
];

/// The console's state.
pub(super) struct Console {
    backend: Box<dyn Backend>,
    /// The current agent.
    pub agent: String,
    format: ResultFormat,
    last: Duration,
    /// The dialogue of the last ambiguous interpretation, with its agent.
    dialogue: Option<(String, Dialogue)>,
    /// Whom the current agent talks to: what "you" names in `interpret` and `reply`.
    hearer: Option<String>,
    /// How `reg` chooses its expression.
    style: Style,
}

/// What a line asked for.
pub(super) enum Outcome {
    /// Print this.
    Print(String),
    /// Leave the console.
    Quit,
}

fn is_sparql(text: &str) -> bool {
    let mut words = text.split_whitespace();
    let first = words.next().unwrap_or("").to_ascii_uppercase();
    match first.as_str() {
        // `describe cup_1` is the console's command; `DESCRIBE ?x`, `DESCRIBE :cup_1`,
        // `DESCRIBE <…>` and `DESCRIBE *` are SPARQL
        "DESCRIBE" => words
            .next()
            .is_some_and(|w| w.starts_with(['?', '$', '<', '*']) || w.contains(':')),
        "SELECT" | "ASK" | "CONSTRUCT" | "PREFIX" | "BASE" | "INSERT" | "DELETE" | "WITH" => true,
        _ => false,
    }
}

fn is_update(text: &str) -> bool {
    let upper = text.to_ascii_uppercase();
    ["INSERT", "DELETE", "WITH"].iter().any(|k| {
        upper
            .split(|c: char| !c.is_ascii_alphabetic())
            .any(|w| w == *k)
    }) && !upper.trim_start().starts_with("SELECT")
}

/// True when `text` starts a SPARQL statement (which may span several lines).
pub(super) fn starts_sparql(text: &str) -> bool {
    is_sparql(text)
}

impl Console {
    /// A console on a backend, starting on `agent`.
    pub(super) fn new(backend: Box<dyn Backend>, agent: String) -> Console {
        Console {
            backend,
            agent,
            format: ResultFormat::Table,
            last: Duration::ZERO,
            dialogue: None,
            hearer: None,
            style: Style::Optimal,
        }
    }

    /// The backend.
    pub(super) fn backend(&self) -> &dyn Backend {
        &*self.backend
    }

    /// Runs one command or SPARQL statement.
    pub(super) fn run(&mut self, line: &str) -> Result<Outcome> {
        let line = line.trim().trim_end_matches(';').trim();
        if line.is_empty() {
            return Ok(Outcome::Print(String::new()));
        }
        let start = Instant::now();
        let result = self.dispatch(line);
        let elapsed = start.elapsed();
        if !line.eq_ignore_ascii_case("time") {
            self.last = elapsed;
        }
        result
    }

    fn dispatch(&mut self, line: &str) -> Result<Outcome> {
        if is_sparql(line) {
            return self.sparql(line).map(Outcome::Print);
        }
        let (word, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let rest = rest.trim();
        let print = |s: String| Ok(Outcome::Print(s));
        match word {
            "help" | "?" => print(help()),
            "quit" | "exit" => Ok(Outcome::Quit),
            "agents" => {
                let names = self.backend.agents()?;
                let marked: Vec<String> = names
                    .iter()
                    .map(|n| {
                        if *n == self.agent {
                            format!("* {n}")
                        } else {
                            format!("  {n}")
                        }
                    })
                    .collect();
                print(marked.join("\n"))
            }
            "use" => {
                let name = rest.to_string();
                if !self.backend.agents()?.contains(&name) {
                    bail!("unknown agent `{name}`");
                }
                self.agent = name;
                print(format!("now on agent `{}`", self.agent))
            }
            "fork" => {
                let mut parts = rest.split_whitespace();
                let new = parts.next().ok_or_else(|| anyhow!("fork NEW [FROM]"))?;
                let from = parts.next().unwrap_or(&self.agent).to_string();
                self.backend.fork(&from, new)?;
                print(format!("forked `{from}` into `{new}`"))
            }
            "add" | "remove" | "place" => {
                let change = match word {
                    "place" => place(rest)?,
                    "add" => Change::Add(Triple::parse(rest).map_err(anyhow::Error::msg)?),
                    _ => Change::Remove(Triple::parse(rest).map_err(anyhow::Error::msg)?),
                };
                let v = self.backend.apply(&self.agent, &[change])?;
                print(format!("`{}` now at version {v}", self.agent))
            }
            "hearer" => {
                self.hearer = (!rest.is_empty() && rest != "none").then(|| rest.to_string());
                print(match &self.hearer {
                    Some(h) => format!("\"you\" is now `{h}`"),
                    None => "no hearer: \"you\" names no one".to_string(),
                })
            }
            "describe" => self.backend.describe(&self.agent, rest).map(Outcome::Print),
            "diff" => {
                let parts: Vec<&str> = rest.split_whitespace().collect();
                let (a, b) = match parts.as_slice() {
                    [a, b, ..] => (*a, *b),
                    _ => bail!("diff A B [ENTITY]"),
                };
                self.backend
                    .diff(a, b, parts.get(2).copied())
                    .map(Outcome::Print)
            }
            "reg" => self.reg(rest).map(Outcome::Print),
            "style" => {
                self.style = match rest {
                    "optimal" => Style::Optimal,
                    "human" => Style::human(),
                    "adapted" => Style::Adapted,
                    _ => bail!("style optimal|human|adapted"),
                };
                print(format!("reg speaks in the {rest} style"))
            }
            "learn" => {
                let (target, text) = rest
                    .split_once(char::is_whitespace)
                    .ok_or_else(|| anyhow!("learn TARGET TEXT"))?;
                let (v, n) = self.backend.learn(&self.agent, target, text.trim())?;
                print(format!(
                    "`{}` now at version {v}: habits from {n} descriptions",
                    self.agent
                ))
            }
            "interpret" | "reply" => self.interpret(word, rest).map(Outcome::Print),
            "format" => {
                self.format = rest.parse().map_err(|e| anyhow!("format: {e}"))?;
                print(format!("results as {rest}"))
            }
            "time" => print(format!(
                "last command: {:.3} ms",
                self.last.as_secs_f64() * 1e3
            )),
            other => bail!("unknown command `{other}` (try `help`)"),
        }
    }

    fn sparql(&self, text: &str) -> Result<String> {
        if is_update(text) {
            let v = self.backend.update(&self.agent, text)?;
            return Ok(format!("`{}` now at version {v}", self.agent));
        }
        let format = if self.format == ResultFormat::Table {
            ResultFormat::Table
        } else {
            self.format
        };
        self.backend.query(&self.agent, text, format)
    }

    fn reg(&self, rest: &str) -> Result<String> {
        let (head, symbols) = match rest.split_once(" symbols ") {
            Some((h, s)) => (h, Some(s)),
            None => (rest, None),
        };
        let (target, context) = match head.split_once(" context ") {
            Some((t, c)) => (t.trim(), Some(c)),
            None => (head.trim(), None),
        };
        if target.is_empty() {
            bail!("reg TARGET [context S P O, …] [symbols ?1=ID, …]");
        }
        let mut req = RegRequest::new(target);
        req.style = self.style.clone();
        for t in context.into_iter().flat_map(|c| c.split(',')) {
            req.context
                .push(Triple::parse(t).map_err(anyhow::Error::msg)?);
        }
        for s in symbols.into_iter().flat_map(|s| s.split(',')) {
            let (v, e) = s
                .split_once('=')
                .with_context(|| format!("symbol `{}` must look like ?1=ID", s.trim()))?;
            req.symbols
                .insert(v.trim().to_string(), e.trim().to_string());
        }
        let start = Instant::now();
        let a = self.backend.reg(&self.agent, &req)?;
        let micros = start.elapsed().as_secs_f64() * 1e6;
        let e = &a.expression;
        let mut out = String::new();
        if a.success {
            out.push_str(&format!(
                "\"{}\"  cost {}  ({} nodes, {micros:.0} µs)\n",
                e.text, e.cost, a.nodes
            ));
        } else {
            out.push_str(&format!(
                "no expression singles out `{}`: distractors {}{}\nbest partial: \"{}\" cost {}\n",
                a.target,
                e.distractors.join(", "),
                if a.budget_exhausted {
                    " (budget exhausted)"
                } else {
                    ""
                },
                e.text,
                e.cost
            ));
        }
        for t in &e.triples {
            out.push_str(&format!(
                "  {}    [{}]\n",
                t.pattern.join(" "),
                t.concrete.join(" ")
            ));
        }
        Ok(out.trim_end().to_string())
    }
}

impl Console {
    /// `interpret TEXT` starts a dialogue on the current agent; `reply TEXT|@ENTITY`
    /// answers its last question.
    fn interpret(&mut self, word: &str, rest: &str) -> Result<String> {
        if rest.is_empty() {
            bail!("{word} TEXT");
        }
        let heard = if word == "interpret" {
            self.backend
                .interpret(&self.agent, self.hearer.as_deref(), rest)?
        } else {
            let (agent, context) = self
                .dialogue
                .as_ref()
                .context("no question to reply to (`interpret` first)")?;
            let answer = match rest.strip_prefix('@') {
                Some(e) => Answer::Entity(e.trim().to_string()),
                None => Answer::Text(rest.to_string()),
            };
            self.backend
                .reply(agent, self.hearer.as_deref(), context, &answer)?
        };
        self.dialogue = match heard.outcome {
            Heard::Resolved => None,
            Heard::Nothing if word == "interpret" => None,
            // ambiguous, or a reply that matched none: the dialogue goes on
            _ => Some((self.agent.clone(), heard.context.clone())),
        };
        Ok(heard.report().trim_end().to_string())
    }
}

fn help() -> String {
    let mut out = String::from(
        "SPARQL queries and updates run on the current agent; they may span lines and end at `;` \
         or an empty line. Prefixes `:` `rdf:` `rdfs:` `owl:` `xsd:` are predeclared.\n",
    );
    for (c, what) in COMMANDS {
        out.push_str(&format!("  {c:<9} {what}\n"));
    }
    out.trim_end().to_string()
}

/// `OBJECT X Y Z [QX QY QZ QW]` as a [`Change::Place`].
fn place(rest: &str) -> anyhow::Result<Change> {
    let usage = "place OBJECT X Y Z [QX QY QZ QW]";
    let mut words = rest.split_whitespace();
    let subject = words.next().ok_or_else(|| anyhow!(usage))?.to_string();
    let numbers = words
        .map(|w| {
            w.parse::<f64>()
                .map_err(|_| anyhow!("`{w}` is not a number ({usage})"))
        })
        .collect::<anyhow::Result<Vec<f64>>>()?;
    let (translation, rotation) = match numbers.as_slice() {
        [x, y, z] => ([*x, *y, *z], None),
        [x, y, z, qx, qy, qz, qw] => ([*x, *y, *z], Some([*qx, *qy, *qz, *qw])),
        _ => bail!("three or seven numbers: {usage}"),
    };
    Ok(Change::Place {
        subject,
        pose: kbreg_core::PoseChange {
            translation,
            rotation,
        },
    })
}
