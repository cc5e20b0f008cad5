//! Localization without GPS: an extended Kalman filter over x = (X, Y, Θ, o_r, o_l).
//!
//! **Predict** with the motor model of `physics.md` §3, driven by the power the agent sent:
//!
//! ```text
//! o_r' = ½·u_r + ½·o_r          o_l' = ½·u_l + ½·o_l          (noisy gain on each, §3.2)
//! lin  = (o_r' + o_l')/2         rot  = o_r' − o_l'
//! X'   = X + lin·cos Θ           Y'   = Y + lin·sin Θ           Θ' = Θ + rot
//! ```
//!
//! The process noise is the multiplicative motor gain (σ = MotorsNoise % of the output) plus a
//! *command doubt*: over UDP the agent cannot know whether its last command arrived in time, so
//! the applied input may still be the previous one; the variance added is proportional to the
//! squared change of command.
//!
//! **Update** with the compass (z = Θ + noise, rounded to 1°), with IR readings predicted by
//! [`crate::ir_model`] from the believed walls (z = 1/d + noise, rounded to 0.1), and with the
//! bearings of beacons at known points (`physics.md` §8, [`bearing_model`]):
//!
//! ```text
//! h(x) = wrap(atan2(b_y − Y, b_x − X) − Θ)       z = h + noise (BeaconNoise), rounded to 1°
//! ∂h/∂X = (b_y − Y)/ρ²    ∂h/∂Y = −(b_x − X)/ρ²    ∂h/∂Θ = −1       ρ = |b − (X, Y)|
//! ```
//!
//! The measurement vector therefore changes from cycle to cycle with what is seen. Each scalar
//! update is gated by its Mahalanobis distance, so a wrong belief about a wall cannot drag the
//! pose away.
//!
//! Frame: lab units, origin at the start cell's centre, X east, Y north, Θ counter-clockwise from
//! east in radians.
use ciberpath_proto::Params;
use nalgebra::{Matrix5, RowVector5, SMatrix, Vector5};

use crate::ir_model::{IrPrediction, Pose};

/// The filter's tunable constants: the sensor noises of the parameter file
/// ([`FilterParams::from_params`]) and the filter's own constants. The default is the official
/// defaults' noise (`physics.md` §15).
#[derive(Debug, Clone, PartialEq)]
pub struct FilterParams {
    /// σ of the motor gain in percent (`MotorsNoise`, 1.5).
    pub motors_noise_pct: f64,
    /// σ of the compass in degrees (`CompassNoise`, 2), before its 1° rounding.
    pub compass_sigma_deg: f64,
    /// σ of the IR noise on the 1/d scale (`ObstacleNoise`, 0.1), before its 0.1 rounding.
    pub ir_sigma: f64,
    /// σ of the GPS per axis in lab units (`GPSLinNoise`, 0.5), before its 0.1 rounding (which
    /// [`PoseFilter::update_position`] adds, once).
    pub gps_sigma: f64,
    /// σ of the beacon sensor in degrees (`BeaconNoise`, 2), before its 1° rounding.
    pub beacon_sigma_deg: f64,
    /// Half-angle of the beacon sensor's aperture in radians (`BeaconAperture`, π): the noisy
    /// bearing is reported only inside it.
    pub beacon_aperture: f64,
    /// How much a change of command is doubted (fraction of its size as σ).
    pub command_doubt: f64,
    /// Extra σ of the IR model (imperfect geometry), on the 1/d scale.
    pub ir_model_sigma: f64,
    /// Mahalanobis gate (squared) for every scalar update.
    pub gate: f64,
    /// Prior probability that a command did not arrive in time (lost, or late and overwritten),
    /// so that the motors kept the previous input for the cycle ([`super::lost`]); 0 (the
    /// default) weighs no such hypothesis.
    pub command_loss: f64,
    /// The most one reading's squared Mahalanobis distance counts in [`PoseFilter::score`]
    /// ([`SCORE_CAP`] by default; [`BLIND_SCORE_CAP`] without a compass).
    pub score_cap: f64,
}

impl FilterParams {
    /// The filter for a simulator with these parameters: its noises from `MotorsNoise`,
    /// `CompassNoise`, `ObstacleNoise`, `GPSLinNoise` and `BeaconNoise`, the beacon sensor's
    /// `BeaconAperture`, the filter's own constants as by default.
    pub fn from_params(params: &Params) -> FilterParams {
        FilterParams {
            motors_noise_pct: params.motors_noise,
            compass_sigma_deg: params.compass_noise,
            ir_sigma: params.obstacle_noise,
            gps_sigma: params.gps_lin_noise,
            beacon_sigma_deg: params.beacon_noise,
            beacon_aperture: params.beacon_aperture,
            command_doubt: 0.15,
            ir_model_sigma: 0.03,
            gate: 9.0,
            command_loss: 0.0,
            score_cap: SCORE_CAP,
        }
    }
}

impl Default for FilterParams {
    /// [`FilterParams::from_params`] of the official defaults ([`Params::default`]).
    fn default() -> Self {
        FilterParams::from_params(&Params::default())
    }
}

/// The GPS rounds each coordinate to 0.1 (`physics.md` §9): a uniform error of variance q²/12.
const GPS_ROUNDING: f64 = 0.1;

