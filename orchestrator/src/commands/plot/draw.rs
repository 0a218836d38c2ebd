//! The picture `plot` draws: best true return so far (mean ± sd) over
//! expert calls (or questions asked in all, [`XAxis`]) and α_t, one colour
//! per algorithm fixed across pictures ([`algorithm_color`]), several
//! directories told apart by dashes; the title names scenario, algorithms
//! and runs, the y axis its unit, and the x axis has integer ticks.

use super::stats::{mean_sd, mean_sd_kept, stopped_early, Trace};
use crate::plotting::{algorithm_color, legend_number, plot_err};
use anyhow::Result;
use plotters::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use swarm_ppl_shared::scenario::Task;

/// What the picture's x axis counts (`plot --x`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum XAxis {
    /// Expert calls, from 1 (the default).
    #[default]
    Calls,
    /// Questions asked in all, from 0 (each run's summary.json
    /// `questions_per_call`, summed).
    Questions,
}

swarm_ppl_shared::named_enum! { XAxis: Calls = "calls", Questions = "questions" }

impl XAxis {
    /// The x of a trace's entry 0: call 1, or 0 questions asked.
    fn first(self) -> i32 {
        match self {
            XAxis::Calls => 1,
            XAxis::Questions => 0,
        }
    }
}

/// What the x axis of `axis` is called.
pub fn x_desc(axis: XAxis) -> &'static str {
    match axis {
        XAxis::Calls => "expert calls",
        XAxis::Questions => "questions asked (cumulative)",
    }
}

/// What the runs read said about themselves (for the title and unit).
#[derive(Debug, Clone, Default)]
pub struct Seen {
    /// Scenario names (`riverswim2d` for the 2-D RiverSwim).
    pub scenarios: BTreeSet<String>,
    /// Algorithms.
    pub algorithms: BTreeSet<String>,
    /// The task of the first robot run read.
    pub task: Option<Task>,
}

/// The unit of the true return (DESIGN §6): maze H − arrival steps (or −
/// the distance missed, cm), tiles for exploration, reward for RiverSwim.
pub fn return_unit(seen: &Seen) -> &'static str {
    match seen.task {
        Some(Task::Maze) => "steps to spare; < 0: cm missed",
        Some(Task::TwoRobot | Task::Swarm) => "tiles",
        None => "reward",
    }
}

/// A series label `DIR: ALG` or `ALG`, split.
fn split_label(label: &str) -> (Option<&str>, &str) {
    match label.rsplit_once(": ") {
        Some((dir, alg)) => (Some(dir), alg),
        None => (None, label),
    }
}

/// The experiment an overlaid series belongs to: its directory, or the
/// directory above when it was given as the algorithm's own (`OUT/ALG`), so
/// that `plot A/expert-only A/ppl-bvr B/expert-only B/ppl-bvr` draws A's
/// two algorithms in one dash and B's in another.
fn experiment<'l>(dir: &'l str, alg: &str) -> &'l str {
    dir.strip_suffix(alg)
        .and_then(|d| d.strip_suffix('/'))
        .filter(|d| !d.is_empty())
        .unwrap_or(dir)
}

/// Dash (length, gap) in pixels of the 2nd, 3rd, … overlaid experiment (the
/// first is solid); past the last pattern they repeat.
const DASHES: [(i32, i32); 3] = [(8, 5), (2, 4), (16, 6)];

/// One series: label, colour, dash pattern (None: solid), best curve, α curve.
struct Series {
    /// The series' label, with how many of its runs stopped early.
    label: String,
    color: RGBColor,
    dash: Option<(i32, i32)>,
    best: Vec<(f64, f64)>,
    alpha: Vec<(f64, f64)>,
}

/// A plot to draw.
pub struct Picture {
    series: Vec<Series>,
    title: String,
    unit: &'static str,
    axis: XAxis,
    text: bool,
}

