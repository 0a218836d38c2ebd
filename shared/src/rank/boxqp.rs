//! A small dense box-constrained convex QP, the polishing step's
//! subproblem: minimise φ(x) = ½(x−x₀)ᵀQ(x−x₀) + g₀ᵀ(x−x₀) over
//! 0 ≤ x ≤ upper (one bound per unknown), Q symmetric positive *semi*-definite.
//!
//! A primal active-set method (Nocedal & Wright §16.5) adapted to a
//! singular Q: each round takes the Newton step on the open unknowns
//! (pivoted Cholesky: on an independent subset), fixes at their bound the
//! unknowns that step pushes out of the box, and when the step leaves a
//! gradient on the dependent unknowns (φ is unbounded on the face: a
//! zero-curvature descent direction exists) follows that direction to the
//! first bound. At a face's minimum, a fixed unknown whose gradient points
//! into the box is released. Near-parallel pair differences — two nearly
//! identical policies preferred to the same one — make exactly the
//! singular, ill-conditioned Q where coordinate descent zigzags for ever
//! and this takes a few rounds.

use super::dense::PivotedCholesky;

/// Where an unknown is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Status {
    Open,
    Lower,
    Upper,
}

impl Status {
    /// Where `v` is in [0, upper].
    fn of(v: f64, upper: f64) -> Status {
        if v <= 0.0 {
            Status::Lower
        } else if v >= upper {
            Status::Upper
        } else {
            Status::Open
        }
    }
}

/// Settings of [`solve`].
#[derive(Debug, Clone, Copy)]
pub(super) struct BoxQp {
    /// Most rounds (each factorises the open block).
    pub rounds: usize,
    /// Pivots below this fraction of the largest diagonal count as zero.
    pub rank_tolerance: f64,
    /// Gradients below this count as zero (φ's gradient is a margin − 1).
    pub gradient_tolerance: f64,
}

