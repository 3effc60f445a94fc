//! Words as people type them, made words of the speaker's vocabulary before parsing, when a
//! word is not one already: a comparative or superlative of an adjective it has ("smaller",
//! "biggest"), two of its words run together ("ontop", "infront"), or a misspelling of one of
//! its words ("sqaure") — one edit away (a letter added, dropped, changed, or two swapped), the
//! only such word, and the typed string no English word itself. Some forms are read as the
//! word they stand for: a superlative split in two ("left most", "upper most"), "left hand
//! side" (and "left hand" where no hand is a thing) for "left", a reflexive pronoun for its person
//! ("yourself" is "you"); and "the closest cube to you" is read as "the cube closest to you".
//! The word keeps what was typed (`text`); only what it is matched as
//! (`norm`) changes.

use super::lexicon::Lexicon;
use super::tokens::Token;
use crate::grammar::lexical;

/// The shortest word corrected as a misspelling (shorter ones have too many neighbours).
const MIN_MISSPELT: usize = 4;

/// The words with each unknown one respelt where it can be.
pub(crate) fn respell(lex: &Lexicon, tokens: Vec<Token>) -> Vec<Token> {
    let mut out = Vec::with_capacity(tokens.len());
    for t in variants(lex, tokens) {
        if lex.knows(&t.norm) || !t.norm.chars().all(|c| c.is_ascii_alphabetic()) {
            out.push(t);
        } else if let Some(base) = inflected(lex, &t.norm) {
            out.push(Token { norm: base, ..t });
        } else if let Some((a, b)) = run_together(lex, &t.norm) {
            let offset = t.offset + a.len();
            out.push(Token {
                text: t.text[..a.len()].to_string(),
                norm: a,
                offset: t.offset,
            });
            out.push(Token {
                text: t.text[t.text.len() - b.len()..].to_string(),
                norm: b,
                offset,
            });
        } else if let Some(w) = misspelt(lex, &t.norm) {
            out.push(Token { norm: w, ..t });
        } else {
            out.push(t);
        }
    }
    superlatives_before_their_noun(lex, &mut out);
    out
}

/// "the closest green cube to you" read as "the green cube closest to you": a superlative of
/// nearness before its noun, with its "to you" (or "from me") after it, moves next to them.
fn superlatives_before_their_noun(lex: &Lexicon, tokens: &mut Vec<Token>) {
    let nearness = |w: &str| matches!(w, "closest" | "nearest" | "farthest" | "furthest");
    let person = |w: &str| matches!(w, "you" | "me");
    let Some(at) = tokens.iter().position(|t| nearness(&t.norm)) else {
        return;
    };
    let words = tokens[at + 1..]
        .iter()
        .take_while(|t| lex.is_content(&t.norm) && !nearness(&t.norm))
        .count();
    let to = at + 1 + words;
    let says_whom = match tokens.get(to).map(|t| t.norm.as_str()) {
        Some("to" | "from") => tokens.get(to + 1).is_some_and(|t| person(&t.norm)),
        _ => false,
    };
    if words > 0 && says_whom {
        let superlative = tokens.remove(at);
        tokens.insert(to - 1, superlative);
    }
}

/// The words with the forms that stand for another word read as it (see the module's doc),
/// unless the vocabulary has the words as they are ("left hand" a value's label).
fn variants(lex: &Lexicon, tokens: Vec<Token>) -> Vec<Token> {
    let mut out: Vec<Token> = Vec::with_capacity(tokens.len());
    let mut i = 0;
    while i < tokens.len() {
        let mut t = tokens[i].clone();
        let next = tokens.get(i + 1).map(|n| n.norm.as_str());
        let at = i;
        let said_so = || lex.matches(&tokens, at).iter().any(|(n, _)| *n > 1);
        i += 1;
        if next == Some("most") && lex.knows(&format!("{}most", t.norm)) && !said_so() {
            t.norm = format!("{}most", t.norm);
            t.text = format!("{} {}", t.text, tokens[i].text);
            i += 1;
        } else if matches!(t.norm.as_str(), "left" | "right") && next == Some("hand") && !said_so()
        {
            // "the left hand side", or "the left hand cube" where no hand is a thing of the
            // scene: a side, not a hand
            if tokens.get(i + 1).is_some_and(|n| n.norm == "side") {
                i += 2;
            } else if !lex.is_noun("hand") {
                i += 1;
            }
        } else if let Some(person) = match t.norm.as_str() {
            "yourself" | "yourselves" => Some("you"),
            "myself" => Some("me"),
            _ => None,
        } {
            t.norm = person.to_string();
        }
        out.push(t);
    }
    out
}

/// The adjective a comparative or superlative is of ("smaller" → "small", "bigger" → "big",
/// "larger" → "large", "tinier" → "tiny"), when the vocabulary has it.
fn inflected(lex: &Lexicon, word: &str) -> Option<String> {
    let stem = word
        .strip_suffix("est")
        .or_else(|| word.strip_suffix("er"))?;
    let mut bases = vec![stem.to_string(), format!("{stem}e")];
    if let Some(s) = stem.strip_suffix('i') {
        bases.push(format!("{s}y"));
    }
    let b = stem.as_bytes();
    if b.len() >= 2 && b[b.len() - 1] == b[b.len() - 2] {
        bases.push(stem[..stem.len() - 1].to_string());
    }
    bases.into_iter().find(|s| lex.is_adjective(s))
}

/// Two words of the vocabulary run together, when exactly one split makes them.
fn run_together(lex: &Lexicon, word: &str) -> Option<(String, String)> {
    let mut splits = (2..word.len().saturating_sub(1))
        .filter(|i| word.is_char_boundary(*i))
        .map(|i| (&word[..i], &word[i..]))
        .filter(|(a, b)| lex.knows(a) && lex.knows(b));
    let (a, b) = splits.next()?;
    splits
        .next()
        .is_none()
        .then(|| (a.to_string(), b.to_string()))
}

/// The one word of the vocabulary a string that is no English word is one edit from.
fn misspelt(lex: &Lexicon, word: &str) -> Option<String> {
    if word.len() < MIN_MISSPELT || lexical::is_word(word) {
        return None;
    }
    let mut found: Option<&str> = None;
    for w in lex.words() {
        if w.len().abs_diff(word.len()) <= 1 && one_edit(word, w) {
            if found.is_some_and(|f| f != w) {
                return None;
            }
            found = Some(w);
        }
    }
    found.map(str::to_string)
}

/// True when `a` and `b` differ by one letter added, dropped or changed, or two adjacent
/// letters swapped.
fn one_edit(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    if a == b {
        return false;
    }
    let prefix = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let (ra, rb) = (&a[prefix..], &b[prefix..]);
    let swapped =
        |x: &[char], y: &[char]| x.len() >= 2 && x[0] == y[1] && x[1] == y[0] && x[2..] == y[2..];
    match (ra.len(), rb.len()) {
        (m, n) if m == n => ra[1..] == rb[1..] || swapped(ra, rb),
        (m, n) if m == n + 1 => ra[1..] == *rb,
        (m, n) if m + 1 == n => *ra == rb[1..],
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::one_edit;

    #[test]
    fn one_edit_away() {
        assert!(one_edit("sqaure", "square"), "swapped");
        assert!(one_edit("quare", "square"), "dropped");
        assert!(one_edit("cubee", "cube"), "added");
        assert!(one_edit("cuve", "cube"), "changed");
        assert!(!one_edit("cube", "cube"));
        assert!(!one_edit("cbue", "blue"));
        assert!(!one_edit("sphre", "share"));
    }
}
