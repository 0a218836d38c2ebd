//! `swarm-ppl rank fit`: solve problem (P) (DESIGN §4) on an SVM^rank
//! training file, so the RankSVM can be cross-checked against other
//! rankers on the same data.
//!
//! Prints one JSON object to stdout: the objective of (P) under the chosen
//! C convention, its certified duality gap, the sizes, the time and the
//! dense w (`w[0]` is feature 1's weight). `--model` also writes the model,
//! dual variables included, as JSON.

use crate::flags::CConventionArg;
use crate::Shutdown;
use anyhow::{bail, Context, Result};
use serde::Serialize;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;
use swarm_ppl_shared::rank::{self, svmlight, Fitted, RankModel, RankParams};

/// Arguments of `rank fit`.
#[derive(Debug, Clone, clap::Args)]
pub struct RankFitArgs {
    /// Training file in SVM^rank's format (`<target> qid:<q> <f>:<v> ... # info`).
    pub train: PathBuf,
    /// C of problem (P), before the convention scales it (DESIGN §4: 1).
    #[arg(long, default_value_t = rank::DEFAULT_C)]
    pub c: f64,
    /// How C is scaled: svmrank (C / rankings), sum (C as is), dlib (C / pairs).
    #[arg(long, value_enum, default_value_t = CConventionArg::Svmrank)]
    pub c_convention: CConventionArg,
    /// Relative duality gap at which the solver stops (objective within this of the optimum).
    #[arg(long, default_value_t = rank::DEFAULT_TOLERANCE)]
    pub tolerance: f64,
    /// Also write the model (w, dual variables, objective) to this JSON file.
    #[arg(long)]
    pub model: Option<PathBuf>,
}

/// What `rank fit` prints.
#[derive(Debug, Serialize)]
pub struct FitReport {
    /// The training file.
    pub train: PathBuf,
    /// Examples (lines) read.
    pub items: usize,
    /// Rankings (runs of one qid).
    pub queries: usize,
    /// Preference pairs, i.e. constraints of (P).
    pub pairs: usize,
    /// Length of w: the largest feature index in the file.
    pub dims: usize,
    /// C as given.
    pub c: f64,
    /// The convention's name.
    pub c_convention: &'static str,
    /// C after the convention.
    pub c_effective: f64,
    /// The solver's relative tolerance.
    pub tolerance: f64,
    /// (P)'s objective at w, with C = `c_effective`.
    pub objective: f64,
    /// Duality gap at w: objective − optimum ≤ gap.
    pub gap: f64,
    /// Passes of coordinate descent.
    pub iterations: usize,
    /// Wall time of the fit alone, in seconds.
    pub seconds: f64,
    /// The weights; `w[0]` is feature 1's.
    pub w: Vec<f64>,
}

/// What `--model` writes: the fit's settings and the model.
#[derive(Debug, Serialize)]
pub struct ModelFile<'a> {
    /// The training file.
    pub train: &'a Path,
    /// C as given.
    pub c: f64,
    /// The convention's name.
    pub c_convention: &'static str,
    /// The solver's relative tolerance.
    pub tolerance: f64,
    /// Preference pairs, in the order of `model.alpha`.
    pub pairs: usize,
    /// The model (w, objective, dual variables, C_eff, gap).
    pub model: &'a RankModel,
}

/// Read, fit, print the report, write the model if asked; a shutdown
/// request stops the solver between passes (exit 130).
pub fn fit(args: &RankFitArgs, shutdown: &Shutdown) -> Result<()> {
    let (report, model) = run(args, shutdown)?;
    if let Some(path) = &args.model {
        let file = ModelFile {
            train: &args.train,
            c: args.c,
            c_convention: args.c_convention.name(),
            tolerance: args.tolerance,
            pairs: report.pairs,
            model: &model,
        };
        let json = serde_json::to_string_pretty(&file)?;
        std::fs::write(path, json + "\n")
            .with_context(|| format!("writing the model to {}", path.display()))?;
    }
    let mut out = std::io::stdout().lock();
    writeln!(out, "{}", serde_json::to_string(&report)?).context("writing to stdout")?;
    Ok(())
}

