//! One teach session: the answers log, the board, the server and the
//! learning loop with the person as its expert; or a review.

use super::answers::{AnswerLog, RunIdentity};
use super::board::{Board, Status};
use super::human::HumanAnswerer;
use super::review::Review;
use super::server::{new_token, Server, Source};
use super::view::{arena, settings, Replayer};
use crate::flags::AgentFlags;
use crate::runner::{load_scenario, run_one_with, RunRequest};
use crate::shutdown::Shutdown;
use anyhow::Result;
use std::io::Write;
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use swarm_ppl_shared::ppl::{Algorithm, Selection};
use swarm_ppl_shared::teacher::{Counting, ExpertSettings, Protocol, Teacher};

/// What a teach session runs.
#[derive(Debug, Clone)]
pub struct SessionPlan {
    /// The scenario file.
    pub scenario: PathBuf,
    /// The algorithm.
    pub algorithm: Algorithm,
    /// The run seed.
    pub seed: u64,
    /// Expert calls.
    pub queries: usize,
    /// The run directory.
    pub out: PathBuf,
    /// The protocol, when not the scenario's.
    pub protocol: Option<Protocol>,
    /// The selection rule, when not the scenario's.
    pub selection: Option<Selection>,
    /// Where the page is served.
    pub listen: SocketAddr,
    /// Where the agents run.
    pub agents: AgentFlags,
}

/// How long a finished session keeps serving for the page to be told it
/// finished (it usually is within one poll, 0.3 s; with no page open,
/// teach exits this much later).
const END_SHOWN_WITHIN: std::time::Duration = std::time::Duration::from_secs(3);

fn announce(server: &Server, token: &str, what: &str) -> Result<()> {
    let addr = server.addr();
    if !addr.ip().is_loopback() {
        tracing::warn!(%addr, "the teach page is reachable from other machines (--listen): anyone with the token can answer");
    }
    let mut out = std::io::stdout().lock();
    writeln!(out, "teach: {what} — open http://{addr}/?token={token}")?;
    out.flush()?;
    Ok(())
}

/// A person is not asked Expert-Only's per-iteration ranking: the page
/// shows one new demonstration per call and its answers are keyed by call
/// and question, while that ranking compares λ candidates of one call.
fn refuse_per_iteration(expert: &ExpertSettings, plan: &SessionPlan) -> Result<()> {
    if plan.algorithm == Algorithm::ExpertOnly && expert.counting == Counting::PerIteration {
        return Err(swarm_ppl_shared::Error::input(format!(
            "{}: expert.counting = \"per-iteration\" is for scripted experts; teach asks a \
             person one comparison per archived demonstration",
            plan.scenario.display()
        ))
        .with_hint("remove expert.counting from the scenario (per-candidate) to teach Expert-Only")
        .into());
    }
    Ok(())
}

/// Run a teach session to its end (or to Ctrl-C, which leaves it resumable).
pub fn teach(plan: &SessionPlan, shutdown: &Shutdown) -> Result<()> {
    let mut loaded = load_scenario(Some(&plan.scenario), plan.agents.robots, &[])?;
    if let Some(p) = plan.protocol {
        loaded.scenario.expert.protocol = p;
    }
    if let Some(s) = plan.selection {
        loaded.scenario.learning.selection = s;
    }
    let scenario = loaded.scenario.clone();
    let protocol = scenario.expert.protocol;
    refuse_per_iteration(&scenario.expert, plan)?;
    if scenario.expert.noise != swarm_ppl_shared::teacher::Noise::None {
        // DESIGN §6: the noise wraps the scripted expert only.
        tracing::warn!(
            noise = scenario.expert.noise.name(),
            "the scenario's expert.noise does not apply here: a person answers, and a person is never noised"
        );
    }
    crate::results::create_dir(&plan.out)?;
    // One session per directory: a second would interleave the answers.
    let _owner = crate::results::OutputLock::exclusive(&plan.out)?;
    let identity = RunIdentity {
        seed: plan.seed,
        algorithm: plan.algorithm.into(),
        protocol: protocol.name().to_string(),
        selection: scenario.learning.selection.name().to_string(),
        robots: scenario.robots,
        scenario: loaded.text.clone(),
    };
    let (log, logged) = AnswerLog::open(&plan.out, &identity)?;
    if !logged.is_empty() {
        eprintln!(
            "teach: resuming: {} answers in {} are replayed first",
            logged.len(),
            plan.out.join(super::answers::ANSWERS_FILE).display()
        );
    }
    let board = Arc::new(Board::new(Some(log)));
    let token = new_token()?;
    let server = Server::start(
        plan.listen,
        token.clone(),
        Source::Teach(board.clone()),
        arena(&scenario),
        settings(&scenario, protocol, &plan.out),
    )?;
    announce(&server, &token, "rank the robot's demonstrations")?;
    let answerer = HumanAnswerer::new(
        board.clone(),
        Replayer::new(scenario.clone(), plan.seed),
        logged,
        shutdown.clone(),
    );
    let mut teacher = Teacher::new(protocol, Box::new(answerer));
    let req = RunRequest {
        loaded: &loaded,
        algorithm: plan.algorithm,
        seed: plan.seed,
        queries: plan.queries,
        dir: plan.out.clone(),
        transport: plan.agents.transport_for_one_run(loaded.scenario.robots),
        progress: None,
        telemetry: crate::telemetry::TelemetryFlags::default(),
    };
    let result = run_one_with(&req, shutdown, Some(&mut teacher));
    board.set_status(if result.is_ok() {
        Status::Finished
    } else {
        Status::Stopped
    });
    if result.is_ok() {
        // The page polls every 0.3 s: let it see the end before the server goes.
        board.wait_end_seen(END_SHOWN_WITHIN);
    }
    server.stop();
    match result {
        Ok(summary) => {
            crate::stdout::line(serde_json::to_string(
                &serde_json::json!({ "dir": plan.out, "summary": summary }),
            )?)?;
            Ok(())
        }
        // An interrupt (exit 130), said once with where to resume from.
        Err(e) if shutdown.is_requested() => Err(swarm_ppl_shared::Error::interrupted(format!(
            "teach stopped ({e:#}); every answer given is in {}: run the same command again to \
             resume at this question",
            plan.out.join(super::answers::ANSWERS_FILE).display()
        ))
        .into()),
        Err(e) => Err(e),
    }
}

/// Serve a finished run read-only until Ctrl-C.
pub fn review(dir: &Path, listen: SocketAddr, shutdown: &Shutdown) -> Result<()> {
    let (review, info) = Review::load(dir)?;
    let token = new_token()?;
    let count = review.len();
    let server = Server::start(
        listen,
        token.clone(),
        Source::Review(Arc::new(review)),
        arena(&info.scenario),
        settings(&info.scenario, info.protocol, dir),
    )?;
    announce(
        &server,
        &token,
        &format!(
            "review of {} ({count} comparisons; Ctrl-C ends)",
            dir.display()
        ),
    )?;
    while !shutdown.is_requested() {
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    server.stop();
    Ok(())
}
