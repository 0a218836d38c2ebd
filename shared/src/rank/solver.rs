//! Dual coordinate descent for problem (P) (Hsieh, Chang, Lin, Keerthi,
//! Sundararajan, ICML 2008: the L1-loss linear SVM without bias, on the
//! pair differences d_p = f[p] − f[o]).
//!
//! The dual is min ½ αᵀQα − Σα over 0 ≤ α ≤ C_eff with Q_pq = ⟨d_p, d_q⟩ and
//! w = Σ α_p d_p. One coordinate step is exact: α_p ← clip(α_p − G_p/Q_pp)
//! with G_p = ⟨w, d_p⟩ − 1, then w += Δα_p·d_p; d_p is never stored, its
//! two (sparse) features are used instead, so memory stays O(items + pairs).
//! Passes visit only the pairs that can move: at every certificate the
//! exact gradient of every pair comes cheaply from the items' scores
//! ⟨w, f_k⟩, so pairs at a bound with a gradient pushing outward are left
//! out (Hsieh's shrinking, §3.2) until the next certificate, and brought
//! back as soon as they violate the optimality conditions.
//!
//! Once the gap is small, the free pairs (0 < α < C) are polished by an
//! exact solve ([`polish`]), which ends coordinate descent's slow tail.
//!
//! Stopping is not a heuristic: at every certificate (after a few passes,
//! and after a polish) w is recomputed from α and the duality gap P(w) − D(α), an upper bound on
//! P(w) − P*, is compared with `tolerance · P(w)`.

mod interior;
mod polish;
mod scaled;

use super::{effective_c, RankModel, RankParams, RankProblem};
use crate::bvr::Mu;
use crate::rng::Rng;
use crate::{Error, ErrorKind, Result};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use scaled::{aim, norm_span, Rescue, Stall, WELL_SCALED_SPAN};

/// Passes before [`fit`] gives up. PPL-sized problems (DESIGN §4: ≤ 1000
/// dims, ≤ ~50k pairs) take 5–150 passes to the default tolerance (the
/// bench's archives of 100 and 316 policies).
pub const MAX_EPOCHS: usize = 100_000;

/// Seed of the stream that shuffles the pairs each pass (DESIGN §11: all
/// randomness from seeded ChaCha). The optimum does not depend on it; only
/// the path to it does, so it is fixed rather than taken from a run seed.
const PERMUTATION_SEED: u64 = 0x5241_4e4b_5356_4d31; // "RANKSVM1"

/// Passes over one working set before the next certificate: this many
/// times pairs / |working set|, so that the O(pairs) certificate costs
/// about as much as the passes between two of them (tuned on the bench's
/// 100- and 316-policy archives).
const INNER_RATIO: f64 = 0.05;

/// Most passes over one working set before the next certificate.
const MAX_INNER_PASSES: usize = 16;

/// Solve problem (P) under `params`, starting from `warm`'s dual variables
/// if given (new pairs start at 0).
///
/// A warm start is valid for any problem: dual variables are only a
/// starting point, clipped into the new box [0, C_eff] (scaled by the ratio
/// of the C_eff's first, so pairs at the bound stay there when C_eff
/// changes, e.g. under `dlib`). It speeds things up when the new problem's
/// pairs extend the old ones as a prefix — what
/// [`RankProblem::push_ranked`] does; `dims` may grow.
///
/// Errors: [`ErrorKind::Input`] for an invalid problem or parameters,
/// [`ErrorKind::Numeric`] if the gap is still too large after
/// [`RankParams::max_passes`] passes.
pub fn fit(
    problem: &RankProblem,
    params: &RankParams,
    warm: Option<&RankModel>,
) -> Result<RankModel> {
    match fit_within_limit(problem, params, warm)? {
        Fitted::Converged(model) => Ok(model),
        Fitted::PassLimit { error, .. } => Err(error),
    }
}

/// What [`fit_within_limit`] ends with.
#[derive(Debug)]
pub enum Fitted {
    /// The gap is within the tolerance.
    Converged(RankModel),
    /// [`RankParams::max_passes`] ran out first: the last iterate (dual
    /// feasible; its `gap` says how far from optimal it may be) and the
    /// error [`fit`] would return.
    PassLimit {
        /// The last iterate.
        model: RankModel,
        /// The [`ErrorKind::Numeric`] error naming the gap reached.
        error: Error,
    },
}

