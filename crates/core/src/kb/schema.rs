//! TBox and RBox of one agent: the class DAG, the property DAG and the property axioms,
//! with the closures reasoning and REG read (ancestors, descendants, effective inverses).
//!
//! A schema is immutable once built; a write that touches it builds a new one from its
//! [`SchemaAxioms`] (schema changes are rare, ABox changes are the planner's daily bread).

use super::snapshot::Snapshot;
use crate::reason::profile::Profile;
use crate::reason::rl::axioms::Axioms;
use crate::vocab::TermId;
use rustc_hash::{FxHashMap, FxHashSet};
use std::collections::BTreeSet;
use std::sync::Arc;

/// Whether a property relates individuals or an individual to a literal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PropertyKind {
    /// Relates individuals.
    Object,
    /// Relates an individual to a literal.
    Data,
}

/// The asserted schema statements, the source of truth a [`Schema`] is built from.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SchemaAxioms {
    /// Declared classes.
    pub classes: BTreeSet<TermId>,
    /// Declared properties with their kind.
    pub properties: BTreeSet<(TermId, PropertyKind)>,
    /// `sub rdfs:subClassOf sup`.
    pub sub_classes: BTreeSet<(TermId, TermId)>,
    /// `sub rdfs:subPropertyOf sup`.
    pub sub_properties: BTreeSet<(TermId, TermId)>,
    /// `a owl:inverseOf b`, as written.
    pub inverses: BTreeSet<(TermId, TermId)>,
    /// Symmetric properties.
    pub symmetric: BTreeSet<TermId>,
    /// Transitive properties.
    pub transitive: BTreeSet<TermId>,
    /// `p owl:propertyChainAxiom (p1 p2 …)`.
    pub chains: BTreeSet<(TermId, Vec<TermId>)>,
}

impl SchemaAxioms {
    /// Every term the axioms name.
    pub(crate) fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        self.classes.iter().for_each(|c| f(*c));
        self.properties.iter().for_each(|(p, _)| f(*p));
        for (a, b) in self
            .sub_classes
            .iter()
            .chain(&self.sub_properties)
            .chain(&self.inverses)
        {
            f(*a);
            f(*b);
        }
        self.symmetric
            .iter()
            .chain(&self.transitive)
            .for_each(|p| f(*p));
        for (p, chain) in &self.chains {
            f(*p);
            chain.iter().for_each(|q| f(*q));
        }
    }
}

/// What the schema knows of one class.
#[derive(Debug, Clone, Default)]
pub struct ClassInfo {
    /// Direct super-classes.
    pub parents: Vec<TermId>,
    /// Direct sub-classes.
    pub children: Vec<TermId>,
    /// All super-classes, the class itself included, sorted.
    pub ancestors: Vec<TermId>,
    /// Depth in the DAG (longest path from a root), for "most specific" choices.
    pub depth: u32,
}

/// What the schema knows of one property.
#[derive(Debug, Clone, Default)]
pub struct PropertyInfo {
    /// Object or data property (object unless declared otherwise).
    pub kind: Option<PropertyKind>,
    /// Direct super-properties.
    pub parents: Vec<TermId>,
    /// Direct sub-properties.
    pub children: Vec<TermId>,
    /// All super-properties, the property itself included, sorted.
    pub ancestors: Vec<TermId>,
    /// All sub-properties, the property itself included, sorted.
    pub descendants: Vec<TermId>,
    /// Declared inverses (either side of an `owl:inverseOf`).
    pub inverses: Vec<TermId>,
    /// Effective inverses: the declared ones, else those of the nearest super-properties.
    pub effective_inverses: Vec<TermId>,
    /// Properties whose effective inverse is this one.
    pub effective_inverse_of: Vec<TermId>,
    /// Properties with no declared inverse that inherit this one as their inverse.
    pub inherited_inverse_of: Vec<TermId>,
    /// `owl:SymmetricProperty`.
    pub symmetric: bool,
    /// `owl:TransitiveProperty`.
    pub transitive: bool,
    /// Chains concluding on this property.
    pub chains: Vec<Vec<TermId>>,
    /// Chains in which this property appears (conclusion, chain).
    pub in_chains: Vec<(TermId, Vec<TermId>)>,
}

