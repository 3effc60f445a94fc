//! The axioms the OWL 2 RL rules read, from the triples the loader keeps as asserted (class
//! expressions, domain and range, equivalences, characteristics, keys, SWRL rules), indexed
//! the way the per-fact rules look them up. Read once per schema: a change to one of these
//! triples rebuilds them and re-materialises the agent, as a schema change does.

use super::swrl::{self, SwrlRules};
use super::words::{W, Words};
use crate::kb::schema::{PropertyKind, Schema};
use crate::kb::snapshot::Snapshot;
use crate::reason::profile::{Profile, Rules};
use crate::vocab::{RDF, RDFS, TermData, TermId, XSD};
use rustc_hash::{FxHashMap, FxHashSet};
use std::collections::BTreeMap;

/// A class expression, by the node (usually a blank node) that stands for it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Expr {
    /// `owl:intersectionOf (…)`.
    Inter(Vec<TermId>),
    /// `owl:unionOf (…)`.
    Union(Vec<TermId>),
    /// `owl:oneOf (…)`: individuals, or literals for a data range.
    OneOf(Vec<TermId>),
    /// `owl:complementOf C`.
    Complement(TermId),
    /// `owl:datatypeComplementOf D`.
    DatatypeComplement(TermId),
    /// `p some C` (C a class, a data range, `owl:Thing` or `rdfs:Literal`).
    Some { p: TermId, filler: TermId },
    /// `p only C`.
    All { p: TermId, filler: TermId },
    /// `p value v`.
    Value { p: TermId, v: TermId },
    /// `p max n [C]`.
    Max {
        p: TermId,
        n: u32,
        filler: Option<TermId>,
    },
    /// `p min n [C]`.
    Min {
        p: TermId,
        n: u32,
        filler: Option<TermId>,
    },
    /// `p exactly n [C]`.
    Exact {
        p: TermId,
        n: u32,
        filler: Option<TermId>,
    },
}

/// What the rules read of an agent's schema, for the load report.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReadAxioms {
    /// Axioms and expressions the rules use, by kind (`domain`, `someValuesFrom`, `SWRL rule`…).
    pub used: BTreeMap<String, usize>,
    /// Axioms and expressions read but not reasoned with in this profile, by kind, with why.
    pub left_out: BTreeMap<String, usize>,
}

/// The axioms of one schema, indexed for the per-fact rules.
#[derive(Debug, Default)]
pub(crate) struct Axioms {
    pub rules: Rules,
    pub words: Words,
    /// `owl:sameAs` (interned when a rule may conclude it).
    pub same_as: Option<TermId>,
    /// `owl:Thing`, `rdfs:Literal`: fillers any value fits.
    pub thing: Option<TermId>,
    pub literal: Option<TermId>,
    /// Class expressions by node.
    pub exprs: FxHashMap<TermId, Expr>,
    /// Direct super-classes for the type closure: told sub-classes, equivalences both ways,
    /// an intersection under each member, each member under a union.
    pub parents: FxHashMap<TermId, Vec<TermId>>,
    /// rdfs:domain and rdfs:range by property, and the properties by class.
    pub domains: FxHashMap<TermId, Vec<TermId>>,
    pub ranges: FxHashMap<TermId, Vec<TermId>>,
    pub with_domain: FxHashMap<TermId, Vec<TermId>>,
    pub with_range: FxHashMap<TermId, Vec<TermId>>,
    pub functional: FxHashSet<TermId>,
    pub inverse_functional: FxHashSet<TermId>,
    /// Intersections by member.
    pub inter_by_member: FxHashMap<TermId, Vec<TermId>>,
    /// `p some C` by p as (expression, C), and by C as (expression, p).
    pub some_by_prop: FxHashMap<TermId, Vec<(TermId, TermId)>>,
    pub some_by_filler: FxHashMap<TermId, Vec<(TermId, TermId)>>,
    /// `p value v` by (p, v).
    pub value_by_fact: FxHashMap<(TermId, TermId), Vec<TermId>>,
    /// `p only C` by p as (expression, C), and by C as (expression, p).
    pub all_by_prop: FxHashMap<TermId, Vec<(TermId, TermId)>>,
    pub all_by_filler: FxHashMap<TermId, Vec<(TermId, TermId)>>,
    /// `p max 1 [C]` by p as (expression, C), and by C as (expression, p).
    pub max1_by_prop: FxHashMap<TermId, Vec<(TermId, Option<TermId>)>>,
    pub max1_by_filler: FxHashMap<TermId, Vec<(TermId, TermId)>>,
    /// Members of `owl:oneOf` lists: (individual, expression).
    pub one_of: FxHashSet<(TermId, TermId)>,
    /// `C owl:hasKey (p…)` by class, and the key classes by property.
    pub keys: FxHashMap<TermId, Vec<Vec<TermId>>>,
    pub keys_by_prop: FxHashMap<TermId, Vec<TermId>>,
    /// The SWRL rules.
    pub swrl: SwrlRules,
    /// Named classes defined by an equivalence, recognised closed-world: (class, expression).
    pub definitions: Vec<(TermId, TermId)>,
    /// Pairs `p ⊑ q` the schema gains from `owl:equivalentProperty`.
    pub property_edges: Vec<(TermId, TermId)>,
    pub read: ReadAxioms,
}

