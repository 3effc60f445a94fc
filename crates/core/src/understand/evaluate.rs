//! A reading on the speaker's beliefs, with REG's matcher: the individuals each variable can
//! be, gradable adjectives applied to what the rest leaves ("the small apple" is the smallest
//! of the apples the speaker sees there), a witness binding for each candidate (every phrase
//! a different thing: "the other book"), and how well a reading fits what the speaker said ("the" promises one).

use super::lexicon::{Lexicon, Spatial};
use super::reading::{Part, Reading};
use crate::grammar::english::Toward;
use crate::kb::snapshot::Snapshot;
use crate::reg::RegIndex;
use crate::reg::bits::Bits;
use crate::reg::matcher::{Matcher, Pattern};
use crate::space::geometry::Vec3;
use crate::space::ranks::CLEAR;
use crate::space::relations::Frame;
use crate::vocab::TermId;

/// The most candidates checked one by one (a witness binding each); past it, the rest are
/// kept unchecked.
pub(crate) const MAX_CHECKED: usize = 256;
/// The most values one witness search tries.
const MAX_WITNESS_STEPS: usize = 2_000;

/// Evaluates readings on one snapshot.
pub(crate) struct Evaluator<'a> {
    kb: &'a Snapshot,
    index: &'a RegIndex,
    matcher: Matcher<'a>,
}

/// A reading's answer: the candidates with a witness binding (entity per variable).
#[derive(Debug, Clone)]
pub(crate) struct Evaluated {
    pub candidates: Vec<(TermId, Vec<TermId>)>,
    /// Every landmark said with "the" is one individual once the target is each candidate
    /// ("a handle to the right of the drawer": the drawer that handle is right of), as REG
    /// says "the" of a landmark.
    pub landmarks_unique: bool,
}

impl Evaluated {
    /// How well the reading fits the words: 3 when the target and every landmark said with
    /// "the" are one individual each (the landmarks with the target fixed), 2 when the
    /// target is, 1 when the landmarks are, 0 otherwise; `None` when nothing matches.
    pub(super) fn fit(&self, r: &Reading) -> Option<u8> {
        if self.candidates.is_empty() {
            return None;
        }
        let unique_target = self.candidates.len() == 1 || !r.definite[0];
        Some(2 * u8::from(unique_target) + u8::from(self.landmarks_unique))
    }
}

