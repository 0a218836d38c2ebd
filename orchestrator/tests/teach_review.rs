//! `teach --review DIR` on a scripted run: the page gets every comparison
//! the protocol asked, each demonstration replayed to exactly the outcome
//! the expert judged, with the scripted expert's answer.

mod teach_support;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use swarm_ppl_shared::expert::{Outcome, MAZE_TIE};
use swarm_ppl_shared::teacher::Answer;
use teach_support::{http, scenario, scripted_run};

#[test]
fn review_replays_every_comparison_of_a_scripted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenario(tmp.path(), "maze.toml", 150, "insertion");
    let run = tmp.path().join("run");
    let queries = 8;
    scripted_run(&sc, 9, queries, &run);
    let mut child = Reaped(
        Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
            .args(["teach", "--listen", "127.0.0.1:0", "--review"])
            .arg(&run)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let line = BufReader::new(child.0.stdout.take().unwrap())
        .lines()
        .next()
        .unwrap()
        .unwrap();
    let url = &line[line.find("http://").unwrap()..];
    let port: u16 = url["http://127.0.0.1:".len()..]
        .split('/')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let token = &url[url.find("token=").unwrap() + 6..];
    let state = |item: usize| -> serde_json::Value {
        let (status, body) = http(
            port,
            "GET",
            &format!("/api/state?item={item}&token={token}"),
            &[],
            b"",
        );
        assert_eq!(status, 200, "{body}");
        serde_json::from_str(&body).unwrap()
    };
    let first = state(0);
    assert_eq!(first["mode"], "review");
    let count = first["review"]["count"].as_u64().unwrap() as usize;
    let mut per_call = vec![0usize; queries + 1];
    for item in 0..count {
        let v = state(item);
        let p = &v["pending"];
        for side in ["new", "other"] {
            assert_eq!(
                p[side]["replay_matches"], true,
                "item {item} {side}: replay ≠ recorded"
            );
            assert_eq!(
                p[side]["paths"][0].as_array().unwrap().len(),
                151,
                "H + 1 poses"
            );
        }
        let new: Outcome = serde_json::from_value(p["new"]["outcome"].clone()).unwrap();
        let other: Outcome = serde_json::from_value(p["other"]["outcome"].clone()).unwrap();
        let answer: Answer = serde_json::from_value(p["answer"].clone()).unwrap();
        assert_eq!(
            answer,
            Answer::from_ordering(MAZE_TIE.compare(&new, &other))
        );
        per_call[p["call"].as_u64().unwrap() as usize] += 1;
    }
    // Binary insertion: at most ⌈log₂(t)⌉ questions at call t (t − 1 tiers at most).
    for (call, &n) in per_call.iter().enumerate().skip(1) {
        let tiers = call - 1;
        let bound = (usize::BITS - tiers.leading_zeros()) as usize;
        assert!(n <= bound, "call {call}: {n} questions > {bound}");
        assert!(call == 1 || n >= 1, "call {call} asked nothing");
    }
    assert_eq!(
        http(
            port,
            "GET",
            &format!("/api/state?item={count}&token={token}"),
            &[],
            b""
        )
        .0,
        404
    );
    let (status, _) = http(
        port,
        "POST",
        "/api/answer",
        &[
            ("x-teach-token", token),
            ("content-type", "application/json"),
        ],
        b"{\"id\":0,\"answer\":\"better\"}",
    );
    assert_eq!(status, 409, "a review takes no answers");
}

/// The review server, killed however the test ends.
struct Reaped(std::process::Child);

impl Drop for Reaped {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}
