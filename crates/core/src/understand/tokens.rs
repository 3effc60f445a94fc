//! Words of an utterance: lower-cased, split at spaces, hyphens and punctuation (a comma is a
//! word of its own; `that's` is `that` `'s`), each with its place in the text.

/// One word of an utterance.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Token {
    /// As written.
    pub text: String,
    /// Lower-cased, for matching.
    pub norm: String,
    /// Byte offset in the utterance.
    pub offset: usize,
}

/// The words of a text, in one pass.
pub(super) fn tokenize(text: &str) -> Vec<Token> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    // the word so far is all digits (a `.` between digits then continues it: `2.5`)
    let mut digits = false;
    let flush = |out: &mut Vec<Token>, start: &mut Option<usize>, end: usize| {
        if let Some(s) = start.take() {
            push_word(out, &text[s..end], s);
        }
    };
    let mut chars = text.char_indices().peekable();
    while let Some((at, c)) = chars.next() {
        let next_is_digit = chars.peek().is_some_and(|(_, n)| n.is_ascii_digit());
        let in_number = start.is_some() && digits;
        let keeps = c.is_alphanumeric()
            || c == '\''
            || (c == '.' && in_number && next_is_digit)
            || (c == '-' && start.is_none() && next_is_digit);
        if keeps {
            if start.is_none() {
                start = Some(at);
                digits = true;
            }
            digits &= c.is_ascii_digit();
            continue;
        }
        flush(&mut out, &mut start, at);
        if c == ',' {
            out.push(Token {
                text: ",".into(),
                norm: ",".into(),
                offset: at,
            });
        }
    }
    flush(&mut out, &mut start, text.len());
    out
}

/// Pushes a word, splitting a trailing `'s` or `n't` (`that's` → `that` `'s`, `isn't` → `is`
/// `n't`) and dropping quotes.
fn push_word(out: &mut Vec<Token>, word: &str, offset: usize) {
    let trimmed = word.trim_matches('\'');
    if trimmed.is_empty() {
        return;
    }
    let lead = word.len() - word.trim_start_matches('\'').len();
    let offset = offset + lead;
    let lower = trimmed.to_lowercase();
    for suffix in ["'s", "n't"] {
        if let Some(stem) = lower.strip_suffix(suffix)
            && !stem.is_empty()
        {
            out.push(Token {
                text: trimmed[..stem.len()].to_string(),
                norm: stem.to_string(),
                offset,
            });
            out.push(Token {
                text: trimmed[stem.len()..].to_string(),
                norm: suffix.to_string(),
                offset: offset + stem.len(),
            });
            return;
        }
    }
    out.push(Token {
        text: trimmed.to_string(),
        norm: lower,
        offset,
    });
}

/// The lower-cased words of a label or phrase, as [`tokenize`] splits them.
pub(super) fn words(text: &str) -> Vec<String> {
    tokenize(text).into_iter().map(|t| t.norm).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_split_at_spaces_hyphens_and_punctuation() {
        assert_eq!(
            words("The Left-hand cube, that's 2.5 cm!"),
            [
                "the", "left", "hand", "cube", ",", "that", "'s", "2.5", "cm"
            ]
        );
        assert_eq!(words("-1 and 4."), ["-1", "and", "4"]);
        assert_eq!(words("it isn't"), ["it", "is", "n't"]);
        let t = tokenize("the  TV");
        assert_eq!(t[1].text, "TV");
        assert_eq!(t[1].offset, 5);
    }
}
