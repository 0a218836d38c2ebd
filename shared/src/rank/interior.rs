//! A primal–dual interior-point method for problem (P), for the fits that
//! coordinate descent cannot finish (a noisy teacher's archive, PPL_param's
//! θ features; see `solver/interior.rs` for when it is called).
//!
//! (P) is solved in the coordinates [`compress`] gives: every item's
//! feature vector written in an orthonormal basis of the items' span, so a
//! pair difference d_p is a dense row of D ∈ R^{m×r}, r ≤ min(items, dims),
//! and ⟨d_p, d_q⟩ (hence the dual, and w's scores) is unchanged. With v the
//! weights in that basis, slacks s and multipliers α (of Dv + ξ − s = 1)
//! and y (of ξ ≥ 0):
//!
//! ```text
//! min ½‖v‖² + C·Σξ   s.t.  Dv + ξ − s = 1,  s ≥ 0,  ξ ≥ 0
//! KKT: v = Dᵀα,  α + y = C,  α∘s = 0,  y∘ξ = 0,  α, y, s, ξ ≥ 0
//! ```
//!
//! Each Newton step eliminates everything but Δv, leaving one r×r system
//! (I + DᵀΘD) Δv = …, Θ_p = α_p y_p / (α_p ξ_p + s_p y_p), which is
//! symmetric positive definite (the identity is ½‖v‖²'s Hessian) however
//! degenerate the pairs are: contradictory pairs, near-parallel differences
//! and more free pairs than dimensions — what stalls coordinate descent —
//! do not make it singular. Mehrotra's predictor–corrector factorises it
//! once per iteration: O(m·r²), a few dozen iterations to 1e-10 whatever
//! the conditioning (Nocedal & Wright §16.6; Ferris & Munson 2002 use the
//! same reduction for linear SVMs).
//!
//! The iterates are strictly inside the box, so the caller judges each by
//! its exact duality-gap certificate in the original features.

use crate::bvr::Mu;
use nalgebra::{DMatrix, DVector};
use std::collections::HashMap;

/// R's diagonal entries below this fraction of its largest one count as
/// zero: the items' span has lost that direction to rounding.
const RANK_TOLERANCE: f64 = 1e-12;

/// Fraction of the way to the boundary each step goes (keeps the iterates
/// strictly interior; Mehrotra's usual 0.99–0.995).
const STEP_FRACTION: f64 = 0.995;

/// The pairs of (P) in the items' span: every distinct item's coordinates
/// c_k in an orthonormal basis of that span (a column-pivoted QR of the
/// distinct items' features, truncated at their numerical rank r), and
/// each pair as two indices into them, so d_p = c\[preferred\] − c\[other\]
/// and ⟨d_p, d_q⟩ is the original features' inner product, to rounding.
/// D = A·C (A the pairs' ±1 incidence matrix) is never formed: a product
/// with it costs O(pairs + items·r), and DᵀΘD = Cᵀ(AᵀΘA)C, with AᵀΘA a
/// weighted graph Laplacian on the items built in O(pairs).
pub(super) struct Compressed {
    /// c_k, one row per distinct item (n × r).
    coordinates: DMatrix<f64>,
    /// (preferred, other) as rows of `coordinates`.
    pairs: Vec<(usize, usize)>,
}

impl Compressed {
    /// Pairs and the rank r of the items' span.
    pub(super) fn shape(&self) -> (usize, usize, usize) {
        let (n, r) = self.coordinates.shape();
        (self.pairs.len(), n, r)
    }

    /// D·v: ⟨d_p, v⟩ per pair.
    fn d_mul(&self, v: &DVector<f64>) -> DVector<f64> {
        let cv = &self.coordinates * v;
        DVector::from_iterator(
            self.pairs.len(),
            self.pairs.iter().map(|&(p, o)| cv[p] - cv[o]),
        )
    }

    /// Dᵀ·x = Cᵀ(Aᵀx).
    fn dt_mul(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut at_x = DVector::zeros(self.coordinates.nrows());
        for (&(p, o), &v) in self.pairs.iter().zip(x.iter()) {
            at_x[p] += v;
            at_x[o] -= v;
        }
        self.coordinates.tr_mul(&at_x)
    }