/// The filter.
#[derive(Debug, Clone)]
pub struct PoseFilter {
    x: Vector5<f64>,
    p: Matrix5<f64>,
    last_command: (f64, f64),
    params: FilterParams,
    compass_rejections: u32,
    beacon_rejections: u32,
    /// By IR sensor, its readings in a row of a known wall that failed the gate showing an
    /// obstacle nearer than the believed walls put it ([`PoseFilter::update_ir_or_doubt_position`]).
    near_rejections: [u32; 4],
    /// The log-likelihood of the scalar readings since [`PoseFilter::reset_score`], each
    /// innovation's squared Mahalanobis distance capped at [`FilterParams::score_cap`] (a score
    /// to compare hypotheses that saw the same readings, [`super::lost`]).
    score: f64,
    /// By IR sensor, what its reading of the current cycle took from [`PoseFilter::score`]
    /// (`None`: the filter had no prediction of it to score), so that hypotheses are compared
    /// on the readings they all predict ([`PoseFilter::forget_ir_term`]).
    ir_terms: [Option<f64>; 4],
}

/// The most one reading's squared Mahalanobis distance counts in [`PoseFilter::score`] by
/// default ([`FilterParams::score_cap`]): one outlier does not decide between two hypotheses
/// alone.
pub const SCORE_CAP: f64 = 16.0;
/// [`FilterParams::score_cap`] without a compass (C5). There the heading has only the walls and
/// the beacons, and one sensor's readings often fail the gate cycle after cycle while the
/// position is moved to explain them ([`PoseFilter::update_ir_or_doubt_position`]): at
/// [`SCORE_CAP`] an alternative that happened to explain two such readings of one sensor led by
/// 16, and on gen-c5-s10-032 at noise seed 1 one 23° and 0.4 off took over that way, even
/// compared on the common readings ([`super::lost`]). Measured with C5's weighing
/// ([`super::lost::BLIND_LOSSY_LINK`]) over 3455 C5 runs without faults (the official lab × 5,
/// the 150 generated labs of seed 1 and 3300 not tuned on): at 4, the same runs succeed as with
/// the filter alone and 6 change at all; at 16, without the common readings, 17 more of the
/// 3300 failed.
pub const BLIND_SCORE_CAP: f64 = 4.0;

/// Consecutive compass rejections after which the heading's variance is inflated.
const COMPASS_REJECTIONS_TO_DOUBT: u32 = 3;
/// Consecutive beacon bearings rejected after which the heading's variance is inflated
/// ([`PoseFilter::update_beacon`]).
pub const BEACON_REJECTIONS_TO_DOUBT: u32 = 3;
/// Consecutive IR readings of one sensor rejected with an obstacle nearer than the known walls
/// after which the position's variance is widened along the reading
/// ([`PoseFilter::update_ir_or_doubt_position`]).
pub const NEAR_REJECTIONS_TO_DOUBT: u32 = 3;
/// The largest position error (lab units) [`PoseFilter::update_ir_or_doubt_position`] admits:
/// a reading that would need more is taken for something else than a drift (a wall mapped
/// wrong, a reflection off a wall's end the model does not hold).
pub const NEAR_SHIFT_MAX: f64 = 0.5;
/// The largest position shift (lab units) a reading *farther* than the known walls may ask of
/// a filter without a compass to be fused ([`PoseFilter::update_ir_or_doubt_position`]).
pub const FAR_SHIFT_MAX: f64 = 0.25;

/// Indices into the state.
const X: usize = 0;
const Y: usize = 1;
const THETA: usize = 2;
const O_R: usize = 3;
const O_L: usize = 4;

/// The shift of the position (lab units, along the position part of the distance's gradient)
/// that would make `prediction`'s distance the one `reading` shows, positive towards the wall
/// (a reading nearer than predicted), and that part's squared norm. Not finite for a reading of
/// 0 or a gradient with no position part.
fn shift_asked(reading: f64, prediction: &IrPrediction) -> (f64, f64) {
    let g = prediction.grad;
    let norm2 = g[0] * g[0] + g[1] * g[1];
    ((prediction.d - 1.0 / reading) / norm2.sqrt(), norm2)
}

/// The measurement row of an IR reading on the 1/d scale: `prediction`'s gradient of the
/// reading in x, y and Θ.
fn ir_row(prediction: &IrPrediction) -> RowVector5<f64> {
    let g = prediction.reading_grad();
    RowVector5::new(g[0], g[1], g[2], 0.0, 0.0)
}

/// Wraps an angle into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let mut a = a.rem_euclid(std::f64::consts::TAU);
    if a > std::f64::consts::PI {
        a -= std::f64::consts::TAU;
    }
    a
}

/// The noise-free motion model f(x, u): the next state.
pub fn motion_model(x: &Vector5<f64>, u_r: f64, u_l: f64) -> Vector5<f64> {
    let o_r = 0.5 * u_r + 0.5 * x[O_R];
    let o_l = 0.5 * u_l + 0.5 * x[O_L];
    let lin = (o_r + o_l) / 2.0;
    let rot = o_r - o_l;
    let (s, c) = x[THETA].sin_cos();
    Vector5::new(x[X] + lin * c, x[Y] + lin * s, x[THETA] + rot, o_r, o_l)
}

/// ∂f/∂x of [`motion_model`].
pub fn motion_jacobian(x: &Vector5<f64>, u_r: f64, u_l: f64) -> Matrix5<f64> {
    let o_r = 0.5 * u_r + 0.5 * x[O_R];
    let o_l = 0.5 * u_l + 0.5 * x[O_L];
    let lin = (o_r + o_l) / 2.0;
    let (s, c) = x[THETA].sin_cos();
    let mut f = Matrix5::identity();
    f[(X, THETA)] = -lin * s;
    f[(X, O_R)] = 0.25 * c;
    f[(X, O_L)] = 0.25 * c;
    f[(Y, THETA)] = lin * c;
    f[(Y, O_R)] = 0.25 * s;
    f[(Y, O_L)] = 0.25 * s;
    f[(THETA, O_R)] = 0.5;
    f[(THETA, O_L)] = -0.5;
    f[(O_R, O_R)] = 0.5;
    f[(O_L, O_L)] = 0.5;
    f
}

