//! The terminal viewer of a live run (`swarm-ppl watch RUN_DIR`), beside
//! the telemetry it reads (docs/TELEMETRY.md): best-so-far and α curves,
//! the current call's numbers and the robots moving among the arena's walls
//! and goal (read from the run's own scenario in its run.json); q, Esc or
//! Ctrl-C detaches. `commands/watch.rs` attaches to the run and hands over.

use crate::telemetry::reader::{Drained, Reader};
use anyhow::Result;
use ratatui::crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::text::Line;
use ratatui::widgets::canvas::{Canvas, Circle, Line as CanvasLine, Points, Rectangle};
use ratatui::widgets::{Axis, Block, Chart, Dataset, GraphType, Paragraph};
use ratatui::Frame;
use std::path::Path;
use std::time::Duration;
use swarm_ppl_shared::telemetry::{CallSample, EventKind, PoseSample, RunEvent, TelemetryInfo};

/// The arena's walls and goal, as the run's scenario has them (cm).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ArenaShape {
    /// Each inner wall's corners (the outer walls are the frame).
    pub walls: Vec<[(f64, f64); 4]>,
    /// The goal disc: centre and radius.
    pub goal: Option<((f64, f64), f64)>,
}

impl ArenaShape {
    /// The arena of the run in `run_dir`, from its run.json's scenario;
    /// None when it cannot be read (the screen then shows the frame only).
    pub fn of_run(run_dir: &Path) -> Option<Self> {
        let info = crate::results::RunInfo::read(run_dir).ok()?;
        let scenario = swarm_ppl_shared::scenario::parse(&info.scenario, "run.json").ok()?;
        Some(Self::of(&scenario))
    }

    /// The arena of `scenario`.
    pub fn of(scenario: &swarm_ppl_shared::scenario::RobotScenario) -> Self {
        let geometry = crate::world::arena::ArenaGeometry::new(scenario);
        ArenaShape {
            walls: geometry
                .obstacles
                .iter()
                .filter(|o| !o.outer)
                .map(|o| o.corners())
                .collect(),
            goal: scenario
                .goal
                .map(|g| ((g.center[0], g.center[1]), g.radius)),
        }
    }
}

/// What the screen shows, accumulated from the feed.
#[derive(Default)]
struct View {
    arena: Option<ArenaShape>,
    calls: Vec<CallSample>,
    frame: Option<RunEvent>,
    last_event: Option<EventKind>,
    poses: Option<Box<PoseSample>>,
    pose_samples: u64,
    poses_lost: u64,
    next_seq: Option<u64>,
    gone: bool,
}

impl View {
    fn absorb(&mut self, d: Drained) {
        self.calls.extend(d.calls);
        for e in d.events {
            self.last_event = EventKind::from_u32(e.kind);
            self.frame = Some(e);
        }
        for (seq, _) in &d.pose_calls {
            if let Some(next) = self.next_seq {
                self.poses_lost += seq.saturating_sub(next);
            }
            self.next_seq = Some(seq + 1);
            self.pose_samples += 1;
        }
        if d.latest_poses.is_some() {
            self.poses = d.latest_poses;
        }
    }
}

/// Follow the run `reader` is attached to, redrawing `fps` times a
/// second, until the person detaches.
pub fn follow(
    terminal: &mut ratatui::DefaultTerminal,
    reader: &Reader,
    info: &TelemetryInfo,
    arena: Option<&ArenaShape>,
    fps: u32,
) -> Result<()> {
    let mut view = View {
        arena: arena.cloned(),
        ..View::default()
    };
    let tick = Duration::from_millis(1000 / u64::from(fps));
    loop {
        if !view.gone {
            match reader.drain() {
                Ok(d) => view.absorb(d),
                Err(_) => view.gone = true,
            }
            view.gone |= !info.root.exists();
        }
        terminal.draw(|f| draw(f, &view, info))?;
        if event::poll(tick)? {
            if let Event::Key(k) = event::read()? {
                let ctrl_c =
                    k.code == KeyCode::Char('c') && k.modifiers.contains(KeyModifiers::CONTROL);
                if k.kind == KeyEventKind::Press
                    && (matches!(k.code, KeyCode::Char('q') | KeyCode::Esc) || ctrl_c)
                {
                    return Ok(());
                }
            }
        }
    }
}

