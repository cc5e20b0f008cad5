//! The perception stage: from this cycle's readings, at the estimated pose, to what they say
//! about the maze ([`perceive`] → [`Sighting`], the map update's input).
//!
//! * [`classify`] decides Open / Closed for walls with a *dynamic threshold*: for each sensor
//!   and wall, the lowest reading the simulator could give if the wall is there (other unknown
//!   walls absent) and the highest it could give if it is not (other unknown walls present) are
//!   computed for the current pose estimate; when they are far apart the reading is compared
//!   with their midpoint. When they are nearer than that, a reading beyond one bound's 3σ band
//!   still rules that hypothesis out (a *one-sided* reading, `decide_unknown`, for unknown walls
//!   only), provided the bounds are [`ONE_SIDED_SEPARATION`] apart and the reading rules it out
//!   the same way at every pose within [`ONE_SIDED_DOUBT`] of the estimate. It runs while the
//!   robot is aligned with an axis, for every unknown wall of the robot's cell and its eight
//!   neighbours that some reading decides (issue 11, "see further": the sides of the cell ahead
//!   from the approach, the wall across the end of a run, the robot's own sides before its
//!   centre), and, near the cell's centre, for the known sides of the robot's cell (read again
//!   as evidence). A *strong* reading, at least [`STRONG_MARGIN`] from the bounds' midpoint at
//!   the estimate and at every pose within [`POSE_DOUBT`] of it, counts as two readings
//!   ([`Learning::StrongTwice`]): the far wall of a new cell then reaches the map a reading
//!   earlier.
//! * A collision is a [`Bump`]: the robot's cell and the direction it was moving in (the one it
//!   faces, or the one behind it when it was backing, [`is_backing`]), and whether it was past
//!   the centre that way, so that the wall it touched is the one in that direction.
//! * The cell whose centre the robot is within [`VISIT_RADIUS`] of, whatever its heading
//!   ([`near_centre`]: an arc through the cell passes there), is where it has been, and where
//!   the ground sensor's target is: a target is seen with the robot's centre within 0.5 of the
//!   target's (`physics.md` §7), and PathFinder targets sit on cell centres.
use ciberpath_proto::Measures;

use crate::estimate::wrap;
use crate::ir_model::{ideal_reading, Pose};
use crate::map::{Bump, Cell, Dir, GridMap, Sighting, Wall, WallReading};
use crate::scene::{scene_within, Unknowns};

mod threshold;

use threshold::{classify_unknown, decide, FAR_READING};
pub use threshold::{ONE_SIDED_DOUBT, ONE_SIDED_SEPARATION, POSE_DOUBT, REGION, STRONG_MARGIN};

/// Largest heading error (radians) at which walls are classified.
pub const ALIGNED: f64 = 0.2;
/// Largest offset from the cell centre, along and across the heading, for classification.
const NEAR_CENTRE_ALONG: f64 = 0.45;
const NEAR_CENTRE_ACROSS: f64 = 0.3;

/// Whether and how the perception stage reads walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Learning {
    /// The map is known in advance: no wall is read.
    Off,
    /// Every reading that decides a wall counts once: C1's laps (the agent's rule without the
    /// GPS everywhere until 2026-12-24, the README's figures "counting once").
    Once,
    /// A strong reading counts twice ([`STRONG_MARGIN`]): the agent's rule but for C1's laps,
    /// with the GPS or without. Without it, a lost command can put the estimate out by more
    /// than [`POSE_DOUBT`] unknown to the filter (C4 over a lossy link, fault seed 8: 0.24), but
    /// then counting once does no better (the same wrong walls); the estimate's lost-command
    /// hypothesis is what finds it (`crate::estimate::lost`).
    StrongTwice,
}

