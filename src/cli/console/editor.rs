//! The interactive line editor: history in a file, Ctrl-R search (rustyline's), and tab
//! completion of commands, agent names, prefixes and the current agent's prefixed names.

use super::commands::{COMMANDS, Console, Outcome};
use super::{Statements, report};
use rustyline::completion::{Completer, Pair};
use rustyline::error::ReadlineError;
use rustyline::{Context, Helper, Highlighter, Hinter, Validator};
use std::path::PathBuf;

/// Completion data, refreshed after every statement.
#[derive(Helper, Hinter, Highlighter, Validator, Default)]
struct Completion {
    words: Vec<String>,
}

impl Completer for Completion {
    type Candidate = Pair;

    fn complete(
        &self,
        line: &str,
        pos: usize,
        _: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<Pair>)> {
        let start = line[..pos]
            .rfind(|c: char| c.is_whitespace() || c == '{' || c == '(')
            .map_or(0, |i| i + 1);
        let prefix = &line[start..pos];
        let pairs = self
            .words
            .iter()
            .filter(|w| w.starts_with(prefix))
            .map(|w| Pair {
                display: w.clone(),
                replacement: w.clone(),
            })
            .collect();
        Ok((start, pairs))
    }
}

fn history_file() -> PathBuf {
    std::env::var_os("KBREG_HISTORY")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".kbreg_history")))
        .unwrap_or_else(|| PathBuf::from(".kbreg_history"))
}

fn refresh(console: &Console, completion: &mut Completion) {
    let mut words: Vec<String> = COMMANDS.iter().map(|(c, _)| c.to_string()).collect();
    words.extend(
        [
            "SELECT",
            "WHERE",
            "PREFIX",
            "ASK",
            "CONSTRUCT",
            "DESCRIBE",
            "INSERT",
            "DELETE",
            "FILTER",
            "OPTIONAL",
        ]
        .map(String::from),
    );
    words.extend(
        [
            "rdf:type",
            "rdfs:label",
            "rdfs:subClassOf",
            "owl:Class",
            "xsd:",
        ]
        .map(String::from),
    );
    let agents = console.backend().agents().unwrap_or_default();
    let names = console.backend().names(&console.agent);
    words.extend(names.iter().map(|n| format!(":{n}")));
    words.extend(names);
    words.extend(agents);
    words.sort();
    words.dedup();
    completion.words = words;
}

/// The interactive loop.
pub(super) fn interactive(console: &mut Console) -> anyhow::Result<()> {
    let mut rl: rustyline::Editor<Completion, rustyline::history::DefaultHistory> =
        rustyline::Editor::new()?;
    let mut completion = Completion::default();
    refresh(console, &mut completion);
    rl.set_helper(Some(completion));
    let history = history_file();
    let _ = rl.load_history(&history);
    println!("kbreg console — `help` for the commands, Ctrl-D to leave");
    let mut statements = Statements::default();
    loop {
        let prompt = if statements.pending() {
            "      ...> ".to_string()
        } else {
            format!("kbreg({})> ", console.agent)
        };
        let line = match rl.readline(&prompt) {
            Ok(line) => line,
            Err(ReadlineError::Interrupted) => {
                statements = Statements::default();
                continue;
            }
            Err(ReadlineError::Eof) => break,
            Err(e) => return Err(e.into()),
        };
        let _ = rl.add_history_entry(line.as_str());
        let Some(s) = statements.feed(&line) else {
            continue;
        };
        match console.run(&s) {
            Ok(Outcome::Print(text)) => println!("{text}"),
            Ok(Outcome::Quit) => break,
            Err(e) => report(&s, &e),
        }
        if let Some(helper) = rl.helper_mut() {
            refresh(console, helper);
        }
    }
    let _ = rl.save_history(&history);
    Ok(())
}
