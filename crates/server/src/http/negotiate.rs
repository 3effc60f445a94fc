//! Content negotiation: the result format an `Accept` header picks among those on offer for
//! a kind of result.
//!
//! On offer, preferred first: for SELECT, SPARQL JSON, SPARQL XML, CSV, TSV and the console's
//! aligned table (`text/plain`); for ASK, the same (CSV/TSV write `true`/`false`); for
//! CONSTRUCT and DESCRIBE, Turtle, N-Triples and the table. Without an `Accept` header (or
//! with `*/*`) the first is chosen. Among the acceptable ones the highest `q` wins, then the
//! most specific media range, then the client's order, then ours; the answer names the format
//! by its first media type that fits as well as any (`application/json` when only that was
//! asked, `text/turtle` for `application/turtle, text/turtle`).

use kbreg_core::sparql::{QueryOutcome, ResultFormat};

/// A format on offer and the media types that name it (the first is the one answered with).
type Offer = (ResultFormat, &'static [&'static str]);

const JSON: Offer = (
    ResultFormat::Json,
    &["application/sparql-results+json", "application/json"],
);
const XML: Offer = (
    ResultFormat::Xml,
    &[
        "application/sparql-results+xml",
        "application/xml",
        "text/xml",
    ],
);
const CSV: Offer = (ResultFormat::Csv, &["text/csv"]);
const TSV: Offer = (ResultFormat::Tsv, &["text/tab-separated-values"]);
const TABLE: Offer = (ResultFormat::Table, &["text/plain"]);
const TURTLE: Offer = (
    ResultFormat::Turtle,
    &["text/turtle", "application/turtle", "application/x-turtle"],
);
const NTRIPLES: Offer = (ResultFormat::NTriples, &["application/n-triples"]);

const TABULAR: &[Offer] = &[JSON, XML, CSV, TSV, TABLE];
const GRAPH: &[Offer] = &[TURTLE, NTRIPLES, TABLE];

/// The formats on offer for an outcome, preferred first.
fn offers(outcome: &QueryOutcome) -> &'static [Offer] {
    match outcome {
        QueryOutcome::Graph(_) => GRAPH,
        _ => TABULAR,
    }
}

/// The media types on offer for an outcome (for a 406's message).
pub(super) fn on_offer(outcome: &QueryOutcome) -> String {
    let names: Vec<&str> = offers(outcome).iter().map(|(_, t)| t[0]).collect();
    names.join(", ")
}

/// One media range of an `Accept` header.
struct Range {
    kind: String,
    sub: String,
    q: f32,
}

fn ranges(accept: &str) -> Vec<Range> {
    accept
        .split(',')
        .filter_map(|item| {
            let mut parts = item.split(';');
            let (kind, sub) = parts.next()?.trim().split_once('/')?;
            let q = parts
                .filter_map(|p| p.split_once('='))
                .find(|(k, _)| k.trim().eq_ignore_ascii_case("q"))
                .map_or(1.0, |(_, v)| v.trim().parse::<f32>().unwrap_or(0.0));
            Some(Range {
                kind: kind.trim().to_ascii_lowercase(),
                sub: sub.trim().to_ascii_lowercase(),
                q: q.clamp(0.0, 1.0),
            })
        })
        .collect()
}

/// How well a range matches a media type: `None`, or the specificity (2 exact, 1 `type/*`,
/// 0 `*/*`).
fn matches(range: &Range, media_type: &str) -> Option<u8> {
    let (kind, sub) = media_type.split_once('/')?;
    match (range.kind.as_str(), range.sub.as_str()) {
        ("*", "*") => Some(0),
        (k, "*") if k == kind => Some(1),
        (k, s) if k == kind && s == sub => Some(2),
        _ => None,
    }
}

/// How well an offer fits: (q, specificity, -client position, -our position), compared in
/// that order.
type Score = (f32, u8, i64, i64);

