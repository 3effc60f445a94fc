//! The speaker's vocabulary, read from their beliefs in one language with the grammar the
//! realiser speaks ([`crate::grammar`]): the nouns of classes (the realiser's nouns, their
//! plurals, other classes' labels), the names of individuals, the adjectives of values (the
//! labels of what adjective properties hold, their synonyms, ranks such as "leftmost"),
//! gradable adjectives over measures ("small" over a diameter), every phrase of every
//! property ([`PropertyWords::readings`]) and the function words.

use super::perspective::Twin;
use super::tokens::{Token, words};
use crate::grammar::english::{self, Dimension, Toward};
use crate::grammar::lexical;
use crate::grammar::phrases::{LiteralPhrase, LiteralWords, PropertyWords};
use crate::kb::snapshot::Snapshot;
use crate::reg::RegIndex;
use crate::vocab::TermId;
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::Arc;

/// What a sequence of words can mean.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Meaning {
    /// A determiner: definite or not.
    Det(bool),
    /// "other" (definite) or "another".
    Other(bool),
    /// "one": a head noun of any class.
    One,
    /// "first", "second", "last" (-1).
    Ordinal(i32),
    /// A class noun: the classes it may name.
    Noun(Vec<TermId>),
    /// A name: the individuals it may name.
    Name(Vec<TermId>),
    /// An adjective: the (property, value) pairs it may say.
    Adjective(Vec<(TermId, TermId)>),
    /// A quality's region said as an adjective ("red" for `?x hasColor ?q . ?q hasRegion
    /// red`): the (quality property, region property, region) triples it may say.
    Region(Vec<(TermId, TermId, TermId)>),
    /// A gradable adjective over measures: largest or smallest value of these properties.
    Gradable { max: bool, properties: Vec<TermId> },
    /// A spatial superlative or side word, read on the geometry ("leftmost", "closest to
    /// you", "on your left").
    Spatial(Spatial),
    /// A phrase before an entity: the properties it may say.
    Phrase(Vec<TermId>),
    /// A phrase before a literal value: the properties, each with the words after the value.
    LiteralPhrase(Vec<(TermId, Vec<String>)>),
    /// "that", "which".
    Relative,
    /// "is", "are", "'s".
    Copula,
    /// "located", "placed": nothing to read.
    Filler,
    /// "and".
    And,
    /// "not", "n't".
    Not,
    /// ",".
    Comma,
}

/// What a spatial word says: the candidates furthest along a direction (`most`), or those
/// on that side of the others; in the frame of `from` (for a direction) or from its place
/// (for nearness), else the viewpoint the beliefs hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Spatial {
    pub toward: Toward,
    pub most: bool,
    pub from: Option<TermId>,
    /// For a superlative: its rank ("the second closest": 2).
    pub rank: u8,
    /// The words name nobody ("the left one", not "your left"): `from` is the perspective a
    /// reading takes (see [`Lexicon::in_viewpoint`]).
    pub unnamed: bool,
    /// Said only with a rank ("second *from the left*", "the first block *from you*"):
    /// alone, "from you" is no superlative.
    pub ranked_only: bool,
}

/// One entry: its words and what they mean.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub words: Vec<String>,
    pub meaning: Meaning,
}

/// A literal value a property holds in the speaker's beliefs.
#[derive(Debug, Clone)]
pub(crate) struct LiteralValue {
    pub term: TermId,
    pub lexical: Arc<str>,
    pub number: Option<f64>,
}

/// The vocabulary of one snapshot in one language.
#[derive(Debug, Default)]
pub(crate) struct Lexicon {
    entries: FxHashMap<String, Vec<Entry>>,
    /// The literal values of each property that has some (lifted facts included).
    literals: FxHashMap<TermId, Vec<LiteralValue>>,
    /// Individuals that adjective properties hold (colours, sizes): said as adjectives,
    /// never the thing an utterance is about.
    values: FxHashSet<TermId>,
    /// Every word of every entry.
    known: FxHashSet<String>,
    /// The speaker and the hearer, when they are individuals.
    persons: Vec<TermId>,
    /// The individual "you" names, when the request gives one.
    hearer: Option<TermId>,
    /// Blank nodes and what only geometry's plumbing links to (poses, shapes): nothing a
    /// person means.
    plumbing: Vec<TermId>,
    /// Whose perspective words that name nobody are read in: the hearer, when placed; else
    /// the viewpoint the beliefs hold.
    perspective: Option<TermId>,
    /// How the viewpoint sees them otherwise, for the readings' twins.
    twin: Twin,
}

