//! From IR readings to walls, and from the map to the geometry the filter measures against.
//!
//! * [`scene`] turns the believed walls around the robot into faces and corners in the agent's
//!   frame, exactly as the simulator builds Row-pattern walls (`physics.md` §1.3, §1.5): inner
//!   walls are 0.2-thick rectangles centred on the cell boundary, vertical pieces one cell long
//!   with four corners, horizontal walls merged into runs whose corners exist only at the run's
//!   ends; the outer border has no thickness. Whether a Closed wall is the border depends on the
//!   maze's extent: it is the border when the cell beyond is impossible, an inner wall when the
//!   cell beyond is inside the known extent (the maze is a full rectangle), and of unknown
//!   thickness otherwise.
//! * [`classify`] decides Open / Closed for the sides of the robot's cell with a *dynamic
//!   threshold*: for each sensor, the lowest reading the simulator could give if the wall is
//!   there (other unknown walls absent) and the highest it could give if it is not (other unknown
//!   walls present) are computed for the current pose estimate; only when they are far apart is
//!   the reading compared with their midpoint. It runs only while the robot is aligned with an
//!   axis and near the cell's centre.
use crate::estimate::wrap;
use crate::ir_model::{ideal_reading, Face, Pose, Scene};
use crate::map::{Cell, Dir, GridMap, Wall};

/// Half the wall thickness.
const HALF_THICKNESS: f64 = 0.1;
/// Cells around the robot's cell included in a scene.
const SCENE_RADIUS: i32 = 2;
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

/// How unknown things enter a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unknowns {
    /// As uncertain elements (the filter's view: don't measure against them).
    Uncertain,
    /// Left out (a lower bound on readings).
    Absent,
    /// Taken as present at their nearest possible place (an upper bound on readings).
    Present,
}

