//! The command planner: what the decision stage intends ([`Intent`]) as the commands the
//! controller runs ([`Command`], see [`crate::control`]).
//!
//! * [`Intent::Follow`] a path (which starts at the robot's cell): one Move per straight run, the
//!   last one stopping on the path's last cell. A quarter turn inside the path is taken as an
//!   [`Command::Arc`] (see the radii below), so the robot does not stop there; a U-turn stops and
//!   turns in place. A path with nothing to drive (one cell: "stay") holds still for one cycle,
//!   after which the decision stage is asked again.
//! * [`Intent::Continue`] a path from the run in progress: the robot is running towards the
//!   centre of the path's first cell, and a quarter turn there is an arc that starts before that
//!   centre, within the room left.
//! * [`Intent::Look`] at a side: turn in place to face it, then hold still for two cycles so the
//!   sensors read it.
//! * [`Intent::Centre`]: drive to the centre of a cell along a direction and stop there.
//! * [`Intent::Retreat`]: back to a point along the direction faced and stop there.
//!
//! # Arcs
//!
//! A corner in cell c (centre (cx, cy)), from run direction d to n, is a quarter circle of radius
//! R tangent to both centre lines: from c − R·d to c + R·n around c − R·d + R·n. It is safe for
//! any R up to [`MAX_CORNER_RADIUS`] (`physics.md` §1.3, §1.6, §4): the robot's centre keeps
//! 0.9 from the outer wall faces of c, and from the inner corner (c + 0.9·(n − d), where the
//! wall faces meet) it keeps R − √2·(R − 0.9) ≥ 0.69, which leaves the robot's radius 0.5 and a
//! margin. A larger R is faster (the outer wheel is at full power, so the speed is
//! 0.15 / (1 + 1/(2R)), [`crate::control::arc_speed`]), but:
//!
//! * the arc passes the cell's centre at (√2 − 1)·R, and the ground sensor sees a target only
//!   within 0.5 of its centre (`physics.md` §7): in a cell not visited yet, R is at most
//!   [`UNVISITED_CORNER_RADIUS`], so that passing through it still reads its ground;
//! * the arc takes R of the straight before it and R of the one after: two corners share the
//!   run between them, and the first corner of a [`Intent::Continue`] has only the room left.
//!
//! A corner with less than [`MIN_CORNER_RADIUS`] of room stops and turns in place instead.
use crate::control::Command;
use crate::map::{Cell, Dir};

/// The largest corner radius, in a visited cell.
pub const MAX_CORNER_RADIUS: f64 = 1.4;
/// The largest corner radius in a cell not visited yet: the arc passes within
/// (√2 − 1)·0.8 = 0.33 of its centre, where the ground sensor reads its target.
pub const UNVISITED_CORNER_RADIUS: f64 = 0.8;
/// Below this radius a corner is taken by stopping and turning in place.
pub const MIN_CORNER_RADIUS: f64 = 0.25;
/// Room kept between the robot and the start of an arc begun from the run in progress (what the
/// robot travels while the decision is taken).
pub const ARC_START_MARGIN: f64 = 0.1;

/// What the decision stage wants done: the command planner's input.
#[derive(Debug, Clone, PartialEq)]
pub enum Intent {
    /// Drive to the centre of `cell` and stop there, facing `facing`.
    Centre {
        /// The cell (the robot's).
        cell: Cell,
        /// The direction to drive and face.
        facing: Dir,
    },
    /// Turn to face this side of the robot's cell and hold still to read it.
    Look(Dir),
    /// Drive back to `target`, facing `facing`, and stop there.
    Retreat {
        /// The point to back to.
        target: [f64; 2],
        /// The direction faced.
        facing: Dir,
    },
    /// Follow this path, from the robot's cell on.
    Follow(Vec<Cell>),
    /// Follow this path from the run in progress: the robot runs along `arrival` towards the
    /// centre of the path's first cell, `room` (lab units) before it.
    Continue {
        /// The path, from the cell the robot is running to.
        path: Vec<Cell>,
        /// The direction of the run in progress.
        arrival: Dir,
        /// What is left of the run to that cell's centre.
        room: f64,
    },
}

