//! The scripted single-robot trace of `../shared/golden/README.md`: one line per RUNNING cycle.
//!
//! The robot registers at grid position 1, the simulator is started, the generator is seeded
//! with `seed` just before cycle 1, and input k sets (LeftMotor, RightMotor) before cycle k:
//!
//! ```text
//! t=T in=(L,R) out=(outL,outR) pos=(x,y,headingDeg) coll=0|1 compass=C ir=I0,I1,I2,I3 gps=X,Y,Dir ground=G b0=B ...
//! ```
//!
//! `in` is the clamped input (`%g`), `out` the filtered motor outputs and `pos` x, y with 9
//! decimals, the heading in degrees with 6; the sensors are printed as sent (`%g`, `NV` for a
//! beacon that is not visible). Lines stop early if the time limit ends the run.
use std::io::Write;

use ciberpath_proto::cfmt::{d, g};
use ciberpath_proto::{
    Actions, Compat, Grid, Lab, Params, Registration, RequestedId, RobotRegistration,
};

use crate::cmath::degrees;
use crate::error::Error;
use crate::simulator::{RegistrationOutcome, ScoringMode, SimOptions, SimState, Simulator};

/// `params` with every noise set to 0 (the trace default when no parameters file is given).
pub fn noiseless(mut params: Params) -> Params {
    params.compass_noise = 0.0;
    params.beacon_noise = 0.0;
    params.obstacle_noise = 0.0;
    params.motors_noise = 0.0;
    params.gps_lin_noise = 0.0;
    params.gps_dir_noise = 0.0;
    params
}

/// `%.Nf`, with C's sign for negative zero.
fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return g(v);
    }
    let sign = if v.is_sign_negative() { "-" } else { "" };
    format!("{sign}{:.*}", decimals, v.abs())
}

/// Runs the trace and writes its lines to `out`.
///
/// # Errors
/// [`Error`] from [`Simulator::new`], [`Error::TraceRefused`] if the grid has no position 1, and
/// [`Error::Io`] when writing fails.
pub fn run_trace(
    lab: Lab,
    grid: Grid,
    params: Params,
    inputs: &[(f64, f64)],
    seed: u32,
    out: &mut impl Write,
) -> Result<(), Error> {
    let options = SimOptions {
        scoring: ScoringMode::Competitive,
        seed,
        compat: Compat::V2022,
    };
    let mut sim = Simulator::new(lab, grid, params, options)?;
    let registration = Registration::Robot(RobotRegistration {
        id: RequestedId::Slot(1),
        name: Some("trace".to_string()),
        ir_angles: Vec::new(),
    });
    let id = match sim.register(&registration) {
        RegistrationOutcome::Robot(id) => id,
        RegistrationOutcome::Refused(reason) => return Err(Error::TraceRefused(reason)),
        RegistrationOutcome::Viewer | RegistrationOutcome::Panel => 1,
    };
    sim.begin_step();
    sim.step(); // INIT → STOPPED
    sim.begin_step();
    sim.start();
    sim.step(); // STOPPED → RUNNING
    sim.reseed(seed);
    for &(left, right) in inputs {
        if sim.state() != SimState::Running {
            break;
        }
        sim.begin_step();
        let actions = Actions {
            left_motor: Some(left),
            right_motor: Some(right),
            ..Actions::default()
        };
        sim.apply_actions(id, &actions)?;
        sim.step();
        if let Some(line) = trace_line(&sim, id) {
            writeln!(out, "{line}")?;
        }
    }
    Ok(())
}

/// The line of robot `id` after the last step.
fn trace_line(sim: &Simulator, id: u32) -> Option<String> {
    let r = sim.robot(id)?;
    let s = &r.sensors;
    let ir: Vec<String> = (0..r.ir_angles.len()).map(|i| g(s.ir_value(i))).collect();
    let gps = s.gps_value();
    let mut line = format!(
        "t={} in=({},{}) out=({},{}) pos=({},{},{}) coll={} compass={} ir={} gps={},{},{} ground={}",
        sim.time(),
        g(r.left.input),
        g(r.right.input),
        fixed(r.left.output, 9),
        fixed(r.right.output, 9),
        fixed(r.pose.x, 9),
        fixed(r.pose.y, 9),
        fixed(degrees(r.pose.theta), 6),
        u8::from(s.collision_value()),
        g(s.compass_value()),
        ir.join(","),
        g(gps.x),
        g(gps.y),
        g(gps.degrees),
        d(i64::from(s.ground_value())),
    );
    for b in 0..s.beacons.len() {
        let m = s.beacon_value(b);
        let value = if m.visible {
            g(m.degrees)
        } else {
            "NV".to_string()
        };
        line.push_str(&format!(" b{b}={value}"));
    }
    Some(line)
}
