use super::*;

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// AEUS from the closed form against the two rankers built explicitly.
#[test]
fn aeus_is_the_margin_weighted_mean_of_the_two_one_step_refits() {
    let w = [0.3, -0.2, 0.5, 0.1];
    let mu = [0.5, 0.25, 0.0, 0.25];
    let star = [0.1, 0.0, 0.6, 0.3];
    let c = 0.7;
    let b = Best {
        j: dot(&w, &star),
        sq_norm: dot(&star, &star),
        w_sq: dot(&w, &w),
        c_eff: c,
    };
    let got = aeus(&b, dot(&w, &mu), dot(&mu, &star), dot(&mu, &mu));
    let d: Vec<f64> = mu.iter().zip(&star).map(|(a, s)| a - s).collect();
    let (wd, dd) = (dot(&w, &d), dot(&d, &d));
    let bp = ((1.0 - wd) / dd).clamp(0.0, c);
    let bm = ((1.0 + wd) / dd).clamp(0.0, c);
    let wp: Vec<f64> = w.iter().zip(&d).map(|(x, y)| x + bp * y).collect();
    let wm: Vec<f64> = w.iter().zip(&d).map(|(x, y)| x - bm * y).collect();
    // Each refit has its new pair's hinge at the one-step optimum.
    assert!(bp == c || (dot(&wp, &d) - 1.0).abs() < 1e-12);
    let (pp, pm) = (1.0 / dot(&wp, &wp).sqrt(), 1.0 / dot(&wm, &wm).sqrt());
    let want = (pp * dot(&wp, &mu) + pm * dot(&wm, &star)) / (pp + pm);
    assert!((got - want).abs() < 1e-12, "{got} vs {want}");
}

#[test]
fn aeus_of_the_best_itself_is_its_j() {
    let b = Best {
        j: 0.4,
        sq_norm: 0.5,
        w_sq: 2.0,
        c_eff: 1.0,
    };
    assert_eq!(aeus(&b, 0.4, 0.5, 0.5), 0.4);
}

#[test]
fn ensemble_members_are_deterministic_given_the_seed_and_differ_by_member() {
    let main = RankProblem::new();
    let rank = RankParams::default();
    let returns: [f64; 6] = [1.0, 3.0, 2.0, 5.0, 4.0, 0.5];
    let fitted = |seed| {
        let mut rule = Rule::new(Selection::Ensemble, 4, 1.0, seed).unwrap();
        let mut main = main.clone();
        for (i, r) in returns.iter().enumerate() {
            let from = main.pairs.len();
            let mu = Mu::from_dense(&[i as f64 * 0.1, 1.0 - i as f64 * 0.1, (i % 2) as f64]);
            main.push_ranked(mu, |k| r.total_cmp(&returns[k]));
            rule.learn(&main, from, &rank).unwrap();
        }
        let Rule::Ensemble { members, .. } = rule else {
            unreachable!()
        };
        members
            .into_iter()
            .map(|m| (m.problem.pairs, m.model.unwrap().w))
            .collect::<Vec<_>>()
    };
    let (a, b, c) = (fitted(7), fitted(7), fitted(8));
    assert_eq!(a, b);
    assert_ne!(a, c);
    // The members resample: not all hold the same pairs.
    assert!(a.iter().any(|m| m.0 != a[0].0));
}

#[test]
fn mean_plus_sd_is_the_population_sd() {
    let v = [1.0, 3.0];
    assert!((mean_plus_sd(v.into_iter(), 2.0) - 4.0).abs() < 1e-12);
}
