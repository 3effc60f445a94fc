//! The one write path: every file load, fact update, replace-values, SPARQL Update and overlay
//! goes through [`apply`]. A batch is resolved and validated whole, applied to a private copy
//! of the snapshot (copy-on-write, so cheap), reasoned over, and only then published: a bad
//! element leaves the agent untouched.

use super::KbError;
use super::change::{Change, Triple, Value};
use super::schema::{PropertyKind, Schema, SchemaAxioms};
use super::snapshot::{ASSERTED, Entity, Label, Snapshot};
use crate::reason;
use crate::reason::profile::Profile;
use crate::vocab::{NameError, Named, TermId, Voc, Vocab, classify, vocab_iri};
use rustc_hash::FxHashMap;
use std::fmt;
use std::sync::Arc;

/// A normalised statement over interned terms.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Stmt {
    /// `c a owl:Class`.
    Class(TermId),
    /// `p a owl:ObjectProperty` / `owl:DatatypeProperty`.
    Property(TermId, PropertyKind),
    /// `i a owl:NamedIndividual`.
    Individual(TermId),
    /// `sub rdfs:subClassOf sup`.
    SubClass(TermId, TermId),
    /// `sub rdfs:subPropertyOf sup`.
    SubProperty(TermId, TermId),
    /// `a owl:inverseOf b`.
    Inverse(TermId, TermId),
    /// `p a owl:SymmetricProperty`.
    Symmetric(TermId),
    /// `p a owl:TransitiveProperty`.
    Transitive(TermId),
    /// `p owl:propertyChainAxiom (…)`.
    Chain(TermId, Vec<TermId>),
    /// `i a C`.
    Type(TermId, TermId),
    /// `t rdfs:label "…"@lang`.
    Label(TermId, Label),
    /// `s p o`.
    Relation(TermId, TermId, TermId),
    /// A triple kept as it was asserted, which the reasoner and REG do not read: an OWL
    /// restriction, a class expression, domain and range, an annotation, a list cell, the
    /// ontology header, a declaration (`rdf:type owl:Class`, kept besides its meaning)…
    Plain(TermId, TermId, TermId),
}

impl Stmt {
    fn is_schema(&self) -> bool {
        !matches!(
            self,
            Stmt::Individual(_)
                | Stmt::Type(..)
                | Stmt::Label(..)
                | Stmt::Relation(..)
                | Stmt::Plain(..)
        )
    }
}

/// Where a statement came from, for error messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// Element `n` (0-based) of a batch of changes.
    Change(usize),
    /// A file and line.
    File(Arc<str>, u32),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::Change(i) => write!(f, "change #{i}"),
            Origin::File(path, 0) => write!(f, "{path}"),
            Origin::File(path, line) => write!(f, "{path}:{line}"),
        }
    }
}

/// One signed statement of a batch.
#[derive(Debug, Clone)]
pub struct Edit {
    /// Add (true) or remove (false).
    pub add: bool,
    /// The statement.
    pub stmt: Stmt,
    /// Where it came from.
    pub origin: Origin,
}

/// How strictly a batch is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strictness {
    /// Files: undeclared classes and properties are declared on first use (as Ontologenius does).
    Lenient,
    /// The facts API: properties and classes must be known (a planner's typo is an error, not
    /// a new property); removing an inferred fact is an error.
    Strict,
    /// SPARQL Update, as RDF stores do: a new class or property is declared on first use,
    /// deleting a triple that is absent or only inferred does nothing.
    Update,
}

fn bad(origin: &Origin, message: impl Into<String>) -> KbError {
    KbError::BadStatement {
        origin: origin.clone(),
        message: message.into(),
    }
}

