//! The timing harness of `kbreg bench`.
//!
//! Each target is timed alone: a few warm-up calls (which also fill the engine's per-version
//! index cache), then repeated calls of [`RegEngine::refer`] until `min_runs` are done and
//! either `max_runs` are done or the per-target time budget is spent; the figure is the
//! median. With the SPARQL baseline, the same request runs again with
//! [`GoalTest::Sparql`], timed the same way in the same run, and the two answers must be
//! identical ([`RegAnswer`] equality: success, expression, distractors, nodes…) — a mismatch
//! is an error, not a footnote.

use crate::kb::snapshot::Snapshot;
use crate::reg::{GoalTest, RegAnswer, RegEngine, RegError, RegRequest};
use serde::Serialize;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How targets are timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Untimed calls first.
    pub warmup: usize,
    /// At least this many timed calls.
    pub min_runs: usize,
    /// At most this many timed calls.
    pub max_runs: usize,
    /// Stop adding calls (past `min_runs`) once a target's timed calls took this long.
    pub budget: Duration,
    /// Also run the SPARQL goal-test baseline.
    pub baseline: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            warmup: 3,
            min_runs: 11,
            max_runs: 201,
            budget: Duration::from_millis(100),
            baseline: false,
        }
    }
}

/// The times of one target in one mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timing {
    /// Median of the timed calls, in nanoseconds.
    pub median_ns: f64,
    /// Fastest call.
    pub min_ns: f64,
    /// Slowest call.
    pub max_ns: f64,
    /// Number of timed calls.
    pub runs: usize,
}

impl Timing {
    /// The median in microseconds.
    pub fn micros(&self) -> f64 {
        self.median_ns / 1e3
    }
}

/// One measured target.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The answer (identical in every call and, with the baseline, in both modes).
    pub answer: RegAnswer,
    /// The bitset goal test's times.
    pub time: Timing,
    /// The SPARQL goal test's times, when asked.
    pub baseline: Option<Timing>,
}

impl Measured {
    /// Number of triples in the expression.
    pub fn length(&self) -> usize {
        self.answer.expression.triples.len()
    }

    /// Number of triples that relate the target (or a landmark) to another variable.
    pub fn relations(&self) -> usize {
        self.answer
            .expression
            .triples
            .iter()
            .filter(|t| t.pattern[2].starts_with('?'))
            .count()
    }

    /// SPARQL time over bitset time.
    pub fn ratio(&self) -> Option<f64> {
        self.baseline.map(|b| b.median_ns / self.time.median_ns)
    }
}

/// What can stop a measurement.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeasureError {
    /// A request is invalid.
    #[error("{target}: {error}")]
    Reg {
        /// The target.
        target: String,
        /// The engine's error.
        error: RegError,
    },
    /// Two calls, or the two goal tests, gave different answers.
    #[error(
        "{target}: the {what} differ: {first:?} versus {second:?} — the benchmark refuses to compare different searches"
    )]
    Mismatch {
        /// The target.
        target: String,
        /// What was compared.
        what: &'static str,
        /// The first answer.
        first: Box<RegAnswer>,
        /// The other answer.
        second: Box<RegAnswer>,
    },
}

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return 0.0;
    }
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0
    }
}

/// Times one request; returns its answer and times. Errors when two calls disagree.
pub fn time_request(
    engine: &RegEngine,
    kb: &Arc<Snapshot>,
    req: &RegRequest,
    settings: &Settings,
) -> Result<(RegAnswer, Timing), MeasureError> {
    let reg_err = |error| MeasureError::Reg {
        target: req.target.clone(),
        error,
    };
    let first = engine.refer(kb, req).map_err(reg_err)?;
    for _ in 1..settings.warmup {
        std::hint::black_box(engine.refer(kb, req).map_err(reg_err)?);
    }
    let min_runs = settings.min_runs.max(1);
    let max_runs = settings.max_runs.max(min_runs);
    let mut samples = Vec::with_capacity(min_runs);
    let mut spent = Duration::ZERO;
    let mut last = None;
    while samples.len() < min_runs || (samples.len() < max_runs && spent < settings.budget) {
        let start = Instant::now();
        let answer = engine.refer(kb, req);
        let took = start.elapsed();
        spent += took;
        samples.push(took.as_nanos() as f64);
        last = Some(answer.map_err(reg_err)?);
    }
    let last = last.expect("at least one run");
    if last != first {
        return Err(MeasureError::Mismatch {
            target: req.target.clone(),
            what: "answers of two calls",
            first: Box::new(first),
            second: Box::new(last),
        });
    }
    samples.sort_by(f64::total_cmp);
    let timing = Timing {
        median_ns: median(&samples),
        min_ns: samples[0],
        max_ns: samples[samples.len() - 1],
        runs: samples.len(),
    };
    Ok((first, timing))
}

/// Measures one target: the bitset goal test, then (when asked) the SPARQL one, whose answer
/// must be identical.
pub fn measure_one(
    engine: &RegEngine,
    kb: &Arc<Snapshot>,
    req: &RegRequest,
    settings: &Settings,
) -> Result<Measured, MeasureError> {
    let mut fast = req.clone();
    fast.goal_test = GoalTest::Index;
    let (answer, time) = time_request(engine, kb, &fast, settings)?;
    let baseline = if settings.baseline {
        let mut slow = req.clone();
        slow.goal_test = GoalTest::Sparql;
        let (other, t) = time_request(engine, kb, &slow, settings)?;
        if other != answer {
            return Err(MeasureError::Mismatch {
                target: req.target.clone(),
                what: "answers of the bitset and SPARQL goal tests",
                first: Box::new(answer),
                second: Box::new(other),
            });
        }
        Some(t)
    } else {
        None
    };
    Ok(Measured {
        answer,
        time,
        baseline,
    })
}

