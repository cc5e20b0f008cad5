//! The decision stage: what the robot is to do next, as an [`Intent`] for the command planner
//! ([`crate::plan::commands`]). It holds the [`Mission`] and asks it at three moments:
//!
//! * **On the map update** ([`Decider::react`]): after a collision, back off to the centre of
//!   the cell before deciding again (a decision waiting for an arrival no longer holds); on the
//!   token just found, stop on its centre so that the simulator registers the visit there.
//! * **When the commands have run out** ([`Decider::next`]): the decision taken on the approach
//!   to this cell, if any; else, while a side of the robot's cell is Unknown, turn to look at it
//!   (the front sensor tells a wall from a passage best), at most [`LOOKS_PER_SIDE`] times per
//!   side, a side that stays unknown being left to the mission; else the mission's decision.
//! * **On the approach to the end of the last run** ([`Decider::ahead`]), within
//!   [`DECIDE_AHEAD`] of its target and once that cell's sides are all known: the mission's
//!   decision, taken at once when it goes straight on and switches no LED, so that the robot
//!   does not stop; otherwise kept for the arrival.
//!
//! Every mission decision taken switches its LEDs and counts in the [`Progress`] figures.
use std::collections::BTreeMap;

use ciberpath_proto::Leds;

use crate::ir_model::Pose;
use crate::map::{Cell, Dir, GridMap, MapUpdate};
use crate::mission::{Decision, Led, Mission, MissionOptions, State};
use crate::perception::nearest_dir;
use crate::plan::Intent;

/// How far before the end of a run (lab units) the next decision is taken.
pub const DECIDE_AHEAD: f64 = 0.45;
/// Turns to look at one unknown side of a cell before it is left to the mission.
pub const LOOKS_PER_SIDE: u32 = 2;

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

/// The decision stage: see the module documentation.
#[derive(Debug, Clone)]
pub struct Decider {
    mission: Mission,
    /// A decision taken on the approach to a cell, to take on arrival.
    pending: Option<(Cell, Decision)>,
    /// How often the robot turned to look at each unknown side of a cell.
    looks: BTreeMap<(Cell, Dir), u32>,
    leds: Leds,
    progress: Progress,
}

impl Decider {
    /// At the start: the mission exploring, LEDs off.
    pub fn new(options: MissionOptions) -> Decider {
        Decider {
            mission: Mission::new(options),
            pending: None,
            looks: BTreeMap::new(),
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

    /// The mission.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// The LEDs the decisions taken have switched.
    pub fn leds(&self) -> Leds {
        self.leds
    }

    /// The figures so far.
    pub fn progress(&self) -> Progress {
        self.progress
    }

    /// The answer to the map update, at the estimated `pose`: see the module documentation. On
    /// a collision and the token at once, the token's.
    pub fn react(&mut self, update: &MapUpdate, pose: Pose) -> Option<Intent> {
        let mut intent = None;
        if let Some(bump) = update.bump {
            self.pending = None;
            intent = Some(Intent::Centre {
                cell: bump.cell,
                facing: bump.ahead,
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
        let here = Cell::containing(pose.x, pose.y);
        if let Some((cell, decision)) = self.pending.take() {
            if Some(cell) == here {
                return Some(self.take(decision, time));
            }
        }
        let robot = here?;
        if let Some(&side) = map.unknown_sides(robot).first() {
            let looks = self.looks.entry((robot, side)).or_insert(0);
            if *looks < LOOKS_PER_SIDE {
                *looks += 1;
                self.progress.looks += 1;
                return Some(Intent::Look(side));
            }
        }
        let token_seen = map.token() == Some(robot);
        let decision = self
            .mission
            .decide(map, robot, nearest_dir(pose.theta), token_seen);
        Some(self.take(decision, time))
    }

    /// On the last run of the commands, a stop at `target` along `heading`, at the estimated
    /// `pose` in cycle `time`: the intent to take at once when the next decision goes straight
    /// on, else `None` (the decision, if one was taken, waits for the arrival). See the module
    /// documentation.
    pub fn ahead(
        &mut self,
        map: &GridMap,
        target: [f64; 2],
        heading: f64,
        pose: Pose,
        time: u32,
    ) -> Option<Intent> {
        if self.pending.is_some() {
            return None;
        }
        let end = Cell::containing(target[0], target[1])?;
        if Cell::containing(pose.x, pose.y) != Some(end) {
            return None;
        }
        let (s, c) = heading.sin_cos();
        let remaining = (target[0] - pose.x) * c + (target[1] - pose.y) * s;
        if remaining > DECIDE_AHEAD || !map.unknown_sides(end).is_empty() {
            return None;
        }
        let dir = nearest_dir(heading);
        let token_seen = map.token() == Some(end);
        let decision = self.mission.decide(map, end, dir, token_seen);
        let straight_on = decision.leds.is_empty()
            && decision.path.len() >= 2
            && end.dir_to(decision.path[1]) == Some(dir);
        if straight_on {
            Some(self.take(decision, time))
        } else {
            self.pending = Some((end, decision));
            None
        }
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
                Led::Visiting => self.leds.visiting = change.on,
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
    use crate::map::{Bump, Wall};

    fn pose(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }

    use crate::map::test_maps::corridor;

    fn follow(cells: &[(i32, i32)]) -> Option<Intent> {
        Some(Intent::Follow(
            cells.iter().map(|&(r, c)| Cell::new(r, c)).collect(),
        ))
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
        // Nothing known to be open: the mission, exploring, has nowhere to go but home, and the
        // robot is there.
        let last = decider.next(&map, here, 7);
        assert_eq!(last, follow(&[(0, 0)]));
        assert_eq!(decider.progress().state, State::Done);
        assert_eq!(decider.progress().end_cycle, Some(7));
        assert!(decider.leds().end);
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
            pushing_ahead: true,
        };
        let update = MapUpdate {
            bump: Some(bump),
            token_found: None,
        };
        assert_eq!(
            decider.react(&update, approach),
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

    #[test]
    fn a_straight_continuation_is_taken_ahead_and_a_turn_waits_for_the_arrival() {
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
        // Too far from the target yet: nothing decided.
        assert_eq!(
            decider.ahead(&fresh, [2.0, 0.0], 0.0, pose(1.2, 0.0, 0.0), 3),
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
        // switches an LED, so it is kept for the arrival and taken only there.
        let mut map = corridor(0..=3);
        map.set_token(Cell::new(0, 3));
        let mut decider = Decider::new(MissionOptions::default());
        assert_eq!(
            decider.ahead(&map, [6.0, 0.0], 0.0, pose(5.7, 0.0, 0.0), 20),
            None
        );
        assert_eq!(decider.progress().decisions, 0);
        assert_eq!(
            decider.ahead(&map, [6.0, 0.0], 0.0, pose(5.8, 0.0, 0.0), 21),
            None,
            "one decision waits at a time"
        );
        let arrival = decider.next(&map, pose(6.0, 0.0, 0.0), 22);
        assert_eq!(arrival, follow(&[(0, 3)]), "VisitingLed on, stay");
        assert!(decider.leds().visiting);
        assert_eq!(decider.progress().decisions, 1);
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
