//! A rectangular grid maze with a start and a token, its seeded generation, and its Lab and
//! Grid files (`physics.md` §1.5–1.8, `protocol.md` §3.1.2, §3.2).
//!
//! * [`Maze::generate`]: a perfect maze (a random spanning tree by depth-first backtracking from
//!   a random cell, neighbours drawn among the unvisited ones in N, E, S, W order), then each
//!   remaining inner wall removed with probability `loop_fraction` (loops), a random start cell,
//!   and the token in a random cell at least [`MIN_TOKEN_DISTANCE`] steps from the start.
//!   [`Maze::generate_with`] takes the least distance as a parameter (`ciberpath gen`); with
//!   [`MIN_TOKEN_DISTANCE`] it gives exactly the maze of `generate`, so existing seeds keep their
//!   mazes (a test holds their fingerprint).
//! * Coordinates are absolute lab cells ([`Cell`]).
//! * [`Maze::row_lab`] is the maze as proto's [`RowLab`] (the official Row-pattern format), with
//!   the beacon (height 4) and the target (radius 1) on the token's centre, as in the PathFinder
//!   labs; [`Maze::grid`] is the start cell's centre with a heading. [`Maze::from_lab`] reads any
//!   parsed lab back into cells ([`RowLab::from_lab`]).
use std::collections::VecDeque;

use ciberpath_proto::{Beacon, Grid, GridPosition, Lab, Point, RowLab, Target};

use crate::{Cell, Dir, SplitMix64};

/// Columns of the generated mazes (the PathFinder labs' 28 × 14 units).
pub const MAZE_COLS: i32 = 14;
/// Rows of the generated mazes.
pub const MAZE_ROWS: i32 = 7;

/// The least token–start distance (cell steps) of a generated maze.
pub const MIN_TOKEN_DISTANCE: usize = 6;

/// A rectangular grid maze with a start and a token: see the module documentation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Maze {
    cols: i32,
    rows: i32,
    /// `rows × cols`: passage from (r, c) to (r, c + 1).
    open_east: Vec<bool>,
    /// `rows × cols`: passage from (r, c) to (r + 1, c).
    open_north: Vec<bool>,
    start: Cell,
    token: Cell,
}

impl Maze {
    /// A random 14 × 7 maze from `seed`; `loop_fraction` of the walls left by the spanning tree
    /// are removed (0 gives a perfect maze). The token is at least [`MIN_TOKEN_DISTANCE`] steps
    /// from the start.
    pub fn generate(seed: u64, loop_fraction: f64) -> Maze {
        let (mut maze, mut rng) = Maze::carve(seed, loop_fraction);
        // Always succeeds: a connected maze of 98 cells always has cells 6 or more steps from
        // any start (a radius-5 diamond holds at most 61 cells). Were it to fail, the token would
        // stay on the start, as before this function had a sibling.
        maze.place_start_and_token(&mut rng, MIN_TOKEN_DISTANCE);
        maze
    }

    /// [`Maze::generate`] with the least token–start distance as a parameter;
    /// `generate_with(seed, f, MIN_TOKEN_DISTANCE)` is `Some(generate(seed, f))`.
    ///
    /// The start is drawn at random; if no cell lies `min_distance` steps from it, the start is
    /// drawn again among the cells that have one (one more draw), and the token among the cells
    /// that far from it. `None` when no two cells of the maze are `min_distance` steps apart
    /// (the maze's diameter is smaller).
    pub fn generate_with(seed: u64, loop_fraction: f64, min_distance: usize) -> Option<Maze> {
        let (mut maze, mut rng) = Maze::carve(seed, loop_fraction);
        maze.place_start_and_token(&mut rng, min_distance)
            .then_some(maze)
    }

    /// A `cols × rows` maze with every side closed.
    pub(crate) fn walled(cols: i32, rows: i32, start: Cell, token: Cell) -> Maze {
        let n = (cols * rows) as usize;
        Maze {
            cols,
            rows,
            open_east: vec![false; n],
            open_north: vec![false; n],
            start,
            token,
        }
    }

