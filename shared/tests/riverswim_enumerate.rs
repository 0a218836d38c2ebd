//! The 2-D RiverSwim's enumeration and BvR (DESIGN §7), checked against
//! independent computations: brute force over policies for short horizons,
//! DESIGN §3's ε-clustering, and [`bvr::delta`].

use std::collections::HashSet;
use swarm_ppl_shared::bvr::{delta, StateTable};
use swarm_ppl_shared::riverswim::enumerate::{delta_masks, enumerate};
use swarm_ppl_shared::riverswim::grid::{
    self, canonical_table, Action, Cell, Policy, Trajectory, CELLS, EPSILON, HORIZON, START,
};
use swarm_ppl_shared::rng::{stream, Role};

#[test]
fn search_covers_every_policy_once() {
    let (space, stats) = enumerate(HORIZON).unwrap();
    assert_eq!(stats.policies_total, 4u64.pow(16));
    assert_eq!(stats.policies_covered, stats.policies_total);
    assert_eq!(stats.distinct_bvr, space.len());
    // A leaf's μ names the action of every cell it acts in, so two leaves
    // never share a μ.
    assert_eq!(stats.distinct_bvr, stats.partial_policies);
    assert!(stats.distinct_trajectories < stats.distinct_bvr);
    // B: one of the C(6,3) = 20 monotone paths, then up or right at the goal.
    assert_eq!(stats.optimal_b, 40);
    assert!(stats.optimal_a > stats.optimal_b);
}

/// All policies over the cells a `horizon`-step walk can act in (Manhattan
/// distance < horizon from the start), run one by one.
fn brute_force(horizon: usize) -> (usize, usize) {
    let cells: Vec<usize> = (0..CELLS)
        .filter(|&i| (Cell::from_index(i).manhattan(START) as usize) < horizon)
        .collect();
    let mut mus = HashSet::new();
    let mut trajectories = HashSet::new();
    for code in 0..4usize.pow(cells.len() as u32) {
        let mut actions = [Action::Up; CELLS];
        let mut c = code;
        for &i in &cells {
            actions[i] = Action::ALL[c % 4];
            c /= 4;
        }
        let t = Trajectory::of_policy(&Policy { actions }, horizon);
        let mu: Vec<(u32, u64)> = t
            .canonical_mu()
            .entries
            .iter()
            .map(|&(i, v)| (i, v.to_bits()))
            .collect();
        mus.insert(mu);
        trajectories.insert(t.cells);
    }
    (mus.len(), trajectories.len())
}

#[test]
fn short_horizons_match_brute_force() {
    for horizon in 1..=4 {
        let (_, stats) = enumerate(horizon).unwrap();
        let (mus, trajectories) = brute_force(horizon);
        assert_eq!(stats.distinct_bvr, mus, "horizon {horizon}");
        assert_eq!(
            stats.distinct_trajectories, trajectories,
            "horizon {horizon}"
        );
        assert_eq!(stats.policies_covered, stats.policies_total);
    }
}

#[test]
fn rejects_bad_horizons() {
    assert!(enumerate(0).is_err());
    assert!(enumerate(grid::MAX_HORIZON + 1).is_err());
}

#[test]
fn random_policies_are_in_the_space_with_their_outcomes() {
    let (space, _) = enumerate(HORIZON).unwrap();
    let mut rng = stream(3, Role::Init, 0);
    for _ in 0..2000 {
        let p = Policy::random(&mut rng);
        let t = Trajectory::of_policy(&p, HORIZON);
        let i = space
            .find_policy(&p)
            .expect("every policy's BvR is enumerated");
        assert_eq!(space.mu(i), t.canonical_mu());
        assert_eq!(space.outcome(i), t.outcome());
        assert_eq!(space.optimal_a(i), t.optimal_a());
        assert_eq!(space.optimal_b(i), t.optimal_b());
    }
}

/// DESIGN §3's clustering with ε = 0.45 on a fresh table, which numbers the
/// states in the order it meets them, gives the canonical μ up to that
/// numbering; a table seeded in the canonical order never grows.
#[test]
fn canonical_mu_is_the_clustering_bvr() {
    let mut fresh = StateTable::new(3, EPSILON);
    let mut seeded = canonical_table();
    let mut rng = stream(5, Role::Init, 0);
    for _ in 0..500 {
        let t = Trajectory::of_policy(&Policy::random(&mut rng), HORIZON);
        let canonical = t.canonical_mu();
        assert_eq!(t.mu_by_clustering(&mut seeded), canonical);
        let relabelled = t
            .mu_by_clustering(&mut fresh)
            .entries
            .iter()
            .map(|&(i, v)| {
                let s = fresh.state(i as usize);
                let cell = Cell {
                    col: s[0] as u8,
                    row: s[1] as u8,
                };
                let a = Action::from_index(s[2] as usize).unwrap();
                (grid::state_index(cell, a) as u32, v)
            })
            .collect();
        assert_eq!(
            swarm_ppl_shared::bvr::Mu::from_entries(relabelled),
            canonical
        );
    }
    assert_eq!(seeded.len(), grid::STATES);
    assert!(fresh.len() <= grid::STATES);
}

#[test]
fn mask_delta_and_dot_equal_the_bvr_functions() {
    let (space, _) = enumerate(HORIZON).unwrap();
    let step = space.len() / 150;
    let sample: Vec<usize> = (0..space.len()).step_by(step).collect();
    for &i in &sample {
        for &j in &sample {
            let d = delta(&space.mu(i), &space.mu(j));
            assert_eq!(
                delta_masks(space.mask(i), space.mask(j)).to_bits(),
                d.to_bits()
            );
        }
    }
    let w: Vec<f64> = (0..grid::STATES).map(|k| (k as f64 * 0.37).sin()).collect();
    for &i in &sample {
        assert_eq!(space.dot(i, &w).to_bits(), space.mu(i).dot(&w).to_bits());
    }
}
