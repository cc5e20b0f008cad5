//! Parameters files and the `<Parameters>` element (`physics.md` §15, `protocol.md` §3.3;
//! `cbparamhandler.cpp:47-158`, `cbparameters.cpp:32-144`).
//!
//! [`Params::default`] gives the *effective* defaults of the original: the constructor values
//! with the built-in `SIMPARAM` string parsed over them (`physics.md` §15 "Effective default").
//!
//! # Reading a file ([`Params::parse_over`])
//!
//! A file is parsed over a copy of the current parameters, so an absent attribute keeps its
//! value. `<Parameters>` must be the root element; other elements are ignored. Booleans: exactly
//! `"On"` is true, any other value false. Like the original:
//!
//! * `ShowActions` and `NBeacons` are **not** read (GUI flag; derived from the lab);
//! * the collision latency is read **only** from `collisionLatency` (lower-case c); the
//!   `CollisionLatency` of every shipped file is ignored;
//! * `RequestsPerCycle` (of `param4.xml`) is not an attribute;
//! * `Lab` and `Grid` are file names, kept verbatim;
//! * `LineSensorTrueProb` (`upstream-2026.md` §5; default 0.98) is read from files only: the
//!   original writes it neither in the Reply nor in the log, so an agent cannot learn it. Only
//!   the 2026 line sensor uses it; a 2022 simulator ignores it, as the 2022 original does.
//!
//! Unlike the original, which reads an unparsable number as 0 (`QString::toUInt`/`toDouble`), a
//! file number that does not parse as the attribute's type (whole numbers for times, latencies,
//! request limit and penalties; finite numbers for noises and the aperture) is an error naming
//! the line, attribute and value.
//!
//! # Writing ([`Params::to_xml`])
//!
//! The exact text of `cbparameters.cpp:88-137` (`protocol.md` §3.3 "Exact layout"): two TABs
//! before each continuation line, the trailing spaces of some lines, `%u` times, `%g` noises,
//! `%d` counts, `%f` aperture, `NBeacons` from the caller, `Lab=`/`Grid=` only when set.
use std::f64::consts::PI;
use std::fmt::Write as _;

use crate::cfmt::{d, f, g};
use crate::xml::{self, escape_attr, Document, Element};
use crate::Error;

/// Every attribute of `<Parameters>`, with the original's types.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    /// Last cycle; 0 means untimed. Default 1800.
    pub sim_time: u32,
    /// Milliseconds per step in real time. Default 50.
    pub cycle_time: u32,
    /// Unused by the active scorers; sent in the Reply. Default 1350.
    pub key_time: u32,
    /// Compass σ in degrees. Default 2.
    pub compass_noise: f64,
    /// Beacon σ in degrees. Default 2.
    pub beacon_noise: f64,
    /// IR σ, additive on the 1/d scale. Default 0.1.
    pub obstacle_noise: f64,
    /// σ of the multiplicative motor gain, in percent. Default 1.5.
    pub motors_noise: f64,
    /// GPS sent. Default off.
    pub gps: bool,
    /// GPS σ in lab units. Default 0.5.
    pub gps_lin_noise: f64,
    /// GPS direction σ in degrees (direction never sent). Default 5.
    pub gps_dir_noise: f64,
    /// Beacon sensors sent. Default off.
    pub beacon_sensor: bool,
    /// Compass sent. Default on.
    pub compass_sensor: bool,
    /// `<Score>` sent. Default off.
    pub score_sensor: bool,
    /// GUI echo flag, never parsed from files. Default true.
    pub show_actions: bool,
    /// Maximum sensor requests per step. Default 0.
    pub n_requests_per_cycle: i32,
    /// IR sensors requestable.
    pub obstacle_requestable: bool,
    /// Beacon sensors requestable.
    pub beacon_requestable: bool,
    /// Compass requestable.
    pub compass_requestable: bool,
    /// Ground sensor requestable.
    pub ground_requestable: bool,
    /// Collision sensor requestable.
    pub collision_requestable: bool,
    /// IR latency in steps.
    pub obstacle_latency: u32,
    /// Beacon latency in steps.
    pub beacon_latency: u32,
    /// Compass latency in steps.
    pub compass_latency: u32,
    /// Ground latency in steps.
    pub ground_latency: u32,
    /// Collision latency in steps; read only from the attribute spelled `collisionLatency`.
    pub collision_latency: u32,
    /// Beacon half-aperture in radians. Default π.
    pub beacon_aperture: f64,
    /// Unused by the active scorers. Default 25.
    pub return_time_penalty: i32,
    /// Unused by the active scorers. Default 100.
    pub arrival_time_penalty: i32,
    /// Penalty per wall-collision edge. Default 2.
    pub collision_wall_penalty: i32,
    /// Penalty per robot-collision edge. Default 2.
    pub collision_robot_penalty: i32,
    /// Unused by the active scorers. Default 100.
    pub target_reward: i32,
    /// Unused by the active scorers. Default 100.
    pub home_reward: i32,
    /// `Lab=` path, written in the Reply only when set.
    pub lab: Option<String>,
    /// `Grid=` path, written in the Reply only when set.
    pub grid: Option<String>,
    /// The probability that each line-sensor element reports the truth (`upstream-2026.md` §4.3,
    /// §5). Default [`DEFAULT_LINE_SENSOR_TRUE_PROB`]; read from files, never written.
    pub line_sensor_true_prob: f64,
}

