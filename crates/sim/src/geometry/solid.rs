//! Which walls are physical: the one place that decides it (`upstream-2026.md` §1.1, §3, §4.1).
//!
//! At [`Compat::V2026`] a wall of height ≤ 0 is a **floor line**: the original's point distance
//! (collisions, `reachableRobot`), ray distance (IR rays, `reachable`: the control loop, the maze
//! maps, the scoring graph's lines of sight), corner distance (IR corners) and the scoring
//! graph's corners all skip it (`cblab.cpp:96-199`, `cbgraph.cpp:296, 308, 475, 534`). So the
//! simulator builds its geometry from [`physical_lab`], the lab without its lines, and keeps the
//! full lab for what still sees them:
//!
//! * the viewers' and the log's Lab XML, and the line sensor's [`Lab::is_inside`], which ignores
//!   heights;
//! * **beacon occlusion**, whose rule did not change (walls lower than the beacon are skipped,
//!   `cblab.cpp:163-177`): a line still hides a beacon of height ≤ its own, so the index keeps
//!   the lines aside as its floor ([`floor_walls`]) and asks them only for such beacons. Shipped
//!   beacons are 2 to 5 high, so in practice lines never hide one.
//!
//! At [`Compat::V2022`] every wall is physical, whatever its height, as the 2022 original's
//! queries never looked at heights (except beacon occlusion). Removing the skipped walls keeps
//! the order of the others, so every minimum and every tie is the original's.
use std::borrow::Cow;

use ciberpath_proto::{Compat, Lab, Wall};

/// Whether `wall` is an obstacle at `compat`.
fn is_physical(wall: &Wall, compat: Compat) -> bool {
    match compat {
        Compat::V2022 => true,
        Compat::V2026 => wall.height > 0.0,
    }
}

/// The lab as collisions, IR and path searches see it at `compat`: `lab` without the walls that
/// are not physical (borrowed unchanged when there are none, as at 2022 and in every maze lab).
///
/// The simulator uses it for its own geometry; a caller of the lab-wide functions
/// ([`challenge_outputs`](crate::challenge_outputs), [`DistanceField`](crate::graph::DistanceField))
/// passes it to get the level's answers.
pub fn physical_lab(lab: &Lab, compat: Compat) -> Cow<'_, Lab> {
    if lab.walls.iter().all(|wall| is_physical(wall, compat)) {
        return Cow::Borrowed(lab);
    }
    Cow::Owned(Lab {
        walls: lab
            .walls
            .iter()
            .filter(|wall| is_physical(wall, compat))
            .cloned()
            .collect(),
        ..lab.clone()
    })
}

