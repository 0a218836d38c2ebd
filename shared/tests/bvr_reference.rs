//! The fast `StateTable` against the naive reference of DESIGN §3
//! (`bvr_support/naive.rs`): same states in the same order, same μ's, on
//! random streams of every shape the index has a special path for —
//! interleaved lanes sharing one table (as `AgentCore` runs them), repeated
//! x (the per-lane cache), values exactly ε apart (creation blocked, not
//! counted), integer coordinates (RiverSwim), coordinates drifting outwards
//! (index rebuilds, wide cells), non-finite values, and dimensions 1–16.
//! Plus properties of Δ, novelty, entropy and `Mu::dot`.

#[path = "bvr_support/naive.rs"]
mod naive;
#[path = "bvr_support/robot.rs"]
mod robot;

use naive::{NaiveCounts, NaiveTable};
use proptest::prelude::*;
use rand::Rng;
use std::collections::BTreeSet;
use swarm_ppl_shared::bvr::{
    delta, novelty_knn, novelty_min, EpisodeCounts, Mu, StateTable, DEFAULT_EPSILON,
};
use swarm_ppl_shared::rng::{stream, Role};

/// One step of a stream.
#[derive(Debug, Clone)]
enum Event {
    /// Lane `lane` observes x, or its previous x again when `repeat` (and it
    /// has one).
    Step {
        lane: usize,
        repeat: bool,
        x: Vec<f64>,
    },
    /// Lane `lane` starts a new episode.
    Clear { lane: usize },
}

/// Horizon the μ's are normalised by (any positive number will do).
const H: usize = 100;

/// Both implementations side by side over one table with `lanes` lanes.
struct Pair {
    fast: StateTable,
    fast_counts: Vec<EpisodeCounts>,
    naive: NaiveTable,
    naive_counts: Vec<NaiveCounts>,
    last: Vec<Option<Vec<f64>>>,
}

impl Pair {
    fn new(dim: usize, eps: f64, lanes: usize) -> Self {
        Pair {
            fast: StateTable::new(dim, eps),
            fast_counts: vec![EpisodeCounts::new(); lanes],
            naive: NaiveTable::new(eps),
            naive_counts: vec![NaiveCounts::default(); lanes],
            last: vec![None; lanes],
        }
    }

    fn apply(&mut self, e: &Event) {
        match e {
            Event::Step { lane, repeat, x } => {
                let x = match (&self.last[*lane], repeat) {
                    (Some(prev), true) => prev.clone(),
                    _ => x.clone(),
                };
                self.fast.observe(&x, &mut self.fast_counts[*lane]);
                self.naive.observe(&x, &mut self.naive_counts[*lane]);
                self.last[*lane] = Some(x);
            }
            Event::Clear { lane } => {
                self.fast_counts[*lane].clear();
                self.naive_counts[*lane] = NaiveCounts::default();
            }
        }
    }

    /// Same states in the same order (bit for bit) and the same μ per lane.
    fn check(&self) -> Result<(), TestCaseError> {
        prop_assert_eq!(self.fast.len(), self.naive.states.len());
        for (i, s) in self.naive.states.iter().enumerate() {
            let f = self.fast.state(i);
            prop_assert!(
                f.iter().zip(s).all(|(a, b)| a.to_bits() == b.to_bits()),
                "state {} differs: {:?} vs {:?}",
                i,
                f,
                s
            );
        }
        for (f, n) in self.fast_counts.iter().zip(&self.naive_counts) {
            prop_assert_eq!(&f.to_mu(H).entries, &n.mu(H));
            let naive_steps: u32 = n.counts.iter().sum();
            let fast_steps: f64 = f.to_mu(H).entries.iter().map(|&(_, v)| v * H as f64).sum();
            prop_assert!((fast_steps - naive_steps as f64).abs() < 1e-6);
        }
        Ok(())
    }
}

fn run(dim: usize, eps: f64, lanes: usize, events: &[Event]) -> Result<Pair, TestCaseError> {
    let mut pair = Pair::new(dim, eps, lanes);
    for e in events {
        pair.apply(e);
    }
    pair.check()?;
    Ok(pair)
}

/// Streams of `dim`-vectors drawn from `value`, over up to `lanes` lanes.
fn events(
    dim: usize,
    lanes: usize,
    value: impl Strategy<Value = f64> + Clone + 'static,
    max_len: usize,
) -> impl Strategy<Value = Vec<Event>> {
    let step = (
        0..lanes,
        prop::bool::weighted(0.4),
        prop::bool::weighted(0.03),
        prop::collection::vec(value, dim),
    );
    prop::collection::vec(step, 1..max_len).prop_map(|steps| {
        let mut out = Vec::new();
        for (lane, repeat, clear, x) in steps {
            if clear {
                out.push(Event::Clear { lane });
            }
            out.push(Event::Step { lane, repeat, x });
        }
        out
    })
}

