//! `swarm-ppl enumerate riverswim2d` and `swarm-ppl run riverswim2d`: the
//! 2-D RiverSwim solved in-process (DESIGN §7).
//!
//! Wiring in main.rs: `enumerate riverswim2d` takes [`EnumerateArgs`] and
//! calls [`enumerate`]; `run riverswim2d` takes [`RiverSwimRunArgs`] and
//! calls [`run`] (neither struct holds the problem name).
//!
//! `run` writes `DIR/<algorithm>/run-XXX.csv` (one row per expert call:
//! `call,true_return,best_so_far,alpha,optimal_a,optimal_b`; `alpha` is
//! α_t after the call, empty for Novelty-Search; the flags are 0/1) and
//! `DIR/<algorithm>/summary.json`, each written to a temporary file and
//! renamed. The files hold no timing, so the same `--seed` gives the same
//! bytes; the wall time goes to stdout.

use crate::results::write_atomic;
use anyhow::Context as _;
use clap::{Args, ValueEnum};
use serde_json::json;
use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;
use swarm_ppl_shared::ppl::{Algorithm, AlphaRule, CConvention};
use swarm_ppl_shared::rank::{DEFAULT_C, DEFAULT_TOLERANCE};
use swarm_ppl_shared::riverswim::enumerate::{self as bvr_enum, BvrSpace};
use swarm_ppl_shared::riverswim::experiment::{
    self, RunConfig, RunRecord, DEFAULT_QUERIES, DEFAULT_RUNS,
};
use swarm_ppl_shared::riverswim::grid::HORIZON;

/// `swarm-ppl enumerate riverswim2d`: count the distinct BvRs.
#[derive(Debug, Clone, Args)]
pub struct EnumerateArgs {
    /// Horizon H (DESIGN §7: 16).
    #[arg(long, default_value_t = HORIZON)]
    pub horizon: usize,
}

/// The algorithms with an enumerative 2-D RiverSwim version.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RiverSwimAlgorithm {
    /// PPL_BvR: entropy init, F = J + α·E.
    PplBvr,
    /// Novelty-Search, k = 1.
    Novelty,
    /// PPL with two random initial policies.
    PplNoinit,
}

impl From<RiverSwimAlgorithm> for Algorithm {
    fn from(a: RiverSwimAlgorithm) -> Self {
        match a {
            RiverSwimAlgorithm::PplBvr => Algorithm::PplBvr,
            RiverSwimAlgorithm::Novelty => Algorithm::Novelty,
            RiverSwimAlgorithm::PplNoinit => Algorithm::PplNoinit,
        }
    }
}

/// When α grows (DESIGN §7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlphaRuleArg {
    /// The new policy beats every archived one (paper's text).
    BeatsAll,
    /// The new policy beats the previous one (paper's formula).
    BeatsPrevious,
}

/// How C of problem (P) is scaled (DESIGN §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CConventionArg {
    /// SVM^rank's: C / number of rankings (one here, so = sum).
    Svmrank,
    /// C as written in (P).
    Sum,
    /// dlib's: C / number of pairs.
    Dlib,
}

/// `swarm-ppl run riverswim2d`: the enumerative optimisation, many runs.
#[derive(Debug, Clone, Args)]
pub struct RiverSwimRunArgs {
    /// Which algorithm.
    #[arg(long, value_enum)]
    pub algorithm: RiverSwimAlgorithm,
    /// The learner's settings.
    #[command(flatten)]
    pub options: RiverSwimOptions,
    /// Independent runs (the paper: 41).
    #[arg(long, default_value_t = DEFAULT_RUNS)]
    pub runs: usize,
    /// Expert calls per run, the initial ones included.
    #[arg(long, default_value_t = DEFAULT_QUERIES)]
    pub queries: usize,
    /// Seed of the experiment; run k's is derived from it.
    #[arg(long)]
    pub seed: u64,
    /// Output directory; files go to DIR/<algorithm>/.
    #[arg(long)]
    pub out: PathBuf,
}

/// The 2-D RiverSwim learner's flags, shared by `riverswim run` and
/// `run riverswim2d`.
#[derive(Debug, Clone, clap::Args)]
pub struct RiverSwimOptions {
    /// PPL with α ≡ 0: F = J only.
    #[arg(long)]
    pub no_exploration: bool,
    /// When α grows.
    #[arg(long, value_enum, default_value = "beats-all")]
    pub alpha_rule: AlphaRuleArg,
    /// How C is scaled.
    #[arg(long, value_enum, default_value = "svmrank")]
    pub c_convention: CConventionArg,
    /// C of problem (P) (DESIGN §4: 1).
    #[arg(long, default_value_t = DEFAULT_C)]
    pub c: f64,
    /// Relative duality gap at which each RankSVM fit stops.
    #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
    pub rank_tolerance: f64,
    /// Worker threads (runs are independent: the output does not depend on it).
    #[arg(long, default_value_t = 1)]
    pub threads: usize,
}

