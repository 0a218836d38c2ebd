//! The expert seam: how the loop asks an expert about a newly shown
//! demonstration, whoever the expert is.
//!
//! Two things meet here and stay apart:
//!
//! - the **answerer** ([`Answerer`]) answers one comparison — "is the new
//!   demonstration better than this one?" — with better, worse, about the
//!   same or skip. The scripted experts of [`crate::expert`] answer from the
//!   outcomes; a person answers through a web page (the orchestrator's
//!   `teach`).
//! - the **protocol** ([`Protocol`]) decides which comparisons a call asks
//!   and which preference pairs the answers give the RankSVM: every archived
//!   demonstration (all-pairs), a binary insertion into the archive's
//!   current order (insertion), or the best so far alone (versus-best,
//!   APRIL's). It works with any answerer.
//!
//! The loop holds a [`Teacher`] (protocol + answerer) and never knows which
//! kind of answerer it has.
//!
//! **Skip** ends the call's questions. All-pairs: the comparisons not asked
//! give no pair. Insertion: the answers given still bound the new
//! demonstration (pairs with the tiers they separate it from), but it stays
//! out of the order — it is never a parent and later calls give no pair
//! with it. Versus-best: the one question gives no pair and the best stays.

mod answer;
mod insertion;
pub mod noise;
mod protocol;

pub use answer::{Answer, Answerer, Question, Showable, Shown};
pub use noise::{Noise, NoiseCounts, NoiseModel, NoisyExpert};
pub use protocol::{Counting, ExpertSettings, Protocol};

use crate::expert::Expert;
use crate::{Error, Result};
use insertion::{Placement, Ranking};
use std::cmp::Ordering;

/// The demonstration a call ranks and the α shown with it.
#[derive(Clone, Copy)]
struct Asking<'a> {
    new: Shown<'a>,
    alpha: Option<f64>,
}

/// What a protocol gives back: the verdict against each archived
/// demonstration, and how many questions it asked.
type Placed = (Vec<Ordering>, usize);

/// A protocol and an answerer: what the loop asks (DESIGN §5 "show").
pub struct Teacher {
    protocol: Protocol,
    answerer: Box<dyn Answerer>,
    /// `relations[i][k]`: how demonstration i was judged against k < i
    /// (`Greater`: i is better; `Equal`: tie or not known).
    relations: Vec<Vec<Ordering>>,
    /// The insertion protocol's order.
    ranking: Ranking,
    /// Comparisons asked at each call.
    asked: Vec<usize>,
    /// Comparisons [`Teacher::choose`] asked for the call not yet judged
    /// (counted in that call's [`Teacher::asked`]).
    asked_choosing: usize,
}

impl std::fmt::Debug for Teacher {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Teacher")
            .field("protocol", &self.protocol)
            .field("calls", &self.relations.len())
            .finish_non_exhaustive()
    }
}

impl Teacher {
    /// `answerer` asked by `protocol`.
    pub fn new(protocol: Protocol, answerer: Box<dyn Answerer>) -> Self {
        Teacher {
            protocol,
            answerer,
            relations: Vec::new(),
            ranking: Ranking::default(),
            asked: Vec::new(),
            asked_choosing: 0,
        }
    }

    /// The scripted expert asked by `protocol`.
    pub fn scripted(expert: Expert, protocol: Protocol) -> Self {
        Self::new(protocol, Box::new(expert))
    }

    /// The scripted expert under `noise` (its stream derived from
    /// `run_seed`), asked by `protocol`; `Noise::None` is [`Teacher::scripted`].
    pub fn scripted_noisy(expert: Expert, noise: Noise, run_seed: u64, protocol: Protocol) -> Self {
        Self::new(protocol, noise::scripted(expert, noise, run_seed))
    }

    /// What the answerer's noise did so far: `None` unless it is a noisy
    /// scripted expert.
    pub fn noise_counts(&self) -> Option<NoiseCounts> {
        self.answerer.noise_counts()
    }

    /// The protocol.
    pub fn protocol(&self) -> Protocol {
        self.protocol
    }

    /// Comparisons asked at each call so far.
    pub fn asked(&self) -> &[usize] {
        &self.asked
    }

    /// Rank `new` against `archive` (every demonstration shown before it,
    /// in call order): for each archived one, `Greater` when the expert
    /// prefers `new`, `Less` when it prefers the archived one, `Equal` for
    /// a tie or no answer. `alpha` is shown to a person.
    pub fn judge(
        &mut self,
        archive: &[impl Showable],
        new: Shown<'_>,
        alpha: Option<f64>,
    ) -> Result<Vec<Ordering>> {
        if archive.len() != self.relations.len() {
            return Err(Error::input(format!(
                "the teacher has judged {} demonstrations but the archive holds {}: \
                 one teacher per run, fed every shown demonstration",
                self.relations.len(),
                archive.len()
            )));
        }
        let (against, asked) = match self.protocol {
            Protocol::AllPairs => self.all_pairs(archive, Asking { new, alpha })?,
            Protocol::Insertion => self.insertion(archive, Asking { new, alpha })?,
            Protocol::VersusBest => self.versus_best(archive, Asking { new, alpha })?,
        };
        self.relations.push(against.clone());
        self.asked
            .push(std::mem::take(&mut self.asked_choosing) + asked);
        Ok(against)
    }