/// Resolves API changes to edits against a snapshot (which supplies the current values for
/// replace-values operations).
pub(crate) fn resolve_changes(kb: &Snapshot, changes: &[Change]) -> Result<Vec<Edit>, KbError> {
    let mut edits = Vec::new();
    // (subject, property) → the change that replaces its values
    let mut replaced: rustc_hash::FxHashMap<(TermId, TermId), usize> = Default::default();
    for (i, change) in changes.iter().enumerate() {
        let origin = Origin::Change(i);
        match change {
            Change::Add(t) => edits.push(Edit {
                add: true,
                stmt: resolve_triple(kb, t, &origin)?,
                origin,
            }),
            Change::Remove(t) => edits.push(Edit {
                add: false,
                stmt: resolve_triple(kb, t, &origin)?,
                origin,
            }),
            Change::Replace {
                subject,
                predicate,
                values,
            } => {
                let s = entity_name(kb, subject, &origin, "subject")?;
                let p = match classify(predicate) {
                    Named::Local(p) if p != "isA" => term(kb, p, &origin, "property")?,
                    _ => {
                        return Err(bad(
                            &origin,
                            format!(
                                "cannot replace values of `{predicate}`: only a property's values can be replaced"
                            ),
                        ));
                    }
                };
                if let Some(first) = replaced.insert((s, p), i) {
                    return Err(bad(
                        &origin,
                        format!(
                            "replaces the values of `{subject} {predicate}`, which change #{first} \
                             of the same batch already replaces: send one replace with all the values"
                        ),
                    ));
                }
                let values = values
                    .iter()
                    .map(|v| value_id(kb, v, &origin))
                    .collect::<Result<Vec<_>, _>>()?;
                replace_values(kb, (s, p), values, &origin, &mut edits);
            }
            Change::Place { subject, pose } => {
                let object = entity_name(kb, subject, &origin, "subject")?;
                let moves = crate::space::place::replacements(kb, object, pose)
                    .map_err(|e| bad(&origin, format!("cannot place `{subject}`: {e}")))?;
                for m in moves {
                    if let Some(first) = replaced.insert((m.subject, m.property), i) {
                        return Err(bad(
                            &origin,
                            format!(
                                "places `{subject}`, whose pose change #{first} of the same batch \
                                 already writes: send one change per pose"
                            ),
                        ));
                    }
                    let value = kb.terms.literal(m.value);
                    replace_values(kb, (m.subject, m.property), [value], &origin, &mut edits);
                }
            }
        }
    }
    Ok(edits)
}

/// The edits that make `values` the asserted values of (subject, property): every asserted
/// value removed, then each new one added.
fn replace_values(
    kb: &Snapshot,
    (s, p): (TermId, TermId),
    values: impl IntoIterator<Item = TermId>,
    origin: &Origin,
    edits: &mut Vec<Edit>,
) {
    for o in kb.entity(s).out_with(p).iter().filter(|e| e.asserted()) {
        edits.push(Edit {
            add: false,
            stmt: Stmt::Relation(s, p, o.o),
            origin: origin.clone(),
        });
    }
    for o in values {
        edits.push(Edit {
            add: true,
            stmt: Stmt::Relation(s, p, o),
            origin: origin.clone(),
        });
    }
}

fn entity_name(kb: &Snapshot, name: &str, origin: &Origin, role: &str) -> Result<TermId, KbError> {
    match classify(name) {
        Named::Local(n) if !n.is_empty() && !n.starts_with('?') => term(kb, n, origin, role),
        _ => Err(bad(
            origin,
            format!("{role} `{name}` is not an entity name"),
        )),
    }
}

/// The term of a name (a full IRI, a CURIE, a bare local name), minted under kbreg's
/// namespace when no term has it; an ambiguous bare name is an error listing its IRIs.
fn term(kb: &Snapshot, name: &str, origin: &Origin, role: &str) -> Result<TermId, KbError> {
    let describe = |e| bad(origin, format!("{role} {}", describe_name_error(name, &e)));
    // the world's term of the name, unless this agent has another term of that local name
    // (another agent's term of that name is not this one's): then the agent's own, interned
    // again so that the write's stage keeps it
    let resolved = kb.terms.resolve_or_mint(name);
    match resolved {
        Ok(id) if kb.knows(id) => Ok(id),
        _ => match kb.lookup(name) {
            Ok(own) if resolved.as_ref().is_ok_and(|id| *id == own) => Ok(own),
            Ok(own) => Ok(kb.terms.intern(kb.terms.get(own))),
            Err(_) => resolved.map_err(describe),
        },
    }
}

