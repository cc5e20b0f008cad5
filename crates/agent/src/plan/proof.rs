//! "Proven shortest" as a computed fact (STYLE habit 7; micromouseonline/libMaze
//! `testForSolution`), and where to explore after the token until it holds.
//!
//! # The proof
//!
//! Let `L_open` be the length of the shortest token–start path with unknown walls Open and
//! `L_closed` the one with unknown walls Closed. Every real path is a path of the optimistic
//! graph, so the true shortest length `L*` satisfies `L_open ≤ L* ≤ L_closed` (the pessimistic
//! path uses only known passages, so it is real). When `L_open = L_closed`, the known path is a
//! true shortest path: [`ProofStatus::Proven`].
//!
//! # The next target ([`after_token_target`])
//!
//! Until the proof holds, the robot explores where the best path can still change. For a node
//! `u` with an Unknown side towards `v`, let
//!
//! ```text
//! f(u) = min over u's unknown walls (u, v) of
//!        min(d_tok(u) + 1 + d_start(v), d_tok(v) + 1 + d_start(u))
//! h(u) = d_start(u)
//! ```
//!
//! with `d_tok`, `d_start` the optimistic (unknown = Open) BFS distances from the token and the
//! start: `f(u)` is the length of the shortest optimistic token–start path through one of `u`'s
//! unknown walls (an exact A* `f`, the optimistic distance being the perfect heuristic), `h(u)`
//! its remaining length to the start. Candidates are the nodes the robot can reach through known
//! passages, other than the robot's own cell, and with `f(u) < L_closed` (only those can shorten
//! the known path). The robot's cell is left out because its walls were observed when it got
//! there: what is still unknown there is not learnt by standing still. The target is the
//! candidate with the least key, a total order ([`TargetOrder`]):
//!
//! * [`TargetOrder::LowestH`], the seed's rule ([`after_token_target`]): lowest `f`, then lowest
//!   `h`, then the shortest known-passage distance from the robot, then the lowest [`Cell`]
//!   (row, then column);
//! * [`TargetOrder::NearestToRobot`]: lowest `f`, then the robot distance, then `h`, then the
//!   cell. Lowest `h` sends the robot towards the start end of the optimistic path, often far
//!   from where it stands (it has just found the token); the robot distance keeps it near. On the
//!   600 generated mazes of `tests/discrete_mission.rs` it cut the moves spent exploring after
//!   the token from 10554 to 3391 and the median run from 124 to 106 moves, so the mission uses
//!   it by default.
//!
//! Progress: while unproven, the optimistic shortest path crosses an unknown wall (otherwise it
//! would be a known path of length `L_open`); the first one `(u, v)` on it, from the token, has
//! `u` reachable through known passages and `f(u) = L_open`, the least possible. So there is
//! always a candidate (when, as in the discrete world, the robot's own cell has no unknown side),
//! the chosen one has `f = L_open`, and visiting it reveals at least one unknown wall:
//! exploration after the token terminates.
use super::search::{astar, distances, straightest};
use super::UnknownAs;
use crate::map::{Cell, GridMap};

/// The outcome of [`prove`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ProofStatus {
    /// The known (pessimistic) path is as short as the optimistic one: it is a shortest path.
    /// It runs token → start through Open walls only.
    Proven {
        /// The proven shortest path, token first.
        path: Vec<Cell>,
    },
    /// The known path may still be beaten.
    Unproven {
        /// The shortest token → start path with unknown walls Open.
        optimistic: Vec<Cell>,
        /// Steps of the shortest path through known passages, if there is one.
        pessimistic_len: Option<usize>,
    },
    /// Not even an optimistic path exists (only with an impossible token or start, or
    /// inconsistent observations).
    NoPath,
}

impl ProofStatus {
    /// The proven path, if proven.
    pub fn proven_path(&self) -> Option<&[Cell]> {
        match self {
            ProofStatus::Proven { path } => Some(path),
            _ => None,
        }
    }
}

