//! What the store's tests share: temporary directories, and an agent's state by names.
#![allow(dead_code)]

use kbreg_core::World;
use kbreg_store::dump::{self, Format};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A fresh directory under the system's temporary one, removed on drop.
pub(crate) struct TempDir(pub PathBuf);

impl TempDir {
    pub(crate) fn new() -> TempDir {
        static N: AtomicUsize = AtomicUsize::new(0);
        let p = std::env::temp_dir().join(format!(
            "kbreg-store-test-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&p);
        TempDir(p)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

pub(crate) const SCENE: [&str; 3] = [
    "ontologies/common/tabletop.ttl",
    "ontologies/sorting/table.ttl",
    "ontologies/sorting/scene.ttl",
];

pub(crate) fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(p)
}

/// What an agent holds, by names (never by ids: a restart numbers terms afresh): its dump's
/// header line (version, language, statement count), its asserted statements as N-Quads, and
/// how many facts it shows (inferences included).
#[derive(Debug, PartialEq, Eq)]
pub(crate) struct Held {
    pub header: String,
    pub quads: Vec<String>,
    pub visible: usize,
}

/// Every agent of a world, by name.
pub(crate) fn state(world: &World) -> BTreeMap<String, Held> {
    let mut out = Vec::new();
    dump::world(world, Format::NQuads, &mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    world
        .agent_names()
        .into_iter()
        .map(|n| {
            let header = text
                .lines()
                .find(|l| l.starts_with(&format!("# agent {n} ")))
                .unwrap()
                .to_string();
            let graph = format!("<http://kbreg.org/agent/{n}> .");
            let mut quads: Vec<String> = text
                .lines()
                .filter(|l| l.ends_with(&graph))
                .map(str::to_string)
                .collect();
            quads.sort();
            let visible = world.agent(&n).unwrap().snapshot().visible_count();
            (
                n,
                Held {
                    header,
                    quads,
                    visible,
                },
            )
        })
        .collect()
}
