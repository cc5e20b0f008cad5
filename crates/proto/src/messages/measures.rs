//! `<Measures>`: what a robot receives every step (`protocol.md` §1.5;
//! `cbrobot.cpp:1398-1498`), with the 2026 line sensor (`upstream-2026.md` §6.2).
//!
//! [`Measures::to_xml`] writes exactly the original's text; an item is written when its field is
//! present, so the simulator decides availability (sensor on, not requestable or requested):
//!
//! ```text
//! <Measures Time="%u">
//! \t<Sensors[ Collision="Yes|No"][ Compass="%g"][ Ground="%d"]>
//! \t\t<IRSensor Id="%d" Value="%g"/>                 one per reading, in the given order
//! \t\t<BeaconSensor Id="%d" Value="%g|NotVisible"/>
//! \t\t<GPS X="%g" Y="%g" />                          (with Dir: X="%g" Y="%g"  Dir="%g" />)
//! \t\t<LineSensor Value="bbbbbbb" />                 2026 only: 7 × 0|1, element 0 first
//! \t\t<Message From="%d"><![CDATA[text]]></Message>
//! \t\t<Score Score="%d" ArrivalTime="%d" ReturningTime="%d" Collisions="%d" Collision="True|False" VisitedMask="…" />
//! \t</Sensors>
//! \t<Leds EndLed="On|Off" ReturningLed="On|Off" VisitingLed="On|Off"/>
//! \t<Buttons Start="On|Off" Stop="On|Off"/>
//! </Measures>
//! ```
//!
//! Every line ends in `\n`; the NUL comes from [`crate::frame`]. Score numbers are C `%d` of 32-bit
//! values ([`crate::cfmt::d`]).
//!
//! [`Measures::parse`] is the client side, lenient like pClient's handler
//! (`protocol.md` §5.1): the root must be `<Measures Time>`; each known element is read wherever
//! it appears, unknown ones are ignored; absent optional items stay absent, absent LEDs and
//! buttons read Off. It is strict where pClient would crash: malformed XML, a missing `Time`,
//! `Id`, `Value`, `X`, `Y` or `From`, and numbers that do not parse are errors.
use std::fmt::Write as _;

use crate::cfmt::{d, g};
use crate::xml::{self, cdata, datagram_text, escape_attr, Document, Element, Node};
use crate::Error;

const SOURCE: &str = "Measures datagram";

/// Beacon sensor value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BeaconValue {
    /// Degrees relative to the heading, positive to the left.
    Visible(f64),
    /// Hidden by a wall or outside the aperture.
    NotVisible,
}

/// One `<IRSensor Id Value/>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrReading {
    /// Sensor id, 0..3.
    pub id: u32,
    /// Value as sent (about 1/distance).
    pub value: f64,
}

/// One `<BeaconSensor Id Value/>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeaconReading {
    /// Beacon index.
    pub id: u32,
    /// The reading.
    pub value: BeaconValue,
}

/// `<GPS X Y [Dir]/>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsReading {
    /// X including the constant offset.
    pub x: f64,
    /// Y including the constant offset.
    pub y: f64,
    /// Direction in degrees; never sent by the original.
    pub dir: Option<f64>,
}

/// Number of elements of the line sensor (`upstream-2026.md` §4.3).
pub const LINE_ELEMENTS: usize = 7;

/// `<LineSensor Value="bbbbbbb" />` (2026): one bit per floor detector, element 0 (the leftmost)
/// first; `true` = on a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LineReading(pub [bool; LINE_ELEMENTS]);

impl LineReading {
    /// The `Value` text: `0` or `1` per element, element 0 first.
    pub fn value_text(&self) -> String {
        self.0
            .iter()
            .map(|&on| if on { '1' } else { '0' })
            .collect()
    }

    /// Reads a `Value` text: exactly 7 characters, each `0` or `1`.
    pub fn from_value_text(text: &str) -> Option<LineReading> {
        let mut bits = [false; LINE_ELEMENTS];
        let mut chars = text.chars();
        for bit in &mut bits {
            *bit = match chars.next()? {
                '0' => false,
                '1' => true,
                _ => return None,
            };
        }
        chars.next().is_none().then_some(LineReading(bits))
    }
}

