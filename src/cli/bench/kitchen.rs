//! `kbreg bench kitchen`: REG for every drawer, door and handle of the bundled kitchen map
//! (`ontologies/kitchen/`, SOMA- and DUL-typed, in KnowRob's map shapes), with no budget: each
//! answer is a success or a proven failure (the distractors no reference can rule out, and
//! the best partial expression).

use super::report::{self, us};
use super::{Ctx, Outcome, check, instances, load, measure_rows, requests, targets_outcome};
use kbreg_core::corpus::measure::Summary;
use std::fmt::Write as _;
use std::time::Instant;

/// The classes whose instances are the targets.
const TARGET_CLASSES: [&str; 3] = ["Drawer", "Door", "DesignedHandle"];

/// The goal: each target within this time (µs), without any budget.
const GOAL_US: f64 = 10_000.0;

/// Runs the kitchen benchmark.
pub(super) fn run(ctx: &Ctx) -> anyhow::Result<Outcome> {
    let file = ctx.ontologies.join("kitchen").join("kitchen.ttl");
    let started = Instant::now();
    let (_w, kb) = load("robot", std::slice::from_ref(&file))?;
    let load_time = started.elapsed();
    let mut targets = Vec::new();
    for class in TARGET_CLASSES {
        targets.extend(instances(&kb, class)?);
    }
    let reqs = requests(&targets);
    let rows = measure_rows(ctx, "kitchen", &kb, &reqs)?;
    let s = Summary::of(&rows);
    let exhausted = rows.iter().filter(|r| r.answer.budget_exhausted).count();
    let proven = rows
        .iter()
        .filter(|r| !r.answer.success && !r.answer.budget_exhausted)
        .count();
    let mut md = String::new();
    let _ = writeln!(md, "## A kitchen on SOMA: drawers, doors, handles\n");
    let _ = writeln!(
        md,
        "`ontologies/kitchen/kitchen.ttl` (a semantic map in KnowRob's shapes — links joined by \
         prismatic, revolute and fixed joints, every object `describedInMap` the map, colours as SOMA \
         qualities with their regions — typed with SOMA and DUL; see its PROVENANCE.md): {} individuals, \
         {} asserted and {} visible relation facts, loaded in {}. REG for each of its {} drawers, doors \
         and handles, default costs, **no node budget, no deadline**: drawers alike in one unit cannot be \
         told apart, and each such answer must be a failure *proven* before the search (the distractors \
         no description rules out, `reg::inseparable`) with the best partial expression.\n",
        kb.individuals().count(),
        kb.asserted_count(),
        kb.visible_count(),
        us(load_time.as_secs_f64() * 1e6),
        reqs.len()
    );
    md.push_str(&report::summary_table(&s));
    let _ = writeln!(
        md,
        "\n{} referable, {} proven unreferable, {} stopped by a budget; slowest {} (`{}`): goal < 10 ms \
         each without budget, {}.\n",
        s.successes,
        proven,
        exhausted,
        us(s.max_us),
        s.max_target,
        check(exhausted == 0 && s.max_us < GOAL_US)
    );
    md.push_str(&report::targets_table(&rows, &|r| {
        r.answer.target.to_string()
    }));
    let subtitle = format!(
        "median of repeated runs, sorted; {} referable, {} proven unreferable",
        s.successes, proven
    );
    Ok(targets_outcome(
        md,
        &rows,
        &s,
        "Kitchen: REG time per drawer, door and handle",
        subtitle,
    ))
}
