//! Protocol messages ↔ library types. A decoding error is an `INVALID_ARGUMENT` naming the
//! field by its path in the request (`options.context[2].predicate`).

use super::error::invalid;
use super::pb;
use kbreg_core::reg::style::Style;
use kbreg_core::reg::{Budget, RegAnswer, RegRequest};
use kbreg_core::vocab::{Literal, RDF, TermData, XSD, normalize_datatype};
use kbreg_core::{Agent, Change, Snapshot, TermId, Triple, Value};
use tonic::Status;

/// A required string field.
fn required<'a>(s: &'a str, field: &str) -> Result<&'a str, Status> {
    if s.trim().is_empty() {
        Err(invalid(field, "is empty"))
    } else {
        Ok(s.trim())
    }
}

/// A literal.
pub fn literal(l: &pb::Literal) -> Literal {
    if !l.language.is_empty() {
        return Literal {
            value: l.value.as_str().into(),
            datatype: format!("{RDF}langString").into(),
            lang: Some(l.language.to_lowercase().into()),
        };
    }
    match l.datatype.trim() {
        "" => Literal::string(&l.value),
        dt => Literal::typed(&l.value, &normalize_datatype(dt)),
    }
}

/// The object of a triple.
pub fn value(v: Option<&pb::Value>, field: &str) -> Result<Value, Status> {
    match v.and_then(|v| v.kind.as_ref()) {
        None => Err(invalid(field, "is missing (set `entity` or `literal`)")),
        Some(pb::value::Kind::Entity(e)) => {
            Ok(Value::entity(required(e, &format!("{field}.entity"))?))
        }
        Some(pb::value::Kind::Literal(l)) => Ok(Value::Literal(literal(l))),
    }
}

/// A triple.
pub fn triple(t: &pb::Triple, field: &str) -> Result<Triple, Status> {
    Ok(Triple::with_value(
        required(&t.subject, &format!("{field}.subject"))?,
        required(&t.predicate, &format!("{field}.predicate"))?,
        value(t.object.as_ref(), &format!("{field}.object"))?,
    ))
}

/// The triples of a repeated field (`field[i]` names a bad one).
pub fn triples(ts: &[pb::Triple], field: &str) -> Result<Vec<Triple>, Status> {
    ts.iter()
        .enumerate()
        .map(|(i, t)| triple(t, &format!("{field}[{i}]")))
        .collect()
}

/// A triple's object, as a message.
pub fn object_pb(v: &Value) -> pb::Value {
    let kind = match v {
        Value::Entity(e) => pb::value::Kind::Entity(e.clone()),
        Value::Literal(l) => pb::value::Kind::Literal(literal_pb(l)),
    };
    pb::Value { kind: Some(kind) }
}

/// A triple, as a message.
pub fn triple_pb(t: &Triple) -> pb::Triple {
    pb::Triple {
        subject: t.subject.clone(),
        predicate: t.predicate.clone(),
        object: Some(object_pb(&t.object)),
    }
}

/// One change of a batch.
pub fn change(c: &pb::Change, field: &str) -> Result<Change, Status> {
    use pb::change::Kind;
    match &c.kind {
        None => Err(invalid(
            field,
            "is empty (set `add`, `remove`, `replace` or `place`)",
        )),
        Some(Kind::Add(t)) => Ok(Change::Add(triple(t, &format!("{field}.add"))?)),
        Some(Kind::Remove(t)) => Ok(Change::Remove(triple(t, &format!("{field}.remove"))?)),
        Some(Kind::Replace(r)) => {
            let f = format!("{field}.replace");
            let values = r
                .values
                .iter()
                .enumerate()
                .map(|(i, v)| value(Some(v), &format!("{f}.values[{i}]")))
                .collect::<Result<_, _>>()?;
            Ok(Change::Replace {
                subject: required(&r.subject, &format!("{f}.subject"))?.to_string(),
                predicate: required(&r.predicate, &format!("{f}.predicate"))?.to_string(),
                values,
            })
        }
        Some(Kind::Place(p)) => place(p, &format!("{field}.place")),
    }
}

