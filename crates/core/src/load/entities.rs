//! Bounds on XML entity expansion (the "billion laughs"): a document may declare internal
//! entities that refer to each other (`<!ENTITY l1 "&l0;&l0;…">`), so nine declarations in
//! 600 bytes can stand for gigabytes. Sizes are computed *before* anything is expanded: each
//! entity's replacement text is bounded, and so is what all the references of one document
//! add to it.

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

/// Counts what expansions add to one document, against [`MAX_EXPANSION_BYTES`].
#[derive(Debug, Default)]
pub(crate) struct ExpansionBudget {
    added: usize,
}

impl ExpansionBudget {
    /// Charges the growth of `raw` (written) into `expanded` bytes; an error message when the
    /// document's total passes the bound.
    pub(crate) fn charge(&mut self, raw: usize, expanded: usize) -> Result<(), String> {
        self.added = self.added.saturating_add(expanded.saturating_sub(raw));
        if self.added > MAX_EXPANSION_BYTES {
            return Err(format!(
                "entity references expand the document by more than {MAX_EXPANSION_BYTES} bytes \
                 (kbreg bounds entity expansion)"
            ));
        }
        Ok(())
    }
}

/// The error when entity `name`, declared as `value`, would expand beyond
/// [`MAX_ENTITY_BYTES`].
pub(crate) fn check_declaration(
    name: &str,
    value: &str,
    size: impl Fn(&str) -> Option<usize>,
) -> Result<(), String> {
    if expanded_len(value, size) > MAX_ENTITY_BYTES {
        return Err(format!(
            "entity `{name}` expands to more than {MAX_ENTITY_BYTES} bytes (kbreg bounds entity \
             expansion)"
        ));
    }
    Ok(())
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
        let mut sizes = vec![("l0".to_string(), 10usize)];
        let mut refused = None;
        for i in 1..10 {
            let value = format!("&l{};", i - 1).repeat(10);
            let size = |n: &str| sizes.iter().find(|(k, _)| k == n).map(|(_, s)| *s);
            if let Err(e) = check_declaration(&format!("l{i}"), &value, size) {
                refused = Some((i, e));
                break;
            }
            let len = expanded_len(&value, size);
            sizes.push((format!("l{i}"), len));
        }
        let (i, e) = refused.expect("refused");
        assert_eq!(i, 4, "l4, of 10^5 bytes, is the first over 64 KiB");
        assert!(e.contains("`l4`"), "{e}");
    }
}
