//! SVM^rank's file format (DESIGN §4), so results can be cross-checked with
//! other rankers:
//!
//! ```text
//! # comment line
//! <target> qid:<qid> <index>:<value> <index>:<value> ... # info
//! ```
//!
//! As in SVM^rank: indices start at 1 and increase along a line, qids are
//! non-negative and never decrease down the file, a missing `qid:` means
//! qid 0, blank lines and everything after `#` are ignored (the text after
//! `#` on an example line is kept as the item's [`Item::info`]). Pairs are
//! made only within a qid, the higher target is preferred, equal targets
//! give no pair; each run of one qid is one ranking.
//!
//! ```
//! use swarm_ppl_shared::rank::svmlight;
//! let text = "3 qid:1 1:1 2:0.5 # best\n1 qid:1 2:1\n1 qid:2 1:1\n2 qid:2 3:1\n";
//! let ranking = svmlight::parse(text, "train.dat")?;
//! let problem = ranking.to_problem();
//! assert_eq!((problem.queries, problem.dims), (2, 3));
//! assert_eq!(problem.pairs, vec![(0, 1), (3, 2)]);
//! assert_eq!(svmlight::parse(&svmlight::format(&ranking)?, "again")?, ranking);
//! # Ok::<(), swarm_ppl_shared::Error>(())
//! ```

use super::RankProblem;
use crate::bvr::Mu;
use crate::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// The largest feature index accepted. w is dense, so an index bounds its
/// allocation (80 MB here); DESIGN §4's problems have ≤ ~1000 dims.
pub const MAX_FEATURE_INDEX: u64 = 10_000_000;

/// One example line.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// The target: a higher target is preferred within the qid.
    pub target: f64,
    /// The ranking (query) the item belongs to.
    pub qid: u64,
    /// The features; index 0 here is feature 1 in the file.
    pub features: Mu,
    /// The text after `#` on the line, trimmed (empty if none).
    pub info: String,
}

/// The examples of a file, in file order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ranking {
    /// The example lines.
    pub items: Vec<Item>,
}

impl Ranking {
    /// The problem: one ranking per run of equal qids, pairs within it.
    pub fn to_problem(&self) -> RankProblem {
        let mut problem = RankProblem::new();
        let mut start = 0;
        while start < self.items.len() {
            let qid = self.items[start].qid;
            let len = self.items[start..]
                .iter()
                .take_while(|it| it.qid == qid)
                .count();
            let group = &self.items[start..start + len];
            problem.push_query(group.iter().map(|it| (it.features.clone(), it.target)));
            start += len;
        }
        problem
    }

    /// One ranking per pair of `problem` (qids 1, 2, …), each of two lines:
    /// the preferred item with target 2, the other with target 1, and
    /// `# item K` naming the item. This writes any set of pairs, also the
    /// cyclic ones a noisy teacher gives, which no single ranking can hold
    /// ([`Ranking::from_problem`] refuses them). Read back, it is the same
    /// problem (P) under the `sum` convention (`rank fit --c-convention sum`):
    /// `svmrank` would divide C by the number of pairs, one per ranking.
    pub fn one_ranking_per_pair(problem: &RankProblem) -> Result<Ranking> {
        problem.validate()?;
        let mut items = Vec::with_capacity(2 * problem.pairs.len());
        for (k, &(p, o)) in problem.pairs.iter().enumerate() {
            for (item, target) in [(p, 2.0), (o, 1.0)] {
                items.push(Item {
                    target,
                    qid: k as u64 + 1,
                    features: problem.features[item].clone(),
                    info: format!("item {item}"),
                });
            }
        }
        Ok(Ranking { items })
    }

    /// A single ranking (qid 1) whose pairs are exactly `problem`'s: each
    /// item's target is the number of items it is preferred to, which
    /// reproduces the pairs whenever they are those of a total preorder.
    /// Errors (kind Input) for several rankings or for pairs no total
    /// preorder gives (a missing pair, a cycle, a duplicate).
    pub fn from_problem(problem: &RankProblem) -> Result<Ranking> {
        problem.validate()?;
        if problem.queries > 1 {
            return Err(Error::input(format!(
                "the problem has {} rankings; only a single one can be written back",
                problem.queries
            ))
            .with_hint("build a Ranking with one qid per ranking instead"));
        }
        let mut beaten = vec![0usize; problem.features.len()];
        for &(p, _) in &problem.pairs {
            beaten[p] += 1;
        }
        let ranking = Ranking {
            items: problem
                .features
                .iter()
                .zip(&beaten)
                .map(|(f, &b)| Item {
                    target: b as f64,
                    qid: 1,
                    features: f.clone(),
                    info: String::new(),
                })
                .collect(),
        };
        let mut expected = ranking.to_problem().pairs;
        let mut got = problem.pairs.clone();
        expected.sort_unstable();
        got.sort_unstable();
        if expected != got {
            let extra = got.iter().find(|p| expected.binary_search(p).is_err());
            let missing = expected.iter().find(|p| got.binary_search(p).is_err());
            let why = match (extra, missing) {
                (_, Some(&(p, o))) => format!("it lacks the pair ({p}, {o})"),
                (Some(&(p, o)), None) => format!("the pair ({p}, {o}) contradicts the others"),
                (None, None) => "it repeats a pair".to_string(),
            };
            return Err(Error::input(format!(
                "the pairs are not those of a total preorder: {why}"
            ))
            .with_hint("write problems built with push_ranked, or build a Ranking yourself"));
        }
        Ok(ranking)
    }
}

