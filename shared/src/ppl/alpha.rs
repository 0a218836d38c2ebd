//! The weight α_t of the exploration term (paper §3.4, DESIGN §5).

use super::archive::Verdict;
use super::params::{AlphaRule, PplParams};
use serde::{Deserialize, Serialize};

/// α_t: ×c after a success, ×c^(−1/p) otherwise, so p failures cancel one
/// success.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlphaSchedule {
    /// Current α.
    pub alpha: f64,
    /// The factor c > 1.
    pub factor: f64,
    /// p.
    pub p: f64,
    /// What counts as a success.
    pub rule: AlphaRule,
}

impl AlphaSchedule {
    /// α₀ and the rule from the learning parameters; without `exploration`
    /// α₀ = 0, so α ≡ 0 and F = J_t (the one home of "no exploration", for
    /// the robot tasks and the 2-D RiverSwim alike: DESIGN §6).
    pub fn new(params: &PplParams, exploration: bool) -> Self {
        AlphaSchedule {
            alpha: if exploration { params.alpha0 } else { 0.0 },
            factor: params.alpha_factor,
            p: params.alpha_p,
            rule: params.alpha_rule,
        }
    }

    /// Update after a new policy was shown, from the expert's `verdict` on
    /// it: a success when it beats every archived policy, or the one shown
    /// just before it, as [`AlphaRule`] says.
    pub fn update(&mut self, verdict: &Verdict) {
        let success = match self.rule {
            AlphaRule::BeatsAll => verdict.beats_all(),
            AlphaRule::BeatsPrevious => verdict.beats_previous(),
        };
        if success {
            self.alpha *= self.factor;
        } else {
            self.alpha *= self.factor.powf(-1.0 / self.p);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cmp::Ordering::{Greater, Less};

    /// A verdict that beats all (`all`) or not, and the previous or not.
    fn verdict(all: bool, previous: bool) -> Verdict {
        let last = if previous { Greater } else { Less };
        let first = if all { Greater } else { Less };
        assert!(!all || previous);
        Verdict::all(vec![first, last])
    }

    #[test]
    fn p_failures_cancel_a_success() {
        let mut a = AlphaSchedule::new(&PplParams::default(), true);
        a.update(&verdict(true, true));
        assert!((a.alpha - 1.5).abs() < 1e-12);
        for _ in 0..4 {
            a.update(&verdict(false, true));
        }
        assert!((a.alpha - 1.0).abs() < 1e-12);
    }

    #[test]
    fn without_exploration_alpha_stays_zero() {
        let mut a = AlphaSchedule::new(&PplParams::default(), false);
        for success in [true, false, true, true] {
            a.update(&verdict(success, success));
            assert_eq!(a.alpha, 0.0);
        }
    }

    #[test]
    fn beats_previous_rule() {
        let params = PplParams {
            alpha_rule: AlphaRule::BeatsPrevious,
            ..PplParams::default()
        };
        let mut a = AlphaSchedule::new(&params, true);
        a.update(&verdict(false, true));
        assert!((a.alpha - 1.5).abs() < 1e-12);
    }
}
