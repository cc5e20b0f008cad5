//! The beacons of a lab as the estimate stage uses them without a compass (the rmi-2122 C5,
//! `physics.md` §8): where each one is, the start heading the first readings give, and which
//! readings the filter fuses ([`PoseFilter::update_beacon`]).
//!
//! * **Where.** In every rmi-2122 lab beacon 0 stands on the start (`physics.md` §16): at the
//!   agent frame's origin from the first cycle. Every other beacon b stands on target b, at a
//!   cell's centre: it is known from the first cycle the ground sensor reads b (the robot's
//!   centre is then within 0.5 of the target's, §7), at the centre of the cell the estimate is
//!   in.
//! * **The start heading.** The robot starts exactly on beacon 0, where the simulator's bearing
//!   is that of coincident points, −90° absolute (`physics.md` §1.1), so beacon 0 reads
//!   wrap(−90° − θ) + noise until the robot first moves: about −90 facing 0°, 0 facing −90°,
//!   +90 facing 180°, and outside a ±90° aperture NotVisible facing 90° (and half the time at 0°
//!   and 180°, where the noise puts it just outside). A visible reading gives the heading,
//!   snapped to a quarter turn; after [`START_READINGS`] readings all NotVisible it is 90°.
//!   Until then the heading is not settled ([`Beacons::start_heading`]) and the agent holds
//!   still. Without beacon readings (C1) the heading stays the assumed 0°.
//! * **Which readings.** A visible bearing of a known beacon once the robot has moved, when the
//!   beacon is at least [`MIN_DISTANCE`] from the estimate (nearer, the position's uncertainty
//!   makes the bearing's linearisation wrong) and the reading is inside the aperture by
//!   [`APERTURE_MARGIN_SIGMAS`] σ (nearer its edge the noisy values beyond it are NotVisible,
//!   so the visible ones are biased inwards; with an aperture of π nothing is cut off).
use ciberpath_proto::{BeaconReading, BeaconValue};

use super::filter::{FilterParams, PoseFilter};
use crate::ir_model::Pose;
use crate::map::Cell;
use crate::perception::nearest_dir;

/// NotVisible readings of beacon 0 at the start after which the robot is taken to face 90°:
/// facing 0° or 180°, each reading is visible with probability ½, so 16 all NotVisible happen
/// once in 65 536 starts.
pub const START_READINGS: u32 = 16;
/// Least distance (lab units) from the estimate to a beacon for its bearing to be fused.
pub const MIN_DISTANCE: f64 = 1.0;
/// How far inside the aperture (in σ of the beacon noise) a reading must be to be fused.
pub const APERTURE_MARGIN_SIGMAS: f64 = 2.0;

/// The start heading (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum StartHeading {
    /// Beacon 0 read NotVisible this many times so far, the robot still on it.
    Unsettled(u32),
    /// Known, or no longer to be learnt (the robot moved).
    Settled,
}

/// The beacons' positions and the start heading: see the module documentation.
#[derive(Debug, Clone)]
pub struct Beacons {
    /// The known positions (agent frame) by beacon id.
    known: Vec<Option<(f64, f64)>>,
    start_heading: StartHeading,
}

impl Default for Beacons {
    fn default() -> Self {
        Beacons::new()
    }
}

impl Beacons {
    /// At the start: beacon 0 at the origin, the heading not settled.
    pub fn new() -> Beacons {
        Beacons {
            known: vec![Some((0.0, 0.0))],
            start_heading: StartHeading::Unsettled(0),
        }
    }

    /// The known position of beacon `id` (agent frame).
    pub fn position(&self, id: u32) -> Option<(f64, f64)> {
        self.known.get(id as usize).copied().flatten()
    }

    /// Whether the start heading is settled: see the module documentation.
    pub fn heading_settled(&self) -> bool {
        self.start_heading == StartHeading::Settled
    }

    /// A cycle at the start, the robot not moved yet, with these `readings`: the start heading
    /// (radians, a quarter turn) when this cycle settles it. Without a reading of beacon 0 it
    /// is settled as it is (`None`). Once the robot moves, call [`Beacons::settle`].
    pub fn start_heading(&mut self, readings: &[BeaconReading]) -> Option<f64> {
        let StartHeading::Unsettled(not_visible) = self.start_heading else {
            return None;
        };
        let Some(home) = readings.iter().find(|r| r.id == 0) else {
            self.start_heading = StartHeading::Settled;
            return None;
        };
        let heading_deg = match home.value {
            BeaconValue::Visible(bearing_deg) => -90.0 - bearing_deg,
            BeaconValue::NotVisible if not_visible + 1 >= START_READINGS => 90.0,
            BeaconValue::NotVisible => {
                self.start_heading = StartHeading::Unsettled(not_visible + 1);
                return None;
            }
        };
        self.start_heading = StartHeading::Settled;
        Some(
            nearest_dir(heading_deg.to_radians())
                .heading_deg()
                .to_radians(),
        )
    }

    /// The start heading is no longer learnt: the robot has moved, or a compass gives it.
    pub fn settle(&mut self) {
        self.start_heading = StartHeading::Settled;
    }

