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
pub(crate) fn scene_within(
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
