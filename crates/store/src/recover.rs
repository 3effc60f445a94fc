//! Reading a store back: the latest checkpoint, then every log segment after it in order,
//! folded into each agent's asserted state. Every inconsistency — a damaged frame, a gap
//! between segments, a record that does not follow (a write to an unknown agent, a version
//! that does not continue, a term id its numbering does not define) — stops the reading with
//! a message naming the file and the byte; only an unfinished last write at the very end of
//! the last segment is set aside (it was never acknowledged).
//!
//! Terms are read into the interner of the world being rebuilt: each file's store ids go to
//! text and to that interner's ids through the file's own [`Scope`]; no id is assumed equal
//! to any id of the process that wrote them.

use crate::checkpoint;
use crate::frame::{self, Tail};
use crate::log::segment_path;
use crate::record::{self, Record};
use crate::terms::Scope;
use kbreg_core::kb::asserted::Asserted;
use kbreg_core::vocab::{Interner, TermData};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a store holds.
#[derive(Debug, Default)]
pub(crate) struct Recovered {
    /// The terms the last segment's numbering defines, in store id order (appending goes on
    /// numbering after them).
    pub(crate) tail_terms: Vec<TermData>,
    /// The namespace prefixes documents declared, in the order they were.
    pub(crate) prefixes: Vec<(String, String)>,
    /// Every agent's asserted state, its terms as ids of the interner read into.
    pub(crate) agents: BTreeMap<String, Asserted>,
    /// The checkpoint read (0 when none): log segments from it on were replayed.
    pub(crate) checkpoint: u64,
    /// The segments replayed, in order.
    pub(crate) segments: Vec<u64>,
    /// Where the valid data of the last segment ends.
    pub(crate) last_end: u64,
    /// An unfinished write found at the end of the last segment: (offset, length).
    pub(crate) torn: Option<(u64, u64)>,
    /// Log records replayed, and their bytes.
    pub(crate) records: u64,
    pub(crate) log_bytes: u64,
    /// Stale files: temporary checkpoints, checkpoints and segments a newer checkpoint holds.
    pub(crate) stale: Vec<PathBuf>,
}

/// Why a store could not be read.
#[derive(Debug)]
pub(crate) enum ReadError {
    /// A file listed a moment ago is gone (a checkpoint of a running server replaced it):
    /// reading again gives a consistent view.
    Vanished,
    /// The directory cannot be read, or holds something that is not a kbreg store.
    Unreadable(String),
    /// A file is damaged, or the files do not fit together.
    Damaged { file: PathBuf, at: u64, why: String },
}

fn number(name: &str, prefix: &str, suffix: &str) -> Option<u64> {
    name.strip_prefix(prefix)?
        .strip_suffix(suffix)?
        .parse()
        .ok()
}

/// The files of a store directory: checkpoints, segments, stale temporaries.
struct Listing {
    checkpoints: Vec<u64>,
    segments: Vec<u64>,
    temporaries: Vec<PathBuf>,
    others: usize,
}

fn list(dir: &Path) -> Result<Listing, ReadError> {
    let mut l = Listing {
        checkpoints: Vec::new(),
        segments: Vec::new(),
        temporaries: Vec::new(),
        others: 0,
    };
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(l),
        Err(e) => {
            return Err(ReadError::Unreadable(format!(
                "cannot read {}: {e}",
                dir.display()
            )));
        }
    };
    for entry in entries {
        let entry = entry.map_err(|e| ReadError::Unreadable(format!("{}: {e}", dir.display())))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(n) = number(&name, "checkpoint-", ".kbreg") {
            l.checkpoints.push(n);
        } else if let Some(n) = number(&name, "log-", ".kbreg") {
            l.segments.push(n);
        } else if number(&name, "checkpoint-", ".tmp").is_some() {
            l.temporaries.push(entry.path());
        } else if name != "LOCK" {
            l.others += 1;
        }
    }
    l.checkpoints.sort_unstable();
    l.segments.sort_unstable();
    Ok(l)
}