impl Picture {
    /// The picture of `sweep` (series by label, each trace's entry k at x
    /// `axis.first() + k`); `text` when a font exists.
    pub fn new(sweep: &BTreeMap<String, Vec<Trace>>, seen: &Seen, axis: XAxis, text: bool) -> Self {
        let dirs: Vec<&str> = {
            let mut d: Vec<&str> = Vec::new();
            for label in sweep.keys() {
                if let (Some(dir), alg) = split_label(label) {
                    let e = experiment(dir, alg);
                    if !d.contains(&e) {
                        d.push(e);
                    }
                }
            }
            d
        };
        let series = sweep
            .iter()
            .map(|(label, runs)| {
                let (dir, alg) = split_label(label);
                let bests: Vec<&[f64]> = runs.iter().map(|t| t.best.as_slice()).collect();
                let label = match stopped_early(&bests) {
                    0 => label.clone(),
                    k => format!(
                        "{label} ({k} of {} stopped early: last value kept)",
                        runs.len()
                    ),
                };
                Series {
                    label,
                    color: algorithm_color(alg),
                    dash: dir
                        .and_then(|d| dirs.iter().position(|&x| x == experiment(d, alg)))
                        .and_then(|i| i.checked_sub(1))
                        .map(|i| DASHES[i % DASHES.len()]),
                    best: mean_sd_kept(&bests),
                    alpha: mean_sd(&runs.iter().map(|t| t.alpha.as_slice()).collect::<Vec<_>>()),
                }
            })
            .collect();
        let counts: BTreeSet<usize> = sweep.values().map(Vec::len).collect();
        let runs = match (counts.first(), counts.last()) {
            (Some(a), Some(b)) if a == b => format!("{a} run{}", if *a == 1 { "" } else { "s" }),
            (Some(a), Some(b)) => format!("{a}–{b} runs"),
            _ => "no runs".to_string(),
        };
        let scenarios: Vec<&str> = seen.scenarios.iter().map(String::as_str).collect();
        let algorithms: Vec<&str> = seen.algorithms.iter().map(String::as_str).collect();
        Picture {
            series,
            title: format!(
                "{} — {} — {runs} each",
                scenarios.join(", "),
                algorithms.join(", ")
            ),
            unit: return_unit(seen),
            axis,
            text,
        }
    }

    /// Draw onto `root`.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()> {
        root.fill(&WHITE).map_err(plot_err)?;
        let root = if self.text {
            root.titled(&self.title, ("sans-serif", 20))
                .map_err(plot_err)?
        } else {
            root
        };
        let (top, bottom) = root.split_vertically(480);
        let first = self.axis.first();
        let len = self
            .series
            .iter()
            .map(|c| c.best.len())
            .max()
            .unwrap_or(1)
            .max(2) as i32;
        let xs = first..first + len - 1;
        let (lo, hi) = self
            .series
            .iter()
            .flat_map(|c| c.best.iter())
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
        let best_desc = format!("best true return so far ({})", self.unit);
        let mut chart = self.chart(
            &top,
            "mean ± sd over runs",
            xs.clone(),
            (lo - pad)..(hi + pad),
        )?;
        self.mesh(&mut chart, &best_desc)?;
        for s in &self.series {
            let band: Vec<(i32, f64)> = s
                .best
                .iter()
                .enumerate()
                .map(|(k, &(m, sd))| (k as i32 + first, m + sd))
                .chain(
                    s.best
                        .iter()
                        .enumerate()
                        .rev()
                        .map(|(k, &(m, sd))| (k as i32 + first, m - sd)),
                )
                .filter(|p| p.1.is_finite())
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(band, s.color.mix(0.12))))
                .map_err(plot_err)?;
            let points: Vec<(i32, f64)> = s
                .best
                .iter()
                .enumerate()
                .filter(|(_, p)| p.0.is_finite())
                .map(|(k, &(m, _))| (k as i32 + first, m))
                .collect();
            self.line(&mut chart, s, points, true)?;
        }
        if self.text {
            chart
                .configure_series_labels()
                .position(legend_corner(
                    &self
                        .series
                        .iter()
                        .map(|s| s.best.as_slice())
                        .collect::<Vec<_>>(),
                    len,
                    ((lo - pad), (hi + pad)),
                ))
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(plot_err)?;
        }
        let amax = self
            .series
            .iter()
            .flat_map(|c| c.alpha.iter())
            .filter(|p| p.0.is_finite())
            .map(|p| p.0)
            .fold(0.0f64, f64::max)
            .max(1.0);
        let mut chart = self.chart(&bottom, "α_t (mean over runs)", xs, 0f64..amax * 1.05)?;
        self.mesh(&mut chart, "α (dimensionless)")?;
        for s in &self.series {
            let pts: Vec<(i32, f64)> = s
                .alpha
                .iter()
                .enumerate()
                .filter(|(_, p)| p.0.is_finite())
                .map(|(k, p)| (k as i32 + first, p.0))
                .collect();
            if !pts.is_empty() {
                self.line(&mut chart, s, pts, false)?;
            }
        }
        root.present().map_err(plot_err)?;
        Ok(())
    }

    fn chart<'b, DB: DrawingBackend>(
        &self,
        area: &'b DrawingArea<DB, plotters::coord::Shift>,
        caption: &str,
        x: std::ops::Range<i32>,
        y: std::ops::Range<f64>,
    ) -> Result<Chart<'b, DB>> {
        let mut builder = ChartBuilder::on(area);
        builder.margin(15);
        if self.text {
            builder
                .caption(caption, ("sans-serif", 16))
                .x_label_area_size(40)
                .y_label_area_size(70);
        }
        builder.build_cartesian_2d(x, y).map_err(plot_err)
    }

    fn mesh<DB: DrawingBackend>(&self, chart: &mut Chart<'_, DB>, y_desc: &str) -> Result<()> {
        // plotters spells an f64 tick `-40.0`; a reader wants `-40`.
        let y_label = |y: &f64| legend_number(*y, 3);
        let mut mesh = chart.configure_mesh();
        if self.text {
            // An i32 x axis: plotters puts its ticks on whole calls
            // (questions).
            mesh.x_desc(x_desc(self.axis))
                .y_desc(y_desc)
                .y_label_formatter(&y_label);
        } else {
            mesh.disable_x_axis().disable_y_axis();
        }
        mesh.draw().map_err(plot_err)
    }

    /// A series' line, solid or in its dash pattern, labelled once (in the
    /// upper chart, where the legend draws the same pattern).
    fn line<DB: DrawingBackend>(
        &self,
        chart: &mut Chart<'_, DB>,
        s: &Series,
        points: Vec<(i32, f64)>,
        legend: bool,
    ) -> Result<()> {
        let (color, dash) = (s.color, s.dash);
        let style = color.stroke_width(2);
        let anno = if let Some((size, gap)) = dash {
            chart
                .draw_series(DashedLineSeries::new(points, size, gap, style))
                .map_err(plot_err)?
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(plot_err)?
        };
        if legend && self.text {
            anno.label(s.label.as_str()).legend(move |(x, y)| {
                let style = color.stroke_width(2);
                let (size, gap) = dash.unwrap_or((20, 0));
                plotters::element::DashedPathElement::new(
                    vec![(x, y), (x + 20, y)],
                    size,
                    gap,
                    style,
                )
            });
        }
        Ok(())
    }
}

