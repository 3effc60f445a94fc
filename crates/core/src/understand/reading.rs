//! A parse, or triples with variables, as references the matcher evaluates: one variable per
//! noun phrase (`?0` the one the description is about), a pattern per noun, adjective and
//! relation, and the constraints patterns cannot say (names, gradable adjectives, "other").
//!
//! A parse has one reading per way of attaching its modifiers ("the cup on the table in the
//! kitchen": the cup or the table in the kitchen) and per sense of its words (a label two
//! classes share), bounded; the beliefs decide between them.

use super::UnderstandError;
use super::lexicon::{Lexicon, Spatial};
use super::parse::{Adjective, Head, LinkKind, Parse, Quality};
use super::perspective::Perspective;
use crate::kb::change::{Triple, Value};
use crate::kb::snapshot::Snapshot;
use crate::reg::matcher::{Pattern, Pred, Slot};
use crate::vocab::{Named, TermData, TermId, Vocab, classify};

/// The most readings of one parse.
const MAX_READINGS: usize = 256;

/// "The largest (smallest) value of these measures" on a variable.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Gradable {
    pub var: usize,
    pub properties: Vec<TermId>,
    pub max: bool,
    /// A spatial word instead of measures: read on the geometry.
    pub spatial: Option<Spatial>,
}

/// What a speaker said in some words: the unit that "matched nothing" reports. A modifier's
/// part holds its object's parts too.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Part {
    /// The words (indices into the parsed words).
    pub tokens: Vec<usize>,
    /// For triples: the triple, as text.
    pub text: String,
    pub patterns: Vec<usize>,
    pub fixed: Vec<usize>,
    pub gradables: Vec<usize>,
    /// A value the beliefs hold nowhere ("with a volume of 7" when no volume is 7).
    pub impossible: bool,
    /// The noun of the thing the description is about: dropped last.
    pub target_noun: bool,
    /// Said with "not": what it holds is taken away from its subject's candidates.
    pub negated: bool,
    /// The variable the part is said of.
    pub subject: usize,
}

/// A reference to evaluate.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct Reading {
    pub nvars: usize,
    pub patterns: Vec<Pattern>,
    /// Variables that are named individuals.
    pub fixed: Vec<(usize, TermId)>,
    pub gradables: Vec<Gradable>,
    /// Per variable: said with "the" (or no determiner), not "a".
    pub definite: Vec<bool>,
    /// "the first", "the last" on the target, and its word.
    pub ordinal: Option<(i32, usize)>,
    pub parts: Vec<Part>,
    /// How far modifiers were attached from the phrase right before them (0: each to the
    /// nearest).
    pub score: u32,
    /// The perspective its spatial words that name nobody are read in.
    pub perspective: Perspective,
}

impl Part {
    /// True when the part holds pattern `i` (or, with `fixed`, name `i`).
    fn holds(&self, i: usize, fixed: bool) -> bool {
        if fixed {
            self.fixed.contains(&i)
        } else {
            self.patterns.contains(&i)
        }
    }
}

/// A sense chosen for each of a reading's ambiguous words.
struct Choices<'p> {
    parse: &'p Parse,
    subjects: Vec<usize>,
}

/// Every reading of a parse (attachments × senses), nearest attachments first.
pub(crate) fn readings(parse: &Parse, lex: &Lexicon) -> Vec<Reading> {
    let mut attachments: Vec<(Vec<usize>, u32)> = Vec::new();
    attach(parse, 0, &mut vec![0], &mut Vec::new(), 0, &mut attachments);
    attachments.sort_by_key(|(_, score)| *score);
    let mut out = Vec::new();
    for (subjects, score) in attachments {
        let again = repeated(parse, &subjects);
        let choices = Choices { parse, subjects };
        for mut r in choices.senses(lex, MAX_READINGS - out.len()) {
            r.score = score;
            for &(c, j) in again.iter().rev() {
                r.merge_vars(c, j);
            }
            out.push(r);
        }
        if out.len() >= MAX_READINGS {
            break;
        }
    }
    out
}

