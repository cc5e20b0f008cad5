//! How values read in the summaries printed for people (JSON output keeps its own types): cells
//! as `[row, col]`, absent values as `–`, scores with what they mean.
use std::fmt::Display;

/// Printed where a value is absent (`None`).
pub const ABSENT: &str = "–";

/// A cell `[row, col]` (row 0 at the bottom), e.g. `[0, 4]`.
pub fn cell(cell: [i32; 2]) -> String {
    format!("[{}, {}]", cell[0], cell[1])
}

/// An optional value, `–` when absent.
pub fn maybe<T: Display>(value: Option<T>) -> String {
    value.map_or_else(|| ABSENT.to_string(), |v| v.to_string())
}

/// The competitive score as the original counts it (`physics.md` §13): a penalty, lower is
/// better, e.g. `score 0 (penalty: lower is better)`.
pub fn competitive_score(score: i64) -> String {
    format!("score {score} (penalty: lower is better)")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_read_as_words_and_cells() {
        assert_eq!(cell([0, 4]), "[0, 4]");
        assert_eq!(maybe(Some(1522)), "1522");
        assert_eq!(maybe::<u32>(None), "–");
        assert_eq!(
            competitive_score(200),
            "score 200 (penalty: lower is better)"
        );
    }
}
