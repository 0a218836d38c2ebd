//! The selection rules other than PPL's (DESIGN §13): what the
//! self-training ES maximises under `aeus` and `ensemble`, and the extra
//! vectors the agents score every candidate under so the orchestrator can
//! compute it.
//!
//! The one-process-per-robot shape holds: the agents keep their μ's; after
//! each refit the learner sends each agent its slices of the rule's extra
//! vectors (`AgentMemory::set_extra`), the agents report ⟨v_a, μ_a⟩ per
//! vector and ‖μ_a‖² with each candidate's scores, and the learner sums
//! them over robots (the interleaved inner products, DESIGN §10) and
//! computes F. Every draw comes from the run's `Role::Selection` streams,
//! so a run is the same on every transport.

use super::super::archive::{interleave, weight_slices, Archived};
use super::super::selection::Selection;
use crate::bvr::Mu;
use crate::demonstrator::Demonstration;
use crate::rank::{fit_within_limit, Fitted, RankModel, RankParams, RankProblem};
use crate::rng::{stream, Rng, Role};
use crate::Result;
use rand_distr::{Distribution, Poisson};

/// One ensemble member: (P) with its own bootstrap multiplicities, and its
/// fit (the warm start of the next one).
pub(super) struct Member {
    problem: RankProblem,
    model: Option<RankModel>,
    rng: Rng,
}

/// What the ES maximises under a rule other than PPL's.
#[allow(private_interfaces)]
pub(super) enum Rule {
    /// K RankSVMs on online-bootstrap resamples of (P)'s pairs.
    Ensemble { members: Vec<Member>, kappa: f64 },
    /// APRIL's AEUS against the best so far, whose stored μ and J_t are
    /// kept here between calls.
    Aeus { best: Option<Best> },
}

/// The best so far as AEUS needs it.
pub(super) struct Best {
    /// J_t(μ*) = ⟨w, μ*⟩ (interleaved).
    j: f64,
    /// ‖μ*‖².
    sq_norm: f64,
    /// ‖w‖² of the current fit.
    w_sq: f64,
    /// The box bound of a pair's dual variable in the current fit.
    c_eff: f64,
}

/// The online bootstrap's multiplicity of one pair (Oza & Russell 2001):
/// a pair is in a resample m ~ Poisson(1) times (rand_distr's sampler).
fn poisson1(rng: &mut Rng) -> usize {
    let one = Poisson::new(1.0).expect("λ = 1 is a valid Poisson rate");
    one.sample(rng) as usize
}

impl Rule {
    /// The rule's state at the start of a run; `None` for PPL's rule.
    pub(super) fn new(selection: Selection, k: usize, kappa: f64, seed: u64) -> Option<Rule> {
        match selection {
            Selection::Ppl => None,
            Selection::Aeus => Some(Rule::Aeus { best: None }),
            Selection::Ensemble => Some(Rule::Ensemble {
                members: (0..k)
                    .map(|i| Member {
                        problem: RankProblem::new(),
                        model: None,
                        rng: stream(seed, Role::Selection, i as u64),
                    })
                    .collect(),
                kappa,
            }),
        }
    }

    /// After the main refit: each ensemble member takes the new item and
    /// each of the main problem's pairs from `from` on, m ~ Poisson(1)
    /// times (appended, so its previous fit is a warm start), and is
    /// refitted warm. AEUS has nothing to fit here.
    pub(super) fn learn(
        &mut self,
        main: &RankProblem,
        from: usize,
        rank: &RankParams,
    ) -> Result<()> {
        let Rule::Ensemble { members, .. } = self else {
            return Ok(());
        };
        let item = main.features.len() - 1;
        for m in members.iter_mut() {
            m.problem
                .push_ranked(main.features[item].clone(), |_| std::cmp::Ordering::Equal);
            for &pair in &main.pairs[from..] {
                for _ in 0..poisson1(&mut m.rng) {
                    m.problem.pairs.push(pair);
                }
            }
            m.model = Some(
                match fit_within_limit(&m.problem, rank, m.model.as_ref())? {
                    Fitted::Converged(model) | Fitted::PassLimit { model, .. } => model,
                },
            );
        }
        Ok(())
    }

