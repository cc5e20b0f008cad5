//! The judge: a run's figures computed from the simulator's truth alone (the true pose cycle by
//! cycle and the simulator's robot outcome), never from the agent, so that any agent — ours in
//! process, ours or anyone's over UDP — is measured the same way.
//!
//! Definitions (cells are `[row, col]`, row 0 at the bottom, a cell is 2 × 2 units,
//! `physics.md` §1.6):
//!
//! * The **token** is the first target of the lab whose cell is not the start cell (as `run`).
//!   The robot is **in the target** when its centre is within `Radius − 0.5` of the target's
//!   centre, the ground sensor's rule (`physics.md` §7); `token_found_cycle` is the first
//!   observed cycle in it.
//! * The **trajectory** is the true cell at every observed cycle while the simulator is
//!   RUNNING. `cells_moved` counts its cell-to-cell transitions; `cells_to_token` those up to
//!   `token_found_cycle`; `distinct_cells_to_token` the distinct cells occupied up to then, the
//!   start and the token cell included; `cycles_per_cell` is `cycles / cells_moved`. Without a
//!   token found the two `_to_token` figures are absent.
//! * **The wheel limit** of the trajectory: `quarter_turns` is the true heading's total turning
//!   (the sum of |Δθ| from cycle to cycle) in quarter turns, `limit_cycles` the fewest cycles in
//!   which the same trajectory can be driven. A cycle moves the robot by lin = (o_r + o_l)/2 and
//!   turns it by rot = o_r − o_l (`physics.md` §3.3, the wheels 1 apart), and both outputs stay
//!   within ±[`MAX_POWER`], so |lin| + |rot|/2 ≤ MAX_POWER and a trajectory of length L with a
//!   total turning Θ takes at least (L + Θ/2) / MAX_POWER cycles, however it is driven. The
//!   cycles beyond that went into driving below the limit (accelerating, braking, waiting);
//!   the rest is the trajectory itself: its length and its turns, which the route and the
//!   corners' radii decide.
//! * **The route on arcs**: `arc_cycles` is what the run's cell route (the trajectory's cells,
//!   in order) would take driven on the cells' centre line at the wheel limit without a stop:
//!   2 units a cell move, every 90° change of direction a quarter arc of radius 1 (a cell move's
//!   half on each side of the corner: π/2 of path and π/2 of turning instead of 2 of path), a
//!   reversal (backing out) with no turning: (2·moves + (3π/4 − 2)·turns) / [`MAX_POWER`], a
//!   straight cell 13.3 cycles and a corner 2.37 more. It is the part of the cycles the route
//!   alone decides, so `cycles − arc_cycles` is what the driving cost beyond it (stops, turns
//!   in place, tighter corners, braking). A reference, not a bound: a line wider than the
//!   centre line's arcs (the racing line's, `ciberpath-agent`'s `racing_line`) can be faster,
//!   and a jump to a diagonal neighbour (a corner cut through a wall's post-free corner) counts
//!   as two moves and a turn.
//! * **Stops** and **turning in place**: a cycle is *still* when the true centre moves less
//!   than [`STILL_STEP`] (a cycle at top speed moves 0.15). `stops` counts how many times the
//!   robot became still after it had moved (a stop to decide, to turn in place, to reverse,
//!   to wait on the token); `spin_cycles` the still cycles in which the heading turned by more
//!   than [`SPIN_TURN`] (the cycles spent turning in place, the start's included).
//! * The **return path** is the token cell followed by the cells entered after the cycle at
//!   which ReturningLed was lit (consecutive repeats removed); it is **optimal** when the run
//!   succeeded, it ends in the start cell and it has `shortest_cells + 1` cells.
//! * **Success**: EndLed lit, the robot in its start cell at the end, the token found and
//!   ReturningLed lit.
//! * **The agent's files** ([`file_scores`]): `map_score` is the official `mapping_score.awk`
//!   score of its map file against the lab's `mapping.out`, `path_score` the official
//!   `planning_score.awk` score of its path file (start → token → start) against the Pathfinder
//!   planning reference ([`challenge_outputs::pathfinder_planning_out`]: the start and the token
//!   as targets 0 and 1), both computed by [`ciberpath_sim::grading`] at the run's compatibility
//!   level for the robot's start; absent without the file (or an empty one). `wrong_walls`
//!   ([`wrong_walls`]) counts the walls the map file states (`X` open, `|` or `-` closed) that
//!   `mapping.out` does not have there, compared in the same frame (no offset): a passage
//!   believed where the truth has a wall, a wall where it has a passage, or either where no
//!   reachable cell is.
//! * **Every target** ([`Verdict::targets_visited`], [`Verdict::all_targets_cycle`]): the lab's
//!   targets the true pose entered (the same margin as the token's; the start's target counts
//!   at the first observed cycle), for the challenges ([`challenge`]: their scores and success).
pub mod challenge;