    /// The walls: a random spanning tree, then loops. Returns the generator for the next draws.
    pub(crate) fn carve(seed: u64, loop_fraction: f64) -> (Maze, SplitMix64) {
        let mut rng = SplitMix64::new(seed);
        let (cols, rows) = (MAZE_COLS, MAZE_ROWS);
        let n = (cols * rows) as usize;
        let mut maze = Maze::walled(cols, rows, Cell::new(0, 0), Cell::new(0, 0));
        // Spanning tree: depth-first backtracking.
        let mut in_tree = vec![false; n];
        let first = Cell::new(
            rng.below(rows as usize) as i32,
            rng.below(cols as usize) as i32,
        );
        let mut stack = vec![first];
        in_tree[maze.index(first)] = true;
        while let Some(&cell) = stack.last() {
            let fresh: Vec<Dir> = Dir::ALL
                .into_iter()
                .filter(|&dir| {
                    let next = cell.step(dir);
                    maze.contains(next) && !in_tree[maze.index(next)]
                })
                .collect();
            if fresh.is_empty() {
                stack.pop();
                continue;
            }
            let dir = fresh[rng.below(fresh.len())];
            let next = cell.step(dir);
            maze.set_open(cell, dir);
            in_tree[maze.index(next)] = true;
            stack.push(next);
        }
        // Loops: every remaining inner wall, in a fixed order, removed with the given chance.
        for row in 0..rows {
            for col in 0..cols {
                let cell = Cell::new(row, col);
                for dir in [Dir::North, Dir::East] {
                    if maze.contains(cell.step(dir))
                        && !maze.is_open(cell, dir)
                        && rng.chance(loop_fraction)
                    {
                        maze.set_open(cell, dir);
                    }
                }
            }
        }
        (maze, rng)
    }

    /// Draws the start, then the token among the cells at least `min_distance` steps away (see
    /// [`Maze::generate_with`]); `false`, with the token on the start, when no cell pair is
    /// that far apart.
    fn place_start_and_token(&mut self, rng: &mut SplitMix64, min_distance: usize) -> bool {
        self.start = Cell::new(
            rng.below(self.rows as usize) as i32,
            rng.below(self.cols as usize) as i32,
        );
        let mut far = self.cells_at_least(self.start, min_distance);
        if far.is_empty() {
            let starts: Vec<Cell> = self
                .cells()
                .filter(|&cell| !self.cells_at_least(cell, min_distance).is_empty())
                .collect();
            let Some(&start) = starts.get(rng.below(starts.len())) else {
                self.token = self.start;
                return false;
            };
            self.start = start;
            far = self.cells_at_least(start, min_distance);
        }
        match far.get(rng.below(far.len())) {
            Some(&token) => {
                self.token = token;
                true
            }
            None => {
                self.token = self.start;
                false
            }
        }
    }

    /// The cells at least `d` steps from `from`, row by row from the bottom.
    fn cells_at_least(&self, from: Cell, d: usize) -> Vec<Cell> {
        let dist = self.bfs(from);
        self.cells()
            .filter(|&cell| dist[self.index(cell)].is_some_and(|steps| steps >= d))
            .collect()
    }

    /// A maze from a parsed lab ([`RowLab::from_lab`]: a wall separates two neighbouring cells
    /// when the midpoint of their centres lies in the bounding box of one of the lab's walls).
    /// `start` and `token` are absolute cells.
    pub fn from_lab(lab: &Lab, start: Cell, token: Cell) -> Maze {
        let cells = RowLab::from_lab(lab);
        let mut maze = Maze::walled(cells.cols() as i32, cells.rows() as i32, start, token);
        for cell in maze.cells().collect::<Vec<_>>() {
            let (row, col) = (cell.row as usize, cell.col as usize);
            if maze.contains(cell.step(Dir::East)) && !cells.east_wall(row, col) {
                maze.set_open(cell, Dir::East);
            }
            if maze.contains(cell.step(Dir::North)) && !cells.north_wall(row, col) {
                maze.set_open(cell, Dir::North);
            }
        }
        maze
    }

