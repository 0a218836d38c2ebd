//! The PPL loop and the baselines end to end on a toy corridor world:
//! every algorithm runs to its budget, the trace is consistent, and the
//! same seed gives the same numbers.

use robot_agent::core::{AgentConfig, AgentCore};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::demonstrator::{
    numbered, AgentMemory, CandidateId, Demonstration, Demonstrator,
};
use swarm_ppl_shared::expert::{Outcome, MAZE_TIE};
use swarm_ppl_shared::policy::{MOTORS, SENSORS};
use swarm_ppl_shared::ppl::{run, run_with, Algorithm, CallRecord, PplParams, RunSpec};
use swarm_ppl_shared::teacher::{Counting, Teacher};
use swarm_ppl_shared::Result;

const H: u32 = 60;
const GOAL: f64 = 60.0;

/// A robot on a line: it moves by o₁ per step, its 8 "IR" readings are
/// bumps at 0, 10, …, 70, and the goal is at x = 60.
struct Corridor {
    agent: AgentCore,
    next_id: CandidateId,
    steps: u64,
    /// Calls of `demonstrate`: one per ES iteration (and per initial θ batch).
    batches: usize,
}

impl Corridor {
    fn new() -> Self {
        Corridor {
            agent: AgentCore::new(AgentConfig {
                epsilon: 0.45,
                horizon: H,
                knn: 5,
            }),
            next_id: 0,
            steps: 0,
            batches: 0,
        }
    }
}

impl Demonstrator for Corridor {
    fn robots(&self) -> usize {
        1
    }

    fn demonstrate(&mut self, candidates: &[Vec<f64>]) -> Result<Vec<Demonstration>> {
        self.batches += 1;
        let lanes = numbered(&mut self.next_id, candidates);
        self.agent.begin(&lanes)?;
        let n = candidates.len();
        let mut x = vec![0.0f64; n];
        let mut arrival = vec![None; n];
        let mut min_d = vec![GOAL; n];
        let mut sensors = vec![0.0; n * SENSORS];
        let mut motors = vec![0.0; n * MOTORS];
        for h in 0..H {
            for l in 0..n {
                for k in 0..SENSORS {
                    sensors[l * SENSORS + k] =
                        (1.0 - (x[l] - 10.0 * k as f64).abs() / 6.0).max(0.0);
                }
            }
            self.agent.act(&sensors, &mut motors);
            for l in 0..n {
                x[l] = (x[l] + 2.0 * motors[l * MOTORS]).clamp(0.0, 80.0);
                let d = (GOAL - x[l]).abs();
                min_d[l] = f64::min(min_d[l], d);
                if d < 1.0 && arrival[l].is_none() {
                    arrival[l] = Some(h + 1);
                }
            }
        }
        self.steps += u64::from(H) * n as u64;
        let scores = self.agent.end();
        Ok((0..n)
            .map(|l| Demonstration {
                id: lanes[l].0,
                episode: lanes[l].0,
                scores: vec![scores[l].clone()],
                outcome: Outcome::Reach {
                    arrival: arrival[l],
                    min_distance: if arrival[l].is_some() { 0.0 } else { min_d[l] },
                    horizon: H,
                    myopic: None,
                },
            })
            .collect())
    }

    fn robot_steps(&self) -> u64 {
        self.steps
    }

    fn memory(&mut self) -> &mut dyn AgentMemory {
        self
    }
}

impl AgentMemory for Corridor {
    fn archive(&mut self, id: CandidateId) -> Result<Vec<Mu>> {
        Ok(vec![self.agent.archive(id)?])
    }
    fn discard_pending(&mut self) -> Result<()> {
        self.agent.discard_pending();
        Ok(())
    }
    fn set_weights(&mut self, slices: &[Vec<f64>]) -> Result<()> {
        self.agent.set_weights(slices[0].clone());
        Ok(())
    }
    fn set_extra(&mut self, slices: &[Vec<Vec<f64>>]) -> Result<()> {
        self.agent.set_extra(slices[0].clone());
        Ok(())
    }
}