/// The perception stage. `backing`: whether the robot moves against its heading ([`is_backing`]
/// of the estimated motor outputs), so that a collision is behind it; `angles`: the IR sensors'
/// rim angles (radians) by id, `readings` this cycle's IR readings by id; `learning` says
/// whether walls are read, and how.
pub fn perceive(
    map: &GridMap,
    pose: Pose,
    backing: bool,
    angles: &[f64; 4],
    readings: &[Option<f64>; 4],
    measures: &Measures,
    learning: Learning,
) -> Sighting {
    Sighting {
        walls: match learning {
            Learning::Off => Vec::new(),
            Learning::Once => classify(map, pose, angles, readings, false),
            Learning::StrongTwice => classify(map, pose, angles, readings, true),
        },
        bump: if measures.collision == Some(true) {
            bump(pose, backing)
        } else {
            None
        },
        centred: near_centre(pose),
        on_target: measures.ground.is_some_and(|g| g >= 0),
    }
}

/// The collision at `pose` (`None` outside any cell), the robot `backing` or not.
fn bump(pose: Pose, backing: bool) -> Option<Bump> {
    let cell = Cell::containing(pose.x, pose.y)?;
    let (cx, cy) = cell.centre();
    let travel = if backing {
        pose.theta + std::f64::consts::PI
    } else {
        pose.theta
    };
    let (s, c) = travel.sin_cos();
    Some(Bump {
        cell,
        ahead: nearest_dir(travel),
        backing,
        pushing_ahead: (pose.x - cx) * c + (pose.y - cy) * s > 0.0,
    })
}

/// Whether the motors' outputs `(o_r, o_l)` move the robot backwards: their mean below
/// [`BACKING_SPEED`] (a turn in place, about 0, is not backing).
pub fn is_backing((o_r, o_l): (f64, f64)) -> bool {
    (o_r + o_l) / 2.0 < -BACKING_SPEED
}

/// The least backward speed (lab units per cycle) at which a collision is taken to be behind the
/// robot ([`is_backing`]).
pub const BACKING_SPEED: f64 = 0.005;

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

/// Classifies the walls the sensors' readings decide (`angles` in radians, `readings` as sent;
/// `None` for a sensor not reported): the walls still unknown within [`REGION`] cell of the
/// robot's, and the known sides of the robot's cell, read again near its centre (see the module
/// documentation). Nothing while the robot is not aligned with an axis. With `strong_twice`, a
/// strong reading of an unknown wall is there twice ([`STRONG_MARGIN`]).
pub fn classify(
    map: &GridMap,
    pose: Pose,
    angles: &[f64],
    readings: &[Option<f64>],
    strong_twice: bool,
) -> Vec<WallReading> {
    let heading = nearest_dir(pose.theta);
    if wrap(pose.theta - heading.heading_deg().to_radians()).abs() > ALIGNED {
        return Vec::new();
    }
    let Some(cell) = Cell::containing(pose.x, pose.y) else {
        return Vec::new();
    };
    let mut out = reread_sides(map, pose, angles, readings);
    classify_unknown(map, cell, pose, angles, readings, strong_twice, &mut out);
    out
}

