//! What the log and the checkpoints hold, record by record: the term table's growth, agent
//! creations (with every asserted statement), forks, writes (as deltas of asserted
//! statements) and deletions. Terms are written as ids of the store's term table, which
//! grows in the world's interning order ([`crate::terms`] writes each term once).

use crate::codec::{Dec, DecodeError, Enc};
use crate::terms::{term_from_text, term_to_text};
use kbreg_core::kb::Stmt;
use kbreg_core::kb::asserted::Asserted;
use kbreg_core::kb::journal::{self, Delta, Entry};
use kbreg_core::kb::schema::PropertyKind;
use kbreg_core::kb::snapshot::{Label, Snapshot};
use kbreg_core::vocab::{TermData, TermId};

const TERMS: u8 = 1;
const CREATE: u8 = 2;
const FORK: u8 = 3;
const WRITE: u8 = 4;
const DELETE: u8 = 5;
const END: u8 = 6;

/// A decoded record.
#[derive(Debug)]
pub(crate) enum Record {
    /// Terms appended to the table, the first one getting id `first`.
    Terms { first: u64, terms: Vec<TermData> },
    /// An agent created with this asserted state.
    Create(Asserted),
    /// `agent` created as a copy of `source` at `version`.
    Fork {
        source: String,
        agent: String,
        version: u64,
    },
    /// A write moving `agent` to `version`.
    Write {
        agent: String,
        version: u64,
        delta: Delta,
    },
    /// An agent deleted.
    Delete { agent: String },
    /// The end of a checkpoint: how many agents and terms it holds.
    End { agents: u64, terms: u64 },
}

/// The terms `first..` of a table.
pub(crate) fn terms(first: usize, terms: &[TermData]) -> Vec<u8> {
    let mut e = Enc::default();
    e.u8(TERMS);
    e.len(first);
    e.len(terms.len());
    for t in terms {
        term_to_text(t, &mut e);
    }
    e.buf
}

/// An agent with all its asserted statements (a creation, or an agent of a checkpoint).
pub(crate) fn agent(kb: &Snapshot) -> Vec<u8> {
    let mut e = Enc::default();
    e.u8(CREATE);
    e.str(kb.agent());
    e.uint(kb.version());
    e.str(kb.language());
    for s in journal::statements(kb) {
        stmt(&mut e, &s);
    }
    e.buf
}

/// The end of a checkpoint.
pub(crate) fn end(agents: usize, terms: usize) -> Vec<u8> {
    let mut e = Enc::default();
    e.u8(END);
    e.len(agents);
    e.len(terms);
    e.buf
}

/// A journal entry.
pub(crate) fn entry(entry: &Entry<'_>) -> Vec<u8> {
    let mut e = Enc::default();
    match entry {
        Entry::Create(kb) => return agent(kb),
        Entry::Fork { source, agent } => {
            e.u8(FORK);
            e.str(source.agent());
            e.str(agent);
            e.uint(source.version());
        }
        Entry::Write {
            agent,
            version,
            delta,
        } => {
            e.u8(WRITE);
            e.str(agent);
            e.uint(*version);
            match &delta.language {
                Some(l) => {
                    e.u8(1);
                    e.str(l);
                }
                None => e.u8(0),
            }
            e.len(delta.removed.len());
            for s in &delta.removed {
                stmt(&mut e, s);
            }
            for s in &delta.added {
                stmt(&mut e, s);
            }
        }
        Entry::Delete { agent } => {
            e.u8(DELETE);
            e.str(agent);
        }
    }
    e.buf
}

fn id(e: &mut Enc, t: TermId) {
    e.uint(u64::from(t.0));
}

