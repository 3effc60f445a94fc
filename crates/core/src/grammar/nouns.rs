//! The words of classes that no label names: real ontologies (SOMA, KnowRob maps) leave most
//! classes unlabelled, and a person still says "the drawer" for `Drawer` and "the handle" for
//! `DesignedHandle`. A class is said by its `rdfs:label` in the language, else its
//! `skos:prefLabel`, else the words of its local name: its head noun phrase (the name
//! without its leading adjectives: `DesignedHandle` → "handle", `KitchenUnit` → "kitchen
//! unit"), or all its words when another class is said by that head already
//! (`PrismaticJoint` and `HingedJoint` → "prismatic joint", "hinged joint").

use super::phrases::split_camel;

/// The words a class name can be said by: its head noun phrase first, then all its words
/// (when they differ). `None` for a name that is not a word (a blank node, a number).
pub(crate) fn from_name(local: &str) -> Option<Vec<String>> {
    if !local.chars().next().is_some_and(char::is_alphabetic) {
        return None;
    }
    let words = split_camel(local);
    if words.is_empty()
        || words
            .iter()
            .any(|w| w.chars().any(|c| !c.is_alphanumeric()))
    {
        return None;
    }
    let start = words
        .iter()
        .position(|w| !is_adjective(w))
        .unwrap_or(words.len() - 1);
    let head = words[start..].join(" ");
    let full = words.join(" ");
    Some(if head == full {
        vec![head]
    } else {
        vec![head, full]
    })
}

/// True when a word of a name reads as an adjective or a participle that modifies the head
/// ("designed", "physical", "electrical", "prismatic", "movable"), not a noun of a compound
/// ("kitchen", "counter", "control").
fn is_adjective(word: &str) -> bool {
    const ENDINGS: &[&str] = &[
        "ed", "al", "ic", "ive", "ous", "able", "ible", "ary", "ful", "less",
    ];
    const NOT: &[&str] = &["bed", "shed", "sled", "pedal", "metal", "bowl", "music"];
    word.len() > 3 && !NOT.contains(&word) && ENDINGS.iter().any(|e| word.ends_with(e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(name: &str) -> Vec<String> {
        from_name(name).unwrap_or_default()
    }

    #[test]
    fn the_head_noun_phrase_comes_first() {
        assert_eq!(words("Drawer"), ["drawer"]);
        assert_eq!(words("DesignedHandle"), ["handle", "designed handle"]);
        assert_eq!(words("KitchenUnit"), ["kitchen unit"]);
        assert_eq!(words("PhysicalObject"), ["object", "physical object"]);
        assert_eq!(words("PrismaticJoint"), ["joint", "prismatic joint"]);
        assert_eq!(words("CounterTop"), ["counter top"]);
        assert_eq!(words("TV"), ["tv"]);
        assert_eq!(words("BedSheet"), ["bed sheet"]);
        // every word an adjective: the last is the head
        assert_eq!(words("Designed"), ["designed"]);
    }

    #[test]
    fn names_that_are_not_words_have_none() {
        assert_eq!(from_name("_:b12"), None);
        assert_eq!(from_name("42"), None);
        assert_eq!(from_name(""), None);
    }
}
