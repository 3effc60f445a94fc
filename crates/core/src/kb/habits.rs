//! What an agent was heard to say, kept beside its beliefs: weighted tallies of how often it
//! mentioned a kind of attribute when it could have, by situation. REG's adapted style reads
//! them (`reg::style`). This module is their record and its text form; no agent keeps one yet,
//! so the adapted style is refused by the service (see `service::convert`).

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
        assert_eq!(Habits::from_text(&h.to_text()), Ok(h));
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
