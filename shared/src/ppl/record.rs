//! The run-record types: what fixes a run ([`RunSpec`]), what each expert
//! call leaves ([`CallRecord`]), who sees the calls as they happen
//! ([`RunObserver`]) and what a finished run hands back ([`RunResult`]).

use super::archive::Archived;
use super::params::{Algorithm, PplParams};
use crate::expert::Expert;
use crate::teacher::{Counting, Noise, Protocol};
use crate::Result;
use serde::{Deserialize, Serialize};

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
    /// How Expert-Only counts its calls (the scenario's `expert.counting`;
    /// the other algorithms ignore it).
    #[serde(default, skip_serializing_if = "Counting::is_default")]
    pub counting: Counting,
    /// The scripted expert's noise (the scenario's `expert.noise`; its
    /// stream derives from `seed`).
    #[serde(default)]
    pub noise: Noise,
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
    /// α_t (PPL variants only). In [`RunResult::records`] it is α after
    /// this call's update; a [`RunObserver`] is handed the record before
    /// that update, i.e. the α the call's policy was chosen with (which is
    /// what `calls.csv` holds).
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
