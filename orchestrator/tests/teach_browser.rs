//! A real headless browser (Debian's chromium + chromedriver, driven over
//! WebDriver by fantoccini) answers the teach page as the scripted expert
//! would — reading each comparison's outcomes from the page, deciding in
//! the test, answering by keyboard or click — and the taught run must be
//! byte-identical to the scripted run with the same seed and protocol.
//! If chromium cannot run, these tests fail: they do not skip.

mod teach_support;

use fantoccini::actions::{InputSource, KeyAction, KeyActions};
use fantoccini::key::Key;
use fantoccini::{Client, ClientBuilder, Locator};
use std::net::TcpListener;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use swarm_ppl_shared::expert::{Expert, Outcome};
use swarm_ppl_shared::scenario::Task;
use teach_support::{assert_same_run, scenario, scripted_run, Teach};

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
                    "--disable-dev-shm-usage", "--window-size=1280,1150",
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
}

async fn read_page(c: &Client) -> OnPage {
    let v = c
        .execute(
            "const q = document.getElementById('question').dataset; \
             return { id: q.id, status: document.getElementById('status').dataset.status, \
                      new: q.newOutcome, other: q.otherOutcome, replay: q.replayMatches, \
                      answered: q.answered, acks: document.body.dataset.acks || '0' };",
            vec![],
        )
        .await
        .unwrap();
    serde_json::from_value(v).unwrap()
}

/// Answer as the scripted `expert` until `stop_after` answers (None: until
/// teach exits). Returns the answers given.
async fn answer_as(
    c: &Client,
    teach: &mut Teach,
    expert: Expert,
    stop_after: Option<usize>,
) -> usize {
    let mut given = 0;
    let mut last = String::new();
    let t0 = Instant::now();
    loop {
        if stop_after == Some(given) {
            return given;
        }
        let page = read_page(c).await;
        if page.id.is_empty() || page.id == last || page.status != "waiting" {
            if teach.exited() {
                return given;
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
        if given % 3 == 2 {
            c.find(Locator::Id(button))
                .await
                .unwrap()
                .click()
                .await
                .unwrap();
        } else {
            let keys = KeyActions::new("keyboard".into())
                .then(KeyAction::Down { value: key.into() })
                .then(KeyAction::Up { value: key.into() });
            c.perform_actions(keys).await.unwrap();
        }
        // Wait for the acknowledgement (the answer is on disk by then).
        let t1 = Instant::now();
        while read_page(c).await.acks != (given + 1).to_string() {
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
        given += 1;
    }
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
    let given = answer_as(&c, &mut teach, expert_of(Task::Maze), None).await;
    assert!(teach.wait(LIMIT), "teach failed");
    assert!(given >= queries - 1, "{given} answers for {queries} calls");
    assert_same_run(&out, &tmp.path().join("scripted"));
    let answers = std::fs::read_to_string(out.join("answers.jsonl")).unwrap();
    assert_eq!(
        answers.lines().count(),
        given + 1,
        "header + one line per answer"
    );
    // The session may already be gone with its last page; nothing to check.
    let _ = c.close().await;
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
    let first = {
        let mut teach = Teach::start(&sc, seed, queries, &out);
        open(&c, &teach).await;
        let n = answer_as(&c, &mut teach, expert, Some(3)).await;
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
    let rest = answer_as(&c, &mut teach, expert, None).await;
    assert!(teach.wait(LIMIT), "resumed teach failed");
    assert!(rest >= 1, "the resumed session asked again");
    assert_same_run(&out, &tmp.path().join("scripted"));
    let answers = std::fs::read_to_string(out.join("answers.jsonl")).unwrap();
    assert_eq!(answers.lines().count(), 1 + first + rest, "{answers}");
    // The session may already be gone with its last page; nothing to check.
    let _ = c.close().await;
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
