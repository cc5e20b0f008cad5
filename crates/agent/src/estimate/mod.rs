//! The estimate stage: from a cycle's Measures to the [`Estimate`] of the robot's pose.
//!
//! * [`filter`]: the extended Kalman filter over (X, Y, Θ, o_r, o_l) and its models.
//! * [`gps`]: the GPS offset, learnt against the filter's own estimate (challenges 1 and 2).
//! * [`beacons`]: the beacons' positions and the start heading they give without a compass.
//! * [`Estimator`]: the stage. At the first Measures it starts the filter at the start cell's
//!   centre, facing the compass reading snapped to a quarter turn (the robot starts facing 0°,
//!   90°, 180° or −90°), or without a compass facing 0°, until the start beacon says otherwise
//!   ([`Beacons::start_heading`]; [`Estimator::heading_settled`] tells when it is settled).
//!   Then, every cycle (`physics.md` §2: the Actions sent after Measures t are applied in cycle
//!   t+1):
//!
//!   1. **predict**, while the simulator runs, one cycle per step of `Time` since the last
//!      Measures (more than one when Measures were missed) with the powers sent before; the
//!      translation of the last one is cancelled when the Measures report a collision. When
//!      the filter weighs lost commands ([`FilterParams::command_loss`], [`lost`]), a large
//!      change of command forks the alternative that the first of those cycles kept the
//!      previous input (a command lost, or late: an agent too slow for a cycle sends its
//!      answer after the next step and finds two Measures queued);
//!   2. **compass** update; **without a compass**, the **beacon** bearings instead
//!      ([`Beacons::fuse`], as in the rmi-2122 C5; none when the beacon sensor is off);
//!   3. **GPS** update with the reading minus its learnt offset, when the GPS is used;
//!   4. **IR** updates, except on a collision cycle: each reading the believed walls around the
//!      robot's cell explain ([`crate::scene`] with unknown walls uncertain) and that is near
//!      enough to be informative; with a compass and no lost-command alternative weighed, only
//!      where they explain it at every pose [`FUSE_DOUBT`] from the estimate too.
//!      **Without a compass** (Measures with no `Compass`, as in the rmi-2122 C1 and C5) the
//!      heading has no other source than these walls, so a reading the
//!      certain walls cannot explain only because a Closed wall may be the border or an inner
//!      wall (the maze's extent not known yet, 0.1 of thickness in doubt) is fused too: when the
//!      two bounds of [`Unknowns::Absent`] and [`Unknowns::Present`] agree within
//!      [`THICKNESS_DOUBT`], at their mean, with half their difference as extra σ
//!      ([`PoseFilter::update_ir_doubtful`]). That doubt is a bias, the same for every reading
//!      of the wall, not a noise that averages out: a sensor's reading fused so after `n`
//!      cycles in a row of it carries the doubt × √(1 + n), so that a run of them weighs about
//!      as much as a few (fused each at the plain doubt, they held the heading at the wall's
//!      mean placement: on gen-c5-s8-041 at noise seed 2, the robot turned 4° right while
//!      starting off, the estimate was pulled 1.7° left by one reading, and the heading ended
//!      12° out by cycle 66, 8 collisions). Over 1400 runs of generated C5 labs not tuned on
//!      (`bench --challenge c5 --generate 50 --seed S --seeds 2`, S = 8, 10–21, and seed 7 at
//!      `--loops 0.3`) the runs failing went from 5 to 3 and those colliding from 7 to 2 (9 runs
//!      failing or colliding to 3; with × √(1 + 2n), 7; with × √(1 + n/2), 6). With a compass
//!      nothing changes.
//!      Also without a compass, a sensor whose readings of the known walls keep failing the
//!      gate, each showing a wall nearer than the estimate puts it, moves the position, and a
//!      reading far farther than them is left out however wide the gate
//!      ([`PoseFilter::update_ir_or_doubt_position`]): over 3300 generated C5 runs not tuned on
//!      (the 1400 and seeds 22–40), failing 9 → 3 and colliding 10 → 1; the official C5 lab
//!      over 300 lossy links (`--drop-actions 0.05 --late-actions 0.05`) 259 successes against
//!      231. With a compass a reading that fails the gate is only left out (the nearer rule
//!      moved an estimate that was right towards a wall the map lacked, over a lossy link).
//!
//! Frame: lab units, origin at the start cell's centre, X east, Y north, Θ counter-clockwise from
//! east in radians.
pub mod beacons;
pub mod filter;
pub mod gps;
pub mod lost;

