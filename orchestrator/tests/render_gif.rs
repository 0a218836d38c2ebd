//! `render --gif`: an animated replay of a run's policies that a GIF
//! decoder reads back frame by frame, small, one lane or all; and the
//! refusals that name what to do.

mod common;

use common::{local_run, ok, refused};
use std::path::Path;

/// Frames and size (width, height) of a GIF, as the `gif` crate decodes it.
fn decode(path: &Path) -> (usize, (u16, u16)) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options
        .read_info(std::fs::File::open(path).unwrap())
        .unwrap();
    let size = (decoder.width(), decoder.height());
    let mut frames = 0;
    while decoder.read_next_frame().unwrap().is_some() {
        frames += 1;
    }
    (frames, size)
}

#[test]
fn a_gif_replay_decodes_frame_by_frame() {
    let tmp = tempfile::tempdir().unwrap();
    let run = local_run("maze", 3, &["--set", "horizon=60"], &tmp.path().join("exp"));
    let run = run.to_str().unwrap();
    let gif = tmp.path().join("final.gif");
    let printed = ok(&[
        "render",
        "--run",
        run,
        "--final",
        "--gif",
        "--frames",
        "8",
        "-o",
        gif.to_str().unwrap(),
    ]);
    let printed: serde_json::Value = serde_json::from_str(&printed).unwrap();
    let (frames, (w, h)) = decode(&gif);
    assert_eq!(printed["frames"], frames as u64, "{printed}");
    // 8 frames over the 60 steps, then the last one held.
    assert!(frames > 8, "{frames}");
    assert_eq!(w, 480);
    assert!(h > w, "a legend band above the arena: {w}×{h}");
    let bytes = std::fs::metadata(&gif).unwrap().len();
    assert!(bytes < 3_000_000, "{bytes} bytes");

    // The best 3 are three lanes; one of them alone.
    let lane = tmp.path().join("lane.gif");
    ok(&[
        "render",
        "--run",
        run,
        "--gif",
        "--lane",
        "3",
        "--frames",
        "4",
        "-o",
        lane.to_str().unwrap(),
    ]);
    assert!(decode(&lane).0 > 4);
    let e = refused(&[
        "render",
        "--run",
        run,
        "--final",
        "--gif",
        "--lane",
        "2",
        "-o",
        lane.to_str().unwrap(),
    ]);
    assert!(e.contains("--lane 2: this replay has lanes 1..=1"), "{e}");
    let png = tmp.path().join("x.png");
    let e = refused(&["render", "--run", run, "--gif", "-o", png.to_str().unwrap()]);
    assert!(e.contains("give -o NAME.gif"), "{e}");
    let e = refused(&["render", "--run", run, "-o", gif.to_str().unwrap()]);
    assert!(e.contains("add --gif"), "{e}");
    let e = refused(&[
        "render",
        "--run",
        run,
        "--lane",
        "1",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(e.contains("--gif"), "{e}");
}
