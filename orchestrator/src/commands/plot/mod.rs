//! `swarm-ppl plot DIR… -o curves.svg|png`: mean ± sd of the best true
//! return so far vs expert calls (or, with `--x questions`, vs questions
//! asked in all), one line per algorithm (several directories overlaid,
//! labelled by directory), and α_t; plus `summary.csv` beside the picture
//! (`summary_path`: never into an input the picture is not in), by calls
//! whatever the axis.
//! DIR is any level of the results layout: a run, an algorithm, an
//! experiment. The drawing is `draw.rs`.

pub mod draw;
pub mod stats;

use crate::flags::ReadFlags;
use crate::plotting::{ensure_font, format_of, ImageFormat};
use crate::results::integrity::BrokenRun;
use crate::results::layout::dir_label;
use crate::results::{
    find_runs, read_calls, read_riverswim_calls, FoundRun, RunInfo, RunKind, RunSummary, Unfinished,
};
use anyhow::Result;
pub use draw::XAxis;
use draw::{Picture, Seen};
use plotters::prelude::*;
use stats::{calls_to_level, mean_and_sd, mean_sd_kept, on_questions, Trace};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::{Error, ErrorKind};

/// Arguments of `plot`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlotArgs {
    /// Results directories (OUT, OUT/ALG or OUT/ALG/run-XXX); several are
    /// overlaid, each line labelled by its directory.
    #[arg(required = true, num_args = 1..)]
    pub dirs: Vec<PathBuf>,
    /// The picture to write (.svg or .png).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
    /// The x axis: expert calls, or questions asked in all (recorded in
    /// each run's summary.json since issue 28; a run without them is
    /// refused, named). summary.csv counts calls either way.
    #[arg(long = "x", value_enum, default_value_t = XAxis::Calls)]
    pub x: XAxis,
    /// Unfinished or damaged runs.
    #[command(flatten)]
    pub read: ReadFlags,
}

/// Every finished run of every algorithm under `dir` (any level), by
/// algorithm; an unfinished or damaged run is an error.
pub fn read_sweep(dir: &Path) -> Result<BTreeMap<String, Vec<Trace>>> {
    read_labelled(
        dir,
        None,
        &mut Seen::default(),
        Unfinished::Refuse,
        &mut Vec::new(),
    )
}

/// The runs under `dir` by series label: the algorithm, prefixed with
/// `prefix: ` when given; notes scenarios and task in `seen`, and the runs
/// left out in `skipped`.
fn read_labelled(
    dir: &Path,
    prefix: Option<&str>,
    seen: &mut Seen,
    unfinished: Unfinished,
    skipped: &mut Vec<BrokenRun>,
) -> Result<BTreeMap<String, Vec<Trace>>> {
    let mut out: BTreeMap<String, Vec<Trace>> = BTreeMap::new();
    let found = find_runs(dir, unfinished)?;
    skipped.extend(found.skipped);
    for run in found.runs {
        let trace = read_run(&run, seen)?;
        seen.algorithms.insert(run.algorithm.to_string());
        let label = match prefix {
            Some(p) => format!("{p}: {}", run.algorithm),
            None => run.algorithm.to_string(),
        };
        out.entry(label).or_default().push(trace);
    }
    Ok(out)
}

/// Several directories, overlaid: series labelled by directory when there
/// are more than one. Runs left out (only with [`Unfinished::Skip`]) are
/// named on stderr.
pub fn read_dirs(
    dirs: &[PathBuf],
    unfinished: Unfinished,
) -> Result<(BTreeMap<String, Vec<Trace>>, Seen)> {
    let mut seen = Seen::default();
    let mut all = BTreeMap::new();
    let mut skipped = Vec::new();
    for dir in dirs {
        let prefix = (dirs.len() > 1).then(|| dir_label(dir));
        all.extend(read_labelled(
            dir,
            prefix.as_deref(),
            &mut seen,
            unfinished,
            &mut skipped,
        )?);
    }
    if let Some(note) = crate::results::select::skipped_note(&skipped) {
        eprintln!("{note}");
    }
    Ok((all, seen))
}

fn read_run(run: &FoundRun, seen: &mut Seen) -> Result<Trace> {
    match run.kind {
        RunKind::Robot => {
            let summary = RunSummary::read(&run.dir)?;
            // run.json names the scenario; published copies without it
            // fall back to summary.json's name, then the experiment's
            // directory name.
            let info = RunInfo::read(&run.dir).ok();
            let name = info
                .as_ref()
                .map(|i| i.scenario_name.clone())
                .or(summary.scenario_name.clone())
                .unwrap_or_else(|| experiment_name(&run.dir));
            if seen.task.is_none() {
                let origin = RunInfo::path(&run.dir).display().to_string();
                let text = match &info {
                    Some(i) => Some(i.scenario.clone()),
                    None => crate::runner::embedded_text(&name).map(str::to_string),
                };
                seen.task = text
                    .and_then(|t| {
                        crate::runner::scenario::parse_with_robots(&t, &origin, None).ok()
                    })
                    .map(|s| s.task);
            }
            seen.scenarios.insert(name);
            read_robot_run(&run.dir)
        }
        RunKind::RiverSwim => {
            seen.scenarios.insert("riverswim2d".to_string());
            read_riverswim_run(&run.calls)
        }
    }
}

