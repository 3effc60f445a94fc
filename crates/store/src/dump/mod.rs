//! Dumps and restores: a store's agents as TriG (or N-Quads), one named graph per agent
//! (`http://kbreg.org/agent/NAME`) holding its asserted statements (nothing inferred), under
//! a header of comments naming each agent's version and language:
//!
//! ```text
//! # kbreg dump of /var/lib/kbreg: 2 agents
//! # agent human_0 version 3 language en statements 412
//! # agent robot version 12 language en statements 415
//! # habits human_0 descriptions 2
//! # habits human_0 target/colour/useful 1 2
//! ```
//!
//! (the `# habits` lines: what an agent was heard to say, for REG's adapted style, as
//! `kbreg_core::kb::habits::Habits::to_text` writes it)
//!
//! A dump reads the files without opening the store for writing, so it can run beside the
//! server: it shows the state at one cut of the log (every write before it, none after).
//! The triples are those the agent was given (`kbreg_core::kb::Stmt`'s asserted statements,
//! written as they were asserted), in the order of their text, so a dump depends on the
//! terms only, never on how a process numbered them: equal stores give equal dumps.
//!
//! A restore ([`restore`]) checks the dump against its header (every agent listed once,
//! with a version; every graph an agent listed; each agent's statements as many as listed),
//! builds the new store in a temporary directory beside the target and renames it into
//! place: a dump that does not match leaves nothing behind.

mod restore;

pub use restore::{RestoreError, RestoreReport, restore};

use crate::storage::Disk;
use crate::{StoreError, read_consistent};
use kbreg_core::World;
use kbreg_core::kb::Stmt;
use kbreg_core::kb::asserted::Asserted;
use kbreg_core::reason::profile::Profile;
use kbreg_core::sparql::{agent_graph_iri, term_of};
use kbreg_core::vocab::{Interner, KB_NS, OWL, RDF, RDFS, TermId, XSD};
use oxrdf::{GraphName, Literal, NamedNode, NamedOrBlankNode, Quad, Term};
use oxttl::nquads::WriterNQuadsSerializer;
use oxttl::trig::WriterTriGSerializer;
use oxttl::{NQuadsSerializer, TriGSerializer};
use std::io::Write;
use std::path::Path;

/// The syntax of a dump.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// TriG, with the kbreg prefixes.
    TriG,
    /// N-Quads, one statement a line.
    NQuads,
}

/// What a dump wrote.
#[derive(Debug, Clone)]
pub struct DumpReport {
    /// Agents dumped.
    pub agents: usize,
    /// Quads written.
    pub quads: usize,
}

enum Sink<W: Write> {
    TriG(Box<WriterTriGSerializer<W>>),
    NQuads(WriterNQuadsSerializer<W>),
}

impl<W: Write> Sink<W> {
    fn quad(&mut self, q: &Quad) -> std::io::Result<()> {
        match self {
            Sink::TriG(s) => s.serialize_quad(q),
            Sink::NQuads(s) => s.serialize_quad(q),
        }
    }

    fn finish(self) -> std::io::Result<W> {
        match self {
            Sink::TriG(s) => s.finish(),
            Sink::NQuads(s) => Ok(s.finish()),
        }
    }
}

/// The RDF form of the store's terms and statements.
struct Rdf<'a> {
    terms: &'a Interner,
}

/// The triple of one statement.
type Triple = (NamedOrBlankNode, NamedNode, Term);

fn vocab(ns: &str, name: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{ns}{name}"))
}

impl Rdf<'_> {
    fn term(&self, id: TermId) -> Term {
        term_of(&self.terms.get(id))
    }

    fn subject(&self, id: TermId) -> Result<NamedOrBlankNode, String> {
        match self.term(id) {
            Term::NamedNode(n) => Ok(n.into()),
            Term::BlankNode(b) => Ok(b.into()),
            other => Err(format!("the literal {other} stands where a subject must")),
        }
    }

    fn iri(&self, id: TermId) -> Result<NamedNode, String> {
        match self.term(id) {
            Term::NamedNode(n) => Ok(n),
            other => Err(format!("{other} stands where an IRI must")),
        }
    }

    /// The triple of one statement, as asserted; `None` for the declarations the loader
    /// derives (a class, a property, an individual, a property's characteristics, a chain):
    /// the triples that asserted them are kept as they were written (`Stmt::Plain`), and one
    /// the loader declared on first use is declared again when the dump is read.
    fn triple(&self, s: &Stmt) -> Result<Option<Triple>, String> {
        let t = |x: TermId, p: NamedNode, o: Term| -> Result<_, String> {
            Ok(Some((self.subject(x)?, p, o)))
        };
        match s {
            Stmt::Class(_)
            | Stmt::Property(..)
            | Stmt::Individual(_)
            | Stmt::Symmetric(_)
            | Stmt::Transitive(_)
            | Stmt::Chain(..) => Ok(None),
            Stmt::SubClass(x, y) => t(*x, vocab(RDFS, "subClassOf"), self.term(*y)),
            Stmt::SubProperty(x, y) => t(*x, vocab(RDFS, "subPropertyOf"), self.term(*y)),
            Stmt::Inverse(x, y) => t(*x, vocab(OWL, "inverseOf"), self.term(*y)),
            Stmt::Type(i, c) => t(*i, vocab(RDF, "type"), self.term(*c)),
            Stmt::Label(x, l) => {
                let lit = if l.lang.is_empty() {
                    Literal::new_simple_literal(&*l.text)
                } else {
                    Literal::new_language_tagged_literal_unchecked(&*l.text, &*l.lang)
                };
                t(*x, vocab(RDFS, "label"), lit.into())
            }
            Stmt::Relation(x, p, o) | Stmt::Plain(x, p, o) => t(*x, self.iri(*p)?, self.term(*o)),
        }
    }
}