/// `\t\t<LineSensor Value="…" />\n`, shared with the log writer (note the space before `/>`).
pub(crate) fn write_line_sensor(out: &mut String, line: &LineReading) {
    let _ = writeln!(out, "\t\t<LineSensor Value=\"{}\" />", line.value_text());
}

/// `<Message From>` with its text.
#[derive(Debug, Clone, PartialEq)]
pub struct HeardMessage {
    /// Id of the robot that said it.
    pub from: u32,
    /// The text (at most 100 characters).
    pub text: String,
}

/// `<Score .../>` of the score sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct ScoreReport {
    /// Score, printed with `%d`.
    pub score: i64,
    /// Arrival time.
    pub arrival_time: i64,
    /// Returning time.
    pub returning_time: i64,
    /// Collision count.
    pub collisions: i64,
    /// Colliding now.
    pub collision: bool,
    /// One '0' or '1' per target.
    pub visited_mask: String,
}

/// The three LEDs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Leds {
    /// EndLed.
    pub end: bool,
    /// ReturningLed.
    pub returning: bool,
    /// VisitingLed.
    pub visiting: bool,
}

/// The two buttons (from the simulator's next state).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Buttons {
    /// Start="On".
    pub start: bool,
    /// Stop="On".
    pub stop: bool,
}

/// `<Measures>`: what a robot receives every step (`protocol.md` §1.5).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measures {
    /// `Time`, the current cycle.
    pub time: u32,
    /// `Collision`, if available.
    pub collision: Option<bool>,
    /// `Compass` in degrees, if available.
    pub compass: Option<f64>,
    /// `Ground`, if available (−1 = no target).
    pub ground: Option<i32>,
    /// IR readings in id order.
    pub ir: Vec<IrReading>,
    /// Beacon readings in id order.
    pub beacons: Vec<BeaconReading>,
    /// GPS, if on.
    pub gps: Option<GpsReading>,
    /// The line sensor: always there at the 2026 level, never at 2022.
    pub line: Option<LineReading>,
    /// Messages heard this step.
    pub messages: Vec<HeardMessage>,
    /// Score sensor, if on.
    pub score: Option<ScoreReport>,
    /// LED states.
    pub leds: Leds,
    /// Buttons.
    pub buttons: Buttons,
}

pub(crate) fn on_off(on: bool) -> &'static str {
    if on {
        "On"
    } else {
        "Off"
    }
}

pub(crate) fn yes_no(yes: bool) -> &'static str {
    if yes {
        "Yes"
    } else {
        "No"
    }
}

pub(crate) fn true_false(t: bool) -> &'static str {
    if t {
        "True"
    } else {
        "False"
    }
}

/// `\t\t<BeaconSensor …/>\n` lines, shared with the log writer.
pub(crate) fn write_beacons(out: &mut String, beacons: &[BeaconReading]) {
    for beacon in beacons {
        let value = match beacon.value {
            BeaconValue::Visible(deg) => g(deg),
            BeaconValue::NotVisible => "NotVisible".to_string(),
        };
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "\t\t<BeaconSensor Id=\"{}\" Value=\"{value}\"/>",
            d(i64::from(beacon.id))
        );
    }
}

/// `\t\t<GPS X Y />\n`, shared with the log writer.
pub(crate) fn write_gps(out: &mut String, gps: &GpsReading) {
    let _ = write!(out, "\t\t<GPS X=\"{}\" Y=\"{}\" ", g(gps.x), g(gps.y));
    if let Some(dir) = gps.dir {
        let _ = write!(out, " Dir=\"{}\" ", g(dir));
    }
    out.push_str("/>\n");
}

/// `\t</Sensors>` through `</Measures>\n`, shared with the log writer.
pub(crate) fn write_tail(out: &mut String, leds: Leds, buttons: Buttons) {
    let _ = write!(
        out,
        "\t</Sensors>\n\
         \t<Leds EndLed=\"{}\" ReturningLed=\"{}\" VisitingLed=\"{}\"/>\n\
         \t<Buttons Start=\"{}\" Stop=\"{}\"/>\n\
         </Measures>\n",
        on_off(leds.end),
        on_off(leds.returning),
        on_off(leds.visiting),
        on_off(buttons.start),
        on_off(buttons.stop),
    );
}

