//! Restoring a dump into a new store. The dump is checked against its header before anything
//! is kept: the first line's count of agents, each agent's line (name, version, language and
//! statement count, each once and well formed), every graph one of those agents', and each
//! agent, once read, holding as many asserted statements as its line says (a dump cut short,
//! even at a statement boundary, or edited, does not). The agents are built and checked in
//! memory, then written as a checkpoint in a temporary directory beside the target, read
//! back, and renamed into place; a refused restore leaves nothing behind.

use crate::storage::Disk;
use crate::{StoreError, read_consistent};
use kbreg_core::KbError;
use kbreg_core::World;
use kbreg_core::kb::asserted::Asserted;
use kbreg_core::kb::habits::Habits;
use kbreg_core::load;
use kbreg_core::reason::profile::Profile;
use kbreg_core::sparql::AGENT_NS;
use oxrdf::{GraphName, Quad};
use oxttl::{NQuadsParser, TriGParser, TurtleSyntaxError};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a restore read.
#[derive(Debug, Clone)]
pub struct RestoreReport {
    /// Agents restored, with their versions.
    pub agents: Vec<(String, u64)>,
    /// Statements restored, over all agents.
    pub statements: usize,
}

/// Why a dump was not restored (nothing was).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RestoreError {
    /// The target holds files.
    #[error("{} is not empty: restore into a new or empty directory", dir.display())]
    NotEmpty {
        /// The target directory.
        dir: PathBuf,
    },
    /// The header is not a kbreg dump's, or is inconsistent.
    #[error("{source_name}:{line}: {why}")]
    Header {
        /// Where the dump was read from.
        source_name: String,
        /// The line (1-based).
        line: usize,
        /// What is wrong.
        why: String,
    },
    /// The body does not parse (as TriG, nor as N-Quads).
    #[error("{source_name}: the dump does not parse")]
    Syntax {
        /// Where the dump was read from.
        source_name: String,
        /// The parser's error (TriG's).
        #[source]
        error: TurtleSyntaxError,
    },
    /// A statement outside every agent's graph, or in the graph of an agent the header does
    /// not list.
    #[error("{source_name}: statement {index}: {why}")]
    Graph {
        /// Where the dump was read from.
        source_name: String,
        /// The statement (1-based).
        index: usize,
        /// What is wrong.
        why: String,
    },
    /// An agent holds fewer or more statements than its header line says.
    #[error(
        "{source_name}: agent `{agent}` reads as {found} asserted statements, but the header \
         says {listed}: the dump is incomplete (cut short?) or was edited"
    )]
    Count {
        /// Where the dump was read from.
        source_name: String,
        /// The agent.
        agent: String,
        /// Statements its header line lists.
        listed: usize,
        /// Statements its graph gave.
        found: usize,
    },
    /// An agent's graph could not be loaded.
    #[error("{source_name}: agent `{agent}`")]
    Agent {
        /// Where the dump was read from.
        source_name: String,
        /// The agent.
        agent: String,
        /// The loader's error.
        #[source]
        error: Box<KbError>,
    },
    /// The store written does not read back as the dump says.
    #[error("the store written in {} reads back as {found}, not {expected}", dir.display())]
    ReadBack {
        /// The temporary directory.
        dir: PathBuf,
        /// What the dump says (agents, versions, statements).
        expected: String,
        /// What the store holds.
        found: String,
    },
}

