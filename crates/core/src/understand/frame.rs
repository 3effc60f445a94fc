//! The part of an utterance that describes the object, as people type instructions: of
//! several sentences, the last that asks for an action on a thing ("Look at the table. Pick
//! up the red block." → "the red block"); in it, what follows the last such verb and its
//! particles ("could you please pick up the block…" → "the block…"), so that the object of the
//! verb is read, not the first noun phrase. Without such a verb, every word is read. The words
//! left out are reported as not read.

use super::tokens::Token;
use crate::grammar::english;

/// The words that describe the object, and the words left out.
pub(crate) fn described(text: &str, tokens: Vec<Token>) -> (Vec<Token>, Vec<Token>) {
    let sentences = sentences(text, &tokens);
    // a verb's form after an article, a possessive or a side is a noun ("the left hand")
    let noun_before = |i: usize| {
        i > 0
            && matches!(
                tokens[i - 1].norm.as_str(),
                "the" | "a" | "an" | "your" | "my" | "his" | "her" | "their" | "left" | "right"
            )
    };
    // "do not pick up the one behind it", "never grab…": what not to do names another object
    let negated = |i: usize| {
        (i.saturating_sub(3)..i).any(|j| {
            matches!(
                tokens[j].norm.as_str(),
                "not" | "n't" | "never" | "dont" | "nor"
            )
        })
    };
    let verb_in = |s: &(usize, usize)| {
        (s.0..s.1)
            .rev()
            .find(|i| is_action(&tokens[*i].norm) && !noun_before(*i) && !negated(*i))
    };
    let Some((sentence, verb)) = sentences
        .iter()
        .rev()
        .find_map(|s| verb_in(s).map(|v| (*s, v)))
    else {
        return (tokens, Vec::new());
    };
    let mut start = verb + 1;
    while start < sentence.1 && english::PARTICLES.contains(&tokens[start].norm.as_str()) {
        start += 1;
    }
    let pronoun = tokens
        .get(start)
        .is_some_and(|t| matches!(t.norm.as_str(), "it" | "them"));
    if start == sentence.1 || pronoun {
        // "the red one, pick it up": nothing after the verb names the object
        start = sentence.0;
    }
    let mut kept = Vec::new();
    let mut left = Vec::new();
    for (i, t) in tokens.into_iter().enumerate() {
        if (start..sentence.1).contains(&i) {
            kept.push(t);
        } else {
            left.push(t);
        }
    }
    (kept, left)
}

/// True for a verb of acting on a thing ("pick", "grab", "take"…), in any of its forms.
fn is_action(word: &str) -> bool {
    english::ACTION_VERBS.contains(&word)
        || ["s", "ed", "ing"].iter().any(|end| {
            word.strip_suffix(end)
                .is_some_and(|stem| english::ACTION_VERBS.contains(&stem))
        })
}

/// The sentences of an utterance as ranges of its words: a sentence ends where the text
/// between two words holds `.`, `!`, `?`, `;` or a line break.
fn sentences(text: &str, tokens: &[Token]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..tokens.len() {
        let end_of_previous = tokens[i - 1].offset + tokens[i - 1].text.len();
        let between = text.get(end_of_previous..tokens[i].offset).unwrap_or("");
        if between.contains(['.', '!', '?', ';', '\n']) {
            out.push((start, i));
            start = i;
        }
    }
    if start < tokens.len() {
        out.push((start, tokens.len()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::understand::tokens::tokenize;

    fn read(text: &str) -> String {
        let (kept, _) = described(text, tokenize(text));
        kept.iter()
            .map(|t| t.norm.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    }

    #[test]
    fn the_object_of_the_verb_is_read() {
        assert_eq!(read("Pick up the red block."), "the red block");
        assert_eq!(
            read("Look at the table. Could you please grab the cube on the left?"),
            "the cube on the left"
        );
        assert_eq!(
            read("the blue one next to the box"),
            "the blue one next to the box"
        );
        assert_eq!(read("Picking the green cube"), "the green cube");
        assert_eq!(
            read("the chair in the left hand corner"),
            "the chair in the left hand corner"
        );
        assert_eq!(read("the red one, pick it up"), "the red one , pick it up");
        assert_eq!(
            read("Pick up the green block. Do not pick up the blue one."),
            "the green block"
        );
    }
}
