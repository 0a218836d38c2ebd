//! The wait policy's unit tests (kept apart: `wait.rs` holds the policy).

use super::*;

/// `p` as a wait that took no time (a poller's clock runs from its
/// creation; these tests record one poller many times).
fn instant(mut p: Poller) -> Poller {
    p.start = None;
    p
}

#[test]
fn budgets_respect_the_spec_minimum() {
    let p = WaitPolicy::adaptive(3, 2);
    assert!(p.busy_budget >= MIN_PARK_BUDGET);
    assert!(p.idle_budget >= MIN_PARK_BUDGET);
    assert!(!p.always_notify);
    assert!(WaitPolicy::spin_then_block(SPIN_THEN_BLOCK_BUDGET).always_notify);
}

#[test]
fn observed_waits_move_between_spin_and_yield() {
    let policy = WaitPolicy::observing(1, 2);
    let mut o = Observed::new(&policy);
    assert_eq!(o.mode(), PollMode::Spin);
    // Replies within the spin budget: stays spinning.
    let quick = instant(o.poller(&policy, Phase::Busy));
    for _ in 0..WINDOW_WAITS * 3 {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Spin);
    // Replies that keep outlasting the spin: yield.
    let mut slow = instant(o.poller(&policy, Phase::Busy));
    slow.spinning = false;
    for _ in 0..WINDOW_WAITS {
        o.record(&policy, Phase::Step, &slow);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    assert!(!o.poller(&policy, Phase::Busy).outlasted_spin());
    // After a few windows it tries spinning again; quick replies keep it.
    for _ in 0..WINDOW_WAITS * FIRST_PROBE_AFTER {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Spin);
    assert_eq!(o.switches(), 2);
    // A policy that does not observe never switches.
    let fixed = WaitPolicy::adaptive(1, 2);
    let mut f = Observed::new(&fixed);
    for _ in 0..WINDOW_WAITS * 4 {
        f.record(&fixed, Phase::Step, &slow);
    }
    assert_eq!(f.mode(), PollMode::Spin);
    // Control waits teach nothing.
    let before = o;
    o.record(&policy, Phase::Busy, &slow);
    assert_eq!(o, before);
}

/// Waits until `o` probes (switches to spinning), counting them.
fn waits_until_probe(o: &mut Observed, policy: &WaitPolicy, quick: &Poller) -> u32 {
    let mut n = 0;
    while o.mode() == PollMode::Yield {
        o.record(policy, Phase::Step, quick);
        n += 1;
        assert!(n <= WINDOW_WAITS * LAST_PROBE_AFTER + 1);
    }
    n
}

#[test]
fn a_failed_probe_ends_at_once_and_backs_off() {
    let policy = WaitPolicy::observing(3, 2);
    let mut o = Observed::new(&policy);
    assert_eq!(o.mode(), PollMode::Yield);
    let quick = instant(o.poller(&policy, Phase::Busy));
    let mut slow =
        instant(Observed::new(&WaitPolicy::observing(1, 2)).poller(&policy, Phase::Busy));
    slow.spinning = false;
    let mut gaps = Vec::new();
    for _ in 0..10 {
        gaps.push(waits_until_probe(&mut o, &policy, &quick));
        // The probe's replies miss: it ends after PROBE_MISSES waits,
        // not after a window.
        for _ in 0..PROBE_MISSES {
            assert_eq!(o.mode(), PollMode::Spin);
            o.record(&policy, Phase::Step, &slow);
        }
        assert_eq!(o.mode(), PollMode::Yield);
    }
    let w = WINDOW_WAITS;
    assert_eq!(gaps[0], w * FIRST_PROBE_AFTER);
    assert_eq!(gaps[1], w * FIRST_PROBE_AFTER * 2);
    assert_eq!(*gaps.last().unwrap(), w * LAST_PROBE_AFTER);
    // A probe that holds a window resets the back-off.
    waits_until_probe(&mut o, &policy, &quick);
    for _ in 0..WINDOW_WAITS {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Spin);
    for _ in 0..WINDOW_WAITS {
        o.record(&policy, Phase::Step, &slow);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    assert_eq!(
        waits_until_probe(&mut o, &policy, &quick),
        w * FIRST_PROBE_AFTER
    );
}

#[test]
fn long_yielding_waits_block_and_a_failed_yield_probe_backs_off() {
    let policy = WaitPolicy::observing(3, 2);
    let mut o = Observed::new(&policy);
    assert_eq!(o.mode(), PollMode::Yield);
    let quick = instant(o.poller(&policy, Phase::Busy));
    let long = LONG_WAIT + Duration::from_micros(1);
    // A few long waits in a window are not load.
    for k in 0..WINDOW_WAITS {
        if k < LONG_TO_BLOCK - 1 {
            o.record_parked(&policy, Phase::Step, long, &quick);
        } else {
            o.record(&policy, Phase::Step, &quick);
        }
    }
    assert_eq!(o.mode(), PollMode::Yield);
    // A quarter of a window: block at once, at the quarter's last wait.
    for _ in 0..LONG_TO_BLOCK - 1 {
        o.record_parked(&policy, Phase::Step, long, &quick);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    o.record_parked(&policy, Phase::Step, long, &quick);
    assert_eq!(o.mode(), PollMode::Block);
    let blocking = instant(o.poller(&policy, Phase::Busy));
    assert!(blocking.budget <= BLOCK_SPIN);
    assert!(!blocking.outlasted_spin());
    // It probes yielding after FIRST_PROBE_AFTER windows; a probe whose
    // waits stay long ends at its PROBE_MISSES-th and backs off.
    let mut gaps = Vec::new();
    for _ in 0..10 {
        let mut n = 0;
        while o.mode() == PollMode::Block {
            o.record_parked(&policy, Phase::Step, long, &quick);
            n += 1;
            assert!(n <= WINDOW_WAITS * LAST_PROBE_AFTER + 1);
        }
        gaps.push(n);
        for _ in 0..PROBE_MISSES {
            assert_eq!(o.mode(), PollMode::Yield);
            o.record_parked(&policy, Phase::Step, long, &quick);
        }
        assert_eq!(o.mode(), PollMode::Block);
    }
    assert_eq!(gaps[0], WINDOW_WAITS * FIRST_PROBE_AFTER);
    assert_eq!(gaps[1], WINDOW_WAITS * FIRST_PROBE_AFTER * 2);
    assert_eq!(*gaps.last().unwrap(), WINDOW_WAITS * LAST_PROBE_AFTER);
    // When the load goes, the next probe holds and yielding stays.
    while o.mode() == PollMode::Block {
        o.record_parked(&policy, Phase::Step, Duration::from_micros(30), &quick);
    }
    for _ in 0..WINDOW_WAITS {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    // Control waits teach nothing, whatever their length.
    let before = o;
    o.record_parked(&policy, Phase::Busy, long, &quick);
    assert_eq!(o, before);
}

#[test]
fn a_poller_runs_out_of_budget() {
    let mut policy = WaitPolicy::adaptive(1, 2);
    policy.busy_budget = Duration::from_micros(200);
    let mut p = Poller::new(&policy, Phase::Busy);
    let mut n = 0u64;
    while p.pause() {
        n += 1;
        assert!(n < 1 << 40);
    }
    assert!(p.elapsed() >= Duration::from_micros(200));
}

#[test]
fn a_slow_yield_parks_an_observing_wait_at_once() {
    // Issue 27: a yield that hands the core to a CPU-bound neighbour costs
    // a scheduler slice; polling on for the 20 ms budget lost one per poll.
    let policy = WaitPolicy::observing(3, 2);
    let mut p = Observed::new(&policy).poller(&policy, Phase::Step);
    assert_eq!(p.mode_for_tests(), PollMode::Yield);
    // (Fast yields polling on is not asserted: on a loaded machine a real
    // yield may lose a slice, which is the case below.)
    assert!(!p.slow_yield());
    // Yields that return a slice later: parks at the next clock read, not
    // at the budget's end (a budget no test thread outlives, so a test
    // descheduled on a loaded machine cannot end the wait by the budget:
    // CI once saw `p.pause()` false after the 20 ms budget).
    p.budget = Duration::from_secs(3600);
    p.clock = Some(Instant::now() - SLOW_YIELD);
    let mut polls = 0;
    while p.pause() {
        polls += 1;
        assert!(polls < YIELD_POLLS_PER_CLOCK, "still polling");
    }
    assert!(p.slow_yield());
    // Resumed after parking, the wait parks again within a few polls.
    let o = Observed::new(&policy);
    let mut again = o.resumed(&policy, Phase::Step, &p);
    let mut polls = 0;
    while again.pause() {
        polls += 1;
        assert!(polls < YIELD_POLLS_PER_CLOCK);
    }
    // A fixed policy (a bench strategy) and an idle wait keep their budget.
    for (policy, phase) in [
        (WaitPolicy::adaptive(3, 2), Phase::Step),
        (WaitPolicy::observing(3, 2), Phase::Idle),
    ] {
        let mut p = Poller::new(&policy, phase);
        p.budget = Duration::from_secs(3600);
        p.clock = Some(Instant::now() - SLOW_YIELD);
        for _ in 0..YIELD_POLLS_PER_CLOCK * 2 {
            assert!(p.pause(), "{policy:?} {phase:?} stopped at a slow yield");
        }
        assert!(p.slow_yield());
    }
}

#[test]
fn slow_yields_move_a_yielding_waiter_to_blocking_and_ask_for_wake_ups() {
    let policy = WaitPolicy::observing(3, 2);
    let mut o = Observed::new(&policy);
    assert_eq!(o.mode(), PollMode::Yield);
    assert!(!o.may_park());
    let quick = instant(o.poller(&policy, Phase::Step));
    let mut slow = instant(o.poller(&policy, Phase::Step));
    slow.slow_yield = true;
    // Quick replies: stays yielding, never asks to be woken.
    for _ in 0..WINDOW_WAITS * 2 {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    assert!(!o.may_park());
    // One slow yield: the next waits may park, so wake-ups are asked for.
    o.record_parked(&policy, Phase::Step, Duration::from_micros(900), &slow);
    assert_eq!(o.mode(), PollMode::Yield);
    assert!(o.may_park());
    // SLOW_TO_BLOCK of them in a window: block (was: 16 waits of ≥ 1 ms).
    for _ in 1..SLOW_TO_BLOCK {
        o.record_parked(&policy, Phase::Step, Duration::from_micros(900), &slow);
    }
    assert_eq!(o.mode(), PollMode::Block);
    assert!(o.may_park());
    // Waits that make progress bring it back: the yield probe holds.
    while o.mode() == PollMode::Block {
        o.record(&policy, Phase::Step, &quick);
    }
    for _ in 0..WINDOW_WAITS {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    assert!(!o.may_park());
}

#[test]
fn a_wait_whose_first_yield_lost_a_slice_is_seen_as_slow() {
    // Issue 27: under CPU hogs a wait often ends after its first yield,
    // which handed the core away for a slice; the wait must see it (its
    // clock starts with the wait), or the observer never escalates.
    let policy = WaitPolicy::observing(3, 2);
    let mut p = Observed::new(&policy).poller(&policy, Phase::Step);
    std::thread::sleep(SLOW_YIELD + Duration::from_millis(1));
    // One poll: an observing wait parks at once.
    assert!(!p.pause());
    assert!(p.slow_yield());
    assert!(p.elapsed() >= SLOW_YIELD);
}

#[test]
fn a_gathered_waiter_yields_and_never_blocks_or_spins() {
    // Issue 27: held on one core with its run, a waiter that blocked
    // would leave the core idle and pull a CPU hog onto it; one that spun
    // would keep its peer from running. It yields, whatever its waits see.
    let policy = WaitPolicy::observing(3, 2);
    let mut o = Observed::new(&policy);
    let mut slow = instant(o.poller(&policy, Phase::Step));
    slow.slow_yield = true;
    for _ in 0..SLOW_TO_BLOCK {
        o.record_parked(&policy, Phase::Step, Duration::from_micros(900), &slow);
    }
    assert_eq!(o.mode(), PollMode::Block);
    // Gathered while blocking: yields at once.
    o.set_gathered(true);
    assert!(o.gathered());
    assert_eq!(o.mode(), PollMode::Yield);
    // Slow yields and long waits by the window: still yielding, and never
    // a spin probe (it would come after FIRST_PROBE_AFTER windows).
    for _ in 0..WINDOW_WAITS * FIRST_PROBE_AFTER * 4 {
        o.record_parked(&policy, Phase::Step, Duration::from_millis(2), &slow);
        assert_eq!(o.mode(), PollMode::Yield);
    }
    // Nor does a wait park at a slow yield, so no wake-ups are asked for.
    o.record_parked(&policy, Phase::Step, Duration::from_millis(2), &slow);
    assert!(!o.may_park());
    assert!(!o.poller(&policy, Phase::Step).park_at_slow_yield);
    // Scattered again: the slow yields move it to blocking as before.
    o.set_gathered(false);
    for _ in 0..SLOW_TO_BLOCK {
        o.record_parked(&policy, Phase::Step, Duration::from_micros(900), &slow);
    }
    assert_eq!(o.mode(), PollMode::Block);
}

#[test]
fn a_cpu_set_round_trips_through_the_kernel() {
    use super::affinity::{current_cpu, on_one_cpu, set_thread_cpus, thread_cpus, CpuSet};
    // On a thread of its own, so the test harness's threads keep theirs.
    std::thread::spawn(|| {
        let all = thread_cpus(0).unwrap();
        let cpu = current_cpu().unwrap();
        assert!(all.cpus().any(|c| c == cpu));
        set_thread_cpus(0, &CpuSet::one(cpu)).unwrap();
        assert_eq!(thread_cpus(0).unwrap(), CpuSet::one(cpu));
        assert!(on_one_cpu());
        assert_eq!(current_cpu(), Some(cpu));
        set_thread_cpus(0, &all).unwrap();
        assert_eq!(thread_cpus(0).unwrap(), all);
        assert_eq!(on_one_cpu(), all.count() == 1);
    })
    .join()
    .unwrap();
}
