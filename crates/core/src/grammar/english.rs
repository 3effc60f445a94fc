//! The rules of the English kbreg speaks and reads, independent of any knowledge base: the
//! article of a word, the case of a noun, the article of a name, numbers, the variants of
//! spatial phrases, adjective synonyms, gradable adjectives and the function words.

/// `a` or `an` before a word, by its first sound: "an orange cube", "a unique", "an hour",
/// "an 8", "an LED", "a TV".
pub(crate) fn indefinite_article(word: &str) -> &'static str {
    if starts_with_vowel_sound(word) {
        "an"
    } else {
        "a"
    }
}

fn starts_with_vowel_sound(word: &str) -> bool {
    let first = word.split([' ', '-']).next().unwrap_or(word);
    let lower = first.to_lowercase();
    let Some(c) = lower.chars().next() else {
        return false;
    };
    if c.is_ascii_digit() {
        // "an 8", "an 11", "an 18", "an 80": the numbers whose name starts with a vowel
        let digits: String = lower.chars().take_while(char::is_ascii_digit).collect();
        return digits.starts_with('8') || digits == "11" || digits == "18";
    }
    let acronym = first.chars().count() >= 2 && first.chars().all(|c| c.is_ascii_uppercase());
    if acronym {
        // letters spelt out: "an LED", "an SUV", "a TV"
        return "AEFHILMNORSX".contains(first.chars().next().unwrap_or('T'));
    }
    const AN_EXCEPTIONS: &[&str] = &["hour", "honest", "honour", "honor", "heir"];
    const A_EXCEPTIONS: &[&str] = &[
        "uni", "use", "usu", "uti", "ure", "eu", "one", "once", "ewe", "ufo", "uk",
    ];
    if AN_EXCEPTIONS.iter().any(|p| lower.starts_with(p)) {
        return true;
    }
    if A_EXCEPTIONS.iter().any(|p| lower.starts_with(p)) {
        return false;
    }
    matches!(c, 'a' | 'e' | 'i' | 'o' | 'u')
}

/// The noun a class is said as, from its label: the label's case is kept, except that a
/// capital that only starts a sentence-case label goes ("Designed artifact" → "designed
/// artifact") and a label that is an acronym's letters in lower case takes the class name's
/// capitals back ("tv" for `TV` → "TV").
pub(crate) fn noun_form(label: &str, class_name: &str) -> String {
    let acronym = class_name.chars().count() >= 2
        && class_name
            .chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit());
    if acronym && label.eq_ignore_ascii_case(class_name) {
        return class_name.to_string();
    }
    common_word_form(label)
}

/// A common word's case: a capital that only starts a sentence-case word goes ("Task" →
/// "task", "Designed artifact" → "designed artifact"); acronyms and mixed case stay ("TV",
/// "PR2", "iPhone").
pub(crate) fn common_word_form(label: &str) -> String {
    let mut words = label.split(' ');
    let first = words.next().unwrap_or("");
    let mut chars = first.chars();
    let sentence_case = chars.next().is_some_and(char::is_uppercase)
        && chars.clone().count() > 0
        && chars.all(|c| !c.is_uppercase());
    if !sentence_case {
        return label.to_string();
    }
    let mut out: String = first.chars().flat_map(char::to_lowercase).collect();
    for w in words {
        out.push(' ');
        out.push_str(w);
    }
    out
}

/// True when `language` is English (`en`, `en-GB`…): the only language kbreg has a grammar
/// for. In another language REG still chooses among that language's labels (the classes a
/// hearer can name), but writes no sentence: English words around French labels ("the
/// livre") would be neither language.
pub(crate) fn speaks(language: &str) -> bool {
    let en = |l: &str| l.eq_ignore_ascii_case("en");
    language.is_empty() || en(language) || language.split_once('-').is_some_and(|(l, _)| en(l))
}

/// The article a definite description takes in the speaker's language: "the" (only English
/// is spoken; other languages' labels are said as they are).
pub(crate) const DEFINITE: &str = "the";

