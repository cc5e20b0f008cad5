//! A run's recording: the true maze, and per cycle the true pose, the agent's estimate, its IR
//! readings, mission state and LEDs, plus the belief map as it grows (one event per wall that
//! changes, per cell first visited). Pictures and replays are drawn from it; `run --record FILE`
//! keeps it as JSON so `ciberpath render` can draw it again later.
//!
//! The frames are every Measures the agent answered: the first two both at cycle 0 (before and
//! at the Start), then one per cycle up to the run's last. So a run of N cycles has N + 2
//! frames; the pictures say N, the run's count ([`Outcome::cycles`]).
use ciberpath_agent::map::{Cell, Dir, Wall};
use serde::{Deserialize, Serialize};

use crate::run::{Observation, RunReport};

/// One cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Cycle (the Measures' Time).
    pub t: u32,
    /// True pose `[x, y, heading_rad]`, lab coordinates.
    pub truth: [f64; 3],
    /// The agent's estimate in lab coordinates, once it has one.
    pub belief: Option<[f64; 3]>,
    /// IR readings as received (ids 0..3; NaN never appears: missing = null).
    pub ir: [Option<f64>; 4],
    /// Mission state.
    pub state: String,
    /// Visiting, Returning, End LEDs as the agent asked for them.
    pub leds: [bool; 3],
}

/// A wall of the belief map that changed, in absolute lab cells.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct WallEvent {
    /// Cycle.
    pub t: u32,
    /// Cell row (0 at the bottom).
    pub row: i32,
    /// Cell column.
    pub col: i32,
    /// Side: 0 N, 1 E, 2 S, 3 W.
    pub side: u8,
    /// New state: 0 unknown, 1 open, 2 closed.
    pub wall: u8,
}

/// How the run ended, as its report says: what the pictures' titles and event marks show.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Outcome {
    /// The mission succeeded (`RunReport::success`).
    pub success: bool,
    /// The run's cycles: EndLed's, else the last (`RunReport::cycles`).
    pub cycles: u32,
    /// Cycle at which the agent first saw the token.
    pub token_found_cycle: Option<u32>,
    /// Cycle at which the way home was proven shortest, or, the token never found, at which
    /// nothing was left to explore.
    pub proven_cycle: Option<u32>,
    /// Cycle at which ReturningLed was lit at the token: the return starts.
    pub returning_cycle: Option<u32>,
}

impl Outcome {
    /// The outcome of a report.
    pub fn of(report: &RunReport) -> Outcome {
        Outcome {
            success: report.success,
            cycles: report.cycles,
            token_found_cycle: report.token_found_cycle,
            proven_cycle: report.proven_cycle,
            returning_cycle: report.returning_cycle,
        }
    }
}

impl Outcome {
    /// What the run came to, in words: `success in 1724 cycles`, `FAILED after 231 cycles:
    /// token never found`.
    pub fn verdict(&self) -> String {
        if self.success {
            return self.headline();
        }
        let why = if self.token_found_cycle.is_none() {
            "token never found"
        } else if self.proven_cycle.is_none() {
            "token found, the way home never proven"
        } else if self.returning_cycle.is_none() {
            "token found, the return never started"
        } else {
            "not back home with EndLed at the end"
        };
        format!("{}: {why}", self.headline())
    }

    /// The verdict without the reason of a failure: `success in 1724 cycles`, `FAILED after 231
    /// cycles`.
    pub fn headline(&self) -> String {
        if self.success {
            format!("success in {} cycles", self.cycles)
        } else {
            format!("FAILED after {} cycles", self.cycles)
        }
    }
}

/// The whole recording.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Recording {
    /// The true lab, as Lab XML (walls expanded).
    pub lab_xml: String,
    /// The start cell `[row, col]` (the agent's map origin).
    pub start_cell: [i32; 2],
    /// The token cell, if the lab has one apart from the start.
    pub token_cell: Option<[i32; 2]>,
    /// Per cycle.
    pub frames: Vec<Frame>,
    /// Belief map changes, in order.
    pub walls: Vec<WallEvent>,
    /// Cells first visited: `[t, row, col]`.
    pub visits: Vec<[i32; 3]>,
    /// The return path the agent kept (absolute cells, token first). While going home without
    /// the token (it was never found) this is the way home, not a return path: see
    /// [`Recording::returned`].
    pub return_path: Vec<[i32; 2]>,
    /// How the run ended (absent in a recording made before this field existed).
    #[serde(default)]
    pub outcome: Option<Outcome>,
    #[serde(skip)]
    known: Vec<u8>,
    #[serde(skip)]
    visited: Vec<bool>,
}

const SIDES: [Dir; 4] = [Dir::North, Dir::East, Dir::South, Dir::West];
const RADIUS_ROWS: i32 = 6;
const RADIUS_COLS: i32 = 13;

fn wall_code(w: Wall) -> u8 {
    match w {
        Wall::Unknown => 0,
        Wall::Open => 1,
        Wall::Closed => 2,
    }
}

