//! Dense linear algebra for the solver's polishing step: a Cholesky
//! factorisation with symmetric pivoting that stops at the numerical rank,
//! so it also handles the singular matrices redundant pairs give.

/// Solve A x = b for a symmetric positive semi-definite `n × n` matrix
/// `a` (row-major) on a maximal well-conditioned subset of the unknowns:
/// the pivoted Cholesky factorisation picks unknowns in order of largest
/// remaining diagonal and stops when it falls below `rank_tolerance` times
/// the largest diagonal. Returns the chosen unknowns and their values; the
/// other unknowns are 0 (they are linear combinations of the chosen ones).
pub(super) fn pivoted_cholesky_solve(
    a: &[f64],
    n: usize,
    b: &[f64],
    rank_tolerance: f64,
) -> (Vec<usize>, Vec<f64>) {
    debug_assert_eq!(a.len(), n * n);
    debug_assert_eq!(b.len(), n);
    let mut perm: Vec<usize> = (0..n).collect();
    // Remaining diagonal of the Schur complement, by original index.
    let mut diag: Vec<f64> = (0..n).map(|i| a[i * n + i]).collect();
    let largest = diag.iter().cloned().fold(0.0, f64::max);
    // l[i * n + k]: L's entry at (position i, column k).
    let mut l = vec![0.0; n * n];
    let mut rank = 0;
    for k in 0..n {
        let (j, &d) = perm[k..]
            .iter()
            .map(|&p| &diag[p])
            .enumerate()
            .max_by(|x, y| x.1.total_cmp(y.1))
            .expect("k < n");
        let j = k + j;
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
            let s = a[pi * n + pk] - dot(&row_i[..k], row_k);
            let v = s / pivot;
            row_i[k] = v;
            diag[pi] -= v * v;
        }
        rank = k + 1;
    }
    // Forward then back substitution on the leading rank × rank block.
    let mut y: Vec<f64> = perm[..rank].iter().map(|&p| b[p]).collect();
    for i in 0..rank {
        y[i] = (y[i] - dot(&l[i * n..i * n + i], &y[..i])) / l[i * n + i];
    }
    for i in (0..rank).rev() {
        for t in i + 1..rank {
            y[i] -= l[t * n + i] * y[t];
        }
        y[i] /= l[i * n + i];
    }
    perm.truncate(rank);
    (perm, y)
}

/// ⟨x, y⟩ of two equally long slices.
fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_full_rank_system() {
        // A = [[4, 2], [2, 3]], b = A·[1, −1] = [2, −1]
        let (chosen, x) = pivoted_cholesky_solve(&[4.0, 2.0, 2.0, 3.0], 2, &[2.0, -1.0], 1e-12);
        let mut sol = [0.0; 2];
        for (&i, v) in chosen.iter().zip(&x) {
            sol[i] = *v;
        }
        assert!((sol[0] - 1.0).abs() < 1e-12 && (sol[1] + 1.0).abs() < 1e-12);
    }

    #[test]
    fn drops_dependent_unknowns_of_a_singular_system() {
        // Rows d0 = (1, 0), d1 = (0, 1), d2 = d0 + d1; A = D Dᵀ has rank 2.
        let a = [1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 2.0];
        let x_true = [0.5, 0.25, 0.0];
        let b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x_true[j]).sum())
            .collect();
        let (chosen, x) = pivoted_cholesky_solve(&a, 3, &b, 1e-12);
        assert_eq!(chosen.len(), 2);
        let mut sol = [0.0; 3];
        for (&i, v) in chosen.iter().zip(&x) {
            sol[i] = *v;
        }
        // Any solution reproduces b.
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a[i * 3 + j] * sol[j]).sum();
            assert!((r - b[i]).abs() < 1e-12, "row {i}");
        }
    }
}
