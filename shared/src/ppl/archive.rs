//! The archive Π_t of shown policies and the expert's [`Verdict`] on a new
//! one, shared by the robot tasks' loop (items [`Archived`]) and the 2-D
//! RiverSwim's enumeration (its own items, see [`Shown`]); and the
//! interleaved concatenation of the robots' μ's the RankSVM learns on.

use crate::bvr::Mu;
use crate::demonstrator::Demonstration;
use crate::expert::{Expert, Outcome};
use crate::teacher;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// One policy shown to the expert.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Archived {
    /// Expert call at which it was shown (1-based).
    pub call: usize,
    /// Its parameters θ.
    pub theta: Vec<f64>,
    /// Episode index of its demonstration (fixes the start positions).
    pub episode: u64,
    /// μ per robot, as the agents archived them.
    pub mu: Vec<Mu>,
    /// What the expert saw.
    pub outcome: Outcome,
    /// Its true return (reported, never used by the learner).
    pub true_return: f64,
}

/// What the archive needs of a shown policy: what the expert saw of it and
/// its true return.
pub trait Shown {
    /// What the expert saw.
    fn outcome(&self) -> &Outcome;
    /// Its true return (reported, never used by a learner).
    fn true_return(&self) -> f64;
}

impl Shown for Archived {
    fn outcome(&self) -> &Outcome {
        &self.outcome
    }
    fn true_return(&self) -> f64 {
        self.true_return
    }
}

/// An archived policy as one side of the teacher's comparisons (its θ and
/// episode replay it for a person).
impl teacher::Showable for Archived {
    fn shown(&self) -> teacher::Shown<'_> {
        teacher::Shown {
            call: self.call,
            theta: &self.theta,
            episode: self.episode,
            outcome: self.outcome,
        }
    }
}

/// The expert's verdicts on a new policy against the archive.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// `compare(new, archived[i])` for every archived i (`Equal` when not
    /// asked).
    pub against: Vec<Ordering>,
    /// Under versus-best, the one archived policy asked about: the best so
    /// far (`None` for the protocols that ask more).
    pub versus: Option<usize>,
}

impl Verdict {
    /// A verdict from comparisons with every archived policy.
    pub fn all(against: Vec<Ordering>) -> Verdict {
        Verdict {
            against,
            versus: None,
        }
    }

    /// The expert prefers the new policy to every archived one. False on an
    /// empty archive (there is nothing to beat); no run asks then: α is
    /// updated only after selections made with two or more policies shown.
    /// Under versus-best: it beats the best so far, the only one asked,
    /// which by the expert's order beats the rest (DESIGN §13 "versus-best").
    pub fn beats_all(&self) -> bool {
        if let Some(best) = self.versus {
            return self.against[best] == Ordering::Greater;
        }
        !self.against.is_empty() && self.against.iter().all(|&o| o == Ordering::Greater)
    }

    /// The expert prefers the new policy to the one shown just before.
    /// Under versus-best: it beats the best so far, as
    /// [`Verdict::beats_all`] (the previous one was not asked unless it is
    /// the best).
    pub fn beats_previous(&self) -> bool {
        if self.versus.is_some() {
            return self.beats_all();
        }
        self.against.last() == Some(&Ordering::Greater)
    }
}

/// Π_t: every shown policy, in call order.
#[derive(Debug, Clone)]
pub struct Archive<T = Archived> {
    items: Vec<T>,
}

impl<T> Default for Archive<T> {
    fn default() -> Self {
        Archive { items: Vec::new() }
    }
}

impl<T: Shown> Archive<T> {
    /// The archived policies.
    pub fn items(&self) -> &[T] {
        &self.items
    }

    /// Number of archived policies.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True when nothing was shown yet.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// The expert ranks `outcome` against every archived policy.
    pub fn judge(&self, expert: &Expert, outcome: &Outcome) -> Verdict {
        Verdict::all(
            self.items
                .iter()
                .map(|a| expert.compare(outcome, a.outcome()))
                .collect(),
        )
    }

    /// Add a shown policy.
    pub fn push(&mut self, item: T) {
        self.items.push(item);
    }

    /// Index of the archive's best policy by the expert: the first one no
    /// later policy beats strictly (ties keep the earlier).
    pub fn best(&self, expert: &Expert) -> Option<usize> {
        let mut best = None;
        for (i, item) in self.items.iter().enumerate() {
            match best {
                None => best = Some(i),
                Some(b) => {
                    if expert.compare(item.outcome(), self.items[b].outcome()) == Ordering::Greater
                    {
                        best = Some(i);
                    }
                }
            }
        }
        best
    }