/// The known sides of the robot's cell, read again while it is near the cell's centre (each
/// reading is evidence of its own, [`GridMap::read`]): the hypotheses built with the side
/// overridden, the cells one around for the rest.
fn reread_sides(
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
        if map.wall(cell, dir) == Wall::Unknown
            || wrap(pose.theta + phi - dir.heading_deg().to_radians()).abs() > 0.6
        {
            continue;
        }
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
        if let Some(wall) = decide(z, r_closed, r_open) {
            out.push(WallReading { cell, dir, wall });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir_model::Scene;
    use crate::scene::scene;

    const ANGLES: [f64; 4] = crate::ir_model::DEFAULT_ANGLES;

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
                for w in classify(&known, pose, &ANGLES, &readings, true) {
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
    fn a_strong_reading_head_on_counts_twice_and_a_weaker_one_once() {
        // Facing north at the start's centre, nothing known: the front sensor 0.4 from the face
        // of the North wall reads 2.5 with it there, under 1 without it. Readings of 2.5 and 0.2
        // are strong (0.5 and more from the bounds' midpoint, at every pose within POSE_DOUBT);
        // 1.6 decides the wall Closed, but less strongly.
        let map = GridMap::new();
        let pose = at(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let north = |front: f64| {
            let readings = [Some(front), None, None, None];
            classify(&map, pose, &ANGLES, &readings, true)
                .into_iter()
                .filter(|w| (w.cell, w.dir) == (Cell::START, Dir::North))
                .map(|w| w.wall)
                .collect::<Vec<_>>()
        };
        assert_eq!(north(2.5), vec![Wall::Closed, Wall::Closed]);
        assert_eq!(north(1.6), vec![Wall::Closed]);
        assert_eq!(north(0.2), vec![Wall::Open, Wall::Open]);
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
        let decided = classify(&GridMap::new(), pose, &ANGLES, &readings, true);
        assert!(
            decided.contains(&WallReading {
                cell: Cell::START,
                dir: Dir::East,
                wall: Wall::Closed
            }),
            "{decided:?}"
        );
    }

    /// A small maze, every wall known: rows −1..=1, columns −1..=4, a corridor along row 0 from
    /// column −1 to 3 with a passage north at column 2 and south at column 1.
    fn small_maze() -> GridMap {
        let mut truth = GridMap::new();
        let open = |cell: Cell, dir: Dir| {
            (cell.row == 0 && dir == Dir::East && (-1..3).contains(&cell.col))
                || (cell == Cell::new(0, 2) && dir == Dir::North)
                || (cell == Cell::new(0, 1) && dir == Dir::South)
        };
        for row in -1..=1 {
            for col in -1..=4 {
                let cell = Cell::new(row, col);
                for dir in Dir::ALL {
                    let wall = if open(cell, dir) || open(cell.step(dir), dir.opposite()) {
                        Wall::Open
                    } else {
                        Wall::Closed
                    };
                    truth.observe(cell, dir, wall);
                }
            }
        }
        truth
    }

    /// A map knowing the start cell's sides as in `truth`, nothing else.
    fn start_sides_of(truth: &GridMap) -> GridMap {
        let mut known = GridMap::new();
        for dir in Dir::ALL {
            known.observe(Cell::START, dir, truth.wall(Cell::START, dir));
        }
        known
    }

    #[test]
    fn walls_ahead_are_read_from_the_approach_and_every_reading_is_right() {
        let truth = small_maze();
        let mut known = start_sides_of(&truth);
        let mut learnt_at: Vec<(Cell, Dir, f64)> = Vec::new();
        let mut x = 0.0;
        while x < 6.0 {
            let pose = at(x, 0.02, 0.03);
            let here = Cell::containing(pose.x, pose.y).expect("in a cell");
            let readings = simulated(&scene(&truth, here, Unknowns::Absent, None), pose);
            for w in classify(&known, pose, &ANGLES, &readings, true) {
                assert_eq!(w.wall, truth.wall(w.cell, w.dir), "at x = {x:.2}: {w:?}");
                let before = known.wall(w.cell, w.dir);
                known.read(w, 1);
                if before == Wall::Unknown && known.wall(w.cell, w.dir) != Wall::Unknown {
                    learnt_at.push((w.cell, w.dir, x));
                }
            }
            x += 0.15;
        }
        let when = |cell: Cell, dir: Dir| {
            learnt_at
                .iter()
                .find(|(c, d, _)| {
                    (*c, *d) == (cell, dir) || (c.step(*d), d.opposite()) == (cell, dir)
                })
                .map(|(_, _, x)| *x)
        };
        // The sides of cells 1, 2 and 3 are known before the robot reaches 0.45 before their
        // centres (x = 2, 4, 6).
        for col in 1..=3 {
            let centre = 2.0 * f64::from(col);
            for dir in [Dir::North, Dir::South] {
                let x = when(Cell::new(0, col), dir)
                    .unwrap_or_else(|| panic!("{col} {dir:?} never learnt: {learnt_at:?}"));
                assert!(x < centre - 0.45, "{col} {dir:?} learnt at {x:.2}");
            }
        }
        // The wall across the end is read within 0.865 of the front sensor (0.1 less when, as
        // here, the maze may end there); one-sided readings decide it, Closed, at x = 5.85 (by
        // the midpoint alone it was two readings short at the centre).
        let end = when(Cell::new(0, 3), Dir::East).expect("the end wall learnt");
        assert!(end < 5.9, "the end wall learnt at {end:.2}");
        assert_eq!(known.wall(Cell::new(0, 3), Dir::East), Wall::Closed);
        assert_eq!(known.wall(Cell::new(0, 2), Dir::North), Wall::Open);
    }

    #[test]
    fn a_wall_behind_a_known_one_or_out_of_reach_is_not_read() {
        let truth = small_maze();
        let known = start_sides_of(&truth);
        let pose = at(0.0, 0.0, 0.0);
        let readings = simulated(&scene(&truth, Cell::START, Unknowns::Absent, None), pose);
        for w in classify(&known, pose, &ANGLES, &readings, true) {
            // Behind the start's closed north and south walls nothing is seen, and from the
            // centre the cells beyond the next are out of reach.
            assert_eq!(w.cell.row, 0, "{w:?}");
            assert!(w.cell.col <= 1, "{w:?}");
        }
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
        let sighting = |pose: Pose, backing: bool, measures: &Measures| {
            perceive(
                &map,
                pose,
                backing,
                &ANGLES,
                &[None; 4],
                measures,
                Learning::StrongTwice,
            )
        };
        let ahead = sighting(at(2.3, 0.1, 0.1), false, &bumped).bump;
        assert_eq!(
            ahead,
            Some(Bump {
                cell: Cell::new(0, 1),
                ahead: Dir::East,
                backing: false,
                pushing_ahead: true
            })
        );
        // Facing West at the same place: short of the centre.
        let behind = sighting(at(2.3, 0.1, 3.1), false, &bumped).bump;
        assert_eq!(
            behind.map(|b| (b.ahead, b.pushing_ahead, b.facing())),
            Some((Dir::West, false, Dir::West))
        );
        // Facing West but backing East (gen-s12-061 at seed 1, loops 0, where the robot backed
        // on into the wall until SimTime): past the centre the way it moves, the wall touched
        // the one East, and the robot faces West.
        let backed = sighting(at(2.3, 0.1, 3.1), true, &bumped).bump;
        assert_eq!(
            backed,
            Some(Bump {
                cell: Cell::new(0, 1),
                ahead: Dir::East,
                backing: true,
                pushing_ahead: true
            })
        );
        assert_eq!(backed.map(|b| b.facing()), Some(Dir::West));
        let calm = Measures {
            collision: Some(false),
            ..Measures::default()
        };
        assert_eq!(sighting(at(2.3, 0.1, 0.1), false, &calm).bump, None);
    }

    #[test]
    fn backing_is_a_mean_output_below_the_backing_speed() {
        assert!(is_backing((-0.1, -0.08)));
        assert!(!is_backing((0.1, 0.08)));
        // Turning in place, or nearly: not backing.
        assert!(!is_backing((-0.15, 0.15)));
        assert!(!is_backing((-0.15, 0.145)));
        assert!(is_backing((-0.15, 0.135)));
    }

    #[test]
    fn the_centred_cell_and_the_ground_sensor_are_handed_on() {
        let map = GridMap::new();
        let on_target = Measures {
            ground: Some(0),
            ..Measures::default()
        };
        let sighting = |pose: Pose, measures: &Measures| {
            perceive(
                &map,
                pose,
                false,
                &ANGLES,
                &[None; 4],
                measures,
                Learning::StrongTwice,
            )
        };
        let s = sighting(at(-2.1, 4.2, 1.6), &on_target);
        assert_eq!((s.centred, s.on_target), (Some(Cell::new(2, -1)), true));
        let off_target = Measures {
            ground: Some(-1),
            ..Measures::default()
        };
        let s = sighting(at(-1.2, 4.2, 1.6), &off_target);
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
        let perceived =
            |learning| perceive(&GridMap::new(), pose, false, &ANGLES, &ir, &calm, learning).walls;
        let learnt = perceived(Learning::StrongTwice);
        assert_eq!(learnt, classify(&GridMap::new(), pose, &ANGLES, &ir, true));
        assert!(!learnt.is_empty());
        assert!(perceived(Learning::Off).is_empty());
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
            &readings,
            true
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
            &readings,
            true
        )
        .is_empty());
    }
}
