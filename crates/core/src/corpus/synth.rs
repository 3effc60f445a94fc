//! Synthetic apartments for the scaling benchmark: the bundled apartment with its rooms
//! replicated `k` times.
//!
//! Replica 0 is the apartment itself (so ×1 is the real corpus). In replica `r ≥ 1` every room
//! individual `x` (an individual the rooms' files introduce and describe: rooms, furniture,
//! objects — not the shared colours, sizes, `bob`, nor bare values such as a volume) becomes
//! `x_rR`, with its types and relations, and with varied attributes so that references stay
//! non-trivial:
//!
//! - colours shift by `r` places in the palette of the colours the rooms use (sorted by
//!   name), so that within a replica the objects differ as they did, and between replicas the
//!   same object usually has another colour;
//! - labels get the replica's number ("living room 2", "salon 2"), so rooms stay nameable.
//!
//! Targets: the apartment's objects, object `i` (in name order) taken from replica
//! `(37·i) mod k`, so that each size measures the same number of targets spread over the
//! replicas.
//!
//! Planned states ([`planned_states`]): for each target, the hypothetical state a planner would
//! ask about after one action near it — the next object of the same replica repainted, as one
//! replace-values change.

use super::export::{export, export_beyond};
use super::turtle::{Doc, Section, Statement, Term, label};
use crate::kb::change::{Change, Value};
use crate::kb::snapshot::Snapshot;
use crate::vocab::{OWL, RDF, RDFS};
use std::collections::BTreeSet;

/// A synthetic apartment.
#[derive(Debug, Clone)]
pub struct Synthetic {
    /// Number of replicas of the rooms.
    pub replicas: usize,
    /// The whole knowledge base as one Turtle document.
    pub doc: Doc,
    /// Names of the room individuals that were replicated.
    pub replicated: BTreeSet<String>,
}

fn is_declaration(s: &Statement) -> bool {
    s.predicate == Term::vocab(RDF, "type")
        && matches!(&s.object, Term::Iri(i) if i.starts_with(OWL))
}

/// The name of `name` in replica `r`.
pub fn replica_name(name: &str, r: usize) -> String {
    if r == 0 {
        name.to_string()
    } else {
        format!("{name}_r{r}")
    }
}

/// Replicates the rooms of `full` (the apartment) over `base` (its common ground, loaded
/// alone in the same world) `k` times (`k ≥ 1`).
pub fn replicate(base: &Snapshot, full: &Snapshot, k: usize) -> Synthetic {
    let k = k.max(1);
    let common = export(base);
    let rooms = export_beyond(full, Some(base));
    let declared: BTreeSet<&str> = rooms
        .statements()
        .filter(|s| s.object == Term::vocab(OWL, "NamedIndividual"))
        .map(|s| s.subject.as_str())
        .collect();
    let replicated: BTreeSet<String> = rooms
        .statements()
        .filter(|s| !is_declaration(s) && declared.contains(s.subject.as_str()))
        .map(|s| s.subject.clone())
        .collect();
    let palette: Vec<String> = rooms
        .statements()
        .filter(|s| s.predicate == Term::name("hasColor"))
        .filter_map(|s| s.object.as_name().map(str::to_string))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    let rename = |n: &str, r: usize| {
        if replicated.contains(n) {
            replica_name(n, r)
        } else {
            n.to_string()
        }
    };
    let mut sections = common.sections.clone();
    for r in 0..k {
        for section in &rooms.sections {
            let mut out = Vec::new();
            for s in &section.statements {
                if r > 0 && !replicated.contains(&s.subject) {
                    continue;
                }
                let object = match &s.object {
                    Term::Name(o) if r > 0 && s.predicate == Term::name("hasColor") => {
                        match palette.iter().position(|c| c == o) {
                            Some(i) => Term::Name(palette[(i + r) % palette.len()].clone()),
                            None => Term::Name(rename(o, r)),
                        }
                    }
                    Term::Name(o) => Term::Name(rename(o, r)),
                    Term::Literal(l) if r > 0 && s.predicate == Term::vocab(RDFS, "label") => {
                        label(
                            &format!("{} {}", l.value, r + 1),
                            l.lang.as_deref().unwrap_or(""),
                        )
                    }
                    other => other.clone(),
                };
                out.push(Statement::new(
                    rename(&s.subject, r),
                    s.predicate.clone(),
                    object,
                ));
            }
            sections.push(Section {
                title: if r == 0 {
                    section.title.clone()
                } else {
                    format!("Replica {r}: {}", section.title)
                },
                statements: out,
            });
        }
    }
    Synthetic {
        replicas: k,
        doc: Doc {
            header: vec![format!(
                "Synthetic apartment: the bundled apartment with its rooms replicated {k} times \
                 (kbreg_core::corpus::synth)."
            )],
            sections,
        },
        replicated,
    }
}

/// The scaling targets: object `i` of `objects` (sorted) from replica `(37·i) mod k`.
pub fn targets(objects: &[String], k: usize) -> Vec<String> {
    let k = k.max(1);
    let mut sorted = objects.to_vec();
    sorted.sort();
    sorted
        .iter()
        .enumerate()
        .map(|(i, o)| replica_name(o, (37 * i) % k))
        .collect()
}

/// A target and the hypothetical state to refer to it in.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedState {
    /// The target (as [`targets`] names it).
    pub target: String,
    /// The state's delta: one replace-values change.
    pub delta: Vec<Change>,
}

/// For each target of [`targets`]`(objects, k)`, a planner's state: the next object (in name
/// order, cyclically) of the target's replica gets the colour that follows its own in the
/// palette of the colours `kb` uses (sorted by name; the first one when it has none).
pub fn planned_states(kb: &Snapshot, objects: &[String], k: usize) -> Vec<PlannedState> {
    let k = k.max(1);
    let mut sorted = objects.to_vec();
    sorted.sort();
    let has_color = kb.find("hasColor");
    let colours = |e: &str| -> Vec<String> {
        match (has_color, kb.find(e)) {
            (Some(p), Some(e)) => kb.objects(e, p).map(|c| kb.name(c).to_string()).collect(),
            _ => Vec::new(),
        }
    };
    let palette: Vec<String> = sorted
        .iter()
        .flat_map(|o| colours(o))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    sorted
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let r = (37 * i) % k;
            let next = replica_name(&sorted[(i + 1) % sorted.len()], r);
            let now = colours(&next);
            let colour = match now
                .first()
                .and_then(|c| palette.iter().position(|p| p == c))
            {
                Some(at) => palette[(at + 1) % palette.len()].clone(),
                None => palette.first().cloned().unwrap_or_default(),
            };
            PlannedState {
                target: replica_name(o, r),
                delta: vec![Change::Replace {
                    subject: next,
                    predicate: "hasColor".into(),
                    values: vec![Value::entity(colour)],
                }],
            }
        })
        .collect()
}
