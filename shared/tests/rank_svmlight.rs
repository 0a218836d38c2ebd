//! SVM^rank's file format (DESIGN §4): parsing, the errors a malformed line
//! gives, and write → read round trips.

use proptest::prelude::*;
use std::cmp::Ordering;
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::rank::svmlight::{self, Item, Ranking};
use swarm_ppl_shared::rank::RankProblem;
use swarm_ppl_shared::ErrorKind;

#[test]
fn parses_qids_comments_blank_lines_and_info() {
    let text = "# header comment\n\
                \n\
                3 qid:1 1:0.5 3:2 # first item\r\n\
                1 qid:1 2:1\n\
                \t  \n\
                1 qid:1 2:1 #tie with the previous one\n\
                2 qid:4 1:1\n\
                -1.5 qid:4 4:-0.25\n\
                # trailing comment";
    let ranking = svmlight::parse(text, "t.dat").unwrap();
    let items = &ranking.items;
    assert_eq!(items.len(), 5);
    assert_eq!(items[0].target, 3.0);
    assert_eq!(items[0].qid, 1);
    assert_eq!(items[0].features.entries, vec![(0, 0.5), (2, 2.0)]);
    assert_eq!(items[0].info, "first item");
    assert_eq!(items[2].info, "tie with the previous one");
    assert_eq!(items[4].target, -1.5);
    assert_eq!(items[4].features.entries, vec![(3, -0.25)]);

    let problem = ranking.to_problem();
    assert_eq!(problem.queries, 2);
    assert_eq!(problem.dims, 4);
    // qid 1: 0 ≻ 1, 0 ≻ 2, 1 ~ 2; qid 4: 3 ≻ 4. No pair across qids.
    assert_eq!(problem.pairs, vec![(0, 1), (0, 2), (3, 4)]);
}

#[test]
fn a_missing_qid_is_qid_zero_and_zero_values_are_dropped() {
    let ranking = svmlight::parse("2 1:0 2:1\n1 2:0.5\n", "t").unwrap();
    assert!(ranking.items.iter().all(|it| it.qid == 0));
    assert_eq!(ranking.items[0].features.entries, vec![(1, 1.0)]);
    let problem = ranking.to_problem();
    assert_eq!((problem.queries, problem.pairs.clone()), (1, vec![(0, 1)]));
}

#[test]
fn the_same_qid_repeated_later_is_allowed_only_in_order() {
    // qids must not decrease; equal consecutive qids form one ranking.
    let ok = svmlight::parse("1 qid:2 1:1\n2 qid:2 1:2\n1 qid:3 1:1\n", "t").unwrap();
    assert_eq!(ok.to_problem().queries, 2);
    let e = svmlight::parse("1 qid:2 1:1\n2 qid:3 1:2\n1 qid:2 1:1\n", "t.dat").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Input);
    assert!(e.message().starts_with("t.dat:3: qid 2 after qid 3"), "{e}");
}

/// Each malformed line gives an Input error `file:line: what`, with a hint.
#[test]
fn malformed_lines_name_file_line_and_problem() {
    let cases = [
        ("1 qid:1 0:1", "feature index 0 (indices start at 1)"),
        (
            "1 qid:1 3:1 2:1",
            "feature index 2 after 3 (indices must increase)",
        ),
        ("1 qid:1 2:1 2:3", "feature index 2 after 2"),
        ("x qid:1 1:1", "target `x` is not a number"),
        ("nan qid:1 1:1", "target `nan` is not a number"),
        ("1 qid:-3 1:1", "qid `-3` is not a non-negative integer"),
        (
            "1 qid:1 1:abc",
            "value `abc` of feature 1 is not a finite number",
        ),
        ("1 qid:1 1:inf", "value `inf` of feature 1"),
        ("1 qid:1 1", "`1` is not <index>:<value>"),
        ("1 1:1 qid:1", "qid: must come right after the target"),
        (
            "1 qid:1 sid:1",
            "feature index `sid` is not a positive integer",
        ),
        (
            "1 qid:1 -2:1",
            "feature index `-2` is not a positive integer",
        ),
        (
            "1 qid:1 99999999999:1",
            "feature index 99999999999 is larger than",
        ),
    ];
    for (line, what) in cases {
        let text = format!("# comment\n2 qid:1 1:1\n\n{line}\n");
        let e = svmlight::parse(&text, "train.dat").unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Input, "{line}");
        let expect = format!("train.dat:4: {what}");
        assert!(
            e.message().starts_with(&expect),
            "{line}: got `{e}`, want `{expect}`"
        );
        assert!(e.hint().is_some(), "{line}: no hint");
    }
}

