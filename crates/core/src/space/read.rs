//! Reading an object's geometry from its facts, in the two patterns robots write:
//!
//! - SOMA / KnowRob 2: `o hasLocalization [ hasSpaceRegion [ translation "x y z" ;
//!   quaternion "x y z w" ; relativeTo frame? ] ]`, `o hasShape [ hasRegion [ hasDepth d ;
//!   hasWidth w ; hasHeight h ] ]` (or `hasRadius`, `hasLength`), `o hasColor [ hasRegion [
//!   hasRGBValue "r g b a" ] ]`;
//! - KnowRob 1 maps: `perception objectActedOn o ; eventOccursAt m ; startTime t`, `m` a
//!   `RotationMatrix3D` with `m00`…`m33` (translation in `m03 m13 m23`), sizes as
//!   `o depthOfObject d ; widthOfObject w ; heightOfObject h`.
//!
//! World frame, metres, z up. A pose `relativeTo` another placed object is in that object's
//! frame; relative to anything else (the map's frame) it is in the world.

use super::geometry::{Pose, Quat, Vec3};
use super::vocab::{ReadVocab, Role};
use crate::kb::snapshot::Snapshot;
use crate::vocab::TermId;

/// A shape, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A box: depth along the object's x, width along y, height along z.
    Box {
        /// Along x.
        depth: f64,
        /// Along y.
        width: f64,
        /// Along z.
        height: f64,
    },
    /// An upright cylinder.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length, along z.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f64,
    },
}

impl Shape {
    /// Half its extent along the object's own axes (its bounding box).
    pub fn half_extent(&self) -> Vec3 {
        match *self {
            Shape::Box {
                depth,
                width,
                height,
            } => Vec3::new(depth / 2.0, width / 2.0, height / 2.0),
            Shape::Cylinder { radius, length } => Vec3::new(radius, radius, length / 2.0),
            Shape::Sphere { radius } => Vec3::new(radius, radius, radius),
        }
    }

    /// Its volume.
    pub fn volume(&self) -> f64 {
        match *self {
            Shape::Box {
                depth,
                width,
                height,
            } => depth * width * height,
            Shape::Cylinder { radius, length } => std::f64::consts::PI * radius * radius * length,
            Shape::Sphere { radius } => 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3),
        }
    }
}

/// An object's geometry as its facts give it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Geometry {
    /// The pose as written, and the object whose frame it is in (none: the world's).
    pub local: Option<(Pose, Option<TermId>)>,
    /// The shape.
    pub shape: Option<Shape>,
    /// The colour, RGBA in 0…1.
    pub rgba: Option<[f64; 4]>,
    /// What could not be read, said for the load report.
    pub problems: Vec<String>,
}

impl Geometry {
    /// True when nothing was read (nor failed to be).
    pub fn is_empty(&self) -> bool {
        self.local.is_none()
            && self.shape.is_none()
            && self.rgba.is_none()
            && self.problems.is_empty()
    }
}

/// Where an object's pose is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseSlot {
    /// A SOMA 6D pose region (its translation and quaternion texts).
    Region(TermId),
    /// A KnowRob 1 `RotationMatrix3D` (its `mRC` entries).
    Matrix(TermId),
}

/// Reads geometry with a world's read vocabulary.
pub(crate) struct Reader<'a> {
    pub kb: &'a Snapshot,
    pub v: &'a ReadVocab,
}

/// Numbers separated by spaces or commas.
fn numbers(text: &str) -> Option<Vec<f64>> {
    text.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect()
}

