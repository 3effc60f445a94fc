//! `kbreg bench understand`: people's own descriptions and instructions read by the
//! interpreter in the scene they were said in, each scored against the object the person
//! meant (correct, wrong, a question, nothing), per corpus, condition and split, with the
//! median time per utterance and the protocol.

use super::progress::Progress;
use super::report::us;
use super::{Ctx, Outcome};
use anyhow::Context as _;
use kbreg_core::corpus::hearing::{self, Corpus, Heard, Listening, Split, Tally, Verdict};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The goals: (corpus, correct at least, wrong at most), in percent.
const GOALS: &[(&str, f64, f64)] = &[
    ("GRE3D3", 98.0, 0.5),
    ("TUNA", 90.0, 2.0),
    ("Scalise", 80.0, 5.0),
];

/// The corpora found in the bundled ontologies and corpora.
fn corpora(ctx: &Ctx) -> anyhow::Result<Vec<Corpus>> {
    let mut out = Vec::new();
    let gold = ctx
        .gold
        .clone()
        .context("no GRE3D3 descriptions (corpora/gre3d3/gre3d3_gold.jsonl; --gold FILE)")?;
    out.push(hearing::gre3d3(&ctx.ontologies.join("gre3d3"), &gold).map_err(anyhow::Error::msg)?);
    // the other corpora sit beside GRE3D3's (`corpora/`)
    let corpora = gold.parent().and_then(Path::parent).map(Path::to_path_buf);
    let beside = |p: &str| corpora.as_ref().map(|c| c.join(p)).filter(|p| p.exists());
    if let Some(trials) = beside("tuna/tuna_singular.jsonl") {
        out.push(hearing::tuna(&ctx.ontologies.join("tuna"), &trials).map_err(anyhow::Error::msg)?);
    }
    if let Some(dir) = beside("scalise2018") {
        let scenes = ctx.ontologies.join("scalise/configurations");
        out.push(hearing::scalise(&scenes, &dir).map_err(anyhow::Error::msg)?);
    }
    Ok(out)
}

/// Runs the benchmark; `failures` receives the development split's utterances that were not
/// correct (never the held-out split's).
pub(super) fn run(ctx: &Ctx, failures: Option<&Path>) -> anyhow::Result<Outcome> {
    let how = Listening::default();
    let mut md = String::new();
    let mut json = serde_json::Map::new();
    let mut failed = String::new();
    let _ = writeln!(md, "## Understanding people's own words\n");
    let _ = writeln!(
        md,
        "Each utterance is interpreted (`Interpreter::interpret`, default options) in the speaker's \
         beliefs of the scene it was said in, and scored against the object the person meant: \
         **correct** (resolved to it), **wrong** (resolved to another), **ambiguous** (a question \
         asked), **nothing** (nothing found). Time: the median of {} calls per utterance after one \
         (the scene's vocabulary and REG index cached), then the median over utterances.\n",
        how.runs
    );
    let _ = writeln!(
        md,
        "**Protocol.** Utterances are split by speaker: odd-numbered speakers form the \
         *development* split, whose failures were read while building the interpreter \
         (`--failures FILE` writes them, and only them); even-numbered speakers form the \
         *held-out* split, never read, only scored. A gap between the two is what fitting to \
         the read sentences would show. The scenes are common to both splits (the development \
         failures were checked against them). The lexical resources (WordNet 3.0, the grammar's \
         word lists) are general English, not drawn from these corpora. **Calibration.** A wrong \
         answer is worse than a question: words that name no perspective (\"the left one\", \
         \"the closest\") are read from the hearer's place and from the speaker's viewpoint, and \
         when the two pick different objects the interpreter asks; \"you\" without a hearer, or \
         words that describe the object and that no reading could take, are never answered.\n"
    );
    for corpus in corpora(ctx)? {
        let mut bar = Progress::new(format!("understand {}", corpus.name), ctx.progress);
        let heard = hearing::hear(&corpus, &how, &mut |d, t, cur| bar.update(d, t, cur))
            .map_err(anyhow::Error::msg)?;
        drop(bar);
        md.push_str(&corpus_section(&corpus, &heard));
        json.insert(corpus.name.clone(), corpus_json(&corpus, &heard));
        for h in &heard {
            let u = &corpus.utterances[h.utterance];
            if u.split == Split::Development && h.verdict != Verdict::Correct {
                let _ = writeln!(
                    failed,
                    "{}\t{}\t{:?}\t{}\t{}\t{}\t{}",
                    corpus.name,
                    u.id,
                    h.verdict,
                    corpus.scenes[u.scene].name,
                    u.target,
                    u.text.replace(['\n', '\t', '\r'], " "),
                    h.message
                );
            }
        }
    }
    if let Some(path) = failures {
        std::fs::write(path, failed).with_context(|| path.display().to_string())?;
        eprintln!("wrote {}", path.display());
    }
    Ok(Outcome {
        markdown: md,
        json: serde_json::Value::Object(json),
        plot: None,
    })
}

fn row(md: &mut String, what: &str, t: &Tally) {
    if t.n == 0 {
        return;
    }
    let _ = writeln!(
        md,
        "| {what} | {} | {} ({:.1} %) | {} ({:.1} %) | {} | {} | {} |",
        t.n,
        t.correct,
        t.percent(t.correct),
        t.wrong,
        t.percent(t.wrong),
        t.ambiguous,
        t.nothing,
        us(t.p50_us)
    );
}

fn corpus_section(corpus: &Corpus, heard: &[Heard]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "### {}\n", corpus.name);
    let _ = writeln!(md, "{}.\n", corpus.source);
    md.push_str("| utterances | n | correct | wrong | ambiguous | nothing | p50 |\n");
    md.push_str("|---|---:|---:|---:|---:|---:|---:|\n");
    let split_of = |h: &&Heard| corpus.utterances[h.utterance].split;
    for split in [Split::Development, Split::HeldOut] {
        row(
            &mut md,
            &format!("all, {}", split.name()),
            &Tally::of(heard.iter().filter(|h| split_of(h) == split)),
        );
    }
    let mut conditions: BTreeMap<&str, Vec<&Heard>> = BTreeMap::new();
    for h in heard {
        conditions
            .entry(&corpus.utterances[h.utterance].condition)
            .or_default()
            .push(h);
    }
    for (condition, hs) in &conditions {
        for split in [Split::Development, Split::HeldOut] {
            row(
                &mut md,
                &format!("{condition}, {}", split.name()),
                &Tally::of(hs.iter().copied().filter(|h| split_of(h) == split)),
            );
        }
    }
    let all = Tally::of(heard);
    row(&mut md, "**all**", &all);
    if let Some((_, correct, wrong)) = GOALS.iter().find(|g| g.0 == corpus.name) {
        let met = all.percent(all.correct) >= *correct && all.percent(all.wrong) <= *wrong;
        let _ = writeln!(
            md,
            "\nGoal: at least {correct} % correct and at most {wrong} % wrong: {}.",
            if met { "met" } else { "not met" }
        );
    }
    md.push('\n');
    md
}

fn corpus_json(corpus: &Corpus, heard: &[Heard]) -> serde_json::Value {
    let tally = |split: Split| {
        Tally::of(
            heard
                .iter()
                .filter(|h| corpus.utterances[h.utterance].split == split),
        )
    };
    serde_json::json!({
        "all": Tally::of(heard),
        "development": tally(Split::Development),
        "held_out": tally(Split::HeldOut),
    })
}