use std::collections::BTreeSet;
use std::f64::consts::{FRAC_PI_2, TAU};

use ciberpath_proto::{Compat, Lab, LabCell, Point};
use ciberpath_sim::challenge_outputs::{self, shortest_cell_path};
use ciberpath_sim::grading;
use ciberpath_sim::MAX_POWER;
use serde::{Deserialize, Serialize};

use crate::outcome::RobotResult;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The robot lit EndLed (the simulator's robot is FINISHED).
    Finished,
    /// SimTime was reached.
    SimTime,
    /// The agent's process exited before either.
    AgentExited,
    /// `--timeout` wall seconds passed first.
    TimedOut,
    /// The run ended (by the agent's exit or the timeout) with no robot registered.
    NeverRegistered,
}

impl EndReason {
    /// The name written in the reports.
    pub fn as_str(self) -> &'static str {
        match self {
            EndReason::Finished => "finished",
            EndReason::SimTime => "sim_time",
            EndReason::AgentExited => "agent_exited",
            EndReason::TimedOut => "timed_out",
            EndReason::NeverRegistered => "never_registered",
        }
    }
}

/// The true cell of a lab point `(x, y)`.
pub fn cell_of(x: f64, y: f64) -> LabCell {
    Lab::cell_of(Point { x, y })
}

/// A cell as the reports write it, `[row, col]`.
pub fn row_col(cell: LabCell) -> [i32; 2] {
    [cell.row(), cell.col()]
}

/// A file's text when it holds something (an empty file is as no file).
pub(crate) fn written(text: Option<&str>) -> Option<&str> {
    text.filter(|t| !t.trim().is_empty())
}

/// The official scores of an agent's map and path texts for a robot starting at `start`
/// (module documentation): `(map_score, path_score)`.
pub fn file_scores(
    lab: &Lab,
    start: (f64, f64),
    compat: Compat,
    map: Option<&str>,
    path: Option<&str>,
) -> (Option<f64>, Option<f64>) {
    let start = Point {
        x: start.0,
        y: start.1,
    };
    let map_score = written(map).and_then(|map| {
        let reference = challenge_outputs::mapping_out(lab, start);
        (!reference.is_empty()).then(|| grading::mapping_score_at(compat, &reference, map).score)
    });
    let path_score = written(path).and_then(|path| {
        let reference = challenge_outputs::pathfinder_planning_out(lab, start).ok()??;
        (!reference.is_empty()).then(|| grading::planning_score_at(compat, &reference, path).score)
    });
    (map_score, path_score)
}

/// How many walls the agent's map text gets wrong (module documentation): `None` without a map
/// (or an empty one) or without a reference.
pub fn wrong_walls(lab: &Lab, start: (f64, f64), map: Option<&str>) -> Option<u32> {
    let map = map.filter(|t| !t.trim().is_empty())?;
    let reference = challenge_outputs::mapping_out(
        lab,
        Point {
            x: start.0,
            y: start.1,
        },
    );
    (!reference.is_empty()).then(|| count_wrong_walls(&reference, map))
}

/// [`wrong_walls`] against a `mapping.out` text already made.
pub fn count_wrong_walls(reference: &str, map: &str) -> u32 {
    let mut wrong = 0;
    for (line, (theirs, truth)) in map.lines().zip(reference.lines()).enumerate() {
        let truth: Vec<char> = truth.chars().collect();
        for (column, said) in theirs.chars().enumerate() {
            // Cells and corners have both indices of one parity; walls have one of each.
            if said == ' ' || line % 2 == column % 2 {
                continue;
            }
            if truth.get(column) != Some(&said) {
                wrong += 1;
            }
        }
    }
    wrong
}

