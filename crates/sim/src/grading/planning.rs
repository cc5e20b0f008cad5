//! The official path score, `planning_score.awk` (`protocol.md` §4.7; the 2026 changes of
//! `upstream-2026.md` §9.2): an agent's path file walked on the simulator's `planning.out`.
//!
//! **The reference.** Its lines 1–27 are the map, line 1 at the top (the scorer's row 27); line
//! 28's fields are the target ids; every other line sets the best tour length to its first field,
//! so the last one (line 29, `%f`) wins.
//!
//! **The path.** One point `x y` per line (more fields are ignored), relative to the start, in
//! lab units, y up:
//!
//! * the first point must be `0 0` (an empty line is not: its fields are empty strings, which
//!   compare with 0 as strings);
//! * each step's midpoint must be an `X` of the map (cell (0, 0) at line 14, column 28): a wall,
//!   a diagonal, a repeated point (its midpoint is a cell centre) or a blank line (the point
//!   0 0) fails, while a 4-unit step along an axis passes when the cell it jumps is `X`;
//! * a destination holding a digit marks that target visited;
//! * the last point must be `0 0`.
//!
//! **The score.** 2022: length = 2 · (number of steps), raised to the best length;
//! score = best/length − unvisited/targets. 2026: length = the sum of the step lengths
//! (2·√(mx² + my²), m the half step), score 0 when the length is 0, otherwise
//! best/length − unvisited/targets capped at visited/targets.
//!
//! **Errors** score 0. In 2026 the scorer prints one `Planning score: 0` and stops. In 2022 its
//! END rule still runs after the error: it prints `Path does not finish at 0 0` and a second 0,
//! or, when the failing point was `0 0`, a second, computed score — [`PlanningScore::report`]
//! prints that too, but [`PlanningScore::score`] is 0, as for every error.
//!
//! The `Target t not visited` lines come in gawk's own (hash) order there; here in the order of
//! the ids as strings.

use std::collections::BTreeMap;

use ciberpath_proto::Compat;

use super::awk;
use super::MAP_LINES;

/// The map column of x = 0 (1-based): `(55 + 1) / 2`.
const CENTRE_COLUMN: f64 = 28.0;
/// The map row of y = 0 (1-based, bottom up): `(27 + 1) / 2`.
const CENTRE_ROW: f64 = 14.0;

/// Why a path scores 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathError {
    /// The first point is not `0 0`.
    BadStart,
    /// The step to this 1-based line of the path file leaves the map's `X`s.
    BadStep {
        /// The 1-based line of the path file.
        line: usize,
    },
    /// The last point is not `0 0`.
    BadFinish,
    /// The 2022 scorer divided by a zero length (a best length of 0 and a path without steps):
    /// gawk stops with a fatal error and prints no score.
    DivisionByZero,
}

/// The result of scoring one path file.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanningScore {
    /// The official score: 1.0 for an optimal tour that visits every target; 0 on any error.
    pub score: f64,
    /// Why the path failed, if it did.
    pub error: Option<PathError>,
    /// The path's length as the scorer counts it (see the module doc).
    pub length: f64,
    /// The best tour length read from the reference.
    pub best_length: f64,
    /// Every target id the scorer knows (line 28's, the start's `0`, the digits visited).
    pub targets: usize,
    /// The ids of the targets the path did not visit.
    pub unvisited: Vec<String>,
    /// What `gawk -f planning_score.awk planning.out PATH` prints on stdout.
    pub output: String,
}

impl PlanningScore {
    /// The scorer's whole output (the same as [`PlanningScore::output`]).
    pub fn report(&self) -> &str {
        &self.output
    }
}

/// The map of `planning.out` as the scorer indexes it: `rows[r - 1]` is row r, row 1 the bottom.
struct Reference {
    rows: Vec<Vec<char>>,
    targets: Vec<String>,
    best_length: f64,
}

