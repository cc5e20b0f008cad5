//! The official map score, `mapping_score.awk` (`protocol.md` §4.6; `upstream-2026.md` §9.1):
//! an agent's map compared character by character with the simulator's `mapping.out` (C2) or
//! `planning.out` (C4), at each of the 25 offsets of up to 2 lines and 2 columns, the best offset
//! discounted by 0.85 per unit of distance.
//!
//! The rules, with ℓ the agent's 1-based line number and m[1..n] its characters:
//!
//! * only reference lines of exactly [`MAP_WIDTH`] characters take part (so `planning.out`'s tour
//!   lines do not);
//! * for each offset (di, dj) with a reference line a[ℓ+di], for i = 1..55 and j = i + dj: j < 0
//!   is skipped, and so is j ≥ n — until m[0] has been read, after which the bound is n + 1;
//! * j = 0 reads m[0], which does not exist: awk compares it as the uninitialised value, which
//!   equals a reference `0` (numerically) and nothing else. Reading it makes it an element, so it
//!   counts for the length bound from then on. In practice every dj < 0 costs −5 per line;
//! * a non-space m[j] scores +10 when equal to a[ℓ+di][i], −5 otherwise; spaces never score;
//! * best = the maximum over the offsets, the first in the order di = −2..2, dj = −2..2 on a tie
//!   (starting from −200000, offset distance 0), times 0.85^(|di| + |dj|).
//!
//! Warnings (never fatal): a line whose length is not 55 (`line length is not correct!` in 2022,
//! `length of line ℓ is not correct!` in 2026), and a file that has not 27 lines.

use ciberpath_proto::Compat;

use super::awk;
use super::{MAP_LINES, MAP_WIDTH};

/// How many lines and columns the agent's map may be shifted by.
const MARGIN: i64 = 2;
/// The score's discount per unit of offset distance.
const DISCOUNT: f64 = 0.85;
/// The scorer's starting maximum.
const SCORE_FLOOR: i64 = -200_000;

/// The result of scoring one map file.
#[derive(Debug, Clone, PartialEq)]
pub struct MappingScore {
    /// The official score: the best offset's points × 0.85^distance.
    pub score: f64,
    /// The best offset's raw points (+10 per right character, −5 per wrong one).
    pub points: i64,
    /// The best offset (lines, columns) the agent's map was compared at.
    pub offset: (i64, i64),
    /// The warnings the scorer prints, in its order.
    pub warnings: Vec<String>,
}

impl MappingScore {
    /// What `gawk -f mapping_score.awk REF MAP` prints: the warnings, then `mapping score:S`.
    pub fn report(&self) -> String {
        let mut out = String::new();
        for warning in &self.warnings {
            out.push_str(warning);
            out.push('\n');
        }
        out.push_str(&format!(
            "mapping score:{}\n",
            awk::format_number(self.score)
        ));
        out
    }
}