/// The noun phrases that say again a thing said before, each with the phrase it repeats
/// (`(c, j)`, `j < c`): "the" and a noun of an earlier phrase, and nothing else — no
/// adjective, no "other", no modifier of its own ("the small drawer in front of a handle to
/// the right of *the drawer*": the drawer the phrase is about). A different thing of the
/// same kind is "the other drawer", in REG's texts as in English.
fn repeated(parse: &Parse, subjects: &[usize]) -> Vec<(usize, usize)> {
    let chunks = &parse.chunks;
    (1..chunks.len())
        .filter_map(|c| {
            let chunk = &chunks[c];
            let bare = chunk.definite == Some(true)
                && !chunk.other
                && chunk.ordinal.is_none()
                && chunk.adjectives.is_empty()
                && matches!(chunk.head, Head::Noun(_))
                && !subjects.contains(&c);
            let j = (0..c).rev().find(|j| chunks[*j].head == chunk.head)?;
            bare.then_some((c, j))
        })
        .collect()
}

/// Enumerates which chunk each link modifies: one on the right frontier (the chunk before
/// the link and the chunks it hangs from).
fn attach(
    parse: &Parse,
    link: usize,
    frontier: &mut Vec<usize>,
    subjects: &mut Vec<usize>,
    score: u32,
    out: &mut Vec<(Vec<usize>, u32)>,
) {
    if out.len() >= MAX_READINGS {
        return;
    }
    let Some(l) = parse.links.get(link) else {
        out.push((subjects.clone(), score));
        return;
    };
    for j in (0..frontier.len()).rev() {
        let saved = frontier.clone();
        let subject = frontier[j];
        frontier.truncate(j + 1);
        if let LinkKind::Relation { object, .. } = l.kind {
            frontier.push(object);
        }
        subjects.push(subject);
        let distance = u32::try_from(saved.len() - 1 - j).unwrap_or(u32::MAX);
        attach(parse, link + 1, frontier, subjects, score + distance, out);
        subjects.pop();
        *frontier = saved;
    }
}

/// One choice point: how many senses it has.
enum Point {
    Head(usize),
    Adjective(usize, usize),
    Link(usize),
}