type Chart<'b, DB> = ChartContext<
    'b,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordi32, plotters::coord::types::RangedCoordf64>,
>;

/// The corner of the upper chart where the legend covers the fewest
/// points of the mean curves (and their bands' edges), so it hides no
/// curve it can avoid (it hid Expert-Only's after call 430 of the full
/// maze sweep, always at the lower right). The legend is taken to span
/// 40 % of the width and 24 px per series of the chart's ≈ 420 px height.
/// On a tie: lower right, upper right, upper left, lower left. `len`:
/// the entries of the longest curve (calls, or questions + 1).
fn legend_corner(
    series: &[&[(f64, f64)]],
    len: i32,
    (y_lo, y_hi): (f64, f64),
) -> SeriesLabelPosition {
    let w = 0.4;
    let h = ((series.len() as f64 * 24.0 + 16.0) / 420.0).min(0.6);
    let corners = [
        (SeriesLabelPosition::LowerRight, (1.0 - w, 1.0), (0.0, h)),
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - w, 1.0),
            (1.0 - h, 1.0),
        ),
        (SeriesLabelPosition::UpperLeft, (0.0, w), (1.0 - h, 1.0)),
        (SeriesLabelPosition::LowerLeft, (0.0, w), (0.0, h)),
    ];
    let span = (y_hi - y_lo).max(1e-12);
    let x_span = f64::from((len - 1).max(1));
    let points: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| {
            s.iter().enumerate().flat_map(move |(k, &(m, sd))| {
                let x = k as f64 / x_span;
                [m, m - sd, m + sd]
                    .into_iter()
                    .filter(|v| v.is_finite())
                    .map(move |v| (x, (v - y_lo) / span))
            })
        })
        .collect();
    let mut best = (usize::MAX, SeriesLabelPosition::LowerRight);
    for (pos, (x0, x1), (y0, y1)) in corners {
        let covered = points
            .iter()
            .filter(|(x, y)| (x0..=x1).contains(x) && (y0..=y1).contains(y))
            .count();
        if covered < best.0 {
            best = (covered, pos);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::{experiment, legend_corner};
    use plotters::chart::SeriesLabelPosition;

    #[test]
    fn the_legend_goes_where_no_curve_is() {
        // A curve rising to the top right and one staying low on the
        // right (Expert-Only's, late in the full maze sweep): the lower
        // right hides it, the upper left is free.
        let rising: Vec<(f64, f64)> = (0..100).map(|k| (f64::from(k), 0.0)).collect();
        let low: Vec<(f64, f64)> = (0..100).map(|_| (5.0, 0.0)).collect();
        let corner = legend_corner(&[&rising, &low], 100, (0.0, 100.0));
        assert!(matches!(corner, SeriesLabelPosition::UpperLeft));
        // Curves all in the upper half: the lower right stays.
        let high: Vec<(f64, f64)> = (0..100).map(|_| (90.0, 0.0)).collect();
        let corner = legend_corner(&[&high], 100, (0.0, 100.0));
        assert!(matches!(corner, SeriesLabelPosition::LowerRight));
    }

    #[test]
    fn an_algorithm_directory_belongs_to_the_experiment_above_it() {
        assert_eq!(experiment("study/cell/ppl-bvr", "ppl-bvr"), "study/cell");
        assert_eq!(experiment("study/cell", "ppl-bvr"), "study/cell");
        // Only a whole last component is the algorithm's directory.
        assert_eq!(
            experiment("study/my-ppl-bvr", "ppl-bvr"),
            "study/my-ppl-bvr"
        );
        assert_eq!(experiment("ppl-bvr", "ppl-bvr"), "ppl-bvr");
    }
}
