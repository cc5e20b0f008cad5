//! The closed tour of the rmi-2122 planning challenges C3–C5 (`protocol.md` §4.4, §4.5), on the
//! agent's map: the shortest tour from target 0 through every other target and back to 0, and
//! the `.path` and `.map` texts that hand it in.
//!
//! # The tour ([`shortest_tour`]), as `planning.out` computes it
//!
//! * The distance between two targets is the shortest path on the 4-connected cell graph, 2 per
//!   step (a cell is 2 lab units), through Open walls, and through Unknown ones too when the
//!   walls still unknown are taken open ([`UnknownAs`]): BFS from each target
//!   ([`distances`]).
//! * Every permutation of targets 1..n−1 is tried, 0 at both ends, in `std::next_permutation`
//!   order from the sorted one ([`next_permutation`]), and the **first** minimum is kept. An
//!   order with a leg that has no path is skipped.
//! * The cells of the tour are the BFS-tree paths of its legs, end to end: a shortest path per
//!   leg, so the tour has `length / 2` steps and never repeats a point twice in a row.
//!
//! With the unknown walls Open the length is a lower bound of the true tour; with them Closed
//! it is the length of a tour the robot knows to exist. When the two are equal (and every
//! target is known) the known tour is the shortest: the tour is *proven*, as the Pathfinder
//! proves its way home ([`crate::plan::proof`]).
//!
//! # The texts
//!
//! * `.path` ([`Tour::path_text`]): one `x y` line per cell centre relative to the start, y up
//!   ([`to_path_text`]); `planning_score.awk` wants the first and last lines `0 0` (target 0 is
//!   the start in every rmi-2122 lab) and no point repeated in a row.
//! * `.map` ([`planning_map_text`]): the C2 map text ([`GridMap::to_map_text`]) in the frame of
//!   `planning.out`: no `I`, the digit of each known target at its cell (`0` at the start).
use crate::map::text::{MAP_COLUMNS, MAP_LINES};
use crate::map::{to_path_text, Cell, GridMap, MAX_COL_OFFSET, MAX_ROW_OFFSET};
use crate::plan::{distances, UnknownAs};

/// Lab units per cell step: the cost of one step in `planning.out`'s distances.
pub const STEP_LENGTH: usize = 2;

/// A closed tour through every target.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tour {
    /// The target ids in visiting order, `0` first and last (` 0 1 2 0` in `planning.out`).
    pub order: Vec<usize>,
    /// Its length in lab units (2 per step, `76.000000` in `planning.out`).
    pub length: usize,
    /// The cells driven, from target 0's cell back to it: `length / 2` steps.
    pub cells: Vec<Cell>,
}

impl Tour {
    /// The `.path` text of the tour (module documentation).
    pub fn path_text(&self) -> String {
        to_path_text(&self.cells)
    }
}

/// Rearranges `items` into the next permutation in lexicographic order and returns `true`, or,
/// at the last one, into the first (sorted) and returns `false`: C++'s `std::next_permutation`.
pub fn next_permutation(items: &mut [usize]) -> bool {
    let Some(i) = (1..items.len()).rev().find(|&i| items[i - 1] < items[i]) else {
        items.reverse();
        return false;
    };
    let pivot = i - 1;
    // A successor exists: items[i] > items[pivot].
    let j = (i..items.len())
        .rev()
        .find(|&j| items[j] > items[pivot])
        .unwrap_or(i);
    items.swap(pivot, j);
    items[i..].reverse();
    true
}

/// The best order over a distance matrix (`dist[a][b]` in steps, `None` without a path): target
/// 0 at both ends, the others in the first order of least length (module documentation), and
/// that length in steps. `None` when no order has a path for every leg; `[0]` and 0 for a single
/// target.
pub fn best_order(dist: &[Vec<Option<usize>>]) -> Option<(Vec<usize>, usize)> {
    let n = dist.len();
    if n <= 1 {
        return Some((vec![0], 0));
    }
    let mut middle: Vec<usize> = (1..n).collect();
    let mut best: Option<(Vec<usize>, usize)> = None;
    loop {
        let order: Vec<usize> = std::iter::once(0)
            .chain(middle.iter().copied())
            .chain(std::iter::once(0))
            .collect();
        let length = order
            .windows(2)
            .try_fold(0, |sum, leg| dist[leg[0]][leg[1]].map(|d| sum + d));
        if let Some(length) = length {
            if best.as_ref().is_none_or(|(_, shortest)| length < *shortest) {
                best = Some((order, length));
            }
        }
        if !next_permutation(&mut middle) {
            return best;
        }
    }
}

/// The shortest closed tour through `targets` (by id, target 0 first) on `map`, the walls still
/// unknown taken as `unknown` (module documentation). `None` when a target cannot be reached.
pub fn shortest_tour(map: &GridMap, targets: &[Cell], unknown: UnknownAs) -> Option<Tour> {
    let fields: Vec<_> = targets
        .iter()
        .map(|&from| distances(map, from, unknown))
        .collect();
    let dist: Vec<Vec<Option<usize>>> = fields
        .iter()
        .map(|field| targets.iter().map(|&to| field.get(to)).collect())
        .collect();
    let (order, steps) = best_order(&dist)?;
    let mut cells = vec![*targets.first()?];
    for leg in order.windows(2) {
        let path = fields[leg[0]].path_to(map, targets[leg[1]])?;
        cells.extend(path.into_iter().skip(1));
    }
    Some(Tour {
        order,
        length: STEP_LENGTH * steps,
        cells,
    })
}

