//! The scores of the line modes 4–7 (`upstream-2026.md` §8.1, §8.4, §8.5, §8.8;
//! `cbrobot.cpp:1766-1928`). All of them start from 0 penalties, update only while RUNNING and
//! not for REMOVED or FINISHED robots, **subtract** the collision penalties on a collision's
//! rising edge, and leave only the penalties in a cycle with EndLed on.
//!
//! * **4, LineControl2022**: the robot's cell is [`line_cell`]; +10 when it is the next cell
//!   of the loop (which then advances, wrapping to 0), and −10 in every cycle it is no cell of
//!   the loop at all.
//! * **7, LineControl2023**: "near" a loop node P (doubled coordinates) means
//!   |P.x − 2x| < 1 and |P.y − 2y| < 1. +10 when near the next node (next += 1, wrapping);
//!   otherwise, when the next node is a **tight curve** — the nodes before and after it are
//!   less than 1.1 apart in L1 (doubled units), a 135° turn — and the robot is near the node
//!   after it: +10 and next += 2 (set to 0 at or past the end). −10 in every cycle near no loop
//!   node.
//! * **5 and 6, line mapping/planning**: +10 to the penalties in every cycle the robot's centre
//!   is more than 0.5 from every wall's outline (lines, walls and the border).

use super::{count_collision, ScoreContext};
use crate::challenge_outputs::line_cell;
use crate::geometry::Walls;
use crate::robot::{Robot, ScoreValue};
use ciberpath_proto::{LabCell, RobotState};

/// Points per loop cell or node reached, and the per-cycle penalty off the loop.
const LINE_POINTS: i32 = 10;
/// Penalty per cycle off the lines in modes 5 and 6.
const OFF_LINE_PENALTY: u32 = 10;
/// Farthest distance from a line's outline that still counts as on the line (modes 5, 6).
const ON_LINE_DISTANCE: f64 = 0.5;
/// Below this L1 distance (doubled units) between its neighbours, a mode-7 node is a tight
/// curve.
const TIGHT_CURVE_L1: f64 = 1.1;

/// Whether the robot takes part in this cycle's score; counts its collision (subtracting).
fn scored(robot: &mut Robot, ctx: &ScoreContext<'_>) -> bool {
    if matches!(robot.state, RobotState::Removed | RobotState::Finished) {
        return false;
    }
    count_collision(robot, ctx, -1);
    robot.state == RobotState::Running
}

/// `score = penalties + points`, or the penalties alone with EndLed on.
fn set_control_score(robot: &mut Robot) {
    let s = &mut robot.score;
    s.score = ScoreValue::Known(if robot.leds.end {
        s.penalties
    } else {
        s.penalties.wrapping_add(s.control_points as u32)
    });
}

/// `updateScoreLineControl2022` (`cbrobot.cpp:1766-1821`).
pub(crate) fn update_score_line_control_2022(robot: &mut Robot, ctx: &ScoreContext<'_>) {
    if !scored(robot, ctx) {
        return;
    }
    let (x, y) = line_cell(robot.center());
    let cell = LabCell::new(y, x);
    let s = &mut robot.score;
    if let Some(path) = &s.control_path {
        if path.get(s.next_path_index) == Some(&cell) {
            s.next_path_index += 1;
            if s.next_path_index >= path.len() {
                s.next_path_index = 0;
            }
            s.control_points = s.control_points.wrapping_add(LINE_POINTS);
        }
        if !path.contains(&cell) {
            s.control_points = s.control_points.wrapping_sub(LINE_POINTS);
        }
    }
    set_control_score(robot);
}

/// `updateScoreLineControl2023` (`cbrobot.cpp:1823-1889`).
pub(crate) fn update_score_line_control_2023(robot: &mut Robot, ctx: &ScoreContext<'_>) {
    if !scored(robot, ctx) {
        return;
    }
    let (x2, y2) = (robot.pose.x * 2.0, robot.pose.y * 2.0);
    let near = |node: LabCell| {
        (f64::from(node.col()) - x2).abs() < 1.0 && (f64::from(node.row()) - y2).abs() < 1.0
    };
    let s = &mut robot.score;
    if let Some(path) = s.control_path.as_deref().filter(|p| !p.is_empty()) {
        let n = path.len();
        let next = s.next_path_index;
        let after = path[(next + 1) % n];
        let before = path[(next + n - 1) % n];
        let tight = f64::from(after.col() - before.col()).abs()
            + f64::from(after.row() - before.row()).abs()
            < TIGHT_CURVE_L1;
        if path.get(next).is_some_and(|&p| near(p)) {
            s.next_path_index = if next + 1 >= n { 0 } else { next + 1 };
            s.control_points = s.control_points.wrapping_add(LINE_POINTS);
        } else if tight && near(after) {
            s.next_path_index = if next + 2 >= n { 0 } else { next + 2 };
            s.control_points = s.control_points.wrapping_add(LINE_POINTS);
        }
        if !path.iter().any(|&p| near(p)) {
            s.control_points = s.control_points.wrapping_sub(LINE_POINTS);
        }
    }
    set_control_score(robot);
}

/// `updateScoreLineMappingPlanning2022` (`cbrobot.cpp:1891-1928`): `walls` are those the
/// distance to the nearest outline is measured from (the border and every wall above height −1).
pub(crate) fn update_score_line_mapping_planning(
    robot: &mut Robot,
    ctx: &ScoreContext<'_>,
    walls: &Walls,
) {
    if !scored(robot, ctx) {
        return;
    }
    if walls.wall_distance(robot.center()) > ON_LINE_DISTANCE {
        robot.score.penalties = robot.score.penalties.wrapping_add(OFF_LINE_PENALTY);
    }
    set_control_score(robot);
}
