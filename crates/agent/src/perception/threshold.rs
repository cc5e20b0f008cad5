//! The dynamic threshold for the unknown walls around the robot (the perception stage's
//! [`classify`](super::classify)): for a wall W and a sensor, the lowest reading with W there
//! and the highest without it, from the cycle's two scenes; the midpoint rule when they are
//! [`MIN_SEPARATION`] apart, a one-sided reading when they are nearer (but
//! [`ONE_SIDED_SEPARATION`] apart), and the strong readings that count twice, each checked at
//! the poses around the estimate it must hold at ([`POSE_DOUBT`], [`ONE_SIDED_DOUBT`]).
use crate::ir_model::{poses_around, reading_of, Pose, Scene, Sensor};
use crate::map::{Cell, Dir, GridMap, Wall, WallReading};
use crate::scene::{
    owned_scene_within, region_walls, scene_within, wall_id, wall_scene, OwnedScene, Unknowns,
    WallId,
};

/// A wall reading needs the two hypotheses this far apart (on the 1/d scale: 6σ of the noise, so
/// the midpoint is 3σ from each).
pub(super) const MIN_SEPARATION: f64 = 0.6;
/// A reading this far from the hypotheses' midpoint (5σ of the noise; the other hypothesis is
/// then at least 8σ away) counts as two readings of its wall ([`crate::map::READINGS_TO_DECIDE`]
/// still applies to the tally), when it decides the wall the same way, by the same margin, at
/// every pose within [`POSE_DOUBT`] of the estimate (`holds`): a wall the sensor sees only
/// grazing, whose bound the estimate's error can move by more than the noise, counts once.
pub const STRONG_MARGIN: f64 = 0.5;
/// The pose error (lab units along each axis, and radians of heading, one at a time) a strong
/// reading must hold against ([`STRONG_MARGIN`]).
pub const POSE_DOUBT: f64 = 0.05;
/// The least distance between the bounds for a one-sided reading of an unknown wall
/// (`decide_unknown`): below it the wall changes the reading too little to be told from the
/// model's own error. Measured with a doubt of 0.05 ([`ONE_SIDED_DOUBT`]; release, official
/// noise, `bench --generate 100 --seed 1 --seeds 1` and the official PathFinder labs × 3): 0,
/// 0.2, 0.3 and 0.4 gave medians 1665.5, 1665, 1663.5 and 1668.5, and 707, 706, 707 and 708
/// (one-sided readings off: 1673.5 and 718).
pub const ONE_SIDED_SEPARATION: f64 = 0.2;
/// The position error (lab units along each axis; the heading's is [`POSE_DOUBT`]) a one-sided
/// reading must hold against: twice a strong reading's, since the bounds of a wall that
/// changes the reading little are the ones the pose moves most. At 0.05, C5's generated labs
/// with loops 0.2 (`bench --challenge c5 --generate 50 --loops 0.2 --seeds 3 --heading
/// random`) lost 3 runs of 150 (one with a wall read wrong at a pose error of 0.177); at 0.1,
/// none.
pub const ONE_SIDED_DOUBT: f64 = 0.1;
/// Cells around the robot's whose unknown walls are classified and whose walls make the
/// hypotheses' scenes: the robot's cell and its eight neighbours (a wall farther than that is
/// beyond the reach of every sensor, or the readings' bound from beyond the region rules it out).
pub const REGION: i32 = 1;
/// The farthest a wall's centre line can be from a sensor and still be decided: a reading of
/// [`MIN_SEPARATION`] with a margin for the thickness.
const REACH: f64 = 1.0 / MIN_SEPARATION + 0.15;
/// The highest reading from anything outside a scene.
pub(super) const FAR_READING: f64 = 0.4;
/// The reading that tells Closed from Open, given the bounds `r_closed` (the lowest reading with
/// the wall there) and `r_open` (the highest without it): `None` unless they are
/// [`MIN_SEPARATION`] apart, else the side of their midpoint `z` is on.
pub(super) fn decide(z: f64, r_closed: f64, r_open: f64) -> Option<Wall> {
    if r_closed - r_open < MIN_SEPARATION {
        return None;
    }
    Some(if z > (r_closed + r_open) / 2.0 {
        Wall::Closed
    } else {
        Wall::Open
    })
}

/// [`decide`] for an unknown wall, and where its bounds are nearer than [`MIN_SEPARATION`] (but
/// at least [`ONE_SIDED_SEPARATION`] apart) a *one-sided* reading: Closed when `z` is at least
/// half [`MIN_SEPARATION`] (3σ) above the highest reading without the wall, Open when at least
/// that below the lowest with it. Each is as far from the hypothesis it rules out as a
/// decision of [`decide`] with its bounds [`MIN_SEPARATION`] apart, and the two cannot both
/// hold, the bounds being nearer.
fn decide_unknown(z: f64, r_closed: f64, r_open: f64) -> Option<Wall> {
    if r_closed - r_open >= MIN_SEPARATION {
        return decide(z, r_closed, r_open);
    }
    if r_closed - r_open < ONE_SIDED_SEPARATION {
        return None;
    }
    let margin = MIN_SEPARATION / 2.0;
    if z - r_open >= margin {
        Some(Wall::Closed)
    } else if r_closed - z >= margin {
        Some(Wall::Open)
    } else {
        None
    }
}