/// An agent's built schema.
#[derive(Debug, Clone, Default)]
pub struct Schema {
    axioms: SchemaAxioms,
    /// The vocabulary kbreg declares itself in this agent (the derived spatial vocabulary,
    /// when the agent holds geometry): in the closures, never among the asserted axioms.
    builtin: Option<Arc<SchemaAxioms>>,
    classes: FxHashMap<TermId, ClassInfo>,
    properties: FxHashMap<TermId, PropertyInfo>,
    profile: Profile,
    /// The axioms the rules beyond `core` read (none in `core`).
    pub(crate) rl: Option<Arc<Axioms>>,
}

impl Schema {
    /// Builds the closures of a set of axioms.
    pub fn build(axioms: SchemaAxioms) -> Schema {
        Schema::build_with(axioms, None)
    }

    /// Builds the closures of asserted axioms together with a vocabulary kbreg declares
    /// (which [`Schema::axioms`] leaves out: it is never journaled nor exported).
    pub fn build_with(axioms: SchemaAxioms, builtin: Option<Arc<SchemaAxioms>>) -> Schema {
        let mut schema = match &builtin {
            None => Schema::closures(axioms),
            Some(b) => {
                let mut merged = Schema::closures(union(axioms.clone(), b));
                merged.axioms = axioms;
                merged
            }
        };
        schema.builtin = builtin;
        schema
    }