    /// Columns.
    pub fn cols(&self) -> i32 {
        self.cols
    }

    /// Rows.
    pub fn rows(&self) -> i32 {
        self.rows
    }

    /// The start cell (absolute).
    pub fn start(&self) -> Cell {
        self.start
    }

    /// The token cell (absolute).
    pub fn token(&self) -> Cell {
        self.token
    }

    /// Whether an absolute cell is in the maze.
    pub fn contains(&self, cell: Cell) -> bool {
        (0..self.rows).contains(&cell.row) && (0..self.cols).contains(&cell.col)
    }

    /// Every cell, row by row from the bottom.
    pub fn cells(&self) -> impl Iterator<Item = Cell> {
        let cols = self.cols;
        (0..self.rows).flat_map(move |row| (0..cols).map(move |col| Cell::new(row, col)))
    }

    /// Whether there is a passage from the absolute `cell` in `dir` (never through the border).
    pub fn is_open(&self, cell: Cell, dir: Dir) -> bool {
        let next = cell.step(dir);
        if !self.contains(cell) || !self.contains(next) {
            return false;
        }
        match dir {
            Dir::East => self.open_east[self.index(cell)],
            Dir::North => self.open_north[self.index(cell)],
            Dir::West => self.open_east[self.index(next)],
            Dir::South => self.open_north[self.index(next)],
        }
    }

    /// BFS steps between two absolute cells, `None` if not connected.
    pub fn distance(&self, from: Cell, to: Cell) -> Option<usize> {
        self.bfs(from)[self.contains(to).then(|| self.index(to))?]
    }

    /// The true shortest token–start length in cell steps.
    pub fn true_shortest_len(&self) -> Option<usize> {
        self.distance(self.token, self.start)
    }

    /// Number of passages (a perfect maze has `cells − 1`).
    pub fn passages(&self) -> usize {
        self.open_east
            .iter()
            .chain(&self.open_north)
            .filter(|&&o| o)
            .count()
    }

    /// The maze as a Row-pattern lab named `name` (module documentation): its walls, and the
    /// beacon and target on the token's centre.
    pub fn row_lab(&self, name: &str) -> RowLab {
        let mut lab = self.walls_row_lab(name);
        let (x, y) = self.token.centre();
        let position = Point { x, y };
        lab.beacons.push(Beacon {
            position,
            height: 4.0,
        });
        lab.targets.push(Target {
            position,
            radius: 1.0,
        });
        lab
    }

    /// The maze's walls as a Row-pattern lab named `name`, without beacons or targets.
    pub(crate) fn walls_row_lab(&self, name: &str) -> RowLab {
        let mut lab = RowLab::new(name, self.cols as usize, self.rows as usize);
        for cell in self.cells() {
            let (row, col) = (cell.row as usize, cell.col as usize);
            lab.set_east_wall(row, col, !self.is_open(cell, Dir::East));
            lab.set_north_wall(row, col, !self.is_open(cell, Dir::North));
        }
        lab
    }

    /// The Lab file text: [`Maze::row_lab`] written by [`RowLab::to_xml`].
    pub fn to_lab_xml(&self, name: &str) -> String {
        self.row_lab(name).to_xml()
    }

    /// The grid: one position, the start cell's centre, with the heading in degrees.
    pub fn grid(&self, heading_deg: f64) -> Grid {
        let (x, y) = self.start.centre();
        Grid {
            positions: vec![GridPosition {
                x,
                y,
                dir_deg: heading_deg,
            }],
        }
    }

    /// The Grid file text: [`Maze::grid`] written by [`Grid::to_xml`].
    pub fn to_grid_xml(&self, heading_deg: f64) -> String {
        self.grid(heading_deg).to_xml()
    }

