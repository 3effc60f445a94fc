//! The properties a person never says, left out of REG by default (a request that names
//! one among its usable properties gets it back; a hearer's costs change the rest as ever):
//!
//! - the plumbing of geometry: poses, shapes, RGB values and the links to them, KnowRob 1
//!   perceptions, matrices and sizes ([`crate::space::Space::is_plumbing`]), in beliefs that
//!   hold geometry; what they say is said by the spatial facts derived from them ("left
//!   of", "on", "red", "big");
//! - the most general relations of DUL (`associatedWith`) and its descriptions-and-situations
//!   plumbing (`hasQuality`, `classifies`, `isDescribedBy`, `hasSetting`…): true of
//!   everything, said by nobody;
//! - robot-model and map bookkeeping: URDF joints and links (`hasJoint`, `hasChildLink`,
//!   `minJointValue`…, every property of the URDF ontology), KnowRob's joint links
//!   (`connectedTo`, `prismaticallyConnectedTo`, `hingedTo`), map membership and identifiers
//!   (`describedInMap`, `urdfName`, `frameName`).
//!
//! Properties are matched by local name, as kbreg matches every bare name: the same words
//! in another namespace are as unsayable.

use crate::kb::snapshot::Snapshot;
use crate::space::Space;
use crate::vocab::TermId;

/// DUL's most general relations and its plumbing.
const GENERAL: &[&str] = &[
    "associatedWith",
    "hasQuality",
    "isQualityOf",
    "isRegionFor",
    "classifies",
    "isClassifiedBy",
    "describes",
    "isDescribedBy",
    "defines",
    "isDefinedIn",
    "hasSetting",
    "isSettingFor",
    "sameSettingAs",
    "expresses",
    "isExpressedBy",
    "concretelyExpresses",
    "isConcretelyExpressedBy",
    "realizes",
    "isRealizedBy",
    "isAbout",
    "isReferenceOf",
    "satisfies",
    "isSatisfiedBy",
    "usesConcept",
    "isConceptUsedIn",
    "characterizes",
    "isCharacterizedBy",
    "conceptualizes",
    "isConceptualizedBy",
    "isRelatedToConcept",
    "isRelatedToDescription",
    "hasConstituent",
    "isConstituentOf",
    "coparticipatesWith",
    "hasDataValue",
    "hasRegionDataValue",
    "hasParameterDataValue",
];

/// Map and robot-model bookkeeping.
const BOOKKEEPING: &[&str] = &[
    "describedInMap",
    "urdfName",
    "frameName",
    "pathToCadModel",
    "connectedTo",
    "prismaticallyConnectedTo",
    "hingedTo",
    "turnRadius",
];

/// True when a person would never say `p` (see the module doc).
pub(crate) fn is_unsayable(kb: &Snapshot, p: TermId) -> bool {
    let name = kb.name(p);
    // the geometry's names are plumbing only where geometry is read through them (the
    // perception demo's `hasShape round` is said)
    let plumbing = || !kb.space().is_empty() && Space::is_plumbing(kb, p);
    if GENERAL.contains(&&*name) || BOOKKEEPING.contains(&&*name) || plumbing() {
        return true;
    }
    if kb
        .terms()
        .iri_of(p)
        .is_some_and(|iri| iri.contains("/urdf.owl#"))
    {
        return true;
    }
    names_model_parts(&name)
}

/// True when a name is of the joints and links of a robot model or an articulated map
/// (`hasJoint`, `minJointValue`, `PrismaticJoint`, `hasChildLink`): properties so named are
/// never said, nor classes so named given a word of their name.
pub(crate) fn names_model_parts(name: &str) -> bool {
    super::phrases::split_camel(name)
        .iter()
        .any(|w| w == "joint" || w == "link" || w == "urdf")
}