/// How a named individual is said: its label, with "the" when the label is a common noun
/// phrase ("office" → "the office", "living room" → "the living room"); without it when the
/// label has a determiner already ("the red area"), is a proper name (a capital: "Bob",
/// "PR2"), a number ("1") or names a person (`person`: an agent, whatever the case of its
/// label).
pub(crate) fn name_phrase(label: &str, person: bool) -> String {
    if person || !needs_article(label) {
        label.to_string()
    } else {
        format!("{DEFINITE} {label}")
    }
}

/// True when a name's label reads as a common noun phrase that needs "the".
pub(crate) fn needs_article(label: &str) -> bool {
    let first = label.split_whitespace().next().unwrap_or("");
    let lower = first.to_lowercase();
    if DETERMINERS.contains(&lower.as_str()) {
        return false;
    }
    match first.chars().next() {
        None => false,
        Some(c) if c.is_uppercase() || c.is_ascii_digit() => false,
        Some(c) => c.is_alphabetic(),
    }
}

/// Class names and labels whose instances are people or agents, named without an article.
pub(crate) fn is_person_class(word: &str) -> bool {
    const PERSONS: &[&str] = &[
        "agent", "human", "person", "people", "robot", "man", "woman", "child", "user",
    ];
    // the words are ASCII: no lower-cased copy needed
    PERSONS.iter().any(|p| p.eq_ignore_ascii_case(word))
}

/// Determiners that open a noun phrase.
pub(crate) const DETERMINERS: &[&str] = &["the", "a", "an", "this", "that", "these", "those"];

/// A determiner: definite (`the`, `this`, `that`) or indefinite (`a`, `an`, `any`, `some`).
pub(crate) fn determiner(word: &str) -> Option<bool> {
    match word {
        "the" | "this" | "that" | "these" | "those" => Some(true),
        "a" | "an" | "any" | "some" => Some(false),
        _ => None,
    }
}

/// The head noun that stands for any class ("the red one").
pub(crate) const ONE: &[&str] = &["one", "ones", "thing", "things"];

/// Relative pronouns that open a clause on the noun before ("the cube that is …").
pub(crate) const RELATIVES: &[&str] = &["that", "which", "who", "whose"];

/// Forms of "to be" (and its contractions, split by the tokenizer) after a relative pronoun.
pub(crate) const COPULAS: &[&str] = &["is", "are", "'s", "s", "was", "were"];

/// Words that say where a thing is without adding to it ("the cup placed on the table").
pub(crate) const FILLERS: &[&str] = &[
    "located",
    "placed",
    "situated",
    "sitting",
    "lying",
    "standing",
    "put",
    "positioned",
    "kept",
    "just",
    "right",
    "directly",
    "please",
];

/// Words that deny the modifier after them ("the cube that is not red"; `isn't` is split
/// into `is` `n't`).
pub(crate) const NEGATIONS: &[&str] = &["not", "n't"];

/// Verbs of acting on a thing, whose object is the thing an instruction is about ("pick up
/// the red block", "could you grab the cube…").
pub(crate) const ACTION_VERBS: &[&str] = &[
    "pick", "grab", "take", "get", "lift", "select", "choose", "fetch", "bring", "hand", "give",
    "touch", "move", "remove", "find", "point", "hold", "collect", "retrieve", "pass", "want",
    "need", "raise", "seize", "snatch", "grasp", "pickup",
];

/// Words right after an action verb that are not yet its object ("pick *up* the…", "hand *me*
/// the…", "point *at* the…").
pub(crate) const PARTICLES: &[&str] = &["up", "out", "off", "away", "me", "us", "please", "at"];

/// What people call a solid in a picture, after its outline or its everyday look: a cube
/// seen face on is "the red square", or "the box"; a ball "the circle". General English usage
/// for solids; the lexical resource's synonyms are added beside them.
pub(crate) fn outline_words(noun: &str) -> &'static [&'static str] {
    match noun {
        "cube" | "block" => &["square", "box"],
        "ball" | "sphere" => &["circle"],
        "cylinder" => &["tube"],
        "pyramid" | "cone" => &["triangle"],
        _ => &[],
    }
}

