//! Each noise model's frequencies against its parameter, on 10 000
//! scripted comparisons with fixed seeds. Bounds are ±4.5 binomial σ
//! (a false failure about once in 150 000 runs; the seeds are fixed, so a
//! pass is a pass every time).

use super::*;
use crate::expert::{Outcome, EXACT, MAZE_TIE};
use crate::teacher::Shown;

const N: usize = 10_000;

fn reach(d: f64) -> Outcome {
    crate::expert::tests::reach(None, d)
}

fn shown(call: usize, outcome: Outcome) -> Shown<'static> {
    Shown {
        call,
        theta: &[],
        episode: call as u64,
        outcome,
    }
}

/// Ask `answerer` `new` against `other` as question `index` of a call.
fn ask(answerer: &mut dyn Answerer, index: usize, new: Outcome, other: Outcome) -> Answer {
    let q = Question {
        alpha: None,
        index,
        new: shown(2, new),
        other: shown(1, other),
    };
    answerer.answer(&q).unwrap()
}

/// `count` of `N` is within 4.5 binomial σ of `N·p`.
fn assert_binomial(count: usize, p: f64, what: &str) {
    let n = N as f64;
    let sd = (n * p * (1.0 - p)).sqrt();
    let dev = (count as f64 - n * p).abs();
    assert!(
        dev <= 4.5 * sd,
        "{what}: {count} of {N}, expected {:.0} ± {:.0} (4.5σ)",
        n * p,
        4.5 * sd
    );
}

#[test]
fn mistake_flips_strict_preferences_with_probability_epsilon_and_never_a_tie() {
    for (seed, epsilon) in [(1, 0.1), (2, 0.3), (3, 0.0), (4, 1.0)] {
        let mut e = NoisyExpert::new(EXACT, Noise::Mistake { epsilon }, seed);
        let worse = (0..N)
            .filter(|_| ask(&mut e, 0, reach(10.0), reach(20.0)) == Answer::Worse)
            .count();
        assert_binomial(worse, epsilon, &format!("mistake ε = {epsilon}"));
        for _ in 0..100 {
            assert_eq!(ask(&mut e, 0, reach(10.0), reach(10.0)), Answer::Same);
        }
        let c = e.counts();
        assert_eq!(c.flipped as usize, worse);
        assert_eq!((c.questions, c.strict), (N as u64 + 100, N as u64));
    }
}

#[test]
fn skip_answers_a_calls_first_question_skip_with_probability_epsilon() {
    let epsilon = 0.2;
    let mut e = NoisyExpert::new(MAZE_TIE, Noise::Skip { epsilon }, 7);
    let mut skipped = 0;
    for _ in 0..N {
        match ask(&mut e, 0, reach(10.0), reach(100.0)) {
            Answer::Skip => skipped += 1,
            a => assert_eq!(a, Answer::Better),
        }
        // Later questions of a call are never skipped (the protocols stop
        // asking after a skip; this one is asked only to check that).
        assert_eq!(ask(&mut e, 1, reach(10.0), reach(100.0)), Answer::Better);
    }
    assert_binomial(skipped, epsilon, "skip ε = 0.2");
    assert_eq!(e.counts().skipped_calls as usize, skipped);
}

#[test]
fn stochastic_follows_bradley_terry_on_the_true_returns_after_the_tie_rule() {
    // True returns −10 and −110: the gap is 100, β·gap = 1.
    let beta = 0.01;
    let p_keep = 1.0 / (1.0 + (-1.0f64).exp());
    let mut e = NoisyExpert::new(MAZE_TIE, Noise::Stochastic { beta }, 11);
    let kept = (0..N)
        .filter(|_| ask(&mut e, 0, reach(10.0), reach(110.0)) == Answer::Better)
        .count();
    assert_binomial(kept, p_keep, "stochastic β = 0.01, gap 100");
    // Within the maze's 50 cm tie: a tie, whatever β (the tie rule first).
    for _ in 0..100 {
        assert_eq!(ask(&mut e, 0, reach(10.0), reach(40.0)), Answer::Same);
    }
    // A large β·gap is the honest expert.
    let mut sharp = NoisyExpert::new(EXACT, Noise::Stochastic { beta: 1e6 }, 12);
    assert!((0..N).all(|_| ask(&mut sharp, 0, reach(10.0), reach(11.0)) == Answer::Better));
}

