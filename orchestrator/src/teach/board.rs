//! The one pending comparison, shared by the learning loop (which posts it
//! and waits) and the web server (which shows it and takes the answer).
//!
//! One comparison is pending at a time and carries an id; an answer names
//! the id it answers. The first answer to the pending id is logged
//! (fsynced) and wins; any other — a second tab, a stale page — is refused.

use super::answers::{AnswerLog, LoggedAnswer};
use crate::shutdown::Shutdown;
use serde::Serialize;
use std::sync::{Condvar, Mutex, MutexGuard};
use std::time::Duration;
use swarm_ppl_shared::teacher::Answer;

/// What the loop is doing, as the page shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Self-training: the next comparison is not ready yet.
    Computing,
    /// A comparison waits for an answer.
    Waiting,
    /// The run is over.
    Finished,
    /// The session was shut down.
    Stopped,
}

/// A comparison on the board.
#[derive(Debug, Clone)]
struct Pending {
    id: u64,
    key: LoggedAnswer,
    view: serde_json::Value,
    answered: bool,
}

/// One answer given so far, for the page's plot.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Given {
    /// The call it was given at.
    pub call: usize,
    /// Question number within the call.
    pub question: usize,
    /// The answer.
    pub answer: Answer,
    /// α when it was asked.
    pub alpha: Option<f64>,
}

/// Why an answer was refused (each maps to an HTTP status and a message).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// Nothing is pending (the learner is computing, or the run is over).
    NothingPending,
    /// The answer names another comparison than the pending one.
    Stale {
        /// The pending comparison's id.
        pending: u64,
    },
    /// The pending comparison was answered already (another tab).
    AlreadyAnswered,
}

impl Refusal {
    /// What the page tells the person.
    pub fn message(self) -> String {
        match self {
            Refusal::NothingPending => {
                "no comparison is pending: the robot is learning, the next one comes soon".into()
            }
            Refusal::Stale { pending } => format!(
                "this comparison is no longer pending (comparison {pending} is): the page shows the current one"
            ),
            Refusal::AlreadyAnswered => {
                "this comparison was answered already (in another tab?): the page shows the next one".into()
            }
        }
    }
}

/// Why [`Board::submit`] did not take an answer.
#[derive(Debug)]
pub enum NotTaken {
    /// The answer was refused: the person's page is behind the board.
    Refused(Refusal),
    /// The answer was acceptable but could not be logged, so it is not
    /// taken (a resumed session must replay every answer it acted on).
    Unsaved(anyhow::Error),
}

struct State {
    status: Status,
    pending: Option<Pending>,
    next_id: u64,
    taken: Option<(u64, Answer)>,
    given: Vec<Given>,
    log: Option<AnswerLog>,
    /// A page has been served the final status (finished or stopped).
    end_seen: bool,
}

/// The board: a mutex-guarded state and a condition variable the loop
/// waits on.
pub struct Board {
    state: Mutex<State>,
    changed: Condvar,
}

/// What the loop gets back from [`Board::ask`].
#[derive(Debug)]
pub enum Asked {
    /// The person's answer.
    Answer(Answer),
    /// Shutdown was requested while waiting.
    Shutdown,
}

/// How often the waiting loop looks at the shutdown flag.
const SHUTDOWN_POLL: Duration = Duration::from_millis(100);

impl Board {
    /// A board whose answers go to `log` (None for a read-only review).
    pub fn new(log: Option<AnswerLog>) -> Board {
        Board {
            state: Mutex::new(State {
                status: Status::Computing,
                pending: None,
                next_id: 1,
                taken: None,
                given: Vec::new(),
                log,
                end_seen: false,
            }),
            changed: Condvar::new(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, State> {
        // A panic elsewhere while holding the lock leaves the state whole
        // (every update is one assignment), so go on with it.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Record an answer replayed from the log (for the plot).
    pub fn replayed(&self, given: Given) {
        self.lock().given.push(given);
    }

    /// Set the status (computing, finished, stopped).
    pub fn set_status(&self, status: Status) {
        let mut s = self.lock();
        s.status = status;
        if status != Status::Waiting {
            s.pending = None;
        }
        self.changed.notify_all();
    }

    /// Post a comparison and wait for its answer (or shutdown).
    pub fn ask(
        &self,
        key: LoggedAnswer,
        alpha: Option<f64>,
        view: serde_json::Value,
        shutdown: &Shutdown,
    ) -> Asked {
        let mut s = self.lock();
        let id = s.next_id;
        s.next_id += 1;
        s.pending = Some(Pending {
            id,
            key,
            view,
            answered: false,
        });
        s.status = Status::Waiting;
        s.taken = None;
        self.changed.notify_all();
        loop {
            if let Some((taken, answer)) = s.taken {
                if taken == id {
                    s.taken = None;
                    s.pending = None;
                    s.status = Status::Computing;
                    s.given.push(Given {
                        call: key.call,
                        question: key.question,
                        answer,
                        alpha,
                    });
                    return Asked::Answer(answer);
                }
            }
            if shutdown.is_requested() {
                s.pending = None;
                s.status = Status::Stopped;
                return Asked::Shutdown;
            }
            s = self
                .changed
                .wait_timeout(s, SHUTDOWN_POLL)
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
    }

    /// Take an answer to comparison `id`: logged and fsynced before it is
    /// acknowledged.
    pub fn submit(&self, id: u64, answer: Answer) -> Result<(), NotTaken> {
        let mut s = self.lock();
        let Some(pending) = s.pending.as_ref() else {
            return Err(NotTaken::Refused(Refusal::NothingPending));
        };
        if pending.id != id {
            return Err(NotTaken::Refused(Refusal::Stale {
                pending: pending.id,
            }));
        }
        if pending.answered {
            return Err(NotTaken::Refused(Refusal::AlreadyAnswered));
        }
        let key = LoggedAnswer {
            answer,
            ..pending.key
        };
        if let Some(log) = s.log.as_mut() {
            log.append(&key).map_err(NotTaken::Unsaved)?;
        }
        if let Some(p) = s.pending.as_mut() {
            p.answered = true;
        }
        s.taken = Some((id, answer));
        self.changed.notify_all();
        Ok(())
    }

    /// After the final status: wait until a page has been served it, or
    /// `limit` passes, so that the person sees "finished" (with where the
    /// results are) rather than the server vanishing under the page.
    pub fn wait_end_seen(&self, limit: Duration) {
        let deadline = std::time::Instant::now() + limit;
        let mut s = self.lock();
        while !s.end_seen {
            let now = std::time::Instant::now();
            if now >= deadline {
                return;
            }
            s = self
                .changed
                .wait_timeout(s, deadline - now)
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
    }

    /// The page's view of the board: status, the pending comparison (with
    /// its id) and the answers so far.
    pub fn snapshot(&self) -> serde_json::Value {
        let mut s = self.lock();
        if matches!(s.status, Status::Finished | Status::Stopped) {
            s.end_seen = true;
            self.changed.notify_all();
        }
        let pending = s.pending.as_ref().filter(|p| !p.answered).map(|p| {
            let mut view = p.view.clone();
            view["id"] = p.id.into();
            view
        });
        serde_json::json!({
            "mode": "teach",
            "status": if pending.is_none() && s.status == Status::Waiting { Status::Computing } else { s.status },
            "pending": pending,
            "given": s.given,
        })
    }
}