    /// Which of `candidates` (demonstrations of one call, none archived
    /// yet) the expert puts first: a king-of-the-hill pass in order, each
    /// candidate asked against the one holding first place so far
    /// (`candidates.len() − 1` comparisons at most). `Better` takes first
    /// place; `Worse` and `Same` keep it (ties keep the earlier); `Skip`
    /// ends the pass with the holder chosen. Nothing is learned from these
    /// answers: the chosen one is then shown with [`Teacher::judge`], and
    /// the comparisons count in that call's [`Teacher::asked`] (and number
    /// its questions: [`Question::index`] runs on through `judge`'s, so no
    /// two questions of one call share an index). Used by
    /// Expert-Only's per-iteration counting (DESIGN §6).
    pub fn choose(&mut self, candidates: &[Shown<'_>], alpha: Option<f64>) -> Result<usize> {
        let mut first = 0;
        for (k, &new) in candidates.iter().enumerate().skip(1) {
            let answer = self.ask(Asking { new, alpha }, 0, candidates[first])?;
            self.asked_choosing += 1;
            match answer {
                Answer::Better => first = k,
                Answer::Worse | Answer::Same => {}
                Answer::Skip => break,
            }
        }
        Ok(first)
    }

    /// Put `call.new` against `other` as the call's question `asked`
    /// (numbered after the call's [`Teacher::choose`] questions).
    fn ask(&mut self, call: Asking<'_>, asked: usize, other: Shown<'_>) -> Result<Answer> {
        self.answerer.answer(&Question {
            alpha: call.alpha,
            index: self.asked_choosing + asked,
            new: call.new,
            other,
        })
    }

    fn all_pairs(&mut self, archive: &[impl Showable], call: Asking<'_>) -> Result<Placed> {
        let mut against = vec![Ordering::Equal; archive.len()];
        for (k, other) in archive.iter().enumerate() {
            match self.ask(call, k, other.shown())? {
                Answer::Better => against[k] = Ordering::Greater,
                Answer::Worse => against[k] = Ordering::Less,
                Answer::Same => {}
                Answer::Skip => return Ok((against, k + 1)),
            }
        }
        Ok((against, archive.len()))
    }

    /// One question: `call.new` against [`Teacher::best`]; every other
    /// archived demonstration stays `Equal` (not asked). Nothing to ask on
    /// an empty archive.
    fn versus_best(&mut self, archive: &[impl Showable], call: Asking<'_>) -> Result<Placed> {
        let mut against = vec![Ordering::Equal; archive.len()];
        let Some(best) = self.best() else {
            return Ok((against, 0));
        };
        against[best] = match self.ask(call, 0, archive[best].shown())? {
            Answer::Better => Ordering::Greater,
            Answer::Worse => Ordering::Less,
            Answer::Same | Answer::Skip => Ordering::Equal,
        };
        Ok((against, 1))
    }

    /// The archived demonstration a call's only question is put against
    /// under versus-best (the best so far, before the call); `None` for the
    /// other protocols, which ask more than one.
    pub fn versus(&self) -> Option<usize> {
        match self.protocol {
            Protocol::VersusBest => self.best(),
            Protocol::AllPairs | Protocol::Insertion => None,
        }
    }

    fn insertion(&mut self, archive: &[impl Showable], call: Asking<'_>) -> Result<Placed> {
        let (mut lo, mut hi) = (0, self.ranking.tiers());
        let mut asked = 0;
        let placement = loop {
            if lo >= hi {
                break Placement::NewTier { at: lo };
            }
            let mid = (lo + hi) / 2;
            let other = archive[self.ranking.representative(mid)].shown();
            let answer = self.ask(call, asked, other)?;
            asked += 1;
            match answer {
                Answer::Better => hi = mid,
                Answer::Worse => lo = mid + 1,
                Answer::Same => break Placement::Join { tier: mid },
                Answer::Skip => break Placement::Unranked { lo, hi },
            }
        };
        let n = archive.len();
        let against = self.ranking.verdict(n, placement);
        self.ranking.place(n, placement);
        Ok((against, asked))
    }

    /// The archive's best demonstration by the expert (the parent of the
    /// next self-training phase). All-pairs: the first one no later
    /// demonstration beat (ties keep the earlier). Versus-best: the same
    /// rule, which there reads as the champion — each call's only answer
    /// is against the best, and the new one takes its place when it is
    /// answered better (a noisy "better" too: the latest answer wins, no
    /// earlier one is revisited; DESIGN §13 "versus-best"). Insertion: the
    /// earliest of the best tier; the first shown when nothing is ranked.
    pub fn best(&self) -> Option<usize> {
        match self.protocol {
            Protocol::AllPairs | Protocol::VersusBest => {
                let mut best: Option<usize> = None;
                for (i, row) in self.relations.iter().enumerate() {
                    best = match best {
                        Some(b) if row[b] != Ordering::Greater => Some(b),
                        _ => Some(i),
                    };
                }
                best
            }
            Protocol::Insertion => self
                .ranking
                .best()
                .or((!self.relations.is_empty()).then_some(0)),
        }
    }
}

#[cfg(test)]
mod tests;
