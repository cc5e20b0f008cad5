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
    /// P_θ: wheel power per radian of heading error.
    pub p_theta: f64,
    /// P_Δ: wheel power per unit of distance error.
    pub p_delta: f64,
    /// Wheel power limit (the simulator clamps at 0.15).
    pub max_power: f64,
    /// Above this heading error (radians) the robot turns in place.
    pub turn_in_place: f64,
    /// Δ tolerance for a stop.
    pub tolerance: f64,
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
            p_theta: 0.35,
            p_delta: 0.9,
            max_power: 0.15,
            turn_in_place: 0.45,
            tolerance: 0.15,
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

/// Splits `lin` ± `rot` into wheel powers within the limit, the rotation keeping priority.
fn wheels(lin: f64, rot: f64, max: f64) -> (f64, f64) {
    let rot = rot.clamp(-max, max);
    let room = max - rot.abs();
    let lin = lin.clamp(-room, room);
    (lin - rot, lin + rot)
}

/// One control step. `outputs` are the estimated motor outputs (o_r, o_l).
pub fn control(
    command: &Command,
    pose: Pose,
    outputs: (f64, f64),
    params: &ControlParams,
) -> Output {
    let (o_r, o_l) = outputs;
    let coast_lin = (o_r + o_l) / 2.0;
    let coast_rot = o_r - o_l;
    match *command {
        Command::Stop => Output {
            left: 0.0,
            right: 0.0,
            done: true,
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
            let v = arc_speed(radius, params.max_power);
            // Both sides looked at one cycle ahead: the heading with its coasting rotation, the
            // tangent advanced by the arc's own rotation v/R.
            let heading_error = wrap(pose.theta + coast_rot - theta_ref - sense * v / radius);
            // Feed-forward rotation v/R per cycle (wheels differ by half of it each side), plus
            // the heading loop.
            let rot = sense * v / radius / 2.0 - params.p_theta * heading_error;
            let (left_power, right_power) = wheels(v, rot, params.max_power);
            let done = sense * wrap(pose.theta - to_heading) >= -params.heading_tolerance;
            Output {
                left: left_power,
                right: right_power,
                done,
            }
        }
        Command::Rotate { heading } => {
            let error = wrap(pose.theta + coast_rot - heading);
            let done = wrap(pose.theta - heading).abs() < params.heading_tolerance
                && coast_rot.abs() < 0.02;
            // u_r − u_l = −2·P_θ·error.
            let (left, right) = wheels(0.0, -params.p_theta * error, params.max_power);
            Output { left, right, done }
        }
        Command::Move {
            target,
            heading,
            stop_at_target,
        } => {
            let (s, c) = heading.sin_cos();
            let (dx, dy) = (pose.x - target[0], pose.y - target[1]);
            let delta = dx * c + dy * s; // along-track, negative before the target
            let lateral = -dx * s + dy * c; // positive left of the line
            let bend =
                (params.lateral_gain * lateral).clamp(-params.lateral_max, params.lateral_max);
            let theta_ref = heading - bend;
            let heading_error = wrap(pose.theta + coast_rot - theta_ref);
            let rot = -params.p_theta * heading_error;
            if heading_error.abs() > params.turn_in_place {
                let (left, right) = wheels(0.0, rot, params.max_power);
                return Output {
                    left,
                    right,
                    done: false,
                };
            }
            let ahead = delta + coast_lin;
            if stop_at_target {
                let lin = (-params.p_delta * ahead).clamp(-params.max_power, params.max_power);
                let (left, right) = wheels(lin, rot, params.max_power);
                let done = delta.abs() < params.tolerance && coast_lin.abs() < params.stop_speed;
                Output { left, right, done }
            } else {
                let (left, right) = wheels(params.max_power, rot, params.max_power);
                Output {
                    left,
                    right,
                    done: delta >= 0.0,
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
            let (l, r) = (left.clamp(-0.15, 0.15), right.clamp(-0.15, 0.15));
            self.o_r = 0.5 * r + 0.5 * self.o_r;
            self.o_l = 0.5 * l + 0.5 * self.o_l;
            let lin = (self.o_r + self.o_l) / 2.0;
            self.pose.x += lin * self.pose.theta.cos();
            self.pose.y += lin * self.pose.theta.sin();
            self.pose.theta = wrap(self.pose.theta + self.o_r - self.o_l);
        }

        fn run(&mut self, command: &Command, limit: usize) -> usize {
            let params = ControlParams::default();
            for cycle in 0..limit {
                let out = control(command, self.pose, (self.o_r, self.o_l), &params);
                assert!(out.left.abs() <= 0.15 + 1e-12 && out.right.abs() <= 0.15 + 1e-12);
                if out.done {
                    // The controller is off: the motors coast down (physics.md §3.2).
                    for _ in 0..6 {
                        self.step(0.0, 0.0);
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
        assert!((plant.pose.x - 2.0).abs() < 0.05, "{:?}", plant.pose);
        assert!(plant.pose.y.abs() < 1e-9);
        // 2 units at 0.15/cycle is 13.3 cycles; acceleration and braking cost a few more.
        assert!(cycles <= 22, "{cycles} cycles");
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
        assert!(cycles <= 16, "{cycles} cycles");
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
        assert!((plant.pose.x - 8.0).abs() < 0.05);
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
