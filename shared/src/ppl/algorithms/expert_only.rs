//! Expert-Only (paper §4.1, DESIGN §6): the same (1+λ)-ES, every candidate
//! shown to the expert and compared with the parent — one expert call per
//! candidate, no self-training.

use super::super::learner::Learner;
use crate::demonstrator::Demonstrator;
use crate::Result;
use std::cmp::Ordering;

/// Call 1 shows a random θ; then every ES candidate is shown and compared
/// with the parent; the best candidate the expert prefers to the parent
/// replaces it (a success for σ).
pub fn run<D: Demonstrator>(l: &mut Learner<'_, D>) -> Result<()> {
    let start = vec![l.random_theta()];
    let demos = l.demonstrate(&start)?;
    l.show(&start[0], &demos[0])?;
    l.discard_pending()?;
    let mut parent = (start[0].clone(), demos[0].outcome);
    while l.has_calls_left() {
        let thetas = l.offspring(&parent.0);
        let demos = l.demonstrate(&thetas)?;
        let mut winner: Option<usize> = None;
        for (k, d) in demos.iter().enumerate() {
            if !l.has_calls_left() {
                break;
            }
            l.show(&thetas[k], d)?;
            let bar = winner.map_or(&parent.1, |w| &demos[w].outcome);
            if l.spec().expert.compare(&d.outcome, bar) == Ordering::Greater {
                winner = Some(k);
            }
        }
        l.adapt_step(winner.is_some());
        if let Some(w) = winner {
            parent = (thetas[w].clone(), demos[w].outcome);
        }
        l.discard_pending()?;
    }
    Ok(())
}
