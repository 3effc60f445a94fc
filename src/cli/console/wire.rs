//! Console values ↔ gRPC messages, for the client mode ([`super::remote`]).

use anyhow::{Context, Result};
use kbreg_core::Change;
use kbreg_core::reg::{ExprTriple, Expression, Name, RegAnswer, RegRequest};
use kbreg_core::sparql::{QueryOutcome, ResultFormat};
use kbreg_core::vocab::normalize_datatype;
use kbreg_server::service::convert::{object_pb, triple_pb};
use kbreg_server::service::pb;
use oxrdf::{BlankNode, Literal, NamedNode, NamedOrBlankNode, Term};

/// A change as a message.
pub(super) fn change_pb(c: &Change) -> pb::Change {
    use pb::change::Kind;
    let kind = match c {
        Change::Add(t) => Kind::Add(triple_pb(t)),
        Change::Remove(t) => Kind::Remove(triple_pb(t)),
        Change::Replace {
            subject,
            predicate,
            values,
        } => Kind::Replace(pb::ReplaceValues {
            subject: subject.clone(),
            predicate: predicate.clone(),
            values: values.iter().map(object_pb).collect(),
        }),
        Change::Place { subject, pose } => Kind::Place(pb::Place {
            subject: subject.clone(),
            translation: pose.translation.to_vec(),
            rotation: pose.rotation.map(|r| r.to_vec()).unwrap_or_default(),
        }),
    };
    pb::Change { kind: Some(kind) }
}

/// A REG request's options as a message.
pub(super) fn options_pb(r: &RegRequest) -> pb::RegOptions {
    pb::RegOptions {
        context: r.context.iter().map(triple_pb).collect(),
        symbols: r.symbols.clone().into_iter().collect(),
        usable_properties: r.usable.clone(),
        unusable_properties: r.costs.unusable.clone(),
        property_costs: r.costs.property_costs.clone().into_iter().collect(),
        typing_cost: Some(r.costs.typing),
        soft_difference_cost: Some(r.costs.soft_extra),
        complete: r.complete,
        language: r.language.clone().unwrap_or_default(),
        max_nodes: r.budget.max_nodes.map(|n| n as u64),
        lifted: r.lifted,
        style: match r.style.name() {
            "human" => pb::RegStyle::Human,
            "adapted" => pb::RegStyle::Adapted,
            _ => pb::RegStyle::Optimal,
        } as i32,
    }
}

/// A REG answer from its message and the version it was computed on.
pub(super) fn answer(a: pb::RegAnswer, version: u64) -> RegAnswer {
    let triples = a
        .triples
        .into_iter()
        .map(|t| {
            let p = Name::from(t.predicate);
            ExprTriple {
                concrete: [t.subject_entity.into(), p.clone(), t.object_entity.into()],
                pattern: [t.subject.into(), p, t.object.into()],
            }
        })
        .collect();
    RegAnswer {
        target: a.target.into(),
        success: a.success,
        expression: Expression {
            cost: a.cost,
            triples,
            entities: a
                .entities
                .into_iter()
                .map(|(v, e)| (v.into(), e.into()))
                .collect(),
            text: a.text,
            distractors: a.distractors.into_iter().map(Name::from).collect(),
        },
        nodes: usize::try_from(a.nodes).unwrap_or(usize::MAX),
        budget_exhausted: a.budget_exhausted,
        exhausted: a.exhausted,
        version,
        named: a.named,
    }
}

/// The text of an object: an entity's name or a literal's lexical form (as embedded mode
/// prints them).
pub(super) fn value_text(v: Option<&pb::Value>) -> String {
    match v.and_then(|v| v.kind.as_ref()) {
        Some(pb::value::Kind::Entity(e)) => e.clone(),
        Some(pb::value::Kind::Literal(l)) => l.value.clone(),
        None => String::new(),
    }
}

/// A triple as (subject, predicate, object) text.
pub(super) fn triple_text(t: &pb::Triple) -> (String, String, String) {
    (
        t.subject.clone(),
        t.predicate.clone(),
        value_text(t.object.as_ref()),
    )
}

/// An RDF term from its message (`None`: unbound).
pub(super) fn term(t: Option<&pb::Term>) -> Result<Option<Term>> {
    use pb::term::Kind;
    Ok(match t.and_then(|t| t.kind.as_ref()) {
        None => None,
        Some(Kind::Iri(i)) => Some(NamedNode::new(i.as_str())?.into()),
        Some(Kind::BlankNode(b)) => Some(BlankNode::new(b.as_str())?.into()),
        Some(Kind::Literal(l)) => Some(
            if !l.language.is_empty() {
                Literal::new_language_tagged_literal(&l.value, &l.language)?
            } else if l.datatype.is_empty() {
                Literal::new_simple_literal(&l.value)
            } else {
                let dt = NamedNode::new(normalize_datatype(&l.datatype))?;
                Literal::new_typed_literal(&l.value, dt)
            }
            .into(),
        ),
    })
}

