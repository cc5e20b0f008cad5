//! Where to explore next before the token by the least expected moves until it is found, and
//! ([`next_target_for_return`], the Pathfinder mission's
//! [`ExploreOrder::LeastExpectedMoves`](crate::mission::ExploreOrder::LeastExpectedMoves)) by
//! those plus the moves the proof of the way home will need after it.
//!
//! # The model
//!
//! Every cell the token can still be in (a possible node not yet visited; the map's 14 × 7
//! bound already rules out the impossible ones) is equally likely. The *targets* are the seed's:
//! cells reachable through known passages, other than the robot's, unvisited or with an Unknown
//! side. The expected moves to the token are the mean, over the candidate cells, of the move at
//! which each is first entered.
//!
//! * **Trees: every depth-first order costs the same.** Exploring a branch of `n` cells from its
//!   junction and coming back takes `2n` moves. Of two sibling branches `A` and `B`, the one
//!   taken second waits `2|A|` (or `2|B|`) moves, so the two orders cost `|B|·2|A|` and
//!   `|A|·2|B|`: equal. Leaving a branch unfinished and coming back for the rest adds the walk
//!   back for every cell still in it, so the best searches are exactly the depth-first ones: an
//!   unknown neighbour before anything farther (the seed's first rule), else the nearest target
//!   (the seed's fallback, which in a tree is the deepest junction with a branch left).
//! * **Pockets left behind.** With loops, the region behind a neighbour may be closed off by
//!   known walls but for the passage the robot stands at (a *closed pocket*, [`closed_pocket`]):
//!   taking another neighbour first may lead away through a loop, and coming back costs the
//!   pocket's size times the detour, while finishing the pocket first delays the rest by exactly
//!   what it would in a tree. Closed pockets come first.
//! * **The free choice.** Among the orders the model rates equal, the one that leaves the start
//!   first: the neighbour farther (Manhattan) from the start, where the token is placed (the
//!   generated mazes keep it at least 6 steps away, the official labs across the maze), then the
//!   one straight ahead (the continuous robot goes straight on faster than it turns), then N, E,
//!   S, W.
//!
//! # The rule ([`next_target`])
//!
//! 1. Neighbours that are targets, by the key (closed pocket first, farther from the start,
//!    straight ahead, N-E-S-W): step into the least.
//! 2. Else the nearest target through known passages, ties by the N, E, S, W order of the path's
//!    steps ([`DistanceMap::order`](super::DistanceMap::order)), as the seed.
//!
//! Every key is a total order: the choice is deterministic.
//!
//! # What it gains (`tests/discrete_mission.rs`, 600 generated mazes, perfect perception)
//!
//! * With every cell equally likely: in each of the 300 perfect mazes the expected moves to the
//!   token equal the seed's exactly (both are depth-first), and with loops they fall from 63.68
//!   to 62.96 (the pockets).
//! * With the mazes' own tokens (at least 6 steps from the start): the median moves to the token
//!   fall from 68 to 64 and their 90th percentile from 142 to 140 — the away-from-start
//!   tie-break. The total moves rise (median 106 to 108, p90 172 to 178): the proof after the
//!   token has to explore what was left near the start, and then come back to the token. The
//!   Pathfinder mission therefore uses [`next_target_for_return`]; the planning challenges
//!   (`planning.rs`) keep this rule.
//!
//! # Counting the proof after the token ([`next_target_for_return`])
//!
//! Once the token is found the mission must prove its way home shortest (`plan/proof.rs`):
//! every unknown wall on an optimistic token–start path shorter than the known one has to be
//! explored, and the robot then walks back to the token. A neighbour `n` of the robot `r` is a
//! *shortcut home* when the optimistic way home through it is shorter than the known way home
//! from the robot:
//!
//! ```text
//! saving(n) = d_known(r) − (1 + d_open(n))     (> 0: a shortcut)
//! ```
//!
//! with `d_known`, `d_open` the start's BFS distances with unknown walls Closed and Open. Left
//! behind, a shortcut lies on an optimistic path from every token found beyond the robot, so the
//! proof would come back for it (and then walk back to the token); taken now it costs nothing
//! the tree argument above can see (every depth-first order has the same expected moves). So
//! the free choice becomes: closed pockets first, then the shortcuts home, the largest saving
//! first, then the neighbour farther from the start, then N, E, S, W (the straight-ahead
//! tie-break is dropped: with it the 600 mazes give 67 / 140 to the token and 104 / 172 in
//! all, a thinner margin). The fallback, with no neighbour to enter, is the seed's nearest
//! target.
//!
//! On the 600 mazes with their own tokens (`tests/discrete_mission.rs`, asserted): moves to the
//! token median 66, p90 141 (seed 68, 142); total moves median 100, p90 170 (seed 106, 172):
//! exploring after the token falls from 5460 moves in 328 runs (the rule above; the seed 3391
//! in 257) to 2458 in 209. The price, with every cell equally likely, is paid in the mazes with loops,
//! where a shortcut often runs back into explored cells: 63.98 moves to the token against the
//! seed's 63.68 (trees still tie exactly).
use super::search::{distances, straighten};
use super::UnknownAs;
use crate::map::{Cell, Dir, GridMap, Wall, GRID_COLS, GRID_ROWS, MAX_COL_OFFSET, MAX_ROW_OFFSET};