/// A direction in space that words point along: to the viewer's left, up, nearer…
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Toward {
    /// To the left, in a viewer's frame.
    Left,
    /// To the right.
    Right,
    /// Up.
    Top,
    /// Down.
    Bottom,
    /// Nearer the viewer, along where it looks.
    Front,
    /// Further from the viewer, along where it looks.
    Back,
    /// Nearer a reference (the viewer, unless the words name one), in any direction.
    Near,
    /// Further from a reference.
    Far,
    /// Nearest the middle of the candidates.
    Middle,
}

/// Whose place or frame a spatial word is said from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum From {
    /// Nobody named: the viewpoint the beliefs hold.
    Viewpoint,
    /// "your", "you": the hearer.
    Hearer,
    /// "my", "me": the speaker.
    Speaker,
}

/// Spatial superlatives, each the one thing furthest along its direction among the
/// candidates ("the leftmost cube", "the block closest to you"): (words, direction, from).
pub(crate) const SPATIAL_SUPERLATIVES: &[(&str, Toward, From)] = &[
    ("leftmost", Toward::Left, From::Viewpoint),
    ("furthest left", Toward::Left, From::Viewpoint),
    ("farthest left", Toward::Left, From::Viewpoint),
    ("far left", Toward::Left, From::Viewpoint),
    ("rightmost", Toward::Right, From::Viewpoint),
    ("furthest right", Toward::Right, From::Viewpoint),
    ("farthest right", Toward::Right, From::Viewpoint),
    ("far right", Toward::Right, From::Viewpoint),
    ("topmost", Toward::Top, From::Viewpoint),
    ("uppermost", Toward::Top, From::Viewpoint),
    ("highest", Toward::Top, From::Viewpoint),
    ("bottommost", Toward::Bottom, From::Viewpoint),
    ("lowest", Toward::Bottom, From::Viewpoint),
    ("frontmost", Toward::Front, From::Viewpoint),
    ("backmost", Toward::Back, From::Viewpoint),
    ("closest", Toward::Near, From::Viewpoint),
    ("nearest", Toward::Near, From::Viewpoint),
    ("farthest", Toward::Far, From::Viewpoint),
    ("furthest", Toward::Far, From::Viewpoint),
    ("closest to you", Toward::Near, From::Hearer),
    ("nearest to you", Toward::Near, From::Hearer),
    ("nearest you", Toward::Near, From::Hearer),
    ("closest to yourself", Toward::Near, From::Hearer),
    ("farthest from you", Toward::Far, From::Hearer),
    ("furthest from you", Toward::Far, From::Hearer),
    ("farthest away from you", Toward::Far, From::Hearer),
    ("furthest away from you", Toward::Far, From::Hearer),
    ("closest to me", Toward::Near, From::Speaker),
    ("nearest to me", Toward::Near, From::Speaker),
    ("nearest me", Toward::Near, From::Speaker),
    ("farthest from me", Toward::Far, From::Speaker),
    ("furthest from me", Toward::Far, From::Speaker),
    ("farthest away from me", Toward::Far, From::Speaker),
    ("furthest away from me", Toward::Far, From::Speaker),
    ("on your far left", Toward::Left, From::Hearer),
    ("on your far right", Toward::Right, From::Hearer),
    ("on my far left", Toward::Left, From::Speaker),
    ("on my far right", Toward::Right, From::Speaker),
    ("on the far left", Toward::Left, From::Viewpoint),
    ("on the far right", Toward::Right, From::Viewpoint),
    ("to the far left", Toward::Left, From::Viewpoint),
    ("to the far right", Toward::Right, From::Viewpoint),
    ("to your far left", Toward::Left, From::Hearer),
    ("to your far right", Toward::Right, From::Hearer),
    ("to your farthest left", Toward::Left, From::Hearer),
    ("to your farthest right", Toward::Right, From::Hearer),
    ("furthest to the left", Toward::Left, From::Viewpoint),
    ("farthest to the left", Toward::Left, From::Viewpoint),
    ("furthest to the right", Toward::Right, From::Viewpoint),
    ("farthest to the right", Toward::Right, From::Viewpoint),
    ("furthest to your left", Toward::Left, From::Hearer),
    ("farthest to your left", Toward::Left, From::Hearer),
    ("furthest to your right", Toward::Right, From::Hearer),
    ("farthest to your right", Toward::Right, From::Hearer),
    ("furthest to my left", Toward::Left, From::Speaker),
    ("farthest to my left", Toward::Left, From::Speaker),
    ("furthest to my right", Toward::Right, From::Speaker),
    ("farthest to my right", Toward::Right, From::Speaker),
    ("furthest back", Toward::Back, From::Viewpoint),
    ("farthest back", Toward::Back, From::Viewpoint),
    ("furthest forward", Toward::Front, From::Viewpoint),
    ("from the left", Toward::Left, From::Viewpoint),
    ("from the right", Toward::Right, From::Viewpoint),
    ("from your left", Toward::Left, From::Hearer),
    ("from your right", Toward::Right, From::Hearer),
    ("from my left", Toward::Left, From::Speaker),
    ("from my right", Toward::Right, From::Speaker),
    ("from you", Toward::Near, From::Hearer),
    ("from me", Toward::Near, From::Speaker),
    ("centermost", Toward::Middle, From::Viewpoint),
    ("centremost", Toward::Middle, From::Viewpoint),
    ("middlemost", Toward::Middle, From::Viewpoint),
    ("middle", Toward::Middle, From::Viewpoint),
    ("center", Toward::Middle, From::Viewpoint),
    ("centre", Toward::Middle, From::Viewpoint),
    ("central", Toward::Middle, From::Viewpoint),
    ("in the middle", Toward::Middle, From::Viewpoint),
    ("in the center", Toward::Middle, From::Viewpoint),
    ("in the centre", Toward::Middle, From::Viewpoint),
    ("on your left hand side", Toward::Left, From::Hearer),
    ("on your right hand side", Toward::Right, From::Hearer),
    ("to your left hand side", Toward::Left, From::Hearer),
    ("to your right hand side", Toward::Right, From::Hearer),
];

