//! Racing a known path: a [`Intent::Follow`](crate::plan::Intent::Follow) on the way back (to
//! the token, or home) or through cells that can teach the map nothing is driven on the open
//! [`RacingLine`](crate::racing_line::RacingLine) through its cells instead of its runs and arcs,
//! from the first cell's centre to the last's. The agent asks for it (`agent.rs`, `plan`) in the
//! states [`ReturningToToken`](crate::mission::State::ReturningToToken) and
//! [`ReturningHome`](crate::mission::State::ReturningHome) (the planning challenges' way home
//! too), and otherwise only where [`nothing_to_read`] holds: walls read on the way (the runs
//! read the sides of the cells they pass, the line mostly does not) would change the
//! exploration's choices, and measured over the official C3 lab that cost 8 cell moves.
//!
//! * **Which paths** ([`Transit::for_path`]): at least two steps with a turn among them (a
//!   straight run is already driven at the wheel limit), no cell twice, and no cell but the
//!   last whose ground is still to be read (the line passes the cells off their centres, where
//!   the ground sensor may not see a target, `physics.md` §7; the last one is reached at its
//!   centre).
//! * **While the line is relaxed** (a few cycles, [`LINE_BUDGET_PER_CYCLE`] point moves each),
//!   the robot drives the path's commands as before. It joins the line once it is done, if the
//!   join tried ahead on the noise-free model is safe ([`Race::join_is_safe`]), not while it
//!   turns in place or faces away from the line ([`JOIN_HEADING`]: backing out of a dead end,
//!   the runs lose no half turn), and only with more than [`JOIN_LEFT`] of the line still
//!   ahead.
//! * **The end**: with [`HANDOVER`] of the line left, a stopping Move to the last cell's centre
//!   along the line's last heading takes over, so the robot stops there as every path ends, and
//!   the decision stage may decide on that run ahead as on any other.
//!
//! Anything the decision stage answers (a collision, the token, a contradicted wall) replaces
//! the commands and ends the transit.
//!
//! The line keeps [`TRANSIT_CLEARANCE`] (0.85) from the wall segments, more than C1's 0.75: over
//! a lossy link (5 % of the Actions lost, 5 % late) the estimate is now and then 0.3 off, and at
//! 0.75 the Pathfinder's 200 runs of `bench --generate 100 --seeds 1 --drop-actions 0.05
//! --late-actions 0.05` (fault seeds 1 and 2) had 5 colliding and one failing where the runs
//! and arcs had 1 and none (0.8: 3 and one; 0.85: 1 and none). With the GPS fused (C3, whose
//! GPS has no noise) the pose is exact and the line keeps C1's 0.75 ([`transit_clearance`]): the
//! official C3 lab 7 cycles faster (1754–1767), the 150 generated 5 a run on average.
use crate::control::{Command, ControlParams, Wheels};
use crate::estimate::{wrap, Estimate};
use crate::lap::{LINE_BUDGET_PER_CYCLE, RACE_CLEARANCE};
use crate::map::{Cell, Dir, GridMap, Wall};
use crate::race::{Race, RaceParams};
use crate::racing_line::LineBuilder;

/// The clearance (lab units) the line keeps from the path's wall segments: 0.6 is contact
/// ([`crate::racing_line`]), the runs keep 0.9. C1's 0.75 ([`RACE_CLEARANCE`]) leaves too little
/// for the estimate over a lossy link (module documentation).
pub const TRANSIT_CLEARANCE: f64 = 0.85;

/// The clearance of the line: [`TRANSIT_CLEARANCE`], or with the GPS fused C1's
/// [`RACE_CLEARANCE`] (module documentation).
pub fn transit_clearance(use_gps: bool) -> f64 {
    if use_gps {
        RACE_CLEARANCE
    } else {
        TRANSIT_CLEARANCE
    }
}

/// What is left of the line (lab units) when the stopping Move to the last centre takes over:
/// the Move brakes from about 0.4 before the centre (`control.rs`), at full speed.
pub const HANDOVER: f64 = 1.0;

/// Least length of line still ahead for the robot to join it.
pub const JOIN_LEFT: f64 = 2.0;

/// Largest difference (radians) between the robot's heading and the line's where it joins: a
/// robot facing away from the line (turning to it, or backing out of a dead end, which the runs
/// do as fast as forwards) keeps the commands until it faces the way the line goes.
pub const JOIN_HEADING: f64 = std::f64::consts::FRAC_PI_4;

/// Whether driving `path` can teach the map nothing: every side of its cells known, and of the
/// cells beyond their Open sides.
pub fn nothing_to_read(map: &GridMap, path: &[Cell]) -> bool {
    path.iter().all(|&cell| {
        !map.has_unknown_side(cell)
            && Dir::ALL.into_iter().all(|dir| {
                map.wall(cell, dir) != Wall::Open || !map.has_unknown_side(cell.step(dir))
            })
    })
}