    /// Learns target `ground`'s beacon (the ground sensor's value) at the centre of the cell the
    /// estimate `pose` is in, the first time it is read. Beacon 0 is the start's, known.
    pub fn learn(&mut self, ground: Option<i32>, pose: Pose) {
        let Some(id) = ground.and_then(|g| usize::try_from(g).ok()) else {
            return;
        };
        if id == 0 || self.position(id as u32).is_some() {
            return;
        }
        let Some(cell) = Cell::containing(pose.x, pose.y) else {
            return;
        };
        if self.known.len() <= id {
            self.known.resize(id + 1, None);
        }
        self.known[id] = Some(cell.centre());
    }

    /// Fuses the bearings of `readings` the module documentation says to; returns how many
    /// passed the gate.
    pub fn fuse(
        &self,
        filter: &mut PoseFilter,
        params: &FilterParams,
        readings: &[BeaconReading],
    ) -> usize {
        // All round (an aperture of π, the default) nothing is cut off.
        let inside_deg = if params.beacon_aperture < std::f64::consts::PI {
            params.beacon_aperture.to_degrees() - APERTURE_MARGIN_SIGMAS * params.beacon_sigma_deg
        } else {
            f64::INFINITY
        };
        let mut fused = 0;
        for reading in readings {
            let BeaconValue::Visible(bearing_deg) = reading.value else {
                continue;
            };
            let Some(beacon) = self.position(reading.id) else {
                continue;
            };
            let pose = filter.pose();
            let far = (beacon.0 - pose.x).hypot(beacon.1 - pose.y) >= MIN_DISTANCE;
            if far && bearing_deg.abs() <= inside_deg && filter.update_beacon(bearing_deg, beacon) {
                fused += 1;
            }
        }
        fused
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn home(value: BeaconValue) -> Vec<BeaconReading> {
        vec![
            BeaconReading { id: 0, value },
            BeaconReading {
                id: 1,
                value: BeaconValue::NotVisible,
            },
        ]
    }

    #[test]
    fn a_visible_reading_on_the_start_beacon_gives_the_start_heading() {
        // wrap(−90° − θ): −90 facing east, 0 facing south, +90 facing west (a rounded reading
        // off by the noise snaps to the same quarter turn).
        for (bearing, heading_deg) in [(-90.0, 0.0), (-88.0, 0.0), (1.0, -90.0), (87.0, 180.0)] {
            let mut beacons = Beacons::new();
            let heading = beacons.start_heading(&home(BeaconValue::Visible(bearing)));
            assert_eq!(heading, Some(f64::to_radians(heading_deg)), "{bearing}");
            assert!(beacons.heading_settled());
            assert_eq!(
                beacons.start_heading(&home(BeaconValue::Visible(0.0))),
                None
            );
        }
    }

    #[test]
    fn a_start_beacon_never_visible_means_facing_north() {
        let mut beacons = Beacons::new();
        for _ in 1..START_READINGS {
            assert_eq!(beacons.start_heading(&home(BeaconValue::NotVisible)), None);
            assert!(!beacons.heading_settled());
        }
        let heading = beacons.start_heading(&home(BeaconValue::NotVisible));
        assert_eq!(heading, Some(90f64.to_radians()));
        assert!(beacons.heading_settled());
    }

    #[test]
    fn without_beacon_readings_or_once_moved_the_heading_is_settled_as_it_is() {
        let mut none = Beacons::new();
        assert_eq!(none.start_heading(&[]), None);
        assert!(none.heading_settled());
        let mut moved = Beacons::new();
        moved.start_heading(&home(BeaconValue::NotVisible));
        moved.settle();
        assert!(moved.heading_settled());
        assert_eq!(
            moved.start_heading(&home(BeaconValue::Visible(-90.0))),
            None
        );
    }

    #[test]
    fn a_target_s_beacon_is_learnt_at_its_cell_centre_once() {
        let mut beacons = Beacons::new();
        let pose = |x, y| Pose { x, y, theta: 0.0 };
        beacons.learn(Some(-1), pose(4.2, -1.8));
        beacons.learn(Some(0), pose(4.2, -1.8));
        assert_eq!(beacons.position(0), Some((0.0, 0.0)));
        assert_eq!(beacons.position(2), None);
        beacons.learn(Some(2), pose(4.2, -1.8));
        beacons.learn(Some(2), pose(6.0, 0.0));
        assert_eq!(beacons.position(2), Some((4.0, -2.0)));
        assert_eq!(beacons.position(1), None);
    }

    #[test]
    fn only_far_enough_readings_inside_the_aperture_are_fused() {
        let params = FilterParams {
            beacon_aperture: std::f64::consts::FRAC_PI_2,
            ..FilterParams::default()
        };
        let fused = |x: f64, theta_deg: f64, bearing: f64| {
            let start = Pose {
                x,
                y: 0.0,
                theta: theta_deg.to_radians(),
            };
            let mut filter = PoseFilter::new(start, 0.01, 0.05, params.clone());
            let readings = home(BeaconValue::Visible(bearing));
            Beacons::new().fuse(&mut filter, &params, &readings)
        };
        // 4 east of the beacon facing 90°: it is 90° to the left, at the aperture's edge.
        assert_eq!(fused(4.0, 90.0, 90.0), 0);
        // Facing 120°, it is 60° to the left: fused.
        assert_eq!(fused(4.0, 120.0, 60.0), 1);
        // As near as half a cell: not fused.
        assert_eq!(fused(0.5, 120.0, 60.0), 0);
    }
}