/// The bearing of a beacon at `beacon` (agent frame) seen from the state `x`, relative to the
/// heading: h(x) of the module documentation, wrapped into (−π, π], and its row Jacobian ∂h/∂x.
/// `None` when the beacon is at the robot's centre (the bearing is undefined there).
pub fn bearing_model(x: &Vector5<f64>, beacon: (f64, f64)) -> Option<(f64, RowVector5<f64>)> {
    let (dx, dy) = (beacon.0 - x[X], beacon.1 - x[Y]);
    let rho_sq = dx * dx + dy * dy;
    if rho_sq == 0.0 {
        return None;
    }
    let h = wrap(dy.atan2(dx) - x[THETA]);
    Some((
        h,
        RowVector5::new(dy / rho_sq, -dx / rho_sq, -1.0, 0.0, 0.0),
    ))
}

/// ∂f/∂(o_r', o_l'): how noise on the new motor outputs enters the state.
fn noise_jacobian(x: &Vector5<f64>) -> SMatrix<f64, 5, 2> {
    let (s, c) = x[THETA].sin_cos();
    SMatrix::<f64, 5, 2>::from_row_slice(&[
        0.5 * c,
        0.5 * c, //
        0.5 * s,
        0.5 * s, //
        1.0,
        -1.0, //
        1.0,
        0.0, //
        0.0,
        1.0,
    ])
}

impl PoseFilter {
    /// A filter at `start`, motors at rest, with initial standard deviations for position and
    /// heading.
    pub fn new(start: Pose, sigma_xy: f64, sigma_theta: f64, params: FilterParams) -> PoseFilter {
        let x = Vector5::new(start.x, start.y, start.theta, 0.0, 0.0);
        let p = Matrix5::from_diagonal(&Vector5::new(
            sigma_xy * sigma_xy,
            sigma_xy * sigma_xy,
            sigma_theta * sigma_theta,
            1e-10,
            1e-10,
        ));
        PoseFilter {
            x,
            p,
            last_command: (0.0, 0.0),
            params,
            compass_rejections: 0,
            beacon_rejections: 0,
            near_rejections: [0; 4],
            score: 0.0,
            ir_terms: [None; 4],
        }
    }

    /// The input the filter takes the motors to have had in the last predicted cycle.
    pub fn last_command(&self) -> (f64, f64) {
        self.last_command
    }

    /// −½ Σ min(d², [`FilterParams::score_cap`]) over the scalar readings since the last
    /// [`PoseFilter::reset_score`], d the Mahalanobis distance of each innovation.
    pub fn score(&self) -> f64 {
        self.score
    }

    /// Starts [`PoseFilter::score`] again from 0.
    pub fn reset_score(&mut self) {
        self.score = 0.0;
    }

    /// Runs `update`, the update by the IR sensor `sensor`'s reading of this cycle, and keeps
    /// what it took from [`PoseFilter::score`] as that sensor's term until
    /// [`PoseFilter::forget_ir_term`] or [`PoseFilter::keep_ir_terms`].
    pub fn with_ir_term<T>(
        &mut self,
        sensor: usize,
        update: impl FnOnce(&mut PoseFilter) -> T,
    ) -> T {
        let before = self.score;
        let result = update(self);
        self.ir_terms[sensor] = Some(self.score - before);
        result
    }

    /// Whether IR sensor `sensor`'s reading of this cycle was scored ([`PoseFilter::with_ir_term`]).
    pub fn has_ir_term(&self, sensor: usize) -> bool {
        self.ir_terms[sensor].is_some()
    }

    /// Takes IR sensor `sensor`'s reading of this cycle back out of [`PoseFilter::score`]: a
    /// hypothesis that predicted a reading another did not must not be judged by it (the other
    /// would gain by having left it out).
    pub fn forget_ir_term(&mut self, sensor: usize) {
        if let Some(term) = self.ir_terms[sensor].take() {
            self.score -= term;
        }
    }

    /// Keeps this cycle's IR terms in [`PoseFilter::score`] and clears them.
    pub fn keep_ir_terms(&mut self) {
        self.ir_terms = [None; 4];
    }

    /// The estimated pose (Θ wrapped).
    pub fn pose(&self) -> Pose {
        Pose {
            x: self.x[X],
            y: self.x[Y],
            theta: wrap(self.x[THETA]),
        }
    }

    /// The estimated motor outputs (o_r, o_l).
    pub fn motor_outputs(&self) -> (f64, f64) {
        (self.x[O_R], self.x[O_L])
    }

    /// Standard deviations of (X, Y, Θ).
    pub fn sigmas(&self) -> [f64; 3] {
        [
            self.p[(X, X)].sqrt(),
            self.p[(Y, Y)].sqrt(),
            self.p[(THETA, THETA)].sqrt(),
        ]
    }

    /// Standard deviation of the position across the heading (the lateral direction).
    pub fn sigma_across(&self) -> f64 {
        let (s, c) = self.x[THETA].sin_cos();
        let (nx, ny) = (-s, c);
        let var =
            nx * nx * self.p[(X, X)] + 2.0 * nx * ny * self.p[(X, Y)] + ny * ny * self.p[(Y, Y)];
        var.max(0.0).sqrt()
    }

