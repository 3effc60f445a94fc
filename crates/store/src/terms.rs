//! Terms as the store names them. The store never writes an interner id: the world's
//! interner reuses the ids of terms it gives back (an overlay's or a refused write's), and
//! numbers terms differently in every process. The store has its own dense numbering by
//! text ([`Numbering`]): a record's terms are translated to store ids ([`Translate`]), the
//! definitions of ids it is the first to use written in front of it, in the same frame; on
//! reading, each id goes back to text and to a fresh interner id ([`Scope`]).
//!
//! The one pair of functions that turns a term into stored text and back is here too: when
//! terms change what they carry (a full IRI instead of a local name), this is the only place
//! the store changes.

use crate::codec::{Dec, DecodeError, Enc};
use kbreg_core::vocab::{Interner, Literal, TermData, TermId};
use rustc_hash::FxHashMap;

const IRI: u8 = b'i';
const BLANK: u8 = b'b';
const LITERAL: u8 = b'l';
const LANG_LITERAL: u8 = b'L';

/// A term as stored text: an IRI, a blank node's label, or a literal's lexical form with its
/// datatype and, for `rdf:langString`, its language.
pub(crate) fn term_to_text(term: &TermData, out: &mut Enc) {
    match term {
        TermData::Iri(iri) => {
            out.u8(IRI);
            out.str(iri);
        }
        TermData::Blank(label) => {
            out.u8(BLANK);
            out.str(label);
        }
        TermData::Literal(l) => {
            match &l.lang {
                Some(lang) => {
                    out.u8(LANG_LITERAL);
                    out.str(lang);
                }
                None => out.u8(LITERAL),
            }
            out.str(&l.value);
            out.str(&l.datatype);
        }
    }
}

/// The term that [`term_to_text`] wrote.
pub(crate) fn term_from_text(input: &mut Dec<'_>) -> Result<TermData, DecodeError> {
    let tag = input.u8("a term")?;
    let lang = match tag {
        IRI => return Ok(TermData::Iri(input.str("an IRI")?.into())),
        BLANK => return Ok(TermData::Blank(input.str("a blank node")?.into())),
        LANG_LITERAL => Some(input.str("a language tag")?.into()),
        LITERAL => None,
        other => return Err(format!("unknown term kind {other}")),
    };
    let value = input.str("a literal")?;
    let datatype = input.str("a datatype")?;
    Ok(TermData::Literal(Literal {
        value: value.into(),
        datatype: datatype.into(),
        lang,
    }))
}

/// The store's numbering of terms: each term (by its text) has a dense store id, from 0 in
/// the order the store first wrote it, whatever the interner's id for it is or becomes. One
/// numbering per log segment (it starts empty at each cut) and one per checkpoint.
#[derive(Debug, Default)]
pub(crate) struct Numbering {
    ids: FxHashMap<TermData, u64>,
}

impl Numbering {
    /// The numbering a log segment's definitions made (`texts[i]` is store id `i`), to go on
    /// appending to it.
    pub(crate) fn of(texts: impl IntoIterator<Item = TermData>) -> Numbering {
        let mut n = Numbering::default();
        for t in texts {
            let next = n.len();
            n.ids.entry(t).or_insert(next);
        }
        n
    }

    /// How many ids are given: the next term gets this one.
    pub(crate) fn len(&self) -> u64 {
        self.ids.len() as u64
    }

    /// Takes back the latest ids, those of `defs` (their definitions never reached the disk),
    /// so that the numbering is as it was before them.
    pub(crate) fn forget(&mut self, defs: &[TermData]) {
        for d in defs {
            self.ids.remove(d);
        }
    }
}

/// Translates the interner ids of one record into store ids, numbering the terms the store
/// has not written yet: their definitions go in front of the record, in the same frame.
pub(crate) struct Translate<'a> {
    numbering: &'a mut Numbering,
    interner: &'a Interner,
    first: u64,
    /// Interner ids met in this record: they stay the same terms while it is encoded (every
    /// term of a change being committed is held by the write or is permanent).
    seen: FxHashMap<TermId, u64>,
    new: Vec<TermData>,
}

impl<'a> Translate<'a> {
    /// A translation numbering new terms in `numbering`.
    pub(crate) fn new(numbering: &'a mut Numbering, interner: &'a Interner) -> Translate<'a> {
        let first = numbering.len();
        Translate {
            numbering,
            interner,
            first,
            seen: FxHashMap::default(),
            new: Vec::new(),
        }
    }

    /// The store id of a term of the world's interner.
    pub(crate) fn id(&mut self, id: TermId) -> u64 {
        if let Some(s) = self.seen.get(&id) {
            return *s;
        }
        let text = self.interner.get(id);
        let next = self.numbering.len();
        let s = *self.numbering.ids.entry(text.clone()).or_insert_with(|| {
            self.new.push(text);
            next
        });
        self.seen.insert(id, s);
        s
    }

    /// The first new id, and the terms that got new ids (in id order).
    pub(crate) fn finish(self) -> (u64, Vec<TermData>) {
        (self.first, self.new)
    }
}

/// The way back on reading: store id → the id of the same term in the interner being
/// rebuilt. One per checkpoint and one per log segment, as they were written.
pub(crate) struct Scope<'a> {
    interner: &'a Interner,
    ids: Vec<TermId>,
    /// The prefixes the records declared, in order.
    pub(crate) prefixes: Vec<(String, String)>,
    /// Each interner id once: a term defined twice in one numbering is damage.
    known: FxHashMap<TermId, u64>,
}

impl<'a> Scope<'a> {
    /// An empty numbering, reading into `interner`.
    pub(crate) fn new(interner: &'a Interner) -> Scope<'a> {
        Scope {
            interner,
            ids: Vec::new(),
            prefixes: Vec::new(),
            known: FxHashMap::default(),
        }
    }

    /// How many ids are defined.
    pub(crate) fn len(&self) -> usize {
        self.ids.len()
    }

    /// Defines store ids `first..` as `terms` (interning them).
    pub(crate) fn define(&mut self, first: u64, terms: Vec<TermData>) -> Result<(), DecodeError> {
        if first != self.ids.len() as u64 {
            return Err(format!(
                "terms numbered from #{first} on, but {} are defined",
                self.ids.len()
            ));
        }
        for t in terms {
            let id = self.interner.intern(t);
            let next = self.ids.len() as u64;
            if let Some(before) = self.known.insert(id, next) {
                return Err(format!(
                    "term #{next} ({}) is term #{before} again",
                    self.interner.display(id)
                ));
            }
            self.ids.push(id);
        }
        Ok(())
    }

    /// The interner id of a store id.
    pub(crate) fn id(&self, v: u64) -> Result<TermId, DecodeError> {
        usize::try_from(v)
            .ok()
            .and_then(|i| self.ids.get(i).copied())
            .ok_or_else(|| format!("term #{v} is not defined ({} terms are)", self.ids.len()))
    }

    /// The terms, in store id order (to go on numbering after them).
    pub(crate) fn texts(&self) -> impl Iterator<Item = TermData> + '_ {
        self.ids.iter().map(|id| self.interner.get(*id))
    }
}
