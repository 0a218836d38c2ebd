//! `teach --review DIR`: a finished run (scripted or taught) on the same
//! page, read-only — each comparison the expert was asked, both
//! demonstrations replayed, and the answer given.
//!
//! The questions are found again by running the run's protocol over its
//! archive: with the answers of `answers.jsonl` for a taught run, with the
//! run's scripted expert for a scripted one (its noise replayed from the
//! run seed).

use super::answers::{read_answers, LoggedAnswer};
use super::view::Replayer;
use crate::results::{read_archive, read_calls, RunInfo};
use anyhow::{bail, Result};
use serde_json::{json, Value};
use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;
use swarm_ppl_shared::scenario::RobotScenario;
use swarm_ppl_shared::teacher::{Answer, Answerer, Protocol, Question, Showable, Teacher};

/// A finished run's comparisons, ready for the page.
pub struct Review {
    items: Vec<Value>,
    given: Vec<Value>,
}

/// What review needs of a run: its seed, protocol and scenario.
pub struct ReviewedRun {
    /// Run seed.
    pub seed: u64,
    /// Protocol (all-pairs when run.json predates protocols).
    pub protocol: Protocol,
    /// The scenario, with the run's robot count.
    pub scenario: RobotScenario,
}

/// Read `dir/run.json` and parse the scenario it recorded.
pub fn reviewed_run(dir: &Path) -> Result<ReviewedRun> {
    crate::results::integrity::check_if_finished(dir)?;
    let info = RunInfo::read(dir)?;
    let origin = RunInfo::path(dir).display().to_string();
    let mut scenario = swarm_ppl_shared::scenario::parse(&info.scenario, &origin)?;
    if info.robots != scenario.robots {
        scenario = scenario.with_robots(info.robots, &origin)?;
    }
    // The page shows the rule in force, also one `teach --selection` chose.
    if let Some(selection) = info.selection() {
        scenario.learning.selection = selection;
    }
    Ok(ReviewedRun {
        seed: info.seed,
        protocol: info.protocol,
        scenario,
    })
}

/// One question as asked, with its answer.
#[derive(Debug, Clone, Copy)]
struct Asked {
    new: usize,
    other: usize,
    index: usize,
    answer: Answer,
}

/// Answers from a list (a taught run) or from the scripted expert, each
/// recorded.
struct Recorder {
    from_log: Option<std::vec::IntoIter<LoggedAnswer>>,
    /// The run's scripted answerer (ties and noise, seeded as in the run).
    expert: Box<dyn Answerer>,
    asked: Rc<RefCell<Vec<Asked>>>,
}

impl Answerer for Recorder {
    fn answer(&mut self, q: &Question<'_>) -> swarm_ppl_shared::Result<Answer> {
        let answer = match &mut self.from_log {
            None => self.expert.answer(q)?,
            Some(log) => {
                let Some(l) = log.next() else {
                    return Err(swarm_ppl_shared::Error::input(format!(
                        "answers.jsonl ends before call {} question {}: the run was interrupted there",
                        q.new.call,
                        q.index + 1
                    )));
                };
                if (l.call, l.question, l.other) != (q.new.call, q.index, q.other.call) {
                    return Err(swarm_ppl_shared::Error::input(format!(
                        "answers.jsonl answers call {} question {} (against call {}) where the archive asks call {} question {} (against call {})",
                        l.call, l.question, l.other, q.new.call, q.index, q.other.call
                    )));
                }
                l.answer
            }
        };
        self.asked.borrow_mut().push(Asked {
            new: q.new.call,
            other: q.other.call,
            index: q.index,
            answer,
        });
        Ok(answer)
    }
}

/// α of each call, from calls.csv (empty cells: none); none at all, with a
/// warning, when calls.csv cannot be read. A row is written as its call is
/// recorded, before α's update: it holds the α that chose the call's
/// demonstration, the one teaching showed.
fn alphas(dir: &Path) -> Vec<Option<f64>> {
    let path = dir.join("calls.csv");
    match read_calls(&path) {
        Ok(calls) => calls.into_iter().map(|c| c.alpha).collect(),
        Err(e) => {
            tracing::warn!("review shows no α: {e:#}");
            Vec::new()
        }
    }
}

impl Review {
    /// Load the run in `dir`.
    pub fn load(dir: &Path) -> Result<(Review, ReviewedRun)> {
        let info = reviewed_run(dir)?;
        let path = dir.join("archive.jsonl");
        let archive = read_archive(&path)?;
        if archive.is_empty() {
            bail!("{}: no expert call was made in this run", path.display());
        }
        let answers = read_answers(dir)?;
        let asked = Rc::new(RefCell::new(Vec::new()));
        let recorder = Recorder {
            from_log: answers.map(|(_, a)| a.into_iter()),
            expert: swarm_ppl_shared::teacher::noise::scripted(
                info.scenario.scripted_expert(),
                info.scenario.expert.noise,
                info.seed,
            ),
            asked: asked.clone(),
        };
        let mut teacher = Teacher::new(info.protocol, Box::new(recorder));
        for (k, item) in archive.iter().enumerate() {
            if let Err(e) = teacher.judge(&archive[..k], item.shown(), None) {
                tracing::warn!("review stops at call {}: {e}", item.call);
                break;
            }
        }
        let alphas = alphas(dir);
        // What teaching showed at call t: the α the new demonstration was
        // chosen with, calls.csv's row of call t.
        let alpha_at = |call: usize| -> Option<f64> {
            call.checked_sub(1)
                .and_then(|i| alphas.get(i).copied().flatten())
        };
        let mut replayer = Replayer::new(info.scenario.clone(), info.seed);
        let mut items = Vec::new();
        let mut given = Vec::new();
        let asked = asked.borrow().clone();
        for (id, a) in asked.iter().enumerate() {
            let new = replayer.view(&archive[a.new - 1].shown())?;
            let other = replayer.view(&archive[a.other - 1].shown())?;
            items.push(json!({
                "id": id,
                "call": a.new,
                "question": a.index,
                "alpha": alpha_at(a.new),
                "new": new,
                "other": other,
                "answer": a.answer,
            }));
            given.push(json!({
                "call": a.new,
                "question": a.index,
                "answer": a.answer,
                "alpha": alpha_at(a.new),
            }));
        }
        Ok((Review { items, given }, info))
    }

    /// Comparisons in the run.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True when the run asked nothing (one call only).
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The page's view of comparison `index`.
    pub fn snapshot(&self, index: usize) -> Option<Value> {
        if self.items.is_empty() && index == 0 {
            return Some(json!({
                "mode": "review", "status": "finished", "pending": null,
                "given": [], "review": { "index": 0, "count": 0 },
            }));
        }
        let item = self.items.get(index)?;
        Some(json!({
            "mode": "review",
            "status": "finished",
            "pending": item,
            "given": self.given,
            "review": { "index": index, "count": self.items.len() },
        }))
    }
}
