//! The PPL loop over any [`Demonstrator`] (paper §3, DESIGN §5).
//!
//! One iteration: self-train (n_g ES iterations on F = J_t + α_t·E_t, no
//! expert), show the chosen policy, let the expert rank it against the
//! archive, refit the RankSVM on every pairwise preference, hand each
//! robot its weight slice, update α.

use super::archive::{archived, interleave, weight_slices, Archive, Archived, Verdict};
use super::{Algorithm, AlphaSchedule, PplParams};
use crate::bvr::{novelty_knn, Mu};
use crate::demonstrator::{Demonstration, Demonstrator};
use crate::es::Es;
use crate::expert::Expert;
use crate::policy::random_theta;
use crate::rank::{fit_within_limit, Fitted, RankModel, RankParams, RankProblem};
use crate::rng::{argmax_ties, stream, Rng, Role};
use crate::teacher::{Protocol, Teacher};
use crate::{Error, ErrorKind, Result};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Everything that fixes a run's numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Which algorithm.
    pub algorithm: Algorithm,
    /// Learning parameters.
    pub params: PplParams,
    /// Expert calls in the run (policies shown, initial ones included).
    pub queries: usize,
    /// The run seed; every random stream derives from it.
    pub seed: u64,
    /// The scripted expert.
    pub expert: Expert,
    /// How the expert is asked (the scenario's `expert.protocol`).
    #[serde(default)]
    pub protocol: Protocol,
}

/// One row of a run's trace: one expert call.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CallRecord {
    /// Expert call number (1-based).
    pub call: usize,
    /// True return of the policy shown at this call.
    pub true_return: f64,
    /// Best true return shown so far.
    pub best_so_far: f64,
    /// α_t after this call (PPL variants only).
    pub alpha: Option<f64>,
    /// σ of the ES after this call.
    pub sigma: f64,
    /// States in the robots' tables (summed over robots).
    pub bvr_states: u64,
    /// Robot-steps simulated since the run began.
    pub robot_steps: u64,
    /// Objective of (P) after the refit (PPL variants only).
    pub fit_objective: Option<f64>,
    /// Pairs in (P) after the refit.
    pub pairs: usize,
    /// The refit ran out of passes ([`crate::rank::MAX_EPOCHS`]) before its
    /// gap certificate: J_t is the solver's last iterate (see
    /// [`crate::rank::fit_within_limit`]). Happens when features are badly
    /// scaled, e.g. PPL_param once the ES has grown θ by many orders.
    pub fit_at_pass_limit: bool,
    /// Seconds since the run began (not deterministic: kept out of the
    /// deterministic trace by writers).
    pub wall_seconds: f64,
    /// Seconds the refit took (not deterministic).
    pub fit_seconds: f64,
}

/// Sees every expert call as it happens (to stream results to disk, log).
pub trait RunObserver {
    /// Called after each expert call with its record and the shown policy.
    fn on_call(&mut self, record: &CallRecord, shown: &Archived) -> Result<()>;
}

impl<F: FnMut(&CallRecord, &Archived) -> Result<()>> RunObserver for F {
    fn on_call(&mut self, record: &CallRecord, shown: &Archived) -> Result<()> {
        self(record, shown)
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// One record per expert call.
    pub records: Vec<CallRecord>,
    /// Every shown policy.
    pub archive: Vec<Archived>,
    /// Why the run ended before its budget of expert calls, if it did: the
    /// self-training ES diverged (a candidate's F is no longer a finite
    /// number — PPL_param's J_t(θ) = ⟨w, θ⟩ is unbounded, so its ES grows
    /// θ until ⟨w, θ⟩ overflows). The calls made so far are all kept.
    pub stopped_early: Option<String>,
}

/// What the ES maximises in a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Criterion {
    /// Init π₁: mean entropy J₀.
    Entropy,
    /// Init π₂: Δ to π₁ (E_t with the archive {π₁}).
    Diversity,
    /// PPL: J_t + α_t·E_t.
    Ppl,
    /// Novelty-Search: mean Δ to the k nearest archived.
    Novelty,
}

