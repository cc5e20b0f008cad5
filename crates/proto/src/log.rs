//! The simulator's `--log` file format (`protocol.md` §3.5; `cbsimulator.cpp:479-529,1076-1089`,
//! `cbrobot.cpp:1595-1686`).
//!
//! ```text
//! <Log Date="<ctime() without newline>" >        log_header
//! <Parameters …/>                                 (as in the Reply)
//! <Lab …>…</Lab>                                  (walls expanded)
//! <Grid>…</Grid>
//! <LogInfo Time="t">                              log_info, one per RUNNING step
//! \t<Robot Name="n" Id="k" State="Running">
//! \t\t<Pos X="x" Y="y" Dir="deg"/>
//! \t\t<Scores Score="s" ArrivalTime="a" ReturningTime="r" Collisions="c" Collision="True|False" VisitedMask="000"/>
//! \t\t<Action LeftMotor="l" RightMotor="r" [EndLed=".."] [ReturningLed=".."] [VisitingLed=".."] />
//! <Measures Time="t">                             (the log variant, see below)
//! …
//! </Measures>
//! \t</Robot>
//! </LogInfo>
//! </Log>                                          LOG_FOOTER
//! ```
//!
//! * Numbers of the robot block go through `ostream <<`: doubles print like `%g`, and the
//!   unsigned scores like `%u` (negative scores as 2³² − k).
//! * `<Action>` lists only the motor and LED fields that arrived in that step, motors as the
//!   **clamped** values; it is left out when none arrived ([`LogRobot::action`] `None`, or an
//!   [`Actions`] with no actuator field). The simulator's last record after the end has none.
//! * The embedded Measures differ from the wire ones: attribute order **Compass, Collision,
//!   Ground**, all three always present (an absent field writes the value of an empty sensor
//!   FIFO: compass 0, collision No, ground −1 — the simulator should pass complete values); all IR
//!   readings given; beacon and GPS lines as given (the simulator gives them when the sensor is
//!   on), then at the 2026 level `\t\t<LineSensor Value="…" />` (`upstream-2026.md` §10);
//!   **no** Message and Score elements.
//!
//! The original writes Latin-1 text; [`crate::latin1`] converts when the names are not ASCII.
use std::fmt::Write as _;

use crate::cfmt::{d, g, u};
use crate::messages::measures::{
    on_off, true_false, write_beacons, write_gps, write_line_sensor, write_tail, yes_no,
};
use crate::xml::escape_attr;
use crate::{Actions, Grid, Lab, Measures, Params, RobotView};

/// One robot's block inside a `<LogInfo>`.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRobot {
    /// Name, id, state, pose and scores.
    pub view: RobotView,
    /// The motor and LED fields received in this step (motors clamped), if any arrived.
    pub action: Option<Actions>,
    /// The robot's current measures (as last computed).
    pub measures: Measures,
}

/// The last line of a log.
pub const LOG_FOOTER: &str = "</Log>\n";

/// `<Log Date="…" >`, the Parameters (with `NBeacons="n_beacons"`), the Lab and the Grid.
///
/// `date` is C's `ctime()` text without its newline, e.g. `Sun Dec 13 07:30:38 2026`.
pub fn log_header(date: &str, params: &Params, n_beacons: usize, lab: &Lab, grid: &Grid) -> String {
    format!(
        "<Log Date=\"{}\" >\n{}{}{}",
        escape_attr(date),
        params.to_xml(n_beacons),
        lab.to_xml(),
        grid.to_xml()
    )
}

/// One `<LogInfo Time="time">` block with a `<Robot>` block per robot, in the given order.
pub fn log_info(time: u32, robots: &[LogRobot]) -> String {
    let mut out = format!("<LogInfo Time=\"{time}\">\n");
    for robot in robots {
        write_robot(&mut out, robot);
    }
    out.push_str("</LogInfo>\n");
    out
}

fn write_robot(out: &mut String, robot: &LogRobot) {
    let view = &robot.view;
    // Writing to a String cannot fail.
    let _ = write!(
        out,
        "\t<Robot Name=\"{}\" Id=\"{}\" State=\"{}\">\n\
         \t\t<Pos X=\"{}\" Y=\"{}\" Dir=\"{}\"/>\n\
         \t\t<Scores Score=\"{}\" ArrivalTime=\"{}\" ReturningTime=\"{}\" Collisions=\"{}\" \
         Collision=\"{}\" VisitedMask=\"{}\"/>\n",
        escape_attr(&view.name),
        view.id,
        view.state.as_str(),
        g(view.x),
        g(view.y),
        g(view.dir_deg),
        u(view.score),
        u(view.arrival_time),
        u(view.returning_time),
        u(view.collisions),
        true_false(view.collision),
        escape_attr(&view.visited_mask),
    );
    if let Some(action) = robot.action.as_ref().filter(|a| a.has_actuator_fields()) {
        out.push_str("\t\t<Action");
        if let Some(v) = action.left_motor {
            let _ = write!(out, " LeftMotor=\"{}\"", g(v));
        }
        if let Some(v) = action.right_motor {
            let _ = write!(out, " RightMotor=\"{}\"", g(v));
        }
        for (name, value) in [
            ("EndLed", action.end_led),
            ("ReturningLed", action.returning_led),
            ("VisitingLed", action.visiting_led),
        ] {
            if let Some(on) = value {
                let _ = write!(out, " {name}=\"{}\"", on_off(on));
            }
        }
        out.push_str(" />\n");
    }
    write_log_measures(out, &robot.measures);
    out.push_str("\t</Robot>\n");
}

