//! Checkpoints: the whole store at one cut of the log — the term table, then every agent
//! with all its asserted statements, then an end record with the counts — written to a
//! temporary file, flushed, and renamed into place, so that a checkpoint on disk is either
//! complete or absent. Checkpoint `N` holds what log segments below `N` held; once it is in
//! place those segments are deleted.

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

/// Writes checkpoint `n`: the first `terms` terms of the table and the agents' snapshots.
/// Returns its size in bytes.
pub(crate) fn write(
    dir: &Path,
    n: u64,
    table: &Interner,
    terms: usize,
    agents: &[Arc<Snapshot>],
) -> std::io::Result<u64> {
    let tmp = dir.join(format!("checkpoint-{n:020}.tmp"));
    let written = (|| {
        let file = File::create(&tmp)?;
        let mut out = BufWriter::with_capacity(1 << 20, file);
        out.write_all(&frame::header(frame::CHECKPOINT_MAGIC, n))?;
        let mut first = 0;
        while first < terms {
            let last = (first + TERMS_PER_RECORD).min(terms);
            let chunk: Vec<TermData> = (first..last)
                .map(|i| table.get(TermId::from_index(i)))
                .collect();
            frame::write(&mut out, &record::terms(first, &chunk))?;
            first = last;
        }
        for a in agents {
            frame::write(&mut out, &record::agent(a))?;
        }
        frame::write(&mut out, &record::end(agents.len(), terms))?;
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