/// A `Place` change: three numbers of translation, four or none of rotation, all finite.
fn place(p: &pb::Place, field: &str) -> Result<Change, Status> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let translation: [f64; 3] = p
        .translation
        .as_slice()
        .try_into()
        .ok()
        .filter(|t: &[f64; 3]| finite(t))
        .ok_or_else(|| {
            invalid(
                &format!("{field}.translation"),
                "must be three finite numbers",
            )
        })?;
    let rotation = match p.rotation.as_slice() {
        [] => None,
        r => Some(
            <[f64; 4]>::try_from(r)
                .ok()
                .filter(|q| finite(q))
                .ok_or_else(|| {
                    invalid(
                        &format!("{field}.rotation"),
                        "must be four finite numbers (x y z w), or none",
                    )
                })?,
        ),
    };
    Ok(Change::Place {
        subject: required(&p.subject, &format!("{field}.subject"))?.to_string(),
        pose: kbreg_core::PoseChange {
            translation,
            rotation,
        },
    })
}

/// A batch of changes sent as `field`.
pub fn changes(cs: &[pb::Change], field: &str) -> Result<Vec<Change>, Status> {
    cs.iter()
        .enumerate()
        .map(|(i, c)| change(c, &format!("{field}[{i}]")))
        .collect()
}

/// A REG request for `target` with the options sent as `field` (absent: the defaults), the
/// search bounded by `budget` (the call's deadline and cancellation, the server's node limit).
pub fn reg_request(
    target: &str,
    options: Option<&pb::RegOptions>,
    field: &str,
    budget: Budget,
) -> Result<RegRequest, Status> {
    let mut req = RegRequest::new(target);
    req.budget = budget;
    let Some(o) = options else {
        return Ok(req);
    };
    for (i, t) in o.context.iter().enumerate() {
        req.context
            .push(triple(t, &format!("{field}.context[{i}]"))?);
    }
    for (var, entity) in &o.symbols {
        let entity = required(entity, &format!("{field}.symbols[{var}]"))?;
        req.symbols.insert(var.clone(), entity.to_string());
    }
    req.usable = o.usable_properties.clone();
    req.costs.unusable = o.unusable_properties.clone();
    req.costs.property_costs = o
        .property_costs
        .iter()
        .map(|(p, c)| (p.clone(), *c))
        .collect();
    req.costs.typing = o.typing_cost.unwrap_or(req.costs.typing);
    req.costs.soft_extra = o.soft_difference_cost.unwrap_or(req.costs.soft_extra);
    req.complete = o.complete;
    req.language = Some(o.language.clone()).filter(|l| !l.is_empty());
    // the client may ask for less than the server's node limit, never more
    if let Some(n) = o.max_nodes {
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        req.budget.max_nodes = Some(req.budget.max_nodes.map_or(n, |limit| limit.min(n)));
    }
    req.lifted = o.lifted;
    req.style = match pb::RegStyle::try_from(o.style) {
        Ok(pb::RegStyle::Optimal) => Style::Optimal,
        Ok(pb::RegStyle::Human) => Style::human(),
        Ok(pb::RegStyle::Adapted) => Style::Adapted,
        Err(_) => {
            return Err(Status::invalid_argument(format!(
                "{field}.style: unknown style {}",
                o.style
            )));
        }
    };
    Ok(req)
}

/// A literal, as sent back.
pub fn literal_pb(l: &Literal) -> pb::Literal {
    let datatype = l
        .datatype
        .strip_prefix(XSD)
        .map_or_else(|| l.datatype.to_string(), |local| format!("xsd:{local}"));
    pb::Literal {
        value: l.value.to_string(),
        datatype: if l.lang.is_some() {
            String::new()
        } else {
            datatype
        },
        language: l.lang.as_deref().unwrap_or_default().to_string(),
    }
}

/// A term of a snapshot as a value: its local name, or the literal.
pub fn value_pb(kb: &Snapshot, id: TermId) -> pb::Value {
    let kind = match kb.terms().get(id) {
        TermData::Literal(l) => pb::value::Kind::Literal(literal_pb(&l)),
        _ => pb::value::Kind::Entity(kb.unique_name(id)),
    };
    pb::Value { kind: Some(kind) }
}

/// An entity object, as sent back.
pub fn entity_pb(name: &str) -> Option<pb::Value> {
    Some(pb::Value {
        kind: Some(pb::value::Kind::Entity(name.to_string())),
    })
}

