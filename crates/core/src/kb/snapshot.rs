//! An agent's beliefs at one version: immutable once published, shared by `Arc`, read by
//! REG, SPARQL, diffs and descriptions alike. Overlays are snapshots too.

use super::schema::{PropertyKind, Schema};
use super::table::Table;
use crate::vocab::{Interner, Tentative, TermData, TermId};
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// The fact was asserted (by a file, a fact update or a SPARQL update).
pub const ASSERTED: u8 = 1;
/// The fact is *direct*: asserted, or inferred as an inverse, a symmetric twin, a transitive
/// or chain consequence. REG compares entities on direct facts.
pub const DIRECT: u8 = 2;
/// The fact is visible (to SPARQL): direct, or lifted to a super-property.
pub const VISIBLE: u8 = 4;
/// The fact is the inverse of a direct fact through an inverse its property inherits from a
/// super-property (`isInArea ⊑ isIn`, `isIn owl:inverseOf hasIn`: `area hasIn key`). Direct
/// for REG, but its own inverse is only the lifted original, not a new direct fact.
pub const INHERITED: u8 = 8;
/// Either kind of direct fact.
pub const ANY_DIRECT: u8 = DIRECT | INHERITED;
/// The fact is a spatial relation or word derived from geometry in the agent's viewpoint
/// (see [`crate::space`]): a premise like an asserted fact, but never asserted, journaled or
/// exported.
pub const GEOMETRIC: u8 = 16;
/// What a direct fact may rest on: an assertion, or geometry.
pub const PREMISES: u8 = ASSERTED | GEOMETRIC;

/// One outgoing fact of an entity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Edge {
    /// Property.
    pub p: TermId,
    /// Object (individual or literal).
    pub o: TermId,
    /// [`ASSERTED`] | [`DIRECT`] | [`VISIBLE`] | [`INHERITED`] | [`GEOMETRIC`].
    pub flags: u8,
}

impl Edge {
    /// True when asserted.
    pub fn asserted(&self) -> bool {
        self.flags & ASSERTED != 0
    }
    /// True when direct (see [`DIRECT`] and [`INHERITED`]).
    pub fn direct(&self) -> bool {
        self.flags & ANY_DIRECT != 0
    }
    /// True when derived from geometry (see [`GEOMETRIC`]).
    pub fn geometric(&self) -> bool {
        self.flags & GEOMETRIC != 0
    }
}

/// A label in one language.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Label {
    /// Language tag (empty when none).
    pub lang: Arc<str>,
    /// The text.
    pub text: Arc<str>,
}

/// Everything an agent believes of one term.
#[derive(Debug, Clone, Default)]
pub struct Entity {
    /// Declared an individual, or named by an asserted fact or type: an individual only named
    /// stops being one when the last statement about it is taken back.
    pub individual: bool,
    /// Declared an individual (`a owl:NamedIndividual`): stays one, with nothing said of it,
    /// until the declaration is taken back.
    pub declared: bool,
    /// Asserted types, sorted.
    pub asserted_types: Vec<TermId>,
    /// All types (asserted and inherited), sorted.
    pub types: Vec<TermId>,
    /// In a profile beyond `core` (see [`crate::reason::profile`]): the classes the
    /// individual is asserted to have or a rule concludes of it (class expressions
    /// included), sorted; `types` is their closure. Empty in `core`.
    pub direct_types: Vec<TermId>,
    /// In the `ontologenius` profile: the classes defined by an equivalence that the
    /// closed-world recognition finds the individual in, sorted.
    pub closed_types: Vec<TermId>,
    /// Outgoing visible facts, sorted by (property, object).
    pub out: Vec<Edge>,
    /// Incoming visible facts as (property, subject), sorted.
    pub inc: Vec<(TermId, TermId)>,
    /// Labels, sorted.
    pub labels: Vec<Label>,
    /// When the term is a class: every individual that has it (by inference), sorted.
    pub instances: Vec<TermId>,
    /// The triples with this subject kept as asserted but not reasoned over (see
    /// `Stmt::Plain`), as (predicate, object), sorted.
    pub extra: Vec<(TermId, TermId)>,
}