/// The commands for `intent`: see the module documentation. `visited` tells the cells whose
/// ground has been read.
pub fn commands_for(intent: &Intent, visited: &impl Fn(Cell) -> bool) -> Vec<Command> {
    match intent {
        Intent::Centre { cell, facing } => {
            let (x, y) = cell.centre();
            vec![Command::Move {
                target: [x, y],
                heading: dir_heading(*facing),
                stop_at_target: true,
            }]
        }
        Intent::Retreat { target, facing } => vec![Command::Move {
            target: *target,
            heading: dir_heading(*facing),
            stop_at_target: true,
        }],
        Intent::Look(side) => vec![
            Command::Rotate {
                heading: dir_heading(*side),
            },
            Command::Stop,
            Command::Stop,
        ],
        Intent::Follow(path) => {
            let commands = path_commands(path, None, visited);
            if commands.is_empty() {
                vec![Command::Stop]
            } else {
                commands
            }
        }
        Intent::Continue {
            path,
            arrival,
            room,
        } => {
            let commands = path_commands(path, Some((*arrival, *room)), visited);
            if commands.is_empty() {
                vec![Command::Stop]
            } else {
                commands
            }
        }
    }
}

/// A straight run of a path: its direction and the index of its last cell.
#[derive(Debug, Clone, Copy)]
struct Run {
    dir: Dir,
    end: usize,
}

/// The straight runs of `path`, up to the first step between cells that are not neighbours.
fn runs(path: &[Cell]) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    for i in 1..path.len() {
        let Some(dir) = path[i - 1].dir_to(path[i]) else {
            break;
        };
        match runs.last_mut() {
            Some(run) if run.dir == dir => run.end = i,
            _ => runs.push(Run { dir, end: i }),
        }
    }
    runs
}

/// Whether turning from `from` to `to` is a quarter turn.
fn quarter(from: Dir, to: Dir) -> bool {
    to == from.left() || to == from.right()
}

/// The runs and corners of `path` (empty when there is nothing to drive). `entry`: the run in
/// progress towards the path's first cell and the room left to its centre.
fn path_commands(
    path: &[Cell],
    entry: Option<(Dir, f64)>,
    visited: impl Fn(Cell) -> bool,
) -> Vec<Command> {
    let runs = runs(path);
    let corner_limit = |cell: Cell| {
        if visited(cell) {
            MAX_CORNER_RADIUS
        } else {
            UNVISITED_CORNER_RADIUS
        }
    };
    // What the arc ending the previous run took of this run's length.
    let mut taken = 0.0;
    let mut commands = Vec::new();
    if let (Some((arrival, room)), Some(first)) = (entry, runs.first()) {
        if quarter(arrival, first.dir) {
            let length = first_share(&runs, 0);
            let radius = corner_limit(path[0])
                .min(room - ARC_START_MARGIN)
                .min(length);
            if radius >= MIN_CORNER_RADIUS {
                commands.extend(corner(path[0], arrival, first.dir, radius));
                taken = radius;
            }
        }
        if commands.is_empty() && arrival != first.dir {
            // No room for an arc: stop on the first cell's centre, then turn there.
            let (cx, cy) = path[0].centre();
            commands.push(Command::Move {
                target: [cx, cy],
                heading: dir_heading(arrival),
                stop_at_target: true,
            });
        }
    }
    let mut start = 0;
    for (k, run) in runs.iter().enumerate() {
        let heading = dir_heading(run.dir);
        let end = path[run.end];
        let next = runs.get(k + 1).filter(|next| quarter(run.dir, next.dir));
        let radius = next.map(|_| {
            let length = 2.0 * (run.end - start) as f64 - taken;
            corner_limit(end)
                .min(length)
                .min(first_share(&runs, k + 1))
                .max(0.0)
        });
        match (next, radius) {
            (Some(next), Some(r)) if r >= MIN_CORNER_RADIUS => {
                commands.extend(corner(end, run.dir, next.dir, r));
                taken = r;
            }
            _ => {
                let (cx, cy) = end.centre();
                commands.push(Command::Move {
                    target: [cx, cy],
                    heading,
                    stop_at_target: true,
                });
                taken = 0.0;
            }
        }
        start = run.end;
    }
    commands
}