/// The nearest exact element of `scene` seen by `sensor` and the nearest one of another wall:
/// `((d, owner), d_other)`, infinite distances when there is none.
fn nearest_two(sensor: &Sensor, owned: &OwnedScene) -> ((f64, Option<WallId>), f64) {
    let mut best = (f64::INFINITY, None);
    let mut other = f64::INFINITY;
    let faces = owned
        .scene
        .faces
        .iter()
        .zip(&owned.face_owners)
        .filter_map(|(face, owner)| Some((sensor.face(face)?, *owner)));
    let corners = owned
        .scene
        .corners
        .iter()
        .zip(&owned.corner_owners)
        .filter_map(|(q, owner)| Some((sensor.corner(*q)?, *owner)));
    for (d, owner) in faces.chain(corners) {
        if best.1 == Some(owner) {
            best.0 = best.0.min(d);
        } else if d < best.0 {
            other = best.0;
            best = (d, Some(owner));
        } else {
            other = other.min(d);
        }
    }
    (best, other)
}

/// The distance from `p` to the wall `id` (its centre line), for pruning the candidates.
fn distance_to_wall(p: [f64; 2], (cell, dir): WallId) -> f64 {
    let (cx, cy) = cell.centre();
    let (x0, x1, y0, y1) = match dir {
        Dir::North | Dir::South => (cx - 1.0, cx + 1.0, cy + 1.0, cy + 1.0),
        Dir::East | Dir::West => (cx + 1.0, cx + 1.0, cy - 1.0, cy + 1.0),
    };
    let dx = (x0 - p[0]).max(p[0] - x1).max(0.0);
    let dy = (y0 - p[1]).max(p[1] - y1).max(0.0);
    dx.hypot(dy)
}

/// Classifies the unknown walls within [`REGION`] cell of `cell` (the robot's) that some
/// sensor's reading decides, appending one reading per sensor and wall to `out`.
///
/// For wall W and a sensor, the lowest reading with W there is that of the known walls plus W
/// (the other unknown walls absent), the highest without it that of the known walls and every
/// other unknown wall at its nearest possible place, or of anything beyond the region
/// ([`beyond_region`]), whichever is higher; the reading decides W when these are
/// [`MIN_SEPARATION`] apart. Both bounds come from one scene each for the whole cycle: the
/// second leaves out W's own faces and corners, which (W being unknown) are all that change when
/// W is taken away.
#[allow(clippy::too_many_arguments)]
pub(super) fn classify_unknown(
    map: &GridMap,
    cell: Cell,
    pose: Pose,
    angles: &[f64],
    readings: &[Option<f64>],
    strong_twice: bool,
    out: &mut Vec<WallReading>,
) {
    let candidates: Vec<WallId> = region_walls(cell, REGION)
        .filter(|&(c, d)| map.wall(c, d) == Wall::Unknown)
        .map(|(c, d)| wall_id(c, d))
        .collect();
    // The sensors with a reading and some candidate within reach (most cycles, none: the
    // scenes are built only for those that have one).
    let sensors: Vec<(Sensor, f64, f64)> = angles
        .iter()
        .zip(readings)
        .filter_map(|(phi, reading)| Some((Sensor::new(pose, *phi), *phi, (*reading)?)))
        .filter(|(sensor, _, _)| {
            candidates
                .iter()
                .any(|id| distance_to_wall(sensor.origin, *id) <= REACH)
        })
        .collect();
    if sensors.is_empty() {
        return;
    }
    let lower = scene_within(map, cell, REGION, Unknowns::Absent, None);
    let upper = owned_scene_within(map, cell, REGION, Unknowns::Present);
    // Each candidate's own elements, as there (the rest absent), built on first need.
    let mut alone: Vec<Option<Scene>> = vec![None; candidates.len()];
    // One reading per wall and cycle: the first sensor's that decides it (pushed twice when it
    // is strong, STRONG_MARGIN).
    let mut read = vec![false; candidates.len()];
    let scenes = Scenes {
        lower: &lower,
        upper: &upper,
        cell,
    };
    for (sensor, phi, z) in sensors {
        let view = View::of(&sensor, &scenes);
        for ((id, built), read) in candidates.iter().zip(alone.iter_mut()).zip(read.iter_mut()) {
            // A wall farther than this cannot read above MIN_SEPARATION.
            if *read || distance_to_wall(sensor.origin, *id) > REACH {
                continue;
            }
            let own = built.get_or_insert_with(|| {
                wall_scene(map, *id, Unknowns::Absent, Some((id.0, id.1, Wall::Closed)))
            });
            let Some((r_closed, r_open)) = view.bounds(&sensor, *id, own) else {
                continue;
            };
            let Some(wall) = decide_unknown(z, r_closed, r_open) else {
                continue;
            };
            // A one-sided reading must rule its hypothesis out from every pose near the
            // estimate (ONE_SIDED_DOUBT), a strong one from those within POSE_DOUBT.
            let one_sided = r_closed - r_open < MIN_SEPARATION;
            let near = (ONE_SIDED_DOUBT, POSE_DOUBT);
            if one_sided && !holds(&scenes, (*id, own), pose, phi, z, wall, near, false) {
                continue;
            }
            *read = true;
            let reading = WallReading {
                cell: id.0,
                dir: id.1,
                wall,
            };
            out.push(reading);
            let near = (POSE_DOUBT, POSE_DOUBT);
            if strong_twice
                && strong(z, r_closed, r_open)
                && holds(&scenes, (*id, own), pose, phi, z, wall, near, true)
            {
                out.push(reading);
            }
        }
    }
}