fn spec(algorithm: Algorithm, seed: u64) -> RunSpec {
    let params = PplParams {
        generations: 3,
        init_generations: 3,
        ..PplParams::default()
    };
    // Tie thresholds scaled to the corridor: 5 steps, 5 units.
    let expert = swarm_ppl_shared::expert::Expert {
        tie_steps: 5.0,
        tie_distance: 5.0,
    };
    let _ = MAZE_TIE;
    RunSpec {
        algorithm,
        params,
        queries: 12,
        seed,
        expert,
        protocol: Default::default(),
        counting: Default::default(),
        noise: Default::default(),
    }
}

fn trace(algorithm: Algorithm, seed: u64) -> Vec<CallRecord> {
    let mut demo = Corridor::new();
    let mut seen = 0;
    let mut observer = |_: &CallRecord, _: &swarm_ppl_shared::ppl::Archived| -> Result<()> {
        seen += 1;
        Ok(())
    };
    let result = run(&mut demo, &spec(algorithm, seed), &mut observer).expect("run");
    assert_eq!(seen, result.records.len(), "the observer sees every call");
    assert_eq!(result.archive.len(), result.records.len());
    result.records
}

#[test]
fn every_algorithm_runs_to_its_budget_with_a_consistent_trace() {
    for algorithm in Algorithm::ALL {
        let records = trace(algorithm, 7);
        assert_eq!(records.len(), 12, "{algorithm}");
        let mut best = f64::NEG_INFINITY;
        for (k, r) in records.iter().enumerate() {
            assert_eq!(r.call, k + 1, "{algorithm}");
            best = best.max(r.true_return);
            assert_eq!(
                r.best_so_far, best,
                "{algorithm}: best so far is the running max"
            );
            assert!(r.sigma > 0.0);
            let has_alpha = algorithm.is_ppl();
            assert_eq!(r.alpha.is_some(), has_alpha, "{algorithm}");
            assert_eq!(r.fit_objective.is_some(), has_alpha, "{algorithm}");
        }
    }
}

/// The records without their timing fields, which no seed fixes.
fn deterministic_part(records: &[CallRecord]) -> Vec<CallRecord> {
    records
        .iter()
        .map(|r| CallRecord {
            wall_seconds: 0.0,
            fit_seconds: 0.0,
            ..r.clone()
        })
        .collect()
}

#[test]
fn same_seed_same_numbers_other_seed_other_numbers() {
    for algorithm in [Algorithm::PplBvr, Algorithm::Novelty, Algorithm::ExpertOnly] {
        let a = deterministic_part(&trace(algorithm, 11));
        let b = deterministic_part(&trace(algorithm, 11));
        assert_eq!(a, b, "{algorithm}");
        let c = deterministic_part(&trace(algorithm, 12));
        assert_ne!(a, c, "{algorithm}: another seed should change something");
    }
}

#[test]
fn alpha_follows_the_beats_all_rule() {
    let records = trace(Algorithm::PplBvr, 5);
    // α is untouched by the two initial calls and moves by ×1.5 or ×1.5^(−1/4) after.
    assert_eq!(records[0].alpha, Some(1.0));
    assert_eq!(records[1].alpha, Some(1.0));
    for pair in records[1..].windows(2) {
        let ratio = pair[1].alpha.unwrap() / pair[0].alpha.unwrap();
        let up = (ratio - 1.5).abs() < 1e-12;
        let down = (ratio - 1.5f64.powf(-0.25)).abs() < 1e-12;
        assert!(up || down, "α ratio {ratio}");
        // Up exactly when the new policy's true return beats every earlier one by the tie margin.
    }
}

