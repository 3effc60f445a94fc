//! Deriving the spatial facts of a snapshot, from scratch or incrementally after a batch (see
//! the module doc of [`crate::space`]).

use super::colour;
use super::geometry::{OrientedBox, Pose, Vec3};
use super::ranks;
use super::read::{Geometry, Reader};
use super::relations::{self, Body, Frame};
use super::vocab::{Derived, ReadVocab, Rel, Role, SpaceIds, Word};
use super::{Slot, Space, Viewpoint, ViewpointSource};
use crate::kb::schema::Schema;
use crate::kb::snapshot::{GEOMETRIC, Snapshot};
use crate::reason;
use crate::vocab::{Literal, TermId, XSD};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::Arc;

type Fact = (TermId, TermId, TermId);

/// Keeps `kb`'s geometry and spatial facts consistent after a batch was applied to `base`:
/// `changed` are the batch's asserted relation changes (added and removed), `typed` the
/// individuals whose asserted types changed, `full` set when every inference was computed
/// again (a schema change): then everything is derived again.
pub fn maintain(
    base: &Snapshot,
    kb: &mut Snapshot,
    changed: &[Fact],
    typed: &[TermId],
    full: bool,
) {
    run(Some(base), kb, changed, typed, full);
}

/// Derives the geometry and spatial facts of a snapshot whose inferences were all computed
/// again (a snapshot rebuilt from its asserted state).
pub fn maintain_all(kb: &mut Snapshot) {
    run(None, kb, &[], &[], true);
}

/// Derives the spatial facts again when the snapshot now belongs to an agent of another
/// name (a fork) whose viewpoint differs; true when it did (the caller gives the snapshot a
/// new content stamp).
pub fn renamed(kb: &mut Snapshot) -> bool {
    if kb.space.is_empty() {
        return false;
    }
    let now = viewpoint_of(kb, &kb.space, &kb.agent);
    if kb.space.viewpoint == Some(now) {
        return false;
    }
    run(None, kb, &[], &[], true);
    kb.merge_pending_incoming();
    true
}

/// The properties that relate parts and wholes (by their well-known local names, and their
/// sub-properties): an object is in no spatial relation with its parts or its wholes.
#[derive(Debug)]
struct PartProps {
    /// `whole p part`.
    down: Vec<TermId>,
    /// `part p whole`.
    up: Vec<TermId>,
}

const WHOLE_TO_PART: &[&str] = &[
    "hasPart",
    "hasProperPart",
    "hasComponent",
    "hasPhysicalComponent",
    "properPhysicalParts",
    "physicalParts",
];
const PART_TO_WHOLE: &[&str] = &[
    "isPartOf",
    "isPropertPartOf",
    "isProperPartOf",
    "isComponentOf",
    "isPhysicalComponentOf",
];

impl PartProps {
    fn of(kb: &Snapshot) -> PartProps {
        let ids = |names: &[&str]| {
            let mut out: Vec<TermId> = names
                .iter()
                .flat_map(|n| kb.terms().candidates(n))
                .flat_map(|p| kb.schema().property_descendants(p).to_vec())
                .collect();
            out.sort_unstable();
            out.dedup();
            out
        };
        PartProps {
            down: ids(WHOLE_TO_PART),
            up: ids(PART_TO_WHOLE),
        }
    }

    fn contains(&self, p: TermId) -> bool {
        self.down.binary_search(&p).is_ok() || self.up.binary_search(&p).is_ok()
    }

    /// The wholes of `x` (`up`) or its parts, transitively (bounded).
    fn reach(&self, kb: &Snapshot, x: TermId, up: bool) -> FxHashSet<TermId> {
        let mut seen = FxHashSet::default();
        let mut level = vec![x];
        for _ in 0..8 {
            let mut next = Vec::new();
            for n in level {
                let (forward, backward) = if up {
                    (&self.up, &self.down)
                } else {
                    (&self.down, &self.up)
                };
                for p in forward {
                    next.extend(kb.objects(n, *p).filter(|o| seen.insert(*o)));
                }
                for p in backward {
                    next.extend(kb.subjects(*p, n).filter(|s| seen.insert(*s)));
                }
            }
            if next.is_empty() || seen.len() > 256 {
                break;
            }
            level = next;
        }
        seen.remove(&x);
        seen
    }
}