/// The default `LineSensorTrueProb` of the 2026 upstream (`simulator.cpp:100`): the built-in
/// parameters lack it, and so do the 2021/22 and maze configs, so this value applies there.
pub const DEFAULT_LINE_SENSOR_TRUE_PROB: f64 = 0.98;

impl Default for Params {
    /// The effective defaults (`physics.md` §15): what the original sends when started without
    /// arguments.
    fn default() -> Params {
        Params {
            sim_time: 1800,
            cycle_time: 50,
            key_time: 1350,
            compass_noise: 2.0,
            beacon_noise: 2.0,
            obstacle_noise: 0.1,
            motors_noise: 1.5,
            gps: false,
            gps_lin_noise: 0.5,
            gps_dir_noise: 5.0,
            beacon_sensor: false,
            compass_sensor: true,
            score_sensor: false,
            show_actions: true,
            n_requests_per_cycle: 0,
            obstacle_requestable: false,
            beacon_requestable: false,
            compass_requestable: false,
            ground_requestable: false,
            collision_requestable: false,
            obstacle_latency: 0,
            beacon_latency: 0,
            compass_latency: 0,
            ground_latency: 0,
            collision_latency: 0,
            beacon_aperture: PI,
            return_time_penalty: 25,
            arrival_time_penalty: 100,
            collision_wall_penalty: 2,
            collision_robot_penalty: 2,
            target_reward: 100,
            home_reward: 100,
            lab: None,
            grid: None,
            line_sensor_true_prob: DEFAULT_LINE_SENSOR_TRUE_PROB,
        }
    }
}

/// Who wrote the `<Parameters>` being read: a file (the simulator's rules) or a Reply (what the
/// simulator writes, read back by a client).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Dialect {
    /// A `--param` file: `collisionLatency`, no ShowActions.
    File,
    /// A Reply: `CollisionLatency`, and `ShowActions="True"`.
    Reply,
}

impl Params {
    /// Parses a parameters file over a copy of `self` (`protocol.md` §3.3).
    pub fn parse_over(&self, text: &str, source_name: &str) -> Result<Params, Error> {
        let doc = xml::parse(text, source_name)?;
        let tree = doc.tree();
        if tree.element.name != "Parameters" {
            return Err(doc.unexpected(
                tree.element,
                "a parameters file holds one <Parameters> element",
            ));
        }
        let mut params = self.clone();
        params.apply(&doc, tree.element, Dialect::File)?;
        Ok(params)
    }

