//! Pictures of a run, drawn from its [`Recording`]: a still picture of the whole run as SVG
//! ([`svg`], or PNG), the pose and heading errors against the cycle as PNG or SVG ([`plot`]), and
//! a self-contained HTML page that replays the run cycle by cycle ([`replay`]). [`crate::output`]
//! checks the files asked for before the run.
//!
//! Everything here computes text or bytes; the caller (the binary) writes the files. The
//! [`Scene`] is what the three share: the true maze parsed from the recording's Lab XML, its
//! walls per cell side (the cell-centre midpoint rule of `ciberpath_agent::known_map`), and the
//! agent's final belief about each side, so "known right", "known wrong" and "unknown" mean the
//! same in every picture. Lab coordinates have y up; pictures flip it.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use ciberpath_agent::map::{Cell, Dir, Wall};
use ciberpath_proto::{Lab, LabCell, Point};

use crate::error::CliError;
use crate::record::Recording;
use crate::run::{row_col, RunReport};
use crate::scenario::Scenario;
use crate::serve::LinkFaults;

pub mod plot;
pub mod replay;
pub mod svg;

/// A side of a cell as the recording numbers it: 0 N, 1 E, 2 S, 3 W.
pub const SIDES: [Dir; 4] = [Dir::North, Dir::East, Dir::South, Dir::West];

/// What the agent believes about one wall, compared with the truth.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Belief {
    /// Never classified.
    Unknown,
    /// Believed closed, and it is.
    ClosedRight,
    /// Believed open, and it is.
    OpenRight,
    /// Believed closed, but it is open.
    ClosedWrong,
    /// Believed open, but there is a wall.
    OpenWrong,
}

/// One wall segment between two cells (or a cell and the border), named by the cell below or to
/// the left of it: `side` is North or East of `(row, col)`, or South / West for the border row
/// and column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Segment {
    /// Cell row, 0 at the bottom.
    pub row: i32,
    /// Cell column.
    pub col: i32,
    /// 0 N, 1 E, 2 S, 3 W.
    pub side: u8,
}

impl Segment {
    /// The two end points in lab coordinates.
    pub fn ends(&self) -> ((f64, f64), (f64, f64)) {
        let (x0, y0) = (f64::from(2 * self.col), f64::from(2 * self.row));
        match self.side {
            0 => ((x0, y0 + 2.0), (x0 + 2.0, y0 + 2.0)),
            1 => ((x0 + 2.0, y0), (x0 + 2.0, y0 + 2.0)),
            2 => ((x0, y0), (x0 + 2.0, y0)),
            _ => ((x0, y0), (x0, y0 + 2.0)),
        }
    }
}

/// The true maze and the agent's final belief about it.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The parsed lab.
    pub lab: Lab,
    /// Rows of cells (lab height / 2).
    pub rows: i32,
    /// Columns of cells (lab width / 2).
    pub cols: i32,
    /// Per cell (row-major, row 0 at the bottom), bit `side` set when that side is truly closed.
    pub closed: Vec<u8>,
}

impl Scene {
    /// The scene of a recording.
    pub fn new(rec: &Recording) -> Result<Scene, CliError> {
        let lab = Lab::parse(&rec.lab_xml, "recorded lab")?;
        let rows = (lab.height / 2.0).round().max(1.0) as i32;
        let cols = (lab.width / 2.0).round().max(1.0) as i32;
        let start = LabCell::new(rec.start_cell[0], rec.start_cell[1]);
        let truth = ciberpath_agent::known_map::from_lab(&lab, start, None);
        let mut closed = Vec::with_capacity((rows * cols) as usize);
        for row in 0..rows {
            for col in 0..cols {
                let rel = Cell::relative(LabCell::new(row, col), start);
                let mut bits = 0u8;
                for (side, dir) in SIDES.iter().enumerate() {
                    if truth.wall(rel, *dir) != Wall::Open {
                        bits |= 1 << side;
                    }
                }
                closed.push(bits);
            }
        }
        Ok(Scene {
            lab,
            rows,
            cols,
            closed,
        })
    }

    /// Every wall segment of the maze once: North and East of every cell, South of row 0 and
    /// West of column 0, in row, column, side order.
    pub fn segments(&self) -> Vec<Segment> {
        let mut out = Vec::new();
        for row in 0..self.rows {
            for col in 0..self.cols {
                for side in [0u8, 1, 2, 3] {
                    if (side == 2 && row != 0) || (side == 3 && col != 0) {
                        continue;
                    }
                    out.push(Segment { row, col, side });
                }
            }
        }
        out
    }

    /// The segment is truly closed.
    pub fn is_closed(&self, s: Segment) -> bool {
        let index = (s.row * self.cols + s.col) as usize;
        self.closed
            .get(index)
            .is_some_and(|bits| bits & (1 << s.side) != 0)
    }
}

/// The belief states after all wall events up to and including cycle `until`, per
/// `(row, col, side)` as recorded (both cells of a wall may appear).
pub fn beliefs_at(rec: &Recording, until: u32) -> BTreeMap<(i32, i32, u8), u8> {
    let mut out = BTreeMap::new();
    for e in rec.walls.iter().take_while(|e| e.t <= until) {
        out.insert((e.row, e.col, e.side), e.wall);
    }
    out
}

