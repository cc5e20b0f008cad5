//! The reference maps `mapping.out` (scoring mode 2) and `planning.out` (mode 3), byte for byte
//! (`protocol.md` §4.3–4.4; `cbrobot.cpp:800-973, 980-1253`).
//!
//! The map is a character grid L of h = 4·(int(H)/2) − 1 lines × w = 4·(int(W)/2) − 1 columns
//! (C integer division: 27 × 55 for 28 × 14), centred on the start cell (ix, iy) =
//! ((int)(X₀/2), (int)(Y₀/2)): lab cell (cx, cy) sits at
//! L[2(cy−iy) + h/2][2(cx−ix) + w/2], line 0 at the **bottom** (written last).
//!
//! Fill order, as the original:
//! 1. every blocked passage (`reachable` false between the two centres) gets `|` or `-`; the
//!    left and bottom borders are probed from column 0 and row 0 towards cells outside the lab;
//! 2. the start cell is `X`, and sweeps turn every non-corner space with an `X` 4-neighbour into
//!    `X` until nothing changes;
//! 3. walls with no `X` on either side become spaces again;
//! 4. `mapping.out` marks the start cell `I`; `planning.out` writes digit `'0'+b` at the cell of
//!    target b for b < nBeacons, then the tour (see [`super::cells`]).
//!
//! **Faithful quirks.** The horizontal-wall probes run over `cx < w` (the map width, not the cell
//! count), so they also probe points right of the lab; those never hit a wall in practice. The
//! original's grid is one C array: an index past the end of a line lands on the next line, and
//! the flood's look to the right of the last column reads the first column of the next line. Both
//! are reproduced with a flat row-major buffer; a write outside the whole buffer (undefined in
//! the original) is dropped.

use super::cells::{best_tour, CellGraph, MAXINT};
use crate::geometry::{Sight, WallIndex};
use ciberpath_proto::{Lab, Point};

/// Most beacons for which [`planning_out`] searches the tour: the original tries all (n−1)!
/// orders, which stops being feasible soon after this.
pub const MAX_TOUR_BEACONS: usize = 12;

/// Why `planning.out` cannot be produced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanningError {
    /// Beacon `beacon` is not at a linked cell centre; the original's `cbGraph::dist` asserts
    /// ("could not find node") and aborts the simulator.
    #[error("beacon {beacon} at ({x}, {y}) is not at a linked cell centre of the planning graph")]
    BeaconOffGraph {
        /// Index of the beacon.
        beacon: usize,
        /// Its x coordinate.
        x: f64,
        /// Its y coordinate.
        y: f64,
    },
    /// More than [`MAX_TOUR_BEACONS`] beacons.
    #[error("{count} beacons: the exhaustive tour search is limited to {MAX_TOUR_BEACONS}")]
    TooManyBeacons {
        /// Number of beacons in the lab.
        count: usize,
    },
}

/// The original's `char lmap[h][w]`, as one flat row-major buffer.
struct CharMap {
    w: i64,
    h: i64,
    bytes: Vec<u8>,
}

impl CharMap {
    fn flat(&self, ly: i64, lx: i64) -> Option<usize> {
        let i = ly.checked_mul(self.w)?.checked_add(lx)?;
        usize::try_from(i).ok().filter(|&i| i < self.bytes.len())
    }

    fn get(&self, ly: i64, lx: i64) -> u8 {
        self.flat(ly, lx).map_or(b' ', |i| self.bytes[i])
    }

    fn set(&mut self, ly: i64, lx: i64, c: u8) {
        if let Some(i) = self.flat(ly, lx) {
            self.bytes[i] = c;
        }
    }

    /// Lines from the top (ly = h−1) to the bottom, each ended by `\n`.
    fn render(&self) -> String {
        let mut out = String::with_capacity(self.bytes.len() + self.h as usize);
        for ly in (0..self.h).rev() {
            for lx in 0..self.w {
                out.push(char::from(self.get(ly, lx)));
            }
            out.push('\n');
        }
        out
    }
}