    /// Every term the schema names: its axioms, kbreg's own, their closures. The rules'
    /// axioms beyond `core` are read from the agent's asserted triples and name nothing
    /// else but the core's vocabulary, which is never reclaimed (see
    /// `vocab::interner::reclaim`).
    pub(crate) fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        self.axioms.visit_terms(f);
        if let Some(b) = &self.builtin {
            b.visit_terms(f);
        }
        for (c, info) in &self.classes {
            f(*c);
            info.parents
                .iter()
                .chain(&info.children)
                .chain(&info.ancestors)
                .for_each(|x| f(*x));
        }
        for (p, info) in &self.properties {
            f(*p);
            info.parents
                .iter()
                .chain(&info.children)
                .chain(&info.ancestors)
                .chain(&info.descendants)
                .chain(&info.inverses)
                .chain(&info.effective_inverses)
                .chain(&info.effective_inverse_of)
                .chain(&info.inherited_inverse_of)
                .chain(info.chains.iter().flatten())
                .for_each(|x| f(*x));
            for (q, chain) in &info.in_chains {
                f(*q);
                chain.iter().for_each(|x| f(*x));
            }
        }
    }

    /// The vocabulary kbreg declares in this agent, if any (see [`Schema::build_with`]).
    pub fn builtin(&self) -> Option<&Arc<SchemaAxioms>> {
        self.builtin.as_ref()
    }

    fn closures(axioms: SchemaAxioms) -> Schema {
        let mut classes: FxHashMap<TermId, ClassInfo> = FxHashMap::default();
        for c in &axioms.classes {
            classes.entry(*c).or_default();
        }
        for (sub, sup) in &axioms.sub_classes {
            classes.entry(*sup).or_default().children.push(*sub);
            classes.entry(*sub).or_default().parents.push(*sup);
        }
        let mut properties: FxHashMap<TermId, PropertyInfo> = FxHashMap::default();
        for (p, kind) in &axioms.properties {
            let info = properties.entry(*p).or_default();
            // A property declared both ways (hasVolume in the apartment) stays an object
            // property: Ontologenius accepts both uses.
            if info.kind != Some(PropertyKind::Object) {
                info.kind = Some(*kind);
            }
        }
        for (sub, sup) in &axioms.sub_properties {
            properties.entry(*sup).or_default().children.push(*sub);
            properties.entry(*sub).or_default().parents.push(*sup);
        }
        for (a, b) in &axioms.inverses {
            properties.entry(*a).or_default().inverses.push(*b);
            properties.entry(*b).or_default().inverses.push(*a);
        }
        for p in &axioms.symmetric {
            properties.entry(*p).or_default().symmetric = true;
        }
        for p in &axioms.transitive {
            properties.entry(*p).or_default().transitive = true;
        }
        for (p, chain) in &axioms.chains {
            properties.entry(*p).or_default().chains.push(chain.clone());
            for link in chain {
                properties
                    .entry(*link)
                    .or_default()
                    .in_chains
                    .push((*p, chain.clone()));
            }
        }
        let class_ids: Vec<TermId> = classes.keys().copied().collect();
        for c in &class_ids {
            let ancestors = closure(*c, |x| classes.get(&x).map(|i| i.parents.clone()));
            let depth = depth_of(*c, &classes, &mut FxHashMap::default());
            let info = classes.get_mut(c).expect("class present");
            info.ancestors = ancestors;
            info.depth = depth;
        }
        let prop_ids: Vec<TermId> = properties.keys().copied().collect();
        for p in &prop_ids {
            let anc = closure(*p, |x| properties.get(&x).map(|i| i.parents.clone()));
            let desc = closure(*p, |x| properties.get(&x).map(|i| i.children.clone()));
            let eff = effective_inverses(*p, &properties);
            let info = properties.get_mut(p).expect("property present");
            info.ancestors = anc;
            info.descendants = desc;
            info.effective_inverses = eff;
        }
        for p in &prop_ids {
            let effs = properties[p].effective_inverses.clone();
            let inherited = properties[p].inverses.is_empty();
            for q in effs {
                let info = properties.entry(q).or_default();
                info.effective_inverse_of.push(*p);
                if inherited {
                    info.inherited_inverse_of.push(*p);
                }
            }
        }
        for info in properties.values_mut() {
            for v in [
                &mut info.parents,
                &mut info.children,
                &mut info.inverses,
                &mut info.effective_inverse_of,
                &mut info.inherited_inverse_of,
            ] {
                v.sort_unstable();
                v.dedup();
            }
        }
        for info in classes.values_mut() {
            info.parents.sort_unstable();
            info.parents.dedup();
            info.children.sort_unstable();
            info.children.dedup();
        }
        Schema {
            axioms,
            builtin: None,
            classes,
            properties,
            profile: Profile::Core,
            rl: None,
        }
    }

    /// The schema of `axioms` for `profile`: beyond `core`, with the axioms its rules read
    /// from the triples `kb` keeps as asserted (class expressions, domains and ranges,
    /// equivalences, characteristics, keys, SWRL rules), `owl:sameAs` a symmetric and
    /// transitive property, and `owl:equivalentProperty` sub-properties both ways.
    pub(crate) fn build_for(axioms: SchemaAxioms, profile: Profile, kb: &Snapshot) -> Schema {
        let core = Schema::build(axioms.clone());
        if profile == Profile::Core {
            return core;
        }
        let rl = Axioms::read(kb, &core, profile);
        let mut merged = axioms.clone();
        merged
            .sub_properties
            .extend(rl.property_edges.iter().copied());
        if let Some(same) = rl.same_as {
            merged.properties.insert((same, PropertyKind::Object));
            merged.symmetric.insert(same);
            merged.transitive.insert(same);
        }
        let mut schema = if merged == axioms {
            core
        } else {
            Schema::build(merged)
        };
        schema.axioms = axioms;
        schema.profile = profile;
        schema.rl = Some(Arc::new(rl));
        schema
    }

    /// The reasoning profile.
    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// The axioms the rules beyond `core` read.
    pub(crate) fn rl(&self) -> Option<&Axioms> {
        self.rl.as_deref()
    }

    /// `owl:sameAs`, when the profile reasons with it.
    pub fn same_as(&self) -> Option<TermId> {
        self.rl().and_then(|ax| ax.same_as)
    }

    /// What the rules read of the schema beyond `core` (none in `core`).
    pub fn read_axioms(&self) -> Option<&crate::reason::rl::ReadAxioms> {
        self.rl().map(|ax| &ax.read)
    }

    /// The axioms this schema was built from.
    pub fn axioms(&self) -> &SchemaAxioms {
        &self.axioms
    }

    /// True when the term is a class.
    pub fn is_class(&self, id: TermId) -> bool {
        self.classes.contains_key(&id)
    }

    /// True when the term is a property.
    pub fn is_property(&self, id: TermId) -> bool {
        self.properties.contains_key(&id)
    }

    /// A class's info.
    pub fn class(&self, id: TermId) -> Option<&ClassInfo> {
        self.classes.get(&id)
    }

    /// A property's info.
    pub fn property(&self, id: TermId) -> Option<&PropertyInfo> {
        self.properties.get(&id)
    }

    /// All classes (unordered).
    pub fn classes(&self) -> impl Iterator<Item = (TermId, &ClassInfo)> {
        self.classes.iter().map(|(k, v)| (*k, v))
    }

    /// All properties (unordered).
    pub fn properties(&self) -> impl Iterator<Item = (TermId, &PropertyInfo)> {
        self.properties.iter().map(|(k, v)| (*k, v))
    }

    /// Super-classes of a class, itself included (empty for an unknown class).
    pub fn class_ancestors(&self, id: TermId) -> &[TermId] {
        self.classes
            .get(&id)
            .map(|c| c.ancestors.as_slice())
            .unwrap_or(&[])
    }

    /// Super-properties of a property, itself included.
    pub fn property_ancestors(&self, id: TermId) -> &[TermId] {
        self.properties
            .get(&id)
            .map(|p| p.ancestors.as_slice())
            .unwrap_or(&[])
    }

    /// Sub-properties of a property, itself included.
    pub fn property_descendants(&self, id: TermId) -> &[TermId] {
        self.properties
            .get(&id)
            .map(|p| p.descendants.as_slice())
            .unwrap_or(&[])
    }

    /// True when `sub` is `sup` or one of its sub-properties.
    pub fn is_sub_property(&self, sub: TermId, sup: TermId) -> bool {
        self.property_ancestors(sub).binary_search(&sup).is_ok()
    }

    /// True when `sub` is `sup` or one of its sub-classes.
    pub fn is_sub_class(&self, sub: TermId, sup: TermId) -> bool {
        self.class_ancestors(sub).binary_search(&sup).is_ok()
    }

    /// The values `f` gives for a property or, failing that, for the nearest level of its
    /// super-properties where it gives any (breadth-first up the DAG). Empty when none.
    pub fn nearest_property_values<T>(&self, p: TermId, f: impl Fn(TermId) -> Option<T>) -> Vec<T> {
        let mut level = vec![p];
        let mut seen = FxHashSet::default();
        while !level.is_empty() {
            let found: Vec<T> = level.iter().filter_map(|q| f(*q)).collect();
            if !found.is_empty() {
                return found;
            }
            level = level
                .iter()
                .filter(|q| seen.insert(**q))
                .filter_map(|q| self.properties.get(q))
                .flat_map(|i| i.parents.iter().copied())
                .collect();
        }
        Vec::new()
    }

    /// The kind of a property (object when never declared).
    pub fn kind(&self, id: TermId) -> PropertyKind {
        self.properties
            .get(&id)
            .and_then(|p| p.kind)
            .unwrap_or(PropertyKind::Object)
    }
}

