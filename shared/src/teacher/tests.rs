//! The teacher's protocols over scripted and listed answers. (That the
//! scripted all-pairs teacher asks what the archive's own judge and best
//! did, so the default keeps the numbers, is tested beside the archive, in
//! `ppl::archive`: this seam depends on no algorithm module.)

use super::*;
use crate::expert::{Outcome, EXACT};

fn reach(d: f64) -> Outcome {
    crate::expert::tests::reach(None, d)
}

/// A shown demonstration as the teacher sees it.
struct Item {
    call: usize,
    outcome: Outcome,
}

impl Showable for Item {
    fn shown(&self) -> Shown<'_> {
        Shown {
            call: self.call,
            theta: &[],
            episode: self.call as u64,
            outcome: self.outcome,
        }
    }
}

fn item(call: usize, outcome: Outcome) -> Item {
    Item { call, outcome }
}

/// Feed `outcomes` to `teacher` in order; returns the verdicts and the archive.
fn feed(teacher: &mut Teacher, outcomes: &[Outcome]) -> (Vec<Vec<Ordering>>, Vec<Item>) {
    let mut archive: Vec<Item> = Vec::new();
    let mut verdicts = Vec::new();
    for (i, &o) in outcomes.iter().enumerate() {
        let new = item(i + 1, o);
        verdicts.push(teacher.judge(&archive, new.shown(), None).unwrap());
        archive.push(new);
    }
    (verdicts, archive)
}

fn distances(n: usize, seed: u64) -> Vec<f64> {
    // A fixed pseudo-random sequence (no RNG crate needed for a test).
    let mut x = seed;
    (0..n)
        .map(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((x >> 33) % 1000) as f64
        })
        .collect()
}

#[test]
fn insertion_sorts_a_total_order_in_log_comparisons() {
    let d = distances(40, 3);
    let outcomes: Vec<Outcome> = d.iter().copied().map(reach).collect();
    let mut teacher = Teacher::scripted(EXACT, Protocol::Insertion);
    let (verdicts, _) = feed(&mut teacher, &outcomes);
    for (i, v) in verdicts.iter().enumerate() {
        for (k, &o) in v.iter().enumerate() {
            // Closer is better: the implied pair is the true one.
            assert_eq!(
                o,
                d[k].partial_cmp(&d[i]).unwrap(),
                "call {} vs {}",
                i + 1,
                k + 1
            );
        }
    }
    for (i, &asked) in teacher.asked().iter().enumerate() {
        let tiers = i; // at most i tiers before call i+1
        let bound = (usize::BITS - tiers.leading_zeros()) as usize; // ⌈log₂(tiers+1)⌉
        assert!(asked <= bound, "call {}: {asked} > {bound}", i + 1);
    }
    let best = teacher.best().unwrap();
    let min = d.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(d[best], min);
    assert_eq!(
        d.iter().position(|&x| x == min),
        Some(best),
        "ties keep the earliest"
    );
}

/// Answers from a list, then panics: the test says exactly what is asked.
struct Listed(Vec<Answer>, Vec<usize>);

impl Answerer for Listed {
    fn answer(&mut self, q: &Question<'_>) -> Result<Answer> {
        self.1.push(q.other.call);
        Ok(self.0.remove(0))
    }
}

#[test]
fn insertion_same_joins_and_skip_stays_out() {
    let o = reach(1.0);
    let answers = vec![
        // call 2 vs 1: better → order [2] [1]
        Answer::Better,
        // call 3: mid = tier 1 (call 1): same → joins [2] [1,3]
        Answer::Same,
        // call 4: 3 tiers? no, 2 tiers: mid = 1 (call 1): worse → lo = 2 → [2] [1,3] [4]
        Answer::Worse,
        // call 5: 3 tiers, mid = 1 (call 1): better → hi = 1; mid = 0 (call 2): skip
        Answer::Better,
        Answer::Skip,
    ];
    let mut teacher = Teacher::new(Protocol::Insertion, Box::new(Listed(answers, vec![])));
    let (v, _) = feed(&mut teacher, &[o; 5]);
    use Ordering::*;
    assert_eq!(v[0], Vec::<Ordering>::new());
    assert_eq!(v[1], vec![Greater]);
    assert_eq!(v[2], vec![Equal, Less]);
    assert_eq!(v[3], vec![Less, Less, Less]);
    // Call 5 beat tier 1 ({1, 3}) and so tier 2 ({4}); tier 0 unknown.
    assert_eq!(v[4], vec![Greater, Equal, Greater, Greater]);
    assert_eq!(teacher.asked(), &[0, 1, 1, 1, 2]);
    assert_eq!(teacher.best(), Some(1));
}