fn stmt(e: &mut Enc, s: &Stmt) {
    let pair = |e: &mut Enc, tag: u8, a: TermId, b: TermId| {
        e.u8(tag);
        id(e, a);
        id(e, b);
    };
    let one = |e: &mut Enc, tag: u8, a: TermId| {
        e.u8(tag);
        id(e, a);
    };
    match s {
        Stmt::Class(c) => one(e, 0, *c),
        Stmt::Property(p, kind) => {
            one(e, 1, *p);
            e.u8(match kind {
                PropertyKind::Object => 0,
                PropertyKind::Data => 1,
            });
        }
        Stmt::Individual(i) => one(e, 2, *i),
        Stmt::SubClass(a, b) => pair(e, 3, *a, *b),
        Stmt::SubProperty(a, b) => pair(e, 4, *a, *b),
        Stmt::Inverse(a, b) => pair(e, 5, *a, *b),
        Stmt::Symmetric(p) => one(e, 6, *p),
        Stmt::Transitive(p) => one(e, 7, *p),
        Stmt::Chain(p, links) => {
            one(e, 8, *p);
            e.len(links.len());
            for l in links {
                id(e, *l);
            }
        }
        Stmt::Type(i, c) => pair(e, 9, *i, *c),
        Stmt::Label(t, l) => {
            one(e, 10, *t);
            e.str(&l.lang);
            e.str(&l.text);
        }
        Stmt::Relation(s, p, o) => {
            pair(e, 11, *s, *p);
            id(e, *o);
        }
    }
}

/// Reads ids against the size of the term table at that point of the log: an id beyond it
/// means the record is not what was written.
struct Ids<'a, 'b> {
    dec: &'b mut Dec<'a>,
    terms: usize,
}

impl Ids<'_, '_> {
    fn id(&mut self) -> Result<TermId, DecodeError> {
        let v = self.dec.uint("a term id")?;
        match usize::try_from(v) {
            Ok(i) if i < self.terms => Ok(TermId::from_index(i)),
            _ => Err(format!(
                "term #{v} is not in the term table ({} terms)",
                self.terms
            )),
        }
    }

    fn stmt(&mut self) -> Result<Stmt, DecodeError> {
        let tag = self.dec.u8("a statement")?;
        Ok(match tag {
            0 => Stmt::Class(self.id()?),
            1 => {
                let p = self.id()?;
                let kind = match self.dec.u8("a property kind")? {
                    0 => PropertyKind::Object,
                    1 => PropertyKind::Data,
                    k => return Err(format!("unknown property kind {k}")),
                };
                Stmt::Property(p, kind)
            }
            2 => Stmt::Individual(self.id()?),
            3 => Stmt::SubClass(self.id()?, self.id()?),
            4 => Stmt::SubProperty(self.id()?, self.id()?),
            5 => Stmt::Inverse(self.id()?, self.id()?),
            6 => Stmt::Symmetric(self.id()?),
            7 => Stmt::Transitive(self.id()?),
            8 => {
                let p = self.id()?;
                let n = self.dec.len("a chain's length")?;
                let links = (0..n).map(|_| self.id()).collect::<Result<_, _>>()?;
                Stmt::Chain(p, links)
            }
            9 => Stmt::Type(self.id()?, self.id()?),
            10 => {
                let t = self.id()?;
                let lang = self.dec.str("a label's language")?.into();
                let text = self.dec.str("a label")?.into();
                Stmt::Label(t, Label { lang, text })
            }
            11 => Stmt::Relation(self.id()?, self.id()?, self.id()?),
            other => return Err(format!("unknown statement kind {other}")),
        })
    }
}