/// What the agent believes about segment `s` (either of its two cells may carry the belief),
/// compared with the truth.
pub fn judge(scene: &Scene, beliefs: &BTreeMap<(i32, i32, u8), u8>, s: Segment) -> Belief {
    let (dr, dc) = match s.side {
        0 => (1, 0),
        1 => (0, 1),
        2 => (-1, 0),
        _ => (0, -1),
    };
    let here = beliefs.get(&(s.row, s.col, s.side)).copied().unwrap_or(0);
    let there = beliefs
        .get(&(s.row + dr, s.col + dc, (s.side + 2) % 4))
        .copied()
        .unwrap_or(0);
    let believed = if here != 0 { here } else { there };
    let truly_closed = scene.is_closed(s);
    match (believed, truly_closed) {
        (1, false) => Belief::OpenRight,
        (1, true) => Belief::OpenWrong,
        (2, true) => Belief::ClosedRight,
        (2, false) => Belief::ClosedWrong,
        _ => Belief::Unknown,
    }
}

/// The heading error `estimate - truth` wrapped to (-π, π].
pub fn heading_error(estimate: f64, truth: f64) -> f64 {
    ciberpath_agent::estimate::wrap(estimate - truth)
}

/// What the run came to, for the pictures' titles: a challenge run's verdict (`C2 success: map
/// score 3110 of 3110, …`), else the recorded outcome's (`success in 1724 cycles`, `FAILED after
/// 231 cycles: token never found`), or for a recording without one the cycles recorded.
pub fn verdict(rec: &Recording) -> String {
    if let Some(challenge) = &rec.challenge {
        return challenge.verdict.clone();
    }
    match &rec.outcome {
        Some(outcome) => outcome.verdict(),
        None => format!("{} cycles recorded (outcome not recorded)", rec.cycles()),
    }
}

/// The extensions of the still picture.
pub const RENDER_EXTENSIONS: &[&str] = &["svg", "png"];
/// The extensions of the error plot.
pub const PLOT_EXTENSIONS: &[&str] = &["png", "svg"];
/// The extension of the replay page.
pub const REPLAY_EXTENSIONS: &[&str] = &["html"];
/// The extension of the recording.
pub const RECORD_EXTENSIONS: &[&str] = &["json"];

/// The picture files a command line asked for.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// The still picture: `.svg` or `.png`.
    pub render: Option<PathBuf>,
    /// Pose and heading error against the cycle: `.png` or `.svg`.
    pub plot: Option<PathBuf>,
    /// The replay page: `.html`.
    pub replay: Option<PathBuf>,
    /// The recording itself (`.json`), for `ciberpath render` later.
    pub record: Option<PathBuf>,
}

impl Outputs {
    /// Some file was asked for (so the run must be recorded).
    pub fn any(&self) -> bool {
        self.render.is_some()
            || self.plot.is_some()
            || self.replay.is_some()
            || self.record.is_some()
    }

