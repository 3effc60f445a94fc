//! The two vocabularies of space: the one geometry is *read* in (SOMA's and KnowRob's
//! properties, matched by local name as every bare name is), and the one derived facts are
//! *written* in (`http://kbreg.org/space#`, declared by kbreg in every agent that holds
//! geometry, never asserted).

use crate::kb::schema::{PropertyKind, SchemaAxioms};
use crate::kb::snapshot::Snapshot;
use crate::vocab::{Interner, Literal, TermId};
use rustc_hash::FxHashMap;

/// The namespace of the derived spatial vocabulary.
pub const NS: &str = "http://kbreg.org/space#";

/// A derived spatial relation. The first seven are what the derivation writes; the others
/// are their inverses, which the reasoner concludes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rel {
    /// Left of, from the agent's viewpoint.
    LeftOf,
    /// In front of (nearer the viewer).
    InFrontOf,
    /// Higher up, over the other's footprint, not touching.
    Above,
    /// Resting on the other's top.
    OnTopOf,
    /// Inside the other's box.
    Inside,
    /// Side by side, nearly touching.
    NextTo,
    /// Close, not side by side.
    Near,
    /// Right of (the inverse of [`Rel::LeftOf`]).
    RightOf,
    /// Behind (the inverse of [`Rel::InFrontOf`]).
    Behind,
    /// Lower down (the inverse of [`Rel::Above`]).
    Below,
    /// Bearing the other (the inverse of [`Rel::OnTopOf`]).
    Under,
    /// Holding the other inside (the inverse of [`Rel::Inside`]).
    Contains,
}

impl Rel {
    /// Every relation, the derived ones first.
    pub const ALL: [Rel; 12] = [
        Rel::LeftOf,
        Rel::InFrontOf,
        Rel::Above,
        Rel::OnTopOf,
        Rel::Inside,
        Rel::NextTo,
        Rel::Near,
        Rel::RightOf,
        Rel::Behind,
        Rel::Below,
        Rel::Under,
        Rel::Contains,
    ];

    /// The local name under [`NS`].
    pub fn local_name(self) -> &'static str {
        match self {
            Rel::LeftOf => "leftOf",
            Rel::InFrontOf => "inFrontOf",
            Rel::Above => "above",
            Rel::OnTopOf => "onTopOf",
            Rel::Inside => "inside",
            Rel::NextTo => "nextTo",
            Rel::Near => "near",
            Rel::RightOf => "rightOf",
            Rel::Behind => "behind",
            Rel::Below => "below",
            Rel::Under => "under",
            Rel::Contains => "contains",
        }
    }

    /// True when the relation depends on where the viewer stands.
    pub fn viewer_relative(self) -> bool {
        matches!(
            self,
            Rel::LeftOf | Rel::RightOf | Rel::InFrontOf | Rel::Behind
        )
    }
}

/// A derived word of an object, a literal value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Word {
    /// Its basic colour term, from its RGB value ("blue").
    Colour,
    /// Its colour with a shade, where the lightness stands out ("light blue").
    Shade,
    /// "big" or "small", where its size stands out among the objects of its class.
    RelativeSize,
    /// Its rank from the left among the objects of its class, in the viewpoint (1: "the
    /// leftmost", 2: "the second leftmost"), where it is clear.
    Leftmost,
    /// Its rank from the right.
    Rightmost,
    /// Its rank from the top ("the highest").
    Highest,
    /// Its rank from the bottom ("the lowest").
    Lowest,
    /// Its rank by closeness to the viewer ("the closest"), when the viewer has a place.
    Closest,
    /// "top", "middle" or "bottom": its place in a vertical stack of objects of its class.
    Stack,
}

impl Word {
    /// Every word property.
    pub const ALL: [Word; 9] = [
        Word::Colour,
        Word::Shade,
        Word::RelativeSize,
        Word::Leftmost,
        Word::Rightmost,
        Word::Highest,
        Word::Lowest,
        Word::Closest,
        Word::Stack,
    ];

    /// The words whose values depend on the other objects of the object's class.
    pub const AMONG_PEERS: [Word; 6] = [
        Word::Leftmost,
        Word::Rightmost,
        Word::Highest,
        Word::Lowest,
        Word::Closest,
        Word::Stack,
    ];

    /// The ranks: their values are ordinals among the objects of a class.
    pub const RANKS: [Word; 5] = [
        Word::Leftmost,
        Word::Rightmost,
        Word::Highest,
        Word::Lowest,
        Word::Closest,
    ];

