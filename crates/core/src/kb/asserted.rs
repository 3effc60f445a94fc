//! An agent's asserted beliefs as plain data: the statements it was given (nothing
//! inferred), its version, its working language, its reasoning profile and its habits. What a store folds its journal into at
//! startup, and what an agent is rebuilt from: [`World::restore`](super::World::restore)
//! builds the snapshot and re-materialises every inference, as a schema-changing write does.

use super::habits::Habits;
use super::journal::Delta;
use super::schema::{Schema, SchemaAxioms};
use super::snapshot::{ASSERTED, Snapshot};
use super::write::Stmt;
use crate::reason;
use crate::reason::profile::Profile;
use crate::vocab::Interner;
use rustc_hash::FxHashSet;
use std::sync::Arc;

/// An agent's asserted state at one version.
#[derive(Debug, Clone, PartialEq)]
pub struct Asserted {
    /// The agent's name.
    pub agent: String,
    /// Its version.
    pub version: u64,
    /// Its working language.
    pub language: Arc<str>,
    /// Its reasoning profile.
    pub profile: Profile,
    /// Its asserted statements.
    pub stmts: FxHashSet<Stmt>,
    /// What it was heard to say.
    pub habits: Habits,
}

impl Asserted {
    /// An agent with nothing asserted, at version 0.
    pub fn empty(agent: &str) -> Asserted {
        Asserted {
            agent: agent.to_string(),
            version: 0,
            language: "en".into(),
            profile: Profile::Core,
            stmts: FxHashSet::default(),
            habits: Habits::default(),
        }
    }

    /// The asserted state of a snapshot.
    pub fn of(kb: &Snapshot) -> Asserted {
        Asserted {
            agent: kb.agent.to_string(),
            version: kb.version,
            language: kb.language.clone(),
            profile: kb.schema.profile(),
            stmts: super::journal::statements(kb).collect(),
            habits: (*kb.habits).clone(),
        }
    }

    /// Applies a journaled write that moved the agent to `version`. The version must follow
    /// this one: a gap or a repeat means the journal is not this agent's history.
    pub fn apply(&mut self, version: u64, delta: &Delta) -> Result<(), String> {
        if version != self.version + 1 {
            return Err(format!(
                "a write to agent `{}` publishes version {version}, but the agent is at version {}",
                self.agent, self.version
            ));
        }
        for s in &delta.removed {
            self.stmts.remove(s);
        }
        self.stmts.extend(delta.added.iter().cloned());
        if let Some(l) = &delta.language {
            self.language = l.clone();
        }
        if let Some(p) = delta.profile {
            self.profile = p;
        }
        if let Some(h) = &delta.habits {
            self.habits.apply_changes(h);
        }
        self.version = version;
        Ok(())
    }

    /// The triples these statements assert, each once, in the order of their text (so equal
    /// states give equal lists, whatever the ids); an error names a statement that has no
    /// triple (a literal where a subject or a property must be).
    pub fn triples(&self, terms: &Interner) -> Result<Vec<oxrdf::Triple>, String> {
        let mut triples = Vec::with_capacity(self.stmts.len());
        for s in &self.stmts {
            if let Some(t) = triple_of(terms, s)? {
                triples.push((t.to_string(), t));
            }
        }
        triples.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        triples.dedup_by(|a, b| a.0 == b.0);
        Ok(triples.into_iter().map(|(_, t)| t).collect())
    }

