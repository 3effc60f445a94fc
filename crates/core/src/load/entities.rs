//! XML entities, read before oxrdfxml sees the document: a document may declare internal
//! entities that refer to each other (`<!ENTITY l1 "&l0;&l0;…">`), so nine declarations in
//! 600 bytes can stand for gigabytes (the "billion laughs"). Sizes are computed *before*
//! anything is expanded: each entity's replacement text is bounded, and so is what all the
//! references of one document add to it. The references are then replaced in the document's
//! text by what they stand for, so that the parser reads a document without a DOCTYPE.

use quick_xml::escape::{EscapeError, resolve_predefined_entity, unescape, unescape_with};
use std::collections::HashMap;

/// The largest replacement text of one entity. Real ontologies declare namespace IRIs
/// (`<!ENTITY owl "http://www.w3.org/2002/07/owl#">`), well under a hundred bytes.
pub(crate) const MAX_ENTITY_BYTES: usize = 64 * 1024;

/// The most that expanding every reference of one document may add to its size.
pub(crate) const MAX_EXPANSION_BYTES: usize = 16 << 20;

/// The length of `text` once its references are expanded, with `size` giving the length of a
/// declared or predefined entity's replacement text (`None`: unknown, counted as written;
/// the expansion itself then reports it). Character references count as written (they only
/// shrink). Saturates instead of overflowing.
pub(crate) fn expanded_len(text: &str, size: impl Fn(&str) -> Option<usize>) -> usize {
    let mut total = 0usize;
    let mut rest = text;
    while let Some(amp) = rest.find('&') {
        total = total.saturating_add(amp);
        let after = &rest[amp + 1..];
        match after.find(';') {
            Some(end) if !after.starts_with('#') => {
                let name = &after[..end];
                total = total.saturating_add(size(name).unwrap_or(end + 2));
                rest = &after[end + 1..];
            }
            _ => {
                total = total.saturating_add(1);
                rest = after;
            }
        }
    }
    total.saturating_add(rest.len())
}

/// The internal general entities a document declares, and what their references have added
/// to it so far.
#[derive(Debug, Default)]
pub(crate) struct Entities {
    /// Name → replacement text (already expanded), and that text escaped for XML.
    declared: HashMap<String, (String, String)>,
    /// What references have added to the document, against [`MAX_EXPANSION_BYTES`].
    added: usize,
}

/// The message for a `&` that starts no reference.
const UNTERMINATED: &str =
    "`&` that starts no reference (no `;` follows; write `&amp;` for a literal `&`)";

impl Entities {
    /// Records the internal general entities of a DOCTYPE's text; an entity whose replacement
    /// text would pass [`MAX_ENTITY_BYTES`] is an error, found before anything expands.
    pub(crate) fn declare(&mut self, doctype: &str) -> Result<(), String> {
        for (name, value) in declarations(doctype) {
            if expanded_len(value, |n| self.len(n)) > MAX_ENTITY_BYTES {
                return Err(format!(
                    "entity `{name}` expands to more than {MAX_ENTITY_BYTES} bytes (kbreg bounds \
                     entity expansion)"
                ));
            }
            // An entity may use entities declared before it; keep the text when it can't.
            let expanded = match unescape_with(value, |n| self.resolve(n)) {
                Ok(v) => v.into_owned(),
                Err(_) => value.to_owned(),
            };
            // The first declaration of an entity is binding (XML 1.0 section 4.2).
            self.declared.entry(name.to_owned()).or_insert_with(|| {
                let mut escaped = String::with_capacity(expanded.len());
                escape_into(&expanded, &mut escaped);
                (expanded, escaped)
            });
        }
        Ok(())
    }

    /// The replacement text of a predefined or declared entity.
    fn resolve(&self, name: &str) -> Option<&str> {
        resolve_predefined_entity(name)
            .or_else(|| self.declared.get(name).map(|(value, _)| value.as_str()))
    }

    /// The length of an entity's replacement text, if it is known.
    fn len(&self, name: &str) -> Option<usize> {
        self.resolve(name).map(str::len)
    }

    /// `raw` (text or an attribute value as written) with its references to declared entities
    /// replaced by their replacement text, escaped so that an XML reader reads that text back;
    /// `None` when it has none. The growth is charged to the document's budget before anything
    /// expands. A reference to no entity, a `&` that starts none and a bad character reference
    /// are errors: the byte offset in `raw` and the problem in words.
    pub(crate) fn substitute(&mut self, raw: &str) -> Result<Option<String>, (usize, String)> {
        let Some(mut at) = raw.find('&') else {
            return Ok(None);
        };
        let len = expanded_len(raw, |n| self.len(n));
        self.added = self.added.saturating_add(len.saturating_sub(raw.len()));
        if self.added > MAX_EXPANSION_BYTES {
            let message = format!(
                "entity references expand the document by more than {MAX_EXPANSION_BYTES} bytes \
                 (kbreg bounds entity expansion)"
            );
            return Err((0, message));
        }
        let mut out: Option<String> = None;
        let mut kept = 0; // `raw` is in `out` up to here
        loop {
            let after = &raw[at + 1..];
            let Some(end) = after.find(';') else {
                return Err((at, UNTERMINATED.to_owned()));
            };
            let name = &after[..end];
            let next = at + end + 2;
            if name.starts_with('#') {
                if let Err(e) = unescape(&raw[at..next]) {
                    return Err((at, describe_escape_error(&e)));
                }
            } else if resolve_predefined_entity(name).is_none() {
                let Some((_, escaped)) = self.declared.get(name) else {
                    return Err((at, format!("undefined entity `&{name};`")));
                };
                let out = out.get_or_insert_with(|| String::with_capacity(len));
                out.push_str(&raw[kept..at]);
                out.push_str(escaped);
                kept = next;
            }
            match raw[next..].find('&') {
                Some(i) => at = next + i,
                None => break,
            }
        }
        Ok(out.map(|mut out| {
            out.push_str(&raw[kept..]);
            out
        }))
    }
}

