//! Test support: deterministic 14 × 7 mazes with known answers, and their Lab / Grid XML.
//!
//! Public but `#[doc(hidden)]`: integration tests of this crate and the simulator's tests use it
//! (a `cfg(test)` module would be invisible to them, and a cargo feature would need a
//! self-dev-dependency). It is not part of the agent: the agent never sees a [`TestMaze`].
//!
//! * [`SplitMix64`]: a small seeded generator (Steele, Lea & Flood 2014), so no extra dependency.
//! * [`TestMaze::generate`]: a perfect maze (a random spanning tree by depth-first backtracking
//!   from a random cell, neighbours drawn among the unvisited ones), then each remaining inner
//!   wall removed with probability `loop_fraction` (loops), a random start cell, and the token in
//!   a random cell at least [`MIN_TOKEN_DISTANCE`] steps from the start.
//!   [`TestMaze::generate_with`] takes the least distance as a parameter (`ciberpath gen`); with
//!   [`MIN_TOKEN_DISTANCE`] it gives exactly the maze of `generate`, so existing seeds keep their
//!   mazes (a test holds their fingerprint).
//! * Coordinates here are **absolute** lab cells: `Cell { row, col }` with row 0 at the bottom
//!   and column 0 at the left, centre `(2·col + 1, 2·row + 1)`; the agent's relative cells are
//!   `absolute − start` ([`TestMaze::to_rel`]).
//! * [`TestMaze::to_lab_xml`] writes the official Row-pattern format (`protocol.md` §3.1.2,
//!   `physics.md` §1.5): 41-character patterns, Pos 12 down to 0; for even Pos = 2r, `|` at
//!   index 3k+2 for a wall between columns k and k+1 of row r; for odd Pos = 2r+1, `--` at
//!   indices 3k, 3k+1 for a wall on top of cell (r, k), and `+` at every 3k+2. The outer border is
//!   the lab's implicit border. [`TestMaze::from_lab`] reads any parsed lab back into cells.
use std::collections::VecDeque;
use std::fmt::Write as _;

use ciberpath_proto::cfmt::g;

use crate::map::{Cell, Dir, Wall, MAZE_COLS, MAZE_ROWS};

/// The least token–start distance (cell steps) of a generated maze.
pub const MIN_TOKEN_DISTANCE: usize = 6;

/// SplitMix64: a 64-bit state advanced by a Weyl constant and mixed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from its seed.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (0 when `n` is 0), by multiply-shift.
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// `true` with probability `p` (53-bit uniform in [0, 1) compared with `p`).
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) < p
    }
}

/// A rectangular grid maze with a start and a token: see the module documentation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TestMaze {
    cols: i32,
    rows: i32,
    /// `rows × cols`: passage from (r, c) to (r, c + 1).
    open_east: Vec<bool>,
    /// `rows × cols`: passage from (r, c) to (r + 1, c).
    open_north: Vec<bool>,
    start: Cell,
    token: Cell,
}

impl TestMaze {
    /// A random 14 × 7 maze from `seed`; `loop_fraction` of the walls left by the spanning tree
    /// are removed (0 gives a perfect maze). The token is at least [`MIN_TOKEN_DISTANCE`] steps
    /// from the start.
    pub fn generate(seed: u64, loop_fraction: f64) -> TestMaze {
        let (mut maze, mut rng) = TestMaze::carve(seed, loop_fraction);
        // Always succeeds: a connected maze of 98 cells always has cells 6 or more steps from
        // any start (a radius-5 diamond holds at most 61 cells). Were it to fail, the token would
        // stay on the start, as before this function had a sibling.
        maze.place_start_and_token(&mut rng, MIN_TOKEN_DISTANCE);
        maze
    }

    /// [`TestMaze::generate`] with the least token–start distance as a parameter;
    /// `generate_with(seed, f, MIN_TOKEN_DISTANCE)` is `Some(generate(seed, f))`.
    ///
    /// The start is drawn at random; if no cell lies `min_distance` steps from it, the start is
    /// drawn again among the cells that have one (one more draw), and the token among the cells
    /// that far from it. `None` when no two cells of the maze are `min_distance` steps apart
    /// (the maze's diameter is smaller).
    pub fn generate_with(seed: u64, loop_fraction: f64, min_distance: usize) -> Option<TestMaze> {
        let (mut maze, mut rng) = TestMaze::carve(seed, loop_fraction);
        maze.place_start_and_token(&mut rng, min_distance)
            .then_some(maze)
    }

