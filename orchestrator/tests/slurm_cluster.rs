//! docs/CLUSTER.md's Slurm walk-through on a real Slurm: a sharded sweep
//! submitted with `sbatch --array`, one task cancelled while it runs and
//! requeued, the shared directory merged; one shard run again; the same
//! sweep through node-local scratch, copied back and merged — each
//! compared with the unsharded sweep, file by file. The commands are the
//! document's, verbatim (the test checks that the document holds each).
//!
//! It needs a Slurm cluster that `sinfo` reaches (`.ci/run` starts one
//! with `scripts/slurm-local-cluster.sh`, on this host). Without one it
//! fails when `CI=true`, and says it is skipped otherwise.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

const RUNS: usize = 4;
const SHARDS: usize = 3;
/// Passed through `sbatch --export`, so separated by ':' (point 1).
const ALGORITHMS: &str = "ppl-bvr:expert-only";

/// docs/CLUSTER.md's commands, run as written by `bash -c` in a directory
/// that stands for the checkout (its `scripts` links to the real one).
const SUBMIT: &str = r#"job=$(sbatch --parsable --array=0-$((SHARDS - 1)) --export=ALL,SWEEP_OUT=$SHARED/maze,SWEEP_ALGORITHMS=$ALGORITHMS scripts/slurm-sweep.sh)"#;
const QUEUE: &str = r#"squeue -j "$job""#;
const CANCEL: &str = r#"scancel "${job}_1""#;
const REQUEUE: &str = r#"scontrol requeue "${job}_1""#;
const START_NOW: &str = r#"scontrol update JobId="${job}_1" StartTime=now"#;
const MERGE: &str = r#""$SWARM_PPL" merge "$SHARED/maze" --out "$SHARED/maze-checked""#;
const PLOT: &str = r#""$SWARM_PPL" plot "$SHARED/maze" -o "$SHARED/maze-curves.svg""#;
const RERUN: &str = r#"rerun=$(sbatch --parsable --export=ALL,SWEEP_OUT=$SHARED/maze,SWEEP_ALGORITHMS=$ALGORITHMS,SWEEP_SHARD=1,SWEEP_SHARDS=$SHARDS scripts/slurm-sweep.sh)"#;
const SCRATCH_SUBMIT: &str = r#"job=$(sbatch --parsable --array=0-$((SHARDS - 1)) --export=ALL,SWEEP_OUT=$SCRATCH/maze-shard-{shard},SWEEP_COPY_BACK=$SHARED/maze-shards,SWEEP_ALGORITHMS=$ALGORITHMS scripts/slurm-sweep.sh)"#;
const SCRATCH_MERGE: &str =
    r#""$SWARM_PPL" merge "$SHARED"/maze-shards/maze-shard-* --out "$SHARED/maze-merged""#;

/// Why no cluster can be used, if none can.
fn no_cluster() -> Option<String> {
    let sinfo = match Command::new("sinfo")
        .args(["-h", "-N", "-o", "%N %T"])
        .output()
    {
        Ok(o) => o,
        Err(e) => return Some(format!("cannot run sinfo ({e}): Slurm is not installed")),
    };
    let states = String::from_utf8_lossy(&sinfo.stdout).to_string();
    if !sinfo.status.success() {
        return Some(format!(
            "sinfo failed (SLURM_CONF={:?}): {}",
            std::env::var("SLURM_CONF").ok(),
            String::from_utf8_lossy(&sinfo.stderr).trim()
        ));
    }
    // The jobs read and write this host's /tmp: the cluster must be this
    // host alone (the single-node cluster of scripts/slurm-local-cluster.sh).
    let host = Command::new("hostname").arg("-s").output().ok();
    let host = host.map_or(String::new(), |h| {
        String::from_utf8_lossy(&h.stdout).trim().to_string()
    });
    let nodes: Vec<&str> = states
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    if nodes.iter().any(|n| *n != host) {
        return Some(format!(
            "the cluster's nodes {nodes:?} are not this host ({host:?}) alone; \
             the test's files live in this host's /tmp"
        ));
    }
    let up = ["idle", "mixed", "allocated"];
    if !states
        .lines()
        .any(|l| up.iter().any(|s| l.split_whitespace().nth(1) == Some(s)))
    {
        return Some(format!("no node is up: sinfo says {:?}", states.trim()));
    }
    None
}

/// The test's stand-in for the checkout, its shell variables, and its log.
struct Walk {
    dir: PathBuf,
    doc: String,
    env: Vec<(String, String)>,
    started: Instant,
}

