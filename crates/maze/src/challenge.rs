//! Challenge labs in the style of the rmi-2122 assignments (`protocol.md` §3.4, §4.2–4.4; the
//! official labs are `../shared/labs/rmi-2122/C1-lab.xml` … `C5-lab.xml`), seeded, 14 × 7 cells,
//! written as the official Row-pattern Lab and Grid files.
//!
//! * [`LabPlan::Loop`] (C1, control): one closed corridor loop of cells. It grows from a random
//!   2 × 2 ring by *bumps*: a step a → b of the loop becomes a → a′ → b′ → b, where a′ and b′ are
//!   the neighbours of a and b on one side of the step, both inside the grid and not on the loop
//!   (the loop stays a simple cycle, two cells longer). Bumps are drawn until the loop has the
//!   length drawn from [`LOOP_CELLS`] or [`MAX_BUMP_DRAWS`] draws found no room. The passages are
//!   exactly the loop's steps; every other side is a wall, so the loop is the only way round,
//!   and the reference walk of scoring mode 1 (`protocol.md` §4.2: one cell to +x, then the first
//!   open side among the three ahead) follows it at both levels (2022 tries right first, 2026
//!   straight first: in a corridor only one of them is open). The start is a loop cell whose next
//!   cell is its east neighbour, drawn among them, and [`ChallengeLab::loop_cells`] lists the loop
//!   start first in the order the scorer counts it. One beacon and target sit on the start, as
//!   target 0 of every rmi-2122 lab (C1's scoring ignores them).
//! * [`LabPlan::Targets`] (C2–C5, mapping and planning): a maze carved as [`Maze::generate`]
//!   carves it (a random spanning tree, then `loops` of the remaining inner walls removed), a
//!   random start cell with target 0 on it, then `extra` more targets, each drawn among the cells
//!   at least `min_distance` steps from the start and from every target before it (`None` when
//!   there is none). Beacons stand on the targets (cell centres, as `planning.out` needs), the
//!   start's of height `start_beacon_height`, the others of `beacon_height`; targets have radius 1.
//!
//! [`generate_challenge_labs`] makes a numbered set from one seed exactly as [`crate::generate`]
//! does for Pathfinder mazes (lab `i` from the `i`-th output of the set's generator, the next
//! candidate seed after a maze that does not fit, the heading drawn apart), named
//! `gen-TAG-sS-III`.
use std::collections::BTreeSet;

use rand::RngCore;

use ciberpath_proto::{Beacon, Grid, Point, RowLab, Target};

use crate::set::{check_options, heading_of};
use crate::{Cell, Dir, GenError, GenOptions, Maze, SplitMix64, MAZE_COLS, MAZE_ROWS};

/// The range the length of a C1-style loop is drawn from, in cells (the official C1 loop has
/// 40 of the 98 cells); loops are always of even length.
pub const LOOP_CELLS: std::ops::RangeInclusive<usize> = 32..=56;
/// Bump draws that may fail before a loop stops growing short of its drawn length.
pub const MAX_BUMP_DRAWS: usize = 20_000;

/// What a challenge lab is made of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LabPlan {
    /// One closed corridor loop (C1).
    Loop,
    /// A maze with targets (C2–C5).
    Targets {
        /// Fraction of the spanning tree's remaining inner walls removed (0: a perfect maze).
        loops: f64,
        /// Targets besides target 0 on the start.
        extra: usize,
        /// Least distance, in cell steps, of each target from the start and from the others.
        min_distance: usize,
        /// Height of the start's beacon.
        start_beacon_height: f64,
        /// Height of the other beacons.
        beacon_height: f64,
    },
}

/// A generated challenge lab: walls, start, targets and, for a loop, the loop's cells.
#[derive(Debug, Clone, PartialEq)]
pub struct ChallengeLab {
    /// Walls and start (the token is target 1, or the start when there is none).
    maze: Maze,
    /// Target cells; target 0 is the start.
    targets: Vec<Cell>,
    /// Beacon heights, one per target.
    beacon_heights: Vec<f64>,
    /// The loop, start first, in scoring order (empty for a maze with targets).
    loop_cells: Vec<Cell>,
}

