//! Expert-Only (paper §4.1, DESIGN §6): the same (1+λ)-ES with the expert
//! as its only fitness, no self-training. How its calls are counted is the
//! scenario's `expert.counting` (DESIGN §6 "Expert-Only's counting"):
//! one call per candidate (the default), or one per ES iteration.

use super::super::learner::Learner;
use crate::demonstrator::Demonstrator;
use crate::teacher::{Counting, Shown};
use crate::Result;
use std::cmp::Ordering;

/// Call 1 shows a random θ; then each ES iteration's candidates are judged
/// against the parent, as `spec.counting` says, and σ adapts once per
/// iteration on "a candidate beat the parent" (the 1/5th rule).
pub fn run<D: Demonstrator>(l: &mut Learner<'_, D>) -> Result<()> {
    let start = vec![l.random_theta()];
    let demos = l.demonstrate(&start)?;
    l.show(&start[0], &demos[0])?;
    l.discard_pending()?;
    // The parent as (θ, archive index): the expert's verdict on a new
    // candidate names archived policies by index.
    let mut parent = (start[0].clone(), 0);
    let counting = l.spec().counting;
    while l.has_calls_left() {
        let thetas = l.offspring(&parent.0);
        let demos = l.demonstrate(&thetas)?;
        let it = Iteration {
            parent: parent.1,
            thetas: &thetas,
            demos: &demos,
        };
        let winner = match counting {
            Counting::PerCandidate => per_candidate(l, &it)?,
            Counting::PerIteration => per_iteration(l, &it)?,
        };
        l.adapt_step(winner.is_some());
        if let Some((w, at)) = winner {
            parent = (thetas[w].clone(), at);
        }
        l.discard_pending()?;
    }
    Ok(())
}

/// The new parent of one iteration, if a candidate beat the old one:
/// (candidate, archive index).
type Winner = Option<(usize, usize)>;

/// One ES iteration to judge: the parent's archive index and the λ
/// candidates with their demonstrations.
struct Iteration<'a> {
    parent: usize,
    thetas: &'a [Vec<f64>],
    demos: &'a [crate::demonstrator::Demonstration],
}

/// Every candidate is shown (one call each, while calls are left) and
/// compared with the parent; the best candidate the expert preferred to
/// the parent — each later one compared with the winner so far — wins.
/// The comparison is the call's verdict from the teacher (under insertion,
/// the one its order implies).
fn per_candidate<D: Demonstrator>(l: &mut Learner<'_, D>, it: &Iteration<'_>) -> Result<Winner> {
    let mut winner: Winner = None;
    for (k, d) in it.demos.iter().enumerate() {
        if !l.has_calls_left() {
            break;
        }
        let bar = winner.map_or(it.parent, |(_, at)| at);
        let at = l.calls();
        let verdict = l.show(&it.thetas[k], d)?;
        if verdict.against[bar] == Ordering::Greater {
            winner = Some((k, at));
        }
    }
    Ok(winner)
}

/// One call: the expert ranks the λ candidates ([`crate::teacher::Teacher::choose`]),
/// the one it puts first is shown (archived, and its true return is the
/// call's row) and wins if the call's verdict prefers it to the parent.
/// When the parent stays best the call is spent all the same.
fn per_iteration<D: Demonstrator>(l: &mut Learner<'_, D>, it: &Iteration<'_>) -> Result<Winner> {
    let call = l.calls() + 1;
    let candidates: Vec<Shown<'_>> = it
        .thetas
        .iter()
        .zip(it.demos)
        .map(|(theta, d)| Shown {
            call,
            theta,
            episode: d.episode,
            outcome: d.outcome,
        })
        .collect();
    let k = l.choose(&candidates)?;
    let at = l.calls();
    let verdict = l.show(&it.thetas[k], &it.demos[k])?;
    Ok((verdict.against[it.parent] == Ordering::Greater).then_some((k, at)))
}