/// Spatial side words: the candidates on that side of the others ("the left one", "the
/// block on your right", "the cube in the back"): (words, direction, from).
pub(crate) const SPATIAL_SIDES: &[(&str, Toward, From)] = &[
    ("left", Toward::Left, From::Viewpoint),
    ("right", Toward::Right, From::Viewpoint),
    ("front", Toward::Front, From::Viewpoint),
    ("back", Toward::Back, From::Viewpoint),
    ("rear", Toward::Back, From::Viewpoint),
    ("upper", Toward::Top, From::Viewpoint),
    ("top", Toward::Top, From::Viewpoint),
    ("lower", Toward::Bottom, From::Viewpoint),
    ("bottom", Toward::Bottom, From::Viewpoint),
    ("at the top", Toward::Top, From::Viewpoint),
    ("on the top", Toward::Top, From::Viewpoint),
    ("at the bottom", Toward::Bottom, From::Viewpoint),
    ("on the bottom", Toward::Bottom, From::Viewpoint),
    ("near", Toward::Near, From::Viewpoint),
    ("far", Toward::Far, From::Viewpoint),
    ("on the left", Toward::Left, From::Viewpoint),
    ("on the right", Toward::Right, From::Viewpoint),
    ("to the left", Toward::Left, From::Viewpoint),
    ("to the right", Toward::Right, From::Viewpoint),
    ("on the left side", Toward::Left, From::Viewpoint),
    ("on the right side", Toward::Right, From::Viewpoint),
    ("in the front", Toward::Front, From::Viewpoint),
    ("at the front", Toward::Front, From::Viewpoint),
    ("in the back", Toward::Back, From::Viewpoint),
    ("at the back", Toward::Back, From::Viewpoint),
    ("in the rear", Toward::Back, From::Viewpoint),
    ("on your left", Toward::Left, From::Hearer),
    ("on your right", Toward::Right, From::Hearer),
    ("to your left", Toward::Left, From::Hearer),
    ("to your right", Toward::Right, From::Hearer),
    ("on your left side", Toward::Left, From::Hearer),
    ("on your right side", Toward::Right, From::Hearer),
    ("your left", Toward::Left, From::Hearer),
    ("your right", Toward::Right, From::Hearer),
    ("on my left", Toward::Left, From::Speaker),
    ("on my right", Toward::Right, From::Speaker),
    ("to my left", Toward::Left, From::Speaker),
    ("to my right", Toward::Right, From::Speaker),
    ("my left", Toward::Left, From::Speaker),
    ("my right", Toward::Right, From::Speaker),
    // a grid's rows and columns, as people name pictures on a screen
    ("top row", Toward::Top, From::Viewpoint),
    ("upper row", Toward::Top, From::Viewpoint),
    ("in the top row", Toward::Top, From::Viewpoint),
    ("on the top row", Toward::Top, From::Viewpoint),
    ("bottom row", Toward::Bottom, From::Viewpoint),
    ("lower row", Toward::Bottom, From::Viewpoint),
    ("in the bottom row", Toward::Bottom, From::Viewpoint),
    ("on the bottom row", Toward::Bottom, From::Viewpoint),
    ("left column", Toward::Left, From::Viewpoint),
    ("right column", Toward::Right, From::Viewpoint),
    ("in the left column", Toward::Left, From::Viewpoint),
    ("in the right column", Toward::Right, From::Viewpoint),
    ("near you", Toward::Near, From::Hearer),
    ("close to you", Toward::Near, From::Hearer),
    ("far from you", Toward::Far, From::Hearer),
    ("near me", Toward::Near, From::Speaker),
    ("close to me", Toward::Near, From::Speaker),
    ("far from me", Toward::Far, From::Speaker),
];

