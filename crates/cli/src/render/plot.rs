//! The pose error (distance between the estimate and the truth) and the heading error (estimate
//! minus truth, wrapped) against the cycle, as a two-panel plot; and the rasterizer that turns
//! this crate's SVG pictures into PNG.
//!
//! The plot is written as SVG text like the maze picture (deterministic, one decimal), then
//! rasterized with `resvg` (text in the system's sans-serif font; without any font installed
//! the lines still draw, the labels do not).
use std::fmt::Write;

use crate::error::CliError;
use crate::record::Recording;

use super::heading_error;

const WIDTH: f64 = 900.0;
const PANEL: f64 = 220.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const GAP: f64 = 60.0;

/// A number for the SVG text: one decimal, never `-0.0`.
fn n(v: f64) -> String {
    let s = format!("{v:.1}");
    if s == "-0.0" {
        "0.0".to_string()
    } else {
        s
    }
}

/// A "nice" upper bound and tick step for an axis from 0 (or symmetric) to `max`.
fn nice(max: f64) -> (f64, f64) {
    let max = if max.is_finite() && max > 0.0 {
        max
    } else {
        1.0
    };
    let raw = max / 4.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    ((max / step).ceil() * step, step)
}

/// The series: `(cycle, pose error, heading error in degrees)` for every frame with an estimate.
pub fn errors(rec: &Recording) -> Vec<(u32, f64, f64)> {
    rec.frames
        .iter()
        .filter_map(|f| {
            f.belief.map(|b| {
                (
                    f.t,
                    (b[0] - f.truth[0]).hypot(b[1] - f.truth[1]),
                    heading_error(b[2], f.truth[2]).to_degrees(),
                )
            })
        })
        .collect()
}

/// One panel: axes, ticks, grid, the series, a title. `symmetric` puts 0 in the middle.
#[allow(clippy::too_many_arguments)]
fn panel(
    s: &mut String,
    top: f64,
    title: &str,
    unit: &str,
    t_max: f64,
    points: &[(f64, f64)],
    symmetric: bool,
    colour: &str,
) {
    let width = WIDTH - LEFT - RIGHT;
    let peak = points.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
    let (y_max, y_step) = nice(peak);
    let y_min = if symmetric { -y_max } else { 0.0 };
    let (t_top, t_step) = nice(t_max);
    let x = |t: f64| LEFT + t / t_top * width;
    let y = |v: f64| top + (y_max - v) / (y_max - y_min) * PANEL;
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"15\">{title}</text>",
        n(LEFT),
        n(top - 10.0)
    );
    let mut v = y_min;
    while v <= y_max + 1e-9 {
        let _ = writeln!(
            s,
            "<line x1=\"{a}\" y1=\"{b}\" x2=\"{c}\" y2=\"{b}\" stroke=\"#dddddd\"/><text x=\"{d}\" y=\"{e}\" text-anchor=\"end\">{}</text>",
            format_tick(v, y_step),
            a = n(LEFT),
            b = n(y(v)),
            c = n(LEFT + width),
            d = n(LEFT - 6.0),
            e = n(y(v) + 4.0)
        );
        v += y_step;
    }
    let mut t = 0.0;
    while t <= t_top + 1e-9 {
        let _ = writeln!(
            s,
            "<line x1=\"{a}\" y1=\"{b}\" x2=\"{a}\" y2=\"{c}\" stroke=\"#dddddd\"/><text x=\"{a}\" y=\"{d}\" text-anchor=\"middle\">{}</text>",
            format_tick(t, t_step),
            a = n(x(t)),
            b = n(top),
            c = n(top + PANEL),
            d = n(top + PANEL + 16.0)
        );
        t += t_step;
    }
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444444\"/>",
        n(LEFT),
        n(top),
        n(width),
        n(PANEL)
    );
    let _ = writeln!(
        s,
        "<text transform=\"translate({},{}) rotate(-90)\" text-anchor=\"middle\">{unit}</text>",
        n(18.0),
        n(top + PANEL / 2.0)
    );
    let line: Vec<String> = points
        .iter()
        .map(|p| format!("{},{}", n(x(p.0)), n(y(p.1))))
        .collect();
    let _ = writeln!(
        s,
        "<polyline points=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"1.2\"/>",
        line.join(" ")
    );
}

/// A tick label with as many decimals as the step needs.
fn format_tick(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10().floor()) as usize
            + usize::from((step * 10f64.powf(-step.log10().floor())).fract() > 1e-6)
    };
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s.trim_start_matches(['-', '0', '.']).is_empty() {
        s[1..].to_string()
    } else {
        s
    }
}

