//! How a property is said, and every phrase read as it: from its `rdfs:label` in the
//! language, else English's default for the well-known names, else the label of a
//! super-property whose name it extends (`isInRoom` says `isIn`'s "in"), else its name split
//! (`isReachableBy` → "reachable by", `hasVolume` → "with a volume of 24").

use super::english;
use crate::kb::snapshot::Snapshot;
use crate::space::vocab::{Said, Word};
use crate::vocab::TermId;
use std::sync::Arc;

/// How a property is said: its phrase, whether its values read as adjectives, how a literal
/// value is said, and every phrase the interpreter reads as it.
#[derive(Debug, Clone)]
pub struct PropertyWords {
    /// The words before an entity object: "in", "to the left of", "with the digit",
    /// "reachable by", "that follows", "whose step is".
    pub phrase: Arc<str>,
    /// An unlabelled `has…` property (`hasColor`): its nameable values are said before the
    /// noun ("the blue cup").
    pub adjective: bool,
    /// It gives the region of a quality (DUL's `hasRegion` or a sub-property): a quality
    /// landmark whose region is named is said by that name, as an adjective of what has the
    /// quality (SOMA's `door hasColor c . c hasRegion red` is "the red door").
    pub region: bool,
    /// How a literal value is said.
    pub literal: LiteralWords,
    /// Every phrase read as this property before an object, in lower case, the spoken one
    /// first.
    pub readings: Vec<Arc<str>>,
}

/// How a literal value of a property is said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LiteralWords {
    /// The phrase, then the value: "with the number 5".
    After,
    /// A measure (`hasVolume`): "with a volume of 24".
    Measure(Arc<str>),
    /// A rank among the extreme ones (`isLeftMost`): 1 is said as an adjective ("the
    /// leftmost cube"), n as "among the n leftmost".
    Rank(Arc<str>),
    /// The value is an adjective itself (the derived `space:hasColour "red"`: "the red
    /// cube").
    Adjective,
    /// An ordinal rank (the derived `space:leftmostRank`): 1 is said as the superlative
    /// ("the leftmost cube"), n with its ordinal ("the second leftmost cube").
    Ordinal(Arc<str>),
}

impl PropertyWords {
    /// The words of a property in a language.
    pub fn of(kb: &Snapshot, p: TermId, lang: &str) -> PropertyWords {
        let name = kb.name(p);
        let own = kb.label_in(p, lang);
        let english = lang == "en" || lang.starts_with("en-");
        let split = NameWords::of(&name);
        let inherited = || {
            kb.schema()
                .nearest_property_values(p, |q| {
                    let q_name = kb.name(q);
                    let extends = name.len() > q_name.len() && name.starts_with(&*q_name);
                    kb.label_in(q, lang)
                        .filter(|_| extends)
                        .map(english::well_formed)
                })
                .into_iter()
                .next()
        };
        let phrase: String = match own {
            Some(l) => english::well_formed(l),
            None => match english.then(|| english::default_phrase(&name)).flatten() {
                Some(d) => d.to_string(),
                None => inherited().unwrap_or_else(|| split.phrase.clone()),
            },
        };
        let containing = english::phrase_variants(&phrase).contains(&"containing".to_string());
        let adjective = own.is_none() && name.starts_with("has") && !containing;
        let derived = kb.terms().iri_of(p).and_then(|i| {
            i.strip_prefix(crate::space::NS)
                .and_then(Word::of_local_name)
        });
        let literal = match (&split.kind, own) {
            _ if derived.is_some() => match derived.map(Word::said) {
                Some(Said::Rank(w)) => LiteralWords::Ordinal(w.into()),
                _ => LiteralWords::Adjective,
            },
            (NameKind::Rank(w), None) => LiteralWords::Rank(w.as_str().into()),
            (NameKind::Has(noun), None) if !containing => {
                LiteralWords::Measure(noun.as_str().into())
            }
            _ => LiteralWords::After,
        };
        let mut readings: Vec<String> = Vec::new();
        let mut read = |phrase: &str| {
            for v in english::phrase_variants(phrase) {
                if !readings.contains(&v) {
                    readings.push(v);
                }
            }
        };
        read(&phrase);
        for l in kb.labels(p).iter().filter(|l| &*l.lang == lang) {
            read(&l.text);
        }
        if english {
            if let Some(d) = english::default_phrase(&name) {
                read(d);
            }
            for r in &split.readings {
                read(r);
            }
        }
        PropertyWords {
            phrase: phrase.into(),
            adjective,
            region: gives_region(kb, p),
            literal,
            readings: readings.into_iter().map(Arc::from).collect(),
        }
    }

