use super::*;
use crate::commands::run::{parse_run_args, riverswim_request};
use std::path::Path;
use swarm_ppl_shared::ppl::{AlphaRule, CConvention};

/// `run riverswim2d --runs 3 --queries 12 --seed 7 EXTRA --out OUT`.
fn request(extra: &[&str], out: &Path) -> RiverSwimRequest {
    let mut argv = vec![
        "riverswim2d",
        "--runs",
        "3",
        "--queries",
        "12",
        "--seed",
        "7",
    ];
    argv.extend_from_slice(extra);
    argv.extend_from_slice(&["--out", out.to_str().unwrap()]);
    riverswim_request(&parse_run_args(&argv))
}

fn read_dir_bytes(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                if e.path().is_dir() {
                    Vec::new()
                } else {
                    std::fs::read(e.path()).unwrap()
                },
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn same_seed_gives_identical_bytes_whatever_the_threads() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    run(&request(&["--algorithm", "ppl-bvr"], a.path())).unwrap();
    run(&request(
        &["--algorithm", "ppl-bvr", "--threads", "2"],
        b.path(),
    ))
    .unwrap();
    let fa = read_dir_bytes(&a.path().join("ppl-bvr"));
    let fb = read_dir_bytes(&b.path().join("ppl-bvr"));
    let names: Vec<&str> = fa.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["run-000", "run-001", "run-002", "summary.json"]);
    assert_eq!(fa, fb);
    for k in 0..3 {
        let run = format!("run-{k:03}");
        assert_eq!(
            read_dir_bytes(&a.path().join("ppl-bvr").join(&run)),
            read_dir_bytes(&b.path().join("ppl-bvr").join(&run))
        );
    }
    let csv = std::fs::read_to_string(a.path().join("ppl-bvr/run-000/calls.csv")).unwrap();
    assert_eq!(csv.lines().count(), 13);
    assert!(csv.starts_with("call,true_return,best_so_far,alpha,optimal_a,optimal_b\n1,"));
    let summary: serde_json::Value = serde_json::from_slice(&fa[3].1).unwrap();
    assert_eq!(summary["runs"], 3);
    assert_eq!(summary["queries"], 12);
}

#[test]
fn variants_parse_and_novelty_has_no_alpha() {
    let d = tempfile::tempdir().unwrap();
    let r = request(
        &[
            "--algorithm",
            "ppl-noinit",
            "--no-exploration",
            "--alpha-rule",
            "beats-previous",
            "--c-convention",
            "dlib",
        ],
        d.path(),
    );
    let c = r.config;
    assert_eq!(c.algorithm, Algorithm::PplNoinit);
    assert!(!c.exploration);
    assert_eq!(c.learning.alpha_rule, AlphaRule::BeatsPrevious);
    assert_eq!(c.rank.convention, CConvention::Dlib);
    run(&request(&["--algorithm", "novelty"], d.path())).unwrap();
    let rows =
        crate::results::read_riverswim_calls(&d.path().join("novelty/run-000/calls.csv")).unwrap();
    assert_eq!(rows.len(), 12);
    assert!(rows.iter().all(|r| r.alpha.is_none()));
}

#[test]
fn bad_arguments_are_errors() {
    let d = tempfile::tempdir().unwrap();
    let mut r = request(&["--algorithm", "ppl-bvr"], d.path());
    r.config.queries = 1;
    assert!(run(&r).is_err());
    r.config.queries = 10;
    r.config.rank.c = -1.0;
    assert!(run(&r).is_err());
    r.config.rank.c = 1.0;
    r.runs = 0;
    assert!(run(&r).is_err());
    let e = run(&request(&["--algorithm", "expert-only"], d.path())).unwrap_err();
    assert!(
        matches!(e.downcast_ref::<swarm_ppl_shared::Error>(), Some(e) if e.kind() == swarm_ppl_shared::ErrorKind::Input),
        "{e:#}"
    );
}
