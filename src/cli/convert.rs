//! `kbreg convert` (any loadable files → Turtle) and `kbreg convert-gre3d3` (the GRE3D3 scene
//! annotation → one ontology per scene).

use super::LoadArgs;
use kbreg_core::corpus::{export, gre3d3, scalise, tuna};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `kbreg convert`.
#[derive(clap::Args, Debug)]
pub(super) struct ConvertArgs {
    #[command(flatten)]
    load: LoadArgs,
    /// Common-ground files loaded first: the output then holds only what `--load` adds to
    /// them (load the base's own conversion before it).
    #[arg(long, num_args = 1..)]
    base: Vec<PathBuf>,
    /// The Turtle file to write (`-` for standard output).
    #[arg(long, short = 'o')]
    out: PathBuf,
}

/// The command line as typed, for the header of generated files.
fn command_line() -> String {
    let mut args: Vec<String> = std::env::args().collect();
    if let Some(first) = args.first_mut() {
        *first = "kbreg".into();
    }
    args.join(" ")
}

/// Runs `kbreg convert`.
pub(super) fn run(args: ConvertArgs) -> anyhow::Result<ExitCode> {
    let world = kbreg_core::World::new();
    let full = world.create_agent_from(&args.load.agent, &args.base, &args.load.files)?;
    let base = if args.base.is_empty() {
        None
    } else {
        Some(world.create_agent_from("base", &[], &args.base)?)
    };
    let kb = full.snapshot();
    let base_kb = base.as_ref().map(|b| b.snapshot());
    let mut doc = export::export_beyond(&kb, base_kb.as_deref());
    let files: Vec<String> = args
        .load
        .files
        .iter()
        .map(|f| f.display().to_string())
        .collect();
    doc.header = vec![format!(
        "Converted by kbreg {} from:",
        env!("CARGO_PKG_VERSION")
    )];
    doc.header.extend(files.iter().map(|f| format!("  {f}")));
    if !args.base.is_empty() {
        doc.header.push("beyond the common ground of:".into());
        doc.header
            .extend(args.base.iter().map(|f| format!("  {}", f.display())));
    }
    doc.header.push(format!("Command: {}", command_line()));
    doc.header.push(
        "Asserted statements only (reasoning is redone on load); names follow kbreg's policy."
            .into(),
    );
    let text = doc.to_turtle();
    if args.out.as_os_str() == "-" {
        print!("{text}");
    } else {
        std::fs::write(&args.out, &text)
            .map_err(|e| anyhow::anyhow!("{}: {e}", args.out.display()))?;
        eprintln!(
            "wrote {} ({} statements; the knowledge base has {} asserted and {} visible relation facts)",
            args.out.display(),
            doc.len(),
            kb.asserted_count(),
            kb.visible_count()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// Arguments of `kbreg convert-gre3d3`.
#[derive(clap::Args, Debug)]
pub(super) struct Gre3d3Args {
    /// The scene annotation (`gre3d3_scenes.json`).
    #[arg(long)]
    scenes: PathBuf,
    /// The directory to write `scene_NN.ttl` and `targets.json` into.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

/// Runs `kbreg convert-gre3d3`.
pub(super) fn run_gre3d3(args: Gre3d3Args) -> anyhow::Result<ExitCode> {
    let scenes = gre3d3::read_scenes(&args.scenes).map_err(anyhow::Error::msg)?;
    let source = args.scenes.display().to_string();
    let written = gre3d3::write_scenes(&scenes, &source, &args.out).map_err(anyhow::Error::msg)?;
    // Check that every file loads and its target is known.
    for s in &scenes {
        let w = kbreg_core::World::new();
        let a = w.create_agent_from(
            "check",
            &[],
            &[args.out.join(gre3d3::scene_file_name(s.scene))],
        )?;
        a.snapshot().require(&s.target)?;
    }
    eprintln!(
        "wrote {} files into {} ({} scenes)",
        written.len(),
        args.out.display(),
        scenes.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// Arguments of `kbreg convert-tuna`.
#[derive(clap::Args, Debug)]
pub(super) struct TunaArgs {
    /// The singular trials (`tuna_singular.jsonl`).
    #[arg(long)]
    trials: PathBuf,
    /// The directory to write `vocabulary.ttl`, `furniture/`, `people/` and `trials.json` into.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

/// Runs `kbreg convert-tuna`: writes the files, then loads each trial with the vocabulary
/// and checks its target is there.
pub(super) fn run_tuna(args: TunaArgs) -> anyhow::Result<ExitCode> {
    let trials = tuna::read_trials(&args.trials).map_err(anyhow::Error::msg)?;
    let source = args.trials.display().to_string();
    let written = tuna::write_trials(&trials, &source, &args.out).map_err(anyhow::Error::msg)?;
    let vocabulary = args.out.join("vocabulary.ttl");
    for entry in tuna::read_entries(&args.out.join("trials.json")).map_err(anyhow::Error::msg)? {
        let w = kbreg_core::World::new();
        let a = w.create_agent_from(
            tuna::VIEWER,
            &[],
            &[vocabulary.clone(), args.out.join(&entry.file)],
        )?;
        a.snapshot().require(&entry.target)?;
    }
    eprintln!(
        "wrote {} files into {} ({} trials)",
        written.len(),
        args.out.display(),
        trials.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// Arguments of `kbreg convert-scalise`.
#[derive(clap::Args, Debug)]
pub(super) struct ScaliseArgs {
    /// The reconstructed configurations (`scalise_scenes.json`).
    #[arg(long)]
    scenes: PathBuf,
    /// The directory to write `configuration_NN.ttl` into.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

/// Runs `kbreg convert-scalise`: writes one ontology per configuration, then loads each and
/// checks its targets are there.
pub(super) fn run_scalise(args: ScaliseArgs) -> anyhow::Result<ExitCode> {
    let scenes = scalise::read_scenes(&args.scenes).map_err(anyhow::Error::msg)?;
    let source = args.scenes.display().to_string();
    let written = scalise::write_scenes(&scenes, &source, &args.out).map_err(anyhow::Error::msg)?;
    for c in &scenes.configurations {
        let w = kbreg_core::World::new();
        let file = args.out.join(scalise::scene_file(c.configuration));
        let a = w.create_agent_from(scalise::SPEAKER, &[], &[file])?;
        for s in c.scenarios.values() {
            a.snapshot().require(&scalise::block_name(s.target))?;
        }
    }
    eprintln!(
        "wrote {} files into {} ({} configurations)",
        written.len(),
        args.out.display(),
        scenes.configurations.len()
    );
    Ok(ExitCode::SUCCESS)
}
