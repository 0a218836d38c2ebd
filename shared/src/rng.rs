//! Seeded random streams (DESIGN §11): all randomness comes from ChaCha
//! streams derived from the run seed, one per (run, role, index), so the
//! numbers do not depend on how work is spread over processes or threads.

use rand::SeedableRng;
pub use rand_chacha::ChaCha12Rng as Rng;

/// What a random stream is used for. Each role gets its own stream so that
/// adding draws in one place never shifts the numbers of another. The
/// roles are numbered from 1 in declaration order and every seed depends
/// on those numbers: add new roles at the end only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u64)]
pub enum Role {
    /// The ES's Gaussian perturbations.
    Es = 1,
    /// Random initial policies (PPL w/o init, Novelty's first call).
    Init,
    /// Start positions and headings of the robots, per episode.
    Starts,
    /// Tie breaking in argmaxes.
    Ties,
    /// Seeds of the runs of a sweep.
    Sweep,
    /// The scripted expert's noise (DESIGN §6), index = the noise model,
    /// so each model draws from its own stream.
    Noise,
    /// The ensemble selection's bootstrap resamples (DESIGN §13), index =
    /// the ensemble member.
    Selection,
}

/// SplitMix64 finaliser: a bijective mix of 64 bits.
fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of stream (`run_seed`, `role`, `index`).
///
/// ```
/// use swarm_ppl_shared::rng::{derive_seed, Role};
/// assert_eq!(derive_seed(7, Role::Es, 0), derive_seed(7, Role::Es, 0));
/// assert_ne!(derive_seed(7, Role::Es, 0), derive_seed(7, Role::Es, 1));
/// ```
pub fn derive_seed(run_seed: u64, role: Role, index: u64) -> u64 {
    mix(mix(mix(run_seed) ^ role as u64) ^ index)
}

/// The stream (`run_seed`, `role`, `index`).
pub fn stream(run_seed: u64, role: Role, index: u64) -> Rng {
    Rng::seed_from_u64(derive_seed(run_seed, role, index))
}

/// Seed of run `index` of a batch of `runs` started with `seed` (DESIGN §11).
/// A single run uses `seed` itself, so `run --seed S` reproduces with the
/// seed it was given; the runs of a batch (`run --runs N`, `sweep`, the
/// 2-D RiverSwim experiment) use one derived stream each, so run r of every
/// algorithm gets the same seed (common random numbers).
///
/// ```
/// use swarm_ppl_shared::rng::{derive_seed, run_seed, Role};
/// assert_eq!(run_seed(5, 0, 1), 5);
/// assert_eq!(run_seed(5, 1, 2), derive_seed(5, Role::Sweep, 1));
/// ```
pub fn run_seed(seed: u64, index: usize, runs: usize) -> u64 {
    if runs == 1 {
        seed
    } else {
        derive_seed(seed, Role::Sweep, index as u64)
    }
}

/// Index of the largest value, ties (within 1e-9·max(1,|max|), DESIGN §7)
/// broken uniformly at random from `rng`. NaN never wins; `None` for a
/// slice without a number (empty, or all NaN). An infinite maximum ties
/// only with equal infinities.
///
/// ```
/// use swarm_ppl_shared::rng::{argmax_ties, stream, Role};
/// let mut rng = stream(1, Role::Ties, 0);
/// assert_eq!(argmax_ties(&[1.0, 3.0, 2.0], &mut rng), Some(1));
/// assert_eq!(argmax_ties(&[f64::NAN, 2.0, f64::INFINITY], &mut rng), Some(2));
/// assert_eq!(argmax_ties(&[f64::NAN], &mut rng), None);
/// ```
pub fn argmax_ties(values: &[f64], rng: &mut impl rand::Rng) -> Option<usize> {
    let max = values
        .iter()
        .copied()
        .filter(|v| !v.is_nan())
        .fold(f64::NEG_INFINITY, f64::max);
    if !values.iter().any(|v| !v.is_nan()) {
        return None;
    }
    let tol = if max.is_finite() {
        1e-9 * max.abs().max(1.0)
    } else {
        0.0
    };
    let tied: Vec<usize> = (0..values.len())
        .filter(|&i| values[i] >= max - tol)
        .collect();
    if tied.len() == 1 {
        return Some(tied[0]);
    }
    Some(tied[rng.random_range(0..tied.len())])
}

#[cfg(test)]
mod tests {
    use super::Role;

    /// Every seed depends on these numbers: a role inserted in the middle
    /// would change every result of the project.
    #[test]
    fn roles_keep_their_numbers() {
        let roles = [
            Role::Es,
            Role::Init,
            Role::Starts,
            Role::Ties,
            Role::Sweep,
            Role::Noise,
            Role::Selection,
        ];
        let numbers: Vec<u64> = roles.iter().map(|&r| r as u64).collect();
        assert_eq!(numbers, [1, 2, 3, 4, 5, 6, 7]);
    }
}
