//! Reading an expression: the order of its triples, the names of its variables, and its
//! English rendering ("the pen in the blue cup", "a white small circular object").

use super::bits::Bits;
use super::index::RegIndex;
use super::problem::{Problem, variable};
use super::search::Key;
use crate::kb::snapshot::Snapshot;
use crate::reg::matcher::{Pred, Slot};
use crate::vocab::{Name, TermId};
use std::sync::Arc;

/// An expression prepared for reading.
pub struct Reading<'a> {
    kb: &'a Snapshot,
    index: &'a RegIndex,
    problem: &'a Problem,
    /// Chosen triples in path order.
    keys: &'a [Key],
    /// Entity of each variable.
    vars: &'a [TermId],
    /// Bindings of each variable.
    proj: &'a [Bits],
    /// For each key, the adjective it is said as, if it is one.
    adjectives: Vec<Option<&'a str>>,
}

impl<'a> Reading<'a> {
    /// Prepares the reading of an expression.
    pub(crate) fn new(
        kb: &'a Snapshot,
        index: &'a RegIndex,
        problem: &'a Problem,
        keys: &'a [Key],
        vars: &'a [TermId],
        proj: &'a [Bits],
    ) -> Reading<'a> {
        let mut reading = Reading {
            kb,
            index,
            problem,
            keys,
            vars,
            proj,
            adjectives: Vec::new(),
        };
        reading.adjectives = keys.iter().map(|k| reading.adjective(k)).collect();
        reading
    }

    fn var_of(&self, e: TermId) -> Option<usize> {
        self.vars.iter().position(|v| *v == e)
    }

    /// The triples in reading order: the target's first (its type first), each landmark's
    /// right after the triple that introduces it; then those of other context variables.
    pub(crate) fn order(&self) -> Vec<Key> {
        let mut out = Vec::with_capacity(self.keys.len());
        let mut visited = Bits::empty(self.vars.len());
        self.visit(0, &mut visited, &mut out);
        for v in 1..self.vars.len() {
            self.visit(v, &mut visited, &mut out);
        }
        out
    }

    fn visit(&self, v: usize, visited: &mut Bits, out: &mut Vec<Key>) {
        if visited.get(v) {
            return;
        }
        visited.set(v);
        let e = self.vars[v];
        let mine = |typing: bool| {
            self.keys
                .iter()
                .filter(move |k| k.s == e && k.p.is_none() == typing)
        };
        out.extend(mine(true));
        for k in mine(false) {
            out.push(*k);
            if let Some(w) = self.var_of(k.o) {
                self.visit(w, visited, out);
            }
        }
    }

    /// Variable names: the context's as given, then `?n` for landmarks in reading order.
    pub(crate) fn var_names(&self, order: &[Key]) -> Vec<Name> {
        let given = &self.problem.var_names;
        let mut names: Vec<Option<Name>> = (0..self.vars.len())
            .map(|i| given.get(i).cloned().flatten())
            .collect();
        let mut next = given.len();
        for k in order {
            if let Some(w) = self.var_of(k.o)
                && names[w].is_none()
            {
                names[w] = Some(variable(next));
                next += 1;
            }
        }
        names
            .into_iter()
            .enumerate()
            .map(|(i, n)| n.unwrap_or_else(|| variable(i)))
            .collect()
    }

    /// The noun of a variable: the label of its class (chosen or from the context), else
    /// "one".
    fn noun(&self, v: usize) -> &'a str {
        let e = self.vars[v];
        let typed = self
            .keys
            .iter()
            .find(|k| k.s == e && k.p.is_none())
            .map(|k| k.o);
        let from_context = || {
            self.problem.context.iter().find_map(|p| match (p.s, p.p) {
                (Slot::Var(x), Pred::Type(c)) if x == v => Some(c),
                _ => None,
            })
        };
        typed
            .or_else(from_context)
            .and_then(|c| self.index.usable_classes.get(&c))
            .map_or("one", |l| l)
    }

    /// The label of a value said as an adjective ("blue" for `hasColor blue`).
    fn adjective(&self, k: &Key) -> Option<&'a str> {
        let p = k.p?;
        if self.var_of(k.o).is_some() || !self.index.words(self.kb, p).adjective {
            return None;
        }
        self.index.nameable.get(&k.o).map(|l| &**l)
    }

    fn write_object(&self, o: TermId, visited: &mut Bits, out: &mut String) {
        if let Some(w) = self.var_of(o) {
            return self.write_noun_phrase(w, visited, out);
        }
        match self.index.nameable.get(&o) {
            Some(l) => out.push_str(l),
            None => out.push_str(&self.kb.name(o)),
        }
    }

    /// Writes the noun phrase of a variable: determiner, adjectives in the order the search
    /// chose them (the most telling first), noun, then each relation and its object.
    fn write_noun_phrase(&self, v: usize, visited: &mut Bits, out: &mut String) {
        let unique = self.proj.get(v).is_some_and(|d| d.count() == 1);
        let noun = self.noun(v);
        if visited.get(v) {
            out.push_str(if unique { "the " } else { "a " });
            out.push_str(noun);
            return;
        }
        visited.set(v);
        let e = self.vars[v];
        let own = || {
            self.keys
                .iter()
                .zip(&self.adjectives)
                .filter(move |(k, _)| k.s == e)
        };
        let first = own().find_map(|(_, a)| *a).unwrap_or(noun);
        out.push_str(
            match (unique, first.starts_with(['a', 'e', 'i', 'o', 'u'])) {
                (true, _) => "the",
                (false, true) => "an",
                (false, false) => "a",
            },
        );
        for adjective in own().filter_map(|(_, a)| *a) {
            out.push(' ');
            out.push_str(adjective);
        }
        out.push(' ');
        out.push_str(noun);
        for (k, _) in own().filter(|(k, a)| k.p.is_some() && a.is_none()) {
            let p = k.p.expect("relation");
            out.push(' ');
            out.push_str(&self.index.words(self.kb, p).phrase);
            out.push(' ');
            self.write_object(k.o, visited, out);
        }
    }
}