    /// The snapshot these statements make, every inference materialised.
    pub(crate) fn build(&self, terms: Arc<Interner>) -> Snapshot {
        let mut kb = Snapshot::empty(&self.agent, terms);
        let mut stmts: Vec<&Stmt> = self.stmts.iter().collect();
        stmts.sort_unstable();
        let mut axioms = SchemaAxioms::default();
        for s in stmts {
            match s.clone() {
                Stmt::Class(c) => {
                    axioms.classes.insert(c);
                }
                Stmt::Property(p, k) => {
                    axioms.properties.insert((p, k));
                }
                Stmt::SubClass(a, b) => {
                    axioms.sub_classes.insert((a, b));
                }
                Stmt::SubProperty(a, b) => {
                    axioms.sub_properties.insert((a, b));
                }
                Stmt::Inverse(a, b) => {
                    axioms.inverses.insert((a, b));
                }
                Stmt::Symmetric(p) => {
                    axioms.symmetric.insert(p);
                }
                Stmt::Transitive(p) => {
                    axioms.transitive.insert(p);
                }
                Stmt::Chain(p, c) => {
                    axioms.chains.insert((p, c));
                }
                Stmt::Individual(i) => {
                    let e = kb.entities.get_mut(i);
                    e.individual = true;
                    e.declared = true;
                }
                // sorted statements give sorted types and labels
                Stmt::Type(i, c) => {
                    let e = kb.entities.get_mut(i);
                    e.asserted_types.push(c);
                    e.individual = true;
                }
                Stmt::Label(t, l) => kb.entities.get_mut(t).labels.push(l),
                Stmt::Relation(s, p, o) => kb.set_bits(s, p, o, ASSERTED),
                // sorted statements give a sorted `extra`
                Stmt::Plain(s, p, o) => {
                    kb.entities.get_mut(s).extra.push((p, o));
                    kb.plain_count += 1;
                }
            }
        }
        kb.schema = Arc::new(Schema::build_for(axioms, self.profile, &kb));
        // the terms facts name are individuals, as the write that asserted them made them
        for s in &self.stmts {
            if let Stmt::Relation(s, p, o) = *s {
                super::write::mark_individuals(&mut kb, s, p, o);
            }
        }
        reason::rematerialise(&mut kb);
        crate::space::maintain_all(&mut kb);
        // a crowded entity's incoming edges are kept aside while a batch is built
        kb.merge_pending_incoming();
        kb.version = self.version;
        kb.language = self.language.clone();
        kb.habits = Arc::new(self.habits.clone());
        kb
    }
}

/// The triple a statement asserts, as it was asserted; `None` for the declarations the loader
/// derives (a class, a property, an individual, a property's characteristics, a chain): the
/// triples that asserted them are kept as they were written (`Stmt::Plain`), and one the
/// loader declared on first use is declared again when the triples are read.
pub fn triple_of(terms: &Interner, s: &Stmt) -> Result<Option<oxrdf::Triple>, String> {
    use crate::vocab::{OWL, RDF, RDFS};
    use oxrdf::{Literal, NamedNode, NamedOrBlankNode, Term, Triple};
    let term = |id| crate::sparql::term_of(&terms.get(id));
    let subject = |id| match term(id) {
        Term::NamedNode(n) => Ok(NamedOrBlankNode::from(n)),
        Term::BlankNode(b) => Ok(b.into()),
        other => Err(format!("the literal {other} stands where a subject must")),
    };
    let vocab = |ns: &str, name: &str| NamedNode::new_unchecked(format!("{ns}{name}"));
    let t = |x, p: NamedNode, o: Term| -> Result<_, String> {
        Ok(Some(Triple::new(subject(x)?, p, o)))
    };
    match s {
        Stmt::Class(_)
        | Stmt::Property(..)
        | Stmt::Individual(_)
        | Stmt::Symmetric(_)
        | Stmt::Transitive(_)
        | Stmt::Chain(..) => Ok(None),
        Stmt::SubClass(x, y) => t(*x, vocab(RDFS, "subClassOf"), term(*y)),
        Stmt::SubProperty(x, y) => t(*x, vocab(RDFS, "subPropertyOf"), term(*y)),
        Stmt::Inverse(x, y) => t(*x, vocab(OWL, "inverseOf"), term(*y)),
        Stmt::Type(i, c) => t(*i, vocab(RDF, "type"), term(*c)),
        Stmt::Label(x, l) => {
            let lit = if l.lang.is_empty() {
                Literal::new_simple_literal(&*l.text)
            } else {
                Literal::new_language_tagged_literal_unchecked(&*l.text, &*l.lang)
            };
            t(*x, vocab(RDFS, "label"), lit.into())
        }
        Stmt::Relation(x, p, o) | Stmt::Plain(x, p, o) => match term(*p) {
            Term::NamedNode(p) => t(*x, p, term(*o)),
            other => Err(format!("{other} stands where a property must")),
        },
    }
}