impl Choices<'_> {
    fn points(&self, lex: &Lexicon) -> Vec<(Point, usize)> {
        let mut points = Vec::new();
        for (c, chunk) in self.parse.chunks.iter().enumerate() {
            let n = match &chunk.head {
                Head::Noun(cs) => cs.len(),
                Head::Name(ids) => ids.len(),
                Head::One | Head::None => 1,
            };
            points.push((Point::Head(c), n));
            for (a, adj) in chunk.adjectives.iter().enumerate() {
                points.push((Point::Adjective(c, a), senses_of(&adj.quality)));
            }
        }
        for (l, link) in self.parse.links.iter().enumerate() {
            let n = match &link.kind {
                LinkKind::Relation { properties, .. } => properties.len(),
                LinkKind::Literal {
                    properties,
                    text,
                    number,
                } => literal_senses(lex, properties, text, *number).len().max(1),
                LinkKind::Predicate(adj) => senses_of(&adj.quality),
            };
            points.push((Point::Link(l), n));
        }
        points
    }

    /// Every combination of senses, up to `limit`.
    fn senses(&self, lex: &Lexicon, limit: usize) -> Vec<Reading> {
        let points = self.points(lex);
        let mut pick = vec![0usize; points.len()];
        let mut out = Vec::new();
        loop {
            out.push(self.reading(lex, &points, &pick));
            if out.len() >= limit {
                return out;
            }
            // the next combination (odometer)
            let mut i = 0;
            loop {
                if i == points.len() {
                    return out;
                }
                pick[i] += 1;
                if pick[i] < points[i].1 {
                    break;
                }
                pick[i] = 0;
                i += 1;
            }
        }
    }

    fn reading(&self, lex: &Lexicon, points: &[(Point, usize)], pick: &[usize]) -> Reading {
        let parse = self.parse;
        let n = parse.chunks.len();
        let mut r = Reading {
            nvars: n,
            definite: parse
                .chunks
                .iter()
                .map(|c| c.definite != Some(false))
                .collect(),
            ordinal: parse.chunks[0].ordinal,
            ..Reading::default()
        };
        // the parts each chunk owns (its noun, adjectives and the links it takes)
        let mut owned: Vec<Vec<usize>> = vec![Vec::new(); n];
        let mut link_parts: Vec<Option<usize>> = vec![None; parse.links.len()];
        for ((point, _), &k) in points.iter().zip(pick) {
            match *point {
                Point::Head(c) => {
                    let chunk = &parse.chunks[c];
                    let mut part = Part {
                        tokens: chunk.head_tokens.clone(),
                        target_noun: c == 0,
                        ..Part::default()
                    };
                    match &chunk.head {
                        Head::Noun(cs) => {
                            part.patterns.push(r.patterns.len());
                            r.patterns.push(type_pattern(c, cs[k]));
                        }
                        Head::Name(ids) => {
                            part.fixed.push(r.fixed.len());
                            r.fixed.push((c, ids[k]));
                        }
                        Head::One | Head::None => continue,
                    }
                    owned[c].push(r.parts.len());
                    r.parts.push(part);
                }
                Point::Adjective(c, a) => {
                    let part = r.quality(c, &parse.chunks[c].adjectives[a], k);
                    owned[c].push(r.parts.len());
                    r.parts.push(part);
                }
                Point::Link(l) => {
                    let part = r.link(lex, parse, l, self.subjects[l], k);
                    owned[self.subjects[l]].push(r.parts.len());
                    link_parts[l] = Some(r.parts.len());
                    r.parts.push(part);
                }
            }
        }
        // "the second closest", "the second block from the left": the target's ordinal is
        // the rank of its spatial superlative
        // ("the first block from the left" before "the leftmost block first")
        if let Some((k, _)) = r.ordinal
            && let Ok(rank) = u8::try_from(k)
            && rank > 0
        {
            let mut superlatives: Vec<&mut Spatial> = r
                .gradables
                .iter_mut()
                .filter(|g| g.var == 0)
                .filter_map(|g| g.spatial.as_mut())
                .filter(|sp| sp.most)
                .collect();
            superlatives.sort_by_key(|sp| !sp.ranked_only);
            if let Some(sp) = superlatives.into_iter().next() {
                sp.rank = rank;
                sp.ranked_only = false;
                r.ordinal = None;
            }
        }
        // "from you" without a rank says no superlative: such a reading matches nothing
        for part in &mut r.parts {
            if part
                .gradables
                .iter()
                .any(|g| r.gradables[*g].spatial.is_some_and(|sp| sp.ranked_only))
            {
                part.impossible = true;
            }
        }
        // a relation's part holds everything said of its object
        let said = r.parts.clone();
        for (l, link) in parse.links.iter().enumerate() {
            let (LinkKind::Relation { object, .. }, Some(me)) = (&link.kind, link_parts[l]) else {
                continue;
            };
            let mut below = Vec::new();
            subtree(*object, &owned, parse, &self.subjects, &mut below);
            let part = &mut r.parts[me];
            part.tokens.extend(&parse.chunks[*object].tokens);
            for b in below {
                let q = &said[b];
                part.tokens.extend(&q.tokens);
                part.patterns.extend(&q.patterns);
                part.fixed.extend(&q.fixed);
                part.gradables.extend(&q.gradables);
                part.impossible |= q.impossible;
            }
            part.tokens.sort_unstable();
            part.tokens.dedup();
        }
        r
    }
}

/// The parts said of a chunk and, through its relations, of the chunks below it.
fn subtree(
    chunk: usize,
    owned: &[Vec<usize>],
    parse: &Parse,
    subjects: &[usize],
    out: &mut Vec<usize>,
) {
    out.extend(&owned[chunk]);
    for (l, link) in parse.links.iter().enumerate() {
        if let LinkKind::Relation { object, .. } = link.kind
            && subjects[l] == chunk
        {
            subtree(object, owned, parse, subjects, out);
        }
    }
}

