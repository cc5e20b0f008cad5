//! `<Actions>`: what a robot sends to its per-robot port (`protocol.md` §1.6;
//! `cbactionhandler.cpp:44-129`).
//!
//! ```text
//! <Actions [LeftMotor="l"] [RightMotor="r"] [EndLed="On|Off"] [ReturningLed="On|Off"] [VisitingLed="On|Off"]>
//!     [<SensorRequests NAME="Yes" …/>]
//!     [<Say><![CDATA[text]]></Say>]
//! </Actions>
//! ```
//!
//! [`Actions::parse`] follows the original's SAX handler:
//!
//! * the only element names are `Actions`, `SensorRequests` and `Say`; **any other element makes
//!   the datagram fail**, as does malformed XML or a second root element;
//! * every attribute and child is optional, absent ones leave the robot unchanged (`None`);
//! * motors are read like `QString::toDouble`: text that is not a number reads **0.0**. Also 0.0
//!   (deliberately, so no NaN reaches the physics): `inf`, `nan` and overflowing numbers, which Qt
//!   would pass through. Motors are **not** clamped here; the simulator clamps to ±0.15;
//! * a LED attribute is on exactly when its value is `"On"`;
//! * each `SensorRequests` attribute whose value is exactly `"Yes"` adds its name, in order,
//!   across every `SensorRequests` element;
//! * the Say text is all character data (plain or CDATA) read while the most recently opened
//!   element is `<Say>` — like the original, which keeps that "active" tag until the next start
//!   tag, so white space after `</Say>` is part of it. No character data means no Say. The
//!   100-character limit is the simulator's business ([`Actions::deliverable_say`]).
//! * Like the original, the handler does not insist on `<Actions>` as the root: a datagram that
//!   is just `<Say>hi</Say>` is a valid action.
//!
//! [`Actions::to_xml`] writes the motors with Rust's shortest round-trip representation (`0.1`,
//! `-0.05`, `1e-7`), which Qt, Python and C all read back exactly; `%g` would lose digits
//! beyond the sixth.
use std::fmt::Write as _;

use crate::messages::measures::on_off;
use crate::xml::{self, cdata, datagram_text, lenient_f64, Node};
use crate::Error;

const SOURCE: &str = "Actions datagram";

/// The longest Say text the original delivers, in UTF-16 units (`cbrobot.cpp:217-221`).
pub const MAX_SAY_CHARS: usize = 100;

/// `<Actions>`: what a robot sends (`protocol.md` §1.6). Absent fields leave things unchanged.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Actions {
    /// `LeftMotor` (unparsable text reads as 0.0).
    pub left_motor: Option<f64>,
    /// `RightMotor`.
    pub right_motor: Option<f64>,
    /// `EndLed` (only "On" is on).
    pub end_led: Option<bool>,
    /// `ReturningLed`.
    pub returning_led: Option<bool>,
    /// `VisitingLed`.
    pub visiting_led: Option<bool>,
    /// Names of the sensors requested with "Yes", in order.
    pub sensor_requests: Vec<String>,
    /// `<Say>` text.
    pub say: Option<String>,
}

impl Actions {
    /// Parses an action datagram (anything from the first NUL on is ignored).
    pub fn parse(bytes: &[u8]) -> Result<Actions, Error> {
        let doc = xml::parse(&datagram_text(bytes), SOURCE)?;
        let mut actions = Actions::default();
        let mut in_say = false;
        for node in &doc.nodes {
            match node {
                Node::Start(element) => {
                    in_say = false;
                    match element.name.as_str() {
                        "Actions" => {
                            let motor = |name: &str| element.attr(name).map(lenient_f64);
                            let led = |name: &str| element.attr(name).map(|v| v == "On");
                            if let Some(v) = motor("LeftMotor") {
                                actions.left_motor = Some(v);
                            }
                            if let Some(v) = motor("RightMotor") {
                                actions.right_motor = Some(v);
                            }
                            if let Some(v) = led("EndLed") {
                                actions.end_led = Some(v);
                            }
                            if let Some(v) = led("ReturningLed") {
                                actions.returning_led = Some(v);
                            }
                            if let Some(v) = led("VisitingLed") {
                                actions.visiting_led = Some(v);
                            }
                        }
                        "SensorRequests" => actions.sensor_requests.extend(
                            element
                                .attrs
                                .iter()
                                .filter(|(_, value)| value == "Yes")
                                .map(|(name, _)| name.clone()),
                        ),
                        "Say" => in_say = true,
                        _ => {
                            return Err(doc.unexpected(
                                element,
                                "an action holds only <Actions>, <SensorRequests> and <Say>",
                            ))
                        }
                    }
                }
                Node::End => {}
                Node::Text(text) => {
                    if in_say && !text.is_empty() {
                        actions.say.get_or_insert_with(String::new).push_str(text);
                    }
                }
            }
        }
        Ok(actions)
    }

