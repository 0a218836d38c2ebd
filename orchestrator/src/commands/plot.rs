//! `swarm-ppl plot DIR -o curves.svg|png`: mean ± sd of the best true
//! return so far vs expert calls, one line per algorithm, and α_t; plus
//! `DIR/summary.csv`.

use crate::plotting::{ensure_font, format_of, plot_err, series_color, ImageFormat};
use crate::results::{read_calls, read_riverswim_calls, RunSummary};
use anyhow::Result;
use plotters::prelude::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Arguments of `plot`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlotArgs {
    /// A sweep's output directory (ALG/run-XXX/calls.csv inside, or the
    /// 2-D RiverSwim experiment's ALG/run-XXX.csv).
    pub dir: PathBuf,
    /// The picture to write (.svg or .png).
    #[arg(short = 'o', long = "output")]
    pub output: PathBuf,
}

/// One run's trace, as read from its calls.csv.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// Best true return so far, per call.
    pub best: Vec<f64>,
    /// α per call (NaN where the algorithm has none).
    pub alpha: Vec<f64>,
    /// First call whose policy reached the goal (from summary.json).
    pub calls_to_goal: Option<usize>,
}

/// Every finished run of every algorithm under `dir`.
pub fn read_sweep(dir: &Path) -> Result<BTreeMap<String, Vec<Trace>>> {
    let mut out = BTreeMap::new();
    let entries = std::fs::read_dir(dir).map_err(|e| swarm_ppl_shared::Error::io(dir, e))?;
    for alg in entries {
        let alg = alg?;
        if !alg.file_type()?.is_dir() {
            continue;
        }
        let name = alg.file_name().to_string_lossy().to_string();
        // A robot run is a directory run-XXX/ with calls.csv and
        // summary.json; a 2-D RiverSwim run is one file run-XXX.csv.
        let mut runs: Vec<PathBuf> = std::fs::read_dir(alg.path())?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| RunSummary::exists(p) || is_riverswim_run(p))
            .collect();
        runs.sort();
        let traces: Vec<Trace> = runs
            .iter()
            .map(|r| {
                if r.is_dir() {
                    read_robot_run(r)
                } else {
                    read_riverswim_run(r)
                }
            })
            .collect::<Result<_>>()?;
        if !traces.is_empty() {
            out.insert(name, traces);
        }
    }
    if out.is_empty() {
        anyhow::bail!(
            "{}: no finished runs (ALG/run-XXX/summary.json) found",
            dir.display()
        );
    }
    Ok(out)
}

fn is_riverswim_run(path: &Path) -> bool {
    let name = path.file_name().map(|n| n.to_string_lossy().to_string());
    path.is_file() && name.is_some_and(|n| n.starts_with("run-") && n.ends_with(".csv"))
}

/// A robot run: its calls.csv, and its calls to goal from summary.json.
fn read_robot_run(dir: &Path) -> Result<Trace> {
    let calls = read_calls(&dir.join("calls.csv"))?;
    Ok(Trace {
        best: calls.iter().map(|c| c.best_so_far).collect(),
        alpha: calls.iter().map(|c| c.alpha.unwrap_or(f64::NAN)).collect(),
        calls_to_goal: RunSummary::read(dir)?.expert_calls_to_goal,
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
    })
}

/// Mean and sample standard deviation of `v` (NaN, NaN when empty).
pub fn mean_and_sd(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64
    } else {
        0.0
    };
    (m, var.sqrt())
}

/// Mean and standard deviation across runs, per call (runs shorter than
/// the longest are left out of the later calls).
pub fn mean_sd(series: &[&[f64]]) -> Vec<(f64, f64)> {
    let len = series.iter().map(|s| s.len()).max().unwrap_or(0);
    (0..len)
        .map(|k| {
            let v: Vec<f64> = series
                .iter()
                .filter_map(|s| s.get(k).copied())
                .filter(|x| x.is_finite())
                .collect();
            mean_and_sd(&v)
        })
        .collect()
}

/// First call (1-based) at which a mean curve reaches `level`.
pub fn calls_to_level(curve: &[(f64, f64)], level: f64) -> Option<usize> {
    curve.iter().position(|&(m, _)| m >= level).map(|k| k + 1)
}

/// Execute `plot`.
pub fn execute(args: &PlotArgs) -> Result<()> {
    let sweep = read_sweep(&args.dir)?;
    let summary = summary_csv(&sweep);
    crate::results::write_atomic(&args.dir.join("summary.csv"), summary.as_bytes())?;
    let text = ensure_font();
    match format_of(&args.output)? {
        ImageFormat::Svg => draw(
            SVGBackend::new(&args.output, (1000, 800)).into_drawing_area(),
            &sweep,
            text,
        )?,
        ImageFormat::Png => draw(
            BitMapBackend::new(&args.output, (1000, 800)).into_drawing_area(),
            &sweep,
            text,
        )?,
    }
    println!(
        "{}",
        serde_json::json!({ "plot": args.output, "summary_csv": args.dir.join("summary.csv") })
    );
    Ok(())
}

/// Check-points k of "return after k calls".
const REPORT_CALLS: [usize; 6] = [10, 20, 30, 40, 50, 100];