#[test]
fn all_pairs_skip_ends_the_call() {
    let answers = vec![Answer::Worse, Answer::Better, Answer::Skip];
    let mut teacher = Teacher::new(Protocol::AllPairs, Box::new(Listed(answers, vec![])));
    let (v, _) = feed(&mut teacher, &[reach(1.0); 3]);
    assert_eq!(v[2], vec![Ordering::Greater, Ordering::Equal]);
    assert_eq!(teacher.asked(), &[0, 1, 2]);
    // Call 3 beat call 1, the best so far (call 2 lost to call 1).
    assert_eq!(teacher.best(), Some(2));
}

#[test]
fn a_teacher_fed_out_of_step_is_refused() {
    let mut teacher = Teacher::scripted(EXACT, Protocol::Insertion);
    let archive = vec![item(1, reach(1.0))];
    let new = item(2, reach(2.0));
    let err = teacher.judge(&archive, new.shown(), None).unwrap_err();
    assert_eq!(err.kind(), crate::ErrorKind::Input);
}

#[test]
fn protocol_and_answer_names_round_trip() {
    for p in Protocol::ALL {
        assert_eq!(Protocol::parse(p.name()), Some(p));
        assert_eq!(
            serde_json::to_string(&p).unwrap(),
            format!("\"{}\"", p.name())
        );
    }
    for a in Answer::ALL {
        assert_eq!(Answer::parse(a.name()), Some(a));
    }
    assert_eq!(Protocol::default(), Protocol::AllPairs);
}

#[test]
fn choose_puts_the_expert_s_best_candidate_first_and_counts_its_questions() {
    // Distances 5, 3, 3, 1, 4: the scripted expert prefers the nearest;
    // the tie (3 vs 3) keeps the earlier.
    let candidates: Vec<Item> = [5.0, 3.0, 3.0, 1.0, 4.0]
        .iter()
        .map(|&d| item(2, reach(d)))
        .collect();
    let shown: Vec<Shown<'_>> = candidates.iter().map(Showable::shown).collect();
    let mut teacher = Teacher::scripted(EXACT, Protocol::AllPairs);
    let archive = vec![item(1, reach(2.0))];
    teacher
        .judge(&archive[..0], archive[0].shown(), None)
        .unwrap();
    assert_eq!(teacher.choose(&shown, None).unwrap(), 3);
    teacher.judge(&archive, shown[3], None).unwrap();
    // Call 2: 4 choosing questions, then 1 against the archive.
    assert_eq!(teacher.asked(), &[0, 5]);
    // Questions are numbered through the call, choosing first.
    struct Indices(std::rc::Rc<std::cell::RefCell<Vec<usize>>>);
    impl Answerer for Indices {
        fn answer(&mut self, q: &Question<'_>) -> Result<Answer> {
            self.0.borrow_mut().push(q.index);
            Ok(Answer::Worse)
        }
    }
    let log = std::rc::Rc::new(std::cell::RefCell::new(Vec::new()));
    let mut teacher = Teacher::new(Protocol::AllPairs, Box::new(Indices(log.clone())));
    let two = vec![item(1, reach(2.0)), item(2, reach(2.0))];
    teacher.judge(&two[..0], two[0].shown(), None).unwrap();
    teacher.judge(&two[..1], two[1].shown(), None).unwrap();
    assert_eq!(teacher.choose(&shown, None).unwrap(), 0);
    teacher.judge(&two, shown[0], None).unwrap();
    // Call 2: question 0; call 3: choosing 0..=3, then 4 and 5.
    assert_eq!(*log.borrow(), vec![0, 0, 1, 2, 3, 4, 5]);
    // Every question goes to the answerer; skip ends the pass.
    let answers = vec![Answer::Better, Answer::Skip];
    let mut teacher = Teacher::new(Protocol::AllPairs, Box::new(Listed(answers, vec![])));
    assert_eq!(teacher.choose(&shown, None).unwrap(), 1);
}

