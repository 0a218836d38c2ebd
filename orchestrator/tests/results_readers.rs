//! One rule for an unfinished or damaged run (issue 27), held by every
//! reader (`plot`, `export`, `render --run`), the sweep's resume and
//! `merge`: a run without its `summary.json`, a `.partial` run, a run
//! replaced by a copy of another (its seed is not the one the sweep's seed
//! and its index give) and a run beyond the sweep's runs are refused,
//! naming the run; `--skip-unfinished` leaves them out and names each.
//! Also `sweep --jobs 0`, `plot`'s `summary.csv` kept out of its input, and
//! `--out` naming a file.

mod common;

use common::{short_scenario, swarm_ppl};
use std::path::{Path, PathBuf};
use std::process::Output;

/// A four-run Expert-Only sweep of the short maze into `out`, with `extra`.
fn sweep(scenario: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "sweep",
        scenario.to_str().unwrap(),
        "--algorithms",
        "expert-only",
        "--runs",
        "4",
        "--queries",
        "2",
        "--jobs",
        "1",
        "--transport",
        "local",
        "--no-telemetry",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    swarm_ppl(&args)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(what: &str, o: Output) -> Output {
    assert!(o.status.success(), "{what}: {}", stderr(&o));
    o
}

fn refused(what: &str, o: Output) -> String {
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{what} is refused: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// A finished sweep in a fresh temporary directory: (tmp, its --out).
fn made() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 150);
    let out = tmp.path().join("s");
    ok("the sweep", sweep(&scenario, &out, &[]));
    (tmp, scenario, out)
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `plot`, `export` and `render --run` of `dir` with `extra`.
fn readers(dir: &Path, tmp: &Path, extra: &[&str]) -> Vec<(&'static str, Output)> {
    let png = tmp.join("x.png");
    let csv = tmp.join("x.csv");
    let svg = tmp.join("r.svg");
    let with = |args: &[&str]| {
        let all: Vec<&str> = args.iter().chain(extra).copied().collect();
        swarm_ppl(&all)
    };
    vec![
        ("plot", with(&["plot", s(dir), "-o", s(&png)])),
        ("export", with(&["export", s(dir), "-o", s(&csv)])),
        (
            "render --run",
            with(&["render", "--run", s(dir), "-o", s(&svg)]),
        ),
    ]
}

#[test]
fn a_run_without_its_summary_is_refused_by_every_reader_unless_skipped_by_name() {
    // Before (1d14f91): plot, export and render left run-001 out, exit 0,
    // nothing on stderr, while the resume called it broken.
    let (tmp, _, out) = made();
    let alg = out.join("expert-only");
    let run_1 = alg.join("run-001");
    std::fs::remove_file(run_1.join("summary.json")).unwrap();
    for (what, o) in readers(&alg, tmp.path(), &[]) {
        let err = refused(what, o);
        assert!(
            err.contains(&run_1.join("summary.json").display().to_string())
                && err.contains("is missing")
                && err.contains("--skip-unfinished"),
            "{what} names the run, what is missing and the flag: {err}"
        );
    }
    // A sweep in progress: its .partial run is refused the same way.
    copy_dir(&alg.join("run-002"), &alg.join("run-003.partial"));
    let err = refused("plot", readers(&alg, tmp.path(), &[]).remove(0).1);
    assert!(err.contains("run-003.partial is unfinished"), "{err}");
    assert!(err.contains("2 runs are unfinished or damaged"), "{err}");
    for (what, o) in readers(&alg, tmp.path(), &["--skip-unfinished"]) {
        let o = ok(what, o);
        let err = stderr(&o);
        assert!(
            err.contains("left out 2 unfinished or damaged runs")
                && err.contains("run-001")
                && err.contains("run-003.partial"),
            "{what} says how many it skipped and which: {err}"
        );
    }
    let csv = std::fs::read_to_string(tmp.path().join("x.csv")).unwrap();
    assert!(
        !csv.contains(",expert-only,1,") && csv.contains(",expert-only,2,"),
        "run 1 left out: {csv}"
    );
}

#[test]
fn a_run_replaced_by_a_copy_of_another_is_refused_naming_both_seeds() {
    // Before: the resume skipped it (skipped=4), merge and export took it.
    let (tmp, scenario, out) = made();
    let alg = out.join("expert-only");
    let run_2 = alg.join("run-002");
    std::fs::remove_dir_all(&run_2).unwrap();
    copy_dir(&alg.join("run-000"), &run_2);
    let summary = |run: &str| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(alg.join(run).join("summary.json")).unwrap()).unwrap()
    };
    let found = summary("run-000")["seed"].as_u64().unwrap();
    let seeds_named = |what: &str, err: &str| {
        assert!(
            err.contains("run-002") && err.contains(&format!("records seed {found}")),
            "{what} names the run and the seed found: {err}"
        );
        assert!(err.contains("run 2 of its sweep"), "{what}: {err}");
    };
    seeds_named("resume", &refused("resume", sweep(&scenario, &out, &[])));
    for (what, o) in readers(&alg, tmp.path(), &[]) {
        seeds_named(what, &refused(what, o));
    }
    let merged = tmp.path().join("m");
    let err = refused("merge", swarm_ppl(&["merge", s(&out), "--out", s(&merged)]));
    seeds_named("merge", &err);
    // --repair moves the copy aside and makes run 2 again, with its own seed.
    ok("repair", sweep(&scenario, &out, &["--repair"]));
    assert!(alg.join("run-002.broken-1").is_dir());
    assert_ne!(summary("run-002")["seed"], summary("run-000")["seed"]);
    ok("export", swarm_ppl(&["export", s(&out), "-o", "-"]));
}

