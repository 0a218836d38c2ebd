//! Every results type, written the way the run writes it and read back the
//! way plot/render read it: what comes back equals what went in. Also pins
//! the CSV spelling of floats and empty cells that calls.csv has always had.

use orchestrator::results::{
    read_archive, read_calls, read_riverswim_calls, read_timing, riverswim_csv, Archived,
    CallRecord, RiverSwimCallRecord, RunFiles, RunInfo, RunSummary, TimingRecord, SCHEMA_VERSION,
};
use swarm_ppl_shared::bvr::Mu;
use swarm_ppl_shared::expert::Outcome;
use swarm_ppl_shared::ppl;
use swarm_ppl_shared::riverswim::experiment;
use swarm_ppl_shared::teacher::Protocol;

fn info() -> RunInfo {
    RunInfo::new(7, "ppl-bvr", 3, "two-robot", "name = \"x\"\n", 2)
}

fn summary(best: Option<f64>) -> RunSummary {
    RunSummary {
        schema_version: SCHEMA_VERSION,
        scenario_name: None,
        algorithm: "ppl-bvr".into(),
        seed: 7,
        expert_calls: 2,
        expert_calls_to_goal: Some(2),
        final_best_return: best,
        bvr_states: 12,
        robot_steps: 3400,
        robot_steps_per_second: 1234.5,
        wall_seconds: 2.75,
        rank_fits_at_pass_limit: 1,
        stopped_early: Some("the ES diverged".into()),
        noise: None,
        questions_per_call: None,
        files: Default::default(),
    }
}

/// Learner records whose floats need care in CSV: integral values (which
/// `ryu` would spell `1.0`), large and tiny ones, and missing α/objective.
fn learner_records() -> Vec<ppl::CallRecord> {
    let r = |call: usize, ret: f64, alpha: Option<f64>, objective: Option<f64>| ppl::CallRecord {
        call,
        true_return: ret,
        best_so_far: ret.max(1.0),
        alpha,
        sigma: 0.1 + 0.2,
        bvr_states: 40 * call as u64,
        robot_steps: 1000 * call as u64,
        fit_objective: objective,
        pairs: call - 1,
        fit_at_pass_limit: false,
        wall_seconds: 0.5 * call as f64,
        fit_seconds: 1e-7,
    };
    vec![
        r(1, -125.0, None, None),
        r(2, 1e20, Some(1.5), Some(3.25e-9)),
        r(3, 0.1, Some(0.681792830507429), Some(12.0)),
    ]
}

fn shown(call: usize) -> Archived {
    Archived {
        call,
        theta: vec![0.25, -1.0, 1e-300],
        episode: 40 + call as u64,
        mu: vec![
            Mu::from_entries(vec![(0, 0.5), (3, 0.5)]),
            Mu::from_entries(vec![(1, 1.0)]),
        ],
        outcome: Outcome::Reach {
            arrival: (call > 1).then_some(17),
            min_distance: 0.0,
            horizon: 300,
            myopic: None,
        },
        true_return: 283.0,
    }
}

#[test]
fn run_info_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    info().write(dir.path()).unwrap();
    let back = RunInfo::read(dir.path()).unwrap();
    assert_eq!(back, info());
    assert_eq!(back.schema_version, SCHEMA_VERSION);
}

#[test]
fn run_info_keeps_its_protocol_and_an_older_file_reads_as_all_pairs() {
    let dir = tempfile::tempdir().unwrap();
    let taught = RunInfo {
        protocol: Protocol::Insertion,
        ..info()
    };
    taught.write(dir.path()).unwrap();
    assert_eq!(RunInfo::read(dir.path()).unwrap(), taught);
    // A run.json written before protocols existed has no such field.
    let mut old: serde_json::Value =
        serde_json::from_slice(&std::fs::read(RunInfo::path(dir.path())).unwrap()).unwrap();
    assert!(old.as_object_mut().unwrap().remove("protocol").is_some());
    std::fs::write(RunInfo::path(dir.path()), old.to_string()).unwrap();
    assert_eq!(
        RunInfo::read(dir.path()).unwrap().protocol,
        Protocol::AllPairs
    );
}