    /// An ASCII picture (top row first; `S` start, `T` token) for test failure messages.
    pub fn picture(&self) -> String {
        let mut out = String::new();
        for row in (0..self.rows).rev() {
            out.push('+');
            for col in 0..self.cols {
                let open = self.is_open(Cell::new(row, col), Dir::North);
                out.push_str(if open { "  +" } else { "--+" });
            }
            out.push_str("\n|");
            for col in 0..self.cols {
                let cell = Cell::new(row, col);
                let mark = match (cell == self.start, cell == self.token) {
                    (true, _) => "S ",
                    (_, true) => "T ",
                    _ => "  ",
                };
                out.push_str(mark);
                out.push(if self.is_open(cell, Dir::East) {
                    ' '
                } else {
                    '|'
                });
            }
            out.push('\n');
        }
        out.push('+');
        out.push_str(&"--+".repeat(self.cols as usize));
        out.push('\n');
        out
    }

    /// Puts the start and the token on these absolute cells.
    pub(crate) fn place(&mut self, start: Cell, token: Cell) {
        self.start = start;
        self.token = token;
    }

    pub(crate) fn index(&self, cell: Cell) -> usize {
        (cell.row * self.cols + cell.col) as usize
    }

    pub(crate) fn set_open(&mut self, cell: Cell, dir: Dir) {
        let (here, there) = (self.index(cell), self.index(cell.step(dir)));
        match dir {
            Dir::East => self.open_east[here] = true,
            Dir::North => self.open_north[here] = true,
            Dir::West => self.open_east[there] = true,
            Dir::South => self.open_north[there] = true,
        }
    }

