//! What an entity could be described by, and how much each part of it matters in the scene:
//! the features a model of people's choices is learned on and applied to.
//!
//! An entity's **features** are its direct facts on usable properties: *attributes* (towards a
//! nameable individual or a literal: "red", "large") and *relations* (towards an individual
//! without a name, a landmark said by its class: "on top of a cube", "with a beard"). Each is
//! compared with the entity's **comparison set**: the other individuals that share its most
//! general usable class (the other objects of the scene, not the colours or the rooms),
//! without the target when the entity is a landmark. A feature's **situation** is:
//!
//! - *idle*: every member of the comparison set has it too (it tells nothing apart);
//! - *needed*: an attribute without which the entity's type and other attributes leave some
//!   member indistinguishable (one that differs from it by this attribute only); a relation
//!   when the type and the attributes together leave some member;
//! - *useful*: otherwise (it rules some member out, but the others could too).
//!
//! A relation is told apart by its landmark's class, not the landmark itself: "the ball on top
//! of a cube" rules out what is on top of no cube.

use super::kinds::Kind;
use crate::kb::snapshot::Snapshot;
use crate::reg::bits::Bits;
use crate::reg::index::RegIndex;
use crate::reg::matcher::{Pred, Slot};
use crate::vocab::TermId;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// How much a feature matters in the scene (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Situation {
    /// Nothing else tells the entity apart from someone.
    Needed,
    /// It rules someone out, but others could.
    Useful,
    /// Everyone compared has it.
    Idle,
}

impl Situation {
    /// Its name in model keys.
    pub fn name(self) -> &'static str {
        match self {
            Situation::Needed => "needed",
            Situation::Useful => "useful",
            Situation::Idle => "idle",
        }
    }
}

/// One feature of an entity.
#[derive(Debug, Clone)]
pub(crate) struct Feature {
    /// The property.
    pub p: TermId,
    /// The value: a nameable individual or a literal, or the landmark.
    pub o: TermId,
    /// For a relation, the class its landmark is said by (`None`: an attribute).
    pub class: Option<TermId>,
    /// What the property says.
    pub kind: Kind,
    /// How much it matters.
    pub situation: Situation,
}

impl Feature {
    /// True for a relation to a landmark.
    pub(crate) fn is_relation(&self) -> bool {
        self.class.is_some()
    }
}

/// An entity's features.
#[derive(Debug, Clone)]
pub(crate) struct Features {
    /// The features, in the order of the entity's facts.
    pub items: Vec<Feature>,
}

/// The features of `e` on the properties in `usable` (direct facts only), compared with the
/// individuals sharing its most general usable class, `exclude` left out.
pub(crate) fn features(
    kb: &Snapshot,
    index: &RegIndex,
    usable: &FxHashMap<TermId, f64>,
    e: TermId,
    exclude: Option<TermId>,
) -> Features {
    let scene = Scene::of(kb, index, usable, e, exclude);
    let items = (0..scene.found.len())
        .map(|i| Feature {
            situation: scene.situation(i),
            ..scene.found[i].0.clone()
        })
        .collect();
    Features { items }
}

/// A feature the Incremental Algorithm chose: `(p, o, the landmark's class)`.
pub type Chosen = (TermId, TermId, Option<TermId>);

/// The Incremental Algorithm (Dale & Reiter 1995), the classic baseline: the type, then each
/// feature of `e` on the properties in `usable` in the order of `preference` (kinds; within a
/// kind, the facts' order) that rules out a distractor left, until none is left. Relations
/// (a landmark said by its class, "with a beard") are used only when `relations` is true, as
/// attributes of `e`. Returns the type (its first most specific usable class) and the
/// features chosen, `(p, o, landmark's class)`.
pub fn incremental(
    kb: &Snapshot,
    index: &RegIndex,
    usable: &FxHashMap<TermId, f64>,
    e: TermId,
    preference: &[Kind],
    relations: bool,
) -> (Option<TermId>, Vec<Chosen>) {
    let scene = Scene::of(kb, index, usable, e, None);
    let mut left = scene.compared.clone();
    left.and_with(&scene.typed);
    let mut chosen = Vec::new();
    for kind in preference {
        for (f, have) in scene
            .found
            .iter()
            .filter(|(f, _)| f.kind == *kind && (relations || !f.is_relation()))
        {
            if left.is_empty() {
                break;
            }
            if left.any_not(have) {
                left.and_with(have);
                chosen.push((f.p, f.o, f.class));
            }
        }
    }
    (index.typing_classes(kb, e).first().copied(), chosen)
}