impl Measures {
    /// The Measures text, without the trailing NUL.
    pub fn to_xml(&self) -> String {
        let mut out = String::with_capacity(512);
        // Writing to a String cannot fail.
        let _ = write!(out, "<Measures Time=\"{}\">\n\t<Sensors", self.time);
        if let Some(collision) = self.collision {
            let _ = write!(out, " Collision=\"{}\"", yes_no(collision));
        }
        if let Some(compass) = self.compass {
            let _ = write!(out, " Compass=\"{}\"", g(compass));
        }
        if let Some(ground) = self.ground {
            let _ = write!(out, " Ground=\"{ground}\"");
        }
        out.push_str(">\n");
        for ir in &self.ir {
            let _ = writeln!(
                out,
                "\t\t<IRSensor Id=\"{}\" Value=\"{}\"/>",
                d(i64::from(ir.id)),
                g(ir.value)
            );
        }
        write_beacons(&mut out, &self.beacons);
        if let Some(gps) = &self.gps {
            write_gps(&mut out, gps);
        }
        if let Some(line) = &self.line {
            write_line_sensor(&mut out, line);
        }
        for message in &self.messages {
            let _ = writeln!(
                out,
                "\t\t<Message From=\"{}\">{}</Message>",
                d(i64::from(message.from)),
                cdata(&message.text)
            );
        }
        if let Some(score) = &self.score {
            let _ = writeln!(
                out,
                "\t\t<Score Score=\"{}\" ArrivalTime=\"{}\" ReturningTime=\"{}\" \
                 Collisions=\"{}\" Collision=\"{}\" VisitedMask=\"{}\" />",
                d(score.score),
                d(score.arrival_time),
                d(score.returning_time),
                d(score.collisions),
                true_false(score.collision),
                escape_attr(&score.visited_mask)
            );
        }
        write_tail(&mut out, self.leds, self.buttons);
        out
    }

    /// Parses a Measures datagram (anything from the first NUL on is ignored).
    pub fn parse(bytes: &[u8]) -> Result<Measures, Error> {
        let doc = xml::parse(&datagram_text(bytes), SOURCE)?;
        let mut measures = Measures::default();
        let mut message: Option<HeardMessage> = None;
        let mut depth_in_message = 0usize;
        let mut seen_root = false;
        for node in &doc.nodes {
            match node {
                Node::Start(element) => {
                    if depth_in_message > 0 {
                        depth_in_message += 1;
                    }
                    if !seen_root {
                        seen_root = true;
                        if element.name != "Measures" {
                            return Err(doc.unexpected(
                                element,
                                "a Measures datagram starts with <Measures Time>",
                            ));
                        }
                    }
                    if element.name == "Message" && message.is_none() {
                        message = Some(HeardMessage {
                            from: required_u32(&doc, element, "From")?,
                            text: String::new(),
                        });
                        depth_in_message = 1;
                    } else {
                        read_element(&doc, element, &mut measures)?;
                    }
                }
                Node::End => {
                    if depth_in_message > 0 {
                        depth_in_message -= 1;
                        if depth_in_message == 0 {
                            measures.messages.extend(message.take());
                        }
                    }
                }
                Node::Text(text) => {
                    if let (Some(message), 1) = (message.as_mut(), depth_in_message) {
                        message.text.push_str(text);
                    }
                }
            }
        }
        Ok(measures)
    }
}

fn required_u32(doc: &Document, element: &Element, name: &str) -> Result<u32, Error> {
    doc.u32_attr(element, name)?
        .ok_or_else(|| doc.missing(element, name))
}

fn required_f64(doc: &Document, element: &Element, name: &str) -> Result<f64, Error> {
    doc.f64_attr(element, name)?
        .ok_or_else(|| doc.missing(element, name))
}

fn read_i64(doc: &Document, element: &Element, name: &str) -> Result<i64, Error> {
    Ok(doc.i32_attr(element, name)?.map(i64::from).unwrap_or(0))
}

