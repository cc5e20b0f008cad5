//! Stage 5, UpdateSensors (`physics.md` §2.5, §5–§11; `cbsimulator.cpp:978-988`): for every robot
//! that is not REMOVED, in slot order, every sensor in the fixed order Collision, Ground, Compass,
//! IRSensor0..3, GPS, LineSensor (2026), Beacon0..B−1 (`crate::sensors`; `upstream-2026.md`
//! §2.1). Runs in every step, RUNNING or not.
use ciberpath_proto::RobotState;

use super::Simulator;
use crate::sensors::World;

impl Simulator {
    /// UpdateSensors: every robot that is not REMOVED, in slot order.
    pub(super) fn update_sensors(&mut self) {
        let Simulator {
            lab,
            walls,
            robots,
            rng,
            others,
            noise,
            params,
            gps_offset,
            floor,
            ..
        } = self;
        let world = World {
            walls,
            targets: &lab.targets,
            beacons: &lab.beacons,
            noise: *noise,
            aperture: params.beacon_aperture,
            gps_offset: *gps_offset,
            floor,
        };
        for i in 0..robots.len() {
            let Some(r) = &robots[i] else { continue };
            if r.state == RobotState::Removed {
                continue;
            }
            others.clear();
            for (j, other) in robots.iter().enumerate() {
                if let Some(o) = other {
                    if j != i && o.state != RobotState::Removed {
                        others.push(o.center());
                    }
                }
            }
            if let Some(r) = robots[i].as_mut() {
                let collided = r.collided();
                let (pose, angles) = (r.pose, r.ir_angles);
                r.sensors
                    .update(pose, collided, &angles, others, &world, rng);
            }
        }
    }
}
