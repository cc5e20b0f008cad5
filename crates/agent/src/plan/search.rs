//! Graph searches on the map: A*, BFS distance maps, the nearest node satisfying a predicate.
//!
//! These are the agent's own, not the simulator's Dijkstra (`sim/src/dijkstra.rs`, which the
//! return score's distance graph and the bench's lower bound share), because they answer a
//! different question: unit steps between the cells of the agent's [`GridMap`], each wall
//! [`Wall::Unknown`] taken as open or closed ([`UnknownAs`], the optimistic / pessimistic
//! proof), and the path itself, not only its length, chosen by a fixed tie-break. And the agent
//! never depends on the simulator (ARCHITECTURE.md).
//!
//! # Orders (determinism, STYLE habit 3)
//!
//! * Neighbours are always expanded in N, E, S, W order ([`Dir::ALL`]).
//! * A*'s open list is ordered by `f = g + h` (h the Manhattan distance to the goal), then by
//!   lower `h` (the node nearer the goal, i.e. deeper), then first-in first-out by insertion
//!   number. That is a total order, so the path returned among equally short ones is fixed.
//! * BFS is first-in first-out with N, E, S, W expansion, so nodes come out by distance and,
//!   among equal distances, in lexicographic N < E < S < W order of their BFS-tree path (first
//!   step first). [`nearest_where`] returns the first node out of that queue that satisfies the
//!   predicate: the nearest, ties broken by the direction of the path's first step, then of the
//!   second, and so on.
use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};

use super::UnknownAs;
use crate::map::{Cell, Dir, GridMap, Wall, GRID_COLS, GRID_ROWS, MAX_COL_OFFSET, MAX_ROW_OFFSET};

const NODES: usize = (GRID_ROWS * GRID_COLS) as usize;

/// Dense index of a node of the grid.
fn index(map: &GridMap, cell: Cell) -> Option<usize> {
    map.contains(cell)
        .then(|| ((cell.row + MAX_ROW_OFFSET) * GRID_COLS + cell.col + MAX_COL_OFFSET) as usize)
}

/// Whether one step from `cell` in `dir` is allowed: both nodes possible, and the wall Open (or
/// Unknown when `unknown` is [`UnknownAs::Open`]).
pub fn passable(map: &GridMap, cell: Cell, dir: Dir, unknown: UnknownAs) -> bool {
    map.is_possible(cell)
        && map.is_possible(cell.step(dir))
        && match map.wall(cell, dir) {
            Wall::Open => true,
            Wall::Unknown => unknown == UnknownAs::Open,
            Wall::Closed => false,
        }
}

/// The path back from `to` through the parents, reversed.
fn walk_back(map: &GridMap, parent: &[Option<Cell>], to: Cell) -> Vec<Cell> {
    let mut path = vec![to];
    let mut cell = to;
    while let Some(prev) = index(map, cell).and_then(|i| parent[i]) {
        path.push(prev);
        cell = prev;
    }
    path.reverse();
    path
}

/// The shortest path from `from` to `to` (both included), or `None` when there is none or an end
/// is not a possible node. Ties: see the module documentation.
pub fn astar(map: &GridMap, from: Cell, to: Cell, unknown: UnknownAs) -> Option<Vec<Cell>> {
    if !map.is_possible(from) || !map.is_possible(to) {
        return None;
    }
    let start = index(map, from)?;
    let mut g = vec![u32::MAX; NODES];
    let mut parent: Vec<Option<Cell>> = vec![None; NODES];
    let mut closed = vec![false; NODES];
    // Reverse((f, h, insertion number, cell)): the insertion number is unique, so the cell never
    // decides the order.
    let mut open = BinaryHeap::new();
    let mut inserted: u64 = 0;
    g[start] = 0;
    open.push(Reverse((
        from.manhattan(to),
        from.manhattan(to),
        inserted,
        from,
    )));
    while let Some(Reverse((_, _, _, cell))) = open.pop() {
        let i = index(map, cell)?;
        if closed[i] {
            continue;
        }
        if cell == to {
            return Some(walk_back(map, &parent, to));
        }
        closed[i] = true;
        for dir in Dir::ALL {
            if !passable(map, cell, dir, unknown) {
                continue;
            }
            let next = cell.step(dir);
            let Some(j) = index(map, next) else {
                continue;
            };
            let g_next = g[i] + 1;
            if closed[j] || g_next >= g[j] {
                continue;
            }
            g[j] = g_next;
            parent[j] = Some(cell);
            inserted += 1;
            let h = next.manhattan(to);
            open.push(Reverse((g_next + h, h, inserted, next)));
        }
    }
    None
}

