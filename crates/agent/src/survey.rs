//! The mapping mission of the rmi-2122 challenge C2 (`protocol.md` §4.3, §4.5): learn every wall
//! of every cell reachable from the start, then light EndLed where the robot is (scoring mode 2
//! finishes the robot on EndLed wherever it is, and scores the map alone: driving home would
//! only add cycles). The map it leaves is the `.map` file ([`GridMap::to_map_text`]), scored
//! against the simulator's `mapping.out`.
//!
//! # When the map is complete
//!
//! `mapping.out` holds every cell reachable from the start and the four walls of each. The
//! agent's reachable cells are its *known-free* cells (joined to the start by observed Open
//! walls, [`crate::map::extent`]); the map is complete when none of them has an Unknown side
//! ([`GridMap::wall`], borders inferred from the maze's maximum size included): then every
//! Open wall leads to a known-free cell, so no reachable cell is missing, and every character
//! of the `.map` is decided. A cell need not be entered when its walls are all known from its
//! neighbours (perception classifies the sides of the cell the robot is in, and a side is shared
//! with the neighbour).
//!
//! # The decision ([`Survey::decide`])
//!
//! * **Exploring**: the *targets* are the known-free cells with an Unknown side, other than the
//!   robot's own and other than those given up on: a cell where a decision is asked while a
//!   side is still Unknown (the decision stage has already turned to look at it,
//!   [`crate::decision::LOOKS_PER_SIDE`] times) is not gone back to, so that a wall perception
//!   cannot tell does not keep the mission from ending. The robot goes
//!   to the target of least [`cost`] along known passages: cell steps and turns, in cycles of
//!   the continuous robot ([`STEP_COST`], [`QUARTER_TURN_COST`], [`HALF_TURN_COST`]), less
//!   [`SOLE_ENTRANCE_BONUS`] for a target that is the *sole entrance* of what lies behind it
//!   ([`sole_entrance`]); ties by the cost itself, then the cell order (row, then column). No
//!   target left: done.
//! * **Done**: EndLed on, where the robot is; the path is the robot's cell.
//!
//! Deterministic: Dijkstra's queue is ordered by cost, then by insertion number, and the
//! neighbours are expanded in N, E, S, W order.
//!
//! # Sole entrances first
//!
//! Behind a target's Unknown sides lies the region not seen yet. When, as far as the map
//! knows, that region can be entered only through the target (walls not known Closed lead from
//! it to no other known-free cell), leaving the target for later means coming back to it, a
//! walk of at least a step there and a step back ([`SOLE_ENTRANCE_BONUS`] is what those cost);
//! a target whose region has another known way in may be mapped from that side instead, on the
//! way. So such a target wins over one up to that much nearer. In a maze without loops every
//! region has one way in, and nearest-first already maps each branch before leaving it (every
//! such order takes twice the entered cells' steps, the way home included); the rule matters
//! where loops give a choice.
//!
//! Measured when the survey still drove home at the end (`bench --challenge c2`, 50 generated
//! labs × 3 seeds, 150 runs): median 2453
//! cycles, 90th percentile 2682, where the nearest target alone took 2512 and 2778 (69 runs
//! faster, 29 slower, 52 the same); the official lab is unchanged (2495–2503). A bonus of one
//! step (14) or four (56) gives the same within a few cycles (median 2450 / 2455).
//!
//! Tried and not kept, worse on the generated labs: choosing among the 2–8 nearest targets by a
//! *rollout*, the cost to the candidate plus the cost of finishing the survey from it by the
//! nearest-first rule, home included, on a model of the map (unknown walls open, or closed, or
//! each unknown side one dead-end cell). Every variant took more moves in the discrete model;
//! in the simulator the 2 nearest with unknown walls closed gave a median of 2558 (the official
//! lab 2359–2369) and the 8 nearest with them open 2891: a model that cannot see the branches
//! behind a target breaks up the depth-first order nearest-first keeps. With the bonus, the
//! turn costs hardly matter on the generated labs (quarter / half turn 2 / 8 up to 8 / 20:
//! medians 2453–2455).
//!
//! # Where it ends
//!
//! EndLed where the last wall is learnt rather than back at the start: the official lab takes
//! 2295–2303 cycles instead of 2495–2503, the 50 generated labs × 3 seeds a median of 2263
//! (p90 2514, max 2723) instead of 2454 (2719, 2909), every run faster. In a maze without
//! loops the order of the branches now matters: ending in the deepest cell entered, a walk
//! takes 2·(entered − 1) − deepest steps, and nearest-first takes 25 more on average in the
//! discrete model's 150 such mazes (`tests/discrete_survey.rs` prints it). Weighing each sole
//! entrance by the size of the region behind it, so that the largest is left for last, won
//! back only 1.2 % of the moves there (83191 → 82163 over the 600 mazes, at best): not kept.
//!
//! C4 and C5 wrap this survey ([`crate::planning::Planning::surveying`]) with the same rule
//! (measured 2026-12-24: the official C4 lab 2654–2659 cycles instead of nearest-first's
//! 2768–2778, 50 generated labs × 3 seeds median 2692 instead of 2706; C5 2656–2662 instead of
//! 2770–2776, generated median 2661.5 instead of 2708; all perfect, 0 collisions). Over UDP in
//! real time with 5 % of the actions lost and 5 % late (`tests/challenge_c4.rs` of the cli) the
//! rule's route used to hit walls (twice in each of four runs): a command lost at the start or
//! the end of a turn put the heading out by up to 17°, which C4's estimate now weighs
//! ([`crate::estimate::lost`]). In the discrete model (`tests/discrete_survey.rs`) nearest-first alone, with the way home
//! it no longer drives, takes exactly twice the entered cells' steps in each of the 150 mazes
//! without loops (with the bonus, one of them takes 2 moves more).
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap};