/// A policy the ES holds, with the demonstration that scored it (none for
/// an archived parent, whose μ is stored).
#[derive(Debug, Clone)]
pub(crate) struct Held {
    pub theta: Vec<f64>,
    pub demo: Option<Demonstration>,
    pub fitness: f64,
}

/// The learner's state between expert calls.
pub struct Learner<'a, D: Demonstrator> {
    pub(crate) demo: &'a mut D,
    pub(crate) spec: RunSpec,
    pub(crate) archive: Archive,
    teacher: &'a mut Teacher,
    problem: RankProblem,
    model: Option<RankModel>,
    pub(crate) alpha: AlphaSchedule,
    pub(crate) es: Es,
    pub(crate) rng_es: Rng,
    pub(crate) rng_init: Rng,
    rng_ties: Rng,
    records: Vec<CallRecord>,
    started: Instant,
    observer: &'a mut dyn RunObserver,
    /// Set when the ES diverged (see [`RunResult::stopped_early`]).
    diverged: Option<String>,
}

/// Run `spec` on `demo` with its scripted expert, reporting each call to
/// `observer`.
pub fn run<D: Demonstrator>(
    demo: &mut D,
    spec: &RunSpec,
    observer: &mut dyn RunObserver,
) -> Result<RunResult> {
    let mut teacher = Teacher::scripted(spec.expert, spec.protocol);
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
    let mut learner = Learner::new(demo, spec.clone(), teacher, observer);
    match spec.algorithm {
        Algorithm::ExpertOnly => crate::baselines::expert_only(&mut learner)?,
        Algorithm::Novelty => crate::baselines::novelty_search(&mut learner)?,
        Algorithm::PplBvr | Algorithm::PplParam | Algorithm::PplNoinit => {
            learner.initialise()?;
            while learner.calls() < spec.queries {
                if let Err(e) = learner.ppl_iteration() {
                    if learner.diverged.is_none() {
                        return Err(e);
                    }
                    break;
                }
            }
        }
    }
    Ok(RunResult {
        records: learner.records,
        archive: learner.archive.items().to_vec(),
        stopped_early: learner.diverged,
    })
}

impl<'a, D: Demonstrator> Learner<'a, D> {
    fn new(
        demo: &'a mut D,
        spec: RunSpec,
        teacher: &'a mut Teacher,
        observer: &'a mut dyn RunObserver,
    ) -> Self {
        let seed = spec.seed;
        Learner {
            demo,
            teacher,
            archive: Archive::default(),
            problem: RankProblem::new(),
            model: None,
            alpha: AlphaSchedule::new(&spec.params),
            es: Es::new(spec.params.es),
            rng_es: stream(seed, Role::Es, 0),
            rng_init: stream(seed, Role::Init, 0),
            rng_ties: stream(seed, Role::Ties, 0),
            records: Vec::new(),
            diverged: None,
            started: Instant::now(),
            observer,
            spec,
        }
    }

    /// Expert calls so far.
    pub fn calls(&self) -> usize {
        self.archive.len()
    }

    fn learns_on_theta(&self) -> bool {
        self.spec.algorithm == Algorithm::PplParam
    }

    fn uses_alpha(&self) -> bool {
        matches!(
            self.spec.algorithm,
            Algorithm::PplBvr | Algorithm::PplParam | Algorithm::PplNoinit
        )
    }