impl Walk {
    /// Straight to stderr, past the test harness's capture: CI's log
    /// shows the job ids and states of a passing run too.
    fn say(&self, what: impl AsRef<str>) {
        use std::io::Write;
        let line = format!(
            "slurm_cluster [{:5.1} s] {}\n",
            self.started.elapsed().as_secs_f64(),
            what.as_ref()
        );
        let _ = std::io::stderr().write_all(line.as_bytes());
    }

    /// `bash -c COMMAND` as docs/CLUSTER.md writes it; `var`, when given,
    /// is the variable it sets, echoed back. Must succeed: its stdout.
    fn run(&self, command: &str, var: Option<&str>) -> String {
        assert!(
            self.doc.contains(command),
            "docs/CLUSTER.md does not hold the command the test runs:\n{command}"
        );
        let script = match var {
            Some(v) => format!("{command} && echo \"${v}\""),
            None => command.to_string(),
        };
        let out = self.bash(&script);
        assert!(
            out.status.success(),
            "{command}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        self.say(format!("$ {command}"));
        String::from_utf8(out.stdout).unwrap().trim().to_string()
    }

    fn bash(&self, script: &str) -> Output {
        let mut cmd = Command::new("bash");
        cmd.arg("-c").arg(script).current_dir(&self.dir);
        // Nothing of the caller's sweep settings leaks in.
        for (k, _) in std::env::vars() {
            if k.starts_with("SWEEP_") || k == "SWARM_PPL_IPC_DIR" {
                cmd.env_remove(k);
            }
        }
        cmd.envs(self.env.iter().map(|(k, v)| (k, v)));
        cmd.output().unwrap()
    }

    fn with(&mut self, name: &str, value: &str) {
        self.env.retain(|(k, _)| k != name);
        self.env.push((name.into(), value.into()));
    }
}

/// The jobs the test submitted: cancelled when it ends, passed or not.
struct Submitted(std::cell::RefCell<Vec<String>>);

impl Submitted {
    fn add(&self, id: &str) {
        self.0.borrow_mut().push(id.to_string());
    }
}

impl Drop for Submitted {
    fn drop(&mut self) {
        let ids = self.0.borrow();
        if !ids.is_empty() {
            // Finished jobs are not touched; running ones end.
            let _ = Command::new("scancel").args(ids.iter()).output();
        }
    }
}

/// One array task (or job) as `scontrol show job -o` describes it.
#[derive(Debug, Clone, PartialEq)]
struct Task {
    job_id: String,
    state: String,
    reason: String,
    restarts: String,
    exit_code: String,
}

fn field<'a>(line: &'a str, name: &str) -> &'a str {
    line.split_whitespace()
        .find_map(|kv| kv.strip_prefix(name).and_then(|v| v.strip_prefix('=')))
        .unwrap_or("")
}

/// The tasks of job `id` by array index (`-` for a job without array).
fn tasks(id: &str) -> BTreeMap<String, Task> {
    let out = Command::new("scontrol")
        .args(["show", "job", "-o", id])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "scontrol show job {id}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.starts_with("JobId="))
        .map(|l| {
            let index = match field(l, "ArrayTaskId") {
                "" => "-".to_string(),
                i => i.to_string(),
            };
            let task = Task {
                job_id: field(l, "JobId").into(),
                state: field(l, "JobState").into(),
                reason: field(l, "Reason").into(),
                restarts: field(l, "Restarts").into(),
                exit_code: field(l, "ExitCode").into(),
            };
            (index, task)
        })
        .collect()
}

/// Seconds since the epoch of Slurm's `YYYY-MM-DDTHH:MM:SS` (local time
/// zone; only differences are used).
fn seconds(t: &str) -> i64 {
    let n: Vec<i64> = t
        .split(['-', 'T', ':'])
        .map(|p| p.parse().unwrap_or_else(|_| panic!("a Slurm time: {t}")))
        .collect();
    let (y, m, d) = (n[0] - i64::from(n[1] <= 2), n[1], n[2]);
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * (m + if m > 2 { -3 } else { 9 }) + 2) / 5 + d - 1;
    let days = era * 146_097 + yoe * 365 + yoe / 4 - yoe / 100 + doy - 719_468;
    days * 86_400 + n[3] * 3600 + n[4] * 60 + n[5]
}

