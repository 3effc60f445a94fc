//! What the console talks to: an in-process world (`--load`), or a running `kbreg serve`.

use anyhow::Result;
use kbreg_core::kb::describe::{RelationLine, describe, why_relation, why_type};
use kbreg_core::kb::diff::{Fact, diff};
use kbreg_core::reg::{RegAnswer, RegEngine, RegRequest};
use kbreg_core::sparql::{self, ResultFormat};
use kbreg_core::understand::{
    Answer, Dialogue, InterpretRequest, Interpretation, Interpreter, Reply,
};
use kbreg_core::vocab::TermId;
use kbreg_core::{Change, Snapshot, World};
use std::fmt::Write as _;

/// The operations the console needs, whatever serves them.
pub(crate) trait Backend {
    /// Agent names.
    fn agents(&self) -> Result<Vec<String>>;
    /// Forks `source` into `name`.
    fn fork(&self, source: &str, name: &str) -> Result<()>;
    /// Applies a batch to an agent; returns the new version.
    fn apply(&self, agent: &str, changes: &[Change]) -> Result<u64>;
    /// A readable description of an entity (types, relations both ways, labels, why).
    fn describe(&self, agent: &str, entity: &str) -> Result<String>;
    /// A readable belief difference (`+` only in `a`, `-` only in `b`).
    fn diff(&self, a: &str, b: &str, entity: Option<&str>) -> Result<String>;
    /// A referring expression.
    fn reg(&self, agent: &str, req: &RegRequest) -> Result<RegAnswer>;
    /// A description interpreted in the agent's beliefs (the agent is the speaker).
    fn interpret(&self, agent: &str, hearer: Option<&str>, text: &str) -> Result<Interpretation>;
    /// A reply to a clarification question, with the dialogue it answers.
    fn reply(
        &self,
        agent: &str,
        hearer: Option<&str>,
        context: &Dialogue,
        answer: &Answer,
    ) -> Result<Interpretation>;
    /// Teaches the agent's habits a description it gave of `target` in words (what the
    /// adapted style speaks like); returns its version and the descriptions learned so far.
    fn learn(&self, agent: &str, target: &str, text: &str) -> Result<(u64, u64)>;
    /// A SPARQL query, written in a format.
    fn query(&self, agent: &str, text: &str, format: ResultFormat) -> Result<String>;
    /// A SPARQL update; returns the new version.
    fn update(&self, agent: &str, text: &str) -> Result<u64>;
    /// Local names known to an agent (for completion).
    fn names(&self, agent: &str) -> Vec<String>;
}

/// Files loaded in this process.
pub(crate) struct Embedded {
    world: World,
    engine: RegEngine,
    interpreter: Interpreter,
}

impl Embedded {
    /// A backend over a world.
    pub(crate) fn new(world: World) -> Embedded {
        Embedded {
            world,
            engine: RegEngine::new(),
            interpreter: Interpreter::new(),
        }
    }

    fn snapshot(&self, agent: &str) -> Result<std::sync::Arc<Snapshot>> {
        Ok(self.world.agent(agent)?.snapshot())
    }
}

fn fact_text(kb: &Snapshot, f: &Fact) -> (String, String, String) {
    let name = |id| kb.name(id).to_string();
    match *f {
        Fact::Relation(s, p, o) => (name(s), name(p), name(o)),
        Fact::Type(i, c) => (name(i), "isA".to_string(), name(c)),
    }
}

/// A belief difference as the console prints it: the facts only `a` holds (`+`), then those
/// only `b` holds (`-`), each sorted by subject, predicate and object (as the gRPC service
/// sorts them), and the count.
pub(super) fn diff_text(
    mut plus: Vec<(String, String, String)>,
    mut minus: Vec<(String, String, String)>,
    a: &str,
    b: &str,
) -> String {
    plus.sort();
    minus.sort();
    let mut out = String::new();
    for (sign, facts) in [('+', &plus), ('-', &minus)] {
        for (s, p, o) in facts {
            let _ = writeln!(out, "{sign} {s} {p} {o}");
        }
    }
    let _ = writeln!(
        out,
        "{} differences ({a} +, {b} -)",
        plus.len() + minus.len()
    );
    out
}

/// What the console prints of an entity, whichever mode it runs in: built from the library's
/// description (embedded) or from the `Describe` answer (client mode).
pub(super) struct Described {
    /// The entity, its agent and version.
    pub entity: String,
    pub agent: String,
    pub version: u64,
    /// (text, language tag).
    pub labels: Vec<(String, String)>,
    /// (class, why).
    pub types: Vec<(String, String)>,
    /// (property, object, why) of the facts whose subject it is.
    pub outgoing: Vec<(String, String, String)>,
    /// (property, subject, why) of the facts whose object it is.
    pub incoming: Vec<(String, String, String)>,
}

