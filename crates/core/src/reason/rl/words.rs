//! The OWL, RDF(S) and SWRL vocabulary the OWL 2 RL rules and SWRL read, by term id.

use crate::vocab::{Interner, OWL, RDF, RDFS, TermData, TermId};
use rustc_hash::FxHashMap;

/// The SWRL namespace.
pub(crate) const SWRL: &str = "http://www.w3.org/2003/11/swrl#";
/// The SWRL built-ins' namespace.
pub(crate) const SWRLB: &str = "http://www.w3.org/2003/11/swrlb#";

/// A vocabulary term the rules read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum W {
    Type,
    First,
    Rest,
    Nil,
    SubClassOf,
    Domain,
    Range,
    Literal,
    EquivalentClass,
    EquivalentProperty,
    IntersectionOf,
    UnionOf,
    ComplementOf,
    OneOf,
    OnProperty,
    SomeValuesFrom,
    AllValuesFrom,
    HasValue,
    HasSelf,
    MaxCardinality,
    MaxQualifiedCardinality,
    MinCardinality,
    MinQualifiedCardinality,
    Cardinality,
    QualifiedCardinality,
    OnClass,
    OnDataRange,
    DisjointWith,
    AllDisjointClasses,
    Members,
    DistinctMembers,
    PropertyDisjointWith,
    AllDisjointProperties,
    HasKey,
    SameAs,
    DifferentFrom,
    AllDifferent,
    NegativePropertyAssertion,
    SourceIndividual,
    AssertionProperty,
    TargetIndividual,
    TargetValue,
    FunctionalProperty,
    InverseFunctionalProperty,
    IrreflexiveProperty,
    AsymmetricProperty,
    Thing,
    Nothing,
    DatatypeComplementOf,
    OnDatatype,
    DisjointUnionOf,
    Imp,
    Body,
    Head,
    ClassAtom,
    IndividualPropertyAtom,
    DatavaluedPropertyAtom,
    BuiltinAtom,
    SameIndividualAtom,
    DifferentIndividualsAtom,
    DataRangeAtom,
    ClassPredicate,
    PropertyPredicate,
    Argument1,
    Argument2,
    Arguments,
    Builtin,
    DataRange,
    Variable,
    Equal,
    NotEqual,
    LessThan,
    LessThanOrEqual,
    GreaterThan,
    GreaterThanOrEqual,
}

/// Every term with its namespace and local name.
const TERMS: &[(W, &str, &str)] = &[
    (W::Type, RDF, "type"),
    (W::First, RDF, "first"),
    (W::Rest, RDF, "rest"),
    (W::Nil, RDF, "nil"),
    (W::SubClassOf, RDFS, "subClassOf"),
    (W::Domain, RDFS, "domain"),
    (W::Range, RDFS, "range"),
    (W::Literal, RDFS, "Literal"),
    (W::EquivalentClass, OWL, "equivalentClass"),
    (W::EquivalentProperty, OWL, "equivalentProperty"),
    (W::IntersectionOf, OWL, "intersectionOf"),
    (W::UnionOf, OWL, "unionOf"),
    (W::ComplementOf, OWL, "complementOf"),
    (W::OneOf, OWL, "oneOf"),
    (W::OnProperty, OWL, "onProperty"),
    (W::SomeValuesFrom, OWL, "someValuesFrom"),
    (W::AllValuesFrom, OWL, "allValuesFrom"),
    (W::HasValue, OWL, "hasValue"),
    (W::HasSelf, OWL, "hasSelf"),
    (W::MaxCardinality, OWL, "maxCardinality"),
    (W::MaxQualifiedCardinality, OWL, "maxQualifiedCardinality"),
    (W::MinCardinality, OWL, "minCardinality"),
    (W::MinQualifiedCardinality, OWL, "minQualifiedCardinality"),
    (W::Cardinality, OWL, "cardinality"),
    (W::QualifiedCardinality, OWL, "qualifiedCardinality"),
    (W::OnClass, OWL, "onClass"),
    (W::OnDataRange, OWL, "onDataRange"),
    (W::DisjointWith, OWL, "disjointWith"),
    (W::AllDisjointClasses, OWL, "AllDisjointClasses"),
    (W::Members, OWL, "members"),
    (W::DistinctMembers, OWL, "distinctMembers"),
    (W::PropertyDisjointWith, OWL, "propertyDisjointWith"),
    (W::AllDisjointProperties, OWL, "AllDisjointProperties"),
    (W::HasKey, OWL, "hasKey"),
    (W::SameAs, OWL, "sameAs"),
    (W::DifferentFrom, OWL, "differentFrom"),
    (W::AllDifferent, OWL, "AllDifferent"),
    (
        W::NegativePropertyAssertion,
        OWL,
        "NegativePropertyAssertion",
    ),
    (W::SourceIndividual, OWL, "sourceIndividual"),
    (W::AssertionProperty, OWL, "assertionProperty"),
    (W::TargetIndividual, OWL, "targetIndividual"),
    (W::TargetValue, OWL, "targetValue"),
    (W::FunctionalProperty, OWL, "FunctionalProperty"),
    (
        W::InverseFunctionalProperty,
        OWL,
        "InverseFunctionalProperty",
    ),
    (W::IrreflexiveProperty, OWL, "IrreflexiveProperty"),
    (W::AsymmetricProperty, OWL, "AsymmetricProperty"),
    (W::Thing, OWL, "Thing"),
    (W::Nothing, OWL, "Nothing"),
    (W::DatatypeComplementOf, OWL, "datatypeComplementOf"),
    (W::OnDatatype, OWL, "onDatatype"),
    (W::DisjointUnionOf, OWL, "disjointUnionOf"),
    (W::Imp, SWRL, "Imp"),
    (W::Body, SWRL, "body"),
    (W::Head, SWRL, "head"),
    (W::ClassAtom, SWRL, "ClassAtom"),
    (W::IndividualPropertyAtom, SWRL, "IndividualPropertyAtom"),
    (W::DatavaluedPropertyAtom, SWRL, "DatavaluedPropertyAtom"),
    (W::BuiltinAtom, SWRL, "BuiltinAtom"),
    (W::SameIndividualAtom, SWRL, "SameIndividualAtom"),
    (
        W::DifferentIndividualsAtom,
        SWRL,
        "DifferentIndividualsAtom",
    ),
    (W::DataRangeAtom, SWRL, "DataRangeAtom"),
    (W::ClassPredicate, SWRL, "classPredicate"),
    (W::PropertyPredicate, SWRL, "propertyPredicate"),
    (W::Argument1, SWRL, "argument1"),
    (W::Argument2, SWRL, "argument2"),
    (W::Arguments, SWRL, "arguments"),
    (W::Builtin, SWRL, "builtin"),
    (W::DataRange, SWRL, "dataRange"),
    (W::Variable, SWRL, "Variable"),
    (W::Equal, SWRLB, "equal"),
    (W::NotEqual, SWRLB, "notEqual"),
    (W::LessThan, SWRLB, "lessThan"),
    (W::LessThanOrEqual, SWRLB, "lessThanOrEqual"),
    (W::GreaterThan, SWRLB, "greaterThan"),
    (W::GreaterThanOrEqual, SWRLB, "greaterThanOrEqual"),
];