    /// Before a self-training phase from the archive's best `best`: the
    /// extra vectors' slices for each of `robots` agents (ensemble: each
    /// member's w; AEUS: μ*, whose ⟨μ*, μ⟩ and ‖μ‖² it needs), and AEUS
    /// keeps what it needs of the best and the fit `model`.
    pub(super) fn extra_vectors(
        &mut self,
        best: &Archived,
        model: Option<&RankModel>,
        robots: usize,
    ) -> Vec<Vec<Vec<f64>>> {
        match self {
            Rule::Ensemble { members, .. } => {
                let mut per_agent = vec![Vec::new(); robots];
                for m in members.iter() {
                    let w = m.model.as_ref().map_or(&[][..], |x| &x.w[..]);
                    for (a, slice) in weight_slices(w, robots).into_iter().enumerate() {
                        per_agent[a].push(slice);
                    }
                }
                per_agent
            }
            Rule::Aeus { best: kept } => {
                let mu = interleave(&best.mu);
                let w = model.map_or(&[][..], |m| &m.w[..]);
                *kept = Some(Best {
                    j: mu.dot(w),
                    sq_norm: sq_norm(&mu),
                    w_sq: w.iter().map(|x| x * x).sum(),
                    c_eff: model.map_or(f64::INFINITY, |m| m.c_effective),
                });
                best.mu.iter().map(|m| vec![dense(m)]).collect()
            }
        }
    }

    /// F of a demonstrated candidate, from its J_t and extra scores.
    pub(super) fn score(&self, d: &Demonstration) -> f64 {
        match self {
            Rule::Ensemble { members, kappa } => {
                mean_plus_sd((0..members.len()).map(|k| d.extra(k)), *kappa)
            }
            Rule::Aeus { best } => match best {
                Some(b) => aeus(b, d.j(), d.extra(0), d.sq_norm()),
                None => d.j(),
            },
        }
    }

    /// F of the parent, the archived best (its interleaved μ `mu`): under
    /// AEUS the candidate is u* itself, so both halves are the current fit
    /// and AEUS(u*) = J_t(u*).
    pub(super) fn score_archived(&self, mu: &Mu) -> f64 {
        match self {
            Rule::Ensemble { members, kappa } => mean_plus_sd(
                members
                    .iter()
                    .map(|m| m.model.as_ref().map_or(0.0, |x| mu.dot(&x.w))),
                *kappa,
            ),
            Rule::Aeus { best } => best.as_ref().map_or(0.0, |b| b.j),
        }
    }
}

fn sq_norm(mu: &Mu) -> f64 {
    mu.entries.iter().map(|&(_, v)| v * v).sum()
}

fn dense(mu: &Mu) -> Vec<f64> {
    let mut v = vec![0.0; mu.support_end()];
    for &(i, x) in &mu.entries {
        v[i as usize] = x;
    }
    v
}

/// mean + κ·sd (the population sd, over the K values).
fn mean_plus_sd(values: impl Iterator<Item = f64>, kappa: f64) -> f64 {
    let v: Vec<f64> = values.collect();
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
    mean + kappa * var.sqrt()
}

/// AEUS(u) (DESIGN §13 "aeus") from J = ⟨w, μ⟩, X = ⟨μ, μ*⟩ and
/// N = ‖μ‖². With d = μ − μ*, each half's ranker is the current fit after
/// one dual coordinate step on its extra pair, warm from the current
/// optimum: w± = w ± β± d, β± = clip((1 ∓ ⟨w, d⟩)/‖d‖², 0, C_eff); each
/// half weighs 1/‖w±‖ (its margin); AEUS is the weighted mean of
/// ⟨w⁺, μ⟩ and ⟨w⁻, μ*⟩.
pub(super) fn aeus(b: &Best, j: f64, x: f64, n: f64) -> f64 {
    let dd = n - 2.0 * x + b.sq_norm;
    if dd <= 1e-12 {
        // μ = μ*: one ranker, max(J, J*) = J*.
        return b.j;
    }
    let wd = j - b.j;
    let beta_plus = ((1.0 - wd) / dd).clamp(0.0, b.c_eff);
    let beta_minus = ((1.0 + wd) / dd).clamp(0.0, b.c_eff);
    let s_plus = j + beta_plus * (n - x);
    let s_minus = b.j + beta_minus * (b.sq_norm - x);
    let n_plus = (b.w_sq + 2.0 * beta_plus * wd + beta_plus * beta_plus * dd)
        .max(0.0)
        .sqrt();
    let n_minus = (b.w_sq - 2.0 * beta_minus * wd + beta_minus * beta_minus * dd)
        .max(0.0)
        .sqrt();
    if n_plus <= 0.0 || n_minus <= 0.0 {
        // A zero ranker has no margin to weigh by: equal weights.
        return 0.5 * (s_plus + s_minus);
    }
    let (p_plus, p_minus) = (1.0 / n_plus, 1.0 / n_minus);
    (p_plus * s_plus + p_minus * s_minus) / (p_plus + p_minus)
}

#[cfg(test)]
mod tests;