fn show_job(id: &str) -> String {
    let out = Command::new("scontrol")
        .args(["show", "job", "-o", id])
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout).to_string()
}

const DONE: [&str; 6] = [
    "COMPLETED",
    "FAILED",
    "CANCELLED",
    "TIMEOUT",
    "NODE_FAIL",
    "OUT_OF_MEMORY",
];

/// Poll job `id` until `until` holds of its tasks, printing every change.
fn watch(
    walk: &Walk,
    id: &str,
    limit: Duration,
    until: impl Fn(&BTreeMap<String, Task>) -> bool,
) -> BTreeMap<String, Task> {
    let deadline = Instant::now() + limit;
    let mut last = BTreeMap::new();
    loop {
        let now = tasks(id);
        if now != last {
            let states: Vec<String> = now
                .iter()
                .map(|(i, t)| {
                    format!(
                        "{id}_{i} (JobId {}) {} {}Restarts={} ExitCode={}",
                        t.job_id,
                        t.state,
                        if t.reason == "None" {
                            String::new()
                        } else {
                            format!("Reason={} ", t.reason)
                        },
                        t.restarts,
                        t.exit_code
                    )
                })
                .collect();
            walk.say(format!("job {id}: {}", states.join(", ")));
            last = now.clone();
        }
        if until(&now) {
            return now;
        }
        assert!(
            Instant::now() < deadline,
            "job {id} did not get there within {limit:?}:\n{}",
            show_job(id)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn all_done(tasks: &BTreeMap<String, Task>) -> bool {
    !tasks.is_empty() && tasks.values().all(|t| DONE.contains(&t.state.as_str()))
}

/// The pairs (algorithm, run) shard 1 of `SHARDS` makes, as directories.
fn share_of_shard_1() -> Vec<String> {
    use orchestrator::commands::shard::Shard;
    use swarm_ppl_shared::ppl::Algorithm;
    let algorithms = [Algorithm::PplBvr, Algorithm::ExpertOnly];
    let shard = Shard::new(1, SHARDS).unwrap();
    algorithms
        .iter()
        .flat_map(|&a| (0..RUNS).map(move |r| (a, r)))
        .filter(|&(a, r)| shard.owns(&algorithms, a, r))
        .map(|(a, r)| format!("{}/run-{r:03}", a.name()))
        .collect()
}

/// The last report (`{"out": …}`) a job's log holds.
fn report(log: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    let line = text
        .lines()
        .rev()
        .find(|l| l.starts_with("{\"out\""))
        .unwrap_or_else(|| panic!("{} holds no report:\n{text}", log.display()));
    serde_json::from_str(line).unwrap()
}

/// Every file under `root`, by relative path.
fn files(root: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, into: &mut BTreeMap<String, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(root, &path, into);
            } else {
                let rel = path.strip_prefix(root).unwrap().display().to_string();
                // Logs are not results (docs/RESULTS-FORMAT.md): a sweep
                // whose `auto` transport chose local writes no agent logs.
                if rel.contains("/agent-logs/") || rel.ends_with("/orchestrator.log") {
                    continue;
                }
                into.insert(rel, std::fs::read(&path).unwrap());
            }
        }
    }
    let mut into = BTreeMap::new();
    walk(root, root, &mut into);
    into
}

fn json_without(bytes: &[u8], path: &[&str]) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(bytes).unwrap();
    let (last, parents) = path.split_last().unwrap();
    let mut at = &mut v;
    for p in parents {
        at = &mut at[*p];
    }
    assert!(
        at.as_object_mut().unwrap().remove(*last).is_some(),
        "has {path:?}"
    );
    v
}

