//! The criteria F the self-training ES maximises (paper §3.4, §4.1;
//! DESIGN §5, §6), each a function of a candidate's demonstration.
//! PPL's F = J_t + α_t·E_t needs the learned J_t: see
//! `algorithms::ppl`, which builds it on [`ppl`].

use super::archive::{Archive, Archived};
use crate::bvr::{novelty_knn, Mu};
use crate::demonstrator::Demonstration;

/// Init π₁: the robots' mean entropy J₀ (information quantity).
pub fn entropy(d: &Demonstration) -> f64 {
    d.entropy()
}

/// Init π₂ and E_t: the mean over robots of the min Δ to the archive.
pub fn diversity(d: &Demonstration) -> f64 {
    d.e_min()
}

/// Novelty-Search: the mean over robots of the mean Δ to the k nearest
/// archived μ's.
pub fn novelty(d: &Demonstration) -> f64 {
    d.e_knn()
}

/// PPL: J_t + α_t·E_t, from the candidate's J_t.
pub fn ppl(j: f64, alpha: f64, d: &Demonstration) -> f64 {
    j + alpha * d.e_min()
}

/// Novelty of an archived policy from its stored μ's: per robot the mean
/// Δ to the k nearest archived μ's of that robot (itself included), then
/// the mean over robots.
pub fn novelty_archived(archive: &Archive, item: &Archived, k: usize) -> f64 {
    let robots = item.mu.len();
    let total: f64 = (0..robots)
        .map(|a| {
            let others: Vec<Mu> = archive.items().iter().map(|x| x.mu[a].clone()).collect();
            novelty_knn(&item.mu[a], &others, k)
        })
        .sum();
    total / robots.max(1) as f64
}