/// The vocabulary's terms in one world: the ids of those interned.
#[derive(Debug, Clone, Default)]
pub(crate) struct Words {
    by_id: FxHashMap<TermId, W>,
    ids: FxHashMap<W, TermId>,
}

impl Words {
    /// The terms `terms` has interned (none is interned here).
    pub(crate) fn of(terms: &Interner) -> Words {
        let mut words = Words::default();
        for (w, ns, name) in TERMS {
            let iri = TermData::Iri(format!("{ns}{name}").into());
            if let Some(id) = terms.find(&iri) {
                words.by_id.insert(id, *w);
                words.ids.insert(*w, id);
            }
        }
        words
    }

    /// The vocabulary term of an id.
    #[inline]
    pub(crate) fn word(&self, id: TermId) -> Option<W> {
        self.by_id.get(&id).copied()
    }

    /// The id of a vocabulary term, when interned.
    #[inline]
    pub(crate) fn id(&self, w: W) -> Option<TermId> {
        self.ids.get(&w).copied()
    }
}

/// The full IRI of a vocabulary term.
pub(crate) fn iri(w: W) -> String {
    let (_, ns, name) = TERMS
        .iter()
        .find(|(x, ..)| *x == w)
        .expect("every term is listed");
    format!("{ns}{name}")
}

/// True when a triple kept as asserted (`s p o`, by IRI) is part of an axiom the rules read
/// from the schema (a class expression, domain or range, an equivalence, a characteristic, a
/// key, a list cell, a SWRL rule): changing it rebuilds the agent's rules. Facts about
/// individuals (`owl:sameAs`, `rdf:type` of an expression) are not.
pub(crate) fn is_schema_triple(p: &str, o: Option<&str>) -> bool {
    let local = |iri: &str, ns: &str| iri.strip_prefix(ns).map(str::to_string);
    if p == format!("{RDF}type") {
        return o.is_some_and(|o| {
            o.starts_with(SWRL)
                || local(o, OWL).is_some_and(|n| {
                    matches!(
                        n.as_str(),
                        "FunctionalProperty" | "InverseFunctionalProperty"
                    )
                })
        });
    }
    if p.starts_with(SWRL) {
        return true;
    }
    if let Some(n) = local(p, RDF) {
        return matches!(n.as_str(), "first" | "rest");
    }
    if let Some(n) = local(p, RDFS) {
        return matches!(n.as_str(), "domain" | "range" | "subClassOf");
    }
    local(p, OWL).is_some_and(|n| {
        matches!(
            n.as_str(),
            "equivalentClass"
                | "equivalentProperty"
                | "intersectionOf"
                | "unionOf"
                | "complementOf"
                | "oneOf"
                | "onProperty"
                | "someValuesFrom"
                | "allValuesFrom"
                | "hasValue"
                | "hasSelf"
                | "maxCardinality"
                | "maxQualifiedCardinality"
                | "minCardinality"
                | "minQualifiedCardinality"
                | "cardinality"
                | "qualifiedCardinality"
                | "onClass"
                | "onDataRange"
                | "hasKey"
                | "datatypeComplementOf"
                | "onDatatype"
                | "withRestrictions"
        )
    })
}