impl<'a> Evaluator<'a> {
    /// An evaluator over a snapshot and its REG index.
    pub(super) fn new(kb: &'a Snapshot, index: &'a RegIndex) -> Evaluator<'a> {
        Evaluator {
            kb,
            index,
            matcher: Matcher::new(kb, index),
        }
    }

    /// Evaluates a reading without the parts `dropped` says, the target restricted to
    /// `restrict` when given.
    pub(super) fn evaluate(
        &self,
        r: &Reading,
        dropped: &[bool],
        restrict: Option<&Bits>,
    ) -> Evaluated {
        let (domains, patterns) = self.domains(r, dropped, restrict);
        let (candidates, landmarks_unique) = self.candidates(r, &domains, &patterns);
        Evaluated {
            candidates,
            landmarks_unique,
        }
    }

    /// The target's possible individuals (no witness search).
    pub(super) fn target(&self, r: &Reading, dropped: &[bool], restrict: Option<&Bits>) -> Bits {
        let (mut domains, _) = self.domains(r, dropped, restrict);
        domains.swap_remove(0)
    }

    /// Every variable's possible individuals, and the patterns in force.
    fn domains(
        &self,
        r: &Reading,
        dropped: &[bool],
        restrict: Option<&Bits>,
    ) -> (Vec<Bits>, Vec<Pattern>) {
        let off = |select: fn(&Part) -> &Vec<usize>, i: usize| {
            r.parts
                .iter()
                .zip(dropped)
                .any(|(p, d)| *d && select(p).contains(&i))
        };
        let impossible = r
            .parts
            .iter()
            .zip(dropped)
            .any(|(p, d)| !*d && p.impossible && !r.denied_part(p));
        let active = |i: usize| !off(|p| &p.patterns, i);
        let patterns: Vec<Pattern> = (0..r.patterns.len())
            .filter(|i| active(*i) && !r.denied(*i, false))
            .map(|i| r.patterns[i])
            .collect();
        let mut domains = self.matcher.unary_domains(r.nvars, &patterns);
        for (i, (v, id)) in r.fixed.iter().enumerate() {
            if !off(|p| &p.fixed, i) && !r.denied(i, true) {
                domains[*v].and_with(&self.index.bits_of([*id]));
            }
        }
        if let Some(only) = restrict {
            domains[0].and_with(only);
        }
        if impossible {
            domains.iter_mut().for_each(Bits::clear_all);
        }
        // "not": what the denied part holds of its subject is taken away
        for (part, d) in r.parts.iter().zip(dropped) {
            if *d || !part.negated || part.impossible {
                continue;
            }
            let denied: Vec<Pattern> = part
                .patterns
                .iter()
                .filter(|i| active(**i))
                .map(|i| r.patterns[*i])
                .collect();
            let mut holds = self.matcher.unary_domains(r.nvars, &denied);
            for i in &part.fixed {
                let (v, id) = r.fixed[*i];
                holds[v].and_with(&self.index.bits_of([id]));
            }
            self.matcher.project(&mut holds, &denied);
            domains[part.subject].and_not(&holds[part.subject]);
        }
        self.matcher.project(&mut domains, &patterns);
        // side words restrict first, superlatives pick among what is left: "the rightmost
        // man in the top row" is the rightmost of the top row
        let mut order: Vec<usize> = (0..r.gradables.len()).collect();
        order.sort_by_key(|i| r.gradables[*i].spatial.is_none_or(|sp| sp.most));
        for i in order {
            let g = &r.gradables[i];
            if off(|p| &p.gradables, i) {
                continue;
            }
            domains[g.var] = match &g.spatial {
                Some(sp) => self.spatial(&domains[g.var], sp),
                None => self.extreme(&domains[g.var], &g.properties, g.max),
            };
            self.matcher.project(&mut domains, &patterns);
        }
        (domains, patterns)
    }

    /// The individuals of `domain` with the largest (smallest) value of the measures.
    fn extreme(&self, domain: &Bits, properties: &[TermId], max: bool) -> Bits {
        let valued: Vec<(usize, f64)> = domain
            .iter()
            .filter_map(|x| {
                let values = Lexicon::numbers(self.kb, self.index.universe[x], properties);
                let best = if max {
                    values.into_iter().reduce(f64::max)
                } else {
                    values.into_iter().reduce(f64::min)
                };
                best.map(|v| (x, v))
            })
            .collect();
        let best = if max {
            valued.iter().map(|(_, v)| *v).reduce(f64::max)
        } else {
            valued.iter().map(|(_, v)| *v).reduce(f64::min)
        };
        let mut out = Bits::empty(self.index.len());
        for (x, v) in valued {
            if Some(v) == best {
                out.set(x);
            }
        }
        out
    }

    /// The individuals of `domain` a spatial word picks: the one furthest along its
    /// direction (with those within [`CLEAR`] of it: too close to tell apart, so a question),
    /// or those on that side of the domain's middle. Individuals without a place are never
    /// picked; a domain whose places do not spread along the direction is kept whole by a
    /// side word.
    fn spatial(&self, domain: &Bits, sp: &Spatial) -> Bits {
        let space = self.kb.space();
        let mut out = Bits::empty(self.index.len());
        let Some(view) = space.viewpoint() else {
            return out;
        };
        let from = sp.from.and_then(|f| space.placement(f));
        let frame = match &from {
            Some(p) => Frame::looking(p.pose.forward()).unwrap_or(view.frame),
            None => view.frame,
        };
        let origin = from.map(|p| p.pose.position).or(view.origin);
        let centre = |x: usize| {
            let b = space.placement(self.index.universe[x])?.bounds;
            Some(b.min.plus(b.max).scale(0.5))
        };
        let placed: Vec<Vec3> = domain.iter().filter_map(centre).collect();
        let count = f64::from(u32::try_from(placed.len()).unwrap_or(u32::MAX)).max(1.0);
        let middle = placed
            .iter()
            .fold(Vec3::new(0.0, 0.0, 0.0), |a, c| a.plus(*c))
            .scale(1.0 / count);
        let keyed: Vec<(usize, f64)> = domain
            .iter()
            .filter_map(|x| {
                let c = centre(x)?;
                let flat = |o: Vec3| Vec3::new(c.x - o.x, c.y - o.y, 0.0).norm();
                let key = match sp.toward {
                    Toward::Left => c.dot(frame.left),
                    Toward::Right => -c.dot(frame.left),
                    Toward::Top => c.z,
                    Toward::Bottom => -c.z,
                    Toward::Front => -c.dot(frame.forward),
                    Toward::Back => c.dot(frame.forward),
                    Toward::Near => -flat(origin?),
                    Toward::Far => flat(origin?),
                    Toward::Middle => -flat(middle),
                };
                Some((x, key))
            })
            .collect();
        let mut keys: Vec<f64> = keyed.iter().map(|(_, k)| *k).collect();
        keys.sort_by(|a, b| b.total_cmp(a));
        let (Some(best), Some(worst)) = (keys.first().copied(), keys.last().copied()) else {
            return out;
        };
        let (low, high) = if sp.most {
            // the rank-th along the direction, and those too close to it to tell apart
            let Some(kth) = keys.get(usize::from(sp.rank.max(1)) - 1).copied() else {
                return out;
            };
            (kth - CLEAR, kth + CLEAR)
        } else if best - worst < CLEAR {
            (worst, best)
        } else {
            // beyond the middle: of three in a row, the middle one is on neither side
            ((best + worst) / 2.0 + CLEAR / 2.0, best)
        };
        for (x, k) in keyed {
            if k >= low && k <= high {
                out.set(x);
            }
        }
        out
    }

    /// The target's candidates, each with a witness binding; and whether every landmark
    /// said with "the" is one individual with each candidate as the target.
    fn candidates(
        &self,
        r: &Reading,
        domains: &[Bits],
        patterns: &[Pattern],
    ) -> (Vec<(TermId, Vec<TermId>)>, bool) {
        let mut out = Vec::new();
        if domains.iter().any(Bits::is_empty) {
            return (out, false);
        }
        let definite: Vec<usize> = (1..r.nvars)
            .filter(|v| r.definite[*v] && !r.hidden(*v))
            .collect();
        let mut unique = true;
        for (i, x) in domains[0].iter().enumerate() {
            let e = self.index.universe[x];
            if i >= MAX_CHECKED {
                out.push((e, Vec::new()));
                unique &= definite.iter().all(|v| domains[*v].count() <= 1);
                continue;
            }
            if let Some((binding, doms)) = self.witness(r, domains, patterns, x) {
                unique &= definite.iter().all(|v| doms[*v].count() <= 1);
                out.push((e, binding));
            }
        }
        (out, unique)
    }

    /// One binding of every variable with the target at `x`, each variable a different
    /// individual (REG never says two phrases for one thing, and people do not either: "the
    /// other book"): a depth-first search over the projected domains, bounded; past the
    /// bound the candidate is kept with the binding found so far.
    fn witness(
        &self,
        r: &Reading,
        domains: &[Bits],
        patterns: &[Pattern],
        x: usize,
    ) -> Option<(Vec<TermId>, Vec<Bits>)> {
        let mut doms = domains.to_vec();
        doms[0] = self.single(x);
        self.matcher.project(&mut doms, patterns);
        if doms.iter().any(Bits::is_empty) {
            return None;
        }
        let mut chosen = vec![x];
        let mut steps = 0usize;
        let found = self.extend(r, r.nvars, &doms, patterns, &mut chosen, &mut steps);
        if found || steps > MAX_WITNESS_STEPS {
            // out of steps: the first values of the domains stand in for the rest
            for d in doms.iter().skip(chosen.len()) {
                chosen.push(d.iter().next().unwrap_or(x));
            }
            let binding = chosen.into_iter().map(|d| self.index.universe[d]).collect();
            return Some((binding, doms));
        }
        None
    }

    fn single(&self, y: usize) -> Bits {
        let mut b = Bits::empty(self.index.len());
        b.set(y);
        b
    }

    /// Extends `chosen` (the first variables' values) to every variable; false when no
    /// extension exists (or the steps ran out).
    fn extend(
        &self,
        r: &Reading,
        n: usize,
        doms: &[Bits],
        patterns: &[Pattern],
        chosen: &mut Vec<usize>,
        steps: &mut usize,
    ) -> bool {
        let v = chosen.len();
        if v == n {
            return true;
        }
        if r.hidden(v) {
            // said only under a "not": no binding to find
            chosen.push(chosen[0]);
            if self.extend(r, n, doms, patterns, chosen, steps) {
                return true;
            }
            chosen.pop();
            return false;
        }
        let values: Vec<usize> = doms[v].iter().filter(|y| !chosen.contains(y)).collect();
        for y in values {
            *steps += 1;
            if *steps > MAX_WITNESS_STEPS {
                return false;
            }
            let mut trial = doms.to_vec();
            trial[v] = self.single(y);
            self.matcher.project(&mut trial, patterns);
            if trial.iter().any(Bits::is_empty) {
                continue;
            }
            chosen.push(y);
            if self.extend(r, n, &trial, patterns, chosen, steps) {
                return true;
            }
            chosen.pop();
        }
        false
    }
}