/// PPL_param's J_t(θ) = ⟨w, θ⟩ is unbounded: its ES grows σ by 1.5 at
/// every success, θ with it, until a candidate's ‖θ‖² overflows f64 (which
/// comes before F's: J_t is θ's dot with w). The run then ends early and
/// cleanly, keeping every call made and saying why; it does not panic, and
/// shows no policy whose ‖θ‖² is not a number.
#[test]
fn a_diverging_ppl_param_run_stops_early_and_keeps_its_calls() {
    let mut demo = Corridor::new();
    let mut spec = spec(Algorithm::PplParam, 3);
    spec.params.generations = 300;
    spec.queries = 30;
    let mut observer =
        |_: &CallRecord, _: &swarm_ppl_shared::ppl::Archived| -> Result<()> { Ok(()) };
    let result = run(&mut demo, &spec, &mut observer).expect("a clean end, not an error");
    let why = result
        .stopped_early
        .expect("θ overflows within 80 × 60 iterations");
    assert!(why.contains("diverged"), "{why}");
    assert!(why.contains("‖θ‖² overflows f64"), "{why}");
    assert!(result.records.len() < 30);
    assert_eq!(result.archive.len(), result.records.len());
    assert!(result.records.iter().all(|r| r.best_so_far.is_finite()));
    // The other algorithms' F is bounded: they run to their budget.
    let mut demo = Corridor::new();
    let mut bvr = spec.clone();
    bvr.algorithm = Algorithm::PplBvr;
    bvr.queries = 20;
    let result = run(&mut demo, &bvr, &mut observer).unwrap();
    assert_eq!((result.records.len(), result.stopped_early), (20, None));
}

/// Expert-Only under `counting` on the corridor: its records, the ES
/// iterations it ran (demonstrate batches after the first θ) and the
/// comparisons its teacher asked at each call.
fn expert_only(counting: Counting, queries: usize) -> (Vec<CallRecord>, usize, Vec<usize>) {
    let mut demo = Corridor::new();
    let mut spec = spec(Algorithm::ExpertOnly, 9);
    spec.counting = counting;
    spec.queries = queries;
    let mut teacher = Teacher::scripted(spec.expert, spec.protocol);
    let mut observer =
        |_: &CallRecord, _: &swarm_ppl_shared::ppl::Archived| -> Result<()> { Ok(()) };
    let result = run_with(&mut demo, &spec, &mut teacher, &mut observer).unwrap();
    (result.records, demo.batches - 1, teacher.asked().to_vec())
}

#[test]
fn per_iteration_counting_spends_one_call_per_es_iteration() {
    let queries = 30;
    let (records, iterations, asked) = expert_only(Counting::PerIteration, queries);
    assert_eq!(records.len(), queries);
    assert_eq!(iterations, queries - 1, "call 1 shows the random θ");
    let lambda = swarm_ppl_shared::es::EsParams::default().lambda;
    for (k, &n) in asked.iter().enumerate() {
        // λ − 1 questions choose the candidate, then one per archived policy.
        let want = if k == 0 { 0 } else { lambda - 1 + k };
        assert_eq!(n, want, "call {}", k + 1);
    }
    for pair in records.windows(2) {
        assert!(pair[1].best_so_far >= pair[0].best_so_far);
    }
    // σ adapts once per iteration, so from call 2 on (the first iteration's
    // row holds the σ its candidates were drawn with) it moves every call.
    assert!(records[1..].windows(2).all(|p| p[1].sigma != p[0].sigma));
    // Per candidate, the same budget is λ calls an iteration.
    let (records, iterations, asked) = expert_only(Counting::PerCandidate, queries);
    assert_eq!(records.len(), queries);
    assert_eq!(iterations, (queries - 1).div_ceil(lambda));
    assert!(asked.iter().enumerate().all(|(k, &n)| n == k));
}

#[test]
fn without_exploration_alpha_is_zero_at_every_call_and_the_run_differs() {
    for (plain, without) in [
        (Algorithm::PplBvr, Algorithm::PplBvrNoExploration),
        (Algorithm::PplParam, Algorithm::PplParamNoExploration),
    ] {
        let records = trace(without, 5);
        assert!(
            records.iter().all(|r| r.alpha == Some(0.0)),
            "{without}: {:?}",
            records.iter().map(|r| r.alpha).collect::<Vec<_>>()
        );
        let with = deterministic_part(&trace(plain, 5));
        assert_ne!(with, deterministic_part(&records), "{without} vs {plain}");
    }
}