/// How much of run `k`'s length its starting corner may take: all of it when the run ends the
/// path, half when another corner ends it.
fn first_share(runs: &[Run], k: usize) -> f64 {
    let Some(run) = runs.get(k) else {
        return 0.0;
    };
    let begin = if k == 0 { 0 } else { runs[k - 1].end };
    let length = 2.0 * (run.end - begin) as f64;
    match runs.get(k + 1) {
        Some(next) if quarter(run.dir, next.dir) => length / 2.0,
        _ => length,
    }
}

/// The corner in `cell` from `from` to `to` with radius `r`: the run up to the arc's start
/// (passing through it at speed), then the arc.
fn corner(cell: Cell, from: Dir, to: Dir, r: f64) -> [Command; 2] {
    let (cx, cy) = cell.centre();
    let (dx, dy) = delta(from);
    let (nx, ny) = delta(to);
    [
        Command::Move {
            target: [cx - r * dx, cy - r * dy],
            heading: dir_heading(from),
            stop_at_target: false,
        },
        Command::Arc {
            centre: [cx - r * dx + r * nx, cy - r * dy + r * ny],
            radius: r,
            left: to == from.left(),
            to_heading: dir_heading(to),
        },
    ]
}

/// The unit vector (x, y) of a direction.
fn delta(dir: Dir) -> (f64, f64) {
    let (dr, dc) = dir.delta();
    (f64::from(dc), f64::from(dr))
}

