//! What the log and the checkpoints hold, record by record: agent creations (with every
//! asserted statement and the agent's habits), forks, writes (as deltas of asserted
//! statements, with the habits' tallies they changed), deletions, a
//! checkpoint's term table and its end. Terms are written as store ids ([`crate::terms`]):
//! every record starts with the definitions of the ids it is the first to use (`first`, a
//! count, the terms' texts) and the namespace prefixes documents declared since the last
//! record (for CURIEs in names), then its kind and its contents, all in one frame.

use crate::codec::{Dec, DecodeError, Enc};
use crate::terms::{Scope, term_from_text, term_to_text};
use kbreg_core::kb::Stmt;
use kbreg_core::kb::asserted::Asserted;
use kbreg_core::kb::habits::Habits;
use kbreg_core::kb::journal::{self, Delta, Entry};
use kbreg_core::kb::schema::PropertyKind;
use kbreg_core::kb::snapshot::{Label, Snapshot};
use kbreg_core::reason::profile::Profile;
use kbreg_core::vocab::{TermData, TermId};

const TERMS: u8 = 1;
const CREATE: u8 = 2;
const FORK: u8 = 3;
const WRITE: u8 = 4;
const DELETE: u8 = 5;
const END: u8 = 6;
/// A creation of an agent whose reasoning profile is not `core` (the profile follows the
/// language).
const CREATE_PROFILED: u8 = 7;
/// A creation of an agent that keeps habits: its profile always follows the language, and
/// its habits (as `Habits::to_text`) the profile.
const CREATE_WITH_HABITS: u8 = 8;
/// Flags of a write: a new language follows, a new profile follows, the habits' changes
/// follow (as `Habits::to_text`).
const NEW_LANGUAGE: u8 = 1;
const NEW_PROFILE: u8 = 2;
const NEW_HABITS: u8 = 4;

/// A decoded record, its terms as ids of the interner being rebuilt (its definitions are in
/// the [`Scope`] it was decoded in).
#[derive(Debug)]
pub(crate) enum Record {
    /// Only definitions (a checkpoint's term table).
    Terms,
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

/// A namespace prefix a document declared, and its namespace.
pub(crate) type Prefix = (String, String);

/// The definitions that go in front of a record: store ids `first..` are `terms`, and the
/// prefixes declared since the last record.
pub(crate) fn definitions(first: u64, terms: &[TermData], prefixes: &[Prefix]) -> Vec<u8> {
    let mut e = Enc::default();
    e.uint(first);
    e.len(terms.len());
    for t in terms {
        term_to_text(t, &mut e);
    }
    e.len(prefixes.len());
    for (prefix, namespace) in prefixes {
        e.str(prefix);
        e.str(namespace);
    }
    e.buf
}

/// A record of definitions only.
pub(crate) fn terms() -> Vec<u8> {
    vec![TERMS]
}

/// An agent with all its asserted statements (a creation, or an agent of a checkpoint),
/// its terms named by `ids`.
pub(crate) fn agent(kb: &Snapshot, ids: &mut impl FnMut(TermId) -> u64) -> Vec<u8> {
    let mut e = Enc::default();
    let profile = kb.schema().profile();
    let habits = kb.habits();
    let kind = match (habits.is_empty(), profile) {
        (false, _) => CREATE_WITH_HABITS,
        (true, Profile::Core) => CREATE,
        (true, _) => CREATE_PROFILED,
    };
    e.u8(kind);
    e.str(kb.agent());
    e.uint(kb.version());
    e.str(kb.language());
    if kind != CREATE {
        e.str(profile.name());
    }
    if kind == CREATE_WITH_HABITS {
        e.str(&habits.to_text());
    }
    for s in journal::statements(kb) {
        stmt(&mut e, &s, ids);
    }
    e.buf
}

/// Calls `f` on every term an agent's asserted statements use (through the encoder, so
/// that what is visited is what [`agent`] writes).
pub(crate) fn visit_terms(kb: &Snapshot, f: &mut impl FnMut(TermId)) {
    let mut e = Enc::default();
    for s in journal::statements(kb) {
        e.buf.clear();
        stmt(&mut e, &s, &mut |t| {
            f(t);
            0
        });
    }
}

/// The end of a checkpoint.
pub(crate) fn end(agents: usize, terms: u64) -> Vec<u8> {
    let mut e = Enc::default();
    e.u8(END);
    e.len(agents);
    e.uint(terms);
    e.buf
}

/// A journal entry, its terms named by `ids`.
pub(crate) fn entry(entry: &Entry<'_>, ids: &mut impl FnMut(TermId) -> u64) -> Vec<u8> {
    let mut e = Enc::default();
    match entry {
        Entry::Create(kb) => return agent(kb, ids),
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
            let flag = |set: bool, flag: u8| if set { flag } else { 0 };
            e.u8(flag(delta.language.is_some(), NEW_LANGUAGE)
                | flag(delta.profile.is_some(), NEW_PROFILE)
                | flag(delta.habits.is_some(), NEW_HABITS));
            if let Some(l) = &delta.language {
                e.str(l);
            }
            if let Some(p) = delta.profile {
                e.str(p.name());
            }
            if let Some(h) = &delta.habits {
                e.str(&h.to_text());
            }
            e.len(delta.removed.len());
            for s in &delta.removed {
                stmt(&mut e, s, ids);
            }
            for s in &delta.added {
                stmt(&mut e, s, ids);
            }
        }
        Entry::Delete { agent } => {
            e.u8(DELETE);
            e.str(agent);
        }
    }
    e.buf
}

