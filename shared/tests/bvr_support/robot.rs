//! Robot-like (sensor, motor) streams for the BvR tests and bench.
//!
//! A disc robot in the hard maze (DESIGN §9) driven by random policy nets: 8
//! IR rays of 6 cm, so readings are mostly 0 in open space and the tanh
//! motors often sit near ±1 — the data the state table sees in a real run,
//! with its long runs of identical x (same sensors ⇒ same motors). The
//! physics is a crude kinematic stand-in (a blocked step is not taken);
//! only the statistics of x matter here.

use swarm_ppl_shared::policy::{forward, random_theta, MOTORS, SENSORS};
use swarm_ppl_shared::rng::{stream, Role};

use rand::Rng;

/// Components of one x.
pub const DIM: usize = SENSORS + MOTORS;

/// Maze walls and box in Lehman & Stanley's units (DESIGN §9).
const WALLS: [[f64; 4]; 11] = [
    [5.0, 5.0, 200.0, 5.0],
    [200.0, 5.0, 200.0, 200.0],
    [200.0, 200.0, 5.0, 200.0],
    [5.0, 200.0, 5.0, 5.0],
    [5.0, 49.0, 57.0, 53.0],
    [56.0, 54.0, 56.0, 157.0],
    [57.0, 106.0, 158.0, 162.0],
    [77.0, 200.0, 108.0, 164.0],
    [5.0, 80.0, 33.0, 121.0],
    [200.0, 146.0, 87.0, 91.0],
    [56.0, 55.0, 133.0, 30.0],
];
/// Maze units → cm (DESIGN §9: the 195-unit box onto 253 cm).
const SCALE: f64 = 253.0 / 195.0;
/// Start position in maze units (DESIGN §9).
const START: (f64, f64) = (36.0, 184.0);
/// Robot radius, cm (DESIGN §1).
const RADIUS: f64 = 3.5;
/// IR range from the body edge, cm (DESIGN §1).
const IR_RANGE: f64 = 6.0;
/// v_max, cm/step (DESIGN §9's prototype figure for the maze).
const V_MAX: f64 = 0.55;
/// ω_max, rad/step (DESIGN §1).
const TURN_MAX: f64 = 0.2;
/// Largest scale of a policy's weights (not from DESIGN: evolved policies
/// drift beyond the initial U[−1, 1]; see `RobotStream`).
const GAIN_MAX: f64 = 4.0;
/// Sensor headings relative to the robot's, degrees (DESIGN §1).
const IR_DEG: [f64; SENSORS] = [-150.0, -90.0, -45.0, -15.0, 15.0, 45.0, 90.0, 150.0];

fn to_cm(v: f64) -> f64 {
    (v - 5.0) * SCALE
}

fn walls_cm() -> Vec<[f64; 4]> {
    WALLS
        .iter()
        .map(|w| [to_cm(w[0]), to_cm(w[1]), to_cm(w[2]), to_cm(w[3])])
        .collect()
}

/// Distance along the ray o + t·d (|d| = 1) to segment w, if it hits.
fn ray_hit(o: (f64, f64), d: (f64, f64), w: &[f64; 4]) -> Option<f64> {
    let e = (w[2] - w[0], w[3] - w[1]);
    let den = d.0 * e.1 - d.1 * e.0;
    if den.abs() < 1e-12 {
        return None;
    }
    let q = (w[0] - o.0, w[1] - o.1);
    let t = (q.0 * e.1 - q.1 * e.0) / den;
    let u = (q.0 * d.1 - q.1 * d.0) / den;
    (t >= 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
}

fn point_segment_dist(p: (f64, f64), w: &[f64; 4]) -> f64 {
    let e = (w[2] - w[0], w[3] - w[1]);
    let len2 = e.0 * e.0 + e.1 * e.1;
    let t = (((p.0 - w[0]) * e.0 + (p.1 - w[1]) * e.1) / len2).clamp(0.0, 1.0);
    let c = (w[0] + t * e.0, w[1] + t * e.1);
    ((p.0 - c.0).powi(2) + (p.1 - c.1).powi(2)).sqrt()
}

/// An endless robot-like stream: episodes of `horizon` steps, each with a
/// new random policy from a random free position and heading (the first
/// from the maze start). Seeded: the same arguments give the same stream.
pub struct RobotStream {
    seed: u64,
    horizon: usize,
    walls: Vec<[f64; 4]>,
    episode: u64,
    step: usize,
    theta: Vec<f64>,
    pos: (f64, f64),
    heading: f64,
}

impl RobotStream {
    /// The stream of `seed` with episodes of `horizon` steps.
    pub fn new(seed: u64, horizon: usize) -> Self {
        let mut s = RobotStream {
            seed,
            horizon,
            walls: walls_cm(),
            episode: 0,
            step: 0,
            theta: Vec::new(),
            pos: (0.0, 0.0),
            heading: 0.0,
        };
        s.start_episode();
        s
    }

    fn start_episode(&mut self) {
        let mut starts = stream(self.seed, Role::Starts, self.episode);
        // Evolved policies drift to larger weights than the initial
        // U[−1, 1]: scale each one by a factor in [1, GAIN_MAX].
        let gain = starts.random_range(1.0..GAIN_MAX);
        self.theta = random_theta(&mut stream(self.seed, Role::Init, self.episode))
            .into_iter()
            .map(|w| gain * w)
            .collect();
        self.pos = (to_cm(START.0), to_cm(START.1));
        while self.episode > 0 {
            let p = (
                starts.random_range(to_cm(5.0)..to_cm(200.0)),
                starts.random_range(to_cm(5.0)..to_cm(200.0)),
            );
            if self.free(p) {
                self.pos = p;
                break;
            }
        }
        self.heading = starts.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        self.step = 0;
    }

    fn free(&self, p: (f64, f64)) -> bool {
        self.walls.iter().all(|w| point_segment_dist(p, w) > RADIUS)
    }
}

impl Iterator for RobotStream {
    type Item = [f64; DIM];

    fn next(&mut self) -> Option<[f64; DIM]> {
        if self.step == self.horizon {
            self.episode += 1;
            self.start_episode();
        }
        let mut x = [0.0; DIM];
        for (s, deg) in x[..SENSORS].iter_mut().zip(IR_DEG) {
            let a = self.heading + deg.to_radians();
            let d = (a.cos(), a.sin());
            let o = (self.pos.0 + RADIUS * d.0, self.pos.1 + RADIUS * d.1);
            let near = self
                .walls
                .iter()
                .filter_map(|w| ray_hit(o, d, w))
                .fold(f64::INFINITY, f64::min);
            *s = if near < IR_RANGE {
                1.0 - near / IR_RANGE
            } else {
                0.0
            };
        }
        let (sensors, motors) = x.split_at_mut(SENSORS);
        forward(&self.theta, sensors, motors);
        self.heading += TURN_MAX * x[SENSORS + 1];
        let v = V_MAX * x[SENSORS];
        let next = (
            self.pos.0 + v * self.heading.cos(),
            self.pos.1 + v * self.heading.sin(),
        );
        if self.free(next) {
            self.pos = next;
        }
        self.step += 1;
        Some(x)
    }
}