/// docs/CLUSTER.md's list of what is the same: calls.csv, archive.jsonl
/// and sweep.json byte for byte; run.json but for its command line;
/// telemetry.json but for where its feed was; summary.json but for its
/// wall times; timing.csv by its rows.
fn assert_same_sweep(walk: &Walk, merged: &Path, whole: &Path) {
    let (m, w) = (files(merged), files(whole));
    assert_eq!(
        m.keys().collect::<Vec<_>>(),
        w.keys().collect::<Vec<_>>(),
        "{}: the same files as the unsharded sweep",
        merged.display()
    );
    assert_eq!(
        m.len(),
        2 * (1 + RUNS * 6),
        "sweep.json + 6 files a run (logs left out)"
    );
    let mut bytes_same = 0;
    for (rel, bytes) in &m {
        let expected = &w[rel];
        let name = rel.rsplit('/').next().unwrap();
        match name {
            "calls.csv" | "archive.jsonl" | "sweep.json" => {
                assert!(bytes == expected, "{rel} differs from the unsharded sweep");
                bytes_same += 1;
            }
            "run.json" => {
                let cl = ["provenance", "command_line"];
                assert_eq!(
                    json_without(bytes, &cl),
                    json_without(expected, &cl),
                    "{rel}"
                );
            }
            "telemetry.json" => {
                let mut a: serde_json::Value = serde_json::from_slice(bytes).unwrap();
                let mut b: serde_json::Value = serde_json::from_slice(expected).unwrap();
                for v in [&mut a, &mut b] {
                    for f in ["domain", "prefix", "root", "run_dir"] {
                        assert!(v.as_object_mut().unwrap().remove(f).is_some(), "{rel}: {f}");
                    }
                }
                assert_eq!(a, b, "{rel}");
            }
            "summary.json" => {
                let strip = |b: &[u8]| {
                    let v = json_without(b, &["wall_seconds"]);
                    json_without(
                        serde_json::to_vec(&v).unwrap().as_slice(),
                        &["robot_steps_per_second"],
                    )
                };
                assert_eq!(strip(bytes), strip(expected), "{rel}");
            }
            "timing.csv" => {
                let rows = |b: &[u8]| String::from_utf8_lossy(b).lines().count();
                assert_eq!(rows(bytes), rows(expected), "{rel}: one row per call");
            }
            // What the run and its agents logged, with their domain's name.
            _ if rel.contains("/agent-logs/agent-") || rel.ends_with("/orchestrator.log") => {}
            _ => panic!("{rel}: a file docs/CLUSTER.md does not list"),
        }
    }
    walk.say(format!(
        "{} is the unsharded sweep: {bytes_same} calls.csv, archive.jsonl and sweep.json \
         byte for byte, the rest as docs/CLUSTER.md says",
        merged.display()
    ));
}

/// The agents of each task met under the task's own short directory in
/// /tmp, which is gone now (point 6).
fn assert_own_ipc_dirs(merged: &Path) {
    for (rel, bytes) in files(merged) {
        if rel.ends_with("telemetry.json") {
            let v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
            let root = Path::new(v["root"].as_str().unwrap());
            let own = root.parent().unwrap();
            assert!(
                own.to_str().unwrap().starts_with("/tmp/spp."),
                "{rel}: {root:?}"
            );
            assert!(
                !own.exists(),
                "{rel}: the task's IPC dir {own:?} is removed"
            );
        }
    }
}