fn stmt(e: &mut Enc, s: &Stmt, ids: &mut impl FnMut(TermId) -> u64) {
    let mut tagged = |e: &mut Enc, tag: u8, terms: &[TermId]| {
        e.u8(tag);
        for t in terms {
            e.uint(ids(*t));
        }
    };
    match s {
        Stmt::Class(c) => tagged(e, 0, &[*c]),
        Stmt::Property(p, kind) => {
            tagged(e, 1, &[*p]);
            e.u8(match kind {
                PropertyKind::Object => 0,
                PropertyKind::Data => 1,
            });
        }
        Stmt::Individual(i) => tagged(e, 2, &[*i]),
        Stmt::SubClass(a, b) => tagged(e, 3, &[*a, *b]),
        Stmt::SubProperty(a, b) => tagged(e, 4, &[*a, *b]),
        Stmt::Inverse(a, b) => tagged(e, 5, &[*a, *b]),
        Stmt::Symmetric(p) => tagged(e, 6, &[*p]),
        Stmt::Transitive(p) => tagged(e, 7, &[*p]),
        Stmt::Chain(p, links) => {
            // the chain's length goes between the property and its links
            tagged(e, 8, &[*p]);
            e.len(links.len());
            for l in links {
                e.uint(ids(*l));
            }
        }
        Stmt::Type(i, c) => tagged(e, 9, &[*i, *c]),
        Stmt::Label(t, l) => {
            tagged(e, 10, &[*t]);
            e.str(&l.lang);
            e.str(&l.text);
        }
        Stmt::Relation(s, p, o) => tagged(e, 11, &[*s, *p, *o]),
        Stmt::Plain(s, p, o) => tagged(e, 12, &[*s, *p, *o]),
    }
}

/// Reads store ids through the numbering they were written in: an id it does not define
/// means the record is not what was written.
struct Ids<'a, 'b, 'c> {
    dec: &'b mut Dec<'a>,
    scope: &'b Scope<'c>,
}

impl Ids<'_, '_, '_> {
    fn id(&mut self) -> Result<TermId, DecodeError> {
        let v = self.dec.uint("a term id")?;
        self.scope.id(v)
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
            12 => Stmt::Plain(self.id()?, self.id()?, self.id()?),
            other => return Err(format!("unknown statement kind {other}")),
        })
    }
}

