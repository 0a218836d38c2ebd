//! The hot path allocates nothing of its own: `sense` never allocates;
//! `step` allocates only inside rapier, which hands its list of modified
//! bodies to each step and starts a new one (setting a velocity marks a body
//! modified), so the list re-grows by doubling every step — a few
//! allocations per step, growing with log₂ of the bodies, never per robot.

use orchestrator::world::World;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use swarm_ppl_shared::policy::{forward, random_theta};
use swarm_ppl_shared::rng::{stream, Role};
use swarm_ppl_shared::scenario::{parse, MAZE_TOML, SWARM_TOML, TWO_ROBOT_TOML};

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn sense_never_allocates_and_step_only_in_rapier() {
    let theta = random_theta(&mut stream(2, Role::Init, 0));
    for (text, robots) in [(MAZE_TOML, 1), (TWO_ROBOT_TOML, 2), (SWARM_TOML, 16)] {
        let s = parse(text, "t").unwrap();
        let s = if robots != s.robots {
            s.with_robots(robots, "t").unwrap()
        } else {
            s
        };
        let lanes = 7;
        let mut world = World::new(&s, lanes).unwrap();
        let n = robots * lanes;
        let (mut ir, mut m) = (vec![0.0; n * 8], vec![0.0; n * 2]);
        let (mut in_sense, mut in_step) = (0, 0);
        let seeds: Vec<u64> = (0..lanes as u64).collect();
        for episode in 0..2 {
            world.reset(&seeds);
            for _ in 0..s.horizon {
                let a = ALLOCS.load(Ordering::Relaxed);
                world.sense(&mut ir);
                let b = ALLOCS.load(Ordering::Relaxed);
                for (x, o) in ir.chunks_exact(8).zip(m.chunks_exact_mut(2)) {
                    forward(&theta, x, o);
                }
                let c = ALLOCS.load(Ordering::Relaxed);
                world.step(&m);
                let d = ALLOCS.load(Ordering::Relaxed);
                if episode == 1 {
                    in_sense += b - a;
                    in_step += d - c;
                }
            }
        }
        assert_eq!(in_sense, 0, "{}: sense allocated", s.name);
        eprintln!(
            "{} {robots}x{lanes}: {in_step} allocations in {} steps (rapier)",
            s.name, s.horizon
        );
        // Rapier allocates when contact pairs appear, not every step.
        let per_step = in_step as f64 / f64::from(s.horizon);
        let bound = 3.0 + (n as f64).log2().ceil();
        assert!(
            per_step <= bound,
            "{}: {per_step} allocations per step > {bound}",
            s.name
        );
    }
}