#[test]
fn docs_cluster_walk_through_on_slurm_merges_into_the_unsharded_sweep() {
    if let Some(why) = no_cluster() {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!(
                "no Slurm cluster to test against: {why}. .ci/run starts one with \
                 scripts/slurm-local-cluster.sh (root, apt-get install slurm-wlm munge)"
            );
        }
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "slurm_cluster: skipped, no Slurm cluster: {why} \
             (start one with: eval \"$(sudo scripts/slurm-local-cluster.sh start)\")"
        );
        return;
    }
    let started = Instant::now();
    let tmp = tempfile::tempdir().unwrap();
    // Dropped before `tmp`: no job of the test outlives its directory.
    let submitted = Submitted(std::cell::RefCell::new(Vec::new()));
    let root = tmp.path();
    let checkout = root.join("checkout");
    std::fs::create_dir(&checkout).unwrap();
    std::os::unix::fs::symlink(
        common::repo_root().join("scripts"),
        checkout.join("scripts"),
    )
    .unwrap();
    let scenario = common::short_scenario(root, "two-robot.toml", 200);
    let (shared, scratch) = (root.join("shared"), root.join("scratch"));
    // Exported from the "submitting session" (sbatch's --export=ALL): a
    // runtime directory no agent can use, as on a node that is not the
    // login host (point 6). The script's own IPC directory wins.
    let foreign_runtime = root.join("login-session-runtime-dir");
    std::fs::write(&foreign_runtime, "not a directory").unwrap();
    let swarm_ppl = env!("CARGO_BIN_EXE_swarm-ppl");
    let env: Vec<(String, String)> = [
        ("SWARM_PPL", swarm_ppl.to_string()),
        ("SWEEP_SCENARIO", scenario.display().to_string()),
        ("SWEEP_RUNS", RUNS.to_string()),
        ("SWEEP_QUERIES", "3".into()),
        ("SWEEP_TRANSPORT", "processes".into()),
        ("SHARED", shared.display().to_string()),
        ("SCRATCH", scratch.display().to_string()),
        ("SHARDS", SHARDS.to_string()),
        ("ALGORITHMS", ALGORITHMS.into()),
        ("XDG_RUNTIME_DIR", foreign_runtime.display().to_string()),
        ("RUST_LOG", "info".into()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let mut walk = Walk {
        dir: checkout.clone(),
        doc: std::fs::read_to_string(common::repo_root().join("docs/CLUSTER.md")).unwrap(),
        env,
        started,
    };

    // The unsharded sweep, to compare with; its own IPC directory.
    let whole = root.join("whole");
    let ipc = root.join("ipc");
    std::fs::create_dir(&ipc).unwrap();
    let out = Command::new(swarm_ppl)
        .arg("sweep")
        .arg(&scenario)
        .args(["--algorithms", "ppl-bvr,expert-only", "--runs", "4"])
        .args(["--queries", "3", "--transport", "processes", "--jobs", "2"])
        .arg("--out")
        .arg(&whole)
        .env("SWARM_PPL_IPC_DIR", &ipc)
        .env_remove("XDG_RUNTIME_DIR")
        .env("RUST_LOG", "warn")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the unsharded sweep: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    walk.say("the unsharded sweep is done");

    // The array into one shared directory; task 1 cancelled while it runs.
    let job = walk.run(SUBMIT, Some("job"));
    submitted.add(&job);
    walk.with("job", &job);
    walk.say(format!("submitted array job {job}"));
    walk.say(walk.run(QUEUE, None));
    let shard_1 = share_of_shard_1();
    let maze = shared.join("maze");
    let begun =
        |pair: &String| maze.join(format!("{pair}.partial")).exists() || maze.join(pair).exists();
    let ended = |p: &String| maze.join(p).join("summary.json").is_file();
    // Cancelled once it has finished a run and begun the next.
    let before = watch(&walk, &job, Duration::from_secs(60), |t| {
        let state = t.get("1").map(|t| t.state.as_str());
        (state == Some("RUNNING")
            && shard_1.iter().any(ended)
            && shard_1.iter().any(|p| !ended(p) && begun(p)))
            || state.is_some_and(|s| DONE.contains(&s))
    });
    assert_eq!(
        before["1"].state, "RUNNING",
        "task 1 ended before it could be cancelled"
    );
    walk.run(CANCEL, None);
    let after_cancel = watch(&walk, &job, Duration::from_secs(30), |t| {
        t.get("1").is_some_and(|t| DONE.contains(&t.state.as_str()))
    });
    let finished: Vec<&String> = shard_1.iter().filter(|p| ended(p)).collect();
    walk.say(format!(
        "task 1 is {} with {} of its {} runs finished ({finished:?})",
        after_cancel["1"].state,
        finished.len(),
        shard_1.len()
    ));
    assert_eq!(after_cancel["1"].state, "CANCELLED", "task 1 was cancelled");

    walk.run(REQUEUE, None);
    let requeued = show_job(&format!("{job}_1"));
    let (submit, eligible) = (
        field(&requeued, "SubmitTime"),
        field(&requeued, "EligibleTime"),
    );
    let delay = seconds(eligible) - seconds(submit);
    walk.say(format!(
        "requeued: JobState={} Restarts={} SubmitTime={submit} EligibleTime={eligible} \
         (Slurm's requeue delay: {delay} s)",
        field(&requeued, "JobState"),
        field(&requeued, "Restarts")
    ));
    assert!(
        delay >= 60,
        "docs/CLUSTER.md says a requeued task waits ≈ 2 minutes: {delay} s"
    );
    walk.run(START_NOW, None);
    let done = watch(&walk, &job, Duration::from_secs(90), all_done);
    for (i, t) in &done {
        // A task that failed says why in its own log (swarm-ppl's error).
        let log = checkout.join(format!("slurm-sweep-{job}_{i}.log"));
        assert_eq!(
            (t.state.as_str(), t.exit_code.as_str()),
            ("COMPLETED", "0:0"),
            "task {i}: {t:?}; {}:\n{}",
            log.display(),
            std::fs::read_to_string(&log).unwrap_or_default()
        );
    }
    assert_eq!(done["1"].restarts, "1", "task 1 ran twice");
    let log = checkout.join(format!("slurm-sweep-{job}_1.log"));
    let again = report(&log);
    walk.say(format!("task 1 after its requeue: {again}"));
    assert_eq!(again["shard"], format!("1/{SHARDS}"));
    assert_eq!(
        again["runs_skipped"],
        finished.len(),
        "the requeued task keeps the runs it finished"
    );
    let log_text = std::fs::read_to_string(&log).unwrap();
    assert_eq!(
        log_text.matches("slurm-sweep: shard 1/3").count(),
        2,
        "--open-mode=append keeps both runs' logs:\n{log_text}"
    );

    walk.run(MERGE, None);
    let checked = shared.join("maze-checked");
    assert_same_sweep(&walk, &checked, &whole);
    assert_own_ipc_dirs(&checked);
    // `plot DIR -o PICTURE` writes its summary beside the picture, not
    // into DIR (issue 27; docs/CLUSTER.md point 9).
    walk.run(PLOT, None);
    assert!(shared.join("maze-curves.svg").is_file());
    assert!(
        shared.join("maze-curves.summary.csv").is_file(),
        "plot writes PICTURE.summary.csv beside the picture"
    );

    // Shard 1 again, as a job of its own: it finds its runs done.
    let rerun = walk.run(RERUN, Some("rerun"));
    submitted.add(&rerun);
    walk.say(format!("submitted job {rerun}: shard 1 again"));
    let done = watch(&walk, &rerun, Duration::from_secs(60), all_done);
    assert_eq!(done["-"].state, "COMPLETED", "{:?}", done["-"]);
    let again = report(&checkout.join(format!("slurm-sweep-{rerun}_4294967294.log")));
    assert_eq!(again["shard"], format!("1/{SHARDS}"));
    assert_eq!(again["runs_skipped"], shard_1.len(), "{again}");
    assert_eq!(again["runs_done"], 0, "{again}");

    // An array of one task is not "shard 1": refused (point 3).
    let one = walk.bash(
        "sbatch --parsable --array=1 --export=ALL,SWEEP_OUT=$SHARED/wrong scripts/slurm-sweep.sh",
    );
    assert!(
        one.status.success(),
        "{}",
        String::from_utf8_lossy(&one.stderr)
    );
    let one = String::from_utf8(one.stdout).unwrap().trim().to_string();
    submitted.add(&one);
    walk.say(format!(
        "submitted job {one}: --array=1 alone, to be refused"
    ));
    let done = watch(&walk, &one, Duration::from_secs(60), all_done);
    assert_eq!(done["1"].state, "FAILED");
    assert_eq!(done["1"].exit_code, "2:0");
    // --requeue or not, a task that failed stays so (point 2).
    std::thread::sleep(Duration::from_secs(2));
    let later = tasks(&one);
    assert_eq!(
        (later["1"].state.as_str(), later["1"].restarts.as_str()),
        ("FAILED", "0"),
        "{:?}",
        later["1"]
    );
    walk.say(format!("job {one}_1 stays FAILED, Restarts=0"));
    let log = std::fs::read_to_string(checkout.join(format!("slurm-sweep-{one}_1.log"))).unwrap();
    assert!(log.contains("an array of one task"), "{log}");
    assert!(!shared.join("wrong").exists());

    // Node-local scratch, copied back, merged.
    let job = walk.run(SCRATCH_SUBMIT, Some("job"));
    submitted.add(&job);
    walk.with("job", &job);
    walk.say(format!("submitted array job {job} (scratch)"));
    let done = watch(&walk, &job, Duration::from_secs(90), all_done);
    for (i, t) in &done {
        assert_eq!(t.state, "COMPLETED", "task {i}: {t:?}");
    }
    let copies: Vec<String> = std::fs::read_dir(shared.join("maze-shards"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    assert_eq!(copies, ["maze-shard-0", "maze-shard-1", "maze-shard-2"]);
    let left: Vec<_> = std::fs::read_dir(&scratch)
        .map(|d| d.map(|e| e.unwrap().file_name()).collect())
        .unwrap_or_default();
    assert!(left.is_empty(), "scratch is emptied: {left:?}");
    walk.run(SCRATCH_MERGE, None);
    let merged = shared.join("maze-merged");
    assert_same_sweep(&walk, &merged, &whole);
    assert_own_ipc_dirs(&merged);
    let elapsed = started.elapsed();
    walk.say(format!("done in {:.1} s", elapsed.as_secs_f64()));
    assert!(
        elapsed < Duration::from_secs(180),
        "the Slurm walk-through stays under 3 minutes: {elapsed:?}"
    );
}
