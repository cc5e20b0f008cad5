//! Motion control: `move(direction)` with two proportional loops, one on the heading error θ − θ_ref
//! and one on the distance error Δ (the seed's design):
//!
//! ```text
//! u_right = −P_Δ·Δ − P_θ·(θ − θ_ref)        u_left = −P_Δ·Δ + P_θ·(θ − θ_ref)
//! ```
//!
//! * Δ is the signed along-track distance to the target point (negative before it), taken one
//!   coasting distance ahead: the motors are a first-order filter (`physics.md` §3.2), so after a
//!   command of 0 the robot still travels about one cycle's worth of its current output; the same
//!   look-ahead is used for the heading.
//! * θ_ref is the run's heading, bent towards the run's centre line by the lateral offset, so the
//!   robot stays centred in corridors.
//! * No forward motion while the heading error is large: the robot turns in place first.
//! * Powers are limited to ±[`ControlParams::max_power`] per wheel, the heading loop keeping
//!   priority over speed.
//! * The controller is off (the command is done) once Δ is within the tolerance; a run that goes
//!   on through its target (`stop_at_target = false`) is done as soon as the target is passed, so
//!   straight runs of several cells never stop at each cell centre.
use crate::estimate::wrap;
use crate::ir_model::Pose;

/// Gains and limits, in one place.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlParams {
    /// P_θ: rotation asked of the next cycle per radian of heading error.
    pub p_theta: f64,
    /// P_Δ: speed asked of the next cycle per unit of distance error (below 1 the robot
    /// approaches a stop gradually, which gives the sensors more readings of the cell it
    /// stops in).
    pub p_delta: f64,
    /// Wheel power limit (the simulator clamps at 0.15).
    pub max_power: f64,
    /// Above this heading error (radians) the robot turns in place.
    pub turn_in_place: f64,
    /// Δ tolerance for a stop.
    pub tolerance: f64,
    /// Within this Δ of a stop, the next step goes all the way to it.
    pub snap: f64,
    /// Largest speed (lab units per cycle) at which a stop counts as reached.
    pub stop_speed: f64,
    /// Heading tolerance (radians) for a rotation to be done.
    pub heading_tolerance: f64,
    /// θ_ref bend per unit of lateral offset.
    pub lateral_gain: f64,
    /// Largest bend (radians).
    pub lateral_max: f64,
}

impl Default for ControlParams {
    fn default() -> Self {
        ControlParams {
            p_theta: 0.5,
            p_delta: 0.4,
            max_power: 0.15,
            turn_in_place: 0.45,
            tolerance: 0.15,
            snap: 0.15,
            stop_speed: 0.15,
            heading_tolerance: 0.04,
            lateral_gain: 0.7,
            lateral_max: 0.3,
        }
    }
}

/// What to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Drive along the line with direction `heading` through `target`, up to the target.
    Move {
        /// The end point (a cell centre).
        target: [f64; 2],
        /// The run's heading, radians.
        heading: f64,
        /// Stop there, or pass through at speed.
        stop_at_target: bool,
    },
    /// Turn in place to `heading`.
    Rotate {
        /// Radians.
        heading: f64,
    },
    /// Follow a circular arc around `centre` (counter-clockwise when `left`), at constant speed,
    /// until the heading reaches `to_heading`: a corner taken without stopping.
    Arc {
        /// The arc's centre (the corner the robot turns around).
        centre: [f64; 2],
        /// The arc's radius.
        radius: f64,
        /// Turning left (counter-clockwise) or right.
        left: bool,
        /// The heading at the end of the arc, radians.
        to_heading: f64,
    },
    /// Motors off.
    Stop,
}

/// The fastest speed on an arc of `radius` with both wheels within `max` (physics.md §3.3:
/// rotation = outR − outL, speed = their mean): v·(1 + 1/(2R)) ≤ max.
pub fn arc_speed(radius: f64, max: f64) -> f64 {
    max / (1.0 + 1.0 / (2.0 * radius))
}

/// Wheel powers: what the control stage hands on to the Actions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheels {
    /// Left wheel power.
    pub left: f64,
    /// Right wheel power.
    pub right: f64,
}

impl Wheels {
    /// Both motors off.
    pub const STOP: Wheels = Wheels {
        left: 0.0,
        right: 0.0,
    };
}

/// Wheel powers and whether the command is complete.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output {
    /// Left wheel power.
    pub left: f64,
    /// Right wheel power.
    pub right: f64,
    /// The command reached its goal.
    pub done: bool,
}

impl Output {
    /// The wheel powers.
    pub fn wheels(&self) -> Wheels {
        Wheels {
            left: self.left,
            right: self.right,
        }
    }
}