impl Lexicon {
    /// The meanings of the words starting at `at`: (number of words, meaning).
    pub(super) fn matches<'a>(&'a self, tokens: &[Token], at: usize) -> Vec<(usize, &'a Meaning)> {
        let Some(entries) = tokens.get(at).and_then(|t| self.entries.get(&t.norm)) else {
            return Vec::new();
        };
        let mut out: Vec<(usize, &Meaning)> = entries
            .iter()
            .filter(|e| {
                e.words.len() <= tokens.len() - at
                    && e.words.iter().zip(&tokens[at..]).all(|(w, t)| *w == t.norm)
            })
            .map(|e| (e.words.len(), &e.meaning))
            .collect();
        // of the spatial words starting here, only the longest: "farthest to your left" is
        // one superlative, not "farthest" and then "to your left"
        let longest = out
            .iter()
            .filter(|(_, m)| matches!(m, Meaning::Spatial(_)))
            .map(|(n, _)| *n)
            .max();
        if let Some(longest) = longest {
            out.retain(|(n, m)| *n == longest || !matches!(m, Meaning::Spatial(_)));
        }
        out
    }

    /// True when adjective properties hold this individual (a colour, a size) and it has no
    /// facts of its own, or it is what several things have and nothing more (a direction
    /// they face).
    pub(super) fn is_value(&self, id: TermId) -> bool {
        self.values.contains(&id)
    }

    /// What an utterance is never about: the values (see [`Lexicon::is_value`]), the
    /// persons of the conversation (the speaker and the hearer), blank nodes and geometry's
    /// plumbing (poses, shapes).
    pub(super) fn never_referents(&self) -> impl Iterator<Item = TermId> + '_ {
        self.values
            .iter()
            .chain(&self.persons)
            .chain(&self.plumbing)
            .copied()
    }

    /// True when the word is a one-word adjective of the vocabulary (a value's, a region's
    /// or a gradable one).
    pub(super) fn is_adjective(&self, word: &str) -> bool {
        self.alone(word, |m| {
            matches!(
                m,
                Meaning::Adjective(_)
                    | Meaning::Region(_)
                    | Meaning::Gradable { .. }
                    | Meaning::Spatial(_)
            )
        })
    }

    /// True when the word alone says something of a thing: a noun, a name, an adjective, a
    /// spatial word or "one" of the vocabulary (not a determiner, a phrase's first word or a
    /// filler), or a noun the vocabulary knows only inside longer words ("row" of "the top
    /// row": "the chair in the middle *row*" says where it is).
    pub(super) fn is_content(&self, word: &str) -> bool {
        if !self.alone(word, |_| true) && self.known.contains(word) && lexical::is_noun(word) {
            return true;
        }
        self.alone(word, |m| {
            matches!(
                m,
                Meaning::Noun(_)
                    | Meaning::Name(_)
                    | Meaning::Adjective(_)
                    | Meaning::Region(_)
                    | Meaning::Gradable { .. }
                    | Meaning::Spatial(_)
                    | Meaning::One
            )
        })
    }

    /// True when the word alone is a noun of the vocabulary (a class's word).
    pub(super) fn is_noun(&self, word: &str) -> bool {
        self.alone(word, |m| matches!(m, Meaning::Noun(_)))
    }

    /// True when an entry of the word alone has a meaning `is` accepts.
    fn alone(&self, word: &str, is: impl Fn(&Meaning) -> bool) -> bool {
        self.entries
            .get(word)
            .is_some_and(|es| es.iter().any(|e| e.words.len() == 1 && is(&e.meaning)))
    }

    /// True when the request named the individual "you" names.
    pub(super) fn has_hearer(&self) -> bool {
        self.hearer.is_some()
    }

    /// Every word of the vocabulary's entries.
    pub(super) fn words(&self) -> impl Iterator<Item = &str> {
        self.known.iter().map(String::as_str)
    }

    /// True when some entry starts with this word.
    pub(super) fn knows(&self, word: &str) -> bool {
        self.known.contains(word) || english::parse_number(word).is_some()
    }

    /// The literal values of a property equal to a number or a word.
    pub(super) fn literal_values(&self, p: TermId, text: &str, number: Option<f64>) -> Vec<TermId> {
        self.literals
            .get(&p)
            .map(|vs| {
                vs.iter()
                    .filter(|v| {
                        v.lexical.eq_ignore_ascii_case(text)
                            || number.is_some_and(|n| v.number == Some(n))
                    })
                    .map(|v| v.term)
                    .collect()
            })
            .unwrap_or_default()
    }

    /// The numeric values an individual holds for some of these properties.
    pub(super) fn numbers(kb: &Snapshot, e: TermId, properties: &[TermId]) -> Vec<f64> {
        let ent = kb.entity(e);
        properties
            .iter()
            .flat_map(|p| ent.out_with(*p))
            .filter(|edge| kb.is_literal(edge.o))
            .filter_map(|edge| kb.name(edge.o).parse::<f64>().ok())
            .collect()
    }

    fn add(&mut self, text: &str, meaning: Meaning) {
        let ws = words(text);
        if ws.is_empty() {
            return;
        }
        self.add_words(ws, meaning);
    }

    fn add_words(&mut self, ws: Vec<String>, meaning: Meaning) {
        self.known.extend(ws.iter().cloned());
        let list = self.entries.entry(ws[0].clone()).or_default();
        // one entry per (words, kind): merge the alternatives of the same kind
        for e in list.iter_mut() {
            if e.words == ws && merge(&mut e.meaning, &meaning) {
                return;
            }
        }
        list.push(Entry { words: ws, meaning });
    }

    fn has_adjective(&self, word: &str) -> bool {
        self.entries.get(word).is_some_and(|es| {
            es.iter().any(|e| {
                e.words.len() == 1
                    && matches!(e.meaning, Meaning::Adjective(_) | Meaning::Region(_))
            })
        })
    }

    /// Builds the vocabulary of a snapshot from its REG index (the realiser's nouns and
    /// names, in the index's language); `hearer` is the individual "you" names.
    pub(super) fn build(kb: &Snapshot, index: &RegIndex, hearer: Option<TermId>) -> Lexicon {
        let lang: &str = &index.language;
        let mut lex = Lexicon::default();
        lex.function_words();
        lex.nouns(kb, index, lang);
        lex.names(kb, lang);
        lex.persons(kb, hearer);
        lex.spatial(kb, hearer);
        let mut properties: Vec<TermId> = kb.schema().properties().map(|(p, _)| p).collect();
        properties.sort_unstable();
        let said: FxHashMap<TermId, Arc<PropertyWords>> = properties
            .iter()
            .map(|p| (*p, index.words(kb, *p)))
            .collect();
        lex.values(kb, lang, &properties, &said);
        for p in &properties {
            for r in &said[p].readings {
                lex.add(r, Meaning::Phrase(vec![*p]));
            }
            if lex.literals.contains_key(p) {
                for (before, after) in said[p].literal_readings() {
                    lex.add(&before, Meaning::LiteralPhrase(vec![(*p, words(&after))]));
                }
            }
        }
        lex.keep_most_general_phrases(kb, &said);
        lex.turn_phrases();
        lex
    }

    fn function_words(&mut self) {
        for d in ["the", "this", "that", "these", "those"] {
            self.add(d, Meaning::Det(true));
        }
        for d in ["a", "an", "any", "some"] {
            self.add(d, Meaning::Det(false));
        }
        self.add("other", Meaning::Other(true));
        self.add("another", Meaning::Other(false));
        for w in english::ONE {
            self.add(w, Meaning::One);
        }
        for w in [
            "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth",
            "tenth", "last", "1st", "2nd", "3rd", "4th", "5th",
        ] {
            if let Some(n) = english::ordinal(w) {
                self.add(w, Meaning::Ordinal(n));
            }
        }
        for w in english::RELATIVES {
            self.add(w, Meaning::Relative);
        }
        for w in english::COPULAS {
            self.add_words(vec![(*w).to_string()], Meaning::Copula);
        }
        for w in english::FILLERS {
            self.add(w, Meaning::Filler);
        }
        for w in english::CONJUNCTIONS {
            self.add(w, Meaning::And);
        }
        self.add_words(vec![",".into()], Meaning::Comma);
        for w in english::NEGATIONS {
            self.add_words(vec![(*w).to_string()], Meaning::Not);
        }
    }

    /// Class nouns: the realiser's (usable classes, in the noun's case) and their plurals,
    /// then every other class label, then the names of unlabelled classes, split.
    fn nouns(&mut self, kb: &Snapshot, index: &RegIndex, lang: &str) {
        let mut spoken: Vec<(String, TermId)> = Vec::new();
        let mut classes: Vec<TermId> = kb.schema().classes().map(|(c, _)| c).collect();
        classes.sort_unstable();
        for c in &classes {
            let name = kb.name(*c);
            let mut said: Vec<String> = kb
                .labels(*c)
                .iter()
                .filter(|l| &*l.lang == lang)
                .map(|l| english::noun_form(&l.text, &name))
                .collect();
            if let Some(l) = index.usable_classes.get(c) {
                said.insert(0, english::noun_form(l, &name));
            }
            for noun in said {
                self.add(&noun, Meaning::Noun(vec![*c]));
                self.add(&english::plural(&noun), Meaning::Noun(vec![*c]));
                spoken.push((noun, *c));
            }
        }
        self.noun_alternatives(&spoken);
        for c in &classes {
            if kb.labels(*c).iter().any(|l| &*l.lang == lang) {
                continue;
            }
            let noun = crate::grammar::phrases::split_camel(&kb.name(*c)).join(" ");
            let ws = words(&noun);
            let taken = self
                .entries
                .get(ws.first().map_or("", String::as_str))
                .is_some_and(|es| es.iter().any(|e| e.words == ws));
            if !taken && !ws.is_empty() {
                self.add_words(ws, Meaning::Noun(vec![*c]));
            }
        }
    }

    /// The words that may stand for the class nouns (the lexical resource's synonyms, the
    /// outlines of solids: "block" and "square" for "cube"), where they are no word of the
    /// vocabulary already: the ontology's own labels come first. A word two classes' nouns
    /// share names either.
    fn noun_alternatives(&mut self, spoken: &[(String, TermId)]) {
        let taken = |lex: &Lexicon, w: &str| {
            let ws = words(w);
            lex.entries
                .get(ws.first().map_or("", String::as_str))
                .is_some_and(|es| es.iter().any(|e| e.words == ws))
        };
        let mut found: Vec<(&str, TermId)> = Vec::new();
        for (noun, c) in spoken {
            let alternatives = lexical::noun_alternatives(noun)
                .iter()
                .chain(english::outline_words(noun));
            for a in alternatives {
                if !taken(self, a) && !found.contains(&(*a, *c)) {
                    found.push((*a, *c));
                }
            }
        }
        for (a, c) in found {
            self.add(a, Meaning::Noun(vec![c]));
            self.add(&english::plural(a), Meaning::Noun(vec![c]));
        }
    }

    /// Names: every label of an individual, with and without its determiner ("the red
    /// area", "red area").
    fn names(&mut self, kb: &Snapshot, lang: &str) {
        let dictionary = kb.profile().rules().dictionary;
        for id in kb.individuals() {
            // equal individuals are one referent
            let referent = kb.representative(id);
            let mut texts: Vec<String> = kb
                .labels(id)
                .iter()
                .filter(|l| &*l.lang == lang)
                .map(|l| l.text.to_string())
                .collect();
            if dictionary {
                texts = crate::reason::dictionary::words(kb, id, lang);
            }
            for text in texts {
                let ws = words(&text);
                if ws.is_empty() {
                    continue;
                }
                if ws.len() > 1 && english::determiner(&ws[0]).is_some() {
                    self.add_words(ws[1..].to_vec(), Meaning::Name(vec![referent]));
                }
                self.add_words(ws, Meaning::Name(vec![referent]));
            }
        }
    }

    /// The persons of a conversation as names: "you" the hearer, "me" the speaker (the
    /// individual named like the agent whose beliefs these are), when they are individuals.
    fn persons(&mut self, kb: &Snapshot, hearer: Option<TermId>) {
        self.hearer = hearer;
        if let Some(h) = hearer {
            self.persons.push(h);
            for w in english::SECOND_PERSON {
                self.add(w, Meaning::Name(vec![h]));
            }
        }
        if let Some(me) = kb.find(kb.agent()).filter(|id| kb.is_individual(*id)) {
            self.persons.push(me);
            for w in english::FIRST_PERSON {
                self.add(w, Meaning::Name(vec![me]));
            }
        }
    }

    /// Spatial superlatives and side words, when the beliefs hold geometry: "from you" only
    /// with a hearer, "from me" only when the speaker is an individual. Words that name
    /// nobody ("the left one", "the closest") are read from the hearer's place when the
    /// hearer has one, and each reading that has them has a twin in the beliefs' viewpoint
    /// (the speaker's own) when that sees them otherwise ([`Lexicon::in_viewpoint`]): people
    /// instructing a partner across a table take either perspective (Schober 1993; Scalise
    /// et al. 2018), and when the two pick different things the interpreter asks.
    fn spatial(&mut self, kb: &Snapshot, hearer: Option<TermId>) {
        if kb.space().is_empty() {
            return;
        }
        let me = kb.find(kb.agent()).filter(|id| kb.is_individual(*id));
        self.perspective = hearer.filter(|h| kb.space().placement(*h).is_some());
        self.twin = Twin::of(kb, self.perspective);
        let lists = [
            (english::SPATIAL_SUPERLATIVES, true),
            (english::SPATIAL_SIDES, false),
        ];
        for (list, most) in lists {
            for (text, toward, said) in list {
                let from = match said {
                    english::From::Viewpoint => self.perspective,
                    english::From::Hearer => match hearer {
                        Some(h) => Some(h),
                        None => continue,
                    },
                    english::From::Speaker => match me {
                        Some(m) => Some(m),
                        None => continue,
                    },
                };
                let spatial = Spatial {
                    toward: *toward,
                    most,
                    from,
                    rank: 1,
                    unnamed: *said == english::From::Viewpoint,
                    ranked_only: text.starts_with("from "),
                };
                self.add(text, Meaning::Spatial(spatial));
                if !most {
                    // "furthest on your left": the superlative of a side
                    for far in ["furthest", "farthest"] {
                        let most = Spatial {
                            most: true,
                            ..spatial
                        };
                        self.add(&format!("{far} {text}"), Meaning::Spatial(most));
                    }
                } else {
                    // "second from the left", "third closest to you": a rank
                    for rank in 2..=5u8 {
                        let ordinal = english::ordinal_superlative(i64::from(rank), "");
                        let ranked = Spatial {
                            rank,
                            ranked_only: false,
                            ..spatial
                        };
                        self.add(
                            &format!("{} {text}", ordinal.trim()),
                            Meaning::Spatial(ranked),
                        );
                    }
                }
            }
        }
    }

    /// Adjectives (the labels of the values adjective properties hold, and of the individuals
    /// of the same classes), ranks ("leftmost"), synonyms, gradable adjectives; and the
    /// literal values of every property.
    fn values(
        &mut self,
        kb: &Snapshot,
        lang: &str,
        properties: &[TermId],
        words: &FxHashMap<TermId, Arc<PropertyWords>>,
    ) {
        let adjective: FxHashSet<TermId> = properties
            .iter()
            .copied()
            .filter(|p| words[p].adjective)
            .collect();
        let mut held: FxHashMap<TermId, FxHashSet<TermId>> = FxHashMap::default();
        let mut value_classes: FxHashMap<TermId, FxHashSet<TermId>> = FxHashMap::default();
        let individuals: Vec<TermId> = kb.individuals().collect();
        for x in &individuals {
            for edge in &kb.entity(*x).out {
                if kb.is_literal(edge.o) {
                    let list = self.literals.entry(edge.p).or_default();
                    if !list.iter().any(|v| v.term == edge.o) {
                        let lexical = kb.name(edge.o);
                        list.push(LiteralValue {
                            term: edge.o,
                            number: lexical.parse().ok(),
                            lexical,
                        });
                    }
                } else if adjective.contains(&edge.p) {
                    held.entry(edge.o).or_default().insert(edge.p);
                    value_classes
                        .entry(edge.p)
                        .or_default()
                        .extend(kb.entity(edge.o).asserted_types.iter().copied());
                }
            }
        }
        // a value is what is said of things and has no facts of its own (a colour, not a
        // part that an unlabelled `hasPart` holds)
        self.values = held
            .keys()
            .copied()
            .filter(|v| kb.entity(*v).out.is_empty())
            .collect();
        self.values.extend(shared_values(kb, &individuals));
        // and the individuals of the values' classes that nothing holds here (a colour no
        // object of this scene has)
        self.values.extend(individuals.iter().copied().filter(|v| {
            let e = kb.entity(*v);
            e.out.is_empty()
                && e.inc.is_empty()
                && e.asserted_types
                    .iter()
                    .any(|t| value_classes.values().any(|cs| cs.contains(t)))
        }));
        self.plumbing = individuals
            .iter()
            .copied()
            .filter(|x| {
                let inc = &kb.entity(*x).inc;
                matches!(kb.terms().get(*x), crate::vocab::TermData::Blank(_))
                    || (!inc.is_empty()
                        && inc
                            .iter()
                            .all(|(p, _)| crate::space::Space::is_plumbing(kb, *p)))
            })
            .collect();
        let schema = kb.schema();
        for v in &individuals {
            let mut props: Vec<TermId> = held.get(v).into_iter().flatten().copied().collect();
            if props.is_empty() {
                let types = &kb.entity(*v).asserted_types;
                props = value_classes
                    .iter()
                    .filter(|(_, cs)| types.iter().any(|t| cs.contains(t)))
                    .map(|(p, _)| *p)
                    .collect();
            }
            props.sort_unstable();
            let roots = most_general(schema, &props);
            if roots.is_empty() {
                continue;
            }
            for l in kb.labels(*v).iter().filter(|l| &*l.lang == lang) {
                let pairs = roots.iter().map(|p| (*p, *v)).collect();
                self.add(
                    &english::common_word_form(&l.text),
                    Meaning::Adjective(pairs),
                );
            }
        }
        for p in properties {
            let LiteralWords::Rank(word) = &words[p].literal else {
                continue;
            };
            let ones: Vec<(TermId, TermId)> = self
                .literals
                .get(p)
                .into_iter()
                .flatten()
                .filter(|v| v.number == Some(1.0))
                .map(|v| (*p, v.term))
                .collect();
            if ones.is_empty()
                || !matches!(words[p].literal_phrase("1"), LiteralPhrase::Adjective(_))
            {
                continue;
            }
            self.add(word, Meaning::Adjective(ones.clone()));
            if let Some(stem) = word.strip_suffix("most") {
                self.add(&format!("{stem} most"), Meaning::Adjective(ones));
            }
        }
        // the values of derived words: "red", "big", "leftmost", "second highest" (the ranks
        // that depend on the viewer only when words are read in the beliefs' viewpoint: in
        // the hearer's, the spatial words say them)
        let perspective = self.perspective;
        let in_viewpoint = |p: &TermId| {
            use crate::space::vocab::{Derived, Word};
            perspective.is_none()
                || !matches!(
                    kb.space().ids().and_then(|ids| ids.derived(*p)),
                    Some(Derived::Word(
                        Word::Leftmost | Word::Rightmost | Word::Closest
                    ))
                )
        };
        for p in properties.iter().filter(|p| in_viewpoint(p)) {
            let mut said = Vec::new();
            for v in self.literals.get(p).into_iter().flatten() {
                said.push(match &words[p].literal {
                    LiteralWords::Adjective => (v.lexical.to_string(), v.term),
                    LiteralWords::Ordinal(word) => match v.lexical.parse::<i64>() {
                        Ok(n) => (english::ordinal_superlative(n, word), v.term),
                        Err(_) => continue,
                    },
                    _ => break,
                });
            }
            for (text, v) in said {
                self.add(&text, Meaning::Adjective(vec![(*p, v)]));
            }
        }
        let region_properties: Vec<TermId> = properties
            .iter()
            .copied()
            .filter(|p| words[p].region)
            .collect();
        self.regions(kb, lang, &individuals, &region_properties);
        self.synonyms();
        self.gradables(properties, words);
    }

    /// The names of qualities' regions as adjectives ("red" for SOMA's `door hasColor c .
    /// c hasRegion red`), for every (quality property, region property) pair the beliefs use directly.
    fn regions(
        &mut self,
        kb: &Snapshot,
        lang: &str,
        individuals: &[TermId],
        region_properties: &[TermId],
    ) {
        if region_properties.is_empty() {
            return;
        }
        let mut said: FxHashMap<TermId, Vec<(TermId, TermId, TermId)>> = FxHashMap::default();
        for x in individuals {
            for quality in &kb.entity(*x).out {
                if !quality.direct() || !kb.is_individual(quality.o) || quality.o == *x {
                    continue;
                }
                let record = kb.entity(quality.o);
                for r in region_properties {
                    for region in record.out_with(*r) {
                        if region.direct() && kb.is_individual(region.o) {
                            let list = said.entry(region.o).or_default();
                            let triple = (quality.p, region.p, region.o);
                            if !list.contains(&triple) {
                                list.push(triple);
                            }
                        }
                    }
                }
            }
        }
        for (value, mut triples) in said {
            triples.sort_unstable();
            for l in kb.labels(value).iter().filter(|l| &*l.lang == lang) {
                self.add(
                    &english::common_word_form(&l.text),
                    Meaning::Region(triples.clone()),
                );
            }
        }
    }

    /// Adjective synonyms of the vocabulary's one-word adjectives ("big" for "large").
    fn synonyms(&mut self) {
        let mut found: Vec<(String, Meaning)> = Vec::new();
        for es in self.entries.values() {
            for e in es {
                if let (Meaning::Adjective(_), [w]) = (&e.meaning, e.words.as_slice()) {
                    let alternatives = english::adjective_synonyms(w)
                        .iter()
                        .chain(lexical::adjective_alternatives(w));
                    for s in alternatives {
                        found.push(((*s).to_string(), e.meaning.clone()));
                    }
                }
            }
        }
        found.sort_by(|a, b| a.0.cmp(&b.0));
        for (s, m) in found {
            if !self.has_adjective(&s) {
                self.add_words(vec![s], m);
            }
        }
    }

    /// Gradable adjectives over the measures with numeric values ("small" over `hasDiameter`),
    /// for the words that are not adjectives of the vocabulary already.
    fn gradables(&mut self, properties: &[TermId], words: &FxHashMap<TermId, Arc<PropertyWords>>) {
        let mut by_dimension: FxHashMap<Dimension, Vec<TermId>> = FxHashMap::default();
        for p in properties {
            let LiteralWords::Measure(noun) = &words[p].literal else {
                continue;
            };
            let numeric = self
                .literals
                .get(p)
                .is_some_and(|vs| vs.iter().any(|v| v.number.is_some()));
            let last = noun.rsplit(' ').next().unwrap_or(noun);
            if let (true, Some(d)) = (numeric, Dimension::of_noun(last)) {
                by_dimension.entry(d).or_default().push(*p);
            }
        }
        for (forms, dimension, max) in english::GRADABLES {
            let Some(props) = by_dimension.get(dimension) else {
                continue;
            };
            for w in *forms {
                if !self.has_adjective(w) {
                    self.add(
                        w,
                        Meaning::Gradable {
                            max: *max,
                            properties: props.clone(),
                        },
                    );
                }
            }
        }
    }

    /// The derived relations that depend on the viewer hold in the viewpoint of the beliefs;
    /// when words are read in the hearer's perspective and the hearer faces the other way
    /// (within 45°), "left of" is the viewpoint's "right of" and "in front of" its "behind"
    /// (the twin readings in the viewpoint turn them back). A hearer at right angles has no
    /// such reading: the phrases stay as they are.
    fn turn_phrases(&mut self) {
        let turned = self.twin.relations.clone();
        if turned.is_empty() {
            return;
        }
        let swap = |p: TermId| {
            turned
                .iter()
                .find(|(_, viewpoint)| *viewpoint == p)
                .map_or(p, |(hearer, _)| *hearer)
        };
        for es in self.entries.values_mut() {
            for e in es.iter_mut() {
                if let Meaning::Phrase(ps) = &mut e.meaning {
                    ps.iter_mut().for_each(|p| *p = swap(*p));
                }
            }
        }
    }

    /// How the beliefs' viewpoint reads what words that name nobody say in the hearer's
    /// perspective.
    pub(super) fn twin(&self) -> &Twin {
        &self.twin
    }

    /// A phrase read as a property and as one of its sub-properties reads as the most general
    /// ("in": `isIn`, whose facts include `isInRoom`'s) — among the properties it is the
    /// spoken phrase of, when it is one's: "next to" is `nextTo`, not its super-property
    /// `near`, though "next to" is one of the readings of "near".
    fn keep_most_general_phrases(
        &mut self,
        kb: &Snapshot,
        said: &FxHashMap<TermId, Arc<PropertyWords>>,
    ) {
        for es in self.entries.values_mut() {
            for e in es.iter_mut() {
                if let Meaning::Phrase(ps) = &mut e.meaning {
                    let phrase = e.words.join(" ");
                    let spoken: Vec<TermId> = ps
                        .iter()
                        .copied()
                        .filter(|p| said.get(p).is_some_and(|w| *w.phrase == *phrase))
                        .collect();
                    // a property the phrase is only a reading of gives way to a related one
                    // it is the spoken phrase of ("next to": `nextTo`, not `near`); an
                    // unrelated one stays ("with": `hasPart`'s phrase, and a reading of
                    // `wears`)
                    let schema = kb.schema();
                    let related = |p: TermId, q: TermId| {
                        schema.is_sub_property(p, q) || schema.is_sub_property(q, p)
                    };
                    let among: Vec<TermId> = ps
                        .iter()
                        .copied()
                        .filter(|p| spoken.contains(p) || !spoken.iter().any(|q| related(*p, *q)))
                        .collect();
                    *ps = most_general(schema, &among);
                }
            }
        }
    }
}

