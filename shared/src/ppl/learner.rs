//! The learner toolkit every algorithm of the family is written with
//! (`algorithms/`): demonstrate candidates, evolve them with the (1+λ)-ES
//! on a fitness, show a policy to the expert, and keep the run's records.
//!
//! A [`Learner`] owns what every algorithm shares: the demonstrator, the
//! archive Π_t, the teacher that judges each shown policy
//! ([`crate::teacher`]), the run's ES, the random streams (init, ES, ties)
//! and the records. What an algorithm learns from the expert (PPL's
//! RankSVM and α) stays with the algorithm and is plugged into
//! [`Learner::show_learning`].

use super::archive::{archived, Archive, Archived, Verdict};
use super::record::{CallRecord, RunObserver, RunResult, RunSpec};
use crate::demonstrator::{Demonstration, Demonstrator};
use crate::es::Es;
use crate::policy;
use crate::rng::{argmax_ties, stream, Rng, Role};
use crate::teacher::{self, Teacher};
use crate::{Error, ErrorKind, Result};
use std::time::Instant;

/// A policy the ES holds, with the demonstration that scored it (none for
/// an archived parent, whose μ is stored).
#[derive(Debug, Clone)]
pub struct Held {
    /// Its parameters θ.
    pub theta: Vec<f64>,
    /// Its demonstration, if it was run in this phase.
    pub demo: Option<Demonstration>,
    /// Its F under the phase's criterion.
    pub fitness: f64,
}

impl Held {
    /// A start of a phase that has not been run: every candidate beats it.
    pub fn unscored(theta: Vec<f64>) -> Held {
        Held {
            theta,
            demo: None,
            fitness: f64::NEG_INFINITY,
        }
    }

    /// An archived policy as parent, with its F recomputed from its record.
    pub fn archived(item: &Archived, fitness: f64) -> Held {
        Held {
            theta: item.theta.clone(),
            demo: None,
            fitness,
        }
    }
}

/// What an algorithm learned from one expert call, for its record.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Learned {
    /// α_t when the policy was chosen (PPL variants).
    pub alpha: Option<f64>,
    /// Objective of (P) after the refit (PPL variants).
    pub fit_objective: Option<f64>,
    /// Pairs in (P) after the refit.
    pub pairs: usize,
    /// The refit stopped at its pass limit (see [`CallRecord`]).
    pub fit_at_pass_limit: bool,
    /// Seconds the refit took.
    pub fit_seconds: f64,
}

/// The learner's state between expert calls.
pub struct Learner<'a, D: Demonstrator> {
    demo: &'a mut D,
    spec: RunSpec,
    archive: Archive,
    teacher: &'a mut Teacher,
    es: Es,
    rng_es: Rng,
    rng_init: Rng,
    rng_ties: Rng,
    records: Vec<CallRecord>,
    started: Instant,
    observer: &'a mut dyn RunObserver,
    /// Set when the ES diverged (see [`RunResult::stopped_early`]).
    diverged: Option<String>,
}

