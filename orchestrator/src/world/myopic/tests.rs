use super::*;

#[test]
fn weights_favour_the_end() {
    let mut d = Discounted::new(0.5);
    for x in [8.0, 4.0, 2.0] {
        d.step(x);
    }
    // 0.25·8 + 0.5·4 + 1·2 = 6 over weights 1.75.
    assert_eq!(d.sum(), 6.0);
    assert!((d.mean() - 6.0 / 1.75).abs() < 1e-12);
    let mut flat = Discounted::new(1.0);
    for x in [8.0, 4.0, 2.0] {
        flat.step(x);
    }
    assert!((flat.mean() - 14.0 / 3.0).abs() < 1e-12);
    let mut long = Discounted::new(0.9);
    for _ in 0..2000 {
        long.step(1.0);
    }
    assert!((long.mean() - 1.0).abs() < 1e-9, "{}", long.mean());
}

#[test]
fn reach_and_tiles_trackers_keep_the_view_only_when_asked() {
    use crate::world::reach::ReachTracker;
    use crate::world::tiles::TileTracker;
    use swarm_ppl_shared::expert::Outcome;
    use swarm_ppl_shared::scenario::Tiles;
    // Goal at the origin, radius 1: edge distances 9, 4, 1 after steps 1..3.
    let mut r = ReachTracker::new((0.0, 0.0), 1.0, 10).with_myopic(Some(0.5));
    r.start((20.0, 0.0));
    for x in [10.0, 5.0, 2.0] {
        r.observe((x, 0.0));
    }
    let Outcome::Reach { myopic, .. } = r.outcome() else {
        unreachable!()
    };
    let want = -(0.25 * 9.0 + 0.5 * 4.0 + 1.0) / 1.75;
    assert!((myopic.unwrap() - want).abs() < 1e-12, "{myopic:?}");
    let mut plain = ReachTracker::new((0.0, 0.0), 1.0, 10);
    plain.start((20.0, 0.0));
    plain.observe((10.0, 0.0));
    assert_eq!(plain.outcome().myopic(), None);
    // Two robots in adjacent rows moving right one 25 cm tile a step:
    // 2 new tiles a step, weighted 0.25, 0.5, 1.
    let tiles = Tiles {
        size: 25.0,
        proximity: 100.0,
    };
    let mut t = TileTracker::new(
        &tiles,
        swarm_ppl_shared::scenario::ArenaSize::square(253.0),
        2,
        10,
    )
    .with_myopic(Some(0.5));
    t.start(&[(10.0, 10.0), (10.0, 35.0)]);
    for k in 1..=3 {
        let x = 10.0 + 25.0 * k as f64;
        t.observe(&[(x, 10.0), (x, 35.0)]);
    }
    let o = t.outcome();
    let Outcome::Tiles { tiles, myopic } = o else {
        unreachable!()
    };
    assert_eq!(tiles, 6);
    assert_eq!(myopic, Some(2.0 * (0.25 + 0.5 + 1.0)));
}