/// `` `NAME` is … `` for an error message.
pub(crate) fn describe_name_error(name: &str, e: &NameError) -> String {
    match e {
        NameError::Unknown => format!("`{name}` is unknown"),
        NameError::Ambiguous(iris) => format!(
            "`{name}` is ambiguous: it is the local name of {}; write the full IRI",
            iris.iter()
                .map(|i| format!("<{i}>"))
                .collect::<Vec<_>>()
                .join(" and ")
        ),
    }
}

/// The term of a vocabulary IRI written `owl:X` or in full.
fn vocab_term(kb: &Snapshot, text: &str) -> Option<TermId> {
    vocab_iri(text).map(|iri| kb.terms.iri(&iri))
}

fn value_id(kb: &Snapshot, v: &Value, origin: &Origin) -> Result<TermId, KbError> {
    match v {
        Value::Entity(n) => entity_name(kb, n, origin, "object"),
        Value::Literal(l) => {
            check_literal(l, origin)?;
            Ok(kb.terms.literal(l.clone()))
        }
    }
}

/// Refuses a literal RDF could not write: a language tag that is not BCP 47, a datatype that
/// is not an IRI (every answer and dump would carry it, and no RDF tool could read them).
fn check_literal(l: &crate::vocab::Literal, origin: &Origin) -> Result<(), KbError> {
    match l.lang.as_deref() {
        Some(lang) if oxrdf::Literal::new_language_tagged_literal(&*l.value, lang).is_err() => {
            Err(bad(
                origin,
                format!("`{lang}` is not a language tag (BCP 47: `en`, `en-GB`, `fr`…)"),
            ))
        }
        Some(_) => Ok(()),
        None => match oxrdf::NamedNode::new(&*l.datatype) {
            Ok(_) => Ok(()),
            Err(e) => Err(bad(
                origin,
                format!("datatype `{}` is not an IRI: {e}", l.datatype),
            )),
        },
    }
}

/// Resolves one named triple to a statement.
pub(crate) fn resolve_triple(kb: &Snapshot, t: &Triple, origin: &Origin) -> Result<Stmt, KbError> {
    let s = entity_name(kb, &t.subject, origin, "subject")?;
    let pred = if t.predicate == "isA" || t.predicate == "a" {
        Named::Vocab(Vocab::Type)
    } else {
        classify(&t.predicate)
    };
    let entity_object = |role: &str| match &t.object {
        Value::Entity(n) => Ok(n.as_str()),
        Value::Literal(l) => Err(bad(
            origin,
            format!(
                "the {role} of `{}` must be an entity, not the literal \"{}\"",
                t.predicate, l.value
            ),
        )),
    };
    let named = |n: &str| entity_name(kb, n, origin, "object");
    Ok(match pred {
        Named::Local(p) => Stmt::Relation(
            s,
            term(kb, p, origin, "property")?,
            value_id(kb, &t.object, origin)?,
        ),
        Named::Vocab(Vocab::Type) => {
            let o = entity_object("class")?;
            match classify(o) {
                Named::Vocab(Vocab::Class) => Stmt::Class(s),
                Named::Vocab(Vocab::ObjectProperty) => Stmt::Property(s, PropertyKind::Object),
                Named::Vocab(Vocab::DatatypeProperty) => Stmt::Property(s, PropertyKind::Data),
                Named::Vocab(Vocab::SymmetricProperty) => Stmt::Symmetric(s),
                Named::Vocab(Vocab::TransitiveProperty) => Stmt::Transitive(s),
                Named::Vocab(Vocab::NamedIndividual) => Stmt::Individual(s),
                Named::Local(c) => Stmt::Type(s, term(kb, c, origin, "class")?),
                Named::Vocab(_) => match vocab_term(kb, o) {
                    Some(v) => Stmt::Plain(s, Voc::Type.id(), v),
                    None => return Err(bad(origin, format!("unsupported type `{o}`"))),
                },
            }
        }
        Named::Vocab(Vocab::SubClassOf) => Stmt::SubClass(s, named(entity_object("super-class")?)?),
        Named::Vocab(Vocab::SubPropertyOf) => {
            Stmt::SubProperty(s, named(entity_object("super-property")?)?)
        }
        Named::Vocab(Vocab::InverseOf) => Stmt::Inverse(s, named(entity_object("inverse")?)?),
        Named::Vocab(Vocab::Label) => match &t.object {
            Value::Literal(l) => {
                check_literal(l, origin)?;
                Stmt::Label(
                    s,
                    Label {
                        lang: l.lang.clone().unwrap_or_else(|| "".into()),
                        text: l.value.clone(),
                    },
                )
            }
            Value::Entity(e) => {
                return Err(bad(origin, format!("a label must be a literal, not `{e}`")));
            }
        },
        Named::Vocab(_) => match vocab_term(kb, &t.predicate) {
            // rdfs:comment, rdfs:domain, owl:equivalentClass…: kept as asserted
            Some(p) => Stmt::Plain(s, p, value_id(kb, &t.object, origin)?),
            None => {
                return Err(bad(
                    origin,
                    format!("unsupported predicate `{}`", t.predicate),
                ));
            }
        },
    })
}

