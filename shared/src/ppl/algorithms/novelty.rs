//! Novelty-Search (paper §4.1, DESIGN §6): the (1+λ)-ES on novelty alone —
//! the mean Δ to the k nearest archived policies; each pick is shown to the
//! expert only to record its true return.

use super::super::fitness;
use super::super::learner::{Held, Learner};
use crate::demonstrator::Demonstrator;
use crate::Result;

/// Call 1 shows a random θ; each later call self-trains n_g ES iterations
/// on novelty from the last shown policy and shows the result.
pub fn run<D: Demonstrator>(l: &mut Learner<'_, D>) -> Result<()> {
    let start = vec![l.random_theta()];
    let demos = l.demonstrate(&start)?;
    l.show(&start[0], &demos[0])?;
    l.discard_pending()?;
    let k = l.spec().params.knn as usize;
    let generations = l.spec().params.generations;
    while l.has_calls_left() {
        let last = l.archive().items().last().expect("one call shown");
        let parent = Held::archived(last, fitness::novelty_archived(l.archive(), last, k));
        let chosen = l.evolve(parent, generations, &|_, d| fitness::novelty(d))?;
        let d = chosen
            .demo
            .as_ref()
            .expect("evolve shows a demonstrated policy");
        l.show(&chosen.theta, d)?;
        l.discard_pending()?;
    }
    Ok(())
}
