//! `kbreg dump`, `kbreg restore` and `kbreg repair`: a durable store as TriG or N-Quads (one
//! named graph per agent, asserted statements only, a header naming versions), back into a
//! new store (checked against the header), and a store damaged at the end of its history
//! made to open again, saying what is lost. A dump may run beside the server that writes the
//! store: it shows one cut of its log.

use anyhow::Context;
use kbreg_store::Store;
use kbreg_store::dump::{self, Format};
use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `kbreg dump`.
#[derive(clap::Args, Debug)]
pub(super) struct DumpArgs {
    /// The store's directory (the default is `kbreg serve`'s).
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// `trig` (with prefixes) or `nquads`.
    #[arg(long, default_value = "trig", value_parser = ["trig", "nquads"])]
    format: String,
    /// Write here instead of standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// Arguments of `kbreg restore`.
#[derive(clap::Args, Debug)]
pub(super) struct RestoreArgs {
    /// The new store's directory (must not hold a store).
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// The dump (TriG or N-Quads, as `kbreg dump` writes it); `-` for standard input.
    file: PathBuf,
}

/// Arguments of `kbreg repair`.
#[derive(clap::Args, Debug)]
pub(super) struct RepairArgs {
    /// The store's directory (the default is `kbreg serve`'s); no server may be running on
    /// it.
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
}

fn data_dir(data: &Option<PathBuf>) -> PathBuf {
    data.clone().unwrap_or_else(super::serve::default_data_dir)
}

/// Runs `kbreg dump`.
pub(super) fn run_dump(args: DumpArgs) -> anyhow::Result<ExitCode> {
    let dir = data_dir(&args.data);
    if !dir.is_dir() {
        anyhow::bail!("{} holds no store", dir.display());
    }
    let format = if args.format == "nquads" {
        Format::NQuads
    } else {
        Format::TriG
    };
    let report = match &args.out {
        Some(path) => {
            let file = std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?;
            let mut out = std::io::BufWriter::new(file);
            let r = dump::dump(&dir, format, &mut out)?;
            out.flush()?;
            r
        }
        None => dump::dump(
            &dir,
            format,
            std::io::BufWriter::new(std::io::stdout().lock()),
        )?,
    };
    eprintln!(
        "dumped {} agents ({} triples) from {}",
        report.agents,
        report.quads,
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Runs `kbreg restore`.
pub(super) fn run_restore(args: RestoreArgs) -> anyhow::Result<ExitCode> {
    let dir = data_dir(&args.data);
    let (text, source) = if args.file.as_os_str() == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .context("cannot read standard input")?;
        (text, "standard input".to_string())
    } else {
        let text = std::fs::read_to_string(&args.file)
            .with_context(|| format!("cannot read {}", args.file.display()))?;
        (text, args.file.display().to_string())
    };
    let report = dump::restore(&dir, &text, &source)?;
    for (name, version) in &report.agents {
        eprintln!("restored agent {name} at version {version}");
    }
    eprintln!(
        "{} agents, {} statements, in {}",
        report.agents.len(),
        report.statements,
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// Runs `kbreg repair`: what the store lost, where its bytes were kept, how far versions
/// moved.
pub(super) fn run_repair(args: RepairArgs) -> anyhow::Result<ExitCode> {
    let dir = data_dir(&args.data);
    let report = Store::repair(&dir)?;
    eprintln!("set aside: {}", report.lost);
    if let Some(kept) = &report.kept {
        eprintln!("the damaged segment's bytes are kept in {}", kept.display());
    }
    eprintln!(
        "every agent's version moved up by {} (no version is given twice):",
        report.versions_moved
    );
    for (name, version) in &report.agents {
        eprintln!("  agent {name} at version {version}");
    }
    eprintln!(
        "{} holds the store now; `kbreg serve --data {}` opens it",
        report.checkpoint.display(),
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}
