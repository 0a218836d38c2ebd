//! The variants of issue 12 item 3 end to end through `sweep`: Expert-Only
//! counted per ES iteration (`--set expert.counting=per-iteration`) and PPL
//! without exploration (`ppl-bvr-no-exploration`, `ppl-param-no-exploration`),
//! then `plot`; a resume with the other counting is refused, naming the key,
//! and `teach` refuses to ask a person the per-iteration ranking.

mod common;

use common::{ok, refused, short_scenario};
use std::path::Path;

const ALGORITHMS: &str = "expert-only,ppl-bvr-no-exploration,ppl-param-no-exploration";

/// `sweep` of the short maze into `out` (1 run × 4 calls), with `extra` flags.
fn sweep_args<'a>(scenario: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec![
        "sweep",
        scenario,
        "--algorithms",
        ALGORITHMS,
        "--runs",
        "1",
        "--queries",
        "4",
        "--jobs",
        "1",
        "--transport",
        "local",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    args
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn per_iteration_and_no_exploration_sweep_plot_and_refuse_the_other_counting() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 100);
    let scenario = scenario.to_str().unwrap();
    let out = tmp.path().join("sweep");
    let out_s = out.to_str().unwrap();
    let per_iteration = ["--set", "expert.counting=per-iteration"];
    ok(&sweep_args(scenario, out_s, &per_iteration));

    let run = out.join("expert-only/run-000");
    let counting = &json(&run.join("run.json"))["parameters"]["expert"]["counting"];
    assert_eq!(counting, "per-iteration", "run.json records the counting");
    let manifest = json(&out.join("expert-only/sweep.json"));
    assert_eq!(manifest["scenario"]["expert"]["counting"], "per-iteration");
    for alg in ["ppl-bvr-no-exploration", "ppl-param-no-exploration"] {
        let calls = std::fs::read_to_string(out.join(alg).join("run-000/calls.csv")).unwrap();
        let mut lines = calls.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let alpha = header.iter().position(|&h| h == "alpha").unwrap();
        let rows: Vec<&str> = lines.collect();
        assert_eq!(rows.len(), 4, "{alg}");
        for row in rows {
            let alpha: f64 = row.split(',').nth(alpha).unwrap().parse().unwrap();
            assert_eq!(alpha, 0.0, "{alg}: {row}");
        }
    }

    // Plot and summary know the new names.
    let picture = out.join("curves.svg");
    ok(&["plot", out_s, "-o", picture.to_str().unwrap()]);
    let summary = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    for alg in ALGORITHMS.split(',') {
        assert!(
            summary.lines().any(|l| l.starts_with(&format!("{alg},1,"))),
            "no {alg} row in\n{summary}"
        );
    }

    // The same command resumes (nothing left to do); the other counting is
    // another experiment, refused before anything runs.
    ok(&sweep_args(scenario, out_s, &per_iteration));
    let err = refused(&sweep_args(scenario, out_s, &[]));
    assert!(
        err.contains("expert.counting is \"per-iteration\" there, absent (the default)"),
        "{err}"
    );
    let err = refused(&sweep_args(
        scenario,
        out_s,
        &["--set", "expert.counting=per-candidate"],
    ));
    assert!(err.contains("expert.counting"), "{err}");
}

#[test]
fn teach_refuses_per_iteration_counting_for_expert_only() {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 100);
    let text = std::fs::read_to_string(&scenario).unwrap();
    std::fs::write(
        &scenario,
        format!("{text}\n[expert]\ncounting = \"per-iteration\"\n"),
    )
    .unwrap();
    let out = tmp.path().join("teach");
    let err = refused(&[
        "teach",
        scenario.to_str().unwrap(),
        "--algorithm",
        "expert-only",
        "--transport",
        "local",
        "--listen",
        "127.0.0.1:0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(err.contains("expert.counting = \"per-iteration\""), "{err}");
}
