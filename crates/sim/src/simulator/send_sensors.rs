//! Stage 6, SendSensors (`physics.md` §2.6, §11, §13 "Messages"; `cbsimulator.cpp:994-1006`):
//! the Measures of every robot that is not REMOVED, with the values as they were at send time
//! (before stage 8), and what stage 7 shows.
use ciberpath_proto::{Buttons, HeardMessage, Measures, RobotState};

use super::{SimState, Simulator, MESSAGE_RANGE};
use crate::geometry::distance;
use crate::robot::{beacon_request, gps_request, ir_request, Robot};

impl Simulator {
    /// What stages 6 and 7 send: the buttons, which robots get Measures, the states viewers see;
    /// also the first cycle each LED was seen on.
    pub(super) fn remember_sent(&mut self) {
        self.buttons_sent = Buttons {
            start: self.next_state == SimState::Running,
            stop: self.next_state == SimState::Stopped,
        };
        let time = self.time;
        for r in self.robots.iter_mut().flatten() {
            r.sent = r.state != RobotState::Removed;
            r.view_state = r.state;
            let lit = [r.leds.visiting, r.leds.returning, r.leds.end];
            for (first, on) in r.stats.first_lit.iter_mut().zip(lit) {
                if on && first.is_none() {
                    *first = Some(time);
                }
            }
        }
    }

    /// Stage 6: the Measures robot `id` was sent in the last step, `None` if it is not
    /// registered or got none (REMOVED, or registered after that step).
    pub fn measures(&self, id: u32) -> Option<Measures> {
        let r = self.slot(id)?;
        if !r.sent {
            return None;
        }
        let p = &self.params;
        let available = |requestable: bool, i: usize| !requestable || r.was_requested(i);
        Some(Measures {
            time: self.time,
            collision: available(p.collision_requestable, 0).then(|| r.sensors.collision_value()),
            compass: (p.compass_sensor && available(p.compass_requestable, 2))
                .then(|| r.sensors.compass_value()),
            ground: available(p.ground_requestable, 1).then(|| r.sensors.ground_value()),
            ir: r.ir_readings(|i| available(p.obstacle_requestable, ir_request(i))),
            beacons: if p.beacon_sensor {
                r.beacon_readings(|b| available(p.beacon_requestable, beacon_request(b)))
            } else {
                Vec::new()
            },
            gps: (p.gps && available(false, gps_request())).then(|| r.gps_reading()),
            line: r.sensors.line_value(),
            messages: self.heard_by(r),
            score: p.score_sensor.then(|| r.score_report()),
            leds: r.leds,
            buttons: self.buttons_sent,
        })
    }

    /// The Say messages robot `r` hears: every registered robot within 8.0 (itself included)
    /// that said something this step, in slot order.
    fn heard_by(&self, r: &Robot) -> Vec<HeardMessage> {
        self.robots
            .iter()
            .enumerate()
            .filter_map(|(i, s)| {
                let s = s.as_ref()?;
                (distance(s.center(), r.center()) < MESSAGE_RANGE && !s.say.is_empty()).then(|| {
                    HeardMessage {
                        from: i as u32 + 1,
                        text: s.say.clone(),
                    }
                })
            })
            .collect()
    }
}
