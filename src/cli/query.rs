//! `kbreg query`: SPARQL 1.1 on one agent's beliefs.

use super::LoadArgs;
use kbreg_core::sparql::{self, ResultFormat};
use std::process::ExitCode;
use std::time::Instant;

/// Arguments of `kbreg query`.
#[derive(clap::Args, Debug)]
pub(super) struct QueryArgs {
    #[command(flatten)]
    load: LoadArgs,
    /// Output format: table, json, xml, csv, tsv (ttl or nt for CONSTRUCT/DESCRIBE).
    #[arg(long, short = 'f', default_value = "table")]
    format: String,
    /// Run the text as a SPARQL Update, then print the new version.
    #[arg(long)]
    update: bool,
    /// The SPARQL query (known prefixes are predeclared: `:`, `rdf:`, `rdfs:`, `owl:`, `xsd:`).
    /// It may follow the `--load` files directly.
    sparql: Option<String>,
}

impl QueryArgs {
    /// The files and the query (which may follow the files: see [`LoadArgs::trailing_text`]).
    fn split(mut self) -> anyhow::Result<(LoadArgs, String)> {
        let query = self.sparql.take().or_else(|| self.load.trailing_text());
        let query = query.ok_or_else(|| anyhow::anyhow!("no SPARQL query given"))?;
        Ok((self.load, query))
    }
}

/// Runs `kbreg query`.
pub(super) fn run(args: QueryArgs) -> anyhow::Result<ExitCode> {
    let (update, format) = (args.update, args.format.clone());
    let (load, text) = args.split()?;
    let (world, agent) = load.world()?;
    if update {
        let version = sparql::update(&agent, &text)?;
        println!("agent `{}` now at version {version}", agent.name());
        return Ok(ExitCode::SUCCESS);
    }
    let format: ResultFormat = format
        .parse()
        .map_err(|e| anyhow::anyhow!("--format: {e}"))?;
    let start = Instant::now();
    let outcome = sparql::query(&agent.snapshot(), &text)?;
    let elapsed = start.elapsed();
    let mut out = std::io::stdout().lock();
    if format == ResultFormat::Table {
        sparql::write_table(&outcome, &world.terms().prefixes(), &mut out)?;
    } else {
        sparql::write_results(&outcome, format, &mut out)?;
    }
    if format == ResultFormat::Table {
        eprintln!("({:.2} ms)", elapsed.as_secs_f64() * 1e3);
    }
    Ok(ExitCode::SUCCESS)
}
