//! The mission: the design's four states (exploring; exploring after the token; returning to the
//! token; returning home) plus `Done`, and the decision the control layer asks for whenever the
//! robot is at a cell centre (or has just observed new walls).
//!
//! # The decision ([`Mission::decide`])
//!
//! Input: the map, the robot's cell and heading, whether the ground sensor sees the token now.
//! Output ([`Decision`]): the state, the next path and the LED changes. The path starts at the
//! robot's cell (a path of one cell means "stay here and ask again next cycle"); it may hold
//! several cells, through known passages only, so the controller can run straight on without
//! stopping. `decide` reads the map and changes only the mission itself: it is deterministic, does
//! no I/O, and two missions fed the same inputs decide the same.
//!
//! # States
//!
//! * **Exploring** (no token yet): enter a neighbour behind an Open wall that is unvisited or not
//!   fully known ([`GridMap::unknown_neighbours`]), the first in N, E, S, W order (the seed's
//!   order; [`ExploreOrder::StraightFirst`] tries the heading first). Else the shortest
//!   known-passage path to the nearest such cell ([`nearest_where`]; ties by the N, E, S, W
//!   order of the first step). Unvisited cells count even when all their walls are known, since
//!   the token may be there. [`ExploreOrder::LeastExpectedMoves`] chooses instead by
//!   [`next_target_for_return`] (closed pockets first, then shortcuts home the proof would
//!   need, then away from the start). Nothing left and no token, which cannot be (the token is
//!   reachable): a wall is mapped wrong, and the robot goes to look again at the one likeliest
//!   wrong on the way to a cell not entered ([`Doubts`], [`Decision::doubt`]); with nothing left
//!   to doubt either, it returns home and finishes.
//! * **ExploringAfterToken**: while [`prove`] does not hold, go to the after-token target
//!   ([`after_token_target_with`](crate::plan::after_token_target_with): lowest f, then the
//!   [`MissionOptions::target_order`] tie-break). As soon as the proof holds, the proven path is
//!   kept and exploration stops: nothing more is explored even if unknown walls remain.
//! * **ReturningToToken**: the shortest known path to the token.
//! * **ReturningHome**: along the proven path, token → start. Should the robot be off that path
//!   (a controller's detour), or a wall ahead on it be Closed now (bumped into, or read Closed by
//!   a majority since the proof), the shortest known path home from the robot's cell is taken
//!   instead. Should the map hold no way home at all (a wall mapped Closed wrongly: a collision
//!   the estimate put at the wrong wall, or readings taken with the pose out), the robot goes to
//!   look again at the wall likeliest wrong ([`doubted_path`], [`Decision::doubt`]): its
//!   readings there either open it, or add to its Closed lead until another wall is likelier.
//! * **Done**: at the start with EndLed on; the path is the robot's cell.
//!
//! # LEDs (`protocol.md` §4.1 and `physics.md` §13, competitive scoring)
//!
//! * VisitingLed on when the token is first seen, and the decision is to **stay** one cycle in
//!   the token cell, so the simulator registers the visit before anything else happens. It is
//!   turned off by the first decision that leaves the token cell (mode 0 adds a penalty for every
//!   cycle it is on outside a target). If the token was learnt from the map without the robot
//!   being there, the visit is made when the robot arrives.
//! * ReturningLed on in the token cell as the return starts (the simulator accepts it only on a
//!   target with every target visited); it stays on.
//! * EndLed on at the start cell, at the end (state Done).
//!
//! # Example
//!
//! ```
//! use ciberpath_agent::map::{Cell, Dir, GridMap, Wall};
//! use ciberpath_agent::mission::{Led, LedChange, Mission, State};
//!
//! // A dead-end corridor of two cells: the start, and the token East of it.
//! let token = Cell::new(0, 1);
//! let mut map = GridMap::new();
//! for cell in [Cell::START, token] {
//!     for dir in Dir::ALL {
//!         let open = (cell, dir) == (Cell::START, Dir::East) || (cell, dir) == (token, Dir::West);
//!         map.observe(cell, dir, if open { Wall::Open } else { Wall::Closed });
//!     }
//! }
//! let mut mission = Mission::default();
//! // At the start: explore East.
//! let d = mission.decide(&map, Cell::START, Dir::East, false);
//! assert_eq!((d.state, d.path), (State::Exploring, vec![Cell::START, token]));
//! // In the token cell: VisitingLed on, stay one cycle.
//! map.mark_visited(token);
//! map.set_token(token);
//! let d = mission.decide(&map, token, Dir::East, true);
//! assert_eq!(d.leds, vec![LedChange { led: Led::Visiting, on: true }]);
//! // Everything is known, so the path is proven at once: ReturningLed on and home.
//! let d = mission.decide(&map, token, Dir::East, true);
//! assert_eq!((d.state, d.path), (State::ReturningHome, vec![token, Cell::START]));
//! // At home: EndLed.
//! let d = mission.decide(&map, Cell::START, Dir::West, false);
//! assert_eq!(d.state, State::Done);
//! assert_eq!(d.leds, vec![LedChange { led: Led::End, on: true }]);
//! ```
use crate::map::{Cell, Dir, GridMap};
use crate::plan::proof::target_while_unproven;
use crate::plan::{
    astar, doubted_path, nearest_where, next_target_for_return, passable, prove, straighten,
    straightest, Doubts, ProofStatus, TargetOrder, UnknownAs,
};