use crate::map::grid::node_index;
use crate::map::{Cell, Dir, GridMap, Wall, GRID_COLS, GRID_ROWS};
use crate::mission::{Decision, Led, LedChange, State};
use crate::plan::{passable, UnknownAs};

/// The cost of one cell step straight on: about the cycles of a cell at top speed (2 units at
/// 0.15 per cycle).
pub const STEP_COST: u32 = 14;
/// The extra cost of a quarter turn (an arc in known cells, a stop and a rotation elsewhere).
///
/// Less than the cycles a turn takes: on the official C2 lab (`tests/survey_c2.rs` of the cli,
/// 5 seeds) quarter / half turn costs of 4 / 12 take 2551–2563 cycles, 8 / 20 take 2614–2627
/// and 14 / 30 take 2629–2642 (turns weighed closer to their cycles pick targets that lengthen
/// the whole tour), while 0 / 0 (steps only) take 2613–2634.
pub const QUARTER_TURN_COST: u32 = 4;
/// The extra cost of turning back (a stop, half a turn on the spot, the start again); see
/// [`QUARTER_TURN_COST`].
pub const HALF_TURN_COST: u32 = 12;

/// The mapping mission's memory: its state, EndLed, the cells given up on.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Survey {
    state: State,
    end_led: bool,
    /// Cells where a decision was asked while a side was Unknown.
    given_up: BTreeSet<Cell>,
}

impl Default for Survey {
    fn default() -> Self {
        Survey::new()
    }
}

impl Survey {
    /// At the start: exploring, EndLed off; sole entrances first (C2, C4, C5).
    pub fn new() -> Survey {
        Survey {
            state: State::Exploring,
            end_led: false,
            given_up: BTreeSet::new(),
        }
    }

    /// The current state: [`State::Exploring`] or [`State::Done`].
    pub fn state(&self) -> State {
        self.state
    }

    /// Whether `map` is complete: no known-free cell has an Unknown side (module
    /// documentation).
    pub fn is_complete(map: &GridMap) -> bool {
        map.cells()
            .all(|cell| !map.is_known_free(cell) || !map.has_unknown_side(cell))
    }

