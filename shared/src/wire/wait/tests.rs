//! The wait policy's unit tests (kept apart: `wait.rs` holds the policy).

use super::*;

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
    let quick = o.poller(&policy, Phase::Busy);
    for _ in 0..WINDOW_WAITS * 3 {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Spin);
    // Replies that keep outlasting the spin: yield.
    let mut slow = o.poller(&policy, Phase::Busy);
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
    let quick = o.poller(&policy, Phase::Busy);
    let mut slow = Observed::new(&WaitPolicy::observing(1, 2)).poller(&policy, Phase::Busy);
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
    let quick = o.poller(&policy, Phase::Busy);
    let long = LONG_WAIT + Duration::from_micros(1);
    // A few long waits in a window are not load.
    for k in 0..WINDOW_WAITS {
        if k < LONG_TO_BLOCK - 1 {
            o.record_parked(&policy, Phase::Step, long);
        } else {
            o.record(&policy, Phase::Step, &quick);
        }
    }
    assert_eq!(o.mode(), PollMode::Yield);
    // A quarter of a window: block at once, at the quarter's last wait.
    for _ in 0..LONG_TO_BLOCK - 1 {
        o.record_parked(&policy, Phase::Step, long);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    o.record_parked(&policy, Phase::Step, long);
    assert_eq!(o.mode(), PollMode::Block);
    let blocking = o.poller(&policy, Phase::Busy);
    assert!(blocking.budget <= BLOCK_SPIN);
    assert!(!blocking.outlasted_spin());
    // It probes yielding after FIRST_PROBE_AFTER windows; a probe whose
    // waits stay long ends at its PROBE_MISSES-th and backs off.
    let mut gaps = Vec::new();
    for _ in 0..10 {
        let mut n = 0;
        while o.mode() == PollMode::Block {
            o.record_parked(&policy, Phase::Step, long);
            n += 1;
            assert!(n <= WINDOW_WAITS * LAST_PROBE_AFTER + 1);
        }
        gaps.push(n);
        for _ in 0..PROBE_MISSES {
            assert_eq!(o.mode(), PollMode::Yield);
            o.record_parked(&policy, Phase::Step, long);
        }
        assert_eq!(o.mode(), PollMode::Block);
    }
    assert_eq!(gaps[0], WINDOW_WAITS * FIRST_PROBE_AFTER);
    assert_eq!(gaps[1], WINDOW_WAITS * FIRST_PROBE_AFTER * 2);
    assert_eq!(*gaps.last().unwrap(), WINDOW_WAITS * LAST_PROBE_AFTER);
    // When the load goes, the next probe holds and yielding stays.
    while o.mode() == PollMode::Block {
        o.record_parked(&policy, Phase::Step, Duration::from_micros(30));
    }
    for _ in 0..WINDOW_WAITS {
        o.record(&policy, Phase::Step, &quick);
    }
    assert_eq!(o.mode(), PollMode::Yield);
    // Control waits teach nothing, whatever their length.
    let before = o;
    o.record_parked(&policy, Phase::Busy, long);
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