use ciberpath_proto::Measures;

pub use beacons::Beacons;
pub use filter::{
    bearing_model, motion_jacobian, motion_model, wrap, FilterParams, PoseFilter, BLIND_SCORE_CAP,
};
pub use gps::{GpsOffset, GPS_WINDOW};
pub use lost::Hypotheses;

use crate::control::Wheels;
use crate::ir_model::{explains_near, poses_around, predict, IrPrediction, Pose, Scene};
use crate::map::{Cell, GridMap};
use crate::perception::nearest_dir;
use crate::scene::{scene, Unknowns};

/// A reading is used by the filter only when the predicted distance is below this (the 1/d
/// noise makes farther ones nearly uninformative).
const IR_USEFUL_DISTANCE: f64 = 1.6;
/// Largest difference of the two bounds' distances (lab units) for a reading to be fused
/// without a compass (module documentation): one wall's thickness in doubt, at a slant.
pub const THICKNESS_DOUBT: f64 = 0.25;
/// σ of the start position (lab units): the robot starts on its cell's centre.
const START_SIGMA_XY: f64 = 0.01;
/// σ of the start heading (degrees) once snapped to a quarter turn.
const START_SIGMA_THETA_DEG: f64 = 1.0;

/// Whether the simulator is moving the robot: started, and EndLed not yet on.
pub fn is_running(measures: &Measures) -> bool {
    measures.buttons.start && !measures.leds.end
}

/// What the estimate stage hands on: the pose and what the controller needs of the filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The estimated pose after this cycle's updates.
    pub pose: Pose,
    /// The estimated motor outputs (o_r, o_l).
    pub motor_outputs: (f64, f64),
    /// σ of the position across the heading (lab units).
    pub sigma_across: f64,
    /// Whether this cycle's IR readings were fused (not on a collision cycle).
    pub walls_fused: bool,
}

#[cfg(test)]
impl Estimate {
    /// The estimate of a test on the noise-free model: `pose` and `motor_outputs` exact, the
    /// walls fused.
    pub(crate) fn exact(pose: Pose, motor_outputs: (f64, f64)) -> Estimate {
        Estimate {
            pose,
            motor_outputs,
            sigma_across: 0.0,
            walls_fused: true,
        }
    }
}

/// The estimate stage: see the module documentation.
#[derive(Debug, Clone)]
pub struct Estimator {
    params: FilterParams,
    ir_angles_rad: [f64; 4],
    /// Whether the GPS is fused when the Measures carry it.
    use_gps: bool,
    /// Started at the first Measures: the filter, and beside it after a large change of command
    /// the one that assumes it lost ([`lost`]).
    filter: Option<Hypotheses>,
    gps_offset: GpsOffset,
    beacons: Beacons,
    last_time: Option<u32>,
    /// By sensor, the cycles in a row its reading was fused with a wall's thickness in doubt.
    doubtful_runs: [u32; 4],
}

impl Estimator {
    /// An estimator waiting for its first Measures. `ir_angles_rad`: the IR sensors' rim angles
    /// by id; `use_gps`: fuse the GPS (σ [`FilterParams::gps_sigma`]) when the Measures carry it.
    pub fn new(params: FilterParams, ir_angles_rad: [f64; 4], use_gps: bool) -> Self {
        Estimator {
            params,
            ir_angles_rad,
            use_gps,
            filter: None,
            gps_offset: GpsOffset::default(),
            beacons: Beacons::new(),
            last_time: None,
            doubtful_runs: [0; 4],
        }
    }

