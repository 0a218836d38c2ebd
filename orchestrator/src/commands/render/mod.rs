//! `swarm-ppl render FILE [--run DIR] -o arena.svg|png`: draw a scenario's
//! arena (walls, tiles grid, goal, starts), and optionally trajectories: the
//! best 3 archived policies of a run, replayed, the maze's oracle path, or
//! the hand-written wall follower. `--gif -o replay.gif` animates the same
//! picture (`gif.rs`).
//!
//! Text needs a TrueType font for its metrics: DejaVu Sans is loaded at run
//! time from the usual places (`fonts-dejavu-core`); without it the picture
//! is drawn without text.

mod draw;
pub mod gif;
mod scene;

use crate::plotting::legend_number;
use crate::results::{read_archive, RunInfo};
use crate::runner::load_scenario;
use crate::runner::scenario::parse_with_robots;
use crate::world::oracle::maze_oracle;
use crate::world::replay::{replay_policy, run_episode, Replay};
use crate::world::tiles::counted_tiles;
use crate::world::wall_follower::WallFollower;
use anyhow::{anyhow, bail, Context};
use draw::{draw, layout};
use plotters::prelude::*;
use scene::{Scene, Track};
use std::path::{Path, PathBuf};
use swarm_ppl_shared::scenario::Task;

/// Arguments of `render`.
#[derive(Debug, Clone, clap::Args)]
pub struct RenderArgs {
    /// The scenario TOML file (with --run, the run's own scenario is used
    /// when FILE is absent).
    #[arg(required_unless_present = "run")]
    pub file: Option<PathBuf>,
    /// A run directory (run.json, archive.jsonl): replay its best 3
    /// policies by true return and draw their paths (its best one with
    /// several robots: each robot's path, which three policies' would
    /// clutter). An algorithm or experiment directory stands for its first
    /// run (run-000).
    #[arg(long)]
    pub run: Option<PathBuf>,
    /// With --run: the policy the learner itself prefers at the end (the
    /// archive's best by the expert at the last call), not the best by
    /// true return.
    #[arg(long = "final", requires = "run", conflicts_with = "call")]
    pub final_policy: bool,
    /// With --run: the policy shown at expert call N.
    #[arg(long, requires = "run", value_name = "N")]
    pub call: Option<usize>,
    /// Output picture; the extension picks the format: .svg or .png (.gif
    /// with --gif).
    #[arg(short, long)]
    pub output: PathBuf,
    /// An animated GIF replay instead of a still: every replayed policy
    /// moving side by side, each in its own lane of the arena (or only
    /// --lane K); the episode's steps are decimated to --frames frames.
    #[arg(long)]
    pub gif: bool,
    /// With --gif: only the K-th replayed policy (K as numbered in the
    /// legend, from 1); reference paths (--oracle) stay.
    #[arg(long, requires = "gif", value_name = "K")]
    pub lane: Option<usize>,
    /// With --gif: frames of the replay (default 60; a few MB at most);
    /// the GIF holds 20 more, the last one repeated (1.6 s) so the end can
    /// be seen: 80 in all by default.
    #[arg(long, requires = "gif", value_name = "N")]
    pub frames: Option<usize>,
    /// Override the number of robots (swarm).
    #[arg(long)]
    pub robots: Option<usize>,
    /// Maze: draw the shortest collision-free path (the oracle).
    #[arg(long)]
    pub oracle: bool,
    /// Maze: drive the hand-written IR wall follower and draw its path.
    #[arg(long)]
    pub wall_follower: bool,
    /// Width of the picture in pixels (default 800, 480 for a GIF).
    #[arg(long)]
    pub width: Option<u32>,
    /// With --run of an algorithm or experiment directory: its unfinished
    /// or damaged runs.
    #[command(flatten)]
    pub read: crate::flags::ReadFlags,
}

