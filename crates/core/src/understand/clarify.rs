//! Clarification: for each candidate, the cheapest REG in the speaker's beliefs with the
//! description's relations as context gives the relations that are missing; the question
//! names one short expression per candidate ("Do you mean the cube in the red area or the
//! cube in the black area?"); the person's reply is read with the dialogue kept, among the
//! candidates left, until one remains.

use super::decide::{Decision, Found, Heard, decide};
use super::evaluate::Evaluator;
use super::lexicon::Lexicon;
use super::reading::{Reading, from_triples};
use super::report::message;
use super::{
    Answer, Candidate, Description, Dialogue, Interpretation, Options, Outcome, UnderstandError,
    Unread, clarification_request,
};
use crate::kb::change::{Triple, Value};
use crate::kb::snapshot::Snapshot;
use crate::reg::bits::Bits;
use crate::reg::{Name, RegAnswer, RegEngine, RegIndex, RegRequest};
use crate::vocab::TermId;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::sync::Arc;

/// The most candidates REG is run for (the question names the cheapest of them).
const MAX_EXPRESSED: usize = 12;

/// How clarification expressions are searched: the options' REG request in their language.
pub(crate) struct Template {
    request: RegRequest,
    max_alternatives: usize,
}

impl Template {
    /// The template of a request's options.
    pub(super) fn of(options: &Options) -> Template {
        let mut request = options.clarify.clone();
        if request.language.is_none() {
            request.language = options.language.clone();
        }
        Template {
            request,
            max_alternatives: options.max_alternatives,
        }
    }
}

/// One turn of a dialogue on the speaker's beliefs.
pub(crate) struct Turn<'a> {
    pub engine: &'a RegEngine,
    pub kb: &'a Arc<Snapshot>,
    pub index: &'a RegIndex,
    pub template: &'a Template,
}

