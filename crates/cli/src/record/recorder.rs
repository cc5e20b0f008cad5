//! Recording any agent from the simulator's side: `serve --record`, and a bench runner's
//! per-run recordings. The result is the same [`Recording`] `run --record` writes, so `ciberpath
//! render` draws it, but with what the simulator knows instead of the agent's insides.
//!
//! # Use
//!
//! ```text
//! let mut recorder = Recorder::new(&sim, robot)?;      // once the robot is registered
//! loop {
//!     sim.begin_step();
//!     // apply the agent's actions, keeping the ones applied: `received`
//!     sim.step();
//!     recorder.observe(&sim, &received);             // after every step
//!     recorder.map_text(sim.time(), &text);          // whenever the agent's map file changed
//! }
//! let recording = recorder.finish();                 // milestones and return path derived
//! ```
//!
//! * [`Recorder::observe`] keeps one [`Frame`] per simulator cycle (the first at cycle 0; the
//!   cycle-0 Measures repeated while waiting for the start are one frame): the true pose, the IR,
//!   ground and collision sensors and the LEDs as the robot's Measures carry them, the robot's
//!   state as the simulator sees it (`Running`, `Returning`, `Finished`, …), the actions applied
//!   in that step ([`Frame::received`], `None` for a missed cycle), and no estimate
//!   ([`Frame::belief`] is `None`). The cells the true pose enters are the visited cells.
//! * [`Recorder::map_text`] reads an agent's map file ([`map_file_walls`]) as the belief map:
//!   each side that changed since the last call is a wall event at cycle `t`.
//! * [`Recorder::finish`] derives the [`Outcome`] from the frames, as the simulator saw them:
//!   `token_found_cycle` the first cycle the true pose was in the token cell, `returning_cycle`
//!   the first with ReturningLed, `cycles` the first with EndLed (else the last), `success` when
//!   all three happened and the robot ended in its start cell; `proven_cycle` is `None` and
//!   [`Outcome::external`] is set. The return path is the true trajectory's cells after
//!   ReturningLed, the token cell first. A runner that judges the run itself may overwrite
//!   [`Recording::outcome`] afterwards.
use ciberpath_agent::known_map::{cell_of, token_of};
use ciberpath_agent::map::Cell;
use ciberpath_proto::Actions;
use ciberpath_sim::Simulator;

use super::{map_file_walls, Frame, Outcome, Received, Recording, SIDES};

/// Records one robot of a [`Simulator`] driven by any agent. See the module documentation.
#[derive(Debug, Clone)]
pub struct Recorder {
    rec: Recording,
    robot: u32,
    start: Cell,
    token: Option<Cell>,
}

impl Recorder {
    /// A recorder for `robot` (its id), which must be registered (its true pose is its start);
    /// `None` when it is not.
    pub fn new(sim: &Simulator, robot: u32) -> Option<Recorder> {
        let (x, y, _) = sim.true_pose(robot)?;
        let start = cell_of(x, y);
        let token = token_of(sim.lab(), start);
        let rec = Recording::new(
            sim.lab().to_xml(),
            [start.row, start.col],
            token.map(|t| [t.row, t.col]),
        );
        Some(Recorder {
            rec,
            robot,
            start,
            token,
        })
    }

    /// The robot recorded.
    pub fn robot(&self) -> u32 {
        self.robot
    }

    /// Records the cycle the simulator has just stepped; `received` are the robot's actions
    /// applied in that step, in order.
    pub fn observe(&mut self, sim: &Simulator, received: &[Actions]) {
        let (Some(measures), Some(truth)) = (sim.measures(self.robot), sim.true_pose(self.robot))
        else {
            return;
        };
        let received = Received::of(received);
        if let Some(last) = self.rec.frames.last_mut() {
            if last.t == measures.time {
                // Waiting for the start: one frame, the latest actions.
                last.received = received.or(last.received.take());
                return;
            }
        }
        let mut ir = [None; 4];
        for r in &measures.ir {
            if let Some(slot) = ir.get_mut(r.id as usize) {
                *slot = Some(r.value);
            }
        }
        let state = sim
            .robot_views()
            .into_iter()
            .find(|v| v.id == self.robot)
            .map(|v| format!("{:?}", v.state))
            .unwrap_or_default();
        let leds = measures.leds;
        self.rec.frames.push(Frame {
            t: measures.time,
            truth: [truth.0, truth.1, truth.2],
            belief: None,
            ir,
            state,
            leds: [leds.visiting, leds.returning, leds.end],
            ground: measures.ground,
            collision: measures.collision,
            received,
        });
        let cell = cell_of(truth.0, truth.1);
        if let Some(index) =
            Recording::window_index(cell.row - self.start.row, cell.col - self.start.col)
        {
            if !self.rec.visited[index] {
                self.rec.visited[index] = true;
                self.rec
                    .visits
                    .push([measures.time as i32, cell.row, cell.col]);
            }
        }
    }

    /// The agent's map file as it is at cycle `t`: its walls become the belief map (a wall event
    /// per side that changed since the last map).
    pub fn map_text(&mut self, t: u32, text: &str) {
        let window = self.rec.known.len() / SIDES.len();
        let mut codes = vec![0u8; self.rec.known.len()];
        for wall in map_file_walls(text) {
            if let Some(index) = Recording::window_index(wall.row, wall.col) {
                codes[index * SIDES.len() + usize::from(wall.side)] = wall.wall;
            }
        }
        for index in 0..window {
            let (row, col) = Recording::window_cell(index);
            let abs = (row + self.start.row, col + self.start.col);
            for side in 0..SIDES.len() {
                self.rec
                    .believe(t, index, abs, side, codes[index * SIDES.len() + side]);
            }
        }
    }

    /// The recording, with its outcome and return path derived from the frames.
    pub fn finish(mut self) -> Recording {
        let frames = &self.rec.frames;
        let cell = |f: &Frame| cell_of(f.truth[0], f.truth[1]);
        let token_found_cycle = self
            .token
            .and_then(|token| frames.iter().find(|f| cell(f) == token).map(|f| f.t));
        let returning_cycle = frames.iter().find(|f| f.leds[1]).map(|f| f.t);
        let end_cycle = frames.iter().find(|f| f.leds[2]).map(|f| f.t);
        let last = frames.last();
        let success = end_cycle.is_some()
            && token_found_cycle.is_some()
            && returning_cycle.is_some()
            && last.is_some_and(|f| cell(f) == self.start);
        let mut return_path: Vec<[i32; 2]> = Vec::new();
        if let (Some(t0), Some(token)) = (returning_cycle, self.token) {
            return_path.push([token.row, token.col]);
            for f in frames
                .iter()
                .filter(|f| f.t > t0 && end_cycle.is_none_or(|e| f.t <= e))
            {
                let c = cell(f);
                if return_path.last() != Some(&[c.row, c.col]) {
                    return_path.push([c.row, c.col]);
                }
            }
        }
        self.rec.outcome = Some(Outcome {
            success,
            cycles: end_cycle.or(last.map(|f| f.t)).unwrap_or(0),
            token_found_cycle,
            proven_cycle: None,
            returning_cycle,
            external: true,
        });
        self.rec.return_path = return_path;
        self.rec
    }
}
