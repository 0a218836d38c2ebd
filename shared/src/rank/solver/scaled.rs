//! Problems whose items' norms span many orders of magnitude (PPL_param's
//! θ after an unbounded ES): the margin each pair aims at, what counts as
//! well scaled, and what a badly scaled fit does once the interior-point
//! method has not certified it — go on while it moves, restart a warm start
//! cold once, end flagged on its best point otherwise (DESIGN §4, *Pairs
//! that span many orders of magnitude*).

use super::{Certificate, Dcd};
use crate::bvr::Mu;

/// Items whose norms span at most this ratio are well scaled: their Gram
/// matrix's condition (≤ its square, 1e16) is within f64's. Past it
/// (PPL_param's runaway archives) the polish works in units of each pair's
/// length, where that matrix has a unit diagonal.
pub(super) const WELL_SCALED_SPAN: f64 = 1e8;

/// The smallest margin per unit norm a pair is fitted to: pair p's
/// coordinate steps aim at margin max(1, ‖d_p‖·this) rather than 1. A pair
/// difference longer than 10¹² (PPL_param's θ after an unbounded ES, norms
/// up to 2·10⁶⁶) has a margin known only to ‖w‖·‖d_p‖·10⁻¹⁶ in f64, far
/// more than the 1 the dual asks of it; aiming it at ‖d_p‖·10⁻¹² keeps its
/// margin out of that rounding (for ‖w‖ up to ~100), and its hinge at
/// exactly 0. The certificate stays (P)'s own (dual Σα − ½‖w‖²), so what
/// the higher aim costs, Σα_p(aim_p − 1) ≈ 10⁻¹²·Σα_p‖d_p‖, is inside the
/// gap it checks; 10⁻¹² keeps it below the 10⁻⁹ tolerance on the fixtures
/// (10⁻¹⁰ did not: 3·10⁻⁸ on the maze PPL_param fixture).
/// Every BvR pair (norms ≤ ~10) aims at exactly 1, so those fits keep their
/// bits (DESIGN §4, *Pairs that span many orders of magnitude*).
const ROBUST_MARGIN_PER_NORM: f64 = 1e-12;

/// The margin pair difference of squared norm `q` is fitted to
/// ([`ROBUST_MARGIN_PER_NORM`]).
pub(super) fn aim(q: f64) -> f64 {
    (q.sqrt() * ROBUST_MARGIN_PER_NORM).max(1.0)
}

/// The dual must rise by this fraction between two stalls of a badly
/// scaled fit for the fit to go on ([`Rescue::at_stall`]).
const STALL_PROGRESS: f64 = 1e-6;

/// Most passes of coordinate descent a badly scaled fit gets after its
/// interior-point attempt (or its cold restart): the fits f64 can do take
/// ≤ 160 in all (the PPL_param fixtures 93 and 73, a re-made run's
/// call-89 archive 153); one it cannot crept on for 100 000 passes, 58 s
/// a fit at 341 pairs, with its dual still rising by 10⁻⁹ a stall.
const BADLY_SCALED_PASSES: usize = 1000;

/// What a badly scaled fit's first stall is compared with.
const NO_STALL: Certificate = Certificate {
    primal: f64::INFINITY,
    dual: f64::NEG_INFINITY,
};

/// The smallest and largest norm of the items that are not zero.
pub(super) fn norm_span(features: &[Mu]) -> (f64, f64) {
    features
        .iter()
        .map(|f| f.entries.iter().map(|&(_, v)| v * v).sum::<f64>().sqrt())
        .filter(|&n| n > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(l, h), n| (l.min(n), h.max(n)))
}

/// What a stall of a badly scaled fit past its interior-point attempt says.
pub(super) enum Stall {
    /// The polish of the stall certified the fit.
    Certified,
    /// It moved since the stall before: go on.
    Moving,
    /// It did not, and it was warm-started: it starts again from α = 0
    /// (the caller resets its stall and polish schedules).
    Restarted,
    /// It did not: end it ([`Rescue::give_up`]).
    Stuck,
}

/// A badly scaled fit's state past its interior-point attempt.
pub(super) struct Rescue {
    /// The certificate at the last stall.
    last_stall: Certificate,
    /// The best point kept so far: the interior-point attempt's (itself no
    /// worse than w = 0), or where a restarted attempt had got to.
    kept: Option<(Certificate, Vec<f64>)>,
    /// A warm-started fit may start again cold, once.
    cold_retry: bool,
    /// Passes when the interior-point attempt (or the restart) ended, for a
    /// badly scaled fit.
    since: Option<usize>,
}

impl Rescue {
    /// Before the interior-point attempt; `warm_started` if α ≠ 0.
    pub(super) fn new(warm_started: bool) -> Rescue {
        Rescue {
            last_stall: NO_STALL,
            kept: None,
            cold_retry: warm_started,
            since: None,
        }
    }

    /// The interior-point attempt did not certify: keep its point, and for
    /// a badly scaled fit start counting passes.
    pub(super) fn after_interior(&mut self, dcd: &Dcd<'_>, epochs: usize) {
        self.kept = Some((dcd.certificate, dcd.alpha.clone()));
        if !dcd.well_scaled {
            self.since = Some(epochs);
        }
    }

    /// [`BADLY_SCALED_PASSES`] have run since the attempt or the restart.
    pub(super) fn out_of_passes(&self, epochs: usize) -> bool {
        self.since
            .is_some_and(|at| epochs >= at + BADLY_SCALED_PASSES)
    }

    /// Judge a stall (after its polish) of a badly scaled fit past its
    /// interior-point attempt: a stall that neither halved the objective
    /// nor raised the dual since the stall before is one no pass will end —
    /// an item of norm 10¹⁵⁰ ranked between two of norm 1 needs a score
    /// known to 10⁻¹⁵⁰ of its size, which f64 has not. (A maze PPL_param
    /// run's call 89, norms 6.5 to 1.9·10¹³², drops its objective from
    /// 10¹²⁸ to 4.23 over a few thousand passes and certifies.)
    pub(super) fn at_stall(&mut self, dcd: &mut Dcd<'_>, tolerance: f64, epochs: usize) -> Stall {
        if dcd.certificate.within(tolerance) {
            return Stall::Certified;
        }
        let now = dcd.certificate;
        // Written so that NaN counts as no progress.
        let moving = now.primal < 0.5 * self.last_stall.primal
            || now.dual > self.last_stall.dual + STALL_PROGRESS * now.dual.abs();
        if moving {
            self.last_stall = now;
            return Stall::Moving;
        }
        if !self.cold_retry {
            return Stall::Stuck;
        }
        // A warm start can leave coordinate descent in a stall the cold
        // start does not have (the same run's call 9: warm, it stalled;
        // cold it certifies in 52 passes): once, start again from α = 0,
        // keeping what the attempt so far found.
        self.cold_retry = false;
        if self.kept.as_ref().is_none_or(|k| now.primal < k.0.primal) {
            self.kept = Some((now, dcd.alpha.clone()));
        }
        dcd.alpha.iter_mut().for_each(|a| *a = 0.0);
        dcd.certify();
        self.last_stall = NO_STALL;
        self.since = Some(epochs);
        Stall::Restarted
    }

    /// End a fit that will not certify on the better by (P)'s objective of
    /// where coordinate descent is and the point kept.
    pub(super) fn give_up(&mut self, dcd: &mut Dcd<'_>) {
        if let Some((cert, alpha)) = self.kept.take() {
            let no_worse = dcd.certificate.primal <= cert.primal;
            if !no_worse {
                dcd.alpha = alpha;
                dcd.certify();
            }
        }
    }
}