#[test]
fn equal_ties_strict_preferences_closer_than_the_threshold() {
    let mut e = NoisyExpert::new(EXACT, Noise::Equal { threshold: 30.0 }, 5);
    let tiles = |t| Outcome::Tiles {
        tiles: t,
        myopic: None,
    };
    let mut tied = 0;
    for k in 0..N {
        // Gaps 1..=60 tiles, each 1/60 of the time: gaps < 30 tie.
        let gap = (k % 60) as u32 + 1;
        match ask(&mut e, 0, tiles(100 + gap), tiles(100)) {
            Answer::Same => {
                assert!(gap < 30, "gap {gap}");
                tied += 1;
            }
            a => {
                assert!(gap >= 30, "gap {gap}");
                assert_eq!(a, Answer::Better);
            }
        }
    }
    let want = (0..N).filter(|k| (k % 60) + 1 < 30).count();
    assert_eq!(tied, want);
    assert_eq!(e.counts().tied as usize, want);
}

#[test]
fn the_default_is_the_honest_expert_and_streams_are_fixed_by_the_seed() {
    let mut honest = scripted(MAZE_TIE, Noise::None, 1);
    assert_eq!(honest.noise_counts(), None);
    assert_eq!(
        ask(&mut *honest, 0, reach(1.0), reach(90.0)),
        Answer::Better
    );
    let answers = |seed: u64, noise: Noise| -> Vec<Answer> {
        let mut e = scripted(EXACT, noise, seed);
        (0..200)
            .map(|_| ask(&mut *e, 0, reach(10.0), reach(20.0)))
            .collect()
    };
    let mistake = Noise::Mistake { epsilon: 0.5 };
    assert_eq!(answers(3, mistake), answers(3, mistake));
    assert_ne!(answers(3, mistake), answers(4, mistake));
}

#[test]
fn noise_reads_from_toml_by_model_and_refuses_other_keys() {
    #[derive(Deserialize)]
    struct T {
        noise: Noise,
    }
    let n = |s: &str| toml::from_str::<T>(s).map(|t| t.noise);
    assert_eq!(
        n("noise = { model = \"mistake\", epsilon = 0.1 }").unwrap(),
        Noise::Mistake { epsilon: 0.1 }
    );
    assert_eq!(
        n("noise = { model = \"stochastic\", beta = 2 }").unwrap(),
        Noise::Stochastic { beta: 2.0 }
    );
    assert_eq!(n("noise = { model = \"none\" }").unwrap(), Noise::None);
    let e = n("noise = { model = \"mistake\", beta = 0.1 }").unwrap_err();
    assert!(e.message().contains("unknown field `beta`"), "{e}");
    let e = n("noise = { model = \"flaky\" }").unwrap_err();
    assert!(e.message().contains("unknown variant `flaky`"), "{e}");
}

#[test]
fn myopic_judges_by_the_view_that_favours_the_end() {
    let seen = |d: f64, view: Option<f64>| Outcome::Reach {
        arrival: None,
        min_distance: d,
        horizon: 2000,
        myopic: view,
    };
    let mut e = NoisyExpert::new(MAZE_TIE, Noise::Myopic { gamma: 0.99 }, 1);
    // Came closer (10 cm vs 100) but ended far (−300 vs −120): worse to a
    // myopic expert.
    let a = seen(10.0, Some(-300.0));
    let b = seen(100.0, Some(-120.0));
    assert_eq!(ask(&mut e, 0, a, b), Answer::Worse);
    assert_eq!(ask(&mut e, 0, b, a), Answer::Better);
    // Within the 50 cm tie on the view: a tie.
    assert_eq!(ask(&mut e, 0, a, seen(100.0, Some(-280.0))), Answer::Same);
    // An honest tie the view separates.
    assert_eq!(
        ask(&mut e, 0, seen(10.0, Some(-10.0)), seen(20.0, Some(-200.0))),
        Answer::Better
    );
    let c = e.counts();
    assert_eq!(
        (c.questions, c.strict, c.flipped, c.tied, c.untied),
        (4, 3, 2, 1, 1)
    );
    // Without the view (the world was not asked for it): an error, not a guess.
    assert!(e
        .answer(&Question {
            alpha: None,
            index: 0,
            new: shown(2, reach(1.0)),
            other: shown(1, reach(2.0)),
        })
        .is_err());
}
