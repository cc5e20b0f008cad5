//! The control challenge (rmi-2122 C1, scoring mode 1, `protocol.md` §4.2): learn the closed
//! loop of the lab while driving it, then lap it as fast as the arcs allow, for the whole run,
//! never lighting EndLed (that would throw the lap points away).
//!
//! The simulator scores +10 for every cell of its reference loop entered in order: from the start
//! cell one step East, then at every cell the first open way of straight, right, left (the
//! 2026 order; 2022 tries right first — on a lab whose loop is one corridor, every cell has one way
//! on and both orders give the same loop), until the start cell again. [`Lapper`] walks the same
//! rule on the [`GridMap`] the perception stage fills:
//!
//! * **The route** ([`Lapper::route`]): the loop's cells known so far, start first. After each
//!   map update it is extended as far as the known walls decide the rule (a wall still Unknown
//!   before the first Open one stops it); it is **closed** when the rule leads back to the start
//!   cell.
//! * **The lap index**: cell k of the run's walk is `route[k mod n]` once closed; the robot's
//!   index advances when its estimated pose enters the next cell.
//! * **The commands**: the route from the robot's cell as one [`Intent::Follow`] (runs and
//!   quarter-turn arcs of [`commands_for`], every cell taken as visited, so corners get up to
//!   [`crate::plan::MAX_CORNER_RADIUS`]); while the last, stopping run is in force and the route
//!   goes on past its end, the route from that run's cell as an [`Intent::Continue`], so the
//!   robot does not stop. Once closed, each plan reaches one lap further.
//! * **The racing line**: once closed, the [`RacingLine`] through the route's cells at
//!   [`RACE_CLEARANCE`] (computed over the next cycles, [`LINE_BUDGET_PER_CYCLE`] at a time)
//!   and its follower ([`Race`]). The robot goes on with the commands until a
//!   join tried ahead is safe ([`Race::join_is_safe`]), then follows the line for the rest of the
//!   run; a collision leaves it for the re-centring, and it is joined again the same way. Where
//!   no line can be made (the checks of [`RacingLine::through`]), it laps on the runs and arcs.
//! * Where the rule needs a wall nobody has seen, the robot stops and looks at it
//!   ([`LOOKS_PER_SIDE`] times, then the wall is taken as closed). A collision ([`MapUpdate`]'s
//!   bump) re-centres the robot in its cell and the route is planned again from there.
use crate::control::{control, Command, ControlParams, Wheels, COMMANDS_PER_CYCLE};
use crate::estimate::Estimate;
use crate::map::{Cell, Dir, GridMap, MapUpdate, Wall};
use crate::plan::{commands_for, Intent};
use crate::race::{Race, RaceParams};
use crate::racing_line::{LineBuilder, RacingLine};

/// The clearance (lab units) the racing line keeps from the wall segments: 0.6 is contact
/// ([`crate::racing_line`]); the rest is the margin for the pose estimate's error and the
/// follower's.
pub const RACE_CLEARANCE: f64 = 0.75;

/// Point moves of the racing line's relaxation per cycle ([`LineBuilder::advance`]): about
/// 0.6 ms in a release build, the whole line (about 140 000 on the official loop) over 14 cycles.
pub const LINE_BUDGET_PER_CYCLE: usize = 10_000;

/// How often a side the rule needs is looked at before it is taken as closed.
pub const LOOKS_PER_SIDE: u32 = 2;

/// The lap driver: see the module documentation.
#[derive(Debug, Clone, Default)]
pub struct Lapper {
    /// The loop's cells known so far, start first (never the start again at the end).
    route: Vec<Cell>,
    /// The rule led back to the start: `route` is the whole loop.
    closed: bool,
    /// Walk index of the robot's cell.
    at: usize,
    /// Walk index of the last cell of the commands in force.
    planned_to: usize,
    /// The commands in force, the first one running.
    commands: Vec<Command>,
    /// Looks taken at each (cell, side), in order of the first look.
    looks: Vec<(Cell, Dir, u32)>,
    /// The racing line's follower, once the loop is closed.
    race: Option<Race>,
    /// The racing line being computed, once the loop is closed.
    builder: Option<LineBuilder>,
    /// No racing line could be made through the closed loop: lap on the runs and arcs.
    race_refused: bool,
    /// On the racing line (joined where [`Race::join_is_safe`]; left on a collision).
    racing: bool,
}

impl Lapper {
    /// A lapper at the start cell, knowing nothing of the loop.
    pub fn new() -> Lapper {
        Lapper {
            route: vec![Cell::START],
            ..Lapper::default()
        }
    }

