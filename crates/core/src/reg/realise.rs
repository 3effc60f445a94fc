//! Reading an expression: the order of its triples, the names of its variables, and its
//! English rendering ("the pen in the blue cup", "a white small circular object", "the shelf
//! to the left of the other shelf"), in the grammar of [`crate::grammar`] that the
//! interpreter reads.

use super::bits::Bits;
use super::index::RegIndex;
use super::problem::{Problem, variable};
use super::search::Key;
use crate::grammar::english;
use crate::grammar::phrases::LiteralPhrase;
pub(crate) use crate::grammar::phrases::PropertyWords;
use crate::kb::snapshot::Snapshot;
use crate::reg::matcher::{Pred, Slot};
use crate::vocab::{Name, TermId};

/// An expression prepared for reading.
pub(crate) struct Reading<'a> {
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
    adjectives: Vec<Option<String>>,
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
        let mut next = self.problem.next_var_number;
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

    /// The class a variable is said as: the one chosen for it, else the context's, else
    /// (for a context variable, which REG does not type) the most specific usable class of
    /// the entity it is bound to.
    fn class_of(&self, v: usize) -> Option<TermId> {
        let e = self.vars[v];
        let typed = self
            .keys
            .iter()
            .find(|k| k.s == e && k.p.is_none())
            .map(|k| k.o);
        let context = || {
            self.problem.context.iter().find_map(|p| match (p.s, p.p) {
                (Slot::Var(x), Pred::Type(c)) if x == v => Some(c),
                _ => None,
            })
        };
        let bound = || {
            let e = self.problem.var_entities.get(v).copied().flatten()?;
            self.index.typing_classes(self.kb, e).first().copied()
        };
        typed.or_else(context).or_else(bound)
    }

    /// The noun of a variable: the label of its class (chosen or from the context) in the
    /// noun's case, else "one".
    fn noun(&self, v: usize) -> String {
        self.class_of(v)
            .and_then(|c| {
                let label = self.index.usable_classes.get(&c)?;
                Some(english::noun_form(label, &self.kb.name(c)))
            })
            .unwrap_or_else(|| "one".to_string())
    }

    /// The word a triple is said as before the noun, if it is one: the label of a value
    /// ("blue" for `hasColor blue`), or a rank's adjective ("leftmost" for `isLeftMost 1`).
    fn adjective(&self, k: &Key) -> Option<String> {
        let p = k.p?;
        if let Some(w) = self.var_of(k.o) {
            let value = self.quality_value(k, w)?;
            let label = self.index.nameable.get(&value)?;
            return Some(english::common_word_form(label));
        }
        let words = self.index.words(self.kb, p);
        if self.kb.is_literal(k.o) {
            return match words.literal_phrase(&self.kb.name(k.o)) {
                LiteralPhrase::Adjective(w) => Some(w),
                LiteralPhrase::Said(_) => None,
            };
        }
        if !words.adjective {
            return None;
        }
        let label = self.index.nameable.get(&k.o)?;
        Some(english::common_word_form(label))
    }

    /// The value of a quality landmark, said as an adjective of the entity that has the
    /// quality (DUL's pattern, as SOMA's colours use it: `?0 hasColor ?1 . ?1 isA Color .
    /// ?1 hasRegion red` is "the red door", not "the door with the colour in the red"): when
    /// `k` is the only triple that reaches landmark `w`, and `w`'s only relation is its region
    /// (`hasRegion` or a sub-property) with a constant value. A context variable keeps its
    /// own phrase.
    fn quality_value(&self, k: &Key, w: usize) -> Option<TermId> {
        if self.problem.var_names.get(w).is_some_and(Option::is_some) {
            return None;
        }
        let e = self.vars[w];
        let reaching = self
            .keys
            .iter()
            .filter(|x| x.o == e && x.p.is_some())
            .count();
        let mut relations = self.keys.iter().filter(|x| x.s == e && x.p.is_some());
        let (Some(region), None) = (relations.next(), relations.next()) else {
            return None;
        };
        let is_region = self.index.words(self.kb, region.p?).region;
        (reaching == 1 && is_region && self.var_of(region.o).is_none() && k.s != e)
            .then_some(region.o)
    }

    /// Writes the words of property `p` and its object `o`: a landmark's noun phrase, a name
    /// ("the office", "Bob"), or a literal in the property's words ("with a volume of 24").
    fn write_relation(
        &self,
        p: TermId,
        o: TermId,
        noun: &str,
        visited: &mut Bits,
        out: &mut String,
    ) {
        let words = self.index.words(self.kb, p);
        out.push(' ');
        if let Some(w) = self.var_of(o) {
            out.push_str(&words.phrase);
            out.push(' ');
            return self.write_noun_phrase(w, Some(noun), visited, out);
        }
        if self.kb.is_literal(o) {
            if let LiteralPhrase::Said(words) = words.literal_phrase(&self.kb.name(o)) {
                out.push_str(&words);
            }
            return;
        }
        out.push_str(&words.phrase);
        out.push(' ');
        match self.index.nameable.get(&o) {
            Some(label) => out.push_str(&name_phrase(self.kb, o, label)),
            None => out.push_str(&self.kb.name(o)),
        }
    }

    /// Writes the noun phrase of a variable: determiner, adjectives in the order the search
    /// chose them (the most telling first), noun, then each relation and its object in the
    /// same order, except that a landmark with relations of its own comes last, so that its
    /// relations end the phrase. A landmark said with the noun of the phrase it modifies and
    /// no adjective of its own is the "other" one ("the shelf to the left of the other
    /// shelf").
    fn write_noun_phrase(
        &self,
        v: usize,
        parent_noun: Option<&str>,
        visited: &mut Bits,
        out: &mut String,
    ) {
        let unique = self.proj.get(v).is_some_and(|d| d.count() == 1);
        let noun = self.noun(v);
        if visited.get(v) {
            out.push_str(if unique { "the " } else { "a " });
            out.push_str(&noun);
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
        let adjectives: Vec<&str> = own().filter_map(|(_, a)| a.as_deref()).collect();
        let other = adjectives.is_empty() && parent_noun == Some(noun.as_str());
        let first = if other {
            "other"
        } else {
            adjectives.first().copied().unwrap_or(&noun)
        };
        match (unique, other) {
            (true, _) => out.push_str("the"),
            (false, true) => out.push_str("an"),
            (false, false) => out.push_str(english::indefinite_article(first)),
        }
        if other {
            if unique {
                out.push(' ');
            }
            out.push_str("other");
        }
        for adjective in &adjectives {
            out.push(' ');
            out.push_str(adjective);
        }
        out.push(' ');
        out.push_str(&noun);
        let relations = || {
            own()
                .filter(|(_, a)| a.is_none())
                .filter_map(|(k, _)| Some((k.p?, k.o)))
        };
        let heavy =
            |(_, o): &(TermId, TermId)| self.var_of(*o).is_some_and(|w| self.has_relations(w));
        for (p, o) in relations().filter(|k| !heavy(k)) {
            self.write_relation(p, o, &noun, visited, out);
        }
        for (p, o) in relations().filter(heavy) {
            self.write_relation(p, o, &noun, visited, out);
        }
        // a context variable the expression says more of is introduced by its context
        // relation ("the TV on the shelf to the left of the drawer", `?0 isOnTopOf ?1` given)
        for pat in &self.problem.context {
            if let (Slot::Var(a), Pred::Prop(p), Slot::Var(w)) = (pat.s, pat.p, pat.o)
                && a == v
                && w != v
                && w < self.vars.len()
                && !visited.get(w)
                && self
                    .keys
                    .iter()
                    .any(|k| k.s == self.vars[w] && k.p.is_some())
            {
                self.write_relation(p, self.vars[w], &noun, visited, out);
            }
        }
    }

    /// True when a variable has relations of its own (said after its noun).
    fn has_relations(&self, v: usize) -> bool {
        let e = self.vars[v];
        self.keys
            .iter()
            .zip(&self.adjectives)
            .any(|(k, a)| k.s == e && k.p.is_some() && a.is_none())
    }
}

/// How a nameable individual is said: its label, with "the" when it needs one ("the
/// office"), not for people ("bob") nor for labels that have it ("the red area").
pub(crate) fn name_phrase(kb: &Snapshot, e: TermId, label: &str) -> String {
    english::name_phrase(label, is_person(kb, e))
}

/// True when an individual is an agent or a person (named without an article).
pub(crate) fn is_person(kb: &Snapshot, e: TermId) -> bool {
    kb.types(e).iter().any(|c| {
        english::is_person_class(&kb.name(*c))
            || kb
                .labels(*c)
                .iter()
                .any(|l| english::is_person_class(&l.text))
    })
}

/// The English rendering of an expression.
pub(crate) fn render(reading: &Reading<'_>) -> String {
    let mut out = String::with_capacity(64);
    reading.write_noun_phrase(0, None, &mut Bits::empty(reading.vars.len()), &mut out);
    out
}