/// Whether a reading `z` is strong: [`STRONG_MARGIN`] from the midpoint of the bounds
/// `r_closed` and `r_open`; for a one-sided reading ([`decide_unknown`]), 8σ beyond the bound it
/// rules out, as a strong reading of bounds [`MIN_SEPARATION`] apart is at least.
fn strong(z: f64, r_closed: f64, r_open: f64) -> bool {
    if r_closed - r_open >= MIN_SEPARATION {
        return (z - (r_closed + r_open) / 2.0).abs() >= STRONG_MARGIN;
    }
    let beyond = STRONG_MARGIN + MIN_SEPARATION / 2.0;
    z - r_open >= beyond || r_closed - z >= beyond
}

/// The cycle's scenes a wall's bounds come from ([`classify_unknown`]): the known walls alone,
/// and with every unknown wall present (owners kept); `cell` the robot's.
struct Scenes<'a> {
    lower: &'a Scene,
    upper: &'a OwnedScene,
    cell: Cell,
}

/// What one sensor sees of the [`Scenes`]: the nearest known wall, the nearest element with
/// every unknown wall present (its owner) and the nearest of another wall, and the highest
/// reading from beyond the region ([`beyond_region`]).
struct View {
    d_lower: f64,
    d_near: f64,
    near_owner: Option<WallId>,
    d_other: f64,
    far: f64,
}

impl View {
    fn of(sensor: &Sensor, scenes: &Scenes) -> View {
        let ((d_near, near_owner), d_other) = nearest_two(sensor, scenes.upper);
        View {
            d_lower: sensor.nearest(scenes.lower).unwrap_or(f64::INFINITY),
            d_near,
            near_owner,
            d_other,
            far: beyond_region(sensor.origin, scenes.cell),
        }
    }

    /// The bounds `(r_closed, r_open)` of wall `id`, whose own elements are `own`: the lowest
    /// reading with it there and the highest without it; `None` when the sensor does not see
    /// it, or sees a known wall nearer (W then changes nothing it reads).
    fn bounds(&self, sensor: &Sensor, id: WallId, own: &Scene) -> Option<(f64, f64)> {
        let d_wall = sensor.nearest(own)?;
        if d_wall >= self.d_lower {
            return None;
        }
        let d_open = if self.near_owner == Some(id) {
            self.d_other
        } else {
            self.d_near
        };
        Some((reading_of(d_wall), reading_of(d_open).max(self.far)))
    }
}

/// Whether the reading `z` of the sensor at rim angle `phi` decides wall `id` (whose own
/// elements are `own`) as `wall` ([`decide_unknown`]), and with `need_strong` is strong
/// ([`strong`]), at each pose `doubt` from `pose`: `doubt.0` along x and along y, `doubt.1` of
/// heading.
#[allow(clippy::too_many_arguments)]
fn holds(
    scenes: &Scenes,
    (id, own): (WallId, &Scene),
    pose: Pose,
    phi: f64,
    z: f64,
    wall: Wall,
    doubt: (f64, f64),
    need_strong: bool,
) -> bool {
    poses_around(pose, doubt).into_iter().all(|moved| {
        let sensor = Sensor::new(moved, phi);
        View::of(&sensor, scenes)
            .bounds(&sensor, id, own)
            .is_some_and(|(r_closed, r_open)| {
                decide_unknown(z, r_closed, r_open) == Some(wall)
                    && (!need_strong || strong(z, r_closed, r_open))
            })
    })
}