    /// The loop's cells known so far, start first.
    pub fn route(&self) -> &[Cell] {
        &self.route
    }

    /// Whether the whole loop is known.
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// Loop cells entered since the start (the robot's walk index).
    pub fn cells_entered(&self) -> usize {
        self.at
    }

    /// The racing line, once the loop is closed.
    pub fn racing_line(&self) -> Option<&RacingLine> {
        self.race.as_ref().map(Race::line)
    }

    /// Whether the robot is following the racing line.
    pub fn racing(&self) -> bool {
        self.racing
    }

    /// The command in force, for reports.
    pub fn command(&self) -> Option<&Command> {
        self.commands.first()
    }

    /// Cell `k` of the walk (`None` beyond the route known so far).
    fn walk(&self, k: usize) -> Option<Cell> {
        if self.closed {
            self.route.get(k % self.route.len()).copied()
        } else {
            self.route.get(k).copied()
        }
    }

    /// The direction of the step into walk cell `k` (East into the start's first step, and at
    /// the start itself: the robot starts facing East).
    fn arrival(&self, k: usize) -> Dir {
        match (k.checked_sub(1).and_then(|j| self.walk(j)), self.walk(k)) {
            (Some(a), Some(b)) => a.dir_to(b).unwrap_or(Dir::East),
            _ => Dir::East,
        }
    }

    /// One running cycle after the map update: the powers, from the commands in force (planned
    /// again as the route grows). `params`: this cycle's control parameters.
    pub fn drive(
        &mut self,
        map: &GridMap,
        update: &MapUpdate,
        estimate: &Estimate,
        params: &ControlParams,
    ) -> Wheels {
        let pose = estimate.pose;
        self.extend(map);
        if self.closed && self.race.is_none() && !self.race_refused {
            self.build_line(params);
        }
        if let Some(next) = self.walk(self.at + 1) {
            if Cell::containing(pose.x, pose.y) == Some(next) {
                self.at += 1;
            }
        }
        if let Some(bump) = update.bump {
            self.commands = commands_for(
                &Intent::Centre {
                    cell: bump.cell,
                    facing: bump.facing(),
                },
                &|_| true,
            );
            self.planned_to = self.at;
            self.racing = false;
        }
        if let Some(race) = &mut self.race {
            if !self.racing && update.bump.is_none() && race.join_is_safe(estimate) {
                race.rejoin();
                self.commands.clear();
                self.racing = true;
            }
            if self.racing {
                return race.wheels(estimate);
            }
        }
        self.plan_ahead(pose);
        for _ in 0..COMMANDS_PER_CYCLE {
            if self.commands.is_empty() {
                self.plan_from_rest(map);
            }
            let Some(command) = self.commands.first().copied() else {
                return Wheels::STOP;
            };
            if command == Command::Stop {
                self.commands.remove(0);
                return control(&command, pose, estimate.motor_outputs, params).wheels();
            }
            let out = control(&command, pose, estimate.motor_outputs, params);
            if !out.done {
                return out.wheels();
            }
            self.commands.remove(0);
        }
        Wheels::STOP
    }

    /// One cycle's share of the racing line's computation, started at the first; the follower
    /// once it is done, or no race if the line is refused.
    fn build_line(&mut self, params: &ControlParams) {
        let builder = match &mut self.builder {
            Some(builder) => builder,
            None => match LineBuilder::new(&self.route, RACE_CLEARANCE) {
                Ok(builder) => self.builder.insert(builder),
                Err(_) => {
                    self.race_refused = true;
                    return;
                }
            },
        };
        match builder.advance(LINE_BUDGET_PER_CYCLE) {
            None => {}
            Some(Ok(line)) => {
                self.race = Some(Race::new(line, RaceParams::at_power(params.max_power)));
                self.builder = None;
            }
            Some(Err(_)) => {
                self.race_refused = true;
                self.builder = None;
            }
        }
    }

    /// The walk from index `from` to the last one planned ahead: to the end of the route, or,
    /// once closed, one lap beyond `from`.
    fn walk_from(&self, from: usize) -> Vec<Cell> {
        let to = if self.closed {
            from + self.route.len()
        } else {
            self.route.len() - 1
        };
        (from..=to).filter_map(|k| self.walk(k)).collect()
    }

