//! `DIR/answers.jsonl`: every answer a person gave, appended and fsynced
//! before the page moves on, so a killed `teach` started again with the
//! same command replays them and resumes at the same question.
//!
//! Line 1 names the run the answers belong to ([`RunIdentity`]); every
//! further line is one [`LoggedAnswer`].

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use swarm_ppl_shared::ppl::Selection;
use swarm_ppl_shared::teacher::Answer;

/// What fixes the questions a run asks: answers given to one run cannot be
/// replayed into another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunIdentity {
    /// Run seed.
    pub seed: u64,
    /// The algorithm.
    pub algorithm: crate::results::AlgorithmName,
    /// Protocol name.
    pub protocol: String,
    /// Selection rule name (`learning.selection` or `teach --selection`);
    /// absent in logs made before it was recorded, which were all `ppl`,
    /// and not written when `ppl`, so those logs' header is as it was.
    #[serde(
        default = "default_selection",
        skip_serializing_if = "is_default_selection"
    )]
    pub selection: String,
    /// Robots per episode.
    pub robots: usize,
    /// The scenario's TOML text.
    pub scenario: String,
}

fn default_selection() -> String {
    Selection::default().name().to_string()
}

fn is_default_selection(name: &str) -> bool {
    name == Selection::default().name()
}

/// One answer: which question it answers and what it says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoggedAnswer {
    /// The expert call whose new demonstration is being ranked.
    pub call: usize,
    /// 0-based number of the question within the call.
    pub question: usize,
    /// The call of the archived demonstration it was compared with.
    pub other: usize,
    /// The answer.
    pub answer: Answer,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Header {
    run: RunIdentity,
}

/// The open log: answers read back at start, the file to append to.
#[derive(Debug)]
pub struct AnswerLog {
    path: PathBuf,
    file: File,
}

/// The file's name in a run directory.
pub const ANSWERS_FILE: &str = "answers.jsonl";

impl AnswerLog {
    /// Open `dir/answers.jsonl` for `identity`: create it, or read back the
    /// answers it holds (refused when it belongs to another run). A last
    /// line cut short by a kill is dropped: its answer was never
    /// acknowledged to the page.
    pub fn open(dir: &Path, identity: &RunIdentity) -> Result<(AnswerLog, Vec<LoggedAnswer>)> {
        let path = dir.join(ANSWERS_FILE);
        let mut answers = Vec::new();
        let mut keep = 0u64;
        if path.exists() {
            let (read, header, len) = read_lines(&path)?;
            if let Some(header) = header {
                check_identity(&path, &header.run, identity)?;
            }
            answers = read;
            keep = len;
        }
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .with_context(|| format!("opening {}", path.display()))?;
        if file.metadata()?.len() != keep {
            file.set_len(keep)
                .with_context(|| format!("dropping the cut last line of {}", path.display()))?;
        }
        let mut log = AnswerLog { path, file };
        if keep == 0 {
            log.append_line(&serde_json::to_string(&Header {
                run: identity.clone(),
            })?)?;
        }
        Ok((log, answers))
    }

    /// Append one answer and fsync it.
    pub fn append(&mut self, answer: &LoggedAnswer) -> Result<()> {
        self.append_line(&serde_json::to_string(answer)?)
    }

    fn append_line(&mut self, line: &str) -> Result<()> {
        self.file
            .write_all(format!("{line}\n").as_bytes())
            .and_then(|()| self.file.sync_data())
            .with_context(|| format!("appending to {}", self.path.display()))
    }
}

/// Read the answers of a finished or interrupted run (for review): None
/// when the run has no answers file.
pub fn read_answers(dir: &Path) -> Result<Option<(RunIdentity, Vec<LoggedAnswer>)>> {
    let path = dir.join(ANSWERS_FILE);
    if !path.exists() {
        return Ok(None);
    }
    let (answers, header, _) = read_lines(&path)?;
    let Some(header) = header else {
        bail!("{}: empty (no run header on line 1)", path.display());
    };
    Ok(Some((header.run, answers)))
}

