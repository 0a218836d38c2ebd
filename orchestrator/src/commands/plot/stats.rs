//! What `plot` computes from the runs it reads, for its table
//! (`mod.rs`) and its picture (`draw.rs`): a run's trace and the
//! mean ± sd across runs.

use std::path::PathBuf;

/// One run's trace, as read from its calls.csv.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// Best true return so far, per call.
    pub best: Vec<f64>,
    /// α per call (NaN where the algorithm has none).
    pub alpha: Vec<f64>,
    /// First call whose policy reached the goal (from summary.json).
    pub calls_to_goal: Option<usize>,
    /// Questions asked at each call (summary.json's `questions_per_call`;
    /// None for runs made before they were recorded, and the 2-D RiverSwim).
    pub questions: Option<Vec<usize>>,
    /// The file that records (or would record) the run's questions, named
    /// when they are missing: its summary.json, or a 2-D RiverSwim run's
    /// file.
    pub source: PathBuf,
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
    mean_sd_of(series, |s, k| s.get(k))
}

/// Mean and standard deviation across runs of best-so-far curves, per
/// call: a run that stopped early (PPL_param's divergence) keeps its last
/// value in every later call, so the curve stays a mean over every run of
/// the series and never climbs because the worse runs dropped out.
pub fn mean_sd_kept(series: &[&[f64]]) -> Vec<(f64, f64)> {
    mean_sd_of(series, |s, k| s.get(k).or(s.last()))
}

/// Mean and standard deviation per call k of what `value(run, k)` gives
/// (the finite values only), up to the longest run.
fn mean_sd_of<'s>(
    series: &[&'s [f64]],
    value: impl Fn(&'s [f64], usize) -> Option<&'s f64>,
) -> Vec<(f64, f64)> {
    let len = series.iter().map(|s| s.len()).max().unwrap_or(0);
    (0..len)
        .map(|k| {
            let v: Vec<f64> = series
                .iter()
                .filter_map(|s| value(s, k).copied())
                .filter(|x| x.is_finite())
                .collect();
            mean_and_sd(&v)
        })
        .collect()
}

/// Runs of `series` shorter than its longest (stopped early).
pub fn stopped_early(series: &[&[f64]]) -> usize {
    let len = series.iter().map(|s| s.len()).max().unwrap_or(0);
    series.iter().filter(|s| s.len() < len).count()
}

/// `values` (one per call) against questions asked, `asked[k]` at call
/// k + 1: entry q is the value of the last call all of whose questions
/// were asked once q questions had been asked in all (a call's value is
/// known when its questions are answered), up to the run's total; NaN
/// before the first call's questions are all asked (Expert-Only counted
/// per iteration asks λ − 1 at its first call). Calls that ask nothing
/// share their predecessor's q, and the later value holds.
pub fn on_questions(values: &[f64], asked: &[usize]) -> Vec<f64> {
    let total: usize = asked.iter().sum();
    let mut at: Vec<Option<f64>> = vec![None; total + 1];
    let mut q = 0;
    for (&v, &a) in values.iter().zip(asked) {
        q += a;
        at[q] = Some(v);
    }
    let mut held = f64::NAN;
    at.into_iter()
        .map(|v| {
            if let Some(v) = v {
                held = v;
            }
            held
        })
        .collect()
}

/// First call (1-based) at which a mean curve reaches `level`.
pub fn calls_to_level(curve: &[(f64, f64)], level: f64) -> Option<usize> {
    curve.iter().position(|&(m, _)| m >= level).map(|k| k + 1)
}