/// The official scores of an agent's map and path texts, `(map_score, path_score)`: at a
/// challenge by its rules ([`challenge::challenge_scores`]), else the Pathfinder's
/// ([`file_scores`]).
pub fn agent_file_scores(
    at: Option<crate::challenge::Challenge>,
    lab: &Lab,
    start: (f64, f64),
    compat: Compat,
    map: Option<&str>,
    path: Option<&str>,
) -> (Option<f64>, Option<f64>) {
    match at {
        None => file_scores(lab, start, compat, map, path),
        Some(c) => {
            let scores = challenge::challenge_scores(c, lab, start, compat, map, path);
            (scores.map_score, scores.path_score)
        }
    }
}

/// A corner's cost on the route on arcs beyond the 2 units of straight it replaces, in lab units
/// of path at the wheel limit: a quarter arc of radius 1 (π/2) and its turning (π/2, of which
/// half counts, module documentation) instead of 1 unit on each side of the corner.
const ARC_CORNER: f64 = 3.0 * std::f64::consts::FRAC_PI_4 - 2.0;

/// [`Efficiency::arc_cycles`] of the cell route `cells` (consecutive cells distinct).
pub fn arc_cycles(cells: impl IntoIterator<Item = LabCell>) -> f64 {
    let (mut moves, mut corners) = (0u32, 0u32);
    let mut previous: Option<LabCell> = None;
    let mut heading: Option<(i32, i32)> = None;
    for cell in cells {
        if let Some(from) = previous {
            let step = (cell.row() - from.row(), cell.col() - from.col());
            let length = step.0.unsigned_abs() + step.1.unsigned_abs();
            moves += length;
            if length == 1 {
                // A change of axis is a corner; the same axis (on or back) is none.
                if heading.is_some_and(|h| (h.0 == 0) != (step.0 == 0)) {
                    corners += 1;
                }
                heading = Some(step);
            } else {
                // Not a neighbour (a corner cut diagonally): its moves, one corner between
                // them, and no heading to compare the next move with.
                corners += length.saturating_sub(1);
                heading = None;
            }
        }
        previous = Some(cell);
    }
    (2.0 * f64::from(moves) + ARC_CORNER * f64::from(corners)) / MAX_POWER
}

/// A cycle in which the true centre moves less than this is still (module documentation).
pub const STILL_STEP: f64 = 0.02;
/// A still cycle in which the true heading turns by more than this (radians) turns in place.
pub const SPIN_TURN: f64 = 0.02;

/// The efficiency figures of a run (issue 11), the same for every agent.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Efficiency {
    /// Cell-to-cell transitions of the true pose over the run.
    pub cells_moved: u32,
    /// Transitions up to the first cycle in the target.
    pub cells_to_token: Option<u32>,
    /// Distinct cells occupied up to the first cycle in the target (start and token included).
    pub distinct_cells_to_token: Option<u32>,
    /// `cycles / cells_moved`.
    pub cycles_per_cell: Option<f64>,
    /// The true heading's total turning, in quarter turns (module documentation).
    #[serde(default)]
    pub quarter_turns: f64,
    /// The fewest cycles in which the true trajectory can be driven with the wheels within
    /// ±MAX_POWER: (length + turning / 2) / MAX_POWER (module documentation).
    #[serde(default)]
    pub limit_cycles: f64,
    /// The cell route driven on its cells' centre line at the wheel limit, every corner a
    /// quarter arc of radius 1, with no stop (module documentation).
    #[serde(default)]
    pub arc_cycles: f64,
    /// How many times the robot became still after it had moved (module documentation).
    #[serde(default)]
    pub stops: u32,
    /// Still cycles in which the heading turned: the cycles spent turning in place.
    #[serde(default)]
    pub spin_cycles: u32,
}