/// Among the shortest paths from `from` to `to` (both included) through the passages `unknown`
/// allows, one with the fewest turns: a Dijkstra over (cell, direction of the step into it),
/// ordered by steps, then turns (a half turn counts two), then first in first out, neighbours in
/// N, E, S, W order. The same length as [`astar`]'s path; `None` when that is `None`. The
/// robot drives a straight run of cells without stopping and each turn costs it cycles
/// whatever the corner (README, "Evaluating at scale": 5.2 cycles a quarter turn at the wheel
/// limit), so of two equally short ways home the straighter is the faster.
pub fn straightest(map: &GridMap, from: Cell, to: Cell, unknown: UnknownAs) -> Option<Vec<Cell>> {
    if !map.is_possible(from) || !map.is_possible(to) {
        return None;
    }
    // A state is a cell and the direction it was entered in (index 4: the start, not entered).
    let state =
        |cell: Cell, dir: Option<Dir>| index(map, cell).map(|i| i * 5 + dir.map_or(4, Dir::index));
    let start = state(from, None)?;
    let mut best = vec![(u32::MAX, u32::MAX); NODES * 5];
    let mut parent: Vec<Option<(Cell, Option<Dir>)>> = vec![None; NODES * 5];
    let mut open = BinaryHeap::new();
    let mut inserted: u64 = 0;
    best[start] = (0, 0);
    open.push(Reverse((0, 0, inserted, from, None::<Dir>)));
    while let Some(Reverse((steps, turns, _, cell, entered))) = open.pop() {
        let here = state(cell, entered)?;
        if (steps, turns) > best[here] {
            continue;
        }
        if cell == to {
            let mut path = vec![cell];
            let mut at = parent[here];
            while let Some((prev, dir)) = at {
                path.push(prev);
                at = state(prev, dir).and_then(|i| parent[i]);
            }
            path.reverse();
            return Some(path);
        }
        for dir in Dir::ALL {
            if !passable(map, cell, dir, unknown) {
                continue;
            }
            let turn = match entered {
                Some(d) if d == dir => 0,
                Some(d) if d == dir.opposite() => 2,
                Some(_) => 1,
                None => 0,
            };
            let next = cell.step(dir);
            let Some(j) = state(next, Some(dir)) else {
                continue;
            };
            let cost = (steps + 1, turns + turn);
            if cost >= best[j] {
                continue;
            }
            best[j] = cost;
            parent[j] = Some((cell, entered));
            inserted += 1;
            open.push(Reverse((cost.0, cost.1, inserted, next, Some(dir))));
        }
    }
    None
}

/// The [`straightest`] known-passage path as short as `path` (a shortest one, through known
/// passages) between its ends; `path` itself should there be none.
pub fn straighten(map: &GridMap, path: Vec<Cell>) -> Vec<Cell> {
    match (path.first(), path.last()) {
        (Some(&from), Some(&to)) => straightest(map, from, to, UnknownAs::Closed).unwrap_or(path),
        _ => path,
    }
}

/// Moves a step through a wall the map does not hold Open costs in [`doubted_path`], per reading
/// of its lead: an Unknown wall (lead 1) costs as much as a detour of this many cells, a Closed
/// one read Closed `k` times more often than Open `k` times as much.
pub const DOUBT_MOVES: u32 = 4;

/// A way from `from` to `to` when the map holds none: the path of least cost through walls the
/// map does not hold Open, each step through one costing 1 + [`DOUBT_MOVES`] × its lead (Closed
/// readings over Open ones, at least 1; an Unknown wall 1), a step through an Open wall 1. Only
/// possible nodes, N, E, S, W expansion, ties first in first out. The answer is the path up to
/// the cell before the first such wall, and that wall (cell, side): the likeliest wrong one to
/// look at again. `None` when `to` is unreachable even so (outside the possible nodes), or
/// reachable without doubt (then [`astar`] has the path).
pub fn doubted_path(map: &GridMap, from: Cell, to: Cell) -> Option<(Vec<Cell>, (Cell, Dir))> {
    if !map.is_possible(to) {
        return None;
    }
    doubted_path_where(map, from, |cell| cell == to, |_, _| false)
}