/// The plot as SVG text.
pub fn svg(rec: &Recording) -> String {
    let series = errors(rec);
    let t_max = series.last().map_or(1.0, |p| f64::from(p.0));
    let pose: Vec<(f64, f64)> = series.iter().map(|p| (f64::from(p.0), p.1)).collect();
    let heading: Vec<(f64, f64)> = series.iter().map(|p| (f64::from(p.0), p.2)).collect();
    let height = TOP + 2.0 * PANEL + GAP + 40.0;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">",
        w = n(WIDTH),
        h = n(height)
    );
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>");
    panel(
        &mut s,
        TOP,
        "Pose error |estimate − truth| against cycle",
        "lab units",
        t_max,
        &pose,
        false,
        "#2166ac",
    );
    panel(
        &mut s,
        TOP + PANEL + GAP,
        "Heading error (estimate − truth) against cycle",
        "degrees",
        t_max,
        &heading,
        true,
        "#e66101",
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">cycle</text>",
        n(LEFT + (WIDTH - LEFT - RIGHT) / 2.0),
        n(height - 6.0)
    );
    s.push_str("</svg>\n");
    s
}

/// The plot as PNG bytes.
pub fn render_png(rec: &Recording) -> Result<Vec<u8>, CliError> {
    rasterize(&svg(rec))
}

/// Sans-serif faces to use, in order of preference, for the SVG's `font-family="sans-serif"`.
const SANS_SERIF: [&str; 5] = [
    "DejaVu Sans",
    "Liberation Sans",
    "Noto Sans",
    "Arial",
    "FreeSans",
];

/// Rasterizes one of this crate's SVG pictures to PNG at its own size.
pub fn rasterize(svg: &str) -> Result<Vec<u8>, CliError> {
    let mut options = resvg::usvg::Options::default();
    let fonts = options.fontdb_mut();
    fonts.load_system_fonts();
    // The generic family names an installed face (fontdb's default, Arial, is rarely there).
    let installed: Vec<String> = fonts
        .faces()
        .flat_map(|face| face.families.iter().map(|(name, _)| name.clone()))
        .collect();
    let sans = SANS_SERIF
        .iter()
        .map(|s| s.to_string())
        .find(|want| installed.contains(want))
        .or_else(|| installed.first().cloned());
    if let Some(family) = sans {
        fonts.set_sans_serif_family(family);
    }
    let tree = resvg::usvg::Tree::from_str(svg, &options)
        .map_err(|e| CliError::Usage(format!("cannot read the picture's SVG: {e}")))?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| CliError::Usage("the picture has no size".into()))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| CliError::Usage(format!("cannot encode the PNG: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_end_on_round_numbers() {
        let close =
            |(a, b): (f64, f64), (c, d): (f64, f64)| (a - c).abs() < 1e-9 && (b - d).abs() < 1e-9;
        assert!(close(nice(0.137), (0.15, 0.05)), "{:?}", nice(0.137));
        assert!(close(nice(2755.0), (3000.0, 1000.0)));
        assert!(close(nice(0.0), (1.0, 0.25)));
    }

    #[test]
    fn tick_labels_have_the_decimals_the_step_needs() {
        assert_eq!(format_tick(0.15, 0.05), "0.15");
        assert_eq!(format_tick(2000.0, 500.0), "2000");
        assert_eq!(format_tick(-0.0, 0.5), "0.0");
        assert_eq!(format_tick(0.75, 0.25), "0.75");
    }

    #[test]
    fn the_series_is_distance_and_wrapped_heading_difference() {
        use crate::record::Frame;
        let frame = |t, truth: [f64; 3], belief| Frame {
            t,
            truth,
            belief,
            ir: [None; 4],
            state: "Exploring".into(),
            leds: [false; 3],
        };
        let mut rec = Recording::new(String::new(), [0, 0], None);
        rec.frames = vec![
            frame(0, [1.0, 1.0, 0.0], None),
            frame(1, [1.0, 1.0, 3.1], Some([1.3, 1.4, -3.1])),
        ];
        let series = errors(&rec);
        assert_eq!(series.len(), 1);
        let (t, pose, heading_deg) = series[0];
        assert_eq!(t, 1);
        assert!((pose - 0.5).abs() < 1e-12);
        // -3.1 - 3.1 wraps to 2π - 6.2 rad.
        let want = (2.0 * std::f64::consts::PI - 6.2).to_degrees();
        assert!((heading_deg - want).abs() < 1e-9, "{heading_deg}");
    }
}