/// Parse SVM^rank text; `name` (usually the file name) prefixes errors as
/// `name:line: what`.
pub fn parse(text: &str, name: &str) -> Result<Ranking> {
    let mut items = Vec::new();
    let mut last_qid: Option<u64> = None;
    for (k, raw) in text.lines().enumerate() {
        let at = |what: String, hint: &str| {
            Error::input(format!("{name}:{}: {what}", k + 1)).with_hint(hint.to_string())
        };
        let (data, info) = match raw.split_once('#') {
            Some((d, i)) => (d, i.trim()),
            None => (raw, ""),
        };
        let mut tokens = data.split_whitespace().peekable();
        let Some(target_text) = tokens.next() else {
            continue; // blank or comment-only line
        };
        let target = parse_number(target_text)
            .ok_or_else(|| at(format!("target `{target_text}` is not a number"), LINE_HINT))?;
        let mut qid = 0;
        if let Some(q) = tokens.peek().and_then(|t| t.strip_prefix("qid:")) {
            qid = q.parse::<u64>().map_err(|_| {
                at(
                    format!("qid `{q}` is not a non-negative integer"),
                    "write qid:<integer>, e.g. qid:1",
                )
            })?;
            tokens.next();
        }
        let mut entries: Vec<(u32, f64)> = Vec::new();
        let mut last_index = 0u64;
        for token in tokens {
            let Some((index_text, value_text)) = token.split_once(':') else {
                return Err(at(format!("`{token}` is not <index>:<value>"), LINE_HINT));
            };
            if index_text == "qid" {
                return Err(at(
                    "qid: must come right after the target".to_string(),
                    LINE_HINT,
                ));
            }
            let index = index_text.parse::<u64>().map_err(|_| {
                at(
                    format!("feature index `{index_text}` is not a positive integer"),
                    LINE_HINT,
                )
            })?;
            if index == 0 {
                return Err(at(
                    "feature index 0 (indices start at 1)".to_string(),
                    "number features from 1, as SVM^rank does",
                ));
            }
            if index > MAX_FEATURE_INDEX {
                return Err(at(
                    format!("feature index {index} is larger than {MAX_FEATURE_INDEX}"),
                    "renumber the features densely from 1",
                ));
            }
            if index <= last_index {
                return Err(at(
                    format!("feature index {index} after {last_index} (indices must increase)"),
                    "sort each line's features by index and merge repeated indices",
                ));
            }
            last_index = index;
            let value = parse_number(value_text).ok_or_else(|| {
                at(
                    format!("value `{value_text}` of feature {index} is not a finite number"),
                    LINE_HINT,
                )
            })?;
            if value != 0.0 {
                // index ≤ MAX_FEATURE_INDEX < u32::MAX, checked above.
                entries.push(((index - 1) as u32, value));
            }
        }
        if let Some(prev) = last_qid.filter(|&p| qid < p) {
            return Err(at(
                format!("qid {qid} after qid {prev}"),
                "SVM^rank needs the lines sorted by qid, in increasing order",
            ));
        }
        last_qid = Some(qid);
        items.push(Item {
            target,
            qid,
            features: Mu { entries },
            info: info.to_string(),
        });
    }
    Ok(Ranking { items })
}

/// What every line must look like.
const LINE_HINT: &str = "each line is `<target> qid:<q> <index>:<value> ... # info`";

/// A finite f64, or None.
fn parse_number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Read and parse an SVM^rank file; errors name the file and the line.
pub fn read(path: impl AsRef<Path>) -> Result<Ranking> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
        Error::input(format!("{name}:{line}: not UTF-8 text"))
            .with_hint("SVM^rank files are plain ASCII text")
    })?;
    parse(&text, &name)
}

/// Read an SVM^rank file straight into a [`RankProblem`].
pub fn read_problem(path: impl AsRef<Path>) -> Result<RankProblem> {
    Ok(read(path)?.to_problem())
}

/// The SVM^rank text of `ranking`, one line per item. Errors (kind Input)
/// for what SVM^rank could not read back: non-finite numbers, decreasing
/// qids.
pub fn format(ranking: &Ranking) -> Result<String> {
    let mut out = String::new();
    let mut last_qid = 0;
    for (k, item) in ranking.items.iter().enumerate() {
        let bad = |what: String| {
            Error::input(format!("item {k}: {what}"))
                .with_hint("SVM^rank files hold finite numbers, with qids in increasing order")
        };
        if item.qid < last_qid {
            return Err(bad(format!("qid {} after qid {last_qid}", item.qid)));
        }
        last_qid = item.qid;
        if !item.target.is_finite() {
            return Err(bad(format!("target {}", item.target)));
        }
        write!(out, "{} qid:{}", number(item.target), item.qid).expect("writing to a String");
        let mut entries = item.features.entries.clone();
        entries.sort_by_key(|&(i, _)| i);
        let mut last_index = None;
        for (i, v) in entries {
            if !v.is_finite() {
                return Err(bad(format!("feature {} has value {v}", i as u64 + 1)));
            }
            if last_index == Some(i) {
                return Err(bad(format!("feature {} appears twice", i as u64 + 1)));
            }
            last_index = Some(i);
            if v != 0.0 {
                write!(out, " {}:{}", i as u64 + 1, number(v)).expect("writing to a String");
            }
        }
        if !item.info.is_empty() {
            // A line break in the info would start a new example.
            let info = item.info.replace(['\n', '\r'], " ");
            write!(out, " # {}", info.trim()).expect("writing to a String");
        }
        out.push('\n');
    }
    Ok(out)
}

/// Write `ranking` to `path` in SVM^rank's format.
pub fn write(path: impl AsRef<Path>, ranking: &Ranking) -> Result<()> {
    let text = format(ranking)?;
    std::fs::write(path.as_ref(), text).map_err(|e| Error::io(path, e))
}

/// Shortest text that reads back as exactly `v`; exponent notation for
/// very small or large magnitudes keeps lines short.
fn number(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