/// The answers, the header, and the byte length of the whole lines kept.
fn read_lines(path: &Path) -> Result<(Vec<LoggedAnswer>, Option<Header>, u64)> {
    let file = File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut reader = BufReader::new(file);
    let (mut answers, mut header, mut kept) = (Vec::new(), None, 0u64);
    let mut line = String::new();
    for number in 1.. {
        line.clear();
        let n = reader
            .read_line(&mut line)
            .with_context(|| format!("reading {}", path.display()))?;
        if n == 0 {
            break;
        }
        if !line.ends_with('\n') {
            tracing::warn!(
                file = %path.display(),
                line = number,
                "dropping a last line cut short (killed while writing): that answer was never acknowledged"
            );
            break;
        }
        let text = line.trim_end();
        if number == 1 {
            header = Some(serde_json::from_str::<Header>(text).with_context(|| {
                format!(
                    "{}:1: expected the run header {{\"run\":{{\"seed\":…}}}}",
                    path.display()
                )
            })?);
        } else {
            answers.push(serde_json::from_str::<LoggedAnswer>(text).with_context(|| {
                format!(
                    "{}:{number}: expected {{\"call\":k,\"question\":q,\"other\":j,\"answer\":\"better|worse|same|skip\"}}",
                    path.display()
                )
            })?);
        }
        kept += n as u64;
    }
    Ok((answers, header, kept))
}

fn check_identity(path: &Path, found: &RunIdentity, wanted: &RunIdentity) -> Result<()> {
    let differs = [
        ("seed", found.seed != wanted.seed),
        ("algorithm", found.algorithm != wanted.algorithm),
        ("protocol", found.protocol != wanted.protocol),
        ("selection", found.selection != wanted.selection),
        ("robots", found.robots != wanted.robots),
        ("scenario", found.scenario != wanted.scenario),
    ];
    if let Some((field, _)) = differs.iter().find(|(_, d)| *d) {
        bail!(
            "{} holds the answers of another run (its {field} differs from this command's): \
             run the command that made it, or choose another --out",
            path.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn identity(selection: &str) -> RunIdentity {
        RunIdentity {
            seed: 1,
            algorithm: "ppl-bvr".into(),
            protocol: "versus-best".to_string(),
            selection: selection.to_string(),
            robots: 1,
            scenario: "name = \"x\"\n".to_string(),
        }
    }

    #[test]
    fn a_session_with_another_selection_is_refused_and_an_older_log_reads_as_ppl() {
        let tmp = tempfile::tempdir().unwrap();
        let (mut log, given) = AnswerLog::open(tmp.path(), &identity("aeus")).unwrap();
        assert!(given.is_empty());
        let answer = LoggedAnswer {
            call: 2,
            question: 0,
            other: 1,
            answer: Answer::Better,
        };
        log.append(&answer).unwrap();
        drop(log);
        let e = AnswerLog::open(tmp.path(), &identity("ensemble")).unwrap_err();
        assert!(e.to_string().contains("its selection differs"), "{e}");
        let (_, given) = AnswerLog::open(tmp.path(), &identity("aeus")).unwrap();
        assert_eq!(given, [answer]);

        // A log of before selections: its header has no such key, and
        // reads as the default; a default one is written the same way.
        let old = tempfile::tempdir().unwrap();
        drop(AnswerLog::open(old.path(), &identity("ppl")).unwrap());
        let text = std::fs::read_to_string(old.path().join(ANSWERS_FILE)).unwrap();
        assert!(!text.contains("selection"), "{text}");
        drop(AnswerLog::open(old.path(), &identity("ppl")).unwrap());
        let e = AnswerLog::open(old.path(), &identity("aeus")).unwrap_err();
        assert!(e.to_string().contains("its selection differs"), "{e}");
    }
}
