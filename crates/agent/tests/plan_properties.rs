//! Property tests of the planner and the map on random maps (STYLE habit 12):
//!
//! * partially observed generated mazes (true walls revealed at random, fully observed cells
//!   marked visited), where the truth is known;
//! * arbitrary wall states (every wall Unknown, Open or Closed at random), where nothing is
//!   consistent.
//!
//! Claims: A* cost equals BFS cost; paths are made of adjacent cells through allowed walls; a
//! proven path crosses only Open walls and has the true shortest length; optimistic ≤ true ≤
//! pessimistic; the pruning never closes a true passage nor rules out a true cell; the nearest
//! frontier is the nearest; the after-token target has the least f; majority resolution follows
//! the votes.
use ciberpath_agent::map::{Cell, Dir, GridMap, Wall};
use ciberpath_agent::plan::{
    after_token_target_with, astar, distances, nearest_frontier, passable, prove, ProofStatus,
    TargetOrder, UnknownAs,
};
use ciberpath_maze::{Maze, SplitMix64};
use proptest::prelude::*;

mod support;
use support::StartRelative;

/// A generated maze seen partially: each true wall observed with probability `reveal`; cells
/// whose four walls were all observed are marked visited. Returns the maze and the map.
fn partial(seed: u64, loops: f64, reveal: f64) -> (Maze, GridMap) {
    let maze = Maze::generate(seed, loops);
    let mut rng = SplitMix64::new(seed ^ 0x5EED);
    let mut map = GridMap::new();
    for abs in maze.cells() {
        let cell = maze.to_rel(abs);
        let mut all = true;
        for dir in Dir::ALL {
            if rng.chance(reveal) {
                map.observe(cell, dir, maze.wall_rel(cell, dir));
            } else {
                all = false;
            }
        }
        if all {
            map.mark_visited(cell);
        }
    }
    (maze, map)
}

/// Every wall of the grid Unknown, Open or Closed at random; a few random visited cells.
fn arbitrary(seed: u64) -> GridMap {
    let mut rng = SplitMix64::new(seed);
    let mut map = GridMap::new();
    for cell in map.cells().collect::<Vec<_>>() {
        for dir in [Dir::North, Dir::East] {
            match rng.below(3) {
                0 => {}
                1 => {
                    map.observe(cell, dir, Wall::Open);
                }
                _ => {
                    map.observe(cell, dir, Wall::Closed);
                }
            }
        }
        if rng.chance(0.05) {
            map.mark_visited(cell);
        }
    }
    map
}

fn random_cell(rng: &mut SplitMix64) -> Cell {
    Cell::new(rng.below(13) as i32 - 6, rng.below(27) as i32 - 13)
}

/// A path starts at `from`, ends at `to`, and each step is allowed in `mode`.
fn assert_valid_path(map: &GridMap, path: &[Cell], from: Cell, to: Cell, mode: UnknownAs) {
    assert_eq!(path.first(), Some(&from));
    assert_eq!(path.last(), Some(&to));
    for pair in path.windows(2) {
        let dir = pair[0].dir_to(pair[1]);
        assert!(dir.is_some(), "not adjacent: {:?} {:?}", pair[0], pair[1]);
        assert!(dir.is_some_and(|d| passable(map, pair[0], d, mode)));
    }
}

fn assert_astar_is_bfs(map: &GridMap, from: Cell, to: Cell) {
    for mode in [UnknownAs::Open, UnknownAs::Closed] {
        let path = astar(map, from, to, mode);
        let bfs = distances(map, from, mode).get(to);
        assert_eq!(path.as_ref().map(|p| p.len() - 1), bfs, "{mode:?}");
        if let Some(path) = path {
            assert_valid_path(map, &path, from, to, mode);
        }
    }
}