/// The fit behind [`fit`], without output.
pub fn run(args: &RankFitArgs, shutdown: &Shutdown) -> Result<(FitReport, RankModel)> {
    let ranking = svmlight::read(&args.train)?;
    let stop = || shutdown.is_requested();
    if ranking.items.is_empty() {
        bail!(
            "{}: no examples (hint: each line is `<target> qid:<q> <index>:<value> ...`)",
            args.train.display()
        );
    }
    let problem = ranking.to_problem();
    let params = RankParams {
        c: args.c,
        convention: args.c_convention.into(),
        tolerance: args.tolerance,
        ..RankParams::default()
    };
    let start = Instant::now();
    let model = match rank::fit_cancellable(&problem, &params, None, &stop)? {
        Fitted::Converged(model) => model,
        Fitted::PassLimit { error, .. } => return Err(error.into()),
    };
    let seconds = start.elapsed().as_secs_f64();
    let report = FitReport {
        train: args.train.clone(),
        items: problem.features.len(),
        queries: problem.queries,
        pairs: problem.pairs.len(),
        dims: problem.dims,
        c: args.c,
        c_convention: args.c_convention.name(),
        c_effective: model.c_effective,
        tolerance: args.tolerance,
        objective: model.objective,
        gap: model.gap,
        iterations: model.iterations,
        seconds,
        w: model.w.clone(),
    };
    Ok((report, model))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Cli {
        #[command(flatten)]
        args: RankFitArgs,
    }

    fn small() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tests/data/rank_small.dat")
    }

    fn parse(argv: &[&str]) -> RankFitArgs {
        Cli::try_parse_from(std::iter::once("rank-fit").chain(argv.iter().copied()))
            .unwrap()
            .args
    }

    #[test]
    fn defaults_are_spec_4s() {
        let args = parse(&["train.dat"]);
        assert_eq!(args.c, 1.0);
        assert_eq!(args.c_convention, CConventionArg::Svmrank);
        assert_eq!(args.tolerance, rank::DEFAULT_TOLERANCE);
        assert!(args.model.is_none());
        let args = parse(&[
            "t.dat",
            "--c",
            "3",
            "--c-convention",
            "dlib",
            "--model",
            "m.json",
        ]);
        assert_eq!((args.c, args.c_convention), (3.0, CConventionArg::Dlib));
        assert!(Cli::try_parse_from(["x", "t.dat", "--c-convention", "libsvm"]).is_err());
    }

    #[test]
    fn reports_the_fit_of_the_example_file() {
        let path = small();
        let args = parse(&[path.to_str().unwrap(), "--c", "3"]);
        let (report, model) = run(&args, &Shutdown::new()).unwrap();
        assert_eq!(
            (report.items, report.queries, report.pairs, report.dims),
            (12, 3, 14, 5)
        );
        // svmrank: C / rankings.
        assert_eq!(report.c_effective, 1.0);
        assert_eq!(report.w.len(), 5);
        assert_eq!(report.w, model.w);
        assert!(report.gap <= report.tolerance * report.objective);
        let problem = svmlight::read_problem(&path).unwrap();
        let recomputed = rank::objective(&problem, &report.w, report.c_effective);
        assert!((recomputed - report.objective).abs() <= 1e-12 * report.objective);
    }

    #[test]
    fn writes_a_model_file_with_the_dual_variables() {
        let dir = tempfile::tempdir().unwrap();
        let model_path = dir.path().join("model.json");
        let path = small();
        let args = parse(&[
            path.to_str().unwrap(),
            "--c-convention",
            "sum",
            "--model",
            model_path.to_str().unwrap(),
        ]);
        fit(&args, &Shutdown::new()).unwrap();
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&model_path).unwrap()).unwrap();
        assert_eq!(json["c_convention"], "sum");
        assert_eq!(json["pairs"], 14);
        let model: RankModel = serde_json::from_value(json["model"].clone()).unwrap();
        assert_eq!(
            (model.alpha.len(), model.w.len(), model.c_effective),
            (14, 5, 1.0)
        );
    }

    #[test]
    fn a_malformed_file_names_its_line() {
        let dir = tempfile::tempdir().unwrap();
        let bad = dir.path().join("train.dat");
        std::fs::write(&bad, "2 qid:1 1:1\n# fine\n1 qid:1 0:0.5\n").unwrap();
        let e = run(&parse(&[bad.to_str().unwrap()]), &Shutdown::new())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("train.dat:3: feature index 0 (indices start at 1)"),
            "{e}"
        );
        assert!(e.contains("hint:"), "{e}");
        let empty = dir.path().join("empty.dat");
        std::fs::write(&empty, "# nothing\n").unwrap();
        let e = run(&parse(&[empty.to_str().unwrap()]), &Shutdown::new())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no examples"), "{e}");
        let e = run(&parse(&[bad.to_str().unwrap(), "--c=-1"]), &Shutdown::new()).unwrap_err();
        assert!(
            e.to_string().contains("train.dat:3"),
            "the file is read first: {e}"
        );
        let good = dir.path().join("good.dat");
        std::fs::write(&good, "2 qid:1 1:1\n1 qid:1 2:1\n").unwrap();
        let e = run(
            &parse(&[good.to_str().unwrap(), "--c=-1"]),
            &Shutdown::new(),
        )
        .unwrap_err();
        assert!(e.to_string().contains("C = -1"), "{e}");
    }
}
