//! An interpretation in words for people: the one-line message it carries, and the report
//! the command line and the console print.

use super::{Interpretation, Outcome};
use std::fmt::Write as _;

/// The message of an interpretation: the outcome, and why.
pub(crate) fn message(i: &Interpretation, reply: bool) -> String {
    let names = |xs: &mut dyn Iterator<Item = &str>| xs.collect::<Vec<_>>().join(", ");
    let mut m = match i.outcome {
        Outcome::Resolved => format!("resolved: {}", i.candidates[0].entity),
        Outcome::Ambiguous => format!(
            "ambiguous between {} candidates ({}): {}",
            i.candidates.len(),
            names(&mut i.candidates.iter().map(|c| c.entity.as_str())),
            i.question
        ),
        Outcome::Nothing => {
            let what = if reply {
                "none of the candidates matches the reply"
            } else {
                "nothing in the speaker's beliefs matches"
            };
            match i.unmatched.as_slice() {
                [] => what.to_string(),
                parts => format!(
                    "{what}: no match with {}; without it: {}",
                    parts
                        .iter()
                        .map(|p| format!("“{p}”"))
                        .collect::<Vec<_>>()
                        .join(" or "),
                    if i.closest.is_empty() {
                        "nothing either".to_string()
                    } else {
                        names(&mut i.closest.iter().map(|c| c.as_str()))
                    }
                ),
            }
        }
    };
    if !i.unread.is_empty() {
        let words: Vec<String> = i.unread.iter().map(|u| format!("“{}”", u.word)).collect();
        let _ = write!(m, " (not read: {})", words.join(", "));
    }
    m
}

impl Interpretation {
    /// The interpretation as lines of text: the outcome, what was understood, the candidates
    /// (entity, expression, bindings), the question, the words not read.
    pub fn report(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "{}", self.message);
        if !self.understood.is_empty() {
            let triples: Vec<String> = self.understood.iter().map(ToString::to_string).collect();
            let _ = writeln!(out, "  understood: {}", triples.join(", "));
        }
        for c in &self.candidates {
            let _ = write!(out, "  {}", c.entity);
            if let Some(e) = &c.expression {
                let _ = write!(out, "  {:?}  cost {}", e.expression.text, e.cost());
            }
            if !c.bindings.is_empty() {
                let b: Vec<String> = c.bindings.iter().map(|(v, e)| format!("{v}={e}")).collect();
                let _ = write!(out, "  [{}]", b.join(", "));
            }
            out.push('\n');
        }
        if !self.question.is_empty() {
            let _ = writeln!(out, "  question: {}", self.question);
        }
        for u in &self.unread {
            let why = if u.unknown {
                "not in the speaker's vocabulary"
            } else {
                "not readable here"
            };
            let _ = writeln!(out, "  unread: {:?} at {} ({why})", u.word, u.offset);
        }
        out
    }
}