    /// The Say text if the original would deliver it: present, non-empty and at most
    /// [`MAX_SAY_CHARS`] UTF-16 units (`QString::length`).
    pub fn deliverable_say(&self) -> Option<&str> {
        self.say
            .as_deref()
            .filter(|text| !text.is_empty() && text.encode_utf16().count() <= MAX_SAY_CHARS)
    }

    /// True when a motor or LED field is present (what the log's `<Action>` line shows).
    pub fn has_actuator_fields(&self) -> bool {
        self.left_motor.is_some()
            || self.right_motor.is_some()
            || self.end_led.is_some()
            || self.returning_led.is_some()
            || self.visiting_led.is_some()
    }

    /// The action text an agent sends (without NUL; see [`crate::frame`]), e.g.
    /// `<Actions LeftMotor="0.1" RightMotor="0.1"/>\n`.
    ///
    /// Sensor names must be XML names (the valid ones are); a name repeated is written in a new
    /// `<SensorRequests>` element, since an element cannot repeat an attribute. An empty Say is
    /// not written.
    pub fn to_xml(&self) -> String {
        let mut out = String::from("<Actions");
        // Writing to a String cannot fail.
        for (name, value) in [
            ("LeftMotor", self.left_motor),
            ("RightMotor", self.right_motor),
        ] {
            if let Some(v) = value {
                let _ = write!(out, " {name}=\"{}\"", shortest(v));
            }
        }
        for (name, value) in [
            ("EndLed", self.end_led),
            ("ReturningLed", self.returning_led),
            ("VisitingLed", self.visiting_led),
        ] {
            if let Some(on) = value {
                let _ = write!(out, " {name}=\"{}\"", on_off(on));
            }
        }
        let say = self.say.as_deref().filter(|s| !s.is_empty());
        if self.sensor_requests.is_empty() && say.is_none() {
            out.push_str("/>\n");
            return out;
        }
        out.push('>');
        let mut group: Vec<&str> = Vec::new();
        for name in &self.sensor_requests {
            if group.contains(&name.as_str()) {
                write_requests(&mut out, &group);
                group.clear();
            }
            group.push(name);
        }
        if !group.is_empty() {
            write_requests(&mut out, &group);
        }
        if let Some(text) = say {
            let _ = write!(out, "<Say>{}</Say>", cdata(text));
        }
        out.push_str("</Actions>\n");
        out
    }
}

fn write_requests(out: &mut String, names: &[&str]) {
    out.push_str("<SensorRequests");
    for name in names {
        let _ = write!(out, " {name}=\"Yes\"");
    }
    out.push_str("/>");
}

