//! The cheapest way out of a dead end, computed: when a path starts back the way the robot
//! faces, the command planner compares **turning in place** and **backing out** by running the
//! controller ([`crate::control::control`]) on the noise-free motor and kinematic model
//! (`physics.md` §3.2–3.3) from the robot's pose and motor outputs, and keeps the one that
//! completes the path in fewer cycles ([`nominal_cycles`]).
//!
//! * Turning in place: the path's commands as [`commands_for`] gives them (the first run's Move
//!   turns the robot round, then drives).
//! * Backing out: a Move that keeps the robot facing the way it faces (it drives backwards,
//!   [`crate::control`] steering towards the line the other way) along the path's first straight
//!   run, as far as the run goes through cells already visited (the ground and the walls of a
//!   cell not visited yet are read driving forwards), then the rest of the path from there
//!   (which turns there to its next direction). The robot is a disc with the wheels on its
//!   diameter (`physics.md` §3.3), as fast backwards as forwards, so the half turn is saved:
//!   it wins when the path turns at the run's end (a quarter turn in place instead of a half
//!   turn) or ends there (no turn at all), e.g. back along a corridor to the token, or home.
//! * A three-point turn is not a candidate: the heading changes by at most o_r − o_l per cycle,
//!   and |o_r − o_l| ≤ 2·0.15 is reached only with the two outputs opposite, i.e. with no
//!   forward motion, so no manoeuvre turns the robot round faster than turning in place does,
//!   and a three-point turn adds its forward and backward legs to that.
use crate::control::{control, nominal_step, Command, ControlParams, COMMANDS_PER_CYCLE};
use crate::ir_model::Pose;
use crate::map::{Cell, Dir};

use super::commands::{commands_for, dir_heading, Intent};

/// Cycles the noise-free model takes to complete `commands` from `pose` with motor outputs
/// `outputs` (o_r, o_l), as the agent runs them (a command done hands over to the next within
/// the cycle; a Stop holds one cycle); `None` if not done within `limit` cycles.
pub fn nominal_cycles(
    commands: &[Command],
    pose: Pose,
    outputs: (f64, f64),
    params: &ControlParams,
    limit: u32,
) -> Option<u32> {
    let max = params.max_power;
    let (mut pose, mut o_r, mut o_l) = (pose, outputs.0, outputs.1);
    let mut next = 0;
    for cycle in 0..limit {
        let mut wheels = None;
        for _ in 0..COMMANDS_PER_CYCLE {
            let Some(command) = commands.get(next) else {
                return Some(cycle);
            };
            let out = control(command, pose, (o_r, o_l), params);
            if *command == Command::Stop {
                next += 1;
                wheels = Some((out.left, out.right));
                break;
            }
            if !out.done {
                wheels = Some((out.left, out.right));
                break;
            }
            next += 1;
        }
        let Some((left, right)) = wheels else {
            if next >= commands.len() {
                return Some(cycle);
            }
            continue;
        };
        (pose, (o_r, o_l)) = nominal_step(pose, (o_r, o_l), (left, right), max);
    }
    None
}

/// The commands for `path` (from the robot's cell, the robot facing `facing`): backing out when
/// the path starts back the way the robot faces and that is cheaper by [`nominal_cycles`], else
/// those of [`commands_for`]. `visited` as for [`commands_for`].
pub fn cheapest_follow(
    path: &[Cell],
    facing: Dir,
    pose: Pose,
    outputs: (f64, f64),
    params: &ControlParams,
    visited: impl Fn(Cell) -> bool,
) -> Vec<Command> {
    let turning = commands_for(&Intent::Follow(path.to_vec()), &visited);
    let Some(backing) = backing_out(path, facing, &visited) else {
        return turning;
    };
    // The two differ up to the cell after the backed run's end and drive alike past it: compare
    // them there, stopped on its centre (a bounded cost, whatever the path's length).
    let head = &path[..path.len().min(backed_run_end(path, &visited) + 2)];
    let turning_head = commands_for(&Intent::Follow(head.to_vec()), &visited);
    let Some(backing_head) = backing_out(head, facing, &visited) else {
        return turning;
    };
    let limit = LIMIT_PER_CELL * head.len() as u32 + LIMIT;
    let cost = |commands: &[Command]| nominal_cycles(commands, pose, outputs, params, limit);
    match (cost(&turning_head), cost(&backing_head)) {
        (Some(turn), Some(back)) if back < turn => backing,
        (None, Some(_)) => backing,
        _ => turning,
    }
}

/// More cycles than any candidate takes to turn round and start (a half turn in place and a
/// cell's run, with their braking, are well under this).
const LIMIT: u32 = 100;
/// More cycles than any candidate takes per cell of the compared part (a cell's run at the
/// slowest, with a quarter turn in place).
const LIMIT_PER_CELL: u32 = 40;

/// The index of the last cell of the path's first straight run that backing out drives to:
/// the run's last cell, or the last before a cell not visited yet (at least the second cell,
/// the path's first step).
fn backed_run_end(path: &[Cell], visited: impl Fn(Cell) -> bool) -> usize {
    let Some(first) = path
        .first()
        .zip(path.get(1))
        .and_then(|(a, b)| a.dir_to(*b))
    else {
        return 1;
    };
    let mut end = 1;
    while end + 1 < path.len()
        && path[end].dir_to(path[end + 1]) == Some(first)
        && visited(path[end + 1])
    {
        end += 1;
    }
    end
}