    /// One cycle of motion with the commands (already clamped to ±0.15) that were sent for it.
    /// `collided`: the simulator cancelled the translation (physics.md §4), keep X, Y.
    pub fn predict(&mut self, u_r: f64, u_l: f64, collided: bool) {
        let f = motion_jacobian(&self.x, u_r, u_l);
        let mut x_pred = motion_model(&self.x, u_r, u_l);
        let g = noise_jacobian(&self.x);
        let gain_sigma = self.params.motors_noise_pct / 100.0;
        let doubt = self.params.command_doubt;
        let (prev_r, prev_l) = self.last_command;
        let var_r = (gain_sigma * x_pred[O_R]).powi(2) + (doubt * 0.5 * (u_r - prev_r)).powi(2);
        let var_l = (gain_sigma * x_pred[O_L]).powi(2) + (doubt * 0.5 * (u_l - prev_l)).powi(2);
        let q = g * nalgebra::Matrix2::new(var_r, 0.0, 0.0, var_l) * g.transpose();
        let mut p_pred = f * self.p * f.transpose() + q;
        if collided {
            x_pred[X] = self.x[X];
            x_pred[Y] = self.x[Y];
            p_pred[(X, X)] += 0.01;
            p_pred[(Y, Y)] += 0.01;
        }
        self.x = x_pred;
        self.p = p_pred;
        self.last_command = (u_r, u_l);
    }

    /// A scalar update z ≈ h(x) with row Jacobian `h_row` and variance `r`; `innovation` is
    /// z − h(x) (already wrapped for angles). Returns whether it passed the gate.
    fn update_scalar(&mut self, innovation: f64, h_row: RowVector5<f64>, r: f64) -> bool {
        let s = self.count(innovation, h_row, r);
        if innovation * innovation / s > self.params.gate {
            return false;
        }
        let k = self.p * h_row.transpose() / s;
        self.x += k * innovation;
        let i_kh = Matrix5::identity() - k * h_row;
        // Joseph form keeps P symmetric and positive.
        self.p = i_kh * self.p * i_kh.transpose() + k * k.transpose() * r;
        true
    }

    /// Counts a scalar reading in [`PoseFilter::score`] (its squared Mahalanobis distance capped
    /// at [`FilterParams::score_cap`]); returns its innovation variance.
    fn count(&mut self, innovation: f64, h_row: RowVector5<f64>, r: f64) -> f64 {
        let s = (h_row * self.p * h_row.transpose())[(0, 0)] + r;
        self.score -= 0.5 * (innovation * innovation / s).min(self.params.score_cap);
        s
    }

    /// [`PoseFilter::update_scalar`] for a reading already counted in [`PoseFilter::score`] (a
    /// second try after a variance was widened for it): one reading, one term.
    fn update_scalar_counted(&mut self, innovation: f64, h_row: RowVector5<f64>, r: f64) -> bool {
        let score = self.score;
        let passed = self.update_scalar(innovation, h_row, r);
        self.score = score;
        passed
    }

    /// Compass update with a reading in whole degrees.
    pub fn update_compass(&mut self, compass_deg: f64) -> bool {
        let sigma = self.params.compass_sigma_deg.to_radians();
        let rounding = 1f64.to_radians();
        let r = sigma * sigma + rounding * rounding / 12.0;
        let innovation = wrap(compass_deg.to_radians() - self.x[THETA]);
        let h = RowVector5::new(0.0, 0.0, 1.0, 0.0, 0.0);
        // The compass is an absolute sensor with no association to get wrong: when it keeps
        // disagreeing, the filter's heading is what is wrong (e.g. the robot turned against a
        // wall). Admit the doubt instead of locking the heading out for good.
        let mut rejections = self.compass_rejections;
        let passed = self.update_or_doubt_heading(
            innovation,
            h,
            r,
            &mut rejections,
            COMPASS_REJECTIONS_TO_DOUBT,
        );
        self.compass_rejections = rejections;
        passed
    }

    /// [`PoseFilter::update_scalar`] for a sensor with no association to get wrong (the compass,
    /// the bearing of a beacon at a known point): `rejections` counts its consecutive readings
    /// that failed the gate; at `limit` the heading's variance grows by the innovation² and the
    /// reading is fused after all, so that a heading gone wrong (a turn against a wall, a lost
    /// command) is not locked out for good.
    fn update_or_doubt_heading(
        &mut self,
        innovation: f64,
        h: RowVector5<f64>,
        r: f64,
        rejections: &mut u32,
        limit: u32,
    ) -> bool {
        if self.update_scalar(innovation, h, r) {
            *rejections = 0;
            return true;
        }
        *rejections += 1;
        if *rejections >= limit {
            self.p[(THETA, THETA)] += innovation * innovation;
            *rejections = 0;
            return self.update_scalar_counted(innovation, h, r);
        }
        false
    }

    /// Position update from an absolute fix (the GPS minus its offset): the variance per axis
    /// is [`FilterParams::gps_sigma`]² plus the 0.1 rounding's q²/12.
    pub fn update_position(&mut self, x: f64, y: f64) -> [bool; 2] {
        let sigma = self.params.gps_sigma;
        let r = sigma * sigma + GPS_ROUNDING * GPS_ROUNDING / 12.0;
        let hx = RowVector5::new(1.0, 0.0, 0.0, 0.0, 0.0);
        let hy = RowVector5::new(0.0, 1.0, 0.0, 0.0, 0.0);
        let ax = self.update_scalar(x - self.x[X], hx, r);
        let ay = self.update_scalar(y - self.x[Y], hy, r);
        [ax, ay]
    }

    /// IR update: `reading` as sent, `prediction` the expected distance at the current estimate.
    pub fn update_ir(&mut self, reading: f64, prediction: &IrPrediction) -> bool {
        let r = self.ir_variance();
        self.update_scalar(reading - prediction.reading(), ir_row(prediction), r)
    }