impl Reader<'_> {
    /// The objects of `(s, p)` for every property of a role.
    fn values(&self, s: TermId, role: Role) -> Vec<TermId> {
        let mut out: Vec<TermId> = self
            .v
            .props(role)
            .iter()
            .flat_map(|p| self.kb.objects(s, *p))
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The subjects of `(p, o)` for every property of a role.
    fn subjects(&self, o: TermId, role: Role) -> Vec<TermId> {
        let mut out: Vec<TermId> = self
            .v
            .props(role)
            .iter()
            .flat_map(|p| self.kb.subjects(*p, o))
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The literal texts of `(s, role)`.
    fn texts(&self, s: TermId, role: Role) -> Vec<std::sync::Arc<str>> {
        self.values(s, role)
            .into_iter()
            .filter(|o| self.kb.is_literal(*o))
            .map(|o| self.kb.name(o))
            .collect()
    }

    /// One number of `(s, role)`, if written.
    fn number(&self, s: TermId, role: Role) -> Result<Option<f64>, String> {
        match self.texts(s, role).first() {
            None => Ok(None),
            Some(t) => match t.trim().parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(format!("\"{t}\" is not a number")),
            },
        }
    }

    /// The regions of `o`'s qualities of one kind (`quality`: its localization, its shape),
    /// through that kind's own region property or DUL's `hasRegion`.
    fn regions(&self, o: TermId, quality: Role, region: Role) -> Vec<TermId> {
        let mut out: Vec<TermId> = Vec::new();
        for q in self.values(o, quality) {
            out.extend(self.values(q, region));
            out.extend(self.values(q, Role::Region));
        }
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Everything `o`'s facts say of its geometry.
    pub(crate) fn geometry(&self, o: TermId) -> Geometry {
        let mut g = Geometry::default();
        let name = self.kb.name(o);
        match self.soma_pose(o).or_else(|| self.knowrob1_pose(o)) {
            Some(Ok(p)) => g.local = Some(p),
            Some(Err(e)) => g.problems.push(format!("{name}: {e}")),
            None => {}
        }
        match self.shape(o) {
            Ok(s) => g.shape = s,
            Err(e) => g.problems.push(format!("{name}: {e}")),
        }
        match self.colour(o) {
            Ok(c) => g.rgba = c,
            Err(e) => g.problems.push(format!("{name}: {e}")),
        }
        g
    }

    /// Where `o`'s pose is written (the region or matrix [`Reader::geometry`] reads it from).
    pub(crate) fn pose_slot(&self, o: TermId) -> Option<PoseSlot> {
        if let Some(region) = self
            .regions(o, Role::Localization, Role::SpaceRegion)
            .into_iter()
            .find(|r| !self.texts(*r, Role::Translation).is_empty())
        {
            return Some(PoseSlot::Region(region));
        }
        self.latest_matrix(o).map(PoseSlot::Matrix)
    }

    /// The SOMA pattern's pose: the first localization region with a translation.
    fn soma_pose(&self, o: TermId) -> Option<Result<(Pose, Option<TermId>), String>> {
        let region = self
            .regions(o, Role::Localization, Role::SpaceRegion)
            .into_iter()
            .find(|r| !self.texts(*r, Role::Translation).is_empty())?;
        Some(self.region_pose(region))
    }

    /// A 6D pose region: its translation, quaternion (identity when absent) and frame.
    fn region_pose(&self, r: TermId) -> Result<(Pose, Option<TermId>), String> {
        let t = &self.texts(r, Role::Translation)[0];
        let position = match numbers(t).as_deref() {
            Some([x, y, z]) => Vec3::new(*x, *y, *z),
            _ => return Err(format!("translation \"{t}\" is not three numbers")),
        };
        let rotation = match self.texts(r, Role::Quaternion).first() {
            None => Quat::IDENTITY,
            Some(q) => match numbers(q).as_deref() {
                Some([x, y, z, w]) => Quat::normalised(*x, *y, *z, *w)
                    .ok_or_else(|| format!("quaternion \"{q}\" has no length"))?,
                _ => return Err(format!("quaternion \"{q}\" is not four numbers (x y z w)")),
            },
        };
        let frame = self
            .values(r, Role::RelativeTo)
            .into_iter()
            .find(|f| !self.kb.is_literal(*f));
        Ok((Pose { position, rotation }, frame))
    }

    /// The KnowRob 1 pattern's pose: the latest perception's rotation matrix.
    fn knowrob1_pose(&self, o: TermId) -> Option<Result<(Pose, Option<TermId>), String>> {
        let m = self.latest_matrix(o)?;
        Some(self.matrix_pose(m).map(|p| (p, None)))
    }

    /// The rotation matrix of `o`'s latest perception (KnowRob 1).
    fn latest_matrix(&self, o: TermId) -> Option<TermId> {
        let perceptions = self.subjects(o, Role::ActedOn);
        let latest = perceptions
            .iter()
            .filter_map(|p| {
                let m = self.values(*p, Role::OccursAt).into_iter().next()?;
                Some((self.time_of(*p), *p, m))
            })
            .max_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))?;
        Some(latest.2)
    }

    /// When a perception happened: its start time's number (a literal, or the digits a time
    /// point's name ends with), else 0.
    fn time_of(&self, perception: TermId) -> f64 {
        let Some(t) = self.values(perception, Role::StartTime).into_iter().next() else {
            return 0.0;
        };
        let name = self.kb.name(t);
        let digits: String = name
            .chars()
            .rev()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        digits.parse().unwrap_or(0.0)
    }

    /// A `RotationMatrix3D`'s pose.
    fn matrix_pose(&self, m: TermId) -> Result<Pose, String> {
        let mut e = [[0.0f64; 4]; 4];
        for (r, row) in (0u8..).zip(e.iter_mut()) {
            for (c, cell) in (0u8..).zip(row.iter_mut()) {
                let role = Role::Matrix(r, c);
                *cell = self
                    .number(m, role)
                    .map_err(|err| format!("matrix entry m{r}{c}: {err}"))?
                    .unwrap_or(if r == c { 1.0 } else { 0.0 });
            }
        }
        let rot = [
            [e[0][0], e[0][1], e[0][2]],
            [e[1][0], e[1][1], e[1][2]],
            [e[2][0], e[2][1], e[2][2]],
        ];
        let rotation =
            Quat::from_matrix(rot).ok_or_else(|| "its matrix is not a rotation".to_string())?;
        Ok(Pose {
            position: Vec3::new(e[0][3], e[1][3], e[2][3]),
            rotation,
        })
    }

    /// The shape: a SOMA shape region's dimensions, else KnowRob 1's sizes.
    fn shape(&self, o: TermId) -> Result<Option<Shape>, String> {
        for b in self.regions(o, Role::Shape, Role::ShapeRegion) {
            if let Some(shape) = self.region_shape(b)? {
                return Ok(Some(shape));
            }
        }
        let d = self.number(o, Role::ObjectDepth)?;
        let w = self.number(o, Role::ObjectWidth)?;
        let h = self.number(o, Role::ObjectHeight)?;
        Ok(match (d, w, h) {
            (Some(depth), Some(width), Some(height)) => Some(checked(Shape::Box {
                depth,
                width,
                height,
            })?),
            _ => None,
        })
    }

    fn region_shape(&self, b: TermId) -> Result<Option<Shape>, String> {
        let d = self.number(b, Role::Depth)?;
        let w = self.number(b, Role::Width)?;
        let h = self.number(b, Role::Height)?;
        let r = self.number(b, Role::Radius)?;
        let l = self.number(b, Role::Length)?;
        let shape = match (d, w, h, r, l) {
            (Some(depth), Some(width), Some(height), ..) => Shape::Box {
                depth,
                width,
                height,
            },
            (.., Some(radius), Some(length)) => Shape::Cylinder { radius, length },
            (_, _, Some(length), Some(radius), None) => Shape::Cylinder { radius, length },
            (.., Some(radius), None) => Shape::Sphere { radius },
            _ => return Ok(None),
        };
        checked(shape).map(Some)
    }

    /// The colour: a colour quality's region's RGB value.
    fn colour(&self, o: TermId) -> Result<Option<[f64; 4]>, String> {
        for c in self.values(o, Role::Colour) {
            for r in self.values(c, Role::Region) {
                if let Some(t) = self.texts(r, Role::Rgb).first() {
                    return super::colour::parse_rgb(t)
                        .map(Some)
                        .ok_or_else(|| format!("RGB value \"{t}\" is not three or four numbers"));
                }
            }
        }
        Ok(None)
    }

    /// The entities whose geometry a fact about `x` may change: `x` itself and the objects
    /// it is (part of) the geometry of, up the SOMA pattern's links and from a KnowRob 1
    /// perception or matrix to its object.
    pub(crate) fn owners(&self, x: TermId, out: &mut Vec<TermId>) {
        out.push(x);
        let qualities = |n: TermId| {
            let mut q = self.subjects(n, Role::Localization);
            q.extend(self.subjects(n, Role::Shape));
            q.extend(self.subjects(n, Role::Colour));
            q
        };
        out.extend(qualities(x));
        let mut holders = self.subjects(x, Role::SpaceRegion);
        holders.extend(self.subjects(x, Role::ShapeRegion));
        holders.extend(self.subjects(x, Role::Region));
        for h in holders {
            out.extend(qualities(h));
        }
        let mut perceptions = self.subjects(x, Role::OccursAt);
        perceptions.push(x);
        for p in perceptions {
            out.extend(self.values(p, Role::ActedOn));
        }
    }

    /// The objects whose pose is written in `o`'s frame.
    pub(crate) fn dependents(&self, o: TermId) -> Vec<TermId> {
        let mut out = Vec::new();
        for region in self.subjects(o, Role::RelativeTo) {
            let mut qualities = self.subjects(region, Role::SpaceRegion);
            qualities.extend(self.subjects(region, Role::Region));
            for l in qualities {
                out.extend(self.subjects(l, Role::Localization));
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// A shape whose dimensions are positive.
fn checked(shape: Shape) -> Result<Shape, String> {
    let h = shape.half_extent();
    if h.x >= 0.0 && h.y >= 0.0 && h.z >= 0.0 && h.is_finite() {
        Ok(shape)
    } else {
        Err(format!("a shape's dimensions must be ≥ 0, not {shape:?}"))
    }
}
