//! PPL (paper §3, DESIGN §5) and its two variants of paper §4.1:
//!
//! - **PPL_BvR**: π₁ = the ES on entropy, π₂ = the ES on Δ to π₁; then each
//!   iteration self-trains n_g ES iterations on F = J_t + α_t·E_t from the
//!   archive's best, shows the result, refits J_t on μ, updates α.
//! - **PPL_param**: the same, with J_t learned on θ instead of μ.
//! - **PPL w/o init**: PPL_BvR from two uniformly random policies.
//! - **PPL_BvR / PPL_param without exploration** (paper Fig. 4 right): the
//!   same with α ≡ 0, so F = J_t (DESIGN §6).
//!
//! `learning.selection` swaps F for another rule (DESIGN §13, `select`):
//! APRIL's AEUS or an ensemble's mean + κ·sd; the rest is the same.

use super::super::alpha::AlphaSchedule;
use super::super::archive::{interleave, weight_slices, Archived, Verdict};
use super::super::fitness;
use super::super::learner::{Held, Learned, Learner};
use super::super::params::Algorithm;
use super::select::Rule;
use crate::bvr::Mu;
use crate::demonstrator::{Demonstration, Demonstrator};
use crate::es::Es;
use crate::rank::{fit_within_limit, Fitted, RankModel, RankParams, RankProblem};
use crate::Result;
use std::time::Instant;

/// What PPL learns from the expert: the RankSVM J_t on the archive's
/// preorder, and α_t.
struct Preferences {
    problem: RankProblem,
    model: Option<RankModel>,
    alpha: AlphaSchedule,
    rank: RankParams,
    /// PPL_param: J_t is learned on θ, not on the robots' μ's.
    on_theta: bool,
    /// The selection rule when it is not PPL's (DESIGN §13).
    rule: Option<Rule>,
}

impl Preferences {
    fn feature(&self, theta: &[f64], mu: &[Mu]) -> Mu {
        if self.on_theta {
            Mu::from_dense(theta)
        } else {
            interleave(mu)
        }
    }

    /// J_t of a candidate: the agents' Σ_a ⟨w_a, μ_a⟩, or ⟨w, θ⟩ for
    /// PPL_param (0 before the first fit).
    fn j(&self, theta: &[f64], d: &Demonstration) -> f64 {
        if self.on_theta {
            self.model
                .as_ref()
                .map_or(0.0, |m| Mu::from_dense(theta).dot(&m.w))
        } else {
            d.j()
        }
    }

    /// J_t of an archived policy from its stored μ (or θ).
    fn j_archived(&self, item: &Archived) -> f64 {
        let Some(model) = &self.model else { return 0.0 };
        self.feature(&item.theta, &item.mu).dot(&model.w)
    }

    /// Add the new policy's pairs to (P), refit warm, hand each robot its
    /// weight slice (unless J_t is on θ).
    fn learn<D: Demonstrator>(
        &mut self,
        demo: &mut D,
        item: &Archived,
        verdict: &Verdict,
    ) -> Result<Learned> {
        let t0 = Instant::now();
        let feature = self.feature(&item.theta, &item.mu);
        let from = self.problem.pairs.len();
        self.problem.push_ranked(feature, |k| verdict.against[k]);
        let (model, fit_at_pass_limit) =
            match fit_within_limit(&self.problem, &self.rank, self.model.as_ref())? {
                Fitted::Converged(model) => (model, false),
                Fitted::PassLimit { model, .. } => (model, true),
            };
        if !self.on_theta {
            let slices = weight_slices(&model.w, demo.robots());
            demo.memory().set_weights(&slices)?;
        }
        if let Some(rule) = &mut self.rule {
            rule.learn(&self.problem, from, &self.rank)?;
        }
        let fit_objective = Some(model.objective);
        self.model = Some(model);
        Ok(Learned {
            alpha: Some(self.alpha.alpha),
            fit_objective,
            pairs: self.problem.pairs.len(),
            fit_at_pass_limit,
            fit_seconds: t0.elapsed().as_secs_f64(),
        })
    }
}

