//! The still picture of a run as SVG text: the true maze, the agent's believed walls (known
//! right, known wrong, unknown), the visited cells, the true and the estimated trajectories, the
//! start, the token, the return path and a legend.
//!
//! The text is deterministic: elements in a fixed order, every number written with one decimal
//! (in pixels), `-0.0` written as `0.0`, so a golden file can pin it
//! (`crates/cli/tests/render.rs`). No dependency: SVG is plain text.
use std::fmt::Write;

use crate::error::CliError;
use crate::record::Recording;

use super::{beliefs_at, judge, Belief, Scene};

/// Pixels per lab unit.
const SCALE: f64 = 40.0;
/// Margin around the maze, pixels.
const MARGIN: f64 = 20.0;
/// Height of the title band, pixels.
const TITLE: f64 = 30.0;
/// Height of the legend band, pixels.
const LEGEND: f64 = 110.0;
/// Trajectory points closer than this to the last one drawn are skipped, lab units.
const MIN_STEP: f64 = 0.05;

/// Colours and dashes, shared with the legend.
const TRUE_WALL: &str = "#5a5a5a";
const VISITED: &str = "#dbe9f6";
const CLOSED_RIGHT: &str = "#1b9e77";
const OPEN_RIGHT: &str = "#a6dba0";
const WRONG: &str = "#d7191c";
const UNKNOWN: &str = "#fdae61";
const TRUTH_PATH: &str = "#2166ac";
const ESTIMATE_PATH: &str = "#e66101";
const RETURN_PATH: &str = "#762a83";

/// A number for the SVG text: one decimal, never `-0.0`.
fn n(v: f64) -> String {
    let s = format!("{v:.1}");
    if s == "-0.0" {
        "0.0".to_string()
    } else {
        s
    }
}

/// Escapes text for an SVG text node or attribute.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Lab to picture coordinates (y flipped).
struct Frame {
    height: f64,
}

impl Frame {
    fn x(&self, x: f64) -> f64 {
        MARGIN + x * SCALE
    }
    fn y(&self, y: f64) -> f64 {
        TITLE + MARGIN + (self.height - y) * SCALE
    }
    fn point(&self, x: f64, y: f64) -> String {
        format!("{},{}", n(self.x(x)), n(self.y(y)))
    }
}

/// The polyline points of a trajectory, thinned to steps of at least [`MIN_STEP`].
fn polyline(f: &Frame, points: impl Iterator<Item = (f64, f64)>) -> String {
    let mut out = Vec::new();
    let mut last: Option<(f64, f64)> = None;
    let mut pending: Option<(f64, f64)> = None;
    for p in points {
        match last {
            Some(q) if (p.0 - q.0).hypot(p.1 - q.1) < MIN_STEP => pending = Some(p),
            _ => {
                out.push(f.point(p.0, p.1));
                last = Some(p);
                pending = None;
            }
        }
    }
    if let Some(p) = pending {
        out.push(f.point(p.0, p.1));
    }
    out.join(" ")
}

/// The stroke attributes of a belief (the legend uses the same).
fn belief_style(b: Belief) -> String {
    let (colour, width, dash) = match b {
        Belief::ClosedRight => (CLOSED_RIGHT, 5, ""),
        Belief::OpenRight => (OPEN_RIGHT, 2, "2 4"),
        Belief::ClosedWrong => (WRONG, 5, ""),
        Belief::OpenWrong => (WRONG, 3, "6 4"),
        Belief::Unknown => (UNKNOWN, 2, "5 5"),
    };
    let dash = if dash.is_empty() {
        String::new()
    } else {
        format!(" stroke-dasharray=\"{dash}\"")
    };
    format!("stroke=\"{colour}\" stroke-width=\"{width}\"{dash}")
}