    /// The local name under [`NS`].
    pub fn local_name(self) -> &'static str {
        match self {
            Word::Colour => "hasColour",
            Word::Shade => "hasShade",
            Word::RelativeSize => "hasRelativeSize",
            Word::Leftmost => "leftmostRank",
            Word::Rightmost => "rightmostRank",
            Word::Highest => "highestRank",
            Word::Lowest => "lowestRank",
            Word::Closest => "closestRank",
            Word::Stack => "stackPosition",
        }
    }

    /// How the word is said: its values as adjectives ("red", "big"), or a rank's
    /// superlative ("leftmost", said "the second leftmost" for the rank 2).
    pub fn said(self) -> Said {
        match self {
            Word::Colour | Word::Shade | Word::RelativeSize | Word::Stack => Said::Adjective,
            Word::Leftmost => Said::Rank("leftmost"),
            Word::Rightmost => Said::Rank("rightmost"),
            Word::Highest => Said::Rank("highest"),
            Word::Lowest => Said::Rank("lowest"),
            Word::Closest => Said::Rank("closest"),
        }
    }

    /// The word of a local name under [`NS`].
    pub fn of_local_name(local: &str) -> Option<Word> {
        Word::ALL.into_iter().find(|w| w.local_name() == local)
    }
}

/// How a derived word's values are said.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Said {
    /// The value is an adjective of the object ("the red cube").
    Adjective,
    /// The value is a rank said with this superlative ("the leftmost cube", "the second
    /// leftmost cube").
    Rank(&'static str),
}

/// The interned ids of the derived vocabulary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpaceIds {
    rels: [TermId; 12],
    words: [TermId; 9],
    by_id: FxHashMap<TermId, Derived>,
}

/// A derived property: a relation or a word.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Derived {
    /// A spatial relation.
    Rel(Rel),
    /// A word.
    Word(Word),
}

impl SpaceIds {
    /// Every id of the vocabulary.
    pub(crate) fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        self.rels.iter().chain(&self.words).for_each(|x| f(*x));
        self.by_id.keys().for_each(|x| f(*x));
    }

    /// Interns the vocabulary (inside the write's stage: its terms become permanent with it).
    pub fn intern(terms: &Interner) -> SpaceIds {
        let rels = Rel::ALL.map(|r| terms.iri(&format!("{NS}{}", r.local_name())));
        let words = Word::ALL.map(|w| terms.iri(&format!("{NS}{}", w.local_name())));
        let mut by_id = FxHashMap::default();
        for (r, id) in Rel::ALL.iter().zip(rels) {
            by_id.insert(id, Derived::Rel(*r));
        }
        for (w, id) in Word::ALL.iter().zip(words) {
            by_id.insert(id, Derived::Word(*w));
        }
        SpaceIds { rels, words, by_id }
    }

    /// The id of a relation.
    pub fn rel(&self, r: Rel) -> TermId {
        self.rels[r as usize]
    }

    /// The id of a word property.
    pub fn word(&self, w: Word) -> TermId {
        self.words[w as usize]
    }

    /// What a property of the derived vocabulary is.
    pub fn derived(&self, p: TermId) -> Option<Derived> {
        self.by_id.get(&p).copied()
    }

    /// The axioms of the vocabulary: its properties, the inverses, `onTopOf ⊑ above`,
    /// `under ⊑ below`, `nextTo ⊑ near`, and the symmetric `nextTo` and `near`.
    pub fn axioms(&self) -> SchemaAxioms {
        let mut ax = SchemaAxioms::default();
        for r in Rel::ALL {
            ax.properties.insert((self.rel(r), PropertyKind::Object));
        }
        for w in Word::ALL {
            ax.properties.insert((self.word(w), PropertyKind::Data));
        }
        for (a, b) in [
            (Rel::LeftOf, Rel::RightOf),
            (Rel::InFrontOf, Rel::Behind),
            (Rel::Above, Rel::Below),
            (Rel::OnTopOf, Rel::Under),
            (Rel::Inside, Rel::Contains),
        ] {
            ax.inverses.insert((self.rel(a), self.rel(b)));
        }
        for (sub, sup) in [
            (Rel::OnTopOf, Rel::Above),
            (Rel::Under, Rel::Below),
            (Rel::NextTo, Rel::Near),
        ] {
            ax.sub_properties.insert((self.rel(sub), self.rel(sup)));
        }
        ax.symmetric.insert(self.rel(Rel::NextTo));
        ax.symmetric.insert(self.rel(Rel::Near));
        ax
    }

    /// A word as the literal it is written as (English, language-tagged).
    pub fn word_literal(terms: &Interner, text: &str) -> TermId {
        static LANG_STRING: std::sync::LazyLock<(std::sync::Arc<str>, std::sync::Arc<str>)> =
            std::sync::LazyLock::new(|| {
                (
                    format!("{}langString", crate::vocab::RDF).into(),
                    "en".into(),
                )
            });
        terms.literal(Literal {
            value: text.into(),
            datatype: LANG_STRING.0.clone(),
            lang: Some(LANG_STRING.1.clone()),
        })
    }
}