/// Writes the store in `dir` (which a server may be running on) to `out`.
pub fn dump(dir: &Path, format: Format, out: impl Write) -> Result<DumpReport, StoreError> {
    let (r, terms) = read_consistent(&Disk::new(dir))?;
    let agents: Vec<&Asserted> = r.agents.values().collect();
    write(&dir.display().to_string(), &agents, &terms, format, out)
}

/// Writes the agents of a world, as they are now, to `out` (a dump of a running world; the
/// agents are taken one after the other, not at one cut).
pub fn world(world: &World, format: Format, out: impl Write) -> Result<DumpReport, StoreError> {
    let agents: Vec<Asserted> = world
        .agent_names()
        .iter()
        .filter_map(|n| world.agent(n).ok())
        .map(|a| Asserted::of(&a.snapshot()))
        .collect();
    let agents: Vec<&Asserted> = agents.iter().collect();
    write("a running world", &agents, world.terms(), format, out)
}

/// Writes a dump of `agents`, whose terms are in `terms`, under a header naming `source`.
fn write(
    source: &str,
    agents: &[&Asserted],
    terms: &Interner,
    format: Format,
    out: impl Write,
) -> Result<DumpReport, StoreError> {
    let io = StoreError::DumpWrite;
    let mut out = out;
    // one line, whatever the directory's name holds
    let source = source.replace(char::is_control, "?");
    writeln!(out, "# kbreg dump of {source}: {} agents", agents.len()).map_err(io)?;
    for a in agents {
        let profile = match a.profile {
            Profile::Core => String::new(),
            p => format!(" profile {p}"),
        };
        writeln!(
            out,
            "# agent {} version {} language {}{profile} statements {}",
            a.agent,
            a.version,
            restore::header_word(&a.language),
            a.stmts.len()
        )
        .map_err(io)?;
    }
    // the habits, in their own text form, a line each, after every agent is listed
    for a in agents.iter().filter(|a| !a.habits.is_empty()) {
        for line in a.habits.to_text().lines() {
            writeln!(out, "# habits {} {line}", a.agent).map_err(io)?;
        }
    }
    let mut sink = match format {
        Format::TriG => {
            let mut s = TriGSerializer::new();
            for (p, ns) in [
                ("", KB_NS),
                ("rdf", RDF),
                ("rdfs", RDFS),
                ("owl", OWL),
                ("xsd", XSD),
            ] {
                s = s.with_prefix(p, ns).expect("the kbreg namespaces are IRIs");
            }
            Sink::TriG(Box::new(s.for_writer(out)))
        }
        Format::NQuads => Sink::NQuads(NQuadsSerializer::new().for_writer(out)),
    };
    let rdf = Rdf { terms };
    let mut quads = 0;
    for a in agents {
        let graph = GraphName::NamedNode(NamedNode::new_unchecked(agent_graph_iri(&a.agent)));
        let failed = |why: String| StoreError::NoRdf {
            agent: a.agent.clone(),
            why,
        };
        // in the order of their text, whatever the ids
        let mut triples = Vec::with_capacity(a.stmts.len());
        for s in &a.stmts {
            if let Some((subject, predicate, object)) = rdf.triple(s).map_err(failed)? {
                let key = format!("{subject} {predicate} {object}");
                triples.push((key, subject, predicate, object));
            }
        }
        triples.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        triples.dedup_by(|a, b| a.0 == b.0);
        for (_, subject, predicate, object) in triples {
            sink.quad(&Quad::new(subject, predicate, object, graph.clone()))
                .map_err(io)?;
            quads += 1;
        }
    }
    sink.finish().and_then(|mut w| w.flush()).map_err(io)?;
    Ok(DumpReport {
        agents: agents.len(),
        quads,
    })
}
