//! The thesis' architecture, kept as a baseline: the goal test of each node run as a SPARQL
//! query (through oxigraph's evaluator over the same snapshot) instead of the bitset matcher.
//! Same search, same answers (the benchmark checks it), tens of microseconds per test.

use super::bits::Bits;
use super::index::RegIndex;
use super::matcher::{Pattern, Pred, Slot};
use crate::kb::snapshot::Snapshot;
use crate::sparql::terms::term_of;
use crate::sparql::{QueryOutcome, query};
use crate::vocab::{TermData, TermId};

fn term_text(kb: &Snapshot, id: TermId) -> String {
    term_of(&kb.terms().get(id)).to_string()
}

fn slot_text(kb: &Snapshot, s: Slot) -> String {
    match s {
        Slot::Var(v) => format!("?v{v}"),
        Slot::Const(c) => term_text(kb, c),
    }
}

/// The SPARQL text of a reference: `SELECT DISTINCT ?v0 … WHERE { … }`.
pub(crate) fn query_text(kb: &Snapshot, nvars: usize, patterns: &[Pattern]) -> String {
    let mut body = String::new();
    for p in patterns {
        let (pred, obj) = match p.p {
            Pred::Type(c) => ("a".to_string(), term_text(kb, c)),
            Pred::Prop(q) => (term_text(kb, q), slot_text(kb, p.o)),
        };
        body.push_str(&format!("{} {pred} {obj} . ", slot_text(kb, p.s)));
    }
    let vars: Vec<String> = (0..nvars).map(|v| format!("?v{v}")).collect();
    format!("SELECT DISTINCT {} WHERE {{ {body}}}", vars.join(" "))
}

/// Each variable's bindings, by SPARQL. A variable no pattern mentions binds to anything.
pub(crate) fn project(
    kb: &Snapshot,
    index: &RegIndex,
    nvars: usize,
    patterns: &[Pattern],
) -> Vec<Bits> {
    let mentioned = |v: usize| {
        patterns
            .iter()
            .any(|p| p.s == Slot::Var(v) || (matches!(p.p, Pred::Prop(_)) && p.o == Slot::Var(v)))
    };
    let mut out: Vec<Bits> = (0..nvars)
        .map(|v| {
            if mentioned(v) {
                Bits::empty(index.len())
            } else {
                Bits::full(index.len())
            }
        })
        .collect();
    let Ok(QueryOutcome::Solutions { rows, .. }) = query(kb, &query_text(kb, nvars, patterns))
    else {
        return out;
    };
    for row in rows {
        for (v, value) in row.iter().enumerate() {
            let data = match value {
                Some(oxrdf::Term::NamedNode(n)) => TermData::Iri(n.as_str().into()),
                Some(oxrdf::Term::BlankNode(b)) => TermData::Blank(b.as_str().into()),
                _ => continue,
            };
            let dense = kb.terms().find(&data).and_then(|id| index.dense(id));
            if let (Some(d), true) = (dense, mentioned(v)) {
                out[v].set(d);
            }
        }
    }
    out
}