fn draw(f: &mut Frame, view: &View, info: &TelemetryInfo) {
    let [top, middle, bottom] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Min(8),
        Constraint::Length(8),
    ])
    .areas(f.area());
    let [curve, arena] =
        Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(middle);
    let [alpha, numbers] =
        Layout::horizontal([Constraint::Percentage(55), Constraint::Percentage(45)]).areas(bottom);
    f.render_widget(Paragraph::new(status_line(view, info)), top);
    draw_returns(f, curve, &view.calls);
    draw_alpha(f, alpha, &view.calls);
    draw_arena(f, arena, view);
    f.render_widget(
        Paragraph::new(numbers_text(view)).block(Block::bordered().title(" current call ")),
        numbers,
    );
}

fn status_line(view: &View, info: &TelemetryInfo) -> String {
    let state = match view.last_event {
        Some(EventKind::Finished) => "finished",
        Some(EventKind::Failed) => "FAILED",
        _ if view.gone => "ended",
        Some(_) => "running",
        None => "waiting",
    };
    let (calls, queries) = view.frame.map_or((0, 0), |e| (e.calls, e.queries));
    let dir = info.run_dir.file_name().map_or_else(
        || info.run_dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    format!("swarm-ppl watch  {dir}  [{state}]  call {calls}/{queries}  (q: detach)")
}

fn bounds(values: impl Iterator<Item = f64>) -> [f64; 2] {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
    if !lo.is_finite() {
        return [0.0, 1.0];
    }
    if hi - lo < 1e-9 {
        return [lo - 0.5, hi + 0.5];
    }
    [lo, hi]
}

fn axis_labels(b: [f64; 2]) -> Vec<Line<'static>> {
    vec![
        Line::from(format!("{:.3}", b[0])),
        Line::from(format!("{:.3}", b[1])),
    ]
}

fn x_axis(calls: &[CallSample]) -> Axis<'static> {
    let n = calls.last().map_or(1, |c| c.call.max(1)) as f64;
    Axis::default()
        .bounds([1.0, n.max(2.0)])
        .labels(vec![Line::from("1"), Line::from(format!("{n}"))])
}

/// One series of points: a line or a scatter of one colour.
fn series<'a>(points: &'a [(f64, f64)], graph: GraphType, colour: Color) -> Dataset<'a> {
    let marker = match graph {
        GraphType::Scatter => Marker::Dot,
        _ => Marker::Braille,
    };
    Dataset::default()
        .marker(marker)
        .graph_type(graph)
        .style(Style::default().fg(colour))
        .data(points)
}

/// A chart of `data` against the expert call, titled, with its y range.
fn by_call<'a>(
    data: Vec<Dataset<'a>>,
    y: [f64; 2],
    title: &'a str,
    calls: &[CallSample],
) -> Chart<'a> {
    Chart::new(data)
        .block(Block::bordered().title(title))
        .x_axis(x_axis(calls))
        .y_axis(Axis::default().bounds(y).labels(axis_labels(y)))
}

fn draw_returns(f: &mut Frame, area: Rect, calls: &[CallSample]) {
    let best: Vec<(f64, f64)> = calls
        .iter()
        .map(|c| (c.call as f64, c.best_so_far))
        .collect();
    let shown: Vec<(f64, f64)> = calls
        .iter()
        .map(|c| (c.call as f64, c.true_return))
        .collect();
    let y = bounds(best.iter().chain(&shown).map(|p| p.1));
    let data = vec![
        series(&best, GraphType::Line, Color::Green).name("best so far"),
        series(&shown, GraphType::Scatter, Color::Yellow).name("shown"),
    ];
    let chart = by_call(data, y, " true return by expert call ", calls);
    f.render_widget(chart, area);
}

fn draw_alpha(f: &mut Frame, area: Rect, calls: &[CallSample]) {
    let points: Vec<(f64, f64)> = calls
        .iter()
        .filter(|c| c.alpha.is_finite() && c.alpha > 0.0)
        .map(|c| (c.call as f64, c.alpha.log10()))
        .collect();
    let y = bounds(points.iter().map(|p| p.1));
    let data = vec![series(&points, GraphType::Line, Color::Cyan)];
    f.render_widget(by_call(data, y, " log10 α ", calls), area);
}