/// The asserted changes of a batch, netted (the last edit of a statement wins).
#[derive(Default)]
struct Net {
    schema_changed: bool,
    axioms: SchemaAxioms,
    relations: FxHashMap<(TermId, TermId, TermId), (bool, Origin)>,
    types: FxHashMap<(TermId, TermId), bool>,
    labels: FxHashMap<(TermId, Label), bool>,
    plain: FxHashMap<(TermId, TermId, TermId), bool>,
    /// Individuals declared (true) or whose declaration is taken back (false).
    individuals: Vec<(TermId, bool)>,
}

fn set_member<T: Ord>(set: &mut std::collections::BTreeSet<T>, add: bool, v: T) -> bool {
    if add { set.insert(v) } else { set.remove(&v) }
}

impl Net {
    fn schema_edit(&mut self, add: bool, stmt: Stmt) {
        let ax = &mut self.axioms;
        let changed = match stmt {
            Stmt::Class(c) => set_member(&mut ax.classes, add, c),
            Stmt::Property(p, k) => set_member(&mut ax.properties, add, (p, k)),
            Stmt::SubClass(a, b) => set_member(&mut ax.sub_classes, add, (a, b)),
            Stmt::SubProperty(a, b) => set_member(&mut ax.sub_properties, add, (a, b)),
            Stmt::Inverse(a, b) => set_member(&mut ax.inverses, add, (a, b)),
            Stmt::Symmetric(p) => set_member(&mut ax.symmetric, add, p),
            Stmt::Transitive(p) => set_member(&mut ax.transitive, add, p),
            Stmt::Chain(p, c) => set_member(&mut ax.chains, add, (p, c)),
            _ => false,
        };
        self.schema_changed |= changed;
    }
}

/// Applies a batch of edits to a copy of `base` and returns the new snapshot (not yet
/// published). `base` is never modified.
///
/// The phases: the batch is netted and checked whole against the new schema ([`net`]); the
/// relations it asserts or takes back are found against `base` ([`relation_delta`]); the
/// copy's records change ([`edit_records`]); the reasoner and the spatial facts follow the
/// change ([`reason_over`]); terms nothing names any more are forgotten, and the version moves
/// on if anything changed.
pub(crate) fn apply(
    base: &Snapshot,
    edits: Vec<Edit>,
    strictness: Strictness,
) -> Result<Snapshot, KbError> {
    let (net, schema) = net(base, edits, strictness)?;
    let mut update = relation_delta(base, &net, strictness)?;
    let mut named = named_by_removals(&net, &update);
    let mut kb = base.clone();
    reason::begin_write(&mut kb);
    kb.schema = schema;
    let mut changed = net.schema_changed || !update.removed.is_empty() || !update.added.is_empty();
    changed |= edit_records(&mut kb, &net, &mut update, &mut named);
    unname_individuals(&mut kb, &named, &update.removed);
    for &(s, p, o) in &update.added {
        mark_individuals(&mut kb, s, p, o);
    }
    reason_over(base, &mut kb, &net, update);
    kb.merge_pending_incoming();
    forget_unused(&mut kb, named);
    if changed {
        kb.version = base.version + 1;
        kb.stamp = super::snapshot::next_stamp();
    }
    Ok(kb)
}

