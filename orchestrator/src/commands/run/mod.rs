//! `swarm-ppl run TARGET …`: TARGET is a scenario file, the bare name of an
//! embedded scenario (`maze`), or `riverswim2d`. Every run goes to
//! `OUT/ALG/run-XXX/`, whatever `--runs` is. The command owns OUT while it
//! runs (`results/lock.rs`) and replaces a finished run only with `--force`.

pub mod riverswim;

use crate::flags::{parse_algorithm, RobotRunFlags, DEFAULT_ROBOT_QUERIES};
use crate::progress::Progress;
use crate::results::{create_dir, run_dir, OutputLock, RunSummary};
use crate::runner::riverswim::RiverSwimRequest;
use crate::runner::{load_scenario, run_one, run_seed, RunRequest, RunTarget};
use crate::shutdown::Shutdown;
use crate::stdout::{reader, result, Reader};
use anyhow::Result;
use riverswim::RiverSwimOptions;
use std::path::{Path, PathBuf};
use swarm_ppl_shared::ppl::Algorithm;
use swarm_ppl_shared::scenario::{RobotScenario, Task};
use swarm_ppl_shared::Error;

/// Arguments of `run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// A scenario TOML file, an embedded scenario's name (maze,
    /// medium-maze, two-robot, swarm), or `riverswim2d`.
    pub target: RunTarget,
    /// ppl-bvr, ppl-param, expert-only, novelty, ppl-noinit,
    /// ppl-bvr-no-exploration or ppl-param-no-exploration (α ≡ 0).
    #[arg(long, default_value = "ppl-bvr", value_parser = parse_algorithm)]
    pub algorithm: Algorithm,
    /// The seed: same seed, same numbers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Expert calls per run, at least 1 (default: 40 on a scenario, 100 on
    /// riverswim2d).
    #[arg(long, allow_negative_numbers = true, value_parser = crate::flags::expert_calls)]
    pub queries: Option<usize>,
    /// Independent runs, at least 1 (seeds derived from --seed).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = crate::flags::runs)]
    pub runs: usize,
    /// Output directory: runs go to OUT/ALG/run-XXX/.
    #[arg(long, default_value = "results/run")]
    pub out: PathBuf,
    /// Replace finished runs already in OUT (without it they are refused).
    #[arg(long)]
    pub force: bool,
    /// Agents, telemetry and scenario overrides (robot scenarios only).
    #[command(flatten)]
    pub robot: RobotRunFlags,
    /// riverswim2d only: the learner's settings.
    #[command(flatten, next_help_heading = "riverswim2d only")]
    pub riverswim: RiverSwimOptions,
}

/// Refuse flags of the other kind of target (they would be silently
/// ignored); counts of runs and calls are checked by their parsers
/// ([`crate::flags::count_of`]).
fn check(args: &RunArgs) -> Result<()> {
    let (ignored, why) = match &args.target {
        RunTarget::RiverSwim2d => {
            let mut given = args.robot.agents.given();
            if !args.robot.sets.set.is_empty() {
                given.push("--set");
            }
            (
                given,
                "riverswim2d is solved in-process by enumeration: it has no agents, robots or \
                 scenario file",
            )
        }
        RunTarget::Scenario(_) => (
            args.riverswim.given(),
            "these set the 2-D RiverSwim learner; a robot scenario's learner is set in its file \
             or with --set learning.…",
        ),
    };
    if !ignored.is_empty() {
        return Err(Error::input(format!(
            "{} do{} not apply to {}: {why}",
            ignored.join(", "),
            if ignored.len() == 1 { "es" } else { "" },
            match &args.target {
                RunTarget::RiverSwim2d => RunTarget::RIVERSWIM2D.to_string(),
                RunTarget::Scenario(p) => p.display().to_string(),
            }
        ))
        .into());
    }
    Ok(())
}