    /// BFS steps from `from` to every cell, indexed row by row from the bottom.
    pub(crate) fn bfs(&self, from: Cell) -> Vec<Option<usize>> {
        let mut dist = vec![None; (self.cols * self.rows) as usize];
        if !self.contains(from) {
            return dist;
        }
        dist[self.index(from)] = Some(0);
        let mut queue = VecDeque::from([(from, 0)]);
        while let Some((cell, d)) = queue.pop_front() {
            for dir in Dir::ALL {
                let next = cell.step(dir);
                if self.is_open(cell, dir) && dist[self.index(next)].is_none() {
                    dist[self.index(next)] = Some(d + 1);
                    queue.push_back((next, d + 1));
                }
            }
        }
        dist
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_maze() {
        assert_eq!(Maze::generate(7, 0.1), Maze::generate(7, 0.1));
        assert_ne!(Maze::generate(7, 0.1), Maze::generate(8, 0.1));
    }

    /// The mazes of existing seeds never change: the mission tests and `ciberpath gen` depend
    /// on them. The fingerprint (FNV-1a of the Lab and Grid XML of seeds 0..100, even seeds
    /// perfect, odd ones with loops 0.15) was taken before `generate_with` existed.
    #[test]
    fn existing_seeds_keep_their_mazes() {
        let mut h = 0xcbf2_9ce4_8422_2325_u64;
        for seed in 0..100u64 {
            let maze = Maze::generate(seed, if seed % 2 == 0 { 0.0 } else { 0.15 });
            for b in (maze.to_lab_xml("m") + &maze.to_grid_xml(0.0)).bytes() {
                h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        assert_eq!(h, 0xac6d_b0e1_ffd2_1509);
    }

    #[test]
    fn generate_with_the_default_distance_is_generate() {
        for seed in 0..200 {
            for f in [0.0, 0.15] {
                assert_eq!(
                    Maze::generate_with(seed, f, MIN_TOKEN_DISTANCE),
                    Some(Maze::generate(seed, f))
                );
            }
        }
    }

    #[test]
    fn generate_with_keeps_the_token_at_least_min_distance_away_or_says_none() {
        let mut found_far = 0;
        for seed in 0..100 {
            for d in [1, 10, 19, 30] {
                match Maze::generate_with(seed, 0.0, d) {
                    Some(maze) => {
                        let steps = maze.true_shortest_len().expect("perfect mazes connect");
                        assert!(
                            steps >= d,
                            "seed {seed}, d {d}: {steps}\n{}",
                            maze.picture()
                        );
                        found_far += usize::from(d == 30);
                    }
                    // A 14 × 7 grid has two cells 19 steps apart (opposite corners, at least
                    // the Manhattan distance), so only d = 30 may be out of reach.
                    None => assert_eq!(d, 30, "seed {seed}"),
                }
            }
            // No two cells of 98 are 98 steps apart.
            assert_eq!(Maze::generate_with(seed, 0.0, 98), None);
        }
        assert!(
            found_far > 50,
            "most perfect mazes have a diameter ≥ 30: {found_far}"
        );
    }

    #[test]
    fn a_perfect_maze_is_a_spanning_tree_and_loops_add_passages() {
        for seed in 0..50 {
            let maze = Maze::generate(seed, 0.0);
            assert_eq!(maze.passages(), 14 * 7 - 1, "seed {seed}");
            assert!(maze
                .cells()
                .all(|c| maze.distance(maze.start(), c).is_some()));
            let looped = Maze::generate(seed, 0.2);
            assert!(looped.passages() >= 14 * 7 - 1);
            let d = looped.true_shortest_len().expect("connected");
            assert!(d >= MIN_TOKEN_DISTANCE, "seed {seed}: {d}");
        }
        let passages: usize = (0..50)
            .map(|seed| Maze::generate(seed, 0.2).passages())
            .sum();
        assert!(passages > 50 * 97 + 50 * 5, "loops were added: {passages}");
    }

    #[test]
    fn the_lab_xml_reads_back_as_the_same_maze() {
        for seed in 0..20 {
            let maze = Maze::generate(seed, 0.15);
            let xml = maze.to_lab_xml("test <maze>");
            let lab = Lab::parse(&xml, "generated").expect("valid lab");
            assert_eq!(lab.name, "test <maze>");
            assert_eq!((lab.width, lab.height), (28.0, 14.0));
            assert_eq!(lab.targets.len(), 1);
            let t = lab.targets[0].position;
            assert_eq!(
                (t.x, t.y),
                (
                    f64::from(2 * maze.token().col + 1),
                    f64::from(2 * maze.token().row + 1)
                )
            );
            let back = Maze::from_lab(&lab, maze.start(), maze.token());
            assert_eq!(back, maze, "seed {seed}\n{}", maze.picture());
        }
    }

    #[test]
    fn patterns_have_41_characters_with_walls_at_the_official_places() {
        let maze = Maze::generate(3, 0.0);
        let xml = maze.to_lab_xml("m");
        let patterns: Vec<&str> = xml
            .lines()
            .filter_map(|line| line.split("Pattern=\"").nth(1))
            .map(|rest| rest.trim_end_matches("\"/>"))
            .collect();
        assert_eq!(patterns.len(), 13);
        assert!(patterns.iter().all(|p| p.chars().count() == 41));
        // Pos 12 first (top cell row 6): '|' at 3k+2 exactly where East is closed.
        for k in 0..13 {
            let c = patterns[0].as_bytes()[3 * k + 2];
            let open = maze.is_open(Cell::new(6, k as i32), Dir::East);
            assert_eq!(c == b'|', !open);
        }
        // Pos 11 (on top of cell row 5): "--" at 3k where North of (5, k) is closed.
        for k in 0..14 {
            let c = patterns[1].as_bytes()[3 * k];
            assert_eq!(c == b'-', !maze.is_open(Cell::new(5, k as i32), Dir::North));
        }
    }

    #[test]
    fn the_grid_xml_holds_the_start_centre_and_heading() {
        let maze = Maze::generate(5, 0.0);
        let grid = Grid::parse(&maze.to_grid_xml(90.0), "g").expect("valid");
        let p = grid.positions[0];
        assert_eq!(
            (p.x, p.y, p.dir_deg),
            (
                f64::from(2 * maze.start().col + 1),
                f64::from(2 * maze.start().row + 1),
                90.0
            )
        );
    }
}
