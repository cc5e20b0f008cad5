//! The simulator's answer to a registration (`protocol.md` §1.4.3; `cbclient.cpp:45-92`).
//!
//! * Accepted: `<Reply Status="Ok">\n\t` + the Parameters XML ([`Params::to_xml`]) +
//!   `</Reply>\n`, the same for robots, viewers and panels ([`reply_ok`]).
//! * Refused: exactly [`REPLY_REFUSED`].
//!
//! Both go through [`crate::frame`] for the trailing NUL: the default Reply is then 742 bytes and
//! the C1 one 815 (both verified against the original).
//!
//! [`Reply::parse`] is the client side (our agent, tests): the root must be `<Reply>`;
//! `Status="Ok"` needs a `<Parameters>` child carrying `NBeacons` (pClient needs it too), read
//! over [`Params::default`] with the Reply's spellings (`CollisionLatency`, `ShowActions`);
//! `Status="Refused"` is a refusal; anything else is an error.
use crate::params::Dialect;
use crate::xml::{self, datagram_text};
use crate::{Error, Params};

const SOURCE: &str = "Reply datagram";

/// The refusal, without its NUL (34 bytes once framed).
pub const REPLY_REFUSED: &str = "<Reply Status=\"Refused\"></Reply>\n";

/// The acceptance reply for the given parameters and number of lab beacons, without its NUL.
pub fn reply_ok(params: &Params, n_beacons: usize) -> String {
    format!(
        "<Reply Status=\"Ok\">\n\t{}</Reply>\n",
        params.to_xml(n_beacons)
    )
}

/// What a Reply's `<Parameters>` carries.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplyParams {
    /// The parameters, absent attributes at their defaults.
    pub params: Params,
    /// `NBeacons`: the number of beacons in the lab.
    pub n_beacons: u32,
}

/// A parsed Reply.
#[derive(Debug, Clone, PartialEq)]
pub enum Reply {
    /// `Status="Ok"`.
    Ok(ReplyParams),
    /// `Status="Refused"`.
    Refused,
}

impl Reply {
    /// Parses a Reply datagram (anything from the first NUL on is ignored).
    pub fn parse(bytes: &[u8]) -> Result<Reply, Error> {
        let doc = xml::parse(&datagram_text(bytes), SOURCE)?;
        let tree = doc.tree();
        let root = tree.element;
        if root.name != "Reply" {
            return Err(doc.unexpected(root, "a Reply starts with <Reply Status>"));
        }
        match doc.required(root, "Status")? {
            "Refused" => Ok(Reply::Refused),
            "Ok" => {
                let Some(element) = tree
                    .children
                    .iter()
                    .map(|child| child.element)
                    .find(|element| element.name == "Parameters")
                else {
                    return Err(doc.missing(root, "Parameters (child element)"));
                };
                let mut params = Params::default();
                params.apply(&doc, element, Dialect::Reply)?;
                let n_beacons = doc
                    .u32_attr(element, "NBeacons")?
                    .ok_or_else(|| doc.missing(element, "NBeacons"))?;
                Ok(Reply::Ok(ReplyParams { params, n_beacons }))
            }
            other => Err(doc.invalid(root, "Status", other, "expected \"Ok\" or \"Refused\"")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame;

    /// `protocol.md` §1.4.3, the default Reply [verified, 742 bytes with the NUL].
    const DEFAULT_REPLY: &str = "<Reply Status=\"Ok\">\n\
\t<Parameters SimTime=\"1800\" CycleTime=\"50\"\n\
\t\tCompassNoise=\"2\" BeaconNoise=\"2\" ObstacleNoise=\"0.1\"\n\
\t\tMotorsNoise=\"1.5\" KeyTime=\"1350\"\n\
\t\tGPS=\"Off\" GPSLinNoise=\"0.5\" GPSDirNoise=\"5\" \n\
\t\tBeaconSensor=\"Off\" \n\
\t\tCompassSensor=\"On\" \n\
\t\tScoreSensor=\"Off\" ShowActions=\"True\" NBeacons=\"1\" \n\
\t\tNRequestsPerCycle=\"0\" \n\
\t\tObstacleRequestable=\"Off\" BeaconRequestable=\"Off\" \n\
\t\tGroundRequestable=\"Off\" CompassRequestable=\"Off\"\n\
\t\tCollisionRequestable=\"Off\"\n\
\t\tObstacleLatency=\"0\" BeaconLatency=\"0\" \n\
\t\tGroundLatency=\"0\" CompassLatency=\"0\"\n\
\t\tCollisionLatency=\"0\"\n\
\t\tBeaconAperture=\"3.141593\"\n\
\t\tReturnTimePenalty=\"25\" ArrivalTimePenalty=\"100\" \n\
\t\tCollisionWallPenalty=\"2\" CollisionRobotPenalty=\"2\" \n\
\t\tTargetReward=\"100\" HomeReward=\"100\"\n\
/>\n\
</Reply>\n";

    #[test]
    fn default_reply_is_the_verified_742_bytes() {
        let text = reply_ok(&Params::default(), 1);
        assert_eq!(text, DEFAULT_REPLY);
        assert_eq!(frame(&text).len(), 742);
    }

    #[test]
    fn refused_is_34_bytes_framed() {
        assert_eq!(frame(REPLY_REFUSED).len(), 34);
        assert_eq!(Reply::parse(&frame(REPLY_REFUSED)), Ok(Reply::Refused));
    }

    #[test]
    fn parse_reads_back_what_reply_ok_writes() {
        let params = Params {
            collision_latency: 4,
            show_actions: false,
            // %f keeps 6 decimals: π would come back as 3.141593.
            beacon_aperture: 1.25,
            lab: Some("x.xml".into()),
            ..Params::default()
        };
        let reply = Reply::parse(&frame(&reply_ok(&params, 3))).expect("valid");
        assert_eq!(
            reply,
            Reply::Ok(ReplyParams {
                params,
                n_beacons: 3
            })
        );
    }

    #[test]
    fn bad_replies_fail() {
        for bad in [
            &b"<Reply/>"[..],
            b"<Reply Status='Ok'/>",
            b"<Reply Status='Ok'><Parameters/></Reply>",
            b"<Reply Status='Maybe'/>",
            b"<Measures Time='0'/>",
            b"<Reply Status='Ok'><Parameters NBeacons='x'/></Reply>",
        ] {
            assert!(
                Reply::parse(bad).is_err(),
                "{}",
                String::from_utf8_lossy(bad)
            );
        }
    }
}