    /// Reads the attributes of one `<Parameters>` element over `self`.
    pub(crate) fn apply(
        &mut self,
        doc: &Document,
        element: &Element,
        dialect: Dialect,
    ) -> Result<(), Error> {
        let on = |name: &str| element.attr(name).map(|v| v == "On");
        let set_bool = |target: &mut bool, name: &str| {
            if let Some(v) = on(name) {
                *target = v;
            }
        };
        let set_u32 = |target: &mut u32, name: &str| -> Result<(), Error> {
            if let Some(v) = doc.u32_attr(element, name)? {
                *target = v;
            }
            Ok(())
        };
        let set_f64 = |target: &mut f64, name: &str| -> Result<(), Error> {
            if let Some(v) = doc.f64_attr(element, name)? {
                *target = v;
            }
            Ok(())
        };
        let set_i32 = |target: &mut i32, name: &str| -> Result<(), Error> {
            if let Some(v) = doc.i32_attr(element, name)? {
                *target = v;
            }
            Ok(())
        };

        set_u32(&mut self.sim_time, "SimTime")?;
        set_u32(&mut self.cycle_time, "CycleTime")?;
        set_u32(&mut self.key_time, "KeyTime")?;
        set_f64(&mut self.compass_noise, "CompassNoise")?;
        set_f64(&mut self.beacon_noise, "BeaconNoise")?;
        set_f64(&mut self.obstacle_noise, "ObstacleNoise")?;
        set_f64(&mut self.motors_noise, "MotorsNoise")?;
        set_bool(&mut self.gps, "GPS");
        set_bool(&mut self.beacon_sensor, "BeaconSensor");
        set_bool(&mut self.compass_sensor, "CompassSensor");
        set_f64(&mut self.gps_lin_noise, "GPSLinNoise")?;
        set_f64(&mut self.gps_dir_noise, "GPSDirNoise")?;
        set_bool(&mut self.score_sensor, "ScoreSensor");
        // Read with toUInt into an int: a whole number that fits a C int.
        if let Some(n) = doc.u32_attr(element, "NRequestsPerCycle")? {
            self.n_requests_per_cycle = i32::try_from(n).map_err(|_| {
                doc.invalid(
                    element,
                    "NRequestsPerCycle",
                    element.attr("NRequestsPerCycle").unwrap_or_default(),
                    "expected a whole number from 0 to 2147483647",
                )
            })?;
        }
        set_bool(&mut self.obstacle_requestable, "ObstacleRequestable");
        set_bool(&mut self.beacon_requestable, "BeaconRequestable");
        set_bool(&mut self.compass_requestable, "CompassRequestable");
        set_bool(&mut self.ground_requestable, "GroundRequestable");
        set_bool(&mut self.collision_requestable, "CollisionRequestable");
        set_u32(&mut self.obstacle_latency, "ObstacleLatency")?;
        set_u32(&mut self.beacon_latency, "BeaconLatency")?;
        set_u32(&mut self.compass_latency, "CompassLatency")?;
        set_u32(&mut self.ground_latency, "GroundLatency")?;
        match dialect {
            Dialect::File => set_u32(&mut self.collision_latency, "collisionLatency")?,
            Dialect::Reply => set_u32(&mut self.collision_latency, "CollisionLatency")?,
        }
        set_f64(&mut self.beacon_aperture, "BeaconAperture")?;
        set_i32(&mut self.return_time_penalty, "ReturnTimePenalty")?;
        set_i32(&mut self.arrival_time_penalty, "ArrivalTimePenalty")?;
        set_i32(&mut self.collision_wall_penalty, "CollisionWallPenalty")?;
        set_i32(&mut self.collision_robot_penalty, "CollisionRobotPenalty")?;
        set_i32(&mut self.target_reward, "TargetReward")?;
        set_i32(&mut self.home_reward, "HomeReward")?;
        if let Some(lab) = element.attr("Lab") {
            self.lab = Some(lab.to_string());
        }
        if let Some(grid) = element.attr("Grid") {
            self.grid = Some(grid.to_string());
        }
        match dialect {
            Dialect::File => set_f64(&mut self.line_sensor_true_prob, "LineSensorTrueProb")?,
            Dialect::Reply => {
                if let Some(show) = element.attr("ShowActions") {
                    self.show_actions = show == "True";
                }
            }
        }
        Ok(())
    }

