//! Expert-Only (paper §4.1, DESIGN §6): the same (1+λ)-ES, every candidate
//! shown to the expert and compared with the parent — one expert call per
//! candidate, no self-training.

use super::super::learner::Learner;
use crate::demonstrator::Demonstrator;
use crate::Result;
use std::cmp::Ordering;

/// Call 1 shows a random θ; then every ES candidate is shown and compared
/// with the parent; the best candidate the expert prefers to the parent
/// replaces it (a success for σ). The comparison is the call's verdict
/// from the teacher (under insertion, the one its order implies).
pub fn run<D: Demonstrator>(l: &mut Learner<'_, D>) -> Result<()> {
    let start = vec![l.random_theta()];
    let demos = l.demonstrate(&start)?;
    l.show(&start[0], &demos[0])?;
    l.discard_pending()?;
    // The parent as (θ, archive index): the expert's verdict on a new
    // candidate names archived policies by index.
    let mut parent = (start[0].clone(), 0);
    while l.has_calls_left() {
        let thetas = l.offspring(&parent.0);
        let demos = l.demonstrate(&thetas)?;
        // The best candidate so far the expert preferred: (candidate, archive index).
        let mut winner: Option<(usize, usize)> = None;
        for (k, d) in demos.iter().enumerate() {
            if !l.has_calls_left() {
                break;
            }
            let bar = winner.map_or(parent.1, |(_, at)| at);
            let at = l.calls();
            let verdict = l.show(&thetas[k], d)?;
            if verdict.against[bar] == Ordering::Greater {
                winner = Some((k, at));
            }
        }
        l.adapt_step(winner.is_some());
        if let Some((w, at)) = winner {
            parent = (thetas[w].clone(), at);
        }
        l.discard_pending()?;
    }
    Ok(())
}