/// True when `dir` holds a store (a checkpoint or a log segment).
pub(crate) fn is_store(dir: &Path) -> Result<bool, ReadError> {
    let l = list(dir)?;
    Ok(!l.checkpoints.is_empty() || !l.segments.is_empty())
}

/// The files that checkpoint `n` makes unnecessary: older checkpoints and segments, and
/// temporaries.
pub(crate) fn held_by(dir: &Path, n: u64) -> Vec<PathBuf> {
    let Ok(l) = list(dir) else { return Vec::new() };
    let old_checkpoints = l.checkpoints.into_iter().filter(|c| *c < n);
    let old_segments = l.segments.into_iter().filter(|s| *s < n);
    old_checkpoints
        .map(|c| checkpoint::path(dir, c))
        .chain(old_segments.map(|s| segment_path(dir, s)))
        .chain(l.temporaries)
        .collect()
}

fn read_file(path: &Path) -> Result<Vec<u8>, ReadError> {
    std::fs::read(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => ReadError::Vanished,
        _ => ReadError::Unreadable(format!("cannot read {}: {e}", path.display())),
    })
}

/// Reads the store in `dir` (an empty or missing directory is an empty store), its terms
/// interned in `terms` (a fresh interner: the world being rebuilt).
pub(crate) fn read(dir: &Path, terms: &Interner) -> Result<Recovered, ReadError> {
    let listing = list(dir)?;
    if listing.checkpoints.is_empty() && listing.segments.is_empty() && listing.others > 0 {
        return Err(ReadError::Unreadable(format!(
            "{} is not empty and holds no kbreg store: give an empty or new directory",
            dir.display()
        )));
    }
    let mut r = Recovered {
        stale: listing.temporaries.clone(),
        ..Recovered::default()
    };
    if let Some(&c) = listing.checkpoints.last() {
        r.checkpoint = c;
        let path = checkpoint::path(dir, c);
        let data = read_file(&path)?;
        read_checkpoint(&path, &data, c, terms, &mut r)?;
        for &old in &listing.checkpoints[..listing.checkpoints.len() - 1] {
            r.stale.push(checkpoint::path(dir, old));
        }
    }
    let mut expected = r.checkpoint;
    for &s in &listing.segments {
        if s < r.checkpoint {
            r.stale.push(segment_path(dir, s));
            continue;
        }
        let path = segment_path(dir, s);
        if s != expected {
            return Err(ReadError::Damaged {
                file: segment_path(dir, expected),
                at: 0,
                why: format!("the log segment is missing (segment {s} follows it)"),
            });
        }
        let last = Some(&s) == listing.segments.last();
        let data = read_file(&path)?;
        read_segment(&path, &data, s, last, terms, &mut r)?;
        r.segments.push(s);
        expected += 1;
    }
    Ok(r)
}

fn damaged(file: &Path, at: usize, why: impl Into<String>) -> ReadError {
    ReadError::Damaged {
        file: file.to_path_buf(),
        at: at as u64,
        why: why.into(),
    }
}

/// Checks a file's header (its kind and number) and scans its frames.
fn scan_file<'a>(
    path: &Path,
    data: &'a [u8],
    magic: &[u8; 8],
    n: u64,
    what: &str,
) -> Result<frame::Scan<'a>, ReadError> {
    let number = frame::check_header(data, magic).map_err(|e| damaged(path, 0, e))?;
    if number != n {
        return Err(damaged(
            path,
            12,
            format!("the file says it is {what} {number}"),
        ));
    }
    Ok(frame::scan(data))
}