    /// The files asked for, for [`crate::output::check`]; `render_flag` is the flag that named the
    /// still picture (`--render`, or `render`'s `--out`).
    pub fn requested(&self, render_flag: &'static str) -> Vec<crate::output::Requested<'_>> {
        [
            (render_flag, &self.render, RENDER_EXTENSIONS),
            ("--plot", &self.plot, PLOT_EXTENSIONS),
            ("--replay", &self.replay, REPLAY_EXTENSIONS),
            ("--record", &self.record, RECORD_EXTENSIONS),
        ]
        .into_iter()
        .filter_map(|(flag, path, extensions)| {
            path.as_deref().map(|path| crate::output::Requested {
                flag,
                path,
                extensions,
            })
        })
        .collect()
    }

    /// Draws and writes every file asked for, each named on stderr once written. A pose-error
    /// plot of a recording without an estimate (an external agent's) is refused before anything
    /// is written.
    pub fn write(&self, rec: &Recording) -> Result<(), CliError> {
        if self.plot.is_some() && plot::errors(rec).is_empty() {
            return Err(CliError::Usage(
                "--plot: this recording has no pose estimate (an agent recorded from the \
                 simulator's side, e.g. by `serve --record`, keeps only the truth), so there is \
                 no pose error to plot; --render and --replay draw it"
                    .into(),
            ));
        }
        if let Some(path) = &self.render {
            let svg = svg::render(rec)?;
            let bytes = match lower_extension(path).as_deref() {
                Some("png") => plot::rasterize(&svg)?,
                _ => svg.into_bytes(),
            };
            crate::error::write_output(path, &bytes)?;
        }
        if let Some(path) = &self.plot {
            let svg = plot::svg(rec);
            let bytes = match lower_extension(path).as_deref() {
                Some("svg") => svg.into_bytes(),
                _ => plot::rasterize(&svg)?,
            };
            crate::error::write_output(path, &bytes)?;
        }
        if let Some(path) = &self.replay {
            crate::error::write_output(path, replay::render(rec)?.as_bytes())?;
        }
        if let Some(path) = &self.record {
            let json =
                serde_json::to_string(rec).map_err(|e| CliError::encoding("the recording", e))?;
            crate::error::write_output(path, json.as_bytes())?;
        }
        Ok(())
    }
}

/// A file's extension in lower case (the format it is written in; [`crate::output::check`] has made
/// sure it is one the file can have).
fn lower_extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// Runs the mission like [`crate::run::run`], recording every cycle.
pub fn record_run(
    scenario: &Scenario,
    seed: u32,
    position: u32,
) -> Result<(RunReport, Recording), CliError> {
    let config = ciberpath_agent::AgentConfig::from_params(&scenario.params);
    record_run_with(scenario, seed, position, config, LinkFaults::NONE)
}

/// [`record_run`] with the agent's configuration given, over `link`
/// ([`crate::run::run_linked`]).
pub fn record_run_with(
    scenario: &Scenario,
    seed: u32,
    position: u32,
    config: ciberpath_agent::AgentConfig,
    link: LinkFaults,
) -> Result<(RunReport, Recording), CliError> {
    let start = crate::run::start_position(scenario, position)?;
    let start = Lab::cell_of(Point {
        x: start.x,
        y: start.y,
    });
    let token = ciberpath_agent::known_map::token_of(&scenario.lab, start);
    let mut rec = Recording::new(scenario.lab.to_xml(), row_col(start), token.map(row_col));
    let scoring = ciberpath_sim::ScoringMode::Competitive;
    let report = crate::run::run_linked(scenario, seed, position, config, scoring, link, |o| {
        rec.observe(o)
    })?;
    rec.outcome = Some(crate::record::Outcome::of(&report));
    Ok((report, rec))
}

/// Reads a recording written by `run --record`.
pub fn load(path: &Path) -> Result<Recording, CliError> {
    let bytes = crate::error::read_file(path)?;
    serde_json::from_slice(&bytes).map_err(|e| CliError::Input {
        path: path.to_path_buf(),
        line: e.line(),
        message: format!("not a ciberpath recording: {e}"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::WallEvent;
    use ciberpath_maze::Maze;

    fn event(t: u32, row: i32, col: i32, side: u8, wall: u8) -> WallEvent {
        WallEvent {
            t,
            row,
            col,
            side,
            wall,
        }
    }

    #[test]
    fn beliefs_are_judged_against_the_true_maze_from_either_cell() {
        let maze = Maze::generate(5, 0.0);
        let start = maze.start();
        let mut rec = Recording::new(maze.to_lab_xml("t"), [start.row, start.col], None);
        let scene = Scene::new(&rec).expect("scene");
        let origin = Cell::new(0, 0);
        let code = |open: bool| if open { 1 } else { 2 };
        let maze_origin = ciberpath_maze::Cell::new(origin.row, origin.col);
        let east_open = maze.is_open(maze_origin, ciberpath_maze::Dir::East);
        let north_open = maze.is_open(maze_origin, ciberpath_maze::Dir::North);
        // East of (0, 0) believed as it is, from (0, 0); North of (0, 0) believed the other way,
        // from (1, 0)'s South side, at cycle 7; the West border left unknown.
        rec.walls.push(event(3, 0, 0, 1, code(east_open)));
        rec.walls.push(event(7, 1, 0, 2, code(!north_open)));
        let east = Segment {
            row: 0,
            col: 0,
            side: 1,
        };
        let north = Segment {
            row: 0,
            col: 0,
            side: 0,
        };
        let west = Segment {
            row: 0,
            col: 0,
            side: 3,
        };
        assert_eq!(scene.is_closed(east), !east_open);
        assert!(scene.is_closed(west), "the border is a wall");
        let beliefs = beliefs_at(&rec, u32::MAX);
        let right = if east_open {
            Belief::OpenRight
        } else {
            Belief::ClosedRight
        };
        let wrong = if north_open {
            Belief::ClosedWrong
        } else {
            Belief::OpenWrong
        };
        assert_eq!(judge(&scene, &beliefs, east), right);
        assert_eq!(judge(&scene, &beliefs, north), wrong);
        assert_eq!(judge(&scene, &beliefs, west), Belief::Unknown);
        // Before cycle 7 the North side was not known yet.
        let early = beliefs_at(&rec, 6);
        assert_eq!(judge(&scene, &early, north), Belief::Unknown);
        assert_eq!(judge(&scene, &early, east), right);
    }

    #[test]
    fn every_wall_segment_is_listed_once() {
        let maze = Maze::generate(1, 0.0);
        let rec = Recording::new(maze.to_lab_xml("t"), [0, 0], None);
        let scene = Scene::new(&rec).expect("scene");
        let segments = scene.segments();
        assert_eq!(segments.len(), (14 * 7 * 2 + 14 + 7) as usize);
        let mut ends: Vec<String> = segments.iter().map(|s| format!("{:?}", s.ends())).collect();
        ends.sort();
        ends.dedup();
        assert_eq!(ends.len(), segments.len());
    }
}