    /// How a literal value is said: in words ("with a volume of 24", "among the four
    /// leftmost"), or as an adjective ("leftmost" for the rank 1).
    pub fn literal_phrase(&self, value: &str) -> LiteralPhrase {
        match &self.literal {
            LiteralWords::After => LiteralPhrase::Said(format!("{} {value}", self.phrase)),
            LiteralWords::Measure(noun) => LiteralPhrase::Said(format!(
                "with {} {noun} of {value}",
                english::indefinite_article(noun)
            )),
            LiteralWords::Rank(word) => match value.parse::<i64>() {
                Ok(1) => LiteralPhrase::Adjective(word.to_string()),
                Ok(n) => {
                    LiteralPhrase::Said(format!("among the {} {word}", english::number_text(n)))
                }
                Err(_) => LiteralPhrase::Said(format!("{} {value}", self.phrase)),
            },
            LiteralWords::Adjective => LiteralPhrase::Adjective(value.to_string()),
            LiteralWords::Ordinal(word) => match value.parse::<i64>() {
                Ok(n) => LiteralPhrase::Adjective(english::ordinal_superlative(n, word)),
                Err(_) => LiteralPhrase::Said(format!("{} {value}", self.phrase)),
            },
        }
    }

    /// Every phrase read before a literal value (in lower case), with the words that follow
    /// the value ("among the" … "leftmost").
    pub fn literal_readings(&self) -> Vec<(String, String)> {
        match &self.literal {
            LiteralWords::After => self
                .readings
                .iter()
                .map(|r| (r.to_string(), String::new()))
                .collect(),
            LiteralWords::Measure(noun) => [
                format!("with {} {noun} of", english::indefinite_article(noun)),
                format!("with the {noun} of"),
                format!("with {noun}"),
                format!("with the {noun}"),
                format!("with a {noun}"),
                format!("of {noun}"),
                format!("whose {noun} is"),
                format!("that has {} {noun} of", english::indefinite_article(noun)),
            ]
            .into_iter()
            .map(|r| (r, String::new()))
            .collect(),
            LiteralWords::Rank(word) => vec![
                ("among the".to_string(), word.to_string()),
                ("one of the".to_string(), word.to_string()),
            ],
            // read as adjectives (see the lexicon)
            LiteralWords::Adjective | LiteralWords::Ordinal(_) => Vec::new(),
        }
    }
}

/// How a literal value is said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LiteralPhrase {
    /// After the noun, in these words (the value included).
    Said(String),
    /// Before the noun, as this adjective.
    Adjective(String),
}

/// What a property's name says.
#[derive(Debug, Clone, PartialEq, Eq)]
enum NameKind {
    /// `hasVolume`: a measure or attribute, its noun.
    Has(String),
    /// `isLeftMost`: a rank, its adjective ("leftmost").
    Rank(String),
    /// Anything else.
    Plain,
}

/// A property name read as English.
#[derive(Debug, Clone)]
struct NameWords {
    phrase: String,
    kind: NameKind,
    readings: Vec<String>,
}