    /// The `<Parameters …/>\n` element of Replies and logs (`protocol.md` §3.3), with
    /// `NBeacons="n_beacons"`.
    pub fn to_xml(&self, n_beacons: usize) -> String {
        let on_off = |b: bool| if b { "On" } else { "Off" };
        let latency = |v: u32| d(i64::from(v));
        let mut out = String::new();
        // Writing to a String cannot fail.
        let _ = write!(
            out,
            "<Parameters SimTime=\"{}\" CycleTime=\"{}\"\n\
             \t\tCompassNoise=\"{}\" BeaconNoise=\"{}\" ObstacleNoise=\"{}\"\n\
             \t\tMotorsNoise=\"{}\" KeyTime=\"{}\"\n\
             \t\tGPS=\"{}\" GPSLinNoise=\"{}\" GPSDirNoise=\"{}\" \n\
             \t\tBeaconSensor=\"{}\" \n\
             \t\tCompassSensor=\"{}\" \n\
             \t\tScoreSensor=\"{}\" ShowActions=\"{}\" NBeacons=\"{}\" \n",
            self.sim_time,
            self.cycle_time,
            g(self.compass_noise),
            g(self.beacon_noise),
            g(self.obstacle_noise),
            g(self.motors_noise),
            self.key_time,
            on_off(self.gps),
            g(self.gps_lin_noise),
            g(self.gps_dir_noise),
            on_off(self.beacon_sensor),
            on_off(self.compass_sensor),
            on_off(self.score_sensor),
            if self.show_actions { "True" } else { "False" },
            d(i64::try_from(n_beacons).unwrap_or(i64::MAX)),
        );
        let _ = write!(
            out,
            "\t\tNRequestsPerCycle=\"{}\" \n\
             \t\tObstacleRequestable=\"{}\" BeaconRequestable=\"{}\" \n\
             \t\tGroundRequestable=\"{}\" CompassRequestable=\"{}\"\n\
             \t\tCollisionRequestable=\"{}\"\n",
            self.n_requests_per_cycle,
            on_off(self.obstacle_requestable),
            on_off(self.beacon_requestable),
            on_off(self.ground_requestable),
            on_off(self.compass_requestable),
            on_off(self.collision_requestable),
        );
        let _ = write!(
            out,
            "\t\tObstacleLatency=\"{}\" BeaconLatency=\"{}\" \n\
             \t\tGroundLatency=\"{}\" CompassLatency=\"{}\"\n\
             \t\tCollisionLatency=\"{}\"\n\
             \t\tBeaconAperture=\"{}\"\n",
            latency(self.obstacle_latency),
            latency(self.beacon_latency),
            latency(self.ground_latency),
            latency(self.compass_latency),
            latency(self.collision_latency),
            f(self.beacon_aperture),
        );
        let _ = write!(
            out,
            "\t\tReturnTimePenalty=\"{}\" ArrivalTimePenalty=\"{}\" \n\
             \t\tCollisionWallPenalty=\"{}\" CollisionRobotPenalty=\"{}\" \n\
             \t\tTargetReward=\"{}\" HomeReward=\"{}\"\n",
            self.return_time_penalty,
            self.arrival_time_penalty,
            self.collision_wall_penalty,
            self.collision_robot_penalty,
            self.target_reward,
            self.home_reward,
        );
        if let Some(lab) = &self.lab {
            let _ = writeln!(out, "\t\tLab=\"{}\"", escape_attr(lab));
        }
        if let Some(grid) = &self.grid {
            let _ = writeln!(out, "\t\tGrid=\"{}\"", escape_attr(grid));
        }
        out.push_str("/>\n");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_effective_ones() {
        let p = Params::default();
        assert_eq!((p.sim_time, p.cycle_time, p.key_time), (1800, 50, 1350));
        assert_eq!(p.n_requests_per_cycle, 0);
        assert!(p.show_actions && p.compass_sensor && !p.gps && !p.beacon_sensor);
        assert_eq!(p.beacon_aperture, PI);
        assert_eq!(
            (p.collision_wall_penalty, p.collision_robot_penalty),
            (2, 2)
        );
    }

    #[test]
    fn file_rules_for_special_attributes() {
        let base = Params::default();
        let p = base
            .parse_over(
                "<Parameters ShowActions='False' NBeacons='9' CollisionLatency='3' \
                 GPS='on' CompassSensor='Off' BeaconSensor='On'/>",
                "p.xml",
            )
            .expect("valid");
        assert!(p.show_actions, "ShowActions is not read from files");
        assert_eq!(p.collision_latency, 0, "CollisionLatency is ignored");
        assert!(!p.gps, "only \"On\" is true");
        assert!(!p.compass_sensor && p.beacon_sensor);
        let p = base
            .parse_over("<Parameters collisionLatency='3' SimTime='7'/>", "p.xml")
            .expect("valid");
        assert_eq!((p.collision_latency, p.sim_time), (3, 7));
        assert_eq!(p.cycle_time, 50, "absent attributes keep their value");
    }

    #[test]
    fn the_line_sensor_probability_is_read_from_files_and_never_written() {
        let p = Params::default();
        assert_eq!(p.line_sensor_true_prob, 0.98);
        assert!(!p.to_xml(0).contains("LineSensor"));
        let p = p
            .parse_over("<Parameters LineSensorTrueProb='0.99'/>", "c.xml")
            .expect("valid");
        assert_eq!(p.line_sensor_true_prob, 0.99);
        assert_eq!(p.to_xml(0), Params::default().to_xml(0));
        let err = Params::default()
            .parse_over("<Parameters LineSensorTrueProb='high'/>", "c.xml")
            .expect_err("not a number");
        assert!(
            matches!(&err, Error::InvalidValue { attribute, value, .. }
                if attribute == "LineSensorTrueProb" && value == "high"),
            "{err}"
        );
    }

    #[test]
    fn bad_numbers_are_errors_with_place() {
        let err = Params::default()
            .parse_over("<Parameters\n  SimTime='5000.0'/>", "c.xml")
            .expect_err("not a uint");
        assert_eq!(
            err,
            Error::InvalidValue {
                source_name: "c.xml".into(),
                line: 1,
                element: "Parameters".into(),
                attribute: "SimTime".into(),
                value: "5000.0".into(),
                problem: "expected a whole number from 0 to 4294967295",
            }
        );
        let err = Params::default()
            .parse_over("<Parameters NRequestsPerCycle='3000000000'/>", "c")
            .expect_err("too big for int");
        assert!(matches!(err, Error::InvalidValue { .. }));
        let err = Params::default()
            .parse_over("<Lab/>", "c")
            .expect_err("wrong root");
        assert!(matches!(err, Error::UnexpectedElement { .. }));
    }

    #[test]
    fn lab_and_grid_lines_only_when_set() {
        let mut p = Params::default();
        assert!(!p.to_xml(0).contains("Lab="));
        p.lab = Some("a.xml".into());
        p.grid = Some("b.xml".into());
        let text = p.to_xml(0);
        assert!(
            text.ends_with("\t\tLab=\"a.xml\"\n\t\tGrid=\"b.xml\"\n/>\n"),
            "{text}"
        );
    }
}