    /// Whether the start heading is settled: with a compass from the first Measures; without
    /// one once the start beacon's readings have given it, or the robot has moved, or at once
    /// when there are no beacon readings ([`Beacons::start_heading`]). Until then the robot
    /// should stand still.
    pub fn heading_settled(&self) -> bool {
        self.beacons.heading_settled()
    }

    /// One cycle: `ir` holds this cycle's IR readings by sensor id, `sent` the powers sent after
    /// the last Measures (clamped, as the simulator applies them), `map` the believed walls.
    pub fn estimate(
        &mut self,
        measures: &Measures,
        ir: &[Option<f64>; 4],
        sent: Wheels,
        map: &GridMap,
    ) -> Estimate {
        let params = &self.params;
        let hypotheses = self.filter.get_or_insert_with(|| {
            Hypotheses::new(start(measures, params.clone()), params.command_loss)
        });
        let collided = measures.collision == Some(true);
        if is_running(measures) {
            let elapsed = match self.last_time {
                Some(last) => measures.time.saturating_sub(last),
                None => 0,
            };
            for k in 0..elapsed {
                let last = k + 1 == elapsed;
                hypotheses.predict(sent.right, sent.left, collided && last, k == 0);
            }
            if elapsed > 0 && sent != Wheels::STOP {
                self.beacons.settle();
            }
            hypotheses.update(PoseFilter::normalise);
        }
        self.last_time = Some(measures.time);
        match measures.compass {
            Some(compass) => {
                self.beacons.settle();
                hypotheses.update(|filter| filter.update_compass(compass));
            }
            None => {
                if let Some(heading) = self.beacons.start_heading(&measures.beacons) {
                    hypotheses.update(|filter| {
                        filter.set_heading(heading, START_SIGMA_THETA_DEG.to_radians())
                    });
                }
                let beacons = &self.beacons;
                hypotheses.update(|filter| beacons.fuse(filter, params, &measures.beacons));
            }
        }
        if let (true, Some(gps)) = (self.use_gps, measures.gps) {
            let (x, y) = self.gps_offset.fix(gps.x, gps.y, hypotheses.main().pose());
            hypotheses.update(|filter| filter.update_position(x, y));
        }
        let bounds = measures.compass.is_none();
        let angles = &self.ir_angles_rad;
        let mut scenes = CellScenes::new(map, bounds);
        let trusted = if bounds || hypotheses.weighing() {
            [true; 4]
        } else {
            trusted_sensors(hypotheses.main(), &mut scenes, angles)
        };
        let runs = self.doubtful_runs;
        let (walls_fused, doubtful) = if collided {
            (false, [false; 4])
        } else {
            hypotheses.update(|filter| fuse_ir(filter, &mut scenes, angles, ir, &trusted, &runs))
        };
        self.doubtful_runs = std::array::from_fn(|i| if doubtful[i] { runs[i] + 1 } else { 0 });
        hypotheses.end_cycle();
        let filter = hypotheses.main();
        self.beacons.learn(measures.ground, filter.pose());
        Estimate {
            pose: filter.pose(),
            motor_outputs: filter.motor_outputs(),
            sigma_across: filter.sigma_across(),
            walls_fused,
        }
    }
}

/// The filter at the start: see the module documentation.
fn start(measures: &Measures, params: FilterParams) -> PoseFilter {
    let heading = measures
        .compass
        .map(|c| nearest_dir(c.to_radians()).heading_deg().to_radians())
        .unwrap_or(0.0);
    PoseFilter::new(
        Pose {
            x: 0.0,
            y: 0.0,
            theta: heading,
        },
        START_SIGMA_XY,
        START_SIGMA_THETA_DEG.to_radians(),
        params,
    )
}

/// The scenes of one cycle's IR updates, built once per cell whichever hypotheses are in it
/// ([`lost`]): the believed walls around the cell, and without a compass the two bounds.
struct CellScenes<'a> {
    map: &'a GridMap,
    bounds: bool,
    built: Vec<(Cell, Scenes)>,
}

