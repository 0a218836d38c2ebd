//! Dense linear algebra for the solver's polishing step: a Cholesky
//! factorisation with symmetric pivoting that stops at the numerical rank,
//! so it also handles the singular matrices redundant pairs give.

/// A = P L Lᵀ Pᵀ on the leading `rank` pivots of a symmetric positive
/// semi-definite matrix: pivots are taken in order of largest remaining
/// diagonal until it falls below a tolerance times the largest diagonal.
/// The chosen unknowns' columns span A's range (to that tolerance); the
/// others are combinations of them.
#[derive(Debug, Clone)]
pub(super) struct PivotedCholesky {
    n: usize,
    /// Unknowns in pivot order; the first `rank` are the chosen ones.
    perm: Vec<usize>,
    rank: usize,
    /// l[i * n + k]: L's entry at (pivot position i, column k).
    l: Vec<f64>,
}

impl PivotedCholesky {
    /// Factor the `n × n` row-major matrix `a`.
    pub(super) fn new(a: &[f64], n: usize, rank_tolerance: f64) -> Self {
        debug_assert_eq!(a.len(), n * n);
        let mut perm: Vec<usize> = (0..n).collect();
        // Remaining diagonal of the Schur complement, by original index.
        let mut diag: Vec<f64> = (0..n).map(|i| a[i * n + i]).collect();
        let largest = diag.iter().cloned().fold(0.0, f64::max);
        let mut l = vec![0.0; n * n];
        let mut rank = 0;
        for k in 0..n {
            let mut j = k;
            for t in k + 1..n {
                if diag[perm[t]] > diag[perm[j]] {
                    j = t;
                }
            }
            let d = diag[perm[j]];
            if d.is_nan() || d <= rank_tolerance * largest {
                break;
            }
            perm.swap(k, j);
            for t in 0..k {
                l.swap(k * n + t, j * n + t);
            }
            let pivot = d.sqrt();
            l[k * n + k] = pivot;
            let pk = perm[k];
            let (done, rest) = l.split_at_mut((k + 1) * n);
            let row_k = &done[k * n..k * n + k];
            for (i, row_i) in (k + 1..n).zip(rest.chunks_exact_mut(n)) {
                let pi = perm[i];
                let v = (a[pi * n + pk] - dot(&row_i[..k], row_k)) / pivot;
                row_i[k] = v;
                diag[pi] -= v * v;
            }
            rank = k + 1;
        }
        PivotedCholesky { n, perm, rank, l }
    }

    /// The chosen unknowns, in pivot order.
    pub(super) fn chosen(&self) -> &[usize] {
        &self.perm[..self.rank]
    }

    /// Solve A_cc y = b_c on the chosen unknowns c; `b_c[k]` belongs to
    /// `chosen()[k]`, and so does the answer's entry k.
    pub(super) fn solve(&self, b_c: &[f64]) -> Vec<f64> {
        let (n, r) = (self.n, self.rank);
        debug_assert_eq!(b_c.len(), r);
        let l = &self.l;
        let mut y = b_c.to_vec();
        for i in 0..r {
            y[i] = (y[i] - dot(&l[i * n..i * n + i], &y[..i])) / l[i * n + i];
        }
        for i in (0..r).rev() {
            for t in i + 1..r {
                y[i] -= l[t * n + i] * y[t];
            }
            y[i] /= l[i * n + i];
        }
        y
    }
}

/// ⟨x, y⟩ of two equally long slices.
fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve_full(a: &[f64], n: usize, b: &[f64]) -> (usize, Vec<f64>) {
        let f = PivotedCholesky::new(a, n, 1e-12);
        let b_c: Vec<f64> = f.chosen().iter().map(|&i| b[i]).collect();
        let mut x = vec![0.0; n];
        for (&i, v) in f.chosen().iter().zip(f.solve(&b_c)) {
            x[i] = v;
        }
        (f.chosen().len(), x)
    }

    #[test]
    fn solves_a_full_rank_system() {
        // A = [[4, 2], [2, 3]], b = A·[1, −1] = [2, −1]
        let (rank, x) = solve_full(&[4.0, 2.0, 2.0, 3.0], 2, &[2.0, -1.0]);
        assert_eq!(rank, 2);
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] + 1.0).abs() < 1e-12);
    }

    #[test]
    fn drops_dependent_unknowns_of_a_singular_system() {
        // Rows d0 = (1, 0), d1 = (0, 1), d2 = d0 + d1; A = D Dᵀ has rank 2.
        let a = [1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 2.0];
        let x_true = [0.5, 0.25, 0.0];
        let b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x_true[j]).sum())
            .collect();
        let (rank, x) = solve_full(&a, 3, &b);
        assert_eq!(rank, 2);
        // Any solution reproduces b.
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-12, "row {i}");
        }
    }
}