/// Scores `map` (the agent's file) against `reference` (`mapping.out` or `planning.out`) with
/// the rules of `compat`'s `mapping_score.awk`.
///
/// ```
/// use ciberpath_proto::Compat;
/// use ciberpath_sim::grading::mapping_score_at;
///
/// let line = format!("{:55}", "");
/// let mut reference = vec![line.clone(); 27];
/// reference[13] = format!("{:27}I{:27}", "", "");
/// let reference = reference.join("\n") + "\n";
/// let scored = mapping_score_at(Compat::V2026, &reference, &reference);
/// assert_eq!((scored.score, scored.offset), (10.0, (0, 0)));
/// assert_eq!(scored.report(), "mapping score:10\n");
/// ```
pub fn mapping_score_at(compat: Compat, reference: &str, map: &str) -> MappingScore {
    let reference: Vec<Vec<char>> = awk::records(reference)
        .into_iter()
        .map(|line| line.chars().collect())
        .collect();
    let agent_lines = awk::records(map);
    let side = (2 * MARGIN + 1) as usize;
    let mut points = vec![0i64; side * side];
    let mut warnings = Vec::new();
    for (index, line) in agent_lines.iter().enumerate() {
        let line_number = index as i64 + 1;
        let m: Vec<char> = line.chars().collect();
        if m.len() != MAP_WIDTH {
            warnings.push(match compat {
                Compat::V2022 => "line length is not correct!".to_string(),
                Compat::V2026 => format!("length of line {line_number} is not correct!"),
            });
        }
        // m[0] becomes an element the first time it is read.
        let mut m0_read = false;
        for di in -MARGIN..=MARGIN {
            let Some(a) = usize::try_from(line_number + di - 1)
                .ok()
                .and_then(|r| reference.get(r))
                .filter(|a| a.len() == MAP_WIDTH)
            else {
                continue;
            };
            for dj in -MARGIN..=MARGIN {
                let slot = &mut points[((di + MARGIN) as usize) * side + (dj + MARGIN) as usize];
                for (i, &want) in (1i64..).zip(a.iter()) {
                    let j = i + dj;
                    let elements = m.len() as i64 + i64::from(m0_read);
                    if j < 0 || j >= elements {
                        continue;
                    }
                    let matched = if j == 0 {
                        m0_read = true;
                        want == '0'
                    } else {
                        let got = m[(j - 1) as usize];
                        if got == ' ' {
                            continue;
                        }
                        got == want
                    };
                    *slot += if matched { 10 } else { -5 };
                }
            }
        }
    }
    if agent_lines.len() != MAP_LINES {
        warnings.push("number of lines is not correct!".to_string());
    }
    let (mut best, mut offset) = (SCORE_FLOOR, (0, 0));
    for di in -MARGIN..=MARGIN {
        for dj in -MARGIN..=MARGIN {
            let p = points[((di + MARGIN) as usize) * side + (dj + MARGIN) as usize];
            if p > best {
                best = p;
                offset = (di, dj);
            }
        }
    }
    let distance = (offset.0.abs() + offset.1.abs()) as u32;
    MappingScore {
        score: best as f64 * awk::power(DISCOUNT, distance),
        points: best,
        offset,
        warnings,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 27 × 55 map of spaces with `marks` (1-based line, 1-based column, character).
    fn map_with(marks: &[(usize, usize, char)]) -> String {
        let mut lines = vec![vec![' '; MAP_WIDTH]; MAP_LINES];
        for &(l, c, ch) in marks {
            lines[l - 1][c - 1] = ch;
        }
        lines
            .into_iter()
            .map(|l| l.into_iter().collect::<String>() + "\n")
            .collect()
    }

    fn both(reference: &str, map: &str) -> [MappingScore; 2] {
        Compat::ALL.map(|compat| mapping_score_at(compat, reference, map))
    }

    #[test]
    fn an_exact_copy_scores_ten_per_character() {
        let reference = map_with(&[(14, 28, 'I'), (14, 29, 'X'), (14, 30, 'X'), (13, 28, '-')]);
        for scored in both(&reference, &reference) {
            // dj < 0 costs −5 per line per di for the phantom m[0], but (0, 0) has none of it.
            assert_eq!((scored.points, scored.offset), (40, (0, 0)));
            assert_eq!(scored.report(), "mapping score:40\n");
        }
    }

    #[test]
    fn the_official_reference_files_score_as_the_spec_says() {
        // protocol.md §4.6 and upstream-2026.md §9.1, both verified with gawk.
        let c2 = ciberpath_testdata::text("golden/sim-outputs/C2-mapping.out");
        let c3 = ciberpath_testdata::text("golden/sim-outputs/C3-planning.out");
        for [copy, against_planning] in Compat::ALL.map(|compat| {
            [
                mapping_score_at(compat, &c2, &c2),
                mapping_score_at(compat, &c3, &c2),
            ]
        }) {
            assert_eq!((copy.score, copy.offset), (3110.0, (0, 0)));
            assert!(copy.warnings.is_empty());
            assert_eq!(against_planning.score, 3005.0);
        }
    }

    #[test]
    fn a_wrong_character_costs_five() {
        let reference = map_with(&[(14, 28, 'I'), (14, 29, 'X'), (14, 30, 'X')]);
        let map = map_with(&[(14, 28, 'I'), (14, 29, 'X'), (14, 30, '|'), (20, 3, '*')]);
        let scored = mapping_score_at(Compat::V2026, &reference, &map);
        assert_eq!(
            (scored.points, scored.offset, scored.score),
            (10, (0, 0), 10.0)
        );
    }

    #[test]
    fn a_shifted_map_is_found_and_discounted() {
        // The whole map one line down and two columns right: offset (di, dj) = (−1, +2).
        let marks = [(10, 10, 'X'), (10, 12, 'X'), (11, 10, '-'), (14, 28, 'I')];
        let reference = map_with(&marks);
        let shifted: Vec<_> = marks.iter().map(|&(l, c, ch)| (l + 1, c + 2, ch)).collect();
        let scored = mapping_score_at(Compat::V2026, &reference, &map_with(&shifted));
        assert_eq!((scored.points, scored.offset), (40, (-1, 2)));
        // 40 × 0.85³ = 24.565 (0.85³ computed as gawk does: 0.85 × 0.85²).
        assert_eq!(scored.score, 40.0 * (0.85 * (0.85 * 0.85)));
        assert_eq!(scored.report(), "mapping score:24.565\n");
    }

    #[test]
    fn negative_column_offsets_pay_for_the_phantom_first_character() {
        // One mark on line 14: for di = 0 and dj = −2, i = 2 reads m[0] (−5) and i = 30 reads the
        // X at 28 (the reference has a space at 30: −5); dj = −1 costs m[0] (−5) and −5.
        // Lines 12–16 are each within ±2 of line 14, and lines within ±2 of any agent line pay
        // for m[0] as well: 27 agent lines × 5 references (fewer at the edges) × 2 offsets.
        let reference = map_with(&[(14, 28, 'X')]);
        let scored = mapping_score_at(Compat::V2026, &reference, &reference);
        assert_eq!((scored.points, scored.offset), (10, (0, 0)));
        // Agent lines of length 0 never read m[0]: the same map with empty lines elsewhere.
        let mut sparse = vec![String::new(); MAP_LINES];
        sparse[13] = format!("{:27}X{:27}", "", "");
        let sparse = sparse.join("\n") + "\n";
        let scored = mapping_score_at(Compat::V2026, &reference, &sparse);
        assert_eq!(scored.points, 10);
        assert_eq!(scored.warnings.len(), MAP_LINES - 1);
        assert_eq!(scored.warnings[0], "length of line 1 is not correct!");
    }

    #[test]
    fn the_phantom_first_character_matches_a_reference_zero() {
        // The reference has a `0` at line 1, column 2; the agent's file is the one line "x".
        // di = 0, dj = −2: i = 2 reads m[0], equal to the `0` numerically (+10), then i = 3
        // reads the x against a space (−5): +5. dj = −1: m[0] against a space (−5), x against
        // the `0` (−5). dj = 0: x against a space (−5). dj > 0: j ≥ 2 elements, nothing. The
        // reference lines 2 and 3 (di = 1, 2) are spaces: −10, −10, −5, 0, 0. Lines −1 and 0
        // do not exist: 0. Best: +5 at (0, −2), × 0.85² = 3.6125.
        let reference = map_with(&[(1, 2, '0')]);
        let scored = mapping_score_at(Compat::V2026, &reference, "x\n");
        assert_eq!((scored.points, scored.offset), (5, (0, -2)));
        assert_eq!(scored.report().lines().last(), Some("mapping score:3.6125"));
        // Without the `0` the best is the first 0 in the order: (−2, −2), the missing lines.
        let blank = mapping_score_at(Compat::V2026, &map_with(&[]), "x\n");
        assert_eq!(
            (blank.points, blank.offset, blank.score),
            (0, (-2, -2), 0.0)
        );
    }

    #[test]
    fn warnings_follow_the_version() {
        let reference = map_with(&[(14, 28, 'I')]);
        let short = "I\n".repeat(3);
        let [old, new] = both(&reference, &short);
        assert_eq!(
            old.warnings,
            vec![
                "line length is not correct!",
                "line length is not correct!",
                "line length is not correct!",
                "number of lines is not correct!"
            ]
        );
        assert_eq!(new.warnings[2], "length of line 3 is not correct!");
        assert_eq!(old.score, new.score);
    }
}
