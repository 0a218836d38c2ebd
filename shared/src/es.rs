//! The (1+λ)-ES of the self-training phase (DESIGN §5, paper §3.4): isotropic
//! Gaussian mutations θ + σ·N(0, I) of the parent, σ ×1.5 on success and
//! ×1.5^(−1/4) otherwise.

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

    /// Draw λ offspring θ + σ·N(0, I) of `parent`.
    pub fn offspring(&self, parent: &[f64], rng: &mut impl rand::Rng) -> Vec<Vec<f64>> {
        (0..self.params.lambda)
            .map(|_| {
                parent
                    .iter()
                    .map(|&p| {
                        let z: f64 = StandardNormal.sample(rng);
                        p + self.sigma * z
                    })
                    .collect()
            })
            .collect()
    }

    /// Update σ after an iteration: ×factor on success, ×factor^(−1/p) otherwise.
    pub fn update(&mut self, success: bool) {
        if success {
            self.sigma *= self.params.sigma_factor;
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
    fn offspring_count_and_len() {
        let es = Es::new(EsParams::default());
        let mut rng = crate::rng::stream(3, crate::rng::Role::Es, 0);
        let kids = es.offspring(&[0.0; 5], &mut rng);
        assert_eq!(kids.len(), 7);
        assert!(kids.iter().all(|k| k.len() == 5));
    }
}
