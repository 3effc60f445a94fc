//! `kbreg console`: inspect what each agent believes, interactively or from a script.
//!
//! Embedded (`--load FILES`, [`Embedded`]) or client (`--connect ADDR`, [`Remote`]) mode,
//! the same commands. With stdin
//! not a terminal it reads commands and queries from stdin and exits non-zero if any failed.

mod backend;
mod commands;
mod editor;
mod interpret_wire;
mod remote;
mod wire;

pub(super) use backend::{Backend, Embedded};
use commands::{Console, Outcome};
pub(super) use remote::Remote;
use std::io::{BufRead, IsTerminal};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `kbreg console`.
#[derive(clap::Args, Debug)]
pub(super) struct ConsoleArgs {
    /// A running `kbreg serve` (`HOST:PORT`, or `https://HOST:PORT` for TLS): client mode,
    /// the same commands through its gRPC API.
    #[arg(long, value_name = "ADDR", conflicts_with_all = ["files", "agent_files"])]
    connect: Option<String>,
    /// The bearer token sent with every call (client mode; a server started with `--tokens`
    /// needs one). Default: `$KBREG_TOKEN` (which keeps it out of the shell's history).
    #[arg(long, requires = "connect")]
    token: Option<String>,
    /// The CA certificate (PEM) that signed the server's certificate, or the server's own
    /// self-signed one: TLS to an `https://` address.
    #[arg(long, value_name = "FILE", requires = "connect")]
    tls_ca: Option<PathBuf>,
    /// Ontology files or directories to load into the agent (embedded mode).
    #[arg(long = "load", short = 'l', num_args = 1..)]
    files: Vec<PathBuf>,
    /// The agent the files load into, and the one the console starts on (in client mode,
    /// the server's first agent when it has no `robot`).
    #[arg(long)]
    agent: Option<String>,
    /// More agents: NAME=PATH (several allowed; PATH may be a directory).
    #[arg(long = "agent-file")]
    agent_files: Vec<String>,
    /// How the files' names meet (embedded mode): `auto`, `standard` or `ontologenius`
    /// (see `kbreg query --help`).
    #[arg(long, default_value = "auto")]
    dialect: kbreg_core::load::Dialect,
    /// How the embedded agents reason: `core`, `owl-rl` or `ontologenius`.
    #[arg(long, default_value = "core", conflicts_with = "connect")]
    profile: kbreg_core::reason::profile::Profile,
}

const DEFAULT_AGENT: &str = "robot";

/// Collects statements: a command is one line; SPARQL runs until `;` or an empty line.
#[derive(Default)]
struct Statements {
    buffer: String,
}

impl Statements {
    /// Feeds a line; returns a complete statement when there is one.
    fn feed(&mut self, line: &str) -> Option<String> {
        let trimmed = line.trim();
        if self.buffer.is_empty() {
            if trimmed.is_empty() || trimmed.starts_with('#') {
                return None;
            }
            if !commands::starts_sparql(trimmed) || trimmed.ends_with(';') {
                return Some(trimmed.to_string());
            }
            self.buffer.push_str(line);
            self.buffer.push('\n');
            return None;
        }
        if trimmed.is_empty() || trimmed.ends_with(';') {
            self.buffer.push_str(line);
            return Some(std::mem::take(&mut self.buffer));
        }
        self.buffer.push_str(line);
        self.buffer.push('\n');
        None
    }

    fn pending(&self) -> bool {
        !self.buffer.is_empty()
    }

    fn finish(&mut self) -> Option<String> {
        (!self.buffer.trim().is_empty()).then(|| std::mem::take(&mut self.buffer))
    }
}

/// Prints an error, with a caret under the position a SPARQL parser reported (`at L:C`).
fn report(statement: &str, err: &anyhow::Error) {
    let msg = format!("{err:#}");
    // the parser lists every character it expected: keep the gist
    let short: String = msg.chars().take(160).collect();
    let ellipsis = if short.len() < msg.len() { "…" } else { "" };
    eprintln!("error: {}{ellipsis}", short.replace('\n', " "));
    let Some(pos) = msg.split(" at ").nth(1) else {
        return;
    };
    let mut it = pos
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty());
    let line = it.next().and_then(|l| l.parse::<usize>().ok());
    let column = it.next().and_then(|c| c.parse::<usize>().ok());
    if let (Some(l), Some(c)) = (line, column)
        && let Some(text) = statement.lines().nth(l.saturating_sub(1))
    {
        eprintln!("  {text}\n  {}^", " ".repeat(c.saturating_sub(1)));
    }
}