/// [`fit`], but when the pass limit is reached the last iterate is handed
/// back with the error instead of being dropped — for a caller (the PPL
/// loop) that would rather go on with a best-effort J_t and record it than
/// lose a run. Input errors are still errors.
pub fn fit_within_limit(
    problem: &RankProblem,
    params: &RankParams,
    warm: Option<&RankModel>,
) -> Result<Fitted> {
    fit_cancellable(problem, params, warm, &|| false)
}

/// [`fit_within_limit`] that asks `cancel` before every pass and every
/// certificate (each O(pairs), a fraction of a second on millions of
/// pairs) and stops with an [`ErrorKind::Interrupted`] error once it says
/// yes — so `rank fit` on a huge file stops within a second of Ctrl-C.
/// Asking changes nothing else: the passes are those of
/// [`fit_within_limit`].
pub fn fit_cancellable(
    problem: &RankProblem,
    params: &RankParams,
    warm: Option<&RankModel>,
    cancel: &dyn Fn() -> bool,
) -> Result<Fitted> {
    params.validate()?;
    problem.validate()?;
    let c = effective_c(params, problem);
    let mut dcd = Dcd::new(problem, c, warm);
    let (epochs, converged) = dcd.run(params, cancel).ok_or_else(|| {
        Error::interrupted(format!(
            "the RankSVM fit ({} pairs) stopped on request before its gap certificate",
            problem.pairs.len()
        ))
    })?;
    let error = (!converged).then(|| dcd.not_converged(params.tolerance, epochs));
    let cert = dcd.certificate;
    let model = RankModel {
        w: dcd.w,
        objective: cert.primal,
        iterations: epochs,
        alpha: dcd.alpha,
        c_effective: c,
        gap: cert.gap(),
    };
    Ok(match error {
        None => Fitted::Converged(model),
        Some(error) => Fitted::PassLimit { model, error },
    })
}

/// Primal and dual objectives at the current α and w = w(α).
#[derive(Debug, Clone, Copy)]
struct Certificate {
    primal: f64,
    dual: f64,
}

impl Certificate {
    /// P(w) − D(α) ≥ P(w) − P*; rounding may make it slightly negative.
    fn gap(&self) -> f64 {
        (self.primal - self.dual).max(0.0)
    }

    /// An infinite objective certifies nothing (∞ ≤ tolerance·∞ would).
    fn within(&self, tolerance: f64) -> bool {
        self.primal.is_finite() && self.gap() <= tolerance * self.primal
    }
}

/// The solver's state.
struct Dcd<'a> {
    features: &'a [Mu],
    pairs: &'a [(usize, usize)],
    c: f64,
    /// Q_pp = ‖d_p‖².
    q_diag: Vec<f64>,
    /// The margin each pair's steps aim at ([`aim`]).
    aims: Vec<f64>,
    /// The items' norms span at most [`WELL_SCALED_SPAN`].
    well_scaled: bool,
    /// Each pair's unit for the polish: 1 when `well_scaled`, else ‖d_p‖.
    unit: Vec<f64>,
    /// Every item's squared norm is a finite f64.
    representable: bool,
    alpha: Vec<f64>,
    /// w = Σ α_p d_p, updated step by step, recomputed after each pass.
    w: Vec<f64>,
    /// ⟨w, f_k⟩ per item at the last [`Dcd::certify`].
    scores: Vec<f64>,
    certificate: Certificate,
}