/// The selection rule a run used is read from `parameters` (where a
/// `teach --selection` is too): left out there at its default; unknown
/// for a file without `parameters`.
#[test]
fn run_info_says_the_selection_its_parameters_record() {
    use swarm_ppl_shared::ppl::Selection;
    let with = |parameters: serde_json::Value| RunInfo {
        parameters: Some(parameters),
        ..info()
    };
    let aeus = with(serde_json::json!({ "learning": { "selection": "aeus" } }));
    assert_eq!(aeus.selection(), Some(Selection::Aeus));
    let default = with(serde_json::json!({ "learning": { "epsilon": 0.45 } }));
    assert_eq!(default.selection(), Some(Selection::Ppl));
    assert_eq!(
        info().selection(),
        None,
        "no parameters: the scenario text says"
    );
}

#[test]
fn run_summary_round_trips_with_and_without_a_best_return() {
    let dir = tempfile::tempdir().unwrap();
    for best in [Some(283.0), None] {
        summary(best).write(dir.path()).unwrap();
        assert_eq!(RunSummary::read(dir.path()).unwrap(), summary(best));
    }
    assert!(RunSummary::exists(dir.path()));
}

#[test]
fn run_files_round_trip_calls_timing_and_archive() {
    let dir = tempfile::tempdir().unwrap();
    let records = learner_records();
    let mut files = RunFiles::create(dir.path(), &info()).unwrap();
    for r in &records {
        files.record(r, &shown(r.call)).unwrap();
    }
    let given = RunSummary {
        expert_calls: records.len(),
        ..summary(Some(1e20))
    };
    let written = files.finish(given.clone()).unwrap();

    let calls = read_calls(&dir.path().join("calls.csv")).unwrap();
    let want: Vec<CallRecord> = records.iter().map(CallRecord::from).collect();
    assert_eq!(calls, want);
    let timing = read_timing(&dir.path().join("timing.csv")).unwrap();
    let want: Vec<TimingRecord> = records.iter().map(TimingRecord::from).collect();
    assert_eq!(timing, want);
    let archive = read_archive(&dir.path().join("archive.jsonl")).unwrap();
    assert_eq!(archive, (1..=3).map(shown).collect::<Vec<_>>());
    assert_eq!(RunInfo::read(dir.path()).unwrap(), info());
    // summary.json is the one given, with the checksums of the files.
    assert_eq!(RunSummary::read(dir.path()).unwrap(), written);
    assert_eq!(
        RunSummary {
            files: Default::default(),
            ..written.clone()
        },
        given
    );
    let names: Vec<&str> = written.files.keys().map(String::as_str).collect();
    assert_eq!(names, ["archive.jsonl", "calls.csv"]);
    assert_eq!(written.files["calls.csv"].lines, 1 + records.len() as u64);
    orchestrator::results::verify(dir.path(), orchestrator::results::Need::Whole).unwrap();
}

#[test]
fn calls_csv_spells_floats_as_display_and_missing_values_as_empty_cells() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = RunFiles::create(dir.path(), &info()).unwrap();
    for r in &learner_records() {
        files.record(r, &shown(r.call)).unwrap();
    }
    let text = std::fs::read_to_string(dir.path().join("calls.csv")).unwrap();
    let want = format!(
        "{}\n1,-125,1,,{s},40,1000,,0\n2,100000000000000000000,100000000000000000000,1.5,{s},80,2000,0.00000000325,1\n3,0.1,1,0.681792830507429,{s},120,3000,12,2\n",
        CallRecord::HEADER.join(","),
        s = 0.1 + 0.2
    );
    assert_eq!(text, want);
}

/// The questions asked per call (issue 28) round-trip; a summary.json
/// written before they were recorded reads with them absent, and one
/// without them is written without the key (so such a file stays as it
/// was).
#[test]
fn run_summary_keeps_its_questions_and_an_older_file_reads_without_them() {
    let dir = tempfile::tempdir().unwrap();
    let asked = RunSummary {
        questions_per_call: Some(vec![0, 1, 1]),
        ..summary(Some(1.0))
    };
    asked.write(dir.path()).unwrap();
    assert_eq!(RunSummary::read(dir.path()).unwrap(), asked);
    let path = RunSummary::path(dir.path());
    let mut old: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(old["questions_per_call"], serde_json::json!([0, 1, 1]));
    assert!(old
        .as_object_mut()
        .unwrap()
        .remove("questions_per_call")
        .is_some());
    std::fs::write(&path, old.to_string()).unwrap();
    assert_eq!(
        RunSummary::read(dir.path()).unwrap().questions_per_call,
        None
    );
    summary(None).write(dir.path()).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(!text.contains("questions_per_call"), "{text}");
}

