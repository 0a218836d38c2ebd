//! A real headless browser (Debian's chromium + chromedriver, driven over
//! WebDriver by fantoccini) answers the teach page as the scripted expert
//! would — reading each comparison's outcomes from the page, deciding in
//! the test, answering by keyboard or click — and the taught run must be
//! byte-identical to the scripted run with the same seed and protocol
//! (insertion; and versus-best with the aeus rule, chosen by `teach`'s
//! flags against `run --set`).
//! What a person sees is checked on the way: the α each comparison is
//! labelled with (the same in teaching and review, equal to calls.csv),
//! "finished" after the last answer, the shortcuts after the speed control
//! was used, a refusal that stays, the start and whole path drawn, the
//! answers in view at 1400×1000, the review page's own title.
//! If chromium cannot run, these tests fail: they do not skip.

mod teach_support;

use fantoccini::actions::{InputSource, KeyAction, KeyActions};
use fantoccini::key::Key;
use fantoccini::{Client, ClientBuilder, Locator};
use orchestrator::teach::view::better_means;
use std::collections::BTreeMap;
use std::net::TcpListener;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use swarm_ppl_shared::expert::{Expert, Outcome};
use swarm_ppl_shared::scenario::Task;
use teach_support::{assert_same_run, http, scenario, scripted_run, scripted_run_with, Teach};

const CHROMEDRIVER: &str = "chromedriver";
const CHROMIUM: &str = "/usr/bin/chromium";
const LIMIT: Duration = Duration::from_secs(300);

/// chromedriver on a free loopback port, and a fresh browser profile.
struct Driver {
    child: Child,
    port: u16,
    profile: tempfile::TempDir,
}

