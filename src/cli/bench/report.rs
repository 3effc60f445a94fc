//! Markdown and JSON renderings of measured targets.

use kbreg_core::corpus::measure::{Measured, Summary};
use std::fmt::Write as _;

/// A time in microseconds, readably: `3.41 µs`, `357.2 µs`, `4.33 ms`, `1.20 s`.
pub(super) fn us(x: f64) -> String {
    if x < 10.0 {
        format!("{x:.2} µs")
    } else if x < 1000.0 {
        format!("{x:.1} µs")
    } else if x < 1_000_000.0 {
        format!("{:.2} ms", x / 1000.0)
    } else {
        format!("{:.2} s", x / 1e6)
    }
}

/// A ratio: `57.3×`.
pub(super) fn ratio(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}×")
    } else {
        format!("{x:.1}×")
    }
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// The summary table of a set of targets.
pub(super) fn summary_table(s: &Summary) -> String {
    let mut out = String::new();
    out.push_str("| targets | referable | p50 | p75 | p90 | max | mean | all targets once | mean nodes | time per node | mean length |\n");
    out.push_str("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    let _ = writeln!(
        out,
        "| {} | {} | {} | {} | {} | {} (`{}`) | {} | {} | {:.1} | {} | {:.2} |",
        s.targets,
        s.successes,
        us(s.p50_us),
        us(s.p75_us),
        us(s.p90_us),
        us(s.max_us),
        s.max_target,
        us(s.mean_us),
        us(s.total_us),
        s.mean_nodes,
        us(s.us_per_node),
        s.mean_length
    );
    if let Some(b) = &s.baseline {
        out.push_str("\nSPARQL goal-test baseline (`--baseline sparql`, same search, answers checked identical):\n\n");
        out.push_str("| SPARQL p50 | SPARQL max | SPARQL all targets once | ratio of the sums | median ratio | min ratio | max ratio |\n");
        out.push_str("|---:|---:|---:|---:|---:|---:|---:|\n");
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} |",
            us(b.p50_us),
            us(b.max_us),
            us(b.total_us),
            ratio(b.ratio_total),
            ratio(b.ratio_median),
            ratio(b.ratio_min),
            ratio(b.ratio_max)
        );
    }
    out
}

/// The expression-length distribution, as the thesis reports it.
pub(super) fn length_distribution(rows: &[Measured]) -> String {
    let ok: Vec<&Measured> = rows.iter().filter(|r| r.answer.success).collect();
    let n = ok.len().max(1) as f64;
    let at_most_2 = ok.iter().filter(|r| r.length() <= 2).count();
    let at_least_4 = ok.iter().filter(|r| r.length() >= 4).count();
    let longest = ok.iter().map(|r| r.length()).max().unwrap_or(0);
    let relational = ok.iter().filter(|r| r.relations() > 0).count();
    format!(
        "Expression lengths: {at_most_2} ({:.1}%) need at most 2 triples, {at_least_4} ({:.1}%) need 4 or more, \
         the longest has {longest}; {relational} ({:.1}%) relate the target to another entity.",
        100.0 * at_most_2 as f64 / n,
        100.0 * at_least_4 as f64 / n,
        100.0 * relational as f64 / n
    )
}

/// One row per target. `label` gives the first column (the target's name by default).
pub(super) fn targets_table(rows: &[Measured], label: &dyn Fn(&Measured) -> String) -> String {
    let baseline = rows.iter().any(|r| r.baseline.is_some());
    let mut out = String::new();
    out.push_str("| target | referable | expression | cost | triples | relations | nodes | time (median) | runs |");
    if baseline {
        out.push_str(" SPARQL | ratio |");
    }
    out.push('\n');
    out.push_str("|---|:-:|---|---:|---:|---:|---:|---:|---:|");
    if baseline {
        out.push_str("---:|---:|");
    }
    out.push('\n');
    for r in rows {
        let a = &r.answer;
        let text = if a.success {
            format!("\"{}\"", a.expression.text)
        } else {
            format!(
                "no expression; best partial \"{}\", distractors {}",
                a.expression.text,
                a.expression.distractors.join(", ")
            )
        };
        let _ = write!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            cell(&label(r)),
            if a.success { "yes" } else { "no" },
            cell(&text),
            a.expression.cost,
            r.length(),
            r.relations(),
            a.nodes,
            us(r.time.micros()),
            r.time.runs
        );
        if let Some(b) = r.baseline {
            let _ = write!(
                out,
                " {} | {} |",
                us(b.micros()),
                ratio(r.ratio().unwrap_or(0.0))
            );
        }
        out.push('\n');
    }
    out
}

/// The JSON of one measured target.
pub(super) fn row_json(r: &Measured) -> serde_json::Value {
    let a = &r.answer;
    serde_json::json!({
        "target": a.target,
        "success": a.success,
        "text": a.expression.text,
        "cost": a.expression.cost,
        "triples": a.expression.triples.iter().map(|t| t.pattern.join(" ")).collect::<Vec<_>>(),
        "length": r.length(),
        "relations": r.relations(),
        "nodes": a.nodes,
        "distractors": a.expression.distractors,
        "time": r.time,
        "baseline": r.baseline,
        "ratio": r.ratio(),
    })
}