/// Execute `run`.
pub fn execute(args: &RunArgs, shutdown: &Shutdown) -> Result<()> {
    check(args)?;
    match &args.target {
        RunTarget::RiverSwim2d => {
            let _owner = own(args)?;
            riverswim::run(&riverswim_request(args))
        }
        RunTarget::Scenario(path) => run_scenario(args, path, shutdown),
    }
}

/// Take OUT for this command's life (a second writer is refused, naming
/// this one) and refuse to overwrite its finished runs without `--force`.
fn own(args: &RunArgs) -> Result<OutputLock> {
    create_dir(&args.out)?;
    let owner = OutputLock::exclusive(&args.out)?;
    if !args.force {
        refuse_finished(args)?;
    }
    Ok(owner)
}

/// Refuse to overwrite finished runs: those this command would write.
fn refuse_finished(args: &RunArgs) -> Result<()> {
    let name = args.algorithm.name();
    let finished: Vec<PathBuf> = match &args.target {
        RunTarget::Scenario(_) => (0..args.runs)
            .map(|index| run_dir(&args.out, args.algorithm, index))
            .filter(|dir| RunSummary::exists(dir))
            .collect(),
        // The experiment's summary is written last, after every run.
        RunTarget::RiverSwim2d => Some(args.out.join(name))
            .filter(|dir| dir.join("summary.json").is_file())
            .into_iter()
            .collect(),
    };
    let Some(first) = finished.first() else {
        return Ok(());
    };
    Err(Error::input(format!(
        "{}: holds a finished run{}; run does not overwrite finished runs",
        first.display(),
        match finished.len() {
            1 => String::new(),
            n => format!(" (and {} more)", n - 1),
        }
    ))
    .with_hint("give --force to replace them, or another --out")
    .into())
}

/// `--runs` runs of a robot scenario, each run's result printed as it
/// ends (one JSON line per run for a script, a summary for a person), then,
/// for a person, the next command.
fn run_scenario(args: &RunArgs, path: &Path, shutdown: &Shutdown) -> Result<()> {
    let loaded = load_scenario(Some(path), args.robot.agents.robots, &args.robot.sets.set)?;
    let _owner = own(args)?;
    let queries = args.queries.unwrap_or(DEFAULT_ROBOT_QUERIES);
    let progress = Progress::start(args.runs, (args.runs * queries) as u64);
    let mut last_dir = None;
    for index in 0..args.runs {
        let req = RunRequest {
            loaded: &loaded,
            algorithm: args.algorithm,
            seed: run_seed(args.seed, index, args.runs),
            queries,
            dir: run_dir(&args.out, args.algorithm, index),
            transport: args
                .robot
                .agents
                .transport_for_one_run(loaded.scenario.robots),
            progress: Some(progress.clone()),
            telemetry: args.robot.telemetry.clone(),
        };
        let summary = run_one(&req, shutdown)?;
        progress.run_done(args.algorithm.name(), index);
        let json = serde_json::json!({ "dir": req.dir, "summary": summary });
        crate::progress::println(&result(&json, || {
            person_summary(&req.dir, &summary, &loaded.scenario)
        }))?;
        last_dir = Some(req.dir);
    }
    drop(progress);
    if let (Reader::Person, Some(dir)) = (reader(), last_dir) {
        crate::stdout::line(next_steps(&args.out, &dir))?;
    }
    Ok(())
}

/// A finished run in a few lines for a person: whether the goal was
/// reached, the best return in the task's unit, where the files are.
pub fn person_summary(dir: &Path, summary: &RunSummary, scenario: &RobotScenario) -> String {
    let task = scenario.task;
    let best = match summary.final_best_return {
        Some(best) => format!(
            "best return {best} ({})",
            task.describe_return(best, scenario.horizon)
        ),
        None => "no return (no expert call was made)".to_string(),
    };
    let goal = match (task, summary.expert_calls_to_goal) {
        (Task::Maze, Some(call)) => format!("goal reached at expert call {call}; "),
        (Task::Maze, None) => "goal not reached; ".to_string(),
        (Task::TwoRobot | Task::Swarm, _) => String::new(),
    };
    let stopped = match &summary.stopped_early {
        Some(why) => format!("\n  stopped early: {why}"),
        None => String::new(),
    };
    format!(
        "{} seed {}, {} expert calls: {goal}{best}{stopped}\n  return: {}\n  files: {}/ \
         (calls.csv, archive.jsonl, summary.json, run.json)",
        summary.algorithm,
        summary.seed,
        summary.expert_calls,
        task.return_meaning(),
        dir.display(),
    )
}

