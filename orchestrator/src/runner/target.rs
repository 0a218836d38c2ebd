//! What `run TARGET` runs, parsed once from the command line.

use std::path::PathBuf;

/// The target of `run`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RunTarget {
    /// A robot scenario file.
    Scenario(PathBuf),
    /// The built-in 2-D RiverSwim experiment (DESIGN §7).
    RiverSwim2d,
}

impl RunTarget {
    /// The word that names the 2-D RiverSwim (a file of that name is
    /// reached as `./riverswim2d`).
    pub const RIVERSWIM2D: &'static str = "riverswim2d";
}

impl std::str::FromStr for RunTarget {
    type Err = std::convert::Infallible;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(if s == Self::RIVERSWIM2D {
            RunTarget::RiverSwim2d
        } else {
            RunTarget::Scenario(PathBuf::from(s))
        })
    }
}