/// `render`: draw the picture.
pub fn render(args: RenderArgs) -> anyhow::Result<()> {
    check_output(&args)?;
    // A run's own scenario is what produced its archive: it wins over FILE.
    let unfinished = crate::results::Unfinished::skip_if(args.read.skip_unfinished);
    let run_dir = args
        .run
        .as_deref()
        .map(|dir| resolve_run(dir, unfinished))
        .transpose()?;
    let (scenario, origin) = match (&run_dir, &args.file) {
        (Some(dir), file) => {
            let info = RunInfo::read(dir)?;
            let origin = RunInfo::path(dir).display().to_string();
            let robots = args.robots.unwrap_or(info.robots);
            let s = parse_with_robots(&info.scenario, &origin, Some(robots))?;
            if let Some(file) = file {
                if load_scenario(Some(file), args.robots, &[])?.scenario != s {
                    eprintln!(
                        "warning: {} differs from the run's scenario; drawing the run's",
                        file.display()
                    );
                }
            }
            (s, origin)
        }
        (None, Some(file)) => (
            load_scenario(Some(file), args.robots, &[])?.scenario,
            file.display().to_string(),
        ),
        (None, None) => bail!("render needs a scenario FILE or --run DIR"),
    };
    let mut scene = Scene {
        // The task in brackets when the name does not already say it.
        title: if scenario.name == scenario.task.to_string() {
            scenario.name.clone()
        } else {
            format!("{} ({})", scenario.name, scenario.task)
        },
        scenario,
        tracks: Vec::new(),
        counted: Vec::new(),
        moving: false,
    };
    if let Some(dir) = &run_dir {
        let pick = match (args.final_policy, args.call) {
            (true, _) => Pick::Final,
            (false, Some(n)) => Pick::Call(n),
            (false, None) => Pick::BestThree,
        };
        add_run(&mut scene, dir, pick)?;
    }
    if (args.oracle || args.wall_follower) && scene.scenario.task != Task::Maze {
        bail!(
            "{origin}: --oracle and --wall-follower draw maze paths; this is a {} scenario",
            scene.scenario.task
        );
    }
    if args.oracle {
        let oracle = maze_oracle(&scene.scenario)?;
        scene.tracks.push(Track {
            label: format!(
                "oracle: {:.0} cm, {} steps at v_max",
                oracle.arrival_cm,
                oracle.steps(scene.scenario.robot.v_max)
            ),
            paths: vec![oracle.points],
            reference: true,
        });
    }
    if args.wall_follower {
        let follower = WallFollower::default();
        let replay = run_episode(&scene.scenario, 0, |s, m| follower.control(s, m))?;
        scene.tracks.push(Track {
            label: format!("wall follower: {}", replay.outcome),
            paths: replay.paths,
            reference: false,
        });
    }
    let gif = if args.gif {
        Some(gif::write(
            &args.output,
            args.width.unwrap_or(gif::DEFAULT_WIDTH),
            &scene,
            args.lane,
            args.frames.unwrap_or(gif::DEFAULT_FRAMES),
        )?)
    } else {
        draw_to(&args.output, args.width.unwrap_or(800), &scene)?;
        None
    };
    print_result(&args.output, &scene, gif.as_ref())
}

/// What `render` made: the picture and what it draws (one JSON line for a
/// script, a few lines for a person).
fn print_result(output: &Path, scene: &Scene, gif: Option<&gif::Made>) -> anyhow::Result<()> {
    let labels: Vec<&str> = scene.tracks.iter().map(|t| t.label.as_str()).collect();
    let mut json = serde_json::json!({
        "picture": output,
        "scenario": scene.scenario.name,
        "tracks": labels,
    });
    if let Some(made) = gif {
        json["gif"] = serde_json::json!(output);
        json["frames"] = serde_json::json!(made.frames);
        json["steps"] = serde_json::json!(made.steps);
    }
    crate::stdout::line(crate::stdout::result(&json, || {
        let mut text = format!("render: {} (arena of {})", output.display(), scene.title);
        for label in &labels {
            text.push_str(&format!("\n  {label}"));
        }
        text.push_str(&format!(
            "\nnext: open {} in a browser or image viewer",
            output.display()
        ));
        text
    }))?;
    Ok(())
}

/// Refuse a GIF name without `--gif` and `--gif` without a GIF name, before
/// any replay is computed.
fn check_output(args: &RenderArgs) -> anyhow::Result<()> {
    match (args.gif, crate::plotting::is_gif(&args.output)) {
        (true, false) => bail!(
            "{}: --gif writes an animated GIF; give -o NAME.gif",
            args.output.display()
        ),
        (false, true) => bail!(
            "{}: a GIF is an animated replay; add --gif (a still is .svg or .png)",
            args.output.display()
        ),
        _ => Ok(()),
    }
}

/// Which archived policies of a run to replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pick {
    /// The best 3 by true return (what the run reached); the best one
    /// with several robots, whose paths would otherwise overlap.
    BestThree,
    /// The learner's own choice at the end: the archive's best by the
    /// expert after the last call (what it would hand over).
    Final,
    /// The policy shown at this expert call.
    Call(usize),
}

/// The run directory `dir` stands for: itself, or the first run under an
/// algorithm or experiment directory (noted on stderr), whose runs are
/// held to the rule of `results/select.rs`.
fn resolve_run(dir: &Path, unfinished: crate::results::Unfinished) -> anyhow::Result<PathBuf> {
    if RunInfo::path(dir).is_file() {
        // A run directory itself, named on purpose: drawn while it runs
        // (its archive so far), checked when finished.
        crate::results::integrity::check_if_finished(dir)?;
        return Ok(dir.to_path_buf());
    }
    let found = crate::results::find_runs(dir, unfinished)?;
    if let Some(note) = crate::results::select::skipped_note(&found.skipped) {
        eprintln!("{note}");
    }
    let runs: Vec<_> = found
        .runs
        .into_iter()
        .filter(|r| r.kind == crate::results::RunKind::Robot)
        .collect();
    let Some(first) = runs.first() else {
        bail!(
            "{}: no robot run to render (2-D RiverSwim runs have no arena)",
            dir.display()
        );
    };
    if runs.len() > 1 {
        eprintln!(
            "note: {} holds {} runs; rendering {} (give a run-XXX directory for another)",
            dir.display(),
            runs.len(),
            first.dir.display()
        );
    }
    Ok(first.dir.clone())
}