/// The read vocabulary and the part-whole properties of a schema: the properties of facts
/// are the schema's, so these change only with it (and are kept with the snapshot's space).
#[derive(Debug)]
pub(crate) struct Vocabs {
    schema: Arc<Schema>,
    read: ReadVocab,
    parts: PartProps,
}

impl Vocabs {
    /// Every id the vocabularies name (and the schema they were read with).
    pub(crate) fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        self.read.visit_terms(f);
        self.parts
            .down
            .iter()
            .chain(&self.parts.up)
            .for_each(|x| f(*x));
        self.schema.visit_terms(f);
    }

    /// The vocabularies of `kb`'s schema: `cached` when it is of that schema.
    fn of(kb: &Snapshot, cached: Option<&Arc<Vocabs>>) -> Arc<Vocabs> {
        match cached {
            Some(v) if Arc::ptr_eq(&v.schema, &kb.schema) => v.clone(),
            _ => Arc::new(Vocabs {
                schema: kb.schema.clone(),
                read: ReadVocab::of(kb),
                parts: PartProps::of(kb),
            }),
        }
    }
}

fn run(base: Option<&Snapshot>, kb: &mut Snapshot, changed: &[Fact], typed: &[TermId], full: bool) {
    if !full && changed.is_empty() && (typed.is_empty() || kb.space.is_empty()) {
        return;
    }
    let vocabs = Vocabs::of(kb, kb.space.vocabs.as_ref());
    if vocabs.read.is_empty() && kb.space.is_empty() {
        kb.space.vocabs = Some(vocabs);
        return;
    }
    let (v, parts) = (&vocabs.read, &vocabs.parts);
    let mut space = std::mem::take(&mut kb.space);
    space.vocabs = Some(vocabs.clone());
    // what to read again, and whose relations to derive again though it did not move
    let mut dirty: Vec<TermId> = Vec::new();
    let mut scope: Vec<TermId> = Vec::new();
    if full {
        dirty = geometry_holders(kb, v);
        dirty.extend(space.slots.iter().map(|(id, _)| id));
    } else {
        for &(s, p, o) in changed {
            for snap in [Some(&*kb), base].into_iter().flatten() {
                if v.role(p).is_some() {
                    let reader = Reader { kb: snap, v };
                    reader.owners(s, &mut dirty);
                    if !snap.is_literal(o) {
                        reader.owners(o, &mut dirty);
                    }
                } else if parts.contains(p) {
                    for x in [s, o] {
                        scope.push(x);
                        scope.extend(parts.reach(snap, x, true));
                        scope.extend(parts.reach(snap, x, false));
                    }
                }
            }
        }
    }
    dirty.sort_unstable();
    dirty.dedup();
    if !full && dirty.is_empty() && scope.is_empty() && typed.is_empty() {
        kb.space = space;
        return;
    }
    let reread = Reread::run(kb, v, &mut space, dirty);
    scope.extend(reread.moved.iter().copied());
    // the viewpoint, and the vocabulary when geometry came or went
    let holds_geometry = space.poses + space.shapes + space.colours > 0;
    let viewpoint = holds_geometry.then(|| viewpoint_of(kb, &space, &kb.agent));
    let mut everything = full || viewpoint != space.viewpoint;
    space.viewpoint = viewpoint;
    if holds_geometry && space.ids.is_none() {
        space.ids = Some(Arc::new(SpaceIds::intern(kb.terms())));
    }
    if holds_geometry != kb.schema.builtin().is_some() {
        let builtin = space
            .ids
            .as_ref()
            .filter(|_| holds_geometry)
            .map(|ids| Arc::new(ids.axioms()));
        kb.schema = Arc::new(Schema::build_with(kb.schema.axioms().clone(), builtin));
        reason::rematerialise(kb);
        space.vocabs = Some(Vocabs::of(kb, None));
        space.derived = 0;
        everything = true;
    }
    if !holds_geometry {
        space.ids = None;
        space.viewpoint = None;
        kb.space = space;
        return;
    }
    let ids = space.ids.clone().expect("interned above");
    let facts = Derivation {
        kb,
        space: &space,
        ids: &ids,
        parts,
    };
    let (old, new) = if everything {
        (facts.all_geometric(), facts.all())
    } else {
        scope.sort_unstable();
        scope.dedup();
        let mut sized: Vec<TermId> = reread.resized;
        for t in typed {
            sized.push(*t);
            if let Some(c) = base.and_then(|b| class_of(b, *t)) {
                sized.extend(peers(kb, &space, c));
            }
        }
        (
            facts.incident_geometric(&scope, &sized),
            facts.around(&scope, &sized),
        )
    };
    let mut removed: Vec<Fact> = old.difference(&new).copied().collect();
    let mut added: Vec<Fact> = new.difference(&old).copied().collect();
    removed.sort_unstable();
    added.sort_unstable();
    space.derived = (space.derived + added.len()).saturating_sub(removed.len());
    kb.space = space;
    reason::remove_premises(kb, &removed, GEOMETRIC);
    reason::add_premises(kb, &added, GEOMETRIC);
}