/// Steps 1–3 of the module doc. `None` when the lab is narrower or lower than one cell (the
/// original would declare an array of negative size).
fn explored_map(lab: &Lab, start: Point) -> Option<(CharMap, (i64, i64))> {
    let cells_w = i64::from(lab.width as i32) / 2;
    let cells_h = i64::from(lab.height as i32) / 2;
    if cells_w < 1 || cells_h < 1 {
        return None;
    }
    let (w, h) = (cells_w * 4 - 1, cells_h * 4 - 1);
    let mut map = CharMap {
        w,
        h,
        bytes: vec![b' '; usize::try_from(w * h).ok()?],
    };
    let walls = WallIndex::new(lab);
    let start_cell = Lab::cell_of_truncating(start);
    let (ix, iy) = (i64::from(start_cell.col()), i64::from(start_cell.row()));
    let centre = |cx: i64, cy: i64| Point {
        x: cx as f64 * 2.0 + 1.0,
        y: cy as f64 * 2.0 + 1.0,
    };
    let line = |cy: i64| (cy - iy) * 2 + h / 2;
    let column = |cx: i64| (cx - ix) * 2 + w / 2;

    // 1. Walls: east of every cell, west of column 0, north of every cell, south of row 0.
    for cy in 0..cells_h {
        for cx in 0..cells_w {
            if !walls.reachable(centre(cx, cy), centre(cx + 1, cy)) {
                map.set(line(cy), column(cx) + 1, b'|');
            }
        }
    }
    for cy in 0..cells_h {
        if !walls.reachable(centre(0, cy), centre(-1, cy)) {
            map.set(line(cy), column(0) - 1, b'|');
        }
    }
    for cy in 0..cells_h {
        for cx in 0..w {
            if !walls.reachable(centre(cx, cy), centre(cx, cy + 1)) {
                map.set(line(cy) + 1, column(cx), b'-');
            }
        }
    }
    for cx in 0..w {
        if !walls.reachable(centre(cx, 0), centre(cx, -1)) {
            map.set(line(0) - 1, column(cx), b'-');
        }
    }

    // 2. Flood from the start cell through non-corner spaces.
    map.set(h / 2, w / 2, b'X');
    let mut changed = true;
    while changed {
        changed = false;
        for ly in 1..h - 1 {
            for lx in 1..w {
                if lx % 2 == 0 && ly % 2 == 0 {
                    continue;
                }
                if map.get(ly, lx) == b' '
                    && (map.get(ly, lx + 1) == b'X'
                        || map.get(ly, lx - 1) == b'X'
                        || map.get(ly + 1, lx) == b'X'
                        || map.get(ly - 1, lx) == b'X')
                {
                    changed = true;
                    map.set(ly, lx, b'X');
                }
            }
        }
    }

    // 3. Clear walls that no explored cell sees.
    for ly in 1..h - 1 {
        for lx in 1..w - 1 {
            if map.get(ly, lx) == b'-' && map.get(ly - 1, lx) != b'X' && map.get(ly + 1, lx) != b'X'
            {
                map.set(ly, lx, b' ');
            }
            if map.get(ly, lx) == b'|' && map.get(ly, lx - 1) != b'X' && map.get(ly, lx + 1) != b'X'
            {
                map.set(ly, lx, b' ');
            }
        }
    }
    for lx in 0..w {
        if map.get(0, lx) == b'-' && map.get(1, lx) != b'X' {
            map.set(0, lx, b' ');
        }
    }
    for lx in 0..w {
        if map.get(h - 1, lx) == b'-' && map.get(h - 2, lx) != b'X' {
            map.set(h - 1, lx, b' ');
        }
    }
    for ly in 0..h {
        if map.get(ly, 0) == b'|' && map.get(ly, 1) != b'X' {
            map.set(ly, 0, b' ');
        }
    }
    for ly in 0..h {
        if map.get(ly, w - 1) == b'|' && map.get(ly, w - 2) != b'X' {
            map.set(ly, w - 1, b' ');
        }
    }
    Some((map, (ix, iy)))
}

/// The contents of `mapping.out` for a robot starting at `start` (`protocol.md` §4.3): 27 lines
/// of 55 characters for a 28 × 14 lab, the start cell `I`. Empty for a lab smaller than one cell.
pub fn mapping_out(lab: &Lab, start: Point) -> String {
    let Some((mut map, _)) = explored_map(lab, start) else {
        return String::new();
    };
    let (w, h) = (map.w, map.h);
    map.set(h / 2, w / 2, b'I');
    map.render()
}