/// The whole picture of a recorded run.
pub fn render(rec: &Recording) -> Result<String, CliError> {
    let scene = Scene::new(rec)?;
    let f = Frame {
        height: scene.lab.height,
    };
    let width = 2.0 * MARGIN + scene.lab.width * SCALE;
    let height = TITLE + 2.0 * MARGIN + scene.lab.height * SCALE + LEGEND;
    let mut s = String::new();
    // Writing to a String cannot fail: the results of write! are ignored below.
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"13\">",
        w = n(width),
        h = n(height)
    );
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>");
    let last = rec.frames.last();
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"20\" font-size=\"16\">{} — {} cycles, final state {}</text>",
        n(MARGIN),
        escape(&scene.lab.name),
        last.map(|fr| fr.t).unwrap_or(0),
        escape(last.map(|fr| fr.state.as_str()).unwrap_or("none"))
    );

    // Visited cells.
    let _ = writeln!(s, "<g id=\"visited\" fill=\"{VISITED}\">");
    for v in &rec.visits {
        let (row, col) = (f64::from(v[1]), f64::from(v[2]));
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>",
            n(f.x(2.0 * col)),
            n(f.y(2.0 * row + 2.0)),
            n(2.0 * SCALE),
            n(2.0 * SCALE)
        );
    }
    let _ = writeln!(s, "</g>");

    // The true maze: the lab's wall polygons and the border.
    let _ = writeln!(s, "<g id=\"true-walls\" fill=\"{TRUE_WALL}\">");
    for wall in &scene.lab.walls {
        let points: Vec<String> = wall.corners.iter().map(|p| f.point(p.x, p.y)).collect();
        let _ = writeln!(s, "<polygon points=\"{}\"/>", points.join(" "));
    }
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"{TRUE_WALL}\" stroke-width=\"4\"/>",
        n(f.x(0.0)),
        n(f.y(scene.lab.height)),
        n(scene.lab.width * SCALE),
        n(scene.lab.height * SCALE)
    );
    let _ = writeln!(s, "</g>");

    // The agent's final belief, side by side.
    let beliefs = beliefs_at(rec, u32::MAX);
    let _ = writeln!(s, "<g id=\"belief\" stroke-linecap=\"butt\">");
    for seg in scene.segments() {
        let b = judge(&scene, &beliefs, seg);
        let ((x0, y0), (x1, y1)) = seg.ends();
        let _ = writeln!(
            s,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" {}/>",
            n(f.x(x0)),
            n(f.y(y0)),
            n(f.x(x1)),
            n(f.y(y1)),
            belief_style(b)
        );
    }
    let _ = writeln!(s, "</g>");

    // The return path the agent kept, through cell centres.
    if !rec.return_path.is_empty() {
        let points: Vec<String> = rec
            .return_path
            .iter()
            .map(|c| f.point(f64::from(2 * c[1] + 1), f64::from(2 * c[0] + 1)))
            .collect();
        let _ = writeln!(
            s,
            "<polyline id=\"return-path\" points=\"{}\" fill=\"none\" stroke=\"{RETURN_PATH}\" stroke-opacity=\"0.45\" stroke-width=\"14\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>",
            points.join(" ")
        );
    }

    // Trajectories.
    let truth = polyline(&f, rec.frames.iter().map(|fr| (fr.truth[0], fr.truth[1])));
    let _ = writeln!(
        s,
        "<polyline id=\"true-trajectory\" points=\"{truth}\" fill=\"none\" stroke=\"{TRUTH_PATH}\" stroke-width=\"2\"/>"
    );
    let estimate = polyline(
        &f,
        rec.frames
            .iter()
            .filter_map(|fr| fr.belief.map(|b| (b[0], b[1]))),
    );
    let _ = writeln!(
        s,
        "<polyline id=\"estimated-trajectory\" points=\"{estimate}\" fill=\"none\" stroke=\"{ESTIMATE_PATH}\" stroke-width=\"1.5\" stroke-dasharray=\"4 3\"/>"
    );

    // Start, token, final pose.
    let start = (
        f64::from(2 * rec.start_cell[1] + 1),
        f64::from(2 * rec.start_cell[0] + 1),
    );
    let _ = writeln!(
        s,
        "<g id=\"start\"><circle cx=\"{}\" cy=\"{}\" r=\"14\" fill=\"none\" stroke=\"#1a9641\" stroke-width=\"3\"/><text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#1a9641\" font-weight=\"bold\">S</text></g>",
        n(f.x(start.0)),
        n(f.y(start.1)),
        n(f.x(start.0)),
        n(f.y(start.1) + 5.0)
    );
    if let Some(token) = rec.token_cell {
        let (x, y) = (f64::from(2 * token[1] + 1), f64::from(2 * token[0] + 1));
        let _ = writeln!(
            s,
            "<g id=\"token\"><circle cx=\"{}\" cy=\"{}\" r=\"14\" fill=\"#fee08b\" stroke=\"#b8860b\" stroke-width=\"3\"/><text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#7a5a00\" font-weight=\"bold\">T</text></g>",
            n(f.x(x)),
            n(f.y(y)),
            n(f.x(x)),
            n(f.y(y) + 5.0)
        );
    }
    if let Some(fr) = last {
        let [x, y, th] = fr.truth;
        let _ = writeln!(
            s,
            "<g id=\"final-pose\"><circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\" stroke=\"{TRUTH_PATH}\" stroke-width=\"2\"/><line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{TRUTH_PATH}\" stroke-width=\"2\"/></g>",
            n(f.x(x)),
            n(f.y(y)),
            n(0.5 * SCALE),
            n(f.x(x)),
            n(f.y(y)),
            n(f.x(x + 0.5 * th.cos())),
            n(f.y(y + 0.5 * th.sin()))
        );
    }
    legend(&mut s, TITLE + 2.0 * MARGIN + scene.lab.height * SCALE);
    s.push_str("</svg>\n");
    Ok(s)
}