/// The last iterate, in the box, and whether it satisfies the optimality
/// conditions (to the tolerances) or the rounds ran out first.
pub(super) fn solve(
    settings: &BoxQp,
    q: &[f64],
    x0: &[f64],
    g0: &[f64],
    upper: &[f64],
) -> (Vec<f64>, bool) {
    let n = x0.len();
    debug_assert_eq!(q.len(), n * n);
    debug_assert_eq!(upper.len(), n);
    let tol = settings.gradient_tolerance;
    // Rounding of a step that lands on a bound.
    let slack = |i: usize| 1e-12 * upper[i];
    let mut x = x0.to_vec();
    let mut status: Vec<Status> = x
        .iter()
        .zip(upper)
        .map(|(&v, &u)| Status::of(v, u))
        .collect();
    let gradient = |x: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| {
                let row = &q[i * n..(i + 1) * n];
                g0[i]
                    + row
                        .iter()
                        .zip(x.iter().zip(x0))
                        .map(|(a, (v, v0))| a * (v - v0))
                        .sum::<f64>()
            })
            .collect()
    };
    for _ in 0..settings.rounds {
        let open: Vec<usize> = (0..n).filter(|&i| status[i] == Status::Open).collect();
        if !open.is_empty() {
            let g = gradient(&x);
            let m = open.len();
            let q_oo: Vec<f64> = open
                .iter()
                .flat_map(|&a| open.iter().map(move |&b| q[a * n + b]))
                .collect();
            let factor = PivotedCholesky::new(&q_oo, m, settings.rank_tolerance);
            let chosen: Vec<usize> = factor.chosen().iter().map(|&k| open[k]).collect();
            let minus_g: Vec<f64> = chosen.iter().map(|&i| -g[i]).collect();
            let step = factor.solve(&minus_g);
            // Newton step; unknowns it pushes out of the box stay at the bound.
            let mut crossed = false;
            for (&i, s) in chosen.iter().zip(&step) {
                let v = x[i] + s;
                if v < -slack(i) {
                    (x[i], status[i], crossed) = (0.0, Status::Lower, true);
                } else if v > upper[i] + slack(i) {
                    (x[i], status[i], crossed) = (upper[i], Status::Upper, true);
                }
            }
            if crossed {
                continue;
            }
            for (&i, s) in chosen.iter().zip(&step) {
                x[i] = (x[i] + s).clamp(0.0, upper[i]);
            }
            // A gradient left on the dependent unknowns: follow the
            // zero-curvature direction d (d_u = −g_u, d_c = A_cc⁻¹ A_cu g_u).
            let g = gradient(&x);
            let mut is_chosen = vec![false; n];
            chosen.iter().for_each(|&i| is_chosen[i] = true);
            let dependent: Vec<usize> = open.iter().copied().filter(|&i| !is_chosen[i]).collect();
            if dependent.iter().any(|&u| g[u].abs() > tol) {
                let v: Vec<f64> = chosen
                    .iter()
                    .map(|&k| dependent.iter().map(|&u| q[k * n + u] * g[u]).sum())
                    .collect();
                let y = factor.solve(&v);
                let mut d = vec![0.0; n];
                for &u in &dependent {
                    d[u] = -g[u];
                }
                for (&k, yk) in chosen.iter().zip(&y) {
                    d[k] = *yk;
                }
                follow(&mut x, &mut status, &d, &g, q, upper);
                continue;
            }
        }
        // A face's minimum: release the fixed unknown most eager to move.
        let g = gradient(&x);
        let eager = (0..n)
            .filter_map(|i| match status[i] {
                Status::Lower if g[i] < -tol => Some((i, -g[i])),
                Status::Upper if g[i] > tol => Some((i, g[i])),
                _ => None,
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match eager {
            Some((i, _)) => status[i] = Status::Open,
            None => return (x, true),
        }
    }
    (x, false)
}

/// Move x along the descent direction d (gradient g there) to the line's
/// minimum or the first bound, whichever is nearer; a bound reached fixes
/// its unknown.
fn follow(x: &mut [f64], status: &mut [Status], d: &[f64], g: &[f64], q: &[f64], upper: &[f64]) {
    let n = x.len();
    let slope: f64 = d.iter().zip(g).map(|(a, b)| a * b).sum();
    let curvature: f64 = (0..n)
        .filter(|&i| d[i] != 0.0)
        .map(|i| d[i] * (0..n).map(|j| q[i * n + j] * d[j]).sum::<f64>())
        .sum();
    let mut t = if curvature > 0.0 {
        -slope / curvature
    } else {
        f64::INFINITY
    };
    let mut blocking = None;
    for i in 0..n {
        let room = if d[i] < 0.0 {
            x[i] / -d[i]
        } else if d[i] > 0.0 {
            (upper[i] - x[i]) / d[i]
        } else {
            continue;
        };
        if room < t {
            t = room;
            blocking = Some(i);
        }
    }
    if !t.is_finite() {
        return;
    }
    for i in 0..n {
        x[i] = (x[i] + t * d[i]).clamp(0.0, upper[i]);
    }
    if let Some(i) = blocking {
        if d[i] < 0.0 {
            (x[i], status[i]) = (0.0, Status::Lower);
        } else {
            (x[i], status[i]) = (upper[i], Status::Upper);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SETTINGS: BoxQp = BoxQp {
        rounds: 50,
        rank_tolerance: 1e-11,
        gradient_tolerance: 1e-12,
    };

    /// φ at x for Q, x0, g0.
    fn phi(q: &[f64], x0: &[f64], g0: &[f64], x: &[f64]) -> f64 {
        let n = x.len();
        let dx: Vec<f64> = x.iter().zip(x0).map(|(a, b)| a - b).collect();
        let quad: f64 = (0..n)
            .map(|i| dx[i] * (0..n).map(|j| q[i * n + j] * dx[j]).sum::<f64>())
            .sum();
        0.5 * quad + dx.iter().zip(g0).map(|(a, b)| a * b).sum::<f64>()
    }

    #[test]
    fn near_parallel_rank_one_moves_mass_to_the_cheaper_unknown() {
        // Q = d dᵀ with d = (1, 1 + 1e-5): the dual of two nearly parallel
        // pairs. g0 = −1 each (margins 0): minimise ½(d·x)² − x₁ − x₂.
        let d = [1.0, 1.0 + 1e-5];
        let q = [d[0] * d[0], d[0] * d[1], d[1] * d[0], d[1] * d[1]];
        let x0 = [0.3, 0.3];
        // gradient at x0 of ½(d·x)² − Σx: d·(d·x0) − 1
        let dx0 = d[0] * x0[0] + d[1] * x0[1];
        let g0 = [d[0] * dx0 - 1.0, d[1] * dx0 - 1.0];
        let (x, settled) = solve(&SETTINGS, &q, &x0, &g0, &[10.0; 2]);
        assert!(settled);
        // Optimum: all mass on the unknown with the smaller d (x₁ = 1/d₁²).
        assert!(x[1].abs() < 1e-12, "{x:?}");
        assert!((x[0] - 1.0).abs() < 1e-9, "{x:?}");
    }

    #[test]
    fn matches_brute_force_on_small_boxes() {
        // Q = AᵀA for a 2 × 3 A (singular), a few linear terms.
        let a = [[1.0, 0.5, -0.3], [0.2, -1.0, 0.8]];
        let q: Vec<f64> = (0..9)
            .map(|k| (0..2).map(|r| a[r][k / 3] * a[r][k % 3]).sum())
            .collect();
        for g0 in [[-1.0, -1.0, -1.0], [0.5, -2.0, 0.1], [-0.3, 0.4, -3.0]] {
            let x0 = [0.5, 0.5, 0.5];
            let (x, settled) = solve(&SETTINGS, &q, &x0, &g0, &[1.0; 3]);
            assert!(settled);
            let got = phi(&q, &x0, &g0, &x);
            // Brute force over a fine grid of the unit cube.
            let steps = 60;
            let mut best = f64::INFINITY;
            for i in 0..=steps {
                for j in 0..=steps {
                    for k in 0..=steps {
                        let y = [i, j, k].map(|v| v as f64 / steps as f64);
                        best = best.min(phi(&q, &x0, &g0, &y));
                    }
                }
            }
            assert!(got <= best + 1e-12, "{g0:?}: {got} vs grid {best}");
        }
    }
}