impl Turn<'_> {
    /// The answer to a first description.
    pub(super) fn first(&self, lex: &Lexicon, heard: &Heard) -> Interpretation {
        let ev = Evaluator::new(self.kb, self.index);
        // what an utterance is about is never a value ("the right one" is no direction), nor
        // the speaker or the hearer
        let mut referents = Bits::full(self.index.len());
        referents.and_not(&self.index.bits_of(lex.never_referents()));
        let mut d = decide(self.kb, heard, &ev, Some(&referents));
        if d.outcome == Outcome::Resolved && !heard.skipped.is_empty() {
            // words that describe the thing were not read: confirm, do not act
            d.outcome = Outcome::Ambiguous;
            let words: Vec<String> = heard.skipped.iter().map(|w| format!("“{w}”")).collect();
            d.note = Some(format!(
                "only a confirmation: {} could not be read with the rest",
                words.join(", ")
            ));
        }
        let mut unread = heard.unread.clone();
        // an ordinal means nothing before a question has listed the candidates
        if let Some(r) = d.best.map(|i| &heard.readings[i])
            && let Some((_, at)) = r.ordinal
            && let Some(t) = heard.tokens.get(at)
        {
            unread.push(Unread {
                word: t.text.clone(),
                offset: t.offset,
                unknown: false,
            });
        }
        let triples = d
            .best
            .map(|i| heard.readings[i].triples(self.kb))
            .unwrap_or_default();
        let readings: Vec<&Reading> = heard.readings.iter().collect();
        self.answer(d, &readings, triples, unread, heard.indefinite(), None)
    }

    /// The answer to a reply in a dialogue.
    pub(super) fn reply(
        &self,
        lex: &Lexicon,
        dialogue: &Dialogue,
        answer: &Answer,
    ) -> Result<Interpretation, UnderstandError> {
        let kb = self.kb;
        if dialogue.candidates.is_empty() {
            return Err(UnderstandError::Invalid(
                "context.candidates: is empty (nothing is left to clarify)".into(),
            ));
        }
        let mut ids = Vec::with_capacity(dialogue.candidates.len());
        for (i, c) in dialogue.candidates.iter().enumerate() {
            let id = kb
                .find(c.trim())
                .filter(|id| kb.is_individual(*id))
                .ok_or_else(|| {
                    UnderstandError::Invalid(format!(
                        "context.candidates[{i}]: unknown individual `{c}`"
                    ))
                })?;
            ids.push(id);
        }
        if !dialogue.triples.is_empty() {
            // the context travels through the client: every candidate it lists must fit
            // the description so far, or "the first" could pick what the words exclude
            let said = from_triples(kb, lex, &dialogue.triples, "context.triples")?;
            let none = vec![false; said.parts.len()];
            let fits = Evaluator::new(kb, self.index).target(&said, &none, None);
            let misfit = (!self.index.bits_of(ids.iter().copied()).is_subset(&fits))
                .then(|| {
                    ids.iter()
                        .position(|id| !self.index.bits_of([*id]).is_subset(&fits))
                })
                .flatten();
            if let Some(i) = misfit {
                return Err(UnderstandError::Invalid(format!(
                    "context.candidates[{i}]: `{}` does not fit the description so far \
                     (context.triples): send back the context the last answer carried",
                    dialogue.candidates[i].trim()
                )));
            }
        }
        let mut seen = rustc_hash::FxHashSet::default();
        if let Some(i) = ids.iter().position(|id| !seen.insert(*id)) {
            return Err(UnderstandError::Invalid(format!(
                "context.candidates[{i}]: `{}` is listed twice",
                dialogue.candidates[i].trim()
            )));
        }
        let restrict = self.index.bits_of(ids.iter().copied());
        let heard = match answer {
            Answer::Entity(e) => return Ok(self.pointed(lex, dialogue, &ids, e)),
            Answer::Text(t) => match assent(t) {
                (Some(true), "") if ids.len() == 1 => {
                    return Ok(self.pointed(lex, dialogue, &ids, &dialogue.candidates[0]));
                }
                (Some(false), "") => return Ok(self.declined(dialogue, &ids)),
                (_, "") => Heard::read(kb, lex, &Description::Text(t.clone()), "reply")?,
                (_, rest) => Heard::read(kb, lex, &Description::Text(rest.into()), "reply")?,
            },
        };
        let ev = Evaluator::new(kb, self.index);
        let mut d = decide(kb, &heard, &ev, Some(&restrict));
        // the candidates in the order the question listed them
        let order = |x: &TermId| ids.iter().position(|y| y == x).unwrap_or(usize::MAX);
        d.candidates.sort_by_key(|(x, _, _)| order(x));
        if let Some((k, _)) = d.best.and_then(|i| heard.readings[i].ordinal) {
            let pick = if k < 0 {
                d.candidates.len().checked_sub(1)
            } else {
                usize::try_from(k - 1).ok()
            };
            d.candidates = pick
                .and_then(|i| d.candidates.get(i).cloned())
                .into_iter()
                .collect();
            d.outcome = match d.candidates.len() {
                0 => Outcome::Nothing,
                _ => Outcome::Resolved,
            };
        }
        let said = d
            .best
            .map(|i| heard.readings[i].triples(kb))
            .unwrap_or_default();
        let triples = merge(&dialogue.triples, &said);
        let context = from_triples(kb, lex, &triples, "context.triples").ok();
        let readings: Vec<&Reading> = match &context {
            Some(r) => vec![r; heard.readings.len().max(1)],
            None => heard.readings.iter().collect(),
        };
        let mut next = dialogue.clone();
        next.turn += 1;
        Ok(self.answer(
            d,
            &readings,
            triples,
            heard.unread.clone(),
            false,
            Some(&next),
        ))
    }

    /// The answer to "no" or "neither": none of the candidates, the dialogue as it was.
    fn declined(&self, dialogue: &Dialogue, ids: &[TermId]) -> Interpretation {
        let mut next = dialogue.clone();
        next.turn += 1;
        let d = Decision {
            outcome: Outcome::Nothing,
            candidates: Vec::new(),
            best: None,
            unmatched: Vec::new(),
            closest: ids.to_vec(),
            note: None,
        };
        self.answer(
            d,
            &[],
            dialogue.triples.clone(),
            Vec::new(),
            false,
            Some(&next),
        )
    }

    /// The answer to a pointing gesture.
    fn pointed(
        &self,
        lex: &Lexicon,
        dialogue: &Dialogue,
        ids: &[TermId],
        e: &str,
    ) -> Interpretation {
        let kb = self.kb;
        let id = kb.find(e.trim()).filter(|id| ids.contains(id));
        let mut next = dialogue.clone();
        next.turn += 1;
        let Some(id) = id else {
            let d = Decision {
                outcome: Outcome::Nothing,
                candidates: Vec::new(),
                best: None,
                unmatched: vec![format!("the entity pointed at, `{e}`")],
                closest: ids.to_vec(),
                note: None,
            };
            return self.answer(
                d,
                &[],
                dialogue.triples.clone(),
                Vec::new(),
                false,
                Some(&next),
            );
        };
        let context = from_triples(kb, lex, &dialogue.triples, "context.triples").ok();
        let d = Decision {
            outcome: Outcome::Resolved,
            candidates: vec![(id, Vec::new(), 0)],
            best: Some(0),
            unmatched: Vec::new(),
            closest: Vec::new(),
            note: None,
        };
        let readings: Vec<&Reading> = context.iter().collect();
        self.answer(
            d,
            &readings,
            dialogue.triples.clone(),
            Vec::new(),
            false,
            Some(&next),
        )
    }

    /// The answer for a decision: the candidates (with expressions and the question when
    /// ambiguous) and the dialogue to send back.
    fn answer(
        &self,
        d: Decision,
        readings: &[&Reading],
        triples: Vec<Triple>,
        unread: Vec<Unread>,
        indefinite: bool,
        previous: Option<&Dialogue>,
    ) -> Interpretation {
        let kb = self.kb;
        let turn = previous.map_or(1, |p| p.turn);
        let (candidates, question) = match d.outcome {
            Outcome::Ambiguous => self.clarify(&d.candidates, readings),
            _ => (
                d.candidates
                    .iter()
                    .map(|(x, _, r)| Candidate {
                        entity: Name::from(kb.name(*x)),
                        bindings: self.bindings_of(*x, readings.get(*r).copied()),
                        expression: None,
                    })
                    .collect(),
                String::new(),
            ),
        };
        let context = match (d.outcome, previous) {
            (Outcome::Nothing, Some(p)) => p.clone(),
            _ => Dialogue {
                triples: triples.clone(),
                candidates: candidates.iter().map(|c| c.entity.to_string()).collect(),
                turn,
            },
        };
        let closest: Vec<Name> = d.closest.iter().map(|x| Name::from(kb.name(*x))).collect();
        let mut i = Interpretation {
            outcome: d.outcome,
            understood: triples,
            candidates,
            question,
            indefinite,
            unread,
            unmatched: d.unmatched,
            closest,
            context,
            version: kb.version(),
            message: String::new(),
        };
        i.message = message(&i, previous.is_some());
        if let Some(note) = &d.note {
            let _ = write!(i.message, " ({note})");
        } else if let Some(who) = d
            .best
            .and_then(|b| readings.get(b))
            .and_then(|r| self.perspective(r))
        {
            let _ = write!(i.message, " (spatial words read from {who})");
        }
        i
    }

    /// Whose place or frame a reading's spatial words were read from: the person the words
    /// (or the default perspective) named, else the beliefs' viewpoint.
    fn perspective(&self, r: &Reading) -> Option<String> {
        let kb = self.kb;
        let mut who: Vec<String> = Vec::new();
        for sp in r.gradables.iter().filter_map(|g| g.spatial.as_ref()) {
            let name = match sp.from {
                Some(p) => format!("{}'s place", kb.name(p)),
                None => kb.space().viewpoint()?.describe(kb),
            };
            if !who.contains(&name) {
                who.push(name);
            }
        }
        (!who.is_empty()).then(|| who.join(" and "))
    }

    /// A witness binding of a reading with the target at `x`.
    fn binding(&self, r: &Reading, x: TermId) -> Option<Vec<TermId>> {
        let ev = Evaluator::new(self.kb, self.index);
        let only = self.index.bits_of([x]);
        let e = ev.evaluate(r, &vec![false; r.parts.len()], Some(&only));
        e.candidates.into_iter().next().map(|(_, b)| b)
    }

    /// Variable → entity for the other variables of the reading a candidate came from.
    fn bindings_of(&self, x: TermId, reading: Option<&Reading>) -> BTreeMap<String, Name> {
        reading
            .and_then(|r| Some(bindings(self.kb, r, &self.binding(r, x)?)))
            .unwrap_or_default()
    }

    /// One expression per candidate (the cheapest first) and the question naming them.
    fn clarify(&self, found: &[Found], readings: &[&Reading]) -> (Vec<Candidate>, String) {
        let kb = self.kb;
        let mut expressed: Vec<(Candidate, Option<RegAnswer>)> = Vec::new();
        let mut rest: Vec<Candidate> = Vec::new();
        for (n, (x, _, r)) in found.iter().enumerate() {
            let reading = readings.get(*r).copied();
            let mut candidate = Candidate {
                entity: Name::from(kb.name(*x)),
                bindings: BTreeMap::new(),
                expression: None,
            };
            if n >= MAX_EXPRESSED || self.template.max_alternatives == 0 {
                rest.push(candidate);
                continue;
            }
            let binding = reading.and_then(|r| Some((r, self.binding(r, *x)?)));
            if let Some((r, b)) = &binding {
                candidate.bindings = bindings(kb, r, b);
            }
            // one candidate to confirm: said on its own, not against the description
            let context = binding
                .as_ref()
                .filter(|_| found.len() > 1)
                .map(|(r, b)| (*r, b.as_slice()));
            let answer = self.expression(*x, context);
            expressed.push((candidate, answer));
        }
        let key = |e: &Option<RegAnswer>| {
            e.as_ref()
                .map_or((true, f64::MAX), |e| (!e.success, e.cost()))
        };
        expressed.sort_by(|(a, x), (b, y)| {
            key(x)
                .partial_cmp(&key(y))
                .unwrap_or(std::cmp::Ordering::Equal)
                .then_with(|| a.entity.cmp(&b.entity))
        });
        let listed = expressed.len().min(self.template.max_alternatives);
        let mut texts: Vec<String> = Vec::new();
        let mut unreferable = false;
        let mut out: Vec<Candidate> = Vec::new();
        for (i, (mut c, answer)) in expressed.into_iter().enumerate() {
            if i < listed
                && let Some(a) = &answer
            {
                unreferable |= !a.success;
                if !texts.contains(&a.expression.text) && !a.expression.text.is_empty() {
                    texts.push(a.expression.text.clone());
                }
            }
            c.expression = answer.filter(|_| i < listed);
            out.push(c);
        }
        let more = out.len() + rest.len() > listed;
        out.extend(rest);
        if let ([only], [text]) = (out.as_slice(), texts.as_slice())
            && only.expression.as_ref().is_some_and(|e| e.success)
        {
            return (out, format!("Do you mean {text}?"));
        }
        (out, question(&texts, more, unreferable))
    }

    /// The cheapest expression of `x` in the speaker's beliefs, with the description (and
    /// the binding of its variables) as context; without context when REG refuses it.
    fn expression(&self, x: TermId, context: Option<(&Reading, &[TermId])>) -> Option<RegAnswer> {
        let kb = self.kb;
        let target = kb.name(x).to_string();
        let plain =
            clarification_request(&self.template.request, &target, Vec::new(), BTreeMap::new());
        let with_context = context.map(|(r, binding)| {
            let symbols = bindings(kb, r, binding)
                .into_iter()
                .map(|(v, e)| (v, e.to_string()))
                .collect();
            clarification_request(&self.template.request, &target, r.triples(kb), symbols)
        });
        let req = with_context.as_ref().unwrap_or(&plain);
        self.engine
            .refer(kb, req)
            .or_else(|_| self.engine.refer(kb, &plain))
            .ok()
    }
}

