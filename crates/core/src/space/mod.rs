//! Space: where an agent believes things are, and the spatial facts that follow in *its*
//! viewpoint — the situation assessment of the thesis' architecture, done by the knowledge
//! base itself, incrementally.
//!
//! **Geometry in.** An object's pose, shape and colour are facts in the patterns robots write
//! (SOMA/KnowRob 2's localization → 6D pose with `translation`/`quaternion` strings, box and
//! cylinder shapes, RGB colour regions; KnowRob 1's perceptions with a `RotationMatrix3D` and
//! `widthOfObject`…; see [`read`]). They are ordinary asserted facts: journaled, exported,
//! queried, changed in overlays.
//!
//! **Facts out.** From them, every write derives, in the agent's viewpoint, the relations of
//! [`vocab::Rel`] (`space:leftOf`, `space:onTopOf`, `space:near`…; see [`relations`]) and the
//! words of [`vocab::Word`] (`space:hasColour "red"`, `space:hasShade "light blue"`,
//! `space:hasRelativeSize "big"`). They are facts like the reasoner's: marked
//! [`GEOMETRIC`](crate::kb::snapshot::GEOMETRIC), a premise of the reasoner's rules (their
//! inverses and super-properties follow), visible in SPARQL, explained, never journaled.
//! The vocabulary (`http://kbreg.org/space#`) is declared by kbreg in every agent that holds
//! geometry ([`crate::kb::schema::Schema::build_with`]).
//!
//! **Viewpoint.** Left, right, in front and behind are seen from the pose of the agent's own
//! individual (the individual named like the agent: `human_0` for the agent `human_0`),
//! looking along its +x with +y on its left (ROS); when the beliefs hold no pose for it,
//! from a default viewpoint, facing the objects' fronts (their +x), else looking along the
//! map's x axis. The load report and [`Space::viewpoint`] name it. The viewpoint follows
//! from the beliefs and the agent's name alone (so a restart finds it again): a fork sees
//! from the individual named like the fork.
//!
//! **Consistency.** The write path ([`crate::kb`]'s one `apply`) calls [`maintain`] with the
//! batch's changed facts: the objects whose geometry they touch (up the patterns' links) are
//! read again, with the objects posed in their frames; the relations of the moved objects
//! with every other are derived again, and the difference goes through the reasoner
//! (additions forward, removals by DRed). A change of viewpoint, or of the schema, derives
//! everything again. Incremental maintenance equals derivation from scratch
//! (property-tested).

pub mod colour;
mod derive;
pub mod geometry;
pub mod place;
pub mod ranks;
pub mod read;
pub mod relations;
pub mod vocab;

pub use derive::{explain, maintain, maintain_all, premises, renamed};
pub use geometry::{Aabb, Pose, Quat, Vec3};
pub use read::Shape;
pub use relations::Frame;
pub use vocab::{NS, Rel, Word};

use crate::kb::snapshot::Snapshot;
use crate::kb::table::Table;
use crate::vocab::TermId;
use read::Geometry;
use relations::Body;
use std::sync::Arc;
use vocab::SpaceIds;

/// What one entity's geometry is, as read and as placed.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Slot {
    geometry: Geometry,
    /// The pose in the world (its frame's resolved).
    world: Option<Pose>,
    /// Its box in the world, when it has a pose.
    body: Option<Body>,
}

/// An agent's geometry and viewpoint (a part of its snapshot).
#[derive(Debug, Clone, Default)]
pub struct Space {
    slots: Table<Slot>,
    poses: usize,
    shapes: usize,
    colours: usize,
    derived: usize,
    viewpoint: Option<Viewpoint>,
    ids: Option<Arc<SpaceIds>>,
    /// The read and part-whole vocabularies of the schema the geometry was last read with.
    vocabs: Option<Arc<derive::Vocabs>>,
}

/// Where the viewer stands and looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewpoint {
    /// Where "left" and "in front" point.
    pub frame: Frame,
    /// Where the viewer is (none for the default viewpoint, which looks from afar).
    pub origin: Option<Vec3>,
    /// What it is.
    pub source: ViewpointSource,
}

/// What a viewpoint is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewpointSource {
    /// The pose of the agent's own individual.
    Agent(TermId),
    /// No pose for the agent: facing the placed objects' fronts (their mean +x, reversed).
    FacingFronts,
    /// No pose for the agent, and the objects face every way: looking along the map's x axis.
    MapAxis,
}

impl Viewpoint {
    /// The viewpoint in words, for reports and answers.
    pub fn describe(&self, kb: &Snapshot) -> String {
        // -0.00 said as 0.00
        let f = self.frame.forward.plus(Vec3::ZERO);
        let (fx, fy) = (f.x + 0.0, f.y + 0.0);
        let (fx, fy) = (
            if fx.abs() < 0.005 { 0.0 } else { fx },
            if fy.abs() < 0.005 { 0.0 } else { fy },
        );
        match self.source {
            ViewpointSource::Agent(id) => format!("{}'s pose", kb.name(id)),
            ViewpointSource::FacingFronts => format!(
                "the default viewpoint, facing the objects' fronts (looking along {fx:.2} {fy:.2})"
            ),
            ViewpointSource::MapAxis => {
                "the default viewpoint, looking along the map's x axis".to_string()
            }
        }
    }
}