/// The log variant of `<Measures>` (`cbrobot.cpp:1640-1683`).
fn write_log_measures(out: &mut String, m: &Measures) {
    let _ = write!(
        out,
        "<Measures Time=\"{}\">\n\t<Sensors Compass=\"{}\" Collision=\"{}\" Ground=\"{}\">\n",
        m.time,
        g(m.compass.unwrap_or(0.0)),
        yes_no(m.collision.unwrap_or(false)),
        m.ground.unwrap_or(-1),
    );
    for ir in &m.ir {
        let _ = writeln!(
            out,
            "\t\t<IRSensor Id=\"{}\" Value=\"{}\"/>",
            d(i64::from(ir.id)),
            g(ir.value)
        );
    }
    write_beacons(out, &m.beacons);
    if let Some(gps) = &m.gps {
        write_gps(out, gps);
    }
    if let Some(line) = &m.line {
        write_line_sensor(out, line);
    }
    write_tail(out, m.leds, m.buttons);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Buttons, IrReading, RobotState};

    fn robot(action: Option<Actions>) -> LogRobot {
        LogRobot {
            view: RobotView {
                name: "r".into(),
                id: 1,
                time: 0,
                score: -1,
                arrival_time: 0,
                returning_time: 0,
                collisions: 0,
                collision: false,
                visited_mask: "0".into(),
                state: RobotState::Running,
                x: 1.5,
                y: 2.0,
                dir_deg: -90.0,
            },
            action,
            measures: Measures {
                ir: vec![IrReading { id: 0, value: 0.5 }],
                buttons: Buttons {
                    start: true,
                    stop: false,
                },
                ..Measures::default()
            },
        }
    }

    #[test]
    fn block_layout_with_led_only_action_and_defaults_for_absent_sensors() {
        let action = Actions {
            visiting_led: Some(true),
            say: Some("ignored".into()),
            ..Actions::default()
        };
        assert_eq!(
            log_info(7, &[robot(Some(action))]),
            "<LogInfo Time=\"7\">\n\
             \t<Robot Name=\"r\" Id=\"1\" State=\"Running\">\n\
             \t\t<Pos X=\"1.5\" Y=\"2\" Dir=\"-90\"/>\n\
             \t\t<Scores Score=\"4294967295\" ArrivalTime=\"0\" ReturningTime=\"0\" Collisions=\"0\" Collision=\"False\" VisitedMask=\"0\"/>\n\
             \t\t<Action VisitingLed=\"On\" />\n\
             <Measures Time=\"0\">\n\
             \t<Sensors Compass=\"0\" Collision=\"No\" Ground=\"-1\">\n\
             \t\t<IRSensor Id=\"0\" Value=\"0.5\"/>\n\
             \t</Sensors>\n\
             \t<Leds EndLed=\"Off\" ReturningLed=\"Off\" VisitingLed=\"Off\"/>\n\
             \t<Buttons Start=\"On\" Stop=\"Off\"/>\n\
             </Measures>\n\
             \t</Robot>\n\
             </LogInfo>\n"
        );
    }

    #[test]
    fn line_sensor_follows_the_gps_in_the_logged_measures() {
        let mut logged = robot(None);
        logged.measures.gps = Some(crate::GpsReading {
            x: 844.2,
            y: 404.4,
            dir: None,
        });
        logged.measures.line = Some(crate::LineReading([
            false, false, true, true, true, false, false,
        ]));
        let text = log_info(3, &[logged]);
        assert!(
            text.contains(
                "\t\t<GPS X=\"844.2\" Y=\"404.4\" />\n\t\t<LineSensor Value=\"0011100\" />\n\t</Sensors>\n"
            ),
            "{text}"
        );
        assert!(!log_info(3, &[robot(None)]).contains("LineSensor"));
    }

    #[test]
    fn no_action_line_without_actuator_fields() {
        let only_requests = Actions {
            sensor_requests: vec!["Compass".into()],
            ..Actions::default()
        };
        assert!(!log_info(1, &[robot(Some(only_requests))]).contains("<Action"));
        assert!(!log_info(1, &[robot(None)]).contains("<Action"));
    }
}
