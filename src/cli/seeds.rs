//! What each startup agent of a durable store was seeded from: its files, a digest of their
//! bytes, and the version the agent had then (`DIR/seeds.txt`, beside the store's own files).
//!
//! `kbreg serve --agent robot=B.ttl` on a store whose `robot` was seeded from `A.ttl` must not
//! silently serve A's robot. With this record a start can tell: the same files (same bytes)
//! keep the stored agent; other files replace it when it has no writes of its own (it is still
//! at the version it was seeded at); otherwise the start is refused, naming the agent, its
//! files and version, and the ways out.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};

const FILE: &str = "seeds.txt";

/// One agent's seeding.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Seeded {
    /// The version the agent had once seeded.
    pub version: u64,
    /// A digest of the files' paths and bytes.
    pub digest: u64,
    /// The files, as given (or the bundled scene's names).
    pub files: Vec<String>,
}

/// The record of a store's startup agents.
#[derive(Debug, Default)]
pub(super) struct Seeds {
    agents: BTreeMap<String, Seeded>,
}

impl Seeds {
    /// The record in `dir` (empty when there is none).
    pub(super) fn read(dir: &Path) -> Seeds {
        let mut seeds = Seeds::default();
        let Ok(text) = std::fs::read_to_string(dir.join(FILE)) else {
            return seeds;
        };
        for line in text.lines().filter(|l| !l.starts_with('#')) {
            let mut fields = line.split('\t');
            let (Some(name), Some(version), Some(digest)) =
                (fields.next(), fields.next(), fields.next())
            else {
                continue;
            };
            let (Ok(version), Ok(digest)) = (version.parse(), u64::from_str_radix(digest, 16))
            else {
                continue;
            };
            seeds.agents.insert(
                name.to_string(),
                Seeded {
                    version,
                    digest,
                    files: fields.map(str::to_string).collect(),
                },
            );
        }
        seeds
    }

    /// The agent's seeding, if recorded.
    pub(super) fn get(&self, agent: &str) -> Option<&Seeded> {
        self.agents.get(agent)
    }

    /// Records an agent's seeding.
    pub(super) fn set(&mut self, agent: &str, seeded: Seeded) {
        self.agents.insert(agent.to_string(), seeded);
    }

    /// Writes the record into `dir` (a temporary file renamed over the old one).
    pub(super) fn write(&self, dir: &Path) -> std::io::Result<()> {
        let tmp = dir.join(format!("{FILE}.tmp"));
        let mut out = std::fs::File::create(&tmp)?;
        writeln!(
            out,
            "# kbreg serve: each startup agent, the version it had once seeded, a digest of its \
             files, its files (tab-separated)"
        )?;
        for (name, s) in &self.agents {
            writeln!(
                out,
                "{name}\t{}\t{:016x}\t{}",
                s.version,
                s.digest,
                s.files.join("\t")
            )?;
        }
        out.sync_all()?;
        std::fs::rename(tmp, dir.join(FILE))
    }
}

/// FNV-1a, 64 bits: a digest that stays the same across builds and platforms.
fn fnv(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

const FNV_START: u64 = 0xcbf2_9ce4_8422_2325;

/// A digest of named texts (the bundled scene).
pub(super) fn digest_texts(texts: &[(&str, &str)]) -> u64 {
    texts.iter().fold(FNV_START, |h, (name, text)| {
        fnv(fnv(fnv(h, name.as_bytes()), &[0]), text.as_bytes())
    })
}

/// The files of `paths` (directories expanded as a load expands them), with a digest of
/// their real paths and bytes.
pub(super) fn digest_files(paths: &[PathBuf]) -> anyhow::Result<(Vec<String>, u64)> {
    let files = kbreg_core::load::expand_paths(paths)?;
    let mut hash = FNV_START;
    let mut names = Vec::with_capacity(files.len());
    for f in &files {
        let real = f.canonicalize().unwrap_or_else(|_| f.clone());
        let bytes = std::fs::read(f).map_err(|e| anyhow::anyhow!("{}: {e}", f.display()))?;
        hash = fnv(
            fnv(fnv(hash, real.to_string_lossy().as_bytes()), &[0]),
            &bytes,
        );
        names.push(f.display().to_string());
    }
    Ok((names, hash))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_reads_back() {
        let dir = std::env::temp_dir().join(format!("kbreg-seeds-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut seeds = Seeds::default();
        let robot = Seeded {
            version: 3,
            digest: digest_texts(&[("a.ttl", "x")]),
            files: vec!["a.ttl".into(), "dir with space/b.ttl".into()],
        };
        seeds.set("robot", robot.clone());
        seeds.write(&dir).unwrap();
        assert_eq!(Seeds::read(&dir).get("robot"), Some(&robot));
        assert!(Seeds::read(&dir.join("none")).get("robot").is_none());
        assert_ne!(
            digest_texts(&[("a.ttl", "x")]),
            digest_texts(&[("a.ttl", "y")])
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