    /// [`PoseFilter::update_ir`] for a filter whose heading has no other source than the walls
    /// (no compass): `sensor` is the reading's IR sensor. When [`NEAR_REJECTIONS_TO_DOUBT`] of
    /// its readings in a row fail the gate, each showing an obstacle *nearer* than the known
    /// walls put the nearest one, the estimate has drifted towards the open side. Only the pose
    /// can explain that reading: an unknown wall that could be nearer leaves the reading
    /// unpredicted, and a wall wrongly held Closed would read *farther*. The position's
    /// variance then grows along the reading's gradient by the shift that reading asks (on the
    /// distance scale, where a reading this far off is still linear), and the reading is fused
    /// as a distance. A shift over [`NEAR_SHIFT_MAX`] is not admitted. Without it the filter
    /// stays sure of a drifted pose while the robot closes on a wall: on gen-c5-s13-042 at
    /// noise seed 1, 4° of heading out after a turn put the estimate 0.3 off across a corridor
    /// in 20 cycles, the −60° sensor read 3.2 to 5.8 against 2.2 predicted and was rejected
    /// every cycle, and a wall was mapped wrong.
    ///
    /// The other way round, a reading *farther* than the known walls put the nearest one by
    /// more than [`FAR_SHIFT_MAX`] of position is not fused, however wide the variance: a wall
    /// held Closed may be missing there, or the cone pass by its end. After a drive with few
    /// walls in reach the gate is wide, and such readings, fused on the 1/d scale, moved the
    /// estimate the wrong way: on gen-c5-s23-042 at noise seed 2 a side sensor read 0.5 against
    /// 2.15 predicted (the wall beside the robot open, the map holding it Closed), the estimate
    /// moved 0.32 across and 5° in one cycle, and the run failed with 92 collisions.
    pub fn update_ir_or_doubt_position(
        &mut self,
        reading: f64,
        prediction: &IrPrediction,
        sensor: usize,
    ) -> bool {
        let (shift, norm2) = shift_asked(reading, prediction);
        if reading < prediction.reading() && (!shift.is_finite() || -shift >= FAR_SHIFT_MAX) {
            // Left out, but scored as a rejected reading: a hypothesis must not gain by the
            // readings it leaves out ([`super::lost`]).
            let r = self.ir_variance();
            self.count(reading - prediction.reading(), ir_row(prediction), r);
            self.near_rejections[sensor] = 0;
            return false;
        }
        if self.update_ir(reading, prediction) {
            self.near_rejections[sensor] = 0;
            return true;
        }
        if reading <= prediction.reading() {
            self.near_rejections[sensor] = 0;
            return false;
        }
        self.near_rejections[sensor] += 1;
        if self.near_rejections[sensor] < NEAR_REJECTIONS_TO_DOUBT {
            return false;
        }
        self.near_rejections[sensor] = 0;
        if !shift.is_finite() || shift >= NEAR_SHIFT_MAX {
            return false;
        }
        // Variance shift² along the unit vector of the gradient's position part.
        let g = prediction.grad;
        let scale = shift * shift / norm2;
        self.p[(X, X)] += scale * g[0] * g[0];
        self.p[(X, Y)] += scale * g[0] * g[1];
        self.p[(Y, X)] += scale * g[0] * g[1];
        self.p[(Y, Y)] += scale * g[1] * g[1];
        let h = RowVector5::new(g[0], g[1], g[2], 0.0, 0.0);
        // The reading's σ on the 1/d scale, taken to the distance scale at the reading.
        let measured = 1.0 / reading;
        let r = self.ir_variance() * measured.powi(4);
        self.update_scalar_counted(measured - prediction.d, h, r)
    }

    /// The variance of an IR reading on the 1/d scale: the noise, the 0.1 rounding's q²/12 and
    /// the model's own doubt.
    fn ir_variance(&self) -> f64 {
        self.params.ir_sigma.powi(2) + 0.01 / 12.0 + self.params.ir_model_sigma.powi(2)
    }

    /// [`PoseFilter::update_ir`] with the model in doubt by `doubt` more (σ on the 1/d scale):
    /// a prediction between two placements of a wall.
    pub fn update_ir_doubtful(
        &mut self,
        reading: f64,
        prediction: &IrPrediction,
        doubt: f64,
    ) -> bool {
        let r = self.ir_variance() + doubt * doubt;
        self.update_scalar(reading - prediction.reading(), ir_row(prediction), r)
    }

    /// Beacon update with a reading in whole degrees (relative to the heading, positive to the
    /// left) of a beacon at `beacon` (agent frame): [`bearing_model`], with the variance
    /// [`FilterParams::beacon_sigma_deg`]² plus the 1° rounding's q²/12. `false` when the
    /// beacon is at the estimate's centre or the reading fails the gate. Without a compass the
    /// bearings are what holds the heading: after [`BEACON_REJECTIONS_TO_DOUBT`] bearings in a
    /// row fail the gate (over UDP a lost or late command at the start of a turn puts the
    /// heading out by a whole cycle's rotation, up to 17°, and the IR readings are then gated
    /// out too), the heading's variance is inflated as for the compass.
    pub fn update_beacon(&mut self, bearing_deg: f64, beacon: (f64, f64)) -> bool {
        let Some((h, h_row)) = bearing_model(&self.x, beacon) else {
            return false;
        };
        let sigma = self.params.beacon_sigma_deg.to_radians();
        let rounding = 1f64.to_radians();
        let r = sigma * sigma + rounding * rounding / 12.0;
        let mut rejections = self.beacon_rejections;
        let passed = self.update_or_doubt_heading(
            wrap(bearing_deg.to_radians() - h),
            h_row,
            r,
            &mut rejections,
            BEACON_REJECTIONS_TO_DOUBT,
        );
        self.beacon_rejections = rejections;
        passed
    }

    /// Sets the heading (e.g. from the first compass reading) keeping the rest.
    pub fn set_heading(&mut self, theta: f64, sigma_theta: f64) {
        self.x[THETA] = theta;
        for i in 0..5 {
            self.p[(THETA, i)] = 0.0;
            self.p[(i, THETA)] = 0.0;
        }
        self.p[(THETA, THETA)] = sigma_theta * sigma_theta;
    }