/// Variable → entity for a reading's other variables.
fn bindings(kb: &Snapshot, r: &Reading, binding: &[TermId]) -> BTreeMap<String, Name> {
    let names = r.var_names(kb);
    (1..r.nvars)
        .filter(|v| names[*v].starts_with('?') && !r.hidden(*v))
        .filter_map(|v| Some((names[v].clone(), Name::from(kb.name(*binding.get(v)?)))))
        .collect()
}

/// "Do you mean A or B?", "Do you mean A, B, C or another one?"; a request to point when the
/// expressions cannot tell every candidate apart.
/// A reply's yes or no, and the words after it: "yes" (`Some(true)`, ""), "no, the red one"
/// (`Some(false)`, "the red one"), "neither", "the first" (`None`, all of it).
fn assent(text: &str) -> (Option<bool>, &str) {
    const YES: &[&str] = &[
        "yes", "yeah", "yep", "yup", "correct", "exactly", "sure", "right",
    ];
    const NO: &[&str] = &["no", "nope", "neither", "none", "wrong"];
    let trimmed = text.trim();
    let end = trimmed
        .find(|c: char| !c.is_alphabetic())
        .unwrap_or(trimmed.len());
    let first = trimmed[..end].to_lowercase();
    let said = if YES.contains(&first.as_str()) {
        Some(true)
    } else if NO.contains(&first.as_str()) {
        Some(false)
    } else {
        return (None, "");
    };
    let rest = trimmed[end..].trim_start_matches(|c: char| !c.is_alphanumeric());
    // "right" alone assents; "right one"/"right of it" is a side, read as words
    if first == "right" && !rest.is_empty() {
        return (None, "");
    }
    let rest = rest.strip_prefix("please").unwrap_or(rest).trim();
    (said, rest)
}