/// One colour per robot (lanes share their robot's colour).
const ROBOT_COLOURS: [Color; 6] = [
    Color::LightRed,
    Color::LightBlue,
    Color::LightGreen,
    Color::LightMagenta,
    Color::LightYellow,
    Color::LightCyan,
];

fn draw_arena(f: &mut Frame, area: Rect, view: &View) {
    let (width, height) = view
        .frame
        .map_or((100.0, 100.0), |e| (e.arena_width, e.arena_height));
    let mut by_robot: Vec<Vec<(f64, f64)>> = vec![Vec::new(); ROBOT_COLOURS.len()];
    if let Some(p) = &view.poses {
        let robots = (p.robots as usize).max(1);
        for (i, pose) in p.filled().iter().enumerate() {
            by_robot[(i % robots) % ROBOT_COLOURS.len()]
                .push((f64::from(pose.x), f64::from(pose.y)));
        }
    }
    let title = match &view.poses {
        Some(p) => format!(" arena: {} lanes, step {} ", p.lanes, p.step),
        None => " arena ".to_string(),
    };
    let shape = view.arena.clone().unwrap_or_default();
    let canvas = Canvas::default()
        .block(Block::bordered().title(title))
        .marker(Marker::Braille)
        .x_bounds([0.0, width])
        .y_bounds([0.0, height])
        .paint(move |ctx| {
            ctx.draw(&Rectangle {
                x: 0.0,
                y: 0.0,
                width,
                height,
                color: Color::DarkGray,
            });
            for corners in &shape.walls {
                for (a, b) in corners.iter().zip(corners.iter().cycle().skip(1)) {
                    ctx.draw(&CanvasLine::new(a.0, a.1, b.0, b.1, Color::White));
                }
            }
            if let Some(((x, y), radius)) = shape.goal {
                ctx.draw(&Circle {
                    x,
                    y,
                    radius,
                    color: Color::Green,
                });
            }
            for (coords, colour) in by_robot.iter().zip(ROBOT_COLOURS) {
                ctx.draw(&Points::new(coords, colour));
            }
        });
    f.render_widget(canvas, area);
}

