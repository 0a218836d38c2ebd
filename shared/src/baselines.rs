//! The baselines of the paper (§4.1, DESIGN §6) beside PPL_BvR:
//!
//! - **PPL_param** and **PPL w/o init** are PPL with another feature space
//!   or another start; they live in the PPL loop ([`crate::ppl`]) and are
//!   selected by [`Algorithm`](crate::ppl::Algorithm).
//! - **Expert-Only** ([`expert_only`]): the same ES, every candidate ranked
//!   by the expert against the parent — one expert call per candidate.
//! - **Novelty-Search** ([`novelty_search`]): the ES on the mean Δ to the k
//!   nearest archived policies only; each pick is shown to the expert only
//!   to record its true return.

use crate::demonstrator::Demonstrator;
use crate::policy::random_theta;
use crate::ppl::learner::{Criterion, Held, Learner};
use crate::Result;
use std::cmp::Ordering;

/// Expert-Only: call 1 shows a random θ; then every ES candidate is shown
/// and compared with the parent; the best candidate the expert prefers to
/// the parent replaces it (a success for σ).
pub fn expert_only<D: Demonstrator>(l: &mut Learner<'_, D>) -> Result<()> {
    let queries = l.spec.queries;
    let start = vec![random_theta(&mut l.rng_init)];
    let demos = l.demo.demonstrate(&start)?;
    l.show(&start[0], &demos[0])?;
    l.demo.discard_pending()?;
    // The parent as (θ, archive index): the expert's verdicts on a new
    // candidate name archived policies by index.
    let mut parent = (start[0].clone(), 0);
    while l.calls() < queries {
        let thetas = l.es.offspring(&parent.0, &mut l.rng_es);
        let demos = l.demo.demonstrate(&thetas)?;
        let mut winner: Option<(usize, usize)> = None;
        for (k, d) in demos.iter().enumerate() {
            if l.calls() >= queries {
                break;
            }
            let bar = winner.map_or(parent.1, |(_, at)| at);
            let at = l.calls();
            let verdict = l.show(&thetas[k], d)?;
            if verdict.against[bar] == Ordering::Greater {
                winner = Some((k, at));
            }
        }
        l.es.update(winner.is_some());
        if let Some((w, at)) = winner {
            parent = (thetas[w].clone(), at);
        }
        l.demo.discard_pending()?;
    }
    Ok(())
}

/// Novelty-Search: call 1 shows a random θ; each later call self-trains
/// n_g ES iterations on novelty from the last shown policy and shows the
/// result.
pub fn novelty_search<D: Demonstrator>(l: &mut Learner<'_, D>) -> Result<()> {
    let queries = l.spec.queries;
    let start = vec![random_theta(&mut l.rng_init)];
    let demos = l.demo.demonstrate(&start)?;
    l.show(&start[0], &demos[0])?;
    l.demo.discard_pending()?;
    while l.calls() < queries {
        let last = l.archive.items().last().expect("one call shown").clone();
        let held = Held {
            fitness: l.novelty_archived(&last),
            theta: last.theta,
            demo: None,
        };
        let mut es = l.es;
        let chosen = l.evolve(&mut es, held, l.spec.params.generations, Criterion::Novelty)?;
        l.es = es;
        l.show(
            &chosen.theta,
            chosen
                .demo
                .as_ref()
                .expect("evolve shows a demonstrated policy"),
        )?;
        l.demo.discard_pending()?;
    }
    Ok(())
}