    /// On the last, stopping run of the commands, with the route going on past its end: the
    /// route from that run's cell, without stopping there.
    fn plan_ahead(&mut self, pose: crate::ir_model::Pose) {
        let [Command::Move {
            target,
            heading,
            stop_at_target: true,
        }] = self.commands[..]
        else {
            return;
        };
        if self.walk(self.planned_to + 1).is_none()
            || Cell::containing(target[0], target[1]) != self.walk(self.planned_to)
        {
            return;
        }
        let (s, c) = heading.sin_cos();
        let room = (target[0] - pose.x) * c + (target[1] - pose.y) * s;
        if room <= 0.0 {
            return;
        }
        let path = self.walk_from(self.planned_to);
        self.planned_to += path.len() - 1;
        let arrival = Dir::from_heading_deg(heading.to_degrees());
        self.commands = commands_for(
            &Intent::Continue {
                path,
                arrival,
                room,
            },
            &|_| true,
        );
    }

    /// With no command left (the robot stands on walk cell `at`): the route from there, or a
    /// look at the side the rule needs.
    fn plan_from_rest(&mut self, map: &GridMap) {
        let path = self.walk_from(self.at);
        if path.len() > 1 {
            self.planned_to = self.at + path.len() - 1;
            self.commands = commands_for(&Intent::Follow(path), &|_| true);
            return;
        }
        let Some(&end) = self.route.last() else {
            return;
        };
        let arrival = self.arrival(self.route.len() - 1);
        let side = self
            .options(arrival)
            .into_iter()
            .find(|&dir| map.wall(end, dir) == Wall::Unknown);
        if let Some(side) = side {
            let looks = match self.looks.iter_mut().find(|l| (l.0, l.1) == (end, side)) {
                Some(entry) => {
                    entry.2 += 1;
                    entry.2
                }
                None => {
                    self.looks.push((end, side, 1));
                    1
                }
            };
            if looks <= LOOKS_PER_SIDE {
                self.commands = commands_for(&Intent::Look(side), &|_| true);
                return;
            }
        }
        // Nothing to look at, or looked at enough: hold one cycle and ask again.
        self.commands = vec![Command::Stop];
    }

    /// The rule's order of ways on, arriving along `arrival`: straight, right, left.
    fn options(&self, arrival: Dir) -> [Dir; 3] {
        [arrival, arrival.right(), arrival.left()]
    }

    /// Extends the route as far as the known walls decide the rule (a side looked at
    /// [`LOOKS_PER_SIDE`] times and still unknown counts as closed).
    fn extend(&mut self, map: &GridMap) {
        while !self.closed {
            let Some(&end) = self.route.last() else {
                return;
            };
            let next = if self.route.len() == 1 {
                // The reference loop's first step is East, without looking.
                Some(Dir::East)
            } else {
                self.rule(map, end, self.arrival(self.route.len() - 1))
            };
            let Some(dir) = next else {
                return;
            };
            let cell = end.step(dir);
            if cell == Cell::START {
                self.closed = true;
            } else if self.route.contains(&cell) || self.route.len() > 1024 {
                // The rule cycles away from the start (a misread wall): keep what is known.
                return;
            } else {
                self.route.push(cell);
            }
        }
    }

