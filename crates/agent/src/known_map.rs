//! A map known in advance (challenge 1, `-m LAB.xml`): the walls of a lab file turned into a
//! [`GridMap`] relative to the start cell, so the mission can plan directly.
//!
//! A wall separates two neighbouring cells when the midpoint of their centres lies inside one of
//! the lab's wall polygons' bounding boxes (Row-pattern walls are axis-aligned rectangles,
//! `physics.md` §1.5); the outer border closes the maze.
use ciberpath_proto::{Lab, LabCell};

use crate::map::{Cell, Dir, GridMap, Wall};

/// The map of `lab` seen from the lab cell `start`, with the token in the lab cell `token` when
/// given. Every cell is marked visited, every wall known.
pub fn from_lab(lab: &Lab, start: LabCell, token: Option<LabCell>) -> GridMap {
    let cols = (lab.width / 2.0).round().max(1.0) as i32;
    let rows = (lab.height / 2.0).round().max(1.0) as i32;
    let blocked = |x: f64, y: f64| {
        lab.walls.iter().any(|wall| {
            let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for p in &wall.corners {
                x0 = x0.min(p.x);
                x1 = x1.max(p.x);
                y0 = y0.min(p.y);
                y1 = y1.max(p.y);
            }
            (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
        })
    };
    let inside = |c: Cell| (0..rows).contains(&c.row) && (0..cols).contains(&c.col);
    let mut map = GridMap::new();
    for row in 0..rows {
        for col in 0..cols {
            let cell = Cell::new(row, col);
            let rel = Cell::relative(LabCell::new(row, col), start);
            map.mark_visited(rel);
            let (x, y) = (f64::from(2 * col + 1), f64::from(2 * row + 1));
            for dir in Dir::ALL {
                let (dr, dc) = dir.delta();
                let wall =
                    if inside(cell.step(dir)) && !blocked(x + f64::from(dc), y + f64::from(dr)) {
                        Wall::Open
                    } else {
                        Wall::Closed
                    };
                map.observe(rel, dir, wall);
            }
        }
    }
    if let Some(t) = token {
        map.set_token(Cell::relative(t, start));
    }
    map
}

/// The lab's token cell for a robot starting in `start`: the cell of the first target not in
/// the start cell.
pub fn token_of(lab: &Lab, start: LabCell) -> Option<LabCell> {
    lab.targets
        .iter()
        .map(|t| Lab::cell_of(t.position))
        .find(|c| *c != start)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{prove, ProofStatus};
    use ciberpath_maze::Maze;

    /// The agent's cell and direction types for the maze's (both absolute here).
    fn cell(c: ciberpath_maze::Cell) -> Cell {
        Cell::new(c.row, c.col)
    }

    #[test]
    fn a_lab_becomes_its_true_walls_and_the_proof_holds_at_once() {
        for seed in 0..20 {
            let maze = Maze::generate(seed, if seed % 2 == 0 { 0.0 } else { 0.2 });
            let lab = Lab::parse(&maze.to_lab_xml("m"), "m").expect("lab");
            let lab_cell = |c: ciberpath_maze::Cell| LabCell::new(c.row, c.col);
            let map = from_lab(&lab, lab_cell(maze.start()), Some(lab_cell(maze.token())));
            let rel = |abs: ciberpath_maze::Cell| {
                let (abs, start) = (cell(abs), cell(maze.start()));
                Cell::new(abs.row - start.row, abs.col - start.col)
            };
            for abs in maze.cells() {
                for (dir, maze_dir) in Dir::ALL.into_iter().zip(ciberpath_maze::Dir::ALL) {
                    let truth = if maze.is_open(abs, maze_dir) {
                        Wall::Open
                    } else {
                        Wall::Closed
                    };
                    assert_eq!(map.wall(rel(abs), dir), truth, "{abs:?} {dir:?}");
                }
            }
            let token = rel(maze.token());
            assert_eq!(map.token(), Some(token));
            match prove(&map, token, Cell::START) {
                ProofStatus::Proven { path } => {
                    assert_eq!(Some(path.len() - 1), maze.true_shortest_len());
                }
                other => panic!("not proven: {other:?}"),
            }
        }
    }
}