/// Robot-like components: mostly 0, some ±1, some anywhere in [−1, 1].
fn robotish() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        4 => Just(0.0),
        1 => Just(1.0),
        1 => Just(-1.0),
        2 => 0.0..1.0f64,
        2 => -1.0..1.0f64,
    ]
}

/// Awkward components: signed zeros, subnormals, huge, NaN, ±∞.
fn awkward() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        4 => -1.0..1.0f64,
        1 => Just(-0.0),
        1 => Just(f64::MIN_POSITIVE / 4.0),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(f64::MAX),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => -1e9..1e9f64,
    ]
}

fn eps_choice() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => Just(DEFAULT_EPSILON),
        1 => Just(0.25),
        1 => Just(0.5),
        1 => Just(1.0),
        1 => 0.01..2.0f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn robot_like_streams_match(
        (dim, lanes, evs) in (1usize..=12, 1usize..=4).prop_flat_map(|(dim, lanes)| {
            (Just(dim), Just(lanes), events(dim, lanes, robotish(), 300))
        }),
        eps in eps_choice(),
    ) {
        run(dim, eps, lanes, &evs)?;
    }

    #[test]
    fn uniform_streams_match(
        (dim, evs) in (1usize..=16).prop_flat_map(|dim| {
            (Just(dim), events(dim, 3, -1.0..1.0f64, 300))
        }),
        eps in eps_choice(),
    ) {
        run(dim, eps, 3, &evs)?;
    }

    /// Coordinates on a grid of step ε: many pairs at exactly ε, where a
    /// state blocks creation but is not counted. With ε = 0.25 or 0.5 the
    /// differences are exact in binary; with 0.45 some are, some round.
    #[test]
    fn values_exactly_epsilon_apart_match(
        eps in prop_oneof![Just(0.25), Just(0.5), Just(DEFAULT_EPSILON), Just(1.0)],
        (dim, evs) in (1usize..=10).prop_flat_map(|dim| {
            (Just(dim), events(dim, 2, (-4i32..=4).prop_map(f64::from), 200))
        }),
    ) {
        let evs: Vec<Event> = evs
            .into_iter()
            .map(|e| match e {
                Event::Step { lane, repeat, x } => Event::Step {
                    lane,
                    repeat,
                    x: x.into_iter().map(|k| k * eps).collect(),
                },
                clear => clear,
            })
            .collect();
        run(dim, eps, 2, &evs)?;
    }

    /// RiverSwim-like: small integer coordinates (column, row, action).
    #[test]
    fn integer_streams_match(
        eps in prop_oneof![Just(DEFAULT_EPSILON), Just(1.0), Just(2.0), Just(0.999_999)],
        (dim, evs) in (1usize..=4).prop_flat_map(|dim| {
            (Just(dim), events(dim, 2, (0i32..16).prop_map(f64::from), 300))
        }),
    ) {
        run(dim, eps, 2, &evs)?;
    }

    /// Coordinates drifting outwards over the stream, so the index keeps
    /// growing its axes, and at the fast drift widens its cells.
    #[test]
    fn drifting_streams_match(
        drift in prop_oneof![Just(0.01), Just(0.3), Just(10.0), Just(1e4)],
        (dim, evs) in (1usize..=6).prop_flat_map(|dim| (Just(dim), events(dim, 2, -1.0..1.0f64, 300))),
    ) {
        let evs: Vec<Event> = evs
            .into_iter()
            .enumerate()
            .map(|(t, e)| match e {
                Event::Step { lane, repeat, x } => Event::Step {
                    lane,
                    repeat,
                    x: x
                        .into_iter()
                        .enumerate()
                        .map(|(k, v)| if k % 2 == 0 { v + t as f64 * drift } else { v * (1.0 + t as f64 * drift) })
                        .collect(),
                },
                clear => clear,
            })
            .collect();
        run(dim, DEFAULT_EPSILON, 2, &evs)?;
    }

    #[test]
    fn awkward_values_match(
        (dim, evs) in (1usize..=5).prop_flat_map(|dim| (Just(dim), events(dim, 2, awkward(), 200))),
        eps in prop_oneof![Just(DEFAULT_EPSILON), Just(1e-200), Just(1e200), Just(1e-12)],
    ) {
        run(dim, eps, 2, &evs)?;
    }

    /// A table cloned or sent through serde mid-stream goes on exactly like
    /// the original: the index depends on the states only.
    #[test]
    fn clone_and_serde_mid_stream_continue_identically(
        evs in events(10, 2, robotish(), 300),
        cut in 0usize..300,
    ) {
        let cut = cut.min(evs.len());
        let mut pair = run(10, DEFAULT_EPSILON, 2, &evs[..cut])?;
        let config = bincode::config::standard();
        let bytes = bincode::serde::encode_to_vec(&pair.fast, config).expect("serialise");
        let (restored, _): (StateTable, usize) =
            bincode::serde::decode_from_slice(&bytes, config).expect("deserialise");
        prop_assert_eq!(&restored, &pair.fast);
        let mut cloned = pair.fast.clone();
        let mut restored = restored;
        let mut counts_c = pair.fast_counts.clone();
        let mut counts_r = pair.fast_counts.clone();
        for e in &evs[cut..] {
            if let Event::Step { lane, x, .. } = e {
                cloned.observe(x, &mut counts_c[*lane]);
                restored.observe(x, &mut counts_r[*lane]);
            }
            pair.apply(&match e {
                Event::Step { lane, x, .. } => Event::Step { lane: *lane, repeat: false, x: x.clone() },
                Event::Clear { lane } => Event::Clear { lane: *lane },
            });
            if let Event::Clear { lane } = e {
                counts_c[*lane].clear();
                counts_r[*lane].clear();
            }
        }
        pair.check()?;
        prop_assert_eq!(&cloned, &pair.fast);
        prop_assert_eq!(&restored, &pair.fast);
        for l in 0..2 {
            prop_assert_eq!(counts_c[l].to_mu(H), pair.fast_counts[l].to_mu(H));
            prop_assert_eq!(counts_r[l].to_mu(H), pair.fast_counts[l].to_mu(H));
        }
    }
}

