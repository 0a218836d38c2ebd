//! `swarm-ppl enumerate riverswim2d` and `swarm-ppl run riverswim2d`: the
//! 2-D RiverSwim solved in-process (DESIGN §7). The experiment itself is
//! [`crate::runner::riverswim`]; this module holds its flags and prints.

use crate::cli::values::{AlphaRuleArg, CConventionArg};
use crate::runner::riverswim::{RiverSwimOutcome, RiverSwimRequest};
use clap::Args;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;
use swarm_ppl_shared::ppl::Algorithm;
use swarm_ppl_shared::rank::{DEFAULT_C, DEFAULT_TOLERANCE};
use swarm_ppl_shared::riverswim::enumerate as bvr_enum;
use swarm_ppl_shared::riverswim::experiment::RunConfig;
use swarm_ppl_shared::riverswim::grid::HORIZON;

/// `swarm-ppl enumerate riverswim2d`: count the distinct BvRs.
#[derive(Debug, Clone, Args)]
pub struct EnumerateArgs {
    /// Horizon H (DESIGN §7: 16).
    #[arg(long, default_value_t = HORIZON)]
    pub horizon: usize,
}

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

/// Print the enumeration's counts as one JSON object.
pub fn enumerate(args: EnumerateArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    let (_, stats) = bvr_enum::enumerate(args.horizon)?;
    let seconds = start.elapsed().as_secs_f64();
    let mut v = serde_json::to_value(&stats)?;
    v["seconds"] = json!(seconds);
    println!("{v}");
    Ok(())
}

/// Run the experiment, print a one-line JSON digest.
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
    println!("{digest}");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::commands::run_args::{parse_run_args, riverswim_request};
    use std::path::Path;
    use swarm_ppl_shared::ppl::{AlphaRule, CConvention};

    /// `run riverswim2d --runs 3 --queries 12 --seed 7 EXTRA --out OUT`.
    fn request(extra: &[&str], out: &Path) -> RiverSwimRequest {
        let mut argv = vec![
            "riverswim2d",
            "--runs",
            "3",
            "--queries",
            "12",
            "--seed",
            "7",
        ];
        argv.extend_from_slice(extra);
        argv.extend_from_slice(&["--out", out.to_str().unwrap()]);
        riverswim_request(&parse_run_args(&argv))
    }

    fn read_dir_bytes(dir: &Path) -> Vec<(String, Vec<u8>)> {
        let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    if e.path().is_dir() {
                        Vec::new()
                    } else {
                        std::fs::read(e.path()).unwrap()
                    },
                )
            })
            .collect();
        files.sort();
        files
    }

    #[test]
    fn same_seed_gives_identical_bytes_whatever_the_threads() {
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        run(&request(&["--algorithm", "ppl-bvr"], a.path())).unwrap();
        run(&request(
            &["--algorithm", "ppl-bvr", "--threads", "2"],
            b.path(),
        ))
        .unwrap();
        let fa = read_dir_bytes(&a.path().join("ppl-bvr"));
        let fb = read_dir_bytes(&b.path().join("ppl-bvr"));
        let names: Vec<&str> = fa.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["run-000", "run-001", "run-002", "summary.json"]);
        assert_eq!(fa, fb);
        for k in 0..3 {
            let run = format!("run-{k:03}");
            assert_eq!(
                read_dir_bytes(&a.path().join("ppl-bvr").join(&run)),
                read_dir_bytes(&b.path().join("ppl-bvr").join(&run))
            );
        }
        let csv = std::fs::read_to_string(a.path().join("ppl-bvr/run-000/calls.csv")).unwrap();
        assert_eq!(csv.lines().count(), 13);
        assert!(csv.starts_with("call,true_return,best_so_far,alpha,optimal_a,optimal_b\n1,"));
        let summary: serde_json::Value = serde_json::from_slice(&fa[3].1).unwrap();
        assert_eq!(summary["runs"], 3);
        assert_eq!(summary["queries"], 12);
    }

    #[test]
    fn variants_parse_and_novelty_has_no_alpha() {
        let d = tempfile::tempdir().unwrap();
        let r = request(
            &[
                "--algorithm",
                "ppl-noinit",
                "--no-exploration",
                "--alpha-rule",
                "beats-previous",
                "--c-convention",
                "dlib",
            ],
            d.path(),
        );
        let c = r.config;
        assert_eq!(c.algorithm, Algorithm::PplNoinit);
        assert!(!c.exploration);
        assert_eq!(c.learning.alpha_rule, AlphaRule::BeatsPrevious);
        assert_eq!(c.rank.convention, CConvention::Dlib);
        run(&request(&["--algorithm", "novelty"], d.path())).unwrap();
        let rows =
            crate::results::read_riverswim_calls(&d.path().join("novelty/run-000/calls.csv"))
                .unwrap();
        assert_eq!(rows.len(), 12);
        assert!(rows.iter().all(|r| r.alpha.is_none()));
    }

    #[test]
    fn bad_arguments_are_errors() {
        let d = tempfile::tempdir().unwrap();
        let mut r = request(&["--algorithm", "ppl-bvr"], d.path());
        r.config.queries = 1;
        assert!(run(&r).is_err());
        r.config.queries = 10;
        r.config.rank.c = -1.0;
        assert!(run(&r).is_err());
        r.config.rank.c = 1.0;
        r.runs = 0;
        assert!(run(&r).is_err());
        let e = run(&request(&["--algorithm", "expert-only"], d.path())).unwrap_err();
        assert!(
            matches!(e.downcast_ref::<swarm_ppl_shared::Error>(), Some(e) if e.kind() == swarm_ppl_shared::ErrorKind::Input),
            "{e:#}"
        );
        assert!(enumerate(EnumerateArgs { horizon: 0 }).is_err());
    }
}