    /// The next path from the robot's cell (heading `heading`) and the LEDs to switch. See the
    /// module documentation.
    pub fn decide(&mut self, map: &GridMap, robot: Cell, heading: Dir) -> Decision {
        let mut leds = Vec::new();
        if map.has_unknown_side(robot) {
            self.given_up.insert(robot);
        }
        let mut path = vec![robot];
        if self.state == State::Exploring {
            let costs = Costs::from(map, robot, heading);
            let targets: Vec<(u32, Cell)> = map
                .cells()
                .filter(|&cell| cell != robot && self.is_target(map, cell))
                .filter_map(|cell| costs.to(cell).map(|cost| (cost, cell)))
                .collect();
            // Only a target less than the bonus dearer than the nearest can beat it.
            let nearest = targets.iter().map(|&(cost, _)| cost).min().unwrap_or(0);
            let target = targets
                .into_iter()
                .filter(|&(cost, _)| cost < nearest + SOLE_ENTRANCE_BONUS)
                .map(|(cost, cell)| {
                    let bonus = if sole_entrance(map, cell) {
                        SOLE_ENTRANCE_BONUS
                    } else {
                        0
                    };
                    (cost.saturating_sub(bonus), cost, cell)
                })
                .min();
            match target {
                Some((_, _, cell)) => path = costs.path_to(cell),
                None => self.state = State::Done,
            }
        }
        if self.state == State::Done && !self.end_led {
            self.end_led = true;
            leds.push(LedChange {
                led: Led::End,
                on: true,
            });
        }
        Decision {
            state: self.state,
            path,
            leds,
            doubt: None,
        }
    }

    /// Whether `cell` is still worth going to.
    fn is_target(&self, map: &GridMap, cell: Cell) -> bool {
        map.is_known_free(cell) && map.has_unknown_side(cell) && !self.given_up.contains(&cell)
    }
}

/// What a target that is the sole entrance of the region behind it ([`sole_entrance`]) is
/// weighed less by: a step to it and a step back, the least that coming back to it later costs
/// (module documentation).
pub const SOLE_ENTRANCE_BONUS: u32 = 2 * STEP_COST;

/// Whether `target` (a known-free cell) is, as far as `map` knows, the only way into the region
/// behind its Unknown sides: the nodes reached from those sides through walls not known Closed,
/// never through `target` itself, include no known-free cell. `false` when `target` has no
/// Unknown side.
pub fn sole_entrance(map: &GridMap, target: Cell) -> bool {
    let mut inside = vec![false; (GRID_ROWS * GRID_COLS) as usize];
    let mut stack: Vec<Cell> = map
        .unknown_sides(target)
        .into_iter()
        .map(|dir| target.step(dir))
        .collect();
    if stack.is_empty() {
        return false;
    }
    while let Some(cell) = stack.pop() {
        let Some(i) = node_index(cell) else {
            continue;
        };
        if std::mem::replace(&mut inside[i], true) {
            continue;
        }
        if map.is_known_free(cell) {
            return false;
        }
        stack.extend(
            Dir::ALL
                .into_iter()
                .filter(|&dir| map.wall(cell, dir) != Wall::Closed)
                .map(|dir| cell.step(dir))
                .filter(|&next| next != target),
        );
    }
    true
}

/// The cost of a turn from heading `from` to `to`.
pub fn turn_cost(from: Dir, to: Dir) -> u32 {
    if from == to {
        0
    } else if from.opposite() == to {
        HALF_TURN_COST
    } else {
        QUARTER_TURN_COST
    }
}

/// The cost of driving `path` from heading `heading`: [`STEP_COST`] a step plus each turn's
/// [`turn_cost`].
pub fn cost(path: &[Cell], heading: Dir) -> u32 {
    let mut facing = heading;
    let mut total = 0;
    for pair in path.windows(2) {
        if let Some(dir) = pair[0].dir_to(pair[1]) {
            total += STEP_COST + turn_cost(facing, dir);
            facing = dir;
        }
    }
    total
}

/// A state of the search: a node of the grid and the heading the robot arrived with.
fn state_index(cell: Cell, dir: Dir) -> Option<usize> {
    node_index(cell).map(|node| node * 4 + dir.index())
}

/// Least costs from the robot's cell and heading to every node through known passages
/// (Dijkstra over cell × heading; the queue ordered by cost, then by insertion number, the
/// neighbours in N, E, S, W order).
pub(crate) struct Costs {
    from: Cell,
    cost: Vec<u32>,
    /// The state each state was reached from.
    parent: Vec<Option<(Cell, Dir)>>,
}

impl Costs {
    /// The least costs to every node.
    fn from(map: &GridMap, from: Cell, heading: Dir) -> Costs {
        Costs::search(map, from, heading, |_| false).0
    }

