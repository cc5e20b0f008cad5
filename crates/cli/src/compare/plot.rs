//! The paired-cycles plot of `bench compare --plot`: one point per paired run, A's cycles across
//! and B's up, the diagonal where they are equal (below it B was faster), each point coloured by
//! which of the two succeeded. Written as SVG text (deterministic, one decimal), rasterized for a
//! `.png` by [`crate::render::plot::rasterize`].
use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::{Run, RunKey};
use crate::render::plot::{n, nice_axis};

/// The extensions the plot can be written as.
pub const EXTENSIONS: &[&str] = &["png", "svg"];

const SIZE: f64 = 480.0;
const LEFT: f64 = 70.0;
const TOP: f64 = 50.0;
const BOTTOM: f64 = 60.0;
const RIGHT: f64 = 190.0;

/// Which runs of a pair succeeded, and how it is drawn: (fill colour, legend label).
const KINDS: [(&str, &str); 4] = [
    ("#2166ac", "both succeeded"),
    ("#d7301f", "only A succeeded"),
    ("#1a9850", "only B succeeded"),
    ("#999999", "neither succeeded"),
];

/// The plot's SVG text.
pub fn svg(a: &BTreeMap<RunKey, Run>, b: &BTreeMap<RunKey, Run>) -> String {
    let points: Vec<(f64, f64, usize)> = a
        .iter()
        .filter_map(|(key, ra)| b.get(key).map(|rb| (ra, rb)))
        .map(|(ra, rb)| {
            let kind = match (ra.success, rb.success) {
                (true, true) => 0,
                (true, false) => 1,
                (false, true) => 2,
                (false, false) => 3,
            };
            (ra.cycles, rb.cycles, kind)
        })
        .collect();
    let max = points.iter().map(|p| p.0.max(p.1)).fold(0.0, f64::max);
    let (end, step) = nice_axis(max, 5.0);
    let x = |v: f64| LEFT + v / end * SIZE;
    let y = |v: f64| TOP + SIZE - v / end * SIZE;
    let (width, height) = (LEFT + SIZE + RIGHT, TOP + SIZE + BOTTOM);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">",
        w = n(width),
        h = n(height)
    );
    let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>");
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"24\" font-size=\"15\">Cycles per paired run: A across, B up ({} pairs)</text>",
        n(LEFT),
        points.len()
    );
    // Grid, ticks and labels.
    let mut v = 0.0;
    while v <= end + step / 2.0 {
        let _ = writeln!(
            s,
            "<line x1=\"{x0}\" y1=\"{yv}\" x2=\"{x1}\" y2=\"{yv}\" stroke=\"#e5e5e5\"/><line x1=\"{xv}\" y1=\"{y0}\" x2=\"{xv}\" y2=\"{y1}\" stroke=\"#e5e5e5\"/>",
            x0 = n(x(0.0)),
            x1 = n(x(end)),
            yv = n(y(v)),
            xv = n(x(v)),
            y0 = n(y(0.0)),
            y1 = n(y(end))
        );
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{v}</text><text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{v}</text>",
            n(x(0.0) - 6.0),
            n(y(v) + 4.0),
            n(x(v)),
            n(y(0.0) + 18.0)
        );
        v += step;
    }
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#333333\"/>",
        n(x(0.0)),
        n(y(end)),
        n(SIZE),
        n(SIZE)
    );
    let _ = writeln!(
        s,
        "<line id=\"diagonal\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#555555\" stroke-dasharray=\"5 4\"/>",
        n(x(0.0)),
        n(y(0.0)),
        n(x(end)),
        n(y(end))
    );
    let _ = writeln!(s, "<g id=\"runs\" fill-opacity=\"0.7\">");
    for &(va, vb, kind) in &points {
        let _ = writeln!(
            s,
            "<circle cx=\"{}\" cy=\"{}\" r=\"3.5\" fill=\"{}\"/>",
            n(x(va)),
            n(y(vb)),
            KINDS[kind].0
        );
    }
    let _ = writeln!(s, "</g>");
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">cycles, A</text>",
        n(x(end / 2.0)),
        n(height - 16.0)
    );
    let _ = writeln!(
        s,
        "<text transform=\"translate(18 {}) rotate(-90)\" text-anchor=\"middle\">cycles, B</text>",
        n(y(end / 2.0))
    );
    let lx = x(end) + 20.0;
    let _ = writeln!(s, "<g id=\"legend\">");
    for (i, (colour, label)) in KINDS.iter().enumerate() {
        let ly = y(end) + 10.0 + 20.0 * i as f64;
        let _ = writeln!(
            s,
            "<circle cx=\"{}\" cy=\"{}\" r=\"4\" fill=\"{colour}\"/><text x=\"{}\" y=\"{}\">{label}</text>",
            n(lx + 4.0),
            n(ly),
            n(lx + 14.0),
            n(ly + 4.0)
        );
    }
    let ly = y(end) + 10.0 + 20.0 * KINDS.len() as f64;
    let _ = writeln!(
        s,
        "<line x1=\"{}\" y1=\"{y}\" x2=\"{}\" y2=\"{y}\" stroke=\"#555555\" stroke-dasharray=\"5 4\"/><text x=\"{}\" y=\"{}\">A = B (below: B faster)</text>",
        n(lx),
        n(lx + 10.0),
        n(lx + 14.0),
        n(ly + 4.0),
        y = n(ly)
    );
    let _ = writeln!(s, "</g>\n</svg>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(success: bool, cycles: f64) -> Run {
        Run {
            success,
            cycles,
            collisions: 0.0,
            values: BTreeMap::new(),
        }
    }

    #[test]
    fn one_point_per_pair_coloured_by_who_succeeded() {
        let key = |c: &str| (c.to_string(), 1);
        let a = BTreeMap::from([
            (key("x"), run(true, 1000.0)),
            (key("y"), run(true, 2000.0)),
            (key("z"), run(false, 5000.0)),
            (key("only-a"), run(true, 10.0)),
        ]);
        let b = BTreeMap::from([
            (key("x"), run(true, 800.0)),
            (key("y"), run(false, 5000.0)),
            (key("z"), run(true, 3000.0)),
        ]);
        let svg = svg(&a, &b);
        assert_eq!(svg.matches("<circle cx").count(), 3 + KINDS.len());
        assert!(svg.contains("(3 pairs)"));
        // Axis to 5000 in steps of 1000; x = 1000 → 70 + 96, y = 800 → 50 + 480 − 76.8.
        assert!(svg.contains("<circle cx=\"166.0\" cy=\"453.2\" r=\"3.5\" fill=\"#2166ac\"/>"));
        for kind in [KINDS[1].0, KINDS[2].0] {
            assert_eq!(
                svg.matches(&format!("r=\"3.5\" fill=\"{kind}\"")).count(),
                1
            );
        }
        assert!(svg.contains(">5000</text>"));
    }
}
