//! The scores of stage UpdateScores (`physics.md` §4 "Counting and penalties", §13;
//! `protocol.md` §4; `cbrobot.cpp:620-728, 1260-1301`).
//!
//! * Scores update only in RUNNING simulator steps, and not for REMOVED or FINISHED robots. A
//!   collision counts once per rising edge; competitive scoring adds CollisionWallPenalty /
//!   CollisionRobotPenalty, control scoring subtracts them.
//! * **Competitive** (scoring 0, and the score of mapping/planning, which start from 0
//!   penalties): `penalties₀ = 100 + 100·nTargets`; VisitingLed on an unvisited target −100, off
//!   any target +5 per cycle (score = 100 + penalties); ReturningLed on a target with all visited
//!   −100 and records d₀; while RETURNING `score = penalties + ⌊100·d/d₀⌋` (+15 at SimTime
//!   without EndLed), where d is the shortest collision-free path length from the grid start
//!   ([`crate::graph::DistanceField`]). The RETURNING step records the position and the value
//!   is computed when read (`ScoreValue::Return`): the same number, without a path query in
//!   every cycle nobody looks at.
//! * **Control** (scoring 1): +10 each time the robot's cell is the next cell of the reference
//!   loop; EndLed leaves only the penalties.
//! * The C fields are `unsigned int`; arithmetic here wraps the same way.
//!
//! The robot state machines that these scores feed are stage 8 (`simulator::update_state`).
use ciberpath_proto::{Lab, Point, RobotState, Target};

use crate::graph::{DistanceField, DistanceFieldCache};
use crate::robot::{PendingReturn, Robot, ScoreValue};
use crate::sensors::target_contains;
use crate::simulator::ScoringMode;
use std::cell::OnceCell;
use std::sync::Arc;

/// `BASESCORE` of the visiting rule.
const BASE_SCORE: u32 = 100;
/// `NOTFINISH_PENALTY`: RETURNING at SimTime without EndLed.
const NOT_FINISHED_PENALTY: u32 = 15;
/// Penalty per target at the start of a competitive run, plus one for returning.
const TARGET_PENALTY: u32 = 100;
/// Penalty per cycle with VisitingLed on off any target.
const VISITING_OFF_TARGET_PENALTY: u32 = 5;
/// Control points per loop cell reached.
const LOOP_CELL_POINTS: i32 = 10;

/// What the score update needs from the simulator.
#[derive(Debug, Clone, Copy)]
pub struct ScoreContext<'a> {
    /// Current cycle.
    pub time: u32,
    /// SimTime.
    pub sim_time: u32,
    /// The lab (for the shortest-path distances).
    pub lab: &'a Lab,
    /// CollisionWallPenalty.
    pub wall_penalty: i32,
    /// CollisionRobotPenalty.
    pub robot_penalty: i32,
    /// Distance fields shared with other simulators, if any.
    pub fields: Option<&'a DistanceFieldCache>,
}

/// `scorePenalties` of a new robot (`cbrobot.cpp:173-179`).
pub fn initial_penalties(mode: ScoringMode, n_targets: usize) -> u32 {
    match mode {
        ScoringMode::Competitive => {
            TARGET_PENALTY.wrapping_add(TARGET_PENALTY.wrapping_mul(n_targets as u32))
        }
        _ => 0,
    }
}

/// `targetAtPos()`: the first target containing the robot (margin 0.5), or −1.
pub fn target_at_pos(targets: &[Target], center: Point) -> i32 {
    targets
        .iter()
        .position(|t| target_contains(t, center))
        .map_or(-1, |i| i as i32)
}

/// Whether the robot has visited every target.
pub(crate) fn visited_all(robot: &Robot) -> bool {
    robot.score.visited.iter().all(|&v| v)
}

fn n_visited(robot: &Robot) -> usize {
    robot.score.visited.iter().filter(|&&v| v).count()
}

/// `(unsigned int)` of a double as GCC compiles it on x86-64 (`cvttsd2si` to 64 bits, low 32
/// bits kept): NaN and out-of-range values give 0.
fn c_double_to_unsigned(v: f64) -> u32 {
    if v.is_nan() || v.abs() >= i64::MAX as f64 {
        0
    } else {
        (v as i64) as u32
    }
}

/// The robot's distance field: its own, else the simulator's shared cache's, else built now.
fn distance_field(robot: &mut Robot, ctx: &ScoreContext<'_>) -> Arc<DistanceField> {
    let start = robot.start;
    Arc::clone(
        robot
            .distance_field
            .get_or_insert_with(|| match ctx.fields {
                Some(cache) => cache.get(ctx.lab, start),
                None => Arc::new(DistanceField::new(ctx.lab, start)),
            }),
    )
}

/// The shortest-path distance from the robot's grid start to its position (`grAux->dist(id)`).
fn distance_to_start(robot: &mut Robot, ctx: &ScoreContext<'_>) -> f64 {
    let here = robot.center();
    distance_field(robot, ctx).distance(here)
}

/// `score = penalties + ⌊100·d/d₀⌋` for a distance `d` already looked up.
fn set_return_score(robot: &mut Robot, d: f64) {
    let value = return_score(d, robot.score.dist_at_arrival);
    robot.score.score = ScoreValue::Known(robot.score.penalties.wrapping_add(value));
}