/// A cell's scenes ([`CellScenes`]).
struct Scenes {
    believed: Scene,
    /// With [`Unknowns::Absent`] and [`Unknowns::Present`], without a compass.
    bounding: Option<(Scene, Scene)>,
}

impl<'a> CellScenes<'a> {
    /// None built yet; `bounds`: build the bounding scenes too (no compass).
    fn new(map: &'a GridMap, bounds: bool) -> CellScenes<'a> {
        CellScenes {
            map,
            bounds,
            built: Vec::new(),
        }
    }

    /// The scenes of `cell`, built on first need.
    fn of(&mut self, cell: Cell) -> &Scenes {
        let index = match self.built.iter().position(|(c, _)| *c == cell) {
            Some(index) => index,
            None => {
                let map = self.map;
                let scenes = Scenes {
                    believed: scene(map, cell, Unknowns::Uncertain, None),
                    bounding: self.bounds.then(|| {
                        (
                            scene(map, cell, Unknowns::Absent, None),
                            scene(map, cell, Unknowns::Present, None),
                        )
                    }),
                };
                self.built.push((cell, scenes));
                self.built.len() - 1
            }
        };
        &self.built[index].1
    }
}

/// The IR updates (step 4): whether any was made (not when the pose is outside any cell), and
/// by sensor whether its reading was fused with a wall's thickness in doubt. `scenes`: the
/// cycle's, with the bounding ones when the readings only a wall's thickness keeps from being
/// explained are fused too (no compass, module documentation); `trusted`: by sensor, whether
/// the known walls explain it near the main filter's pose ([`trusted_sensors`]), the same for
/// every hypothesis; `doubtful_runs`: by sensor, the cycles in a row before this one that its
/// reading was fused so.
fn fuse_ir(
    filter: &mut PoseFilter,
    scenes: &mut CellScenes,
    ir_angles_rad: &[f64; 4],
    ir: &[Option<f64>; 4],
    trusted: &[bool; 4],
    doubtful_runs: &[u32; 4],
) -> (bool, [bool; 4]) {
    let mut doubtful = [false; 4];
    let Some(cell) = Cell::containing(filter.pose().x, filter.pose().y) else {
        return (false, doubtful);
    };
    let Scenes { believed, bounding } = scenes.of(cell);
    for (i, ((phi, reading), trusted)) in ir_angles_rad.iter().zip(ir).zip(trusted).enumerate() {
        let Some(z) = *reading else { continue };
        if !(0.0..50.0).contains(&z) {
            continue;
        }
        if let Some(prediction) = predict(believed, filter.pose(), *phi) {
            if prediction.d < IR_USEFUL_DISTANCE && *trusted {
                filter.with_ir_term(i, |filter| {
                    if bounding.is_some() {
                        filter.update_ir_or_doubt_position(z, &prediction, i)
                    } else {
                        filter.update_ir(z, &prediction)
                    }
                });
            }
        } else if let Some((farthest, nearest)) = bounding {
            let pose = filter.pose();
            let (Some(far), Some(near)) =
                (predict(farthest, pose, *phi), predict(nearest, pose, *phi))
            else {
                continue;
            };
            let mid = IrPrediction {
                d: (far.d + near.d) / 2.0,
                grad: [0, 1, 2].map(|i| (far.grad[i] + near.grad[i]) / 2.0),
            };
            if (far.d - near.d).abs() <= THICKNESS_DOUBT && mid.d < IR_USEFUL_DISTANCE {
                // The doubt is a bias, the same cycle after cycle: the readings of one run
                // together tell no more than a few would (module documentation).
                let runs = f64::from(doubtful_runs[i]);
                let doubt = (1.0 + runs).sqrt() * (near.reading() - far.reading()).abs() / 2.0;
                filter.with_ir_term(i, |filter| filter.update_ir_doubtful(z, &mid, doubt));
                doubtful[i] = true;
            }
        }
    }
    (true, doubtful)
}

/// How far from the estimate (lab units along x and y, radians of heading) the believed walls
/// must still explain a reading for the filter to fuse it (`explained_near`).
pub const FUSE_DOUBT: (f64, f64) = (0.05, 0.05);

/// By sensor, whether the known walls explain its reading at every pose [`FUSE_DOUBT`] from the
/// main filter's ([`explained_near`]). Only with a compass: without one the walls are all the
/// heading has, and the official C5 lab over 30 lossy links (`bench --challenge c5 --seeds 30
/// --drop-actions 0.05 --late-actions 0.05`) succeeded 20 times with the rule, 26 without.
/// Only while no lost-command alternative is weighed ([`lost`]): their scores count the
/// readings they fuse, so a hypothesis that left one out where another fused it would gain by
/// it (the generated C4 lab gen-c4-s1-039 at seed 1, with the test made by each hypothesis at
/// its own pose: an alternative 0.2 off left out readings the main filter fused, took over, and
/// put the estimate out by 0.17), and with the test made at the main filter's pose for all of
/// them, the readings of a wall just mapped went unfused by all, so that the alternative that
/// had kept a lost brake command went untold (the official C4 lab over a lossy link, fault seed
/// 45: 3 collisions).
fn trusted_sensors(
    main: &PoseFilter,
    scenes: &mut CellScenes,
    ir_angles_rad: &[f64; 4],
) -> [bool; 4] {
    let pose = main.pose();
    let Some(cell) = Cell::containing(pose.x, pose.y) else {
        return [false; 4];
    };
    let believed = &scenes.of(cell).believed;
    ir_angles_rad.map(|phi| explained_near(believed, pose, phi))
}

/// Whether the known walls of `scene` explain the sensor at rim angle `phi` at every pose
/// [`FUSE_DOUBT`] from `pose`, as at `pose`: no unknown wall nearer than them there either.
/// Where an unknown wall's end sits just outside the cone, or just beside a known wall's end
/// (a corner of the maze, the walls meeting there), a pose a few hundredths off reads the
/// unknown one; fused against the known one, a reading of it moved the estimate 0.09 at once
/// (gen-s12-061 at seed 1, loops 0, then a wall read wrong at 0.14 of pose error).
fn explained_near(scene: &Scene, pose: Pose, phi: f64) -> bool {
    explains_near(scene, pose, phi, &poses_around(pose, FUSE_DOUBT))
}

#[cfg(test)]
mod tests {
    use ciberpath_proto::{Buttons, GpsReading};