/// The `(p, o)` pairs of a term's asserted triples with predicate `p`.
pub(crate) fn values(kb: &Snapshot, s: TermId, p: TermId) -> impl Iterator<Item = TermId> + '_ {
    let extra = &kb.entity(s).extra;
    let lo = extra.partition_point(|e| e.0 < p);
    extra[lo..]
        .iter()
        .take_while(move |e| e.0 == p)
        .map(|e| e.1)
}

/// The first value of `s p ?`.
fn value(kb: &Snapshot, s: TermId, p: Option<TermId>) -> Option<TermId> {
    values(kb, s, p?).next()
}

/// The items of the RDF list at `head` (`None` when it is not a well-formed list).
pub(crate) fn list(kb: &Snapshot, words: &Words, head: TermId) -> Option<Vec<TermId>> {
    let (first, rest, nil) = (words.id(W::First)?, words.id(W::Rest), words.id(W::Nil));
    let mut items = Vec::new();
    let mut cur = head;
    let mut seen = FxHashSet::default();
    while Some(cur) != nil {
        if !seen.insert(cur) {
            return None;
        }
        items.push(value(kb, cur, Some(first))?);
        cur = value(kb, cur, rest)?;
    }
    Some(items)
}

/// True when the term is a datatype (XSD's, RDF's literal types, `rdfs:Literal`, a declared
/// `rdfs:Datatype` or a data range expression).
pub(crate) fn is_datatype(kb: &Snapshot, words: &Words, id: TermId) -> bool {
    if let TermData::Iri(iri) = kb.terms.get(id)
        && (iri.starts_with(XSD)
            || *iri == *format!("{RDFS}Literal")
            || iri.starts_with(RDF) && iri.ends_with("Literal")
            || *iri == *format!("{RDF}langString"))
    {
        return true;
    }
    let datatype = kb
        .terms
        .find(&TermData::Iri(format!("{RDFS}Datatype").into()));
    datatype.is_some_and(|d| values(kb, id, crate::vocab::Voc::Type.id()).any(|t| t == d))
        || words
            .id(W::DatatypeComplementOf)
            .is_some_and(|p| values(kb, id, p).next().is_some())
}

fn count(map: &mut BTreeMap<String, usize>, kind: &str) {
    *map.entry(kind.to_string()).or_default() += 1;
}