/// Decodes a record; `terms` is the size of the term table before it.
pub(crate) fn decode(payload: &[u8], terms: usize) -> Result<Record, DecodeError> {
    let mut dec = Dec::new(payload);
    let record = match dec.u8("a record")? {
        TERMS => {
            let first = dec.uint("the first term's id")?;
            let n = dec.len("a number of terms")?;
            let terms = (0..n)
                .map(|_| term_from_text(&mut dec))
                .collect::<Result<_, _>>()?;
            Record::Terms { first, terms }
        }
        CREATE => {
            let mut a = Asserted::empty(dec.str("an agent's name")?);
            a.version = dec.uint("a version")?;
            a.language = dec.str("a language")?.into();
            let mut ids = Ids {
                dec: &mut dec,
                terms,
            };
            while !ids.dec.at_end() {
                a.stmts.insert(ids.stmt()?);
            }
            Record::Create(a)
        }
        FORK => Record::Fork {
            source: dec.str("the source agent")?.to_string(),
            agent: dec.str("an agent's name")?.to_string(),
            version: dec.uint("a version")?,
        },
        WRITE => {
            let agent = dec.str("an agent's name")?.to_string();
            let version = dec.uint("a version")?;
            let language = match dec.u8("a language flag")? {
                0 => None,
                _ => Some(dec.str("a language")?.into()),
            };
            let removed = dec.len("a number of removals")?;
            let mut ids = Ids {
                dec: &mut dec,
                terms,
            };
            let removed = (0..removed).map(|_| ids.stmt()).collect::<Result<_, _>>()?;
            let mut added = Vec::new();
            while !ids.dec.at_end() {
                added.push(ids.stmt()?);
            }
            Record::Write {
                agent,
                version,
                delta: Delta {
                    added,
                    removed,
                    language,
                },
            }
        }
        DELETE => Record::Delete {
            agent: dec.str("an agent's name")?.to_string(),
        },
        END => Record::End {
            agents: dec.uint("a number of agents")?,
            terms: dec.uint("a number of terms")?,
        },
        other => return Err(format!("unknown record kind {other}")),
    };
    if !dec.at_end() {
        return Err("the record has bytes after its end".into());
    }
    Ok(record)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kbreg_core::{Change, Triple, World};

    #[test]
    fn entries_round_trip() {
        let w = World::new();
        let a = w.create_agent("robot").unwrap();
        a.load_text(
            "@prefix : <http://example.org/> . @prefix owl: <http://www.w3.org/2002/07/owl#> .
             @prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
             :p a owl:ObjectProperty ; owl:propertyChainAxiom (:q :q) . :q a owl:ObjectProperty .
             :x :p :y ; rdfs:label \"x\"@fr ; :n 3 .",
            "ttl",
            "t.ttl",
        )
        .unwrap();
        let base = a.snapshot();
        a.apply(&[Change::Remove(Triple::new("x", "p", "y"))])
            .unwrap();
        let delta = Delta::between(&base, &a.snapshot());
        assert_eq!(delta.removed.len(), 1);
        let n = w.terms().len();
        let bytes = entry(&Entry::Write {
            agent: "robot",
            version: 9,
            delta: &delta,
        });
        match decode(&bytes, n).unwrap() {
            Record::Write {
                agent,
                version,
                delta: d,
            } => assert_eq!((agent.as_str(), version, d), ("robot", 9, delta)),
            other => panic!("{other:?}"),
        }
        match decode(&agent(&a.snapshot()), n).unwrap() {
            Record::Create(got) => assert_eq!(got, Asserted::of(&a.snapshot())),
            other => panic!("{other:?}"),
        }
        let table: Vec<TermData> = (0..n)
            .map(|i| w.terms().get(TermId::from_index(i)))
            .collect();
        match decode(&terms(0, &table), 0).unwrap() {
            Record::Terms { first: 0, terms } => assert_eq!(terms, table),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bad_records_are_errors_not_panics() {
        let w = World::new();
        let a = w.create_agent("robot").unwrap();
        a.load_text("<x> <p> <y> .", "nt", "t.nt").unwrap();
        let bytes = agent(&a.snapshot());
        // an id beyond the table
        assert!(
            decode(&bytes, 1)
                .unwrap_err()
                .contains("not in the term table")
        );
        for cut in 0..bytes.len() {
            let _ = decode(&bytes[..cut], w.terms().len());
        }
        assert!(
            decode(&[99], 0)
                .unwrap_err()
                .contains("unknown record kind")
        );
    }
}