/// Everything the judge says about a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// EndLed lit in the start cell after the token was found and ReturningLed lit.
    pub success: bool,
    /// Cycle of EndLed, else the last cycle.
    pub cycles: u32,
    /// First cycle in the target.
    pub token_found_cycle: Option<u32>,
    /// First cycle with ReturningLed on.
    pub returning_cycle: Option<u32>,
    /// First cycle with VisitingLed on.
    pub visiting_led_cycle: Option<u32>,
    /// First cycle with EndLed on.
    pub end_led_cycle: Option<u32>,
    /// Collision edges counted by the simulator.
    pub collisions: i64,
    /// True start cell.
    pub start_cell: [i32; 2],
    /// True token cell.
    pub token_cell: Option<[i32; 2]>,
    /// The return path, token first.
    pub return_path_cells: Vec<[i32; 2]>,
    /// True shortest token–start path length, in cell moves.
    pub shortest_cells: Option<usize>,
    /// The way home was a shortest path.
    pub return_optimal: bool,
    /// The simulator's competitive score.
    pub score: i64,
    /// Distance travelled (sum of the committed displacements).
    pub distance: f64,
    /// `[x, y, heading_deg]` at the end.
    pub final_pose: [f64; 3],
    /// The efficiency figures.
    #[serde(flatten)]
    pub efficiency: Efficiency,
    /// How many of the lab's targets the robot entered (written only for challenges).
    #[serde(skip)]
    pub targets_visited: usize,
    /// The first cycle at which every target had been entered (written only for challenges).
    #[serde(skip)]
    pub all_targets_cycle: Option<u32>,
    /// Whether the robot ended in its start cell (written only for challenges).
    #[serde(skip)]
    pub back_at_start: bool,
}

/// Watches one robot's true pose, cycle by cycle.
#[derive(Debug, Clone)]
pub struct Judge {
    start_cell: LabCell,
    token_cell: Option<LabCell>,
    shortest_cells: Option<usize>,
    /// Centre and `Radius − 0.5` of the token target.
    token_circle: Option<(f64, f64, f64)>,
    /// `(cycle, cell)` at every change of cell, the first observed cell included.
    trajectory: Vec<(u32, LabCell)>,
    token_found_cycle: Option<u32>,
    cells_to_token: Option<u32>,
    distinct_cells_to_token: Option<u32>,
    visited: BTreeSet<LabCell>,
    /// Centre and `Radius − 0.5` of every target, in lab order.
    target_circles: Vec<(f64, f64, f64)>,
    /// The first cycle in each target.
    target_cycles: Vec<Option<u32>>,
    /// The last true pose observed.
    last_pose: Option<(f64, f64, f64)>,
    /// The true trajectory's length so far.
    travel: f64,
    /// The true heading's total turning so far, in radians.
    turning: f64,
    /// Whether the robot has moved (a cycle not still) and whether the last cycle was still.
    moved: bool,
    still: bool,
    stops: u32,
    spin_cycles: u32,
}

impl Judge {
    /// A judge for a robot starting at lab point `start` of `lab`.
    pub fn new(lab: &Lab, start: (f64, f64)) -> Judge {
        let start_cell = cell_of(start.0, start.1);
        let token = lab
            .targets
            .iter()
            .find(|t| cell_of(t.position.x, t.position.y) != start_cell);
        let token_cell = token.map(|t| cell_of(t.position.x, t.position.y));
        let shortest_cells = token_cell.and_then(|t| shortest_cell_path(lab, t, start_cell));
        Judge {
            start_cell,
            token_cell,
            shortest_cells,
            token_circle: token.map(|t| (t.position.x, t.position.y, t.radius - 0.5)),
            trajectory: Vec::new(),
            token_found_cycle: None,
            cells_to_token: None,
            distinct_cells_to_token: None,
            visited: BTreeSet::new(),
            target_circles: lab
                .targets
                .iter()
                .map(|t| (t.position.x, t.position.y, t.radius - 0.5))
                .collect(),
            target_cycles: vec![None; lab.targets.len()],
            last_pose: None,
            travel: 0.0,
            turning: 0.0,
            moved: false,
            still: false,
            stops: 0,
            spin_cycles: 0,
        }
    }

