//! A person as the answerer: each comparison goes to the page's board and
//! the loop waits for the answer. Answers already in `answers.jsonl` (a
//! resumed session) are replayed first, checked against the questions the
//! run asks again.

use super::answers::LoggedAnswer;
use super::board::{Asked, Board, Given};
use super::view::Replayer;
use crate::shutdown::Shutdown;
use std::collections::VecDeque;
use std::sync::Arc;
use swarm_ppl_shared::teacher::{Answer, Answerer, Question};
use swarm_ppl_shared::{Error, ErrorKind, Result};

/// The person behind the page.
pub struct HumanAnswerer {
    board: Arc<Board>,
    replayer: Replayer,
    replay: VecDeque<LoggedAnswer>,
    replayed_lines: usize,
    protocol: &'static str,
    /// The selection rule in force (`learning.selection`), shown beside
    /// the protocol.
    selection: &'static str,
    shutdown: Shutdown,
}

impl HumanAnswerer {
    /// Ask through `board`, after replaying `logged` (the answers of an
    /// interrupted session, in order).
    pub fn new(
        board: Arc<Board>,
        replayer: Replayer,
        logged: Vec<LoggedAnswer>,
        protocol: &'static str,
        shutdown: Shutdown,
    ) -> HumanAnswerer {
        HumanAnswerer {
            board,
            replayer,
            replay: logged.into(),
            replayed_lines: 0,
            protocol,
            selection: swarm_ppl_shared::ppl::Selection::default().name(),
            shutdown,
        }
    }

    /// Name `selection` as the rule in force on the page (default: PPL's).
    pub fn with_selection(mut self, selection: &'static str) -> HumanAnswerer {
        self.selection = selection;
        self
    }

    fn replay_logged(&mut self, q: &Question<'_>, logged: LoggedAnswer) -> Result<Answer> {
        self.replayed_lines += 1;
        if (logged.call, logged.question, logged.other) != (q.new.call, q.index, q.other.call) {
            return Err(Error::input(format!(
                "answers.jsonl answer {} is for call {} question {} (against call {}), but this run \
                 asks call {} question {} (against call {}): the file belongs to another run",
                self.replayed_lines,
                logged.call,
                logged.question,
                logged.other,
                q.new.call,
                q.index,
                q.other.call
            ))
            .with_hint("run the command that made it, or choose another --out"));
        }
        self.board.replayed(Given {
            call: logged.call,
            question: logged.question,
            answer: logged.answer,
            alpha: q.alpha,
        });
        Ok(logged.answer)
    }
}

impl Answerer for HumanAnswerer {
    fn answer(&mut self, q: &Question<'_>) -> Result<Answer> {
        if let Some(logged) = self.replay.pop_front() {
            return self.replay_logged(q, logged);
        }
        let view = |r: &mut Replayer, s| {
            r.view(s).map_err(|e| {
                Error::new(
                    ErrorKind::Input,
                    format!("replaying a demonstration: {e:#}"),
                )
            })
        };
        let new = view(&mut self.replayer, &q.new)?;
        let other = view(&mut self.replayer, &q.other)?;
        let key = LoggedAnswer {
            call: q.new.call,
            question: q.index,
            other: q.other.call,
            answer: Answer::Skip,
        };
        let question = serde_json::json!({
            "call": q.new.call,
            "question": q.index,
            "alpha": q.alpha,
            "protocol": self.protocol,
            "selection": self.selection,
            "new": new,
            "other": other,
        });
        match self.board.ask(key, q.alpha, question, &self.shutdown) {
            Asked::Answer(a) => Ok(a),
            // The session says where the answers are and how to resume.
            Asked::Shutdown => Err(Error::interrupted(format!(
                "shut down while call {} question {} waited for an answer",
                q.new.call,
                q.index + 1
            ))),
        }
    }
}