/// [`doubted_path`] to the nearest (by that cost) cell that is a `goal`: for a goal the map
/// holds out of reach that cannot be (a target not found yet, [`crate::plan::Doubts`]). The
/// walls not Open that `skip` names (side `dir` of `cell`) are not doubted. `None` also when
/// the nearest goal is reachable without doubt, or `from` is one.
pub fn doubted_path_where(
    map: &GridMap,
    from: Cell,
    goal: impl Fn(Cell) -> bool,
    skip: impl Fn(Cell, Dir) -> bool,
) -> Option<(Vec<Cell>, (Cell, Dir))> {
    if !map.is_possible(from) {
        return None;
    }
    let start = index(map, from)?;
    let mut cost = vec![u32::MAX; NODES];
    let mut parent: Vec<Option<Cell>> = vec![None; NODES];
    let mut open = BinaryHeap::new();
    let mut inserted: u64 = 0;
    cost[start] = 0;
    open.push(Reverse((0, inserted, from)));
    let mut reached = None;
    while let Some(Reverse((c, _, cell))) = open.pop() {
        let i = index(map, cell)?;
        if c > cost[i] {
            continue;
        }
        if goal(cell) {
            reached = Some(cell);
            break;
        }
        for dir in Dir::ALL {
            let next = cell.step(dir);
            if !map.is_possible(next) {
                continue;
            }
            let Some(j) = index(map, next) else {
                continue;
            };
            let wall = map.wall(cell, dir);
            if wall != Wall::Open && skip(cell, dir) {
                continue;
            }
            let step = DOUBT_MOVES
                .saturating_mul(lead(map, cell, dir))
                .saturating_add(1);
            let c_next = c.saturating_add(step);
            if c_next >= cost[j] {
                continue;
            }
            cost[j] = c_next;
            parent[j] = Some(cell);
            inserted += 1;
            open.push(Reverse((c_next, inserted, next)));
        }
    }
    let path = walk_back(map, &parent, reached?);
    let first_doubt = path.windows(2).position(|step| {
        step[0]
            .dir_to(step[1])
            .is_some_and(|dir| map.wall(step[0], dir) != Wall::Open)
    })?;
    let cell = path[first_doubt];
    let side = cell.dir_to(path[first_doubt + 1])?;
    Some((path[..=first_doubt].to_vec(), (cell, side)))
}

/// How surely the wall on side `dir` of `cell` is not Open, in readings: 0 when Open, 1 when
/// Unknown, its Closed readings over its Open ones (at least 1) when Closed.
pub fn lead(map: &GridMap, cell: Cell, dir: Dir) -> u32 {
    match map.wall(cell, dir) {
        Wall::Open => 0,
        Wall::Unknown => 1,
        Wall::Closed => {
            let evidence = map.evidence(cell, dir);
            evidence.closed.saturating_sub(evidence.open).max(1)
        }
    }
}

/// BFS distances (in steps) from one cell to every node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DistanceMap {
    origin: Cell,
    dist: Vec<Option<usize>>,
    parent: Vec<Option<Cell>>,
    /// Nodes in the order BFS took them out of its queue.
    order: Vec<Cell>,
}

impl DistanceMap {
    /// The cell the distances are measured from.
    pub fn origin(&self) -> Cell {
        self.origin
    }

    /// Steps from the origin to `cell`, `None` if unreachable or outside the grid.
    pub fn get(&self, cell: Cell) -> Option<usize> {
        let row = usize::try_from(cell.row + MAX_ROW_OFFSET).ok()?;
        let col = usize::try_from(cell.col + MAX_COL_OFFSET).ok()?;
        if row >= GRID_ROWS as usize || col >= GRID_COLS as usize {
            return None;
        }
        self.dist[row * GRID_COLS as usize + col]
    }

