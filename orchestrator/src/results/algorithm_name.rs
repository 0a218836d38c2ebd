//! An algorithm as a results file or directory names it: typed where this
//! build knows the name, carried through as written where it does not.
//!
//! Results outlive builds: a directory may hold runs of an algorithm a
//! newer swarm-ppl added, or be named by hand. Reading such a name must not
//! fail a whole `plot` or `merge`, nor be mistaken for a known algorithm,
//! so the fallback is explicit: [`AlgorithmName::Unknown`] keeps the text
//! (plotted grey, compared and merged as text, written back byte for byte),
//! and [`AlgorithmName::known`] refuses it, naming it, where the algorithm
//! must be run. On disk both are the bare name, as before.

use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::cmp::Ordering;
use swarm_ppl_shared::ppl::Algorithm;

/// An algorithm's name in a results file or directory.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum AlgorithmName {
    /// An algorithm this build runs.
    Known(Algorithm),
    /// A name this build does not know (a newer build's algorithm, a
    /// directory named otherwise), as written.
    Unknown(String),
}

impl AlgorithmName {
    /// The name as written on disk.
    pub fn as_str(&self) -> &str {
        match self {
            AlgorithmName::Known(a) => a.name(),
            AlgorithmName::Unknown(name) => name,
        }
    }

    /// The algorithm, or an input error naming the unknown name and what
    /// this build accepts.
    pub fn known(&self) -> swarm_ppl_shared::Result<Algorithm> {
        match self {
            AlgorithmName::Known(a) => Ok(*a),
            AlgorithmName::Unknown(name) => Err(swarm_ppl_shared::Error::input(format!(
                "algorithm {name:?} is not one this build runs (accepted: {})",
                Algorithm::ALL.map(Algorithm::name).join(", ")
            ))
            .with_hint("a newer swarm-ppl may have written it: use that build")),
        }
    }
}

impl From<Algorithm> for AlgorithmName {
    fn from(a: Algorithm) -> Self {
        AlgorithmName::Known(a)
    }
}

impl From<&str> for AlgorithmName {
    fn from(name: &str) -> Self {
        Algorithm::parse(name).map_or_else(|| AlgorithmName::Unknown(name.to_string()), Self::Known)
    }
}

impl PartialEq<Algorithm> for AlgorithmName {
    fn eq(&self, other: &Algorithm) -> bool {
        *self == AlgorithmName::Known(*other)
    }
}

/// Ordered by the name as written, as directories list.
impl Ord for AlgorithmName {
    fn cmp(&self, other: &Self) -> Ordering {
        self.as_str().cmp(other.as_str())
    }
}

impl PartialOrd for AlgorithmName {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl std::fmt::Display for AlgorithmName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for AlgorithmName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for AlgorithmName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Ok(AlgorithmName::from(name.as_str()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_names_are_typed_and_unknown_ones_kept_as_written() {
        for a in Algorithm::ALL {
            let name: AlgorithmName = serde_json::from_str(&format!("\"{a}\"")).unwrap();
            assert_eq!(name, a);
            assert_eq!(serde_json::to_string(&name).unwrap(), format!("\"{a}\""));
        }
        let newer: AlgorithmName = serde_json::from_str("\"ppl-next\"").unwrap();
        assert_eq!(newer, AlgorithmName::Unknown("ppl-next".into()));
        assert_eq!(serde_json::to_string(&newer).unwrap(), "\"ppl-next\"");
        let e = newer.known().unwrap_err();
        assert_eq!(e.kind(), swarm_ppl_shared::ErrorKind::Input);
        assert!(
            e.message()
                .contains("\"ppl-next\" is not one this build runs"),
            "{e}"
        );
        let mut names = [
            newer,
            Algorithm::ExpertOnly.into(),
            Algorithm::PplBvr.into(),
        ];
        names.sort();
        let sorted: Vec<&str> = names.iter().map(AlgorithmName::as_str).collect();
        assert_eq!(sorted, ["expert-only", "ppl-bvr", "ppl-next"]);
    }
}
