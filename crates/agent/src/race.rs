//! Driving the [`RacingLine`] at the wheel limit (rmi-2122 C1, `protocol.md` §4.2): a path
//! follower with curvature feed-forward and heading and lateral feedback, the wheel powers from
//! the motor model inverted ([`crate::control`], `physics.md` §3.2–3.3).
//!
//! Each cycle, from the estimated pose (x, y, θ) and motor outputs:
//!
//! 1. **Where on the line**: the nearest point near the last one (the first time, or after a
//!    [`Race::rejoin`], the nearest inside the robot's cell), its arc length s₀ and the robot's
//!    lateral offset e (positive left of the line).
//! 2. **The step ahead**: the Actions sent now set the next cycle's outputs, which move the robot
//!    along its current heading θ and then turn it by rot (§3.3). With v the current speed (the
//!    mean of the outputs, at least [`RaceParams::min_step`]), the line's curvature over that
//!    step is κ_ff = (θ_line(s₀ + 3v/2) − θ_line(s₀ + v/2)) / v, and the heading error is
//!    ε = θ_line(s₀ + v/2) − bend(e) − θ (the heading of the chord the robot is on), with
//!    bend(e) = clamp(k_e·e) steering back to the line.
//! 3. **The motion**: the fastest speed with both wheels within the limit,
//!    lin = (max − |g·ε|/2) / (1 + |κ_ff|/2), and rot = κ_ff·lin + g·ε; then the powers that make
//!    the motors' next outputs that motion (rotation first, `control::inputs_for`): where the
//!    inner wheel cannot speed up that fast (the end of a turn), the outer one slows instead.
//!
//! [`Race::join_is_safe`] tries the follower ahead on the noise-free model before the robot
//! joins the line (the line keeps its clearance; a robot far off it does not).
use crate::control::{inputs_for, nominal_step, Motion, Wheels};
use crate::estimate::{wrap, Estimate};
use crate::map::Cell;
use crate::racing_line::RacingLine;

/// The follower's gains and limits, in one place.
#[derive(Debug, Clone, PartialEq)]
pub struct RaceParams {
    /// Wheel power limit (the simulator clamps at 0.15).
    pub max_power: f64,
    /// g: the part of the heading error closed in one cycle.
    pub heading_gain: f64,
    /// k_e: heading bend (radians) per unit of lateral offset.
    pub lateral_gain: f64,
    /// Largest bend (radians).
    pub lateral_max: f64,
    /// The least step (lab units) over which the line's curvature is taken ahead, when slower.
    pub min_step: f64,
    /// Points searched behind the last nearest one.
    pub search_back: usize,
    /// Points searched ahead of it.
    pub search_ahead: usize,
    /// Cycles of the join tried ahead on the noise-free model ([`Race::join_is_safe`]).
    pub join_horizon: usize,
    /// Least wall distance (lab units, of the line's segments) on the join tried ahead.
    pub join_clearance: f64,
    /// Largest lateral offset at the end of the join tried ahead.
    pub join_offset: f64,
}

impl RaceParams {
    /// The default gains with the wheel power limit `max_power` (the controller's, which slows
    /// down where the estimate is doubtful).
    pub fn at_power(max_power: f64) -> RaceParams {
        RaceParams {
            max_power,
            ..RaceParams::default()
        }
    }
}

impl Default for RaceParams {
    fn default() -> Self {
        RaceParams {
            max_power: 0.15,
            heading_gain: 0.6,
            lateral_gain: 1.0,
            lateral_max: 0.4,
            min_step: 0.05,
            search_back: 5,
            search_ahead: 25,
            join_horizon: 40,
            join_clearance: 0.7,
            join_offset: 0.05,
        }
    }
}

/// The follower: see the module documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct Race {
    line: RacingLine,
    params: RaceParams,
    /// The nearest point last cycle (`None`: find it again inside the robot's cell).
    at: Option<usize>,
    /// The arc length of the robot's foot on the line last cycle.
    s: f64,
}

impl Race {
    /// A follower of `line`, to join it at the robot's cell.
    pub fn new(line: RacingLine, params: RaceParams) -> Race {
        Race {
            line,
            params,
            at: None,
            s: 0.0,
        }
    }

    /// The line followed.
    pub fn line(&self) -> &RacingLine {
        &self.line
    }

    /// Join the line again at the robot's cell (after the robot left it, e.g. to re-centre
    /// after a collision).
    pub fn rejoin(&mut self) {
        self.at = None;
    }

    /// Whether following the line from `estimate` (joining it there) is safe: tried ahead for
    /// [`RaceParams::join_horizon`] cycles on the noise-free model ([`nominal_step`]), the robot
    /// keeps [`RaceParams::join_clearance`] from the loop's wall segments and ends within
    /// [`RaceParams::join_offset`] of the line.
    pub fn join_is_safe(&self, estimate: &Estimate) -> bool {
        let mut trial = self.clone();
        trial.rejoin();
        let mut estimate = *estimate;
        let max = self.params.max_power;
        for _ in 0..self.params.join_horizon {
            let wheels = trial.wheels(&estimate);
            let (pose, outputs) = nominal_step(
                estimate.pose,
                estimate.motor_outputs,
                (wheels.left, wheels.right),
                max,
            );
            (estimate.pose, estimate.motor_outputs) = (pose, outputs);
            if self.line.wall_distance([pose.x, pose.y]) < self.params.join_clearance {
                return false;
            }
        }
        let (_, _, lateral) = trial.place(&estimate);
        lateral.abs() <= self.params.join_offset
    }

