//! The Pathfinder challenge's planning reference: a `planning.out` (`protocol.md` §4.4) for a
//! lab whose one target is the token, so that `planning_score.awk` (§4.7) can score the path
//! file a Pathfinder agent writes (start → token → start, `x y` per line from `0 0`).
//!
//! The original writes no `planning.out` for a lab with fewer than two beacons, and a
//! Pathfinder lab has one. The reference here is the one the original would write for the same
//! lab with two beacons and targets, the start (target 0) and the token (target 1): the map with
//! the two digits, the tour ` 0 1 0` and its length, the shortest way there and back over the
//! cell graph. A path file that goes to the token and back along shortest paths scores 1.
use ciberpath_proto::{Beacon, Lab, Point, Target};

use super::lab_map::{planning_out, PlanningError};

/// The Pathfinder planning reference for a robot starting at `start` (module documentation);
/// `None` when the lab has no target outside the start's cell.
///
/// # Errors
/// As [`planning_out`] (a target off the cell graph's nodes).
pub fn pathfinder_planning_out(lab: &Lab, start: Point) -> Result<Option<String>, PlanningError> {
    let start_cell = Lab::cell_of(start);
    let Some(token) = lab
        .targets
        .iter()
        .find(|t| Lab::cell_of(t.position) != start_cell)
    else {
        return Ok(None);
    };
    let height = lab.beacons.first().map_or(0.0, |b| b.height);
    let marked = |position: Point| {
        (
            Beacon { position, height },
            Target {
                position,
                radius: token.radius,
            },
        )
    };
    let (start_beacon, start_target) = marked(start_cell.centre());
    let (token_beacon, token_target) = marked(token.position);
    let reference = Lab {
        beacons: vec![start_beacon, token_beacon],
        targets: vec![start_target, token_target],
        ..lab.clone()
    };
    planning_out(&reference, start).map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_labs::{lab, p};

    #[test]
    fn the_token_there_and_back_is_the_tour() {
        // Three open cells in a row: start in the left one, the token two cells to the right.
        let mut l = lab(6.0, 2.0, vec![]);
        l.targets = vec![Target {
            position: p(5.0, 1.0),
            radius: 1.0,
        }];
        let out = pathfinder_planning_out(&l, p(1.0, 1.0))
            .expect("on the nodes")
            .expect("a token");
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[lines.len() - 2], " 0 1 0");
        // Two cell moves there and two back, 2 units each.
        assert_eq!(lines[lines.len() - 1], "8.000000");
        assert!(out.contains('0') && out.contains('1'));
    }

    #[test]
    fn a_token_in_the_start_cell_is_no_reference() {
        let mut l = lab(4.0, 2.0, vec![]);
        l.targets = vec![Target {
            position: p(1.0, 1.0),
            radius: 1.0,
        }];
        assert_eq!(pathfinder_planning_out(&l, p(1.0, 1.0)), Ok(None));
    }
}
