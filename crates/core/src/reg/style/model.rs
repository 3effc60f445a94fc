//! The model of what people say: for each kind of feature in each situation, how often people
//! mention it (a tally), with the property's own tally as a refinement when it was seen.
//!
//! A feature's **keys** go from the general to the specific: its role and situation
//! (`target/*/useful`), its kind (`target/colour/useful`), its property
//! (`target/colour/useful/hasColor`), and for a relation its landmark's class
//! (`relation/part/useful/hasPart/Beard`). Its probability of being said is smoothed down
//! that chain, each level's tally pulling the level above towards what it saw:
//! p₀ = ½, pᵢ = (usedᵢ + β pᵢ₋₁) / (seenᵢ + β). A kind never seen says ½; a property never seen
//! says its kind's. An agent's habits continue the chain from the population's probability,
//! with their own tallies for the same keys (strength α): what this person did, where they
//! did it, else what people do.
//!
//! The population tallies ship with kbreg as data (`crates/core/data/human_model.json`, with
//! the corpora and the command that fitted them); `kbreg fit-human` writes the file again.

use super::features::Feature;
use crate::kb::habits::{Habits, Tally};
use crate::kb::snapshot::Snapshot;
use std::sync::LazyLock;

/// The probability a feature starts from before any tally.
const PRIOR: f64 = 0.5;
/// The weight of the level above in the population's chain.
const BETA: f64 = 1.0;
/// The weight of the population's probability in an agent's chain.
const ALPHA: f64 = 1.0;

/// Where a feature stands in a description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Role {
    /// An attribute of the target.
    Target,
    /// An attribute of a landmark.
    Landmark,
    /// A relation of the target to a landmark.
    Relation,
}

impl Role {
    /// Its name in keys.
    pub fn name(self) -> &'static str {
        match self {
            Role::Target => "target",
            Role::Landmark => "landmark",
            Role::Relation => "relation",
        }
    }
}

/// The keys of a feature (see the module documentation).
pub(crate) fn keys(kb: &Snapshot, role: Role, f: &Feature) -> Vec<String> {
    let head = format!("{}/", role.name());
    let general = format!("{head}*/{}", f.situation.name());
    let kind = format!("{head}{}/{}", f.kind.name(), f.situation.name());
    let property = format!("{kind}/{}", kb.name(f.p));
    let mut out = vec![general, kind, property];
    if let Some(c) = f.class {
        let class = format!("{}/{}", out[2], kb.name(c));
        out.push(class);
    }
    out.iter_mut()
        .for_each(|k| k.retain(|c| !c.is_whitespace()));
    out
}

/// One feature of a description: whether it was said, and its keys.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// The feature's keys, general first.
    pub keys: Vec<String>,
    /// True when the description said it.
    pub used: bool,
}

/// Adds one description's observations to tallies.
pub fn tally(habits: &mut Habits, observations: &[Observation]) {
    for o in observations {
        for k in &o.keys {
            let t = habits.tallies.entry(k.clone()).or_default();
            t.seen += 1.0;
            if o.used {
                t.used += 1.0;
            }
        }
    }
    habits.descriptions += 1;
}

/// Where a model's tallies come from.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Provenance {
    /// The corpora and what of each was counted.
    pub corpora: Vec<String>,
    /// The number of descriptions counted.
    pub descriptions: u64,
    /// The command that wrote the model.
    pub command: String,
    /// How to read it.
    pub note: String,
}

/// The population's model of what people say.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HumanModel {
    /// Where the tallies come from.
    pub provenance: Provenance,
    /// The weight of a preference against a word: people's cost of a property is a word plus
    /// this much of −ln of how often its kind is said (fitted by cross-validation among
    /// [`SPREADS`]; below 1, a preference mostly orders descriptions of as many words).
    #[serde(default = "default_spread")]
    pub spread: f64,
    /// The tallies, by key.
    pub tallies: std::collections::BTreeMap<String, Tally>,
}