/// The format and media type to answer with, or `None` when nothing on offer is acceptable.
pub(super) fn choose(
    accept: Option<&str>,
    outcome: &QueryOutcome,
) -> Option<(ResultFormat, &'static str)> {
    let offers = offers(outcome);
    let accept = accept.map(str::trim).filter(|a| !a.is_empty());
    let Some(accept) = accept else {
        let (format, types) = offers[0];
        return Some((format, types[0]));
    };
    let ranges = ranges(accept);
    // the most specific range decides the q of a media type
    let fit = |media_type: &str| {
        ranges
            .iter()
            .enumerate()
            .filter_map(|(i, r)| matches(r, media_type).map(|s| (i, r.q, s)))
            .max_by_key(|(_, _, s)| *s)
            .filter(|(_, q, _)| *q > 0.0)
    };
    let mut best: Option<(Score, ResultFormat, &'static str)> = None;
    for (ours, (format, types)) in offers.iter().enumerate() {
        let fits: Vec<(&'static str, (usize, f32, u8))> = types
            .iter()
            .filter_map(|t| fit(t).map(|f| (*t, f)))
            .collect();
        // a format scores as its best-fitting name…
        let Some(score) = fits
            .iter()
            .map(|(_, (client, q, s))| (*q, *s, -(*client as i64), -(ours as i64)))
            .max_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal))
        else {
            continue;
        };
        // …and answers with its first name fitting as well (`text/turtle` before the
        // `application/turtle` a client may list first)
        let Some((name, _)) = fits
            .iter()
            .find(|(_, (_, q, s))| (*q, *s) == (score.0, score.1))
        else {
            continue;
        };
        if best
            .as_ref()
            .is_none_or(|(b, _, _)| score.partial_cmp(b) == Some(std::cmp::Ordering::Greater))
        {
            best = Some((score, *format, name));
        }
    }
    best.map(|(_, f, t)| (f, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn select() -> QueryOutcome {
        QueryOutcome::Solutions {
            variables: vec![],
            rows: vec![],
        }
    }

    fn graph() -> QueryOutcome {
        QueryOutcome::Graph(vec![])
    }

    #[test]
    fn defaults_and_wildcards() {
        let json = Some((ResultFormat::Json, "application/sparql-results+json"));
        assert_eq!(choose(None, &select()), json);
        assert_eq!(choose(Some("*/*"), &select()), json);
        assert_eq!(
            choose(Some("*/*"), &graph()),
            Some((ResultFormat::Turtle, "text/turtle"))
        );
        assert_eq!(
            choose(Some("text/*"), &select()),
            Some((ResultFormat::Xml, "text/xml"))
        );
        assert_eq!(
            choose(Some("application/*"), &QueryOutcome::Boolean(true)),
            json
        );
    }

    #[test]
    fn q_values_specificity_and_order() {
        assert_eq!(
            choose(
                Some("application/sparql-results+json;q=0.5, text/csv"),
                &select()
            ),
            Some((ResultFormat::Csv, "text/csv"))
        );
        assert_eq!(
            choose(Some("text/tab-separated-values, text/csv"), &select()),
            Some((ResultFormat::Tsv, "text/tab-separated-values"))
        );
        // SPARQLWrapper's JSON header; rdflib's XML one
        assert_eq!(
            choose(
                Some(
                    "application/sparql-results+json,application/json,text/javascript,application/javascript"
                ),
                &select()
            ),
            Some((ResultFormat::Json, "application/sparql-results+json"))
        );
        assert_eq!(
            choose(
                Some("application/sparql-results+xml, application/rdf+xml"),
                &select()
            ),
            Some((ResultFormat::Xml, "application/sparql-results+xml"))
        );
        assert_eq!(
            choose(Some("application/turtle,text/turtle"), &graph()),
            Some((ResultFormat::Turtle, "text/turtle"))
        );
        assert_eq!(
            choose(Some("application/json"), &select()),
            Some((ResultFormat::Json, "application/json"))
        );
        // */* at q=0 but CSV named
        assert_eq!(
            choose(Some("text/csv, */*;q=0"), &select()),
            Some((ResultFormat::Csv, "text/csv"))
        );
    }

    #[test]
    fn nothing_acceptable() {
        assert_eq!(choose(Some("image/png"), &select()), None);
        assert_eq!(choose(Some("text/turtle"), &select()), None);
        assert_eq!(
            choose(Some("application/sparql-results+json"), &graph()),
            None
        );
        assert_eq!(choose(Some("text/csv;q=0"), &select()), None);
        assert_eq!(choose(Some("garbage"), &select()), None);
    }
}
