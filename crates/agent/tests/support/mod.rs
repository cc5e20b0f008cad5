//! The agent's view of a generated or official maze ([`ciberpath_maze::Maze`], absolute lab
//! cells): cells relative to the start, as the agent's map counts them, and the true walls as
//! perfect perception reports them.
//!
//! `ciberpath-maze` is a dev-dependency and knows nothing of the agent, so the conversions
//! between its cells and the agent's live here, used by every test file of this crate.
// Each test binary uses a part of this module.
#![allow(dead_code)]

use ciberpath_agent::map::{Cell, Dir, GridMap, Observation, Wall};
use ciberpath_maze::Maze;

/// The maze's direction for the agent's.
pub fn maze_dir(dir: Dir) -> ciberpath_maze::Dir {
    match dir {
        Dir::North => ciberpath_maze::Dir::North,
        Dir::East => ciberpath_maze::Dir::East,
        Dir::South => ciberpath_maze::Dir::South,
        Dir::West => ciberpath_maze::Dir::West,
    }
}

/// An absolute cell as the agent's [`Cell`] type (the same numbers: lab row and column).
pub fn agent_cell(abs: ciberpath_maze::Cell) -> Cell {
    Cell::new(abs.row, abs.col)
}

/// An absolute lab cell given as the agent's [`Cell`] type, as the maze's.
pub fn maze_cell(abs: Cell) -> ciberpath_maze::Cell {
    ciberpath_maze::Cell::new(abs.row, abs.col)
}

/// Start-relative cells and walls of a [`Maze`]: the agent's cell `(0, 0)` is the start.
pub trait StartRelative {
    /// An absolute cell relative to the start.
    fn to_rel(&self, abs: ciberpath_maze::Cell) -> Cell;
    /// A start-relative cell in absolute coordinates.
    fn to_abs(&self, rel: Cell) -> ciberpath_maze::Cell;
    /// The token cell relative to the start.
    fn token_rel(&self) -> Cell;
    /// The true wall on side `dir` of a start-relative cell, as perfect perception sees it.
    fn wall_rel(&self, rel: Cell, dir: Dir) -> Wall;
}

impl StartRelative for Maze {
    fn to_rel(&self, abs: ciberpath_maze::Cell) -> Cell {
        let start = self.start();
        Cell::new(abs.row - start.row, abs.col - start.col)
    }

    fn to_abs(&self, rel: Cell) -> ciberpath_maze::Cell {
        let start = self.start();
        ciberpath_maze::Cell::new(rel.row + start.row, rel.col + start.col)
    }

    fn token_rel(&self) -> Cell {
        self.to_rel(self.token())
    }

    fn wall_rel(&self, rel: Cell, dir: Dir) -> Wall {
        if self.is_open(self.to_abs(rel), maze_dir(dir)) {
            Wall::Open
        } else {
            Wall::Closed
        }
    }
}

/// Perfect perception in `cell`: marks it visited and observes its four true walls, asserting
/// that no observation conflicts with the map.
pub fn observe_cell(map: &mut GridMap, maze: &Maze, cell: Cell) {
    map.mark_visited(cell);
    for dir in Dir::ALL {
        let observation = map.observe(cell, dir, maze.wall_rel(cell, dir));
        assert!(
            !matches!(observation, Observation::Conflict { .. }),
            "{cell:?} {dir:?}: {observation:?}\n{}",
            maze.picture()
        );
    }
}

#[test]
fn relative_cells_and_walls_agree_with_the_maze() {
    let maze = Maze::generate(3, 0.1);
    assert_eq!(maze.to_rel(maze.start()), Cell::START);
    for abs in maze.cells() {
        let rel = maze.to_rel(abs);
        assert_eq!(maze.to_abs(rel), abs);
        for dir in Dir::ALL {
            let open = maze.is_open(abs, maze_dir(dir));
            assert_eq!(maze.wall_rel(rel, dir) == Wall::Open, open);
            // The same side seen from the neighbour.
            if maze.contains(abs.step(maze_dir(dir))) {
                assert_eq!(
                    maze.wall_rel(rel.step(dir), dir.opposite()),
                    maze.wall_rel(rel, dir)
                );
            }
        }
    }
}