impl<'a> Dcd<'a> {
    fn new(problem: &'a RankProblem, c: f64, warm: Option<&RankModel>) -> Self {
        let pairs = &problem.pairs[..];
        let mut alpha = vec![0.0; pairs.len()];
        if let Some(warm) = warm {
            let scale = if warm.c_effective.is_finite() && warm.c_effective > 0.0 {
                c / warm.c_effective
            } else {
                1.0
            };
            for (a, &old) in alpha.iter_mut().zip(&warm.alpha) {
                let scaled = old * scale;
                // NaN fails both comparisons of clamp's input; keep it out.
                *a = if scaled.is_nan() {
                    0.0
                } else {
                    scaled.clamp(0.0, c)
                };
            }
        }
        let q_diag = diagonal(&problem.features, pairs, problem.dims);
        let (low, high) = norm_span(&problem.features);
        let well_scaled = high <= low * WELL_SCALED_SPAN;
        let unit = if well_scaled {
            vec![1.0; pairs.len()]
        } else {
            q_diag
                .iter()
                .map(|&q| if q > 0.0 { q.sqrt() } else { 1.0 })
                .collect()
        };
        let mut dcd = Dcd {
            features: &problem.features,
            pairs,
            c,
            aims: q_diag.iter().map(|&q| aim(q)).collect(),
            well_scaled,
            unit,
            representable: (high * high).is_finite(),
            q_diag,
            alpha,
            w: vec![0.0; problem.dims],
            scores: vec![0.0; problem.features.len()],
            certificate: Certificate {
                primal: 0.0,
                dual: 0.0,
            },
        };
        dcd.certify();
        dcd
    }

    /// Passes until the gap is within `tolerance` or `max_passes` have
    /// run; returns their number and whether the gap was reached, or
    /// `None` once `cancel` says stop (asked before each pass and each
    /// certificate).
    fn run(&mut self, params: &RankParams, cancel: &dyn Fn() -> bool) -> Option<(usize, bool)> {
        let (tolerance, max_passes) = (params.tolerance, params.max_passes);
        let mut rng = Rng::seed_from_u64(PERMUTATION_SEED);
        let mut epochs = 0;
        let mut next_polish = polish::BELOW;
        // The gap when it last dropped tenfold, and certificates since.
        let (mut stall_reference, mut stalled_for) = (f64::INFINITY, 0);
        // When to hand the fit to the interior-point method (once).
        let mut hard = interior::Switch::after(params.interior_after);
        // What a badly scaled fit does past its interior-point attempt.
        let mut rescue = Rescue::new(self.alpha.iter().any(|&a| a > 0.0));
        while !self.certificate.within(tolerance) {
            if epochs >= max_passes {
                return Some((epochs, false));
            }
            if rescue.out_of_passes(epochs) {
                rescue.give_up(self);
                return Some((epochs, false));
            }
            let mut active = self.working_set();
            // A certificate costs O(pairs), a pass O(|active|·nnz): balance them.
            let inner = ((self.pairs.len() as f64 * INNER_RATIO) / active.len().max(1) as f64)
                .clamp(1.0, MAX_INNER_PASSES as f64) as usize;
            for _ in 0..inner.min(max_passes - epochs) {
                if cancel() {
                    return None;
                }
                epochs += 1;
                active.shuffle(&mut rng);
                self.pass(&active);
                hard.count_pass(self, &active);
            }
            if cancel() {
                return None;
            }
            self.certify();
            let relative_gap = self.certificate.gap() / self.certificate.primal;
            if relative_gap <= tolerance {
                break;
            }
            if relative_gap <= stall_reference * polish::STEP {
                (stall_reference, stalled_for) = (relative_gap, 0);
            } else {
                stalled_for += 1;
            }
            if relative_gap <= next_polish {
                self.polish(polish::MAX_FREE);
                next_polish = relative_gap * polish::STEP;
            } else if stalled_for >= polish::STALL {
                self.polish(polish::MAX_FREE_STALLED);
                (stall_reference, stalled_for) = (relative_gap, 0);
                if hard.tried() && !self.well_scaled {
                    match rescue.at_stall(self, tolerance, epochs) {
                        Stall::Certified => break,
                        Stall::Moving => {}
                        Stall::Restarted => {
                            (stall_reference, stalled_for) = (f64::INFINITY, 0);
                            next_polish = polish::BELOW;
                            continue;
                        }
                        Stall::Stuck => {
                            rescue.give_up(self);
                            return Some((epochs, false));
                        }
                    }
                }
            }
            // The interior-point method, once due. Where it does not certify
            // (`rank_reference`'s proptest found well-scaled such problems:
            // 11 pairs, norms 1.4–3.1) coordinate descent goes on from the
            // best point it kept, to the pass limit, as it did before the
            // method existed.
            if hard.due(self, epochs) {
                if self.interior(&mut hard, tolerance, cancel)? {
                    break;
                }
                rescue.after_interior(self, epochs);
                if !self.representable {
                    // Squared norms past f64's range (|θ| ≈ 10¹⁵⁴, PPL_param's
                    // last calls before its ES diverges): no Gram entry is a
                    // number, so no pass can do better than the point kept.
                    return Some((epochs, false));
                }
            }
        }
        Some((epochs, true))
    }