impl Axioms {
    /// Reads the axioms of `kb` (its asserted triples) for `profile`, with `schema` its
    /// schema's named classes and properties.
    pub(crate) fn read(kb: &Snapshot, schema: &Schema, profile: Profile) -> Axioms {
        let words = Words::of(&kb.terms);
        let rules = profile.rules();
        let mut ax = Axioms {
            rules,
            thing: words.id(W::Thing),
            literal: words.id(W::Literal),
            ..Axioms::default()
        };
        for (c, info) in schema.classes() {
            if !info.parents.is_empty() {
                ax.parents.insert(c, info.parents.clone());
            }
        }
        let mut edges: Vec<(TermId, TermId)> = Vec::new();
        let mut equivalences: Vec<(TermId, TermId)> = Vec::new();
        for (s, ent) in kb.entities() {
            if ent.extra.is_empty() {
                continue;
            }
            if let Some(e) = ax.expression(kb, &words, s) {
                ax.exprs.insert(s, e);
            }
            for &(p, o) in &ent.extra {
                match words.word(p) {
                    Some(W::Domain) if rules.domain_range => {
                        ax.domains.entry(s).or_default().push(o);
                        count(&mut ax.read.used, "domain");
                    }
                    Some(W::Range) => {
                        let data =
                            schema.kind(s) == PropertyKind::Data || is_datatype(kb, &words, o);
                        if rules.domain_range && !data && !kb.terms.is_literal(o) {
                            ax.ranges.entry(s).or_default().push(o);
                            count(&mut ax.read.used, "range");
                        } else if rules.domain_range {
                            count(
                                &mut ax.read.left_out,
                                "range of a data property (literals are not typed)",
                            );
                        }
                    }
                    Some(W::EquivalentClass) => equivalences.push((s, o)),
                    Some(W::SubClassOf) => edges.push((s, o)),
                    Some(W::EquivalentProperty) if rules.recognition => {
                        ax.property_edges.extend([(s, o), (o, s)]);
                        count(&mut ax.read.used, "equivalentProperty");
                    }
                    Some(W::Type) => match words.word(o) {
                        Some(W::FunctionalProperty) => {
                            if rules.functional {
                                ax.functional.insert(s);
                                count(&mut ax.read.used, "FunctionalProperty");
                            } else {
                                count(&mut ax.read.left_out, "FunctionalProperty");
                            }
                        }
                        Some(W::InverseFunctionalProperty) => {
                            if rules.functional {
                                ax.inverse_functional.insert(s);
                                count(&mut ax.read.used, "InverseFunctionalProperty");
                            } else {
                                count(&mut ax.read.left_out, "InverseFunctionalProperty");
                            }
                        }
                        _ => {}
                    },
                    Some(W::HasKey) => match list(kb, &words, o) {
                        Some(key) if rules.keys => {
                            for p in &key {
                                ax.keys_by_prop.entry(*p).or_default().push(s);
                            }
                            ax.keys.entry(s).or_default().push(key);
                            count(&mut ax.read.used, "hasKey");
                        }
                        _ => count(&mut ax.read.left_out, "hasKey"),
                    },
                    _ => {}
                }
            }
        }
        if rules.recognition {
            for &(a, b) in &equivalences {
                edges.extend([(a, b), (b, a)]);
                count(&mut ax.read.used, "equivalentClass");
            }
        }
        if rules.closed_world {
            for &(a, b) in &equivalences {
                for (named, def) in [(a, b), (b, a)] {
                    if schema.is_class(named)
                        && !matches!(kb.terms.get(named), TermData::Blank(_))
                        && ax.exprs.contains_key(&def)
                    {
                        ax.definitions.push((named, def));
                    }
                }
            }
        }
        ax.index_expressions(kb, &words, &mut edges);
        for (sub, sup) in edges {
            let parents = ax.parents.entry(sub).or_default();
            if sub != sup && !parents.contains(&sup) {
                parents.push(sup);
            }
        }
        for v in ax.parents.values_mut() {
            v.sort_unstable();
        }
        for (p, ds) in &ax.domains {
            for d in ds {
                ax.with_domain.entry(*d).or_default().push(*p);
            }
        }
        for (p, rs) in &ax.ranges {
            for r in rs {
                ax.with_range.entry(*r).or_default().push(*p);
            }
        }
        if rules.swrl {
            ax.swrl = swrl::read(kb, &words, &mut ax.read);
        }
        // interned even before a file or a write names it: a later `x owl:sameAs y` is a
        // fact of the schema's sameAs property
        ax.same_as = rules
            .same_as
            .then(|| kb.terms.iri(&super::words::iri(W::SameAs)));
        ax.words = words;
        ax
    }

    /// The class expression a node stands for, if any.
    fn expression(&mut self, kb: &Snapshot, words: &Words, s: TermId) -> Option<Expr> {
        let get = |w: W| value(kb, s, words.id(w));
        let items = |w: W| get(w).and_then(|l| list(kb, words, l));
        if let Some(m) = items(W::IntersectionOf) {
            return Some(Expr::Inter(m));
        }
        if let Some(m) = items(W::UnionOf) {
            return Some(Expr::Union(m));
        }
        if let Some(m) = items(W::OneOf) {
            return Some(Expr::OneOf(m));
        }
        if let Some(c) = get(W::ComplementOf) {
            return Some(Expr::Complement(c));
        }
        if let Some(c) = get(W::DatatypeComplementOf) {
            return Some(Expr::DatatypeComplement(c));
        }
        let p = get(W::OnProperty)?;
        if let Some(filler) = get(W::SomeValuesFrom) {
            return Some(Expr::Some { p, filler });
        }
        if let Some(filler) = get(W::AllValuesFrom) {
            return Some(Expr::All { p, filler });
        }
        if let Some(v) = get(W::HasValue) {
            return Some(Expr::Value { p, v });
        }
        let filler = get(W::OnClass).or_else(|| get(W::OnDataRange));
        let number = |w: W| {
            get(w).and_then(|n| match kb.terms.get(n) {
                TermData::Literal(l) => l.value.trim().parse::<u32>().ok(),
                _ => None,
            })
        };
        let qualified = |plain: W, q: W| number(plain).or_else(|| number(q));
        if let Some(n) = qualified(W::MaxCardinality, W::MaxQualifiedCardinality) {
            return Some(Expr::Max { p, n, filler });
        }
        if let Some(n) = qualified(W::MinCardinality, W::MinQualifiedCardinality) {
            return Some(Expr::Min { p, n, filler });
        }
        if let Some(n) = qualified(W::Cardinality, W::QualifiedCardinality) {
            return Some(Expr::Exact { p, n, filler });
        }
        if get(W::HasSelf).is_some() {
            count(&mut self.read.left_out, "hasSelf (not OWL 2 RL)");
        }
        None
    }