/// Decodes a record: its definitions extend `scope`, its ids are read through it.
pub(crate) fn decode(payload: &[u8], scope: &mut Scope<'_>) -> Result<Record, DecodeError> {
    let mut dec = Dec::new(payload);
    let first = dec.uint("the first new term's id")?;
    let n = dec.len("a number of new terms")?;
    let defs = (0..n)
        .map(|_| term_from_text(&mut dec))
        .collect::<Result<_, _>>()?;
    scope.define(first, defs)?;
    let n = dec.len("a number of prefixes")?;
    for _ in 0..n {
        let prefix = dec.str("a prefix")?.to_string();
        let namespace = dec.str("a namespace")?.to_string();
        scope.prefixes.push((prefix, namespace));
    }
    let record = match dec.u8("a record")? {
        TERMS => Record::Terms,
        kind @ (CREATE | CREATE_PROFILED | CREATE_WITH_HABITS) => {
            let mut a = Asserted::empty(dec.str("an agent's name")?);
            a.version = dec.uint("a version")?;
            a.language = dec.str("a language")?.into();
            if kind != CREATE {
                a.profile = profile(&mut dec)?;
            }
            if kind == CREATE_WITH_HABITS {
                a.habits = habits(&mut dec)?;
            }
            let mut ids = Ids {
                dec: &mut dec,
                scope,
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
            let flags = dec.u8("a write's flags")?;
            let language = match flags & NEW_LANGUAGE {
                0 => None,
                _ => Some(dec.str("a language")?.into()),
            };
            let profile = match flags & NEW_PROFILE {
                0 => None,
                _ => Some(profile(&mut dec)?),
            };
            let habits = match flags & NEW_HABITS {
                0 => None,
                _ => Some(habits(&mut dec)?),
            };
            let removed = dec.len("a number of removals")?;
            let mut ids = Ids {
                dec: &mut dec,
                scope,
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
                    profile,
                    habits,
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

/// A reasoning profile by name.
fn profile(dec: &mut Dec<'_>) -> Result<Profile, DecodeError> {
    dec.str("a reasoning profile")?.parse()
}

/// Habits (or their changes) as text.
fn habits(dec: &mut Dec<'_>) -> Result<Habits, DecodeError> {
    Habits::from_text(dec.str("habits")?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::{Numbering, Translate};
    use kbreg_core::vocab::Interner;
    use kbreg_core::{Change, Triple, World};

    /// Encodes a record the way the log does: translated, its definitions in front.
    fn logged(
        numbering: &mut Numbering,
        terms: &Interner,
        body: impl FnOnce(&mut dyn FnMut(TermId) -> u64) -> Vec<u8>,
    ) -> Vec<u8> {
        let mut t = Translate::new(numbering, terms);
        let body = body(&mut |id| t.id(id));
        let (first, new) = t.finish();
        let mut out = definitions(first, &new, &[]);
        out.extend(body);
        out
    }

    /// The log records of `kb`'s creation and of a write of `delta` to `name` at `version`,
    /// numbered in that order.
    fn creation_and_write(
        w: &World,
        numbering: &mut Numbering,
        kb: &Snapshot,
        name: &str,
        version: u64,
        delta: &Delta,
    ) -> (Vec<u8>, Vec<u8>) {
        let create = logged(numbering, w.terms(), |ids| agent(kb, &mut |t| ids(t)));
        let write = logged(numbering, w.terms(), |ids| {
            entry(
                &Entry::Write {
                    agent: name,
                    version,
                    delta,
                },
                &mut |t| ids(t),
            )
        });
        (create, write)
    }

    #[test]
    fn entries_round_trip_into_another_interner() {
        let w = World::new();
        // ids the reading side will not share
        w.terms().iri("http://example.org/unrelated_0");
        w.terms().iri("http://example.org/unrelated_1");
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
        a.apply(&[
            Change::Remove(Triple::new("x", "p", "y")),
            Change::Add(Triple::new("x", "p", "z")),
        ])
        .unwrap();
        let delta = Delta::between(&base, &a.snapshot());
        let mut numbering = Numbering::default();
        let (create, write) = creation_and_write(&w, &mut numbering, &base, "robot", 9, &delta);
        let back = Interner::new();
        let mut scope = Scope::new(&back);
        let Record::Create(got) = decode(&create, &mut scope).unwrap() else {
            panic!("not a creation")
        };
        assert_eq!(got.stmts.len(), Asserted::of(&base).stmts.len());
        assert_eq!(
            back.find_name("unrelated_0"),
            None,
            "only used terms are written"
        );
        let Record::Write {
            agent,
            version,
            delta: d,
        } = decode(&write, &mut scope).unwrap()
        else {
            panic!("not a write")
        };
        assert_eq!((agent.as_str(), version), ("robot", 9));
        // the names, not the ids, are what comes back
        let relations = |terms: &Interner, stmts: &[Stmt]| -> Vec<[String; 3]> {
            stmts
                .iter()
                .filter_map(|s| match s {
                    Stmt::Relation(s, p, o) => {
                        Some([s, p, o].map(|t| terms.display(*t).to_string()))
                    }
                    _ => None,
                })
                .collect()
        };
        assert_eq!(
            relations(&back, &d.added),
            [["x", "p", "z"].map(String::from)]
        );
        assert_eq!(
            relations(&back, &d.removed),
            [["x", "p", "y"].map(String::from)]
        );
        assert_eq!(d.added.len(), delta.added.len());
        // "z" was defined by the write, in front of it: the one new term
        assert_eq!(scope.len() as u64, numbering.len());
    }

    #[test]
    fn habits_travel_in_writes_and_creations() {
        use kbreg_core::WriteOptions;
        use kbreg_core::kb::habits::Tally;
        let w = World::new();
        let a = w.create_agent("human").unwrap();
        a.load_text("<x> <p> <y> .", "nt", "t.nt").unwrap();
        let base = a.snapshot();
        let mut heard = Habits {
            descriptions: 2,
            ..Habits::default()
        };
        heard.tallies.insert(
            "target/colour/useful".into(),
            Tally {
                used: 1.0,
                seen: 2.0,
            },
        );
        let version = a.learn(&heard, &WriteOptions::default()).unwrap();
        let now = a.snapshot();
        let delta = Delta::between(&base, &now);
        let mut numbering = Numbering::default();
        let (create, write) =
            creation_and_write(&w, &mut numbering, &now, "human", version, &delta);
        let back = Interner::new();
        let mut scope = Scope::new(&back);
        let Record::Create(got) = decode(&create, &mut scope).unwrap() else {
            panic!("not a creation")
        };
        assert_eq!(got.habits, heard);
        assert_eq!(got.stmts.len(), Asserted::of(&now).stmts.len());
        let Record::Write { delta: d, .. } = decode(&write, &mut scope).unwrap() else {
            panic!("not a write")
        };
        let mut replayed = Asserted::of(&base);
        replayed.apply(version, &d).unwrap();
        assert_eq!(replayed.habits, heard);
        // an agent without habits is written as before
        assert_eq!(agent(&base, &mut |t| u64::from(t.0))[0], CREATE);
    }

    #[test]
    fn bad_records_are_errors_not_panics() {
        let w = World::new();
        let a = w.create_agent("robot").unwrap();
        a.load_text("<x> <p> <y> .", "nt", "t.nt").unwrap();
        let mut numbering = Numbering::default();
        let bytes = logged(&mut numbering, w.terms(), |ids| {
            agent(&a.snapshot(), &mut |t| ids(t))
        });
        // an id the record does not define
        let body_only = agent(&a.snapshot(), &mut |id| u64::from(id.0) + 100);
        let mut bad = definitions(0, &[], &[]);
        bad.extend(body_only);
        let back = Interner::new();
        assert!(
            decode(&bad, &mut Scope::new(&back))
                .unwrap_err()
                .contains("is not defined")
        );
        // definitions that do not follow the numbering
        let mut scope = Scope::new(&back);
        decode(&bytes, &mut scope).unwrap();
        assert!(
            decode(&bytes, &mut scope)
                .unwrap_err()
                .contains("numbered from #0")
        );
        for cut in 0..bytes.len() {
            let _ = decode(&bytes[..cut], &mut Scope::new(&back));
        }
        assert!(
            decode(&[0, 0, 0, 99], &mut Scope::new(&back))
                .unwrap_err()
                .contains("unknown record kind")
        );
    }
}
