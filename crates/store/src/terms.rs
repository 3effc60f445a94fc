//! The one pair of functions that turns a term into stored text and back. Everything the
//! store writes names terms by the ids of its own term table, and that table holds terms
//! only through these two functions: when terms change what they carry (a full IRI instead
//! of a local name), this is the only place the store changes.

use crate::codec::{Dec, DecodeError, Enc};
use kbreg_core::vocab::{Literal, TermData};

const NAME: u8 = b'n';
const LITERAL: u8 = b'l';
const LANG_LITERAL: u8 = b'L';

/// A term as stored text: a local name, or a literal's lexical form with its datatype and,
/// for `rdf:langString`, its language.
pub(crate) fn term_to_text(term: &TermData, out: &mut Enc) {
    match term {
        TermData::Name(name) => {
            out.u8(NAME);
            out.str(name);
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
        NAME => return Ok(TermData::Name(input.str("a name")?.into())),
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