/// `score = penalties + ⌊100·d/d₀⌋` with d the distance at the robot's current position, left
/// for the reader to evaluate ([`ScoreValue::Return`]).
fn set_pending_return_score(robot: &mut Robot, ctx: &ScoreContext<'_>) {
    let field = distance_field(robot, ctx);
    robot.score.score = ScoreValue::Return(Box::new(PendingReturn {
        penalties: robot.score.penalties,
        at: robot.center(),
        dist_at_arrival: robot.score.dist_at_arrival,
        field,
        value: OnceCell::new(),
    }));
}

/// `distFromInitScoreCompetitive`: `(unsigned)(100·(float)d / d₀)`.
pub(crate) fn return_score(d: f64, dist_at_arrival: f64) -> u32 {
    let scaled = 100.0f32 * (d as f32);
    c_double_to_unsigned(f64::from(scaled) / dist_at_arrival)
}

/// The rising-edge collision count; `sign` is +1 (competitive) or −1 (control).
fn count_collision(robot: &mut Robot, ctx: &ScoreContext<'_>, sign: i32) {
    if robot.collided() && !robot.score.collision_prev {
        let amount = ctx
            .wall_penalty
            .wrapping_mul(i32::from(robot.collision_wall))
            .wrapping_add(
                ctx.robot_penalty
                    .wrapping_mul(i32::from(robot.collision_robot)),
            );
        robot.score.penalties = robot
            .score
            .penalties
            .wrapping_add(amount.wrapping_mul(sign) as u32);
        robot.score.collision_count = robot.score.collision_count.wrapping_add(1);
    }
    robot.score.collision_prev = robot.collided();
}

/// The VisitingLed rule: mark the target or add the off-target penalty.
fn visiting_rule(robot: &mut Robot, target: i32) {
    if let Some(visited) = usize::try_from(target)
        .ok()
        .and_then(|t| robot.score.visited.get_mut(t))
    {
        if !*visited {
            *visited = true;
            robot.score.penalties = robot.score.penalties.wrapping_sub(TARGET_PENALTY);
        }
    } else {
        robot.score.penalties = robot
            .score
            .penalties
            .wrapping_add(VISITING_OFF_TARGET_PENALTY);
    }
}

/// `updateScoreCompetitive` (`cbrobot.cpp:620-728`), also used by mapping and planning.
pub fn update_score_competitive(robot: &mut Robot, targets: &[Target], ctx: &ScoreContext<'_>) {
    if matches!(robot.state, RobotState::Removed | RobotState::Finished) {
        return;
    }
    count_collision(robot, ctx, 1);
    let target = target_at_pos(targets, robot.center());
    match robot.state {
        RobotState::Running => {
            robot.score.score = ScoreValue::Known(robot.score.penalties);
            if robot.leds.end && target >= 0 && visited_all(robot) {
                let d = distance_to_start(robot, ctx);
                robot.score.dist_at_arrival = d;
                robot.score.arrival_time = ctx.time;
                robot.score.start_returning_time = ctx.time;
                robot.score.returning_time = 0;
                set_return_score(robot, d);
            } else if robot.leds.returning && target >= 0 && visited_all(robot) {
                let d = distance_to_start(robot, ctx);
                robot.score.dist_at_arrival = d;
                robot.score.start_returning_time = ctx.time;
                robot.score.returning_time = 0;
                robot.score.penalties = robot.score.penalties.wrapping_sub(TARGET_PENALTY);
                set_return_score(robot, d);
            } else if robot.leds.visiting {
                visiting_rule(robot, target);
                robot.score.score =
                    ScoreValue::Known(BASE_SCORE.wrapping_add(robot.score.penalties));
            }
            if n_visited(robot) == 0 {
                robot.score.arrival_time = ctx.time;
            }
        }
        RobotState::Returning => {
            if ctx.time == ctx.sim_time && !robot.leds.end {
                robot.score.penalties = robot.score.penalties.wrapping_add(NOT_FINISHED_PENALTY);
            }
            robot.score.returning_time = ctx.time.wrapping_sub(robot.score.start_returning_time);
            // score = penalties + ⌊100·d/d₀⌋ (d at the current position), whichever branch.
            if robot.leds.returning && robot.received.returning && target >= 0 && visited_all(robot)
            {
                // A new start of the return: d₀ = d now, so d is needed at once.
                let d = distance_to_start(robot, ctx);
                robot.score.dist_at_arrival = d;
                robot.score.start_returning_time = ctx.time;
                robot.score.returning_time = 0;
                set_return_score(robot, d);
            } else {
                if robot.leds.visiting {
                    visiting_rule(robot, target);
                }
                set_pending_return_score(robot, ctx);
            }
        }
        _ => {}
    }
}

/// `updateScoreControl` (`cbrobot.cpp:1260-1301`).
pub fn update_score_control(robot: &mut Robot, ctx: &ScoreContext<'_>) {
    if matches!(robot.state, RobotState::Removed | RobotState::Finished) {
        return;
    }
    count_collision(robot, ctx, -1);
    if robot.state != RobotState::Running {
        return;
    }
    let cell = Lab::cell_of_truncating(Point {
        x: robot.pose.x,
        y: robot.pose.y,
    });
    if let Some(path) = &robot.score.control_path {
        if path.get(robot.score.next_path_index) == Some(&cell) {
            robot.score.next_path_index += 1;
            if robot.score.next_path_index >= path.len() {
                robot.score.next_path_index = 0;
            }
            robot.score.control_points = robot.score.control_points.wrapping_add(LOOP_CELL_POINTS);
        }
    }
    robot.score.score = ScoreValue::Known(if robot.leds.end {
        robot.score.penalties
    } else {
        robot
            .score
            .penalties
            .wrapping_add(robot.score.control_points as u32)
    });
}