    /// π₁ and π₂ (DESIGN §5): entropy ES then diversity ES, or two random θ.
    fn initialise(&mut self) -> Result<()> {
        if self.spec.algorithm == Algorithm::PplNoinit {
            let thetas = vec![
                random_theta(&mut self.rng_init),
                random_theta(&mut self.rng_init),
            ];
            let demos = self.demo.demonstrate(&thetas)?;
            for (theta, d) in thetas.iter().zip(&demos) {
                if self.calls() < self.spec.queries {
                    self.show(theta, d)?;
                }
            }
            return self.demo.discard_pending();
        }
        for criterion in [Criterion::Entropy, Criterion::Diversity] {
            if self.calls() >= self.spec.queries {
                break;
            }
            let start = random_theta(&mut self.rng_init);
            let mut es = Es::new(self.spec.params.es);
            let held = Held {
                theta: start,
                demo: None,
                fitness: f64::NEG_INFINITY,
            };
            let chosen =
                self.evolve(&mut es, held, self.spec.params.init_generations, criterion)?;
            self.show(
                &chosen.theta,
                chosen.demo.as_ref().expect("an evolved policy has a demo"),
            )?;
            self.demo.discard_pending()?;
        }
        Ok(())
    }

    /// One PPL iteration: self-train from the archive's best, show, learn.
    fn ppl_iteration(&mut self) -> Result<()> {
        let best = self
            .teacher
            .best()
            .expect("PPL starts with two shown policies");
        let parent = &self.archive.items()[best];
        // An archived μ has E_t = −1 (Prop. 1: Δ(μ, μ) = −1).
        let fitness = self.j_archived(parent) - self.alpha.alpha;
        let held = Held {
            theta: parent.theta.clone(),
            demo: None,
            fitness,
        };
        let mut es = self.es;
        let chosen = self.evolve(&mut es, held, self.spec.params.generations, Criterion::Ppl)?;
        self.es = es;
        let d = chosen.demo.expect("evolve shows a demonstrated policy");
        let verdict = self.show(&chosen.theta, &d)?;
        self.alpha
            .update(verdict.beats_all(), verdict.beats_previous());
        if let Some(last) = self.records.last_mut() {
            last.alpha = Some(self.alpha.alpha);
        }
        self.demo.discard_pending()
    }

    /// J_t of an archived policy from its stored μ (or θ for PPL_param).
    fn j_archived(&self, item: &Archived) -> f64 {
        let Some(model) = &self.model else { return 0.0 };
        if self.learns_on_theta() {
            Mu::from_dense(&item.theta).dot(&model.w)
        } else {
            interleave(&item.mu).dot(&model.w)
        }
    }

    /// Novelty of an archived policy from its stored μ's.
    pub(crate) fn novelty_archived(&self, item: &Archived) -> f64 {
        let k = self.spec.params.knn as usize;
        let robots = item.mu.len();
        let total: f64 = (0..robots)
            .map(|a| {
                let others: Vec<Mu> = self
                    .archive
                    .items()
                    .iter()
                    .map(|x| x.mu[a].clone())
                    .collect();
                novelty_knn(&item.mu[a], &others, k)
            })
            .sum();
        total / robots.max(1) as f64
    }

    fn fitness(&self, criterion: Criterion, theta: &[f64], d: &Demonstration) -> f64 {
        match criterion {
            Criterion::Entropy => d.entropy(),
            Criterion::Diversity => d.e_min(),
            Criterion::Novelty => d.e_knn(),
            Criterion::Ppl => {
                let j = if self.learns_on_theta() {
                    self.model
                        .as_ref()
                        .map_or(0.0, |m| Mu::from_dense(theta).dot(&m.w))
                } else {
                    d.j()
                };
                j + self.alpha.alpha * d.e_min()
            }
        }
    }