fn senses_of(q: &Quality) -> usize {
    match q {
        Quality::Values(pairs) => pairs.len(),
        Quality::Regions(triples) => triples.len(),
        Quality::Gradable { .. } | Quality::Spatial(_) => 1,
    }
}

/// The (property, value) pairs a literal link may say.
fn literal_senses(
    lex: &Lexicon,
    properties: &[TermId],
    text: &str,
    number: Option<f64>,
) -> Vec<(TermId, TermId)> {
    properties
        .iter()
        .flat_map(|p| {
            lex.literal_values(*p, text, number)
                .into_iter()
                .map(move |v| (*p, v))
        })
        .collect()
}

fn type_pattern(var: usize, class: TermId) -> Pattern {
    Pattern {
        s: Slot::Var(var),
        p: Pred::Type(class),
        o: Slot::Const(class),
    }
}

impl Reading {
    /// Makes variable `c` the same as variable `j < c`: what was said of `c` is said of `j`,
    /// and the variables after `c` move down by one.
    fn merge_vars(&mut self, c: usize, j: usize) {
        let map = |v: usize| match v.cmp(&c) {
            std::cmp::Ordering::Equal => j,
            std::cmp::Ordering::Greater => v - 1,
            std::cmp::Ordering::Less => v,
        };
        let slot = |s: Slot| match s {
            Slot::Var(v) => Slot::Var(map(v)),
            other => other,
        };
        for p in &mut self.patterns {
            p.s = slot(p.s);
            p.o = slot(p.o);
        }
        for (v, _) in &mut self.fixed {
            *v = map(*v);
        }
        for g in &mut self.gradables {
            g.var = map(g.var);
        }
        for part in &mut self.parts {
            part.subject = map(part.subject);
        }
        if c < self.definite.len() {
            self.definite.remove(c);
        }
        self.nvars -= 1;
    }

    /// The part link `l` says of its subject `s` (sense `k`).
    fn link(&mut self, lex: &Lexicon, parse: &Parse, l: usize, s: usize, k: usize) -> Part {
        let link = &parse.links[l];
        let mut part = Part {
            tokens: link.tokens.clone(),
            negated: link.negated,
            subject: s,
            ..Part::default()
        };
        match &link.kind {
            LinkKind::Relation { properties, object } => {
                part.patterns.push(self.patterns.len());
                self.patterns.push(Pattern {
                    s: Slot::Var(s),
                    p: Pred::Prop(properties[k]),
                    o: Slot::Var(*object),
                });
            }
            LinkKind::Literal {
                properties,
                text,
                number,
            } => match literal_senses(lex, properties, text, *number).get(k) {
                Some((p, value)) => {
                    part.patterns.push(self.patterns.len());
                    self.patterns.push(Pattern {
                        s: Slot::Var(s),
                        p: Pred::Prop(*p),
                        o: Slot::Const(*value),
                    });
                }
                None => part.impossible = true,
            },
            LinkKind::Predicate(adj) => {
                let q = self.quality(s, adj, k);
                part.patterns = q.patterns;
                part.gradables = q.gradables;
            }
        }
        part
    }