impl NameWords {
    /// `isReachableBy` → "reachable by", `hasVolume` → "whose volume is", `containerHasIn`
    /// and `hasIn` → "containing", `isRightMost` → "rightmost", `follows` → "that follows".
    fn of(name: &str) -> NameWords {
        let words = split_camel(name);
        // a domain noun before `has` (`containerHasIn`, `roomHasIn`) adds nothing
        let words = match words.iter().position(|w| w == "has") {
            Some(i) => &words[i..],
            None => &words[..],
        };
        let joined = words.join(" ");
        let plain = |phrase: String| NameWords {
            readings: vec![phrase.clone()],
            phrase,
            kind: NameKind::Plain,
        };
        match words {
            [has, rest @ ..] if has == "has" && rest == ["in"] => plain("containing".into()),
            [has, rest @ ..] if has == "has" && !rest.is_empty() => {
                let noun = rest.join(" ");
                NameWords {
                    phrase: format!("whose {noun} is"),
                    readings: vec![
                        format!("whose {noun} is"),
                        format!("with the {noun}"),
                        format!("with {noun}"),
                        format!("of {noun}"),
                    ],
                    kind: NameKind::Has(noun),
                }
            }
            [is, rest @ .., most] if is == "is" && most == "most" && !rest.is_empty() => {
                let word = format!("{}most", rest.join(""));
                NameWords {
                    readings: vec![word.clone(), format!("{} most", rest.join(" "))],
                    phrase: word.clone(),
                    kind: NameKind::Rank(word),
                }
            }
            [is, rest @ ..] if is == "is" && !rest.is_empty() => {
                let phrase = rest.join(" ");
                plain(phrase)
            }
            _ if english::is_verb_phrase(&joined) => NameWords {
                phrase: format!("that {joined}"),
                readings: vec![format!("that {joined}"), format!("which {joined}"), joined],
                kind: NameKind::Plain,
            },
            _ => plain(joined),
        }
    }
}

/// `isReachableBy` → `["is", "reachable", "by"]`.
pub(crate) fn split_camel(name: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut cur = String::new();
    let mut prev_upper = false;
    for c in name.chars() {
        let upper = c.is_uppercase();
        // a run of capitals is one word (`TV`, `isOnTV`)
        if (c == '_' || c == '-' || (upper && !prev_upper)) && !cur.is_empty() {
            words.push(std::mem::take(&mut cur));
        }
        prev_upper = upper;
        if c != '_' && c != '-' {
            cur.extend(c.to_lowercase());
        }
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    words
}

/// True when `p` is DUL's `hasRegion` or a sub-property of it (see [`PropertyWords::region`]).
fn gives_region(kb: &Snapshot, p: TermId) -> bool {
    std::iter::once(p)
        .chain(kb.schema().property_ancestors(p).iter().copied())
        .any(|a| {
            let name = kb.name(a);
            name.rsplit(['#', '/', ':']).next() == Some("hasRegion")
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn phrase(name: &str) -> String {
        NameWords::of(name).phrase
    }

    #[test]
    fn property_names_read_as_phrases() {
        assert_eq!(phrase("isReachableBy"), "reachable by");
        assert_eq!(phrase("hasVolume"), "whose volume is");
        assert_eq!(phrase("containerHasIn"), "containing");
        assert_eq!(phrase("isRightMost"), "rightmost");
        assert_eq!(phrase("behind"), "behind");
        assert_eq!(phrase("follows"), "that follows");
        assert_eq!(
            NameWords::of("isLeftMost").kind,
            NameKind::Rank("leftmost".into())
        );
        assert_eq!(
            NameWords::of("hasVolume").kind,
            NameKind::Has("volume".into())
        );
    }

    #[test]
    fn camel_case_splits() {
        assert_eq!(split_camel("isReachableBy"), vec!["is", "reachable", "by"]);
        assert_eq!(split_camel("isOnTopOf"), vec!["is", "on", "top", "of"]);
        assert_eq!(split_camel("is_in_room"), vec!["is", "in", "room"]);
        assert_eq!(split_camel("hasTV"), vec!["has", "tv"]);
    }
}
