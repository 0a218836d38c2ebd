//! The teach page's safety rules over plain HTTP: the token on every
//! request, answers as small valid POSTs, one pending comparison (a stale
//! answer or a second tab is refused), nothing served but the page.

mod teach_support;

use std::time::{Duration, Instant};
use teach_support::{http, scenario, Teach};

fn pending_id(t: &Teach) -> u64 {
    let t0 = Instant::now();
    loop {
        let (status, body) = http(
            t.port,
            "GET",
            "/api/state",
            &[("x-teach-token", &t.token)],
            b"",
        );
        assert_eq!(status, 200, "{body}");
        let v: serde_json::Value = serde_json::from_str(&body).unwrap();
        if let Some(id) = v["pending"]["id"].as_u64() {
            assert_eq!(v["status"], "waiting");
            return id;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no comparison came: {body}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn post(t: &Teach, token: Option<&str>, content_type: &str, body: &str) -> (u16, String) {
    let mut headers = vec![("content-type", content_type)];
    if let Some(tok) = token {
        headers.push(("x-teach-token", tok));
    }
    http(t.port, "POST", "/api/answer", &headers, body.as_bytes())
}

#[test]
fn the_page_refuses_what_it_must() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenario(tmp.path(), "maze.toml", 100, "insertion");
    let out = tmp.path().join("teach");
    let t = Teach::start(&sc, 2, 4, &out);
    let token = t.token.clone();
    let tok = Some(token.as_str());
    let json = "application/json";

    // The token, on every request.
    assert_eq!(http(t.port, "GET", "/", &[], b"").0, 401);
    assert_eq!(
        http(
            t.port,
            "GET",
            "/?token=0123456789abcdef0123456789abcdef",
            &[],
            b""
        )
        .0,
        403
    );
    assert_eq!(
        http(
            t.port,
            "GET",
            "/api/state",
            &[("x-teach-token", "nope")],
            b""
        )
        .0,
        403
    );
    let (status, page) = http(t.port, "GET", &format!("/?token={token}"), &[], b"");
    assert_eq!(status, 200);
    assert!(page.contains("Teach the robot") && page.contains("api/answer"));
    // Only the page's own things: no files, no listing.
    for path in [
        "/Cargo.toml",
        "/../Cargo.toml",
        "/app.js",
        "/api/",
        "/etc/passwd",
    ] {
        assert_eq!(
            http(t.port, "GET", path, &[], b"").0,
            401,
            "{path} without a token"
        );
        assert_eq!(
            http(t.port, "GET", path, &[("x-teach-token", &token)], b"").0,
            404,
            "{path}"
        );
    }

    let id = pending_id(&t);
    let good = format!("{{\"id\":{id},\"answer\":\"better\"}}");
    // Answers without or with a wrong token are not taken.
    assert_eq!(post(&t, None, json, &good).0, 401);
    assert_eq!(
        post(&t, Some("ffffffffffffffffffffffffffffffff"), json, &good).0,
        403
    );
    // Answers are POSTs.
    assert_eq!(
        http(
            t.port,
            "GET",
            "/api/answer",
            &[("x-teach-token", &token)],
            b""
        )
        .0,
        405
    );
    // Oversized, malformed, of the wrong type: 4xx, and the session lives on.
    let huge = format!(
        "{{\"id\":{id},\"answer\":\"better\",\"pad\":\"{}\"}}",
        "x".repeat(4096)
    );
    assert_eq!(post(&t, tok, json, &huge).0, 413);
    for bad in [
        "not json",
        "{\"id\":1}",
        "{\"id\":\"one\",\"answer\":\"better\"}",
        "{\"id\":1,\"answer\":\"much better\"}",
        "{\"id\":-1,\"answer\":\"better\"}",
        "{\"id\":1,\"answer\":\"better\",\"extra\":true}",
        "[]",
    ] {
        let (status, body) = post(&t, tok, json, bad);
        assert!((400..500).contains(&status), "{bad}: {status} {body}");
        assert!(body.contains("error"), "{bad}: {body}");
    }
    assert_eq!(post(&t, tok, "text/plain", &good).0, 415);
    // A stale answer (another id) is refused with a message.
    let stale = format!("{{\"id\":{},\"answer\":\"worse\"}}", id + 7);
    let (status, body) = post(&t, tok, json, &stale);
    assert_eq!(status, 409, "{body}");
    assert!(body.contains("no longer pending"), "{body}");
    // Still pending after all that.
    assert_eq!(pending_id(&t), id);
    // Two tabs answer the same comparison: the first wins, the second is refused.
    let (status, body) = post(&t, tok, json, &good);
    assert_eq!(status, 200, "{body}");
    let (status, body) = post(
        &t,
        tok,
        json,
        &format!("{{\"id\":{id},\"answer\":\"worse\"}}"),
    );
    assert_eq!(status, 409, "{body}");
    // The one answer taken is on disk, fsynced before it was acknowledged.
    let log = std::fs::read_to_string(out.join("answers.jsonl")).unwrap();
    let lines: Vec<&str> = log.lines().collect();
    assert_eq!(lines.len(), 2, "{log}");
    assert!(lines[0].starts_with("{\"run\":"), "{log}");
    let answer: serde_json::Value = serde_json::from_str(lines[1]).unwrap();
    assert_eq!(answer["answer"], "better");
    assert_eq!(answer["call"], 2);
    assert_eq!(answer["other"], 1);
}

#[test]
fn answers_of_another_run_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenario(tmp.path(), "maze.toml", 100, "insertion");
    let out = tmp.path().join("teach");
    {
        let t = Teach::start(&sc, 2, 4, &out);
        let id = pending_id(&t);
        let body = format!("{{\"id\":{id},\"answer\":\"same\"}}");
        let (status, _) = post(&t, Some(&t.token), "application/json", &body);
        assert_eq!(status, 200);
    }
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("teach")
        .arg(&sc)
        .args(["--seed", "3", "--queries", "4", "--transport", "local"])
        .args(["--listen", "127.0.0.1:0", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("answers.jsonl") && err.contains("seed"),
        "{err}"
    );
}

/// `teach ARGS`, run to its end (a refusal comes before any page is
/// served): its exit code and stderr.
fn teach_refused(
    sc: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
) -> (Option<i32>, String) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_swarm-ppl"))
        .arg("teach")
        .arg(sc)
        .args(["--seed", "2", "--queries", "4", "--transport", "local"])
        .args(["--listen", "127.0.0.1:0", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `--selection` is checked as `--protocol` is: an unknown name is a usage
/// error listing the accepted ones; the rule is part of the run the
/// answers belong to, so a session resumed with another one is refused,
/// naming the selection, as another protocol is.
#[test]
fn a_selection_is_checked_and_kept_like_a_protocol() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenario(tmp.path(), "maze.toml", 100, "versus-best");
    let out = tmp.path().join("teach");
    let (code, err) = teach_refused(&sc, &out, &["--selection", "greedy"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("unknown selection \"greedy\"; accepted: ppl, aeus, ensemble"),
        "{err}"
    );
    let (code, err) = teach_refused(&sc, &out, &["--protocol", "pairs"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("unknown protocol \"pairs\"; accepted: all-pairs, insertion, versus-best"),
        "{err}"
    );
    {
        let t = Teach::start_with(
            &sc,
            2,
            4,
            &out,
            &["--selection", "aeus"],
            std::process::Stdio::inherit(),
        );
        let id = pending_id(&t);
        let body = format!("{{\"id\":{id},\"answer\":\"same\"}}");
        let (status, _) = post(&t, Some(&t.token), "application/json", &body);
        assert_eq!(status, 200);
    }
    for other in [&["--selection", "ensemble"][..], &[]] {
        let (code, err) = teach_refused(&sc, &out, other);
        assert_eq!(code, Some(1), "{other:?}: {err}");
        assert!(
            err.contains("answers.jsonl") && err.contains("its selection differs"),
            "{other:?}: {err}"
        );
    }
}

/// `teach` waiting for an answer, sent `signal`: it ends cleanly with exit
/// 130 (README's "stopped by Ctrl-C or SIGTERM"), saying once how to
/// resume; the run has no end marker and its log only the header.
fn a_signal_ends_the_wait_for_an_answer_with_exit_130(signal: libc::c_int) {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenario(tmp.path(), "maze.toml", 100, "insertion");
    let out = tmp.path().join("teach");
    let log = tmp.path().join("stderr.log");
    let stderr = std::fs::File::create(&log).unwrap();
    let mut t = Teach::start_with_stderr(&sc, 2, 4, &out, stderr);
    pending_id(&t);
    // The waiting loop sees the shutdown flag the signal sets.
    let pid = t.child.id() as libc::pid_t;
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0);
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = t.child.try_wait().unwrap() {
            break s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "teach still waits after signal {signal}"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    // An orderly exit as an interrupt (was: 1), not death by signal.
    let said = std::fs::read_to_string(&log).unwrap();
    assert_eq!(status.code(), Some(130), "{status:?}: {said}");
    assert_eq!(
        said.matches("run the same command again to resume").count(),
        1,
        "{said}"
    );
    assert!(
        said.contains("teach stopped (shut down while call 2 question 1 waited for an answer)"),
        "{said}"
    );
    assert!(
        !out.join("summary.json").exists(),
        "an unfinished run has no end marker"
    );
    let log = std::fs::read_to_string(out.join("answers.jsonl")).unwrap();
    assert_eq!(log.lines().count(), 1, "only the header: {log}");
}

#[test]
fn sigterm_ends_the_wait_for_an_answer_with_exit_130() {
    a_signal_ends_the_wait_for_an_answer_with_exit_130(libc::SIGTERM);
}

#[test]
fn sigint_ends_the_wait_for_an_answer_with_exit_130() {
    a_signal_ends_the_wait_for_an_answer_with_exit_130(libc::SIGINT);
}