/// The preference weights a model's `spread` is chosen among. None above a quarter: with
/// heavier preferences the search under people's costs expands several times the optimal
/// search's nodes (the time budget of the human style is twice the optimal one's).
pub const SPREADS: [f64; 3] = [0.0, 0.125, 0.25];

fn default_spread() -> f64 {
    0.25
}

static SHIPPED: LazyLock<HumanModel> = LazyLock::new(|| {
    serde_json::from_str(include_str!("../../../data/human_model.json"))
        .expect("the shipped human model is valid JSON (checked by its test)")
});

impl HumanModel {
    /// The model kbreg ships (fitted on the bundled corpora; see its provenance).
    pub fn shipped() -> &'static HumanModel {
        &SHIPPED
    }

    /// A model of these tallies.
    pub fn from_habits(habits: Habits, provenance: Provenance) -> HumanModel {
        HumanModel {
            spread: default_spread(),
            provenance: Provenance {
                descriptions: habits.descriptions,
                ..provenance
            },
            tallies: habits.tallies,
        }
    }

    /// The probability that people say a feature of these keys; with `habits`, that this
    /// agent does.
    pub fn probability(&self, keys: &[String], habits: Option<&Habits>) -> f64 {
        let p = chain(&self.tallies, keys, PRIOR, BETA);
        match habits {
            Some(h) => chain(&h.tallies, keys, p, ALPHA),
            None => p,
        }
    }

    /// The model as the JSON file it ships as.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a model serialises") + "\n"
    }
}

fn chain(
    tallies: &std::collections::BTreeMap<String, Tally>,
    keys: &[String],
    start: f64,
    strength: f64,
) -> f64 {
    keys.iter().fold(start, |p, k| match tallies.get(k) {
        Some(t) => (t.used + strength * p) / (t.seen + strength),
        None => p,
    })
}

#[cfg(test)]
mod tests {
    use super::{HumanModel, Observation, tally};
    use crate::kb::habits::Habits;

    fn obs(keys: &[&str], used: bool) -> Observation {
        Observation {
            keys: keys.iter().map(|k| k.to_string()).collect(),
            used,
        }
    }

    #[test]
    fn probabilities_are_smoothed_down_the_chain_of_keys() {
        let mut h = Habits::default();
        // colour said 3 times of 4, size never of 4
        for used in [true, true, true, false] {
            tally(&mut h, &[obs(&["t/*/u", "t/colour/u"], used)]);
        }
        for _ in 0..4 {
            tally(&mut h, &[obs(&["t/*/u", "t/size/u"], false)]);
        }
        let m = HumanModel::from_habits(h, Default::default());
        let p = |keys: &[&str]| {
            m.probability(
                &keys.iter().map(|k| k.to_string()).collect::<Vec<_>>(),
                None,
            )
        };
        let general = (3.0 + 0.5) / (8.0 + 1.0);
        assert!((p(&["t/*/u"]) - general).abs() < 1e-12);
        assert!((p(&["t/*/u", "t/colour/u"]) - (3.0 + general) / 5.0).abs() < 1e-12);
        assert!(p(&["t/*/u", "t/size/u"]) < 0.1);
        // an unseen property says its kind's
        assert_eq!(
            p(&["t/*/u", "t/colour/u", "t/colour/u/hue"]),
            p(&["t/*/u", "t/colour/u"])
        );
        // an agent who never says colour pulls it down
        let mut agent = Habits::default();
        for _ in 0..5 {
            tally(&mut agent, &[obs(&["t/*/u", "t/colour/u"], false)]);
        }
        let keys: Vec<String> = ["t/*/u", "t/colour/u"].map(String::from).to_vec();
        assert!(m.probability(&keys, Some(&agent)) < 0.5);
        assert!(m.probability(&keys, None) > 0.5);
        assert_eq!(agent.descriptions, 5);
    }

    #[test]
    fn the_shipped_model_reads() {
        let m = HumanModel::shipped();
        assert!(m.provenance.descriptions > 0, "{:?}", m.provenance);
        assert!(!m.tallies.is_empty());
    }
}