/// Long robot-like runs, four lanes stepped in order each step as
/// `AgentCore::act` does, episodes of 200 steps.
#[test]
fn robot_streams_with_lanes_match() {
    let lanes = 4;
    let horizon = 200;
    let mut streams: Vec<_> = (0..lanes as u64)
        .map(|l| robot::RobotStream::new(100 + l, horizon))
        .collect();
    let mut pair = Pair::new(robot::DIM, DEFAULT_EPSILON, lanes);
    for h in 0..40 * horizon {
        for (lane, s) in streams.iter_mut().enumerate() {
            if h % horizon == 0 {
                pair.apply(&Event::Clear { lane });
            }
            let x = s.next().expect("endless").to_vec();
            pair.apply(&Event::Step {
                lane,
                repeat: false,
                x,
            });
        }
        if h % horizon == horizon - 1 {
            pair.check().expect("fast and naive agree");
        }
    }
    assert!(
        pair.fast.len() > 100,
        "the stream explores: {} states",
        pair.fast.len()
    );
}

/// Uniform 10-D data grows a table of thousands of states: many index
/// blocks, many candidates.
#[test]
fn large_uniform_table_matches() {
    let mut rng = stream(3, Role::Sweep, 0);
    let mut pair = Pair::new(10, DEFAULT_EPSILON, 1);
    for h in 0..20_000 {
        if h % 1000 == 0 {
            pair.apply(&Event::Clear { lane: 0 });
        }
        let x: Vec<f64> = (0..10)
            .map(|k| {
                if k < 8 {
                    rng.random_range(0.0..1.0)
                } else {
                    rng.random_range(-1.0..1.0)
                }
            })
            .collect();
        pair.apply(&Event::Step {
            lane: 0,
            repeat: false,
            x,
        });
    }
    pair.check().expect("fast and naive agree");
    assert!(pair.fast.len() > 1000, "{} states", pair.fast.len());
}

// ---- μ, Δ, novelty, entropy ----

fn mu_strategy() -> impl Strategy<Value = Mu> {
    prop::collection::btree_map(0u32..40, 0.001..1.0f64, 0..12)
        .prop_map(|m| Mu::from_entries(m.into_iter().collect()))
}

fn support(m: &Mu) -> BTreeSet<u32> {
    m.entries.iter().map(|&(i, _)| i).collect()
}

/// Δ from the definition, on sets.
fn delta_by_sets(m: &Mu, n: &Mu) -> f64 {
    let (s, t) = (support(m), support(n));
    let c = s.intersection(&t).count() as f64;
    let a = s.len() as f64 - c;
    let b = t.len() as f64 - c;
    let den = (a + c).sqrt() * (b + c).sqrt();
    if den == 0.0 {
        0.0
    } else {
        (a + b - c) / den
    }
}