/// Every axiom of `a` and of `b`.
fn union(mut a: SchemaAxioms, b: &SchemaAxioms) -> SchemaAxioms {
    a.classes.extend(b.classes.iter().copied());
    a.properties.extend(b.properties.iter().copied());
    a.sub_classes.extend(b.sub_classes.iter().copied());
    a.sub_properties.extend(b.sub_properties.iter().copied());
    a.inverses.extend(b.inverses.iter().copied());
    a.symmetric.extend(b.symmetric.iter().copied());
    a.transitive.extend(b.transitive.iter().copied());
    a.chains.extend(b.chains.iter().cloned());
    a
}

/// Reflexive transitive closure of a relation given by `next`, sorted.
fn closure(start: TermId, next: impl Fn(TermId) -> Option<Vec<TermId>>) -> Vec<TermId> {
    let mut seen = FxHashSet::default();
    let mut stack = vec![start];
    while let Some(x) = stack.pop() {
        if seen.insert(x) {
            stack.extend(next(x).unwrap_or_default());
        }
    }
    let mut v: Vec<TermId> = seen.into_iter().collect();
    v.sort_unstable();
    v
}

fn depth_of(
    c: TermId,
    classes: &FxHashMap<TermId, ClassInfo>,
    memo: &mut FxHashMap<TermId, u32>,
) -> u32 {
    if let Some(d) = memo.get(&c) {
        return *d;
    }
    memo.insert(c, 0); // guards against cycles
    let d = classes
        .get(&c)
        .map(|i| i.parents.clone())
        .unwrap_or_default()
        .into_iter()
        .map(|p| depth_of(p, classes, memo) + 1)
        .max()
        .unwrap_or(0);
    memo.insert(c, d);
    d
}