impl Reference {
    fn parse(text: &str) -> Reference {
        // Line ℓ ≤ 27 is row 28 − ℓ; rows of a short reference stay empty, as in awk.
        let mut rows = vec![Vec::new(); MAP_LINES];
        let mut targets = Vec::new();
        let mut best = "";
        for (index, line) in awk::records(text).into_iter().enumerate() {
            let fields = awk::fields(line);
            if index < MAP_LINES {
                rows[MAP_LINES - 1 - index] = line.chars().collect();
            }
            if index == MAP_LINES {
                targets = fields.iter().map(|f| f.to_string()).collect();
            } else {
                best = fields.first().copied().unwrap_or("");
            }
        }
        Reference {
            rows,
            targets,
            best_length: awk::number(best),
        }
    }

    /// `mapref[row][column]` for numeric subscripts (1-based, row 1 at the bottom), or `None`
    /// where awk finds nothing (the empty string).
    fn cell(&self, row: f64, column: f64) -> Option<char> {
        let r = usize::try_from(awk::integer_subscript(row)?).ok()?;
        let c = usize::try_from(awk::integer_subscript(column)?).ok()?;
        let line = self.rows.get(r.checked_sub(1)?)?;
        line.get(c.checked_sub(1)?).copied()
    }
}

/// Scores `path` (the agent's path file) against `reference` (`planning.out`) with the rules of
/// `compat`'s `planning_score.awk`.
///
/// ```
/// use ciberpath_proto::Compat;
/// use ciberpath_sim::grading::{planning_score_at, PathError};
///
/// // A corridor of 3 cells, the start (target 0) in the middle, target 1 on its right.
/// let mut lines = vec![format!("{:55}", ""); 27];
/// lines[13] = format!("{:25}XX0X1{:25}", "", "");
/// let reference = lines.join("\n") + "\n 0 1 0\n4.000000\n";
/// let there_and_back = planning_score_at(Compat::V2026, &reference, "0 0\n2 0\n0 0\n");
/// assert_eq!(there_and_back.score, 1.0);
/// let through_wall = planning_score_at(Compat::V2026, &reference, "0 0\n0 2\n0 0\n");
/// assert_eq!(through_wall.error, Some(PathError::BadStep { line: 2 }));
/// assert_eq!(through_wall.score, 0.0);
/// ```
pub fn planning_score_at(compat: Compat, reference: &str, path: &str) -> PlanningScore {
    let reference = Reference::parse(reference);
    let mut visited: BTreeMap<String, bool> = reference
        .targets
        .iter()
        .map(|t| (t.clone(), false))
        .collect();
    let mut out = String::new();
    let mut say = |line: &str| {
        out.push_str(line);
        out.push('\n');
    };
    // The last point read (`None`: no line at all, awk's uninitialised x and y).
    let mut last: Option<(String, String)> = None;
    let (mut prev_x, mut prev_y) = (0.0, 0.0);
    // awk prints prevX and prevY as the fields they were read from.
    let (mut prev_x_text, mut prev_y_text) = (String::new(), String::new());
    let mut steps = 0usize;
    let mut length_2026 = 0.0;
    let mut error = None;
    for (index, line) in awk::records(path).into_iter().enumerate() {
        let fields = awk::fields(line);
        let x_text = fields.first().copied().unwrap_or("");
        let y_text = fields.get(1).copied().unwrap_or("");
        say(&format!("x {x_text} y {y_text}"));
        last = Some((x_text.to_string(), y_text.to_string()));
        let (x, y) = (awk::number(x_text), awk::number(y_text));
        if index == 0 {
            if awk::differs_from_zero(x_text) || awk::differs_from_zero(y_text) {
                say("Path does not start at 0 0");
                say("Planning score: 0");
                error = Some(PathError::BadStart);
                break;
            }
            visited.insert("0".to_string(), true);
        } else {
            let (mx, my) = ((x - prev_x) / 2.0, (y - prev_y) / 2.0);
            let midpoint = reference.cell(prev_y + my + CENTRE_ROW, prev_x + mx + CENTRE_COLUMN);
            if midpoint != Some('X') {
                say(&format!(
                    "prevY {prev_y_text} prevX {prev_x_text} movY {} movX {}",
                    awk::format_number(my),
                    awk::format_number(mx)
                ));
                say("Error in path");
                say("Planning score: 0");
                error = Some(PathError::BadStep { line: index + 1 });
                break;
            }
            if let Some(digit) = reference
                .cell(y + CENTRE_ROW, x + CENTRE_COLUMN)
                .filter(char::is_ascii_digit)
            {
                visited.insert(digit.to_string(), true);
            }
            length_2026 += (4.0 * mx * mx + 4.0 * my * my).sqrt();
            steps += 1;
        }
        (prev_x, prev_y) = (x, y);
        (prev_x_text, prev_y_text) = (x_text.to_string(), y_text.to_string());
    }
    let mut scored = PlanningScore {
        score: 0.0,
        error,
        length: 0.0,
        best_length: reference.best_length,
        targets: 0,
        unvisited: Vec::new(),
        output: String::new(),
    };
    if compat == Compat::V2026 && scored.error.is_some() {
        scored.output = out;
        return scored;
    }
    // END. The 2022 scorer gets here after an error too.
    let away = last
        .as_ref()
        .is_some_and(|(x, y)| awk::differs_from_zero(x) || awk::differs_from_zero(y));
    if away {
        say("Path does not finish at 0 0");
        say("Planning score: 0");
        scored.error.get_or_insert(PathError::BadFinish);
        scored.output = out;
        return scored;
    }
    for (id, seen) in &visited {
        if !seen {
            say(&format!("Target {id} not visited"));
            scored.unvisited.push(id.clone());
        }
    }
    scored.targets = visited.len();
    let n = scored.targets as f64;
    let u = scored.unvisited.len() as f64;
    let best = reference.best_length;
    let computed = match compat {
        Compat::V2022 => {
            // pathind − 2 = the steps taken, −1 for a path without any point.
            let moves = if last.is_some() { steps as f64 } else { -1.0 };
            let mut length = 2.0 * moves;
            if length < best {
                length = best;
            }
            scored.length = length;
            if length == 0.0 {
                scored.error.get_or_insert(PathError::DivisionByZero);
                scored.output = out;
                return scored;
            }
            best / length - u / n
        }
        Compat::V2026 => {
            scored.length = length_2026;
            if length_2026 == 0.0 {
                0.0
            } else {
                (best / length_2026 - u / n).min((n - u) / n)
            }
        }
    };
    say(&format!("Planning score: {}", awk::format_number(computed)));
    if scored.error.is_none() {
        scored.score = computed;
    }
    scored.output = out;
    scored
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::VecDeque;

    /// A corridor of three cells on the start line, `X0X1`: the start (target 0) at x = 0,
    /// target 1 at x = 2, an open cell at x = −2; best tour ` 0 1 0` of length `best`.
    fn corridor(best: &str) -> String {
        let mut lines = vec![format!("{:55}", ""); MAP_LINES];
        lines[13] = format!("{:25}XX0X1{:25}", "", "");
        lines.join("\n") + "\n 0 1 0\n" + best + "\n"
    }

    fn both(reference: &str, path: &str) -> [PlanningScore; 2] {
        Compat::ALL.map(|compat| planning_score_at(compat, reference, path))
    }

    fn c3() -> String {
        ciberpath_testdata::text("golden/sim-outputs/C3-planning.out")
    }

    /// The best tour on a reference, by breadth-first search from target to target through the
    /// map's `X` passages (the tour order of line 28), as `x y` lines.
    fn tour_path(reference: &str) -> String {
        let lines: Vec<Vec<char>> = reference.lines().map(|l| l.chars().collect()).collect();
        let at = |x: i64, y: i64| -> char {
            let (r, c) = (13 - y, 27 + x);
            if r < 0 || c < 0 || r >= MAP_LINES as i64 {
                return ' ';
            }
            lines
                .get(r as usize)
                .and_then(|l| l.get(c as usize))
                .copied()
                .unwrap_or(' ')
        };
        let find = |d: char| -> (i64, i64) {
            (-28..28)
                .flat_map(|x| (-14..14).map(move |y| (x, y)))
                .find(|&(x, y)| x % 2 == 0 && y % 2 == 0 && at(x, y) == d)
                .expect("the target digit is on the map")
        };
        let mut path = vec![(0, 0)];
        for id in lines[MAP_LINES]
            .iter()
            .collect::<String>()
            .split_whitespace()
            .skip(1)
        {
            let goal = find(id.chars().next().unwrap());
            let from = *path.last().unwrap();
            let mut came = BTreeMap::from([(from, from)]);
            let mut queue = VecDeque::from([from]);
            while let Some((x, y)) = queue.pop_front() {
                for (dx, dy) in [(2, 0), (-2, 0), (0, 2), (0, -2)] {
                    let next = (x + dx, y + dy);
                    if at(x + dx / 2, y + dy / 2) == 'X' && !came.contains_key(&next) {
                        came.insert(next, (x, y));
                        queue.push_back(next);
                    }
                }
            }
            let mut leg = vec![goal];
            while *leg.last().unwrap() != from {
                leg.push(came[leg.last().unwrap()]);
            }
            path.extend(leg.into_iter().rev().skip(1));
        }
        path.iter().map(|(x, y)| format!("{x} {y}\n")).collect()
    }

    #[test]
    fn the_best_tour_scores_one_at_both_levels() {
        let reference = c3();
        let path = tour_path(&reference);
        assert_eq!(path.lines().count(), 39, "76 units = 38 steps");
        for scored in both(&reference, &path) {
            assert_eq!((scored.score, scored.error), (1.0, None));
            assert_eq!((scored.length, scored.best_length), (76.0, 76.0));
            assert!(scored.report().ends_with("\nPlanning score: 1\n"));
        }
        let c4 = ciberpath_testdata::text("golden/sim-outputs/C4-planning.out");
        for scored in both(&c4, &tour_path(&c4)) {
            assert_eq!((scored.score, scored.length), (1.0, 116.0));
        }
    }

    #[test]
    fn the_spec_table_on_c3() {
        // upstream-2026.md §9.2: `0 0 / 2 0 / 0 0` visits target 0 only. 2022: length 4 raised
        // to 76, 76/76 − 2/3. 2026: 76/4 − 2/3 capped at 1/3.
        let reference = c3();
        let [old, new] = both(&reference, "0 0\n2 0\n0 0\n");
        assert_eq!((old.length, new.length), (76.0, 4.0));
        assert_eq!(old.score, 1.0 - 2.0 / 3.0);
        assert_eq!(new.score, 1.0 / 3.0);
        assert_eq!(new.unvisited, vec!["1", "2"]);
        assert!(old.report().ends_with("Planning score: 0.333333\n"));
        // The lone point: 2022 raises the length 0 to 76 (score 1/3), 2026 scores 0.
        let [old, new] = both(&reference, "0 0\n");
        assert_eq!((old.score, new.score), (1.0 - 2.0 / 3.0, 0.0));
        assert!(new.report().ends_with("Planning score: 0\n"));
    }

    #[test]
    fn a_bad_start_prints_one_score_in_2026_and_two_in_2022() {
        let reference = corridor("4.000000");
        let [old, new] = both(&reference, "2 0\n0 0\n");
        assert_eq!(
            new.report(),
            "x 2 y 0\nPath does not start at 0 0\nPlanning score: 0\n"
        );
        assert_eq!(
            old.report(),
            "x 2 y 0\nPath does not start at 0 0\nPlanning score: 0\n\
             Path does not finish at 0 0\nPlanning score: 0\n"
        );
        for scored in [old, new] {
            assert_eq!(
                (scored.score, scored.error),
                (0.0, Some(PathError::BadStart))
            );
        }
        // An empty first line is not 0 0: its fields are empty strings.
        let blank = planning_score_at(Compat::V2026, &reference, "\n0 0\n");
        assert_eq!(blank.error, Some(PathError::BadStart));
        // Tabs, a trailing comment and CRLF are fine.
        let loose = planning_score_at(Compat::V2026, &reference, "\t0 0\r\n2\t0 # 1\r\n0 0\r\n");
        assert_eq!((loose.score, loose.error), (1.0, None));
    }

    #[test]
    fn steps_must_cross_an_x() {
        let reference = corridor("4.000000");
        // Through the wall above the start (a space), diagonally, and a repeated point.
        for (path, line) in [
            ("0 0\n0 2\n", 2),
            ("0 0\n2 2\n", 2),
            ("0 0\n2 0\n2 0\n0 0\n", 3),
        ] {
            let [old, new] = both(&reference, path);
            assert_eq!(new.error, Some(PathError::BadStep { line }), "{path:?}");
            assert_eq!(new.report().matches("Planning score:").count(), 1);
            assert_eq!((old.score, new.score), (0.0, 0.0));
        }
        let [old, _] = both(&reference, "0 0\n0 2\n");
        assert!(old
            .report()
            .contains("prevY 0 prevX 0 movY 1 movX 0\nError in path\n"));
        // Failing at the point 0 0 (repeated), the 2022 END computes a second score: 2 steps
        // counted, 2 × 2 = 4 = best: 4/4 − 0/2 = 1; the error still scores 0.
        let [old, new] = both(&reference, "0 0\n2 0\n0 0\n0 0\n");
        assert_eq!(old.error, Some(PathError::BadStep { line: 4 }));
        assert!(old
            .report()
            .ends_with("Planning score: 0\nPlanning score: 1\n"));
        assert_eq!((old.score, new.score), (0.0, 0.0));
        // A trailing blank line is the point (0, 0) for the step (its midpoint is the start
        // cell: an error) but not for the finish test (its fields are empty strings).
        let [old, new] = both(&reference, "0 0\n2 0\n0 0\n\n");
        assert_eq!(new.error, Some(PathError::BadStep { line: 4 }));
        assert!(old.report().ends_with(
            "prevY 0 prevX 0 movY 0 movX 0\nError in path\nPlanning score: 0\n\
             Path does not finish at 0 0\nPlanning score: 0\n"
        ));
    }

    #[test]
    fn a_long_step_counts_its_true_length_in_2026() {
        // −2 → 2 jumps the start cell, an X-free centre... the start holds `0`, not X: rejected.
        let reference = corridor("4.000000");
        let jump = planning_score_at(Compat::V2026, &reference, "0 0\n-2 0\n2 0\n0 0\n");
        assert_eq!(jump.error, Some(PathError::BadStep { line: 3 }));
        // On an all-X line, `0 0 / 4 0 / 0 0` passes (midpoints (2, 0) and (2, 0) are cell
        // centres marked X): 2026 length 8, best 4: 4/8 − 0 = 0.5; 2022: 2 steps × 2 = 4, 1.0.
        let mut lines = vec![format!("{:55}", ""); MAP_LINES];
        lines[13] = format!("{:27}0XXXX{:23}", "", "");
        let reference = lines.join("\n") + "\n 0\n4.000000\n";
        let [old, new] = both(&reference, "0 0\n4 0\n0 0\n");
        assert_eq!((old.length, new.length), (4.0, 8.0));
        assert_eq!((old.score, new.score), (1.0, 0.5));
    }

    #[test]
    fn the_2026_score_is_capped_by_the_targets_visited() {
        // Target 1 never reached: 2026 caps at 1/2; a path longer than the best loses its ratio.
        let reference = corridor("4.000000");
        let [old, new] = both(&reference, "0 0\n-2 0\n0 0\n");
        assert_eq!(new.unvisited, vec!["1"]);
        assert_eq!((old.score, new.score), (0.5, 0.5));
        let long = "0 0\n2 0\n0 0\n-2 0\n0 0\n";
        let [old, new] = both(&reference, long);
        assert_eq!((old.length, new.length), (8.0, 8.0));
        assert_eq!((old.score, new.score), (0.5, 0.5));
        assert!(new.report().ends_with("Planning score: 0.5\n"));
    }

    #[test]
    fn the_path_must_end_at_the_start_and_2022_may_divide_by_zero() {
        let reference = corridor("4.000000");
        for scored in both(&reference, "0 0\n2 0\n") {
            assert_eq!(
                (scored.score, scored.error),
                (0.0, Some(PathError::BadFinish))
            );
            assert!(scored
                .report()
                .ends_with("Path does not finish at 0 0\nPlanning score: 0\n"));
        }
        let zero = corridor("0");
        let [old, new] = both(&zero, "0 0\n");
        assert_eq!(old.error, Some(PathError::DivisionByZero));
        assert!(!old.report().contains("Planning score"));
        assert_eq!((new.error, new.score), (None, 0.0));
    }
}