/// A path driven on its racing line: see the module documentation.
#[derive(Debug, Clone)]
pub struct Transit {
    /// The line being relaxed, until it is done.
    builder: Option<LineBuilder>,
    /// The follower, once the robot has joined the line.
    race: Option<Race>,
    /// The line, done, waiting for a safe join.
    ready: Option<Race>,
    /// The last cell's centre.
    end: [f64; 2],
}

/// What the transit does this cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// Not on the line: the commands in force drive.
    Commands,
    /// On the line: these powers.
    Race(Wheels),
    /// Over (the line refused, the join never safe, or the end handed to the commands): the
    /// commands drive from now on.
    Over,
}

impl Transit {
    /// The transit of `path` (from the robot's cell), when it is one to race (module
    /// documentation), its line kept `clearance` from the walls ([`transit_clearance`]).
    pub fn for_path(
        path: &[Cell],
        to_read: impl Fn(Cell) -> bool,
        clearance: f64,
    ) -> Option<Transit> {
        let (&last, inner) = path.split_last()?;
        let turns = path.windows(3).any(|w| {
            let (a, b, c) = (w[0], w[1], w[2]);
            a.dir_to(b) != b.dir_to(c)
        });
        if path.len() < 3 || !turns || inner.iter().any(|&c| to_read(c)) {
            return None;
        }
        let builder = LineBuilder::new_open(path, clearance).ok()?;
        let (x, y) = last.centre();
        Some(Transit {
            builder: Some(builder),
            race: None,
            ready: None,
            end: [x, y],
        })
    }

    /// This cycle's share: the line's relaxation, the join, the race or the hand-over, which
    /// sets `commands` (module documentation).
    pub fn step(
        &mut self,
        estimate: &Estimate,
        params: &ControlParams,
        commands: &mut Vec<Command>,
    ) -> Step {
        if let Some(builder) = &mut self.builder {
            match builder.advance(LINE_BUDGET_PER_CYCLE) {
                None => return Step::Commands,
                Some(Err(_)) => return Step::Over,
                Some(Ok(line)) => {
                    self.ready = Some(Race::new(line, RaceParams::at_power(params.max_power)));
                    self.builder = None;
                }
            }
        }
        if let Some(mut ready) = self.ready.take() {
            let turning = matches!(commands.first(), Some(Command::Rotate { .. }));
            ready.place(estimate);
            let left = ready.remaining();
            let across = wrap(ready.line_heading() - estimate.pose.theta).abs() > JOIN_HEADING;
            ready.rejoin();
            if left <= JOIN_LEFT || commands.is_empty() {
                return Step::Over;
            }
            if turning || across || !ready.join_is_safe(estimate) {
                self.ready = Some(ready);
                return Step::Commands;
            }
            commands.clear();
            self.race = Some(ready);
        }
        let Some(race) = &mut self.race else {
            return Step::Over;
        };
        let wheels = race.wheels(estimate);
        if race.remaining() > HANDOVER {
            return Step::Race(wheels);
        }
        let heading = race.line().heading_at(race.line().length());
        commands.clear();
        commands.push(Command::Move {
            target: self.end,
            heading,
            stop_at_target: true,
        });
        Step::Over
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::{control, nominal_step};
    use crate::ir_model::Pose;
    use crate::plan::{commands_for, Intent};
    use crate::racing_line::tests::path_of;
    use crate::racing_line::RacingLine;

    /// Drives `path` from rest on the start's centre facing East on the noise-free model, as
    /// the agent's drive does (the transit first when `race`, else the commands): the cycles
    /// to the stop at the last centre, the distance from it then, and the least distance of the
    /// robot's centre from the path's wall segments on the way.
    fn drive(path: &[Cell], race: bool) -> (usize, f64, f64) {
        let params = ControlParams::default();
        let visited = |_| true;
        let mut commands = commands_for(&Intent::Follow(path.to_vec()), &visited);
        let mut transit = if race {
            Some(Transit::for_path(path, |_| false, TRANSIT_CLEARANCE).expect("a transit"))
        } else {
            None
        };
        let walls = RacingLine::open_through(path, TRANSIT_CLEARANCE)
            .unwrap_or_else(|e| panic!("{path:?}: {e}"));
        let mut pose = Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        };
        let mut outputs = (0.0, 0.0);
        let mut nearest = f64::INFINITY;
        for cycle in 1..400 {
            let estimate = Estimate::exact(pose, outputs);
            let mut wheels = None;
            if let Some(t) = &mut transit {
                match t.step(&estimate, &params, &mut commands) {
                    Step::Race(w) => wheels = Some(w),
                    Step::Commands => {}
                    Step::Over => transit = None,
                }
            }
            let wheels = match wheels {
                Some(w) => w,
                None => loop {
                    let Some(command) = commands.first() else {
                        let (x, y) = path[path.len() - 1].centre();
                        let off = (pose.x - x).hypot(pose.y - y);
                        return (cycle, off, nearest);
                    };
                    let out = control(command, pose, outputs, &params);
                    if !out.done {
                        break out.wheels();
                    }
                    commands.remove(0);
                },
            };
            (pose, outputs) = nominal_step(pose, outputs, (wheels.left, wheels.right), 0.15);
            nearest = nearest.min(walls.wall_distance([pose.x, pose.y]));
        }
        panic!("not there in 400 cycles");
    }