/// The mission states of the design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum State {
    /// Looking for the token.
    Exploring,
    /// Token found; exploring until the shortest token–start path is proven.
    ExploringAfterToken,
    /// Path proven (or nothing left to learn); going back to the token.
    ReturningToToken,
    /// Following the proven path home.
    ReturningHome,
    /// At home, EndLed on.
    Done,
}

/// The three LEDs of a CiberRato robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Led {
    /// `VisitingLed`: this target was visited.
    Visiting,
    /// `ReturningLed`: the return starts here.
    Returning,
    /// `EndLed`: finished.
    End,
}

/// One LED switched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct LedChange {
    /// Which LED.
    pub led: Led,
    /// On (`true`) or off.
    pub on: bool,
}

/// The LED states the mission has asked for so far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Leds {
    /// `VisitingLed`.
    pub visiting: bool,
    /// `ReturningLed`.
    pub returning: bool,
    /// `EndLed`.
    pub end: bool,
}

/// The order in which unknown neighbours are tried while exploring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum ExploreOrder {
    /// North, East, South, West: the seed's order.
    #[default]
    NorthEastSouthWest,
    /// The neighbour straight ahead first (no turn), then North, East, South, West.
    StraightFirst,
    /// The target that minimises the expected moves until the token is found, counting the
    /// proof of the way home after it ([`crate::plan::frontier::next_target_for_return`]),
    /// instead of the first unknown neighbour or the nearest one.
    LeastExpectedMoves,
}

/// Mission settings. Defaults: the seed's N, E, S, W exploration order, and the after-token
/// tie-break [`TargetOrder::NearestToRobot`] (see [`crate::plan::proof`] for why it is preferred
/// over the seed's [`TargetOrder::LowestH`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct MissionOptions {
    /// Neighbour order while exploring before the token.
    pub explore_order: ExploreOrder,
    /// Tie-break after `f` when choosing where to explore after the token.
    pub target_order: TargetOrder,
}

/// What to do next.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Decision {
    /// The state after this decision.
    pub state: State,
    /// From the robot's cell on, through known passages; one cell = stay.
    pub path: Vec<Cell>,
    /// LEDs to switch now, in order.
    pub leds: Vec<LedChange>,
    /// When the map holds what cannot be, no way home from the robot's cell (the robot came from
    /// the start; [`doubted_path`]) or no cell left to find a missing target in ([`Doubts`]):
    /// the wall mapped Closed (or still Unknown) likeliest wrong, to look at again from its
    /// cell, where `path` ends.
    pub doubt: Option<(Cell, Dir)>,
}

