//! `swarm-ppl run riverswim2d`: the 2-D RiverSwim solved in-process
//! (DESIGN §7). The experiment itself is [`crate::runner::riverswim`]; this
//! module holds its flags and prints its digest.

use crate::flags::{AlphaRuleArg, CConventionArg};
use crate::runner::riverswim::{RiverSwimOutcome, RiverSwimRequest};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use swarm_ppl_shared::ppl::Algorithm;
use swarm_ppl_shared::rank::{DEFAULT_C, DEFAULT_TOLERANCE};
use swarm_ppl_shared::riverswim::experiment::RunConfig;

/// The 2-D RiverSwim learner's flags of `run riverswim2d`. They are
/// options (defaults applied in [`RiverSwimOptions::request`]) so that a
/// flag given for a robot scenario, where it means nothing, is seen and
/// refused.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct RiverSwimOptions {
    /// PPL with α ≡ 0: F = J only.
    #[arg(long)]
    pub no_exploration: bool,
    /// When α grows [default: beats-all].
    #[arg(long, value_enum)]
    pub alpha_rule: Option<AlphaRuleArg>,
    /// How C is scaled [default: svmrank].
    #[arg(long, value_enum)]
    pub c_convention: Option<CConventionArg>,
    /// C of problem (P) (DESIGN §4) [default: 1].
    #[arg(long)]
    pub c: Option<f64>,
    /// Relative duality gap at which each RankSVM fit stops [default: 1e-9].
    #[arg(long)]
    pub rank_tolerance: Option<f64>,
    /// Worker threads (runs are independent: the output does not depend on
    /// it) [default: 1].
    #[arg(long)]
    pub threads: Option<usize>,
}

impl RiverSwimOptions {
    /// The flags given on the command line.
    pub fn given(&self) -> Vec<&'static str> {
        [
            (self.no_exploration, "--no-exploration"),
            (self.alpha_rule.is_some(), "--alpha-rule"),
            (self.c_convention.is_some(), "--c-convention"),
            (self.c.is_some(), "--c"),
            (self.rank_tolerance.is_some(), "--rank-tolerance"),
            (self.threads.is_some(), "--threads"),
        ]
        .into_iter()
        .filter_map(|(given, name)| given.then_some(name))
        .collect()
    }

    /// The experiment of `algorithm` with these settings.
    pub fn request(
        &self,
        algorithm: Algorithm,
        queries: usize,
        runs: usize,
        seed: u64,
        out: PathBuf,
    ) -> RiverSwimRequest {
        let mut config = RunConfig::new(algorithm);
        config.exploration = !self.no_exploration;
        config.queries = queries;
        config.learning.alpha_rule = self.alpha_rule.unwrap_or(AlphaRuleArg::BeatsAll).into();
        config.rank.c = self.c.unwrap_or(DEFAULT_C);
        config.rank.tolerance = self.rank_tolerance.unwrap_or(DEFAULT_TOLERANCE);
        config.rank.convention = self.c_convention.unwrap_or(CConventionArg::Svmrank).into();
        RiverSwimRequest {
            config,
            runs,
            seed,
            threads: self.threads.unwrap_or(1),
            out,
        }
    }
}

/// Run the experiment, print its digest (one JSON line for a script, a
/// few lines for a person).
pub fn run(req: &RiverSwimRequest) -> anyhow::Result<()> {
    let start = Instant::now();
    let RiverSwimOutcome { dir, summary } = crate::runner::riverswim::run(req)?;
    let digest = json!({
        "variant": summary.variant,
        "out": dir,
        "runs": summary.runs,
        "queries": summary.queries,
        "first_optimum_a": summary.optimal_a.first_optimum,
        "first_optimum_b": summary.optimal_b.first_optimum,
        "distinct_optima_a": summary.optimal_a.distinct_optima,
        "distinct_optima_b": summary.optimal_b.distinct_optima,
        "seconds": start.elapsed().as_secs_f64(),
    });
    crate::stdout::line(crate::stdout::result(&digest, || {
        let a = &summary.optimal_a.first_optimum;
        let goal = match (&a.call, a.all_runs_by_call) {
            (Some(call), Some(all)) => format!(
                "every run reached an optimum (definition A, docs/RESULTS.md): first at call {:.1} ± {:.1} on average, \
                 all by call {all}",
                call.mean, call.sd
            ),
            (Some(call), None) => format!(
                "{} of {} runs reached an optimum (definition A, docs/RESULTS.md), first at call {:.1} ± {:.1} on \
                 average",
                a.found_runs,
                summary.runs,
                call.mean,
                call.sd
            ),
            (None, _) => "no run reached an optimum (definition A, docs/RESULTS.md)".to_string(),
        };
        format!(
            "riverswim2d {}: {} runs × {} expert calls: {goal}\n  files: {}/\n\
             next: swarm-ppl plot {} -o {}   (the curves)",
            summary.variant,
            summary.runs,
            summary.queries,
            dir.display(),
            dir.display(),
            dir.join("curves.svg").display(),
        )
    }))?;
    Ok(())
}

#[cfg(test)]
mod tests;