    /// n_g iterations of the (1+λ)-ES from `parent`. Returns the policy to
    /// show: the final parent, or — if the parent never changed (it is
    /// archived already) — the best candidate of the last iteration, so
    /// every call shows a new policy (DESIGN §5).
    pub(crate) fn evolve(
        &mut self,
        es: &mut Es,
        mut parent: Held,
        generations: usize,
        criterion: Criterion,
    ) -> Result<Held> {
        let mut last_best: Option<Held> = None;
        for _ in 0..generations.max(1) {
            let thetas = es.offspring(&parent.theta, &mut self.rng_es);
            let demos = self.demo.demonstrate(&thetas)?;
            let values: Vec<f64> = thetas
                .iter()
                .zip(&demos)
                .map(|(t, d)| self.fitness(criterion, t, d))
                .collect();
            if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
                let max_theta = thetas[bad].iter().fold(0.0f64, |m, x| m.max(x.abs()));
                let why = format!(
                    "the self-training ES diverged before expert call {}: a candidate's F is {} \
                     (max |θ| = {max_theta:e}, σ = {:e})",
                    self.calls() + 1,
                    values[bad],
                    es.sigma
                );
                self.diverged = Some(why.clone());
                return Err(Error::new(ErrorKind::Numeric, why).with_hint(
                    "F = J_t + α·E_t overflowed; under PPL_param J_t(θ) = ⟨w, θ⟩ is unbounded",
                ));
            }
            let k = argmax_ties(&values, &mut self.rng_ties).expect("λ ≥ 1, F finite");
            let best = Held {
                theta: thetas[k].clone(),
                demo: Some(demos[k].clone()),
                fitness: values[k],
            };
            let success = best.fitness > parent.fitness;
            es.update(success);
            if success {
                parent = best.clone();
            }
            last_best = Some(best);
        }
        Ok(if parent.demo.is_some() {
            parent
        } else {
            last_best.expect("at least one generation")
        })
    }

    /// Show a policy to the expert: rank it against the archive, archive
    /// it on the agents, refit J_t (PPL variants), report the call.
    pub(crate) fn show(&mut self, theta: &[f64], d: &Demonstration) -> Result<Verdict> {
        let new = crate::teacher::Shown {
            call: self.calls() + 1,
            theta,
            episode: d.episode,
            outcome: d.outcome,
        };
        let alpha = self.uses_alpha().then_some(self.alpha.alpha);
        let verdict = Verdict {
            against: self.teacher.judge(self.archive.items(), new, alpha)?,
        };
        let mu = self.demo.archive(d.id)?;
        let item = archived(self.calls() + 1, theta, d, mu);
        let (mut fit_objective, mut fit_seconds) = (None, 0.0);
        let mut fit_at_pass_limit = false;
        if self.uses_alpha() {
            let t0 = Instant::now();
            let feature = if self.learns_on_theta() {
                Mu::from_dense(theta)
            } else {
                interleave(&item.mu)
            };
            self.problem.push_ranked(feature, |k| verdict.against[k]);
            let params = RankParams {
                c: self.spec.params.c,
                convention: self.spec.params.c_convention,
                ..RankParams::default()
            };
            let model = match fit_within_limit(&self.problem, &params, self.model.as_ref())? {
                Fitted::Converged(model) => model,
                Fitted::PassLimit { model, .. } => {
                    fit_at_pass_limit = true;
                    model
                }
            };
            fit_objective = Some(model.objective);
            if !self.learns_on_theta() {
                self.demo
                    .set_weights(&weight_slices(&model.w, self.demo.robots()))?;
            }
            self.model = Some(model);
            fit_seconds = t0.elapsed().as_secs_f64();
        }
        self.archive.push(item);
        self.demo.checkpoint()?;
        let shown = self.archive.items().last().expect("just pushed");
        let record = CallRecord {
            call: shown.call,
            true_return: shown.true_return,
            best_so_far: self.archive.best_true_return(),
            alpha: self.uses_alpha().then_some(self.alpha.alpha),
            sigma: self.es.sigma,
            bvr_states: d.states(),
            robot_steps: self.demo.robot_steps(),
            fit_objective,
            pairs: self.problem.pairs.len(),
            fit_at_pass_limit,
            wall_seconds: self.started.elapsed().as_secs_f64(),
            fit_seconds,
        };
        self.observer.on_call(&record, shown)?;
        self.records.push(record);
        Ok(verdict)
    }
}
