//! `plot` on a made-up sweep directory: the picture and summary.csv appear
//! and hold the numbers of the runs.

use std::path::Path;
use std::process::Command;

fn write_run(dir: &Path, best: &[f64], goal: Option<usize>) {
    std::fs::create_dir_all(dir).unwrap();
    let mut csv = String::from(
        "call,true_return,best_so_far,alpha,sigma,bvr_states,robot_steps,fit_objective,pairs\n",
    );
    for (k, b) in best.iter().enumerate() {
        csv.push_str(&format!("{},{b},{b},1,0.3,10,100,,0\n", k + 1));
    }
    std::fs::write(dir.join("calls.csv"), csv).unwrap();
    std::fs::write(
        dir.join("summary.json"),
        serde_json::json!({ "expert_calls_to_goal": goal }).to_string(),
    )
    .unwrap();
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
        let out = Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
            .arg("plot")
            .arg(d)
            .arg("-o")
            .arg(d.join(name))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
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