    use super::*;
    use crate::map::{Dir, Wall};

    const ANGLES: [f64; 4] = crate::ir_model::DEFAULT_ANGLES;

    fn measures(time: u32, compass: f64) -> Measures {
        Measures {
            time,
            compass: Some(compass),
            collision: Some(false),
            buttons: Buttons {
                start: true,
                stop: false,
            },
            ..Measures::default()
        }
    }

    fn estimator() -> Estimator {
        Estimator::new(FilterParams::default(), ANGLES, false)
    }

    const AHEAD: Wheels = Wheels {
        left: 0.1,
        right: 0.1,
    };

    #[test]
    fn the_first_measures_start_the_filter_on_the_start_centre_facing_a_quarter_turn() {
        let e = estimator().estimate(&measures(0, 93.0), &[None; 4], AHEAD, &GridMap::new());
        assert_eq!(
            (e.pose.x, e.pose.y),
            (0.0, 0.0),
            "no prediction before a step"
        );
        // Snapped to 90°, then one compass update towards 93°.
        assert!(e.pose.theta > 90f64.to_radians() && e.pose.theta < 93f64.to_radians());
        assert!(e.walls_fused);
    }

    #[test]
    fn prediction_covers_every_cycle_since_the_last_measures_and_only_while_running() {
        let map = GridMap::new();
        let mut every = estimator();
        let mut missed = estimator();
        for time in 0..=3 {
            every.estimate(&measures(time, 0.0), &[None; 4], AHEAD, &map);
        }
        missed.estimate(&measures(0, 0.0), &[None; 4], AHEAD, &map);
        let a = every.estimate(&measures(4, 0.0), &[None; 4], AHEAD, &map);
        let b = missed.estimate(&measures(4, 0.0), &[None; 4], AHEAD, &map);
        assert!(a.pose.x > 0.2, "{a:?}");
        assert!((a.pose.x - b.pose.x).abs() < 1e-9, "{a:?} vs {b:?}");
        // Stopped (EndLed on): the robot does not move.
        let mut ended = measures(5, 0.0);
        ended.leds.end = true;
        let c = every.estimate(&ended, &[None; 4], AHEAD, &map);
        assert_eq!(c.pose.x, a.pose.x);
    }

