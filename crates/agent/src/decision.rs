//! The decision stage: what the robot is to do next, as an [`Intent`] for the command planner
//! ([`crate::plan::commands`]). It holds the [`Mission`] and asks it at three moments:
//!
//! * **On the map update** ([`Decider::react`]): after a collision past the centre of the
//!   robot's cell (in the direction it was moving: ahead, or behind when it was backing), back
//!   off to that centre before deciding again; after one before it, which the estimate does not
//!   explain (the cell's centre that way, the wall touched not the one there), move away
//!   [`RETREAT`] from the direction it was moving instead, then decide again (driving on to the
//!   centre pressed on into the obstacle, the estimate frozen, since a collision cycle moves it
//!   nothing and fuses no reading, until SimTime; a collision while backing taken for one
//!   ahead did the same, backing on into the wall); on the token just found, stop on its centre
//!   so that the simulator registers the visit there; on a reading that says Closed the Open
//!   wall ahead of the robot in its cell, stop on the cell's centre, facing that wall, before
//!   deciding again (the map keeps the wall Open until a majority of readings says Closed, which
//!   the robot running at full speed would not wait for: it would drive into the wall).
//! * **When the commands have run out** ([`Decider::next`]): after such a stop, while the wall
//!   is still Open, look at it again (hold still facing it, its readings adding up until the
//!   majority decides; a look that reads no contradiction lets the mission go on); while a side
//!   of the robot's cell is Unknown, turn to look at it (the front sensor tells a wall from a
//!   passage best), at most [`LOOKS_PER_SIDE`] times per side, a side that stays unknown being
//!   left to the mission; else the mission's decision (when it doubts a wall of the robot's cell,
//!   [`Decision::doubt`], the robot stops on the centre facing that wall, where the side is read
//!   again each cycle, and asks again). At the start, before the Pathfinder
//!   mission's first decision, the robot first holds still while its readings are still
//!   deciding the start cell's sides (a tally changed since the last cycle), for at most
//!   [`START_SETTLE_CYCLES`]: standing still, the sides reach the map in a few cycles (the
//!   walls ahead and behind first, then with them known those beside it), where a look costs a
//!   quarter turn there and back.
//! * **On the approach to the end of the last run** ([`Decider::ahead`]), within
//!   [`DECIDE_AHEAD`] of its target, near its line, and once that cell's sides are all known:
//!   the mission's decision *tried* on a copy of the mission, and taken (the copy kept) when it
//!   switches no LED, does not change the mission's state on the strength of a cell not visited
//!   yet (it may still hold the token, which the copy could not know), and goes straight on,
//!   or turns a quarter with room for an arc ([`Intent::Continue`]), so that the robot does not
//!   stop. A decision that goes back the way the robot came, from a cell it need not enter (no
//!   token or target left to find, or the cell visited already: its ground is not wanted), is
//!   taken from where the robot is: along the run back when the way back goes on past the
//!   previous cell, else back to that cell's centre ([`Intent::Retreat`], the copy dropped),
//!   to decide there; the mapping survey done ([`Survey`]: every wall known) lights EndLed at
//!   once, where the robot is. Otherwise the copy is dropped and the decision is left for the
//!   arrival, once per cell.
//!
//! Every mission decision taken switches its LEDs and counts in the [`Progress`] figures.
//!
//! **The visit is seen registered before the robot leaves the token.** An Actions datagram can
//! be lost, or applied late and overwritten by the next within the same step (`serve
//! --drop-actions`, `--late-actions`), and the simulator marks the token visited only at the end
//! of a step with VisitingLed on and the robot on it; a ReturningLed without the visit finishes
//! the robot for good (`physics.md` §13). VisitingLed is on for one decision only, so the one
//! Actions that carries it may be the one lost. The Measures echo the LEDs in force
//! ([`Decider::report`]): after switching VisitingLed on, the robot holds still until a Measures
//! shows it On with the ground sensor on the token (the next cycle's, when nothing is lost), or
//! for at most [`VISIT_HOLD_CYCLES`]. ReturningLed needs no such hold: it stays on, and until an
//! Actions that carries it is applied, none that carries the way home is either (the motors keep
//! the inputs of the stop on the token).
//!
//! [`Decider::surveying`] asks the mapping mission of challenge C2 ([`Survey`]) instead of the
//! Pathfinder [`Mission`], at the same three moments, and [`Decider::planning`] the mission of
//! the planning challenges C3–C5 ([`Planning`]).
use std::collections::BTreeMap;

use ciberpath_proto::Leds;

use crate::ir_model::Pose;
use crate::map::{Cell, Dir, GridMap, MapUpdate, Wall};
use crate::mission::{Decision, Led, Mission, MissionOptions, State};
use crate::perception::nearest_dir;
use crate::plan::commands::dir_heading;
use crate::plan::{Intent, ARC_START_MARGIN, MIN_CORNER_RADIUS, UNVISITED_CORNER_RADIUS};
use crate::planning::Planning;
use crate::survey::Survey;

