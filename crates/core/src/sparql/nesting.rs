//! The nesting limit of SPARQL requests, checked on the text before it reaches the parser.
//!
//! spargebra's parser and spareval's planner recurse once per level of brackets: some 250
//! levels of `(`, `{` or `[` overflow a 2 MiB thread stack and abort the whole process. A
//! linear scan of the text refuses anything deeper than [`MAX_NESTING`] levels first. It knows
//! enough of SPARQL's lexical grammar not to count brackets inside strings, IRIs and comments.

use super::SparqlError;

/// The deepest nesting of `()`, `{}` and `[]` (counted together) a request may have. Real
/// queries stay under twenty; the parser survives about four times this on a 2 MiB stack in
/// a debug build.
pub const MAX_NESTING: usize = 64;

/// Refuses `text` when its brackets nest deeper than [`MAX_NESTING`].
pub(crate) fn check(text: &str) -> Result<(), SparqlError> {
    let mut depth = 0usize;
    let mut line = 1;
    let mut column = 0;
    let mut chars = text.char_indices().peekable();
    while let Some((at, c)) = chars.next() {
        column += 1;
        match c {
            '\n' => {
                line += 1;
                column = 0;
            }
            '#' => {
                // a comment, to the end of the line
                for (_, c) in chars.by_ref() {
                    if c == '\n' {
                        line += 1;
                        column = 0;
                        break;
                    }
                }
            }
            '"' | '\'' => {
                let long = text[at..].starts_with(if c == '"' { "\"\"\"" } else { "'''" });
                if long {
                    chars.next();
                    chars.next();
                }
                skip_string(&mut chars, c, long, &mut line, &mut column);
            }
            '<' => {
                if let Some(len) = iri_len(&text[at + 1..]) {
                    // the IRI and its closing `>` (IRIs hold no newline)
                    for _ in 0..=len {
                        chars.next();
                    }
                    column += len + 1;
                }
            }
            '(' | '{' | '[' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Err(SparqlError::TooDeep {
                        limit: MAX_NESTING,
                        line,
                        column,
                    });
                }
            }
            ')' | '}' | ']' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

/// Skips a string's body after its opening quote(s), escapes included.
fn skip_string(
    chars: &mut std::iter::Peekable<std::str::CharIndices<'_>>,
    quote: char,
    long: bool,
    line: &mut usize,
    column: &mut usize,
) {
    let mut closing = 0;
    while let Some((_, c)) = chars.next() {
        *column += 1;
        match c {
            '\\' => {
                chars.next();
                *column += 1;
                closing = 0;
            }
            '\n' => {
                *line += 1;
                *column = 0;
                closing = 0;
                if !long {
                    return;
                }
            }
            c if c == quote => {
                closing += 1;
                if !long || closing == 3 {
                    return;
                }
            }
            _ => closing = 0,
        }
    }
}

/// The length in characters of an IRI reference's body when `rest` (the text after a `<`)
/// is one, as SPARQL's `IRIREF` token reads it; `None` when the `<` is an operator.
fn iri_len(rest: &str) -> Option<usize> {
    let mut len = 0;
    for c in rest.chars() {
        match c {
            '>' => return Some(len),
            '<' | '"' | '{' | '}' | '|' | '^' | '`' | '\\' => return None,
            c if u32::from(c) <= 0x20 => return None,
            _ => len += 1,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nested(open: &str, close: &str, n: usize) -> String {
        format!("ASK {{ FILTER({}1{}) }}", open.repeat(n), close.repeat(n))
    }

    #[test]
    fn the_limit_counts_every_kind_of_bracket() {
        assert!(check(&nested("(", ")", MAX_NESTING - 2)).is_ok());
        let err = check(&nested("(", ")", MAX_NESTING - 1)).unwrap_err();
        assert!(
            matches!(
                err,
                SparqlError::TooDeep {
                    limit: MAX_NESTING,
                    line: 1,
                    ..
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains("64"), "{err}");
        assert!(check(&format!("ASK {}{}", "{".repeat(70), "}".repeat(70))).is_err());
    }

    #[test]
    fn brackets_in_strings_iris_and_comments_do_not_count() {
        let deep = "(".repeat(200);
        for text in [
            format!("ASK {{ ?s ?p \"{deep}\" }}"),
            format!("ASK {{ ?s ?p '''{deep}\n{deep}''' }}"),
            format!("ASK {{ ?s ?p \"\\\"{deep}\" }}"),
            format!("ASK {{ ?s <http://example.org/{deep}> ?o }}"),
            format!("# {deep}\nASK {{ }}"),
        ] {
            assert!(check(&text).is_ok(), "{text}");
        }
        // a `<` that is an operator is not an IRI: what follows counts
        let text = format!("ASK {{ FILTER(1 < 2 && {deep}) }}");
        assert!(check(&text).is_err());
    }

    #[test]
    fn the_position_is_where_the_limit_is_crossed() {
        let text = format!("ASK {{\n  {}", "[".repeat(80));
        let Err(SparqlError::TooDeep { line, column, .. }) = check(&text) else {
            panic!()
        };
        assert_eq!((line, column), (2, 2 + MAX_NESTING));
    }
}