/// One placed entity, as the read API gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Placement {
    /// The entity.
    pub entity: TermId,
    /// Its pose in the world.
    pub pose: Pose,
    /// The entity whose frame its pose was written in (none: the world's).
    pub frame: Option<TermId>,
    /// Its shape, when known.
    pub shape: Option<Shape>,
    /// Its world-aligned bounds (a point without a shape).
    pub bounds: Aabb,
    /// Its colour (RGBA in 0…1), when known.
    pub rgba: Option<[f64; 4]>,
}

/// What a load read of geometry, and what it derived.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct SpaceReport {
    /// Entities with a pose.
    pub poses: usize,
    /// Entities with a shape.
    pub shapes: usize,
    /// Entities with a colour.
    pub colours: usize,
    /// Spatial facts derived from them (not counting the inverses the reasoner adds).
    pub derived: usize,
    /// The viewpoint they were derived in.
    pub viewpoint: String,
    /// Geometry that could not be read (an entity and why), at most 20.
    pub problems: Vec<String>,
}

impl std::fmt::Display for SpaceReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} poses, {} shapes, {} colours read; {} spatial facts derived, seen from {}",
            self.poses, self.shapes, self.colours, self.derived, self.viewpoint
        )?;
        if !self.problems.is_empty() {
            write!(f, "; unreadable: {}", self.problems.join("; "))?;
        }
        Ok(())
    }
}

impl Space {
    /// Every term the geometry names: the entities placed and the frames they are posed
    /// in, the viewpoint's, the vocabularies it was read and derived with.
    pub(crate) fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        for (id, slot) in self.slots.iter() {
            f(id);
            if let Some((_, Some(frame))) = &slot.geometry.local {
                f(*frame);
            }
        }
        if let Some(Viewpoint {
            source: ViewpointSource::Agent(id),
            ..
        }) = &self.viewpoint
        {
            f(*id);
        }
        if let Some(ids) = &self.ids {
            ids.visit_terms(f);
        }
        if let Some(v) = &self.vocabs {
            v.visit_terms(f);
        }
    }

    /// True when the agent holds no geometry.
    pub fn is_empty(&self) -> bool {
        self.poses + self.shapes + self.colours == 0 && self.ids.is_none()
    }

    /// Every placed entity, in id order.
    pub fn placements(&self) -> impl Iterator<Item = Placement> + '_ {
        self.slots.iter().filter_map(|(id, s)| placement(id, s))
    }

    /// One entity's placement, if it has a pose.
    pub fn placement(&self, id: TermId) -> Option<Placement> {
        placement(id, self.slots.get(id)?)
    }

    /// The viewpoint the spatial facts are in (none without geometry).
    pub fn viewpoint(&self) -> Option<&Viewpoint> {
        self.viewpoint.as_ref()
    }

    /// The number of spatial facts derived (not counting their inverses).
    pub fn derived(&self) -> usize {
        self.derived
    }

    /// What was read and derived (see [`SpaceReport`]); `None` without geometry.
    pub fn report(&self, kb: &Snapshot) -> Option<SpaceReport> {
        if self.is_empty() {
            return None;
        }
        let problems: Vec<String> = self
            .slots
            .iter()
            .flat_map(|(_, s)| s.geometry.problems.iter().cloned())
            .take(20)
            .collect();
        Some(SpaceReport {
            poses: self.poses,
            shapes: self.shapes,
            colours: self.colours,
            derived: self.derived,
            viewpoint: self
                .viewpoint
                .map_or_else(|| "no viewpoint".into(), |v| v.describe(kb)),
            problems,
        })
    }

    /// The derived vocabulary's ids, when the agent holds geometry.
    pub fn ids(&self) -> Option<&SpaceIds> {
        self.ids.as_deref()
    }

    /// True when `p` is a property of the geometry read (a pose, shape or RGB property, or a
    /// link to them) that a person would never say: REG leaves such properties out by
    /// default.
    pub fn is_plumbing(kb: &Snapshot, p: TermId) -> bool {
        let name = kb.name(p);
        vocab::read_role(&name).is_some_and(vocab::is_plumbing)
            && !kb.terms().iri_of(p).is_some_and(|i| i.starts_with(NS))
    }
}

fn placement(entity: TermId, s: &Slot) -> Option<Placement> {
    let pose = s.world?;
    let body = s.body.as_ref()?;
    Some(Placement {
        entity,
        pose,
        frame: s.geometry.local.and_then(|(_, f)| f),
        shape: s.geometry.shape,
        bounds: body.aabb,
        rgba: s.geometry.rgba,
    })
}