impl Driver {
    fn start() -> Driver {
        let port = TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let child = Command::new(CHROMEDRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| {
                panic!(
                    "cannot start {CHROMEDRIVER} ({e}): install chromium and chromium-driver \
                     (apt-get install -y chromium chromium-driver; .ci/run does)"
                )
            });
        let t0 = Instant::now();
        while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(
                t0.elapsed() < Duration::from_secs(20),
                "chromedriver did not listen"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        Driver {
            child,
            port,
            profile: tempfile::tempdir().unwrap(),
        }
    }

    async fn browser(&self) -> Client {
        let mut caps = serde_json::Map::new();
        caps.insert(
            "goog:chromeOptions".into(),
            serde_json::json!({
                "binary": CHROMIUM,
                "args": [
                    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                    "--no-first-run", "--disable-background-networking",
                    "--disable-component-update", "--disable-sync",
                    "--disable-dev-shm-usage", "--window-size=1400,1000",
                    format!("--user-data-dir={}", self.profile.path().display()),
                ],
            }),
        );
        ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
            .capabilities(caps)
            .connect(&format!("http://127.0.0.1:{}", self.port))
            .await
            .expect("a chromium session through chromedriver (is chromium installed?)")
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// What the page shows of the pending comparison.
#[derive(Debug, Clone, serde::Deserialize)]
struct OnPage {
    id: String,
    status: String,
    new: String,
    other: String,
    replay: String,
    answered: String,
    acks: String,
    call: String,
    alpha: String,
    status_text: String,
}

async fn read_page(c: &Client) -> OnPage {
    let v = c
        .execute(
            "const q = document.getElementById('question').dataset; \
             return { id: q.id, status: document.getElementById('status').dataset.status, \
                      new: q.newOutcome, other: q.otherOutcome, replay: q.replayMatches, \
                      answered: q.answered, acks: document.body.dataset.acks || '0', \
                      call: q.call, alpha: q.alpha, \
                      status_text: document.getElementById('status').textContent };",
            vec![],
        )
        .await
        .unwrap();
    serde_json::from_value(v).unwrap()
}

/// What answering saw: answers given, the α the page showed per call, and
/// how many ← presses came right after the speed control was used.
#[derive(Debug, Default)]
struct Answered {
    given: usize,
    alphas: BTreeMap<usize, String>,
    left_after_speed: usize,
}

/// Answer as the scripted `expert` until `stop_after` answers (None: until
/// the page says the run is over or teach exits). Before each keyboard
/// answer the speed control is used, as a person would.
async fn answer_as(
    c: &Client,
    teach: &mut Teach,
    expert: Expert,
    stop_after: Option<usize>,
) -> Answered {
    let mut done = Answered::default();
    let acks0: usize = read_page(c).await.acks.parse().unwrap();
    let mut last = String::new();
    let t0 = Instant::now();
    loop {
        let given = done.given;
        if stop_after == Some(given) {
            return done;
        }
        let page = read_page(c).await;
        if page.id.is_empty() || page.id == last || page.status != "waiting" {
            if page.status == "finished" || teach.exited() {
                return done;
            }
            assert!(t0.elapsed() < LIMIT, "no comparison came: {page:?}");
            tokio::time::sleep(Duration::from_millis(40)).await;
            continue;
        }
        assert_eq!(page.replay, "true", "the replays give the judged outcomes");
        let new: Outcome = serde_json::from_str(&page.new).unwrap();
        let other: Outcome = serde_json::from_str(&page.other).unwrap();
        let (key, button) = match expert.compare(&new, &other) {
            std::cmp::Ordering::Greater => (Key::Left, "a-better"),
            std::cmp::Ordering::Less => (Key::Right, "a-worse"),
            std::cmp::Ordering::Equal => (Key::Space, "a-same"),
        };
        let call: usize = page.call.parse().unwrap();
        let previous = done.alphas.insert(call, page.alpha.clone());
        assert!(
            previous.as_ref().is_none_or(|a| *a == page.alpha),
            "one α per call: call {call} showed {previous:?} then {}",
            page.alpha
        );
        // Every third answer by click, but ← always by key.
        if given % 3 == 2 && !matches!(key, Key::Left) {
            c.find(Locator::Id(button))
                .await
                .unwrap()
                .click()
                .await
                .unwrap();
        } else {
            use_speed_control(c, given).await;
            if matches!(key, Key::Left) {
                done.left_after_speed += 1;
            }
            press(c, key).await;
        }
        // Wait for the acknowledgement (the answer is on disk by then).
        let t1 = Instant::now();
        while read_page(c).await.acks != (acks0 + given + 1).to_string() {
            if t1.elapsed() > Duration::from_secs(20) {
                let said = c
                    .execute(
                        "return [document.getElementById('message').textContent, \
                                 document.activeElement.id, document.hasFocus()]",
                        vec![],
                    )
                    .await
                    .unwrap();
                panic!(
                    "answer {} ({key:?}) not acknowledged; the page: {said}",
                    page.id
                );
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        last = page.id;
        done.given += 1;
    }
}

/// Press and release `key` on the page, as a person at the keyboard does.
async fn press(c: &Client, key: Key) {
    let keys = KeyActions::new("keyboard".into())
        .then(KeyAction::Down { value: key.into() })
        .then(KeyAction::Up { value: key.into() });
    c.perform_actions(keys).await.unwrap();
}

/// Choose a speed in the drop-down (which leaves it focused, as a mouse
/// does), so that the next key press tests the shortcuts past a control.
async fn use_speed_control(c: &Client, k: usize) {
    let speed = c.find(Locator::Id("speed")).await.unwrap();
    speed
        .select_by_value(["10", "25", "5"][k % 3])
        .await
        .unwrap();
}

/// Wait until the page shows a comparison not yet answered.
async fn pending(c: &Client) -> OnPage {
    let t0 = Instant::now();
    loop {
        let page = read_page(c).await;
        if page.status == "waiting" && !page.id.is_empty() && page.answered != page.id {
            return page;
        }
        assert!(t0.elapsed() < LIMIT, "no comparison came: {page:?}");
        tokio::time::sleep(Duration::from_millis(40)).await;
    }
}

async fn js<T: serde::de::DeserializeOwned>(c: &Client, script: &str) -> T {
    serde_json::from_value(c.execute(script, vec![]).await.unwrap()).unwrap()
}

/// Wait until the page's status is `status`; its text.
async fn wait_status(c: &Client, status: &str) -> String {
    let t0 = Instant::now();
    loop {
        let page = read_page(c).await;
        if page.status == status {
            return page.status_text;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "the page never said {status}: {page:?}"
        );
        tokio::time::sleep(Duration::from_millis(40)).await;
    }
}

/// What is drawn of the pending comparison, what "better" means, and the
/// answers' place on the screen: start markers and whole paths per robot,
/// in both pictures.
async fn check_drawing(c: &Client, robots: usize, poses: usize, better: &str) {
    #[derive(serde::Deserialize, Debug)]
    struct Drawn {
        starts: usize,
        full: Vec<usize>,
        robots: usize,
        better: String,
        plot_bottom: f64,
        answers_bottom: f64,
        inner_height: f64,
    }
    let d: Drawn = js(
        c,
        "const q = (s) => [...document.querySelectorAll(s)];          return { starts: q('svg.arena rect.start').length,                   full: q('svg.arena polyline.path-full').map((p) => p.getAttribute('points').trim().split(' ').length),                   robots: q('svg.arena circle.robot').length,                   better: document.getElementById('better').textContent,                   plot_bottom: document.getElementById('plot').getBoundingClientRect().bottom,                   answers_bottom: document.getElementById('answer-buttons').getBoundingClientRect().bottom,                   inner_height: window.innerHeight };",
    )
    .await;
    assert_eq!(
        d.starts,
        2 * robots,
        "a start marker per robot and picture: {d:?}"
    );
    assert_eq!(d.robots, 2 * robots, "{d:?}");
    assert_eq!(
        d.full,
        vec![poses; 2 * robots],
        "the whole path drawn from the start, at any step: {d:?}"
    );
    assert_eq!(d.better, better);
    assert!(
        d.answers_bottom <= d.inner_height && d.plot_bottom <= d.inner_height,
        "the answers and the plot of answers so far are in view at 1400×1000: {d:?}"
    );
}

/// A JSON array with the pending id and an answer is refused with 422
/// naming the object expected (serde alone would take it as the struct).
fn an_array_is_refused(teach: &Teach, id: &str) {
    let body = format!("[{id}, \"same\"]");
    let (status, said) = http(
        teach.port,
        "POST",
        "/api/answer",
        &[
            ("x-teach-token", teach.token.as_str()),
            ("content-type", "application/json"),
        ],
        body.as_bytes(),
    );
    assert_eq!(status, 422, "{said}");
    assert!(
        said.contains("a JSON object") && said.contains("an array"),
        "{said}"
    );
}

fn expert_of(task: Task) -> Expert {
    task.default_expert()
}

async fn open(c: &Client, teach: &Teach) {
    c.goto(&teach.url).await.unwrap();
    // Focus the document (as a person clicking into the page), so the
    // first key press reaches it.
    c.find(Locator::Css("h1"))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
}

fn screenshot_to() -> Option<std::path::PathBuf> {
    std::env::var_os("TEACH_SCREENSHOT").map(Into::into)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_browser_teaching_as_the_scripted_expert_gives_the_scripted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenario(tmp.path(), "maze.toml", 150, "insertion");
    let (seed, queries) = (4, 6);
    scripted_run(&sc, seed, queries, &tmp.path().join("scripted"));
    let driver = Driver::start();
    let c = driver.browser().await;
    let out = tmp.path().join("taught");
    let mut teach = Teach::start(&sc, seed, queries, &out);
    open(&c, &teach).await;
    let first = pending(&c).await;
    check_drawing(&c, 1, 151, better_means(Task::Maze)).await;
    an_array_is_refused(&teach, &first.id);
    let done = answer_as(&c, &mut teach, expert_of(Task::Maze), None).await;
    // After the last answer the page says so, with where the results are
    // (and keeps saying it once teach has exited).
    let said = wait_status(&c, "finished").await;
    assert!(said.contains(&out.display().to_string()), "{said}");
    assert!(teach.wait(LIMIT), "teach failed");
    assert_eq!(wait_status(&c, "finished").await, said);
    let given = done.given;
    assert!(given >= queries - 1, "{given} answers for {queries} calls");
    assert_same_run(&out, &tmp.path().join("scripted"));
    let answers = std::fs::read_to_string(out.join("answers.jsonl")).unwrap();
    assert_eq!(
        answers.lines().count(),
        given + 1,
        "header + one line per answer"
    );
    // α as labelled: the one that chose call t's demonstration, which is
    // calls.csv's row of call t (written before α's update after the call).
    let calls = orchestrator::results::read_calls(&out.join("calls.csv")).unwrap();
    for (call, alpha) in &done.alphas {
        let row = &calls[call - 1];
        assert_eq!(row.call, *call);
        let alpha: f64 = alpha.parse().unwrap();
        assert_eq!(Some(alpha), row.alpha, "call {call}: calls.csv");
    }
    assert!(
        done.alphas
            .values()
            .collect::<std::collections::BTreeSet<_>>()
            .len()
            > 1,
        "α changed during the run, so a row off by one would show: {done:?}"
    );
    let label: String = js(
        &c,
        "return document.getElementById('alpha-label').textContent",
    )
    .await;
    assert_eq!(label, "α that chose this demonstration");
    // The review of this run: its own title, the same α for every call.
    let review = Teach::review(&out);
    c.goto(&review.url).await.unwrap();
    let seen = review_alphas(&c).await;
    assert_eq!(seen, done.alphas, "review shows the α teaching showed");
    let _ = c.close().await;
}

/// APRIL's setting taught in a browser (DESIGN §13): `teach --protocol
/// versus-best --selection aeus` on a scenario that says neither, the page
/// naming both, one question per call after the first, answered as the
/// scripted expert; the files are those of `swarm-ppl run` with the same
/// seed and `--set expert.protocol=versus-best --set
/// learning.selection=aeus`, and both runs record the same questions.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_browser_teaching_versus_best_gives_the_scripted_run() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = scenario(tmp.path(), "maze.toml", 150, "all-pairs");
    let (seed, queries) = (4, 6);
    let scripted = tmp.path().join("scripted");
    let sets = [
        "--set",
        "expert.protocol=versus-best",
        "--set",
        "learning.selection=aeus",
    ];
    scripted_run_with(&sc, seed, queries, &scripted, &sets);
    let driver = Driver::start();
    let c = driver.browser().await;
    let out = tmp.path().join("taught");
    let flags = ["--protocol", "versus-best", "--selection", "aeus"];
    let mut teach = Teach::start_with(&sc, seed, queries, &out, &flags, Stdio::inherit());
    open(&c, &teach).await;
    pending(&c).await;
    let shown: (String, String) = js(
        &c,
        "return [document.getElementById('setting-protocol').textContent, \
                 document.getElementById('setting-selection').textContent]",
    )
    .await;
    assert_eq!(
        shown,
        ("versus-best".into(), "aeus".into()),
        "the page names the flags' values"
    );
    let done = answer_as(&c, &mut teach, expert_of(Task::Maze), None).await;
    wait_status(&c, "finished").await;
    assert!(teach.wait(LIMIT), "teach failed");
    assert_eq!(
        done.given,
        queries - 1,
        "one question per call after the first"
    );
    assert_same_run(&out, &scripted);
    let questions = |dir: &Path| {
        orchestrator::results::RunSummary::read(dir)
            .unwrap()
            .questions_per_call
    };
    assert_eq!(questions(&out), Some(vec![0, 1, 1, 1, 1, 1]));
    assert_eq!(questions(&out), questions(&scripted));
    let _ = c.close().await;
}

/// Step through a review with → and read each comparison's α per call.
async fn review_alphas(c: &Client) -> BTreeMap<usize, String> {
    let title = wait_title(c).await;
    assert!(title.0.starts_with("Review"), "{title:?}");
    assert!(title.1.contains("review"), "{title:?}");
    let count: usize = js(
        c,
        "return Number((document.getElementById('review-pos').textContent.match(/of (\\d+)/) || [0, 0])[1])",
    )
    .await;
    assert!(count > 0, "the review has comparisons");
    let mut alphas = BTreeMap::new();
    for k in 0..count {
        let t0 = Instant::now();
        let page = loop {
            let page = read_page(c).await;
            if page.id == k.to_string() {
                break page;
            }
            assert!(t0.elapsed() < Duration::from_secs(20), "item {k}: {page:?}");
            tokio::time::sleep(Duration::from_millis(40)).await;
        };
        let call: usize = page.call.parse().unwrap();
        let previous = alphas.insert(call, page.alpha.clone());
        assert!(
            previous.as_ref().is_none_or(|a| *a == page.alpha),
            "call {call}"
        );
        press(c, Key::Right).await;
    }
    alphas
}

/// The review page's heading and document title, once it has loaded.
async fn wait_title(c: &Client) -> (String, String) {
    let t0 = Instant::now();
    loop {
        let t: (String, String) = js(
            c,
            "return [document.getElementById('title').textContent, document.title]",
        )
        .await;
        if !t.0.starts_with("Teach") || t0.elapsed() > Duration::from_secs(20) {
            return t;
        }
        tokio::time::sleep(Duration::from_millis(40)).await;
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_killed_session_resumes_where_it_stopped() {
    let tmp = tempfile::tempdir().unwrap();
    // Two robots: each its own colour, tiles counted; exact expert.
    let sc = scenario(tmp.path(), "two-robot.toml", 150, "insertion");
    let (seed, queries) = (6, 6);
    scripted_run(&sc, seed, queries, &tmp.path().join("scripted"));
    let driver = Driver::start();
    let c = driver.browser().await;
    let out = tmp.path().join("taught");
    let expert = expert_of(Task::TwoRobot);
    let mut left_after_speed = 0;
    let first = {
        let mut teach = Teach::start(&sc, seed, queries, &out);
        open(&c, &teach).await;
        pending(&c).await;
        check_drawing(&c, 2, 151, better_means(Task::TwoRobot)).await;
        let done = answer_as(&c, &mut teach, expert, Some(2)).await;
        left_after_speed += done.left_after_speed;
        let n = done.given;
        a_second_tab_is_told_and_the_message_stays(&c, &teach, expert).await;
        let n = n + 1;
        if let Some(path) = screenshot_to() {
            save_screenshot(&c, &path).await;
        }
        teach.child.kill().unwrap();
        teach.child.wait().unwrap();
        n
    };
    assert_eq!(first, 3);
    let mut teach = Teach::start(&sc, seed, queries, &out);
    open(&c, &teach).await;
    let done = answer_as(&c, &mut teach, expert, None).await;
    left_after_speed += done.left_after_speed;
    let rest = done.given;
    assert!(
        left_after_speed > 0,
        "← pressed right after the speed control was used, and taken"
    );
    assert!(teach.wait(LIMIT), "resumed teach failed");
    assert!(rest >= 1, "the resumed session asked again");
    assert_same_run(&out, &tmp.path().join("scripted"));
    let answers = std::fs::read_to_string(out.join("answers.jsonl")).unwrap();
    assert_eq!(answers.lines().count(), 1 + first + rest, "{answers}");
    // The session may already be gone with its last page; nothing to check.
    let _ = c.close().await;
}

/// Another tab answers the pending comparison (here: the test, as the
/// scripted expert, over HTTP) while this page, whose polls are held as a
/// background tab's are, still shows it; this page's answer is refused
/// (409), and the refusal stays on the page after the next comparison
/// arrives.
async fn a_second_tab_is_told_and_the_message_stays(c: &Client, teach: &Teach, expert: Expert) {
    let page = pending(c).await;
    c.execute(
        "window.heldFetch = window.fetch;          window.fetch = (u, o) => String(u).startsWith('api/state') ? new Promise(() => {}) : window.heldFetch(u, o);",
        vec![],
    )
    .await
    .unwrap();
    // A poll already under way ends before the other tab answers.
    tokio::time::sleep(Duration::from_millis(500)).await;
    let new: Outcome = serde_json::from_str(&page.new).unwrap();
    let other: Outcome = serde_json::from_str(&page.other).unwrap();
    let answer = swarm_ppl_shared::teacher::Answer::from_ordering(expert.compare(&new, &other));
    let body = serde_json::json!({ "id": page.id.parse::<u64>().unwrap(), "answer": answer });
    let (status, said) = http(
        teach.port,
        "POST",
        "/api/answer",
        &[
            ("x-teach-token", teach.token.as_str()),
            ("content-type", "application/json"),
        ],
        body.to_string().as_bytes(),
    );
    assert_eq!(status, 200, "{said}");
    press(c, Key::Left).await;
    let notice = || js::<String>(c, "return document.getElementById('notice').textContent");
    let t0 = Instant::now();
    let refused = loop {
        let n = notice().await;
        if !n.is_empty() {
            break n;
        }
        assert!(t0.elapsed() < Duration::from_secs(20), "no refusal shown");
        tokio::time::sleep(Duration::from_millis(20)).await;
    };
    assert!(
        refused.contains("pending") || refused.contains("answered already"),
        "{refused}"
    );
    c.execute("window.fetch = window.heldFetch;", vec![])
        .await
        .unwrap();
    // The next comparison, not the refused one still drawn.
    let t0 = Instant::now();
    loop {
        if pending(c).await.id != page.id {
            break;
        }
        assert!(
            t0.elapsed() < LIMIT,
            "the refused comparison stayed pending"
        );
        tokio::time::sleep(Duration::from_millis(40)).await;
    }
    tokio::time::sleep(Duration::from_millis(1500)).await;
    assert_eq!(
        notice().await,
        refused,
        "the refusal stays after the next comparison"
    );
}

async fn save_screenshot(c: &Client, path: &Path) {
    let t0 = Instant::now();
    loop {
        let page = read_page(c).await;
        if page.status == "waiting" && !page.id.is_empty() && page.answered != page.id {
            break;
        }
        assert!(t0.elapsed() < LIMIT, "no comparison to picture");
        tokio::time::sleep(Duration::from_millis(40)).await;
    }
    // Let the replays move a little so the picture shows trails.
    tokio::time::sleep(Duration::from_millis(2500)).await;
    let png = c.screenshot().await.unwrap();
    std::fs::write(path, png).unwrap();
}