    /// I + DᵀΘD.
    fn normal(&self, theta: &DVector<f64>) -> DMatrix<f64> {
        let n = self.coordinates.nrows();
        let mut laplacian = DMatrix::<f64>::zeros(n, n);
        for (&(p, o), &t) in self.pairs.iter().zip(theta.iter()) {
            laplacian[(p, p)] += t;
            laplacian[(o, o)] += t;
            laplacian[(p, o)] -= t;
            laplacian[(o, p)] -= t;
        }
        let mut normal = self.coordinates.tr_mul(&(laplacian * &self.coordinates));
        for i in 0..normal.nrows() {
            normal[(i, i)] += 1.0;
        }
        normal
    }

    /// max_p ‖d_p‖.
    fn largest_difference(&self) -> f64 {
        self.pairs
            .iter()
            .map(|&(p, o)| (self.coordinates.row(p) - self.coordinates.row(o)).norm())
            .fold(0.0, f64::max)
    }

    /// The same pairs with every coordinate divided by `kappa`.
    fn scaled(&self, kappa: f64) -> Compressed {
        Compressed {
            coordinates: &self.coordinates / kappa,
            pairs: self.pairs.clone(),
        }
    }
}

/// [`Compressed`] of `features` and `pairs`.
pub(super) fn compress(features: &[Mu], pairs: &[(usize, usize)]) -> Compressed {
    // Distinct items, by their exact bits: a file with one ranking per
    // pair repeats every item many times.
    let mut distinct: HashMap<Vec<(u32, u64)>, usize> = HashMap::new();
    let mut of_item = Vec::with_capacity(features.len());
    for f in features {
        let key: Vec<(u32, u64)> = f.entries.iter().map(|&(j, v)| (j, v.to_bits())).collect();
        let next = distinct.len();
        of_item.push(*distinct.entry(key).or_insert(next));
    }
    let mut representative = vec![0; distinct.len()];
    for (k, &d) in of_item.iter().enumerate().rev() {
        representative[d] = k;
    }
    // Only the coordinates some item uses, densely renumbered.
    let mut used: Vec<u32> = features
        .iter()
        .flat_map(|f| f.entries.iter().map(|&(j, _)| j))
        .collect();
    used.sort_unstable();
    used.dedup();
    let row_of: HashMap<u32, usize> = used.iter().enumerate().map(|(i, &j)| (j, i)).collect();
    let n = representative.len();
    let mut ft = DMatrix::<f64>::zeros(used.len().max(1), n.max(1));
    for (col, &k) in representative.iter().enumerate() {
        for &(j, v) in &features[k].entries {
            ft[(row_of[&j], col)] += v;
        }
    }
    let qr = ft.clone().col_piv_qr();
    let r = qr.r();
    let diagonal: Vec<f64> = (0..r.nrows().min(r.ncols()))
        .map(|i| r[(i, i)].abs())
        .collect();
    let largest = diagonal.iter().cloned().fold(0.0, f64::max);
    let rank = diagonal
        .iter()
        .take_while(|&&x| x > RANK_TOLERANCE * largest)
        .count();
    let q = qr.q();
    let coordinates = ft.tr_mul(&q.columns(0, rank));
    Compressed {
        coordinates,
        pairs: pairs
            .iter()
            .map(|&(p, o)| (of_item[p], of_item[o]))
            .collect(),
    }
}

/// What the caller says of an iterate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Judged {
    /// Its certificate is within the tolerance: stop with it.
    Certified,
    /// Go on.
    Continue,
    /// Stop at once (cancelled).
    Stop,
}

/// How [`solve`] ended: the last iterate's α clipped into \[0, C\] (dual
/// feasible), the iterations run and the caller's last judgement.
#[derive(Debug, Clone)]
pub(super) struct Outcome {
    pub alpha: Vec<f64>,
    pub iterations: usize,
    pub judged: Judged,
}