/// An entity among the individuals it is compared with: its features with who has each.
struct Scene {
    found: Vec<(Feature, Arc<Bits>)>,
    /// The comparison set.
    compared: Bits,
    /// Who has the entity's type.
    typed: Bits,
    /// The features that are attributes.
    attributes: Vec<usize>,
    /// The comparison set left by the type and every attribute.
    left_by_all: Bits,
}

impl Scene {
    fn of(
        kb: &Snapshot,
        index: &RegIndex,
        usable: &FxHashMap<TermId, f64>,
        e: TermId,
        exclude: Option<TermId>,
    ) -> Scene {
        let typing = index.typing_classes(kb, e);
        let mut compared = comparison_set(kb, index, &typing);
        for x in [Some(e), exclude].into_iter().flatten() {
            if let Some(d) = index.dense(x) {
                compared.clear(d);
            }
        }
        let mut typed = Bits::empty(index.len());
        for c in typing.iter() {
            typed.or_with(&index.unary_bits(kb, (Pred::Type(*c), Slot::Const(*c), true)));
        }
        let mut found: Vec<(Feature, Arc<Bits>)> = Vec::new();
        for entry in index.profile(kb, e).iter().filter(|x| x.direct) {
            if !usable.contains_key(&entry.p) {
                continue;
            }
            for &o in entry.values.iter().filter(|o| **o != e) {
                let landmark = kb.is_individual(o) && !index.is_nameable(o);
                let class = if landmark {
                    match index.typing_classes(kb, o).first() {
                        Some(c) => Some(*c),
                        // a landmark that cannot be typed cannot be said
                        None => continue,
                    }
                } else {
                    None
                };
                let have = match class {
                    None => index.unary_bits(kb, (Pred::Prop(entry.p), Slot::Const(o), true)),
                    Some(c) => Arc::new(towards_class(kb, index, entry.p, c)),
                };
                let kind = Kind::of_property(kb, entry.p, (!landmark).then_some(o));
                found.push((
                    Feature {
                        p: entry.p,
                        o,
                        class,
                        kind,
                        situation: Situation::Idle,
                    },
                    have,
                ));
            }
        }
        // what the type and the attributes leave together
        let attributes: Vec<usize> = (0..found.len())
            .filter(|i| !found[*i].0.is_relation())
            .collect();
        let mut left_by_all = compared.clone();
        left_by_all.and_with(&typed);
        for i in &attributes {
            left_by_all.and_with(&found[*i].1);
        }
        Scene {
            found,
            compared,
            typed,
            attributes,
            left_by_all,
        }
    }

    /// The situation of feature `i`.
    fn situation(&self, i: usize) -> Situation {
        let (f, have) = &self.found[i];
        let mut ruled = self.compared.clone();
        ruled.and_not(have);
        if ruled.is_empty() {
            return Situation::Idle;
        }
        if f.is_relation() {
            return if self.left_by_all.is_empty() {
                Situation::Useful
            } else {
                Situation::Needed
            };
        }
        // a member that differs from the entity by this attribute only
        let mut others = self.compared.clone();
        others.and_with(&self.typed);
        for j in self.attributes.iter().filter(|j| **j != i) {
            others.and_with(&self.found[*j].1);
        }
        others.and_not(have);
        if others.is_empty() {
            Situation::Useful
        } else {
            Situation::Needed
        }
    }
}

/// The individuals that share one of the most general usable classes above `typing`.
fn comparison_set(kb: &Snapshot, index: &RegIndex, typing: &[TermId]) -> Bits {
    let schema = kb.schema();
    let usable = |c: &TermId| index.usable_classes.contains_key(c);
    let mut set = Bits::empty(index.len());
    for c in typing {
        let ancestors = schema.class_ancestors(*c);
        let roots = ancestors.iter().filter(|a| usable(a)).filter(|a| {
            // no usable class above it
            !schema
                .class_ancestors(**a)
                .iter()
                .any(|b| b != *a && usable(b))
        });
        for r in roots {
            set.or_with(&index.unary_bits(kb, (Pred::Type(*r), Slot::Const(*r), true)));
        }
        if ancestors.is_empty() {
            set.or_with(&index.unary_bits(kb, (Pred::Type(*c), Slot::Const(*c), true)));
        }
    }
    set
}

/// The individuals with a fact on `p` towards some instance of `class`.
fn towards_class(kb: &Snapshot, index: &RegIndex, p: TermId, class: TermId) -> Bits {
    let mut out = Bits::empty(index.len());
    for l in kb.instances(class) {
        out.or_with(&index.unary_bits(kb, (Pred::Prop(p), Slot::Const(*l), true)));
    }
    out
}