impl Entity {
    /// True when the agent says nothing of the term: no declaration, fact, type, label or
    /// triple about it (its record can go).
    pub(crate) fn is_unused(&self) -> bool {
        !self.declared
            && self.asserted_types.is_empty()
            && self.types.is_empty()
            && self.direct_types.is_empty()
            && self.closed_types.is_empty()
            && self.out.is_empty()
            && self.inc.is_empty()
            && self.labels.is_empty()
            && self.instances.is_empty()
            && self.extra.is_empty()
    }

    /// The outgoing facts with property `p`.
    #[inline]
    pub fn out_with(&self, p: TermId) -> &[Edge] {
        let lo = self.out.partition_point(|e| e.p < p);
        let hi = lo + self.out[lo..].partition_point(|e| e.p == p);
        &self.out[lo..hi]
    }

    /// The incoming facts with property `p`, as (p, subject).
    #[inline]
    pub fn inc_with(&self, p: TermId) -> &[(TermId, TermId)] {
        let lo = self.inc.partition_point(|e| e.0 < p);
        let hi = lo + self.inc[lo..].partition_point(|e| e.0 == p);
        &self.inc[lo..hi]
    }

    pub(crate) fn edge_index(&self, p: TermId, o: TermId) -> Result<usize, usize> {
        self.out.binary_search_by(|e| (e.p, e.o).cmp(&(p, o)))
    }

    /// The flags of fact (self, p, o), 0 when absent.
    #[inline]
    pub fn flags(&self, p: TermId, o: TermId) -> u8 {
        self.edge_index(p, o)
            .map(|i| self.out[i].flags)
            .unwrap_or(0)
    }
}

/// How an overlay snapshot came to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OverlayOrigin {
    /// Version of the agent the delta was applied to.
    pub base_version: u64,
}

/// An agent's beliefs at one version.
#[derive(Debug, Clone)]
pub struct Snapshot {
    pub(crate) agent: Arc<str>,
    pub(crate) terms: Arc<Interner>,
    pub(crate) schema: Arc<Schema>,
    pub(crate) entities: Table<Entity>,
    pub(crate) version: u64,
    pub(crate) overlay: Option<OverlayOrigin>,
    /// For an overlay: the snapshot its delta was applied to (what REG derives its index from).
    pub(crate) base: Option<Arc<Snapshot>>,
    pub(crate) language: Arc<str>,
    pub(crate) asserted_count: usize,
    pub(crate) plain_count: usize,
    pub(crate) visible_count: usize,
    pub(crate) stamp: u64,
    /// Incoming edges of crowded entities not yet merged into their sorted `inc`: only while
    /// a batch is being built (see `reason::Snapshot::add_incoming`); empty in every snapshot
    /// a write returns.
    pub(crate) pending_inc: FxHashMap<TermId, PendingIncoming>,
    /// The tentative terms an overlay (and the overlays it was built on) named: given back to
    /// the interner when the last clone of it drops. Empty in published snapshots.
    pub(crate) tentative: Vec<Arc<Tentative>>,
    /// The geometry read from the facts and the viewpoint spatial facts are derived in.
    pub(crate) space: crate::space::Space,
    /// The epoch of the term table it was built in (a write's successor keeps its base's):
    /// the terms a later sweep retires stay while it lives (see `vocab::interner::reclaim`).
    pub(crate) epoch: Arc<crate::vocab::Epoch>,
    /// What the agent was heard to say (see [`super::habits`]): durable like its beliefs,
    /// copied by forks, but no part of its content stamp (REG's indexes do not read it).
    pub(crate) habits: Arc<super::habits::Habits>,
}