/// Words that only stress the relation after them ("*right* next to", "*directly* behind").
pub(crate) const INTENSIFIERS: &[&str] = &[
    "right",
    "directly",
    "just",
    "exactly",
    "immediately",
    "straight",
];

/// Words that name the hearer as a noun phrase ("the block closest to you").
pub(crate) const SECOND_PERSON: &[&str] = &["you", "yourself"];

/// Every word that names the hearer, as a noun phrase or a possessive ("you", "your left").
pub(crate) const SECOND_PERSON_WORDS: &[&str] = &["you", "yourself", "your", "yours", "yourselves"];

/// Words that name the speaker as a noun phrase ("the cube next to me").
pub(crate) const FIRST_PERSON: &[&str] = &["me", "myself"];

/// Words that join two modifiers of one noun phrase ("in the red area and to the left of …").
pub(crate) const CONJUNCTIONS: &[&str] = &["and"];

/// An ordinal: its position, 1-based, with `-1` for "last" ("the first", "the second one").
pub(crate) fn ordinal(word: &str) -> Option<i32> {
    const ORDINALS: &[&str] = &[
        "first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth",
        "tenth",
    ];
    if word == "last" {
        return Some(-1);
    }
    if let Some(i) = ORDINALS.iter().position(|o| *o == word) {
        return i32::try_from(i + 1).ok();
    }
    let digits = word
        .strip_suffix("st")
        .or_else(|| word.strip_suffix("nd"))
        .or_else(|| word.strip_suffix("rd"))
        .or_else(|| word.strip_suffix("th"))?;
    digits.parse().ok().filter(|n| *n > 0)
}

/// A rank said with a superlative: 1 as the superlative ("leftmost"), n with its ordinal
/// ("second leftmost", "11th leftmost").
pub(crate) fn ordinal_superlative(n: i64, superlative: &str) -> String {
    const ORDINALS: &[&str] = &[
        "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth",
    ];
    let word = usize::try_from(n - 2).ok().and_then(|i| ORDINALS.get(i));
    match (n, word) {
        (1, _) => superlative.to_string(),
        (_, Some(w)) => format!("{w} {superlative}"),
        _ => format!("{n}th {superlative}"),
    }
}