impl RiverSwimRunArgs {
    /// The experiment's settings.
    pub fn config(&self) -> RunConfig {
        let o = &self.options;
        let mut c = RunConfig::new(self.algorithm.into());
        c.exploration = !o.no_exploration;
        c.queries = self.queries;
        c.learning.alpha_rule = match o.alpha_rule {
            AlphaRuleArg::BeatsAll => AlphaRule::BeatsAll,
            AlphaRuleArg::BeatsPrevious => AlphaRule::BeatsPrevious,
        };
        c.rank.c = o.c;
        c.rank.tolerance = o.rank_tolerance;
        c.rank.convention = match o.c_convention {
            CConventionArg::Svmrank => CConvention::Svmrank,
            CConventionArg::Sum => CConvention::Sum,
            CConventionArg::Dlib => CConvention::Dlib,
        };
        c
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

/// Run the experiment, write its files, print a one-line JSON digest.
pub fn run(args: RiverSwimRunArgs) -> anyhow::Result<()> {
    let start = Instant::now();
    anyhow::ensure!(args.runs >= 1, "--runs must be at least 1");
    anyhow::ensure!(args.options.threads >= 1, "--threads must be at least 1");
    let config = args.config();
    let (space, _) = bvr_enum::enumerate(HORIZON)?;
    config.validate(&space)?;
    let records = run_parallel(&space, &config, args.seed, args.runs, args.options.threads)?;
    let dir = args.out.join(config.algorithm.name());
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    for (k, r) in records.iter().enumerate() {
        write_atomic(&dir.join(format!("run-{k:03}.csv")), &csv_bytes(r))?;
    }
    let summary = experiment::summarize(&config, args.seed, &space, &records);
    let mut json_bytes = serde_json::to_vec_pretty(&summary)?;
    json_bytes.push(b'\n');
    write_atomic(&dir.join("summary.json"), &json_bytes)?;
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

/// All runs, spread over `threads` workers by run index; the records come
/// back in run order whatever the thread count.
fn run_parallel(
    space: &BvrSpace,
    config: &RunConfig,
    seed: u64,
    runs: usize,
    threads: usize,
) -> anyhow::Result<Vec<RunRecord>> {
    let threads = threads.min(runs);
    let results: Vec<Vec<(usize, swarm_ppl_shared::Result<RunRecord>)>> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|t| {
                s.spawn(move || {
                    (t..runs)
                        .step_by(threads)
                        .map(|k| {
                            (
                                k,
                                experiment::run(space, config, experiment::run_seed(seed, k)),
                            )
                        })
                        .collect()
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().expect("a RiverSwim worker panicked"))
            .collect()
    });
    let mut flat: Vec<(usize, swarm_ppl_shared::Result<RunRecord>)> =
        results.into_iter().flatten().collect();
    flat.sort_by_key(|(k, _)| *k);
    flat.into_iter()
        .map(|(k, r)| r.with_context(|| format!("run {k}")))
        .collect()
}

/// One run's CSV.
fn csv_bytes(record: &RunRecord) -> Vec<u8> {
    let mut out = b"call,true_return,best_so_far,alpha,optimal_a,optimal_b\n".to_vec();
    for c in &record.calls {
        let alpha = c.alpha.map(|a| a.to_string()).unwrap_or_default();
        // Writing into a Vec cannot fail.
        let _ = writeln!(
            out,
            "{},{},{},{},{},{}",
            c.call,
            c.true_return,
            c.best_so_far,
            alpha,
            u8::from(c.optimal_a),
            u8::from(c.optimal_b)
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use std::path::Path;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: RiverSwimRunArgs,
    }

    fn args(extra: &[&str], out: &Path) -> RiverSwimRunArgs {
        let mut argv = vec!["test", "--runs", "3", "--queries", "12", "--seed", "7"];
        argv.extend_from_slice(extra);
        argv.extend_from_slice(&["--out", out.to_str().unwrap()]);
        Cli::parse_from(argv).args
    }

    fn read_dir_bytes(dir: &Path) -> Vec<(String, Vec<u8>)> {
        let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.file_name().to_string_lossy().into_owned(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
            .collect();
        files.sort();
        files
    }

    #[test]
    fn same_seed_gives_identical_bytes_whatever_the_threads() {
        let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
        run(args(&["--algorithm", "ppl-bvr"], a.path())).unwrap();
        run(args(
            &["--algorithm", "ppl-bvr", "--threads", "2"],
            b.path(),
        ))
        .unwrap();
        let fa = read_dir_bytes(&a.path().join("ppl-bvr"));
        let fb = read_dir_bytes(&b.path().join("ppl-bvr"));
        let names: Vec<&str> = fa.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            ["run-000.csv", "run-001.csv", "run-002.csv", "summary.json"]
        );
        assert_eq!(fa, fb);
        let csv = String::from_utf8(fa[0].1.clone()).unwrap();
        assert_eq!(csv.lines().count(), 13);
        assert!(csv.starts_with("call,true_return,best_so_far,alpha,optimal_a,optimal_b\n1,"));
        let summary: serde_json::Value = serde_json::from_slice(&fa[3].1).unwrap();
        assert_eq!(summary["runs"], 3);
        assert_eq!(summary["queries"], 12);
    }

    #[test]
    fn variants_parse_and_novelty_has_no_alpha() {
        let d = tempfile::tempdir().unwrap();
        let a = args(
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
        let c = a.config();
        assert_eq!(c.algorithm, Algorithm::PplNoinit);
        assert!(!c.exploration);
        assert_eq!(c.learning.alpha_rule, AlphaRule::BeatsPrevious);
        assert_eq!(c.rank.convention, CConvention::Dlib);
        run(args(&["--algorithm", "novelty"], d.path())).unwrap();
        let csv = std::fs::read_to_string(d.path().join("novelty/run-000.csv")).unwrap();
        let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(row[3], "");
    }

    #[test]
    fn bad_arguments_are_errors() {
        let d = tempfile::tempdir().unwrap();
        let mut a = args(&["--algorithm", "ppl-bvr"], d.path());
        a.queries = 1;
        assert!(run(a.clone()).is_err());
        a.queries = 10;
        a.options.c = -1.0;
        assert!(run(a.clone()).is_err());
        a.options.c = 1.0;
        a.runs = 0;
        assert!(run(a).is_err());
        assert!(enumerate(EnumerateArgs { horizon: 0 }).is_err());
    }
}