/// The batch netted (the last edit of a statement wins) and checked whole, with the schema it
/// leaves: schema statements first (a file declares its properties after using them), then
/// the declarations on first use a lenient write makes, then every other statement checked
/// against that schema.
fn net(
    base: &Snapshot,
    edits: Vec<Edit>,
    strictness: Strictness,
) -> Result<(Net, Arc<Schema>), KbError> {
    let mut net = Net {
        axioms: base.schema.axioms().clone(),
        ..Net::default()
    };
    for e in edits.iter().filter(|e| e.stmt.is_schema()) {
        net.schema_edit(e.add, e.stmt.clone());
    }
    if strictness != Strictness::Strict {
        declare_on_first_use(base, &mut net, &edits);
    }
    let schema = if net.schema_changed {
        let builtin = base.schema.builtin().cloned();
        Arc::new(Schema::build_with(net.axioms.clone(), builtin))
    } else {
        base.schema.clone()
    };
    for e in edits.into_iter().filter(|e| !e.stmt.is_schema()) {
        check_abox(base, &schema, &e, strictness)?;
        match e.stmt {
            Stmt::Relation(s, p, o) => {
                net.relations.insert((s, p, o), (e.add, e.origin));
            }
            Stmt::Type(i, c) => {
                net.types.insert((i, c), e.add);
            }
            Stmt::Label(t, l) => {
                net.labels.insert((t, l), e.add);
            }
            Stmt::Individual(i) => net.individuals.push((i, e.add)),
            Stmt::Plain(s, p, o) => {
                net.plain.insert((s, p, o), e.add);
            }
            _ => {}
        }
    }
    Ok((net, schema))
}

/// The relations the batch newly asserts and takes back, sorted, in an [`reason::Update`];
/// taking back an inferred fact is an error in a strict write.
fn relation_delta(
    base: &Snapshot,
    net: &Net,
    strictness: Strictness,
) -> Result<reason::Update, KbError> {
    let mut update = reason::Update::default();
    for (&(s, p, o), (add, origin)) in &net.relations {
        let flags = base.fact_flags(s, p, o);
        match (add, flags & ASSERTED != 0) {
            (true, false) => update.added.push((s, p, o)),
            (false, true) => update.removed.push((s, p, o)),
            (false, false) if flags != 0 && strictness == Strictness::Strict => {
                let (s, p, o) = (base.name(s), base.name(p), base.name(o));
                return Err(bad(
                    origin,
                    format!("({s} {p} {o}) is inferred, not asserted: remove its premises instead"),
                ));
            }
            _ => {}
        }
    }
    update.removed.sort_unstable();
    update.added.sort_unstable();
    Ok(update)
}

/// The terms a statement the batch takes back named: those the agent no longer says anything
/// of are forgotten once the reasoner is done.
fn named_by_removals(net: &Net, update: &reason::Update) -> Vec<TermId> {
    let taken_back = |add: &bool| !*add;
    let relations = update.removed.iter().flat_map(|&(s, _, o)| [s, o]);
    let types = net.types.iter().filter(|(_, a)| taken_back(a));
    let labels = net.labels.iter().filter(|(_, a)| taken_back(a));
    let plain = net.plain.iter().filter(|(_, a)| taken_back(a));
    relations
        .chain(types.map(|((i, _), _)| *i))
        .chain(labels.map(|((t, _), _)| *t))
        .chain(plain.flat_map(|(&(s, _, o), _)| [s, o]))
        .collect()
}