/// The declared inverses of `p`, else those of its nearest super-properties that have one.
fn effective_inverses(p: TermId, props: &FxHashMap<TermId, PropertyInfo>) -> Vec<TermId> {
    let mut frontier = vec![p];
    let mut seen = FxHashSet::default();
    while !frontier.is_empty() {
        let mut found: Vec<TermId> = frontier
            .iter()
            .filter_map(|x| props.get(x))
            .flat_map(|i| i.inverses.iter().copied())
            .collect();
        if !found.is_empty() {
            found.sort_unstable();
            found.dedup();
            return found;
        }
        let mut next = Vec::new();
        for x in frontier {
            if seen.insert(x)
                && let Some(i) = props.get(&x)
            {
                next.extend(i.parents.iter().copied());
            }
        }
        frontier = next;
    }
    Vec::new()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(i: u32) -> TermId {
        TermId(i)
    }

    #[test]
    fn ancestors_and_inherited_inverse() {
        let mut ax = SchemaAxioms::default();
        // 1 ⊑ 2 ⊑ 3 classes
        ax.sub_classes.insert((t(1), t(2)));
        ax.sub_classes.insert((t(2), t(3)));
        // property 10 ⊑ 11, 11 inverse 12; 13 ⊑ 11 with own inverse 14
        ax.sub_properties.insert((t(10), t(11)));
        ax.sub_properties.insert((t(13), t(11)));
        ax.inverses.insert((t(11), t(12)));
        ax.inverses.insert((t(13), t(14)));
        let s = Schema::build(ax);
        assert_eq!(s.class_ancestors(t(1)), &[t(1), t(2), t(3)]);
        assert_eq!(s.class(t(1)).unwrap().depth, 2);
        assert_eq!(s.property(t(10)).unwrap().effective_inverses, vec![t(12)]);
        assert_eq!(s.property(t(13)).unwrap().effective_inverses, vec![t(14)]);
        assert_eq!(s.property(t(12)).unwrap().effective_inverses, vec![t(11)]);
        assert!(s.is_sub_property(t(10), t(11)));
        assert!(!s.is_sub_property(t(11), t(10)));
        assert_eq!(
            s.property(t(12)).unwrap().effective_inverse_of,
            vec![t(10), t(11)]
        );
    }
}