    /// The walls: a random spanning tree, then loops. Returns the generator for the next draws.
    fn carve(seed: u64, loop_fraction: f64) -> (TestMaze, SplitMix64) {
        let mut rng = SplitMix64::new(seed);
        let (cols, rows) = (MAZE_COLS, MAZE_ROWS);
        let n = (cols * rows) as usize;
        let mut maze = TestMaze {
            cols,
            rows,
            open_east: vec![false; n],
            open_north: vec![false; n],
            start: Cell::new(0, 0),
            token: Cell::new(0, 0),
        };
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
    /// [`TestMaze::generate_with`]); `false`, with the token on the start, when no cell pair is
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

    /// A maze from a parsed lab: a wall separates two neighbouring cells when the midpoint of
    /// their centres lies in the bounding box of one of the lab's walls. `start` and `token` are
    /// absolute cells.
    pub fn from_lab(lab: &ciberpath_proto::Lab, start: Cell, token: Cell) -> TestMaze {
        let cols = (lab.width / 2.0).round().max(1.0) as i32;
        let rows = (lab.height / 2.0).round().max(1.0) as i32;
        let n = (cols * rows) as usize;
        let mut maze = TestMaze {
            cols,
            rows,
            open_east: vec![false; n],
            open_north: vec![false; n],
            start,
            token,
        };
        let blocked = |x: f64, y: f64| {
            lab.walls.iter().any(|wall| {
                let xs = wall.corners.iter().map(|p| p.x);
                let ys = wall.corners.iter().map(|p| p.y);
                let (x0, x1) = (
                    xs.clone().fold(f64::MAX, f64::min),
                    xs.fold(f64::MIN, f64::max),
                );
                let (y0, y1) = (
                    ys.clone().fold(f64::MAX, f64::min),
                    ys.fold(f64::MIN, f64::max),
                );
                (x0..=x1).contains(&x) && (y0..=y1).contains(&y)
            })
        };
        for cell in maze.cells().collect::<Vec<_>>() {
            let (x, y) = (f64::from(2 * cell.col + 1), f64::from(2 * cell.row + 1));
            if maze.contains(cell.step(Dir::East)) && !blocked(x + 1.0, y) {
                maze.set_open(cell, Dir::East);
            }
            if maze.contains(cell.step(Dir::North)) && !blocked(x, y + 1.0) {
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

    /// The token cell relative to the start.
    pub fn token_rel(&self) -> Cell {
        self.to_rel(self.token)
    }

    /// An absolute cell relative to the start.
    pub fn to_rel(&self, abs: Cell) -> Cell {
        Cell::new(abs.row - self.start.row, abs.col - self.start.col)
    }

    /// A start-relative cell in absolute coordinates.
    pub fn to_abs(&self, rel: Cell) -> Cell {
        Cell::new(rel.row + self.start.row, rel.col + self.start.col)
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

    /// The true wall on side `dir` of a start-relative cell, as perfect perception sees it.
    pub fn wall_rel(&self, rel: Cell, dir: Dir) -> Wall {
        if self.is_open(self.to_abs(rel), dir) {
            Wall::Open
        } else {
            Wall::Closed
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

    /// The Lab XML in the official Row-pattern format (module documentation); beacon and target
    /// at the token's centre, as in the PathFinder labs.
    pub fn to_lab_xml(&self, name: &str) -> String {
        let (x, y) = (2 * self.token.col + 1, 2 * self.token.row + 1);
        let mut out = String::new();
        // Writing to a String cannot fail.
        let _ = writeln!(
            out,
            "<Lab Name=\"{}\" Height=\"{}\" Width=\"{}\">",
            escape(name),
            2 * self.rows,
            2 * self.cols
        );
        let _ = writeln!(out, "\t<Beacon X=\"{x}\" Y=\"{y}\" Height=\"4\"/>");
        let _ = writeln!(out, "\t<Target X=\"{x}\" Y=\"{y}\" Radius=\"1\"/>");
        for pos in (0..2 * self.rows - 1).rev() {
            let _ = writeln!(
                out,
                "\t<Row Pos=\"{pos}\" Pattern=\"{}\"/>",
                self.row_pattern(pos)
            );
        }
        out.push_str("</Lab>\n");
        out
    }

    /// The Grid XML with the start cell's centre and the given heading (degrees).
    pub fn to_grid_xml(&self, heading_deg: f64) -> String {
        format!(
            "<Grid>\n\t<Position X=\"{}\" Y=\"{}\" Dir=\"{}\"/>\n</Grid>\n",
            2 * self.start.col + 1,
            2 * self.start.row + 1,
            g(heading_deg)
        )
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

    /// One `Pattern`: `3·cols − 1` characters.
    fn row_pattern(&self, pos: i32) -> String {
        let row = pos / 2;
        let mut pattern = String::new();
        for col in 0..self.cols {
            let cell = Cell::new(row, col);
            let last = col == self.cols - 1;
            if pos % 2 == 0 {
                pattern.push_str("  ");
                if !last {
                    pattern.push(if self.is_open(cell, Dir::East) {
                        ' '
                    } else {
                        '|'
                    });
                }
            } else {
                pattern.push_str(if self.is_open(cell, Dir::North) {
                    "  "
                } else {
                    "--"
                });
                if !last {
                    pattern.push('+');
                }
            }
        }
        pattern
    }

    fn index(&self, cell: Cell) -> usize {
        (cell.row * self.cols + cell.col) as usize
    }

    fn set_open(&mut self, cell: Cell, dir: Dir) {
        let (here, there) = (self.index(cell), self.index(cell.step(dir)));
        match dir {
            Dir::East => self.open_east[here] = true,
            Dir::North => self.open_north[here] = true,
            Dir::West => self.open_east[there] = true,
            Dir::South => self.open_north[there] = true,
        }
    }

    fn bfs(&self, from: Cell) -> Vec<Option<usize>> {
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

/// Escapes an XML attribute value.
fn escape(value: &str) -> String {
    value
        .replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        // First outputs for seed 1234567 of the reference C implementation (Vigna).
        let mut rng = SplitMix64::new(1234567);
        assert_eq!(rng.next_u64(), 6457827717110365317);
        assert_eq!(rng.next_u64(), 3203168211198807973);
        assert_eq!(rng.next_u64(), 9817491932198370423);
    }

    #[test]
    fn the_same_seed_gives_the_same_maze() {
        assert_eq!(TestMaze::generate(7, 0.1), TestMaze::generate(7, 0.1));
        assert_ne!(TestMaze::generate(7, 0.1), TestMaze::generate(8, 0.1));
    }

    /// The mazes of existing seeds never change: the mission tests and `ciberpath gen` depend
    /// on them. The fingerprint (FNV-1a of the Lab and Grid XML of seeds 0..100, even seeds
    /// perfect, odd ones with loops 0.15) was taken before `generate_with` existed.
    #[test]
    fn existing_seeds_keep_their_mazes() {
        let mut h = 0xcbf2_9ce4_8422_2325_u64;
        for seed in 0..100u64 {
            let maze = TestMaze::generate(seed, if seed % 2 == 0 { 0.0 } else { 0.15 });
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
                    TestMaze::generate_with(seed, f, MIN_TOKEN_DISTANCE),
                    Some(TestMaze::generate(seed, f))
                );
            }
        }
    }

    #[test]
    fn generate_with_keeps_the_token_at_least_min_distance_away_or_says_none() {
        let mut found_far = 0;
        for seed in 0..100 {
            for d in [1, 10, 19, 30] {
                match TestMaze::generate_with(seed, 0.0, d) {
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
            assert_eq!(TestMaze::generate_with(seed, 0.0, 98), None);
        }
        assert!(
            found_far > 50,
            "most perfect mazes have a diameter ≥ 30: {found_far}"
        );
    }

    #[test]
    fn a_perfect_maze_is_a_spanning_tree_and_loops_add_passages() {
        for seed in 0..50 {
            let maze = TestMaze::generate(seed, 0.0);
            assert_eq!(maze.passages(), 14 * 7 - 1, "seed {seed}");
            assert!(maze
                .cells()
                .all(|c| maze.distance(maze.start(), c).is_some()));
            let looped = TestMaze::generate(seed, 0.2);
            assert!(looped.passages() >= 14 * 7 - 1);
            let d = looped.true_shortest_len().expect("connected");
            assert!(d >= MIN_TOKEN_DISTANCE, "seed {seed}: {d}");
        }
        let passages: usize = (0..50)
            .map(|seed| TestMaze::generate(seed, 0.2).passages())
            .sum();
        assert!(passages > 50 * 97 + 50 * 5, "loops were added: {passages}");
    }

    #[test]
    fn the_lab_xml_reads_back_as_the_same_maze() {
        for seed in 0..20 {
            let maze = TestMaze::generate(seed, 0.15);
            let xml = maze.to_lab_xml("test <maze>");
            let lab = ciberpath_proto::Lab::parse(&xml, "generated").expect("valid lab");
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
            let back = TestMaze::from_lab(&lab, maze.start(), maze.token());
            assert_eq!(back, maze, "seed {seed}\n{}", maze.picture());
        }
    }

    #[test]
    fn patterns_have_41_characters_with_walls_at_the_official_places() {
        let maze = TestMaze::generate(3, 0.0);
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
        let maze = TestMaze::generate(5, 0.0);
        let grid = ciberpath_proto::Grid::parse(&maze.to_grid_xml(90.0), "g").expect("valid");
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