/// The `.map` text in `planning.out`'s frame: `map`'s text with the digit of every known target
/// (`targets[id]`, `None` while not found) at its cell instead of `I` at the start (module
/// documentation). Ids from 10 on have no digit and are left out.
pub fn planning_map_text(map: &GridMap, targets: &[Option<Cell>]) -> String {
    let mut lines: Vec<Vec<char>> = map
        .to_map_text()
        .lines()
        .map(|line| line.chars().collect())
        .collect();
    let mut put = |cell: Cell, c: char| {
        let line = (MAP_LINES as i32 - 1) - (2 * (cell.row + MAX_ROW_OFFSET) + 1);
        let column = 2 * (cell.col + MAX_COL_OFFSET) + 1;
        let (Ok(line), Ok(column)) = (usize::try_from(line), usize::try_from(column)) else {
            return;
        };
        if let Some(slot) = lines.get_mut(line).and_then(|l| l.get_mut(column)) {
            *slot = c;
        }
    };
    put(Cell::START, 'X');
    for (id, cell) in targets.iter().enumerate() {
        let digit = u32::try_from(id).ok().and_then(|d| char::from_digit(d, 10));
        if let (Some(cell), Some(digit)) = (cell, digit) {
            put(*cell, digit);
        }
    }
    let mut text = String::with_capacity(MAP_LINES * (MAP_COLUMNS + 1));
    for line in lines {
        text.extend(line);
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::test_maps::corridor;

    #[test]
    fn permutations_come_in_the_order_of_the_cpp_library() {
        let mut items = vec![1, 2, 3];
        let mut seen = vec![items.clone()];
        while next_permutation(&mut items) {
            seen.push(items.clone());
        }
        assert_eq!(
            seen,
            [
                [1, 2, 3],
                [1, 3, 2],
                [2, 1, 3],
                [2, 3, 1],
                [3, 1, 2],
                [3, 2, 1]
            ]
        );
        assert_eq!(items, [1, 2, 3], "back to the first");
        let mut one = vec![7];
        assert!(!next_permutation(&mut one));
        assert!(!next_permutation(&mut []));
    }

    #[test]
    fn the_first_shortest_order_is_kept_and_a_missing_leg_skips_an_order() {
        // Symmetric: 0 1 2 0 and 0 2 1 0 tie; the first wins.
        let d = |v: [[usize; 3]; 3]| -> Vec<Vec<Option<usize>>> {
            v.iter()
                .map(|r| r.iter().map(|&x| Some(x)).collect())
                .collect()
        };
        let dist = d([[0, 3, 4], [3, 0, 5], [4, 5, 0]]);
        assert_eq!(best_order(&dist), Some((vec![0, 1, 2, 0], 12)));
        let mut one_way = dist.clone();
        one_way[0][1] = None;
        assert_eq!(best_order(&one_way), Some((vec![0, 2, 1, 0], 12)));
        one_way[0][2] = None;
        assert_eq!(best_order(&one_way), None);
        assert_eq!(best_order(&[vec![Some(0)]]), Some((vec![0], 0)));
    }

    #[test]
    fn a_corridor_tour_goes_out_and_back_without_repeating_a_point() {
        let map = corridor(-2..=3);
        let targets = [Cell::START, Cell::new(0, 3), Cell::new(0, -2)];
        let tour = shortest_tour(&map, &targets, UnknownAs::Closed).expect("a tour");
        assert_eq!(tour.order, [0, 1, 2, 0]);
        assert_eq!(tour.length, 2 * 10);
        assert_eq!(tour.cells.len(), 11);
        assert_eq!(tour.cells.first(), Some(&Cell::START));
        assert_eq!(tour.cells.last(), Some(&Cell::START));
        assert!(tour.cells.windows(2).all(|w| w[0].manhattan(w[1]) == 1));
        let text = tour.path_text();
        assert!(text.starts_with("0 0\n2 0\n4 0\n6 0\n4 0\n"), "{text}");
        assert!(text.ends_with("-4 0\n-2 0\n0 0\n"), "{text}");
        // The map text: 0 at the start, the digits at the targets, no I.
        let known = [Some(targets[0]), Some(targets[1]), None];
        let text = planning_map_text(&map, &known);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), MAP_LINES);
        assert!(lines.iter().all(|l| l.chars().count() == MAP_COLUMNS));
        assert!(!text.contains('I'));
        assert_eq!(lines[13].chars().nth(27), Some('0'));
        assert_eq!(lines[13].chars().nth(33), Some('1'));
        assert_eq!(
            lines[13].chars().nth(23),
            Some('X'),
            "target 2 not known yet"
        );
    }
}
