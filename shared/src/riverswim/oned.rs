//! The 1-D RiverSwim of the paper's convergence study (§3.6, DESIGN §8).
//!
//! A chain of N states, numbered 1..N from the left; the robot starts in
//! state 1 and a policy picks *left* or *right* in each state (a move past
//! either end stays put). A policy's behaviour is fixed by ℓ(π), the
//! leftmost state where it goes left (N if it never does): it walks right
//! up to ℓ(π) and then oscillates between ℓ(π) − 1 and ℓ(π), so it visits
//! exactly states 1..ℓ(π). The paper's *boolean* BvR is the visited-state
//! indicator μ = (1, …, 1, 0, …, 0) with ℓ(π) ones; the expert prefers the
//! larger ℓ.
//!
//! With the archive's distinct levels ℓ₁ < … < ℓ_m, problem (P) has the
//! closed form ([`closed_form_w`])
//! w\[k\] = 1/(ℓ_{i+1} − ℓ_i) for ℓ_i < k ≤ ℓ_{i+1}, 0 for k ≤ ℓ₁ or k > ℓ_m,
//! provided C is large enough that no slack is paid ([`zero_slack_min_c`]).
//! Then Σ_k w\[k\] = m − 1 — one per gap between consecutive levels — where
//! the paper's Prop. 1 says Σ w = t (see [`closed_form_sum`]).

use crate::bvr::Mu;
use std::cmp::Ordering;

/// One move of the chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Move {
    /// Towards state 1.
    Left,
    /// Towards state N.
    Right,
}

/// ℓ(π): the leftmost state (1-based) where `policy` goes left, N = the
/// policy's length if it never does. `policy[k]` is the move in state k + 1.
pub fn level(policy: &[Move]) -> usize {
    policy
        .iter()
        .position(|&m| m == Move::Left)
        .map_or(policy.len(), |k| k + 1)
}

/// The states (1-based) visited in `horizon` steps from state 1, as a
/// boolean vector: `visited[k]` is state k + 1.
pub fn visited(policy: &[Move], horizon: usize) -> Vec<bool> {
    let n = policy.len();
    let mut seen = vec![false; n];
    if n == 0 {
        return seen;
    }
    let mut s = 0usize;
    seen[s] = true;
    for _ in 0..horizon {
        s = match policy[s] {
            Move::Left => s.saturating_sub(1),
            Move::Right => (s + 1).min(n - 1),
        };
        seen[s] = true;
    }
    seen
}

/// The boolean BvR μ = (1, …, 1, 0, …, 0) with `level` ones, as a sparse
/// [`Mu`] (index k − 1 is state k).
pub fn boolean_mu(level: usize) -> Mu {
    Mu {
        entries: (0..level as u32).map(|k| (k, 1.0)).collect(),
    }
}

/// The expert: the policy going farther right is preferred.
pub fn compare_levels(a: usize, b: usize) -> Ordering {
    a.cmp(&b)
}

/// The distinct levels of an archive, increasing.
pub fn distinct_levels(levels: &[usize]) -> Vec<usize> {
    let mut l = levels.to_vec();
    l.sort_unstable();
    l.dedup();
    l
}

/// Prop. 1's w (length `states`) for an archive with these levels
/// (duplicates allowed: they tie and give no constraint among themselves).
pub fn closed_form_w(levels: &[usize], states: usize) -> Vec<f64> {
    let l = distinct_levels(levels);
    let mut w = vec![0.0; states];
    for pair in l.windows(2) {
        let (lo, hi) = (pair[0], pair[1]);
        let v = 1.0 / (hi - lo) as f64;
        // States lo+1..=hi are indices lo..hi.
        for wk in &mut w[lo..hi] {
            *wk = v;
        }
    }
    w
}

/// Σ_k w\[k\] of the closed form: the number of distinct levels minus one.
/// The paper's Prop. 1 states Σ w = t for an archive of t policies; with t
/// distinct levels each of the t − 1 gaps carries a total weight of exactly
/// 1 (the margin of its adjacent pair), so the sum is t − 1.
pub fn closed_form_sum(levels: &[usize]) -> f64 {
    distinct_levels(levels).len().saturating_sub(1) as f64
}

/// (P)'s objective at the closed form: ½ Σ_i 1/(ℓ_{i+1} − ℓ_i) (no slack).
pub fn closed_form_objective(levels: &[usize]) -> f64 {
    distinct_levels(levels)
        .windows(2)
        .map(|p| 0.5 / (p[1] - p[0]) as f64)
        .sum()
}

/// The smallest effective C (C as it multiplies Σ ξ in (P)) at which the
/// closed form is (P)'s optimum.
///
/// Why: at the closed form only the adjacent pairs are active (margin
/// exactly 1, the others ≥ 2), so the dual variables of the
/// n_i·n_{i+1} adjacent pairs across gap i (n_i archived policies at level
/// ℓ_i) must add up to w\[k\] = 1/(ℓ_{i+1} − ℓ_i), each at most C. That is
/// possible iff C ≥ 1/((ℓ_{i+1} − ℓ_i)·n_i·n_{i+1}) for every gap. The
/// worst case is a gap of one state between two single policies: C = 1 —
/// the paper's SVM^rank default — always suffices; dlib's per-pair
/// normalisation (C/#pairs) generally does not.
pub fn zero_slack_min_c(levels: &[usize]) -> f64 {
    let l = distinct_levels(levels);
    let count = |v: usize| levels.iter().filter(|&&x| x == v).count() as f64;
    l.windows(2)
        .map(|p| 1.0 / ((p[1] - p[0]) as f64 * count(p[0]) * count(p[1])))
        .fold(0.0, f64::max)
}

/// The paper's closed form of Δ between two boolean BvRs of levels `l` and
/// `lu` (§3.6): (|ℓ − ℓ_u| − min(ℓ, ℓ_u)) / √(ℓ·ℓ_u).
pub fn closed_form_delta(l: usize, lu: usize) -> f64 {
    let (a, b) = (l as f64, lu as f64);
    ((a - b).abs() - a.min(b)) / (a * b).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn level_and_visits_agree() {
        use Move::{Left as L, Right as R};
        let p = [R, R, L, R, L];
        assert_eq!(level(&p), 3);
        assert_eq!(visited(&p, 10), vec![true, true, true, false, false]);
        assert_eq!(level(&[R, R, R]), 3);
        assert_eq!(visited(&[R, R, R], 10), vec![true; 3]);
        assert_eq!(level(&[L, R]), 1);
        assert_eq!(visited(&[L, R], 10), vec![true, false]);
    }

    #[test]
    fn closed_form_of_three_levels() {
        let w = closed_form_w(&[2, 5, 6, 2], 8);
        let third = 1.0 / 3.0;
        assert_eq!(w, vec![0.0, 0.0, third, third, third, 1.0, 0.0, 0.0]);
        assert_eq!(closed_form_sum(&[2, 5, 6, 2]), 2.0);
        // Gap 2→5 has 2·1 pairs over 3 states, gap 5→6 one pair over 1 state.
        assert_eq!(zero_slack_min_c(&[2, 5, 6, 2]), 1.0);
        assert_eq!(zero_slack_min_c(&[2, 5, 2]), 1.0 / 6.0);
    }
}