/// Rust's shortest round-trip form; `nan`, `inf` and `-inf` for the non-finite values.
fn shortest(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v < 0.0 { "-inf" } else { "inf" }.to_string()
    } else {
        format!("{v:?}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_client_messages() {
        let pclient = Actions::parse(b"<Actions LeftMotor=\"0.1\" RightMotor=\"-0.05\"/>");
        assert_eq!(
            pclient,
            Ok(Actions {
                left_motor: Some(0.1),
                right_motor: Some(-0.05),
                ..Actions::default()
            })
        );
        let finish =
            Actions::parse(b"<Actions LeftMotor=\"0.0\" RightMotor=\"0.0\" EndLed=\"On\"/>\n\0")
                .expect("valid");
        assert_eq!(finish.end_led, Some(true));
        let requests =
            Actions::parse(b"<Actions> <SensorRequests Ground=\"Yes\" /> </Actions>\n\0")
                .expect("ok");
        assert_eq!(requests.sensor_requests, vec!["Ground".to_string()]);
        assert_eq!(requests.say, None);
        let say =
            Actions::parse(b"<Actions><Say><![CDATA[hello]]></Say></Actions>\n\0").expect("ok");
        assert_eq!(say.say.as_deref(), Some("hello"));
    }

    #[test]
    fn qt_like_values() {
        let a = Actions::parse(
            b"<Actions LeftMotor='fast' RightMotor='1e-05' EndLed='on' VisitingLed='On'/>",
        )
        .expect("valid");
        assert_eq!(a.left_motor, Some(0.0));
        assert_eq!(a.right_motor, Some(1e-5));
        assert_eq!(a.end_led, Some(false), "only exactly \"On\" is on");
        assert_eq!(a.visiting_led, Some(true));
        let a = Actions::parse(b"<Actions LeftMotor='5'/>").expect("valid");
        assert_eq!(a.left_motor, Some(5.0), "no clamping here");
        let a = Actions::parse(b"<Actions LeftMotor='nan' RightMotor='1e999'/>").expect("valid");
        assert_eq!((a.left_motor, a.right_motor), (Some(0.0), Some(0.0)));
    }

    #[test]
    fn requests_accumulate_in_order_and_only_yes_counts() {
        let a = Actions::parse(
            b"<Actions><SensorRequests IRSensor0='Yes' Compass='yes' Ground='Yes'/>\
              <SensorRequests Beacon0='Yes'/></Actions>",
        )
        .expect("valid");
        assert_eq!(a.sensor_requests, vec!["IRSensor0", "Ground", "Beacon0"]);
    }

    #[test]
    fn say_text_follows_the_active_tag() {
        let a = Actions::parse(b"<Actions><Say>a<![CDATA[<b>]]>c</Say> </Actions>").expect("ok");
        assert_eq!(a.say.as_deref(), Some("a<b>c "));
        assert_eq!(
            Actions::parse(b"<Actions><Say></Say></Actions>").map(|a| a.say),
            Ok(None)
        );
        assert_eq!(
            Actions::parse(b"<Say>hi</Say>").map(|a| a.say),
            Ok(Some("hi".to_string()))
        );
    }

    #[test]
    fn deliverable_say_is_at_most_100_units() {
        let mut a = Actions {
            say: Some("x".repeat(100)),
            ..Actions::default()
        };
        assert!(a.deliverable_say().is_some());
        a.say = Some("x".repeat(101));
        assert!(a.deliverable_say().is_none());
        a.say = Some(String::new());
        assert!(a.deliverable_say().is_none());
    }

    #[test]
    fn other_elements_or_two_roots_fail() {
        for bad in [
            &b"<Actions LeftMotor='0.1'><Bogus/></Actions>"[..],
            b"<Actions/><Actions/>",
            b"<Robot Id='1'/>",
            b"<Actions",
            b"",
        ] {
            assert!(
                Actions::parse(bad).is_err(),
                "{}",
                String::from_utf8_lossy(bad)
            );
        }
    }

    #[test]
    fn writer_forms_and_round_trip() {
        let drive = Actions {
            left_motor: Some(0.1),
            right_motor: Some(0.1),
            ..Actions::default()
        };
        assert_eq!(
            drive.to_xml(),
            "<Actions LeftMotor=\"0.1\" RightMotor=\"0.1\"/>\n"
        );
        let full = Actions {
            left_motor: Some(-0.05),
            right_motor: Some(1e-7),
            end_led: Some(false),
            returning_led: Some(true),
            visiting_led: Some(true),
            sensor_requests: vec!["IRSensor0".into(), "Compass".into(), "IRSensor0".into()],
            say: Some("hi ]]> there".into()),
        };
        assert_eq!(Actions::parse(full.to_xml().as_bytes()), Ok(full));
    }
}