/// What a property of the geometry a robot writes is, by its local name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// `o hasLocalization l` (SOMA).
    Localization,
    /// `l hasSpaceRegion pose` (SOMA).
    SpaceRegion,
    /// `pose translation "x y z"` (KnowRob).
    Translation,
    /// `pose quaternion "x y z w"` (KnowRob).
    Quaternion,
    /// `pose relativeTo frame` (KnowRob): the pose is in that object's frame.
    RelativeTo,
    /// `o hasShape s` (SOMA).
    Shape,
    /// `s hasShapeRegion b` (SOMA).
    ShapeRegion,
    /// `s hasRegion b`, `c hasRegion r` (DUL): a shape's or a colour's region.
    Region,
    /// `b hasDepth x` (SOMA; along the object's x).
    Depth,
    /// `b hasWidth y` (SOMA; along y).
    Width,
    /// `b hasHeight z` (SOMA; along z).
    Height,
    /// `b hasRadius r` (SOMA: a sphere, or a cylinder with a length).
    Radius,
    /// `b hasLength l` (SOMA: a cylinder's, along z).
    Length,
    /// `o hasColor c` (SOMA).
    Colour,
    /// `r hasRGBValue "r g b a"` (SOMA).
    Rgb,
    /// `perception objectActedOn o` (KnowRob 1).
    ActedOn,
    /// `perception eventOccursAt matrix` (KnowRob 1).
    OccursAt,
    /// `perception startTime t` (KnowRob 1).
    StartTime,
    /// `matrix mRC value` (KnowRob 1, `RotationMatrix3D`).
    Matrix(u8, u8),
    /// `o depthOfObject x` (KnowRob 1).
    ObjectDepth,
    /// `o widthOfObject y` (KnowRob 1).
    ObjectWidth,
    /// `o heightOfObject z` (KnowRob 1).
    ObjectHeight,
}

/// The local names geometry is read by.
const NAMES: &[(&str, Role)] = &[
    ("hasLocalization", Role::Localization),
    ("hasSpaceRegion", Role::SpaceRegion),
    ("translation", Role::Translation),
    ("quaternion", Role::Quaternion),
    ("relativeTo", Role::RelativeTo),
    ("hasShape", Role::Shape),
    ("hasShapeRegion", Role::ShapeRegion),
    ("hasRegion", Role::Region),
    ("hasDepth", Role::Depth),
    ("hasWidth", Role::Width),
    ("hasHeight", Role::Height),
    ("hasRadius", Role::Radius),
    ("hasLength", Role::Length),
    ("hasColor", Role::Colour),
    ("hasColour", Role::Colour),
    ("hasRGBValue", Role::Rgb),
    ("objectActedOn", Role::ActedOn),
    ("eventOccursAt", Role::OccursAt),
    ("startTime", Role::StartTime),
    ("depthOfObject", Role::ObjectDepth),
    ("widthOfObject", Role::ObjectWidth),
    ("heightOfObject", Role::ObjectHeight),
];

/// The role of a property of the read vocabulary, by its local name.
pub fn read_role(local: &str) -> Option<Role> {
    if let Some((_, role)) = NAMES.iter().find(|(n, _)| *n == local) {
        return Some(*role);
    }
    let digits = local.strip_prefix('m')?.as_bytes();
    match digits {
        [r @ b'0'..=b'3', c @ b'0'..=b'3'] => Some(Role::Matrix(r - b'0', c - b'0')),
        _ => None,
    }
}

/// The properties of the read vocabulary that only carry geometry (a person never says
/// them): everything but the qualities' links, which say "the door's colour" too.
pub fn is_plumbing(role: Role) -> bool {
    !matches!(role, Role::Colour | Role::Region)
}

/// The read vocabulary as the terms of one world: property id → role.
#[derive(Debug, Clone, Default)]
pub struct ReadVocab {
    roles: FxHashMap<TermId, Role>,
    by_role: FxHashMap<Role, Vec<TermId>>,
}

impl ReadVocab {
    /// Every id it names.
    pub(crate) fn visit_terms(&self, f: &mut impl FnMut(TermId)) {
        self.roles.keys().for_each(|x| f(*x));
        self.by_role.values().flatten().for_each(|x| f(*x));
    }

    /// The ids the world has for the read vocabulary's names (none of them interned here).
    pub fn of(kb: &Snapshot) -> ReadVocab {
        let mut v = ReadVocab::default();
        let terms = kb.terms();
        let mut add = |name: &str, role: Role| {
            for id in terms.candidates(name) {
                // the derived vocabulary's own `hasColour` is a word, not a link
                if terms.iri_of(id).is_some_and(|i| i.starts_with(NS)) {
                    continue;
                }
                v.roles.insert(id, role);
                v.by_role.entry(role).or_default().push(id);
            }
        };
        for (name, role) in NAMES {
            add(name, *role);
        }
        for r in 0..4u8 {
            for c in 0..4u8 {
                add(&format!("m{r}{c}"), Role::Matrix(r, c));
            }
        }
        v
    }

    /// True when the world names no geometry property at all.
    pub fn is_empty(&self) -> bool {
        self.roles.is_empty()
    }

    /// The role of a property.
    pub fn role(&self, p: TermId) -> Option<Role> {
        self.roles.get(&p).copied()
    }

    /// The properties of a role.
    pub fn props(&self, role: Role) -> &[TermId] {
        self.by_role.get(&role).map_or(&[], Vec::as_slice)
    }
}
