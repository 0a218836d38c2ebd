//! The (1+λ)-ES of the self-training phase (DESIGN §5, paper §3.4): isotropic
//! Gaussian mutations θ + σ·N(0, I) of the parent, σ ×1.5 on success and
//! ×1.5^(−1/4) otherwise; optionally inside a box θ ∈ [−B, B]^d with
//! σ ≤ 2B (`theta_box`, DESIGN §5: off by default).

use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Parameters of the ES (DESIGN §5 defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EsParams {
    /// Offspring per iteration, λ.
    pub lambda: usize,
    /// Initial step size σ₀.
    pub sigma0: f64,
    /// σ is multiplied by this on success and by its −1/`failure_root`-th
    /// power otherwise.
    pub sigma_factor: f64,
    /// p of the one-fifth-like rule: p failures cancel one success.
    pub failure_root: f64,
    /// B of the box θ ∈ [−B, B]^d that offspring are clipped into, with σ
    /// capped at the box's width 2B; `None` (the default, DESIGN §5) is
    /// the unbounded ES. PPL_param needs it: its return estimate is linear
    /// in θ, so the unbounded ES improves it for ever and σ overflows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub theta_box: Option<f64>,
}

/// λ = 7 (DESIGN §5).
pub const DEFAULT_LAMBDA: usize = 7;
/// σ₀ = 0.3 (DESIGN §5).
pub const DEFAULT_SIGMA0: f64 = 0.3;

impl Default for EsParams {
    fn default() -> Self {
        EsParams {
            lambda: DEFAULT_LAMBDA,
            sigma0: DEFAULT_SIGMA0,
            sigma_factor: 1.5,
            failure_root: 4.0,
            theta_box: None,
        }
    }
}

/// The step-size state of one ES; the parent θ lives with the caller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Es {
    /// The parameters.
    pub params: EsParams,
    /// Current σ.
    pub sigma: f64,
}

impl Es {
    /// A new ES at σ₀.
    pub fn new(params: EsParams) -> Self {
        Es {
            params,
            sigma: params.sigma0,
        }
    }

    /// Draw λ offspring θ + σ·N(0, I) of `parent`, each coordinate clipped
    /// into the box if there is one (the same draws either way, so the
    /// unbounded ES is unchanged).
    pub fn offspring(&self, parent: &[f64], rng: &mut impl rand::Rng) -> Vec<Vec<f64>> {
        let bound = self.params.theta_box.unwrap_or(f64::INFINITY);
        (0..self.params.lambda)
            .map(|_| {
                parent
                    .iter()
                    .map(|&p| {
                        let z: f64 = StandardNormal.sample(rng);
                        // Without a box the bound is ∞ and clamp returns x.
                        (p + self.sigma * z).clamp(-bound, bound)
                    })
                    .collect()
            })
            .collect()
    }

    /// Update σ after an iteration: ×factor on success, ×factor^(−1/p)
    /// otherwise; in a box, σ stays at most its width 2B (a larger step
    /// only lands on the box's faces).
    pub fn update(&mut self, success: bool) {
        if success {
            self.sigma *= self.params.sigma_factor;
            if let Some(b) = self.params.theta_box {
                self.sigma = self.sigma.min(2.0 * b);
            }
        } else {
            self.sigma *= self
                .params
                .sigma_factor
                .powf(-1.0 / self.params.failure_root);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigma_rule_balances_one_success_with_four_failures() {
        let mut es = Es::new(EsParams::default());
        es.update(true);
        for _ in 0..4 {
            es.update(false);
        }
        assert!((es.sigma - 0.3).abs() < 1e-12);
    }

    #[test]
    fn a_box_clips_offspring_and_caps_sigma_and_leaves_draws_inside_it_alone() {
        let boxed = EsParams {
            theta_box: Some(1.0),
            ..EsParams::default()
        };
        let mut es = Es::new(boxed);
        es.sigma = 5.0;
        let free = Es {
            params: EsParams::default(),
            sigma: 5.0,
        };
        let draw = |es: &Es| {
            es.offspring(
                &[0.5; 20],
                &mut crate::rng::stream(9, crate::rng::Role::Es, 0),
            )
        };
        let (clipped, unclipped) = (draw(&es), draw(&free));
        let mut inside = 0;
        for (c, u) in clipped.iter().flatten().zip(unclipped.iter().flatten()) {
            assert!(c.abs() <= 1.0);
            if u.abs() <= 1.0 {
                assert_eq!(c, u);
                inside += 1;
            } else {
                assert_eq!(*c, u.signum());
            }
        }
        assert!(
            inside > 0 && inside < 140,
            "some draws inside, some clipped: {inside}"
        );
        for _ in 0..10 {
            es.update(true);
        }
        assert_eq!(es.sigma, 2.0);
    }

    #[test]
    fn offspring_count_and_len() {
        let es = Es::new(EsParams::default());
        let mut rng = crate::rng::stream(3, crate::rng::Role::Es, 0);
        let kids = es.offspring(&[0.0; 5], &mut rng);
        assert_eq!(kids.len(), 7);
        assert!(kids.iter().all(|k| k.len() == 5));
    }
}
