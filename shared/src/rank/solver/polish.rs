//! Polishing: once coordinate descent has (nearly) found the optimum's free
//! set — the pairs with 0 < α < C — the dual restricted to those pairs, a
//! small dense box QP, is solved outright ([`crate::rank::boxqp`]). It ends
//! coordinate descent's slow tail, and the zigzag it falls into when two
//! pair differences are nearly parallel. The caller's certificate decides:
//! a polish that does not improve the dual is undone.

use super::Dcd;
use crate::rank::boxqp::{self, BoxQp};

/// Relative gap below which the free pairs are taken to be the optimum's
/// and polished; coordinate descent finds that set in a few passes, then
/// converges slowly on it.
pub(super) const BELOW: f64 = 1e-4;

/// Factor by which the gap must shrink before the next polishing attempt,
/// so that failed attempts cost a bounded share of the passes.
pub(super) const STEP: f64 = 0.1;

/// Certificates without a tenfold drop of the gap that count as a stall,
/// which is polished whatever the gap (up to [`MAX_FREE_STALLED`] pairs).
pub(super) const STALL: usize = 50;

/// Most free pairs polished on schedule: the dense solve costs |F|³/3 per
/// round, more than coordinate descent's tail beyond this (measured on the
/// bench's archives: 100 policies have ~100 free pairs, 316 have ~400).
pub(super) const MAX_FREE: usize = 200;

/// Most free pairs polished when coordinate descent has stalled.
pub(super) const MAX_FREE_STALLED: usize = 2000;

/// The box QP's settings.
const SETTINGS: BoxQp = BoxQp {
    // Rounds: each factorises the open block once.
    rounds: 40,
    // Redundant pairs make Q_FF singular.
    rank_tolerance: 1e-11,
    // Gradients are margins − 1: dimensionless.
    gradient_tolerance: 1e-10,
};

/// The settings for a problem whose pairs span many orders of magnitude
/// (solved in units of each pair's length): its long pairs' margins are
/// their aims (`scaled::aim`) to 10⁻¹² of their length, so their
/// gradients must be settled well below that.
const SCALED: BoxQp = BoxQp {
    rounds: 40,
    rank_tolerance: 1e-13,
    gradient_tolerance: 1e-15,
};

impl Dcd<'_> {
    /// Solve the dual over the pairs with 0 < α < C, the others fixed, if
    /// there are at most `max_free` of them; keep the result if the dual
    /// does not get worse. The certificate is up to date either way.
    pub(super) fn polish(&mut self, max_free: usize) {
        let c = self.c;
        let free: Vec<usize> = (0..self.alpha.len())
            .filter(|&i| self.alpha[i] > 0.0 && self.alpha[i] < c)
            .collect();
        let n = free.len();
        // A badly scaled problem's free set is polished on schedule only:
        // in its units the dense solve settles far slower (up to 40 rounds
        // of |F|³/3 each), and a two-robot PPL_param archive of ~900 free
        // pairs spent 20–28 s a fit there, every call.
        let most = if self.well_scaled {
            max_free
        } else {
            max_free.min(MAX_FREE)
        };
        if n == 0 || n > most {
            return;
        }
        // In units of each pair's length (1 for a well-scaled problem, so
        // its arithmetic is exactly the unscaled one): Q_ab/(u_a·u_b) has a
        // unit diagonal however many orders of magnitude the pairs span.
        let unit: Vec<f64> = free.iter().map(|&i| self.unit[i]).collect();
        let mut q = vec![0.0; n * n];
        let mut scratch = vec![0.0; self.w.len()];
        for (a, &i) in free.iter().enumerate() {
            self.scatter(i, 1.0, &mut scratch);
            for (b, &k) in free.iter().enumerate().skip(a) {
                let v = self.difference_dot(k, &scratch) / (unit[a] * unit[b]);
                q[a * n + b] = v;
                q[b * n + a] = v;
            }
            self.scatter(i, -1.0, &mut scratch);
        }
        // The dual's gradient at the current α: margin − aim (1 but for
        // pairs too long for f64 to see a margin of 1).
        let g0: Vec<f64> = free
            .iter()
            .zip(&unit)
            .map(|(&i, u)| {
                let (p, o) = self.pairs[i];
                (self.scores[p] - self.scores[o] - self.aims[i]) / u
            })
            .collect();
        let x0: Vec<f64> = free
            .iter()
            .zip(&unit)
            .map(|(&i, u)| self.alpha[i] * u)
            .collect();
        let upper: Vec<f64> = unit.iter().map(|u| c * u).collect();
        let settings = if self.well_scaled { SETTINGS } else { SCALED };
        let (x, _settled) = boxqp::solve(&settings, &q, &x0, &g0, &upper);
        let before = (self.certificate, self.alpha.clone());
        for ((&i, &v), u) in free.iter().zip(&x).zip(&unit) {
            self.alpha[i] = (v / u).min(c);
        }
        self.certify();
        if self.certificate.dual < before.0.dual {
            self.alpha = before.1;
            self.certify();
        }
    }

    /// scratch += sign·d_i.
    fn scatter(&self, i: usize, sign: f64, scratch: &mut [f64]) {
        let (p, o) = self.pairs[i];
        for &(j, v) in &self.features[p].entries {
            scratch[j as usize] += sign * v;
        }
        for &(j, v) in &self.features[o].entries {
            scratch[j as usize] -= sign * v;
        }
    }

    /// ⟨d_i, x⟩.
    fn difference_dot(&self, i: usize, x: &[f64]) -> f64 {
        let (p, o) = self.pairs[i];
        self.features[p].dot(x) - self.features[o].dot(x)
    }
}
