//! What every picture shares: choosing SVG or PNG from the file name, and
//! the font PNG text needs.

use anyhow::{bail, Result};
use std::path::Path;
use std::sync::OnceLock;
use swarm_ppl_shared::ppl::Algorithm;

/// Output format of a picture, from its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    /// Vector (text as SVG text: no font file needed).
    Svg,
    /// Bitmap (text drawn with a TTF found on the system).
    Png,
}

/// The format `path` asks for, or an error naming the accepted ones.
pub fn format_of(path: &Path) -> Result<ImageFormat> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("svg") => Ok(ImageFormat::Svg),
        Some("png") => Ok(ImageFormat::Png),
        _ => bail!(
            "{}: unknown picture format; accepted: .svg, .png",
            path.display()
        ),
    }
}

/// Does `path` name a GIF (`render --gif`'s animated replays)?
pub fn is_gif(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"))
}

/// Fonts tried for PNG text, in order.
const FONT_CANDIDATES: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/dejavu-core/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
];

/// Register a system TTF as plotters' "sans-serif" (once). Returns false
/// when none is found: pictures are then drawn without text. Both backends
/// need it: plotters measures text with the font even when SVG writes it.
pub fn ensure_font() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| {
        for path in FONT_CANDIDATES {
            if let Ok(bytes) = std::fs::read(path) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font(
                    "sans-serif",
                    plotters::style::FontStyle::Normal,
                    bytes,
                )
                .is_ok()
                {
                    return true;
                }
            }
        }
        tracing::warn!(
            "no TTF font found (install fonts-dejavu-core): PNG pictures will have no text"
        );
        false
    })
}

/// Turn a plotters error into anyhow.
pub fn plot_err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing failed: {e:?}")
}

/// Okabe–Ito colours, safe for colour-blind readers. The bluish green comes
/// last because `render` draws its reference track in green.
const PALETTE: [plotters::style::RGBColor; 6] = [
    plotters::style::RGBColor(0, 114, 178),
    plotters::style::RGBColor(213, 94, 0),
    plotters::style::RGBColor(204, 121, 167),
    plotters::style::RGBColor(86, 180, 233),
    plotters::style::RGBColor(230, 159, 0),
    plotters::style::RGBColor(0, 158, 115),
];

/// The colour of series `i` (lines of `plot`, tracks of `render`).
pub fn series_color(i: usize) -> plotters::style::RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Okabe–Ito's black: the seventh algorithm's colour (the palette's six
/// are taken by the first six).
const BLACK: plotters::style::RGBColor = plotters::style::RGBColor(0, 0, 0);

/// Grey, for a name that is no algorithm (e.g. an old directory's).
const UNKNOWN: plotters::style::RGBColor = plotters::style::RGBColor(128, 128, 128);

/// Each algorithm's colour, in [`Algorithm::ALL`]'s order: the palette's
/// six, then black. Its length is `ALL`'s, so an algorithm added there does
/// not compile until it is given a colour here, and the assertion below
/// refuses, at compile time, a colour given twice (or grey).
const ALGORITHM_COLORS: [plotters::style::RGBColor; Algorithm::ALL.len()] = [
    PALETTE[0], PALETTE[1], PALETTE[2], PALETTE[3], PALETTE[4], PALETTE[5], BLACK,
];

const _: () = assert!(
    all_distinct(&ALGORITHM_COLORS, UNKNOWN),
    "two algorithms share a colour, or one is grey"
);

/// No two of `colors` are alike, and none is `other`.
const fn all_distinct(
    colors: &[plotters::style::RGBColor],
    other: plotters::style::RGBColor,
) -> bool {
    const fn same(a: plotters::style::RGBColor, b: plotters::style::RGBColor) -> bool {
        a.0 == b.0 && a.1 == b.1 && a.2 == b.2
    }
    let mut i = 0;
    while i < colors.len() {
        if same(colors[i], other) {
            return false;
        }
        let mut j = 0;
        while j < i {
            if same(colors[i], colors[j]) {
                return false;
            }
            j += 1;
        }
        i += 1;
    }
    true
}

/// The colour of an algorithm, the same in every picture
/// (`ALGORITHM_COLORS`); a name that is no algorithm is grey.
pub fn algorithm_color(name: &str) -> plotters::style::RGBColor {
    Algorithm::parse(name).map_or(UNKNOWN, |a| ALGORITHM_COLORS[a.index()])
}

/// The colour of robot `i` of a run (a colour per robot in `render`).
pub fn robot_color(i: usize) -> plotters::style::RGBColor {
    series_color(i)
}

/// A value rounded for a legend or an axis tick: at most `digits` decimals, no trailing
/// zeros (`-97.45978895220892` → `-97.46`, `12.0` → `12`).
pub fn legend_number(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    // A value that rounds to zero from below is 0, not "-0".
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_are_fixed_per_algorithm_and_legends_rounded() {
        assert_eq!(algorithm_color("novelty"), PALETTE[3]);
        assert_eq!(algorithm_color("ppl-bvr"), PALETTE[0]);
        assert_eq!(algorithm_color("??"), UNKNOWN);
        assert_eq!(algorithm_color("ppl-param-no-exploration"), BLACK);
        assert_eq!(legend_number(-97.45978895220892, 2), "-97.46");
        assert_eq!(legend_number(12.0, 2), "12");
        assert_eq!(legend_number(0.5, 2), "0.5");
        assert_eq!(legend_number(-40.0, 3), "-40");
        assert_eq!(legend_number(-0.0001, 3), "0");
        assert!(is_gif(Path::new("a/replay.GIF")) && !is_gif(Path::new("a.png")));
    }
}
