//! Dumps and restores: a store's agents as TriG (or N-Quads), one named graph per agent
//! (`http://kbreg.org/agent/NAME`) holding its asserted statements (nothing inferred), under
//! a header of comments naming each agent's version and language:
//!
//! ```text
//! # kbreg dump of /var/lib/kbreg: 2 agents
//! # agent human_0 version 3 language en statements 412
//! # agent robot version 12 language en statements 415
//! ```
//!
//! A dump reads the files without opening the store for writing, so it can run beside the
//! server: it shows the state at one cut of the log (every write before it, none after).
//! Statements are written in the order of their text, so a dump depends on the names only,
//! never on how a process numbered them: equal stores give equal dumps. A restore reads the graphs through the ontology loader (the same mapping of RDF to
//! statements as any file) into a new store, each agent at its version.

use crate::{Store, StoreError, read_consistent};
use kbreg_core::World;
use kbreg_core::kb::Stmt;
use kbreg_core::kb::asserted::Asserted;
use kbreg_core::kb::schema::PropertyKind;
use kbreg_core::sparql::{AGENT_NS, agent_graph_iri, name_iri, to_rdf_literal};
use kbreg_core::vocab::{Interner, KB_NS, OWL, RDF, RDFS, TermData, TermId, XSD};
use oxrdf::{BlankNode, GraphName, Literal, NamedNode, NamedOrBlankNode, Quad, Term};
use oxttl::nquads::WriterNQuadsSerializer;
use oxttl::trig::WriterTriGSerializer;
use oxttl::{NQuadsSerializer, TriGParser, TriGSerializer};
use std::collections::BTreeMap;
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

/// The triples of one statement.
type Triples = Vec<(NamedOrBlankNode, NamedNode, Term)>;

fn vocab(ns: &str, name: &str) -> NamedNode {
    NamedNode::new_unchecked(format!("{ns}{name}"))
}

impl Rdf<'_> {
    fn term(&self, id: TermId) -> Term {
        match &self.terms.get(id) {
            TermData::Name(n) => NamedNode::new_unchecked(name_iri(n)).into(),
            TermData::Literal(l) => to_rdf_literal(l).into(),
        }
    }

    fn node(&self, id: TermId) -> Result<NamedNode, String> {
        match self.term(id) {
            Term::NamedNode(n) => Ok(n),
            other => Err(format!("the literal {other} stands where a name must")),
        }
    }

    /// The triples of one statement; a property chain's list is the `chain`-th of the dump.
    fn triples(&self, s: &Stmt, chain: usize) -> Result<Triples, String> {
        let a = |t: &str| vocab(OWL, t).into();
        let typ = || vocab(RDF, "type");
        let one = |this: &Self, x: TermId, p: NamedNode, o: Term| -> Result<_, String> {
            Ok(vec![(this.node(x)?.into(), p, o)])
        };
        match s {
            Stmt::Class(c) => one(self, *c, typ(), a("Class")),
            Stmt::Property(p, PropertyKind::Object) => one(self, *p, typ(), a("ObjectProperty")),
            Stmt::Property(p, PropertyKind::Data) => one(self, *p, typ(), a("DatatypeProperty")),
            Stmt::Individual(i) => one(self, *i, typ(), a("NamedIndividual")),
            Stmt::Symmetric(p) => one(self, *p, typ(), a("SymmetricProperty")),
            Stmt::Transitive(p) => one(self, *p, typ(), a("TransitiveProperty")),
            Stmt::SubClass(x, y) => one(self, *x, vocab(RDFS, "subClassOf"), self.node(*y)?.into()),
            Stmt::SubProperty(x, y) => one(
                self,
                *x,
                vocab(RDFS, "subPropertyOf"),
                self.node(*y)?.into(),
            ),
            Stmt::Inverse(x, y) => one(self, *x, vocab(OWL, "inverseOf"), self.node(*y)?.into()),
            Stmt::Type(i, c) => one(self, *i, typ(), self.node(*c)?.into()),
            Stmt::Label(t, l) => {
                let lit = if l.lang.is_empty() {
                    Literal::new_simple_literal(&*l.text)
                } else {
                    Literal::new_language_tagged_literal_unchecked(&*l.text, &*l.lang)
                };
                one(self, *t, vocab(RDFS, "label"), lit.into())
            }
            Stmt::Relation(x, p, o) => one(self, *x, self.node(*p)?, self.term(*o)),
            Stmt::Chain(p, links) => {
                let cell = |k: usize| BlankNode::new_unchecked(format!("chain{chain}_{k}"));
                let mut out = vec![(
                    self.node(*p)?.into(),
                    vocab(OWL, "propertyChainAxiom"),
                    Term::from(cell(0)),
                )];
                for (k, l) in links.iter().enumerate() {
                    out.push((cell(k).into(), vocab(RDF, "first"), self.node(*l)?.into()));
                    let rest: Term = if k + 1 == links.len() {
                        vocab(RDF, "nil").into()
                    } else {
                        cell(k + 1).into()
                    };
                    out.push((cell(k).into(), vocab(RDF, "rest"), rest));
                }
                Ok(out)
            }
        }
    }
}