/// Backing out along `path` ([`backed_run_end`]): `None` unless its first step is back the way
/// the robot faces.
fn backing_out(path: &[Cell], facing: Dir, visited: impl Fn(Cell) -> bool) -> Option<Vec<Command>> {
    let (&from, &to) = (path.first()?, path.get(1)?);
    if from.dir_to(to)? != facing.opposite() {
        return None;
    }
    let end = backed_run_end(path, &visited);
    let (x, y) = path[end].centre();
    let mut commands = vec![Command::Move {
        target: [x, y],
        heading: dir_heading(facing),
        stop_at_target: true,
    }];
    if path.len() > end + 1 {
        commands.extend(commands_for(
            &Intent::Follow(path[end..].to_vec()),
            &visited,
        ));
    }
    Some(commands)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn still_at(x: f64, y: f64, theta: f64) -> (Pose, (f64, f64)) {
        (Pose { x, y, theta }, (0.0, 0.0))
    }

    fn path(cells: &[(i32, i32)]) -> Vec<Cell> {
        cells.iter().map(|&(r, c)| Cell::new(r, c)).collect()
    }

    #[test]
    fn the_model_counts_a_quarter_turn_and_a_run_like_the_controller_tests() {
        let params = ControlParams::default();
        let (pose, outputs) = still_at(0.0, 0.0, 0.0);
        let turn = [Command::Rotate {
            heading: std::f64::consts::FRAC_PI_2,
        }];
        assert_eq!(nominal_cycles(&turn, pose, outputs, &params, 100), Some(7));
        let run = [Command::Move {
            target: [2.0, 0.0],
            heading: 0.0,
            stop_at_target: true,
        }];
        let cycles = nominal_cycles(&run, pose, outputs, &params, 100).unwrap_or(999);
        assert!((14..=17).contains(&cycles), "{cycles}");
        assert_eq!(nominal_cycles(&run, pose, outputs, &params, 5), None);
        assert_eq!(nominal_cycles(&[], pose, outputs, &params, 5), Some(0));
    }

    #[test]
    fn out_of_a_dead_end_into_a_side_turn_the_robot_backs_out() {
        // In the dead end (0, 1), facing East into it; out West to (0, 0), then North.
        let (pose, outputs) = still_at(2.0, 0.0, 0.0);
        let params = ControlParams::default();
        let out = path(&[(0, 1), (0, 0), (1, 0), (2, 0)]);
        let chosen = cheapest_follow(&out, Dir::East, pose, outputs, &params, |_| true);
        assert_eq!(
            chosen[0],
            Command::Move {
                target: [0.0, 0.0],
                heading: 0.0,
                stop_at_target: true,
            },
            "backing out, still facing East"
        );
        let turning = commands_for(&Intent::Follow(out.clone()), &|_| true);
        let cost = |c: &[Command]| nominal_cycles(c, pose, outputs, &params, 500);
        assert!(
            cost(&chosen) < cost(&turning),
            "{:?} {:?}",
            cost(&chosen),
            cost(&turning)
        );
    }

    #[test]
    fn straight_back_along_visited_cells_the_robot_backs_the_whole_run_without_turning() {
        // Out West along a visited corridor: backing the three cells saves the half turn.
        let (pose, outputs) = still_at(2.0, 0.0, 0.0);
        let params = ControlParams::default();
        let out = path(&[(0, 1), (0, 0), (0, -1), (0, -2)]);
        let chosen = cheapest_follow(&out, Dir::East, pose, outputs, &params, |_| true);
        assert_eq!(
            chosen,
            vec![Command::Move {
                target: [-4.0, 0.0],
                heading: 0.0,
                stop_at_target: true,
            }],
            "one run backwards, still facing East"
        );
        let turning = commands_for(&Intent::Follow(out.clone()), &|_| true);
        let cost = |c: &[Command]| nominal_cycles(c, pose, outputs, &params, 500);
        let (back, turn) = (cost(&chosen), cost(&turning));
        assert!(
            back.zip(turn).is_some_and(|(b, t)| b + 8 < t),
            "{back:?} {turn:?}"
        );
        // Back, then a quarter turn where the run ends: still cheaper than the half turn first.
        let bend = path(&[(0, 1), (0, 0), (0, -1), (1, -1)]);
        let chosen = cheapest_follow(&bend, Dir::East, pose, outputs, &params, |_| true);
        assert_eq!(
            chosen[0],
            Command::Move {
                target: [-2.0, 0.0],
                heading: 0.0,
                stop_at_target: true,
            }
        );
        // A path that does not start backwards is left as it is.
        let ahead = path(&[(0, 1), (0, 2)]);
        assert_eq!(
            cheapest_follow(&ahead, Dir::East, pose, outputs, &params, |_| true),
            commands_for(&Intent::Follow(ahead), &|_| true)
        );
    }

    #[test]
    fn a_cell_not_visited_yet_is_entered_forwards() {
        // The same corridor with its last cell not visited: backing would stop short of it, at
        // the cell before, and turn round there, so the robot turns round at once and drives
        // the whole corridor forwards.
        let (pose, outputs) = still_at(2.0, 0.0, 0.0);
        let params = ControlParams::default();
        let out = path(&[(0, 1), (0, 0), (0, -1), (0, -2)]);
        let visited = |cell: Cell| cell != Cell::new(0, -2);
        assert_eq!(backed_run_end(&out, visited), 2);
        let chosen = cheapest_follow(&out, Dir::East, pose, outputs, &params, visited);
        assert_eq!(
            chosen,
            vec![Command::Move {
                target: [-4.0, 0.0],
                heading: std::f64::consts::PI,
                stop_at_target: true,
            }],
            "the last cell is entered facing West"
        );
        // The path's first step is backed whatever its cell (a dead end's way out).
        assert_eq!(backed_run_end(&out[..2], |_| false), 1);
    }
}