    /// Brings Θ back into (−π, π] (the filter state itself may wind up).
    pub fn normalise(&mut self) {
        self.x[THETA] = wrap(self.x[THETA]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_noises_come_from_the_parameter_file_and_the_defaults_are_the_officials() {
        let mut params = Params::default();
        assert_eq!(
            FilterParams::default(),
            FilterParams {
                motors_noise_pct: 1.5,
                compass_sigma_deg: 2.0,
                ir_sigma: 0.1,
                gps_sigma: 0.5,
                beacon_sigma_deg: 2.0,
                beacon_aperture: std::f64::consts::PI,
                command_doubt: 0.15,
                ir_model_sigma: 0.03,
                gate: 9.0,
                command_loss: 0.0,
                score_cap: SCORE_CAP,
            }
        );
        params.compass_noise = 5.0;
        params.motors_noise = 3.0;
        params.obstacle_noise = 0.2;
        params.gps_lin_noise = 0.0;
        params.beacon_noise = 4.0;
        params.beacon_aperture = 1.25;
        let f = FilterParams::from_params(&params);
        assert_eq!(
            (
                f.compass_sigma_deg,
                f.motors_noise_pct,
                f.ir_sigma,
                f.gps_sigma
            ),
            (5.0, 3.0, 0.2, 0.0)
        );
        assert_eq!((f.beacon_sigma_deg, f.beacon_aperture), (4.0, 1.25));
        assert_eq!((f.command_doubt, f.gate), (0.15, 9.0));
    }

    #[test]
    fn a_gps_fix_counts_the_rounding_once() {
        // Noise-free GPS: the variance of a fix is the rounding's alone, q²/12 with q = 0.1.
        // With P = diag(1) on X, the gain is 1 / (1 + r): the update moves X by exactly that.
        let params = FilterParams {
            gps_sigma: 0.0,
            gate: f64::INFINITY,
            ..FilterParams::default()
        };
        let start = Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        };
        let mut f = PoseFilter::new(start, 1.0, 0.1, params);
        f.update_position(1.0, 0.0);
        let r = 0.01 / 12.0;
        assert!(
            (f.pose().x - 1.0 / (1.0 + r)).abs() < 1e-12,
            "{:?}",
            f.pose()
        );
    }

    #[test]
    fn motion_jacobian_matches_finite_differences() {
        let eps = 1e-7;
        for &(theta, o_r, o_l, u_r, u_l) in &[
            (0.3, 0.1, 0.05, 0.15, -0.02),
            (-2.0, -0.04, 0.12, 0.0, 0.15),
            (3.1, 0.15, 0.15, 0.15, 0.15),
        ] {
            let x = Vector5::new(1.0, -2.0, theta, o_r, o_l);
            let f = motion_jacobian(&x, u_r, u_l);
            for j in 0..5 {
                let mut plus = x;
                let mut minus = x;
                plus[j] += eps;
                minus[j] -= eps;
                let column =
                    (motion_model(&plus, u_r, u_l) - motion_model(&minus, u_r, u_l)) / (2.0 * eps);
                for i in 0..5 {
                    assert!(
                        (column[i] - f[(i, j)]).abs() < 1e-7,
                        "∂f{i}/∂x{j}: fd {} vs {}",
                        column[i],
                        f[(i, j)]
                    );
                }
            }
        }
    }

    #[test]
    fn prediction_follows_the_simulators_motor_filter_exactly_without_noise() {
        // physics.md §3.2: a step input a gives outputs a(1 − 0.5^k).
        let mut filter = PoseFilter::new(
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            0.0,
            0.0,
            FilterParams::default(),
        );
        let mut x_true = 0.0;
        let mut out = 0.0;
        for _ in 0..10 {
            out = 0.5 * 0.1 + 0.5 * out;
            x_true += out;
            filter.predict(0.1, 0.1, false);
        }
        assert!((filter.pose().x - x_true).abs() < 1e-12);
        assert!(filter.pose().y.abs() < 1e-12);
        assert!((filter.motor_outputs().0 - out).abs() < 1e-15);
    }

    #[test]
    fn compass_updates_pull_the_heading_and_shrink_its_variance() {
        let mut filter = PoseFilter::new(
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            0.01,
            0.2,
            FilterParams::default(),
        );
        let before = filter.sigmas()[2];
        for _ in 0..20 {
            assert!(filter.update_compass(5.0));
        }
        assert!((filter.pose().theta - 5f64.to_radians()).abs() < 0.01);
        assert!(filter.sigmas()[2] < before / 3.0);
        // Wrap-around: a reading of −179° with the estimate at +179° is a 2° innovation.
        let mut filter = PoseFilter::new(
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 179f64.to_radians(),
            },
            0.01,
            0.05,
            FilterParams::default(),
        );
        assert!(filter.update_compass(-179.0));
        assert!(filter.pose().theta.abs() > 3.0, "stays near ±π");
    }

    #[test]
    fn an_ir_reading_corrects_the_position_along_the_wall_normal() {
        use crate::ir_model::{predict, Face, Scene};
        let scene = Scene {
            faces: vec![Face::Vertical {
                x: 0.9,
                y0: -1.0,
                y1: 1.0,
            }],
            ..Scene::default()
        };
        // Truth: x = 0.1 → the front sensor is 0.3 from the wall: reading 3.33.
        let mut filter = PoseFilter::new(
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            0.1,
            0.01,
            FilterParams::default(),
        );
        for _ in 0..10 {
            let prediction = predict(&scene, filter.pose(), 0.0).expect("sees the wall");
            filter.update_ir(3.3, &prediction);
        }
        assert!(
            (filter.pose().x - (0.9 - 0.5 - 1.0 / 3.3)).abs() < 0.01,
            "{:?}",
            filter.pose()
        );
    }