/// The heading of a direction in radians.
pub(crate) fn dir_heading(dir: Dir) -> f64 {
    dir.heading_deg().to_radians()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(cells: &[(i32, i32)]) -> Vec<Cell> {
        cells.iter().map(|&(r, c)| Cell::new(r, c)).collect()
    }

    /// Commands for a path through cells none of which is visited yet.
    fn follow(cells: &[(i32, i32)]) -> Vec<Command> {
        commands_for(&Intent::Follow(path(cells)), &|_| false)
    }

    #[test]
    fn a_straight_path_is_one_run_stopping_on_its_last_cell() {
        assert_eq!(
            follow(&[(0, 0), (0, 1), (0, 2), (0, 3)]),
            vec![Command::Move {
                target: [6.0, 0.0],
                heading: 0.0,
                stop_at_target: true,
            }]
        );
    }

    #[test]
    fn a_quarter_turn_is_an_arc_tangent_to_both_runs_without_stopping() {
        // East two cells, then North one: the turn is in (0, 2), not visited, so of radius 0.8.
        let r = UNVISITED_CORNER_RADIUS;
        assert_eq!(
            follow(&[(0, 0), (0, 1), (0, 2), (1, 2)]),
            vec![
                Command::Move {
                    target: [4.0 - r, 0.0],
                    heading: 0.0,
                    stop_at_target: false,
                },
                Command::Arc {
                    centre: [4.0 - r, r],
                    radius: r,
                    left: true,
                    to_heading: dir_heading(Dir::North),
                },
                Command::Move {
                    target: [4.0, 2.0],
                    heading: dir_heading(Dir::North),
                    stop_at_target: true,
                },
            ]
        );
        // Turning right (South) is an arc the other way.
        let right = follow(&[(0, 0), (0, 1), (-1, 1)]);
        assert!(
            matches!(right[1], Command::Arc { left: false, .. }),
            "{right:?}"
        );
    }

    #[test]
    fn a_visited_corner_takes_the_largest_radius_and_two_corners_share_their_run() {
        let visited = |_: Cell| true;
        // A long run East, a corner North, two cells North, a corner West, a long run West.
        let commands = commands_for(
            &Intent::Follow(path(&[
                (0, 0),
                (0, 1),
                (0, 2),
                (1, 2),
                (2, 2),
                (2, 1),
                (2, 0),
            ])),
            &visited,
        );
        let radii: Vec<f64> = commands
            .iter()
            .filter_map(|c| match c {
                Command::Arc { radius, .. } => Some(*radius),
                _ => None,
            })
            .collect();
        // The 4 units North between the corners hold both at the largest radius.
        assert_eq!(radii, vec![MAX_CORNER_RADIUS, MAX_CORNER_RADIUS]);
        // One cell between two corners: 2 units shared, 1 each.
        let zigzag = commands_for(
            &Intent::Follow(path(&[(0, 0), (0, 1), (1, 1), (1, 2), (1, 3)])),
            &visited,
        );
        let radii: Vec<f64> = zigzag
            .iter()
            .filter_map(|c| match c {
                Command::Arc { radius, .. } => Some(*radius),
                _ => None,
            })
            .collect();
        assert_eq!(radii, vec![1.0, 1.0]);
    }

    #[test]
    fn every_arc_keeps_the_robot_clear_of_the_inner_corner_and_the_outer_walls() {
        for r in [
            MIN_CORNER_RADIUS,
            UNVISITED_CORNER_RADIUS,
            1.0,
            MAX_CORNER_RADIUS,
        ] {
            // The corner in the cell at the origin, East to North: the inner corner at
            // (−0.9, 0.9), the outer wall faces at x = 0.9 and y = −0.9.
            let [_, Command::Arc { centre, radius, .. }] =
                corner(Cell::START, Dir::East, Dir::North, r)
            else {
                panic!("a corner is a run and an arc");
            };
            for k in 0..=90 {
                let a = -std::f64::consts::FRAC_PI_2 + f64::from(k).to_radians();
                let (x, y) = (centre[0] + radius * a.cos(), centre[1] + radius * a.sin());
                assert!((x + 0.9).hypot(y - 0.9) >= 0.5 + 0.19, "r {r}: ({x}, {y})");
                assert!(x <= 0.9 - 0.5 && y >= -0.9 + 0.5, "r {r}: ({x}, {y})");
            }
            // Passing the cell's centre within reach of the ground sensor in an unvisited cell.
            if r <= UNVISITED_CORNER_RADIUS {
                assert!(centre[0].hypot(centre[1]) - radius <= 0.35);
            }
        }
    }

    #[test]
    fn a_continued_run_turns_on_an_arc_within_the_room_left_or_stops_first() {
        // Running North into (0, 0), 0.6 before its centre, then East.
        let intent = |room| Intent::Continue {
            path: path(&[(0, 0), (0, 1)]),
            arrival: Dir::North,
            room,
        };
        let commands = commands_for(&intent(0.6), &|_| false);
        let r = 0.6 - ARC_START_MARGIN;
        assert_eq!(
            commands[..2],
            [
                Command::Move {
                    target: [0.0, -r],
                    heading: dir_heading(Dir::North),
                    stop_at_target: false,
                },
                Command::Arc {
                    centre: [r, -r],
                    radius: r,
                    left: false,
                    to_heading: 0.0,
                },
            ]
        );
        // Too little room: stop on the centre, then the run East (a turn in place).
        let late = commands_for(&intent(0.2), &|_| false);
        assert_eq!(
            late,
            vec![
                Command::Move {
                    target: [0.0, 0.0],
                    heading: dir_heading(Dir::North),
                    stop_at_target: true,
                },
                Command::Move {
                    target: [2.0, 0.0],
                    heading: 0.0,
                    stop_at_target: true,
                },
            ]
        );
    }

    #[test]
    fn a_u_turn_stops_and_turns_in_place() {
        let back = follow(&[(0, 0), (0, 1), (0, 0)]);
        assert_eq!(back.len(), 2);
        assert!(back.iter().all(|c| matches!(
            c,
            Command::Move {
                stop_at_target: true,
                ..
            }
        )));
    }

    #[test]
    fn nothing_to_drive_holds_one_cycle() {
        assert_eq!(follow(&[(0, 0)]), vec![Command::Stop]);
        assert_eq!(follow(&[]), vec![Command::Stop]);
        // Cells that are not neighbours: the plan ends before them.
        assert_eq!(follow(&[(0, 0), (2, 0)]), vec![Command::Stop]);
        assert_eq!(follow(&[(0, 0), (1, 0), (3, 0)]).len(), 1);
    }

    #[test]
    fn a_look_turns_then_holds_and_centre_stops_on_the_centre() {
        assert_eq!(
            commands_for(&Intent::Look(Dir::West), &|_| false),
            vec![
                Command::Rotate {
                    heading: dir_heading(Dir::West)
                },
                Command::Stop,
                Command::Stop
            ]
        );
        assert_eq!(
            commands_for(
                &Intent::Centre {
                    cell: Cell::new(-1, 2),
                    facing: Dir::South,
                },
                &|_| false
            ),
            vec![Command::Move {
                target: [4.0, -2.0],
                heading: dir_heading(Dir::South),
                stop_at_target: true,
            }]
        );
    }
}