    /// Where `estimate` is on the line: the point index nearest it, the arc length of its foot
    /// and its lateral offset (positive left of the line), the follower's place updated
    /// ([`Race::remaining`] and [`Race::line_heading`] read it).
    pub fn place(&mut self, estimate: &Estimate) -> (usize, f64, f64) {
        let pose = estimate.pose;
        let p = [pose.x, pose.y];
        let m = self.line.points().len();
        let back = self.params.search_back;
        let (from, count) = match self.at {
            Some(i) if self.line.is_closed() => (i + m - back, back + self.params.search_ahead),
            Some(i) => (i.saturating_sub(back), back + self.params.search_ahead),
            None => match Cell::containing(p[0], p[1]).and_then(|c| self.line.nearest_in(c, p)) {
                Some(i) => (i, 0),
                None => (0, m - 1),
            },
        };
        let (i, s, lateral) = self.line.project(p, from, count);
        self.at = Some(i);
        self.s = s;
        (i, s, lateral)
    }

    /// The line's heading where the robot was last placed on it (radians).
    pub fn line_heading(&self) -> f64 {
        self.line.heading_at(self.s)
    }

    /// What is left of an open line from where the robot was last placed on it (arc length).
    pub fn remaining(&self) -> f64 {
        self.line.length() - self.s
    }

    /// This cycle's wheel powers (module documentation).
    pub fn wheels(&mut self, estimate: &Estimate) -> Wheels {
        let (_, s0, lateral) = self.place(estimate);
        let params = &self.params;
        let max = params.max_power;
        let (o_r, o_l) = estimate.motor_outputs;
        let v = ((o_r + o_l) / 2.0).max(params.min_step);
        let theta_from = self.line.heading_at(s0 + v / 2.0);
        let kappa_ff = wrap(self.line.heading_at(s0 + 1.5 * v) - theta_from) / v;
        let bend = (params.lateral_gain * lateral).clamp(-params.lateral_max, params.lateral_max);
        let epsilon = wrap(theta_from - bend - estimate.pose.theta);
        let correction = params.heading_gain * epsilon;
        let lin = ((max - correction.abs() / 2.0) / (1.0 + kappa_ff.abs() / 2.0)).max(0.0);
        let rot = (kappa_ff * lin + correction).clamp(-2.0 * max, 2.0 * max);
        let (left, right) = inputs_for(Motion { lin, rot }, estimate.motor_outputs, max);
        Wheels { left, right }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir_model::Pose;
    use crate::racing_line::tests::{route_of, OFFICIAL_C1};

    /// Drives `laps` of the official loop's line on the noise-free model from the start centre
    /// facing East at rest: the largest lateral offset and the cycles per lap after the first.
    fn drive(clearance: f64, laps: usize) -> (f64, Vec<usize>) {
        let line = RacingLine::through(&route_of(OFFICIAL_C1), clearance).expect("a line");
        let mut race = Race::new(line, RaceParams::default());
        let mut pose = Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        };
        let mut outputs = (0.0, 0.0);
        let (mut worst, mut lap_cycles, mut last_lap_start) = (0.0f64, Vec::new(), 0);
        let m = race.line().points().len();
        let mut passed = 0usize;
        let mut last_at = None;
        for cycle in 0..laps * 700 {
            let estimate = Estimate::exact(pose, outputs);
            let wheels = race.wheels(&estimate);
            let (_, _, lateral) = race.place(&estimate);
            if cycle > 30 {
                worst = worst.max(lateral.abs());
            }
            let at = race.at.expect("placed");
            if let Some(last) = last_at {
                passed += (at + m - last) % m;
            }
            last_at = Some(at);
            if passed >= m * (lap_cycles.len() + 1) {
                lap_cycles.push(cycle - last_lap_start);
                last_lap_start = cycle;
                if lap_cycles.len() == laps {
                    break;
                }
            }
            (pose, outputs) = nominal_step(pose, outputs, (wheels.left, wheels.right), 0.15);
        }
        (worst, lap_cycles)
    }

    #[test]
    fn the_official_line_is_lapped_near_its_ideal_time_and_close_to_it() {
        let (worst, laps) = drive(0.75, 3);
        assert_eq!(laps.len(), 3, "{laps:?}");
        // (L + Θ/2) / 0.15 is the ideal; the wheels' lag at the ends of the turns costs a few
        // percent.
        let line = RacingLine::through(&route_of(OFFICIAL_C1), 0.75).expect("a line");
        let ideal = (line.length() + line.turning() / 2.0) / 0.15;
        for &lap in &laps[1..] {
            assert!((lap as f64) < ideal * 1.1, "{lap} cycles, ideal {ideal}");
        }
        assert!(worst < 0.1, "{worst}");
    }

    #[test]
    fn a_join_from_far_off_the_line_near_a_corner_is_refused_and_one_on_it_is_taken() {
        // The failure this guards against: at rest in the cell south of the start, facing
        // East, while the line crosses the start's south-east corner diagonally, 0.55 away.
        let route = route_of("EENWWWSSEN");
        let line = RacingLine::through(&route, 0.75).expect("a line");
        let race = Race::new(line.clone(), RaceParams::default());
        let at = |x: f64, y: f64, theta: f64, speed: f64| {
            Estimate::exact(Pose { x, y, theta }, (speed, speed))
        };
        // On the line, on its heading and at speed: safe.
        let i = line
            .nearest_in(Cell::new(0, 0), [0.0, 0.0])
            .expect("in the start");
        let (p, h) = (line.point(i), line.heading_at(i as f64 * line.spacing()));
        assert!(race.join_is_safe(&at(p[0], p[1], h, 0.15)));
        // At rest on the centre of the cell south of the start, facing East: refused.
        assert!(!race.join_is_safe(&at(0.0, -2.0, 0.0, 0.0)));
    }
}