/// The properties of a list that have no super-property in it.
fn most_general(schema: &crate::kb::schema::Schema, props: &[TermId]) -> Vec<TermId> {
    props
        .iter()
        .copied()
        .filter(|p| {
            !props
                .iter()
                .any(|q| q != p && schema.is_sub_property(*p, *q))
        })
        .collect()
}

/// Merges the alternatives of `b` into `a` when both are of the same kind.
fn merge(a: &mut Meaning, b: &Meaning) -> bool {
    fn union<T: PartialEq + Clone>(a: &mut Vec<T>, b: &[T]) {
        for x in b {
            if !a.contains(x) {
                a.push(x.clone());
            }
        }
    }
    match (a, b) {
        (Meaning::Noun(a), Meaning::Noun(b)) | (Meaning::Name(a), Meaning::Name(b)) => {
            union(a, b);
            true
        }
        (Meaning::Phrase(a), Meaning::Phrase(b)) => {
            union(a, b);
            true
        }
        (Meaning::Adjective(a), Meaning::Adjective(b)) => {
            union(a, b);
            true
        }
        (Meaning::Region(a), Meaning::Region(b)) => {
            union(a, b);
            true
        }
        (Meaning::LiteralPhrase(a), Meaning::LiteralPhrase(b)) => {
            union(a, b);
            true
        }
        (a, b) => a == b,
    }
}

/// Individuals that are what several others have, and nothing more: the object of one
/// property for two subjects or more, with no facts of their own (a direction things face,
/// a colour named by a labelled property). Like the values of adjective properties, they are
/// said of things, never the thing an utterance is about.
fn shared_values(kb: &Snapshot, individuals: &[TermId]) -> Vec<TermId> {
    individuals
        .iter()
        .copied()
        .filter(|v| {
            let e = kb.entity(*v);
            if !e.out.is_empty() {
                return false;
            }
            let mut holders: FxHashMap<TermId, TermId> = FxHashMap::default();
            e.inc.iter().any(|(p, s)| match holders.insert(*p, *s) {
                Some(other) => other != *s,
                None => false,
            })
        })
        .collect()
}
