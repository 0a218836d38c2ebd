//! The robot policy (DESIGN §2): a feed-forward net with 8 IR inputs plus a
//! bias, 10 tanh hidden units, and 2 tanh outputs with a bias of their own.
//!
//! That is 9·10 + 11·2 = **112 weights**. The paper states Θ = R¹²¹ without a
//! breakdown; 112 is what the architecture it describes has (documented in
//! docs/RESULTS.md). Its tanh is [`tanh::tanh`] (SLEEF's, within 4 ulp of
//! libm's), not libm's general-purpose one.

/// The net's inputs and outputs are the robot's I/O: 8 IR readings
/// (DESIGN §1) and the motor outputs o₁ (translation), o₂ (rotation), both
/// in [−1, 1] — as the hot-path batches carry them, where they are defined.
pub use crate::wire::hot::{MOTORS, SENSORS};

pub mod tanh;
/// Hidden tanh units.
pub const HIDDEN: usize = 10;
/// Number of weights θ of one policy.
pub const THETA_LEN: usize = (SENSORS + 1) * HIDDEN + (HIDDEN + 1) * MOTORS;

/// Draw a random policy: each weight uniform in [−1, 1] (DESIGN §2).
pub fn random_theta(rng: &mut impl rand::Rng) -> Vec<f64> {
    (0..THETA_LEN)
        .map(|_| rng.random_range(-1.0..=1.0))
        .collect()
}

/// Evaluate the net θ on `sensors`, writing the two motor outputs.
///
/// Layout of θ: for each hidden unit, its 8 input weights then its bias;
/// then for each output, its 10 hidden weights then its bias.
///
/// ```
/// use swarm_ppl_shared::policy::{forward, THETA_LEN};
/// let theta = vec![0.0; THETA_LEN];
/// let mut out = [1.0; 2];
/// forward(&theta, &[0.0; 8], &mut out);
/// assert_eq!(out, [0.0, 0.0]);
/// ```
#[inline]
pub fn forward(theta: &[f64], sensors: &[f64], out: &mut [f64]) {
    forward_with(theta, sensors, out, tanh::tanh);
}

/// [`forward`] with another activation in place of [`tanh::tanh`] (the
/// benchmark compares it with libm's `f64::tanh` this way).
#[inline(always)]
pub fn forward_with(
    theta: &[f64],
    sensors: &[f64],
    out: &mut [f64],
    activation: impl Fn(f64) -> f64,
) {
    debug_assert_eq!(theta.len(), THETA_LEN);
    debug_assert_eq!(sensors.len(), SENSORS);
    let mut hidden = [0.0f64; HIDDEN];
    let (input_w, output_w) = theta.split_at((SENSORS + 1) * HIDDEN);
    for (h, row) in hidden.iter_mut().zip(input_w.chunks_exact(SENSORS + 1)) {
        let mut acc = row[SENSORS];
        for (w, s) in row[..SENSORS].iter().zip(sensors) {
            acc += w * s;
        }
        *h = acc;
    }
    // A separate pass, so the branch-free activation can run on all ten
    // units side by side (SIMD) instead of one dot product at a time.
    for h in hidden.iter_mut() {
        *h = activation(*h);
    }
    for (o, row) in out.iter_mut().zip(output_w.chunks_exact(HIDDEN + 1)) {
        let mut acc = row[HIDDEN];
        for (w, h) in row[..HIDDEN].iter().zip(&hidden) {
            acc += w * h;
        }
        *o = activation(acc);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn theta_has_112_weights() {
        assert_eq!(THETA_LEN, 112);
    }

    #[test]
    fn output_bias_alone_sets_output() {
        let mut theta = vec![0.0; THETA_LEN];
        // Output 0's bias is the 11th weight of the first output row.
        theta[(SENSORS + 1) * HIDDEN + HIDDEN] = 1.0;
        let mut out = [0.0; 2];
        forward(&theta, &[0.3; 8], &mut out);
        assert!((out[0] - 1.0f64.tanh()).abs() < 1e-15);
        assert_eq!(out[1], 0.0);
    }

    #[test]
    fn random_theta_in_range() {
        let mut rng = crate::rng::stream(1, crate::rng::Role::Init, 0);
        let t = random_theta(&mut rng);
        assert!(t.iter().all(|w| (-1.0..=1.0).contains(w)));
    }
}