proptest! {
    #[test]
    fn delta_is_symmetric_and_matches_the_definition(m in mu_strategy(), n in mu_strategy()) {
        prop_assert_eq!(delta(&m, &n), delta(&n, &m));
        prop_assert!((delta(&m, &n) - delta_by_sets(&m, &n)).abs() <= 1e-12);
    }

    #[test]
    fn delta_of_a_vector_with_itself_is_minus_one(m in mu_strategy()) {
        prop_assume!(!m.entries.is_empty());
        prop_assert_eq!(delta(&m, &m), -1.0);
        // Only the support matters.
        let halved = Mu::from_entries(m.entries.iter().map(|&(i, v)| (i, v / 2.0)).collect());
        prop_assert_eq!(delta(&m, &halved), -1.0);
    }

    /// Δ ≥ −1 with equality iff the supports are equal (and non-empty), and
    /// Δ ≤ √(p/q) + √(q/p) for supports of sizes p, q (since a + b − c ≤ p + q).
    #[test]
    fn delta_range(m in mu_strategy(), n in mu_strategy()) {
        let d = delta(&m, &n);
        prop_assert!(d.is_finite());
        if m.entries.is_empty() || n.entries.is_empty() {
            prop_assert_eq!(d, 0.0);
        } else {
            prop_assert!(d >= -1.0);
            prop_assert_eq!(d == -1.0, support(&m) == support(&n));
            let (p, q) = (m.visited() as f64, n.visited() as f64);
            prop_assert!(d <= (p / q).sqrt() + (q / p).sqrt() + 1e-12);
        }
    }

    #[test]
    fn novelty_is_min_and_knn_mean(m in mu_strategy(), archive in prop::collection::vec(mu_strategy(), 0..6), k in 1usize..8) {
        let ds: Vec<f64> = archive.iter().map(|a| delta(&m, a)).collect();
        if archive.is_empty() {
            prop_assert_eq!(novelty_min(&m, &archive), f64::INFINITY);
            prop_assert_eq!(novelty_knn(&m, &archive, k), f64::INFINITY);
        } else {
            let min = ds.iter().copied().fold(f64::INFINITY, f64::min);
            prop_assert_eq!(novelty_min(&m, &archive), min);
            prop_assert_eq!(novelty_knn(&m, &archive, 1), min);
            let knn = novelty_knn(&m, &archive, k);
            prop_assert!(knn >= min);
            let mut sorted = ds.clone();
            sorted.sort_by(f64::total_cmp);
            let kk = k.min(sorted.len());
            let mean = sorted[..kk].iter().sum::<f64>() / kk as f64;
            prop_assert!((knn - mean).abs() <= 1e-12 * (1.0 + mean.abs()));
        }
    }

    /// J₀ = −Σ μ log μ: ≥ 0 for values in (0, 1], unchanged by shifting the
    /// indices, ≤ ln(visited) for a distribution, ln n for a uniform one.
    #[test]
    fn entropy_properties(m in mu_strategy(), shift in 0usize..100) {
        let j = m.entropy();
        prop_assert!(j >= 0.0);
        prop_assert_eq!(m.shifted(shift).entropy(), j);
        let dense = m.to_dense(m.support_end());
        let by_def: f64 = -dense.iter().map(|&v| if v > 0.0 { v * v.ln() } else { 0.0 }).sum::<f64>();
        prop_assert!((j - by_def).abs() <= 1e-12);
        let total: f64 = m.entries.iter().map(|&(_, v)| v).sum();
        if total > 0.0 {
            let p = Mu::from_entries(m.entries.iter().map(|&(i, v)| (i, v / total)).collect());
            prop_assert!(p.entropy() <= (p.visited() as f64).ln() + 1e-12);
            let n = m.visited();
            let uniform = Mu::from_entries(m.entries.iter().map(|&(i, _)| (i, 1.0 / n as f64)).collect());
            prop_assert!((uniform.entropy() - (n as f64).ln()).abs() <= 1e-12);
        }
    }

    /// ⟨w, μ⟩ treats the coordinates of μ past w as weight 0: the same as
    /// the dense product with w zero-padded (and w's extra entries unused).
    #[test]
    fn dot_zero_pads(m in mu_strategy(), w in prop::collection::vec(-5.0..5.0f64, 0..50)) {
        let n = m.support_end().max(w.len());
        let mut padded = w.clone();
        padded.resize(n, 0.0);
        let dense = m.to_dense(n);
        let expect: f64 = dense.iter().zip(&padded).map(|(a, b)| a * b).sum();
        prop_assert_eq!(m.dot(&w), expect);
        prop_assert_eq!(m.dot(&[]), 0.0);
    }

    /// μ's mass × H is the number of (step, state) hits; an x that hits one
    /// state only counts once.
    #[test]
    fn mu_mass_counts_hits(evs in events(3, 1, robotish(), 200)) {
        let pair = run(3, DEFAULT_EPSILON, 1, &evs)?;
        let hits: u32 = pair.naive_counts[0].counts.iter().sum();
        let mass: f64 = pair.fast_counts[0].to_mu(1).entries.iter().map(|&(_, v)| v).sum();
        prop_assert_eq!(mass, hits as f64);
        prop_assert!(hits >= pair.fast_counts[0].steps());
    }
}