/// The current point: primal (v, ξ, s) and dual α; y = C − α is not
/// stored, so α + y = C holds exactly at every iterate (with C·κ² ~ 1e40
/// a separate y would lose α to rounding).
struct Point {
    v: DVector<f64>,
    xi: DVector<f64>,
    s: DVector<f64>,
    alpha: DVector<f64>,
}

/// A Newton direction, in the same order (Δy = −Δα).
struct Direction {
    v: DVector<f64>,
    xi: DVector<f64>,
    s: DVector<f64>,
    alpha: DVector<f64>,
}

/// Run Mehrotra's predictor–corrector on (P) with pair rows `d` and box
/// bound `c` for at most `max_iterations`, handing every iterate's α
/// (in \[0, C\]) to `judge`.
pub(super) fn solve(
    d: &Compressed,
    c: f64,
    max_iterations: usize,
    mut judge: impl FnMut(&[f64]) -> Judged,
) -> Outcome {
    let (m, _, r) = d.shape();
    // Solved on d/κ with C·κ² (the same problem, (P)'s objective × κ²,
    // α × κ²): PPL_param's θ features reach 1e20 once its ES has run away,
    // and then α* ~ 1e-40 while a start is at O(1).
    let kappa = d.largest_difference();
    let mut outcome = Outcome {
        alpha: vec![0.0; m],
        iterations: 0,
        judged: Judged::Continue,
    };
    if m == 0 || kappa == 0.0 || !kappa.is_finite() {
        // No pair differs: the dual is −Σα, minimised at α = C.
        if kappa == 0.0 {
            outcome.alpha = vec![c; m];
        }
        outcome.judged = judge(&outcome.alpha);
        return outcome;
    }
    let d = &d.scaled(kappa);
    let scale = kappa * kappa;
    let (c_original, c) = (c, c * scale);
    let unscaled = |a: &DVector<f64>| -> Vec<f64> {
        a.iter()
            .map(|v| (v / scale).clamp(0.0, c_original))
            .collect()
    };
    // Start inside the box with complementarity balanced: α·s = y·ξ.
    let alpha0 = (0.5 * c).min(1.0);
    let mut x = Point {
        v: DVector::zeros(r),
        xi: DVector::from_element(m, alpha0 / (c - alpha0)),
        s: DVector::from_element(m, 1.0),
        alpha: DVector::from_element(m, alpha0),
    };
    for iteration in 1..=max_iterations {
        if !step(d, c, &mut x) {
            break;
        }
        outcome.alpha = unscaled(&x.alpha);
        outcome.iterations = iteration;
        outcome.judged = judge(&outcome.alpha);
        if outcome.judged != Judged::Continue {
            break;
        }
    }
    outcome
}