/// The known-passage path from `robot` (heading `heading`) to the next cell to explore (see the
/// module documentation), or `None` when no target is left.
pub fn next_target(map: &GridMap, robot: Cell, heading: Dir) -> Option<Vec<Cell>> {
    step_or_nearest(map, robot, |dir, next| {
        (
            u32::MAX - next.manhattan(Cell::START),
            dir != heading,
            dir.index(),
        )
    })
}

/// The known-passage path from `robot` to the next cell to explore before the token, counting
/// the proof of the way home after it (see "Counting the proof after the token" in the module
/// documentation), or `None` when no target is left.
pub fn next_target_for_return(map: &GridMap, robot: Cell) -> Option<Vec<Cell>> {
    let known = distances(map, Cell::START, UnknownAs::Closed);
    let open = distances(map, Cell::START, UnknownAs::Open);
    let known_home = known.get(robot);
    let saving = |next: Cell| match (known_home, open.get(next)) {
        (Some(known), Some(open)) => known.saturating_sub(open + 1),
        _ => 0,
    };
    step_or_nearest(map, robot, |dir, next| {
        (
            usize::MAX - saving(next),
            u32::MAX - next.manhattan(Cell::START),
            dir.index(),
        )
    })
}

/// One step into the neighbour target of least `(not a closed pocket, key(dir, neighbour))`,
/// else the path to the nearest target through known passages, ties by the N, E, S, W order of
/// the path's steps ([`DistanceMap::order`](super::DistanceMap::order)), as the seed.
fn step_or_nearest<K: Ord>(
    map: &GridMap,
    robot: Cell,
    key: impl Fn(Dir, Cell) -> K,
) -> Option<Vec<Cell>> {
    let neighbour = Dir::ALL
        .into_iter()
        .filter(|&dir| map.wall(robot, dir) == Wall::Open && is_target(map, robot.step(dir)))
        .min_by_key(|&dir| {
            let next = robot.step(dir);
            (closed_pocket(map, robot, next).is_none(), key(dir, next))
        });
    if let Some(dir) = neighbour {
        return Some(vec![robot, robot.step(dir)]);
    }
    let bfs = distances(map, robot, UnknownAs::Closed);
    let nearest = bfs
        .order()
        .iter()
        .copied()
        .find(|&c| c != robot && is_target(map, c))?;
    Some(straighten(map, bfs.path_to(map, nearest)?))
}

/// Whether `cell` is worth going to: possible, and unvisited or with an Unknown side.
fn is_target(map: &GridMap, cell: Cell) -> bool {
    map.is_possible(cell) && (!map.is_visited(cell) || map.has_unknown_side(cell))
}

/// Whether `cell` may still hold the token: possible and not visited.
fn is_candidate(map: &GridMap, cell: Cell) -> bool {
    map.contains(cell) && map.is_possible(cell) && !map.is_visited(cell)
}

/// Dense index of a node of the grid.
fn node(cell: Cell) -> usize {
    ((cell.row + MAX_ROW_OFFSET) * GRID_COLS + cell.col + MAX_COL_OFFSET) as usize
}