/// What a person can do next with runs under `out` (`dir` one of them).
pub fn next_steps(out: &Path, dir: &Path) -> String {
    format!(
        "next: swarm-ppl plot {out} -o {curves}   (the curves)\n      \
         swarm-ppl render --run {dir} -o {picture}   (its best paths)",
        out = out.display(),
        curves = out.join("curves.svg").display(),
        dir = dir.display(),
        picture = dir.join("best.svg").display(),
    )
}

/// The 2-D RiverSwim experiment `run riverswim2d …` asks for.
pub fn riverswim_request(args: &RunArgs) -> RiverSwimRequest {
    args.riverswim.request(
        args.algorithm,
        args.queries
            .unwrap_or(swarm_ppl_shared::riverswim::experiment::DEFAULT_QUERIES),
        args.runs,
        args.seed,
        args.out.clone(),
    )
}

/// `run ARGV…` parsed as the command line would (tests of `run`'s checks
/// and of the commands it dispatches to).
#[cfg(test)]
pub(crate) fn parse_run_args(argv: &[&str]) -> RunArgs {
    #[derive(clap::Parser)]
    struct Cli {
        #[command(flatten)]
        args: RunArgs,
    }
    let full = std::iter::once("run").chain(argv.iter().copied());
    <Cli as clap::Parser>::parse_from(full).args
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refusal(argv: &[&str]) -> String {
        let args = parse_run_args(argv);
        let e = check(&args).unwrap_err();
        let kind = e.downcast_ref::<Error>().map(|e| e.kind());
        assert_eq!(kind, Some(swarm_ppl_shared::ErrorKind::Input), "{e:#}");
        e.to_string()
    }

    #[test]
    fn counts_are_refused_saying_what_is_accepted() {
        #[derive(clap::Parser)]
        struct Cli {
            #[command(flatten)]
            args: RunArgs,
        }
        for argv in [
            &["run", "maze", "--queries", "-3"][..],
            &["run", "maze", "--queries=-3"],
            &["run", "maze", "--runs", "0"],
        ] {
            let e = <Cli as clap::Parser>::try_parse_from(argv).err().unwrap();
            assert_eq!(e.kind(), clap::error::ErrorKind::ValueValidation, "{e}");
            let text = e.to_string();
            assert!(
                text.contains("accepted a whole number, 1 or more"),
                "{text}"
            );
            assert!(!text.contains("-- -3"), "{text}");
        }
    }

    #[test]
    fn inapplicable_options_are_refused_with_the_reason() {
        let e = refusal(&["scenarios/maze.toml", "--c", "5"]);
        assert!(
            e.contains("--c does not apply to scenarios/maze.toml"),
            "{e}"
        );
        let e = refusal(&["maze", "--threads", "2", "--no-exploration"]);
        assert!(
            e.contains("--no-exploration, --threads do not apply"),
            "{e}"
        );
        let e = refusal(&["riverswim2d", "--robots", "3"]);
        assert!(e.contains("--robots does not apply to riverswim2d"), "{e}");
        assert!(e.contains("no agents"), "{e}");
        let e = refusal(&["riverswim2d", "--set", "learning.epsilon=0.3"]);
        assert!(e.contains("--set"), "{e}");
        check(&parse_run_args(&[
            "riverswim2d",
            "--c",
            "5",
            "--threads",
            "2",
        ]))
        .unwrap();
        check(&parse_run_args(&["maze", "--robots", "1", "--set", "a=1"])).unwrap();
    }
}