    /// The part an adjective says of a variable (sense `k`).
    fn quality(&mut self, var: usize, adj: &Adjective, k: usize) -> Part {
        let mut part = Part {
            tokens: adj.tokens.clone(),
            ..Part::default()
        };
        match &adj.quality {
            Quality::Values(pairs) => {
                let (p, v) = pairs[k];
                part.patterns.push(self.patterns.len());
                self.patterns.push(Pattern {
                    s: Slot::Var(var),
                    p: Pred::Prop(p),
                    o: Slot::Const(v),
                });
            }
            Quality::Regions(triples) => {
                // the quality is a variable of its own, said by nothing else: "a" colour
                let (p, r, v) = triples[k];
                let quality = self.nvars;
                self.nvars += 1;
                self.definite.push(false);
                part.patterns
                    .extend([self.patterns.len(), self.patterns.len() + 1]);
                self.patterns.push(Pattern {
                    s: Slot::Var(var),
                    p: Pred::Prop(p),
                    o: Slot::Var(quality),
                });
                self.patterns.push(Pattern {
                    s: Slot::Var(quality),
                    p: Pred::Prop(r),
                    o: Slot::Const(v),
                });
            }
            Quality::Spatial(sp) => {
                part.gradables.push(self.gradables.len());
                self.gradables.push(Gradable {
                    var,
                    properties: Vec::new(),
                    max: true,
                    spatial: Some(*sp),
                });
            }
            Quality::Gradable { max, properties } => {
                part.gradables.push(self.gradables.len());
                self.gradables.push(Gradable {
                    var,
                    properties: properties.clone(),
                    max: *max,
                    spatial: None,
                });
            }
        }
        part
    }

    /// True when pattern `i` (or name `i`, with `fixed`) is said under a "not".
    pub(super) fn denied(&self, i: usize, fixed: bool) -> bool {
        self.parts.iter().any(|p| p.negated && p.holds(i, fixed))
    }

    /// True when part `p` is said under a "not" (it is one, or inside one).
    pub(super) fn denied_part(&self, p: &Part) -> bool {
        p.negated
            || (!p.tokens.is_empty()
                && self
                    .parts
                    .iter()
                    .any(|q| q.negated && p.tokens.iter().all(|t| q.tokens.contains(t))))
    }

    /// True when variable `v` appears only under a "not" ("the cube not on the table": the
    /// table).
    pub(super) fn hidden(&self, v: usize) -> bool {
        let in_pattern = |p: &Pattern| p.s == Slot::Var(v) || p.o == Slot::Var(v);
        v != 0
            && !self
                .patterns
                .iter()
                .enumerate()
                .any(|(i, p)| in_pattern(p) && !self.denied(i, false))
            && !self
                .fixed
                .iter()
                .enumerate()
                .any(|(i, (x, _))| *x == v && !self.denied(i, true))
    }

    /// The variable names of the reading's triples: `?0` for the target, `?1`… for the other
    /// variables in order, the entity's name for a named one (empty for a hidden one).
    pub(super) fn var_names(&self, kb: &Snapshot) -> Vec<String> {
        let mut next = 1;
        (0..self.nvars)
            .map(|v| match self.fixed.iter().find(|(x, _)| *x == v) {
                Some((_, id)) => kb.name(*id).to_string(),
                None if v == 0 => "?0".to_string(),
                None if self.hidden(v) => String::new(),
                None => {
                    next += 1;
                    format!("?{}", next - 1)
                }
            })
            .collect()
    }

    /// The reading's patterns as triples with variables, in REG's form (`?0 isA Cube`); what
    /// is said under a "not" is not a triple.
    pub(super) fn triples(&self, kb: &Snapshot) -> Vec<Triple> {
        let names = self.var_names(kb);
        let slot = |s: Slot| match s {
            Slot::Var(v) => Value::entity(names[v].as_str()),
            Slot::Const(c) => match kb.terms().get(c) {
                TermData::Literal(l) => Value::Literal(l),
                _ => Value::entity(kb.unique_name(c)),
            },
        };
        self.patterns
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.denied(*i, false))
            .map(|(_, p)| {
                let subject = match slot(p.s) {
                    Value::Entity(e) => e,
                    Value::Literal(l) => l.value.to_string(),
                };
                let (predicate, object) = match p.p {
                    Pred::Type(c) => ("isA".to_string(), Value::entity(&*kb.name(c))),
                    Pred::Prop(q) => (kb.name(q).to_string(), slot(p.o)),
                };
                Triple::with_value(subject, predicate, object)
            })
            .collect()
    }
}

