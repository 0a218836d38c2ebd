//! One comparison: what is asked, what can be answered, and who answers.

use crate::expert::{Expert, Outcome};
use crate::Result;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// An answer to "is the new demonstration better than this one?".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Answer {
    /// The new demonstration is better.
    Better,
    /// The new demonstration is worse.
    Worse,
    /// About the same: a tie, no preference pair.
    Same,
    /// The expert cannot tell or does not want to: the new demonstration
    /// stays out of the ranking this call (see [`crate::teacher::Protocol`]).
    Skip,
}

crate::named_enum! { Answer: Better = "better", Worse = "worse", Same = "same", Skip = "skip" }

impl Answer {
    /// The scripted expert's ordering of (new, other) as an answer.
    pub fn from_ordering(o: Ordering) -> Answer {
        match o {
            Ordering::Greater => Answer::Better,
            Ordering::Less => Answer::Worse,
            Ordering::Equal => Answer::Same,
        }
    }
}

/// One side of a comparison: a demonstration the expert is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shown<'a> {
    /// Expert call at which it is (or was) shown, 1-based.
    pub call: usize,
    /// Its policy θ (to replay it).
    pub theta: &'a [f64],
    /// Its episode index (with the run seed, fixes the start positions).
    pub episode: u64,
    /// What the expert sees of it.
    pub outcome: Outcome,
}

/// What the teacher needs of an archived demonstration: it as one side of
/// a comparison. The loop's archived policies ([`crate::ppl::Archived`])
/// implement it where they are defined, so this seam depends on no
/// algorithm module.
pub trait Showable {
    /// This demonstration as one side of a comparison.
    fn shown(&self) -> Shown<'_>;
}

/// One comparison put to the expert: the new demonstration against an
/// archived one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Question<'a> {
    /// The learner's α_t when the question is asked (PPL variants).
    pub alpha: Option<f64>,
    /// 0-based number of this question within the call (a call's
    /// [`crate::teacher::Teacher::choose`] questions come first).
    pub index: usize,
    /// The demonstration being ranked.
    pub new: Shown<'a>,
    /// The archived demonstration it is compared with.
    pub other: Shown<'a>,
}

/// Whoever answers comparisons: a script, or a person behind a page. The
/// protocol ([`crate::teacher::Teacher`]) decides which comparisons are
/// asked; the answerer only answers them.
pub trait Answerer {
    /// Answer one comparison. An error ends the run (e.g. the person's
    /// session was shut down while a question was pending).
    fn answer(&mut self, question: &Question<'_>) -> Result<Answer>;

    /// What a noisy scripted expert's noise did so far (DESIGN §6); `None`
    /// for every other answerer.
    fn noise_counts(&self) -> Option<super::NoiseCounts> {
        None
    }
}

/// The scripted expert answers from the outcomes alone, never skips.
impl Answerer for Expert {
    fn answer(&mut self, q: &Question<'_>) -> Result<Answer> {
        Ok(Answer::from_ordering(
            self.compare(&q.new.outcome, &q.other.outcome),
        ))
    }
}
