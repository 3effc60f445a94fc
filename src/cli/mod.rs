//! Command-line interface: argument parsing and the subcommands.

mod bench;
mod console;
mod convert;
mod dump;
mod interpret;
mod query;
mod reg;
mod report;
mod security;
mod seeds;
mod serve;

use clap::{Parser, Subcommand};
use kbreg_core::load::{Dialect, Sources};
use kbreg_core::reason::profile::Profile;
use std::path::PathBuf;
use std::process::ExitCode;

/// kbreg: per-agent knowledge bases, SPARQL and referring-expression generation for robots.
#[derive(Parser)]
#[command(name = "kbreg", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// An interactive (or scripted) console over agents' beliefs.
    Console(console::ConsoleArgs),
    /// SPARQL 1.1 query (or update) on an agent's beliefs, inferred facts included.
    Query(query::QueryArgs),
    /// Referring-expression generation for one target or every instance of a class.
    Reg(reg::RegArgs),
    /// Interpret a description in the speaker's beliefs; ask which one when it is ambiguous.
    Interpret(interpret::InterpretArgs),
    /// Write an agent's asserted statements (schema, types, relations, labels) as Turtle.
    Convert(convert::ConvertArgs),
    /// Write the GRE3D3 scene annotation as one Turtle ontology per scene.
    #[command(name = "convert-gre3d3")]
    ConvertGre3d3(convert::Gre3d3Args),
    /// Write the TUNA corpus' singular trials as one Turtle ontology per trial.
    #[command(name = "convert-tuna")]
    ConvertTuna(convert::TunaArgs),
    /// Write the Scalise, Li et al. (2018) tabletop configurations as Turtle ontologies.
    #[command(name = "convert-scalise")]
    ConvertScalise(convert::ScaliseArgs),
    /// What loading each file keeps and ignores, as one JSON line per file.
    #[command(name = "load-report")]
    LoadReport(report::LoadReportArgs),
    /// Benchmarks on the bundled corpora: REG times, nodes, the SPARQL baseline, plots.
    Bench(bench::BenchArgs),
    /// The gRPC service (kbreg.v1) with health and reflection, until Ctrl-C or SIGTERM.
    Serve(serve::ServeArgs),
    /// Write a durable store's agents as TriG or N-Quads (also beside a running server).
    Dump(dump::DumpArgs),
    /// Make a new durable store from a dump.
    Restore(dump::RestoreArgs),
    /// Set aside a durable store's damaged last record, or its lost last log segment.
    Repair(dump::RepairArgs),
}

/// Files and the agent they load into, shared by several subcommands.
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct LoadArgs {
    /// Ontology files or directories (Turtle, N-Triples, RDF/XML, Ontologenius RDF/XML).
    #[arg(long = "load", short = 'l', required = true, num_args = 1..)]
    pub files: Vec<PathBuf>,
    /// Name of the agent the files load into.
    #[arg(long, default_value = "robot")]
    pub agent: String,
    /// How names meet: `auto` (the files say: Ontologenius' own files, relative namespaces
    /// and names that are not IRIs show its dialect), `standard` (a term is its IRI) or
    /// `ontologenius` (every name meets by its local name, as Ontologenius does).
    #[arg(long, default_value = "auto")]
    pub dialect: Dialect,
    /// How the agent reasons: `core` (Ontologenius' core reasoners), `owl-rl` (W3C OWL 2
    /// RL on individuals) or `ontologenius` (as Ontologenius does, its optional reasoners
    /// included).
    #[arg(long, default_value = "core")]
    pub profile: Profile,
}

impl LoadArgs {
    /// The text that followed the files (`--load a.owl b.owl 'the red cube'`): `--load` takes
    /// several values, so a trailing text lands among them; it is the last value when that
    /// names no file (and another value is left for `--load`).
    pub(crate) fn trailing_text(&mut self) -> Option<String> {
        match self.files.last() {
            Some(last) if !last.exists() && self.files.len() > 1 => {
                self.files.pop().map(|p| p.to_string_lossy().into_owned())
            }
            _ => None,
        }
    }

