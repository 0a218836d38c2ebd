//! Polishing: once coordinate descent has found the optimum's free set
//! (the pairs with 0 < α < C), one dense solve puts their margins at
//! exactly 1, where coordinate descent would take many passes to converge
//! on it. Redundant pairs (d_q a combination of other free pairs', common
//! in a ranking: rank(D) ≤ items − 1) make Q_FF singular, hence the
//! pivoted factorisation; pairs whose solution leaves the box are fixed at
//! the bound and the rest solved again. The caller's certificate decides:
//! a polish that does not improve the dual is undone.

use super::Dcd;
use crate::rank::dense;

/// Relative gap below which the free pairs (0 < α < C) are taken to be
/// the optimum's and polished by an exact solve; coordinate descent finds
/// that set in a few passes, then converges slowly on it.
pub(super) const BELOW: f64 = 1e-4;

/// Factor by which the gap must shrink before the next polishing attempt,
/// so that failed attempts cost a bounded share of the passes.
pub(super) const STEP: f64 = 0.1;

/// Most free pairs polished: the dense solve costs |F|³/3.
const MAX_FREE: usize = 400;

/// Rounds of fixing the pairs that left the box in one polishing attempt.
const ROUNDS: usize = 8;

/// Pivots below this fraction of the largest diagonal count as zero in
/// the polishing solve (redundant pairs make Q_FF singular).
const RANK_TOLERANCE: f64 = 1e-11;

impl Dcd<'_> {
    /// Take the pairs with 0 < α < C as the optimum's free set and solve
    /// for their α with the others fixed, so that their margins are
    /// exactly 1 (zero gradient): Q_FF Δ = −G_F. Redundant free pairs
    /// (d_q a combination of other free pairs', which makes Q_FF singular)
    /// keep their α: the pivoted factorisation solves on an independent
    /// subset. Kept only if α stays in the box and the dual does not get
    /// worse; the certificate is up to date either way.
    pub(super) fn polish(&mut self) {
        let c = self.c;
        let free: Vec<usize> = (0..self.alpha.len())
            .filter(|&i| self.alpha[i] > 0.0 && self.alpha[i] < c)
            .collect();
        let n = free.len();
        if n == 0 || n > MAX_FREE {
            return;
        }
        let mut q = vec![0.0; n * n];
        let mut scratch = vec![0.0; self.w.len()];
        for (a, &i) in free.iter().enumerate() {
            self.scatter(i, 1.0, &mut scratch);
            for (b, &k) in free.iter().enumerate().skip(a) {
                let v = self.difference_dot(k, &scratch);
                q[a * n + b] = v;
                q[b * n + a] = v;
            }
            self.scatter(i, -1.0, &mut scratch);
        }
        // Zero-gradient right-hand side at the current α: 1 − margin.
        let rhs: Vec<f64> = free
            .iter()
            .map(|&i| {
                let (p, o) = self.pairs[i];
                1.0 - (self.scores[p] - self.scores[o])
            })
            .collect();
        let Some(candidate) = self.free_solution(&free, &q, &rhs) else {
            return;
        };
        let before = (self.certificate, self.alpha.clone());
        for (&i, &v) in free.iter().zip(&candidate) {
            self.alpha[i] = v;
        }
        self.certify();
        if self.certificate.dual < before.0.dual {
            self.alpha = before.1;
            self.certify();
        }
    }

    /// New α for the pairs `free` (Q_FF = `q`, residual `rhs`): solve
    /// Q_FF Δ = rhs; pairs that leave the box [0, C] are fixed at the bound
    /// they crossed and the rest solved again, for at most
    /// [`ROUNDS`] rounds (a primal active-set method). None if it
    /// does not settle.
    fn free_solution(&self, free: &[usize], q: &[f64], rhs: &[f64]) -> Option<Vec<f64>> {
        let (n, c) = (free.len(), self.c);
        // Rounding of a solve that lands on a bound.
        let slack = 1e-12 * c;
        let start: Vec<f64> = free.iter().map(|&i| self.alpha[i]).collect();
        let mut value = start.clone();
        let mut open: Vec<usize> = (0..n).collect();
        for _ in 0..ROUNDS {
            // Residual with the fixed pairs at their bounds.
            let m = open.len();
            let sub_rhs: Vec<f64> = open
                .iter()
                .map(|&a| {
                    let moved: f64 = (0..n)
                        .filter(|&b| value[b] != start[b])
                        .map(|b| q[a * n + b] * (value[b] - start[b]))
                        .sum();
                    rhs[a] - moved
                })
                .collect();
            let sub_q: Vec<f64> = open
                .iter()
                .flat_map(|&a| open.iter().map(move |&b| q[a * n + b]))
                .collect();
            let (chosen, delta) =
                dense::pivoted_cholesky_solve(&sub_q, m, &sub_rhs, RANK_TOLERANCE);
            let mut trial = value.clone();
            for (&k, d) in chosen.iter().zip(&delta) {
                trial[open[k]] = start[open[k]] + d;
            }
            let mut crossed = false;
            open.retain(|&a| {
                let v = trial[a];
                if v < -slack || v > c + slack {
                    value[a] = if v < 0.0 { 0.0 } else { c };
                    crossed = true;
                    false
                } else {
                    true
                }
            });
            if !crossed {
                for &a in &open {
                    value[a] = trial[a].clamp(0.0, c);
                }
                return Some(value);
            }
        }
        None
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
