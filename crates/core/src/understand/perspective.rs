//! Whose perspective spatial words are said in. Words that name a person ("your left",
//! "closest to me") say it; words that name nobody ("the left one", "the block behind the
//! orange one", "the closest") are read from the hearer's place, and again in the beliefs'
//! viewpoint (the speaker's own) when that sees them otherwise: a reading and its *twin*.
//! Which of the two the speaker took, the beliefs cannot say (people instructing a partner
//! across a table take either: Schober 1993; Scalise et al. 2018), so when the two pick
//! different things the interpreter asks — unless the utterance names the perspective
//! ("from your point of view", "on my left": the unnamed words are read in it too).

use super::reading::Reading;
use super::tokens::Token;
use crate::grammar::english::Toward;
use crate::kb::snapshot::Snapshot;
use crate::reg::matcher::Pred;
use crate::space::geometry::Vec3;
use crate::space::relations::Frame;
use crate::space::vocab::Rel;
use crate::vocab::TermId;

/// How far apart (horizontally, in metres) the hearer and the viewpoint stand before "the
/// closest" may mean a different thing from each.
const SAME_PLACE: f64 = 0.25;

/// The perspective a reading's unnamed spatial words are read in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) enum Perspective {
    /// No unnamed word the two perspectives read differently.
    #[default]
    Either,
    /// The hearer's place and frame.
    Hearer,
    /// The beliefs' viewpoint (the speaker's own pose, or the default viewpoint).
    Viewpoint,
}

/// How the beliefs' viewpoint differs from the hearer's perspective.
#[derive(Debug, Clone, Default)]
pub(crate) struct Twin {
    /// Sides and fronts differ: the two face more than 45° apart.
    sides: bool,
    /// Nearness differs: they stand apart.
    nearness: bool,
    /// When the hearer faces the viewpoint (within 45°): each viewer-dependent relation as
    /// the hearer says it, with the viewpoint's relation that holds the same facts
    /// (the hearer's "left of" is the viewpoint's "right of").
    pub relations: Vec<(TermId, TermId)>,
}

impl Twin {
    /// How the viewpoint differs from the perspective of `hearer` (placed), if at all.
    pub(super) fn of(kb: &Snapshot, hearer: Option<TermId>) -> Twin {
        let space = kb.space();
        let (Some(h), Some(view)) = (hearer, space.viewpoint()) else {
            return Twin::default();
        };
        let Some(place) = space.placement(h) else {
            return Twin::default();
        };
        let facing =
            Frame::looking(place.pose.forward()).map(|f| f.forward.dot(view.frame.forward));
        let sides = facing.is_none_or(|cos| cos < std::f64::consts::FRAC_1_SQRT_2);
        let nearness = view.origin.is_some_and(|o| {
            let d = place.pose.position.minus(o);
            Vec3::new(d.x, d.y, 0.0).norm() > SAME_PLACE
        });
        let mut relations = Vec::new();
        if let (Some(cos), Some(ids)) = (facing, space.ids())
            && cos < -std::f64::consts::FRAC_1_SQRT_2
        {
            for (a, b) in [(Rel::LeftOf, Rel::RightOf), (Rel::InFrontOf, Rel::Behind)] {
                relations.push((ids.rel(b), ids.rel(a)));
                relations.push((ids.rel(a), ids.rel(b)));
            }
        }
        Twin {
            sides,
            nearness,
            relations,
        }
    }

    /// The reading in the beliefs' viewpoint, when it says something else there: its
    /// unnamed spatial words seen from the viewpoint, its viewer-dependent relations turned
    /// back. The reading itself is then in the hearer's perspective.
    pub(super) fn of_reading(&self, r: &mut Reading) -> Option<Reading> {
        let mut twin = r.clone();
        let mut changed = false;
        for sp in twin.gradables.iter_mut().filter_map(|g| g.spatial.as_mut()) {
            let differs = match sp.toward {
                Toward::Left | Toward::Right | Toward::Front | Toward::Back => self.sides,
                Toward::Near | Toward::Far => self.nearness,
                Toward::Top | Toward::Bottom | Toward::Middle => false,
            };
            if sp.unnamed && differs {
                sp.from = None;
                changed = true;
            }
        }
        for p in &mut twin.patterns {
            if let Pred::Prop(q) = p.p
                && let Some((_, v)) = self.relations.iter().find(|(h, _)| *h == q)
            {
                p.p = Pred::Prop(*v);
                changed = true;
            }
        }
        if !changed {
            return None;
        }
        r.perspective = Perspective::Hearer;
        twin.perspective = Perspective::Viewpoint;
        Some(twin)
    }
}

/// The perspective an utterance names for all its spatial words, from all its words (the
/// frame's too: "From your perspective, pick up the left one"): "from your point of view",
/// "in my perspective", or a side said as someone's ("on your left", "to my right"). `None`
/// when it names none, or both.
pub(crate) fn named(tokens: &[Token]) -> Option<Perspective> {
    let words: Vec<&str> = tokens.iter().map(|t| t.norm.as_str()).collect();
    let mut hearer = false;
    let mut speaker = false;
    for (i, w) in words.iter().enumerate() {
        let who = match *w {
            "your" => &mut hearer,
            "my" => &mut speaker,
            _ => continue,
        };
        let next = |k: usize| words.get(i + k).copied().unwrap_or("");
        // "your far left", "my very right"
        let skip = usize::from(matches!(
            next(1),
            "far" | "farthest" | "furthest" | "very" | "extreme"
        ));
        let view = matches!(
            next(1),
            "perspective" | "view" | "viewpoint" | "vantage" | "pov"
        ) || (next(1) == "point" && next(2) == "of" && next(3) == "view");
        if view || matches!(next(1 + skip), "left" | "right") {
            *who = true;
        }
    }
    match (hearer, speaker) {
        (true, false) => Some(Perspective::Hearer),
        (false, true) => Some(Perspective::Viewpoint),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::understand::tokens::tokenize;

    #[test]
    fn an_utterance_names_a_perspective_by_a_side_or_a_view() {
        let named_in = |s: &str| named(&tokenize(s));
        assert_eq!(
            named_in("From your point of view, the left one"),
            Some(Perspective::Hearer)
        );
        assert_eq!(
            named_in("the block on my far right"),
            Some(Perspective::Viewpoint)
        );
        assert_eq!(named_in("the block closest to you"), None);
        assert_eq!(named_in("your left, my right"), None);
        assert_eq!(named_in("the left block"), None);
    }
}