/// The typed answer of a query, back as the library's outcome (for the table).
pub(super) fn outcome(r: pb::QueryResponse) -> Result<QueryOutcome> {
    use pb::query_response::Result as R;
    match r.result.context("the server sent no result")? {
        R::Boolean(b) => Ok(QueryOutcome::Boolean(b)),
        R::Solutions(s) => {
            let rows = s
                .rows
                .iter()
                .map(|row| row.values.iter().map(|v| term(Some(v))).collect())
                .collect::<Result<_>>()?;
            Ok(QueryOutcome::Solutions {
                variables: s.variables,
                rows,
            })
        }
        R::Graph(g) => {
            let mut triples = Vec::with_capacity(g.triples.len());
            for t in &g.triples {
                let s = match term(t.subject.as_ref())? {
                    Some(Term::NamedNode(n)) => NamedOrBlankNode::from(n),
                    Some(Term::BlankNode(b)) => NamedOrBlankNode::from(b),
                    _ => anyhow::bail!("a triple's subject is not an IRI or a blank node"),
                };
                let Some(Term::NamedNode(p)) = term(t.predicate.as_ref())? else {
                    anyhow::bail!("a triple's predicate is not an IRI");
                };
                let o = term(t.object.as_ref())?.context("a triple without an object")?;
                triples.push(oxrdf::Triple::new(s, p, o));
            }
            Ok(QueryOutcome::Graph(triples))
        }
    }
}

/// A result format as the API names it (the table is the typed answer).
pub(super) fn format_pb(f: ResultFormat) -> pb::ResultFormat {
    use pb::ResultFormat as F;
    match f {
        ResultFormat::Json => F::Json,
        ResultFormat::Xml => F::Xml,
        ResultFormat::Csv => F::Csv,
        ResultFormat::Tsv => F::Tsv,
        ResultFormat::Turtle => F::Turtle,
        ResultFormat::NTriples => F::NTriples,
        ResultFormat::Table => F::Unspecified,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kbreg_core::Triple;

    fn literal(value: &str, datatype: &str, language: &str) -> pb::Term {
        pb::Term {
            kind: Some(pb::term::Kind::Literal(pb::Literal {
                value: value.into(),
                datatype: datatype.into(),
                language: language.into(),
            })),
            name: String::new(),
        }
    }

    #[test]
    fn terms_come_back_as_the_library_wrote_them() {
        let t = term(Some(&literal("5", "xsd:int", ""))).unwrap().unwrap();
        assert_eq!(
            t.to_string(),
            "\"5\"^^<http://www.w3.org/2001/XMLSchema#int>"
        );
        let t = term(Some(&literal("cube", "", "en"))).unwrap().unwrap();
        assert_eq!(t.to_string(), "\"cube\"@en");
        let t = term(Some(&literal("a", "xsd:string", "")))
            .unwrap()
            .unwrap();
        assert_eq!(t.to_string(), "\"a\"");
        assert_eq!(term(Some(&pb::Term::default())).unwrap(), None);
        let bad = pb::Term {
            kind: Some(pb::term::Kind::Iri("not an iri".into())),
            name: String::new(),
        };
        assert!(term(Some(&bad)).is_err());
    }

    #[test]
    fn changes_and_answers_cross_the_wire() {
        let c = change_pb(&Change::Add(Triple::new("C1", "isOnTopOf", "C2")));
        let Some(pb::change::Kind::Add(t)) = c.kind else {
            panic!("an add");
        };
        assert_eq!(
            triple_text(&t),
            ("C1".into(), "isOnTopOf".into(), "C2".into())
        );
        let a = answer(
            pb::RegAnswer {
                target: "C1".into(),
                success: true,
                cost: 2.0,
                triples: vec![pb::ExpressionTriple {
                    subject: "?0".into(),
                    predicate: "hasColor".into(),
                    object: "green".into(),
                    subject_entity: "C1".into(),
                    object_entity: "green".into(),
                }],
                ..Default::default()
            },
            7,
        );
        assert_eq!(a.version, 7);
        assert_eq!(
            a.expression.triples[0].concrete,
            ["C1", "hasColor", "green"]
        );
    }
}