    /// The true pose `(x, y, heading_rad)` at cycle `time` of a RUNNING simulator.
    pub fn observe(&mut self, time: u32, (x, y, heading): (f64, f64, f64)) {
        if let Some((x0, y0, heading0)) = self.last_pose.replace((x, y, heading)) {
            let step = (x - x0).hypot(y - y0);
            let turn = (heading - heading0).rem_euclid(TAU);
            let turn = turn.min(TAU - turn);
            self.travel += step;
            self.turning += turn;
            let still = step < STILL_STEP;
            if still && self.moved && !self.still {
                self.stops += 1;
            }
            if still && turn > SPIN_TURN {
                self.spin_cycles += 1;
            }
            self.moved |= !still;
            self.still = still;
        }
        let cell = cell_of(x, y);
        if self.trajectory.last().map(|(_, c)| *c) != Some(cell) {
            self.trajectory.push((time, cell));
        }
        for (&(tx, ty, reach), first) in self.target_circles.iter().zip(&mut self.target_cycles) {
            if first.is_none() && (x - tx).hypot(y - ty) <= reach {
                *first = Some(time);
            }
        }
        if self.token_found_cycle.is_some() {
            return;
        }
        self.visited.insert(cell);
        if let Some((tx, ty, reach)) = self.token_circle {
            if (x - tx).hypot(y - ty) <= reach {
                self.token_found_cycle = Some(time);
                self.cells_to_token = Some(self.cells_moved());
                self.distinct_cells_to_token = Some(self.visited.len() as u32);
            }
        }
    }

    /// How many of the lab's targets the robot has entered, and the first cycle at which it had
    /// entered them all ([`Verdict::targets_visited`], [`Verdict::all_targets_cycle`]).
    pub fn targets_entered(&self) -> (usize, Option<u32>) {
        (
            self.target_cycles.iter().flatten().count(),
            self.target_cycles
                .iter()
                .try_fold(0, |last, first| first.map(|c| c.max(last))),
        )
    }

    /// Cell-to-cell transitions so far.
    pub fn cells_moved(&self) -> u32 {
        self.trajectory.len().saturating_sub(1) as u32
    }

    /// The true start cell.
    pub fn start_cell(&self) -> LabCell {
        self.start_cell
    }

    /// The first cycle the robot was in the token's target (the ground sensor's rule).
    pub fn token_found_cycle(&self) -> Option<u32> {
        self.token_found_cycle
    }

    /// The token cell (`None` when every target is at the start).
    pub fn token_cell(&self) -> Option<LabCell> {
        self.token_cell
    }

    /// The true shortest token–start path length, in cell moves.
    pub fn shortest_cells(&self) -> Option<usize> {
        self.shortest_cells
    }

    /// The token cell, then the cells entered after cycle `returning` (none without it).
    pub fn return_path(&self, returning: Option<u32>) -> Vec<LabCell> {
        let Some(t0) = returning else {
            return Vec::new();
        };
        let mut cells: Vec<LabCell> = self.token_cell.into_iter().collect();
        for (t, c) in &self.trajectory {
            if *t > t0 && cells.last() != Some(c) {
                cells.push(*c);
            }
        }
        cells
    }

    /// Whether `path` is a shortest way home of a successful run.
    pub fn is_optimal(&self, success: bool, path: &[LabCell]) -> bool {
        success
            && self.shortest_cells.is_some_and(|n| path.len() == n + 1)
            && path.last() == Some(&self.start_cell)
    }

    /// The efficiency figures of a run of `cycles` cycles.
    pub fn efficiency(&self, cycles: u32) -> Efficiency {
        let cells_moved = self.cells_moved();
        Efficiency {
            cells_moved,
            cells_to_token: self.cells_to_token,
            distinct_cells_to_token: self.distinct_cells_to_token,
            cycles_per_cell: (cells_moved > 0).then(|| f64::from(cycles) / f64::from(cells_moved)),
            quarter_turns: self.turning / FRAC_PI_2,
            limit_cycles: (self.travel + self.turning / 2.0) / MAX_POWER,
            arc_cycles: arc_cycles(self.trajectory.iter().map(|(_, c)| *c)),
            stops: self.stops,
            spin_cycles: self.spin_cycles,
        }
    }