    /// The BFS-tree path from the origin to `cell` (a shortest path), if reachable.
    pub fn path_to(&self, map: &GridMap, cell: Cell) -> Option<Vec<Cell>> {
        self.get(cell)?;
        Some(walk_back(map, &self.parent, cell))
    }

    /// The reachable nodes by distance, ties in the BFS order of the module documentation.
    pub fn order(&self) -> &[Cell] {
        &self.order
    }
}

/// BFS from `from` over the graph chosen by `unknown`. An impossible origin reaches nothing.
pub fn distances(map: &GridMap, from: Cell, unknown: UnknownAs) -> DistanceMap {
    let mut out = DistanceMap {
        origin: from,
        dist: vec![None; NODES],
        parent: vec![None; NODES],
        order: Vec::new(),
    };
    let Some(start) = index(map, from).filter(|_| map.is_possible(from)) else {
        return out;
    };
    out.dist[start] = Some(0);
    let mut queue = VecDeque::from([from]);
    while let Some(cell) = queue.pop_front() {
        out.order.push(cell);
        let Some(d) = index(map, cell).and_then(|i| out.dist[i]) else {
            continue;
        };
        for dir in Dir::ALL {
            if !passable(map, cell, dir, unknown) {
                continue;
            }
            let next = cell.step(dir);
            if let Some(j) = index(map, next) {
                if out.dist[j].is_none() {
                    out.dist[j] = Some(d + 1);
                    out.parent[j] = Some(cell);
                    queue.push_back(next);
                }
            }
        }
    }
    out
}

/// The path through known Open walls from `from` to the nearest node satisfying `wanted`
/// (`from` itself included, at distance 0); ties as in the module documentation.
pub fn nearest_where(
    map: &GridMap,
    from: Cell,
    wanted: impl Fn(Cell) -> bool,
) -> Option<Vec<Cell>> {
    // The BFS of `distances`, stopped at the first wanted node out of the queue.
    let start = index(map, from).filter(|_| map.is_possible(from))?;
    let mut seen = vec![false; NODES];
    let mut parent: Vec<Option<Cell>> = vec![None; NODES];
    seen[start] = true;
    let mut queue = VecDeque::from([from]);
    while let Some(cell) = queue.pop_front() {
        if wanted(cell) {
            return Some(walk_back(map, &parent, cell));
        }
        for dir in Dir::ALL {
            if !passable(map, cell, dir, UnknownAs::Closed) {
                continue;
            }
            let next = cell.step(dir);
            if let Some(j) = index(map, next) {
                if !seen[j] {
                    seen[j] = true;
                    parent[j] = Some(cell);
                    queue.push_back(next);
                }
            }
        }
    }
    None
}

