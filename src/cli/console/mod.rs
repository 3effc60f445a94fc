//! `kbreg console`: inspect what each agent believes, interactively or from a script.
//!
//! Embedded (`--load FILES`) or client (`--connect ADDR`) mode, the same commands. With stdin
//! not a terminal it reads commands and queries from stdin and exits non-zero if any failed.

mod backend;
mod commands;
mod editor;

pub use backend::{Backend, Embedded};
use commands::{Console, Outcome};
use std::io::{BufRead, IsTerminal};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `kbreg console`.
#[derive(clap::Args, Debug)]
pub struct ConsoleArgs {
    /// Ontology files or directories to load into the agent (embedded mode).
    #[arg(long = "load", short = 'l', num_args = 1..)]
    files: Vec<PathBuf>,
    /// The agent the files load into, and the one the console starts on.
    #[arg(long, default_value = "robot")]
    agent: String,
    /// More agents: NAME=PATH (several allowed; PATH may be a directory).
    #[arg(long = "agent-file")]
    agent_files: Vec<String>,
}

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

fn embedded(args: &ConsoleArgs) -> anyhow::Result<Embedded> {
    let world = kbreg::World::new();
    if args.files.is_empty() {
        world.create_agent(&args.agent)?;
    } else {
        world.create_agent_from(&args.agent, &[], &args.files)?;
    }
    for spec in &args.agent_files {
        let (name, path) = spec
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--agent-file `{spec}` must look like NAME=PATH"))?;
        world.create_agent_from(name, &[], &[PathBuf::from(path)])?;
    }
    Ok(Embedded::new(world))
}

/// Runs `kbreg console`.
pub fn run(args: ConsoleArgs) -> anyhow::Result<ExitCode> {
    let backend: Box<dyn Backend> = Box::new(embedded(&args)?);
    let mut console = Console::new(backend, args.agent.clone());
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