    /// A filter at the origin facing East, with these σ of position and heading.
    fn at_origin(sigma_xy: f64, sigma_theta: f64) -> PoseFilter {
        PoseFilter::new(
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            sigma_xy,
            sigma_theta,
            FilterParams::default(),
        )
    }

    /// A filter sure of the corridor's centre line, facing East, beside a wall along
    /// y = `wall`, and the left sensor's (+60°) reading from the robot `off` across (lab
    /// units), rounded to 0.1 as the simulator sends it.
    fn beside_a_wall(wall: f64, off: f64) -> (PoseFilter, crate::ir_model::Scene, f64) {
        use crate::ir_model::{predict, Face, Scene};
        let scene = Scene {
            faces: vec![Face::Horizontal {
                y: wall,
                x0: -4.0,
                x1: 4.0,
            }],
            ..Scene::default()
        };
        let truth = Pose {
            x: 0.0,
            y: off,
            theta: 0.0,
        };
        let reading = predict(&scene, truth, LEFT)
            .expect("sees the wall")
            .reading();
        let filter = at_origin(0.01, 0.001);
        (filter, scene, (reading * 10.0).round() / 10.0)
    }

    const LEFT: f64 = std::f64::consts::FRAC_PI_3;

    /// Feeds `reading` `n` times; what each update returned.
    fn feed(
        filter: &mut PoseFilter,
        scene: &crate::ir_model::Scene,
        reading: f64,
        n: usize,
    ) -> Vec<bool> {
        (0..n)
            .map(|_| {
                let prediction =
                    crate::ir_model::predict(scene, filter.pose(), LEFT).expect("sees the wall");
                filter.update_ir_or_doubt_position(reading, &prediction, 1)
            })
            .collect()
    }

    #[test]
    fn readings_that_keep_showing_a_wall_nearer_than_believed_move_the_position_in_the_end() {
        // 0.3 nearer the wall: 4.2 read against 2.1 predicted, far outside the gate.
        let (mut filter, scene, reading) = beside_a_wall(0.9, 0.3);
        let accepted = feed(
            &mut filter,
            &scene,
            reading,
            NEAR_REJECTIONS_TO_DOUBT as usize,
        );
        let last = accepted.len() - 1;
        assert!(accepted[..last].iter().all(|a| !a), "{accepted:?}");
        assert!(accepted[last], "the last of the run is fused: {accepted:?}");
        let pose = filter.pose();
        assert!((pose.y - 0.3).abs() < 0.05, "{pose:?}");
        assert!(pose.x.abs() < 0.05 && pose.theta.abs() < 0.01, "{pose:?}");
    }

    #[test]
    fn readings_of_a_wall_farther_than_believed_never_move_the_position() {
        // 0.3 away from the wall: the wall may be wrong (held Closed where it is open), so a
        // run of farther readings proves nothing about the pose.
        let (mut filter, scene, reading) = beside_a_wall(0.9, -0.3);
        let accepted = feed(&mut filter, &scene, reading, 10);
        assert!(accepted.iter().all(|a| !a), "{accepted:?}");
        assert_eq!(filter.pose().y, 0.0);
    }

    #[test]
    fn a_reading_that_needs_a_larger_shift_than_admitted_never_moves_the_position() {
        // A wall 1.5 across, the robot 0.6 nearer it than believed.
        let (mut filter, scene, reading) = beside_a_wall(1.5, 0.6);
        let accepted = feed(&mut filter, &scene, reading, 10);
        assert!(accepted.iter().all(|a| !a), "{accepted:?}");
        assert_eq!(filter.pose().y, 0.0);
    }

    #[test]
    fn a_reading_far_farther_than_the_wall_is_not_fused_however_wide_the_variance() {
        // The estimate 0.3 unsure across: the gate alone would take both readings below.
        let wide = || at_origin(0.3, 0.001);
        // 0.3 farther from the wall than believed: the wall may be missing there.
        let (_, scene, far) = beside_a_wall(0.9, -0.3);
        let mut filter = wide();
        assert_eq!(feed(&mut filter, &scene, far, 1), [false]);
        assert_eq!(filter.pose().y, 0.0);
        // 0.1 farther: fused.
        let (_, _, near_enough) = beside_a_wall(0.9, -0.1);
        let mut filter = wide();
        assert_eq!(feed(&mut filter, &scene, near_enough, 1), [true]);
        assert!(filter.pose().y < -0.05, "{:?}", filter.pose());
    }

    #[test]
    fn every_reading_counts_once_in_the_score_fused_or_left_out() {
        // A reading far farther than the wall is left out, but counts as the plain IR update
        // would have counted it: a hypothesis must not gain by the readings it leaves out
        // (super::lost).
        let (_, scene, far) = beside_a_wall(0.9, -0.3);
        let mut filter = at_origin(0.3, 0.001);
        let mut plain = filter.clone();
        let prediction = crate::ir_model::predict(&scene, filter.pose(), LEFT).expect("sees it");
        assert!(plain.update_ir(far, &prediction), "the gate alone takes it");
        assert_eq!(feed(&mut filter, &scene, far, 1), [false]);
        assert_eq!(filter.pose().y, 0.0);
        assert!(filter.score() < 0.0);
        assert_eq!(filter.score(), plain.score());
        // A run of near readings, each far outside the gate (the cap each): the last, fused
        // once its doubt is admitted, counts once, as the rejected ones did.
        let (mut filter, scene, near) = beside_a_wall(0.9, 0.3);
        let accepted = feed(&mut filter, &scene, near, NEAR_REJECTIONS_TO_DOUBT as usize);
        assert!(
            *accepted.last().expect("a run") && !accepted[0],
            "{accepted:?}"
        );
        let cap = filter.params.score_cap;
        let run = f64::from(NEAR_REJECTIONS_TO_DOUBT);
        assert_eq!(filter.score(), -0.5 * cap * run);
        // The cap is the parameter's: without a compass, lower.
        let (mut blind, _, _) = beside_a_wall(0.9, 0.3);
        blind.params.score_cap = BLIND_SCORE_CAP;
        feed(&mut blind, &scene, near, NEAR_REJECTIONS_TO_DOUBT as usize);
        assert_eq!(blind.score(), -0.5 * BLIND_SCORE_CAP * run);
    }

