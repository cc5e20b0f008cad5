//! The command planner: what the decision stage intends ([`Intent`]) as the commands the
//! controller runs ([`Command`], see [`crate::control`]).
//!
//! * [`Intent::Follow`] a path (which starts at the robot's cell): one Move per straight run, the
//!   last one stopping on the path's last cell. A quarter turn inside the path is taken as an
//!   [`Command::Arc`] of radius [`CORNER_RADIUS`] around the corner of the turning cell, so the
//!   robot does not stop there; any other change of direction stops and turns in place. A path
//!   with nothing to drive (one cell: "stay") holds still for one cycle, after which the decision
//!   stage is asked again.
//! * [`Intent::Look`] at a side: turn in place to face it, then hold still for two cycles so the
//!   sensors read it.
//! * [`Intent::Centre`]: drive to the centre of a cell along a direction and stop there.
//!
//! The arc is safe in any cell: its centre is the inner corner of the turn (0.9 from the cell
//! centre along both axes, where the wall faces meet), so the robot's centre stays 0.9 from that
//! corner and farther from every other wall face of the cell (`physics.md` §1.3, §1.6).
use crate::control::Command;
use crate::map::{Cell, Dir};

/// Radius of the arcs on which corners are taken (the distance from a cell centre to its wall
/// faces, so the arc is centred on the inner corner).
pub const CORNER_RADIUS: f64 = 0.9;

/// What the decision stage wants done: the command planner's input.
#[derive(Debug, Clone, PartialEq, Eq)]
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
    /// Follow this path, from the robot's cell on.
    Follow(Vec<Cell>),
}

/// The commands for `intent`: see the module documentation.
pub fn commands_for(intent: &Intent) -> Vec<Command> {
    match intent {
        Intent::Centre { cell, facing } => {
            let (x, y) = cell.centre();
            vec![Command::Move {
                target: [x, y],
                heading: dir_heading(*facing),
                stop_at_target: true,
            }]
        }
        Intent::Look(side) => vec![
            Command::Rotate {
                heading: dir_heading(*side),
            },
            Command::Stop,
            Command::Stop,
        ],
        Intent::Follow(path) => {
            let commands = path_commands(path);
            if commands.is_empty() {
                vec![Command::Stop]
            } else {
                commands
            }
        }
    }
}

/// The runs and corners of `path` (empty when there is nothing to drive; a step between cells
/// that are not neighbours ends the plan there).
fn path_commands(path: &[Cell]) -> Vec<Command> {
    let mut commands = Vec::new();
    let mut i = 0;
    while i + 1 < path.len() {
        let Some(dir) = path[i].dir_to(path[i + 1]) else {
            return commands;
        };
        let mut end = i + 1;
        while end + 1 < path.len() && path[end].dir_to(path[end + 1]) == Some(dir) {
            end += 1;
        }
        let heading = dir_heading(dir);
        let (cx, cy) = path[end].centre();
        let turn = path
            .get(end + 1)
            .and_then(|next| path[end].dir_to(*next))
            .filter(|next| *next == dir.left() || *next == dir.right());
        match turn {
            Some(next) => {
                let (dx, dy) = delta(dir);
                let (nx, ny) = delta(next);
                let r = CORNER_RADIUS;
                commands.push(Command::Move {
                    target: [cx - r * dx, cy - r * dy],
                    heading,
                    stop_at_target: false,
                });
                commands.push(Command::Arc {
                    centre: [cx - r * dx + r * nx, cy - r * dy + r * ny],
                    radius: r,
                    left: next == dir.left(),
                    to_heading: dir_heading(next),
                });
            }
            None => commands.push(Command::Move {
                target: [cx, cy],
                heading,
                stop_at_target: true,
            }),
        }
        i = end;
    }
    commands
}

/// The unit vector (x, y) of a direction.
fn delta(dir: Dir) -> (f64, f64) {
    let (dr, dc) = dir.delta();
    (f64::from(dc), f64::from(dr))
}

/// The heading of a direction in radians.
fn dir_heading(dir: Dir) -> f64 {
    dir.heading_deg().to_radians()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn follow(cells: &[(i32, i32)]) -> Vec<Command> {
        let path = cells.iter().map(|&(r, c)| Cell::new(r, c)).collect();
        commands_for(&Intent::Follow(path))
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
    fn a_quarter_turn_is_an_arc_around_the_inner_corner_without_stopping() {
        // East two cells, then North one: the turn is in (0, 2), around its north-west corner.
        assert_eq!(
            follow(&[(0, 0), (0, 1), (0, 2), (1, 2)]),
            vec![
                Command::Move {
                    target: [4.0 - 0.9, 0.0],
                    heading: 0.0,
                    stop_at_target: false,
                },
                Command::Arc {
                    centre: [4.0 - 0.9, 0.9],
                    radius: 0.9,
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
            commands_for(&Intent::Look(Dir::West)),
            vec![
                Command::Rotate {
                    heading: dir_heading(Dir::West)
                },
                Command::Stop,
                Command::Stop
            ]
        );
        assert_eq!(
            commands_for(&Intent::Centre {
                cell: Cell::new(-1, 2),
                facing: Dir::South,
            }),
            vec![Command::Move {
                target: [4.0, -2.0],
                heading: dir_heading(Dir::South),
                stop_at_target: true,
            }]
        );
    }
}