#[test]
fn an_empty_run_still_has_its_headers() {
    let dir = tempfile::tempdir().unwrap();
    drop(RunFiles::create(dir.path(), &info()).unwrap());
    assert!(read_calls(&dir.path().join("calls.csv"))
        .unwrap()
        .is_empty());
    assert!(read_timing(&dir.path().join("timing.csv"))
        .unwrap()
        .is_empty());
}

#[test]
fn riverswim_rows_round_trip() {
    let c = |call: usize, alpha: Option<f64>, a: bool, b: bool| experiment::CallRecord {
        call,
        bvr: 3 * call,
        true_return: -5.0 + call as f64,
        best_so_far: 10.0,
        alpha,
        optimal_a: a,
        optimal_b: b,
    };
    let record = experiment::RunRecord {
        seed: 9,
        calls: vec![
            c(1, None, false, false),
            c(2, Some(1.5), true, false),
            c(3, Some(2.25), true, true),
        ],
    };
    let bytes = riverswim_csv(&record).unwrap();
    assert_eq!(
        String::from_utf8(bytes.clone()).unwrap(),
        "call,true_return,best_so_far,alpha,optimal_a,optimal_b\n1,-4,10,,0,0\n2,-3,10,1.5,1,0\n3,-2,10,2.25,1,1\n"
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run-000.csv");
    std::fs::write(&path, bytes).unwrap();
    let back = read_riverswim_calls(&path).unwrap();
    let want: Vec<RiverSwimCallRecord> =
        record.calls.iter().map(RiverSwimCallRecord::from).collect();
    assert_eq!(back, want);
}

#[test]
fn a_newer_schema_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let mut newer = info();
    newer.schema_version = SCHEMA_VERSION + 1;
    newer.write(dir.path()).unwrap();
    let e = format!("{:#}", RunInfo::read(dir.path()).unwrap_err());
    assert!(
        e.contains("run.json") && e.contains("schema_version"),
        "{e}"
    );
}

#[test]
fn a_file_from_before_the_schema_version_reads_as_version_0() {
    let dir = tempfile::tempdir().unwrap();
    let mut v = serde_json::to_value(info()).unwrap();
    v.as_object_mut().unwrap().remove("schema_version");
    std::fs::write(dir.path().join("run.json"), v.to_string()).unwrap();
    assert_eq!(RunInfo::read(dir.path()).unwrap().schema_version, 0);
}

#[test]
fn a_malformed_row_names_the_file_and_row() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("calls.csv");
    std::fs::write(
        &path,
        format!("{}\n1,x,1,,0.3,1,1,,0\n", CallRecord::HEADER.join(",")),
    )
    .unwrap();
    let e = format!("{:#}", read_calls(&path).unwrap_err());
    assert!(e.contains("calls.csv: row 2"), "{e}");
}

#[test]
fn timing_csv_names_its_units_and_its_old_header_still_reads() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = RunFiles::create(dir.path(), &info()).unwrap();
    for r in &learner_records() {
        files.record(r, &shown(r.call)).unwrap();
    }
    let path = dir.path().join("timing.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        text.lines().next(),
        Some("call,wall_seconds_cumulative,fit_seconds")
    );
    let now = read_timing(&path).unwrap();
    assert_eq!(now[2].wall_seconds, 1.5);
    // Schema 2 and before: the same column as `wall_seconds`.
    let old = dir.path().join("old-timing.csv");
    std::fs::write(
        &old,
        text.replacen("wall_seconds_cumulative", "wall_seconds", 1),
    )
    .unwrap();
    assert_eq!(read_timing(&old).unwrap(), now);
}
