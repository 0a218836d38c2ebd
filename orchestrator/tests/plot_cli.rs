//! `plot` on a made-up sweep directory: the picture and summary.csv appear
//! and hold the numbers of the runs.

use orchestrator::results::{RunSummary, SCHEMA_VERSION};
use std::path::Path;
use std::process::Command;

/// A finished robot run as `run` writes it (calls.csv as its bytes, so the
/// test also pins the column order plot reads), made before questions per
/// call were recorded.
fn write_run(dir: &Path, best: &[f64], goal: Option<usize>) {
    write_run_asked(dir, best, goal, None);
}

/// [`write_run`] recording `questions` asked per call.
fn write_run_asked(dir: &Path, best: &[f64], goal: Option<usize>, questions: Option<Vec<usize>>) {
    std::fs::create_dir_all(dir).unwrap();
    let mut csv = String::from(
        "call,true_return,best_so_far,alpha,sigma,bvr_states,robot_steps,fit_objective,pairs\n",
    );
    for (k, b) in best.iter().enumerate() {
        csv.push_str(&format!("{},{b},{b},1,0.3,10,100,,0\n", k + 1));
    }
    std::fs::write(dir.join("calls.csv"), csv).unwrap();
    RunSummary {
        schema_version: SCHEMA_VERSION,
        scenario_name: None,
        algorithm: "made-up".into(),
        seed: 1,
        expert_calls: best.len(),
        expert_calls_to_goal: goal,
        final_best_return: best.last().copied(),
        bvr_states: 10,
        robot_steps: 100,
        robot_steps_per_second: 1.0,
        wall_seconds: 1.0,
        rank_fits_at_pass_limit: 0,
        stopped_early: None,
        noise: None,
        questions_per_call: questions,
        files: orchestrator::results::integrity::checks(dir).unwrap(),
    }
    .write(dir)
    .unwrap();
}

/// `swarm-ppl plot DIR -o DIR/NAME EXTRA…`.
fn plot_with(d: &Path, name: &str, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("plot")
        .arg(d)
        .arg("-o")
        .arg(d.join(name))
        .args(extra)
        .output()
        .unwrap()
}