const NUMBER_WORDS: &[&str] = &[
    "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    "eleven", "twelve",
];

/// A whole number as a word, up to twelve ("four"); larger ones as digits.
pub(crate) fn number_text(n: i64) -> String {
    usize::try_from(n)
        .ok()
        .and_then(|i| NUMBER_WORDS.get(i))
        .map_or_else(|| n.to_string(), |w| (*w).to_string())
}

/// A number written as digits ("4", "2.5", "-1") or as a word ("four").
pub(crate) fn parse_number(word: &str) -> Option<f64> {
    if let Some(i) = NUMBER_WORDS.iter().position(|w| *w == word) {
        return Some(i as f64);
    }
    if !word.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+' || c == '.') {
        return None;
    }
    word.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// Groups of phrases that say the same relation. The first of a group is said when the
/// ontology's own phrase is one of the group's ill-formed variants (see [`well_formed`]); the
/// interpreter reads every member of the group as any other.
pub(crate) const PHRASE_GROUPS: &[&[&str]] = &[
    &[
        "to the left of",
        "left of",
        "on the left of",
        "at the left of",
        "at left of",
        "to the left side of",
        "on the left side of",
    ],
    &[
        "to the right of",
        "right of",
        "on the right of",
        "at the right of",
        "at right of",
        "to the right side of",
        "on the right side of",
    ],
    &["on top of", "on", "upon", "atop", "on the top of", "over"],
    &["in", "inside", "inside of", "within", "into"],
    &["under", "below", "beneath", "underneath"],
    &["behind", "in back of", "at the back of"],
    &["in front of", "at the front of"],
    &["next to", "beside", "near", "close to"],
    &["containing", "holding", "contains", "holds"],
    &["reachable by", "within reach of", "that can be reached by"],
    // having a part or a feature: "the man with a beard"
    &[
        "with",
        "having",
        "that has",
        "which has",
        "who has",
        "that have",
        "who have",
    ],
    // clothes and what is worn: "the man with glasses", "the man in a suit"
    &[
        "wearing",
        "wears",
        "who wears",
        "that wears",
        "who is wearing",
        "that is wearing",
        "with",
        "in",
        "dressed in",
    ],
];

/// Phrases an ontology may give that are not English; said as the first phrase of their
/// group instead ("at left of" → "to the left of").
const ILL_FORMED: &[&str] = &[
    "at left of",
    "at right of",
    "left of",
    "right of",
    "at the left of",
    "at the right of",
];

/// The phrase to say for a phrase an ontology gives: itself, unless it is an ill-formed
/// variant of a group ("at left of" → "to the left of").
pub(crate) fn well_formed(phrase: &str) -> String {
    let lower = phrase.to_lowercase();
    if !ILL_FORMED.contains(&lower.as_str()) {
        return phrase.to_string();
    }
    PHRASE_GROUPS
        .iter()
        .find(|g| g.contains(&lower.as_str()))
        .map_or_else(|| phrase.to_string(), |g| g[0].to_string())
}

/// Every phrase read as `phrase`: its group (the one it heads, else the first it is in), or
/// itself alone.
pub(crate) fn phrase_variants(phrase: &str) -> Vec<String> {
    let lower = phrase.to_lowercase();
    let group = PHRASE_GROUPS
        .iter()
        .find(|g| g[0] == lower)
        .or_else(|| PHRASE_GROUPS.iter().find(|g| g.contains(&lower.as_str())));
    match group {
        Some(g) => g.iter().map(|s| (*s).to_string()).collect(),
        None => vec![lower],
    }
}