    /// The way on from `cell` arriving along `arrival`, when the known walls decide it.
    fn rule(&self, map: &GridMap, cell: Cell, arrival: Dir) -> Option<Dir> {
        for dir in self.options(arrival) {
            match map.wall(cell, dir) {
                Wall::Open => return Some(dir),
                Wall::Closed => {}
                Wall::Unknown => {
                    let looked = self
                        .looks
                        .iter()
                        .any(|l| (l.0, l.1) == (cell, dir) && l.2 > LOOKS_PER_SIDE);
                    if !looked {
                        return None;
                    }
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 2 × 2 ring from the start: (0, 0) → (0, 1) → (1, 1) → (1, 0) → back, every wall
    /// known except `unknown`.
    fn ring(unknown: Option<(Cell, Dir)>) -> GridMap {
        let mut map = GridMap::new();
        let ring = [
            Cell::new(0, 0),
            Cell::new(0, 1),
            Cell::new(1, 1),
            Cell::new(1, 0),
        ];
        for cell in ring {
            for dir in Dir::ALL {
                if Some((cell, dir)) == unknown {
                    continue;
                }
                let open = ring.contains(&cell.step(dir));
                map.observe(cell, dir, if open { Wall::Open } else { Wall::Closed });
            }
        }
        map
    }

    #[test]
    fn the_rule_learns_the_ring_and_closes_it_at_the_start() {
        let mut lapper = Lapper::new();
        lapper.extend(&ring(None));
        let expected = [(0, 0), (0, 1), (1, 1), (1, 0)].map(|(r, c)| Cell::new(r, c));
        assert_eq!(lapper.route(), &expected);
        assert!(lapper.closed());
        // Once closed the walk wraps: cell 4 is the start again, 5 the first step East.
        assert_eq!(lapper.walk(4), Some(Cell::START));
        assert_eq!(lapper.walk(5), Some(Cell::new(0, 1)));
        assert_eq!(lapper.arrival(4), Dir::South);
        assert_eq!(lapper.walk_from(2).len(), 5, "one lap ahead");
    }

    #[test]
    fn an_unknown_wall_before_the_first_open_one_stops_the_route_until_looked_at() {
        // At (0, 1), arriving East, straight on (East) is the first way the rule tries.
        let blind = (Cell::new(0, 1), Dir::East);
        let map = ring(Some(blind));
        let mut lapper = Lapper::new();
        lapper.extend(&map);
        assert_eq!(lapper.route(), &[Cell::START, Cell::new(0, 1)]);
        assert!(!lapper.closed());
        assert_eq!(lapper.walk(2), None);
        // Standing there with nothing to drive, it looks at that side, twice, then takes it as
        // closed and the rule goes on (left, North).
        lapper.at = 1;
        for _ in 0..LOOKS_PER_SIDE {
            lapper.commands.clear();
            lapper.plan_from_rest(&map);
            assert_eq!(
                lapper.commands,
                commands_for(&Intent::Look(Dir::East), &|_| true)
            );
        }
        lapper.commands.clear();
        lapper.plan_from_rest(&map);
        assert_eq!(lapper.commands, vec![Command::Stop]);
        lapper.extend(&map);
        assert!(lapper.closed());
        assert_eq!(lapper.route().len(), 4);
    }

    #[test]
    fn the_route_is_driven_as_runs_and_arcs_from_the_robot_cell() {
        let mut lapper = Lapper::new();
        lapper.extend(&ring(None));
        lapper.plan_from_rest(&ring(None));
        assert_eq!(lapper.planned_to, 4, "one lap, back to the start");
        let arcs = lapper
            .commands
            .iter()
            .filter(|c| matches!(c, Command::Arc { .. }))
            .count();
        assert_eq!(arcs, 3, "the three corners inside the lap are arcs");
    }

    #[test]
    fn once_closed_the_loop_is_lapped_on_its_racing_line_clear_of_the_walls() {
        // A 2 × 3 ring, every wall known: the rule closes it at once.
        let ring = crate::racing_line::tests::route_of("EENWWS");
        let mut map = GridMap::new();
        for (k, &cell) in ring.iter().enumerate() {
            let n = ring.len();
            for dir in Dir::ALL {
                let beyond = cell.step(dir);
                let open = beyond == ring[(k + 1) % n] || beyond == ring[(k + n - 1) % n];
                map.observe(cell, dir, if open { Wall::Open } else { Wall::Closed });
            }
        }
        let mut lapper = Lapper::new();
        let (mut pose, mut outputs) = (
            crate::ir_model::Pose {
                x: 0.0,
                y: 0.0,
                theta: 0.0,
            },
            (0.0, 0.0),
        );
        let (mut racing_from, mut nearest) = (None, f64::INFINITY);
        let update = MapUpdate::default();
        for cycle in 0..400 {
            let estimate = Estimate::exact(pose, outputs);
            let wheels = lapper.drive(&map, &update, &estimate, &ControlParams::default());
            if lapper.racing() {
                racing_from.get_or_insert(cycle);
                let line = lapper.racing_line().expect("a line");
                nearest = nearest.min(line.wall_distance([pose.x, pose.y]));
            }
            (pose, outputs) =
                crate::control::nominal_step(pose, outputs, (wheels.left, wheels.right), 0.15);
        }
        assert!(lapper.closed());
        // The line is computed over the first cycles, then joined and kept.
        let racing_from = racing_from.expect("on the racing line");
        assert!(racing_from < 40, "racing from cycle {racing_from}");
        assert!(lapper.racing());
        assert!(nearest > 0.7, "{nearest}");
        // Every cell entered in order, a lap within 10 % of the line's ideal time
        // (L + Θ/2) / 0.15 from the join on.
        let line = lapper.racing_line().expect("a line");
        let ideal = (line.length() + line.turning() / 2.0) / 0.15;
        let laps = (f64::from(400 - racing_from) / (ideal * 1.1)).floor() as usize;
        assert!(laps >= 3, "{ideal}");
        assert!(
            lapper.cells_entered() >= laps * ring.len(),
            "{} cells, {laps} laps of {ideal} cycles",
            lapper.cells_entered()
        );
    }
}
