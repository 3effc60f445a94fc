//! What an agent was heard to say, kept beside its beliefs: weighted tallies of how often it
//! mentioned a kind of attribute when it could have, by situation. REG's adapted style reads
//! them (`reg::style`). Every snapshot holds its agent's habits; a write that learns from a
//! description ([`crate::Agent::learn`]) is journaled like a write of beliefs, as the tallies
//! it changed ([`Habits::changes_from`]), so they survive restarts and travel with forks.

use std::collections::BTreeMap;

/// How often something was said when it could have been (weighted counts).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tally {
    /// Times it was said.
    pub used: f64,
    /// Times it could have been said.
    pub seen: f64,
}

/// An agent's habits: tallies by key (the keys are REG's: `target/colour/useful`…).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Habits {
    /// Key → tally.
    pub tallies: BTreeMap<String, Tally>,
    /// Descriptions learned from.
    pub descriptions: u64,
}

/// Tally values past this are refused when read back: every count is finite and non-negative.
const MAX_COUNT: f64 = 1e12;

impl Habits {
    /// Adds another's tallies to these.
    pub fn add(&mut self, other: &Habits) {
        for (k, t) in &other.tallies {
            let mine = self.tallies.entry(k.clone()).or_default();
            mine.used += t.used;
            mine.seen += t.seen;
        }
        self.descriptions += other.descriptions;
    }

    /// What turns `base` into these habits: every tally that differs, at its value here (a
    /// tally `base` has and these lack at 0 of 0, which [`Habits::apply_changes`] drops), and
    /// this count of descriptions. Small when these are `base` plus one description.
    pub fn changes_from(&self, base: &Habits) -> Habits {
        let mut tallies: BTreeMap<String, Tally> = self
            .tallies
            .iter()
            .filter(|(k, t)| base.tallies.get(*k) != Some(t))
            .map(|(k, t)| (k.clone(), *t))
            .collect();
        for k in base.tallies.keys() {
            if !self.tallies.contains_key(k) {
                tallies.insert(k.clone(), Tally::default());
            }
        }
        Habits {
            tallies,
            descriptions: self.descriptions,
        }
    }

    /// Applies [`Habits::changes_from`]'s result: each tally set to its value there (one of
    /// 0 of 0 removed: it tells nothing), the count of descriptions replaced.
    pub fn apply_changes(&mut self, changes: &Habits) {
        for (k, t) in &changes.tallies {
            if t.seen == 0.0 && t.used == 0.0 {
                self.tallies.remove(k);
            } else {
                self.tallies.insert(k.clone(), *t);
            }
        }
        self.descriptions = changes.descriptions;
    }

    /// True when nothing was learned.
    pub fn is_empty(&self) -> bool {
        self.descriptions == 0 && self.tallies.is_empty()
    }

    /// The habits as one line of text per tally (`key used seen`) after a first line
    /// `descriptions N`: what a journal stores. Keys never hold white space.
    pub fn to_text(&self) -> String {
        let mut out = format!("descriptions {}\n", self.descriptions);
        for (k, t) in &self.tallies {
            out.push_str(&format!("{k} {} {}\n", t.used, t.seen));
        }
        out
    }

    /// Reads [`Habits::to_text`]'s format back; the error names the bad line.
    pub fn from_text(text: &str) -> Result<Habits, String> {
        let mut lines = text.lines();
        let first = lines.next().unwrap_or_default();
        let descriptions = first
            .strip_prefix("descriptions ")
            .and_then(|n| n.parse().ok())
            .ok_or_else(|| format!("habits: line 1 is not `descriptions N`: {first:?}"))?;
        let mut tallies = BTreeMap::new();
        for (i, line) in lines.enumerate() {
            let bad = || format!("habits: line {} is not `key used seen`: {line:?}", i + 2);
            let mut parts = line.split(' ');
            let (Some(key), Some(used), Some(seen), None) =
                (parts.next(), parts.next(), parts.next(), parts.next())
            else {
                return Err(bad());
            };
            let count = |s: &str| {
                s.parse::<f64>()
                    .ok()
                    .filter(|x| (0.0..=MAX_COUNT).contains(x))
            };
            let (Some(used), Some(seen)) = (count(used), count(seen)) else {
                return Err(bad());
            };
            if key.is_empty() || used > seen * (1.0 + 1e-9) {
                return Err(bad());
            }
            tallies.insert(key.to_string(), Tally { used, seen });
        }
        Ok(Habits {
            tallies,
            descriptions,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::{Habits, Tally};

    #[test]
    fn habits_read_back_what_they_write_and_refuse_bad_lines() {
        let mut h = Habits {
            descriptions: 3,
            ..Habits::default()
        };
        h.tallies.insert(
            "target/colour/useful".into(),
            Tally {
                used: 2.5,
                seen: 3.0,
            },
        );
        h.tallies.insert(
            "relation/vertical/useful/isOnTopOf".into(),
            Tally {
                used: 0.0,
                seen: 1.0,
            },
        );
        assert_eq!(Habits::from_text(&h.to_text()), Ok(h.clone()));
        // what changed from one state to the next is enough to get there
        let mut next = h.clone();
        next.add(&Habits {
            descriptions: 1,
            tallies: [(
                "target/size/useful".to_string(),
                Tally {
                    used: 1.0,
                    seen: 1.0,
                },
            )]
            .into(),
        });
        next.tallies.remove("relation/vertical/useful/isOnTopOf");
        let changes = next.changes_from(&h);
        assert_eq!(changes.tallies.len(), 2, "{changes:?}");
        let mut replayed = h.clone();
        replayed.apply_changes(&Habits::from_text(&changes.to_text()).unwrap());
        assert_eq!(replayed, next);
        assert!(h.changes_from(&h).tallies.is_empty());
        assert_eq!(Habits::from_text("descriptions 0\n"), Ok(Habits::default()));
        for bad in [
            "",
            "descriptions x\n",
            "descriptions 1\nkey 1\n",
            "descriptions 1\nkey 2 1\n",
            "descriptions 1\nkey -1 1\n",
            "descriptions 1\nkey NaN 1\n",
            "descriptions 1\nkey 1 inf\n",
        ] {
            assert!(Habits::from_text(bad).is_err(), "{bad:?}");
        }
    }
}
