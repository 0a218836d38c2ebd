//! `render --gif`: the picture `render` draws, in motion — an animated GIF
//! (plotters' GIF backend) whose frames show every replayed policy up to
//! step k, the robots as discs where they are at k. Each replayed policy
//! is a lane: its own episode in the same arena, as the learner's lanes
//! are; `--lane K` keeps one. The episode's H steps are decimated to a
//! fixed number of frames, so a file stays small (about 50 kB a frame at
//! the default width), and the last frame is held before the loop restarts.

use super::draw::{draw, layout};
use super::scene::Scene;
use crate::plotting::{ensure_font, plot_err};
use crate::world::tiles::counted_tiles;
use anyhow::{bail, Context, Result};
use plotters::prelude::*;
use std::path::Path;
use swarm_ppl_shared::scenario::Task;

/// Width of a GIF when `--width` is not given (smaller than a still's:
/// every frame is stored).
pub const DEFAULT_WIDTH: u32 = 480;
/// Frames when `--frames` is not given.
pub const DEFAULT_FRAMES: usize = 60;
/// Frames at most, so that a GIF stays a few MB.
pub const MAX_FRAMES: usize = 400;
/// Time a frame is shown, ms (GIF counts in hundredths of a second).
const FRAME_MS: u32 = 80;
/// Times the last frame is repeated, so the end can be seen (≈ 1.6 s);
/// `render --help`'s `--frames` says so.
pub const HOLD_FRAMES: usize = 20;

/// What a GIF holds: its frames (the hold included) and the episode's steps.
pub(super) struct Made {
    /// Frames written, the held last ones included.
    pub frames: usize,
    /// Steps of the replayed episode.
    pub steps: usize,
}

/// Write `scene` animated to `output`: lane `lane` only (1-based) or all,
/// in `frames` frames. The caller prints the result (one line per command).
pub(super) fn write(
    output: &Path,
    width: u32,
    scene: &Scene,
    lane: Option<usize>,
    frames: usize,
) -> Result<Made> {
    if !(2..=MAX_FRAMES).contains(&frames) {
        bail!("--frames {frames}: a replay has 2 to {MAX_FRAMES} frames");
    }
    let scene = only_lane(scene, lane)?;
    let Some(steps) = scene
        .tracks
        .iter()
        .filter(|t| !t.reference)
        .flat_map(|t| t.paths.iter().map(Vec::len))
        .max()
        .map(|points| points.saturating_sub(1))
    else {
        bail!(
            "{}: nothing moves in this picture; --gif replays a run's policies (--run DIR) \
             or the wall follower (--wall-follower)",
            output.display()
        );
    };
    let text = ensure_font();
    let (size, band) = layout(width, &scene, text);
    let root = BitMapBackend::gif(output, size, FRAME_MS)
        .map_err(|e| anyhow::anyhow!("{}: {e}", output.display()))?
        .into_drawing_area();
    let shown = frame_steps(steps, frames);
    for &k in &shown {
        draw(&root, &at_step(&scene, k, steps), band, text)
            .with_context(|| format!("{}: frame at step {k}", output.display()))?;
        root.present().map_err(plot_err)?;
    }
    for _ in 0..HOLD_FRAMES {
        root.present().map_err(plot_err)?;
    }
    // Dropping the backend writes the GIF's trailer.
    drop(root);
    Ok(Made {
        frames: shown.len() + HOLD_FRAMES,
        steps,
    })
}

/// `scene` with only trajectory track `lane` (1-based), references kept.
fn only_lane(scene: &Scene, lane: Option<usize>) -> Result<Scene> {
    let Some(k) = lane else {
        return Ok(scene.clone());
    };
    let lanes = scene.tracks.iter().filter(|t| !t.reference).count();
    if k == 0 || k > lanes {
        bail!("--lane {k}: this replay has lanes 1..={lanes} (the legend's order)");
    }
    let mut out = scene.clone();
    let mut seen = 0;
    out.tracks.retain(|t| {
        if t.reference {
            return true;
        }
        seen += 1;
        seen == k
    });
    Ok(out)
}

/// The steps the frames show: 0 to `steps` evenly, `frames` of them (fewer
/// when the episode is shorter).
pub fn frame_steps(steps: usize, frames: usize) -> Vec<usize> {
    let mut out: Vec<usize> = (0..frames)
        .map(|i| (i * steps + (frames - 1) / 2) / (frames - 1).max(1))
        .collect();
    out.dedup();
    out
}

/// `scene` at step `k` of `steps`: each trajectory up to step k, its robots
/// drawn where they are, tiles counted so far.
fn at_step(scene: &Scene, k: usize, steps: usize) -> Scene {
    let mut frame = scene.clone();
    for track in frame.tracks.iter_mut().filter(|t| !t.reference) {
        for path in &mut track.paths {
            path.truncate(k + 1);
        }
    }
    if frame.scenario.task != Task::Maze && !frame.counted.is_empty() {
        if let Some(first) = frame.tracks.iter().find(|t| !t.reference) {
            frame.counted = counted_tiles(&frame.scenario, &first.paths);
        }
    }
    frame.moving = true;
    // The step first: a long title is cut at the right edge.
    frame.title = format!("step {k}/{steps} · {}", scene.title);
    frame
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_span_the_episode_evenly_from_start_to_end() {
        assert_eq!(frame_steps(2000, 5), [0, 500, 1000, 1500, 2000]);
        assert_eq!(frame_steps(3, 10), [0, 1, 2, 3]);
        let f = frame_steps(2000, 60);
        assert_eq!((f.len(), f[0], f[59]), (60, 0, 2000));
    }
}