/// Compares the optimistic and pessimistic token → start shortest paths (A*, unit steps).
pub fn prove(map: &GridMap, token: Cell, start: Cell) -> ProofStatus {
    let Some(optimistic) = astar(map, token, start, UnknownAs::Open) else {
        return ProofStatus::NoPath;
    };
    // The straightest known way home is as short as any ([`straightest`]).
    match straightest(map, token, start, UnknownAs::Closed) {
        Some(path) if path.len() == optimistic.len() => ProofStatus::Proven { path },
        pessimistic => ProofStatus::Unproven {
            optimistic,
            pessimistic_len: pessimistic.map(|p| p.len() - 1),
        },
    }
}

/// The tie-break after `f` among after-token candidates (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum TargetOrder {
    /// The seed's rule: `f`, then `h`, then the robot distance, then the cell.
    LowestH,
    /// `f`, then the robot distance, then `h`, then the cell.
    #[default]
    NearestToRobot,
}

/// Where to explore next while the token–start path is unproven, by the seed's rule (lowest
/// `f`, then lowest `h`: [`TargetOrder::LowestH`]), or `None` when it is proven (or nothing can be
/// done). See the module documentation.
pub fn after_token_target(map: &GridMap, token: Cell, start: Cell, robot: Cell) -> Option<Cell> {
    after_token_target_with(map, token, start, robot, TargetOrder::LowestH)
}

/// [`after_token_target`] with the tie-break after `f` chosen by `order`.
pub fn after_token_target_with(
    map: &GridMap,
    token: Cell,
    start: Cell,
    robot: Cell,
    order: TargetOrder,
) -> Option<Cell> {
    match prove(map, token, start) {
        ProofStatus::Proven { .. } | ProofStatus::NoPath => None,
        ProofStatus::Unproven {
            pessimistic_len, ..
        } => target_while_unproven(map, token, start, robot, pessimistic_len, order),
    }
}