/// How far before the end of a run (lab units) the next decision may be taken: room for an arc
/// of the largest radius in a cell not visited yet, and its start margin.
pub const DECIDE_AHEAD: f64 = UNVISITED_CORNER_RADIUS + ARC_START_MARGIN + 0.6;
/// Largest offset (lab units) from the run's line at which the decision is taken ahead.
const ON_LINE: f64 = 0.3;
/// The most cycles the robot holds still at the start for its readings to decide the start
/// cell's sides (module documentation). The sides beside the robot take one reading a cycle
/// once those ahead and behind are known (cycle 1): three more. Measured (release, official
/// noise, the official PathFinder labs × 3 and `bench --generate 100 --seed 1 --seeds 1`):
/// no hold 707 and 1667, 3 cycles 698 and 1667 (looks per run 1.09), 5 cycles 698 and 1667
/// (0.71); the same hold for C2–C5, whose missions choose their first move by its cost,
/// changed the official rmi-2122 lab's route: C2 2209 cycles against 2123, C4 2589 against
/// 2428.
pub const START_SETTLE_CYCLES: u32 = 5;
/// Turns to look at one unknown side of a cell before it is left to the mission.
pub const LOOKS_PER_SIDE: u32 = 2;
/// How far (lab units) the robot backs away from a collision its estimate does not explain
/// (module documentation). Over lossy links (the official C5 lab, 30 links): 0.2, 0.3 and 0.5
/// gave 26, 27 and 23 successes of 30, pressing on 22.
pub const RETREAT: f64 = 0.3;
/// The most cycles the robot holds still on the token for the simulator to report VisitingLed
/// (module documentation) before it goes on without.
pub const VISIT_HOLD_CYCLES: u32 = 10;

/// The decisions' figures, for reports and tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Progress {
    /// The mission state of the last decision taken.
    pub state: State,
    /// The cycle of the first decision to return (the return path proven, or accepted).
    pub proven_cycle: Option<u32>,
    /// The cycle at which ReturningLed was switched on.
    pub returning_cycle: Option<u32>,
    /// The cycle at which EndLed was switched on.
    pub end_cycle: Option<u32>,
    /// Turns made to look at a side that could not be told from where the robot was.
    pub looks: u32,
    /// Mission decisions taken.
    pub decisions: u32,
}

/// The start cell's unknown sides and their tallies ([`GridMap::undecided`]) when the robot last
/// held still for them, and the cycles held (module documentation).
#[derive(Debug, Clone, PartialEq, Eq)]
struct Settle {
    cell: Cell,
    tallies: Vec<(Dir, i32)>,
    held: u32,
}

/// VisitingLed switched on on the token, the simulator yet to report it (module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct VisitHold {
    /// A Measures has shown VisitingLed On with the ground sensor on the token.
    reported: bool,
    /// Cycles held so far.
    held: u32,
}

/// The decision stage: see the module documentation.
#[derive(Debug, Clone)]
pub struct Decider {
    mission: Mission,
    /// The mapping mission, asked instead of `mission` when present.
    survey: Option<Survey>,
    /// The planning mission, asked instead of `mission` when present.
    planning: Option<Planning>,
    /// The cell whose decision was tried on the approach and left for the arrival.
    declined: Option<Cell>,
    /// The Open wall ahead, in the robot's cell, that a reading said Closed.
    doubt: Option<(Cell, Dir)>,
    /// How often the robot turned to look at each unknown side of a cell.
    looks: BTreeMap<(Cell, Dir), u32>,
    /// The visit the robot holds still for.
    visit: Option<VisitHold>,
    /// The start cell's sides the robot holds still for.
    settle: Option<Settle>,
    leds: Leds,
    progress: Progress,
}

impl Decider {
    /// At the start: the mission exploring, LEDs off.
    pub fn new(options: MissionOptions) -> Decider {
        Decider {
            mission: Mission::new(options),
            survey: None,
            planning: None,
            declined: None,
            doubt: None,
            looks: BTreeMap::new(),
            visit: None,
            settle: None,
            leds: Leds::default(),
            progress: Progress {
                state: State::Exploring,
                proven_cycle: None,
                returning_cycle: None,
                end_cycle: None,
                looks: 0,
                decisions: 0,
            },
        }
    }

    /// At the start, with the mapping mission of challenge C2 ([`Survey`]) instead of the
    /// Pathfinder mission.
    pub fn surveying(options: MissionOptions) -> Decider {
        Decider {
            survey: Some(Survey::new()),
            ..Decider::new(options)
        }
    }

    /// At the start, with the mission of the planning challenges ([`Planning`]) instead of the
    /// Pathfinder mission.
    pub fn planning(options: MissionOptions, planning: Planning) -> Decider {
        Decider {
            planning: Some(planning),
            ..Decider::new(options)
        }
    }

    /// The mission.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// The planning mission, when it is the one asked.
    pub fn planning_mission(&self) -> Option<&Planning> {
        self.planning.as_ref()
    }

    /// The planning mission, to tell it the targets seen.
    pub fn planning_mission_mut(&mut self) -> Option<&mut Planning> {
        self.planning.as_mut()
    }

    /// The LEDs the decisions taken have switched.
    pub fn leds(&self) -> Leds {
        self.leds
    }

    /// The figures so far.
    pub fn progress(&self) -> Progress {
        self.progress
    }

    /// What this cycle's Measures say: the `leds` in force in the simulator, and whether the
    /// ground sensor is on a target (the visit the robot holds still for, if any).
    pub fn report(&mut self, leds: Leds, on_target: bool) {
        if let Some(visit) = &mut self.visit {
            visit.reported |= leds.visiting && on_target;
        }
    }

