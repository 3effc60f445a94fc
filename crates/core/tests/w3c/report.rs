//! Running a category of the suite on an engine and summing it up: counts, causes, failures.

use crate::engine::Engine;
use crate::manifest::{Case, Suite};
use crate::run::{Category, Failure, run};
use crate::skip::SkipList;
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// What one category gave.
#[derive(Debug, Default)]
pub(crate) struct Tally {
    /// Tests run.
    pub run: usize,
    /// Tests passed.
    pub passed: usize,
    /// The failures: test id, name and why.
    pub failures: Vec<(String, String, Failure)>,
    /// Tests skipped, by reason.
    pub skipped: BTreeMap<String, usize>,
}

impl Tally {
    /// Runs every test of `category` on `engine` (those of the skip list counted, not run).
    pub(crate) fn of(
        engine: &dyn Engine,
        suite: &Suite,
        cases: &[Case],
        skips: &SkipList,
        category: Category,
    ) -> Tally {
        let mut tally = Tally::default();
        for case in cases.iter().filter(|c| Category::of(c) == category) {
            if let Some(reason) = skips.reason(case) {
                *tally.skipped.entry(reason.to_string()).or_default() += 1;
                continue;
            }
            tally.run += 1;
            match run(engine, suite, case) {
                Ok(()) => tally.passed += 1,
                Err(f) => tally.failures.push((case.id.clone(), case.name.clone(), f)),
            }
        }
        tally
    }

    /// Tests skipped.
    pub(crate) fn skipped_count(&self) -> usize {
        self.skipped.values().sum()
    }

    /// The summary: one count line, the causes of failure by frequency, then each failure
    /// (with its particulars when `detailed`).
    pub(crate) fn summary(&self, engine: &str, category: Category, detailed: bool) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "w3c {engine}, {}: {} run, {} passed, {} failed, {} skipped",
            category.label(),
            self.run,
            self.passed,
            self.failures.len(),
            self.skipped_count()
        );
        let mut causes: BTreeMap<&str, usize> = BTreeMap::new();
        for (_, _, f) in &self.failures {
            *causes.entry(f.cause.as_str()).or_default() += 1;
        }
        let mut causes: Vec<(&str, usize)> = causes.into_iter().collect();
        causes.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
        for (cause, n) in causes {
            let _ = writeln!(out, "  {n:4} × {cause}");
        }
        for (reason, n) in &self.skipped {
            let _ = writeln!(out, "  {n:4} skipped: {reason}");
        }
        for (id, name, f) in &self.failures {
            let _ = writeln!(out, "  FAIL {id} ({name}): {}", f.cause);
            if detailed && !f.detail.is_empty() {
                let _ = writeln!(out, "      {}", f.detail);
            }
        }
        out
    }
}
