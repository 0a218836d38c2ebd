//! Drawing a [`Scene`] for `render` and `render --gif`: its size, the
//! legend band, the arena (walls, tiles, goal, starts, scale bar) and the
//! tracks with their robots.

use super::scene::{Scene, Track};
use crate::plotting::{robot_color, series_color};
use crate::world::arena::{ArenaGeometry, P2};
use crate::world::tiles::Tiling;
use anyhow::anyhow;
use plotters::coord::Shift;
use plotters::prelude::*;
use swarm_ppl_shared::scenario::{ArenaSize, StartMode};

/// The shade of a counted tile.
const TILE_COUNTED: RGBColor = RGBColor(255, 236, 179);

/// Pixels between the picture's edge and the arena's drawing area.
const MARGIN_PX: u32 = 8;

/// Room drawn around the arena on every side, cm: 2 % of its longer side.
fn pad(size: ArenaSize) -> f64 {
    size.longer() * 0.02
}

/// The picture's size and the height of its legend band above the arena:
/// the title, one line per track, then the scale bar's line. The arena
/// keeps its aspect (one cm is as many pixels along x as along y): a
/// square arena is drawn in a square, a rectangle in a rectangle `width`
/// pixels wide.
pub(super) fn layout(width: u32, scene: &Scene, text: bool) -> ((u32, u32), u32) {
    // Title, tracks, the scale bar, the key of the marks.
    let legend_lines = if text { 3 + scene.tracks.len() } else { 0 };
    let band = (legend_lines as u32) * 20 + if text { 10 } else { 0 };
    let width = width.max(200);
    let size = scene.scenario.arena.size;
    let plot = if size.is_square() {
        width
    } else {
        let p = pad(size);
        let inner =
            f64::from(width - 2 * MARGIN_PX) * (size.height + 2.0 * p) / (size.width + 2.0 * p);
        2 * MARGIN_PX + inner.round() as u32
    };
    ((width, plot + band), band)
}

fn circle_points(c: P2, r: f64) -> Vec<P2> {
    (0..48)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 48.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// Draw `scene` onto `root`: the legend band (`band` pixels high) above
/// the arena. Layers in order: tiles, goal, walls, fixed starts, tracks,
/// then the legend (the scale bar is measured on the arena's chart).
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scene: &Scene,
    band: u32,
    text: bool,
) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    root.fill(&WHITE).map_err(err)?;
    let (legend, plot) = root.split_vertically(band);
    let s = &scene.scenario;
    let (w, h) = (s.arena.size.width, s.arena.size.height);
    let pad = pad(s.arena.size);
    let mut chart = ChartBuilder::on(&plot)
        .margin(MARGIN_PX)
        .build_cartesian_2d(-pad..w + pad, -pad..h + pad)
        .map_err(err)?;
    draw_tiles(&mut chart, scene)?;
    draw_goal(&mut chart, scene)?;
    draw_walls(&mut chart, scene)?;
    // Fixed starts, with their heading.
    if s.starts.mode == StartMode::Fixed {
        for p in &s.starts.poses {
            draw_robot(&mut chart, (p[0], p[1]), Some(p[2]), s.robot.radius, BLUE)?;
        }
    }
    draw_tracks(&mut chart, scene)?;
    // Scale: 50 cm at the arena's scale, top right of the legend band.
    let (x0, _) = chart.backend_coord(&(0.0, 0.0));
    let (x1, _) = chart.backend_coord(&(50.0, 0.0));
    let bar = (x1 - x0).max(1);
    if text {
        draw_legend(&legend, scene, bar)?;
    }
    Ok(())
}

/// Tiles: counted ones shaded, then the grid.
fn draw_tiles<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, scene: &Scene) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    let s = &scene.scenario;
    let (w, h) = (s.arena.size.width, s.arena.size.height);
    let tile = s.tiles.size;
    let tiling = Tiling::new(s.arena.size, tile);
    for (i, counted) in scene.counted.iter().enumerate() {
        if *counted {
            let (col, row) = ((i % tiling.cols) as f64, (i / tiling.cols) as f64);
            let (x0, y0) = (col * tile, row * tile);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), ((x0 + tile).min(w), (y0 + tile).min(h))],
                    TILE_COUNTED.filled(),
                )))
                .map_err(err)?;
        }
    }
    let grid = RGBColor(225, 225, 225);
    for i in 1..tiling.cols.max(tiling.rows) {
        let c = i as f64 * tile;
        // A column line then a row line, as far as each grid goes.
        let lines = [
            (i < tiling.cols).then(|| PathElement::new(vec![(c, 0.0), (c, h)], grid)),
            (i < tiling.rows).then(|| PathElement::new(vec![(0.0, c), (w, c)], grid)),
        ];
        chart
            .draw_series(lines.into_iter().flatten())
            .map_err(err)?;
    }
    Ok(())
}