#[test]
fn counting_names_round_trip_and_the_default_is_per_candidate() {
    for c in Counting::ALL {
        assert_eq!(
            serde_json::to_string(&c).unwrap(),
            format!("\"{}\"", c.name())
        );
    }
    assert_eq!(Counting::default(), Counting::PerCandidate);
    // The default is left out of written settings (older files match).
    let json = serde_json::to_string(&ExpertSettings::default()).unwrap();
    assert!(!json.contains("counting"), "{json}");
    let per_iteration = ExpertSettings {
        counting: Counting::PerIteration,
        ..ExpertSettings::default()
    };
    let json = serde_json::to_string(&per_iteration).unwrap();
    assert!(json.contains(r#""counting":"per-iteration""#), "{json}");
}

#[test]
fn versus_best_asks_one_question_against_the_champion() {
    let d = distances(30, 7);
    let outcomes: Vec<Outcome> = d.iter().copied().map(reach).collect();
    let mut teacher = Teacher::scripted(EXACT, Protocol::VersusBest);
    let mut archive: Vec<Item> = Vec::new();
    let mut champion: Option<usize> = None;
    for (i, &o) in outcomes.iter().enumerate() {
        assert_eq!(teacher.versus(), champion, "call {}", i + 1);
        let new = item(i + 1, o);
        let v = teacher.judge(&archive, new.shown(), None).unwrap();
        // Every archived one but the champion is not asked.
        for (k, &o) in v.iter().enumerate() {
            if Some(k) != champion {
                assert_eq!(o, Ordering::Equal, "call {} vs {}", i + 1, k + 1);
            }
        }
        champion = match champion {
            None => Some(i),
            Some(b) => {
                // Closer is better: the asked pair is the true one.
                assert_eq!(v[b], d[b].partial_cmp(&d[i]).unwrap());
                if v[b] == Ordering::Greater {
                    Some(i)
                } else {
                    Some(b)
                }
            }
        };
        assert_eq!(teacher.best(), champion);
        archive.push(new);
    }
    let mut expected = vec![0];
    expected.extend(std::iter::repeat_n(1, outcomes.len() - 1));
    assert_eq!(teacher.asked(), expected.as_slice());
    // The champion is the closest of all (the exact expert is transitive).
    let closest = (0..d.len())
        .min_by(|&a, &b| d[a].partial_cmp(&d[b]).unwrap())
        .unwrap();
    assert_eq!(d[teacher.best().unwrap()], d[closest]);
}

#[test]
fn versus_best_keeps_the_champion_on_same_and_skip() {
    let answers = vec![Answer::Same, Answer::Skip, Answer::Better, Answer::Worse];
    let mut teacher = Teacher::new(Protocol::VersusBest, Box::new(Listed(answers, vec![])));
    let outcomes: Vec<Outcome> = (0..5).map(|i| reach(f64::from(i))).collect();
    let (verdicts, _) = feed(&mut teacher, &outcomes);
    assert_eq!(teacher.asked(), &[0, 1, 1, 1, 1]);
    assert_eq!(verdicts[1], vec![Ordering::Equal]);
    assert_eq!(verdicts[2], vec![Ordering::Equal; 2]);
    assert_eq!(verdicts[3][0], Ordering::Greater);
    assert_eq!(
        verdicts[4],
        vec![
            Ordering::Equal,
            Ordering::Equal,
            Ordering::Equal,
            Ordering::Less
        ]
    );
    assert_eq!(teacher.best(), Some(3));
}