/// The phrase of a well-known property name, when the ontology labels it in no language
/// kbreg can use: the defaults of English (`atLeftOf` → "to the left of").
pub(crate) fn default_phrase(property: &str) -> Option<&'static str> {
    Some(match property {
        "atLeftOf" | "isLeftOf" | "leftOf" | "isAtLeftOf" | "toTheLeftOf" => "to the left of",
        "atRightOf" | "isRightOf" | "rightOf" | "isAtRightOf" | "toTheRightOf" => "to the right of",
        "isOnTopOf" | "onTopOf" | "isOn" => "on",
        "isUnder" | "under" | "isBelow" => "under",
        "inFrontOf" | "isInFrontOf" => "in front of",
        "behind" | "isBehind" => "behind",
        "isNextTo" | "nextTo" | "isBeside" => "next to",
        "isIn" | "isInside" | "isInContainer" => "in",
        "hasIn" | "containerHasIn" | "roomHasIn" | "contains" => "containing",
        "isReachableBy" => "reachable by",
        "isPartOf"
        | "isProperPartOf"
        | "isPropertPartOf"
        | "isComponentOf"
        | "isPhysicalComponentOf" => "of",
        _ => return None,
    })
}

/// Adjectives read as another one of the vocabulary ("big" as "large").
pub(crate) fn adjective_synonyms(word: &str) -> &'static [&'static str] {
    match word {
        "big" | "huge" | "great" => &["large", "big"],
        "large" => &["big"],
        "little" | "tiny" => &["small", "little"],
        "small" => &["little"],
        "gray" => &["grey"],
        "grey" => &["gray"],
        "round" => &["circular", "round"],
        "circular" => &["round"],
        "colour" => &["color"],
        "color" => &["colour"],
        _ => &[],
    }
}

/// A dimension a gradable adjective measures, by the nouns of the properties that hold it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Dimension {
    /// "small", "big", "large".
    Size,
    /// "short", "tall", "low", "high".
    Height,
    /// "light", "heavy".
    Weight,
    /// "short", "long".
    Length,
    /// "narrow", "wide".
    Width,
}

impl Dimension {
    /// The dimension a property noun measures ("diameter" → size).
    pub(crate) fn of_noun(noun: &str) -> Option<Dimension> {
        Some(match noun {
            "size" | "diameter" | "volume" | "radius" | "dimension" => Dimension::Size,
            "height" => Dimension::Height,
            "weight" | "mass" => Dimension::Weight,
            "length" => Dimension::Length,
            "width" | "breadth" => Dimension::Width,
            _ => return None,
        })
    }
}

/// Gradable adjectives: their forms, the dimension they measure and whether they pick the
/// largest value ("big", "bigger", "biggest") or the smallest ("small"). The positive,
/// comparative and superlative forms all pick the extreme among the candidates ("the small
/// apple" is the smallest apple the speaker sees).
pub(crate) const GRADABLES: &[(&[&str], Dimension, bool)] = &[
    (
        &[
            "small", "smaller", "smallest", "little", "tiny", "tinier", "tiniest",
        ],
        Dimension::Size,
        false,
    ),
    (
        &[
            "big", "bigger", "biggest", "large", "larger", "largest", "huge", "huger", "hugest",
        ],
        Dimension::Size,
        true,
    ),
    (
        &["tall", "taller", "tallest", "high", "higher", "highest"],
        Dimension::Height,
        true,
    ),
    (&["low", "lower", "lowest"], Dimension::Height, false),
    (&["heavy", "heavier", "heaviest"], Dimension::Weight, true),
    (&["light", "lighter", "lightest"], Dimension::Weight, false),
    (&["long", "longer", "longest"], Dimension::Length, true),
    (&["short", "shorter", "shortest"], Dimension::Length, false),
    (&["wide", "wider", "widest"], Dimension::Width, true),
    (
        &["narrow", "narrower", "narrowest"],
        Dimension::Width,
        false,
    ),
];

/// The plural of a noun's last word ("cube" → "cubes", "box" → "boxes", "shelf" →
/// "shelves"), for reading.
pub(crate) fn plural(noun: &str) -> String {
    let (head, last) = match noun.rsplit_once(' ') {
        Some((h, l)) => (format!("{h} "), l),
        None => (String::new(), noun),
    };
    let p = if let Some(stem) = last.strip_suffix("lf") {
        format!("{stem}lves")
    } else if last.ends_with(['s', 'x', 'z']) || last.ends_with("ch") || last.ends_with("sh") {
        format!("{last}es")
    } else if last.ends_with('y') && !last.ends_with(['a', 'e', 'o', 'u']) {
        format!("{}ies", &last[..last.len() - 1])
    } else {
        format!("{last}s")
    };
    format!("{head}{p}")
}