/// The maze's goal disc, if the scenario has one.
fn draw_goal<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, scene: &Scene) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    let Some(goal) = scene.scenario.goal else {
        return Ok(());
    };
    let c = (goal.center[0], goal.center[1]);
    chart
        .draw_series(std::iter::once(Polygon::new(
            circle_points(c, goal.radius),
            RGBColor(44, 160, 44).mix(0.35).filled(),
        )))
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            {
                let mut p = circle_points(c, goal.radius);
                p.push(p[0]);
                p
            },
            RGBColor(44, 160, 44).stroke_width(2),
        )))
        .map_err(err)?;
    Ok(())
}

/// Walls (the outer ones clipped to a frame).
fn draw_walls<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, scene: &Scene) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    let s = &scene.scenario;
    let (w, h) = (s.arena.size.width, s.arena.size.height);
    let arena = ArenaGeometry::new(s);
    for o in arena.obstacles.iter().filter(|o| !o.outer) {
        chart
            .draw_series(std::iter::once(Polygon::new(
                o.corners().to_vec(),
                RGBColor(60, 60, 60).filled(),
            )))
            .map_err(err)?;
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)],
            BLACK.stroke_width(3),
        )))
        .map_err(err)?;
    Ok(())
}

/// Trajectories: one colour per track, or, with several robots, one
/// colour per robot and the tracks told apart by opacity.
fn draw_tracks<DB: DrawingBackend>(chart: &mut Chart<'_, DB>, scene: &Scene) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    let s = &scene.scenario;
    let per_robot = s.robots > 1;
    for (i, track) in scene.tracks.iter().enumerate() {
        for (robot, path) in track.paths.iter().enumerate() {
            let color = path_color(track, i, robot, per_robot);
            let style = if track.reference {
                RGBColor(44, 160, 44).stroke_width(2)
            } else {
                color.stroke_width(2)
            };
            chart
                .draw_series(std::iter::once(PathElement::new(path.clone(), style)))
                .map_err(err)?;
            if track.reference {
                continue;
            }
            if let (Some(&a), Some(&b)) = (path.first(), path.last()) {
                let solid = series_or_robot(i, robot, per_robot);
                if s.starts.mode != StartMode::Fixed {
                    draw_robot(chart, a, None, s.robot.radius, solid)?;
                }
                if scene.moving {
                    // The robot where it is now, heading along its last move.
                    let heading = path
                        .iter()
                        .rev()
                        .find(|p| (p.0 - b.0).hypot(p.1 - b.1) > 1e-6)
                        .map(|p| (b.1 - p.1).atan2(b.0 - p.0));
                    draw_robot(chart, b, heading, s.robot.radius, solid)?;
                } else {
                    chart
                        .draw_series(std::iter::once(Cross::new(b, 5, solid.stroke_width(2))))
                        .map_err(err)?;
                }
            }
        }
    }
    Ok(())
}

/// The legend band: the title, a line per track with its swatches, then
/// the scale bar (`bar` pixels for 50 cm) and, where robots' paths are
/// drawn, the colour key.
fn draw_legend<DB: DrawingBackend>(
    legend: &DrawingArea<DB, Shift>,
    scene: &Scene,
    bar: i32,
) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    let per_robot = scene.scenario.robots > 1;
    let room = legend.dim_in_pixel().0 as i32;
    legend
        .draw(&Text::new(
            scene.title.clone(),
            (10, 6),
            fitted(legend, &scene.title, room - 20),
        ))
        .map_err(err)?;
    for (i, track) in scene.tracks.iter().enumerate() {
        let y = 26 + 20 * i as i32;
        let swatches = if track.reference || !per_robot {
            1
        } else {
            track.paths.len().clamp(1, 4)
        };
        let w = 20 / swatches as i32;
        for robot in 0..swatches {
            let color = if track.reference {
                RGBColor(44, 160, 44).to_rgba()
            } else {
                path_color(track, i, robot, per_robot)
            };
            let x = 10 + w * robot as i32;
            legend
                .draw(&Rectangle::new(
                    [(x, y + 3), (x + w, y + 13)],
                    color.filled(),
                ))
                .map_err(err)?;
        }
        legend
            .draw(&Text::new(
                track.label.clone(),
                (38, y),
                fitted(legend, &track.label, room - 48),
            ))
            .map_err(err)?;
    }
    let y = 26 + 20 * scene.tracks.len() as i32;
    legend
        .draw(&PathElement::new(
            vec![(10, y + 8), (10 + bar, y + 8)],
            BLACK.stroke_width(3),
        ))
        .map_err(err)?;
    // The colour key only where robots' paths are drawn.
    let trajectories = scene.tracks.iter().filter(|t| !t.reference).count();
    let note = match (per_robot, trajectories) {
        (true, 2..) => "50 cm   colours: robot 1, 2, …; fainter: lower rank",
        (true, 1) => "50 cm   colours: robot 1, 2, …",
        _ => "50 cm",
    };
    legend
        .draw(&Text::new(
            note.to_string(),
            (18 + bar, y),
            fitted(legend, note, room - 28 - bar),
        ))
        .map_err(err)?;
    draw_key(legend, scene, y + 20, room)?;
    Ok(())
}