#[test]
fn a_run_beyond_the_sweeps_runs_is_refused_by_readers_and_the_resume() {
    // Before: plot counted run-009 of 4, the resume passed over it.
    let (tmp, scenario, out) = made();
    let alg = out.join("expert-only");
    copy_dir(&alg.join("run-000"), &alg.join("run-009"));
    let named = |what: &str, err: &str| {
        assert!(
            err.contains("run-009 is run 9, beyond the 4 runs its sweep.json records"),
            "{what}: {err}"
        );
    };
    for (what, o) in readers(&out, tmp.path(), &[]) {
        named(what, &refused(what, o));
    }
    named("resume", &refused("resume", sweep(&scenario, &out, &[])));
    let o = ok(
        "plot --skip-unfinished",
        swarm_ppl(&[
            "plot",
            s(&out),
            "-o",
            s(&tmp.path().join("x.png")),
            "--skip-unfinished",
        ]),
    );
    assert!(stderr(&o).contains("left out 1"), "{}", stderr(&o));
    let summary = std::fs::read_to_string(tmp.path().join("x.summary.csv")).unwrap();
    assert!(summary.contains("expert-only,4,"), "{summary}");
    ok("repair", sweep(&scenario, &out, &["--repair"]));
    assert!(alg.join("run-009.broken-1").is_dir() && !alg.join("run-009").exists());
}

#[test]
fn sweep_jobs_0_is_refused_with_the_accepted_range() {
    // Before: taken silently as 1.
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 150);
    let out = tmp.path().join("s");
    let o = swarm_ppl(&[
        "sweep",
        s(&scenario),
        "--algorithms",
        "expert-only",
        "--jobs",
        "0",
        "--out",
        s(&out),
    ]);
    // A usage error: clap's exit code 2.
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("1 or more"), "{err}");
    assert!(!tmp.path().join("s").exists(), "nothing written");
}

#[test]
fn plot_writes_its_summary_beside_the_picture_not_into_its_input() {
    // Before: `plot DIR -o elsewhere` wrote DIR/summary.csv, so a
    // read-only results directory could not be plotted.
    let (tmp, _, out) = made();
    let picture = tmp.path().join("pics").join("curves.png");
    std::fs::create_dir_all(picture.parent().unwrap()).unwrap();
    ok("plot", swarm_ppl(&["plot", s(&out), "-o", s(&picture)]));
    assert!(!out.join("summary.csv").exists(), "the input is left alone");
    assert!(tmp.path().join("pics/curves.summary.csv").is_file());
    // The picture inside the directory plotted: DIR/summary.csv, as the
    // published results have it.
    ok(
        "plot",
        swarm_ppl(&["plot", s(&out), "-o", s(&out.join("curves.png"))]),
    );
    assert!(out.join("summary.csv").is_file());
}

#[test]
fn an_out_naming_a_file_is_named_with_what_to_do() {
    // Before: "File exists (os error 17)".
    let tmp = tempfile::tempdir().unwrap();
    let scenario = short_scenario(tmp.path(), "maze.toml", 150);
    let file = tmp.path().join("a-file");
    std::fs::write(&file, "x").unwrap();
    let err = refused("sweep --out FILE", sweep(&scenario, &file, &[]));
    assert!(
        err.contains(&format!("{}: a file, not a directory", file.display()))
            && err.contains("give --out a directory"),
        "{err}"
    );
}