fn question(texts: &[String], more: bool, unreferable: bool) -> String {
    let point = "Can you point at the one you mean?";
    if texts.len() < 2 && !(more && texts.len() == 1) {
        return format!("Which one do you mean? {point}");
    }
    let mut alternatives: Vec<&str> = texts.iter().map(String::as_str).collect();
    if more {
        alternatives.push("another one");
    }
    let (last, first) = alternatives.split_last().expect("two alternatives");
    let mut q = format!("Do you mean {} or {last}?", first.join(", "));
    if unreferable {
        q.push(' ');
        q.push_str(point);
    }
    q
}

/// The triples of a dialogue and of a reply about the same target: the reply's variables
/// other than `?0` renumbered after the dialogue's.
fn merge(before: &[Triple], reply: &[Triple]) -> Vec<Triple> {
    let var_number = |s: &str| s.strip_prefix('?').and_then(|n| n.parse::<usize>().ok());
    let last = before
        .iter()
        .flat_map(|t| {
            let o = match &t.object {
                Value::Entity(e) => var_number(e),
                Value::Literal(_) => None,
            };
            [var_number(&t.subject), o]
        })
        .flatten()
        .max()
        .unwrap_or(0);
    let rename = |s: &str| match var_number(s) {
        Some(n) if n > 0 => format!("?{}", n + last),
        _ => s.to_string(),
    };
    let mut out = before.to_vec();
    for t in reply {
        let object = match &t.object {
            Value::Entity(e) => Value::entity(rename(e).as_str()),
            Value::Literal(l) => Value::Literal(l.clone()),
        };
        let t = Triple::with_value(rename(&t.subject), t.predicate.clone(), object);
        if !out.contains(&t) {
            out.push(t);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn questions_name_the_alternatives() {
        let t = |xs: &[&str]| xs.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        assert_eq!(
            question(&t(&["the red cube", "the blue cube"]), false, false),
            "Do you mean the red cube or the blue cube?"
        );
        assert_eq!(
            question(&t(&["a", "b", "c"]), true, false),
            "Do you mean a, b, c or another one?"
        );
        assert_eq!(
            question(&t(&["a green cube"]), false, true),
            "Which one do you mean? Can you point at the one you mean?"
        );
    }

    #[test]
    fn replies_renumber_their_variables() {
        let before = vec![
            Triple::new("?0", "isIn", "?1"),
            Triple::new("?1", "isA", "Area"),
        ];
        let reply = vec![Triple::new("?0", "isOnTopOf", "?1")];
        let merged = merge(&before, &reply);
        assert_eq!(merged[2], Triple::new("?0", "isOnTopOf", "?2"));
    }
}