/// Reads one known element into `measures`; unknown elements are ignored.
fn read_element(doc: &Document, element: &Element, measures: &mut Measures) -> Result<(), Error> {
    let is_on = |name: &str| element.attr(name) == Some("On");
    match element.name.as_str() {
        "Measures" => measures.time = required_u32(doc, element, "Time")?,
        "Sensors" => {
            if let Some(collision) = element.attr("Collision") {
                measures.collision = Some(collision == "Yes");
            }
            if let Some(compass) = doc.f64_attr(element, "Compass")? {
                measures.compass = Some(compass);
            }
            if let Some(ground) = doc.i32_attr(element, "Ground")? {
                measures.ground = Some(ground);
            }
        }
        "IRSensor" => measures.ir.push(IrReading {
            id: required_u32(doc, element, "Id")?,
            value: required_f64(doc, element, "Value")?,
        }),
        "BeaconSensor" => {
            let id = required_u32(doc, element, "Id")?;
            let value = match doc.required(element, "Value")? {
                "NotVisible" => BeaconValue::NotVisible,
                _ => BeaconValue::Visible(required_f64(doc, element, "Value")?),
            };
            measures.beacons.push(BeaconReading { id, value });
        }
        "GPS" => {
            measures.gps = Some(GpsReading {
                x: required_f64(doc, element, "X")?,
                y: required_f64(doc, element, "Y")?,
                dir: doc.f64_attr(element, "Dir")?,
            });
        }
        "LineSensor" => {
            let value = doc.required(element, "Value")?;
            measures.line = Some(LineReading::from_value_text(value).ok_or_else(|| {
                doc.unexpected(
                    element,
                    "a LineSensor Value is 7 characters, each 0 or 1 (element 0 first)",
                )
            })?);
        }
        "Score" => {
            measures.score = Some(ScoreReport {
                score: read_i64(doc, element, "Score")?,
                arrival_time: read_i64(doc, element, "ArrivalTime")?,
                returning_time: read_i64(doc, element, "ReturningTime")?,
                collisions: read_i64(doc, element, "Collisions")?,
                collision: element.attr("Collision") == Some("True"),
                visited_mask: element.attr("VisitedMask").unwrap_or_default().to_string(),
            });
        }
        "Leds" => {
            measures.leds = Leds {
                end: is_on("EndLed"),
                returning: is_on("ReturningLed"),
                visiting: is_on("VisitingLed"),
            };
        }
        "Buttons" => {
            measures.buttons = Buttons {
                start: is_on("Start"),
                stop: is_on("Stop"),
            };
        }
        _ => {}
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ir(values: [f64; 4]) -> Vec<IrReading> {
        values
            .iter()
            .enumerate()
            .map(|(id, &value)| IrReading {
                id: id as u32,
                value,
            })
            .collect()
    }

    #[test]
    fn nothing_available_gives_a_bare_sensors_tag() {
        let m = Measures {
            buttons: Buttons {
                start: false,
                stop: true,
            },
            ..Measures::default()
        };
        assert_eq!(
            m.to_xml(),
            "<Measures Time=\"0\">\n\t<Sensors>\n\t</Sensors>\n\
             \t<Leds EndLed=\"Off\" ReturningLed=\"Off\" VisitingLed=\"Off\"/>\n\
             \t<Buttons Start=\"Off\" Stop=\"On\"/>\n</Measures>\n"
        );
        assert_eq!(Measures::parse(m.to_xml().as_bytes()), Ok(m));
    }

    #[test]
    fn gps_with_dir_has_the_original_double_space() {
        let m = Measures {
            gps: Some(GpsReading {
                x: 1.0,
                y: 2.0,
                dir: Some(3.0),
            }),
            ..Measures::default()
        };
        assert!(m
            .to_xml()
            .contains("\t\t<GPS X=\"1\" Y=\"2\"  Dir=\"3\" />\n"));
        assert_eq!(Measures::parse(m.to_xml().as_bytes()), Ok(m));
    }

    #[test]
    fn negative_scores_print_with_d() {
        let m = Measures {
            score: Some(ScoreReport {
                score: -15,
                arrival_time: 0,
                returning_time: 0,
                collisions: 3,
                collision: true,
                visited_mask: "01".into(),
            }),
            ir: ir([0.5, 1.9, 2.2, 0.6]),
            ..Measures::default()
        };
        let text = m.to_xml();
        assert!(text.contains(
            "\t\t<Score Score=\"-15\" ArrivalTime=\"0\" ReturningTime=\"0\" Collisions=\"3\" \
             Collision=\"True\" VisitedMask=\"01\" />\n"
        ));
        assert_eq!(Measures::parse(text.as_bytes()), Ok(m));
    }

    #[test]
    fn messages_keep_their_text() {
        let m = Measures {
            messages: vec![
                HeardMessage {
                    from: 1,
                    text: "hello".into(),
                },
                HeardMessage {
                    from: 2,
                    text: "a]]>b <&>".into(),
                },
            ],
            ..Measures::default()
        };
        let text = m.to_xml();
        assert!(text.contains("\t\t<Message From=\"1\"><![CDATA[hello]]></Message>\n"));
        assert_eq!(Measures::parse(text.as_bytes()), Ok(m));
    }

    /// The first Measures of the upstream capture of `upstream-2026.md` §6.2 (rmi-2223/C2 with
    /// GPS and score sensor): GPS → LineSensor → Score.
    const UPSTREAM_GPS_LINE_SCORE: &str = "<Measures Time=\"1\">\n\t<Sensors Collision=\"No\" Compass=\"0\" Ground=\"0\">\n\t\t<IRSensor Id=\"0\" Value=\"0.1\"/>\n\t\t<IRSensor Id=\"1\" Value=\"0.5\"/>\n\t\t<IRSensor Id=\"2\" Value=\"0\"/>\n\t\t<IRSensor Id=\"3\" Value=\"0.2\"/>\n\t\t<GPS X=\"844.2\" Y=\"404.4\" />\n\t\t<LineSensor Value=\"0011100\" />\n\t\t<Score Score=\"0\" ArrivalTime=\"0\" ReturningTime=\"0\" Collisions=\"0\" Collision=\"False\" VisitedMask=\"0\" />\n\t</Sensors>\n\t<Leds EndLed=\"Off\" ReturningLed=\"Off\" VisitingLed=\"Off\"/>\n\t<Buttons Start=\"On\" Stop=\"Off\"/>\n</Measures>\n";

    #[test]
    fn line_sensor_sits_between_gps_and_score_byte_for_byte() {
        let m = Measures::parse(UPSTREAM_GPS_LINE_SCORE.as_bytes()).expect("upstream Measures");
        assert_eq!(
            m.line,
            Some(LineReading([false, false, true, true, true, false, false]))
        );
        assert_eq!(m.gps.map(|g| (g.x, g.y)), Some((844.2, 404.4)));
        assert!(m.score.is_some());
        assert_eq!(m.to_xml(), UPSTREAM_GPS_LINE_SCORE);
        let without = Measures { line: None, ..m };
        assert_eq!(
            without.to_xml().len() + 33,
            UPSTREAM_GPS_LINE_SCORE.len(),
            "the line adds 33 bytes"
        );
        assert!(!without.to_xml().contains("LineSensor"));
    }

    #[test]
    fn line_sensor_value_is_seven_bits() {
        let bits = [true, false, false, false, false, false, true];
        assert_eq!(LineReading(bits).value_text(), "1000001");
        assert_eq!(
            LineReading::from_value_text("1000001"),
            Some(LineReading(bits))
        );
        for bad in ["", "000000", "00000000", "0000002", "000 000"] {
            assert_eq!(LineReading::from_value_text(bad), None, "{bad:?}");
            let datagram = format!(
                "<Measures Time='1'><Sensors><LineSensor Value='{bad}'/></Sensors></Measures>"
            );
            assert!(Measures::parse(datagram.as_bytes()).is_err(), "{bad:?}");
        }
        let no_value = b"<Measures Time='1'><Sensors><LineSensor/></Sensors></Measures>";
        assert!(Measures::parse(no_value).is_err());
    }

    #[test]
    fn parse_is_strict_about_what_pclient_needs() {
        for bad in [
            &b"<Measures/>"[..],
            b"<Measures Time='x'/>",
            b"<Reply Status='Ok'/>",
            b"<Measures Time='1'><Sensors><IRSensor Id='0'/></Sensors></Measures>",
            b"<Measures Time='1'><Sensors><GPS X='1'/></Sensors></Measures>",
            b"<Measures Time='1'><Sensors Compass='north'/></Measures>",
            b"<Measures Time='1'>",
        ] {
            assert!(
                Measures::parse(bad).is_err(),
                "{}",
                String::from_utf8_lossy(bad)
            );
        }
        let m =
            Measures::parse(b"<Measures Time='4'><Extra/><Sensors Collision='Yes'/></Measures>")
                .expect("unknown elements are ignored");
        assert_eq!((m.time, m.collision), (4, Some(true)));
    }
}
