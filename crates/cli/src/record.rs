//! A run's recording: the true maze, and per cycle the true pose, the agent's estimate, its IR
//! readings, mission state and LEDs, plus the belief map as it grows (one event per wall that
//! changes, per cell first visited). Pictures and replays are drawn from it; `run --record FILE`
//! keeps it as JSON so `ciberpath render` can draw it again later.
use ciberpath_agent::map::{Cell, Dir, Wall};
use serde::{Deserialize, Serialize};

use crate::run::Observation;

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
    /// The return path the agent kept (absolute cells, token first).
    pub return_path: Vec<[i32; 2]>,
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
            state: format!("{:?}", status.state),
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