    /// The answer to the map update, at the estimated `pose`: see the module documentation. Of
    /// a contradicted wall, a collision and the token at once, the last one's.
    pub fn react(&mut self, update: &MapUpdate, pose: Pose) -> Option<Intent> {
        let mut intent = None;
        if let Some((cell, dir)) = update.contradicted {
            let here = Cell::containing(pose.x, pose.y) == Some(cell);
            if here && nearest_dir(pose.theta) == dir {
                self.doubt = Some((cell, dir));
                // Not through that wall on the approach either: the decision waits for the stop.
                self.declined = Some(cell);
                intent = Some(Intent::Centre { cell, facing: dir });
            }
        }
        if let Some(bump) = update.bump {
            intent = Some(if bump.pushing_ahead {
                Intent::Centre {
                    cell: bump.cell,
                    facing: bump.facing(),
                }
            } else {
                let (s, c) = dir_heading(bump.ahead).sin_cos();
                Intent::Retreat {
                    target: [pose.x - RETREAT * c, pose.y - RETREAT * s],
                    facing: bump.facing(),
                }
            });
        }
        if let Some(cell) = update.token_found {
            intent = Some(Intent::Centre {
                cell,
                facing: nearest_dir(pose.theta),
            });
        }
        intent
    }

    /// The next intent when the commands have run out, at the estimated `pose` in cycle `time`:
    /// see the module documentation. `None` when the pose is outside any cell.
    pub fn next(&mut self, map: &GridMap, pose: Pose, time: u32) -> Option<Intent> {
        let robot = Cell::containing(pose.x, pose.y)?;
        self.declined = None;
        if let Some(visit) = self.visit.take() {
            if !visit.reported && visit.held < VISIT_HOLD_CYCLES {
                self.visit = Some(VisitHold {
                    held: visit.held + 1,
                    ..visit
                });
                return Some(Intent::Follow(vec![robot]));
            }
        }
        if let Some((cell, side)) = self.doubt.take() {
            if cell == robot && map.wall(cell, side) == Wall::Open {
                return Some(Intent::Look(side));
            }
        }
        if self.settles(map, robot) {
            return Some(Intent::Follow(vec![robot]));
        }
        if let Some(&side) = map.unknown_sides(robot).first() {
            let looks = self.looks.entry((robot, side)).or_insert(0);
            if *looks < LOOKS_PER_SIDE {
                *looks += 1;
                self.progress.looks += 1;
                return Some(Intent::Look(side));
            }
        }
        let token_seen = map.token() == Some(robot);
        let heading = nearest_dir(pose.theta);
        let decision = match (&mut self.survey, &mut self.planning) {
            (Some(survey), _) => survey.decide(map, robot, heading),
            (None, Some(planning)) => planning.decide(map, robot, heading),
            (None, None) => self.mission.decide(map, robot, heading, token_seen),
        };
        let doubt = decision.doubt.filter(|&(cell, _)| cell == robot);
        let intent = self.take(decision, time);
        Some(match doubt {
            Some((cell, side)) => Intent::Centre { cell, facing: side },
            None => intent,
        })
    }

    /// Whether the robot holds still in `robot`, its start cell, for the readings to decide its
    /// sides: see the module documentation.
    fn settles(&mut self, map: &GridMap, robot: Cell) -> bool {
        if self.progress.decisions > 0 || self.survey.is_some() || self.planning.is_some() {
            return false;
        }
        let tallies: Vec<(Dir, i32)> = map
            .unknown_sides(robot)
            .into_iter()
            .map(|dir| (dir, map.undecided(robot, dir)))
            .collect();
        let held = match &self.settle {
            Some(last) if last.cell == robot => {
                (last.tallies != tallies && last.held < START_SETTLE_CYCLES).then_some(last.held)
            }
            _ => tallies.iter().any(|&(_, tally)| tally != 0).then_some(0),
        };
        match held {
            Some(held) if !tallies.is_empty() => {
                self.settle = Some(Settle {
                    cell: robot,
                    tallies,
                    held: held + 1,
                });
                true
            }
            _ => false,
        }
    }

    /// On the last run of the commands, a stop at `target` along `heading`, at the estimated
    /// `pose` in cycle `time`: the intent to take at once when the next decision goes straight
    /// on, or turns a quarter with room for an arc; else `None`. See the module documentation.
    pub fn ahead(
        &mut self,
        map: &GridMap,
        target: [f64; 2],
        heading: f64,
        pose: Pose,
        time: u32,
    ) -> Option<Intent> {
        let end = Cell::containing(target[0], target[1])?;
        let (s, c) = heading.sin_cos();
        let remaining = (target[0] - pose.x) * c + (target[1] - pose.y) * s;
        let across = (pose.y - target[1]) * c - (pose.x - target[0]) * s;
        if self.declined == Some(end)
            || remaining > DECIDE_AHEAD
            || across.abs() > ON_LINE
            || !map.unknown_sides(end).is_empty()
        {
            return None;
        }
        self.declined = Some(end);
        let dir = nearest_dir(heading);
        let token_seen = map.token() == Some(end);
        let (mut trial, mut survey) = (self.mission.clone(), self.survey.clone());
        let mut planning = self.planning.clone();
        let state = match (&survey, &planning) {
            (Some(survey), _) => survey.state(),
            (None, Some(planning)) => planning.state(),
            (None, None) => self.mission.state(),
        };
        let decision = match (&mut survey, &mut planning) {
            (Some(survey), _) => survey.decide(map, end, dir),
            (None, Some(planning)) => planning.decide(map, end, dir),
            (None, None) => trial.decide(map, end, dir, token_seen),
        };
        // The mapping survey done on the approach: EndLed where the robot is (scoring mode 2
        // finishes it wherever it is), with a stop.
        if survey.is_some() && decision.state == State::Done {
            (self.mission, self.survey, self.planning) = (trial, survey, planning);
            // Its path is the one cell: hold still.
            return Some(self.take(decision, time));
        }
        let blind = !map.is_visited(end) && decision.state != state;
        if !decision.leds.is_empty() || blind {
            return None;
        }
        let next = decision.path.get(1).and_then(|&cell| end.dir_to(cell));
        let quarter = next.is_some_and(|next| next == dir.left() || next == dir.right());
        // Back the way it came, from a cell it need not enter: back from where the robot is,
        // on the run's line. The way back goes on past the previous cell: along it; it turns
        // there: back to that cell's centre, and decide there.
        let behind = dir.opposite();
        let mut along = end;
        let back_run = decision
            .path
            .iter()
            .skip(1)
            .take_while(|&&cell| {
                along = along.step(behind);
                cell == along
            })
            .count();
        let prev = end.step(behind);
        let here = Cell::containing(pose.x, pose.y);
        if back_run > 0 && (here == Some(end) || here == Some(prev)) && !self.must_enter(map, end) {
            if back_run == 1 {
                let (x, y) = prev.centre();
                return Some(Intent::Retreat {
                    target: [x, y],
                    facing: dir,
                });
            }
            (self.mission, self.survey, self.planning) = (trial, survey, planning);
            let Intent::Follow(path) = self.take(decision, time) else {
                return None;
            };
            return Some(Intent::Follow(path[1..].to_vec()));
        }
        if next == Some(dir) {
            (self.mission, self.survey, self.planning) = (trial, survey, planning);
            Some(self.take(decision, time))
        } else if quarter && remaining - ARC_START_MARGIN >= MIN_CORNER_RADIUS {
            (self.mission, self.survey, self.planning) = (trial, survey, planning);
            let Intent::Follow(path) = self.take(decision, time) else {
                return None;
            };
            Some(Intent::Continue {
                path,
                arrival: dir,
                room: remaining,
            })
        } else {
            None
        }
    }