    #[test]
    fn a_run_of_near_readings_broken_by_a_fused_one_starts_again() {
        let (mut filter, scene, near) = beside_a_wall(0.9, 0.3);
        let (_, _, centred) = beside_a_wall(0.9, 0.0);
        let mut accepted = feed(&mut filter, &scene, near, 2);
        accepted.extend(feed(&mut filter, &scene, centred, 1));
        accepted.extend(feed(&mut filter, &scene, near, 2));
        assert_eq!(accepted, [false, false, true, false, false]);
        assert!(filter.pose().y.abs() < 0.02, "{:?}", filter.pose());
    }

    #[test]
    fn a_compass_that_keeps_disagreeing_is_believed_in_the_end() {
        let mut filter = at_origin(0.01, 0.001);
        let accepted: Vec<bool> = (0..6).map(|_| filter.update_compass(20.0)).collect();
        assert!(!accepted[0], "one reading far off is an outlier");
        assert!(accepted.iter().any(|a| *a));
        assert!(
            (filter.pose().theta - 20f64.to_radians()).abs() < 0.05,
            "{:?}",
            filter.pose()
        );
    }

    #[test]
    fn an_outlier_is_rejected_by_the_gate() {
        let mut filter = PoseFilter::new(
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            0.01,
            0.01,
            FilterParams::default(),
        );
        assert!(!filter.update_compass(90.0));
        assert!(filter.pose().theta.abs() < 1e-12);
    }

    #[test]
    fn bearing_jacobian_matches_finite_differences() {
        let eps = 1e-7;
        for &(x, y, theta, beacon) in &[
            (1.0, -2.0, 0.3, (0.0, 0.0)),
            (-3.5, 0.4, -2.0, (2.0, 4.0)),
            // The bearing near ±π: the finite difference wraps like h does.
            (2.0, 0.1, 0.0, (0.0, 0.0)),
        ] {
            let state = Vector5::new(x, y, theta, 0.05, 0.1);
            let (_, h_row) = bearing_model(&state, beacon).expect("apart");
            for j in 0..5 {
                let mut plus = state;
                let mut minus = state;
                plus[j] += eps;
                minus[j] -= eps;
                let h = |s: &Vector5<f64>| bearing_model(s, beacon).expect("apart").0;
                let fd = wrap(h(&plus) - h(&minus)) / (2.0 * eps);
                assert!(
                    (fd - h_row[j]).abs() < 1e-6,
                    "∂h/∂x{j}: fd {fd} vs {}",
                    h_row[j]
                );
            }
        }
        let at_beacon = Vector5::new(2.0, 4.0, 0.0, 0.0, 0.0);
        assert!(bearing_model(&at_beacon, (2.0, 4.0)).is_none());
    }

    #[test]
    fn beacon_bearings_pull_the_heading_and_are_gated() {
        // The robot 4 units east of the beacon, truly facing 90°: the beacon is 90° to its left.
        // The estimate faces 93°, so the bearing it predicts is 87°.
        let start = Pose {
            x: 4.0,
            y: 0.0,
            theta: 93f64.to_radians(),
        };
        let mut filter = PoseFilter::new(start, 0.01, 0.1, FilterParams::default());
        let before = filter.sigmas()[2];
        for _ in 0..20 {
            assert!(filter.update_beacon(90.0, (0.0, 0.0)));
        }
        let theta = filter.pose().theta.to_degrees();
        assert!((theta - 90.0).abs() < 0.3, "{theta}");
        assert!(filter.sigmas()[2] < before / 4.0);
        // A bearing 40° off the confident estimate is an outlier.
        let pose = filter.pose();
        assert!(!filter.update_beacon(130.0, (0.0, 0.0)));
        assert_eq!(filter.pose(), pose);
        // The beacon at the estimate's centre: no bearing to fuse.
        assert!(!filter.update_beacon(0.0, (pose.x, pose.y)));
    }

    #[test]
    fn bearings_that_keep_disagreeing_inflate_the_heading_and_pull_it() {
        // The estimate is confident and 15° off: the robot truly faces 90°, 4 units east of the
        // beacon (90° to its left), the estimate faces 105°.
        let start = Pose {
            x: 4.0,
            y: 0.0,
            theta: 105f64.to_radians(),
        };
        let mut filter = PoseFilter::new(start, 0.01, 0.01, FilterParams::default());
        for _ in 1..BEACON_REJECTIONS_TO_DOUBT {
            assert!(!filter.update_beacon(90.0, (0.0, 0.0)));
        }
        assert_eq!(filter.pose(), start);
        assert!(filter.update_beacon(90.0, (0.0, 0.0)));
        let theta = filter.pose().theta.to_degrees();
        assert!((theta - 90.0).abs() < 1.0, "{theta}");
        // One that passes resets the count: a lone outlier is still rejected.
        assert!(!filter.update_beacon(130.0, (0.0, 0.0)));
        assert!(filter.update_beacon(90.0, (0.0, 0.0)));
        assert!(!filter.update_beacon(130.0, (0.0, 0.0)));
    }
}