    /// The pairs that can move, from the exact gradients of the last
    /// [`Dcd::certify`]: the free ones and those at a bound whose gradient
    /// points into the box (projected gradient ≠ 0). This is Hsieh's
    /// shrinking without its guesswork: a pair left out is one that
    /// satisfies the optimality conditions now, and it is back after the
    /// next certificate if it violates them then.
    fn working_set(&self) -> Vec<usize> {
        let c = self.c;
        (0..self.alpha.len())
            .filter(|&i| {
                let (p, o) = self.pairs[i];
                let g = self.scores[p] - self.scores[o] - self.aims[i];
                let a = self.alpha[i];
                if a <= 0.0 {
                    g < 0.0
                } else if a >= c {
                    g > 0.0
                } else {
                    true
                }
            })
            .collect()
    }

    /// One pass of coordinate steps over `active`.
    fn pass(&mut self, active: &[usize]) {
        let c = self.c;
        for &i in active {
            let (p, o) = self.pairs[i];
            let g = self.features[p].dot(&self.w) - self.features[o].dot(&self.w) - self.aims[i];
            let a = self.alpha[i];
            let pg = if a <= 0.0 {
                g.min(0.0)
            } else if a >= c {
                g.max(0.0)
            } else {
                g
            };
            if pg != 0.0 {
                let q = self.q_diag[i];
                // Q_pp = 0 (identical features): the dual term is −α, so α = C.
                let new = if q > 0.0 {
                    (a - g / q).clamp(0.0, c)
                } else {
                    c
                };
                self.step(i, new);
            }
        }
    }

    /// α_i ← new, w += (new − α_i)·d_i. α_i is set, not incremented, so
    /// that a clipped value sits exactly on its bound.
    fn step(&mut self, i: usize, new: f64) {
        let delta = new - self.alpha[i];
        self.alpha[i] = new;
        let (p, o) = self.pairs[i];
        for &(j, v) in &self.features[p].entries {
            self.w[j as usize] += delta * v;
        }
        for &(j, v) in &self.features[o].entries {
            self.w[j as usize] -= delta * v;
        }
    }

    /// Recompute w from α exactly (no drift from the steps), then the
    /// primal and dual objectives.
    fn certify(&mut self) {
        let mut beta = vec![0.0; self.features.len()];
        for (&(p, o), &a) in self.pairs.iter().zip(&self.alpha) {
            beta[p] += a;
            beta[o] -= a;
        }
        self.w.iter_mut().for_each(|x| *x = 0.0);
        for (f, &b) in self.features.iter().zip(&beta) {
            if b != 0.0 {
                for &(j, v) in &f.entries {
                    self.w[j as usize] += b * v;
                }
            }
        }
        for (s, f) in self.scores.iter_mut().zip(self.features) {
            *s = f.dot(&self.w);
        }
        let scores = &self.scores;
        let hinge: f64 = self
            .pairs
            .iter()
            .map(|&(p, o)| (1.0 - (scores[p] - scores[o])).max(0.0))
            .sum();
        let half_norm = 0.5 * self.w.iter().map(|x| x * x).sum::<f64>();
        self.certificate = Certificate {
            primal: half_norm + self.c * hinge,
            dual: self.alpha.iter().sum::<f64>() - half_norm,
        };
    }

