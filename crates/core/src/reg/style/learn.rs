//! What a description tells of its speaker: for each feature of the target (and of each
//! landmark it names), whether it was said, with the feature's keys. The same features and
//! situations as the ones the human styles decide on (see [`super::features`]), so that what is
//! learned is what is used.

use super::features::{Feature, features};
use super::model::{Observation, Role, keys};
use crate::kb::change::{Triple, Value};
use crate::kb::snapshot::Snapshot;
use crate::reg::RegError;
use crate::reg::index::RegIndex;
use crate::vocab::{TermData, TermId};
use std::collections::BTreeMap;

/// A description as facts of the speaker's beliefs: the target, and every `(s p o)` said of it
/// or of its landmarks (variables bound; types left out: the type is always said).
#[derive(Debug, Clone, PartialEq)]
pub struct Said {
    /// The entity described.
    pub target: TermId,
    /// The facts said.
    pub facts: Vec<[TermId; 3]>,
}

impl Said {
    /// A description given by names, as REG answers and the interpreter reads them: triples
    /// with variables (`?0` is the target) or constants, and the entity of each variable
    /// (`?0` may be left out). The typing triples are read for nothing, and so is a literal
    /// no belief holds (it is no feature of anything); a property or entity the beliefs do
    /// not know is an error.
    pub fn from_triples(
        kb: &Snapshot,
        target: &str,
        triples: &[Triple],
        bindings: &BTreeMap<String, String>,
    ) -> Result<Said, RegError> {
        let target_id = kb.require(target)?;
        let entity = |name: &str| -> Result<TermId, RegError> {
            if name == "?0" {
                return Ok(target_id);
            }
            if name.starts_with('?') {
                let bound = bindings
                    .get(name)
                    .ok_or_else(|| RegError::Invalid(format!("variable `{name}` has no entity")))?;
                return Ok(kb.require(bound)?);
            }
            Ok(kb.require(name)?)
        };
        let mut facts = Vec::new();
        for t in triples {
            let p = t.predicate.as_str();
            if p == "isA" || p == "a" || p == "rdf:type" {
                continue;
            }
            let pid = kb
                .find(p)
                .filter(|q| kb.schema().is_property(*q))
                .ok_or_else(|| RegError::Invalid(format!("unknown property `{p}`")))?;
            let o = match &t.object {
                Value::Entity(o) => entity(o)?,
                Value::Literal(l) => match kb.terms().find(&TermData::Literal(l.clone())) {
                    Some(o) => o,
                    None => continue,
                },
            };
            facts.push([entity(&t.subject)?, pid, o]);
        }
        Ok(Said {
            target: target_id,
            facts,
        })
    }

    /// True when the description says feature `f` of `e`: the fact itself, on its property
    /// or a super-property, or its inverse.
    fn says(&self, kb: &Snapshot, e: TermId, f: &Feature) -> bool {
        let schema = kb.schema();
        let mirrors: &[TermId] = schema
            .property(f.p)
            .map_or(&[], |i| i.effective_inverses.as_slice());
        let symmetric = schema.property(f.p).is_some_and(|i| i.symmetric);
        self.facts.iter().any(|&[s, q, o]| {
            (s == e && o == f.o && (q == f.p || schema.is_sub_property(f.p, q)))
                || (s == f.o
                    && o == e
                    && (mirrors
                        .iter()
                        .any(|m| *m == q || schema.is_sub_property(*m, q))
                        || (symmetric && q == f.p)))
        })
    }
}

/// The observations of one description on the speaker's beliefs (`usable`: the properties a
/// description may use): every feature of the target, and of each landmark of a relation it
/// said.
pub fn observe(
    kb: &Snapshot,
    index: &RegIndex,
    usable: &rustc_hash::FxHashMap<TermId, f64>,
    said: &Said,
) -> Vec<Observation> {
    let t = said.target;
    let mut out = Vec::new();
    for f in features(kb, index, usable, t, None).items {
        let used = said.says(kb, t, &f);
        let role = if f.is_relation() {
            Role::Relation
        } else {
            Role::Target
        };
        out.push(Observation {
            keys: keys(kb, role, &f),
            used,
        });
        if used && f.is_relation() {
            for g in features(kb, index, usable, f.o, Some(t))
                .items
                .iter()
                .filter(|g| !g.is_relation())
            {
                out.push(Observation {
                    keys: keys(kb, Role::Landmark, g),
                    used: said.says(kb, f.o, g),
                });
            }
        }
    }
    out
}
