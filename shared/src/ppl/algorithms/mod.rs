//! The algorithm family of paper §4.1, one file each, behind one dispatch
//! ([`run`], [`run_with`]): [`ppl`] (PPL_BvR and its variants PPL_param, PPL w/o
//! init and the two without exploration), [`expert_only`] and [`novelty`]. Each is written with the
//! learner toolkit ([`super::learner`]) alone.

pub mod expert_only;
pub mod novelty;
pub mod ppl;
mod select;

use super::learner::Learner;
use super::params::Algorithm;
use super::record::{RunObserver, RunResult, RunSpec};
use crate::demonstrator::Demonstrator;
use crate::teacher::Teacher;
use crate::Result;

/// Run `spec` on `demo` with its scripted expert (`spec.expert` under
/// `spec.noise`, asked by `spec.protocol`), reporting each call to
/// `observer`.
pub fn run<D: Demonstrator>(
    demo: &mut D,
    spec: &RunSpec,
    observer: &mut dyn RunObserver,
) -> Result<RunResult> {
    let mut teacher = Teacher::scripted_noisy(spec.expert, spec.noise, spec.seed, spec.protocol);
    run_with(demo, spec, &mut teacher, observer)
}

/// Run `spec` on `demo` asking `teacher` (a fresh one, of `spec.protocol`)
/// at every expert call, reporting each call to `observer`.
pub fn run_with<D: Demonstrator>(
    demo: &mut D,
    spec: &RunSpec,
    teacher: &mut Teacher,
    observer: &mut dyn RunObserver,
) -> Result<RunResult> {
    let selects = !spec.params.selection.is_default();
    if selects && (!spec.algorithm.is_ppl() || spec.algorithm.learns_on_theta()) {
        return Err(crate::Error::input(format!(
            "learning.selection = {:?} chooses among candidates by rankers on μ; {} {}",
            spec.params.selection.name(),
            spec.algorithm.name(),
            if spec.algorithm.is_ppl() {
                "learns J_t on θ"
            } else {
                "has no ranker"
            }
        ))
        .with_hint(
            "use it with ppl-bvr, ppl-noinit or ppl-bvr-no-exploration, \
             or leave learning.selection at \"ppl\" (DESIGN §13)",
        ));
    }
    let mut learner = Learner::new(demo, spec.clone(), teacher, observer);
    match spec.algorithm {
        Algorithm::ExpertOnly => expert_only::run(&mut learner)?,
        Algorithm::Novelty => novelty::run(&mut learner)?,
        Algorithm::PplBvr
        | Algorithm::PplParam
        | Algorithm::PplNoinit
        | Algorithm::PplBvrNoExploration
        | Algorithm::PplParamNoExploration => ppl::run(&mut learner)?,
    }
    Ok(learner.finish())
}