impl<'a, D: Demonstrator> Learner<'a, D> {
    /// A learner at the start of `spec`'s run: empty archive, ES at σ₀,
    /// streams derived from the run seed; `teacher` (fresh, of
    /// `spec.protocol`) judges every shown policy.
    pub fn new(
        demo: &'a mut D,
        spec: RunSpec,
        teacher: &'a mut Teacher,
        observer: &'a mut dyn RunObserver,
    ) -> Self {
        let seed = spec.seed;
        Learner {
            demo,
            archive: Archive::default(),
            teacher,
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

    /// What fixes the run.
    pub fn spec(&self) -> &RunSpec {
        &self.spec
    }

    /// The policies shown so far.
    pub fn archive(&self) -> &Archive {
        &self.archive
    }

    /// Index of the archive's best policy by the expert (the parent of the
    /// next self-training phase; see [`Teacher::best`]).
    pub fn best(&self) -> Option<usize> {
        self.teacher.best()
    }

    /// Expert calls so far.
    pub fn calls(&self) -> usize {
        self.archive.len()
    }

    /// True while the run's budget of expert calls is not spent.
    pub fn has_calls_left(&self) -> bool {
        self.calls() < self.spec.queries
    }

    /// True once the ES diverged (the run then stops, keeping its calls).
    pub fn diverged(&self) -> bool {
        self.diverged.is_some()
    }

    /// Robots per episode.
    pub fn robots(&self) -> usize {
        self.demo.robots()
    }

    /// A uniformly random θ from the run's init stream.
    pub fn random_theta(&mut self) -> Vec<f64> {
        policy::random_theta(&mut self.rng_init)
    }

    /// Run one episode per candidate (see [`Demonstrator::demonstrate`]).
    pub fn demonstrate(&mut self, thetas: &[Vec<f64>]) -> Result<Vec<Demonstration>> {
        self.demo.demonstrate(thetas)
    }

    /// Install a selection rule's extra vectors on the agents (see
    /// [`crate::demonstrator::AgentMemory::set_extra`]).
    pub fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        self.demo.memory().set_extra(slices)
    }

    /// End a phase: the agents forget the candidates not archived.
    pub fn discard_pending(&mut self) -> Result<()> {
        self.demo.memory().discard_pending()
    }

    /// λ offspring of `parent` under the run's ES, from the ES stream.
    pub fn offspring(&mut self, parent: &[f64]) -> Vec<Vec<f64>> {
        self.es.offspring(parent, &mut self.rng_es)
    }

    /// The run's ES σ rule after an iteration that did (not) succeed.
    pub fn adapt_step(&mut self, success: bool) {
        self.es.update(success);
    }

    /// n_g iterations of the run's ES from `parent` on `fitness` (see
    /// [`Learner::evolve_with`]); the run's σ carries over between calls.
    pub fn evolve(
        &mut self,
        parent: Held,
        generations: usize,
        fitness: &dyn Fn(&[f64], &Demonstration) -> f64,
    ) -> Result<Held> {
        let mut es = self.es;
        let chosen = self.evolve_with(&mut es, parent, generations, fitness)?;
        self.es = es;
        Ok(chosen)
    }

    /// n_g iterations of the (1+λ)-ES `es` from `parent`, maximising
    /// `fitness(θ, demonstration)`; ties among the offspring go by the ties
    /// stream. Returns the policy to show: the final parent, or — if the
    /// parent never changed (it is archived already) — the best candidate
    /// of the last iteration, so every call shows a new policy (DESIGN §5).
    /// A candidate whose F is not finite stops the run ([`RunResult::stopped_early`]).
    pub fn evolve_with(
        &mut self,
        es: &mut Es,
        mut parent: Held,
        generations: usize,
        fitness: &dyn Fn(&[f64], &Demonstration) -> f64,
    ) -> Result<Held> {
        let mut last_best: Option<Held> = None;
        for _ in 0..generations.max(1) {
            let thetas = es.offspring(&parent.theta, &mut self.rng_es);
            // Past |θ| ≈ 10¹⁵⁴ a candidate's ‖θ‖² overflows f64: PPL_param
            // could not put it into the RankSVM's Gram matrix (DESIGN §4,
            // §5), and no policy of the study gets near it otherwise.
            if let Some(bad) = thetas
                .iter()
                .position(|t| !t.iter().map(|x| x * x).sum::<f64>().is_finite())
            {
                let what = "‖θ‖² overflows f64".to_string();
                return Err(self.diverge(&thetas[bad], what, es.sigma));
            }
            let demos = self.demo.demonstrate(&thetas)?;
            let values: Vec<f64> = thetas
                .iter()
                .zip(&demos)
                .map(|(t, d)| fitness(t, d))
                .collect();
            if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
                let what = format!("F is {}", values[bad]);
                return Err(self.diverge(&thetas[bad], what, es.sigma));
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

    /// Stop the run: the candidate `theta`'s `what` (its F is not finite,
    /// or its ‖θ‖² overflows) says the ES has left f64's range.
    fn diverge(&mut self, theta: &[f64], what: String, sigma: f64) -> Error {
        let max_theta = theta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let why = format!(
            "the self-training ES diverged before expert call {}: a candidate's {what} \
             (max |θ| = {max_theta:e}, σ = {sigma:e})",
            self.calls() + 1,
        );
        self.diverged = Some(why.clone());
        Error::new(ErrorKind::Numeric, why).with_hint(
            "F = J_t + α·E_t or θ overflowed; under PPL_param J_t(θ) = ⟨w, θ⟩ is unbounded \
             (learning.es.theta_box bounds θ)",
        )
    }

    /// Which of one call's `candidates` the expert puts first (see
    /// [`Teacher::choose`]); nothing is archived or recorded.
    pub fn choose(&mut self, candidates: &[teacher::Shown<'_>]) -> Result<usize> {
        self.teacher.choose(candidates, None)
    }

    /// Show a policy to the expert without learning from it (the
    /// baselines): see [`Learner::show_learning`].
    pub fn show(&mut self, theta: &[f64], d: &Demonstration) -> Result<Verdict> {
        self.show_learning(theta, d, None, |_, _, _| Ok(Learned::default()))
    }

    /// Show a policy to the expert: the teacher ranks it against the
    /// archive (a person is shown `alpha`, the α_t it was chosen with), the
    /// agents archive its μ, `learn` sees the new item and the verdict (and
    /// may install weights on the demonstrator) before it joins the
    /// archive; then the agents checkpoint and the call is recorded and
    /// reported to the observer.
    pub fn show_learning(
        &mut self,
        theta: &[f64],
        d: &Demonstration,
        alpha: Option<f64>,
        learn: impl FnOnce(&mut D, &Archived, &Verdict) -> Result<Learned>,
    ) -> Result<Verdict> {
        let new = teacher::Shown {
            call: self.calls() + 1,
            theta,
            episode: d.episode,
            outcome: d.outcome,
        };
        let versus = self.teacher.versus();
        let verdict = Verdict {
            against: self.teacher.judge(self.archive.items(), new, alpha)?,
            versus,
        };
        let mu = self.demo.memory().archive(d.id)?;
        let item = archived(self.calls() + 1, theta, d, mu);
        let learned = learn(self.demo, &item, &verdict)?;
        self.archive.push(item);
        self.demo.memory().checkpoint()?;
        let shown = self.archive.items().last().expect("just pushed");
        let record = CallRecord {
            call: shown.call,
            true_return: shown.true_return,
            best_so_far: self.archive.best_true_return(),
            alpha: learned.alpha,
            sigma: self.es.sigma,
            bvr_states: d.states(),
            robot_steps: self.demo.robot_steps(),
            fit_objective: learned.fit_objective,
            pairs: learned.pairs,
            fit_at_pass_limit: learned.fit_at_pass_limit,
            wall_seconds: self.started.elapsed().as_secs_f64(),
            fit_seconds: learned.fit_seconds,
        };
        self.observer.on_call(&record, shown)?;
        self.records.push(record);
        Ok(verdict)
    }

    /// Set the last record's α to α after its update (the observer has
    /// seen the record already, with the α the policy was chosen with).
    pub fn set_last_alpha(&mut self, alpha: f64) {
        if let Some(last) = self.records.last_mut() {
            last.alpha = Some(alpha);
        }
    }

    /// The finished run: its records, every shown policy, and why it
    /// stopped early if the ES diverged.
    pub fn finish(self) -> RunResult {
        RunResult {
            records: self.records,
            archive: self.archive.items().to_vec(),
            stopped_early: self.diverged,
        }
    }
}