/// The changes to a crowded entity's incoming edges during one batch: inserting into (or
/// removing from) a sorted vector of 100k entries one at a time is quadratic, so they are
/// kept aside and merged once at the end.
#[derive(Debug, Clone, Default)]
pub(crate) struct PendingIncoming {
    /// New (property, subject) pairs, sorted (subjects are read by property during the batch).
    pub added: std::collections::BTreeSet<(TermId, TermId)>,
    /// Pairs of `inc` that no longer hold.
    pub removed: rustc_hash::FxHashSet<(TermId, TermId)>,
}

static STAMPS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// A process-wide unique content stamp.
pub(crate) fn next_stamp() -> u64 {
    STAMPS.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

static EMPTY: std::sync::LazyLock<Entity> = std::sync::LazyLock::new(Entity::default);

impl Snapshot {
    pub(crate) fn empty(agent: &str, terms: Arc<Interner>) -> Snapshot {
        Snapshot {
            agent: agent.into(),
            schema: Arc::new(Schema::default()),
            entities: Table::default(),
            version: 0,
            overlay: None,
            base: None,
            language: "en".into(),
            asserted_count: 0,
            plain_count: 0,
            visible_count: 0,
            stamp: next_stamp(),
            pending_inc: FxHashMap::default(),
            tentative: Vec::new(),
            space: crate::space::Space::default(),
            epoch: terms.epoch(),
            terms,
            habits: Arc::default(),
        }
    }

    /// Identifies the content: two snapshots with the same stamp hold the same beliefs (a fork
    /// keeps its source's stamp until it changes). Caches key on it.
    pub fn stamp(&self) -> u64 {
        self.stamp
    }

    /// The agent's habits: what it was heard to say, which REG's adapted style continues
    /// the model of people with.
    pub fn habits(&self) -> &Arc<super::habits::Habits> {
        &self.habits
    }

    /// The agent whose beliefs these are.
    pub fn agent(&self) -> &str {
        &self.agent
    }

    /// The version: for an overlay, the version of the agent it was computed on.
    pub fn version(&self) -> u64 {
        self.overlay.map(|o| o.base_version).unwrap_or(self.version)
    }

    /// Set when this snapshot is an overlay (a hypothetical state nobody wrote).
    pub fn overlay_origin(&self) -> Option<OverlayOrigin> {
        self.overlay
    }

    /// For an overlay: the snapshot it was computed on, and the terms whose records the delta
    /// (with its reasoning) wrote — every other record is the base's own.
    pub(crate) fn overlay_base(&self) -> Option<(&Arc<Snapshot>, Vec<TermId>)> {
        let base = self.base.as_ref()?;
        let written = base.entities.changed(&self.entities).map(|(id, ..)| id);
        Some((base, written.collect()))
    }

    /// The working language (for labels), default `en`.
    pub fn language(&self) -> &str {
        &self.language
    }

    /// The world's term table.
    pub fn terms(&self) -> &Arc<Interner> {
        &self.terms
    }

    /// The TBox and RBox.
    pub fn schema(&self) -> &Schema {
        &self.schema
    }

    /// The reasoning profile (see [`crate::reason::profile`]).
    pub fn profile(&self) -> crate::reason::profile::Profile {
        self.schema.profile()
    }

    /// True when a triple kept as asserted is also one of the facts or types the reasoner
    /// holds (an `owl:sameAs`, a typing by a class expression, in profiles beyond `core`):
    /// SPARQL gives it once.
    #[inline]
    pub(crate) fn yields_plain(&self, s: TermId, p: TermId, o: TermId) -> bool {
        self.schema.rl.is_some()
            && (p == crate::vocab::Voc::Type.id() && self.has_type(s, o)
                || self.schema.same_as() == Some(p) && self.holds(s, p, o))
    }

    /// The one of an individual's equals (`owl:sameAs`, in profiles that reason with it) that
    /// stands for them all in REG and in the interpreter: one with a label in the working
    /// language first, then the first in id order. The individual itself when it has none.
    pub fn representative(&self, x: TermId) -> TermId {
        let Some(same) = self.schema.same_as() else {
            return x;
        };
        let unlabelled = |y: TermId| self.label_in(y, &self.language).is_none();
        self.objects(x, same)
            .chain([x])
            .min_by_key(|y| (unlabelled(*y), *y))
            .unwrap_or(x)
    }

    /// The direct types of an individual: the classes it is asserted to have, with those a
    /// rule concludes of it in profiles beyond `core` (class expressions included).
    pub fn direct_types(&self, id: TermId) -> &[TermId] {
        let e = self.entity(id);
        if self.schema.rl.is_some() {
            &e.direct_types
        } else {
            &e.asserted_types
        }
    }

    /// Where the agent believes things are, and the viewpoint its spatial facts are seen from.
    pub fn space(&self) -> &crate::space::Space {
        &self.space
    }

    /// The number of triples kept as asserted without being reasoned over (restrictions,
    /// annotations, declarations…).
    pub fn plain_count(&self) -> usize {
        self.plain_count
    }

    /// Number of asserted relation facts.
    pub fn asserted_count(&self) -> usize {
        self.asserted_count
    }

    /// Number of visible relation facts (asserted and inferred).
    pub fn visible_count(&self) -> usize {
        self.visible_count
    }

    /// The record of a term (an empty one when the agent knows nothing of it).
    #[inline]
    pub fn entity(&self, id: TermId) -> &Entity {
        self.entities.get(id).unwrap_or(&EMPTY)
    }

    /// Every term with a record, in id order.
    pub fn entities(&self) -> impl Iterator<Item = (TermId, &Entity)> + '_ {
        self.entities.iter()
    }

    /// Every individual, in id order.
    pub fn individuals(&self) -> impl Iterator<Item = TermId> + '_ {
        self.entities
            .iter()
            .filter(|(_, e)| e.individual)
            .map(|(id, _)| id)
    }

    /// True when the agent knows the term as an individual.
    pub fn is_individual(&self, id: TermId) -> bool {
        self.entity(id).individual
    }

    /// All types of an individual (inherited included), sorted.
    #[inline]
    pub fn types(&self, id: TermId) -> &[TermId] {
        &self.entity(id).types
    }

    /// True when the individual has the class (by inference).
    #[inline]
    pub fn has_type(&self, id: TermId, class: TermId) -> bool {
        self.entity(id).types.binary_search(&class).is_ok()
    }

    /// Every individual of a class (by inference), sorted.
    #[inline]
    pub fn instances(&self, class: TermId) -> &[TermId] {
        &self.entity(class).instances
    }

    /// The visible objects of (s, p): facts with p or any of its sub-properties.
    pub fn objects(&self, s: TermId, p: TermId) -> impl Iterator<Item = TermId> + '_ {
        self.entity(s).out_with(p).iter().map(|e| e.o)
    }

    /// The visible subjects of (p, o).
    pub fn subjects(&self, p: TermId, o: TermId) -> impl Iterator<Item = TermId> + '_ {
        let pending = self.pending_inc.get(&o);
        let kept = self
            .entity(o)
            .inc_with(p)
            .iter()
            .filter(move |e| pending.is_none_or(|d| !d.removed.contains(e)));
        let added = pending
            .into_iter()
            .flat_map(move |d| d.added.range((p, TermId(0))..=(p, TermId(u32::MAX))));
        kept.chain(added).map(|e| e.1)
    }

    /// The flags of a fact (0 when the agent does not believe it).
    #[inline]
    pub fn fact_flags(&self, s: TermId, p: TermId, o: TermId) -> u8 {
        self.entity(s).flags(p, o)
    }

    /// True when the agent believes the fact (asserted or inferred).
    #[inline]
    pub fn holds(&self, s: TermId, p: TermId, o: TermId) -> bool {
        self.fact_flags(s, p, o) != 0
    }

    /// Labels of a term.
    pub fn labels(&self, id: TermId) -> &[Label] {
        &self.entity(id).labels
    }

    /// The label of a term in a language (the first one, in sorted order).
    pub fn label_in(&self, id: TermId, lang: &str) -> Option<&str> {
        self.labels(id)
            .iter()
            .find(|l| &*l.lang == lang)
            .map(|l| &*l.text)
    }

    /// The label of a term in the working language.
    pub fn label(&self, id: TermId) -> Option<&str> {
        self.label_in(id, &self.language)
    }

    /// The local name (or lexical form) of a term.
    pub fn name(&self, id: TermId) -> Arc<str> {
        self.terms.display(id)
    }

    /// The term a name stands for in these beliefs (see [`crate::vocab`] for names): among
    /// the terms with that name, the one this agent knows (when several share a local name,
    /// the one this agent has a record of), else the world's only one. `None` when unknown or
    /// ambiguous ([`Snapshot::lookup`] tells which).
    pub fn find(&self, name: &str) -> Option<TermId> {
        self.lookup(name).ok()
    }

    /// [`Snapshot::find`], saying why a name does not resolve.
    pub fn lookup(&self, name: &str) -> Result<TermId, crate::vocab::NameError> {
        use crate::vocab::NameError;
        let all = self.terms.candidates(name);
        match all.as_slice() {
            [] => return Err(NameError::Unknown),
            [one] => return Ok(*one),
            _ => {}
        }
        let known: Vec<TermId> = all.iter().copied().filter(|id| self.knows(*id)).collect();
        match known.as_slice() {
            [one] => Ok(*one),
            _ => {
                let among = if known.is_empty() { &all } else { &known };
                let mut iris: Vec<String> = among
                    .iter()
                    .filter_map(|id| self.terms.iri_of(*id).map(|i| i.to_string()))
                    .collect();
                iris.sort();
                Err(NameError::Ambiguous(iris))
            }
        }
    }

    /// The term a bare name means here, given as its IRI under kbreg's namespace (`:isUnder`
    /// in SPARQL is `http://kbreg.org/onto#isUnder`): that IRI's term when this agent has it,
    /// else the term of this agent with that local name ([`Snapshot::lookup`]), else the IRI's
    /// term in the world, if any.
    pub fn bare_name(&self, iri: &str) -> Result<Option<TermId>, crate::vocab::NameError> {
        let exact = self
            .terms
            .find(&TermData::Iri(iri.into()))
            .filter(|id| self.knows(*id));
        if exact.is_some() {
            return Ok(exact);
        }
        match self.lookup(&crate::vocab::display_name(iri)) {
            Ok(id) => Ok(Some(id)),
            Err(crate::vocab::NameError::Unknown) => {
                Ok(self.terms.find(&TermData::Iri(iri.into())))
            }
            Err(e) => Err(e),
        }
    }

    /// A name that gives this term back through [`Snapshot::find`]: its local name when
    /// that is unambiguous here, else its full IRI (a blank node as `_:label`).
    pub fn unique_name(&self, id: TermId) -> String {
        let shown = self.name(id);
        if self.find(&shown) == Some(id) {
            return shown.to_string();
        }
        self.terms
            .iri_of(id)
            .map_or_else(|| shown.to_string(), |i| i.to_string())
    }

    /// True when these beliefs hold something about the term (a record, a class, a property).
    pub fn knows(&self, id: TermId) -> bool {
        self.entities.get(id).is_some() || self.schema.is_class(id) || self.schema.is_property(id)
    }

    /// True when the term is a literal.
    pub fn is_literal(&self, id: TermId) -> bool {
        matches!(self.terms.get(id), TermData::Literal(_))
    }

    /// The kind of a property.
    pub fn property_kind(&self, p: TermId) -> PropertyKind {
        self.schema.kind(p)
    }
}
