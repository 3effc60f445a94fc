//! From what was heard to an outcome: every reading evaluated; the readings that fit the
//! words best kept ("the" promises one thing: a reading where the target and each "the"
//! landmark are one individual beats one where they are not); their candidates, one
//! (resolved) or several (ambiguous); and when nothing matches, the parts that matched
//! nothing and what matches without them.

use super::evaluate::{Evaluated, Evaluator};
use super::frame::described;
use super::lexicon::Lexicon;
use super::parse::parse;
use super::perspective::{self, Perspective as P};
use super::reading::{Part, Reading, from_triples, readings};
use super::spelling::respell;
use super::tokens::{Token, tokenize};
use super::{Description, MAX_TEXT_BYTES, MAX_WORDS, Outcome, UnderstandError, Unread};
use crate::grammar::english;
use crate::kb::snapshot::Snapshot;
use crate::reg::bits::Bits;
use crate::vocab::TermId;

/// The most readings of one description.
const MAX_READINGS: usize = 512;
/// The readings searched for the closest candidates, and the drop sets tried in each.
const RELAXED_READINGS: usize = 8;
const MAX_DROPS: usize = 300;
/// The most closest candidates reported.
const MAX_CLOSEST: usize = 10;

/// A description as heard: its words, its readings (best attachment first), the words not
/// read.
#[derive(Debug)]
pub(crate) struct Heard {
    pub tokens: Vec<Token>,
    pub readings: Vec<Reading>,
    pub unread: Vec<Unread>,
    /// A noun the vocabulary does not know where a noun phrase's head stands ("the fridge
    /// *handle*"): the phrase cannot be read, so nothing it says resolves.
    pub unknown_head: Option<String>,
    /// A word for the hearer ("you", "your") when no hearer is given: what it says cannot
    /// be told, so nothing resolves.
    pub unknown_person: Option<String>,
    /// Words that say something of a thing ("green", "block") that no parse could take:
    /// what resolves without them is not what was said, so it is asked, never answered.
    pub skipped: Vec<String>,
}

impl Heard {
    /// Reads a description with the speaker's vocabulary; `field` names triples in errors.
    pub(super) fn read(
        kb: &Snapshot,
        lex: &Lexicon,
        description: &Description,
        field: &str,
    ) -> Result<Heard, UnderstandError> {
        match description {
            Description::Triples(triples) => {
                if triples.is_empty() {
                    return Err(UnderstandError::Invalid(format!("{field}: is empty")));
                }
                Ok(Heard {
                    tokens: Vec::new(),
                    readings: vec![from_triples(kb, lex, triples, field)?],
                    unread: Vec::new(),
                    unknown_head: None,
                    unknown_person: None,
                    skipped: Vec::new(),
                })
            }
            Description::Text(text) => {
                if text.len() > MAX_TEXT_BYTES {
                    return Err(UnderstandError::Invalid(format!(
                        "the description has {} bytes; at most {MAX_TEXT_BYTES} are read",
                        text.len()
                    )));
                }
                let tokens = tokenize(text);
                if tokens.iter().all(|t| t.norm == ",") {
                    return Err(UnderstandError::Invalid(
                        "the description has no words".into(),
                    ));
                }
                if tokens.len() > MAX_WORDS {
                    return Err(UnderstandError::Invalid(format!(
                        "the description has {} words; at most {MAX_WORDS} are read",
                        tokens.len()
                    )));
                }
                let named = perspective::named(&tokens);
                let (tokens, unsaid) = described(text, tokens);
                let tokens = respell(lex, tokens);
                let unknown_head = unknown_head(lex, &tokens);
                let unknown_person = (!lex.has_hearer())
                    .then(|| second_person(&tokens))
                    .flatten()
                    .map(|t| format!("{} (no hearer is given: who it is is not known)", t.text));
                let parsed = parse(lex, &tokens);
                let mut all: Vec<Reading> = Vec::new();
                for p in &parsed.parses {
                    for mut r in readings(p, lex) {
                        if all.len() >= MAX_READINGS {
                            break;
                        }
                        if all.iter().any(|q| same(q, &r)) {
                            continue;
                        }
                        // the reading in the viewpoint too, unless the words name the other
                        let twin = lex.twin().of_reading(&mut r);
                        for r in std::iter::once(r).chain(twin) {
                            let other = match named {
                                Some(P::Hearer) => P::Viewpoint,
                                Some(P::Viewpoint) => P::Hearer,
                                _ => P::Either,
                            };
                            if other == P::Either || r.perspective != other {
                                all.push(r);
                            }
                        }
                    }
                }
                all.sort_by_key(|r| r.score);
                let skipped = parsed
                    .dropped
                    .iter()
                    .filter(|t| lex.is_content(&t.norm))
                    .map(|t| t.text.clone())
                    .collect();
                let mut dropped: Vec<&Token> = parsed.dropped.iter().chain(&unsaid).collect();
                dropped.sort_by_key(|t| t.offset);
                let unread = dropped
                    .iter()
                    .map(|t| Unread {
                        word: t.text.clone(),
                        offset: t.offset,
                        unknown: !lex.knows(&t.norm),
                    })
                    .collect();
                Ok(Heard {
                    tokens: parsed.tokens,
                    readings: all,
                    unread,
                    unknown_head: unknown_head.map(|t| t.text.clone()),
                    unknown_person,
                    skipped,
                })
            }
        }
    }

