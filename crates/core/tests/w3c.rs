//! The W3C SPARQL 1.1 test suite on kbreg, through the core's public API, with strict
//! comparison: IRIs and literals term for term, blank nodes up to one renaming, rows in order
//! only under a top-level `ORDER BY`.
//!
//! The suite is read from `$KBREG_W3C` (`.ci/run` sets it to the workplace's copy of the suite, see corpora/README.md);
//! the tests that need it are `#[ignore]`d, run by `cargo test -- --ignored` (and fail without
//! it). Test data are loaded as a
//! user loads them (the file through `Agent::load`, one agent per graph; named graphs queried
//! with `query_graphs`), queries and updates given as the suite's text. Each category prints
//! its summary (run, passed, failed, skipped; the causes; each failure) on stderr, and fails
//! when fewer tests pass than its threshold below. `KBREG_W3C_DETAIL=1` adds each failure's
//! particulars. The same harness runs oxigraph as a reference engine
//! (`reference_engine_passes_through_the_harness`), which shows what a conforming store
//! scores here: the harness, not kbreg, would be at fault for a test that fails on both.
//!
//! What is not run, and why, is in `w3c/skip.txt`.

#[path = "w3c/engine.rs"]
mod engine;
#[path = "w3c/kbreg_engine.rs"]
mod kbreg_engine;
#[path = "w3c/manifest.rs"]
mod manifest;
#[path = "w3c/reference.rs"]
mod reference;
#[path = "w3c/report.rs"]
mod report;
#[path = "w3c/results.rs"]
mod results;
#[path = "w3c/run.rs"]
mod run;
#[path = "w3c/skip.rs"]
mod skip;

use engine::Engine as _;
use manifest::{Case, Suite};
use report::Tally;
use run::Category;
use skip::SkipList;
use std::io::Write as _;
use std::path::PathBuf;

/// The fewest tests kbreg must pass, per category. They start at what `main` passed when
/// the harness landed and are raised as kbreg passes more (the goals: at least 205 of
/// the 225 query-evaluation tests, every update-evaluation test on the default graph); a
/// count below its threshold is a regression and fails the test.
const KBREG_PASSES: [(Category, usize); 5] = [
    (Category::QueryEvaluation, 213),
    (Category::UpdateEvaluation, 27),
    (Category::QuerySyntax, 114),
    (Category::UpdateSyntax, 55),
    (Category::ResultFormats, 10),
];

/// What oxigraph passes through this harness, per category: its own test suite passes the
/// same 215 of the 225 query-evaluation tests. Its 10 failures there (GRAPH around a subquery
/// or VALUES, zero-length paths on an empty dataset, GROUP_CONCAT, `BNODE(str)` reusing one
/// blank node across solutions) are spareval's, which kbreg shares; its one result-format
/// failure (`csv03`) is its store canonicalising `1.0E6`, which kbreg does not do.
const REFERENCE_PASSES: [(Category, usize); 5] = [
    (Category::QueryEvaluation, 215),
    (Category::UpdateEvaluation, 27),
    (Category::QuerySyntax, 114),
    (Category::UpdateSyntax, 55),
    (Category::ResultFormats, 9),
];

/// Straight to the process' stderr (the test harness captures `eprint!`), on a line of its
/// own after the harness' progress dots.
fn say(text: &str) {
    let _ = std::io::stderr().write_all(format!("\n{text}").as_bytes());
}

/// The suite of `$KBREG_W3C` (the tests that call it are `#[ignore]`d: run on their own, they
/// fail when it is missing).
fn suite() -> (Suite, Vec<Case>, SkipList) {
    let Some(root) = std::env::var_os("KBREG_W3C") else {
        panic!(
            "set KBREG_W3C to the W3C SPARQL 1.1 test suite's folder (the one holding \
             manifest-all.ttl; .ci/run does)"
        );
    };
    let root = PathBuf::from(root);
    assert!(
        root.join("manifest-all.ttl").is_file(),
        "KBREG_W3C={} holds no manifest-all.ttl",
        root.display()
    );
    let suite = Suite::new(&root);
    let cases = suite
        .cases()
        .unwrap_or_else(|e| panic!("reading the manifests: {e}"));
    let skips = SkipList::load().unwrap_or_else(|e| panic!("{e}"));
    (suite, cases, skips)
}