/// The path through known Open walls to the nearest reachable node with an Unknown wall side
/// (`from` itself if it has one); ties by path length, then by the N, E, S, W order of the
/// path's first step (then second, …).
pub fn nearest_frontier(map: &GridMap, from: Cell) -> Option<Vec<Cell>> {
    nearest_where(map, from, |cell| map.has_unknown_side(cell))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A map from an ASCII picture: `+` corners, `|`/`-` Closed, ` ` Open, `?` Unknown; the cell
    /// marked `S` is the start. Rows top to bottom.
    fn picture(rows: &[&str]) -> GridMap {
        let mut map = GridMap::new();
        let start = rows
            .iter()
            .enumerate()
            .find_map(|(y, line)| line.find('S').map(|x| (y, x)))
            .expect("a start");
        let cell_at = |y: usize, x: usize| {
            Cell::new(
                (start.0 as i32 - y as i32) / 2,
                (x as i32 - start.1 as i32) / 2,
            )
        };
        for (y, line) in rows.iter().enumerate() {
            for (x, c) in line.chars().enumerate() {
                let wall = match c {
                    ' ' => Wall::Open,
                    '?' => Wall::Unknown,
                    '|' | '-' => Wall::Closed,
                    _ => continue,
                };
                match (y % 2, x % 2) {
                    (1, 0) if x > 0 => map.observe(cell_at(y, x - 1), Dir::East, wall),
                    (1, 0) => map.observe(cell_at(y, x + 1), Dir::West, wall),
                    (0, 1) if y > 0 => map.observe(cell_at(y - 1, x), Dir::South, wall),
                    (0, 1) => map.observe(cell_at(y + 1, x), Dir::North, wall),
                    _ => continue,
                };
            }
        }
        map
    }

    /// Quarter turns along `path` (a half turn counts two).
    fn turns(path: &[Cell]) -> usize {
        let dirs: Vec<Dir> = path.windows(2).filter_map(|w| w[0].dir_to(w[1])).collect();
        dirs.windows(2)
            .map(|w| match w {
                [a, b] if a == b => 0,
                [a, b] if *b == a.opposite() => 2,
                _ => 1,
            })
            .sum()
    }

    #[test]
    fn the_straightest_of_the_shortest_paths_has_the_fewest_turns() {
        // A 3 × 3 room with a wall at the top left: from S to the far corner every shortest path
        // takes 4 steps. A* (deeper first, then N, E, S, W) goes up, finds the wall, and takes
        // the staircase (3 turns); the straightest goes along the bottom, then up (1 turn).
        let room = picture(&[
            "+-+-+-+", "| |   |", "+ + + +", "|     |", "+ + + +", "|S    |", "+-+-+-+",
        ]);
        let far = Cell::new(2, 2);
        let shortest = astar(&room, Cell::START, far, UnknownAs::Closed).expect("a path");
        let straight = straightest(&room, Cell::START, far, UnknownAs::Closed).expect("a path");
        assert_eq!(turns(&shortest), 3, "{shortest:?}");
        assert_eq!(straight.len(), shortest.len());
        assert_eq!(straight.len(), 5);
        assert_eq!(turns(&straight), 1, "{straight:?}");
        assert!(straight.windows(2).all(|w| w[0].dir_to(w[1]).is_some()));
        assert_eq!((straight[0], straight[4]), (Cell::START, far));
        // Never longer to save a turn: the one way round a wall, 5 steps and 3 turns, is taken
        // although the goal is beside the start.
        let walled = picture(&["+-+-+-+", "|     |", "+ +-+ +", "|S|   |", "+-+-+-+"]);
        let goal = Cell::new(0, 1);
        let path = straightest(&walled, Cell::START, goal, UnknownAs::Closed).expect("a path");
        let shortest = astar(&walled, Cell::START, goal, UnknownAs::Closed).expect("a path");
        assert_eq!((path.len(), turns(&path)), (6, 3));
        assert_eq!(path, shortest);
        // Unknown walls open only when asked, and no path without a passage.
        let unknown = picture(&["+-+-+", "|S? |", "+-+-+"]);
        assert_eq!(
            straightest(&unknown, Cell::START, Cell::new(0, 1), UnknownAs::Closed),
            None
        );
        assert_eq!(
            straightest(&unknown, Cell::START, Cell::new(0, 1), UnknownAs::Open),
            Some(vec![Cell::START, Cell::new(0, 1)])
        );
    }

    #[test]
    fn astar_finds_the_shortest_of_two_routes() {
        // S at the bottom left; a long way round to the right, a short one through the middle.
        let map = picture(&["+-+-+-+", "|  T  |", "+ +-+ +", "|S    |", "+-+-+-+"]);
        let token = Cell::new(1, 1);
        let path = astar(&map, Cell::START, token, UnknownAs::Closed).expect("a path");
        assert_eq!(path, vec![Cell::START, Cell::new(1, 0), Cell::new(1, 1)]);
        assert_eq!(
            distances(&map, Cell::START, UnknownAs::Closed).get(token),
            Some(2)
        );
        assert_eq!(
            astar(&map, Cell::START, Cell::START, UnknownAs::Closed),
            Some(vec![Cell::START])
        );
    }

    #[test]
    fn with_no_way_on_the_map_the_doubted_path_goes_to_the_wall_least_surely_closed() {
        let mut map = picture(&[
            "+-+-+-+", //
            "|   | |", "+ +-+ +", "|S|   |", "+-+-+-+",
        ]);
        let robot = Cell::new(0, 2);
        assert_eq!(astar(&map, robot, Cell::START, UnknownAs::Closed), None);
        // Each wall read Closed once: the one nearest the way home, 1 + (1 + DOUBT_MOVES), is
        // cheaper than the wall round the top, 3 + (1 + DOUBT_MOVES).
        let near = (Cell::new(0, 1), Dir::West);
        assert_eq!(
            doubted_path(&map, robot, Cell::START),
            Some((vec![robot, Cell::new(0, 1)], near))
        );
        // Read Closed twice more (a lead of 3): 2 + 3 × DOUBT_MOVES is dearer, the top wall next.
        map.observe(near.0, near.1, Wall::Closed);
        map.observe(near.0, near.1, Wall::Closed);
        assert_eq!(
            doubted_path(&map, robot, Cell::START),
            Some((vec![robot, Cell::new(1, 2)], (Cell::new(1, 2), Dir::West)))
        );
        // An Open reading cuts the lead to 2: 2 + 2 × DOUBT_MOVES = 10, against 8 round the top.
        map.observe(near.0, near.1, Wall::Open);
        assert_eq!(
            doubted_path(&map, robot, Cell::START).map(|(_, wall)| wall),
            Some((Cell::new(1, 2), Dir::West))
        );
        // Where the map has a way, there is nothing to doubt.
        assert_eq!(doubted_path(&map, robot, Cell::new(1, 2)), None);
        // From the doubted wall's own cell, the path is that cell.
        assert_eq!(
            doubted_path(&map, Cell::new(1, 2), Cell::START),
            Some((vec![Cell::new(1, 2)], (Cell::new(1, 2), Dir::West)))
        );
    }

    #[test]
    fn unknown_walls_are_open_only_for_the_optimist() {
        let map = picture(&[
            "+-+-+", //
            "|S?x|", "+-+-+",
        ]);
        let x = Cell::new(0, 1);
        assert_eq!(astar(&map, Cell::START, x, UnknownAs::Closed), None);
        assert_eq!(
            astar(&map, Cell::START, x, UnknownAs::Open),
            Some(vec![Cell::START, x])
        );
        assert_eq!(distances(&map, Cell::START, UnknownAs::Closed).get(x), None);
    }

    #[test]
    fn ties_go_to_the_first_step_in_north_east_south_west_order() {
        // Two frontier cells at distance 1, East and West: East comes first.
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::North, Wall::Closed);
        map.observe(Cell::START, Dir::South, Wall::Closed);
        map.observe(Cell::START, Dir::East, Wall::Open);
        map.observe(Cell::START, Dir::West, Wall::Open);
        assert_eq!(
            nearest_frontier(&map, Cell::START),
            Some(vec![Cell::START, Cell::new(0, 1)])
        );
        // With the start's own walls known, the nearest frontier is a neighbour, not the start.
        assert!(!map.has_unknown_side(Cell::START));
        // The BFS order at distance 1 is N, E, S, W among the reachable ones.
        let bfs = distances(&map, Cell::START, UnknownAs::Closed);
        assert_eq!(
            bfs.order(),
            &[Cell::START, Cell::new(0, 1), Cell::new(0, -1)]
        );
    }

    #[test]
    fn nearest_where_prefers_the_nearer_over_the_earlier_direction() {
        // North corridor of 3 to a wanted cell; East neighbour wanted at distance 1.
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::North, Wall::Open);
        map.observe(Cell::new(1, 0), Dir::North, Wall::Open);
        map.observe(Cell::START, Dir::East, Wall::Open);
        let wanted = |c: Cell| c == Cell::new(2, 0) || c == Cell::new(0, 1);
        assert_eq!(
            nearest_where(&map, Cell::START, wanted),
            Some(vec![Cell::START, Cell::new(0, 1)])
        );
        assert_eq!(nearest_where(&map, Cell::START, |_| false), None);
    }

    #[test]
    fn impossible_nodes_are_not_entered() {
        let mut map = GridMap::new();
        let mut cell = Cell::START;
        for _ in 0..13 {
            map.observe(cell, Dir::East, Wall::Open);
            cell = cell.step(Dir::East);
        }
        // 14 columns known: column −1 is impossible, even optimistically.
        let west = Cell::new(0, -1);
        assert!(!map.is_possible(west));
        assert_eq!(astar(&map, Cell::START, west, UnknownAs::Open), None);
        assert!(!passable(&map, Cell::START, Dir::West, UnknownAs::Open));
        assert_eq!(
            distances(&map, west, UnknownAs::Open).order(),
            &[] as &[Cell]
        );
    }
}