    /// The search from `from` (heading `heading`), stopped at the first state out of the queue
    /// whose cell is a `stop` (returned with it; `from` itself counts), else run to the end.
    pub(crate) fn search(
        map: &GridMap,
        from: Cell,
        heading: Dir,
        stop: impl Fn(Cell) -> bool,
    ) -> (Costs, Option<(Cell, Dir)>) {
        let states = (GRID_ROWS * GRID_COLS * 4) as usize;
        let mut costs = Costs {
            from,
            cost: vec![u32::MAX; states],
            parent: vec![None; states],
        };
        let Some(start) = state_index(from, heading) else {
            return (costs, None);
        };
        costs.cost[start] = 0;
        let mut queue = BinaryHeap::new();
        let mut inserted: u64 = 0;
        queue.push(Reverse((0, inserted, from, heading)));
        while let Some(Reverse((cost, _, cell, facing))) = queue.pop() {
            let Some(i) = state_index(cell, facing) else {
                continue;
            };
            if cost > costs.cost[i] {
                continue;
            }
            if stop(cell) {
                return (costs, Some((cell, facing)));
            }
            for dir in Dir::ALL {
                if !passable(map, cell, dir, UnknownAs::Closed) {
                    continue;
                }
                let next = cell.step(dir);
                let Some(j) = state_index(next, dir) else {
                    continue;
                };
                let next_cost = cost + STEP_COST + turn_cost(facing, dir);
                if next_cost < costs.cost[j] {
                    costs.cost[j] = next_cost;
                    costs.parent[j] = Some((cell, facing));
                    inserted += 1;
                    queue.push(Reverse((next_cost, inserted, next, dir)));
                }
            }
        }
        (costs, None)
    }

    /// The path of the search's parents back from state (`cell`, `dir`), in driving order.
    pub(crate) fn path_back(&self, cell: Cell, dir: Dir) -> Vec<Cell> {
        let mut path = vec![cell];
        let mut at = state_index(cell, dir);
        while let Some((prev, facing)) = at.and_then(|i| self.parent[i]) {
            path.push(prev);
            at = state_index(prev, facing);
        }
        path.reverse();
        path
    }

    /// The arrival heading of the least cost to `cell` (the first in N, E, S, W order on a tie).
    fn best(&self, cell: Cell) -> Option<(u32, Dir)> {
        Dir::ALL
            .into_iter()
            .filter_map(|dir| {
                let cost = self.cost[state_index(cell, dir)?];
                (cost != u32::MAX).then_some((cost, dir))
            })
            .min_by_key(|&(cost, dir)| (cost, dir.index()))
    }

    /// The least cost to `cell`, `None` when it cannot be reached (0 for the robot's cell).
    fn to(&self, cell: Cell) -> Option<u32> {
        if cell == self.from {
            return Some(0);
        }
        self.best(cell).map(|(cost, _)| cost)
    }