fn read_checkpoint(
    path: &Path,
    data: &[u8],
    n: u64,
    terms: &Interner,
    r: &mut Recovered,
) -> Result<(), ReadError> {
    let scan = scan_file(path, data, frame::CHECKPOINT_MAGIC, n, "checkpoint")?;
    let mut scope = Scope::new(terms);
    if let Tail::Torn { at, .. } | Tail::Corrupt { at, .. } = scan.tail {
        return Err(damaged(path, at, "the checkpoint is damaged"));
    }
    let mut ended = false;
    for (at, payload) in scan.frames {
        if ended {
            return Err(damaged(path, at, "data after the checkpoint's end"));
        }
        match record::decode(payload, &mut scope).map_err(|e| damaged(path, at, e))? {
            Record::Terms => {}
            Record::Create(a) => {
                if r.agents.contains_key(&a.agent) {
                    return Err(damaged(
                        path,
                        at,
                        format!("agent `{}` appears twice", a.agent),
                    ));
                }
                r.agents.insert(a.agent.clone(), a);
            }
            Record::End { agents, terms } => {
                if agents != r.agents.len() as u64 || terms != scope.len() as u64 {
                    return Err(damaged(
                        path,
                        at,
                        format!(
                            "the checkpoint ends with {agents} agents and {terms} terms, not the {} and {} it holds",
                            r.agents.len(),
                            scope.len()
                        ),
                    ));
                }
                ended = true;
            }
            other => {
                return Err(damaged(
                    path,
                    at,
                    format!("unexpected record in a checkpoint: {other:?}"),
                ));
            }
        }
    }
    if !ended {
        return Err(damaged(
            path,
            data.len(),
            "the checkpoint has no end record",
        ));
    }
    r.prefixes.append(&mut scope.prefixes);
    Ok(())
}

fn read_segment(
    path: &Path,
    data: &[u8],
    n: u64,
    last: bool,
    terms: &Interner,
    r: &mut Recovered,
) -> Result<(), ReadError> {
    let scan = scan_file(path, data, frame::LOG_MAGIC, n, "log segment")?;
    match scan.tail {
        Tail::Clean => {}
        Tail::Torn { at, len } if last => r.torn = Some((at as u64, len as u64)),
        Tail::Torn { at, .. } => {
            return Err(damaged(
                path,
                at,
                "a log segment other than the last ends in an unfinished write",
            ));
        }
        Tail::Corrupt { at, why } => return Err(damaged(path, at, why)),
    }
    r.last_end = scan.end as u64;
    r.log_bytes += (scan.end - frame::HEADER.min(scan.end)) as u64;
    // each segment numbers its terms afresh
    let mut scope = Scope::new(terms);
    for (at, payload) in scan.frames {
        let rec = record::decode(payload, &mut scope).map_err(|e| damaged(path, at, e))?;
        apply(r, rec).map_err(|e| damaged(path, at, e))?;
        r.records += 1;
    }
    if last {
        r.tail_terms = scope.texts().collect();
    }
    r.prefixes.append(&mut scope.prefixes);
    Ok(())
}

/// Folds one log record into the agents.
fn apply(r: &mut Recovered, rec: Record) -> Result<(), String> {
    match rec {
        Record::Terms => return Err("a checkpoint's term table in the log".into()),
        Record::Create(a) => {
            if r.agents.contains_key(&a.agent) {
                return Err(format!("agent `{}` is created but exists", a.agent));
            }
            r.agents.insert(a.agent.clone(), a);
        }
        Record::Fork {
            source,
            agent,
            version,
        } => {
            if r.agents.contains_key(&agent) {
                return Err(format!("agent `{agent}` is forked but exists"));
            }
            let src = r.agents.get(&source).ok_or_else(|| {
                format!("agent `{agent}` is forked from `{source}`, which does not exist")
            })?;
            if src.version != version {
                return Err(format!(
                    "agent `{agent}` is forked from `{source}` at version {version}, but `{source}` is at version {}",
                    src.version
                ));
            }
            let mut copy = src.clone();
            copy.agent = agent.clone();
            r.agents.insert(agent, copy);
        }
        Record::Write {
            agent,
            version,
            delta,
        } => r
            .agents
            .get_mut(&agent)
            .ok_or_else(|| format!("a write to agent `{agent}`, which does not exist"))?
            .apply(version, &delta)?,
        Record::Delete { agent } => {
            r.agents
                .remove(&agent)
                .ok_or_else(|| format!("agent `{agent}` is deleted but does not exist"))?;
        }
        Record::End { .. } => return Err("a checkpoint's end record in the log".into()),
    }
    Ok(())
}