fn threshold(table: &[(Category, usize)], category: Category) -> usize {
    table
        .iter()
        .find(|(c, _)| *c == category)
        .map_or(0, |(_, n)| *n)
}

fn detailed() -> bool {
    std::env::var_os("KBREG_W3C_DETAIL").is_some_and(|v| v != "0")
}

/// Runs `categories` on kbreg, prints their summaries and checks them against
/// [`KBREG_PASSES`].
fn kbreg_passes(categories: &[Category]) {
    let (suite, cases, skips) = suite();
    let engine = kbreg_engine::Kbreg;
    let mut short = Vec::new();
    for &category in categories {
        let tally = Tally::of(&engine, &suite, &cases, &skips, category);
        let min = threshold(&KBREG_PASSES, category);
        let mut text = tally.summary(engine.name(), category, detailed());
        if tally.passed > min {
            text.push_str(&format!(
                "  (threshold {min}: raise KBREG_PASSES in crates/core/tests/w3c.rs to {})\n",
                tally.passed
            ));
        }
        say(&text);
        if tally.passed < min {
            short.push(format!(
                "{}: {} passed, fewer than the {min} of KBREG_PASSES",
                category.label(),
                tally.passed
            ));
        }
    }
    assert!(
        short.is_empty(),
        "W3C suite regressed: {}",
        short.join("; ")
    );
}

#[test]
#[ignore = "needs the W3C SPARQL 1.1 test suite (KBREG_W3C)"]
fn query_evaluation() {
    kbreg_passes(&[Category::QueryEvaluation]);
}

#[test]
#[ignore = "needs the W3C SPARQL 1.1 test suite (KBREG_W3C)"]
fn update_evaluation() {
    kbreg_passes(&[Category::UpdateEvaluation]);
}

#[test]
#[ignore = "needs the W3C SPARQL 1.1 test suite (KBREG_W3C)"]
fn query_and_update_syntax() {
    kbreg_passes(&[Category::QuerySyntax, Category::UpdateSyntax]);
}

#[test]
#[ignore = "needs the W3C SPARQL 1.1 test suite (KBREG_W3C)"]
fn result_formats() {
    kbreg_passes(&[Category::ResultFormats]);
}

#[test]
#[ignore = "needs the W3C SPARQL 1.1 test suite (KBREG_W3C)"]
fn protocol_tests_are_all_skipped() {
    let (suite, cases, skips) = suite();
    let engine = kbreg_engine::Kbreg;
    let tally = Tally::of(&engine, &suite, &cases, &skips, Category::Protocol);
    say(&tally.summary(engine.name(), Category::Protocol, false));
    assert_eq!(
        tally.run, 0,
        "protocol tests need an HTTP runner: list them in skip.txt"
    );
}

#[test]
#[ignore = "needs the W3C SPARQL 1.1 test suite (KBREG_W3C)"]
fn reference_engine_passes_through_the_harness() {
    let (suite, cases, skips) = suite();
    let engine = reference::Reference { suite: &suite };
    let mut short = Vec::new();
    for (category, min) in REFERENCE_PASSES {
        let tally = Tally::of(&engine, &suite, &cases, &skips, category);
        say(&tally.summary(engine.name(), category, detailed()));
        if tally.passed < min {
            short.push(format!("{}: {} < {min}", category.label(), tally.passed));
        }
    }
    assert!(
        short.is_empty(),
        "the harness fails a conforming store: {}",
        short.join("; ")
    );
}

