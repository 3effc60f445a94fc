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
//! | a node element's type, then its property attributes | the node element | the node element's |
//! | a property element's reification and statement, then its object's property attributes | the property element | the property element's |
//! | a collection's statement and first cell | its first item | the collection's; the cell's: the item's |
//! | a later cell, and the link to it | its item | the item's |
//! | the last link, to `rdf:nil` | the collection's end | the last item's |

use super::dialect::{Content, Prepared, Role, Tag};
use super::xml_triples::Run;
use oxrdf::Triple;
use oxrdf::vocab::rdf;

/// The element whose tag ends at `position`, if one does.
pub(crate) fn element_of(prepared: &Prepared, position: usize) -> Option<usize> {
    match prepared.tag(position)? {
        Tag::Start(e) | Tag::End(e) | Tag::Empty(e) => Some(e),
        Tag::Text(_) => None,
    }
}

/// A triple with where it goes: (offset, phase) orders, then the line it carries.
struct Placed {
    at: usize,
    phase: u8,
    line: u32,
    triple: Triple,
}

/// The triples of `runs` in document order, each with its line.
pub(crate) fn place(prepared: &Prepared, runs: Vec<Run>) -> Vec<(Triple, u32)> {
    let mut placed = Vec::with_capacity(runs.iter().map(|r| r.triples.len()).sum());
    for run in runs {
        let tag = prepared.tag(run.position);
        let Some(e) = element_of(prepared, run.position) else {
            let line = prepared.line_at(run.position);
            put(&mut placed, run.position, 0, line, run.triples);
            continue;
        };
        let element = &prepared.elements[e];
        let (at, line) = (element.start, element.line);
        match (element.role, tag) {
            (Role::Node { typed }, _) => {
                let mut triples = run.triples;
                // the parser makes the type of a typed node element after its attributes
                if typed && triples.last().is_some_and(|t| t.predicate == rdf::TYPE) {
                    triples.rotate_right(1);
                }
                put(&mut placed, at, 1, line, triples);
            }
            (Role::Property(Content::Collection), Some(Tag::End(_) | Tag::Empty(_))) => {
                collection(prepared, &element.items, run, &mut placed);
            }
            // a property element's attributes on its object come at its start, after its
            // statement (an empty element's come in the same run, statement first)
            (Role::Property(_), Some(Tag::Start(_))) => put(&mut placed, at, 1, line, run.triples),
            _ => put(&mut placed, at, 0, line, run.triples),
        }
    }
    placed.sort_by_key(|p| (p.at, p.phase));
    placed.into_iter().map(|p| (p.triple, p.line)).collect()
}

fn put(placed: &mut Vec<Placed>, at: usize, phase: u8, line: u32, triples: Vec<Triple>) {
    placed.extend(triples.into_iter().map(|triple| Placed {
        at,
        phase,
        line,
        triple,
    }));
}

/// A collection's run: its cells from the last to the first (`rdf:first`, `rdf:rest` each),
/// then its reification and statement; each cell goes to its item.
fn collection(prepared: &Prepared, items: &[usize], run: Run, placed: &mut Vec<Placed>) {
    let Some(&first) = items.first() else {
        // an empty collection: its statement, where it ends
        let element = placed_element(prepared, run.position);
        put(placed, element.0, 0, element.1, run.triples);
        return;
    };
    let cells = 2 * items.len();
    let head = prepared
        .elements
        .get(element_of(prepared, run.position).unwrap_or(first))
        .map_or(0, |e| e.line);
    if run.triples.len() <= cells
        || !run.triples[..cells]
            .chunks(2)
            .all(|c| c[0].predicate == rdf::FIRST && c[1].predicate == rdf::REST)
    {
        let element = placed_element(prepared, run.position);
        put(placed, element.0, 0, element.1, run.triples);
        return;
    }
    let mut triples = run.triples;
    let statement: Vec<Triple> = triples.drain(cells..).collect();
    let item = |k: usize| &prepared.elements[items[k]];
    put(placed, item(0).start, 0, head, statement);
    let mut pairs: Vec<(Triple, Triple)> = Vec::with_capacity(items.len());
    let mut it = triples.into_iter();
    while let (Some(f), Some(r)) = (it.next(), it.next()) {
        pairs.push((f, r));
    }
    pairs.reverse(); // first cell first
    let mut link: Option<Triple> = None; // the previous cell's rdf:rest, to this one
    for (k, (first_of, rest_of)) in pairs.into_iter().enumerate() {
        let element = item(k);
        let mut here = Vec::with_capacity(2);
        here.extend(link.take());
        here.push(first_of);
        put(placed, element.start, 0, element.line, here);
        link = Some(rest_of);
    }
    // the last link, to rdf:nil, where the collection ends (with the last item's line)
    let last = item(items.len() - 1).line;
    put(placed, run.position, 0, last, link.into_iter().collect());
}

/// Where the element ending at `position` goes, and its line.
fn placed_element(prepared: &Prepared, position: usize) -> (usize, u32) {
    element_of(prepared, position)
        .map(|e| &prepared.elements[e])
        .map_or((position, prepared.line_at(position)), |e| {
            (e.start, e.line)
        })
}