/// A REG answer (a brief one has no triples, entities or text: see `RegRequest::brief`).
pub fn answer_pb(a: &RegAnswer) -> pb::RegAnswer {
    let e = &a.expression;
    let name = |n: &kbreg_core::reg::Name| n.as_str().to_owned();
    pb::RegAnswer {
        target: name(&a.target),
        success: a.success,
        cost: e.cost,
        triples: e
            .triples
            .iter()
            .map(|t| pb::ExpressionTriple {
                subject: name(&t.pattern[0]),
                predicate: name(&t.pattern[1]),
                object: name(&t.pattern[2]),
                subject_entity: name(&t.concrete[0]),
                object_entity: name(&t.concrete[2]),
            })
            .collect(),
        entities: e.entities.iter().map(|(k, v)| (name(k), name(v))).collect(),
        text: e.text.clone(),
        distractors: if a.success {
            Vec::new()
        } else {
            e.distractors.iter().map(name).collect()
        },
        nodes: a.nodes as u64,
        budget_exhausted: a.budget_exhausted,
        exhausted: a.exhausted,
        named: a.named,
    }
}

/// What an agent is, now.
pub fn agent_info(agent: &Agent) -> pb::AgentInfo {
    let snap = agent.snapshot();
    pb::AgentInfo {
        name: agent.name().to_string(),
        version: snap.version(),
        asserted_facts: snap.asserted_count() as u64,
        visible_facts: snap.visible_count() as u64,
        language: snap.language().to_string(),
        profile: snap.profile().name().to_string(),
        habit_descriptions: snap.habits().descriptions,
    }
}

/// What a profile beyond `core` read of a snapshot's schema and found inconsistent (`None`
/// in `core`).
pub fn reasoning(kb: &kbreg_core::Snapshot) -> Option<pb::Reasoning> {
    let read = kb.schema().read_axioms()?;
    let counts = |m: &std::collections::BTreeMap<String, usize>| {
        m.iter().map(|(k, n)| (k.clone(), *n as u64)).collect()
    };
    let inconsistencies = kbreg_core::reason::rl::clash::inconsistencies(kb, 100)
        .into_iter()
        .map(|c| pb::Inconsistency {
            rule: c.rule.to_string(),
            message: c.message,
        })
        .collect();
    Some(pb::Reasoning {
        profile: kb.profile().name().to_string(),
        used: counts(&read.used),
        left_out: counts(&read.left_out),
        inconsistencies,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lit(value: &str, datatype: &str, language: &str) -> pb::Literal {
        pb::Literal {
            value: value.into(),
            datatype: datatype.into(),
            language: language.into(),
        }
    }

    #[test]
    fn literals_normalise_their_datatype() {
        assert_eq!(
            literal(&lit("5", "xsd:int", "")),
            Literal::typed("5", &format!("{XSD}int"))
        );
        assert_eq!(
            literal(&lit("5", &format!("{XSD}int"), "")),
            Literal::typed("5", &format!("{XSD}int"))
        );
        assert_eq!(literal(&lit("a", "", "")), Literal::string("a"));
        assert_eq!(literal(&lit("a", "", "EN")).lang.as_deref(), Some("en"));
        let back = literal_pb(&literal(&lit("5", "int", "")));
        assert_eq!(back.datatype, "xsd:int");
    }

    #[test]
    fn errors_name_the_field() {
        let c = pb::Change {
            kind: Some(pb::change::Kind::Add(pb::Triple {
                subject: "a".into(),
                predicate: " ".into(),
                object: entity_pb("b"),
            })),
        };
        let e = changes(&[c.clone(), c], "overlay.changes").unwrap_err();
        assert_eq!(e.code(), tonic::Code::InvalidArgument);
        assert_eq!(e.message(), "overlay.changes[0].add.predicate: is empty");
        let o = pb::RegOptions {
            context: vec![pb::Triple {
                subject: "?0".into(),
                predicate: "isOnTopOf".into(),
                object: None,
            }],
            ..Default::default()
        };
        let e = reg_request("x", Some(&o), "options", Budget::default()).unwrap_err();
        assert_eq!(
            e.message(),
            "options.context[0].object: is missing (set `entity` or `literal`)"
        );
    }

    #[test]
    fn the_style_is_read_and_an_unknown_one_refused() {
        let with = |style: i32| pb::RegOptions {
            style,
            ..Default::default()
        };
        let req = |style| reg_request("x", Some(&with(style)), "options", Budget::default());
        assert_eq!(req(0).unwrap().style, Style::Optimal);
        assert_eq!(req(1).unwrap().style, Style::human());
        assert_eq!(req(2).unwrap().style, Style::Adapted);
        for bad in [3, 7] {
            let e = req(bad).unwrap_err();
            assert_eq!(e.code(), tonic::Code::InvalidArgument);
            assert!(
                e.message().starts_with("options.style: "),
                "{}",
                e.message()
            );
        }
    }
}