/// The mission's memory: state, token, the kept return path, the LEDs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Mission {
    options: MissionOptions,
    state: State,
    token: Option<Cell>,
    /// Whether VisitingLed has been on in the token cell.
    visit_registered: bool,
    home_path: Vec<Cell>,
    leds: Leds,
    /// The walls doubted before the token.
    doubts: Doubts,
}

impl Default for Mission {
    fn default() -> Self {
        Mission::new(MissionOptions::default())
    }
}

impl Mission {
    /// A mission at its beginning: exploring, LEDs off.
    pub fn new(options: MissionOptions) -> Mission {
        Mission {
            options,
            state: State::Exploring,
            token: None,
            visit_registered: false,
            home_path: Vec::new(),
            leds: Leds::default(),
            doubts: Doubts::new(),
        }
    }

    /// The current state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The token cell, once found.
    pub fn token(&self) -> Option<Cell> {
        self.token
    }

    /// The LED states asked for so far.
    pub fn leds(&self) -> Leds {
        self.leds
    }

    /// The return path kept (token → start), empty until the return is decided. When proven, it
    /// is a shortest token–start path through Open walls.
    pub fn return_path(&self) -> &[Cell] {
        &self.home_path
    }

    /// Decides the next path and LED changes. See the module documentation.
    pub fn decide(
        &mut self,
        map: &GridMap,
        robot: Cell,
        heading: Dir,
        token_seen: bool,
    ) -> Decision {
        let mut leds = Vec::new();
        if self.token.is_none() {
            self.token = if token_seen { Some(robot) } else { map.token() };
            if self.token.is_some() && self.state == State::Exploring {
                self.state = State::ExploringAfterToken;
            }
        }
        let mut doubt = None;
        let mut path = self.next_path(map, robot, heading, &mut leds, &mut doubt);
        if path.first() != Some(&robot) {
            path.insert(0, robot);
        }
        if self.leds.visiting && path.len() > 1 {
            self.switch(Led::Visiting, false, &mut leds);
        }
        Decision {
            state: self.state,
            path,
            leds,
            doubt,
        }
    }

    fn switch(&mut self, led: Led, on: bool, changes: &mut Vec<LedChange>) {
        let current = match led {
            Led::Visiting => &mut self.leds.visiting,
            Led::Returning => &mut self.leds.returning,
            Led::End => &mut self.leds.end,
        };
        if *current != on {
            *current = on;
            changes.push(LedChange { led, on });
        }
    }