impl ChallengeLab {
    /// The lab of `plan` from `seed` (module documentation); `None` when the targets do not fit
    /// at the least distance.
    pub fn generate(seed: u64, plan: &LabPlan) -> Option<ChallengeLab> {
        match *plan {
            LabPlan::Loop => Some(ChallengeLab::generate_loop(seed)),
            LabPlan::Targets {
                loops,
                extra,
                min_distance,
                start_beacon_height,
                beacon_height,
            } => {
                let (mut maze, mut rng) = Maze::carve(seed, loops);
                let all: Vec<Cell> = maze.cells().collect();
                let start = all[rng.below(all.len())];
                let mut targets = vec![start];
                // Steps from every target placed so far, indexed as the maze's cells.
                let mut from_targets = vec![maze.bfs(start)];
                for _ in 0..extra {
                    let far: Vec<Cell> = all
                        .iter()
                        .copied()
                        .filter(|&c| {
                            from_targets
                                .iter()
                                .all(|d| d[maze.index(c)].is_some_and(|d| d >= min_distance))
                        })
                        .collect();
                    let target = *far.get(rng.below(far.len()))?;
                    targets.push(target);
                    from_targets.push(maze.bfs(target));
                }
                maze.place(start, targets.get(1).copied().unwrap_or(start));
                let mut beacon_heights = vec![start_beacon_height];
                beacon_heights.resize(targets.len(), beacon_height);
                Some(ChallengeLab {
                    maze,
                    targets,
                    beacon_heights,
                    loop_cells: Vec::new(),
                })
            }
        }
    }

    /// A C1-style corridor loop from `seed` (module documentation).
    fn generate_loop(seed: u64) -> ChallengeLab {
        let mut rng = SplitMix64::new(seed);
        let span = LOOP_CELLS.end() - LOOP_CELLS.start();
        let length = LOOP_CELLS.start() + 2 * rng.below(span / 2 + 1);
        let (row, col) = (
            rng.below(MAZE_ROWS as usize - 1) as i32,
            rng.below(MAZE_COLS as usize - 1) as i32,
        );
        let mut ring = vec![
            Cell::new(row, col),
            Cell::new(row, col + 1),
            Cell::new(row + 1, col + 1),
            Cell::new(row + 1, col),
        ];
        let mut taken: BTreeSet<Cell> = ring.iter().copied().collect();
        let inside = |c: Cell| (0..MAZE_ROWS).contains(&c.row) && (0..MAZE_COLS).contains(&c.col);
        let mut failures = 0;
        while ring.len() < length && failures < MAX_BUMP_DRAWS {
            let i = rng.below(ring.len());
            let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
            let side = side_of(a, b, rng.chance(0.5));
            let (a2, b2) = (a.step(side), b.step(side));
            if inside(a2) && inside(b2) && !taken.contains(&a2) && !taken.contains(&b2) {
                ring.splice(i + 1..i + 1, [a2, b2]);
                taken.extend([a2, b2]);
            } else {
                failures += 1;
            }
        }
        let n = ring.len();
        let starts: Vec<(usize, bool)> = (0..n)
            .flat_map(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                [
                    (b == a.step(Dir::East)).then_some((i, true)),
                    (a == b.step(Dir::East)).then_some(((i + 1) % n, false)),
                ]
            })
            .flatten()
            .collect();
        // A cycle of grid cells always has a horizontal step, so `starts` is never empty.
        let (first, forward) = starts[rng.below(starts.len())];
        let loop_cells: Vec<Cell> = (0..n)
            .map(|k| {
                ring[if forward {
                    (first + k) % n
                } else {
                    (first + n - k) % n
                }]
            })
            .collect();
        let start = loop_cells[0];
        let mut maze = Maze::walled(MAZE_COLS, MAZE_ROWS, start, start);
        for (k, &cell) in loop_cells.iter().enumerate() {
            let next = loop_cells[(k + 1) % n];
            if let Some(dir) = Dir::ALL.into_iter().find(|&d| cell.step(d) == next) {
                maze.set_open(cell, dir);
            }
        }
        ChallengeLab {
            maze,
            targets: vec![start],
            beacon_heights: vec![4.0],
            loop_cells,
        }
    }

    /// The walls, the start and (as its token) target 1.
    pub fn maze(&self) -> &Maze {
        &self.maze
    }

    /// The start cell.
    pub fn start(&self) -> Cell {
        self.maze.start()
    }

    /// The target cells, target 0 (the start) first.
    pub fn targets(&self) -> &[Cell] {
        &self.targets
    }

    /// The loop of a C1-style lab, start first, in scoring order; empty otherwise.
    pub fn loop_cells(&self) -> &[Cell] {
        &self.loop_cells
    }

    /// The lab as a Row-pattern lab named `name`: the walls, then a beacon and a target of
    /// radius 1 on every target cell's centre, in target order.
    pub fn row_lab(&self, name: &str) -> RowLab {
        let mut lab = self.maze.walls_row_lab(name);
        for (cell, &height) in self.targets.iter().zip(&self.beacon_heights) {
            let (x, y) = cell.centre();
            let position = Point { x, y };
            lab.beacons.push(Beacon { position, height });
            lab.targets.push(Target {
                position,
                radius: 1.0,
            });
        }
        lab
    }

    /// The Lab file text ([`RowLab::to_xml`]).
    pub fn to_lab_xml(&self, name: &str) -> String {
        self.row_lab(name).to_xml()
    }

    /// The grid: the start cell's centre with the heading in degrees.
    pub fn grid(&self, heading_deg: f64) -> Grid {
        self.maze.grid(heading_deg)
    }

    /// The Grid file text ([`Grid::to_xml`]).
    pub fn to_grid_xml(&self, heading_deg: f64) -> String {
        self.grid(heading_deg).to_xml()
    }
}

