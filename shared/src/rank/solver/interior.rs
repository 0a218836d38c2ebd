//! The hard phase: when coordinate descent has run long without
//! certifying, (P) is handed to the interior-point method
//! ([`crate::rank::interior`]), every iterate of which is judged by the
//! same exact certificate as coordinate descent's. Why coordinate descent
//! stalls on these problems, and why it is kept for the others, is in
//! docs/DESIGN.md §4.

use super::Dcd;
use crate::rank::interior::{self, Judged};

/// Interior-point iterations the switch budgets for (Mehrotra's method
/// takes 20–30 on the study's fixtures).
const EXPECTED_ITERATIONS: f64 = 30.0;

/// One multiply-add of the interior-point method's dense products costs
/// this fraction of one sparse multiply-add of a coordinate step (measured
/// on the fixtures of `shared/tests/rank_fixtures.rs`: 0.6 ns against
/// 15 ns).
const DENSE_COST: f64 = 1.0 / 25.0;

/// Most interior-point iterations.
const MAX_ITERATIONS: usize = 200;

/// α within this fraction of C from a bound is snapped onto it after a
/// certified interior solve (if the certificate still holds), so that a
/// later warm start finds the bounded pairs at their bounds.
const SNAP: f64 = 1e-9;

/// When a fit is handed over: once coordinate descent has spent, past
/// [`crate::rank::RankParams::interior_after`] passes, about what the interior-point method would cost
/// (see [`interior::Compressed`] for its cost). Counted in work, not time, so the
/// switch — and so the fit — is the same on every machine.
pub(super) struct Switch {
    /// Passes before the switch is considered.
    after: usize,
    /// Sparse multiply-adds of the coordinate steps so far.
    work: f64,
    /// The pairs in the items' span, once computed (at `after` passes).
    compressed: Option<interior::Compressed>,
    /// The interior-point method has run.
    tried: bool,
}

impl Switch {
    /// A switch considered after `after` passes.
    pub(super) fn after(after: usize) -> Switch {
        Switch {
            after,
            work: 0.0,
            compressed: None,
            tried: false,
        }
    }

    /// Count one pass over `active`.
    pub(super) fn count_pass(&mut self, dcd: &Dcd<'_>, active: &[usize]) {
        let features = dcd.features;
        self.work += active
            .iter()
            .map(|&i| {
                let (p, o) = dcd.pairs[i];
                (features[p].entries.len() + features[o].entries.len()) as f64
            })
            .sum::<f64>();
    }

    /// Whether the interior-point method has had its attempt.
    pub(super) fn tried(&self) -> bool {
        self.tried
    }

    /// Whether the interior-point method should take over now.
    pub(super) fn due(&mut self, dcd: &Dcd<'_>, epochs: usize) -> bool {
        if self.tried || epochs < self.after {
            return false;
        }
        let d = self
            .compressed
            .get_or_insert_with(|| interior::compress(dcd.features, dcd.pairs));
        let (m, n, r) = d.shape();
        // Per iteration: the Laplacian (pairs), Cᵀ·L·C (n²r + nr²), the
        // factorisation (r³/3) and the products with D (pairs + nr).
        let per_iteration = (4 * m + n * n * r + n * r * r + r * r * r / 3 + 4 * n * r) as f64;
        let estimate = EXPECTED_ITERATIONS * per_iteration * DENSE_COST;
        self.work >= estimate
    }
}

impl Dcd<'_> {
    /// Solve (P) by the interior-point method, judging each iterate by the
    /// certificate at `tolerance`; certificate up to date at the end.
    /// `None` once `cancel` says stop, else whether the tolerance was
    /// reached. Where it does not certify — features whose norms span tens
    /// of orders of magnitude (PPL_param's θ after its ES ran away), or a
    /// small well-scaled problem it leaves at a gap above the tolerance —
    /// the best point found is kept for coordinate descent to go on from.
    pub(super) fn interior(
        &mut self,
        switch: &mut Switch,
        tolerance: f64,
        cancel: &dyn Fn() -> bool,
    ) -> Option<bool> {
        switch.tried = true;
        let start = (self.certificate, self.alpha.clone());
        let d = switch
            .compressed
            .take()
            .unwrap_or_else(|| interior::compress(self.features, self.pairs));
        let outcome = interior::solve(&d, self.c, MAX_ITERATIONS, |alpha| {
            if cancel() {
                return Judged::Stop;
            }
            self.alpha.copy_from_slice(alpha);
            self.certify();
            if self.certificate.within(tolerance) {
                Judged::Certified
            } else {
                Judged::Continue
            }
        });
        match outcome.judged {
            Judged::Stop => None,
            Judged::Certified => {
                self.snap(tolerance);
                Some(true)
            }
            Judged::Continue => {
                // Not certified: keep the best w found by (P)'s objective
                // — coordinate descent's, the interior point's, or w = 0
                // (α = 0), which a badly scaled problem can beat them both.
                let interior = (self.certificate, self.alpha.clone());
                let zero = vec![0.0; self.alpha.len()];
                let mut best = interior;
                for candidate in [start.1, zero] {
                    self.alpha = candidate;
                    self.certify();
                    if self.certificate.primal < best.0.primal || best.0.primal.is_nan() {
                        best = (self.certificate, self.alpha.clone());
                    }
                }
                self.alpha = best.1;
                self.certify();
                // The start may be certified already: the polish of the
                // certificate that made this method due can reach the
                // tolerance (found by `rank_reference`'s proptest).
                Some(self.certificate.within(tolerance))
            }
        }
    }

    /// Put α's within [`SNAP`]·C of a bound on it, if the certificate
    /// stays within `tolerance`; else leave α as it was.
    fn snap(&mut self, tolerance: f64) {
        let c = self.c;
        let before = self.alpha.clone();
        let mut moved = false;
        for a in &mut self.alpha {
            let snapped = if *a < SNAP * c {
                0.0
            } else if *a > c * (1.0 - SNAP) {
                c
            } else {
                *a
            };
            moved |= snapped != *a;
            *a = snapped;
        }
        if !moved {
            return;
        }
        self.certify();
        if !self.certificate.within(tolerance) {
            self.alpha = before;
            self.certify();
        }
    }
}
