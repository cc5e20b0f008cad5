//! The mission of the rmi-2122 planning challenges (`protocol.md` §4.4, §4.5): find every
//! target, explore until the closed tour through them is proven shortest ([`crate::tour`]), go
//! back to the start and light EndLed there; the tour is the `.path` file. C3 ([`Planning::touring`])
//! maps only what the tour needs; C4 and C5 ([`Planning::surveying`]) also map every reachable
//! cell, as C2 does, by wrapping its mapping mission ([`Survey`]), since their `.map` is scored
//! too. The mission only reads the map and the targets seen: how the robot knows where it is
//! (GPS, compass, beacons) is the estimate stage's business, not the mission's.
//!
//! # The targets
//!
//! The Reply's `NBeacons` says how many there are (ids 0..n−1); the ground sensor gives the id
//! of the target the robot is in ([`Planning::saw_target`]). A target is seen only by entering
//! its cell (the sensor reads it within 0.5 of its centre, `physics.md` §7), so while one is
//! missing, the known-free cells not yet visited are worth entering; walls are learnt from a
//! distance (perception reads the 3 × 3 cells around the robot), so no cell needs entering for
//! its walls alone.
//!
//! # The decision ([`Planning::decide`])
//!
//! * **Exploring.** The *goals*, the cells worth going to (never the robot's own nor one given
//!   up on, as in [`Survey`]: a cell where the mission is asked while a side is still Unknown,
//!   after the decision stage has looked at it):
//!   * while a target is missing: the known-free cells not visited, and (C3) the known-free
//!     cells with an Unknown side, through which the maze grows. At C3 the Pathfinder's search
//!     for its token chooses among them ([`next_target`]: an unknown neighbour first, closed
//!     pockets first, away from the start, as a depth-first search; else the nearest), unless it
//!     leads to a cell given up on: over the official C3 lab and 30 generated C3 labs it takes
//!     1860 and a median of 1951 cycles where the least [`cost`] alone takes 2395 and 2058,
//!     since the nearest goal often leaves a branch unfinished to come back to;
//!   * once every target is known (C4: and the survey is over): the known-free cells beside an
//!     Unknown wall of the optimistic tour (the shortest with unknown walls open), until it is
//!     as long as the pessimistic one — then the tour is proven ([`Planning::proven_tour`]).
//!
//!   The robot goes to the goal of least [`cost`] (cell steps and turns, as [`Survey`] weighs
//!   them; Dijkstra over cell × heading, ties by the queue's insertion order). At C4 the survey's
//!   own decision competes, the cheaper taken (the survey's on a tie). No goal left with a
//!   target missing, which cannot be: a wall is mapped wrong, and the robot goes to look again
//!   at the one likeliest wrong between it and a cell not entered ([`Doubts`]). No goal left
//!   otherwise, or nothing left to doubt: the tour is kept — proven, or the best known one when
//!   a target cannot be found or a wall cannot be told — and the robot returns home.
//! * **ReturningHome**: the least-cost known path to the start; with none on the map, the way to
//!   the wall likeliest mapped wrong, to look at it again ([`crate::plan::doubted_path`], as
//!   the Pathfinder mission does).
//! * **Done**: at the start, EndLed on; the path is the robot's cell.
//!
//! # The drive at C3 ([`touring_control`])
//!
//! While exploring, the robot decides at each cell once its walls are known, and the wall
//! across the end of the run is told only about 0.1 before the centre: every cell is a run to
//! a stop. With the GPS the pose is exact, so C3 brakes later for that stop
//! ([`TOURING_P_DELTA`]).
use std::collections::BTreeSet;

use crate::control::ControlParams;
use crate::map::{Cell, Dir, GridMap, Wall};
use crate::mission::{Decision, Led, LedChange, State};
use crate::plan::{doubted_path, next_target, Doubts, UnknownAs};
use crate::survey::{cost, Costs, Survey};
use crate::tour::{planning_map_text, shortest_tour, Tour};

/// P_Δ of the C3 controller ([`touring_control`]): the speed asked per unit of distance to a
/// stop, so braking starts 0.25 before it instead of 0.375. Over the official C3 lab (5 seeds)
/// and 50 generated labs × 3 seeds it saves 15 cycles (median, 1.0 %) and is faster on 133 of
/// the 150 generated runs, slower on none; 0.5 gains less, 0.7 no more, and 0.8 collides once.
pub const TOURING_P_DELTA: f64 = 0.6;