    /// The verdict, from the robot's outcome at the end (`None`: it never registered) and the
    /// last cycle simulated.
    pub fn verdict(&self, outcome: Option<&RobotResult>, last_cycle: u32) -> Verdict {
        let end_led_cycle = outcome.and_then(|o| o.end_led_cycle);
        let returning_cycle = outcome.and_then(|o| o.returning_led_cycle);
        let final_pose = outcome.map_or([0.0; 3], |o| o.final_pose);
        let final_cell = match outcome {
            Some(_) => cell_of(final_pose[0], final_pose[1]),
            None => self.start_cell,
        };
        let success = end_led_cycle.is_some()
            && final_cell == self.start_cell
            && self.token_found_cycle.is_some()
            && returning_cycle.is_some();
        let return_path_cells = self.return_path(returning_cycle);
        let cycles = end_led_cycle.unwrap_or(last_cycle);
        let (targets_visited, all_targets_cycle) = self.targets_entered();
        Verdict {
            success,
            cycles,
            token_found_cycle: self.token_found_cycle,
            returning_cycle,
            visiting_led_cycle: outcome.and_then(|o| o.visiting_led_cycle),
            end_led_cycle,
            collisions: outcome.map_or(0, |o| o.collisions),
            start_cell: row_col(self.start_cell),
            token_cell: self.token_cell.map(row_col),
            return_optimal: self.is_optimal(success, &return_path_cells),
            return_path_cells: return_path_cells.into_iter().map(row_col).collect(),
            shortest_cells: self.shortest_cells,
            score: outcome.map_or(0, |o| o.score),
            distance: outcome.map_or(0.0, |o| o.distance),
            final_pose,
            efficiency: self.efficiency(cycles),
            targets_visited,
            all_targets_cycle,
            back_at_start: final_cell == self.start_cell,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lab() -> Lab {
        crate::scenario::ScenarioFiles::default()
            .load()
            .expect("the built-in maze")
            .lab
    }

    /// The centre of cell `[row, col]`.
    fn centre([row, col]: [i32; 2]) -> (f64, f64, f64) {
        (f64::from(col) * 2.0 + 1.0, f64::from(row) * 2.0 + 1.0, 0.0)
    }

    #[test]
    fn cells_are_counted_at_every_change_and_up_to_the_token() {
        let lab = lab();
        let token = lab.targets[0].position;
        let start = centre([3, 10]);
        let mut judge = Judge::new(&lab, (start.0, start.1));
        let token_cell = judge.token_cell().expect("a token");
        assert_eq!(token_cell, cell_of(token.x, token.y));
        // Three cycles in the start cell, then a walk [3,10] → [3,9] → [3,10] → [2,10], each
        // cell held two cycles: 3 transitions, 3 distinct cells, then the token's centre.
        let walk = [
            [3, 10],
            [3, 10],
            [3, 10],
            [3, 9],
            [3, 9],
            [3, 10],
            [2, 10],
            [2, 10],
        ];
        for (t, cell) in walk.iter().enumerate() {
            judge.observe(t as u32, centre(*cell));
        }
        assert_eq!(judge.cells_moved(), 3);
        judge.observe(8, (token.x, token.y, 0.0));
        // Back out of the token and home: counted in cells_moved, not before the token.
        judge.observe(9, centre([2, 10]));
        judge.observe(10, centre([2, 10]));
        let e = judge.efficiency(44);
        assert_eq!(e.cells_to_token, Some(4));
        assert_eq!(e.distinct_cells_to_token, Some(4));
        assert_eq!(e.cells_moved, 5);
        assert_eq!(e.cycles_per_cell, Some(44.0 / 5.0));
        assert_eq!(
            judge.return_path(Some(8)),
            vec![token_cell, LabCell::new(2, 10)]
        );
        assert_eq!(judge.return_path(None), Vec::<LabCell>::new());
    }

    /// A judge of `lab()` from (21, 7) that has observed `poses`, one a cycle from cycle 0.
    fn judged(poses: &[(f64, f64, f64)]) -> Judge {
        let mut judge = Judge::new(&lab(), (21.0, 7.0));
        for (t, &pose) in poses.iter().enumerate() {
            judge.observe(t as u32, pose);
        }
        judge
    }

    #[test]
    fn the_route_on_arcs_counts_two_units_a_cell_and_a_quarter_arc_a_corner() {
        fn cells(route: &[[i32; 2]]) -> Vec<LabCell> {
            route.iter().map(|&[r, c]| LabCell::new(r, c)).collect()
        }
        let cycles = |moves: f64, corners: f64| {
            (2.0 * moves + (3.0 * FRAC_PI_2 / 2.0 - 2.0) * corners) / 0.15
        };
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
        // A straight cell at top speed: 2 / 0.15.
        assert!(close(arc_cycles(cells(&[[0, 0], [0, 1]])), 40.0 / 3.0));
        // East, north (a corner), east (a corner), back west (backing out: none).
        let route = [[0, 0], [0, 1], [1, 1], [1, 2], [1, 1]];
        assert!(close(arc_cycles(cells(&route)), cycles(4.0, 2.0)));
        // A corner costs 2.37 cycles more than the straight it replaces.
        let corner = cycles(2.0, 1.0) - cycles(2.0, 0.0);
        assert!((corner - 2.3746).abs() < 1e-4, "{corner}");
        // A diagonal jump is two moves with a corner between, and leaves no heading.
        let cut = [[0, 0], [0, 1], [1, 2], [1, 3]];
        assert!(close(arc_cycles(cells(&cut)), cycles(4.0, 1.0)));
        // Nothing moved, nothing to drive.
        assert!(close(arc_cycles(cells(&[[2, 3]])), 0.0));
        // The judge takes it from the true cells it observed.
        let start = centre([3, 10]);
        let mut judge = Judge::new(&lab(), (start.0, start.1));
        for (t, cell) in [[3, 10], [3, 10], [3, 9], [2, 9], [2, 9]]
            .iter()
            .enumerate()
        {
            judge.observe(t as u32, centre(*cell));
        }
        assert!(close(judge.efficiency(5).arc_cycles, cycles(2.0, 1.0)));
    }

    #[test]
    fn the_wheel_limit_counts_the_length_and_half_the_turning() {
        let lab = lab();
        // 0.45 straight at full power (3 cycles), a quarter turn in place (π/2 at 0.3 a cycle:
        // 5.2 cycles), then across the ±π seam, from 3.0 to −3.0: a turn of 2π − 6, not 6.
        let poses = [
            (21.0, 7.0, 0.0),
            (21.15, 7.0, 0.0),
            (21.3, 7.0, 0.0),
            (21.45, 7.0, 0.0),
            (21.45, 7.0, FRAC_PI_2),
            (21.45, 7.0, 3.0),
            (21.45, 7.0, -3.0),
        ];
        let e = judged(&poses).efficiency(20);
        let turning = 3.0 + (TAU - 6.0);
        assert!(
            (e.quarter_turns - turning / FRAC_PI_2).abs() < 1e-9,
            "{e:?}"
        );
        let limit = (0.45 + turning / 2.0) / 0.15;
        assert!((e.limit_cycles - limit).abs() < 1e-9, "{e:?}");
        // Not one cycle can be saved on a straight driven at full power.
        let mut straight = Judge::new(&lab, (21.0, 7.0));
        for t in 0..=10 {
            straight.observe(t, (21.0 + 0.15 * f64::from(t), 7.0, 0.0));
        }
        assert!((straight.efficiency(10).limit_cycles - 10.0).abs() < 1e-9);
        assert_eq!(
            (
                straight.efficiency(10).stops,
                straight.efficiency(10).spin_cycles
            ),
            (0, 0)
        );
    }

    #[test]
    fn a_stop_is_counted_once_when_the_robot_becomes_still_after_moving() {
        // Still at the start while turning in place (2 spin cycles, no stop: it has not moved),
        // a straight, braking to a standstill (one stop), a quarter turn in place over 3 still
        // cycles with a wobble of 0.01 rad (not a spin), then on and a second stop with no turn.
        let poses = [
            (21.0, 7.0, 0.0),
            (21.0, 7.0, 0.1),
            (21.0, 7.0, 0.2),
            (21.15, 7.0, 0.2),
            (21.3, 7.0, 0.2),
            (21.31, 7.0, 0.2),
            (21.31, 7.0, 0.9),
            (21.31, 7.0, 1.6),
            (21.31, 7.0, 1.61),
            (21.31, 7.15, 1.61),
            (21.31, 7.3, 1.61),
            (21.31, 7.31, 1.61),
            (21.31, 7.31, 1.61),
        ];
        let e = judged(&poses).efficiency(12);
        assert_eq!(e.stops, 2, "{e:?}");
        assert_eq!(e.spin_cycles, 4, "{e:?}");
    }

    #[test]
    fn the_reference_files_score_full_marks_and_nothing_scores_nothing() {
        let lab = lab();
        let start = (21.0, 7.0);
        let point = Point { x: 21.0, y: 7.0 };
        let reference = challenge_outputs::mapping_out(&lab, point);
        let marks = 10.0 * reference.chars().filter(|c| !c.is_whitespace()).count() as f64;
        let (map_score, path_score) =
            file_scores(&lab, start, Compat::V2022, Some(&reference), None);
        assert_eq!(map_score, Some(marks));
        assert_eq!(path_score, None);
        // A path that does not start at 0 0 breaks the scorer's rules: 0.
        let (_, path_score) =
            file_scores(&lab, start, Compat::V2022, Some(" \n"), Some("2 0\n0 0\n"));
        assert_eq!(path_score, Some(0.0));
        assert_eq!(
            file_scores(&lab, start, Compat::V2022, Some(""), None),
            (None, None)
        );
    }

    #[test]
    fn wrong_walls_count_every_stated_wall_the_truth_lacks() {
        let lab = lab();
        let start = (21.0, 7.0);
        let reference = challenge_outputs::mapping_out(&lab, Point { x: 21.0, y: 7.0 });
        assert_eq!(wrong_walls(&lab, start, Some(&reference)), Some(0));
        // Saying nothing of a wall is never wrong: the start alone.
        let start_only: String = reference
            .lines()
            .map(|l| {
                l.chars()
                    .map(|c| if c == 'I' { c } else { ' ' })
                    .collect::<String>()
                    + "\n"
            })
            .collect();
        assert_eq!(wrong_walls(&lab, start, Some(&start_only)), Some(0));
        // The start cell's walls: one opened, one closed, one stated beside no cell.
        let mut lines: Vec<Vec<char>> = reference.lines().map(|l| l.chars().collect()).collect();
        let (ly, lx) = (13, 27);
        assert_eq!(lines[ly][lx], 'I');
        let mut flips = 0;
        for (dy, dx) in [(0i32, 1i32), (0, -1), (1, 0), (-1, 0)] {
            let (y, x) = ((ly as i32 + dy) as usize, (lx as i32 + dx) as usize);
            lines[y][x] = match lines[y][x] {
                'X' => '|',
                _ => 'X',
            };
            flips += 1;
        }
        // A corner and a cell position are not walls: changing them counts nothing.
        lines[12][26] = '-';
        lines[13][29] = '|';
        let edited: String = lines
            .iter()
            .map(|l| l.iter().collect::<String>() + "\n")
            .collect();
        assert_eq!(wrong_walls(&lab, start, Some(&edited)), Some(flips));
        assert_eq!(wrong_walls(&lab, start, Some(" \n")), None);
        assert_eq!(wrong_walls(&lab, start, None), None);
    }

    #[test]
    fn the_target_is_entered_at_the_ground_sensors_margin() {
        let lab = lab();
        let t = &lab.targets[0];
        let mut judge = Judge::new(&lab, (21.0, 7.0));
        let reach = t.radius - 0.5;
        judge.observe(1, (t.position.x + reach + 1e-9, t.position.y, 0.0));
        assert_eq!(judge.efficiency(1).cells_to_token, None);
        judge.observe(2, (t.position.x + reach, t.position.y, 0.0));
        assert_eq!(judge.token_found_cycle, Some(2));
        // A run without motion has no cycles per cell.
        let still = Judge::new(&lab, (21.0, 7.0));
        assert_eq!(still.efficiency(100).cycles_per_cell, None);
        let verdict = still.verdict(None, 100);
        assert!(!verdict.success && !verdict.return_optimal);
        assert_eq!((verdict.cycles, verdict.collisions), (100, 0));
        assert_eq!(
            (verdict.targets_visited, verdict.all_targets_cycle),
            (0, None)
        );
    }

    #[test]
    fn every_target_is_counted_at_its_first_cycle() {
        let mut lab = lab();
        let start = (21.0, 7.0);
        lab.targets.insert(
            0,
            ciberpath_proto::Target {
                position: Point { x: 21.0, y: 7.0 },
                radius: 1.0,
            },
        );
        let token = lab.targets[1].position;
        let mut judge = Judge::new(&lab, start);
        judge.observe(0, (21.0, 7.0, 0.0));
        assert_eq!(judge.verdict(None, 0).targets_visited, 1);
        judge.observe(7, (token.x, token.y, 0.0));
        judge.observe(9, (21.0, 7.0, 0.0));
        judge.observe(12, (token.x, token.y, 0.0));
        let verdict = judge.verdict(None, 12);
        assert_eq!(
            (verdict.targets_visited, verdict.all_targets_cycle),
            (2, Some(7))
        );
        assert!(verdict.back_at_start, "no outcome: taken as the start");
    }
}
