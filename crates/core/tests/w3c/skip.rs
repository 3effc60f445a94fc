//! The skip list (`skip.txt`): which tests are not run, and why.

use crate::manifest::Case;

/// One entry: a folder (`entailment/`) or a test id (`basic-update/insert-data-spo-named1`).
#[derive(Debug)]
pub(crate) struct Entry {
    /// The folder (ending in `/`) or the test id.
    pub pattern: String,
    /// Why it is skipped.
    pub reason: String,
}

impl Entry {
    fn covers(&self, case: &Case) -> bool {
        match self.pattern.strip_suffix('/') {
            Some(folder) => case.folder == folder,
            None => case.id == self.pattern,
        }
    }
}

/// The skip list.
pub(crate) struct SkipList {
    entries: Vec<Entry>,
}

impl SkipList {
    /// The list of `skip.txt`; an error names an entry without a reason.
    pub(crate) fn load() -> Result<SkipList, String> {
        Self::parse(include_str!("skip.txt"))
    }

    fn parse(text: &str) -> Result<SkipList, String> {
        let mut entries = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let (pattern, reason) = line.split_once('#').unwrap_or((line, ""));
            let (pattern, reason) = (pattern.trim(), reason.trim());
            if reason.is_empty() {
                return Err(format!(
                    "skip.txt line {}: `{pattern}` gives no reason",
                    i + 1
                ));
            }
            entries.push(Entry {
                pattern: pattern.to_string(),
                reason: reason.to_string(),
            });
        }
        Ok(SkipList { entries })
    }

    /// Why `case` is skipped, or `None` when it runs.
    pub(crate) fn reason(&self, case: &Case) -> Option<&str> {
        self.entries
            .iter()
            .find(|e| e.covers(case))
            .map(|e| e.reason.as_str())
    }

    /// The entries that match none of `cases` (stale: the suite changed, or a typo).
    pub(crate) fn unused(&self, cases: &[Case]) -> Vec<&Entry> {
        self.entries
            .iter()
            .filter(|e| !cases.iter().any(|c| e.covers(c)))
            .collect()
    }
}