/// Appends `text` escaped for XML text and attribute values alike (markup characters, quotes,
/// and the white space attribute normalisation would change, as character references).
pub(crate) fn escape_into(text: &str, out: &mut String) {
    let mut kept = 0;
    for (i, b) in text.bytes().enumerate() {
        let escaped = match b {
            b'&' => "&amp;",
            b'<' => "&lt;",
            b'>' => "&gt;",
            b'"' => "&quot;",
            b'\'' => "&apos;",
            b'\t' => "&#9;",
            b'\n' => "&#10;",
            b'\r' => "&#13;",
            _ => continue,
        };
        out.push_str(&text[kept..i]);
        out.push_str(escaped);
        kept = i + 1;
    }
    out.push_str(&text[kept..]);
}

/// A reference error in words.
pub(crate) fn describe_escape_error(e: &EscapeError) -> String {
    match e {
        EscapeError::UnrecognizedEntity(_, name) => format!("undefined entity `&{name};`"),
        EscapeError::UnterminatedEntity(_) => UNTERMINATED.to_owned(),
        EscapeError::InvalidCharRef(cause) => format!("invalid character reference: {cause}"),
    }
}

/// The `(name, value)` pairs of the internal general entity declarations in a DOCTYPE.
/// Parameter entities and external entities are skipped.
fn declarations(doctype: &str) -> Vec<(&str, &str)> {
    let mut declarations = Vec::new();
    let mut rest = doctype;
    while let Some(index) = rest.find("<!") {
        let (_, markup) = rest.split_at(index);
        if let Some(comment) = markup.strip_prefix("<!--") {
            rest = comment
                .find("-->")
                .map_or("", |end| comment.get(end + 3..).unwrap_or(""));
        } else if let Some(declaration) = markup.strip_prefix("<!ENTITY") {
            let (entity, remaining) = declaration_after_keyword(declaration);
            declarations.extend(entity);
            rest = remaining;
        } else {
            rest = markup.get(2..).unwrap_or("");
        }
    }
    declarations
}

/// Parses the text after `<!ENTITY`: returns the declaration when it is an internal
/// general entity, and the text left to scan.
fn declaration_after_keyword(text: &str) -> (Option<(&str, &str)>, &str) {
    let text = text.trim_start();
    if text.starts_with('%') {
        return (None, text);
    }
    let name_end = text.find(char::is_whitespace).unwrap_or(text.len());
    let (name, after) = text.split_at(name_end);
    let after = after.trim_start();
    let Some(quote) = after.chars().next().filter(|c| matches!(c, '"' | '\'')) else {
        return (None, after); // External (SYSTEM / PUBLIC) or malformed.
    };
    let body = after.get(1..).unwrap_or("");
    match body.find(quote) {
        Some(end) if !name.is_empty() => {
            let (value, remaining) = body.split_at(end);
            (Some((name, value)), remaining.get(1..).unwrap_or(""))
        }
        _ => (None, body),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_computed_without_expanding() {
        let size = |n: &str| match n {
            "a" => Some(10),
            "amp" => Some(1),
            _ => None,
        };
        assert_eq!(expanded_len("x&a;y", size), 12);
        assert_eq!(expanded_len("&a;&a;&amp;", size), 21);
        assert_eq!(expanded_len("&#65;&unknown;", size), 5 + 9);
        assert_eq!(expanded_len("a & b", size), 5);
    }

    #[test]
    fn nested_declarations_are_refused_before_they_grow() {
        // l_i is ten references to l_{i-1}: l0 is 10 bytes, so l4 is 10^5, the first over 64 KiB
        let mut doctype = r#"<!ENTITY l0 "0123456789">"#.to_owned();
        for i in 1..10 {
            let value = format!("&l{};", i - 1).repeat(10);
            doctype.push_str(&format!(r#"<!ENTITY l{i} "{value}">"#));
        }
        let e = Entities::default().declare(&doctype).unwrap_err();
        assert!(e.contains("`l4`"), "{e}");
    }

    #[test]
    fn references_are_replaced_by_their_escaped_text() {
        let mut e = Entities::default();
        e.declare(r#"<!-- <!ENTITY fake "no"> --> <!ENTITY ex 'http://ex.org/?a=1&amp;b'> <!ENTITY exa "&ex;x"> <!ENTITY % p "ignored"> <!ENTITY ext SYSTEM "f">"#)
            .unwrap();
        assert_eq!(e.substitute("plain").unwrap(), None);
        assert_eq!(e.substitute("a &lt; b &#65;").unwrap(), None);
        assert_eq!(
            e.substitute("&exa;#y &amp;").unwrap().as_deref(),
            Some("http://ex.org/?a=1&amp;bx#y &amp;")
        );
        assert_eq!(
            e.substitute("&fake;").unwrap_err().1,
            "undefined entity `&fake;`"
        );
        assert!((2..=3).contains(&e.substitute("x &ext;").unwrap_err().0));
        assert!(
            e.substitute("fish & chips")
                .unwrap_err()
                .1
                .contains("&amp;")
        );
    }
}