/// The controller of C3 ([`Planning::touring`]): `control` with [`TOURING_P_DELTA`]. Only with
/// the GPS: C4 and C5 keep theirs.
pub fn touring_control(control: ControlParams) -> ControlParams {
    ControlParams {
        p_delta: TOURING_P_DELTA,
        ..control
    }
}

/// The planning mission's memory: see the module documentation.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Planning {
    /// The mapping mission wrapped at C4 and C5.
    survey: Option<Survey>,
    /// Each target's cell by id, once seen.
    targets: Vec<Option<Cell>>,
    state: State,
    end_led: bool,
    /// Cells where a decision was asked while a side was Unknown.
    given_up: BTreeSet<Cell>,
    /// The tour kept for the return (proven, or the best known).
    tour: Option<Tour>,
    /// The walls doubted while a target is missing.
    doubts: Doubts,
}

impl Planning {
    /// C3: find the `targets` targets and prove the tour through them.
    pub fn touring(targets: usize) -> Planning {
        Planning {
            survey: None,
            targets: vec![None; targets.max(1)],
            state: State::Exploring,
            end_led: false,
            given_up: BTreeSet::new(),
            tour: None,
            doubts: Doubts::new(),
        }
    }

    /// C4 and C5: map every reachable cell ([`Survey`]) and find the `targets` targets.
    pub fn surveying(targets: usize) -> Planning {
        Planning {
            survey: Some(Survey::new()),
            ..Planning::touring(targets)
        }
    }

    /// The current state: [`State::Exploring`], [`State::ReturningHome`] or [`State::Done`].
    pub fn state(&self) -> State {
        self.state
    }

    /// Each target's cell by id, `None` while not seen.
    pub fn targets(&self) -> &[Option<Cell>] {
        &self.targets
    }

    /// The ground sensor read target `id` with the robot in `cell`. An id outside the Reply's
    /// count is ignored; the first cell seen for an id is kept.
    pub fn saw_target(&mut self, id: i32, cell: Cell) {
        let slot = usize::try_from(id)
            .ok()
            .and_then(|id| self.targets.get_mut(id));
        if let Some(slot @ None) = slot {
            *slot = Some(cell);
        }
    }

    /// Whether a target has not been seen yet.
    pub fn missing(&self) -> bool {
        self.targets.iter().any(Option::is_none)
    }

    /// The tour kept for the return, once decided.
    pub fn tour(&self) -> Option<&Tour> {
        self.tour.as_ref()
    }

    /// The tour proven shortest on `map`: every target known and the tour through known
    /// passages as long as the one with the unknown walls open (module documentation).
    pub fn proven_tour(&self, map: &GridMap) -> Option<Tour> {
        let targets: Vec<Cell> = self.targets.iter().copied().collect::<Option<_>>()?;
        let known = shortest_tour(map, &targets, UnknownAs::Closed)?;
        let bound = shortest_tour(map, &targets, UnknownAs::Open)?;
        (bound.length == known.length).then_some(known)
    }

    /// The best tour through known passages over the targets seen so far, in id order.
    fn known_tour(&self, map: &GridMap) -> Option<Tour> {
        let targets: Vec<Cell> = self.targets.iter().flatten().copied().collect();
        shortest_tour(map, &targets, UnknownAs::Closed)
    }

    /// The `.path` text: the kept tour's, else the best known one now (the start alone when
    /// there is none).
    pub fn path_text(&self, map: &GridMap) -> String {
        match self.tour.clone().or_else(|| self.known_tour(map)) {
            Some(tour) => tour.path_text(),
            None => crate::map::to_path_text(&[Cell::START]),
        }
    }

    /// The `.map` text in `planning.out`'s frame ([`planning_map_text`]).
    pub fn map_text(&self, map: &GridMap) -> String {
        planning_map_text(map, &self.targets)
    }