/// `summary.csv`: per algorithm, calls to goal and return after k calls,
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
                mean_sd(&runs.iter().map(|t| t.best.as_slice()).collect::<Vec<_>>()),
            )
        })
        .collect();
    let mut out = String::from("algorithm,runs,reached_goal,calls_to_goal_mean,calls_to_goal_sd");
    for k in REPORT_CALLS {
        out.push_str(&format!(",return_after_{k}_mean,return_after_{k}_sd"));
    }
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
        for k in REPORT_CALLS {
            let (m, s) = curve.get(k - 1).copied().unwrap_or((f64::NAN, f64::NAN));
            out.push_str(&format!(",{},{}", fmt(m), fmt(s)));
        }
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

/// One algorithm's name, best-so-far curve and α curve (mean, sd per call).
type Curves<'a> = (&'a str, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    sweep: &BTreeMap<String, Vec<Trace>>,
    text: bool,
) -> Result<()> {
    root.fill(&WHITE).map_err(plot_err)?;
    let (top, bottom) = root.split_vertically(520);
    let curves: Vec<Curves<'_>> = sweep
        .iter()
        .map(|(n, runs)| {
            (
                n.as_str(),
                mean_sd(&runs.iter().map(|t| t.best.as_slice()).collect::<Vec<_>>()),
                mean_sd(&runs.iter().map(|t| t.alpha.as_slice()).collect::<Vec<_>>()),
            )
        })
        .collect();
    let calls = curves.iter().map(|c| c.1.len()).max().unwrap_or(1).max(2) as f64;
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.1.iter())
        .filter(|p| p.0.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(m, s)| {
            (lo.min(m - s), hi.max(m + s))
        });
    let (lo, hi) = if lo.is_finite() && hi > lo {
        (lo, hi)
    } else {
        (lo.min(0.0), lo.max(0.0) + 1.0)
    };
    let pad = 0.05 * (hi - lo);
    let mut builder = ChartBuilder::on(&top);
    builder.margin(15);
    if text {
        builder
            .caption(
                "best true return so far (mean ± sd over runs)",
                ("sans-serif", 20),
            )
            .x_label_area_size(35)
            .y_label_area_size(60);
    }
    let mut chart = builder
        .build_cartesian_2d(1f64..calls, (lo - pad)..(hi + pad))
        .map_err(plot_err)?;
    let mut mesh = chart.configure_mesh();
    if text {
        mesh.x_desc("expert calls").y_desc("best true return");
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw().map_err(plot_err)?;
    for (i, (name, best, _)) in curves.iter().enumerate() {
        let color = series_color(i);
        let band: Vec<(f64, f64)> = best
            .iter()
            .enumerate()
            .map(|(k, &(m, s))| ((k + 1) as f64, m + s))
            .chain(
                best.iter()
                    .enumerate()
                    .rev()
                    .map(|(k, &(m, s))| ((k + 1) as f64, m - s)),
            )
            .filter(|p| p.1.is_finite())
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(band, color.mix(0.15))))
            .map_err(plot_err)?;
        let series = chart
            .draw_series(LineSeries::new(
                best.iter()
                    .enumerate()
                    .map(|(k, &(m, _))| ((k + 1) as f64, m)),
                color.stroke_width(2),
            ))
            .map_err(plot_err)?;
        if text {
            series.label(*name).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    if text {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(plot_err)?;
    }
    let amax = curves
        .iter()
        .flat_map(|c| c.2.iter())
        .filter(|p| p.0.is_finite())
        .map(|p| p.0)
        .fold(0.0f64, f64::max)
        .max(1.0);
    let mut builder = ChartBuilder::on(&bottom);
    builder.margin(15);
    if text {
        builder
            .caption("α_t (mean over runs)", ("sans-serif", 18))
            .x_label_area_size(35)
            .y_label_area_size(60);
    }
    let mut chart = builder
        .build_cartesian_2d(1f64..calls, 0f64..amax * 1.05)
        .map_err(plot_err)?;
    let mut mesh = chart.configure_mesh();
    if text {
        mesh.x_desc("expert calls").y_desc("α");
    } else {
        mesh.disable_x_axis().disable_y_axis();
    }
    mesh.draw().map_err(plot_err)?;
    for (i, (_, _, alpha)) in curves.iter().enumerate() {
        let color = series_color(i);
        let pts: Vec<(f64, f64)> = alpha
            .iter()
            .enumerate()
            .filter(|(_, p)| p.0.is_finite())
            .map(|(k, p)| ((k + 1) as f64, p.0))
            .collect();
        if !pts.is_empty() {
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(plot_err)?;
        }
    }
    root.present().map_err(plot_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_sd_and_levels() {
        let a = [1.0, 2.0, 4.0];
        let b = [3.0, 4.0, 6.0];
        let c = mean_sd(&[&a, &b]);
        assert_eq!(c[0].0, 2.0);
        assert!((c[0].1 - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(calls_to_level(&c, 3.0), Some(2));
        assert_eq!(calls_to_level(&c, 9.0), None);
    }

    #[test]
    fn speedup_is_ratio_of_calls_to_the_same_level() {
        let mut sweep = BTreeMap::new();
        let t = |best: Vec<f64>| Trace {
            alpha: vec![f64::NAN; best.len()],
            best,
            calls_to_goal: None,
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