fn steps(path: &[Cell]) -> usize {
    path.len() - 1
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn astar_cost_equals_bfs_cost_on_partial_mazes(
        seed in any::<u64>(), loops in 0usize..3, reveal in 0.0f64..1.0
    ) {
        let (maze, map) = partial(seed, [0.0, 0.1, 0.3][loops], reveal);
        let mut rng = SplitMix64::new(seed);
        let cells: Vec<Cell> = maze.cells().map(|c| maze.to_rel(c)).collect();
        for _ in 0..4 {
            let from = cells[rng.below(cells.len())];
            let to = cells[rng.below(cells.len())];
            assert_astar_is_bfs(&map, from, to);
        }
    }

    #[test]
    fn astar_cost_equals_bfs_cost_on_arbitrary_maps(seed in any::<u64>()) {
        let map = arbitrary(seed);
        let mut rng = SplitMix64::new(seed ^ 1);
        for _ in 0..4 {
            assert_astar_is_bfs(&map, random_cell(&mut rng), random_cell(&mut rng));
        }
    }

    #[test]
    fn the_proof_brackets_the_true_length_and_a_proven_path_is_known_and_shortest(
        seed in any::<u64>(), loops in 0usize..3, reveal in 0.0f64..1.0
    ) {
        let (maze, mut map) = partial(seed, [0.0, 0.1, 0.3][loops], reveal);
        let token = maze.token_rel();
        map.set_token(token);
        let truth = maze.true_shortest_len().expect("connected");
        match prove(&map, token, Cell::START) {
            ProofStatus::Proven { path } => {
                assert_valid_path(&map, &path, token, Cell::START, UnknownAs::Closed);
                for pair in path.windows(2) {
                    let dir = pair[0].dir_to(pair[1]).expect("adjacent");
                    prop_assert_eq!(map.wall(pair[0], dir), Wall::Open);
                }
                prop_assert_eq!(steps(&path), truth);
            }
            ProofStatus::Unproven { optimistic, pessimistic_len } => {
                assert_valid_path(&map, &optimistic, token, Cell::START, UnknownAs::Open);
                prop_assert!(steps(&optimistic) <= truth);
                prop_assert!(pessimistic_len.is_none_or(|p| truth <= p));
                prop_assert!(pessimistic_len.is_none_or(|p| steps(&optimistic) < p));
            }
            ProofStatus::NoPath => prop_assert!(false, "a true path exists"),
        }
    }

    #[test]
    fn optimistic_is_never_longer_than_pessimistic_on_arbitrary_maps(seed in any::<u64>()) {
        let map = arbitrary(seed);
        let mut rng = SplitMix64::new(seed ^ 2);
        let (token, start) = (random_cell(&mut rng), random_cell(&mut rng));
        let optimistic = astar(&map, token, start, UnknownAs::Open);
        let pessimistic = astar(&map, token, start, UnknownAs::Closed);
        if let Some(p) = &pessimistic {
            let o = optimistic.as_ref().expect("a known path is an optimistic path");
            prop_assert!(o.len() <= p.len());
        }
        if let ProofStatus::Proven { path } = prove(&map, token, start) {
            prop_assert_eq!(Some(path.len()), pessimistic.map(|p| p.len()));
            for pair in path.windows(2) {
                let dir = pair[0].dir_to(pair[1]).expect("adjacent");
                prop_assert_eq!(map.wall(pair[0], dir), Wall::Open);
            }
        }
    }

    #[test]
    fn pruning_never_contradicts_the_true_maze(
        seed in any::<u64>(), loops in 0usize..3, reveal in 0.0f64..1.0
    ) {
        let (maze, map) = partial(seed, [0.0, 0.1, 0.3][loops], reveal);
        for abs in maze.cells() {
            let cell = maze.to_rel(abs);
            prop_assert!(map.is_possible(cell), "{:?} is a maze cell", cell);
            for dir in Dir::ALL {
                let known = map.wall(cell, dir);
                prop_assert!(known == Wall::Unknown || known == maze.wall_rel(cell, dir));
            }
        }
        // And a fully known extent rules out everything else.
        let e = map.extent();
        if e.cols() == 14 && e.rows() == 7 {
            let possible = map.cells().filter(|&c| map.is_possible(c)).count();
            prop_assert_eq!(possible, 98);
        }
    }

    #[test]
    fn the_nearest_frontier_is_the_nearest(seed in any::<u64>(), reveal in 0.0f64..1.0) {
        let (maze, map) = partial(seed, 0.1, reveal);
        let mut rng = SplitMix64::new(seed ^ 3);
        let cells: Vec<Cell> = maze.cells().map(|c| maze.to_rel(c)).collect();
        let from = cells[rng.below(cells.len())];
        let bfs = distances(&map, from, UnknownAs::Closed);
        let nearest = map
            .cells()
            .filter(|&c| map.has_unknown_side(c))
            .filter_map(|c| bfs.get(c))
            .min();
        let path = nearest_frontier(&map, from);
        prop_assert_eq!(path.as_ref().map(|p| steps(p)), nearest);
        if let Some(path) = path {
            let end = *path.last().expect("not empty");
            prop_assert!(map.has_unknown_side(end));
            assert_valid_path(&map, &path, from, end, UnknownAs::Closed);
        }
    }

    #[test]
    fn the_after_token_target_has_the_least_f(
        seed in any::<u64>(), reveal in 0.0f64..1.0, order in 0usize..2
    ) {
        let (maze, mut map) = partial(seed, 0.2, reveal);
        let mut rng = SplitMix64::new(seed ^ 4);
        let cells: Vec<Cell> = maze.cells().map(|c| maze.to_rel(c)).collect();
        let robot = cells[rng.below(cells.len())];
        let token = maze.token_rel();
        // The robot and the token cells observed in full, as the mission's robot has them.
        for cell in [robot, token] {
            map.mark_visited(cell);
            for dir in Dir::ALL {
                map.observe(cell, dir, maze.wall_rel(cell, dir));
            }
        }
        map.set_token(token);
        let order = [TargetOrder::LowestH, TargetOrder::NearestToRobot][order];
        let target = after_token_target_with(&map, token, Cell::START, robot, order);
        let robot_reaches_token = distances(&map, robot, UnknownAs::Closed).get(token).is_some();
        match prove(&map, token, Cell::START) {
            ProofStatus::Unproven { optimistic, .. } if robot_reaches_token => {
                let u = target.expect("progress: a candidate exists while unproven");
                prop_assert!(u != robot);
                prop_assert!(distances(&map, robot, UnknownAs::Closed).get(u).is_some());
                let d_tok = distances(&map, token, UnknownAs::Open);
                let d_start = distances(&map, Cell::START, UnknownAs::Open);
                let on_shortest = map.unknown_sides(u).into_iter().any(|dir| {
                    let v = u.step(dir);
                    let through = |a: Cell, b: Cell| {
                        d_tok.get(a).zip(d_start.get(b)).map(|(x, y)| x + 1 + y)
                    };
                    through(u, v) == Some(steps(&optimistic))
                        || through(v, u) == Some(steps(&optimistic))
                });
                prop_assert!(on_shortest, "the target lies on an optimistic shortest path");
            }
            ProofStatus::Proven { .. } => prop_assert_eq!(target, None),
            _ => {}
        }
    }

    #[test]
    fn majority_resolution_follows_the_votes(votes in proptest::collection::vec(any::<bool>(), 1..30)) {
        let mut map = GridMap::new();
        let (cell, dir) = (Cell::new(1, 2), Dir::East);
        let mut model: Option<Wall> = None;
        let (mut open, mut closed) = (0u32, 0u32);
        for &is_open in &votes {
            let wall = if is_open { Wall::Open } else { Wall::Closed };
            if is_open { open += 1 } else { closed += 1 }
            map.observe(cell, dir, wall);
            map.resolve_by_majority(cell.step(dir), dir.opposite());
            model = match model {
                None => Some(wall),
                Some(_) if open > closed => Some(Wall::Open),
                Some(_) if closed > open => Some(Wall::Closed),
                kept => kept,
            };
            prop_assert_eq!(Some(map.wall(cell, dir)), model);
            prop_assert_eq!(map.evidence(cell, dir).open, open);
            prop_assert_eq!(map.evidence(cell.step(dir), dir.opposite()).closed, closed);
        }
    }
}