impl Described {
    /// The library's description of `name` in `kb`.
    pub(super) fn of(kb: &Snapshot, name: &str) -> Result<Described> {
        let id = kb.require(name)?;
        let d = describe(kb, id);
        let line = |r: &RelationLine, other: TermId| {
            (
                kb.name(r.p).to_string(),
                kb.name(other).to_string(),
                why_relation(kb, r),
            )
        };
        Ok(Described {
            entity: name.to_string(),
            agent: kb.agent().to_string(),
            version: kb.version(),
            labels: d
                .labels
                .iter()
                .map(|l| (l.text.to_string(), l.lang.to_string()))
                .collect(),
            types: d
                .types
                .iter()
                .map(|t| (kb.name(t.class).to_string(), why_type(kb, id, t)))
                .collect(),
            outgoing: d.outgoing.iter().map(|r| line(r, r.o)).collect(),
            incoming: d.incoming.iter().map(|r| line(r, r.s)).collect(),
        })
    }

    /// The text the console prints: each fact with how the agent comes to believe it.
    pub(super) fn text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{} (agent {}, version {})",
            self.entity, self.agent, self.version
        );
        for (text, lang) in &self.labels {
            let _ = writeln!(out, "  label {text:?}@{lang}");
        }
        for (class, why) in &self.types {
            let _ = writeln!(out, "  isA {class} ({why})");
        }
        for (dir, lines) in [("→", &self.outgoing), ("←", &self.incoming)] {
            for (p, other, why) in lines {
                let _ = writeln!(out, "  {dir} {p} {other} ({why})");
            }
        }
        out
    }
}

/// Describes an entity with, for each inferred fact, the rule and premises that give it.
pub(super) fn describe_text(kb: &Snapshot, name: &str) -> Result<String> {
    Ok(Described::of(kb, name)?.text())
}

impl Backend for Embedded {
    fn agents(&self) -> Result<Vec<String>> {
        Ok(self.world.agent_names())
    }

    fn fork(&self, source: &str, name: &str) -> Result<()> {
        self.world.fork(source, name)?;
        Ok(())
    }

    fn apply(&self, agent: &str, changes: &[Change]) -> Result<u64> {
        Ok(self.world.agent(agent)?.apply(changes)?)
    }

    fn describe(&self, agent: &str, entity: &str) -> Result<String> {
        describe_text(&*self.snapshot(agent)?, entity)
    }

    fn diff(&self, a: &str, b: &str, entity: Option<&str>) -> Result<String> {
        let (ka, kb) = (self.snapshot(a)?, self.snapshot(b)?);
        let id = entity
            .map(|e| ka.require(e).or_else(|_| kb.require(e)))
            .transpose()?;
        let (mut plus, mut minus) = (Vec::new(), Vec::new());
        for s in diff(&ka, &kb, id) {
            if s.only_in_first {
                plus.push(fact_text(&ka, &s.fact));
            } else {
                minus.push(fact_text(&kb, &s.fact));
            }
        }
        Ok(diff_text(plus, minus, a, b))
    }

    fn reg(&self, agent: &str, req: &RegRequest) -> Result<RegAnswer> {
        Ok(self.engine.refer(&self.snapshot(agent)?, req)?)
    }

    fn interpret(&self, agent: &str, hearer: Option<&str>, text: &str) -> Result<Interpretation> {
        let mut req = InterpretRequest::text(text);
        req.options.hearer = hearer.map(str::to_string);
        let kb = self.snapshot(agent)?;
        Ok(self.interpreter.interpret(&self.engine, &kb, &req)?)
    }

    fn reply(
        &self,
        agent: &str,
        hearer: Option<&str>,
        context: &Dialogue,
        answer: &Answer,
    ) -> Result<Interpretation> {
        let mut req = Reply::new(context.clone(), answer.clone());
        req.options.hearer = hearer.map(str::to_string);
        let kb = self.snapshot(agent)?;
        Ok(self.interpreter.reply(&self.engine, &kb, &req)?)
    }

    fn learn(&self, agent: &str, target: &str, text: &str) -> Result<(u64, u64)> {
        let kb = self.snapshot(agent)?;
        let said = self
            .interpreter
            .heard(&self.engine, &kb, target, text, None)?;
        let heard = kbreg_core::reg::style::learned(&self.engine, &kb, &[said]);
        let agent = self.world.agent(agent)?;
        let version = agent.learn(&heard, &Default::default())?;
        Ok((version, agent.snapshot().habits().descriptions))
    }

    fn query(&self, agent: &str, text: &str, format: ResultFormat) -> Result<String> {
        let outcome = sparql::query(&*self.snapshot(agent)?, text)?;
        let mut buf = Vec::new();
        if format == ResultFormat::Table {
            sparql::write_table(&outcome, &self.world.terms().prefixes(), &mut buf)?;
        } else {
            sparql::write_results(&outcome, format, &mut buf)?;
        }
        Ok(String::from_utf8_lossy(&buf).into_owned())
    }

    fn update(&self, agent: &str, text: &str) -> Result<u64> {
        Ok(sparql::update(&*self.world.agent(agent)?, text)?)
    }

    fn names(&self, agent: &str) -> Vec<String> {
        let Ok(kb) = self.snapshot(agent) else {
            return Vec::new();
        };
        let mut names: Vec<String> = kb
            .entities()
            .filter(|(id, _)| !kb.is_literal(*id))
            .map(|(id, _)| kb.name(id).to_string())
            .collect();
        names.extend(kb.schema().classes().map(|(id, _)| kb.name(id).to_string()));
        names.extend(
            kb.schema()
                .properties()
                .map(|(id, _)| kb.name(id).to_string()),
        );
        names.sort();
        names.dedup();
        names
    }
}