/// Measures every request in order, calling `progress(done, total, target)` before each.
pub fn measure_all(
    engine: &RegEngine,
    kb: &Arc<Snapshot>,
    reqs: &[RegRequest],
    settings: &Settings,
    progress: &mut dyn FnMut(usize, usize, &str),
) -> Result<Vec<Measured>, MeasureError> {
    let mut out = Vec::with_capacity(reqs.len());
    for (i, req) in reqs.iter().enumerate() {
        progress(i, reqs.len(), &req.target);
        out.push(measure_one(engine, kb, req, settings)?);
    }
    progress(reqs.len(), reqs.len(), "");
    Ok(out)
}

/// The nearest-rank percentile of sorted values (`p` in 0..=1): the smallest value that at
/// least a share `p` of the values do not exceed.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    // p ∈ [0, 1], so the rank is in 0..=len (and a float-to-integer cast saturates)
    #[allow(clippy::cast_possible_truncation)]
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The summary of a set of measured targets (times in microseconds).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Number of targets.
    pub targets: usize,
    /// Targets referred to successfully.
    pub successes: usize,
    /// Median of the per-target medians.
    pub p50_us: f64,
    /// 75th percentile.
    pub p75_us: f64,
    /// 90th percentile.
    pub p90_us: f64,
    /// The slowest target's median.
    pub max_us: f64,
    /// The slowest target.
    pub max_target: String,
    /// Mean of the per-target medians.
    pub mean_us: f64,
    /// Sum of the per-target medians: every target once.
    pub total_us: f64,
    /// Mean nodes expanded.
    pub mean_nodes: f64,
    /// Summed time over summed nodes.
    pub us_per_node: f64,
    /// Mean expression length (triples).
    pub mean_length: f64,
    /// The baseline's figures, when run.
    pub baseline: Option<BaselineSummary>,
}

/// The SPARQL baseline's summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BaselineSummary {
    /// Median of the baseline's per-target medians.
    pub p50_us: f64,
    /// Slowest target.
    pub max_us: f64,
    /// Sum of its per-target medians.
    pub total_us: f64,
    /// Summed baseline time over summed bitset time.
    pub ratio_total: f64,
    /// Median of the per-target ratios.
    pub ratio_median: f64,
    /// Smallest per-target ratio.
    pub ratio_min: f64,
    /// Largest per-target ratio.
    pub ratio_max: f64,
}

impl Summary {
    /// Summarises measured targets.
    pub fn of(rows: &[Measured]) -> Summary {
        let mut times: Vec<f64> = rows.iter().map(|r| r.time.micros()).collect();
        times.sort_by(f64::total_cmp);
        let n = rows.len().max(1) as f64;
        let total: f64 = times.iter().sum();
        let nodes: usize = rows.iter().map(|r| r.answer.nodes).sum();
        let slowest = rows
            .iter()
            .max_by(|a, b| a.time.median_ns.total_cmp(&b.time.median_ns));
        let baseline = if rows.iter().all(|r| r.baseline.is_some()) && !rows.is_empty() {
            let mut b: Vec<f64> = rows
                .iter()
                .filter_map(|r| r.baseline.map(|t| t.micros()))
                .collect();
            b.sort_by(f64::total_cmp);
            let mut ratios: Vec<f64> = rows.iter().filter_map(Measured::ratio).collect();
            ratios.sort_by(f64::total_cmp);
            let btotal: f64 = b.iter().sum();
            Some(BaselineSummary {
                p50_us: percentile(&b, 0.5),
                max_us: *b.last().unwrap_or(&0.0),
                total_us: btotal,
                ratio_total: if total > 0.0 { btotal / total } else { 0.0 },
                ratio_median: median(&ratios),
                ratio_min: *ratios.first().unwrap_or(&0.0),
                ratio_max: *ratios.last().unwrap_or(&0.0),
            })
        } else {
            None
        };
        Summary {
            targets: rows.len(),
            successes: rows.iter().filter(|r| r.answer.success).count(),
            p50_us: percentile(&times, 0.5),
            p75_us: percentile(&times, 0.75),
            p90_us: percentile(&times, 0.9),
            max_us: *times.last().unwrap_or(&0.0),
            max_target: slowest
                .map(|r| r.answer.target.to_string())
                .unwrap_or_default(),
            mean_us: total / n,
            total_us: total,
            mean_nodes: nodes as f64 / n,
            us_per_node: if nodes > 0 { total / nodes as f64 } else { 0.0 },
            mean_length: rows.iter().map(Measured::length).sum::<usize>() as f64 / n,
            baseline,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(percentile(&v, 0.5), 5.0);
        assert_eq!(percentile(&v, 0.75), 8.0);
        assert_eq!(percentile(&v, 0.9), 9.0);
        assert_eq!(percentile(&v, 1.0), 10.0);
        assert_eq!(percentile(&[3.0], 0.5), 3.0);
        assert_eq!(median(&[1.0, 2.0, 3.0, 10.0]), 2.5);
    }
}