/// The number of candidate cells behind `entrance`, entered from `from`, when every way out of
/// them other than that passage is a known Closed wall (walls Unknown or Open towards candidate
/// cells are followed); `None` when the region has another way out, or `entrance` is no
/// candidate.
pub fn closed_pocket(map: &GridMap, from: Cell, entrance: Cell) -> Option<usize> {
    if !is_candidate(map, entrance) {
        return None;
    }
    let mut inside = vec![false; (GRID_ROWS * GRID_COLS) as usize];
    inside[node(entrance)] = true;
    let mut stack = vec![entrance];
    let mut size = 0;
    while let Some(cell) = stack.pop() {
        size += 1;
        for dir in Dir::ALL {
            let next = cell.step(dir);
            if map.wall(cell, dir) == Wall::Closed || (cell == entrance && next == from) {
                continue;
            }
            if !is_candidate(map, next) {
                return None;
            }
            if !inside[node(next)] {
                inside[node(next)] = true;
                stack.push(next);
            }
        }
    }
    Some(size)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Observes every wall of `cell`: Open towards `open`, Closed elsewhere; marks it visited.
    fn visit(map: &mut GridMap, cell: Cell, open: &[Dir]) {
        map.mark_visited(cell);
        for dir in Dir::ALL {
            let wall = if open.contains(&dir) {
                Wall::Open
            } else {
                Wall::Closed
            };
            map.observe(cell, dir, wall);
        }
    }

    #[test]
    fn a_closed_pocket_is_finished_before_an_open_neighbour() {
        // The start open North, East and West; the far walls of (0, −1) known Closed: it is a
        // closed pocket, while (1, 0) and (0, 1) open onto unknown walls.
        let mut map = GridMap::new();
        visit(&mut map, Cell::START, &[Dir::East, Dir::West, Dir::North]);
        for dir in [Dir::North, Dir::South, Dir::West] {
            map.observe(Cell::new(0, -1), dir, Wall::Closed);
        }
        assert_eq!(closed_pocket(&map, Cell::START, Cell::new(0, -1)), Some(1));
        assert_eq!(closed_pocket(&map, Cell::START, Cell::new(0, 1)), None);
        assert_eq!(closed_pocket(&map, Cell::START, Cell::START), None);
        // Farther from the start does not apply (all at 1); the pocket beats the heading.
        assert_eq!(
            next_target(&map, Cell::START, Dir::East),
            Some(vec![Cell::START, Cell::new(0, -1)])
        );
    }

    #[test]
    fn the_neighbour_farther_from_the_start_then_straight_ahead_comes_first() {
        // The robot at (0, 1), come from the start, open all round: its three unvisited
        // neighbours are 2 from the start, so straight ahead (East) wins. At (1, 1), North
        // (2, 1) and East (1, 2) are 3 from the start and West (1, 0) is 1: North (straight
        // ahead, or first in N, E, S, W order).
        let mut map = GridMap::new();
        visit(&mut map, Cell::START, &[Dir::East]);
        visit(
            &mut map,
            Cell::new(0, 1),
            &[Dir::West, Dir::North, Dir::East, Dir::South],
        );
        assert_eq!(
            next_target(&map, Cell::new(0, 1), Dir::East),
            Some(vec![Cell::new(0, 1), Cell::new(0, 2)])
        );
        visit(
            &mut map,
            Cell::new(1, 1),
            &[Dir::South, Dir::North, Dir::East, Dir::West],
        );
        assert_eq!(
            next_target(&map, Cell::new(1, 1), Dir::North),
            Some(vec![Cell::new(1, 1), Cell::new(2, 1)])
        );
        assert_eq!(
            next_target(&map, Cell::new(1, 1), Dir::West),
            Some(vec![Cell::new(1, 1), Cell::new(2, 1)]),
            "farther than West (1, 0) even when heading West"
        );
    }

    #[test]
    fn counting_the_proof_a_shortcut_home_comes_before_the_farther_neighbour() {
        // The start open North (East unknown); a corridor North to (3, 0), East to (3, 2),
        // South to the robot at (2, 2), open South and East. The known way home is 6 steps;
        // through (1, 2) the optimistic one is 1 + 3 (by (0, 1)): a shortcut saving 2. East
        // (2, 3) is farther from the start (5 against 3) and saves nothing.
        let mut map = GridMap::new();
        map.mark_visited(Cell::START);
        map.observe(Cell::START, Dir::North, Wall::Open);
        map.observe(Cell::START, Dir::South, Wall::Closed);
        map.observe(Cell::START, Dir::West, Wall::Closed);
        visit(&mut map, Cell::new(1, 0), &[Dir::South, Dir::North]);
        visit(&mut map, Cell::new(2, 0), &[Dir::South, Dir::North]);
        visit(&mut map, Cell::new(3, 0), &[Dir::South, Dir::East]);
        visit(&mut map, Cell::new(3, 1), &[Dir::West, Dir::East]);
        visit(&mut map, Cell::new(3, 2), &[Dir::West, Dir::South]);
        let robot = Cell::new(2, 2);
        visit(&mut map, robot, &[Dir::North, Dir::South, Dir::East]);
        assert_eq!(
            next_target(&map, robot, Dir::South),
            Some(vec![robot, Cell::new(2, 3)]),
            "without the proof: farther from the start"
        );
        assert_eq!(
            next_target_for_return(&map, robot),
            Some(vec![robot, Cell::new(1, 2)])
        );
        // Once (1, 2) is a dead end, the farther neighbour again.
        visit(&mut map, Cell::new(1, 2), &[Dir::North]);
        assert_eq!(
            next_target_for_return(&map, robot),
            Some(vec![robot, Cell::new(2, 3)])
        );
    }

    #[test]
    fn without_a_neighbour_to_enter_the_nearest_target_is_taken() {
        // A dead end East of a corridor: the robot at (0, 2) must walk back to the start, whose
        // West neighbour is unvisited.
        let mut map = GridMap::new();
        visit(&mut map, Cell::START, &[Dir::East, Dir::West]);
        visit(&mut map, Cell::new(0, 1), &[Dir::West, Dir::East]);
        visit(&mut map, Cell::new(0, 2), &[Dir::West]);
        assert_eq!(
            next_target(&map, Cell::new(0, 2), Dir::East),
            Some(vec![
                Cell::new(0, 2),
                Cell::new(0, 1),
                Cell::START,
                Cell::new(0, -1)
            ])
        );
        assert_eq!(
            next_target_for_return(&map, Cell::new(0, 2)),
            next_target(&map, Cell::new(0, 2), Dir::East)
        );
        visit(&mut map, Cell::new(0, -1), &[Dir::East]);
        assert_eq!(next_target(&map, Cell::new(0, -1), Dir::West), None);
        assert_eq!(next_target_for_return(&map, Cell::new(0, -1)), None);
    }
}