    /// The least-cost path to `cell`; just the robot's cell when it cannot be reached.
    fn path_to(&self, cell: Cell) -> Vec<Cell> {
        let Some((_, dir)) = self.best(cell).filter(|_| cell != self.from) else {
            return vec![self.from];
        };
        self.path_back(cell, dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::test_maps::corridor;

    #[test]
    fn turns_cost_more_than_a_step_straight_on() {
        assert_eq!(turn_cost(Dir::East, Dir::East), 0);
        assert_eq!(turn_cost(Dir::East, Dir::North), QUARTER_TURN_COST);
        assert_eq!(turn_cost(Dir::East, Dir::West), HALF_TURN_COST);
        let path = [Cell::START, Cell::new(0, 1), Cell::new(1, 1)];
        assert_eq!(cost(&path, Dir::East), 2 * STEP_COST + QUARTER_TURN_COST);
        assert_eq!(
            cost(&path, Dir::West),
            2 * STEP_COST + HALF_TURN_COST + QUARTER_TURN_COST
        );
    }

    #[test]
    fn the_target_behind_the_robot_loses_to_one_ahead_at_the_same_distance() {
        // A corridor (0, −2)..=(0, 2), every cell known but the two ends' far walls: both ends
        // are targets, two steps away; facing East, the East end costs no turn.
        let mut map = GridMap::new();
        for col in -2..=2 {
            let cell = Cell::new(0, col);
            map.observe(cell, Dir::North, Wall::Closed);
            map.observe(cell, Dir::South, Wall::Closed);
            if col < 2 {
                map.observe(cell, Dir::East, Wall::Open);
            }
        }
        let mut survey = Survey::new();
        let d = survey.decide(&map, Cell::START, Dir::East);
        assert_eq!(d.state, State::Exploring);
        assert_eq!(d.path, vec![Cell::START, Cell::new(0, 1), Cell::new(0, 2)]);
        let d = survey.decide(&map, Cell::START, Dir::West);
        assert_eq!(
            d.path,
            vec![Cell::START, Cell::new(0, -1), Cell::new(0, -2)]
        );
        assert!(d.leds.is_empty());
        assert!(!Survey::is_complete(&map));
    }

    #[test]
    fn a_complete_map_lights_end_led_where_the_robot_is_once() {
        let map = corridor(0..=3);
        assert!(Survey::is_complete(&map));
        let mut survey = Survey::new();
        let d = survey.decide(&map, Cell::new(0, 3), Dir::East);
        assert_eq!((d.state, d.path), (State::Done, vec![Cell::new(0, 3)]));
        assert_eq!(
            d.leds,
            vec![LedChange {
                led: Led::End,
                on: true
            }]
        );
        let d = survey.decide(&map, Cell::new(0, 3), Dir::East);
        assert_eq!(d.state, State::Done);
        assert!(d.leds.is_empty(), "EndLed switched once");
    }

    #[test]
    fn a_side_that_stays_unknown_is_given_up_once_asked_about_there() {
        // Two dead ends, (0, 3) East and (0, −1) West of the start, each with its North side
        // unknown: the two targets.
        let mut map = GridMap::new();
        for col in -1..=3 {
            let cell = Cell::new(0, col);
            map.observe(cell, Dir::South, Wall::Closed);
            if col < 3 {
                map.observe(cell, Dir::East, Wall::Open);
            }
            if (0..3).contains(&col) {
                map.observe(cell, Dir::North, Wall::Closed);
            }
        }
        map.observe(Cell::new(0, 3), Dir::East, Wall::Closed);
        map.observe(Cell::new(0, -1), Dir::West, Wall::Closed);
        let (east, west) = (Cell::new(0, 3), Cell::new(0, -1));
        let mut survey = Survey::new();
        let d = survey.decide(&map, Cell::START, Dir::West);
        assert_eq!(d.path, vec![Cell::START, west]);
        // At (0, −1) with its North still unknown: given up, on to the other one.
        let d = survey.decide(&map, west, Dir::West);
        assert_eq!(d.path.last(), Some(&east));
        assert_eq!(d.path.len(), 5);
        // And that one too: nothing left, EndLed there.
        let d = survey.decide(&map, east, Dir::East);
        assert_eq!((d.state, &d.path), (State::Done, &vec![east]), "{d:?}");
    }

    #[test]
    fn a_sole_entrance_wins_over_a_target_a_step_nearer() {
        // The corridor (0, −1)..=(0, 1), and (1, 0)–(1, 1) North of it, joined at (0, 0); every
        // wall known but two. (0, 1)'s North, shared with the known-free (1, 1): not a sole
        // entrance, 14 away facing East. (0, −1)'s West, behind which (0, −2) is walled in on
        // its other three sides: a sole entrance, 12 + 14 = 26 away.
        let mut map = GridMap::new();
        let mut wall = |row: i32, col: i32, dirs: &[Dir], state: Wall| {
            for &dir in dirs {
                map.observe(Cell::new(row, col), dir, state);
            }
        };
        use Dir::{East, North, South, West};
        wall(0, -1, &[North, South], Wall::Closed);
        wall(0, -1, &[East], Wall::Open);
        wall(0, 0, &[South], Wall::Closed);
        wall(0, 0, &[North, East], Wall::Open);
        wall(0, 1, &[East, South], Wall::Closed);
        wall(1, 0, &[West, North], Wall::Closed);
        wall(1, 0, &[East], Wall::Open);
        wall(1, 1, &[North, East], Wall::Closed);
        wall(0, -2, &[North, West, South], Wall::Closed);
        let (west, east, north_east) = (Cell::new(0, -1), Cell::new(0, 1), Cell::new(1, 1));
        assert!(sole_entrance(&map, west));
        assert!(!sole_entrance(&map, east));
        assert!(!sole_entrance(&map, north_east));
        assert!(!sole_entrance(&map, Cell::START), "no Unknown side");
        let d = Survey::new().decide(&map, Cell::START, Dir::East);
        assert_eq!(d.path, vec![Cell::START, west]);
        // With the pocket mapped, the nearest again.
        map.observe(Cell::new(0, -2), East, Wall::Closed);
        let d = Survey::new().decide(&map, west, Dir::West);
        assert_eq!(d.path, vec![west, Cell::START, east]);
    }
}