/// The side of the step `a → b` a bump goes to: left of it when `left`, else right.
fn side_of(a: Cell, b: Cell, left: bool) -> Dir {
    let (dr, dc) = (b.row - a.row, b.col - a.col);
    let (lr, lc) = if left { (dc, -dr) } else { (-dc, dr) };
    match (lr, lc) {
        (1, _) => Dir::North,
        (-1, _) => Dir::South,
        (_, 1) => Dir::East,
        _ => Dir::West,
    }
}

/// One challenge lab of a set, with its name and start heading.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratedChallengeLab {
    /// `gen-TAG-sS-III`.
    pub name: String,
    /// The seed [`ChallengeLab::generate`] was called with.
    pub lab_seed: u64,
    /// The lab.
    pub lab: ChallengeLab,
    /// Start heading, degrees.
    pub heading_deg: f64,
}

impl GeneratedChallengeLab {
    /// The Lab file text; the lab's `Name` is the lab's name.
    pub fn lab_xml(&self) -> String {
        self.lab.to_lab_xml(&self.name)
    }

    /// The Grid file text.
    pub fn grid_xml(&self) -> String {
        self.lab.to_grid_xml(self.heading_deg)
    }
}

/// The labs of `plan` for `options.count`, `options.seed` and `options.heading` (the plan
/// carries the rest), named `gen-TAG-sS-III` (module documentation).
pub fn generate_challenge_labs(
    plan: &LabPlan,
    options: &GenOptions,
    tag: &str,
) -> Result<Vec<GeneratedChallengeLab>, GenError> {
    if let LabPlan::Targets {
        loops,
        min_distance,
        ..
    } = *plan
    {
        check_options(loops, min_distance)?;
    }
    let width = options.count.saturating_sub(1).to_string().len().max(3);
    let mut seeds = SplitMix64::new(options.seed);
    (0..options.count)
        .map(|i| {
            let name = format!("gen-{tag}-s{}-{i:0width$}", options.seed);
            let mut seed = seeds.next_u64();
            for _ in 0..crate::MAX_ATTEMPTS {
                if let Some(lab) = ChallengeLab::generate(seed, plan) {
                    return Ok(GeneratedChallengeLab {
                        heading_deg: heading_of(options.heading, seed),
                        name,
                        lab_seed: seed,
                        lab,
                    });
                }
                seed = SplitMix64::new(seed).next_u64();
            }
            let (loops, extra, min_distance) = match *plan {
                LabPlan::Targets {
                    loops,
                    extra,
                    min_distance,
                    ..
                } => (loops, extra, min_distance),
                LabPlan::Loop => (0.0, 0, 0),
            };
            Err(GenError::TargetsOutOfReach {
                name,
                loops,
                targets: extra,
                min_distance,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Heading;
    use ciberpath_proto::Lab;

    fn targets(extra: usize, min_distance: usize) -> LabPlan {
        LabPlan::Targets {
            loops: 0.1,
            extra,
            min_distance,
            start_beacon_height: 5.0,
            beacon_height: 3.0,
        }
    }

    #[test]
    fn a_loop_is_one_closed_corridor_starting_east() {
        let mut lengths = BTreeSet::new();
        for seed in 0..2000 {
            let lab = ChallengeLab::generate(seed, &LabPlan::Loop).expect("a loop always fits");
            let cells = lab.loop_cells();
            let maze = lab.maze();
            let n = cells.len();
            lengths.insert(n);
            assert!(
                n >= 4 && n % 2 == 0 && n <= *LOOP_CELLS.end(),
                "seed {seed}: {n}"
            );
            assert_eq!(cells[0], lab.start());
            assert_eq!(cells[1], lab.start().step(Dir::East), "seed {seed}");
            let distinct: BTreeSet<Cell> = cells.iter().copied().collect();
            assert_eq!(distinct.len(), n, "a simple cycle");
            // The passages are exactly the loop's steps: two per loop cell, none elsewhere.
            assert_eq!(maze.passages(), n, "seed {seed}\n{}", maze.picture());
            for k in 0..n {
                let (a, b) = (cells[k], cells[(k + 1) % n]);
                let dir = Dir::ALL.into_iter().find(|&d| a.step(d) == b);
                assert!(
                    dir.is_some_and(|d| maze.is_open(a, d)),
                    "seed {seed} step {k}"
                );
            }
        }
        assert!(lengths.len() > 5, "lengths vary: {lengths:?}");
        assert!(
            lengths
                .iter()
                .filter(|&&n| n >= *LOOP_CELLS.start())
                .count()
                > 3,
            "{lengths:?}"
        );
    }

    #[test]
    fn targets_keep_their_distance_and_target_zero_is_the_start() {
        for seed in 0..100 {
            let Some(lab) = ChallengeLab::generate(seed, &targets(3, 6)) else {
                continue;
            };
            let t = lab.targets();
            assert_eq!((t.len(), t[0]), (4, lab.start()));
            for (i, a) in t.iter().enumerate() {
                for b in &t[i + 1..] {
                    let d = lab.maze().distance(*a, *b).expect("connected");
                    assert!(d >= 6, "seed {seed}: {d}");
                }
            }
        }
        assert_eq!(ChallengeLab::generate(1, &targets(2, 97)), None);
    }

    #[test]
    fn the_files_read_back_as_the_same_lab() {
        for plan in [LabPlan::Loop, targets(0, 6), targets(3, 6)] {
            let options = GenOptions {
                count: 6,
                heading: Heading::Fixed(0.0),
                ..GenOptions::default()
            };
            for g in generate_challenge_labs(&plan, &options, "cx").expect("generates") {
                let lab = Lab::parse(&g.lab_xml(), &g.name).expect("a valid lab");
                assert_eq!(lab.name, g.name);
                assert_eq!(RowLab::from_lab(&lab), g.lab.row_lab(&g.name));
                let back = Maze::from_lab(&lab, g.lab.start(), g.lab.maze().token());
                assert_eq!(&back, g.lab.maze(), "{}", g.name);
                let cells: Vec<Cell> = lab
                    .targets
                    .iter()
                    .map(|t| Cell::new((t.position.y / 2.0) as i32, (t.position.x / 2.0) as i32))
                    .collect();
                assert_eq!(cells, g.lab.targets());
                let heights: Vec<f64> = lab.beacons.iter().map(|b| b.height).collect();
                assert_eq!(heights, g.lab.beacon_heights);
                let grid = Grid::parse(&g.grid_xml(), &g.name).expect("a valid grid");
                assert_eq!(grid, g.lab.grid(0.0));
            }
        }
    }

    /// The labs of existing seeds never change (benches compare runs on them): FNV-1a of the
    /// Lab and Grid XML of seeds 0..60 of a loop and of a maze with three targets.
    #[test]
    fn existing_seeds_keep_their_labs() {
        let mut h = 0xcbf2_9ce4_8422_2325_u64;
        for seed in 0..60u64 {
            for plan in [LabPlan::Loop, targets(3, 6)] {
                let Some(lab) = ChallengeLab::generate(seed, &plan) else {
                    continue;
                };
                for b in (lab.to_lab_xml("m") + &lab.to_grid_xml(0.0)).bytes() {
                    h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
        }
        assert_eq!(h, 0xaa17_7e5b_74e1_06f5);
    }

    #[test]
    fn a_set_is_determined_by_its_seed_and_named_by_its_tag() {
        let options = GenOptions {
            count: 4,
            ..GenOptions::default()
        };
        let a = generate_challenge_labs(&LabPlan::Loop, &options, "c1").expect("generates");
        assert_eq!(
            a,
            generate_challenge_labs(&LabPlan::Loop, &options, "c1").expect("generates")
        );
        assert_eq!(a[2].name, "gen-c1-s1-002");
        let other = GenOptions { seed: 2, ..options };
        let b = generate_challenge_labs(&LabPlan::Loop, &other, "c1").expect("generates");
        assert!(a.iter().zip(&b).all(|(x, y)| x.lab != y.lab));
        let err = generate_challenge_labs(&targets(3, 60), &options, "c4").expect_err("too far");
        assert_eq!(
            err.to_string(),
            "gen-c4-s1-000: none of 64 candidate mazes (loops 0.1) has 3 targets 60 steps from the start and from each other"
        );
    }
}