/// Verbs in the third person that a property name may be ("follows", "precedes"): such a
/// phrase is said in a relative clause ("the task that follows the task").
pub(crate) fn is_verb_phrase(phrase: &str) -> bool {
    const NOT_VERBS: &[&str] = &[
        "is", "has", "was", "its", "this", "across", "towards", "besides", "plus", "minus", "as",
        "us", "upon",
    ];
    let first = phrase.split(' ').next().unwrap_or("");
    first.len() > 3
        && first.ends_with('s')
        && !first.ends_with("ss")
        && !first.ends_with("us")
        && !first.ends_with("is")
        && !first.ends_with("ous")
        && !NOT_VERBS.contains(&first)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn articles_follow_the_first_sound() {
        assert_eq!(indefinite_article("orange cube"), "an");
        assert_eq!(indefinite_article("cube"), "a");
        assert_eq!(indefinite_article("unique box"), "a");
        assert_eq!(indefinite_article("hour"), "an");
        assert_eq!(indefinite_article("8"), "an");
        assert_eq!(indefinite_article("18"), "an");
        assert_eq!(indefinite_article("1"), "a");
        assert_eq!(indefinite_article("LED"), "an");
        assert_eq!(indefinite_article("TV"), "a");
        assert_eq!(indefinite_article("other cube"), "an");
    }

    #[test]
    fn nouns_keep_their_case_but_not_a_sentence_capital() {
        assert_eq!(noun_form("tv", "TV"), "TV");
        assert_eq!(
            noun_form("Designed artifact", "DesignedArtifact"),
            "designed artifact"
        );
        assert_eq!(noun_form("cube", "Cube"), "cube");
        assert_eq!(noun_form("PR2", "Pr2"), "PR2");
        assert_eq!(noun_form("coat hanger", "CoatHanger"), "coat hanger");
    }

    #[test]
    fn names_take_the_article_they_need() {
        assert_eq!(name_phrase("office", false), "the office");
        assert_eq!(name_phrase("living room", false), "the living room");
        assert_eq!(name_phrase("the red area", false), "the red area");
        assert_eq!(name_phrase("Bob", false), "Bob");
        assert_eq!(name_phrase("bob", true), "bob");
        assert_eq!(name_phrase("1", false), "1");
    }

    #[test]
    fn ill_formed_phrases_are_said_well_and_every_variant_is_read() {
        assert_eq!(well_formed("at left of"), "to the left of");
        assert_eq!(well_formed("in front of"), "in front of");
        assert_eq!(well_formed("on"), "on");
        assert!(phrase_variants("on").contains(&"on top of".to_string()));
        assert_eq!(phrase_variants("with the digit"), ["with the digit"]);
    }

    #[test]
    fn numbers_and_ordinals_read_as_words_or_digits() {
        assert_eq!(parse_number("four"), Some(4.0));
        assert_eq!(parse_number("2.5"), Some(2.5));
        assert_eq!(parse_number("cube"), None);
        assert_eq!(number_text(5), "five");
        assert_eq!(number_text(24), "24");
        assert_eq!(ordinal("second"), Some(2));
        assert_eq!(ordinal("3rd"), Some(3));
        assert_eq!(ordinal("last"), Some(-1));
        assert_eq!(ordinal("fist"), None);
    }

    #[test]
    fn plurals_and_verbs() {
        assert_eq!(plural("cube"), "cubes");
        assert_eq!(plural("box"), "boxes");
        assert_eq!(plural("shelf"), "shelves");
        assert_eq!(plural("coat hanger"), "coat hangers");
        assert!(is_verb_phrase("follows"));
        assert!(is_verb_phrase("overlaps"));
        assert!(!is_verb_phrase("in"));
        assert!(!is_verb_phrase("across"));
        assert!(!is_verb_phrase("reachable by"));
    }
}
