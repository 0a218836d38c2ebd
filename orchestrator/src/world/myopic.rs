//! The myopic view of an episode (DESIGN §6, `expert.noise.model =
//! "myopic"`): a sum over steps discounted towards the end, kept by the
//! outcome trackers only when the expert asks for it.

/// Σ_t γ^(T−t)·x_t and Σ_t γ^(T−t) over the steps t = 1..=T seen so far,
/// kept by the recurrence S ← γ·S + x (no γ^(−t), which would overflow
/// over H = 2000 steps).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discounted {
    gamma: f64,
    sum: f64,
    weight: f64,
}

impl Discounted {
    /// An empty sum with discount `gamma`.
    pub fn new(gamma: f64) -> Self {
        Discounted {
            gamma,
            sum: 0.0,
            weight: 0.0,
        }
    }

    /// Start again (a new episode).
    pub fn reset(&mut self) {
        self.sum = 0.0;
        self.weight = 0.0;
    }

    /// The next step, with value `x`.
    pub fn step(&mut self, x: f64) {
        self.sum = self.gamma * self.sum + x;
        self.weight = self.gamma * self.weight + 1.0;
    }

    /// Add `x` to the current step's value (after [`Discounted::step`]).
    pub fn add(&mut self, x: f64) {
        self.sum += x;
    }

    /// Σ γ^(T−t)·x_t.
    pub fn sum(&self) -> f64 {
        self.sum
    }

    /// The weighted mean Σ γ^(T−t)·x_t / Σ γ^(T−t) (0 before any step).
    pub fn mean(&self) -> f64 {
        if self.weight > 0.0 {
            self.sum / self.weight
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests;
