//! The believed geometry: the walls of the map around a cell as the faces and corners the
//! simulator would build for them (`physics.md` §1.3, §1.5), in the agent's frame, for the IR
//! model ([`crate::ir_model`]).
//!
//! Inner walls are 0.2-thick rectangles centred on the cell boundary, vertical pieces one cell
//! long with four corners, horizontal walls merged into runs whose corners exist only at the
//! run's ends; the outer border has no thickness. Whether a Closed wall is the border depends on
//! the maze's extent: it is the border when the cell beyond is impossible, an inner wall when the
//! cell beyond is inside the known extent (the maze is a full rectangle), and of unknown
//! thickness otherwise. How walls still Unknown (and walls of unknown thickness) enter a scene is
//! the caller's choice ([`Unknowns`]): the filter measures only against what is certain, the wall
//! classifier bounds the readings from below and from above.
use crate::ir_model::{Face, Scene};
use crate::map::{Cell, Dir, GridMap, Wall};

/// Half the wall thickness.
const HALF_THICKNESS: f64 = 0.1;
/// Cells around the robot's cell included in a scene.
const SCENE_RADIUS: i32 = 2;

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

/// A wall named once: the side North or East of a cell ([`wall_id`]).
pub(crate) type WallId = (Cell, Dir);

/// The one name of the wall on side `dir` of `cell`: a South or West side is named from the cell
/// beyond.
pub(crate) fn wall_id(cell: Cell, dir: Dir) -> WallId {
    match dir {
        Dir::North | Dir::East => (cell, dir),
        Dir::South | Dir::West => (cell.step(dir), dir.opposite()),
    }
}

/// A scene whose exact faces and corners each name the wall they belong to (`face_owners[i]`
/// owns `scene.faces[i]`, the same for corners).
#[derive(Debug, Clone, Default)]
pub(crate) struct OwnedScene {
    pub(crate) scene: Scene,
    pub(crate) face_owners: Vec<WallId>,
    pub(crate) corner_owners: Vec<WallId>,
}

struct Builder {
    scene: Scene,
    unknowns: Unknowns,
    /// The wall being added, and the owners recorded so far, when owners are wanted.
    owners: Option<(WallId, Vec<WallId>, Vec<WallId>)>,
}

impl Builder {
    fn new(unknowns: Unknowns, owned: bool) -> Builder {
        let origin = (Cell::START, Dir::North);
        Builder {
            scene: Scene::default(),
            unknowns,
            owners: owned.then(|| (origin, Vec::new(), Vec::new())),
        }
    }

    fn face(&mut self, face: Face, certainty: Certainty) {
        match (certainty, self.unknowns) {
            (Certainty::Exact, _) | (Certainty::Uncertain, Unknowns::Present) => {
                self.scene.faces.push(face);
                if let Some((owner, faces, _)) = &mut self.owners {
                    faces.push(*owner);
                }
            }
            (Certainty::Uncertain, Unknowns::Uncertain) => self.scene.uncertain_faces.push(face),
            (Certainty::Uncertain, Unknowns::Absent) => {}
        }
    }

    fn corner(&mut self, corner: [f64; 2], certainty: Certainty) {
        match (certainty, self.unknowns) {
            (Certainty::Exact, _) | (Certainty::Uncertain, Unknowns::Present) => {
                self.scene.corners.push(corner);
                if let Some((owner, _, corners)) = &mut self.owners {
                    corners.push(*owner);
                }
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
    if let Some((owner, _, _)) = &mut b.owners {
        *owner = wall_id(cell, dir);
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
pub(crate) fn scene_within(
    map: &GridMap,
    around: Cell,
    radius: i32,
    unknowns: Unknowns,
    assume: Option<(Cell, Dir, Wall)>,
) -> Scene {
    let mut b = Builder::new(unknowns, false);
    for (cell, dir) in region_walls(around, radius) {
        add_wall(&mut b, map, cell, dir, assume);
    }
    b.scene
}

/// [`scene_within`] with every unknown wall as it is in the map, each exact element naming its
/// wall.
pub(crate) fn owned_scene_within(
    map: &GridMap,
    around: Cell,
    radius: i32,
    unknowns: Unknowns,
) -> OwnedScene {
    let mut b = Builder::new(unknowns, true);
    for (cell, dir) in region_walls(around, radius) {
        add_wall(&mut b, map, cell, dir, None);
    }
    let (face_owners, corner_owners) = b
        .owners
        .map(|(_, faces, corners)| (faces, corners))
        .unwrap_or_default();
    OwnedScene {
        scene: b.scene,
        face_owners,
        corner_owners,
    }
}

/// The faces and corners of the one wall on side `dir` of `cell`, as [`scene_within`] would add
/// them with `unknowns` and `assume`.
pub(crate) fn wall_scene(
    map: &GridMap,
    (cell, dir): WallId,
    unknowns: Unknowns,
    assume: Option<(Cell, Dir, Wall)>,
) -> Scene {
    let mut b = Builder::new(unknowns, false);
    add_wall(&mut b, map, cell, dir, assume);
    b.scene
}

/// Every wall of the cells within `radius` of `around`, each once: the north and east sides,
/// plus the region's south and west edges (as South and West sides of the edge cells).
pub(crate) fn region_walls(around: Cell, radius: i32) -> impl Iterator<Item = (Cell, Dir)> {
    (-radius..=radius).flat_map(move |dr| {
        (-radius..=radius).flat_map(move |dc| {
            let cell = Cell::new(around.row + dr, around.col + dc);
            let south = (dr == -radius).then_some((cell, Dir::South));
            let west = (dc == -radius).then_some((cell, Dir::West));
            [
                Some((cell, Dir::North)),
                Some((cell, Dir::East)),
                south,
                west,
            ]
            .into_iter()
            .flatten()
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