    /// Runs the state machine until a state yields a path; `leds` gets the LED changes, `doubt`
    /// the wall of [`Decision::doubt`].
    fn next_path(
        &mut self,
        map: &GridMap,
        robot: Cell,
        heading: Dir,
        leds: &mut Vec<LedChange>,
        doubt: &mut Option<(Cell, Dir)>,
    ) -> Vec<Cell> {
        // Each state either answers or moves strictly forward (Exploring → … → Done), so this
        // ends within five rounds.
        loop {
            match self.state {
                State::Exploring => {
                    if let Some(path) = self.explore(map, robot, heading) {
                        return path;
                    }
                    // Explored everything reachable without finding the token, which cannot be
                    // (the token is reachable): a wall is mapped wrong. Look again at the one
                    // likeliest wrong on the way to a cell not entered.
                    if let Some((path, wall)) = self.doubts.towards_unentered(map, robot) {
                        *doubt = Some(wall);
                        return path;
                    }
                    // Nothing left to doubt either: go home.
                    self.home_path = known_path(map, robot, Cell::START);
                    self.state = State::ReturningHome;
                }
                State::ExploringAfterToken => {
                    let token = self.token.unwrap_or(robot);
                    if robot == token && !self.visit_registered {
                        self.visit_registered = true;
                        self.switch(Led::Visiting, true, leds);
                        return vec![robot];
                    }
                    match prove(map, token, Cell::START) {
                        ProofStatus::Proven { path } => {
                            self.home_path = path;
                            self.state = State::ReturningToToken;
                        }
                        ProofStatus::Unproven {
                            pessimistic_len, ..
                        } => {
                            let target = target_while_unproven(
                                map,
                                token,
                                Cell::START,
                                robot,
                                pessimistic_len,
                                self.options.target_order,
                            );
                            if let Some(path) =
                                target.and_then(|t| straightest(map, robot, t, UnknownAs::Closed))
                            {
                                return path;
                            }
                            // Nothing reachable can improve the known path: keep it.
                            self.home_path = known_path(map, token, Cell::START);
                            self.state = State::ReturningToToken;
                        }
                        ProofStatus::NoPath => {
                            self.home_path = known_path(map, token, Cell::START);
                            self.state = State::ReturningToToken;
                        }
                    }
                }
                State::ReturningToToken => {
                    let token = self.token.unwrap_or(robot);
                    if robot != token {
                        if let Some(path) = straightest(map, robot, token, UnknownAs::Closed) {
                            return path;
                        }
                        // The token cannot be reached any more: go home from here.
                        self.home_path = known_path(map, robot, Cell::START);
                    } else if !self.visit_registered {
                        self.visit_registered = true;
                        self.switch(Led::Visiting, true, leds);
                        return vec![robot];
                    } else {
                        self.switch(Led::Returning, true, leds);
                    }
                    self.state = State::ReturningHome;
                }
                State::ReturningHome => {
                    if robot == Cell::START {
                        self.switch(Led::End, true, leds);
                        self.state = State::Done;
                        continue;
                    }
                    if let Some(i) = self.home_path.iter().position(|&c| c == robot) {
                        let rest = &self.home_path[i..];
                        if rest.last() == Some(&Cell::START) && open_along(map, rest) {
                            return rest.to_vec();
                        }
                    }
                    if let Some(path) = astar(map, robot, Cell::START, UnknownAs::Closed) {
                        self.home_path = path;
                        return self.home_path.clone();
                    }
                    // No way home on the map, yet the robot came from the start: a wall is
                    // mapped wrong. Go and look again at the likeliest one (the return path
                    // kept is the last one known).
                    if let Some((path, wall)) = doubted_path(map, robot, Cell::START) {
                        *doubt = Some(wall);
                        return path;
                    }
                    return vec![robot];
                }
                State::Done => return vec![robot],
            }
        }
    }

    /// The exploration step before the token, or `None` when nothing is left to explore.
    fn explore(&self, map: &GridMap, robot: Cell, heading: Dir) -> Option<Vec<Cell>> {
        if self.options.explore_order == ExploreOrder::LeastExpectedMoves {
            return next_target_for_return(map, robot);
        }
        let neighbours = map.unknown_neighbours(robot);
        let first = match self.options.explore_order {
            ExploreOrder::StraightFirst if neighbours.contains(&heading) => Some(heading),
            _ => neighbours.first().copied(),
        };
        if let Some(dir) = first {
            return Some(vec![robot, robot.step(dir)]);
        }
        let path = nearest_where(map, robot, |cell| {
            cell != robot
                && map.is_possible(cell)
                && (!map.is_visited(cell) || map.has_unknown_side(cell))
        })?;
        Some(straighten(map, path))
    }
}

/// Whether every step of `path` goes through a wall the map holds Open.
fn open_along(map: &GridMap, path: &[Cell]) -> bool {
    path.windows(2).all(|step| {
        step[0]
            .dir_to(step[1])
            .is_some_and(|dir| passable(map, step[0], dir, UnknownAs::Closed))
    })
}

