//! Everything an agent believes of one entity, asserted and inferred apart.

use super::snapshot::{Label, Snapshot};
use crate::vocab::TermId;

/// A type of the entity.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TypeLine {
    /// The class.
    pub class: TermId,
    /// Asserted (else inherited).
    pub asserted: bool,
}

/// A relation of the entity, outgoing or incoming.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RelationLine {
    /// Subject.
    pub s: TermId,
    /// Property.
    pub p: TermId,
    /// Object.
    pub o: TermId,
    /// Asserted (else inferred).
    pub asserted: bool,
    /// Direct (asserted, inverse, symmetric, transitive, chain) rather than lifted.
    pub direct: bool,
}

/// The description of an entity.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Description {
    /// The entity.
    pub id: TermId,
    /// Types, asserted first.
    pub types: Vec<TypeLine>,
    /// Facts whose subject it is.
    pub outgoing: Vec<RelationLine>,
    /// Facts whose object it is.
    pub incoming: Vec<RelationLine>,
    /// Labels.
    pub labels: Vec<Label>,
}

/// Describes an entity.
pub fn describe(kb: &Snapshot, id: TermId) -> Description {
    let ent = kb.entity(id);
    let mut types: Vec<TypeLine> = ent
        .types
        .iter()
        .map(|c| TypeLine {
            class: *c,
            asserted: ent.asserted_types.binary_search(c).is_ok(),
        })
        .collect();
    types.sort_by_key(|t| !t.asserted);
    let line = |s: TermId, p: TermId, o: TermId| {
        let flags = kb.fact_flags(s, p, o);
        RelationLine {
            s,
            p,
            o,
            asserted: flags & super::snapshot::ASSERTED != 0,
            direct: flags & super::snapshot::ANY_DIRECT != 0,
        }
    };
    Description {
        id,
        types,
        outgoing: ent.out.iter().map(|e| line(id, e.p, e.o)).collect(),
        incoming: ent.inc.iter().map(|(p, s)| line(*s, *p, id)).collect(),
        labels: ent.labels.clone(),
    }
}

/// How the agent comes to believe a type: `asserted`, else the class it is inherited from
/// (`inferred from isA Cup`).
pub fn why_type(kb: &Snapshot, id: TermId, t: &TypeLine) -> String {
    if t.asserted {
        return "asserted".into();
    }
    crate::reason::explain::explain_type(kb, id, t.class)
        .and_then(|p| {
            p.premises
                .first()
                .map(|q| format!("inferred from isA {}", kb.name(q.o)))
        })
        .unwrap_or_else(|| "inferred".into())
}

/// How the agent comes to believe a relation: `asserted`, else direct or lifted, with the rule
/// and premises that give it (`direct, Inverse from cup_1 hasIn pen_a`).
pub fn why_relation(kb: &Snapshot, r: &RelationLine) -> String {
    if r.asserted {
        return "asserted".into();
    }
    let rule = crate::reason::explain::explain_fact(kb, r.s, r.p, r.o)
        .map(|p| {
            let premises: Vec<String> = p
                .premises
                .iter()
                .map(|q| match q.p {
                    Some(qp) => format!("{} {} {}", kb.name(q.s), kb.name(qp), kb.name(q.o)),
                    None => format!("{} isA {}", kb.name(q.s), kb.name(q.o)),
                })
                .collect();
            format!("{:?} from {}", p.rule, premises.join(" and "))
        })
        .unwrap_or_else(|| "inferred".into());
    let kind = if r.direct { "direct" } else { "lifted" };
    format!("{kind}, {rule}")
}