/// What the controller asks of the next cycle: the outputs it wants the motors to reach, as a
/// speed along the heading and a rotation (both per cycle; `physics.md` §3.3: `lin` is the mean
/// of the outputs, `rot` their difference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Motion {
    pub(crate) lin: f64,
    pub(crate) rot: f64,
}

impl Motion {
    /// Standing still.
    const STILL: Motion = Motion { lin: 0.0, rot: 0.0 };
}

/// The wheel inputs that make the motors' next outputs `motion`: the first-order motor model of
/// `physics.md` §3.2 (out' = (in + out)/2) inverted, in = 2·out' − out, with the current outputs
/// `(o_r, o_l)`. Within the power limit the rotation keeps priority: what does not fit is taken
/// off the speed.
pub(crate) fn inputs_for(motion: Motion, (o_r, o_l): (f64, f64), max: f64) -> (f64, f64) {
    let in_lin = 2.0 * motion.lin - (o_r + o_l) / 2.0;
    // Half the difference of the inputs: in_r − in_l = 2·rot' − (o_r − o_l).
    let in_rot = (2.0 * motion.rot - (o_r - o_l)) / 2.0;
    let in_rot = in_rot.clamp(-max, max);
    let room = max - in_rot.abs();
    let in_lin = in_lin.clamp(-room, room);
    (in_lin - in_rot, in_lin + in_rot)
}

/// The rotation for the next cycle that closes `error` (radians, the heading minus its goal) as
/// fast as the motors allow and still stops on the goal: the next rotation can be anything
/// within `max` of half the current one (`rot_now`, §3.2), and any rotation up to 2·`max` can
/// be stopped in one cycle, so asking for the whole error, within reach, is time-optimal.
fn turn_rate(error: f64, rot_now: f64, max: f64) -> f64 {
    (-error).clamp(rot_now / 2.0 - max, rot_now / 2.0 + max)
}

/// Commands run at most in one cycle: a command done hands over to the next within the cycle
/// (the agent's cycle, the lap mode's and the manoeuvre model's).
pub const COMMANDS_PER_CYCLE: usize = 4;

/// Whether a Move to `target` along `heading` drives backwards from `pose`: the target is behind
/// the robot by more than the stop's tolerance (a target behind after a collision, a run backed
/// out of a dead end). Near it, either side, the Move is arriving, not backing.
pub fn backing(target: [f64; 2], heading: f64, pose: Pose, params: &ControlParams) -> bool {
    let (s, c) = heading.sin_cos();
    (pose.x - target[0]) * c + (pose.y - target[1]) * s > params.tolerance
}

/// One cycle of the noise-free motor and kinematic model (`physics.md` §3.1–3.3): the powers
/// clamped to `max`, the first-order outputs `(o_r, o_l)` updated, then the pose moved with the
/// old heading. For planning by simulation and for tests.
pub fn nominal_step(
    pose: Pose,
    (o_r, o_l): (f64, f64),
    (left, right): (f64, f64),
    max: f64,
) -> (Pose, (f64, f64)) {
    let o_r = 0.5 * right.clamp(-max, max) + 0.5 * o_r;
    let o_l = 0.5 * left.clamp(-max, max) + 0.5 * o_l;
    let lin = (o_r + o_l) / 2.0;
    let pose = Pose {
        x: pose.x + lin * pose.theta.cos(),
        y: pose.y + lin * pose.theta.sin(),
        theta: wrap(pose.theta + o_r - o_l),
    };
    (pose, (o_r, o_l))
}

/// Wheel powers for `motion`, the command not done.
fn drive(motion: Motion, outputs: (f64, f64), max: f64) -> Output {
    let (left, right) = inputs_for(motion, outputs, max);
    Output {
        left,
        right,
        done: false,
    }
}

