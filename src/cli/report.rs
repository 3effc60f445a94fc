//! `kbreg load-report`: what loading each file gives, as one JSON object per file.

use kbreg_core::kb::asserted::Asserted;
use kbreg_core::load::{Dialect, Sources};
use kbreg_core::reason::profile::Profile;
use kbreg_core::reason::rl::clash::inconsistencies;
use kbreg_core::sparql::{self, QueryOutcome};
use kbreg_core::{LoadReport, World};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `kbreg load-report`.
#[derive(clap::Args, Debug)]
pub(super) struct LoadReportArgs {
    /// Ontology files (or directories), each loaded alone into a fresh agent.
    #[arg(required = true, num_args = 1..)]
    files: Vec<PathBuf>,
    /// How names meet: `auto` (the files say), `standard` (a term is its IRI) or
    /// `ontologenius` (every name meets by its local name, as Ontologenius does).
    #[arg(long, default_value = "auto")]
    dialect: Dialect,
    /// How each agent reasons: `core`, `owl-rl` or `ontologenius` (beyond `core`, each line
    /// says what the rules read, left out and found inconsistent).
    #[arg(long, default_value = "core")]
    profile: Profile,
}

/// Triples a snapshot exposes to SPARQL (asserted, inferred and the schema's own).
fn visible(agent: &kbreg_core::Agent) -> anyhow::Result<u64> {
    let outcome = sparql::query(
        &agent.snapshot(),
        "SELECT (COUNT(*) AS ?n) WHERE { ?s ?p ?o }",
    )?;
    let QueryOutcome::Solutions { rows, .. } = outcome else {
        anyhow::bail!("COUNT gave no solutions");
    };
    let n = rows
        .first()
        .and_then(|r| r.first().cloned().flatten())
        .ok_or_else(|| anyhow::anyhow!("COUNT gave no value"))?;
    match n {
        oxrdf::Term::Literal(l) => Ok(l.value().parse()?),
        other => anyhow::bail!("COUNT gave {other}"),
    }
}

/// What a profile beyond `core` read of the schema, left out, and found inconsistent.
fn reasoning_json(kb: &kbreg_core::Snapshot) -> Value {
    let Some(read) = kb.schema().read_axioms() else {
        return json!({ "profile": kb.profile().name() });
    };
    let clashes = inconsistencies(kb, 100);
    json!({
        "profile": kb.profile().name(),
        "used": read.used,
        "left_out": read.left_out,
        "inconsistencies": clashes
            .iter()
            .map(|c| json!({ "rule": c.rule, "message": c.message }))
            .collect::<Vec<_>>(),
    })
}

fn report_json(file: &Path, report: &LoadReport, distinct: usize, visible: u64) -> Value {
    json!({
        "file": file.display().to_string(),
        "files": report.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "dialect": report.dialect.as_str(),
        "dialect_reason": report.dialect_reason,
        "statements": report.statements,
        "distinct": distinct,
        "ignored": report.ignored,
        "merged": report.merged,
        "merged_iris": report.merged_iris,
        "warnings": report.warnings,
        "imports_followed": report
            .imports_followed
            .iter()
            .map(|(iri, file)| json!({ "iri": iri, "file": file.display().to_string() }))
            .collect::<Vec<_>>(),
        "imports_missing": report.imports_missing,
        "visible": visible,
        "space": report.space,
    })
}

/// The report of one file, or the error that stopped its load.
fn one(file: &Path, dialect: Dialect, profile: Profile) -> Result<Value, String> {
    let world = World::new();
    let files = [file.to_path_buf()];
    let (agent, report) = world
        .create_agent_loading_as(
            "report",
            profile,
            &Sources::files(&files).in_dialect(dialect),
        )
        .map_err(|e| e.to_string())?;
    let distinct = Asserted::of(&agent.snapshot())
        .triples(world.terms())?
        .len();
    let visible = visible(&agent).map_err(|e| format!("{e:#}"))?;
    let mut line = report_json(file, &report, distinct, visible);
    if profile != Profile::Core {
        line["reasoning"] = reasoning_json(&agent.snapshot());
    }
    Ok(line)
}

/// Runs `kbreg load-report`: one line per file on standard output, `{"file", "files",
/// "dialect", "dialect_reason", "statements", "distinct", "ignored", "merged", "merged_iris",
/// "warnings", "imports_followed", "imports_missing", "visible", "space"}` (the files read, its
/// imports included; how names met and why; statements kept, the distinct triples the agent
/// then holds, those left out by predicate; names met by local name, the IRIs met onto
/// another; what was read otherwise than written; `owl:imports` followed (`{"iri", "file"}`)
/// and not found; the triples SPARQL then sees, inferred ones included; the geometry read and
/// the spatial facts derived, or null; with `--profile` beyond `core`, `"reasoning"`: the
/// profile, the axioms its rules use and leave out, the inconsistencies), or `{"file",
/// "error"}` for a file that did not load; the exit status is 1 when any did not.
pub(super) fn run(args: LoadReportArgs) -> anyhow::Result<ExitCode> {
    let mut failed = false;
    for file in &args.files {
        let line = match one(file, args.dialect, args.profile) {
            Ok(v) => v,
            Err(error) => {
                failed = true;
                json!({ "file": file.display().to_string(), "error": error })
            }
        };
        println!("{line}");
    }
    Ok(if failed {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}