    /// The next path from the robot's cell (heading `heading`) and the LEDs to switch. See the
    /// module documentation.
    pub fn decide(&mut self, map: &GridMap, robot: Cell, heading: Dir) -> Decision {
        if map.has_unknown_side(robot) {
            self.given_up.insert(robot);
        }
        let mut path = vec![robot];
        let mut doubt = None;
        if self.state == State::Exploring {
            let explored = self.explore(map, robot, heading);
            // Nothing left to explore with a target missing, which cannot be (every target is
            // reachable): look again at the wall likeliest mapped wrong.
            let doubted = match explored {
                None if self.missing() => self.doubts.towards_unentered(map, robot),
                _ => None,
            };
            match (explored, doubted) {
                (Some(next), _) => path = next,
                (None, Some((towards, wall))) => (path, doubt) = (towards, Some(wall)),
                (None, None) => {
                    self.tour = self.proven_tour(map).or_else(|| self.known_tour(map));
                    self.state = State::ReturningHome;
                }
            }
        }
        if self.state == State::ReturningHome {
            if robot == Cell::START {
                self.state = State::Done;
            } else if let Some(home) = cheapest(map, robot, heading, |cell| cell == Cell::START) {
                path = home;
            } else if let Some((towards, wall)) = doubted_path(map, robot, Cell::START) {
                // No way home on the map, yet the robot came from the start: look again at the
                // wall likeliest mapped wrong.
                (path, doubt) = (towards, Some(wall));
            }
        }
        // EndLed once, as the robot is Done at the start.
        let light = self.state == State::Done && !std::mem::replace(&mut self.end_led, true);
        let end = LedChange {
            led: Led::End,
            on: true,
        };
        Decision {
            state: self.state,
            path,
            leds: if light { vec![end] } else { Vec::new() },
            doubt,
        }
    }

    /// The path to the next goal while exploring, `None` when there is none left.
    fn explore(&mut self, map: &GridMap, robot: Cell, heading: Dir) -> Option<Vec<Cell>> {
        let missing = self.missing();
        let surveyed = match &mut self.survey {
            Some(survey) if survey.state() == State::Exploring => {
                let decision = survey.decide(map, robot, heading);
                Some((decision.state == State::Exploring).then_some(decision.path))
            }
            _ => None,
        };
        let surveying = surveyed.is_some();
        let proof = if missing || surveying {
            BTreeSet::new()
        } else if self.proven_tour(map).is_some() {
            return None;
        } else {
            proof_goals(map, &self.targets)
        };
        let grows = self.survey.is_none();
        let given_up = &self.given_up;
        if missing && grows {
            let search = next_target(map, robot, heading)
                .filter(|path| path.last().is_some_and(|cell| !given_up.contains(cell)));
            if search.is_some() {
                return search;
            }
        }
        let goal = |cell: Cell| {
            cell != robot
                && !given_up.contains(&cell)
                && if missing {
                    map.is_known_free(cell)
                        && (!map.is_visited(cell) || (grows && map.has_unknown_side(cell)))
                } else {
                    proof.contains(&cell)
                }
        };
        let ours = cheapest(map, robot, heading, goal);
        match (surveyed.flatten(), ours) {
            (Some(survey), Some(ours)) if cost(&ours, heading) < cost(&survey, heading) => {
                Some(ours)
            }
            (Some(survey), _) => Some(survey),
            (None, ours) => ours,
        }
    }
}

/// The known-free cells beside an Unknown wall that the optimistic tour through the known
/// `targets` crosses (empty when a target is unknown or there is no such tour).
fn proof_goals(map: &GridMap, targets: &[Option<Cell>]) -> BTreeSet<Cell> {
    let Some(cells) = targets.iter().copied().collect::<Option<Vec<Cell>>>() else {
        return BTreeSet::new();
    };
    let Some(bound) = shortest_tour(map, &cells, UnknownAs::Open) else {
        return BTreeSet::new();
    };
    let mut goals = BTreeSet::new();
    for step in bound.cells.windows(2) {
        let unknown = step[0]
            .dir_to(step[1])
            .is_some_and(|dir| map.wall(step[0], dir) == Wall::Unknown);
        if unknown {
            goals.extend(step.iter().copied().filter(|&c| map.is_known_free(c)));
        }
    }
    goals
}

