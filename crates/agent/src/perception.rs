//! The perception stage: from this cycle's readings, at the estimated pose, to what they say
//! about the maze ([`perceive`] → [`Sighting`], the map update's input).
//!
//! * [`classify`] decides Open / Closed for the sides of the robot's cell with a *dynamic
//!   threshold*: for each sensor, the lowest reading the simulator could give if the wall is
//!   there (other unknown walls absent) and the highest it could give if it is not (other unknown
//!   walls present) are computed for the current pose estimate; only when they are far apart is
//!   the reading compared with their midpoint. It runs only while the robot is aligned with an
//!   axis and near the cell's centre.
//! * A collision is a [`Bump`]: the robot's cell and the direction it faces, and whether it was
//!   past the centre, so that the wall it touched is the one ahead.
//! * The cell whose centre the robot is within [`VISIT_RADIUS`] of, whatever its heading
//!   ([`near_centre`]: an arc through the cell passes there), is where it has been, and where
//!   the ground sensor's target is: a target is seen with the robot's centre within 0.5 of the
//!   target's (`physics.md` §7), and PathFinder targets sit on cell centres.
use ciberpath_proto::Measures;

use crate::estimate::wrap;
use crate::ir_model::{ideal_reading, Pose};
use crate::map::{Bump, Cell, Dir, GridMap, Sighting, Wall, WallReading};
use crate::scene::{scene_within, Unknowns};

/// A wall reading needs the two hypotheses this far apart (on the 1/d scale: 6σ of the noise, so
/// the midpoint is 3σ from each).
const MIN_SEPARATION: f64 = 0.6;
/// The highest reading from anything outside a scene.
const FAR_READING: f64 = 0.4;
/// Largest heading error (radians) at which walls are classified.
pub const ALIGNED: f64 = 0.2;
/// Largest offset from the cell centre, along and across the heading, for classification.
const NEAR_CENTRE_ALONG: f64 = 0.45;
const NEAR_CENTRE_ACROSS: f64 = 0.3;

/// The perception stage. `angles`: the IR sensors' rim angles (radians) by id, `readings` this
/// cycle's IR readings by id; with `classify_walls` false (a map known in advance) the walls are
/// not read.
pub fn perceive(
    map: &GridMap,
    pose: Pose,
    angles: &[f64; 4],
    readings: &[Option<f64>; 4],
    measures: &Measures,
    classify_walls: bool,
) -> Sighting {
    Sighting {
        walls: if classify_walls {
            classify(map, pose, angles, readings)
        } else {
            Vec::new()
        },
        bump: if measures.collision == Some(true) {
            bump(pose)
        } else {
            None
        },
        centred: near_centre(pose),
        on_target: measures.ground.is_some_and(|g| g >= 0),
    }
}

/// The collision at `pose` (`None` outside any cell).
fn bump(pose: Pose) -> Option<Bump> {
    let cell = Cell::containing(pose.x, pose.y)?;
    let (cx, cy) = cell.centre();
    let (s, c) = pose.theta.sin_cos();
    Some(Bump {
        cell,
        ahead: nearest_dir(pose.theta),
        pushing_ahead: (pose.x - cx) * c + (pose.y - cy) * s > 0.0,
    })
}

/// The axis direction nearest to an angle (radians).
pub fn nearest_dir(angle: f64) -> Dir {
    Dir::from_heading_deg(wrap(angle).to_degrees())
}

/// Largest distance (lab units) of the estimated pose from its cell's centre for the ground
/// sensor's reading to count for that cell: the sensor reads a target within 0.5 of it, less a
/// margin for the estimate's error.
pub const VISIT_RADIUS: f64 = 0.35;

/// The cell whose centre the pose is within [`VISIT_RADIUS`] of.
pub fn near_centre(pose: Pose) -> Option<Cell> {
    let cell = Cell::containing(pose.x, pose.y)?;
    let (cx, cy) = cell.centre();
    ((pose.x - cx).hypot(pose.y - cy) <= VISIT_RADIUS).then_some(cell)
}