/// Replay the archived policies `pick` names of run `dir` into `scene`.
fn add_run(scene: &mut Scene, dir: &Path, pick: Pick) -> anyhow::Result<()> {
    let info = RunInfo::read(dir)?;
    let path = dir.join("archive.jsonl");
    let mut archive = read_archive(&path)?;
    if archive.is_empty() {
        bail!("{}: the archive is empty", path.display());
    }
    let total = archive.len();
    let (chosen, what): (Vec<_>, String) = match pick {
        Pick::BestThree => {
            archive.sort_by(|a, b| {
                b.true_return
                    .total_cmp(&a.true_return)
                    .then(a.call.cmp(&b.call))
            });
            let n = if scene.scenario.robots > 1 { 1 } else { 3 };
            archive.truncate(n);
            let what = if n == 1 {
                format!("best of {total} archived by true return")
            } else {
                format!("best {n} of {total} archived by true return")
            };
            (archive, what)
        }
        Pick::Final => {
            // The learner's own rule (its next parent): the run's scripted
            // teacher (protocol, ties, noise with its seed) asked again over
            // the archive in call order gives the same answers, so the same best.
            let s = &scene.scenario;
            let mut teacher = swarm_ppl_shared::teacher::Teacher::scripted_noisy(
                s.scripted_expert(),
                s.expert.noise,
                info.seed,
                info.protocol,
            );
            for k in 0..archive.len() {
                use swarm_ppl_shared::teacher::Showable;
                teacher.judge(&archive[..k], archive[k].shown(), None)?;
            }
            let best = teacher.best().context("the archive's expert-best")?;
            let p = archive[best].clone();
            let what =
                format!("the learner's choice after call {total} (expert-best of the archive)");
            (vec![p], what)
        }
        Pick::Call(n) => {
            let Some(p) = archive.iter().find(|a| a.call == n).cloned() else {
                bail!(
                    "{}: no policy shown at call {n}; calls 1..={total} were made",
                    path.display()
                );
            };
            (vec![p], format!("the policy shown at call {n}"))
        }
    };
    for (rank, p) in chosen.iter().enumerate() {
        let seed = scene
            .scenario
            .starts
            .mode
            .episode_seed(info.seed, p.episode);
        let replay: Replay = replay_policy(&scene.scenario, &p.theta, seed)
            .with_context(|| format!("{}: call {}", path.display(), p.call))?;
        let replayed = replay.outcome.true_return();
        if (replayed - p.true_return).abs() > 1e-9 {
            eprintln!(
                "warning: call {} replays to a true return of {replayed}, the run recorded {}",
                p.call, p.true_return
            );
        }
        if rank == 0 && scene.scenario.task != Task::Maze {
            scene.counted = counted_tiles(&scene.scenario, &replay.paths);
        }
        let prefix = if chosen.len() > 1 {
            format!("#{} ", rank + 1)
        } else {
            String::new()
        };
        scene.tracks.push(Track {
            label: format!(
                "{prefix}call {}: return {} ({})",
                p.call,
                legend_number(p.true_return, 2),
                replay.outcome
            ),
            paths: replay.paths,
            reference: false,
        });
    }
    scene.title = format!(
        "{} — {}, run seed {}: {what}",
        scene.title,
        info.algorithm,
        short_seed(info.seed)
    );
    Ok(())
}

/// A seed short enough for a title: its last 6 digits after an ellipsis
/// when longer (the full seed is in run.json).
fn short_seed(seed: u64) -> String {
    let s = seed.to_string();
    if s.len() > 8 {
        format!("…{}", &s[s.len() - 6..])
    } else {
        s
    }
}

fn draw_to(output: &Path, width: u32, scene: &Scene) -> anyhow::Result<()> {
    let text = crate::plotting::ensure_font();
    let (size, band) = layout(width, scene, text);
    let ext = output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("svg") => {
            let root = SVGBackend::new(output, size).into_drawing_area();
            draw(&root, scene, band, text)?;
            root.present()
                .map_err(|e| anyhow!("{}: {e}", output.display()))
        }
        Some("png") => {
            let root = BitMapBackend::new(output, size).into_drawing_area();
            draw(&root, scene, band, text)?;
            root.present()
                .map_err(|e| anyhow!("{}: {e}", output.display()))
        }
        _ => bail!(
            "{}: unknown picture format: accepted extensions .svg and .png (.gif with --gif)",
            output.display()
        ),
    }
}