/// The legend band, starting at picture height `top`.
fn legend(s: &mut String, top: f64) {
    let line = |stroke: &str, width: f64, dash: &str, opacity: f64| {
        let dash = if dash.is_empty() {
            String::new()
        } else {
            format!(" stroke-dasharray=\"{dash}\"")
        };
        format!(
            "<line x1=\"0\" y1=\"0\" x2=\"30\" y2=\"0\" stroke=\"{stroke}\" stroke-width=\"{}\" stroke-opacity=\"{}\"{dash}/>",
            n(width),
            n(opacity)
        )
    };
    let items: [(String, &str); 12] = [
        (
            format!("<rect x=\"0\" y=\"-4\" width=\"30\" height=\"8\" fill=\"{TRUE_WALL}\"/>"),
            "true wall",
        ),
        (line(CLOSED_RIGHT, 5.0, "", 1.0), "believed wall, right"),
        (line(OPEN_RIGHT, 2.0, "2 4", 1.0), "believed open, right"),
        (line(WRONG, 5.0, "", 1.0), "believed wall, wrong"),
        (line(WRONG, 3.0, "6 4", 1.0), "believed open, wrong"),
        (line(UNKNOWN, 2.0, "5 5", 1.0), "unknown"),
        (
            format!("<rect x=\"0\" y=\"-8\" width=\"30\" height=\"16\" fill=\"{VISITED}\"/>"),
            "visited cell",
        ),
        (line(TRUTH_PATH, 2.0, "", 1.0), "true trajectory"),
        (line(ESTIMATE_PATH, 1.5, "4 3", 1.0), "estimated trajectory"),
        (line(RETURN_PATH, 10.0, "", 0.45), "return path"),
        (
            "<circle cx=\"15\" cy=\"0\" r=\"8\" fill=\"none\" stroke=\"#1a9641\" stroke-width=\"3\"/>"
                .to_string(),
            "start (S)",
        ),
        (
            "<circle cx=\"15\" cy=\"0\" r=\"8\" fill=\"#fee08b\" stroke=\"#b8860b\" stroke-width=\"3\"/>"
                .to_string(),
            "token (T)",
        ),
    ];
    let _ = writeln!(s, "<g id=\"legend\">");
    for (i, (swatch, label)) in items.iter().enumerate() {
        let (col, row) = ((i % 4) as f64, (i / 4) as f64);
        let (x, y) = (MARGIN + col * 270.0, top + 20.0 + row * 30.0);
        let _ = writeln!(
            s,
            "<g transform=\"translate({},{})\">{swatch}<text x=\"40\" y=\"5\">{label}</text></g>",
            n(x),
            n(y)
        );
    }
    let _ = writeln!(s, "</g>");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_one_decimal_and_no_negative_zero() {
        assert_eq!(n(-0.01), "0.0");
        assert_eq!(n(12.345), "12.3");
        assert_eq!(n(-3.26), "-3.3");
    }

    #[test]
    fn close_points_are_thinned_but_the_last_is_kept() {
        let f = Frame { height: 2.0 };
        let pts = [
            (0.0, 0.0),
            (0.01, 0.0),
            (0.02, 0.0),
            (1.0, 0.0),
            (1.01, 0.0),
        ];
        let line = polyline(&f, pts.into_iter());
        assert_eq!(line, "20.0,130.0 60.0,130.0 60.4,130.0");
    }
}