    #[test]
    fn a_collision_cancels_the_translation_and_skips_the_walls() {
        let map = GridMap::new();
        let mut estimator = estimator();
        estimator.estimate(&measures(0, 0.0), &[None; 4], AHEAD, &map);
        let mut bumped = measures(1, 0.0);
        bumped.collision = Some(true);
        let e = estimator.estimate(&bumped, &[Some(2.0); 4], AHEAD, &map);
        assert_eq!((e.pose.x, e.pose.y), (0.0, 0.0));
        assert!(!e.walls_fused);
    }

    #[test]
    fn an_ir_reading_of_a_known_wall_moves_the_estimate_and_an_unknown_one_does_not() {
        let fused = |map: &GridMap| {
            let mut estimator = estimator();
            // The front sensor reads 2.7: its rim point is 1/2.7 = 0.37 from the east wall's
            // face (x = 0.9), 0.03 nearer than the estimate (x = 0) says.
            let ir = [Some(2.7), None, None, None];
            let mut pose = None;
            for time in 0..10 {
                let mut m = measures(time, 0.0);
                m.buttons.start = false;
                pose = Some(estimator.estimate(&m, &ir, Wheels::STOP, map).pose);
            }
            pose.map_or(0.0, |p| p.x)
        };
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::East, Wall::Closed);
        assert_eq!(
            fused(&map),
            0.0,
            "a wall of unknown thickness is not measured against"
        );
        // The cell beyond is known to be in the maze (reached round the north): an inner wall.
        map.observe(Cell::START, Dir::North, Wall::Open);
        map.observe(Cell::new(1, 0), Dir::East, Wall::Open);
        map.observe(Cell::new(1, 1), Dir::South, Wall::Open);
        let x = fused(&map);
        assert!(x > 0.005 && x < 0.03, "{x}");
    }