impl Recording {
    /// An empty recording for a lab and a start cell.
    pub fn new(lab_xml: String, start_cell: [i32; 2], token_cell: Option<[i32; 2]>) -> Recording {
        let nodes = ((2 * RADIUS_ROWS + 1) * (2 * RADIUS_COLS + 1)) as usize;
        Recording {
            lab_xml,
            start_cell,
            token_cell,
            known: vec![0; nodes * 4],
            visited: vec![false; nodes],
            ..Recording::default()
        }
    }

    /// The run's cycle count: the outcome's, else the last frame's cycle.
    pub fn cycles(&self) -> u32 {
        self.outcome
            .as_ref()
            .map(|o| o.cycles)
            .or_else(|| self.frames.last().map(|f| f.t))
            .unwrap_or(0)
    }

    /// The robot went home from the token: ReturningLed was lit (so [`Recording::return_path`]
    /// is the token–start path it took).
    pub fn returned(&self) -> bool {
        self.outcome
            .as_ref()
            .is_some_and(|o| o.returning_cycle.is_some())
            || self.frames.iter().any(|f| f.leds[1])
    }

    /// Records one cycle.
    pub fn observe(&mut self, o: &Observation<'_>) {
        let Some(truth) = o.truth else { return };
        let status = o.agent.status();
        let belief = status
            .pose
            .map(|p| [p.x + o.origin.0, p.y + o.origin.1, p.theta]);
        let mut ir = [None; 4];
        for r in &o.measures.ir {
            if let Some(slot) = ir.get_mut(r.id as usize) {
                *slot = Some(r.value);
            }
        }
        let leds = o.agent.mission().leds();
        self.frames.push(Frame {
            t: o.measures.time,
            truth: [truth.0, truth.1, truth.2],
            belief,
            ir,
            state: format!("{:?}", status.progress.state),
            leds: [leds.visiting, leds.returning, leds.end],
        });
        let map = o.agent.map();
        let t = o.measures.time;
        let mut index = 0;
        for row in -RADIUS_ROWS..=RADIUS_ROWS {
            for col in -RADIUS_COLS..=RADIUS_COLS {
                let cell = Cell::new(row, col);
                let abs = (row + self.start_cell[0], col + self.start_cell[1]);
                if map.is_visited(cell) && !self.visited[index] {
                    self.visited[index] = true;
                    self.visits.push([t as i32, abs.0, abs.1]);
                }
                for (side, dir) in SIDES.iter().enumerate() {
                    let code = wall_code(map.wall(cell, *dir));
                    let slot = &mut self.known[index * 4 + side];
                    if *slot != code {
                        *slot = code;
                        self.walls.push(WallEvent {
                            t,
                            row: abs.0,
                            col: abs.1,
                            side: side as u8,
                            wall: code,
                        });
                    }
                }
                index += 1;
            }
        }
        self.return_path = o
            .agent
            .mission()
            .return_path()
            .iter()
            .map(|c| [c.row + self.start_cell[0], c.col + self.start_cell[1]])
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_verdict_says_success_or_the_first_thing_that_never_happened() {
        let mut outcome = Outcome {
            success: true,
            cycles: 1724,
            token_found_cycle: Some(1522),
            proven_cycle: Some(1527),
            returning_cycle: Some(1527),
        };
        assert_eq!(outcome.verdict(), "success in 1724 cycles");
        outcome.success = false;
        assert_eq!(
            outcome.verdict(),
            "FAILED after 1724 cycles: not back home with EndLed at the end"
        );
        outcome.returning_cycle = None;
        assert_eq!(
            outcome.verdict(),
            "FAILED after 1724 cycles: token found, the return never started"
        );
        outcome.proven_cycle = None;
        assert!(outcome.verdict().ends_with("the way home never proven"));
        outcome.token_found_cycle = None;
        outcome.proven_cycle = Some(164);
        assert_eq!(
            outcome.verdict(),
            "FAILED after 1724 cycles: token never found"
        );
        assert_eq!(outcome.headline(), "FAILED after 1724 cycles");
    }

    #[test]
    fn the_cycle_count_is_the_runs_not_the_number_of_frames() {
        let frame = |t| Frame {
            t,
            truth: [1.0, 1.0, 0.0],
            belief: None,
            ir: [None; 4],
            state: "Exploring".into(),
            leds: [false; 3],
        };
        let mut rec = Recording::new(String::new(), [0, 0], None);
        // Two frames at cycle 0 (before and at the Start), then cycles 1..=3.
        rec.frames = [0, 0, 1, 2, 3].into_iter().map(frame).collect();
        assert_eq!(rec.cycles(), 3);
        assert!(!rec.returned());
        rec.outcome = Some(Outcome {
            success: false,
            cycles: 3,
            token_found_cycle: Some(1),
            proven_cycle: Some(2),
            returning_cycle: Some(2),
        });
        assert!(rec.returned());
    }
}