/// Every entity with a fact of the geometry patterns: the subjects of a localization, shape,
/// colour or KnowRob 1 size, and the objects of a perception.
fn geometry_holders(kb: &Snapshot, v: &ReadVocab) -> Vec<TermId> {
    let mut out = Vec::new();
    for (id, e) in kb.entities() {
        for edge in &e.out {
            match v.role(edge.p) {
                Some(
                    Role::Localization
                    | Role::Shape
                    | Role::Colour
                    | Role::ObjectDepth
                    | Role::ObjectWidth
                    | Role::ObjectHeight,
                ) => out.push(id),
                Some(Role::ActedOn) if !kb.is_literal(edge.o) => out.push(edge.o),
                _ => {}
            }
        }
    }
    out
}

/// The geometry read again after a batch.
struct Reread {
    /// The entities whose slot changed.
    moved: Vec<TermId>,
    /// Those whose shape changed (their class's size words may change).
    resized: Vec<TermId>,
}

impl Reread {
    /// Reads `dirty` again, then places again every object posed in the frame of one that
    /// moved; updates the counts.
    fn run(kb: &Snapshot, v: &ReadVocab, space: &mut Space, dirty: Vec<TermId>) -> Reread {
        let reader = Reader { kb, v };
        let mut out = Reread {
            moved: Vec::new(),
            resized: Vec::new(),
        };
        let mut work: Vec<(TermId, bool)> = dirty.into_iter().rev().map(|d| (d, true)).collect();
        let mut visits: FxHashMap<TermId, u32> = FxHashMap::default();
        while let Some((x, read)) = work.pop() {
            let visit = visits.entry(x).or_insert(0);
            *visit += 1;
            let old = space.slots.get(x).cloned().unwrap_or_default();
            let mut geometry = if read {
                reader.geometry(x)
            } else {
                old.geometry.clone()
            };
            if *visit > 16 {
                geometry.problems.push(format!(
                    "{}: its pose is in a frame that is in its own (a cycle of relativeTo)",
                    kb.name(x)
                ));
                geometry.local = None;
            }
            let world = place(space, &geometry, x);
            let body = world.map(|pose| {
                let half = geometry.shape.map_or(Vec3::ZERO, |s| s.half_extent());
                Body::new(x, OrientedBox { pose, half })
            });
            let new = Slot {
                geometry,
                world,
                body,
            };
            if new == old {
                continue;
            }
            count(space, &old, -1);
            count(space, &new, 1);
            if new.world != old.world {
                work.extend(reader.dependents(x).into_iter().map(|d| (d, false)));
            }
            if new.geometry.shape != old.geometry.shape {
                out.resized.push(x);
            }
            *space.slots.get_mut(x) = new;
            out.moved.push(x);
        }
        out.moved.sort_unstable();
        out.moved.dedup();
        out
    }
}

fn count(space: &mut Space, s: &Slot, sign: isize) {
    let add = |n: &mut usize, present: bool| {
        if present {
            *n = n.saturating_add_signed(sign);
        }
    };
    add(&mut space.poses, s.world.is_some());
    add(&mut space.shapes, s.geometry.shape.is_some());
    add(&mut space.colours, s.geometry.rgba.is_some());
}

/// The world pose of a geometry: as written, or in the frame of the placed object it names.
fn place(space: &Space, g: &Geometry, x: TermId) -> Option<Pose> {
    let (local, frame) = g.local?;
    let parent = frame
        .filter(|f| *f != x)
        .and_then(|f| space.slots.get(f))
        .and_then(|s| s.world);
    Some(match parent {
        Some(p) => local.in_frame_of(p),
        None => local,
    })
}