    #[test]
    fn a_turning_path_is_raced_faster_than_its_runs_and_arcs_and_ends_stopped_on_the_last_centre() {
        for steps in ["EEENNN", "EENENNWN", "ENENENE", "EESSSWWN"] {
            let path = path_of(steps);
            let (arcs, arcs_off, _) = drive(&path, false);
            let (raced, raced_off, nearest) = drive(&path, true);
            assert!(
                raced < arcs,
                "{steps}: {raced} cycles raced, {arcs} on the arcs"
            );
            if steps.contains("ENEN") {
                // A staircase: the line runs along the diagonal where the arcs turn at every
                // cell.
                assert!(raced * 10 < arcs * 9, "{steps}: {raced} against {arcs}");
            }
            // Stopped as the runs stop: within the Move's tolerance of the centre.
            assert!(raced_off < 0.2 && arcs_off < 0.2, "{raced_off} {arcs_off}");
            // 0.6 from a wall segment is contact (0.5 radius, walls 0.2 thick).
            assert!(nearest > TRANSIT_CLEARANCE - 0.02, "{steps}: {nearest}");
        }
    }

    #[test]
    fn a_robot_facing_away_from_the_line_keeps_its_commands_until_it_faces_the_line() {
        let path = path_of("EEN");
        let mut transit =
            Transit::for_path(&path, |_| false, TRANSIT_CLEARANCE).expect("a transit");
        let params = ControlParams::default();
        let mut commands = commands_for(&Intent::Follow(path.clone()), &|_| true);
        let at = |theta: f64| {
            Estimate::exact(
                Pose {
                    x: 0.0,
                    y: 0.0,
                    theta,
                },
                (0.0, 0.0),
            )
        };
        // Facing West on the first centre (as when backing out East): the commands drive, the
        // line once relaxed waits.
        for _ in 0..20 {
            let step = transit.step(&at(std::f64::consts::PI), &params, &mut commands);
            assert_eq!(step, Step::Commands);
        }
        assert!(!commands.is_empty(), "the commands in force are kept");
        // Facing East, the way the line goes: joined.
        assert!(matches!(
            transit.step(&at(0.0), &params, &mut commands),
            Step::Race(_)
        ));
        assert!(commands.is_empty(), "the race replaces the commands");
    }

    #[test]
    fn a_path_has_nothing_to_read_once_its_cells_and_those_beyond_their_open_sides_are_known() {
        // A corridor East from the start, two cells, and a branch North from (0, 1).
        let mut map = GridMap::new();
        let open = [
            (Cell::START, Dir::East),
            (Cell::new(0, 1), Dir::East),
            (Cell::new(0, 1), Dir::North),
        ];
        let cells = [Cell::START, Cell::new(0, 1), Cell::new(0, 2)];
        let observe_all = |map: &mut GridMap, cell: Cell| {
            for dir in Dir::ALL {
                let passage = open.iter().any(|&(c, d)| {
                    (c, d) == (cell, dir) || (c.step(d), d.opposite()) == (cell, dir)
                });
                map.observe(cell, dir, if passage { Wall::Open } else { Wall::Closed });
            }
        };
        for cell in cells {
            observe_all(&mut map, cell);
        }
        // The branch's cell still has unknown sides: the runs would read them on the way.
        assert!(!nothing_to_read(&map, &cells));
        observe_all(&mut map, Cell::new(1, 1));
        assert!(nothing_to_read(&map, &cells));
    }

    #[test]
    fn straight_paths_and_paths_through_cells_to_read_are_not_raced() {
        let nothing = |_| false;
        assert!(Transit::for_path(&path_of("EEEE"), nothing, TRANSIT_CLEARANCE).is_none());
        assert!(Transit::for_path(&path_of("N"), nothing, TRANSIT_CLEARANCE).is_none());
        assert!(Transit::for_path(&path_of("EEN"), nothing, TRANSIT_CLEARANCE).is_some());
        let path = path_of("EEN");
        let last = path[path.len() - 1];
        // The last cell may have its ground to read (it is reached at its centre); no other.
        assert!(Transit::for_path(&path, |c| c == last, TRANSIT_CLEARANCE).is_some());
        assert!(Transit::for_path(&path, |c| c == path[1], TRANSIT_CLEARANCE).is_none());
    }
}