/// The highest reading anything outside the region of [`REGION`] cell around `cell` can give a
/// sensor at `p`: every element there is at least as far as the region's edge.
fn beyond_region(p: [f64; 2], cell: Cell) -> f64 {
    let (cx, cy) = cell.centre();
    let half = 2.0 * f64::from(REGION) + 1.0;
    let edge = (half - (p[0] - cx).abs()).min(half - (p[1] - cy).abs());
    reading_of(edge.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::classify;

    const ANGLES: [f64; 4] = crate::ir_model::DEFAULT_ANGLES;

    fn at(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }

    #[test]
    fn one_sided_readings_rule_out_one_hypothesis_where_the_bounds_are_near() {
        // Bounds MIN_SEPARATION apart or more: the midpoint decides.
        assert_eq!(decide_unknown(1.45, 1.8, 1.0), Some(Wall::Closed));
        assert_eq!(decide_unknown(1.35, 1.8, 1.0), Some(Wall::Open));
        // Nearer: 3σ beyond one bound, or nothing.
        let (r_closed, r_open) = (1.77, 1.32);
        assert_eq!(decide_unknown(1.65, r_closed, r_open), Some(Wall::Closed));
        assert_eq!(decide_unknown(2.5, r_closed, r_open), Some(Wall::Closed));
        assert_eq!(decide_unknown(1.55, r_closed, r_open), None);
        assert_eq!(decide_unknown(1.45, r_closed, r_open), Some(Wall::Open));
        assert_eq!(decide_unknown(0.2, r_closed, r_open), Some(Wall::Open));
        // Strong: 8σ from the hypothesis ruled out.
        assert!(strong(r_open + 0.85, r_closed, r_open));
        assert!(!strong(r_open + 0.75, r_closed, r_open));
        assert!(strong(r_closed - 0.85, r_closed, r_open));
        // Bounds nearer than ONE_SIDED_SEPARATION: nothing, whatever the reading.
        for z in [0.0, 1.0, 1.05, 3.0] {
            assert_eq!(decide_unknown(z, 1.1, 1.0), None);
        }
        // The midpoint rule of the known sides is unchanged.
        assert_eq!(decide(2.5, r_closed, r_open), None);
    }

    #[test]
    fn a_one_sided_reading_must_hold_at_every_pose_near_the_estimate() {
        // At the start's centre facing East, nothing known: the left sensor's bounds for the
        // North wall are nearer than MIN_SEPARATION (the unknown East wall could stand in its
        // cone), and a reading of 2.2 (the official default lab's start reads 2.1 to 2.5 there)
        // rules out the wall's absence at the estimate; but 0.1 farther East the East wall
        // would come nearer into the cone, the bounds too near to tell: nothing is read. With
        // the East wall known Open the bounds are MIN_SEPARATION apart: the midpoint decides
        // (and the reading is strong there: twice).
        let bounds = |known: &GridMap, pose: Pose| {
            let lower = scene_within(known, Cell::START, REGION, Unknowns::Absent, None);
            let upper = owned_scene_within(known, Cell::START, REGION, Unknowns::Present);
            let scenes = Scenes {
                lower: &lower,
                upper: &upper,
                cell: Cell::START,
            };
            let left = Sensor::new(pose, ANGLES[1]);
            let id = wall_id(Cell::START, Dir::North);
            let own = wall_scene(
                known,
                id,
                Unknowns::Absent,
                Some((id.0, id.1, Wall::Closed)),
            );
            View::of(&left, &scenes)
                .bounds(&left, id, &own)
                .expect("the left sensor sees the North wall")
        };
        let north = |known: &GridMap, pose: Pose| {
            classify(known, pose, &ANGLES, &[None, Some(2.2), None, None], true)
                .into_iter()
                .filter(|w| (w.cell, w.dir) == (Cell::START, Dir::North))
                .map(|w| w.wall)
                .collect::<Vec<_>>()
        };
        let mut known = GridMap::new();
        let pose = at(0.0, 0.0, 0.0);
        let (r_closed, r_open) = bounds(&known, pose);
        assert!(r_closed - r_open < MIN_SEPARATION, "{r_closed} {r_open}");
        assert_eq!(decide_unknown(2.2, r_closed, r_open), Some(Wall::Closed));
        let (r_closed, r_open) = bounds(&known, at(ONE_SIDED_DOUBT, 0.0, 0.0));
        assert!(
            r_closed - r_open < ONE_SIDED_SEPARATION,
            "{r_closed} {r_open}"
        );
        assert!(north(&known, pose).is_empty());
        known.observe(Cell::START, Dir::East, Wall::Open);
        let (r_closed, r_open) = bounds(&known, pose);
        assert!(r_closed - r_open >= MIN_SEPARATION, "{r_closed} {r_open}");
        assert_eq!(north(&known, pose), vec![Wall::Closed, Wall::Closed]);
    }
}