    /// Best true return so far (for the reported curve).
    pub fn best_true_return(&self) -> f64 {
        self.items
            .iter()
            .map(Shown::true_return)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Build an [`Archived`] from a demonstration.
pub fn archived(call: usize, theta: &[f64], demo: &Demonstration, mu: Vec<Mu>) -> Archived {
    Archived {
        call,
        theta: theta.to_vec(),
        episode: demo.episode,
        mu,
        true_return: demo.outcome.true_return(),
        outcome: demo.outcome,
    }
}

/// Concatenate the robots' μ's into one feature vector for the RankSVM.
///
/// Robot a's state i goes to index `i·N + a` (interleaved rather than
/// end-to-end): each robot's table grows on its own, and interleaving keeps
/// every index fixed as they grow, so the zero padding of DESIGN §3 still
/// holds for the concatenation. J = ⟨w, μ⟩ = Σ_a ⟨w_a, μ_a⟩ with
/// w_a = (w\[a\], w\[N+a\], w\[2N+a\], …) — see [`weight_slices`].
pub fn interleave(mus: &[Mu]) -> Mu {
    let n = mus.len() as u32;
    let mut entries: Vec<(u32, f64)> = mus
        .iter()
        .enumerate()
        .flat_map(|(a, mu)| mu.entries.iter().map(move |&(i, v)| (i * n + a as u32, v)))
        .collect();
    entries.sort_by_key(|&(i, _)| i);
    Mu { entries }
}

/// Split a weight vector of interleaved features into the robots' slices.
pub fn weight_slices(w: &[f64], robots: usize) -> Vec<Vec<f64>> {
    (0..robots)
        .map(|a| w.iter().skip(a).step_by(robots).copied().collect())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaving_keeps_j_as_sum_of_slices() {
        let m0 = Mu::from_dense(&[0.5, 0.0, 0.5]);
        let m1 = Mu::from_dense(&[0.25, 0.75]);
        let cat = interleave(&[m0.clone(), m1.clone()]);
        let w: Vec<f64> = (0..8).map(|k| k as f64 * 0.1 - 0.3).collect();
        let s = weight_slices(&w, 2);
        let direct = cat.dot(&w);
        let split = m0.dot(&s[0]) + m1.dot(&s[1]);
        assert!((direct - split).abs() < 1e-12);
    }

    #[test]
    fn best_keeps_earliest_among_ties() {
        use crate::expert::MAZE_TIE;
        let mut a = Archive::default();
        for (call, d) in [(1, 300.0), (2, 100.0), (3, 90.0)] {
            a.push(Archived {
                call,
                theta: vec![],
                episode: 0,
                mu: vec![],
                outcome: Outcome::Reach {
                    arrival: None,
                    min_distance: d,
                    horizon: 2000,
                    myopic: None,
                },
                true_return: -d,
            });
        }
        assert_eq!(a.best(&MAZE_TIE), Some(1));
    }

    /// The default protocol keeps the numbers: the scripted all-pairs
    /// teacher gives the archive's own judge and best at every call.
    #[test]
    fn scripted_all_pairs_teacher_is_the_archives_judge_and_best() {
        use crate::expert::MAZE_TIE;
        use crate::teacher::{Protocol, Teacher};
        let mut scripted = Teacher::scripted(MAZE_TIE, Protocol::AllPairs);
        let mut archive = Archive::default();
        // A fixed pseudo-random sequence of distances, with repeats (ties).
        let mut x = 7u64;
        for call in 1..=30 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let outcome = Outcome::Reach {
                arrival: None,
                min_distance: ((x >> 33) % 1000) as f64,
                horizon: 2000,
                myopic: None,
            };
            let expected = archive.judge(&MAZE_TIE, &outcome).against;
            let new = Archived {
                call,
                theta: vec![],
                episode: call as u64,
                mu: vec![],
                outcome,
                true_return: outcome.true_return(),
            };
            let got = scripted
                .judge(archive.items(), teacher::Showable::shown(&new), None)
                .unwrap();
            assert_eq!(got, expected, "call {call}");
            archive.push(new);
            assert_eq!(scripted.best(), archive.best(&MAZE_TIE), "call {call}");
            assert_eq!(scripted.asked()[call - 1], call - 1);
        }
    }

    #[test]
    fn verdicts() {
        use Ordering::{Equal, Greater, Less};
        let v = |against: &[Ordering]| Verdict::all(against.to_vec());
        assert!(!v(&[]).beats_all() && !v(&[]).beats_previous());
        assert!(v(&[Greater, Greater]).beats_all());
        assert!(!v(&[Greater, Equal]).beats_all() && !v(&[Greater, Equal]).beats_previous());
        assert!(!v(&[Less, Greater]).beats_all() && v(&[Less, Greater]).beats_previous());
    }
}