/// The least-cost path through known passages from `from` (heading `heading`) to the nearest
/// cell that is a `goal` by [`cost`]: the survey's Dijkstra over cell × heading, stopped at the
/// first goal out of the queue (ties by insertion order, neighbours in N, E, S, W order). `None`
/// when no goal can be reached; `from` itself counts only if it is a goal.
pub fn cheapest(
    map: &GridMap,
    from: Cell,
    heading: Dir,
    goal: impl Fn(Cell) -> bool,
) -> Option<Vec<Cell>> {
    let (costs, reached) = Costs::search(map, from, heading, goal);
    reached.map(|(cell, dir)| costs.path_back(cell, dir))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::test_maps::{corridor, read_closed_again};
    use crate::map::WallReading;

    #[test]
    fn targets_are_kept_by_id_and_foreign_ids_ignored() {
        let mut planning = Planning::touring(3);
        assert!(planning.missing());
        planning.saw_target(0, Cell::START);
        planning.saw_target(2, Cell::new(0, 2));
        planning.saw_target(2, Cell::new(0, 3));
        planning.saw_target(7, Cell::new(1, 1));
        planning.saw_target(-1, Cell::new(1, 1));
        assert_eq!(
            planning.targets(),
            &[Some(Cell::START), None, Some(Cell::new(0, 2))]
        );
        planning.saw_target(1, Cell::new(0, -1));
        assert!(!planning.missing());
    }

    #[test]
    fn the_cheapest_goal_is_ahead_and_unreachable_goals_give_none() {
        let map = corridor(-2..=2);
        let east = cheapest(&map, Cell::START, Dir::East, |c| c.col.abs() == 2);
        assert_eq!(
            east,
            Some(vec![Cell::START, Cell::new(0, 1), Cell::new(0, 2)])
        );
        let west = cheapest(&map, Cell::START, Dir::West, |c| c.col.abs() == 2);
        assert_eq!(west.and_then(|p| p.last().copied()), Some(Cell::new(0, -2)));
        assert_eq!(cheapest(&map, Cell::START, Dir::East, |c| c.row == 1), None);
        assert_eq!(
            cheapest(&map, Cell::START, Dir::East, |c| c == Cell::START),
            Some(vec![Cell::START])
        );
    }

    #[test]
    fn a_missing_target_is_looked_for_in_cells_not_entered_then_the_proven_tour_taken_home() {
        // The corridor (0, −2)..=(0, 2) known, only the start and (0, 1) entered.
        let mut map = GridMap::new();
        for col in -2..=2 {
            let cell = Cell::new(0, col);
            map.observe(cell, Dir::North, Wall::Closed);
            map.observe(cell, Dir::South, Wall::Closed);
            let east = if col < 2 { Wall::Open } else { Wall::Closed };
            map.observe(cell, Dir::East, east);
        }
        map.observe(Cell::new(0, -2), Dir::West, Wall::Closed);
        map.mark_visited(Cell::START);
        map.mark_visited(Cell::new(0, 1));
        let mut planning = Planning::touring(2);
        planning.saw_target(0, Cell::START);
        let d = planning.decide(&map, Cell::new(0, 1), Dir::East);
        assert_eq!(d.state, State::Exploring);
        assert_eq!(d.path, vec![Cell::new(0, 1), Cell::new(0, 2)]);
        // Target 1 is there: everything is known, so the tour is proven and the robot goes home.
        map.mark_visited(Cell::new(0, 2));
        planning.saw_target(1, Cell::new(0, 2));
        let d = planning.decide(&map, Cell::new(0, 2), Dir::East);
        assert_eq!(d.state, State::ReturningHome);
        assert_eq!(d.path.last(), Some(&Cell::START));
        let tour = planning.tour().expect("a tour kept");
        assert_eq!((tour.order.clone(), tour.length), (vec![0, 1, 0], 8));
        assert_eq!(planning.path_text(&map), "0 0\n2 0\n4 0\n2 0\n0 0\n");
        let d = planning.decide(&map, Cell::START, Dir::West);
        assert_eq!(d.state, State::Done);
        assert_eq!(
            d.leds,
            vec![LedChange {
                led: Led::End,
                on: true
            }]
        );
        assert!(planning
            .decide(&map, Cell::START, Dir::West)
            .leds
            .is_empty());
    }

    #[test]
    fn with_no_way_home_on_the_map_the_wall_likeliest_wrong_is_doubted() {
        // The corridor (0, 0)..=(0, 2), both targets found, then the wall West of (0, 1) mapped
        // Closed (readings taken with the pose out): the robot is to look at it again from (0, 1).
        let mut map = corridor(0..=2);
        let mut planning = Planning::touring(2);
        planning.saw_target(0, Cell::START);
        planning.saw_target(1, Cell::new(0, 2));
        let d = planning.decide(&map, Cell::new(0, 2), Dir::East);
        assert_eq!((d.state, d.doubt), (State::ReturningHome, None));
        let middle = Cell::new(0, 1);
        let bump = WallReading {
            cell: middle,
            dir: Dir::West,
            wall: Wall::Closed,
        };
        // Read Closed 3 times against once Open: a lead of 2, cheaper to doubt than the three
        // walls (each read Closed once) of the way round by row 1.
        map.read(bump, 3);
        let d = planning.decide(&map, Cell::new(0, 2), Dir::West);
        assert_eq!(d.path, vec![Cell::new(0, 2), middle]);
        assert_eq!(d.doubt, Some((middle, Dir::West)));
        map.read(
            WallReading {
                wall: Wall::Open,
                ..bump
            },
            3,
        );
        let d = planning.decide(&map, middle, Dir::West);
        assert_eq!((d.path, d.doubt), (vec![middle, Cell::START], None));
    }

    #[test]
    fn with_a_target_missing_and_nothing_left_to_explore_a_wall_is_doubted_before_home() {
        // The corridor (0, 0)..=(0, 2) entered everywhere, target 1 not seen: it is behind a wall
        // mapped wrong. Each read Closed once, the nearest by N, E, S, W: North of the robot.
        let mut map = corridor(0..=2);
        let mut planning = Planning::touring(2);
        planning.saw_target(0, Cell::START);
        let end = Cell::new(0, 2);
        let d = planning.decide(&map, end, Dir::East);
        assert_eq!(d.state, State::Exploring);
        assert_eq!((d.path, d.doubt), (vec![end], Some((end, Dir::North))));
        // Every wall of the corridor read Closed surely: nothing to doubt, home with the best
        // tour known.
        let cells = (0..=2).map(|col| Cell::new(0, col));
        read_closed_again(&mut map, cells, crate::plan::DOUBT_MAX_LEAD + 1);
        let d = planning.decide(&map, end, Dir::East);
        assert_eq!((d.state, d.doubt), (State::ReturningHome, None));
        assert_eq!(d.path.last(), Some(&Cell::START));
    }

    #[test]
    fn an_unknown_wall_on_the_optimistic_tour_is_gone_to_until_the_tour_is_proven() {
        // A 2 × 2 block: the start (0, 0), (0, 1), (1, 1), (1, 0); target 1 at (1, 0). The
        // wall between the start and (1, 0) is unknown: the optimistic tour goes through it.
        let mut map = GridMap::new();
        let block = [
            Cell::START,
            Cell::new(0, 1),
            Cell::new(1, 1),
            Cell::new(1, 0),
        ];
        for cell in block {
            map.mark_visited(cell);
            for dir in Dir::ALL {
                let inside = block.contains(&cell.step(dir));
                map.observe(cell, dir, if inside { Wall::Open } else { Wall::Closed });
            }
        }
        let open = map.clone();
        map = GridMap::new();
        for cell in block {
            map.mark_visited(cell);
            for dir in Dir::ALL {
                let inside = block.contains(&cell.step(dir));
                let between = [cell, cell.step(dir)] == [Cell::START, Cell::new(1, 0)]
                    || [cell, cell.step(dir)] == [Cell::new(1, 0), Cell::START];
                if !between {
                    map.observe(cell, dir, if inside { Wall::Open } else { Wall::Closed });
                }
            }
        }
        let mut planning = Planning::touring(2);
        planning.saw_target(0, Cell::START);
        planning.saw_target(1, Cell::new(1, 0));
        assert_eq!(planning.proven_tour(&map), None);
        // At (0, 1): go to the nearest cell beside that wall.
        let d = planning.decide(&map, Cell::new(0, 1), Dir::East);
        assert_eq!(d.state, State::Exploring);
        assert_eq!(d.path.last(), Some(&Cell::START));
        // Learnt Open: proven, 2 steps there and back.
        assert!(planning.proven_tour(&open).is_some());
        let d = planning.decide(&open, Cell::START, Dir::West);
        assert_eq!(d.state, State::Done);
        assert_eq!(planning.tour().map(|t| t.length), Some(4));
    }
}
