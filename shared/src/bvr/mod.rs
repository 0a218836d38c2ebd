//! The behavioural representation (DESIGN §3, paper §3.2).
//!
//! A robot's (sensor, motor) stream x₁…x_H is compressed by online
//! ε-clustering under the L∞ norm into *sensori-motor states*: x_h creates a
//! new state when it is farther than ε from every state. States are never
//! moved or merged; the [`StateTable`] grows for the whole run and belongs to
//! one robot. A policy's BvR is the histogram
//! μ\[i\] = #{h : ‖x_h − s_i‖∞ < ε} / H ([`Mu`]); a step may count for several
//! states. Vectors computed before the table grew are implicitly
//! zero-padded, which is why [`Mu`] is sparse.
//!
//! The lookup runs every step of every episode of every robot, so the table
//! keeps a box index (`index`) that finds the states within ε without
//! testing them all; results are those of the plain definition, bit for
//! bit (checked against a naive reference in `tests/bvr_reference.rs`).

mod counts;
mod index;
mod mu;
mod table;

pub use counts::EpisodeCounts;
pub use mu::{delta, novelty_knn, novelty_min, Mu};
pub use table::StateTable;

/// ε of the clustering, in the units of x (DESIGN §3).
pub const DEFAULT_EPSILON: f64 = 0.45;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn creates_and_counts() {
        let mut t = StateTable::new(2, 0.45);
        let mut c = EpisodeCounts::new();
        for x in [[0.0, 0.0], [0.1, 0.0], [1.0, 1.0], [0.0, 0.0]] {
            t.observe(&x, &mut c);
        }
        assert_eq!(t.len(), 2);
        let mu = c.to_mu(4);
        assert_eq!(mu.entries, vec![(0, 0.75), (1, 0.25)]);
    }

    #[test]
    fn exactly_epsilon_blocks_creation_without_counting() {
        let mut t = StateTable::new(1, 0.5);
        let mut c = EpisodeCounts::new();
        t.observe(&[0.0], &mut c);
        t.observe(&[0.5], &mut c);
        assert_eq!(t.len(), 1);
        assert_eq!(c.to_mu(2).entries, vec![(0, 0.5)]);
    }

    #[test]
    fn cache_sees_states_added_by_other_lanes() {
        let mut t = StateTable::new(1, 0.45);
        let (mut a, mut b) = (EpisodeCounts::new(), EpisodeCounts::new());
        t.observe(&[0.0], &mut a);
        t.observe(&[0.3], &mut b); // matches state 0, no new state
        t.observe(&[0.7], &mut b); // new state 1 at 0.7
        t.observe(&[0.0], &mut a); // repeat: state 1 is 0.7 away, no hit
        t.observe(&[0.7], &mut a);
        t.observe(&[0.7], &mut a);
        assert_eq!(t.len(), 2);
        assert_eq!(a.to_mu(4).entries, vec![(0, 0.5), (1, 0.5)]);
    }

    #[test]
    fn non_finite_components_are_ignored_by_the_distance() {
        // |NaN − s| and |∞ − ∞| are NaN, which the L∞ max skips.
        let mut t = StateTable::new(2, 0.45);
        let mut c = EpisodeCounts::new();
        t.observe(&[0.0, f64::NAN], &mut c);
        t.observe(&[0.1, 5.0], &mut c); // within ε of state 0 on component 0
        t.observe(&[f64::INFINITY, 0.0], &mut c); // ∞ away from state 0: new
        t.observe(&[f64::INFINITY, 0.2], &mut c); // state 1: ∞−∞ skipped, 0.2 < ε
        assert_eq!(t.len(), 2);
        assert_eq!(c.to_mu(4).entries, vec![(0, 0.5), (1, 0.5)]);
    }

    #[test]
    fn tiny_and_huge_epsilon_scan_without_the_index() {
        for eps in [1e-200, 1e200] {
            let mut t = StateTable::new(1, eps);
            let mut c = EpisodeCounts::new();
            for x in [0.0, 0.0, 1.0] {
                t.observe(&[x], &mut c);
            }
            let expect = if eps < 1.0 { 2 } else { 1 };
            assert_eq!(t.len(), expect, "ε = {eps}");
        }
    }

    #[test]
    fn serde_round_trip_rebuilds_an_equal_table() {
        let mut t = StateTable::new(3, 0.45);
        let mut c = EpisodeCounts::new();
        for i in 0..200 {
            let v = i as f64 * 0.37;
            t.observe(&[v.sin(), v.cos(), (v * 0.3).sin()], &mut c);
        }
        let config = bincode::config::standard();
        let bytes = bincode::serde::encode_to_vec(&t, config).expect("serialise");
        let (back, _): (StateTable, usize) =
            bincode::serde::decode_from_slice(&bytes, config).expect("deserialise");
        assert_eq!(back, t);
        // The rebuilt index answers like the original.
        let (mut c1, mut c2) = (EpisodeCounts::new(), EpisodeCounts::new());
        let (mut t1, mut t2) = (t.clone(), back);
        for i in 0..300 {
            let v = i as f64 * 0.11;
            let x = [v.cos(), (v * 1.7).sin(), v.sin()];
            t1.observe(&x, &mut c1);
            t2.observe(&x, &mut c2);
        }
        assert_eq!(t1, t2);
        assert_eq!(c1.to_mu(300), c2.to_mu(300));
    }

    #[test]
    fn corrupt_tables_are_errors_not_panics() {
        for json in [
            r#"{"dim":0,"epsilon":0.45,"states":[]}"#,
            r#"{"dim":2,"epsilon":0.0,"states":[]}"#,
            r#"{"dim":2,"epsilon":-1.0,"states":[]}"#,
            r#"{"dim":2,"epsilon":0.45,"states":[1.0,2.0,3.0]}"#,
        ] {
            assert!(serde_json::from_str::<StateTable>(json).is_err(), "{json}");
        }
    }

    #[test]
    fn delta_matches_definition() {
        let m = Mu::from_dense(&[0.1, 0.2, 0.0, 0.7]);
        let n = Mu::from_dense(&[0.0, 0.5, 0.5, 0.0]);
        // a = {0,3} = 2, b = {2} = 1, c = {1} = 1
        let expect = (2.0 + 1.0 - 1.0) / (3f64.sqrt() * 2f64.sqrt());
        assert!((delta(&m, &n) - expect).abs() < 1e-15);
        assert_eq!(delta(&m, &n), delta(&n, &m));
    }

    #[test]
    fn entropy_of_uniform() {
        let m = Mu::from_dense(&[0.25; 4]);
        assert!((m.entropy() - 4f64.ln()).abs() < 1e-12);
    }
}
