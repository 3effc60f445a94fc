//! General English vocabulary, from WordNet 3.0 (Princeton University, 2006; its licence in
//! `crates/core/data/PROVENANCE.md`), reduced by `crates/core/data/make_lexical.py` to what
//! reading people's words needs:
//!
//! - which strings are English words ([`is_word`]): a misspelling is corrected only from a
//!   string that is none ("sqaure", never "pick", which is not a misspelt "pink");
//! - the words that may stand for a noun ([`noun_alternatives`]: the lemmas of its synsets
//!   among the nouns of things one sees and handles, "block" for "cube", "couch" for "sofa";
//!   for a shape, the name of the shape it is a kind of, "sphere" for "ball") and for an
//!   adjective ([`adjective_alternatives`]: the lemmas of the synsets it heads, "big" for
//!   "large", "gray" for "grey").
//!
//! The files are embedded (no download at run time) and read once, on first use.

use rustc_hash::FxHashMap;
use std::sync::OnceLock;

const WORDS: &str = include_str!("../../data/english_words.txt");
const SYNONYMS: &str = include_str!("../../data/synonyms.txt");

struct Wordnet {
    /// Word → its parts of speech (`nv`).
    words: FxHashMap<&'static str, &'static str>,
    /// Noun → the other lemmas of its synsets, then its shapes' hypernyms.
    nouns: FxHashMap<&'static str, Vec<&'static str>>,
    /// Adjective → the other lemmas of the synsets it heads.
    adjectives: FxHashMap<&'static str, Vec<&'static str>>,
}

fn wordnet() -> &'static Wordnet {
    static WORDNET: OnceLock<Wordnet> = OnceLock::new();
    WORDNET.get_or_init(|| {
        let mut wn = Wordnet {
            words: WORDS.lines().filter_map(|l| l.split_once(' ')).collect(),
            nouns: FxHashMap::default(),
            adjectives: FxHashMap::default(),
        };
        let push = |map: &mut FxHashMap<&'static str, Vec<&'static str>>, w, other| {
            let list = map.entry(w).or_default();
            if w != other && !list.contains(&other) {
                list.push(other);
            }
        };
        for line in SYNONYMS.lines() {
            let mut fields = line.split('|');
            let (Some(tag), lemmas) = (fields.next(), fields.collect::<Vec<_>>()) else {
                continue;
            };
            match (tag, lemmas.as_slice()) {
                ("h", [hyponym, hypernym]) => push(&mut wn.nouns, *hyponym, *hypernym),
                ("n", ls) => {
                    for w in ls {
                        for o in ls {
                            push(&mut wn.nouns, *w, *o);
                        }
                    }
                }
                ("a", [head, rest @ ..]) => {
                    for o in rest {
                        push(&mut wn.adjectives, *head, *o);
                    }
                }
                _ => {}
            }
        }
        wn
    })
}

/// True when the word (lower-case) is an English word: a lemma or an inflected form.
pub(crate) fn is_word(word: &str) -> bool {
    wordnet().words.contains_key(word)
}

/// True when the word (lower-case) is an English noun (whatever else it may be too).
pub(crate) fn is_noun(word: &str) -> bool {
    wordnet()
        .words
        .get(word)
        .is_some_and(|pos| pos.contains('n'))
}

/// The words that may stand for a noun (lower-case, one or more words).
pub(crate) fn noun_alternatives(noun: &str) -> &'static [&'static str] {
    wordnet().nouns.get(noun).map_or(&[], Vec::as_slice)
}

/// The words that may stand for an adjective, in the senses it heads.
pub(crate) fn adjective_alternatives(adjective: &str) -> &'static [&'static str] {
    wordnet()
        .adjectives
        .get(adjective)
        .map_or(&[], Vec::as_slice)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_and_their_alternatives() {
        assert!(is_word("pick") && is_word("men") && is_word("square"));
        assert!(!is_word("sqaure") && !is_word("ontop"));
        assert!(is_noun("door") && is_noun("box") && !is_noun("quickly"));
        assert!(noun_alternatives("cube").contains(&"block"));
        assert!(noun_alternatives("ball").contains(&"sphere"));
        assert!(noun_alternatives("sofa").contains(&"couch"));
        assert!(adjective_alternatives("large").contains(&"big"));
        assert!(adjective_alternatives("grey").contains(&"gray"));
        assert!(noun_alternatives("qwzx").is_empty());
    }
}