    #[test]
    fn a_reading_an_unknown_wall_may_explain_from_a_pose_near_the_estimate_is_not_trusted() {
        // gen-s12-061 at seed 1 (loops 0), in the agent's frame: the robot backs South from the
        // start's West neighbour into the cell below it, (−1, −1), facing North. The start's
        // South side is Closed (known: its cells are in the maze); the East side of (−1, −1),
        // which meets that wall's West end, is still Unknown (it is a wall).
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::West, Wall::Open);
        map.observe(Cell::new(0, -1), Dir::South, Wall::Open);
        map.observe(Cell::START, Dir::South, Wall::Closed);
        let cell = Cell::new(-1, -1);
        let believed = scene(&map, cell, Unknowns::Uncertain, None);
        let right = ANGLES[2];
        // At the estimate the right sensor's cone just misses the unknown wall's end: the known
        // wall's end explains it (0.54 away) ...
        let estimate = Pose {
            x: -1.981,
            y: -1.227,
            theta: 1.554,
        };
        let prediction = predict(&believed, estimate, right).map(|p| p.d);
        assert!(
            prediction.is_some_and(|d| (d - 0.544).abs() < 0.01),
            "{prediction:?}"
        );
        // ... but 0.05 off it does not (the true pose was 0.03 West: the unknown wall, 0.44
        // away, read 2.3 where the known one predicts 1.84, and fused it moved the estimate
        // 0.09 East).
        assert!(!explained_near(&believed, estimate, right));
        // That known wall straight ahead, from the start's centre, is explained from every pose
        // near the estimate.
        let believed = scene(&map, Cell::START, Unknowns::Uncertain, None);
        let facing_south = Pose {
            x: 0.0,
            y: 0.0,
            theta: -std::f64::consts::FRAC_PI_2,
        };
        assert!(predict(&believed, facing_south, ANGLES[0]).is_some());
        assert!(explained_near(&believed, facing_south, ANGLES[0]));
    }

    #[test]
    fn without_a_compass_a_wall_of_unknown_thickness_is_measured_against_with_its_doubt() {
        // As above, the east wall Closed, its thickness unknown; the front sensor reads 2.7.
        let fused = |compass: Option<f64>| {
            let mut map = GridMap::new();
            map.observe(Cell::START, Dir::East, Wall::Closed);
            let mut estimator = estimator();
            let ir = [Some(2.7), None, None, None];
            let mut pose = None;
            for time in 0..10 {
                let mut m = measures(time, 0.0);
                m.compass = compass;
                m.buttons.start = false;
                pose = Some(estimator.estimate(&m, &ir, Wheels::STOP, &map).pose);
            }
            pose.map_or(0.0, |p| p.x)
        };
        // With a compass nothing changes: the wall is not measured against.
        assert_eq!(fused(Some(0.0)), 0.0);
        // Without one, the reading is fused between the wall's two placements (face at 0.9 or
        // the border at 1.0): it pulls the estimate east, less than a known wall would.
        let x = fused(None);
        assert!(x > 0.0 && x < 0.03, "{x}");
    }

    #[test]
    fn the_gps_is_used_only_when_asked_for_and_net_of_its_offset() {
        let map = GridMap::new();
        let with_gps = |time: u32, x: f64| Measures {
            gps: Some(GpsReading {
                x,
                y: 7.0,
                dir: None,
            }),
            ..measures(time, 0.0)
        };
        // The estimate stands still at the start; the GPS, offset by (20, 7), says the same and
        // then 0.5 farther east: the fix pulls the estimate east.
        let mut used = Estimator::new(FilterParams::default(), ANGLES, true);
        let mut ignored = estimator();
        for (time, x) in [(0, 20.0), (1, 20.0), (2, 20.5), (3, 20.5)] {
            used.estimate(&with_gps(time, x), &[None; 4], Wheels::STOP, &map);
            ignored.estimate(&with_gps(time, x), &[None; 4], Wheels::STOP, &map);
        }
        let used = used.estimate(&with_gps(4, 20.5), &[None; 4], Wheels::STOP, &map);
        let ignored = ignored.estimate(&with_gps(4, 20.5), &[None; 4], Wheels::STOP, &map);
        assert_eq!(ignored.pose.x, 0.0);
        assert!(used.pose.x > 0.0, "{used:?}");
    }

    #[test]
    fn a_run_of_readings_of_a_wall_of_unknown_thickness_weighs_as_a_bias() {
        // The east wall Closed, its thickness unknown; the front sensor reads 2.7 (nearer than
        // either placement explains at the start's centre).
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::East, Wall::Closed);
        let start = Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        };
        let fused = |runs: u32| {
            let mut filter = PoseFilter::new(start, 0.1, 0.05, FilterParams::default());
            let mut scenes = CellScenes::new(&map, true);
            let ir = [Some(2.7), None, None, None];
            let (any, doubtful) = fuse_ir(
                &mut filter,
                &mut scenes,
                &ANGLES,
                &ir,
                &[true; 4],
                &[runs; 4],
            );
            assert!(any);
            assert_eq!(doubtful, [true, false, false, false]);
            filter.pose().x
        };
        // The first of a run pulls the estimate east; the tenth in a row, with its doubt
        // × √10, far less (not just the less that a filter already sure of x would move).
        let (first, tenth) = (fused(0), fused(9));
        assert!(first > 0.0 && tenth > 0.0, "{first} {tenth}");
        assert!(tenth < first / 2.0, "{first} {tenth}");
        // The run counts cycles in a row: a cycle without such a reading ends it.
        let mut estimator = estimator();
        let mut m = measures(0, 0.0);
        m.compass = None;
        m.buttons.start = false;
        for time in 0..3 {
            m.time = time;
            estimator.estimate(&m, &[Some(2.7), None, None, None], Wheels::STOP, &map);
        }
        assert_eq!(estimator.doubtful_runs, [3, 0, 0, 0]);
        m.time = 3;
        estimator.estimate(&m, &[None; 4], Wheels::STOP, &map);
        assert_eq!(estimator.doubtful_runs, [0; 4]);
    }

    #[test]
    fn without_a_compass_the_start_beacon_settles_the_start_heading() {
        use ciberpath_proto::{BeaconReading, BeaconValue};
        let map = GridMap::new();
        let at_start = |time: u32, value: BeaconValue| Measures {
            compass: None,
            beacons: vec![BeaconReading { id: 0, value }],
            ..measures(time, 0.0)
        };
        // Facing 180°, the start beacon reads about +90 when the noise keeps it inside the
        // aperture: not settled before that reading, the heading then a half turn.
        let mut facing_west = estimator();
        facing_west.estimate(
            &at_start(0, BeaconValue::NotVisible),
            &[None; 4],
            Wheels::STOP,
            &map,
        );
        assert!(!facing_west.heading_settled());
        let e = facing_west.estimate(
            &at_start(1, BeaconValue::Visible(89.0)),
            &[None; 4],
            Wheels::STOP,
            &map,
        );
        assert!(facing_west.heading_settled());
        assert_eq!(e.pose.theta, std::f64::consts::PI);
        // With a compass, or without beacon readings (C1), it is settled at once.
        let mut with_compass = estimator();
        with_compass.estimate(&measures(0, 0.0), &[None; 4], Wheels::STOP, &map);
        assert!(with_compass.heading_settled());
        let mut no_beacons = estimator();
        let e = no_beacons.estimate(
            &Measures {
                compass: None,
                ..measures(0, 0.0)
            },
            &[None; 4],
            Wheels::STOP,
            &map,
        );
        assert!(no_beacons.heading_settled());
        assert_eq!(e.pose.theta, 0.0);
    }

    #[test]
    fn without_a_compass_a_far_beacon_s_bearing_corrects_the_heading_and_with_one_it_is_unused() {
        use ciberpath_proto::{BeaconReading, BeaconValue};
        let map = GridMap::new();
        // Driven 1.9 east facing east (the start heading settled at 0°), the estimate believes the
        // robot faces 0°; the start beacon, right behind it, would read 180°, but reads 177°
        // (seen within the default aperture of π): the robot faces 3° left of where the
        // estimate says (or sits south of the line).
        let run = |compass: Option<f64>| {
            let mut estimator = estimator();
            let at = |time: u32, value: BeaconValue| Measures {
                compass,
                beacons: vec![BeaconReading { id: 0, value }],
                ..measures(time, 0.0)
            };
            estimator.estimate(&at(0, BeaconValue::Visible(-90.0)), &[None; 4], AHEAD, &map);
            let mut e = None;
            for time in 1..=20 {
                e = Some(estimator.estimate(
                    &at(time, BeaconValue::Visible(177.0)),
                    &[None; 4],
                    AHEAD,
                    &map,
                ));
            }
            e.expect("twenty cycles")
        };
        let fused = run(None);
        let theta_deg = fused.pose.theta.to_degrees();
        assert!(fused.pose.x > 1.0, "{fused:?}");
        assert!(theta_deg > 0.5 && theta_deg < 3.0, "{theta_deg}");
        assert_eq!(
            run(Some(0.0)).pose.theta,
            0.0,
            "with a compass the beacon is unused"
        );
    }
}