    /// The words of a part ("green", "in the red area"), or its triple.
    pub(super) fn words(&self, part: &Part) -> String {
        if !part.text.is_empty() {
            return part.text.clone();
        }
        let mut idx = part.tokens.clone();
        idx.sort_unstable();
        idx.dedup();
        idx.iter()
            .filter_map(|i| self.tokens.get(*i))
            .map(|t| t.text.as_str())
            .filter(|w| *w != ",")
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// True when the description said "a" of its target.
    pub(super) fn indefinite(&self) -> bool {
        self.readings.first().is_some_and(|r| !r.definite[0])
    }
}

/// Two readings that say the same.
fn same(a: &Reading, b: &Reading) -> bool {
    a.nvars == b.nvars
        && a.patterns == b.patterns
        && a.fixed == b.fixed
        && a.gradables == b.gradables
}

/// A candidate: the entity, a witness binding of the reading's variables, the reading.
pub(crate) type Found = (TermId, Vec<TermId>, usize);

/// The outcome of a description.
#[derive(Debug)]
pub(crate) struct Decision {
    pub outcome: Outcome,
    /// The candidates, by name.
    pub candidates: Vec<Found>,
    /// The first of the readings that fit best (for nothing: the first reading).
    pub best: Option<usize>,
    /// For nothing: the words of the parts that matched nothing.
    pub unmatched: Vec<String>,
    /// For nothing: what matches without them.
    pub closest: Vec<TermId>,
    /// Why it is ambiguous, when the words alone do not say (the perspectives disagree).
    pub note: Option<String>,
}

/// Decides what a description designates, its target among `restrict` when given.
pub(crate) fn decide(
    kb: &Snapshot,
    heard: &Heard,
    ev: &Evaluator<'_>,
    restrict: Option<&Bits>,
) -> Decision {
    let none = |r: &Reading| vec![false; r.parts.len()];
    let evaluated: Vec<_> = heard
        .readings
        .iter()
        .map(|r| ev.evaluate(r, &none(r), restrict))
        .collect();
    let fits: Vec<Option<u8>> = evaluated
        .iter()
        .zip(&heard.readings)
        .map(|(e, r)| e.fit(r))
        .collect();
    if let Some(head) = heard
        .unknown_head
        .as_ref()
        .or(heard.unknown_person.as_ref())
    {
        // the words say what kind of thing it is, and that kind is not known (or whose place
        // or side it is, and who that is is not known): what the other words match is
        // reported as the closest, never resolved
        let mut closest: Vec<TermId> = evaluated
            .iter()
            .flat_map(|e| e.candidates.iter().map(|c| c.0))
            .collect();
        closest.sort_by_key(|x| kb.name(*x));
        closest.dedup();
        closest.truncate(MAX_CLOSEST);
        return Decision {
            outcome: Outcome::Nothing,
            candidates: Vec::new(),
            best: (!heard.readings.is_empty()).then_some(0),
            unmatched: vec![head.clone()],
            closest,
            note: None,
        };
    }
    let twins = heard.readings.iter().any(|r| r.perspective == P::Viewpoint);
    let pick = |exclude: Option<P>| {
        let among: Vec<usize> = (0..heard.readings.len())
            .filter(|i| exclude != Some(heard.readings[*i].perspective))
            .collect();
        select(kb, heard, ev, restrict, &evaluated, &fits, &among)
    };
    let (chosen, note) = if twins {
        // each perspective on its own: the hearer's, and the viewpoint's
        match (pick(Some(P::Viewpoint)), pick(Some(P::Hearer))) {
            (Some(h), Some(v)) if !same_entities(&h.0, &v.0) => {
                let note = disagreement(kb, heard, &h, &v);
                let mut both = h.0;
                for c in v.0 {
                    if !both.iter().any(|(y, _, _)| *y == c.0) {
                        both.push(c);
                    }
                }
                both.sort_by_key(|(x, _, _)| kb.name(*x));
                (Some((both, h.1)), Some(note))
            }
            (Some(h), _) => (Some(h), None),
            (None, v) => (v, None),
        }
    } else {
        (pick(None), None)
    };
    let Some((candidates, best)) = chosen else {
        let (unmatched, closest) = relax(kb, heard, ev, restrict);
        return Decision {
            outcome: Outcome::Nothing,
            candidates: Vec::new(),
            best: (!heard.readings.is_empty()).then_some(0),
            unmatched,
            closest,
            note: None,
        };
    };
    Decision {
        outcome: if candidates.len() == 1 {
            Outcome::Resolved
        } else {
            Outcome::Ambiguous
        },
        candidates,
        best: Some(best),
        unmatched: Vec::new(),
        closest: Vec::new(),
        note,
    }
}

/// The candidates of the readings `among` that fit the words best (sorted by name), and the
/// first of those readings; `None` when none matches anything.
fn select(
    kb: &Snapshot,
    heard: &Heard,
    ev: &Evaluator<'_>,
    restrict: Option<&Bits>,
    evaluated: &[Evaluated],
    fits: &[Option<u8>],
    among: &[usize],
) -> Option<(Vec<Found>, usize)> {
    let best_fit = among.iter().filter_map(|i| fits[*i]).max()?;
    let mut tied: Vec<usize> = among
        .iter()
        .copied()
        .filter(|i| fits[*i] == Some(best_fit))
        .collect();
    let names = |i: usize| {
        evaluated[i]
            .candidates
            .iter()
            .map(|c| c.0)
            .collect::<Vec<_>>()
    };
    let disagree = tied.windows(2).any(|w| names(w[0]) != names(w[1]));
    if disagree {
        // readings that fit alike and disagree: the speaker meant every word to count
        let vacuous: Vec<usize> = tied
            .iter()
            .map(|i| vacuous_parts(&heard.readings[*i], ev, restrict))
            .collect();
        let least = vacuous.iter().copied().min().unwrap_or(0);
        tied = tied
            .into_iter()
            .zip(vacuous)
            .filter(|(_, v)| *v == least)
            .map(|(i, _)| i)
            .collect();
    }
    let mut candidates: Vec<Found> = Vec::new();
    for &i in &tied {
        for (x, binding) in &evaluated[i].candidates {
            if !candidates.iter().any(|(y, _, _)| y == x) {
                candidates.push((*x, binding.clone(), i));
            }
        }
    }
    candidates.sort_by_key(|(x, _, _)| kb.name(*x));
    Some((candidates, *tied.first()?))
}

/// True when two lists of candidates name the same entities.
fn same_entities(a: &[Found], b: &[Found]) -> bool {
    a.len() == b.len() && a.iter().all(|(x, _, _)| b.iter().any(|(y, _, _)| x == y))
}

/// What each perspective picks, in words: "from partner's place: block_10; from
/// participant's pose: block_5".
fn disagreement(
    kb: &Snapshot,
    heard: &Heard,
    hearer: &(Vec<Found>, usize),
    viewpoint: &(Vec<Found>, usize),
) -> String {
    let hearer_place = heard.readings[hearer.1]
        .gradables
        .iter()
        .filter_map(|g| g.spatial.as_ref())
        .find(|sp| sp.unnamed)
        .and_then(|sp| sp.from)
        .map_or_else(
            || "the hearer's place".to_string(),
            |h| format!("{}'s place", kb.name(h)),
        );
    let view = kb
        .space()
        .viewpoint()
        .map_or_else(|| "the viewpoint".to_string(), |v| v.describe(kb));
    let list = |c: &[Found]| {
        c.iter()
            .map(|(x, _, _)| kb.name(*x).to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "the words name no perspective, and the two disagree: from {hearer_place}, {}; from {view}, {}",
        list(&hearer.0),
        list(&viewpoint.0)
    )
}

/// How many parts of a reading change nothing ("the cube in the red area that is not green"
/// with "not green" said of the area): the target's candidates are the same without them.
fn vacuous_parts(r: &Reading, ev: &Evaluator<'_>, restrict: Option<&Bits>) -> usize {
    let all = ev.target(r, &vec![false; r.parts.len()], restrict);
    (0..r.parts.len())
        .filter(|i| {
            let mut dropped = vec![false; r.parts.len()];
            dropped[*i] = true;
            ev.target(r, &dropped, restrict) == all
        })
        .count()
}

/// The parts whose removal lets something match (the fewest; the target's noun last), and
/// what then matches.
fn relax(
    kb: &Snapshot,
    heard: &Heard,
    ev: &Evaluator<'_>,
    restrict: Option<&Bits>,
) -> (Vec<String>, Vec<TermId>) {
    for size in 1..=2 {
        for with_noun in [false, true] {
            // (reading, the constraints left out, their words, what then matches)
            let mut found: Vec<(usize, Vec<usize>, String, Vec<TermId>)> = Vec::new();
            for (ri, r) in heard.readings.iter().enumerate().take(RELAXED_READINGS) {
                for drop in combinations(r.parts.len(), size).take(MAX_DROPS) {
                    let noun = drop.iter().any(|i| r.parts[*i].target_noun);
                    if noun != with_noun {
                        continue;
                    }
                    let mut dropped = vec![false; r.parts.len()];
                    drop.iter().for_each(|i| dropped[*i] = true);
                    let e = ev.evaluate(r, &dropped, restrict);
                    if e.candidates.is_empty() {
                        continue;
                    }
                    let words: Vec<String> =
                        drop.iter().map(|i| heard.words(&r.parts[*i])).collect();
                    let left_out = constraints(r, &drop);
                    let matched = e.candidates.into_iter().map(|(x, _)| x).collect();
                    found.push((ri, left_out, words.join(" and "), matched));
                }
            }
            // a part inside another that is enough says more precisely what did not match
            let precise: Vec<&(usize, Vec<usize>, String, Vec<TermId>)> = found
                .iter()
                .filter(|(r, c, _, _)| {
                    !found.iter().any(|(r2, c2, _, _)| {
                        r == r2 && c2.len() < c.len() && c2.iter().all(|x| c.contains(x))
                    })
                })
                .collect();
            if precise.is_empty() {
                continue;
            }
            let mut unmatched: Vec<String> = Vec::new();
            let mut closest: Vec<TermId> = Vec::new();
            for (_, _, words, matched) in precise {
                if !unmatched.contains(words) {
                    unmatched.push(words.clone());
                }
                for x in matched {
                    if !closest.contains(x) {
                        closest.push(*x);
                    }
                }
            }
            closest.sort_by_key(|x| kb.name(*x));
            closest.truncate(MAX_CLOSEST);
            return (unmatched, closest);
        }
    }
    (Vec::new(), Vec::new())
}

/// The constraints the parts of `drop` hold, as one list (patterns, then names, then
/// gradables, offset so that they do not mix).
fn constraints(r: &Reading, drop: &[usize]) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    let (np, nf) = (r.patterns.len(), r.fixed.len());
    for i in drop {
        let p = &r.parts[*i];
        out.extend(&p.patterns);
        out.extend(p.fixed.iter().map(|f| f + np));
        out.extend(p.gradables.iter().map(|g| g + np + nf));
        if p.impossible {
            out.push(usize::MAX - i);
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}

/// The subsets of `0..n` of a size, in lexicographic order.
fn combinations(n: usize, k: usize) -> impl Iterator<Item = Vec<usize>> {
    let mut current: Option<Vec<usize>> = (k <= n && k > 0).then(|| (0..k).collect());
    std::iter::from_fn(move || {
        let out = current.clone()?;
        let c = current.as_mut()?;
        let mut i = k;
        loop {
            if i == 0 {
                current = None;
                break;
            }
            i -= 1;
            if c[i] < n - k + i {
                c[i] += 1;
                for j in i + 1..k {
                    c[j] = c[j - 1] + 1;
                }
                break;
            }
        }
        Some(out)
    })
}

/// A word that names the hearer as a landmark or a side ("closest to *you*", "on *your*
/// left"), not as who is asked ("could *you* open…", "*you* need to…").
fn second_person(tokens: &[Token]) -> Option<&Token> {
    const ASKING: &[&str] = &[
        "could", "can", "would", "will", "do", "did", "should", "if", "please", "and", "that",
        "when", "then", "so", "want", "need",
    ];
    tokens.iter().enumerate().find_map(|(i, t)| {
        let w = t.norm.as_str();
        let named = english::SECOND_PERSON_WORDS.contains(&w);
        let asked = matches!(w, "you")
            && (i == 0
                || ASKING.contains(&tokens[i - 1].norm.as_str())
                || tokens[i - 1].norm == ",");
        (named && !asked).then_some(t)
    })
}

/// The head of a noun phrase that the vocabulary does not know: an English noun, unknown to
/// the speaker's vocabulary, right after a determiner, an adjective or a noun of it, and last
/// in its phrase (at the end, or before a word that is no adjective or noun: "the red *box*
/// on the table").
fn unknown_head<'t>(lex: &Lexicon, tokens: &'t [Token]) -> Option<&'t Token> {
    use super::lexicon::Meaning as M;
    let premodifies = |m: &M| {
        matches!(
            m,
            M::Det(_)
                | M::Other(_)
                | M::Ordinal(_)
                | M::Adjective(_)
                | M::Region(_)
                | M::Gradable { .. }
                | M::Spatial(_)
                | M::Noun(_)
        )
    };
    let nominal = |m: &M| {
        matches!(
            m,
            M::Adjective(_) | M::Region(_) | M::Gradable { .. } | M::Noun(_) | M::One | M::Name(_)
        )
    };
    (1..tokens.len())
        .map(|i| &tokens[i])
        .zip(1..)
        .find_map(|(t, i)| {
            let unknown = !lex.knows(&t.norm) && crate::grammar::lexical::is_noun(&t.norm);
            // right after a premodifier of one word or more ("the right most *picture*")
            let after = (0..i).any(|j| {
                lex.matches(tokens, j)
                    .iter()
                    .any(|(n, m)| j + n == i && premodifies(m))
            });
            let last = i + 1 == tokens.len()
                || (lex.knows(&tokens[i + 1].norm)
                    && !lex.matches(tokens, i + 1).iter().any(|(_, m)| nominal(m)));
            (unknown && after && last).then_some(t)
        })
}

#[cfg(test)]
mod tests {
    use super::combinations;

    #[test]
    fn combinations_are_all_subsets_of_a_size() {
        let pairs: Vec<Vec<usize>> = combinations(3, 2).collect();
        assert_eq!(pairs, [vec![0, 1], vec![0, 2], vec![1, 2]]);
        assert_eq!(combinations(2, 3).count(), 0);
        assert_eq!(combinations(4, 1).count(), 4);
    }
}