/// The default viewpoint's directions are snapped to this many per turn, so that an object
/// turning a little does not turn the viewer.
const DEFAULT_DIRECTIONS: f64 = 24.0;

/// The viewpoint the facts are seen from: the pose of the individual named like the agent,
/// else the default.
fn viewpoint_of(kb: &Snapshot, space: &Space, perspective: &str) -> Viewpoint {
    let own = kb
        .find(perspective)
        .and_then(|id| Some((id, space.slots.get(id)?.world?)));
    if let Some((id, pose)) = own
        && let Some(frame) = Frame::looking(pose.forward())
    {
        return Viewpoint {
            frame,
            origin: Some(pose.position),
            source: ViewpointSource::Agent(id),
        };
    }
    // the fronts of the objects with a shape, their +x
    let (mut sum, mut n) = (Vec3::ZERO, 0usize);
    for (_, s) in space.slots.iter() {
        if let (Some(b), Some(_)) = (&s.body, s.geometry.shape) {
            let f = b.obb.pose.forward();
            if let Some(h) = Vec3::new(f.x, f.y, 0.0).unit() {
                sum = sum.plus(h);
                n += 1;
            }
        }
    }
    let mean = if n == 0 {
        Vec3::ZERO
    } else {
        sum.scale(1.0 / n as f64)
    };
    if mean.norm() >= 0.3 {
        let step = std::f64::consts::TAU / DEFAULT_DIRECTIONS;
        let angle = ((-mean.y).atan2(-mean.x) / step).round() * step;
        let frame = Frame::looking(Vec3::new(angle.cos(), angle.sin(), 0.0)).expect("unit");
        return Viewpoint {
            frame,
            origin: None,
            source: ViewpointSource::FacingFronts,
        };
    }
    Viewpoint {
        frame: Frame::looking(Vec3::X).expect("unit"),
        origin: None,
        source: ViewpointSource::MapAxis,
    }
}

/// The class an object's size is compared within: its deepest asserted type.
fn class_of(kb: &Snapshot, x: TermId) -> Option<TermId> {
    let schema = kb.schema();
    kb.entity(x).asserted_types.iter().copied().max_by_key(|c| {
        (
            schema.class(*c).map_or(0, |i| i.depth),
            std::cmp::Reverse(*c),
        )
    })
}

/// The objects with a shape whose class is `c`.
fn peers(kb: &Snapshot, space: &Space, c: TermId) -> Vec<TermId> {
    kb.instances(c)
        .iter()
        .copied()
        .filter(|x| {
            space
                .slots
                .get(*x)
                .is_some_and(|s| s.geometry.shape.is_some())
        })
        .filter(|x| class_of(kb, *x) == Some(c))
        .collect()
}

/// The placed objects whose class is `c` (the members its ranks are counted among).
fn placed(kb: &Snapshot, space: &Space, c: TermId) -> Vec<TermId> {
    kb.instances(c)
        .iter()
        .copied()
        .filter(|x| space.slots.get(*x).is_some_and(|s| s.body.is_some()))
        .filter(|x| class_of(kb, *x) == Some(c))
        .collect()
}

/// A size stands out when it is at least this many times the median of its peers' (or at
/// most its inverse).
const STANDS_OUT: f64 = 2.0;
/// Sizes are compared among at least this many objects of a class.
const PEERS: usize = 3;

/// The spatial facts of a snapshot's geometry.
struct Derivation<'a> {
    kb: &'a Snapshot,
    space: &'a Space,
    ids: &'a SpaceIds,
    parts: &'a PartProps,
}