/// The contents of `planning.out` for a robot starting at `start` (`protocol.md` §4.4): the map
/// with target digits, then — only when there are at least 2 beacons — the best tour line
/// (` 0 i j … 0`) and its length (`%f`). With fewer than 2 beacons the original appends nothing,
/// so the file is the map alone. Empty for a lab smaller than one cell.
///
/// # Errors
/// [`PlanningError::BeaconOffGraph`] when, with ≥ 2 beacons, a beacon is not at a linked cell
/// centre (the original aborts); [`PlanningError::TooManyBeacons`] beyond [`MAX_TOUR_BEACONS`].
pub fn planning_out(lab: &Lab, start: Point) -> Result<String, PlanningError> {
    let n = lab.beacons.len();
    if n > MAX_TOUR_BEACONS {
        return Err(PlanningError::TooManyBeacons { count: n });
    }
    let Some((mut map, (ix, iy))) = explored_map(lab, start) else {
        return Ok(String::new());
    };
    let (w, h) = (map.w, map.h);
    // Digits for targets 0..nBeacons (the original reads Target(b) for each beacon index b; a
    // beacon without a matching target is undefined there and skipped here).
    for (b, target) in lab.targets.iter().enumerate().take(n) {
        let target_cell = Lab::cell_of_truncating(target.position);
        let (tx, ty) = (target_cell.col(), target_cell.row());
        let digit = b'0'.wrapping_add(b as u8);
        map.set(
            (i64::from(ty) - iy) * 2 + h / 2,
            (i64::from(tx) - ix) * 2 + w / 2,
            digit,
        );
    }
    let mut out = map.render();
    if n >= 2 {
        let graph = CellGraph::new(lab);
        let mut nodes = Vec::with_capacity(n);
        for (b, beacon) in lab.beacons.iter().enumerate() {
            let p = beacon.position;
            let node = graph.node_at(p).ok_or(PlanningError::BeaconOffGraph {
                beacon: b,
                x: p.x,
                y: p.y,
            })?;
            nodes.push(node);
        }
        let mut dist = vec![vec![MAXINT; n]; n];
        for bi in 0..n {
            for bf in bi + 1..n {
                let d = graph.dist(nodes[bi], nodes[bf]);
                dist[bi][bf] = d;
                dist[bf][bi] = d;
            }
        }
        let (tour, length) = best_tour(&dist);
        for b in tour {
            out.push_str(&format!(" {b}"));
        }
        out.push_str(&format!("\n{length:.6}\n"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ciberpath_proto::{Beacon, Target};

    use crate::test_labs::{lab, p, rect};

    fn with_beacons(mut l: Lab, at: &[(f64, f64)]) -> Lab {
        for &(x, y) in at {
            l.beacons.push(Beacon {
                position: p(x, y),
                height: 4.0,
            });
            l.targets.push(Target {
                position: p(x, y),
                radius: 1.0,
            });
        }
        l
    }

    #[test]
    fn two_by_one_lab_map() {
        // 2 × 1 cells, wall between them; start in the left cell. The frame is 3 lines × 7
        // columns centred on the start; the right cell is unreachable and stays blank, so the
        // dividing wall is kept (the start cell sees it) but the right cell's borders are not.
        let l = lab(4.0, 2.0, vec![rect(1.9, 0.0, 2.1, 2.0)]);
        let got = mapping_out(&l, p(1.0, 1.0));
        assert_eq!(got, "   -   \n  |I|  \n   -   \n");
    }

    #[test]
    fn open_passages_between_explored_cells_are_x() {
        let l = lab(4.0, 2.0, vec![]);
        assert_eq!(mapping_out(&l, p(3.0, 1.0)), " - -   \n|XXI|  \n - -   \n");
    }

    #[test]
    fn lab_smaller_than_a_cell_gives_nothing() {
        assert_eq!(mapping_out(&lab(1.0, 14.0, vec![]), p(0.5, 0.5)), "");
    }

    #[test]
    fn planning_marks_targets_and_appends_the_tour() {
        // 3 × 1 open corridor, beacons at the two ends and the middle.
        let l = with_beacons(lab(6.0, 2.0, vec![]), &[(1.0, 1.0), (5.0, 1.0), (3.0, 1.0)]);
        let got = planning_out(&l, p(1.0, 1.0)).expect("beacons on cell centres");
        let expected_map = concat!(
            "     - - - \n", //
            "    |0X2X1|\n",
            "     - - - \n",
        );
        assert_eq!(got, format!("{expected_map} 0 1 2 0\n8.000000\n"));
    }

    #[test]
    fn planning_with_one_beacon_has_no_tour_lines() {
        let l = with_beacons(lab(4.0, 2.0, vec![]), &[(1.0, 1.0)]);
        let got = planning_out(&l, p(1.0, 1.0)).expect("one beacon");
        assert_eq!(got, "   - - \n  |0XX|\n   - - \n");
    }

    #[test]
    fn unreachable_beacon_gives_an_empty_tour_of_maxint() {
        let l = with_beacons(
            lab(6.0, 2.0, vec![rect(3.9, 0.0, 4.1, 2.0)]),
            &[(1.0, 1.0), (5.0, 1.0)],
        );
        // (5,1) is isolated: not a node at all, so the original aborts.
        assert_eq!(
            planning_out(&l, p(1.0, 1.0)),
            Err(PlanningError::BeaconOffGraph {
                beacon: 1,
                x: 5.0,
                y: 1.0
            })
        );
        // Two separate linked pairs: both beacons are nodes but not connected.
        let l = with_beacons(
            lab(8.0, 2.0, vec![rect(3.9, 0.0, 4.1, 2.0)]),
            &[(1.0, 1.0), (7.0, 1.0)],
        );
        let got = planning_out(&l, p(1.0, 1.0)).expect("both are nodes");
        assert!(got.ends_with("\n\n2147483647.000000\n"), "{got:?}");
    }

    #[test]
    fn off_centre_beacon_is_an_error() {
        let l = with_beacons(lab(6.0, 2.0, vec![]), &[(1.0, 1.0), (4.0, 1.0)]);
        assert!(matches!(
            planning_out(&l, p(1.0, 1.0)),
            Err(PlanningError::BeaconOffGraph { beacon: 1, .. })
        ));
    }
}