    /// Whether the robot must enter `cell` for what its ground sensor reads there: a cell not
    /// visited yet while the Pathfinder's token, or a planning challenge's target, is still to
    /// be found (the mapping survey reads no ground).
    fn must_enter(&self, map: &GridMap, cell: Cell) -> bool {
        let searching = match (&self.survey, &self.planning) {
            (Some(_), _) => false,
            (None, Some(planning)) => planning.missing(),
            (None, None) => map.token().is_none(),
        };
        searching && !map.is_visited(cell)
    }

    /// Takes a mission decision: its LEDs, the figures, and its path to follow.
    fn take(&mut self, decision: Decision, time: u32) -> Intent {
        let progress = &mut self.progress;
        progress.decisions += 1;
        if matches!(
            decision.state,
            State::ReturningToToken | State::ReturningHome | State::Done
        ) && progress.proven_cycle.is_none()
        {
            progress.proven_cycle = Some(time);
        }
        progress.state = decision.state;
        for change in &decision.leds {
            match change.led {
                Led::Visiting => {
                    self.leds.visiting = change.on;
                    if change.on {
                        self.visit = Some(VisitHold {
                            reported: false,
                            held: 0,
                        });
                    }
                }
                Led::Returning => {
                    self.leds.returning = change.on;
                    if change.on {
                        progress.returning_cycle.get_or_insert(time);
                    }
                }
                Led::End => {
                    self.leds.end = change.on;
                    if change.on {
                        progress.end_cycle.get_or_insert(time);
                    }
                }
            }
        }
        Intent::Follow(decision.path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{control, nominal_step, ControlParams};
    use crate::map::{Bump, WallReading};
    use crate::plan::commands_for;

    fn pose(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }

    use crate::map::test_maps::corridor;

    fn follow(cells: &[(i32, i32)]) -> Option<Intent> {
        Some(Intent::Follow(
            cells.iter().map(|&(r, c)| Cell::new(r, c)).collect(),
        ))
    }

    /// One reading of `wall` on side `dir` of the start cell.
    fn read_start(map: &mut GridMap, dir: Dir, wall: Wall) {
        let reading = WallReading {
            cell: Cell::START,
            dir,
            wall,
        };
        map.read(reading, 1);
    }

    #[test]
    fn at_the_start_the_robot_holds_still_while_its_readings_decide_the_sides() {
        let mut map = GridMap::new();
        let mut decider = Decider::new(MissionOptions::default());
        let here = pose(0.0, 0.0, 0.0);
        // Nothing read yet: nothing to wait for, the robot turns to look.
        assert_eq!(decider.next(&map, here, 0), Some(Intent::Look(Dir::North)));
        let mut decider = Decider::new(MissionOptions::default());
        // The walls ahead and behind being read: hold still.
        read_start(&mut map, Dir::East, Wall::Open);
        read_start(&mut map, Dir::West, Wall::Closed);
        assert_eq!(decider.next(&map, here, 0), follow(&[(0, 0)]));
        for dir in [Dir::East, Dir::East, Dir::West, Dir::West] {
            let wall = if dir == Dir::East {
                Wall::Open
            } else {
                Wall::Closed
            };
            read_start(&mut map, dir, wall);
        }
        assert_eq!(map.wall(Cell::START, Dir::East), Wall::Open);
        assert_eq!(decider.next(&map, here, 1), follow(&[(0, 0)]));
        // Then the sides, one reading a cycle: the third decides them.
        for time in 2..5 {
            read_start(&mut map, Dir::North, Wall::Closed);
            read_start(&mut map, Dir::South, Wall::Closed);
            if time < 4 {
                assert_eq!(
                    decider.next(&map, here, time),
                    follow(&[(0, 0)]),
                    "cycle {time}"
                );
            }
        }
        assert!(map.unknown_sides(Cell::START).is_empty());
        // Every side known: no look, the mission's decision (East, the only way).
        assert_eq!(decider.next(&map, here, 4), follow(&[(0, 0), (0, 1)]));
        assert_eq!(decider.progress().looks, 0);
    }

    #[test]
    fn the_start_hold_ends_when_the_readings_stop_deciding_or_after_its_cycles() {
        let here = pose(0.0, 0.0, 0.0);
        // A tally that no longer moves: the robot looks.
        let mut map = GridMap::new();
        read_start(&mut map, Dir::North, Wall::Closed);
        let mut decider = Decider::new(MissionOptions::default());
        assert_eq!(decider.next(&map, here, 0), follow(&[(0, 0)]));
        assert_eq!(decider.next(&map, here, 1), Some(Intent::Look(Dir::North)));
        // Readings that keep changing the tallies without deciding: at most
        // START_SETTLE_CYCLES cycles.
        let mut map = GridMap::new();
        let mut decider = Decider::new(MissionOptions::default());
        let mut held = 0;
        for time in 0..20 {
            let wall = if time % 2 == 0 {
                Wall::Closed
            } else {
                Wall::Open
            };
            read_start(&mut map, Dir::North, wall);
            match decider.next(&map, here, time) {
                Some(Intent::Follow(cells)) if cells == vec![Cell::START] => held += 1,
                other => {
                    assert_eq!(other, Some(Intent::Look(Dir::North)));
                    break;
                }
            }
        }
        assert_eq!(held, START_SETTLE_CYCLES);
        // Not for the survey of C2, whose first move is chosen by its cost.
        let mut map = GridMap::new();
        read_start(&mut map, Dir::North, Wall::Closed);
        let mut survey = Decider::surveying(MissionOptions::default());
        assert_eq!(survey.next(&map, here, 0), Some(Intent::Look(Dir::North)));
    }

    #[test]
    fn an_unknown_side_is_looked_at_twice_then_left_to_the_mission() {
        let mut map = GridMap::new();
        for dir in [Dir::North, Dir::East, Dir::South] {
            map.observe(Cell::START, dir, Wall::Closed);
        }
        let mut decider = Decider::new(MissionOptions::default());
        let here = pose(0.0, 0.0, 0.0);
        assert_eq!(decider.next(&map, here, 5), Some(Intent::Look(Dir::West)));
        assert_eq!(decider.next(&map, here, 6), Some(Intent::Look(Dir::West)));
        assert_eq!(decider.progress().looks, 2);
        assert_eq!(decider.progress().decisions, 0);
        // Nothing known to be open: the mission, exploring, has nowhere to go, yet the token is
        // somewhere: it doubts a wall of the start cell (each read once, the North one first),
        // which the robot faces from the centre.
        let last = decider.next(&map, here, 7);
        let doubt = Intent::Centre {
            cell: Cell::START,
            facing: Dir::North,
        };
        assert_eq!(last, Some(doubt));
        assert_eq!(decider.progress().state, State::Exploring);
        assert_eq!(decider.progress().decisions, 1);
        assert_eq!(decider.next(&map, pose(0.0, f64::NAN, 0.0), 8), None);
    }

    #[test]
    fn a_collision_backs_off_and_drops_the_waiting_decision_and_the_token_stops_the_robot() {
        let map = corridor(0..=3);
        let mut decider = Decider::new(MissionOptions::default());
        // On the approach to the corridor's dead end, with nothing left to explore, the mission
        // turns for home: that decision waits for the arrival.
        let approach = pose(5.7, 0.0, 0.0);
        assert_eq!(decider.ahead(&map, [6.0, 0.0], 0.0, approach, 10), None);
        assert_eq!(decider.progress().decisions, 0);
        let bump = Bump {
            cell: Cell::new(0, 3),
            ahead: Dir::East,
            backing: false,
            pushing_ahead: true,
        };
        let update = MapUpdate {
            bump: Some(bump),
            ..MapUpdate::default()
        };
        assert_eq!(
            decider.react(&update, approach),
            Some(Intent::Centre {
                cell: Cell::new(0, 3),
                facing: Dir::East
            })
        );
        // Before the centre, a collision the estimate does not explain: back away along the
        // heading, not on into it; backing West into something, facing East: away from it is
        // forward, still facing East.
        let short_of_centre = |bump: Bump| MapUpdate {
            bump: Some(Bump {
                pushing_ahead: false,
                ..bump
            }),
            ..MapUpdate::default()
        };
        let backed = Bump {
            ahead: Dir::West,
            backing: true,
            ..bump
        };
        for (bumped, x, away) in [(bump, 5.2, 5.2 - RETREAT), (backed, 5.8, 5.8 + RETREAT)] {
            let update = short_of_centre(bumped);
            let Some(Intent::Retreat { target, facing }) =
                decider.react(&update, pose(x, 0.1, 0.0))
            else {
                panic!("a retreat from {bumped:?}");
            };
            assert_eq!(facing, Dir::East);
            assert!((target[0] - away).abs() < 1e-12 && (target[1] - 0.1).abs() < 1e-12);
        }
        // Past the centre the way it was backing: back to the centre, facing East.
        let past = MapUpdate {
            bump: Some(backed),
            ..MapUpdate::default()
        };
        assert_eq!(
            decider.react(&past, pose(5.8, 0.1, 0.0)),
            Some(Intent::Centre {
                cell: Cell::new(0, 3),
                facing: Dir::East
            })
        );
        // The waiting decision is gone: the next one is the mission's again.
        let decisions = decider.progress().decisions;
        decider.next(&map, pose(6.0, 0.0, 0.0), 11);
        assert_eq!(decider.progress().decisions, decisions + 1);
        let found = MapUpdate {
            bump: Some(bump),
            token_found: Some(Cell::new(0, 3)),
            ..MapUpdate::default()
        };
        assert_eq!(
            decider.react(&found, pose(6.0, 0.0, 3.0)),
            Some(Intent::Centre {
                cell: Cell::new(0, 3),
                facing: Dir::West
            }),
            "the token's stop wins, facing the way the robot faces"
        );
        assert_eq!(decider.react(&MapUpdate::default(), approach), None);
    }

    /// The update of a cycle whose reading says Closed the wall on side `dir` of `cell`.
    fn contradicting(cell: Cell, dir: Dir) -> MapUpdate {
        MapUpdate {
            contradicted: Some((cell, dir)),
            ..MapUpdate::default()
        }
    }

    #[test]
    fn a_closed_reading_of_the_open_wall_ahead_stops_the_robot_and_it_looks_until_the_map_decides()
    {
        // Running East along the corridor through (0, 1), whose East wall the map holds Open on
        // 5 readings; 0.38 before the cell's centre, at full speed, a reading says it is Closed.
        let mut map = corridor(0..=3);
        let (cell, east) = (Cell::new(0, 1), Dir::East);
        for _ in 0..4 {
            map.observe(cell, east, Wall::Open);
        }
        let mut decider = Decider::new(MissionOptions::default());
        let running = pose(1.62, 0.0, 0.0);
        // A side wall, a wall behind or another cell's: nothing to stop for.
        for (other, dir) in [
            (cell, Dir::North),
            (cell, Dir::West),
            (Cell::new(0, 2), east),
        ] {
            assert_eq!(decider.react(&contradicting(other, dir), running), None);
        }
        let stop = decider.react(&contradicting(cell, east), running);
        let centre = Intent::Centre { cell, facing: east };
        assert_eq!(stop, Some(centre.clone()));
        // The decision on the approach waits for the stop: no run through the wall.
        assert_eq!(decider.ahead(&map, [2.0, 0.0], 0.0, running, 9), None);
        assert_eq!(decider.progress().decisions, 0);
        // Braking from full speed, the motors' input of one cycle lost (the last inputs stay,
        // physics.md §2): the robot still stops short of the wall (its face 0.9 beyond the
        // centre, the robot's radius 0.5).
        let commands = commands_for(&centre, &|_| true);
        let params = ControlParams::default();
        let (mut at, mut outputs, mut sent) = (running, (0.15, 0.15), (0.15, 0.15));
        let mut farthest = at.x;
        for cycle in 0..20 {
            let out = control(&commands[0], at, outputs, &params);
            if cycle != 1 {
                sent = (out.left, out.right);
            }
            (at, outputs) = nominal_step(at, outputs, sent, params.max_power);
            farthest = farthest.max(at.x);
        }
        assert!(farthest < 2.0 + 0.9 - 0.5 - 0.1, "{farthest}");
        assert!((at.x - 2.0).abs() < params.tolerance, "{at:?}");
        // Stopped: the robot looks at the wall again while the map still holds it Open.
        let stopped = pose(2.0, 0.0, 0.0);
        assert_eq!(decider.next(&map, stopped, 12), Some(Intent::Look(east)));
        decider.react(&contradicting(cell, east), stopped);
        assert_eq!(decider.next(&map, stopped, 13), Some(Intent::Look(east)));
        // The Closed readings outnumber the Open ones: the mission decides again, on the wall
        // Closed. The start is entered, (0, 1) too: no cell is left to enter but behind a wall,
        // so the mission doubts one (each of the corridor's read once, the North one first).
        for _ in 0..6 {
            map.read(
                WallReading {
                    cell,
                    dir: east,
                    wall: Wall::Closed,
                },
                1,
            );
        }
        assert_eq!(map.wall(cell, east), Wall::Closed);
        map.mark_visited(Cell::START);
        map.mark_visited(cell);
        decider.react(&contradicting(cell, east), stopped);
        let doubt = Intent::Centre {
            cell,
            facing: Dir::North,
        };
        assert_eq!(decider.next(&map, stopped, 20), Some(doubt));
        // A look that reads no contradiction leaves the decision to the mission at once.
        let open = corridor(0..=3);
        let mut decider = Decider::new(MissionOptions::default());
        decider.react(&contradicting(cell, east), running);
        assert_eq!(decider.next(&open, stopped, 12), Some(Intent::Look(east)));
        assert_eq!(decider.progress().decisions, 0);
        assert_ne!(decider.next(&open, stopped, 13), Some(Intent::Look(east)));
        assert_eq!(decider.progress().decisions, 1);
    }

    #[test]
    fn a_straight_continuation_is_taken_ahead_and_an_led_waits_for_the_arrival() {
        // The start and (0, 1) known; East of (0, 1) open into the unvisited (0, 2).
        let mut fresh = GridMap::new();
        for col in 0..=1 {
            let cell = Cell::new(0, col);
            fresh.mark_visited(cell);
            fresh.observe(cell, Dir::North, Wall::Closed);
            fresh.observe(cell, Dir::South, Wall::Closed);
            fresh.observe(cell, Dir::East, Wall::Open);
        }
        fresh.observe(Cell::START, Dir::West, Wall::Closed);
        let mut decider = Decider::new(MissionOptions::default());
        // Too far from the target yet, or off its line: nothing decided.
        let far = 2.0 - DECIDE_AHEAD - 0.1;
        assert_eq!(
            decider.ahead(&fresh, [2.0, 0.0], 0.0, pose(far, 0.0, 0.0), 3),
            None
        );
        assert_eq!(
            decider.ahead(&fresh, [2.0, 0.0], 0.0, pose(1.7, 0.5, 0.0), 3),
            None
        );
        assert_eq!(decider.progress().decisions, 0);
        // Within reach: East again, taken at once.
        assert_eq!(
            decider.ahead(&fresh, [2.0, 0.0], 0.0, pose(1.7, 0.0, 0.0), 4),
            follow(&[(0, 1), (0, 2)])
        );
        assert_eq!(decider.progress().decisions, 1);
        // Approaching the token at the corridor's dead end: the decision (VisitingLed on, stay)
        // switches an LED, so it is left for the arrival, tried once, and the mission untouched.
        let mut map = corridor(0..=3);
        map.set_token(Cell::new(0, 3));
        let mut decider = Decider::new(MissionOptions::default());
        let before = decider.mission().clone();
        assert_eq!(
            decider.ahead(&map, [6.0, 0.0], 0.0, pose(5.7, 0.0, 0.0), 20),
            None
        );
        assert_eq!(decider.progress().decisions, 0);
        assert_eq!(decider.mission(), &before, "only a copy decided");
        assert_eq!(
            decider.ahead(&map, [6.0, 0.0], 0.0, pose(5.8, 0.0, 0.0), 21),
            None,
            "tried once per cell"
        );
        let arrival = decider.next(&map, pose(6.0, 0.0, 0.0), 22);
        assert_eq!(arrival, follow(&[(0, 3)]), "VisitingLed on, stay");
        assert!(decider.leds().visiting);
        assert_eq!(decider.progress().decisions, 1);
    }

    #[test]
    fn a_quarter_turn_ahead_is_an_arc_from_the_run_and_a_state_change_waits() {
        // (0, 0) and (0, 1) known, (0, 1) turning North into the unvisited (1, 1).
        let mut map = GridMap::new();
        for col in 0..=1 {
            let cell = Cell::new(0, col);
            map.mark_visited(cell);
            map.observe(cell, Dir::South, Wall::Closed);
        }
        map.observe(Cell::START, Dir::North, Wall::Closed);
        map.observe(Cell::START, Dir::West, Wall::Closed);
        map.observe(Cell::START, Dir::East, Wall::Open);
        map.observe(Cell::new(0, 1), Dir::East, Wall::Closed);
        map.observe(Cell::new(0, 1), Dir::North, Wall::Open);
        let mut decider = Decider::new(MissionOptions::default());
        let turn = decider.ahead(&map, [2.0, 0.0], 0.0, pose(1.4, 0.02, 0.0), 7);
        let Some(Intent::Continue {
            path,
            arrival,
            room,
        }) = turn
        else {
            panic!("{turn:?}");
        };
        assert_eq!(path, vec![Cell::new(0, 1), Cell::new(1, 1)]);
        assert_eq!(arrival, Dir::East);
        assert!((room - 0.6).abs() < 1e-12);
        // Nothing left to explore beyond (0, 1) (North closed too): the mission would go home,
        // a change of state that an unvisited cell (the token may be there) must not see ahead.
        let mut dead_end = corridor(0..=1);
        dead_end.mark_visited(Cell::START);
        let mut decider = Decider::new(MissionOptions::default());
        assert_eq!(
            decider.ahead(&dead_end, [2.0, 0.0], 0.0, pose(1.4, 0.0, 0.0), 7),
            None
        );
        assert_eq!(decider.mission().state(), State::Exploring);
    }

    /// Row 0 over columns 0..=2, every side known: Closed but between the three and North of
    /// `north_of`, into the unvisited (1, `north_of`); the dead end (0, 2) not visited.
    fn dead_end_beyond(north_of: i32) -> GridMap {
        let mut map = GridMap::new();
        for col in 0..=2 {
            let cell = Cell::new(0, col);
            if col < 2 {
                map.mark_visited(cell);
            }
            let north = if col == north_of {
                Wall::Open
            } else {
                Wall::Closed
            };
            map.observe(cell, Dir::North, north);
            map.observe(cell, Dir::South, Wall::Closed);
            map.observe(
                cell,
                Dir::East,
                if col < 2 { Wall::Open } else { Wall::Closed },
            );
        }
        map.observe(Cell::START, Dir::West, Wall::Closed);
        map
    }

    #[test]
    fn the_way_back_from_a_dead_end_that_need_not_be_entered_starts_on_the_approach() {
        // The survey (no ground to read): at 0.8 before the dead end's centre, its sides all
        // known, the way back to (1, 0) runs West past (0, 1): taken from there, along the run.
        let map = dead_end_beyond(0);
        let mut decider = Decider::surveying(MissionOptions::default());
        let approach = pose(3.2, 0.0, 0.0);
        assert_eq!(
            decider.ahead(&map, [4.0, 0.0], 0.0, approach, 9),
            follow(&[(0, 1), (0, 0), (1, 0)])
        );
        assert_eq!(decider.progress().decisions, 1);
        // The way back turns at (0, 1), to (1, 1): back to its centre, and decide there.
        let map = dead_end_beyond(1);
        let mut decider = Decider::surveying(MissionOptions::default());
        assert_eq!(
            decider.ahead(&map, [4.0, 0.0], 0.0, approach, 9),
            Some(Intent::Retreat {
                target: [2.0, 0.0],
                facing: Dir::East
            })
        );
        assert_eq!(decider.progress().decisions, 0);
        assert_eq!(
            decider.next(&map, pose(2.0, 0.0, 0.0), 15),
            follow(&[(0, 1), (1, 1)])
        );
        // The Pathfinder before the token: the dead end may hold it, so it is entered.
        let mut decider = Decider::new(MissionOptions::default());
        assert_eq!(decider.ahead(&map, [4.0, 0.0], 0.0, approach, 9), None);
        assert_eq!(decider.progress().decisions, 0);
    }

    #[test]
    fn the_survey_done_on_the_approach_lights_end_led_where_the_robot_is() {
        // Every side of every cell the start reaches known: nothing left to map.
        let map = corridor(0..=2);
        let mut decider = Decider::surveying(MissionOptions::default());
        assert_eq!(
            decider.ahead(&map, [4.0, 0.0], 0.0, pose(3.2, 0.0, 0.0), 9),
            follow(&[(0, 2)])
        );
        assert!(decider.leds().end);
    }

    /// The LEDs of a Measures with only VisitingLed on.
    const VISITING: Leds = Leds {
        visiting: true,
        returning: false,
        end: false,
    };

    #[test]
    fn the_visit_holds_the_robot_on_the_token_until_the_simulator_reports_it() {
        let mut map = corridor(0..=2);
        map.set_token(Cell::new(0, 2));
        let at_token = pose(4.0, 0.0, 0.0);
        let home = follow(&[(0, 2), (0, 1), (0, 0)]);
        let mut decider = Decider::new(MissionOptions::default());
        assert_eq!(decider.next(&map, at_token, 30), follow(&[(0, 2)]));
        assert!(decider.leds().visiting);
        // The Actions lost: the Measures say VisitingLed is off. Then on, but with the ground
        // sensor off the token (the visit is not marked). The robot holds, nothing decided.
        for (time, (leds, on_target)) in [(Leds::default(), true), (VISITING, false)]
            .into_iter()
            .enumerate()
        {
            decider.report(leds, on_target);
            assert_eq!(
                decider.next(&map, at_token, 31 + time as u32),
                follow(&[(0, 2)])
            );
        }
        assert_eq!(decider.progress().decisions, 1);
        assert_eq!(decider.mission().state(), State::ExploringAfterToken);
        // Reported: the mission goes on, ReturningLed on and home at once.
        decider.report(VISITING, true);
        assert_eq!(decider.next(&map, at_token, 33), home);
        assert_eq!(decider.progress().decisions, 2);
        assert!(decider.leds().returning && !decider.leds().visiting);
        // Never reported: the robot goes on without, after VISIT_HOLD_CYCLES.
        let mut decider = Decider::new(MissionOptions::default());
        decider.next(&map, at_token, 30);
        for time in 31..31 + VISIT_HOLD_CYCLES {
            decider.report(Leds::default(), true);
            assert_eq!(decider.next(&map, at_token, time), follow(&[(0, 2)]));
        }
        assert_eq!(decider.next(&map, at_token, 31 + VISIT_HOLD_CYCLES), home);
    }

    #[test]
    fn a_wall_the_mission_doubts_is_faced_from_the_centre_of_its_cell() {
        // The token's West wall mapped Closed: no way home on the map.
        let mut map = corridor(0..=2);
        let token = Cell::new(0, 2);
        map.set_token(token);
        let walled = WallReading {
            cell: token,
            dir: Dir::West,
            wall: Wall::Closed,
        };
        map.read(walled, 3);
        let mut decider = Decider::new(MissionOptions::default());
        let near_token = pose(4.3, 0.2, 1.5);
        assert_eq!(decider.next(&map, near_token, 30), follow(&[(0, 2)]));
        decider.report(VISITING, true);
        let look = Some(Intent::Centre {
            cell: token,
            facing: Dir::West,
        });
        assert_eq!(decider.next(&map, near_token, 31), look);
        assert_eq!(decider.mission().state(), State::ReturningHome);
        assert!(decider.leds().returning);
        // Still Closed: again; read Open by a majority: home.
        assert_eq!(decider.next(&map, pose(4.0, 0.0, 3.1), 40), look);
        map.read(
            WallReading {
                wall: Wall::Open,
                ..walled
            },
            3,
        );
        assert_eq!(
            decider.next(&map, pose(4.0, 0.0, 3.1), 50),
            follow(&[(0, 2), (0, 1), (0, 0)])
        );
    }

    #[test]
    fn the_figures_record_the_proof_the_return_and_the_end() {
        let mut map = corridor(0..=2);
        map.set_token(Cell::new(0, 2));
        let mut decider = Decider::new(MissionOptions::default());
        let at_token = pose(4.0, 0.0, 0.0);
        // VisitingLed, then the return proven at once (everything is known).
        decider.next(&map, at_token, 30);
        assert_eq!(decider.progress().proven_cycle, None);
        decider.report(VISITING, true);
        assert_eq!(
            decider.next(&map, at_token, 31),
            follow(&[(0, 2), (0, 1), (0, 0)])
        );
        let p = decider.progress();
        assert_eq!(
            (p.state, p.proven_cycle, p.returning_cycle),
            (State::ReturningHome, Some(31), Some(31))
        );
        assert!(decider.leds().returning && !decider.leds().visiting);
        decider.next(&map, pose(0.0, 0.0, 3.1), 50);
        let p = decider.progress();
        assert_eq!(
            (p.state, p.end_cycle, p.decisions),
            (State::Done, Some(50), 3)
        );
        assert!(decider.leds().end);
    }
}