/// One predictor–corrector step from `x` (box bound `c`). False, with `x`
/// unusable, when the normal matrix is not positive definite or the step
/// leaves f64's range (a badly scaled problem).
fn step(d: &Compressed, c: f64, x: &mut Point) -> bool {
    let m = x.alpha.len();
    let y = DVector::from_iterator(m, x.alpha.iter().map(|a| c - a));
    // Residuals of the KKT conditions (all = 0 at the optimum).
    let r1 = &x.v - d.dt_mul(&x.alpha);
    let r3 = d.d_mul(&x.v) + &x.xi - &x.s - DVector::from_element(m, 1.0);
    let mu = (x.alpha.dot(&x.s) + y.dot(&x.xi)) / (2 * m) as f64;
    let theta = DVector::from_iterator(
        m,
        (0..m).map(|i| x.alpha[i] * y[i] / (x.alpha[i] * x.xi[i] + x.s[i] * y[i])),
    );
    let Some(cholesky) = d.normal(&theta).cholesky() else {
        return false;
    };
    // The direction for complementarity residuals r4 (of α∘s) and r5 (of
    // y∘ξ): everything but Δv eliminated, see the module docs.
    let direction = |r4: &DVector<f64>, r5: &DVector<f64>| -> Direction {
        let h = DVector::from_iterator(
            m,
            (0..m).map(|i| -r3[i] + r5[i] / y[i] - r4[i] / x.alpha[i]),
        );
        let dv = cholesky.solve(&(d.dt_mul(&theta.component_mul(&h)) - &r1));
        let ddv = d.d_mul(&dv);
        let alpha = theta.component_mul(&(h - ddv));
        let s =
            DVector::from_iterator(m, (0..m).map(|i| (-r4[i] - x.s[i] * alpha[i]) / x.alpha[i]));
        let xi = DVector::from_iterator(m, (0..m).map(|i| (-r5[i] + x.xi[i] * alpha[i]) / y[i]));
        Direction {
            v: dv,
            xi,
            s,
            alpha,
        }
    };
    // Predictor: the affine-scaling direction (target μ = 0).
    let affine = direction(&x.alpha.component_mul(&x.s), &y.component_mul(&x.xi));
    let t_aff = longest_step(x, &y, &affine).min(1.0);
    let moved = |v: &DVector<f64>, dv: &DVector<f64>| v + dv * t_aff;
    let mu_aff = (moved(&x.alpha, &affine.alpha).dot(&moved(&x.s, &affine.s))
        + moved(&y, &(-&affine.alpha)).dot(&moved(&x.xi, &affine.xi)))
        / (2 * m) as f64;
    let sigma = (mu_aff / mu).powi(3).clamp(0.0, 1.0);
    // Corrector: centred, with the predictor's second-order term.
    let target = DVector::from_element(m, sigma * mu);
    let r4 = x.alpha.component_mul(&x.s) + affine.alpha.component_mul(&affine.s) - &target;
    let r5 = y.component_mul(&x.xi) - affine.alpha.component_mul(&affine.xi) - &target;
    let step = direction(&r4, &r5);
    let t = (STEP_FRACTION * longest_step(x, &y, &step)).min(1.0);
    x.v += &step.v * t;
    x.xi += &step.xi * t;
    x.s += &step.s * t;
    x.alpha += &step.alpha * t;
    t.is_finite() && x.alpha.iter().chain(x.v.iter()).all(|a| a.is_finite())
}

/// The largest t ≤ ∞ keeping α, y = C − α, s and ξ + t·Δ non-negative.
fn longest_step(x: &Point, y: &DVector<f64>, step: &Direction) -> f64 {
    let mut t = f64::INFINITY;
    let dy = -&step.alpha;
    for (value, change) in [
        (&x.alpha, &step.alpha),
        (y, &dy),
        (&x.s, &step.s),
        (&x.xi, &step.xi),
    ] {
        for (v, dv) in value.iter().zip(change.iter()) {
            if *dv < 0.0 {
                t = t.min(-v / dv);
            }
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compressed_differences_keep_every_inner_product() {
        let features = vec![
            Mu::from_dense(&[1.0, 0.0, 2.0, 0.0]),
            Mu::from_dense(&[0.0, 1.0, 0.0, 0.0]),
            Mu::from_dense(&[1.0, 1.0, 2.0, 0.0]),
            Mu::from_dense(&[1.0, 0.0, 2.0, 0.0]),
        ];
        let pairs = vec![(0, 1), (2, 1), (2, 3), (3, 0)];
        let compressed = compress(&features, &pairs);
        assert_eq!(
            compressed.shape(),
            (4, 3, 2),
            "three distinct items spanning two dimensions"
        );
        let d = DMatrix::from_fn(4, 2, |row, t| {
            let (p, o) = compressed.pairs[row];
            compressed.coordinates[(p, t)] - compressed.coordinates[(o, t)]
        });
        let dense: Vec<Vec<f64>> = features.iter().map(|f| f.to_dense(4)).collect();
        for (a, &(p, o)) in pairs.iter().enumerate() {
            for (b, &(q, u)) in pairs.iter().enumerate() {
                let exact: f64 = (0..4)
                    .map(|j| (dense[p][j] - dense[o][j]) * (dense[q][j] - dense[u][j]))
                    .sum();
                let got = d.row(a).dot(&d.row(b));
                assert!(
                    (exact - got).abs() < 1e-12,
                    "pairs {a}, {b}: {exact} vs {got}"
                );
            }
        }
    }
}