fn embedded(args: &ConsoleArgs, agent: &str) -> anyhow::Result<Embedded> {
    let world = kbreg_core::World::new();
    if args.files.is_empty() {
        world.create_agent(agent)?.set_profile(args.profile)?;
    } else {
        crate::cli::create_agent_saying(&world, agent, &args.files, args.dialect, args.profile)?;
    }
    for spec in &args.agent_files {
        let (name, path) = spec
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--agent-file `{spec}` must look like NAME=PATH"))?;
        crate::cli::create_agent_saying(
            &world,
            name,
            &[PathBuf::from(path)],
            args.dialect,
            args.profile,
        )?;
    }
    Ok(Embedded::new(world))
}

/// The backend and the agent to start on.
fn backend(args: &ConsoleArgs) -> anyhow::Result<(Box<dyn Backend>, String)> {
    let Some(addr) = &args.connect else {
        let agent = args.agent.as_deref().unwrap_or(DEFAULT_AGENT).to_string();
        return Ok((Box::new(embedded(args, &agent)?), agent));
    };
    let token = args
        .token
        .clone()
        .or_else(|| std::env::var("KBREG_TOKEN").ok().filter(|t| !t.is_empty()));
    let remote = Remote::connect(addr, token.as_deref(), args.tls_ca.as_deref())?;
    let agents = remote.agents()?;
    let agent = match &args.agent {
        Some(a) if agents.contains(a) => a.clone(),
        Some(a) => anyhow::bail!("the server at {addr} has no agent `{a}`"),
        None if agents.iter().any(|a| a == DEFAULT_AGENT) => DEFAULT_AGENT.to_string(),
        None => agents
            .first()
            .cloned()
            .ok_or_else(|| anyhow::anyhow!("the server at {addr} has no agents"))?,
    };
    Ok((Box::new(remote), agent))
}

/// Runs `kbreg console`.
pub(super) fn run(args: ConsoleArgs) -> anyhow::Result<ExitCode> {
    let (backend, agent) = backend(&args)?;
    let mut console = Console::new(backend, agent);
    if std::io::stdin().is_terminal() {
        editor::interactive(&mut console)?;
        return Ok(ExitCode::SUCCESS);
    }
    let mut failures = 0;
    let mut statements = Statements::default();
    let stdin = std::io::stdin().lock();
    let mut lines = stdin.lines();
    loop {
        let (statement, done) = match lines.next() {
            Some(line) => (statements.feed(&line?), false),
            None => (statements.finish(), true),
        };
        if let Some(s) = statement {
            match console.run(&s) {
                Ok(Outcome::Print(text)) if !text.is_empty() => println!("{text}"),
                Ok(Outcome::Print(_)) => {}
                Ok(Outcome::Quit) => break,
                Err(e) => {
                    failures += 1;
                    report(&s, &e);
                }
            }
        }
        if done {
            break;
        }
    }
    Ok(if failures > 0 {
        eprintln!("{failures} command(s) failed");
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    })
}

#[cfg(test)]
mod tests {
    use super::Statements;

    #[test]
    fn statements_split_commands_and_multiline_sparql() {
        let mut s = Statements::default();
        assert_eq!(s.feed("agents").as_deref(), Some("agents"));
        assert_eq!(s.feed("SELECT ?x"), None);
        assert!(s.pending());
        assert_eq!(
            s.feed("WHERE { ?x a :Cup };").as_deref(),
            Some("SELECT ?x\nWHERE { ?x a :Cup };")
        );
        assert_eq!(s.feed("ASK { ?x a :Cup }"), None);
        assert_eq!(s.feed("").as_deref(), Some("ASK { ?x a :Cup }\n"));
        assert_eq!(
            s.feed("SELECT * WHERE { ?s ?p ?o } ;").as_deref(),
            Some("SELECT * WHERE { ?s ?p ?o } ;")
        );
    }
}