/// The walls [`physical_lab`] leaves out, in lab order (none at 2022).
pub(crate) fn floor_walls(lab: &Lab, compat: Compat) -> Vec<Wall> {
    lab.walls
        .iter()
        .filter(|wall| !is_physical(wall, compat))
        .cloned()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::challenge_outputs::{control_loop, mapping_out};
    use crate::geometry::{Sight, SightLine, WallIndex};
    use crate::graph::DistanceField;
    use crate::test_labs::{lab, p, rect};
    use crate::{ScoringMode, SimOptions, Simulator};
    use ciberpath_proto::{Actions, Grid, GridPosition, Params, Registration, RequestedId};
    use ciberpath_proto::{Point, RobotRegistration};

    /// One start position facing +x, and the options of `scoring` at `compat`.
    fn start_at(x: f64, y: f64, scoring: ScoringMode, compat: Compat) -> (Grid, SimOptions) {
        let grid = Grid {
            positions: vec![GridPosition { x, y, dir_deg: 0.0 }],
        };
        let options = SimOptions {
            scoring,
            seed: 1,
            compat,
        };
        (grid, options)
    }

    /// A 0.2-wide floor line across a 6 × 2 corridor at x = 3.
    fn corridor_with_a_line() -> Lab {
        let mut line = rect(2.9, 0.0, 3.1, 2.0);
        line.height = 0.0;
        lab(6.0, 2.0, vec![line])
    }

    #[test]
    fn lines_are_not_physical_at_2026_only() {
        let mut line = rect(0.0, 0.9, 4.0, 1.1);
        line.height = 0.0;
        let mut sunk = rect(2.0, 0.0, 2.2, 2.0);
        sunk.height = -1.0;
        let wall = rect(1.9, 0.0, 2.1, 1.0);
        let l = lab(4.0, 2.0, vec![line.clone(), wall.clone(), sunk.clone()]);
        assert!(matches!(physical_lab(&l, Compat::V2022), Cow::Borrowed(_)));
        assert!(floor_walls(&l, Compat::V2022).is_empty());
        let solid = physical_lab(&l, Compat::V2026);
        assert_eq!(solid.walls, vec![wall.clone()]);
        assert_eq!((solid.width, solid.height), (4.0, 2.0));
        assert_eq!(floor_walls(&l, Compat::V2026), vec![line, sunk]);
        let maze = lab(4.0, 2.0, vec![wall]);
        assert!(matches!(
            physical_lab(&maze, Compat::V2026),
            Cow::Borrowed(_)
        ));
    }

    #[test]
    fn at_2026_every_query_ignores_a_line_but_a_low_beacon_is_still_hidden() {
        let l = corridor_with_a_line();
        let (old, new) = (
            WallIndex::at(&l, Compat::V2022),
            WallIndex::at(&l, Compat::V2026),
        );
        // Lines of sight (control loop, maze maps, scoring graph).
        assert!(!old.reachable(p(1.0, 1.0), p(5.0, 1.0)));
        assert!(new.reachable(p(1.0, 1.0), p(5.0, 1.0)));
        // Collisions: 0.4 from the line's face, 1.0 from the border.
        assert!(old.wall_distance_below(p(2.5, 1.0), 0.5));
        assert!(!new.wall_distance_below(p(2.5, 1.0), 0.5));
        assert_eq!(new.wall_distance(p(2.5, 1.0)), 1.0);
        // IR: the line's face 0.4 ahead (2022), or the border, which the ray at +π/6 meets
        // first, 1/sin(π/6) = 2 away (2026).
        let ahead = Point { x: 1.0, y: 0.0 };
        assert!((old.ir_walls(p(2.5, 1.0), 0.0, ahead) - 0.4).abs() < 1e-12);
        assert!((new.ir_walls(p(2.5, 1.0), 0.0, ahead) - 2.0).abs() < 1e-12);
        // Beacon occlusion keeps its rule: walls lower than the beacon are skipped.
        let sight = SightLine::new(p(1.0, 1.0), 0.0, p(5.0, 1.0));
        for index in [&old, &new] {
            assert!(
                index.ray_blocked(&sight, Some(0.0)),
                "a line hides a beacon 0 high"
            );
            assert!(!index.ray_blocked(&sight, Some(2.0)), "but not one 2 high");
        }
        assert!(!new.ray_blocked(&sight, None));
    }

    /// Drives a robot from (1, 1) straight at the line for 35 steps; its final x and collisions.
    fn drive_at_the_line(compat: Compat) -> (f64, i64) {
        let (grid, options) = start_at(1.0, 1.0, ScoringMode::Competitive, compat);
        let params = Params {
            motors_noise: 0.0,
            ..Params::default()
        };
        let mut sim = match Simulator::new(corridor_with_a_line(), grid, params, options) {
            Ok(sim) => sim,
            Err(e) => panic!("{e}"),
        };
        let robot = Registration::Robot(RobotRegistration {
            id: RequestedId::Slot(1),
            name: Some("r".into()),
            ir_angles: vec![],
        });
        sim.register(&robot);
        sim.step();
        sim.start();
        sim.step();
        let go = Actions {
            left_motor: Some(0.1),
            right_motor: Some(0.1),
            ..Actions::default()
        };
        for _ in 0..35 {
            sim.begin_step();
            assert!(sim.apply_actions(1, &go).is_ok());
            sim.step();
        }
        let outcome = &sim.robot_outcomes()[0];
        (outcome.final_pose.0, outcome.collisions)
    }

    #[test]
    fn a_robot_drives_over_a_line_at_2026_and_into_it_at_2022() {
        let (x, collisions) = drive_at_the_line(Compat::V2022);
        assert!(
            x < 2.41 && collisions > 0,
            "2022: x {x}, {collisions} collisions"
        );
        let (x, collisions) = drive_at_the_line(Compat::V2026);
        assert!(
            x > 4.0 && collisions == 0,
            "2026: x {x}, {collisions} collisions"
        );
    }

    fn official(path: &str, compat: Compat) -> Lab {
        let bytes = ciberpath_testdata::bytes(&format!("labs/{path}"));
        Lab::parse_bytes_at(&bytes, path, compat).unwrap_or_else(|e| panic!("{path}: {e}"))
    }

    #[test]
    fn pc_2425_at_2026_is_the_rmi_2122_c1_maze_to_every_query() {
        // upstream-2026.md §13: pc-2425/C1 is the rmi-2122 C1 maze plus floor lines, some of
        // them through the cell centres the control loop and the scoring graph go through.
        let pc = official("pc-2425/C1-lab.xml", Compat::V2026);
        let c1 = official("rmi-2122/C1-lab.xml", Compat::V2022);
        let start = p(3.0, 11.0);
        assert_eq!(physical_lab(&pc, Compat::V2026).walls, c1.walls);
        let c1_loop = control_loop(&c1, start, Compat::V2022).expect("C1 has a loop");
        let physical = physical_lab(&pc, Compat::V2026);
        // The 2026 turn order walks the same loop here (`upstream-2026.md` §8.2).
        assert_eq!(control_loop(&physical, start, Compat::V2026), Ok(c1_loop));
        // Taken as obstacles, the lines would change the loop and the map.
        assert_ne!(
            control_loop(&pc, start, Compat::V2026),
            control_loop(&c1, start, Compat::V2022)
        );
        assert_eq!(mapping_out(&physical, start), mapping_out(&c1, start));
        assert_ne!(mapping_out(&pc, start), mapping_out(&c1, start));
        let (ours, theirs) = (
            DistanceField::new(&physical, start),
            DistanceField::new(&c1, start),
        );
        let (index, reference) = (WallIndex::at(&pc, Compat::V2026), WallIndex::new(&c1));
        for i in 0..28 {
            for j in 0..14 {
                let q = p(f64::from(i) + 0.5, f64::from(j) + 0.5);
                assert_eq!(ours.distance(q).to_bits(), theirs.distance(q).to_bits());
                assert_eq!(
                    index.wall_distance(q).to_bits(),
                    reference.wall_distance(q).to_bits()
                );
                let d = Point { x: 0.0, y: 1.0 };
                let ir = index.ir_walls(q, std::f64::consts::FRAC_PI_2, d);
                assert_eq!(
                    ir.to_bits(),
                    reference
                        .ir_walls(q, std::f64::consts::FRAC_PI_2, d)
                        .to_bits()
                );
            }
        }
        // The simulator itself: control scoring finds its loop on the lab with lines.
        let (grid, options) = start_at(3.0, 11.0, ScoringMode::Control, Compat::V2026);
        assert!(Simulator::new(pc, grid, Params::default(), options).is_ok());
    }
}