#[test]
fn read_names_missing_files_and_non_utf8_lines() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nope.dat");
    let e = svmlight::read(&missing).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Io);
    assert!(e.message().contains("nope.dat"));

    let binary = dir.path().join("bin.dat");
    std::fs::write(&binary, b"1 qid:1 1:1\n2 qid:1 1:\xff\n").unwrap();
    let e = svmlight::read(&binary).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Input);
    assert!(e.message().ends_with("bin.dat:2: not UTF-8 text"), "{e}");

    let bad = dir.path().join("bad.dat");
    std::fs::write(&bad, "1 qid:1 1:1\n\n2 qid:1 0:1\n").unwrap();
    let e = svmlight::read_problem(&bad).unwrap_err();
    assert!(
        e.message()
            .ends_with("bad.dat:3: feature index 0 (indices start at 1)"),
        "{e}"
    );
}

#[test]
fn writes_then_reads_back_a_file() {
    let text = "3 qid:1 1:0.5 3:2 # first\n1 qid:1 2:1\n2 qid:4 1:1e-7 2:123456789012345680000\n";
    let ranking = svmlight::parse(text, "t").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.dat");
    svmlight::write(&path, &ranking).unwrap();
    let written = std::fs::read_to_string(&path).unwrap();
    assert_eq!(written.lines().next(), Some("3 qid:1 1:0.5 3:2 # first"));
    assert!(
        written.contains("1:1e-7 2:1.2345678901234568e20"),
        "{written}"
    );
    assert_eq!(svmlight::read(&path).unwrap(), ranking);
}

#[test]
fn format_refuses_what_svmrank_could_not_read() {
    let item = |qid, target| Item {
        target,
        qid,
        features: Mu::from_dense(&[1.0]),
        info: String::new(),
    };
    let unsorted = Ranking {
        items: vec![item(2, 1.0), item(1, 1.0)],
    };
    assert_eq!(
        svmlight::format(&unsorted).unwrap_err().kind(),
        ErrorKind::Input
    );
    let nan = Ranking {
        items: vec![item(1, f64::NAN)],
    };
    assert!(svmlight::format(&nan)
        .unwrap_err()
        .message()
        .starts_with("item 0"));
}

#[test]
fn from_problem_writes_an_archive_and_reads_back_the_same_pairs() {
    let returns: [f64; 5] = [2.0, 5.0, 2.0, 1.0, 5.0];
    let mut problem = RankProblem::new();
    for (i, r) in returns.iter().enumerate() {
        let mu = Mu::from_entries(vec![(i as u32, 0.5), (7, 0.25)]);
        problem.push_ranked(mu, |k| r.total_cmp(&returns[k]));
    }
    let ranking = Ranking::from_problem(&problem).unwrap();
    let text = svmlight::format(&ranking).unwrap();
    let back = svmlight::parse(&text, "archive").unwrap().to_problem();
    assert_eq!(back, problem);
}

#[test]
fn from_problem_rejects_pairs_of_no_total_preorder() {
    let mut problem = RankProblem::new();
    for _ in 0..3 {
        problem.push_ranked(Mu::from_dense(&[1.0]), |_| Ordering::Equal);
    }
    problem.pairs = vec![(0, 1), (1, 2)]; // lacks (0, 2)
    let e = Ranking::from_problem(&problem).unwrap_err();
    assert!(e.message().contains("lacks the pair (0, 2)"), "{e}");
    problem.pairs = vec![(0, 1), (1, 2), (2, 0)]; // a cycle
    assert_eq!(
        Ranking::from_problem(&problem).unwrap_err().kind(),
        ErrorKind::Input
    );
    problem.pairs = vec![(0, 1), (0, 1)]; // a duplicate
    assert_eq!(
        Ranking::from_problem(&problem).unwrap_err().kind(),
        ErrorKind::Input
    );
    problem.queries = 2;
    problem.pairs.clear();
    assert!(Ranking::from_problem(&problem)
        .unwrap_err()
        .message()
        .contains("2 rankings"));
}

fn rankings() -> impl Strategy<Value = Ranking> {
    let value = prop_oneof![
        -1e3f64..1e3,
        (-300i32..300).prop_map(|e| 10f64.powi(e)),
        Just(0.5),
    ];
    let entries = prop::collection::btree_map(0u32..50, value, 0..6);
    let item = (
        (-5i32..5).prop_map(f64::from),
        0u64..3,
        entries,
        "[a-z #]{0,8}",
    );
    prop::collection::vec(item, 0..12).prop_map(|mut items| {
        items.sort_by_key(|it| it.1);
        Ranking {
            items: items
                .into_iter()
                .map(|(target, qid, entries, info)| Item {
                    target,
                    qid,
                    features: Mu::from_entries(entries.into_iter().collect()),
                    info: info.trim().to_string(),
                })
                .collect(),
        }
    })
}

proptest! {
    #[test]
    fn round_trips_write_then_read(ranking in rankings()) {
        let text = svmlight::format(&ranking).unwrap();
        let back = svmlight::parse(&text, "round-trip").unwrap();
        prop_assert_eq!(&back, &ranking);
        prop_assert_eq!(back.to_problem(), ranking.to_problem());
    }
}