/// Whether the pose is aligned with an axis and near its cell's centre (where walls are
/// classified).
pub fn near_centre_aligned(pose: Pose) -> Option<Cell> {
    let heading = nearest_dir(pose.theta);
    if wrap(pose.theta - heading.heading_deg().to_radians()).abs() > ALIGNED {
        return None;
    }
    let cell = Cell::containing(pose.x, pose.y)?;
    let (cx, cy) = cell.centre();
    let (dx, dy) = (pose.x - cx, pose.y - cy);
    let (along, across) = match heading {
        Dir::East | Dir::West => (dx.abs(), dy.abs()),
        Dir::North | Dir::South => (dy.abs(), dx.abs()),
    };
    (along <= NEAR_CENTRE_ALONG && across <= NEAR_CENTRE_ACROSS).then_some(cell)
}

/// Classifies the sides of the robot's cell seen by the sensors (`angles` in radians, `readings`
/// as sent; `None` for a sensor not reported).
pub fn classify(
    map: &GridMap,
    pose: Pose,
    angles: &[f64],
    readings: &[Option<f64>],
) -> Vec<WallReading> {
    let Some(cell) = near_centre_aligned(pose) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for (phi, reading) in angles.iter().zip(readings) {
        let Some(z) = *reading else { continue };
        let dir = nearest_dir(pose.theta + phi);
        // The sensor must look at that side within its cone (±30°) plus alignment slack.
        if wrap(pose.theta + phi - dir.heading_deg().to_radians()).abs() > 0.6 {
            continue;
        }
        // The robot is within half a cell of its cell's centre: walls one cell around decide
        // what its sensors can see of that cell's sides.
        let present = scene_within(
            map,
            cell,
            1,
            Unknowns::Absent,
            Some((cell, dir, Wall::Closed)),
        );
        let absent = scene_within(
            map,
            cell,
            1,
            Unknowns::Present,
            Some((cell, dir, Wall::Open)),
        );
        let Some(r_closed) = ideal_reading(&present, pose, *phi) else {
            continue;
        };
        // Nothing within the scene: whatever lies beyond is at least two cells away.
        let r_open = ideal_reading(&absent, pose, *phi).unwrap_or(FAR_READING);
        if r_closed - r_open < MIN_SEPARATION {
            continue;
        }
        let wall = if z > (r_closed + r_open) / 2.0 {
            Wall::Closed
        } else {
            Wall::Open
        };
        out.push(WallReading { cell, dir, wall });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir_model::Scene;
    use crate::scene::scene;

    const ANGLES: [f64; 4] = [
        0.0,
        1.0471975511965976,
        -1.0471975511965976,
        std::f64::consts::PI,
    ];

    /// Readings the simulator would give (noise-free, rounded to 0.1) for a scene.
    fn simulated(scene: &Scene, pose: Pose) -> Vec<Option<f64>> {
        ANGLES
            .iter()
            .map(|phi| ideal_reading(scene, pose, *phi).map(|r| (r * 10.0 + 0.5).floor() / 10.0))
            .collect()
    }

    fn corridor_map() -> GridMap {
        // The start cell in an east–west corridor: north and south closed, east and west open.
        let mut map = GridMap::new();
        for col in -2..=2 {
            map.observe(Cell::new(0, col), Dir::North, Wall::Closed);
            map.observe(Cell::new(0, col), Dir::South, Wall::Closed);
        }
        map
    }

    #[test]
    fn walls_of_a_corridor_cell_are_classified_from_the_simulated_readings() {
        let truth = corridor_map();
        let mut truth_open = truth.clone();
        for col in -3..=2 {
            truth_open.observe(Cell::new(0, col), Dir::East, Wall::Open);
        }
        let mut known = GridMap::new();
        // Facing east, then facing north (the agent turns to look at a side it cannot tell).
        for theta in [0.02, std::f64::consts::FRAC_PI_2 - 0.03] {
            let pose = Pose {
                x: 0.05,
                y: -0.03,
                theta,
            };
            let readings = simulated(
                &scene(&truth_open, Cell::START, Unknowns::Absent, None),
                pose,
            );
            // Decisions build on each other (an open side lowers the no-wall bound of its
            // neighbours), so classify over a few rounds, as the agent does over cycles.
            for _ in 0..3 {
                for w in classify(&known, pose, &ANGLES, &readings) {
                    assert_eq!(
                        w.wall,
                        truth_open.wall(w.cell, w.dir),
                        "wrong reading {w:?}"
                    );
                    known.observe(w.cell, w.dir, w.wall);
                }
            }
        }
        assert_eq!(known.wall(Cell::START, Dir::East), Wall::Open);
        assert_eq!(known.wall(Cell::START, Dir::West), Wall::Open);
        assert_eq!(known.wall(Cell::START, Dir::North), Wall::Closed);
        assert_eq!(known.wall(Cell::START, Dir::South), Wall::Closed);
    }

    #[test]
    fn a_dead_end_ahead_is_seen_as_closed() {
        let mut truth = GridMap::new();
        for dir in [Dir::North, Dir::South, Dir::East] {
            truth.observe(Cell::START, dir, Wall::Closed);
        }
        truth.observe(Cell::START, Dir::West, Wall::Open);
        let pose = Pose {
            x: -0.2,
            y: 0.0,
            theta: 0.0,
        };
        let readings = simulated(&scene(&truth, Cell::START, Unknowns::Absent, None), pose);
        let decided = classify(&GridMap::new(), pose, &ANGLES, &readings);
        assert!(
            decided.contains(&WallReading {
                cell: Cell::START,
                dir: Dir::East,
                wall: Wall::Closed
            }),
            "{decided:?}"
        );
    }

    fn at(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }

    #[test]
    fn a_collision_is_a_bump_pushing_ahead_only_past_the_centre() {
        let map = GridMap::new();
        let bumped = Measures {
            collision: Some(true),
            ..Measures::default()
        };
        let sighting = |pose: Pose, measures: &Measures| {
            perceive(&map, pose, &ANGLES, &[None; 4], measures, true)
        };
        let ahead = sighting(at(2.3, 0.1, 0.1), &bumped).bump;
        assert_eq!(
            ahead,
            Some(Bump {
                cell: Cell::new(0, 1),
                ahead: Dir::East,
                pushing_ahead: true
            })
        );
        // Facing West at the same place: short of the centre.
        let behind = sighting(at(2.3, 0.1, 3.1), &bumped).bump;
        assert_eq!(
            behind.map(|b| (b.ahead, b.pushing_ahead)),
            Some((Dir::West, false))
        );
        let calm = Measures {
            collision: Some(false),
            ..Measures::default()
        };
        assert_eq!(sighting(at(2.3, 0.1, 0.1), &calm).bump, None);
    }

    #[test]
    fn the_centred_cell_and_the_ground_sensor_are_handed_on() {
        let map = GridMap::new();
        let on_target = Measures {
            ground: Some(0),
            ..Measures::default()
        };
        let s = perceive(
            &map,
            at(-2.1, 4.2, 1.6),
            &ANGLES,
            &[None; 4],
            &on_target,
            true,
        );
        assert_eq!((s.centred, s.on_target), (Some(Cell::new(2, -1)), true));
        let off_target = Measures {
            ground: Some(-1),
            ..Measures::default()
        };
        let s = perceive(
            &map,
            at(-1.2, 4.2, 1.6),
            &ANGLES,
            &[None; 4],
            &off_target,
            true,
        );
        assert_eq!((s.centred, s.on_target), (None, false), "off centre");
    }

    #[test]
    fn walls_are_read_only_when_asked_for() {
        let truth = corridor_map();
        let pose = at(0.05, -0.03, 0.02);
        let ir: Vec<Option<f64>> =
            simulated(&scene(&truth, Cell::START, Unknowns::Absent, None), pose);
        let ir = [ir[0], ir[1], ir[2], ir[3]];
        let calm = Measures::default();
        let learnt = perceive(&GridMap::new(), pose, &ANGLES, &ir, &calm, true);
        assert_eq!(learnt.walls, classify(&GridMap::new(), pose, &ANGLES, &ir));
        assert!(!learnt.walls.is_empty());
        let known = perceive(&GridMap::new(), pose, &ANGLES, &ir, &calm, false);
        assert!(known.walls.is_empty());
    }

    #[test]
    fn nothing_is_classified_while_turning_or_off_centre() {
        let map = GridMap::new();
        let readings = vec![Some(2.5); 4];
        assert!(classify(
            &map,
            Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.6
            },
            &ANGLES,
            &readings
        )
        .is_empty());
        assert!(classify(
            &map,
            Pose {
                x: 0.8,
                y: 0.0,
                theta: 0.0
            },
            &ANGLES,
            &readings
        )
        .is_empty());
    }
}