/// Edits the records of `kb` for the batch's types, labels, kept triples and declarations,
/// noting them in `update` (and a declaration taken back in `named`); true if any changed.
fn edit_records(
    kb: &mut Snapshot,
    net: &Net,
    update: &mut reason::Update,
    named: &mut Vec<TermId>,
) -> bool {
    let mut changed = false;
    for (&(i, c), &add) in &net.types {
        let ent = kb.entities.get_mut(i);
        if !sorted_edit(&mut ent.asserted_types, add, c) {
            continue;
        }
        ent.individual = true;
        let list = if add {
            &mut update.typed
        } else {
            &mut update.untyped
        };
        list.push((i, c));
        changed = true;
    }
    for ((t, l), &add) in &net.labels {
        changed |= sorted_edit(&mut kb.entities.get_mut(*t).labels, add, l.clone());
    }
    for (&(s, p, o), &add) in &net.plain {
        if !sorted_edit(&mut kb.entities.get_mut(s).extra, add, (p, o)) {
            continue;
        }
        if add {
            kb.plain_count += 1;
            update.plain_added.push((s, p, o));
        } else {
            kb.plain_count -= 1;
            update.plain_removed.push((s, p, o));
        }
        changed = true;
    }
    for &(i, declare) in &net.individuals {
        if kb.entity(i).declared != declare {
            let e = kb.entities.get_mut(i);
            e.declared = declare;
            e.individual |= declare;
            changed = true;
            named.push(i);
        }
    }
    changed
}

/// Makes the terms of `named` that nothing asserted names any more (no declaration, asserted
/// type or asserted fact from or to them once `removed` is taken back) no longer individuals,
/// as a reload of the asserted statements would find them; the reasoner then takes back what
/// only an individual has (its closed-world classes).
fn unname_individuals(kb: &mut Snapshot, named: &[TermId], removed: &[(TermId, TermId, TermId)]) {
    let taken_back = |t: &(TermId, TermId, TermId)| removed.binary_search(t).is_ok();
    for &id in named {
        let e = kb.entity(id);
        if !e.individual || e.declared || !e.asserted_types.is_empty() {
            continue;
        }
        let out = e
            .out
            .iter()
            .any(|edge| edge.asserted() && !taken_back(&(id, edge.p, edge.o)));
        let inc = e
            .inc
            .iter()
            .any(|&(p, s)| kb.fact_flags(s, p, id) & ASSERTED != 0 && !taken_back(&(s, p, id)));
        if !out && !inc {
            kb.entities.get_mut(id).individual = false;
        }
    }
}

/// Inserts `v` into (or removes it from) the sorted `list`; true if the list changed.
fn sorted_edit<T: Ord>(list: &mut Vec<T>, add: bool, v: T) -> bool {
    match (add, list.binary_search(&v)) {
        (true, Err(at)) => list.insert(at, v),
        (false, Ok(at)) => {
            list.remove(at);
        }
        _ => return false,
    }
    true
}

/// Brings the inferences of `kb` up to date with `update`: incrementally, unless the schema
/// or the profile's rules changed, in which case everything is materialised again; then the
/// spatial facts the changed geometry (or schema, or rules) gives.
fn reason_over(base: &Snapshot, kb: &mut Snapshot, net: &Net, update: reason::Update) {
    let profile = base.schema.profile();
    let rules_changed =
        profile != Profile::Core && (net.schema_changed || changes_rules(kb, &update));
    if rules_changed {
        kb.schema = Arc::new(Schema::build_for(net.axioms.clone(), profile, kb));
    }
    let full = net.schema_changed || rules_changed;
    if full {
        for &(s, p, o) in &update.removed {
            kb.clear_bits(s, p, o, ASSERTED);
        }
        for &(s, p, o) in &update.added {
            kb.set_bits(s, p, o, ASSERTED);
        }
        reason::rematerialise(kb);
    } else {
        reason::update(kb, &update);
    }
    let mut typed: Vec<TermId> = update
        .typed
        .iter()
        .chain(&update.untyped)
        .map(|t| t.0)
        .collect();
    typed.sort_unstable();
    typed.dedup();
    let mut facts = update.removed;
    facts.extend_from_slice(&update.added);
    crate::space::maintain(base, kb, &facts, &typed, full);
}

