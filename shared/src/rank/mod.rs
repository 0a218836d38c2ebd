//! RankSVM (SPEC §4): learns J(μ) = ⟨w, μ⟩ from pairwise preferences.