    /// A world with one agent holding the files; what the load did is said on standard
    /// error (see [`create_agent_saying`]).
    pub(crate) fn world(
        &self,
    ) -> anyhow::Result<(kbreg_core::World, std::sync::Arc<kbreg_core::Agent>)> {
        let world = kbreg_core::World::new();
        let agent =
            create_agent_saying(&world, &self.agent, &self.files, self.dialect, self.profile)?;
        Ok((world, agent))
    }
}

/// Creates an agent from files, and says on standard error what the load did when there is
/// more to say than "read" (the dialect, imports, names met by local name, triples left out).
pub(crate) fn create_agent_saying(
    world: &kbreg_core::World,
    agent: &str,
    files: &[PathBuf],
    dialect: Dialect,
    profile: Profile,
) -> anyhow::Result<std::sync::Arc<kbreg_core::Agent>> {
    let sources = Sources::files(files).in_dialect(dialect);
    let (agent, report) = world.create_agent_loading_as(agent, profile, &sources)?;
    if let Some(summary) = load_summary(&report) {
        eprintln!("{summary}");
    }
    if let Some(summary) = reasoning_summary(&agent.snapshot()) {
        eprintln!("{summary}");
    }
    Ok(agent)
}

/// One line on what a profile beyond `core` reasons with, leaves out, and finds
/// inconsistent.
pub(crate) fn reasoning_summary(kb: &kbreg_core::Snapshot) -> Option<String> {
    let read = kb.schema().read_axioms()?;
    let list = |m: &std::collections::BTreeMap<String, usize>| {
        m.iter()
            .map(|(k, n)| format!("{n} {k}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let clashes = kbreg_core::reason::rl::clash::inconsistencies(kb, 1000);
    let mut line = format!("reasoning ({}): {}", kb.profile(), list(&read.used));
    if !read.left_out.is_empty() {
        line.push_str(&format!("; left out: {}", list(&read.left_out)));
    }
    if !clashes.is_empty() {
        line.push_str(&format!(
            "; {} inconsistencies, the first: {} ({})",
            clashes.len(),
            clashes[0].message,
            clashes[0].rule
        ));
    }
    Some(line)
}

/// One paragraph on what a load did beyond reading its files, if anything.
pub(crate) fn load_summary(report: &kbreg_core::LoadReport) -> Option<String> {
    let mut notes = Vec::new();
    if report.dialect == Dialect::Ontologenius {
        notes.push(format!(
            "read in Ontologenius' dialect, every name meeting by its local name ({})",
            report.dialect_reason
        ));
    }
    if !report.imports_followed.is_empty() {
        notes.push(format!(
            "{} owl:imports followed to local files",
            report.imports_followed.len()
        ));
    }
    if !report.imports_missing.is_empty() {
        notes.push(format!(
            "owl:imports with no local file (not loaded): {}",
            report.imports_missing.join(", ")
        ));
    }
    if !report.merged.is_empty() {
        let names: Vec<&str> = report.merged.keys().map(String::as_str).take(8).collect();
        notes.push(format!(
            "{} names met a term of another spelling by local name ({}{})",
            report.merged.len(),
            names.join(", "),
            if report.merged.len() > 8 { ", …" } else { "" }
        ));
    }
    notes.extend(report.warnings.iter().cloned());
    if !report.ignored.is_empty() {
        let left: usize = report.ignored.values().sum();
        notes.push(format!("{left} triples left out (a literal as subject)"));
    }
    if let Some(space) = &report.space {
        notes.push(space.to_string());
    }
    (!notes.is_empty()).then(|| {
        format!(
            "loaded {} files, {} triples kept; {}",
            report.files.len(),
            report.statements,
            notes.join("; ")
        )
    })
}

/// Parses arguments and runs the subcommand.
pub(crate) fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Console(args) => console::run(args),
        Command::Query(args) => query::run(args),
        Command::Reg(args) => reg::run(args),
        Command::Interpret(args) => interpret::run(args),
        Command::Convert(args) => convert::run(args),
        Command::ConvertGre3d3(args) => convert::run_gre3d3(args),
        Command::ConvertTuna(args) => convert::run_tuna(args),
        Command::ConvertScalise(args) => convert::run_scalise(args),
        Command::LoadReport(args) => report::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Serve(args) => serve::run(args),
        Command::Dump(args) => dump::run_dump(args),
        Command::Restore(args) => dump::run_restore(args),
        Command::Repair(args) => dump::run_repair(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