fn numbers_text(view: &View) -> Vec<Line<'static>> {
    let Some(c) = view.calls.last() else {
        return vec![Line::from("no expert call yet")];
    };
    let opt = |v: f64| {
        if v.is_finite() {
            format!("{v:.4}")
        } else {
            "-".into()
        }
    };
    vec![
        Line::from(format!(
            "call {:>5}   return {}",
            c.call,
            opt(c.true_return)
        )),
        Line::from(format!("best  {}   α {}", opt(c.best_so_far), opt(c.alpha))),
        Line::from(format!("σ {}   BvR states {}", opt(c.sigma), c.bvr_states)),
        Line::from(format!("pairs {}   fit {}", c.pairs, opt(c.fit_objective))),
        Line::from(format!(
            "robot-steps {}   {:.1} s",
            c.robot_steps, c.wall_seconds
        )),
        Line::from(format!(
            "poses {} seen, {} lost",
            view.pose_samples, view.poses_lost
        )),
    ]
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use ratatui::backend::TestBackend;
    use swarm_ppl_shared::telemetry::Pose;

    fn call(n: u64, best: f64) -> CallSample {
        CallSample {
            call: n,
            true_return: best - 1.0,
            best_so_far: best,
            alpha: 0.5,
            sigma: 0.3,
            bvr_states: 10 * n,
            pairs: n,
            fit_objective: 1.5,
            robot_steps: 1000 * n,
            wall_seconds: n as f64,
            queries: 6,
            fit_at_pass_limit: 0,
        }
    }

    fn event(kind: EventKind, calls: u64) -> RunEvent {
        RunEvent {
            kind: kind as u32,
            robots: 2,
            calls,
            queries: 6,
            wall_seconds: 1.0,
            best_so_far: 2.0,
            arena_width: 250.0,
            lanes: 7,
            reserved: 0,
            arena_height: 250.0,
        }
    }

    /// A run's telemetry.json as a test needs it: a domain that does not
    /// exist, the run at `run_dir` (also `commands::watch`'s tests).
    pub(crate) fn info_at(run_dir: &str) -> TelemetryInfo {
        TelemetryInfo {
            domain: "sp1t2n0".into(),
            prefix: "sp1t2n0_".into(),
            root: "/nonexistent/sp1t2n0".into(),
            calls_service: String::new(),
            poses_service: String::new(),
            events_service: String::new(),
            pose_every: 0,
            min_interval_ms: 10,
            run_dir: run_dir.into(),
            layouts: Vec::new(),
        }
    }

    fn info() -> TelemetryInfo {
        info_at("/results/live")
    }

    #[test]
    fn absorb_counts_lost_pose_samples_and_keeps_the_last_event() {
        let mut view = View::default();
        let mut poses = Box::new(PoseSample::zeroed());
        poses.robots = 2;
        view.absorb(Drained {
            calls: vec![call(1, 1.0), call(2, 2.0)],
            latest_poses: Some(poses),
            pose_calls: vec![(0, 1), (1, 1), (5, 2)],
            events: vec![event(EventKind::Started, 0), event(EventKind::CallShown, 2)],
        });
        assert_eq!(view.calls.len(), 2);
        assert_eq!((view.pose_samples, view.poses_lost), (3, 3));
        assert_eq!(view.last_event, Some(EventKind::CallShown));
        view.absorb(Drained {
            pose_calls: vec![(6, 3)],
            events: vec![event(EventKind::Finished, 6)],
            ..Drained::default()
        });
        assert_eq!((view.pose_samples, view.poses_lost), (4, 3));
        view.gone = true;
        assert!(status_line(&view, &info()).contains("[finished]"));
    }

    #[test]
    fn a_view_fits_80_by_24() {
        let mut p = Box::new(PoseSample::zeroed());
        (p.robots, p.lanes, p.count, p.step) = (2, 7, 14, 42);
        for (i, pose) in p.poses.iter_mut().take(14).enumerate() {
            *pose = Pose {
                x: 10.0 * i as f32,
                y: 200.0 - 10.0 * i as f32,
                heading: 0.0,
            };
        }
        let view = View {
            calls: (1..=3).map(|n| call(n, n as f64)).collect(),
            frame: Some(event(EventKind::CallShown, 3)),
            last_event: Some(EventKind::CallShown),
            poses: Some(p),
            ..View::default()
        };
        let mut terminal = ratatui::Terminal::new(TestBackend::new(80, 24)).unwrap();
        terminal.draw(|f| draw(f, &view, &info())).unwrap();
        let text: String = terminal
            .backend()
            .buffer()
            .content()
            .iter()
            .map(|c| c.symbol())
            .collect();
        for want in [
            "[running]",
            "call 3/6",
            "current call",
            "arena: 7 lanes, step 42",
            "log10 α",
            "BvR states 30",
        ] {
            assert!(
                text.contains(want),
                "{want:?} not on the 80x24 screen:\n{text}"
            );
        }
    }

    /// The cells of the arena panel drawn in `colour`.
    fn cells_in(view: &View, colour: Color) -> usize {
        let mut terminal = ratatui::Terminal::new(TestBackend::new(80, 24)).unwrap();
        terminal.draw(|f| draw(f, view, &info())).unwrap();
        let buffer = terminal.backend().buffer().clone();
        buffer
            .content()
            .iter()
            .filter(|c| c.fg == colour && c.symbol() != " ")
            .count()
    }

    #[test]
    fn the_screen_shows_the_mazes_walls_and_goal() {
        let maze = crate::runner::load_scenario(Some(Path::new("maze")), None, &[])
            .unwrap()
            .scenario;
        let arena = ArenaShape::of(&maze);
        assert!(arena.walls.len() >= 2, "{arena:?}");
        assert!(arena.goal.is_some());
        let bare = View {
            frame: Some(event(EventKind::CallShown, 1)),
            ..View::default()
        };
        let with = View {
            arena: Some(arena),
            frame: Some(event(EventKind::CallShown, 1)),
            ..View::default()
        };
        // Before: the arena panel held only its frame and the robots' dots.
        assert_eq!(cells_in(&bare, Color::White), 0);
        assert_eq!(cells_in(&bare, Color::Green), 0);
        let walls = cells_in(&with, Color::White);
        assert!(walls > 20, "{walls} wall cells");
        assert!(cells_in(&with, Color::Green) > 0, "no goal drawn");
    }
}
