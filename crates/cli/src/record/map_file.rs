//! The walls of an agent's map file (`protocol.md` §4.5: 27 lines of 55 characters in the frame
//! of `mapping.out`, §4.3), read back as a belief map for the recording of an agent whose insides
//! we cannot see.
//!
//! Cell (row, col) relative to the start is at `L[2·row + 13][2·col + 27]`, `ly = 0` the bottom
//! line (the file's last); the wall on each side of it is one character away. A wall position
//! holding `|` or `-` is a believed wall, a space is unknown, and anything else (`X`, or a mark
//! an agent puts on its route) is a believed passage. A file shorter or narrower than the frame
//! simply knows less; characters outside it are ignored.

use ciberpath_agent::map::Dir;

use super::SIDES;

/// Cells from the start to the frame's edge: rows −6..6, columns −13..13.
const ROWS: i32 = 6;
const COLS: i32 = 13;

/// One believed side of a cell, relative to the start, as a map file says it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct MapFileWall {
    /// Cell row relative to the start (up is +).
    pub row: i32,
    /// Cell column relative to the start (right is +).
    pub col: i32,
    /// Side: 0 N, 1 E, 2 S, 3 W (the recording's numbering).
    pub side: u8,
    /// 1 open, 2 closed (the recording's codes; unknown sides are not listed).
    pub wall: u8,
}

/// Every side the map file believes open or closed, for every cell of the frame, in row, column,
/// side order (so each wall between two cells appears from both).
pub fn map_file_walls(text: &str) -> Vec<MapFileWall> {
    let lines: Vec<Vec<char>> = text.lines().map(|l| l.chars().collect()).collect();
    let height = 4 * ROWS + 3;
    // L[ly][lx]: ly from the bottom, so line index height − 1 − ly of the file.
    let at = |ly: i32, lx: i32| -> char {
        let Ok(line) = usize::try_from(height - 1 - ly) else {
            return ' ';
        };
        usize::try_from(lx)
            .ok()
            .and_then(|x| lines.get(line).and_then(|l| l.get(x)))
            .copied()
            .unwrap_or(' ')
    };
    let mut out = Vec::new();
    for row in -ROWS..=ROWS {
        for col in -COLS..=COLS {
            let (ly, lx) = (2 * row + 2 * ROWS + 1, 2 * col + 2 * COLS + 1);
            for (side, dir) in SIDES.iter().enumerate() {
                let (d_row, d_col) = match dir {
                    Dir::North => (1, 0),
                    Dir::East => (0, 1),
                    Dir::South => (-1, 0),
                    Dir::West => (0, -1),
                };
                let wall = match at(ly + d_row, lx + d_col) {
                    ' ' => continue,
                    '|' | '-' => 2,
                    _ => 1,
                };
                out.push(MapFileWall {
                    row,
                    col,
                    side: side as u8,
                    wall,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walls_are_read_on_both_sides_of_each_cell() {
        // The start cell (line 14, column 28) with a wall to its East, a passage to its North,
        // and the cell above it believed free.
        let mut lines = vec![vec![' '; 55]; 27];
        lines[13][27] = 'I';
        lines[13][28] = '|';
        lines[12][27] = 'X';
        lines[11][27] = 'X';
        lines[10][27] = '-';
        let text: String = lines
            .iter()
            .map(|l| l.iter().collect::<String>() + "\n")
            .collect();
        let walls = map_file_walls(&text);
        let wall = |row, col, side, wall| MapFileWall {
            row,
            col,
            side,
            wall,
        };
        assert_eq!(
            walls,
            vec![
                wall(0, 0, 0, 1),
                wall(0, 0, 1, 2),
                wall(0, 1, 3, 2),
                wall(1, 0, 0, 2),
                wall(1, 0, 2, 1),
                wall(2, 0, 2, 2),
            ]
        );
        assert!(map_file_walls("").is_empty());
        // Only what is there counts: one `-` on the top line is the North wall of a top cell.
        let top = format!("{:27}-\n", "");
        assert_eq!(map_file_walls(&top), vec![wall(6, 0, 0, 2)]);
    }
}
