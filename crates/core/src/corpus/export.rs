//! An agent's *asserted* beliefs as Turtle: the schema axioms, the types, the relations and
//! the labels it was given (nothing inferred), under the naming policy (`:NAME` is
//! `http://kbreg.org/onto#NAME`). Loading the output gives the same knowledge base again: the
//! same asserted and inferred facts, and the same REG answers.
//!
//! The document opens with one declaration per term (`a owl:Class`, `a owl:ObjectProperty`,
//! `a owl:NamedIndividual`…) in the order the agent's world first met the terms. A reload
//! therefore numbers the terms in the same relative order, and REG — whose ties break on the
//! order in which candidates are generated, which follows the term numbering — gives the same
//! expression even where two are equally cheap. Then come the class axioms, the property
//! axioms and the individuals, each subject in that same order.

use super::turtle::{Doc, Section, Statement, Term, label, rdf_type, rdfs_label};
use crate::kb::schema::PropertyKind;
use crate::kb::snapshot::Snapshot;
use crate::vocab::{OWL, RDFS, TermData, TermId};
use rustc_hash::FxHashSet;

/// The asserted statements of a snapshot as a Turtle document (no header).
pub fn export(kb: &Snapshot) -> Doc {
    export_beyond(kb, None)
}

/// The asserted statements of `kb` that `base` does not have (all of them when `base` is
/// `None`). With `base` the common ground loaded alone and `kb` the common ground plus a
/// scene, the result holds the scene's own part: loading `export(base)` then this gives `kb`.
pub fn export_beyond(kb: &Snapshot, base: Option<&Snapshot>) -> Doc {
    let mut doc = full(kb);
    if let Some(base) = base {
        let known: FxHashSet<Statement> = full(base).statements().cloned().collect();
        for section in &mut doc.sections {
            section.statements.retain(|s| !known.contains(s));
        }
    }
    doc
}

fn name_of(kb: &Snapshot, id: TermId) -> Option<String> {
    match kb.terms().get(id) {
        TermData::Name(n) => Some(n.to_string()),
        TermData::Literal(_) => None,
    }
}

fn object_of(kb: &Snapshot, id: TermId) -> Term {
    match kb.terms().get(id) {
        TermData::Name(n) => Term::Name(n.to_string()),
        TermData::Literal(l) => Term::Literal(l),
    }
}

fn full(kb: &Snapshot) -> Doc {
    let schema = kb.schema();
    let ax = schema.axioms();
    let mut declarations = Vec::new();
    let mut classes = Vec::new();
    let mut properties = Vec::new();
    let mut individuals = Vec::new();
    let mut others = Vec::new();
    let kinds = |id: TermId| {
        [PropertyKind::Object, PropertyKind::Data]
            .into_iter()
            .filter(move |k| ax.properties.contains(&(id, *k)))
    };
    for raw in 0..kb.terms().len() {
        let id = TermId::from_index(raw);
        let Some(name) = name_of(kb, id) else {
            continue;
        };
        let entity = kb.entity(id);
        let is_class = ax.classes.contains(&id);
        let is_property = kinds(id).next().is_some();
        if is_class {
            declarations.push(Statement::declared(&name, OWL, "Class"));
        }
        for k in kinds(id) {
            let what = match k {
                PropertyKind::Object => "ObjectProperty",
                PropertyKind::Data => "DatatypeProperty",
            };
            declarations.push(Statement::declared(&name, OWL, what));
        }
        if ax.symmetric.contains(&id) {
            declarations.push(Statement::declared(&name, OWL, "SymmetricProperty"));
        }
        if ax.transitive.contains(&id) {
            declarations.push(Statement::declared(&name, OWL, "TransitiveProperty"));
        }
        if entity.individual {
            declarations.push(Statement::declared(&name, OWL, "NamedIndividual"));
        }
        let labels = entity
            .labels
            .iter()
            .map(|l| Statement::new(&name, rdfs_label(), label(&l.text, &l.lang)));
        let is_schema_class = is_class || schema.is_class(id);
        let is_schema_property = is_property || schema.is_property(id);
        for (_, sup) in ax
            .sub_classes
            .range((id, TermId(0))..=(id, TermId(u32::MAX)))
        {
            classes.push(Statement::new(
                &name,
                Term::vocab(RDFS, "subClassOf"),
                object_of(kb, *sup),
            ));
        }
        for (_, sup) in ax
            .sub_properties
            .range((id, TermId(0))..=(id, TermId(u32::MAX)))
        {
            properties.push(Statement::new(
                &name,
                Term::vocab(RDFS, "subPropertyOf"),
                object_of(kb, *sup),
            ));
        }
        for (_, inv) in ax.inverses.range((id, TermId(0))..=(id, TermId(u32::MAX))) {
            properties.push(Statement::new(
                &name,
                Term::vocab(OWL, "inverseOf"),
                object_of(kb, *inv),
            ));
        }
        for (_, chain) in ax.chains.iter().filter(|(p, _)| *p == id) {
            let links = chain.iter().filter_map(|l| name_of(kb, *l)).collect();
            properties.push(Statement::new(
                &name,
                Term::vocab(OWL, "propertyChainAxiom"),
                Term::List(links),
            ));
        }
        for c in &entity.asserted_types {
            individuals.push(Statement::new(&name, rdf_type(), object_of(kb, *c)));
        }
        for e in entity.out.iter().filter(|e| e.asserted()) {
            individuals.push(Statement::new(
                &name,
                object_of(kb, e.p),
                object_of(kb, e.o),
            ));
        }
        if is_schema_class {
            classes.extend(labels);
        } else if is_schema_property {
            properties.extend(labels);
        } else if entity.individual {
            individuals.extend(labels);
        } else {
            others.extend(labels);
        }
    }
    let section = |title: &str, statements| Section {
        title: title.to_string(),
        statements,
    };
    Doc {
        header: Vec::new(),
        sections: vec![
            section(
                "Declarations, in the order the source introduced the terms (a reload numbers\n\
                 the terms in the same order, which keeps REG's tie-breaking).",
                declarations,
            ),
            section("Class axioms and labels.", classes),
            section("Property axioms and labels.", properties),
            section(
                "Individuals: asserted types, relations and labels.",
                individuals,
            ),
            section("Other labelled terms.", others),
        ],
    }
}