/// A value of a header line as one word: `-` for the empty string, otherwise percent-encoded
/// where it is not printable ASCII, is `%`, or is the lone `-`.
pub(crate) fn header_word(value: &str) -> String {
    if value.is_empty() {
        return "-".into();
    }
    if value == "-" {
        return "%2D".into();
    }
    let mut out = String::with_capacity(value.len());
    for b in value.bytes() {
        if b.is_ascii_graphic() && b != b'%' {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// The value [`header_word`] wrote.
fn from_header_word(word: &str) -> Option<String> {
    if word == "-" {
        return Some(String::new());
    }
    let bytes = word.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = word.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// An agent as the header lists it.
#[derive(Debug)]
struct Listed {
    version: u64,
    language: String,
    /// The reasoning profile (`core` when the line names none).
    profile: Profile,
    statements: usize,
    /// Its habits (`# habits` lines; none: nothing learned).
    habits: Habits,
}

/// The header: the agents it lists.
fn header(text: &str, source_name: &str) -> Result<BTreeMap<String, Listed>, RestoreError> {
    let bad = |line: usize, why: String| RestoreError::Header {
        source_name: source_name.to_string(),
        line,
        why,
    };
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let first = lines.next().map_or("", |(_, l)| l);
    let count = first
        .strip_prefix("# kbreg dump of ")
        .and_then(|rest| rest.rsplit_once(": "))
        .and_then(|(_, n)| n.strip_suffix(" agents"))
        .and_then(|n| n.parse::<usize>().ok())
        .ok_or_else(|| {
            bad(
                1,
                "not a kbreg dump: it does not start with `# kbreg dump of DIR: N agents`".into(),
            )
        })?;
    let mut agents = BTreeMap::new();
    let mut habits: BTreeMap<String, (usize, String)> = BTreeMap::new();
    for (n, line) in lines.take_while(|(_, l)| l.starts_with('#')) {
        if let Some(rest) = line.strip_prefix("# habits ") {
            let (name, tally) = rest.split_once(' ').unwrap_or((rest, ""));
            let text = &mut habits
                .entry(name.to_string())
                .or_insert((n, String::new()))
                .1;
            text.push_str(tally);
            text.push('\n');
            continue;
        }
        let Some(rest) = line.strip_prefix("# agent ") else {
            continue;
        };
        let mut words = rest.split_whitespace();
        let name = words.next().unwrap_or_default().to_string();
        let mut fields: BTreeMap<&str, &str> = BTreeMap::new();
        while let Some(key) = words.next() {
            let value = words
                .next()
                .ok_or_else(|| bad(n, format!("`{key}` has no value")))?;
            if fields.insert(key, value).is_some() {
                return Err(bad(n, format!("`{key}` is given twice")));
            }
        }
        let field = |key: &str| {
            fields
                .get(key)
                .copied()
                .ok_or_else(|| bad(n, format!("agent `{name}` has no {key}")))
        };
        let number = |key: &str| -> Result<u64, RestoreError> {
            let v = field(key)?;
            v.parse()
                .map_err(|_| bad(n, format!("agent `{name}`: {key} `{v}` is not a number")))
        };
        let version = number("version")?;
        let statements = usize::try_from(number("statements")?)
            .map_err(|_| bad(n, format!("agent `{name}`: too many statements")))?;
        let language = from_header_word(field("language")?).ok_or_else(|| {
            bad(
                n,
                format!("agent `{name}`: the language is not well formed"),
            )
        })?;
        let profile = match fields.get("profile") {
            None => Profile::Core,
            Some(p) => p.parse().map_err(|_| {
                bad(
                    n,
                    format!("agent `{name}`: `{p}` is not a reasoning profile"),
                )
            })?,
        };
        let listed = Listed {
            version,
            language,
            profile,
            statements,
            habits: Habits::default(),
        };
        if agents.insert(name.clone(), listed).is_some() {
            return Err(bad(n, format!("agent `{name}` is listed twice")));
        }
    }
    if agents.len() != count {
        return Err(bad(
            1,
            format!(
                "the dump says {count} agents, its header lists {}: the header is cut short \
                 or was edited",
                agents.len()
            ),
        ));
    }
    for (name, (n, text)) in habits {
        let listed = agents
            .get_mut(&name)
            .ok_or_else(|| bad(n, format!("habits of agent `{name}`, which is not listed")))?;
        listed.habits =
            Habits::from_text(&text).map_err(|why| bad(n, format!("agent `{name}`: {why}")))?;
    }
    Ok(agents)
}

/// The dump's statements, as TriG (what `kbreg dump` writes by default) or N-Quads.
fn quads(text: &str, source_name: &str) -> Result<Vec<Quad>, RestoreError> {
    let trig: Result<Vec<Quad>, _> = TriGParser::new().for_slice(text).collect();
    trig.or_else(|error| {
        NQuadsParser::new()
            .for_slice(text)
            .collect::<Result<Vec<Quad>, _>>()
            .map_err(|_| RestoreError::Syntax {
                source_name: source_name.to_string(),
                error,
            })
    })
}

/// Restores a dump (`text`, read from `source_name`) into a new store in `dir` (missing or
/// empty), each agent at the version its header line names, after checking the dump against
/// its header; nothing is left behind when it does not match.
pub fn restore(dir: &Path, text: &str, source_name: &str) -> Result<RestoreReport, StoreError> {
    let not_empty = || RestoreError::NotEmpty {
        dir: dir.to_path_buf(),
    };
    if std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_some()) {
        return Err(not_empty().into());
    }
    let listed = header(text, source_name)?;
    let mut graphs: BTreeMap<&str, String> =
        listed.keys().map(|n| (n.as_str(), String::new())).collect();
    for (i, quad) in quads(text, source_name)?.into_iter().enumerate() {
        let graph_error = |why: String| RestoreError::Graph {
            source_name: source_name.to_string(),
            index: i + 1,
            why,
        };
        let name = match &quad.graph_name {
            GraphName::NamedNode(g) => g.as_str().strip_prefix(AGENT_NS).map(str::to_string),
            _ => None,
        }
        .ok_or_else(|| {
            graph_error(format!(
                "{quad} is not in an agent's graph <{AGENT_NS}NAME>"
            ))
        })?;
        let ntriples = graphs.get_mut(name.as_str()).ok_or_else(|| {
            graph_error(format!(
                "{quad} is in the graph of agent `{name}`, which the header does not list"
            ))
        })?;
        ntriples.push_str(&format!("{} .\n", oxrdf::Triple::from(quad)));
    }
    // checked in memory first: a dump that does not match never reaches the disk
    let (world, report) = build(&listed, &graphs, source_name)?;
    let tmp = temporary(dir)?;
    let restored = crate::open::write_new(&tmp, &world)
        .and_then(|()| check_back(&tmp, &listed))
        .map(|()| report)
        .and_then(|report| {
            move_into_place(&tmp, dir).map_err(|source| StoreError::Io {
                action: "rename the restored store into place as",
                path: dir.to_path_buf(),
                source,
            })?;
            Ok(report)
        });
    if restored.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    restored
}

/// The empty temporary directory the store is built in, beside `dir`.
fn temporary(dir: &Path) -> Result<PathBuf, StoreError> {
    let name = dir
        .file_name()
        .map_or_else(|| "store".into(), |n| n.to_string_lossy().into_owned());
    let tmp = dir.with_file_name(format!(".{name}.kbreg-restore"));
    // a restore that stopped half-way left it: it is this restore's to replace
    match std::fs::remove_dir_all(&tmp) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(StoreError::Io {
                action: "remove",
                path: tmp,
                source: e,
            });
        }
        _ => {}
    }
    Ok(tmp)
}

/// Reads each agent from its graph through the loader into a world of its own, checks it
/// against its header line, and puts it at its version.
fn build(
    listed: &BTreeMap<String, Listed>,
    graphs: &BTreeMap<&str, String>,
    source_name: &str,
) -> Result<(World, RestoreReport), RestoreError> {
    let world = World::new();
    let mut report = RestoreReport {
        agents: Vec::new(),
        statements: 0,
    };
    for (name, line) in listed {
        let agent_error = |error: KbError| RestoreError::Agent {
            source_name: source_name.to_string(),
            agent: name.clone(),
            error: Box::new(error),
        };
        let ntriples = graphs.get(name.as_str()).map_or("", |g| g.as_str());
        let document = format!("{source_name}, graph of agent `{name}`");
        let texts = [load::Text {
            name: &document,
            extension: "nt",
            text: ntriples,
        }];
        // the dump's IRIs are the terms: read as standard RDF, whatever they look like
        let sources = load::Sources {
            texts: &texts,
            ..load::Sources::files(&[])
        }
        .in_dialect(load::Dialect::Standard);
        let (edits, _) = load::read(world.terms(), &sources).map_err(agent_error)?;
        // through the write path (as a load: the declarations it derives, the individuals
        // it marks), then at the version the header names
        let built = world
            .create_agent_with(name, edits, &Default::default())
            .map_err(agent_error)?;
        let mut asserted = Asserted::of(&built.snapshot());
        if asserted.stmts.len() != line.statements {
            return Err(RestoreError::Count {
                source_name: source_name.to_string(),
                agent: name.clone(),
                listed: line.statements,
                found: asserted.stmts.len(),
            });
        }
        asserted.version = line.version;
        asserted.language = line.language.as_str().into();
        asserted.profile = line.profile;
        asserted.habits = line.habits.clone();
        report.statements += asserted.stmts.len();
        world.delete_agent(name).map_err(agent_error)?;
        world.restore(&asserted).map_err(agent_error)?;
        report.agents.push((name.clone(), line.version));
    }
    Ok((world, report))
}

/// Reads the store written in `tmp` back (the files, not the world that wrote them): every
/// agent the header lists, at its version, with its statements.
fn check_back(tmp: &Path, listed: &BTreeMap<String, Listed>) -> Result<(), StoreError> {
    let (r, _) = read_consistent(&Disk::new(tmp))?;
    let summary = |agents: Vec<(&str, u64, Profile, usize, u64)>| format!("{agents:?}");
    let expected = summary(
        listed
            .iter()
            .map(|(n, l)| {
                let learned = l.habits.descriptions;
                (n.as_str(), l.version, l.profile, l.statements, learned)
            })
            .collect(),
    );
    let found = summary(
        r.agents
            .values()
            .map(|a| {
                let learned = a.habits.descriptions;
                (
                    a.agent.as_str(),
                    a.version,
                    a.profile,
                    a.stmts.len(),
                    learned,
                )
            })
            .collect(),
    );
    if expected != found {
        return Err(RestoreError::ReadBack {
            dir: tmp.to_path_buf(),
            expected,
            found,
        }
        .into());
    }
    Ok(())
}

/// Renames `tmp` to `dir` (which is missing or empty) and flushes the parent directory.
fn move_into_place(tmp: &Path, dir: &Path) -> std::io::Result<()> {
    match std::fs::remove_dir(dir) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
        _ => {}
    }
    std::fs::rename(tmp, dir)?;
    #[cfg(unix)]
    if let Some(parent) = dir.parent() {
        let parent = if parent.as_os_str().is_empty() {
            Path::new(".")
        } else {
            parent
        };
        std::fs::File::open(parent)?.sync_all()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_words_round_trip() {
        for v in ["en", "", "-", "en US", "50%", "fr\n# agent x", "é"] {
            let w = header_word(v);
            assert!(
                !w.is_empty() && !w.contains(char::is_whitespace),
                "{v:?} → {w}"
            );
            assert_eq!(from_header_word(&w).as_deref(), Some(v));
        }
        assert_eq!(header_word("en"), "en");
        assert_eq!(from_header_word("%zz"), None);
    }
}