/// Whether the cell beyond a wall is in the maze: `Some(true)` inside the known extent,
/// `Some(false)` impossible, `None` not known yet.
fn in_maze(map: &GridMap, cell: Cell) -> Option<bool> {
    if !map.is_possible(cell) {
        return Some(false);
    }
    let e = map.extent();
    let inside =
        (e.min_row..=e.max_row).contains(&cell.row) && (e.min_col..=e.max_col).contains(&cell.col);
    inside.then_some(true)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Certainty {
    Exact,
    Uncertain,
}

struct Builder {
    scene: Scene,
    unknowns: Unknowns,
}

impl Builder {
    fn face(&mut self, face: Face, certainty: Certainty) {
        match (certainty, self.unknowns) {
            (Certainty::Exact, _) | (Certainty::Uncertain, Unknowns::Present) => {
                self.scene.faces.push(face)
            }
            (Certainty::Uncertain, Unknowns::Uncertain) => self.scene.uncertain_faces.push(face),
            (Certainty::Uncertain, Unknowns::Absent) => {}
        }
    }

    fn corner(&mut self, corner: [f64; 2], certainty: Certainty) {
        match (certainty, self.unknowns) {
            (Certainty::Exact, _) | (Certainty::Uncertain, Unknowns::Present) => {
                self.scene.corners.push(corner)
            }
            (Certainty::Uncertain, Unknowns::Uncertain) => {
                self.scene.uncertain_corners.push(corner)
            }
            (Certainty::Uncertain, Unknowns::Absent) => {}
        }
    }
}

/// The state of a wall, with an optional override (for hypotheses).
fn wall_state(map: &GridMap, cell: Cell, dir: Dir, assume: Option<(Cell, Dir, Wall)>) -> Wall {
    if let Some((c, d, w)) = assume {
        if (c == cell && d == dir) || (c.step(d) == cell && d.opposite() == dir) {
            return w;
        }
    }
    map.wall(cell, dir)
}

/// Adds the faces and corners of the wall on side `dir` of `cell`.
fn add_wall(
    b: &mut Builder,
    map: &GridMap,
    cell: Cell,
    dir: Dir,
    assume: Option<(Cell, Dir, Wall)>,
) {
    let state = wall_state(map, cell, dir, assume);
    if state == Wall::Open {
        return;
    }
    let (cx, cy) = cell.centre();
    let beyond = in_maze(map, cell.step(dir));
    let here = in_maze(map, cell);
    // Border: the maze ends on this side.
    let border = beyond == Some(false) || here == Some(false);
    let thickness_known = beyond.is_some() && here.is_some();
    let h = HALF_THICKNESS;
    // Closed but possibly the border: under the lower-bound view take the farther placement (the
    // zero-thickness border line), under the upper-bound view the nearer one (an inner wall).
    let (border, certainty) = match (state, thickness_known, b.unknowns) {
        (Wall::Closed, true, _) => (border, Certainty::Exact),
        (Wall::Closed, false, Unknowns::Absent) => (true, Certainty::Exact),
        (Wall::Closed, false, Unknowns::Present) => (false, Certainty::Exact),
        _ => (false, Certainty::Uncertain),
    };
    match dir {
        Dir::East | Dir::West => {
            let x = if dir == Dir::East { cx + 1.0 } else { cx - 1.0 };
            let (y0, y1) = (cy - 1.0, cy + 1.0);
            if border {
                b.face(Face::Vertical { x, y0, y1 }, certainty);
                return;
            }
            for fx in [x - h, x + h] {
                b.face(Face::Vertical { x: fx, y0, y1 }, certainty);
            }
            for fy in [y0, y1] {
                b.face(
                    Face::Horizontal {
                        y: fy,
                        x0: x - h,
                        x1: x + h,
                    },
                    certainty,
                );
                for fx in [x - h, x + h] {
                    b.corner([fx, fy], certainty);
                }
            }
        }
        Dir::North | Dir::South => {
            let y = if dir == Dir::North {
                cy + 1.0
            } else {
                cy - 1.0
            };
            let (x0, x1) = (cx - 1.0, cx + 1.0);
            if border {
                b.face(Face::Horizontal { y, x0, x1 }, certainty);
                return;
            }
            for fy in [y - h, y + h] {
                b.face(Face::Horizontal { y: fy, x0, x1 }, certainty);
            }
            // Runs merge neighbouring horizontal walls: corners only where the run ends.
            for (side, fx) in [(Dir::West, x0), (Dir::East, x1)] {
                let next = wall_state(map, cell.step(side), dir, assume);
                let end = match next {
                    Wall::Closed => None,
                    Wall::Open => Some(certainty),
                    Wall::Unknown => Some(Certainty::Uncertain),
                };
                if let Some(c) = end {
                    b.face(
                        Face::Vertical {
                            x: fx,
                            y0: y - h,
                            y1: y + h,
                        },
                        c,
                    );
                    for fy in [y - h, y + h] {
                        b.corner([fx, fy], c);
                    }
                }
            }
        }
    }
}

/// The believed geometry around `around` (cells within two of it), with `assume`
/// overriding one wall.
pub fn scene(
    map: &GridMap,
    around: Cell,
    unknowns: Unknowns,
    assume: Option<(Cell, Dir, Wall)>,
) -> Scene {
    scene_within(map, around, SCENE_RADIUS, unknowns, assume)
}

/// [`scene`] over the cells within `radius` of `around`.
fn scene_within(
    map: &GridMap,
    around: Cell,
    radius: i32,
    unknowns: Unknowns,
    assume: Option<(Cell, Dir, Wall)>,
) -> Scene {
    let mut b = Builder {
        scene: Scene::default(),
        unknowns,
    };
    for dr in -radius..=radius {
        for dc in -radius..=radius {
            let cell = Cell::new(around.row + dr, around.col + dc);
            // Each wall once: the north and east sides, plus the region's south and west edges.
            add_wall(&mut b, map, cell, Dir::North, assume);
            add_wall(&mut b, map, cell, Dir::East, assume);
            if dr == -radius {
                add_wall(&mut b, map, cell, Dir::South, assume);
            }
            if dc == -radius {
                add_wall(&mut b, map, cell, Dir::West, assume);
            }
        }
    }
    b.scene
}

/// The axis direction nearest to an angle (radians).
pub fn nearest_dir(angle: f64) -> Dir {
    Dir::from_heading_deg(wrap(angle).to_degrees())
}

/// One wall decision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WallReading {
    /// The robot's cell.
    pub cell: Cell,
    /// The side.
    pub dir: Dir,
    /// What the reading says.
    pub wall: Wall,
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

    #[test]
    fn a_known_inner_wall_is_exact_and_an_unknown_one_uncertain() {
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::East, Wall::Open);
        map.observe(Cell::START, Dir::North, Wall::Closed);
        let s = scene(&map, Cell::START, Unknowns::Uncertain, None);
        // The north wall: inner (the start row... its thickness is known only if the cell beyond
        // is inside the extent or impossible). Here the extent is two cells wide and one high, so
        // the cell north may or may not be in the maze: uncertain.
        assert!(s.uncertain_faces.contains(&Face::Horizontal {
            y: 0.9,
            x0: -1.0,
            x1: 1.0
        }));
        assert!(!s.faces.contains(&Face::Horizontal {
            y: 0.9,
            x0: -1.0,
            x1: 1.0
        }));
    }
}
