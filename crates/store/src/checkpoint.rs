//! Checkpoints: the whole store at one cut of the log — a term table of the terms the
//! agents use, numbered afresh, then every agent with all its asserted statements, then an
//! end record with the counts — written to a temporary file, flushed, and renamed into place,
//! so that a checkpoint on disk is either complete or absent. Checkpoint `N` holds what log
//! segments below `N` held; once it is in place those segments are deleted.
//!
//! The table follows the interner's order, so that a restart from a checkpoint gives the
//! terms ids in the same relative order as before (REG breaks its last ties on it).

use crate::frame;
use crate::log::sync_dir;
use crate::record;
use kbreg_core::Snapshot;
use kbreg_core::vocab::{Interner, TermData, TermId};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Terms per record of a checkpoint's table.
const TERMS_PER_RECORD: usize = 1 << 16;

/// A checkpoint's file name.
pub(crate) fn path(dir: &Path, n: u64) -> PathBuf {
    dir.join(format!("checkpoint-{n:020}.kbreg"))
}

const UNUSED: u64 = u64::MAX;

/// The checkpoint's numbering: interner id → store id for every term the agents use, in
/// interner order. The snapshots are published, so every term they use is permanent and
/// keeps its interner id while the checkpoint is written.
fn numbering(table: &Interner, agents: &[Arc<Snapshot>]) -> (Vec<u64>, Vec<TermId>) {
    let mut store_id = vec![UNUSED; table.len()];
    for a in agents {
        record::visit_terms(a, &mut |t| store_id[t.index()] = 0);
    }
    let mut used = Vec::new();
    for (i, s) in store_id.iter_mut().enumerate() {
        if *s != UNUSED {
            *s = used.len() as u64;
            used.push(TermId::from_index(i));
        }
    }
    (store_id, used)
}

/// Writes checkpoint `n` of the agents' snapshots, their terms named through `table` (the
/// world's interner). Returns its size in bytes.
pub(crate) fn write(
    dir: &Path,
    n: u64,
    table: &Interner,
    agents: &[Arc<Snapshot>],
) -> std::io::Result<u64> {
    let tmp = dir.join(format!("checkpoint-{n:020}.tmp"));
    let written = (|| {
        let (store_id, used) = numbering(table, agents);
        let file = File::create(&tmp)?;
        let mut out = BufWriter::with_capacity(1 << 20, file);
        out.write_all(&frame::header(frame::CHECKPOINT_MAGIC, n))?;
        let none = record::definitions(used.len() as u64, &[], &[]);
        // every prefix documents declared so far (at least those of the cut: they only grow)
        let prefixes = table.prefixes();
        let defs = record::definitions(0, &[], &prefixes);
        frame::write(&mut out, &[&defs, &record::terms()])?;
        for (k, chunk) in used.chunks(TERMS_PER_RECORD).enumerate() {
            let texts: Vec<TermData> = chunk.iter().map(|id| table.get(*id)).collect();
            let defs = record::definitions((k * TERMS_PER_RECORD) as u64, &texts, &[]);
            frame::write(&mut out, &[&defs, &record::terms()])?;
        }
        for a in agents {
            let body = record::agent(a, &mut |t| store_id[t.index()]);
            frame::write(&mut out, &[&none, &body])?;
        }
        let end = record::end(agents.len(), used.len() as u64);
        frame::write(&mut out, &[&none, &end])?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        file.metadata().map(|m| m.len())
    })();
    let size = match written {
        Ok(size) => size,
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
    };
    std::fs::rename(&tmp, path(dir, n))?;
    sync_dir(dir)?;
    Ok(size)
}