/// `swarm-ppl plot DIR -o DIR/NAME`, which must succeed.
fn plot(d: &Path, name: &str) {
    let out = plot_with(d, name, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn plot_writes_picture_and_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write_run(&d.join("expert-only/run-000"), &[0.0, 1.0, 2.0, 3.0], None);
    write_run(
        &d.join("expert-only/run-001"),
        &[0.0, 1.0, 2.0, 5.0],
        Some(4),
    );
    write_run(&d.join("ppl-bvr/run-000"), &[1.0, 4.0, 4.0, 4.0], Some(2));
    for name in ["curves.svg", "curves.png"] {
        plot(d, name);
        assert!(
            std::fs::metadata(d.join(name)).unwrap().len() > 1000,
            "{name} has content"
        );
    }
    let summary = std::fs::read_to_string(d.join("summary.csv")).unwrap();
    let eo = summary
        .lines()
        .find(|l| l.starts_with("expert-only,"))
        .unwrap();
    assert!(eo.starts_with("expert-only,2,1,4.000,0.000"), "{eo}");
    let ppl = summary.lines().find(|l| l.starts_with("ppl-bvr,")).unwrap();
    // level = min(4, 4) = 4: Expert-Only's mean reaches 4 at call 4, PPL at call 2.
    assert!(ppl.ends_with(",4.000,2.000"), "{ppl}");
}

#[test]
fn plot_of_an_empty_directory_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("plot")
        .arg(tmp.path())
        .args(["-o", "x.svg"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no finished runs"));
}

#[test]
fn plot_reads_riverswim_run_files() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let alg = d.join("novelty");
    std::fs::create_dir_all(&alg).unwrap();
    let runs = [
        "call,true_return,best_so_far,alpha,optimal_a,optimal_b\n1,-5,-5,,0,0\n2,10,10,,1,0\n3,2,10,,0,0\n",
        "call,true_return,best_so_far,alpha,optimal_a,optimal_b\n1,-5,-5,,0,0\n2,2,2,,0,0\n3,10,10,,1,0\n",
    ];
    for (k, csv) in runs.iter().enumerate() {
        std::fs::write(alg.join(format!("run-{k:03}.csv")), csv).unwrap();
    }
    plot(d, "curves.svg");
    let summary = std::fs::read_to_string(d.join("summary.csv")).unwrap();
    let row = summary.lines().find(|l| l.starts_with("novelty,")).unwrap();
    // First A-optimal calls 2 and 3: mean 2.5, sd 0.707.
    assert!(row.starts_with("novelty,2,2,2.500,0.707"), "{row}");
}

/// The published results (docs/results/, written by earlier versions, some
/// before summary.json had `rank_fits_at_pass_limit` or `stopped_early`)
/// read through the typed results and give the summary.csv committed
/// beside them.
#[test]
fn published_results_read_back_to_their_summary_csv() {
    use orchestrator::commands::plot::{read_sweep, summary_csv};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/results");
    let mut checked = 0;
    for entry in std::fs::read_dir(&root).unwrap() {
        let dir = entry.unwrap().path();
        let committed = dir.join("summary.csv");
        if !committed.is_file() {
            continue;
        }
        let sweep = read_sweep(&dir).unwrap_or_else(|e| panic!("{}: {e:#}", dir.display()));
        assert_eq!(
            summary_csv(&sweep),
            std::fs::read_to_string(&committed).unwrap(),
            "{}",
            dir.display()
        );
        checked += 1;
    }
    assert!(checked >= 2, "docs/results has its experiments");
}

/// `--x questions` draws runs against the questions they record
/// (summary.json's `questions_per_call`); summary.csv still counts calls.
/// A run without them (every published result, made before issue 28) is
/// refused, naming its summary.json and what to do; by calls it still
/// plots.
#[test]
fn plot_against_questions_draws_runs_that_record_them_and_refuses_the_others() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("new");
    let best = [0.0, 1.0, 2.0, 3.0];
    write_run_asked(
        &d.join("ppl-bvr/run-000"),
        &best,
        None,
        Some(vec![0, 1, 1, 1]),
    );
    write_run_asked(
        &d.join("expert-only/run-000"),
        &best,
        None,
        Some(vec![0, 1, 2, 3]),
    );
    plot(&d, "calls.svg");
    let by_calls = std::fs::read_to_string(d.join("summary.csv")).unwrap();
    std::fs::remove_file(d.join("summary.csv")).unwrap();
    let o = plot_with(&d, "questions.svg", &["--x", "questions"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata(d.join("questions.svg")).unwrap().len() > 1000);
    assert_eq!(
        std::fs::read_to_string(d.join("summary.csv")).unwrap(),
        by_calls
    );

    let old = tmp.path().join("old");
    write_run(&old.join("ppl-bvr/run-000"), &best, None);
    let published = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/results/maze");
    for dir in [old.clone(), published] {
        let o = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
            .arg("plot")
            .arg(&dir)
            .args(["--x", "questions", "-o"])
            .arg(tmp.path().join("refused.svg"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{}: refused", dir.display());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("summary.json") && err.contains("--x questions"),
            "{err}"
        );
        assert!(!tmp.path().join("refused.svg").exists());
    }
    let err = String::from_utf8_lossy(&plot_with(&old, "x.svg", &["--x", "questions"]).stderr)
        .to_string();
    assert!(
        err.contains(
            &old.join("ppl-bvr/run-000/summary.json")
                .display()
                .to_string()
        ),
        "{err}"
    );
    plot(&old, "calls.svg");
    let o = plot_with(&old, "x.svg", &["--x", "answers"]);
    assert_eq!(o.status.code(), Some(2), "an unknown axis is a usage error");
}