impl Derivation<'_> {
    fn bodies(&self) -> Vec<&Body> {
        self.space
            .slots
            .iter()
            .filter_map(|(_, s)| s.body.as_ref())
            .collect()
    }

    fn viewer(&self) -> Option<TermId> {
        match self.space.viewpoint?.source {
            ViewpointSource::Agent(id) => Some(id),
            _ => None,
        }
    }

    fn frame(&self) -> Frame {
        self.space
            .viewpoint
            .map_or_else(|| Frame::looking(Vec3::X).expect("unit"), |v| v.frame)
    }

    fn relate(&self, a: &Body, b: &Body, out: &mut FxHashSet<Fact>) {
        let viewer = self.viewer();
        let directional = viewer != Some(a.id) && viewer != Some(b.id);
        let mut rels = Vec::new();
        relations::relate(a, b, &self.frame(), directional, &mut rels);
        out.extend(rels.into_iter().map(|(s, r, o)| (s, self.ids.rel(r), o)));
    }

    /// Every spatial fact of the geometry.
    fn all(&self) -> FxHashSet<Fact> {
        let mut out = FxHashSet::default();
        let mut bodies = self.bodies();
        bodies.sort_by(|a, b| a.aabb.min.x.total_cmp(&b.aabb.min.x));
        let wholes: FxHashMap<TermId, FxHashSet<TermId>> = bodies
            .iter()
            .map(|b| (b.id, self.parts.reach(self.kb, b.id, true)))
            .collect();
        let kin = |a: TermId, b: TermId| wholes[&a].contains(&b) || wholes[&b].contains(&a);
        for (i, a) in bodies.iter().enumerate() {
            for b in &bodies[i + 1..] {
                if b.aabb.min.x > a.aabb.max.x + relations::NEAR_MAX {
                    break;
                }
                if relations::may_relate(a, b) && !kin(a.id, b.id) {
                    self.relate(a, b, &mut out);
                }
            }
        }
        let everyone: Vec<TermId> = self.space.slots.iter().map(|(id, _)| id).collect();
        self.words(&everyone, &everyone, &mut out);
        out
    }

    /// The spatial facts of the pairs `scope` is in, and the words of `scope` (their size
    /// words also for the peers of those in `sized`).
    fn around(&self, scope: &[TermId], sized: &[TermId]) -> FxHashSet<Fact> {
        let mut out = FxHashSet::default();
        let bodies = self.bodies();
        for &m in scope {
            let Some(a) = self.space.slots.get(m).and_then(|s| s.body.as_ref()) else {
                continue;
            };
            let up = self.parts.reach(self.kb, m, true);
            let down = self.parts.reach(self.kb, m, false);
            for b in &bodies {
                // a pair within the scope is related once, from its smaller member
                if b.id == m || (b.id < m && scope.binary_search(&b.id).is_ok()) {
                    continue;
                }
                if relations::may_relate(a, b) && !up.contains(&b.id) && !down.contains(&b.id) {
                    self.relate(a, b, &mut out);
                }
            }
        }
        let mut sizes: Vec<TermId> = scope.to_vec();
        for x in sized {
            sizes.push(*x);
            if let Some(c) = class_of(self.kb, *x) {
                sizes.extend(peers(self.kb, self.space, c));
            }
        }
        sizes.sort_unstable();
        sizes.dedup();
        // the words of `sizes`, and the ranks in their classes (a move changes its peers')
        self.words(scope, &sizes, &mut out);
        out
    }

    /// The colour words of `coloured` and the size words of `sized`.
    fn words(&self, coloured: &[TermId], sized: &[TermId], out: &mut FxHashSet<Fact>) {
        let terms = self.kb.terms();
        for &x in coloured {
            let Some([r, g, b, _]) = self.space.slots.get(x).and_then(|s| s.geometry.rgba) else {
                continue;
            };
            if let Some(words) = colour::name(r, g, b) {
                let lit = SpaceIds::word_literal(terms, words.basic);
                out.insert((x, self.ids.word(Word::Colour), lit));
                if let Some(shaded) = &words.shaded {
                    let lit = SpaceIds::word_literal(terms, shaded);
                    out.insert((x, self.ids.word(Word::Shade), lit));
                }
            }
        }
        let mut by_class: FxHashMap<TermId, Vec<TermId>> = FxHashMap::default();
        for &x in sized {
            if let Some(c) = class_of(self.kb, x) {
                by_class.entry(c).or_default().push(x);
            }
        }
        let viewer = self.space.viewpoint.map(|v| ranks::Viewer {
            frame: v.frame,
            origin: v.origin,
        });
        for c in by_class.keys() {
            let Some(viewer) = &viewer else { break };
            let members: Vec<(TermId, Vec3)> = placed(self.kb, self.space, *c)
                .into_iter()
                .filter(|x| Some(*x) != self.viewer())
                .filter_map(|x| Some((x, self.space.slots.get(x)?.body.as_ref()?.centre())))
                .collect();
            let bodies: Vec<&Body> = members
                .iter()
                .filter_map(|(x, _)| self.space.slots.get(*x)?.body.as_ref())
                .collect();
            let mut stacked = Vec::new();
            ranks::stacks(&bodies, &mut stacked);
            for (x, place) in stacked {
                let lit = SpaceIds::word_literal(terms, place);
                out.insert((x, self.ids.word(Word::Stack), lit));
            }
            let mut found = Vec::new();
            ranks::ranks(&members, viewer, &mut found);
            for (x, word, rank) in found {
                let lit =
                    terms.literal(Literal::typed(&rank.to_string(), &format!("{XSD}integer")));
                out.insert((x, self.ids.word(word), lit));
            }
        }
        for (c, members) in by_class {
            let volumes: Vec<(TermId, f64)> = peers(self.kb, self.space, c)
                .into_iter()
                .filter_map(|p| {
                    let shape = self.space.slots.get(p)?.geometry.shape?;
                    Some((p, shape.volume()))
                })
                .collect();
            if volumes.len() < PEERS {
                continue;
            }
            for x in members {
                let Some(word) = size_word(x, &volumes) else {
                    continue;
                };
                let lit = SpaceIds::word_literal(terms, word);
                out.insert((x, self.ids.word(Word::RelativeSize), lit));
            }
        }
    }

    /// Every fact the snapshot holds from geometry.
    fn all_geometric(&self) -> FxHashSet<Fact> {
        let mut out = FxHashSet::default();
        for (id, e) in self.kb.entities() {
            out.extend(
                e.out
                    .iter()
                    .filter(|edge| edge.geometric())
                    .map(|edge| (id, edge.p, edge.o)),
            );
        }
        out
    }

    /// The facts from geometry with a member of `scope` at either end, and the size words
    /// of `sized` and its classes' peers.
    fn incident_geometric(&self, scope: &[TermId], sized: &[TermId]) -> FxHashSet<Fact> {
        let kb = self.kb;
        let mut out = FxHashSet::default();
        let geometric = |s: TermId, p: TermId, o: TermId| kb.fact_flags(s, p, o) & GEOMETRIC != 0;
        for &x in scope {
            for edge in kb.entity(x).out.iter().filter(|e| e.geometric()) {
                out.insert((x, edge.p, edge.o));
            }
            for r in Rel::ALL {
                let p = self.ids.rel(r);
                out.extend(
                    kb.subjects(p, x)
                        .filter(|s| geometric(*s, p, x))
                        .map(|s| (s, p, x)),
                );
            }
        }
        let size = self.ids.word(Word::RelativeSize);
        let mut sizes: Vec<TermId> = sized.to_vec();
        for x in sized {
            if let Some(c) = class_of(kb, *x) {
                sizes.extend(peers(kb, self.space, c));
            }
        }
        for x in sizes {
            for edge in kb.entity(x).out_with(size).iter().filter(|e| e.geometric()) {
                out.insert((x, size, edge.o));
            }
        }
        let mut classes: Vec<TermId> = scope
            .iter()
            .chain(sized)
            .filter_map(|x| class_of(kb, *x))
            .collect();
        classes.sort_unstable();
        classes.dedup();
        for c in classes {
            for x in placed(kb, self.space, c) {
                for w in Word::AMONG_PEERS {
                    let p = self.ids.word(w);
                    for edge in kb.entity(x).out_with(p).iter().filter(|e| e.geometric()) {
                        out.insert((x, p, edge.o));
                    }
                }
            }
        }
        out
    }
}

