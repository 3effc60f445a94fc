//! The document order of oxrdfxml's triples, and their lines.
//!
//! oxrdfxml makes a statement when its property element *ends* (after the triples of a nested
//! node element), and a collection's list when the collection ends. The loader wants them in
//! the order the document says them, which is also the order the terms are first named in
//! (it numbers terms in that order, and REG breaks its last ties on those numbers): a
//! statement where its property element starts, before its object's own triples; a node
//! element's type before its property attributes; each list cell where its item starts. Each
//! triple is placed by the element whose tag the parser had just read ([`Prepared::tag`]),
//! and carries that element's line:
//!
//! | triples | placed at | line |
//! |---|---|---|
//! | a node element's type, then its property attributes (an `rdf:type` attribute last) | the node element | the node element's |
//! | a property element's reification and statement, then its object's property attributes | the property element | the property element's |
//! | a collection's statement and first cell | its first item | the collection's; the cell's: the item's |
//! | a later cell, and the link to it | its item | the item's |
//! | the last link, to `rdf:nil` | the collection's end | the last item's |

use super::dialect::{Element, Prepared, Tag};
use super::xml_grammar::{Content, Role};
use super::xml_triples::Read;
use oxrdf::vocab::rdf;

/// The element whose tag ends at `position`, if one does.
pub(crate) fn element_of(prepared: &Prepared, position: usize) -> Option<usize> {
    match prepared.tag(position)? {
        Tag::Start(e) | Tag::End(e) | Tag::Empty(e) => Some(e),
        Tag::Text(_) => None,
    }
}

/// Where a triple goes: `(at, phase, seq)` orders (`seq`: the order triples were placed in,
/// unique), then the line it carries and its index in [`Read::triples`].
struct Key {
    at: usize,
    phase: u8,
    seq: u32,
    line: u32,
    index: u32,
}

/// The triples placed so far.
#[derive(Default)]
struct Keys(Vec<Key>);

impl Keys {
    /// Places the triples `indices` at `at` and `phase`, with `line`, in that order.
    fn put(&mut self, at: usize, phase: u8, line: u32, indices: impl IntoIterator<Item = usize>) {
        for index in indices {
            let seq = u32::try_from(self.0.len()).unwrap_or(u32::MAX);
            let index = u32::try_from(index).unwrap_or(u32::MAX);
            self.0.push(Key {
                at,
                phase,
                seq,
                line,
                index,
            });
        }
    }
}

/// The indices of `read`'s triples in document order, each with its line.
pub(crate) fn place(prepared: &Prepared, read: &Read) -> Vec<(usize, u32)> {
    let mut keys = Keys(Vec::with_capacity(read.triples.len()));
    for run in &read.runs {
        let tag = prepared.tag(run.position);
        let Some(e) = element_of(prepared, run.position) else {
            let line = prepared.line_at(run.position);
            keys.put(run.position, 0, line, run.range.clone());
            continue;
        };
        let element = &prepared.elements[e];
        let (at, line) = (element.start, element.line);
        match (element.role, tag) {
            (Role::Node { typed }, _) => {
                // the parser makes the type of a typed node element after its attributes
                let last = run.range.end.checked_sub(1).filter(|&l| {
                    typed && l >= run.range.start && read.triples[l].predicate == rdf::TYPE
                });
                let rest = run.range.start..last.unwrap_or(run.range.end);
                keys.put(at, 1, line, last.into_iter().chain(rest));
            }
            (Role::Property(Content::Collection), Some(Tag::End(_) | Tag::Empty(_))) => {
                collection(prepared, element, read, run, &mut keys);
            }
            // a property element's attributes on its object come at its start, after its
            // statement (an empty element's come in the same run, statement first)
            (Role::Property(_), Some(Tag::Start(_))) => keys.put(at, 1, line, run.range.clone()),
            _ => keys.put(at, 0, line, run.range.clone()),
        }
    }
    let mut keys = keys.0;
    keys.sort_unstable_by_key(|k| (k.at, k.phase, k.seq));
    keys.into_iter()
        .map(|k| (usize::try_from(k.index).unwrap_or(usize::MAX), k.line))
        .collect()
}

/// A collection's run: its cells from the last to the first (`rdf:first`, `rdf:rest` each),
/// then its reification and statement; each cell goes to its item.
fn collection(
    prepared: &Prepared,
    list: &Element,
    read: &Read,
    run: &super::xml_triples::Run,
    keys: &mut Keys,
) {
    let range = run.range.clone();
    let cells = 2 * list.items.len();
    let shaped = range.len() > cells
        && (0..list.items.len()).all(|k| {
            let first = range.start + 2 * k;
            read.triples[first].predicate == rdf::FIRST
                && read.triples[first + 1].predicate == rdf::REST
        });
    let Some(&first) = list.items.first().filter(|_| shaped) else {
        // an empty collection: its statement, at the collection
        keys.put(list.start, 0, list.line, range);
        return;
    };
    let statement = range.start + cells..range.end;
    keys.put(prepared.elements[first].start, 0, list.line, statement);
    // cell k (first cell first) is the pair at cells - 2 (k + 1); before its rdf:first, the
    // previous cell's rdf:rest, the link to it
    let pair = |k: usize| range.start + cells - 2 * (k + 1);
    for (k, &item) in list.items.iter().enumerate() {
        let item = &prepared.elements[item];
        let link = k.checked_sub(1).map(|previous| pair(previous) + 1);
        keys.put(item.start, 0, item.line, link.into_iter().chain([pair(k)]));
    }
    // the last link, to rdf:nil, where the collection ends (with the last item's line)
    let last = list.items.len() - 1;
    let line = prepared.elements[list.items[last]].line;
    keys.put(run.position, 0, line, [pair(last) + 1]);
}