/// Writes the store in `dir` (which a server may be running on) to `out`.
pub fn dump(dir: &Path, format: Format, out: impl Write) -> Result<DumpReport, StoreError> {
    let (r, terms) = read_consistent(dir)?;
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
    let io = |e: std::io::Error| StoreError(format!("cannot write the dump: {e}"));
    let mut out = out;
    writeln!(out, "# kbreg dump of {source}: {} agents", agents.len()).map_err(io)?;
    for a in agents {
        writeln!(
            out,
            "# agent {} version {} language {} statements {}",
            a.agent,
            a.version,
            a.language,
            a.stmts.len()
        )
        .map_err(io)?;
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
    let mut chains = 0;
    for a in agents {
        let graph = GraphName::NamedNode(NamedNode::new_unchecked(agent_graph_iri(&a.agent)));
        let failed = |e: String| StoreError(format!("agent `{}`: {e}", a.agent));
        // in the order of their text, whatever the ids
        let mut stmts = a
            .stmts
            .iter()
            .map(|s| {
                let triples = rdf.triples(s, 0)?;
                let key: Vec<String> = triples
                    .iter()
                    .map(|(s, p, o)| format!("{s} {p} {o}"))
                    .collect();
                Ok((key, s, triples))
            })
            .collect::<Result<Vec<_>, String>>()
            .map_err(failed)?;
        stmts.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        for (_, s, mut triples) in stmts {
            if matches!(s, Stmt::Chain(..)) {
                chains += 1;
                triples = rdf.triples(s, chains).map_err(failed)?;
            }
            for (subject, predicate, object) in triples {
                sink.quad(&Quad::new(subject, predicate, object, graph.clone()))
                    .map_err(io)?;
                quads += 1;
            }
        }
    }
    sink.finish().and_then(|mut w| w.flush()).map_err(io)?;
    Ok(DumpReport {
        agents: agents.len(),
        quads,
    })
}

/// What a restore read.
#[derive(Debug, Clone)]
pub struct RestoreReport {
    /// Agents restored, with their versions.
    pub agents: Vec<(String, u64)>,
    /// Statements restored, over all agents.
    pub statements: usize,
}

/// An agent's line of a dump's header: `# agent NAME version N language L …`.
fn header_line(line: &str) -> Option<(String, u64, String)> {
    let mut words = line.strip_prefix("# agent ")?.split_whitespace();
    let name = words.next()?.to_string();
    let mut version = None;
    let mut language = "en".to_string();
    while let Some(key) = words.next() {
        let value = words.next()?;
        match key {
            "version" => version = value.parse().ok(),
            "language" => language = value.to_string(),
            _ => {}
        }
    }
    Some((name, version?, language))
}

/// Restores a dump (`text`, read from `source`) into a new store in `dir`, each agent at
/// the version its header line names (version 1 for a graph the header does not name).
pub fn restore(dir: &Path, text: &str, source: &str) -> Result<RestoreReport, StoreError> {
    if crate::recover::is_store(dir).map_err(|e| crate::damaged_message(dir, e))? {
        return Err(StoreError(format!(
            "{} already holds a store: restore into a new or empty directory",
            dir.display()
        )));
    }
    let mut agents: BTreeMap<String, (u64, String, String)> = BTreeMap::new();
    for line in text.lines().take_while(|l| l.starts_with('#')) {
        if let Some((name, version, language)) = header_line(line) {
            agents.insert(name, (version, language, String::new()));
        }
    }
    for (i, quad) in TriGParser::new().for_slice(text).enumerate() {
        let quad = quad.map_err(|e| StoreError(format!("{source}: {e}")))?;
        let name = match &quad.graph_name {
            GraphName::NamedNode(g) => g.as_str().strip_prefix(AGENT_NS).map(str::to_string),
            _ => None,
        }
        .ok_or_else(|| {
            StoreError(format!(
                "{source}: statement {} is not in an agent's graph <{AGENT_NS}NAME>: {quad}",
                i + 1
            ))
        })?;
        let entry = agents
            .entry(name)
            .or_insert((1, "en".into(), String::new()));
        entry
            .2
            .push_str(&format!("{} .\n", oxrdf::Triple::from(quad)));
    }
    let (world, store, _) = Store::open(dir)?;
    let mut report = RestoreReport {
        agents: Vec::new(),
        statements: 0,
    };
    for (name, (version, language, ntriples)) in agents {
        let (edits, _) = kbreg_core::load::read_text(
            world.terms(),
            &ntriples,
            "nt",
            &format!("{source}, graph of agent `{name}`"),
        )
        .map_err(|e| StoreError(e.to_string()))?;
        let mut asserted = Asserted::empty(&name);
        asserted.version = version;
        asserted.language = language.into();
        asserted
            .stmts
            .extend(edits.into_iter().filter(|e| e.add).map(|e| e.stmt));
        report.statements += asserted.stmts.len();
        world
            .restore(&asserted)
            .map_err(|e| StoreError(format!("agent `{name}`: {e}")))?;
        report.agents.push((name, version));
    }
    store.checkpoint(&world)?;
    Ok(report)
}