/// The name of the experiment directory a run directory is in
/// (OUT/ALG/run-XXX → OUT's name).
fn experiment_name(run: &Path) -> String {
    run.canonicalize()
        .ok()
        .and_then(|d| {
            d.ancestors()
                .nth(2)
                .and_then(|p| p.file_name())
                .map(|n| n.to_owned())
        })
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// A robot run: its calls.csv, and its calls to goal and questions from
/// summary.json.
fn read_robot_run(dir: &Path) -> Result<Trace> {
    let calls = read_calls(&dir.join("calls.csv"))?;
    let summary = RunSummary::read(dir)?;
    Ok(Trace {
        best: calls.iter().map(|c| c.best_so_far).collect(),
        alpha: calls.iter().map(|c| c.alpha.unwrap_or(f64::NAN)).collect(),
        calls_to_goal: summary.expert_calls_to_goal,
        questions: summary.questions_per_call,
        source: RunSummary::path(dir),
    })
}

/// A 2-D RiverSwim run file; the goal is the first A-optimal call
/// (docs/RESULTS.md's definition A).
fn read_riverswim_run(path: &Path) -> Result<Trace> {
    let calls = read_riverswim_calls(path)?;
    Ok(Trace {
        best: calls.iter().map(|c| c.best_so_far).collect(),
        alpha: calls.iter().map(|c| c.alpha.unwrap_or(f64::NAN)).collect(),
        calls_to_goal: calls.iter().find(|c| c.optimal_a).map(|c| c.call),
        questions: None,
        source: path.to_path_buf(),
    })
}

/// `sweep` against questions asked (`--x questions`): each run's curves
/// put on the cumulative count of the questions its summary.json records
/// ([`on_questions`]). A run that records none (made before they were
/// recorded; a 2-D RiverSwim run) is refused, named, with what to do
/// ([`ErrorKind::Input`]); one whose count of calls differs from its
/// calls.csv is damaged ([`ErrorKind::Corrupt`]).
pub fn against_questions(
    sweep: &BTreeMap<String, Vec<Trace>>,
) -> Result<BTreeMap<String, Vec<Trace>>> {
    let mut out = BTreeMap::new();
    for (label, runs) in sweep {
        let mut moved = Vec::with_capacity(runs.len());
        for t in runs {
            let Some(asked) = &t.questions else {
                return Err(Error::input(format!(
                    "{}: the run records no questions asked per call (summary.json's \
                     questions_per_call: runs made before swarm-ppl recorded them, and 2-D \
                     RiverSwim runs, have none)",
                    t.source.display()
                ))
                .with_hint(
                    "plot it against expert calls (leave out --x questions), or make the run \
                     again with this swarm-ppl",
                )
                .into());
            };
            if asked.len() != t.best.len() {
                return Err(Error::new(
                    ErrorKind::Corrupt,
                    format!(
                        "{}: questions_per_call has {} calls but the run's calls.csv {}",
                        t.source.display(),
                        asked.len(),
                        t.best.len()
                    ),
                )
                .with_hint("the run is damaged: make it again")
                .into());
            }
            moved.push(Trace {
                best: on_questions(&t.best, asked),
                alpha: on_questions(&t.alpha, asked),
                ..t.clone()
            });
        }
        out.insert(label.clone(), moved);
    }
    Ok(out)
}

/// Execute `plot`.
pub fn execute(args: &PlotArgs) -> Result<()> {
    let (sweep, seen) = read_dirs(&args.dirs, Unfinished::skip_if(args.read.skip_unfinished))?;
    let drawn = match args.x {
        XAxis::Calls => None,
        XAxis::Questions => Some(against_questions(&sweep)?),
    };
    let summary_path = summary_path(&args.dirs, &args.output);
    crate::results::write_atomic(&summary_path, summary_csv(&sweep).as_bytes())?;
    let picture = Picture::new(
        drawn.as_ref().unwrap_or(&sweep),
        &seen,
        args.x,
        ensure_font(),
    );
    match format_of(&args.output)? {
        ImageFormat::Svg => {
            picture.draw(SVGBackend::new(&args.output, (1000, 800)).into_drawing_area())?
        }
        ImageFormat::Png => {
            picture.draw(BitMapBackend::new(&args.output, (1000, 800)).into_drawing_area())?
        }
    }
    let json = serde_json::json!({ "plot": args.output, "summary_csv": summary_path });
    crate::stdout::line(crate::stdout::result(&json, || {
        let runs: usize = sweep.values().map(Vec::len).sum();
        format!(
            "plot: {} ({} series, {runs} runs: best true return so far vs {}, and α)\n  \
             table: {} (per series: calls to goal, return after k calls, speed-up vs expert-only)\n\
             next: open {} in a browser or image viewer",
            args.output.display(),
            sweep.len(),
            draw::x_desc(args.x),
            summary_path.display(),
            args.output.display(),
        )
    }))?;
    Ok(())
}

/// Where `summary.csv` goes: beside the picture, never into an input it
/// was not asked to write into (a results directory may be read-only) —
/// `DIR/summary.csv` when the picture is in the one directory plotted
/// (`plot D -o D/curves.png`, as the published results are), else
/// `PICTURE.summary.csv` (`/tmp/x.png` → `/tmp/x.summary.csv`).
fn summary_path(dirs: &[PathBuf], output: &Path) -> PathBuf {
    let parent = |p: &Path| {
        p.parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .canonicalize()
            .ok()
    };
    match dirs {
        [one] if one.canonicalize().ok().is_some() && one.canonicalize().ok() == parent(output) => {
            one.join("summary.csv")
        }
        _ => output.with_extension("summary.csv"),
    }
}

/// Check-points k of "return after k calls".
const REPORT_CALLS: [usize; 6] = [10, 20, 30, 40, 50, 100];

/// `summary.csv`: per algorithm, calls to goal, return after k calls (k
/// up to the longest run) and at the algorithm's budget,
/// and the speed-up vs Expert-Only as the paper computes it — the calls
/// Expert-Only's mean curve needs to reach a level over the calls this
/// algorithm's mean curve needs for the same level; the level is the lower
/// of the two curves' final means.
pub fn summary_csv(sweep: &BTreeMap<String, Vec<Trace>>) -> String {
    let curves: BTreeMap<&str, Vec<(f64, f64)>> = sweep
        .iter()
        .map(|(name, runs)| {
            (
                name.as_str(),
                mean_sd_kept(&runs.iter().map(|t| t.best.as_slice()).collect::<Vec<_>>()),
            )
        })
        .collect();
    // Check-points past every run's budget would be empty columns.
    let budget = curves.values().map(Vec::len).max().unwrap_or(0);
    let checkpoints: Vec<usize> = REPORT_CALLS.into_iter().filter(|&k| k <= budget).collect();
    let mut out = String::from("algorithm,runs,reached_goal,calls_to_goal_mean,calls_to_goal_sd");
    for &k in &checkpoints {
        out.push_str(&format!(",return_after_{k}_mean,return_after_{k}_sd"));
    }
    out.push_str(",budget_calls,return_at_budget_mean,return_at_budget_sd");
    out.push_str(",speedup_level,speedup_vs_expert_only\n");
    let eo = curves.get("expert-only");
    for (name, runs) in sweep {
        let goals: Vec<f64> = runs
            .iter()
            .filter_map(|t| t.calls_to_goal.map(|c| c as f64))
            .collect();
        let (gm, gs) = mean_and_sd(&goals);
        out.push_str(&format!(
            "{name},{},{},{},{}",
            runs.len(),
            goals.len(),
            fmt(gm),
            fmt(gs)
        ));
        let curve = &curves[name.as_str()];
        for &k in &checkpoints {
            let (m, s) = curve.get(k - 1).copied().unwrap_or((f64::NAN, f64::NAN));
            out.push_str(&format!(",{},{}", fmt(m), fmt(s)));
        }
        // At budget: each run's last best-so-far, whatever its length.
        let finals: Vec<f64> = runs.iter().filter_map(|t| t.best.last().copied()).collect();
        let (fm, fs) = mean_and_sd(&finals);
        let own_budget = runs.iter().map(|t| t.best.len()).max().unwrap_or(0);
        out.push_str(&format!(",{own_budget},{},{}", fmt(fm), fmt(fs)));
        let (level, speedup) = match eo {
            Some(eo) if name != "expert-only" => {
                let level = eo
                    .last()
                    .map(|p| p.0)
                    .unwrap_or(f64::NAN)
                    .min(curve.last().map(|p| p.0).unwrap_or(f64::NAN));
                match (calls_to_level(eo, level), calls_to_level(curve, level)) {
                    (Some(a), Some(b)) => (level, a as f64 / b as f64),
                    _ => (level, f64::NAN),
                }
            }
            _ => (f64::NAN, f64::NAN),
        };
        out.push_str(&format!(",{},{}\n", fmt(level), fmt(speedup)));
    }
    out
}

fn fmt(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3}")
    } else {
        String::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_sd_and_levels() {
        let a = [1.0, 2.0, 4.0];
        let b = [3.0, 4.0, 6.0];
        let c = stats::mean_sd(&[&a, &b]);
        assert_eq!(c[0].0, 2.0);
        assert!((c[0].1 - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(calls_to_level(&c, 3.0), Some(2));
        assert_eq!(calls_to_level(&c, 9.0), None);
    }

    #[test]
    fn a_run_that_stopped_early_keeps_its_last_best_in_the_mean() {
        // The worse run stops after two calls: the mean must not climb to
        // the better run's value once it is alone.
        let worse = [-100.0, -90.0];
        let better = [-20.0, -10.0, 0.0, 5.0];
        let kept = stats::mean_sd_kept(&[&worse, &better]);
        assert_eq!(kept.len(), 4);
        assert_eq!(kept[3].0, (-90.0 + 5.0) / 2.0);
        assert_eq!(stats::stopped_early(&[&worse, &better]), 1);
        let dropped = stats::mean_sd(&[&worse, &better]);
        assert_eq!(dropped[3].0, 5.0, "the old reading: a mean of the run left");
    }

    #[test]
    fn a_curve_moves_onto_the_questions_asked() {
        // versus-best: 0, 1, 1 questions; call t's value from t − 1 on.
        assert_eq!(
            stats::on_questions(&[1.0, 2.0, 3.0], &[0, 1, 1]),
            [1.0, 2.0, 3.0]
        );
        // all-pairs: 0, 1, 2; call 3's value once its 2 questions are asked.
        assert_eq!(
            stats::on_questions(&[1.0, 2.0, 3.0], &[0, 1, 2]),
            [1.0, 2.0, 2.0, 3.0]
        );
        // A first call that asks (Expert-Only per iteration): nothing before.
        let v = stats::on_questions(&[5.0, 6.0], &[2, 1]);
        assert!(v[0].is_nan() && v[1].is_nan(), "{v:?}");
        assert_eq!(v[2..], [5.0, 6.0]);
        // A call that asks nothing: the later value holds at its q.
        assert_eq!(
            stats::on_questions(&[1.0, 4.0, 5.0], &[0, 0, 1]),
            [4.0, 5.0]
        );
    }

    fn kind(e: &anyhow::Error) -> ErrorKind {
        e.downcast_ref::<Error>().expect("a swarm-ppl error").kind()
    }

    #[test]
    fn a_run_without_question_counts_is_refused_naming_it() {
        let trace = |questions: Option<Vec<usize>>| Trace {
            best: vec![1.0, 2.0],
            alpha: vec![f64::NAN; 2],
            questions,
            source: PathBuf::from("old/ppl-bvr/run-000/summary.json"),
            ..Trace::default()
        };
        let sweep = |t: Trace| BTreeMap::from([("ppl-bvr".to_string(), vec![t])]);
        let moved = against_questions(&sweep(trace(Some(vec![0, 1])))).unwrap();
        assert_eq!(moved["ppl-bvr"][0].best, [1.0, 2.0]);
        let e = against_questions(&sweep(trace(None))).unwrap_err();
        assert_eq!(kind(&e), ErrorKind::Input);
        assert!(
            e.to_string().contains("old/ppl-bvr/run-000/summary.json"),
            "{e}"
        );
        let e = against_questions(&sweep(trace(Some(vec![0])))).unwrap_err();
        assert_eq!(kind(&e), ErrorKind::Corrupt);
    }

    #[test]
    fn the_command_line_spells_each_axis_by_its_name() {
        use clap::ValueEnum;
        let clap: Vec<String> = XAxis::value_variants()
            .iter()
            .map(|v| v.to_possible_value().unwrap().get_name().to_string())
            .collect();
        assert_eq!(clap, XAxis::ALL.map(|x| x.name().to_string()));
    }

    #[test]
    fn speedup_is_ratio_of_calls_to_the_same_level() {
        let mut sweep = BTreeMap::new();
        let t = |best: Vec<f64>| Trace {
            alpha: vec![f64::NAN; best.len()],
            best,
            ..Trace::default()
        };
        sweep.insert(
            "expert-only".to_string(),
            vec![t(vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0])],
        );
        sweep.insert(
            "ppl-bvr".to_string(),
            vec![t(vec![0.0, 5.0, 6.0, 6.0, 6.0, 6.0])],
        );
        let csv = summary_csv(&sweep);
        let row = csv.lines().find(|l| l.starts_with("ppl-bvr")).unwrap();
        // level = min(5, 6) = 5: Expert-Only needs 6 calls, PPL 2 → speed-up 3.
        assert!(row.ends_with(",5.000,3.000"), "{row}");
    }
}