/// True when a batch changes a triple the rules of the profile read from the schema (a class
/// expression, a domain, a SWRL rule…): their axioms are read again.
fn changes_rules(kb: &Snapshot, update: &reason::Update) -> bool {
    let iri = |t: TermId| kb.terms.iri_of(t);
    update
        .plain_added
        .iter()
        .chain(&update.plain_removed)
        .any(|&(_, p, o)| {
            iri(p)
                .is_some_and(|p| crate::reason::rl::words::is_schema_triple(&p, iri(o).as_deref()))
        })
}

/// Re-materialises `base` under another reasoning profile (a new version).
pub(crate) fn with_profile(base: &Snapshot, profile: Profile) -> Snapshot {
    let mut kb = base.clone();
    kb.schema = Arc::new(Schema::build_for(
        base.schema.axioms().clone(),
        profile,
        &kb,
    ));
    reason::rematerialise(&mut kb);
    kb.merge_pending_incoming();
    kb.version = base.version + 1;
    kb.stamp = super::snapshot::next_stamp();
    kb
}

/// Forgets the terms of `named` the agent no longer says anything of: an individual that was
/// one only because statements named it stops being one, and the record goes (an agent that
/// takes back what it said of a term holds nothing more for it than before).
fn forget_unused(kb: &mut Snapshot, mut named: Vec<TermId>) {
    named.sort_unstable();
    named.dedup();
    for id in named {
        if kb.entities.get(id).is_some_and(Entity::is_unused) {
            kb.entities.remove(id);
        }
    }
}

pub(crate) fn mark_individuals(kb: &mut Snapshot, s: TermId, _p: TermId, o: TermId) {
    if !kb.entity(s).individual {
        kb.entities.get_mut(s).individual = true;
    }
    if !kb.terms.is_literal(o) && !kb.schema.is_class(o) && !kb.entity(o).individual {
        kb.entities.get_mut(o).individual = true;
    }
}

/// Files may use a class or property before (or without) declaring it.
fn declare_on_first_use(base: &Snapshot, net: &mut Net, edits: &[Edit]) {
    let mut declared = Vec::new();
    for e in edits.iter().filter(|e| e.add) {
        match &e.stmt {
            Stmt::Type(_, c) => declared.push(Stmt::Class(*c)),
            Stmt::Relation(_, p, o)
                if !net.axioms.properties.iter().any(|(q, _)| q == p)
                    && !net.axioms.classes.contains(p) =>
            {
                let kind = if base.terms.is_literal(*o) {
                    PropertyKind::Data
                } else {
                    PropertyKind::Object
                };
                declared.push(Stmt::Property(*p, kind));
            }
            _ => {}
        }
    }
    for d in declared {
        if let Stmt::Class(c) = d
            && net.axioms.classes.contains(&c)
        {
            continue;
        }
        net.schema_edit(true, d);
    }
}

fn check_abox(
    base: &Snapshot,
    schema: &Schema,
    e: &Edit,
    strictness: Strictness,
) -> Result<(), KbError> {
    let name = |id: TermId| base.name(id);
    match &e.stmt {
        Stmt::Relation(s, p, _) => {
            if schema.is_class(*p) {
                return Err(bad(
                    &e.origin,
                    format!("`{}` is a class, not a property", name(*p)),
                ));
            }
            if e.add && strictness == Strictness::Strict && !schema.is_property(*p) {
                return Err(bad(
                    &e.origin,
                    format!(
                        "unknown property `{}` (the facts API takes declared properties only; \
                         SPARQL Update and files declare them on first use)",
                        name(*p)
                    ),
                ));
            }
            if base.terms.is_literal(*s) {
                return Err(bad(&e.origin, "a literal cannot be a subject"));
            }
        }
        Stmt::Type(i, c) => {
            if e.add && strictness == Strictness::Strict && !schema.is_class(*c) {
                return Err(bad(
                    &e.origin,
                    format!(
                        "unknown class `{}` (the facts API takes declared classes only)",
                        name(*c)
                    ),
                ));
            }
            if schema.is_property(*i) {
                return Err(bad(
                    &e.origin,
                    format!("`{}` is a property; it cannot have a type", name(*i)),
                ));
            }
        }
        _ => {}
    }
    Ok(())
}