/// [`after_token_target`] once [`prove`] has said `Unproven` with this pessimistic length.
pub(crate) fn target_while_unproven(
    map: &GridMap,
    token: Cell,
    start: Cell,
    robot: Cell,
    pessimistic_len: Option<usize>,
    order: TargetOrder,
) -> Option<Cell> {
    let d_tok = distances(map, token, UnknownAs::Open);
    let d_start = distances(map, start, UnknownAs::Open);
    let d_robot = distances(map, robot, UnknownAs::Closed);
    let mut best: Option<(usize, usize, usize, Cell)> = None;
    // Only nodes the robot can reach have a robot distance: walk those, in BFS order (the order
    // does not matter, the key below is total).
    for &u in d_robot.order().iter().filter(|&&u| u != robot) {
        let Some(robot_steps) = d_robot.get(u) else {
            continue;
        };
        let through = |v: Cell| {
            let forward = d_tok.get(u).zip(d_start.get(v)).map(|(a, b)| a + 1 + b);
            let backward = d_tok.get(v).zip(d_start.get(u)).map(|(a, b)| a + 1 + b);
            forward.into_iter().chain(backward).min()
        };
        let Some(f) = map
            .unknown_sides(u)
            .into_iter()
            .filter_map(|dir| through(u.step(dir)))
            .min()
        else {
            continue;
        };
        if pessimistic_len.is_some_and(|l_closed| f >= l_closed) {
            continue;
        }
        let Some(h) = d_start.get(u) else {
            continue;
        };
        let key = match order {
            TargetOrder::LowestH => (f, h, robot_steps, u),
            TargetOrder::NearestToRobot => (f, robot_steps, h, u),
        };
        if best.is_none_or(|b| key < b) {
            best = Some(key);
        }
    }
    best.map(|(_, _, _, u)| u)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Dir, Wall};

    /// Two rows (0 and 1) of columns `0..=max_col`, every inner wall Open and the outer ones
    /// Closed, except the `unknown` walls, left unobserved.
    fn two_rows(max_col: i32, unknown: &[(Cell, Dir)]) -> GridMap {
        let mut map = GridMap::new();
        for row in 0..=1 {
            for col in 0..=max_col {
                let cell = Cell::new(row, col);
                for dir in Dir::ALL {
                    let next = cell.step(dir);
                    if unknown.contains(&(cell, dir)) || unknown.contains(&(next, dir.opposite())) {
                        continue;
                    }
                    let inside = (0..=1).contains(&next.row) && (0..=max_col).contains(&next.col);
                    map.observe(cell, dir, if inside { Wall::Open } else { Wall::Closed });
                }
            }
        }
        map
    }

    fn corridor_with_loop(unknown: Option<(Cell, Dir)>) -> GridMap {
        two_rows(2, unknown.as_slice())
    }

    #[test]
    fn a_fully_known_map_is_proven_with_the_shortest_path() {
        let map = corridor_with_loop(None);
        let token = Cell::new(0, 2);
        let status = prove(&map, token, Cell::START);
        assert_eq!(
            status,
            ProofStatus::Proven {
                path: vec![token, Cell::new(0, 1), Cell::START]
            }
        );
        assert_eq!(after_token_target(&map, token, Cell::START, token), None);
    }

    #[test]
    fn an_unknown_wall_on_the_only_short_route_blocks_the_proof() {
        // Unknown between (0,1) and (0,2): the known way round is 4 steps, optimistic 2.
        let token = Cell::new(0, 2);
        let map = corridor_with_loop(Some((Cell::new(0, 1), Dir::East)));
        match prove(&map, token, Cell::START) {
            ProofStatus::Unproven {
                optimistic,
                pessimistic_len,
            } => {
                assert_eq!(optimistic.len() - 1, 2);
                assert_eq!(pessimistic_len, Some(4));
            }
            other => panic!("expected unproven, got {other:?}"),
        }
        // Both ends of that wall have f = 2; h is lower for (0,1) (1 step from the start).
        assert_eq!(
            after_token_target(&map, token, Cell::START, token),
            Some(Cell::new(0, 1))
        );
    }

    #[test]
    fn an_unknown_wall_off_every_short_route_does_not_matter() {
        // Unknown between (1,0) and (1,1): the known 2-step corridor is already optimal.
        let token = Cell::new(0, 2);
        let map = corridor_with_loop(Some((Cell::new(1, 0), Dir::East)));
        assert!(map.has_unknown_side(Cell::new(1, 0)));
        assert!(matches!(
            prove(&map, token, Cell::START),
            ProofStatus::Proven { .. }
        ));
        assert_eq!(after_token_target(&map, token, Cell::START, token), None);
    }

    #[test]
    fn the_tie_break_after_f_is_h_for_the_seed_and_robot_distance_for_the_other_order() {
        // Token (0,3), start (0,0), robot on the token; unknown walls (0,0)|(0,1) and
        // (0,2)|(0,3) on the straight 3-step route; the known way round row 1 is 5 steps.
        // Candidates with f = 3: (0,0) h 0 robot 5, (0,1) h 1 robot 4, (0,2) h 2 robot 3.
        let token = Cell::new(0, 3);
        let unknown = [(Cell::START, Dir::East), (Cell::new(0, 2), Dir::East)];
        let map = two_rows(3, &unknown);
        let with = |order| after_token_target_with(&map, token, Cell::START, token, order);
        assert_eq!(with(TargetOrder::LowestH), Some(Cell::START));
        assert_eq!(with(TargetOrder::NearestToRobot), Some(Cell::new(0, 2)));
        assert_eq!(
            after_token_target(&map, token, Cell::START, token),
            Some(Cell::START),
            "the seed's rule"
        );
        // From elsewhere, the robot distance changes the choice of the second order only.
        let robot = Cell::new(1, 0);
        assert_eq!(
            after_token_target_with(&map, token, Cell::START, robot, TargetOrder::NearestToRobot),
            Some(Cell::START)
        );
    }

    #[test]
    fn no_optimistic_path_is_reported_as_such() {
        let mut map = GridMap::new();
        for dir in Dir::ALL {
            map.observe(Cell::START, dir, Wall::Closed);
        }
        let token = Cell::new(0, 3);
        map.set_token(token);
        assert_eq!(prove(&map, token, Cell::START), ProofStatus::NoPath);
        assert_eq!(after_token_target(&map, token, Cell::START, token), None);
    }
}