/// Run PPL_BvR, PPL_param or PPL w/o init on `l` until its budget is
/// spent, or until the self-training ES diverges (the calls made are kept).
pub fn run<D: Demonstrator>(l: &mut Learner<'_, D>) -> Result<()> {
    let params = l.spec().params;
    let mut prefs = Preferences {
        problem: RankProblem::new(),
        model: None,
        alpha: AlphaSchedule::new(&params, l.spec().algorithm.explores()),
        rank: RankParams {
            c: params.c,
            convention: params.c_convention,
            interior_after: params.rank_interior_after,
            ..RankParams::default()
        },
        on_theta: l.spec().algorithm.learns_on_theta(),
        rule: Rule::new(
            params.selection,
            params.ensemble_k,
            params.ensemble_kappa,
            l.spec().seed,
        ),
    };
    initialise(l, &mut prefs)?;
    while l.has_calls_left() {
        if let Err(e) = iterate(l, &mut prefs) {
            if !l.diverged() {
                return Err(e);
            }
            break;
        }
    }
    Ok(())
}

/// Show a policy and learn from it.
fn show<D: Demonstrator>(
    l: &mut Learner<'_, D>,
    prefs: &mut Preferences,
    theta: &[f64],
    d: &Demonstration,
) -> Result<Verdict> {
    let alpha = Some(prefs.alpha.alpha);
    l.show_learning(theta, d, alpha, |demo, item, verdict| {
        prefs.learn(demo, item, verdict)
    })
}

/// π₁ and π₂ (DESIGN §5): the entropy ES then the diversity ES, each from
/// a random θ with a fresh ES; or, w/o init, two random θ.
fn initialise<D: Demonstrator>(l: &mut Learner<'_, D>, prefs: &mut Preferences) -> Result<()> {
    if l.spec().algorithm == Algorithm::PplNoinit {
        let thetas = vec![l.random_theta(), l.random_theta()];
        let demos = l.demonstrate(&thetas)?;
        for (theta, d) in thetas.iter().zip(&demos) {
            if l.has_calls_left() {
                show(l, prefs, theta, d)?;
            }
        }
        return l.discard_pending();
    }
    let criteria: [fn(&Demonstration) -> f64; 2] = [fitness::entropy, fitness::diversity];
    for criterion in criteria {
        if !l.has_calls_left() {
            break;
        }
        let start = Held::unscored(l.random_theta());
        let mut es = Es::new(l.spec().params.es);
        let generations = l.spec().params.init_generations;
        let chosen = l.evolve_with(&mut es, start, generations, &|_, d| criterion(d))?;
        let d = chosen.demo.as_ref().expect("an evolved policy has a demo");
        show(l, prefs, &chosen.theta, d)?;
        l.discard_pending()?;
    }
    Ok(())
}

/// One PPL iteration: self-train from the archive's best, show, learn, α.
fn iterate<D: Demonstrator>(l: &mut Learner<'_, D>, prefs: &mut Preferences) -> Result<()> {
    let best = l.best().expect("PPL starts with two shown policies");
    let parent = l.archive().items()[best].clone();
    let generations = l.spec().params.generations;
    let chosen = if let Some(rule) = &mut prefs.rule {
        let slices = rule.extra_vectors(&parent, prefs.model.as_ref(), l.robots());
        l.set_extra(&slices)?;
        let rule: &Rule = rule;
        let start = Held::archived(&parent, rule.score_archived(&interleave(&parent.mu)));
        l.evolve(start, generations, &|_, d| rule.score(d))?
    } else {
        // An archived μ has E_t = −1 (Prop. 1: Δ(μ, μ) = −1).
        let start = Held::archived(&parent, prefs.j_archived(&parent) - prefs.alpha.alpha);
        let p: &Preferences = prefs;
        l.evolve(start, generations, &|theta, d| {
            fitness::ppl(p.j(theta, d), p.alpha.alpha, d)
        })?
    };
    let d = chosen.demo.expect("evolve shows a demonstrated policy");
    let verdict = show(l, prefs, &chosen.theta, &d)?;
    prefs.alpha.update(&verdict);
    l.set_last_alpha(prefs.alpha.alpha);
    l.discard_pending()
}