#[test]
#[ignore = "needs the W3C SPARQL 1.1 test suite (KBREG_W3C)"]
fn the_skip_list_matches_the_suite() {
    let (_, cases, skips) = suite();
    let unused: Vec<String> = skips
        .unused(&cases)
        .iter()
        .map(|e| e.pattern.clone())
        .collect();
    assert!(
        unused.is_empty(),
        "skip.txt entries that match no test: {unused:?}"
    );
}

mod harness {
    //! The comparison itself, on results written here: strict where the suite is.
    use crate::results::{Results, isomorphic, parse_csv};
    use oxrdf::{BlankNode, Literal, NamedNode, Term};

    fn iri(s: &str) -> Term {
        NamedNode::new_unchecked(format!("http://example.org/{s}")).into()
    }

    fn blank(s: &str) -> Term {
        BlankNode::new_unchecked(s).into()
    }

    fn rows(rows: &[&[(&str, Term)]]) -> Results {
        let mut variables: Vec<String> = rows
            .iter()
            .flat_map(|r| r.iter().map(|(v, _)| v.to_string()))
            .collect();
        variables.sort();
        variables.dedup();
        Results::Solutions {
            variables,
            rows: rows
                .iter()
                .map(|r| r.iter().map(|(v, t)| (v.to_string(), t.clone())).collect())
                .collect(),
        }
    }

    #[test]
    fn blank_nodes_compare_up_to_one_renaming() {
        let same = rows(&[&[("x", blank("a"))], &[("x", blank("a"))]]);
        let renamed = rows(&[&[("x", blank("z"))], &[("x", blank("z"))]]);
        let split = rows(&[&[("x", blank("y"))], &[("x", blank("z"))]]);
        assert!(isomorphic(&same, &renamed, false));
        // one blank node twice is not two blank nodes, across rows too
        assert!(!isomorphic(&same, &split, false));
        assert!(!isomorphic(&split, &same, false));
        // and a blank node never matches an IRI
        let named = rows(&[&[("x", iri("a"))], &[("x", iri("a"))]]);
        assert!(!isomorphic(&same, &named, false));
    }

    #[test]
    fn iris_compare_exactly_and_order_only_when_asked() {
        let ab = rows(&[&[("x", iri("a"))], &[("x", iri("b"))]]);
        let ba = rows(&[&[("x", iri("b"))], &[("x", iri("a"))]]);
        assert!(isomorphic(&ab, &ba, false));
        assert!(!isomorphic(&ab, &ba, true));
        let other = rows(&[
            &[(
                "x",
                NamedNode::new_unchecked("http://kbreg.org/onto#a").into(),
            )],
            &[("x", iri("b"))],
        ]);
        assert!(!isomorphic(&ab, &other, false));
        // a duplicated row is not a single one
        let aab = rows(&[&[("x", iri("a"))], &[("x", iri("a"))], &[("x", iri("b"))]]);
        assert!(!isomorphic(&ab, &aab, false));
        let typed = rows(&[&[("x", Literal::from(1).into())]]);
        let plain = rows(&[&[("x", Literal::new_simple_literal("1").into())]]);
        assert!(!isomorphic(&typed, &plain, false));
    }

    #[test]
    fn csv_fields_are_read_as_rfc_4180_writes_them() {
        let csv = "x,y\r\n\"a, \"\"b\"\"\",_:b0\r\n,c\r\n";
        let Results::Solutions { variables, rows } = parse_csv(csv).unwrap() else {
            panic!("not solutions");
        };
        assert_eq!(variables, ["x", "y"]);
        assert_eq!(
            rows[0],
            [
                (
                    "x".to_string(),
                    Literal::new_simple_literal("a, \"b\"").into()
                ),
                ("y".to_string(), blank("b0")),
            ]
        );
        assert_eq!(
            rows[1],
            [("y".to_string(), Literal::new_simple_literal("c").into())]
        );
        assert!(parse_csv("x,y\r\n1\r\n").is_err());
    }
}