/// "big" or "small" when `x`'s volume stands out against the median of its peers'.
fn size_word(x: TermId, volumes: &[(TermId, f64)]) -> Option<&'static str> {
    let own = volumes.iter().find(|(p, _)| *p == x)?.1;
    let mut others: Vec<f64> = volumes
        .iter()
        .filter(|(p, _)| *p != x)
        .map(|(_, v)| *v)
        .collect();
    others.sort_by(f64::total_cmp);
    let median = others[others.len() / 2];
    if median <= 0.0 {
        return None;
    }
    if own >= STANDS_OUT * median {
        Some("big")
    } else if own * STANDS_OUT <= median {
        Some("small")
    } else {
        None
    }
}

/// The asserted facts a fact derived from geometry rests on: those of the geometry of its
/// subject and (for a relation) of its object.
pub fn premises(kb: &Snapshot, s: TermId, o: TermId) -> Vec<Fact> {
    let v = ReadVocab::of(kb);
    let mut out = Vec::new();
    for x in [s, o] {
        if kb.is_literal(x) {
            continue;
        }
        let mut nodes = vec![x];
        // a KnowRob 1 perception of it, and its matrix
        for p in v.props(Role::ActedOn) {
            for perception in kb.subjects(*p, x) {
                out.push((perception, *p, x));
                nodes.push(perception);
            }
        }
        let mut seen = FxHashSet::default();
        while let Some(n) = nodes.pop() {
            if !seen.insert(n) || seen.len() > 64 {
                continue;
            }
            for edge in kb.entity(n).out.iter().filter(|e| e.asserted()) {
                match v.role(edge.p) {
                    None | Some(Role::ActedOn) => {}
                    Some(_) => {
                        out.push((n, edge.p, edge.o));
                        if !kb.is_literal(edge.o) {
                            nodes.push(edge.o);
                        }
                    }
                }
            }
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// Why a fact derived from geometry holds, in words (`None` when it is not one).
pub fn explain(kb: &Snapshot, s: TermId, p: TermId, o: TermId) -> Option<String> {
    let space = kb.space();
    let ids = space.ids()?;
    let slot = |x: TermId| space.slots.get(x);
    let viewpoint = space.viewpoint?.describe(kb);
    match ids.derived(p)? {
        Derived::Word(Word::Colour | Word::Shade) => {
            let [r, g, b, _] = slot(s)?.geometry.rgba?;
            Some(format!(
                "its RGB value {r:.2} {g:.2} {b:.2} is called {}",
                kb.name(o)
            ))
        }
        Derived::Word(Word::RelativeSize) => {
            let v = slot(s)?.geometry.shape?.volume();
            let c = class_of(kb, s)?;
            let n = peers(kb, space, c).len();
            Some(format!(
                "its volume, {v:.4} m³, stands out among the {n} objects of class {} \
                 (at least {STANDS_OUT}× or at most 1/{STANDS_OUT} of the median of the others)",
                kb.name(c)
            ))
        }
        Derived::Word(Word::Stack) => {
            let c = class_of(kb, s)?;
            Some(format!(
                "it is the {} one of a vertical stack of objects of class {} (footprints \
                 overlapping, one over the other)",
                kb.name(o),
                kb.name(c)
            ))
        }
        Derived::Word(rank) => {
            let c = class_of(kb, s)?;
            let n = placed(kb, space, c).len();
            Some(format!(
                "its centre is clearly ({} m or more) the {} among the {n} placed objects \
                 of class {}, as seen from {viewpoint}",
                ranks::CLEAR,
                match rank.said() {
                    super::vocab::Said::Rank(w) =>
                        crate::grammar::english::ordinal_superlative(kb.name(o).parse().ok()?, w),
                    super::vocab::Said::Adjective => return None,
                },
                kb.name(c)
            ))
        }
        Derived::Rel(rel) => {
            let (a, b) = (slot(s)?.body.as_ref()?, slot(o)?.body.as_ref()?);
            let gap = a.aabb.gap(&b.aabb);
            let how = match rel {
                Rel::Inside => "its box lies within the other's".to_string(),
                Rel::OnTopOf => format!(
                    "its bottom ({:.3} m) touches the other's top ({:.3} m), over its footprint",
                    a.aabb.min.z, b.aabb.max.z
                ),
                Rel::Above => format!(
                    "their footprints overlap and its bottom ({:.3} m) is over the other's top ({:.3} m)",
                    a.aabb.min.z, b.aabb.max.z
                ),
                Rel::NextTo => format!("side by side, {gap:.3} m apart"),
                Rel::Near => format!(
                    "{gap:.3} m apart (near under {:.2} m)",
                    relations::near_gap(a, b)
                ),
                Rel::LeftOf => format!("{gap:.3} m apart, to the left as seen from {viewpoint}"),
                Rel::InFrontOf => {
                    format!("{gap:.3} m apart, nearer the viewer as seen from {viewpoint}")
                }
                _ => return None,
            };
            Some(format!("from the poses and shapes: {how}"))
        }
    }
}