/// How a property is said: its phrase, and whether its values read as adjectives.
#[derive(Debug, Clone)]
pub struct PropertyWords {
    /// Its label, else the label of its nearest labelled super-property, else its name split
    /// (`isReachableBy` → "reachable by", `hasVolume` → "with volume").
    pub phrase: Arc<str>,
    /// An unlabelled `has…` property (`hasColor`): its nameable values are said before the
    /// noun ("the blue cup").
    pub adjective: bool,
}

impl PropertyWords {
    /// The words of a property in a language.
    pub fn of(kb: &Snapshot, p: TermId, lang: &str) -> PropertyWords {
        let name = kb.name(p);
        let labels = kb
            .schema()
            .nearest_property_values(p, |q| kb.label_in(q, lang));
        let phrase = match labels.first() {
            Some(l) => (*l).into(),
            None => name_phrase(&name).into(),
        };
        PropertyWords {
            phrase,
            adjective: kb.label_in(p, lang).is_none() && name.starts_with("has"),
        }
    }
}

/// The words of a property name: `isReachableBy` → "reachable by", `hasVolume` → "with
/// volume", `containerHasIn` and `hasIn` → "containing".
fn name_phrase(name: &str) -> String {
    let words = split_camel(name);
    // a domain noun before `has` (`containerHasIn`, `roomHasIn`) adds nothing
    let words = match words.iter().position(|w| w == "has") {
        Some(i) => &words[i..],
        None => &words[..],
    };
    match words {
        [has, rest @ ..] if has == "has" && rest == ["in"] => "containing".to_string(),
        [has, rest @ ..] if has == "has" && !rest.is_empty() => format!("with {}", rest.join(" ")),
        [is, rest @ ..] if is == "is" && !rest.is_empty() => rest.join(" "),
        _ => words.join(" "),
    }
}

/// `isReachableBy` → `["is", "reachable", "by"]`.
fn split_camel(name: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut cur = String::new();
    for c in name.chars() {
        if (c.is_uppercase() || c == '_') && !cur.is_empty() {
            words.push(std::mem::take(&mut cur));
        }
        if c != '_' {
            cur.extend(c.to_lowercase());
        }
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    words
}

/// The English rendering of an expression.
pub fn render(reading: &Reading<'_>) -> String {
    let mut out = String::with_capacity(64);
    reading.write_noun_phrase(0, &mut Bits::empty(reading.vars.len()), &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::split_camel;

    #[test]
    fn property_names_read_as_phrases() {
        use super::name_phrase;
        assert_eq!(name_phrase("isReachableBy"), "reachable by");
        assert_eq!(name_phrase("hasVolume"), "with volume");
        assert_eq!(name_phrase("containerHasIn"), "containing");
        assert_eq!(name_phrase("isRightMost"), "right most");
        assert_eq!(name_phrase("behind"), "behind");
    }

    #[test]
    fn camel_case_splits() {
        assert_eq!(split_camel("isReachableBy"), vec!["is", "reachable", "by"]);
        assert_eq!(split_camel("isOnTopOf"), vec!["is", "on", "top", "of"]);
    }
}