    /// Indexes every expression for the rules of the profile, adding the schema edges they
    /// give (an intersection under its members, the members of a union under it).
    fn index_expressions(
        &mut self,
        kb: &Snapshot,
        words: &Words,
        edges: &mut Vec<(TermId, TermId)>,
    ) {
        let rules = self.rules;
        let mut exprs: Vec<(TermId, Expr)> =
            self.exprs.iter().map(|(k, v)| (*k, v.clone())).collect();
        exprs.sort_unstable_by_key(|(k, _)| *k);
        for (r, e) in exprs {
            if !rules.recognition {
                continue;
            }
            match e {
                Expr::Inter(members) => {
                    for m in &members {
                        self.inter_by_member.entry(*m).or_default().push(r);
                        edges.push((r, *m));
                    }
                    count(&mut self.read.used, "intersectionOf");
                }
                Expr::Union(members) => {
                    edges.extend(members.iter().map(|m| (*m, r)));
                    count(&mut self.read.used, "unionOf");
                }
                Expr::OneOf(items) => {
                    let individuals = items.iter().filter(|i| !kb.terms.is_literal(**i));
                    self.one_of.extend(individuals.map(|i| (*i, r)));
                    count(&mut self.read.used, "oneOf");
                }
                Expr::Some { p, filler } => {
                    self.some_by_prop.entry(p).or_default().push((r, filler));
                    self.some_by_filler.entry(filler).or_default().push((r, p));
                    count(&mut self.read.used, "someValuesFrom");
                }
                Expr::Value { p, v } => {
                    self.value_by_fact.entry((p, v)).or_default().push(r);
                    count(&mut self.read.used, "hasValue");
                }
                Expr::All { p, filler } => {
                    if rules.all_values && !is_datatype(kb, words, filler) {
                        self.all_by_prop.entry(p).or_default().push((r, filler));
                        self.all_by_filler.entry(filler).or_default().push((r, p));
                        count(&mut self.read.used, "allValuesFrom");
                    } else {
                        self.left_out(rules, "allValuesFrom");
                    }
                }
                Expr::Max { p, n: 1, filler } if rules.max_cardinality => {
                    let filler = filler.filter(|f| Some(*f) != self.thing);
                    self.max1_by_prop.entry(p).or_default().push((r, filler));
                    if let Some(f) = filler {
                        self.max1_by_filler.entry(f).or_default().push((r, p));
                    }
                    count(&mut self.read.used, "maxCardinality 1");
                }
                Expr::Max { n: 0, .. } if rules.max_cardinality => {
                    count(
                        &mut self.read.used,
                        "maxCardinality 0 (an inconsistency when broken)",
                    );
                }
                Expr::Complement(_) => {
                    count(
                        &mut self.read.used,
                        "complementOf (an inconsistency when broken)",
                    );
                }
                Expr::DatatypeComplement(_) => self.left_out(rules, "datatypeComplementOf"),
                Expr::Max { .. } => self.left_out(rules, "maxCardinality above 1"),
                Expr::Min { .. } => self.left_out(rules, "minCardinality"),
                Expr::Exact { .. } => self.left_out(rules, "cardinality"),
            }
        }
    }

    /// Counts an expression the monotone rules do not reason with: recognised closed-world
    /// (Ontologenius) when it defines a class, otherwise left out.
    fn left_out(&mut self, rules: Rules, kind: &str) {
        if rules.closed_world {
            count(
                &mut self.read.used,
                &format!("{kind} (closed-world definitions)"),
            );
        } else {
            count(&mut self.read.left_out, &format!("{kind} (not OWL 2 RL)"));
        }
    }

    /// The super-classes of a class in the type closure.
    #[inline]
    pub(crate) fn parents(&self, c: TermId) -> &[TermId] {
        self.parents.get(&c).map(|v| &v[..]).unwrap_or(&[])
    }

    /// The expression a class stands for.
    #[inline]
    pub(crate) fn expr(&self, c: TermId) -> Option<&Expr> {
        self.exprs.get(&c)
    }
}