/// The shortest known-passage path, or just `from` when there is none.
fn known_path(map: &GridMap, from: Cell, to: Cell) -> Vec<Cell> {
    astar(map, from, to, UnknownAs::Closed).unwrap_or_else(|| vec![from])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Wall;

    use crate::map::test_maps::{corridor, two_rows};

    /// The passages of [`two_rows`] in two tests: row 0 and row 1 each a corridor, joined at
    /// both ends.
    const TWO_ROWS_OPEN: [(Cell, Dir); 6] = [
        (Cell::START, Dir::East),
        (Cell::new(0, 1), Dir::East),
        (Cell::START, Dir::North),
        (Cell::new(1, 0), Dir::East),
        (Cell::new(1, 1), Dir::East),
        (Cell::new(0, 2), Dir::North),
    ];

    fn on(led: Led) -> LedChange {
        LedChange { led, on: true }
    }

    #[test]
    fn exploration_takes_unknown_neighbours_north_east_south_west() {
        let mut map = GridMap::new();
        for dir in Dir::ALL {
            map.observe(Cell::START, dir, Wall::Open);
        }
        let mut mission = Mission::default();
        let d = mission.decide(&map, Cell::START, Dir::East, false);
        assert_eq!(d.state, State::Exploring);
        assert_eq!(d.path, vec![Cell::START, Cell::new(1, 0)]);
        // Straight first prefers the heading (East) over North.
        let mut straight = Mission::new(MissionOptions {
            explore_order: ExploreOrder::StraightFirst,
            ..MissionOptions::default()
        });
        let d = straight.decide(&map, Cell::START, Dir::East, false);
        assert_eq!(d.path, vec![Cell::START, Cell::new(0, 1)]);
        let d = straight.decide(&map, Cell::START, Dir::South, false);
        assert_eq!(d.path, vec![Cell::START, Cell::new(-1, 0)]);
    }

    #[test]
    fn the_nearest_unexplored_cell_is_reached_by_a_multi_cell_path() {
        // (0,-1)..=(0,1) visited and fully known, open to the East into the unvisited (0,2).
        let mut map = GridMap::new();
        for col in -1..=1 {
            let cell = Cell::new(0, col);
            map.mark_visited(cell);
            map.observe(cell, Dir::North, Wall::Closed);
            map.observe(cell, Dir::South, Wall::Closed);
            map.observe(cell, Dir::East, Wall::Open);
        }
        map.observe(Cell::new(0, -1), Dir::West, Wall::Closed);
        let far = Cell::new(0, 2);
        assert!(map.unknown_neighbours(Cell::new(0, -1)).is_empty());
        let d = Mission::default().decide(&map, Cell::new(0, -1), Dir::West, false);
        assert_eq!(d.state, State::Exploring);
        assert_eq!(
            d.path,
            vec![Cell::new(0, -1), Cell::START, Cell::new(0, 1), far]
        );
    }

    #[test]
    fn finding_the_token_lights_visiting_and_stays_one_cycle() {
        let map = corridor(0..=3);
        let token = Cell::new(0, 3);
        let mut mission = Mission::default();
        let d = mission.decide(&map, token, Dir::East, true);
        assert_eq!(d.state, State::ExploringAfterToken);
        assert_eq!(d.path, vec![token]);
        assert_eq!(d.leds, vec![on(Led::Visiting)]);
        // The map is fully known: proven at once, no exploration; the return starts here.
        let d = mission.decide(&map, token, Dir::East, true);
        assert_eq!(d.state, State::ReturningHome);
        assert_eq!(
            d.path,
            vec![token, Cell::new(0, 2), Cell::new(0, 1), Cell::START]
        );
        assert_eq!(
            d.leds,
            vec![
                on(Led::Returning),
                LedChange {
                    led: Led::Visiting,
                    on: false
                }
            ]
        );
        assert_eq!(mission.return_path(), &d.path[..]);
        // On the way: the rest of the same path, no LED change.
        let d = mission.decide(&map, Cell::new(0, 1), Dir::West, false);
        assert_eq!(d.path, vec![Cell::new(0, 1), Cell::START]);
        assert!(d.leds.is_empty());
        // Home: EndLed, Done, and Done stays Done.
        let d = mission.decide(&map, Cell::START, Dir::West, false);
        assert_eq!((d.state, d.path.clone()), (State::Done, vec![Cell::START]));
        assert_eq!(d.leds, vec![on(Led::End)]);
        let d = mission.decide(&map, Cell::START, Dir::West, false);
        assert_eq!(d.state, State::Done);
        assert!(d.leds.is_empty());
        assert_eq!(
            mission.leds(),
            Leds {
                visiting: false,
                returning: true,
                end: true
            }
        );
    }

    #[test]
    fn a_fully_known_map_is_not_explored_further_after_the_token() {
        // Token found, then the robot is elsewhere with everything known: back to the token.
        let map = corridor(-2..=3);
        let token = Cell::new(0, -2);
        let mut mission = Mission::default();
        mission.decide(&map, token, Dir::West, true);
        let d = mission.decide(&map, Cell::new(0, 2), Dir::East, false);
        assert_eq!(d.state, State::ReturningToToken);
        assert_eq!(d.path.last(), Some(&token));
        assert_eq!(d.path.len(), 5);
        assert_eq!(
            d.leds,
            vec![LedChange {
                led: Led::Visiting,
                on: false
            }]
        );
    }

    #[test]
    fn a_token_learnt_from_the_map_is_visited_on_arrival() {
        let mut map = corridor(0..=2);
        let token = Cell::new(0, 2);
        map.set_token(token);
        let mut mission = Mission::default();
        let d = mission.decide(&map, Cell::START, Dir::East, false);
        assert_eq!(d.state, State::ReturningToToken);
        assert_eq!(d.path.last(), Some(&token));
        assert!(d.leds.is_empty());
        let d = mission.decide(&map, token, Dir::East, true);
        assert_eq!(
            (d.path.clone(), d.leds.clone()),
            (vec![token], vec![on(Led::Visiting)])
        );
        let d = mission.decide(&map, token, Dir::East, true);
        assert_eq!(d.state, State::ReturningHome);
        assert_eq!(d.leds[0], on(Led::Returning));
    }

    #[test]
    fn the_token_at_the_start_finishes_at_once() {
        let map = corridor(0..=2);
        let mut mission = Mission::default();
        let d = mission.decide(&map, Cell::START, Dir::East, true);
        assert_eq!(d.leds, vec![on(Led::Visiting)]);
        let d = mission.decide(&map, Cell::START, Dir::East, true);
        assert_eq!(d.state, State::Done);
        assert_eq!(d.leds, vec![on(Led::Returning), on(Led::End)]);
        assert_eq!(mission.return_path(), &[Cell::START]);
    }

    #[test]
    fn a_wall_found_closed_on_the_way_home_replans_it() {
        // Two rows of three cells, every wall known: the token at (0, 2), home along row 0 (2
        // steps) or round by row 1 (4).
        let mut map = two_rows(&TWO_ROWS_OPEN);
        let token = Cell::new(0, 2);
        let mut mission = Mission::default();
        mission.decide(&map, token, Dir::East, true);
        let d = mission.decide(&map, token, Dir::East, true);
        assert_eq!(d.state, State::ReturningHome);
        assert_eq!(d.path, vec![token, Cell::new(0, 1), Cell::START]);
        // In (0, 1), a bump into the wall West: its majority turns Closed, and the way home goes
        // back through the token's cell and round.
        let middle = Cell::new(0, 1);
        for _ in 0..4 {
            map.observe(middle, Dir::West, Wall::Closed);
        }
        assert!(map.resolve_by_majority(middle, Dir::West).is_some());
        let d = mission.decide(&map, middle, Dir::West, false);
        let round = [
            middle,
            token,
            Cell::new(1, 2),
            Cell::new(1, 1),
            Cell::new(1, 0),
            Cell::START,
        ];
        assert_eq!(d.path, round);
        assert_eq!(mission.return_path(), &round);
    }

    #[test]
    fn with_no_way_home_on_the_map_the_robot_goes_to_look_again_at_the_likeliest_wrong_wall() {
        // Two rows of three cells; the token at (0, 2), home along row 0 or round by row 1. Both
        // ways end up mapped Closed (each wall seen Open twice, once from each side): West of
        // (0, 1) by readings 5 Closed (a lead of 3), East of (1, 1) by 3 (a lead of 1).
        let mut map = two_rows(&TWO_ROWS_OPEN);
        let token = Cell::new(0, 2);
        let mut mission = Mission::default();
        mission.decide(&map, token, Dir::East, true);
        let d = mission.decide(&map, token, Dir::East, true);
        assert_eq!((d.state, d.doubt), (State::ReturningHome, None));
        let proven = d.path;
        let middle = Cell::new(0, 1);
        for _ in 0..5 {
            map.observe(middle, Dir::West, Wall::Closed);
        }
        assert!(map.resolve_by_majority(middle, Dir::West).is_some());
        let top = Cell::new(1, 2);
        for _ in 0..3 {
            map.observe(top, Dir::West, Wall::Closed);
        }
        assert!(map.resolve_by_majority(top, Dir::West).is_some());
        // From (0, 1): back through the token's cell to (1, 2), whose West wall is doubted.
        let d = mission.decide(&map, middle, Dir::West, false);
        assert_eq!(d.state, State::ReturningHome);
        assert_eq!(d.path, vec![middle, token, top]);
        assert_eq!(d.doubt, Some((top, Dir::West)));
        assert_eq!(
            mission.return_path(),
            proven.as_slice(),
            "the last way known is kept"
        );
        // There, the robot stays (the decision stage stops it facing the wall) ...
        let d = mission.decide(&map, top, Dir::North, false);
        assert_eq!((d.path, d.doubt), (vec![top], Some((top, Dir::West))));
        // ... until its readings open the wall again: then home that way, nothing doubted.
        for _ in 0..2 {
            map.observe(top, Dir::West, Wall::Open);
        }
        assert!(map.resolve_by_majority(top, Dir::West).is_some());
        let d = mission.decide(&map, top, Dir::West, false);
        assert_eq!(d.doubt, None);
        assert_eq!(d.path.first(), Some(&top));
        assert_eq!(d.path.last(), Some(&Cell::START));
        assert_eq!(d.path.len(), 4);
    }

    #[test]
    fn a_kept_return_path_that_does_not_reach_home_is_not_followed() {
        // Proven with no way home (the token walled in): the kept path is the token's cell alone,
        // which must not hold the robot there once a way is mapped.
        let mut map = corridor(0..=2);
        let token = Cell::new(0, 2);
        map.read(
            crate::map::WallReading {
                cell: token,
                dir: Dir::West,
                wall: Wall::Closed,
            },
            3,
        );
        assert_eq!(map.wall(token, Dir::West), Wall::Closed);
        let mut mission = Mission::default();
        mission.decide(&map, token, Dir::East, true);
        let d = mission.decide(&map, token, Dir::East, true);
        assert_eq!(d.state, State::ReturningHome);
        assert_eq!(mission.return_path(), &[token]);
        assert_eq!(d.doubt, Some((token, Dir::West)));
        map.read(
            crate::map::WallReading {
                cell: token,
                dir: Dir::West,
                wall: Wall::Open,
            },
            3,
        );
        let d = mission.decide(&map, token, Dir::West, false);
        assert_eq!(d.path, vec![token, Cell::new(0, 1), Cell::START]);
    }

    #[test]
    fn no_token_where_the_map_lets_the_robot_doubts_a_wall_and_with_every_cell_entered_ends_home() {
        // The corridor (0, 0)..=(0, 2) explored, every wall read once: the token must be behind
        // a wall mapped wrong. All read once, the doubt goes to the nearest by the N, E, S, W
        // order: North of the robot's cell.
        let mut map = corridor(0..=2);
        let mut mission = Mission::default();
        let end = Cell::new(0, 2);
        let d = mission.decide(&map, end, Dir::East, false);
        assert_eq!(d.state, State::Exploring);
        assert_eq!((d.path, d.doubt), (vec![end], Some((end, Dir::North))));
        // Every possible cell entered (and none the token): nothing to doubt; home.
        let cells: Vec<Cell> = map.cells().collect();
        for cell in cells {
            map.mark_visited(cell);
        }
        let d = mission.decide(&map, end, Dir::East, false);
        assert_eq!(d.state, State::ReturningHome);
        assert_eq!(d.doubt, None);
        assert_eq!(d.path.last(), Some(&Cell::START));
        let d = mission.decide(&map, Cell::START, Dir::West, false);
        assert_eq!(d.state, State::Done);
        assert_eq!(d.leds, vec![on(Led::End)]);
    }
}