    fn not_converged(&self, tolerance: f64, epochs: usize) -> Error {
        let cert = self.certificate;
        let (low, high) = norm_span(self.features);
        Error::new(
            ErrorKind::Numeric,
            format!(
                "RankSVM did not reach relative gap {tolerance:e} in {epochs} passes \
                 ({} pairs, objective {}, gap {:e}; the items' norms span {low:.3e} to {high:.3e})",
                self.pairs.len(),
                cert.primal,
                cert.gap()
            ),
        )
        .with_hint(
            "loosen the tolerance, or rescale features that differ by many orders of magnitude \
             (for PPL_param: bound θ with learning.es.theta_box)",
        )
    }
}

/// ‖f[p] − f[o]‖² for every pair, as ‖f_p‖² + ‖f_o‖² − 2⟨f_p, f_o⟩ (one
/// sparse dot per pair against the preferred item scattered densely);
/// where that cancels to below [`CANCELLATION`] of the norms it is
/// recomputed from the difference itself, so identical features give
/// exactly 0 and near-identical ones an accurate curvature.
fn diagonal(features: &[Mu], pairs: &[(usize, usize)], dims: usize) -> Vec<f64> {
    let norms: Vec<f64> = features
        .iter()
        .map(|f| f.entries.iter().map(|&(_, v)| v * v).sum())
        .collect();
    // Pairs by preferred item, so each item is scattered once.
    let mut by_preferred: Vec<usize> = (0..pairs.len()).collect();
    by_preferred.sort_unstable_by_key(|&i| pairs[i].0);
    let mut q = vec![0.0; pairs.len()];
    let mut scratch = vec![0.0; dims];
    let mut scattered: Option<usize> = None;
    for &i in &by_preferred {
        let (p, o) = pairs[i];
        if scattered != Some(p) {
            if let Some(old) = scattered {
                for &(j, _) in &features[old].entries {
                    scratch[j as usize] = 0.0;
                }
            }
            for &(j, v) in &features[p].entries {
                scratch[j as usize] += v;
            }
            scattered = Some(p);
        }
        let cross = features[o].dot(&scratch);
        let sum = norms[p] + norms[o];
        let fast = sum - 2.0 * cross;
        q[i] = if fast > CANCELLATION * sum {
            fast
        } else {
            exact_difference_norm(&features[p], &features[o])
        };
    }
    q
}

/// Below this fraction of ‖f_p‖² + ‖f_o‖², ‖f_p − f_o‖² from the
/// expanded form has lost too many digits and is recomputed.
const CANCELLATION: f64 = 1e-6;

/// ‖f − g‖² summed from the difference, coordinate by coordinate.
fn exact_difference_norm(f: &Mu, g: &Mu) -> f64 {
    let mut terms: Vec<(u32, f64)> = f
        .entries
        .iter()
        .copied()
        .chain(g.entries.iter().map(|&(j, v)| (j, -v)))
        .collect();
    terms.sort_unstable_by_key(|t| t.0);
    terms
        .chunk_by(|a, b| a.0 == b.0)
        .map(|run| run.iter().map(|t| t.1).sum::<f64>().powi(2))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    fn problem() -> RankProblem {
        let mut p = RankProblem::new();
        let items = (0..40).map(|i| {
            let f = Mu::from_dense(&[(i % 7) as f64, (i % 3) as f64, 1.0 + (i % 5) as f64]);
            (f, i as f64)
        });
        p.push_query(items);
        p
    }

    #[test]
    fn a_cancelled_fit_is_interrupted_and_an_uncancelled_one_is_unchanged() {
        let (p, params) = (problem(), RankParams::default());
        let asked = Cell::new(0);
        let cancel = || {
            asked.set(asked.get() + 1);
            true
        };
        let e = fit_cancellable(&p, &params, None, &cancel).unwrap_err();
        assert_eq!(asked.get(), 1, "stopped at the first question");
        assert_eq!(e.kind(), ErrorKind::Interrupted);
        assert!(e.message().contains("stopped on request"), "{e}");
        let never = fit_cancellable(&p, &params, None, &|| false).unwrap();
        let plain = fit_within_limit(&p, &params, None).unwrap();
        match (never, plain) {
            (Fitted::Converged(a), Fitted::Converged(b)) => assert_eq!(a, b),
            other => panic!("{other:?}"),
        }
    }
}