/// The key of the marks on the arena: where a path starts and ends (or
/// where the robot is, in motion), and the counted tiles' shade.
fn draw_key<DB: DrawingBackend>(
    legend: &DrawingArea<DB, Shift>,
    scene: &Scene,
    y: i32,
    room: i32,
) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    let grey = RGBColor(90, 90, 90);
    let mut x = 10;
    let mark = |legend: &DrawingArea<DB, Shift>, x: &mut i32, what: &str| {
        let style = fitted(legend, what, room - *x - 4);
        let w = legend
            .estimate_text_size(what, &TextStyle::from(style.clone()))
            .map_or(8 * what.len() as u32, |(w, _)| w) as i32;
        let r = legend.draw(&Text::new(what.to_string(), (*x, y), style));
        *x += w + 14;
        r
    };
    let fixed = scene.scenario.starts.mode == StartMode::Fixed;
    if fixed {
        legend
            .draw(&Circle::new((x + 5, y + 8), 5, BLUE.mix(0.6).filled()))
            .map_err(err)?;
        x += 14;
        mark(legend, &mut x, "start (fixed)").map_err(err)?;
    }
    if scene.tracks.iter().any(|t| !t.reference) {
        if !fixed {
            legend
                .draw(&Circle::new((x + 5, y + 8), 5, grey.mix(0.6).filled()))
                .map_err(err)?;
            x += 14;
            mark(legend, &mut x, "start").map_err(err)?;
        }
        if scene.moving {
            legend
                .draw(&Circle::new((x + 5, y + 8), 5, grey.mix(0.6).filled()))
                .map_err(err)?;
            legend
                .draw(&PathElement::new(
                    vec![(x + 5, y + 8), (x + 14, y + 8)],
                    grey.stroke_width(2),
                ))
                .map_err(err)?;
            x += 18;
            mark(legend, &mut x, "now, heading").map_err(err)?;
        } else {
            legend
                .draw(&Cross::new((x + 5, y + 8), 5, grey.stroke_width(2)))
                .map_err(err)?;
            x += 14;
            mark(legend, &mut x, "end").map_err(err)?;
        }
    }
    if scene.counted.iter().any(|&c| c) {
        legend
            .draw(&Rectangle::new(
                [(x, y + 2), (x + 12, y + 14)],
                TILE_COUNTED.filled(),
            ))
            .map_err(err)?;
        x += 16;
        mark(legend, &mut x, "tile counted (best replay)").map_err(err)?;
    }
    Ok(())
}

/// The legend's font (16 px), smaller when `text` would not fit in
/// `room` pixels (a 480-pixel GIF cut its title), down to 9 px.
fn fitted<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    room: i32,
) -> FontDesc<'a> {
    for size in (9..=16).rev() {
        let font = ("sans-serif", size).into_font();
        match area.estimate_text_size(text, &TextStyle::from(font.clone())) {
            Ok((w, _)) if w as i32 > room => continue,
            _ => return font,
        }
    }
    ("sans-serif", 9).into_font()
}

/// The solid colour of robot `robot` of track `i`.
fn series_or_robot(i: usize, robot: usize, per_robot: bool) -> RGBColor {
    if per_robot {
        robot_color(robot)
    } else {
        series_color(i)
    }
}

/// The colour a path of track `i` is drawn in.
fn path_color(track: &Track, i: usize, robot: usize, per_robot: bool) -> RGBAColor {
    if track.reference {
        return RGBColor(44, 160, 44).to_rgba();
    }
    let fade = if per_robot {
        [0.9, 0.55, 0.3][i.min(2)]
    } else {
        0.85
    };
    series_or_robot(i, robot, per_robot).mix(fade)
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A robot's disc at `c`, with a heading tick when known.
fn draw_robot<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    c: P2,
    heading: Option<f64>,
    radius: f64,
    color: RGBColor,
) -> anyhow::Result<()> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing failed: {e}");
    chart
        .draw_series(std::iter::once(Polygon::new(
            circle_points(c, radius),
            color.mix(0.6).filled(),
        )))
        .map_err(err)?;
    if let Some(h) = heading {
        let tip = (c.0 + 2.5 * radius * h.cos(), c.1 + 2.5 * radius * h.sin());
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![c, tip],
                color.stroke_width(2),
            )))
            .map_err(err)?;
    }
    Ok(())
}