/// A reference given as triples with variables (`?0 isA Cube`, `?0 isInArea ?1`): `?0` (else
/// the first variable) is the target; each triple is a part. `field` names the triples in
/// errors (`triples[2].predicate: unknown property …`).
pub(crate) fn from_triples(
    kb: &Snapshot,
    lex: &Lexicon,
    triples: &[Triple],
    field: &str,
) -> Result<Reading, UnderstandError> {
    if triples.len() > super::MAX_TRIPLES {
        return Err(UnderstandError::Invalid(format!(
            "{field}: {} triples; at most {} are read",
            triples.len(),
            super::MAX_TRIPLES
        )));
    }
    let mut vars: Vec<String> = Vec::new();
    let mut r = Reading::default();
    let first_var = triples
        .iter()
        .flat_map(|t| {
            let o = match &t.object {
                Value::Entity(e) => Some(e.as_str()),
                Value::Literal(_) => None,
            };
            [Some(t.subject.as_str()), o]
        })
        .flatten()
        .find(|n| n.starts_with('?'));
    let target = if triples.iter().any(|t| t.subject == "?0") {
        Some("?0")
    } else {
        first_var
    };
    vars.push(target.unwrap_or("?0").to_string());
    let bad = |i: usize, what: &str, msg: String| {
        UnderstandError::Invalid(format!("{field}[{i}].{what}: {msg}"))
    };
    let mut var_of = |name: &str, r: &mut Reading, i: usize, what: &str| {
        if name.starts_with('?') {
            if name.len() < 2 {
                return Err(bad(i, what, format!("`{name}` is not a variable like ?1")));
            }
            return Ok(match vars.iter().position(|v| v == name) {
                Some(v) => v,
                None => {
                    vars.push(name.to_string());
                    vars.len() - 1
                }
            });
        }
        let id = kb
            .find(name)
            .filter(|id| kb.is_individual(*id))
            .map(|id| kb.representative(id))
            .ok_or_else(|| bad(i, what, format!("unknown individual `{name}`")))?;
        if let Some((v, _)) = r.fixed.iter().find(|(_, x)| *x == id) {
            return Ok(*v);
        }
        vars.push(name.to_string());
        r.fixed.push((vars.len() - 1, id));
        Ok(vars.len() - 1)
    };
    for (i, t) in triples.iter().enumerate() {
        let s = var_of(t.subject.trim(), &mut r, i, "subject")?;
        let pred = t.predicate.trim();
        let is_type = pred == "isA" || pred == "a" || classify(pred) == Named::Vocab(Vocab::Type);
        let mut part = Part {
            text: t.to_string(),
            target_noun: is_type && s == 0,
            ..Part::default()
        };
        if is_type {
            let Value::Entity(c) = &t.object else {
                return Err(bad(i, "object", "a class must be an entity".into()));
            };
            let class = kb
                .find(c.trim())
                .filter(|c| kb.schema().is_class(*c))
                .ok_or_else(|| bad(i, "object", format!("unknown class `{c}`")))?;
            part.patterns.push(r.patterns.len());
            r.patterns.push(type_pattern(s, class));
        } else {
            let p = kb
                .find(pred)
                .filter(|p| kb.schema().is_property(*p))
                .ok_or_else(|| bad(i, "predicate", format!("unknown property `{pred}`")))?;
            let o = match &t.object {
                Value::Entity(e) => Some(Slot::Var(var_of(e.trim(), &mut r, i, "object")?)),
                Value::Literal(l) => lex
                    .literal_values(p, &l.value, l.value.parse().ok())
                    .first()
                    .map(|v| Slot::Const(*v)),
            };
            match o {
                Some(o) => {
                    part.patterns.push(r.patterns.len());
                    r.patterns.push(Pattern {
                        s: Slot::Var(s),
                        p: Pred::Prop(p),
                        o,
                    });
                }
                None => part.impossible = true,
            }
        }
        r.parts.push(part);
    }
    r.nvars = vars.len();
    r.definite = vec![true; r.nvars];
    Ok(r)
}