/// One control step. `outputs` are the estimated motor outputs (o_r, o_l).
pub fn control(
    command: &Command,
    pose: Pose,
    outputs: (f64, f64),
    params: &ControlParams,
) -> Output {
    let (o_r, o_l) = outputs;
    let lin_now = (o_r + o_l) / 2.0;
    let rot_now = o_r - o_l;
    let max = params.max_power;
    match *command {
        Command::Stop => Output {
            done: true,
            ..drive(Motion::STILL, outputs, max)
        },
        Command::Arc {
            centre,
            radius,
            left,
            to_heading,
        } => {
            let (dx, dy) = (pose.x - centre[0], pose.y - centre[1]);
            let sense = if left { 1.0 } else { -1.0 };
            let tangent = dy.atan2(dx) + sense * std::f64::consts::FRAC_PI_2;
            // Outside the circle: bend towards the centre.
            let radial = dx.hypot(dy) - radius;
            let theta_ref = tangent
                + sense
                    * (params.lateral_gain * radial).clamp(-params.lateral_max, params.lateral_max);
            let v = arc_speed(radius, max);
            // The arc's own rotation v/R per cycle, plus the heading loop.
            let rot = sense * v / radius - params.p_theta * wrap(pose.theta - theta_ref);
            let done = sense * wrap(pose.theta - to_heading) >= -params.heading_tolerance;
            Output {
                done,
                ..drive(Motion { lin: v, rot }, outputs, max)
            }
        }
        Command::Rotate { heading } => {
            let error = wrap(pose.theta - heading);
            let rot = turn_rate(error, rot_now, max);
            Output {
                done: error.abs() < params.heading_tolerance,
                ..drive(Motion { lin: 0.0, rot }, outputs, max)
            }
        }
        Command::Move {
            target,
            heading,
            stop_at_target,
        } => {
            let (s, c) = heading.sin_cos();
            let (dx, dy) = (pose.x - target[0], pose.y - target[1]);
            // Along-track, negative before the target; across, positive left of the line.
            let delta = dx * c + dy * s;
            let lateral = -dx * s + dy * c;
            // Backing up to a target behind (after a collision, out of a dead end), the bend that
            // steers towards the line is the other way.
            let backing = stop_at_target && backing(target, heading, pose, params);
            let bend = (params.lateral_gain * lateral)
                .clamp(-params.lateral_max, params.lateral_max)
                * if backing { -1.0 } else { 1.0 };
            let theta_ref = heading - bend;
            let heading_error = wrap(pose.theta - theta_ref);
            if heading_error.abs() > params.turn_in_place {
                let rot = turn_rate(heading_error, rot_now, max);
                return drive(Motion { lin: 0.0, rot }, outputs, max);
            }
            let rot = -params.p_theta * heading_error;
            if stop_at_target {
                // Δ closed at P_Δ per cycle within the speed limit, and within `snap` of the
                // target all of it in one step: braking takes one cycle (§3.2 inverted).
                let lin = if delta.abs() <= params.snap {
                    -delta
                } else {
                    (-params.p_delta * delta).clamp(-max, max)
                };
                let done = delta.abs() < params.tolerance && lin_now.abs() < params.stop_speed;
                Output {
                    done,
                    ..drive(Motion { lin, rot }, outputs, max)
                }
            } else {
                Output {
                    done: delta >= 0.0,
                    ..drive(Motion { lin: max, rot }, outputs, max)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The noise-free motor and kinematic model of physics.md §3, for closed-loop tests.
    struct Plant {
        pose: Pose,
        o_r: f64,
        o_l: f64,
    }

    impl Plant {
        fn step(&mut self, left: f64, right: f64) {
            let (pose, (o_r, o_l)) =
                nominal_step(self.pose, (self.o_r, self.o_l), (left, right), 0.15);
            (self.pose, self.o_r, self.o_l) = (pose, o_r, o_l);
        }

        fn run(&mut self, command: &Command, limit: usize) -> usize {
            let params = ControlParams::default();
            for cycle in 0..limit {
                let out = control(command, self.pose, (self.o_r, self.o_l), &params);
                assert!(out.left.abs() <= 0.15 + 1e-12 && out.right.abs() <= 0.15 + 1e-12);
                if out.done {
                    // The command is done: a hold brakes the robot to a standstill.
                    for _ in 0..6 {
                        let hold =
                            control(&Command::Stop, self.pose, (self.o_r, self.o_l), &params);
                        self.step(hold.left, hold.right);
                    }
                    return cycle;
                }
                self.step(out.left, out.right);
            }
            panic!("{command:?} not done in {limit} cycles: {:?}", self.pose);
        }
    }

    #[test]
    fn a_one_cell_move_stops_on_the_centre_near_top_speed() {
        let mut plant = Plant {
            pose: Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            o_r: 0.0,
            o_l: 0.0,
        };
        let cycles = plant.run(
            &Command::Move {
                target: [2.0, 0.0],
                heading: 0.0,
                stop_at_target: true,
            },
            100,
        );
        let params = ControlParams::default();
        assert!(
            (plant.pose.x - 2.0).abs() < params.tolerance,
            "{:?}",
            plant.pose
        );
        assert!(plant.pose.y.abs() < 1e-9);
        // 2 units at 0.15/cycle is 13.3 cycles; accelerating from rest (the motors reach
        // 0.075, 0.11, 0.13, … per cycle) and the gradual approach cost the rest.
        assert!(cycles <= 17, "{cycles} cycles");
    }

    #[test]
    fn a_quarter_turn_in_place_settles_without_overshoot_and_quickly() {
        let mut plant = Plant {
            pose: Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            o_r: 0.0,
            o_l: 0.0,
        };
        let target = std::f64::consts::FRAC_PI_2;
        let cycles = plant.run(&Command::Rotate { heading: target }, 60);
        assert!((plant.pose.theta - target).abs() < 0.05, "{:?}", plant.pose);
        assert!(
            plant.pose.x.abs() < 1e-9 && plant.pose.y.abs() < 1e-9,
            "turned in place"
        );
        // Full rotation rate from the first cycles, stopped in one: 7 cycles for 90°.
        assert!(cycles <= 7, "{cycles} cycles");
    }

    #[test]
    fn a_move_from_an_offset_converges_to_the_centre_line() {
        let mut plant = Plant {
            pose: Pose {
                x: 0.0,
                y: 0.3,
                theta: 0.1,
            },
            o_r: 0.0,
            o_l: 0.0,
        };
        plant.run(
            &Command::Move {
                target: [8.0, 0.0],
                heading: 0.0,
                stop_at_target: true,
            },
            200,
        );
        assert!(plant.pose.y.abs() < 0.05, "{:?}", plant.pose);
        assert!((plant.pose.x - 8.0).abs() < ControlParams::default().tolerance);
    }

    #[test]
    fn a_run_to_a_target_behind_the_robot_is_backing_until_near_it() {
        let params = ControlParams::default();
        let facing_east = |x: f64| Pose {
            x,
            y: 0.0,
            theta: 0.0,
        };
        // Facing East, the target 4 to the West: backing; 4 to the East: not.
        assert!(backing([-4.0, 0.0], 0.0, facing_east(0.0), &params));
        assert!(!backing([4.0, 0.0], 0.0, facing_east(0.0), &params));
        // Within the tolerance of the target, either side: arrived, not backing.
        assert!(!backing([-4.0, 0.0], 0.0, facing_east(-3.9), &params));
        assert!(!backing([4.0, 0.0], 0.0, facing_east(4.1), &params));
    }

    #[test]
    fn backing_up_to_a_target_behind_converges_to_the_line_too() {
        let mut plant = Plant {
            pose: Pose {
                x: 4.0,
                y: 0.2,
                theta: 0.0,
            },
            o_r: 0.0,
            o_l: 0.0,
        };
        plant.run(
            &Command::Move {
                target: [0.0, 0.0],
                heading: 0.0,
                stop_at_target: true,
            },
            200,
        );
        assert!(plant.pose.y.abs() < 0.05, "{:?}", plant.pose);
        assert!(plant.pose.x.abs() < ControlParams::default().tolerance);
        assert!(plant.pose.theta.abs() < 0.2, "still facing East");
    }

    #[test]
    fn an_arc_turns_a_corner_at_speed_and_stays_on_its_circle() {
        // Entering a cell from the west at its boundary region, turning north around the
        // cell's north-west corner (radius 0.9).
        let mut plant = Plant {
            pose: Pose {
                x: -0.9,
                y: 0.0,
                theta: 0.0,
            },
            o_r: 0.09,
            o_l: 0.09,
        };
        let params = ControlParams::default();
        let command = Command::Arc {
            centre: [-0.9, 0.9],
            radius: 0.9,
            left: true,
            to_heading: std::f64::consts::FRAC_PI_2,
        };
        let mut cycles = 0;
        loop {
            let out = control(&command, plant.pose, (plant.o_r, plant.o_l), &params);
            if out.done {
                break;
            }
            plant.step(out.left, out.right);
            let r = (plant.pose.x + 0.9).hypot(plant.pose.y - 0.9);
            assert!(
                (r - 0.9).abs() < 0.12,
                "off the circle: {r} at {:?}",
                plant.pose
            );
            cycles += 1;
            assert!(cycles < 40, "arc not done");
        }
        // A quarter of a 0.9 circle is 1.41 units: about 15 cycles at the arc speed.
        assert!(cycles <= 18, "{cycles} cycles");
        assert!(
            plant.pose.x.abs() < 0.15 && (plant.pose.y - 0.9).abs() < 0.15,
            "{:?}",
            plant.pose
        );
    }

    #[test]
    fn a_pass_through_run_is_done_at_the_target_at_full_speed() {
        let params = ControlParams::default();
        let command = Command::Move {
            target: [2.0, 0.0],
            heading: 0.0,
            stop_at_target: false,
        };
        let mut plant = Plant {
            pose: Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            o_r: 0.15,
            o_l: 0.15,
        };
        let mut cycles = 0;
        while !control(&command, plant.pose, (plant.o_r, plant.o_l), &params).done {
            let out = control(&command, plant.pose, (plant.o_r, plant.o_l), &params);
            assert_eq!(
                (out.left, out.right),
                (0.15, 0.15),
                "full speed on the line"
            );
            plant.step(out.left, out.right);
            cycles += 1;
        }
        assert_eq!(cycles, 14, "2 units at 0.15 per cycle");
        assert!(plant.pose.x >= 2.0 && plant.o_r > 0.14, "still at speed");
    }
}
