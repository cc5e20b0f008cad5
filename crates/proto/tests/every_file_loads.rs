//! Every official file loads (issue 12 item 3): each lab, grid and parameters file of every set
//! under `../shared/labs/` parses at the compatibility level it was made for
//! (`upstream-2026.md` §13), and the 2026 `Row` parser gives every old lab the 2022 walls bit for
//! bit (§1.2 "Old labs are unaffected").
//!
//! The 199 files: 89 labs, 79 grids, 31 parameter files in 26 sets (counted per set in
//! [`SETS`]). None of them is a file the original cannot read (no unknown element, no number
//! that does not parse, no discarded `<Wall>`), so each one must load without error or warning;
//! a broken copy fails with the file, line, element, attribute and value named.
mod common;

use ciberpath_proto::{Compat, Grid, Lab, Params, Wall};
use common::{shared_bytes, shared_listing};

/// Which kind of file a name is: the official sets name grids `*Grid*`, `*grid*` or `*grd*`,
/// parameter files `*config*`/`*Config*`, and everything else is a lab.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Lab,
    Grid,
    Params,
}

fn kind_of(name: &str) -> Kind {
    if name.contains("Grid") || name.contains("grid") || name.contains("grd") {
        Kind::Grid
    } else if name.contains("onfig") {
        Kind::Params
    } else {
        Kind::Lab
    }
}

/// Every set, the level it was made for, and how many labs, grids and parameter files it has.
/// The competition labs up to 2014 and the 2020/21–2021/22 sets are 2022's formats; the
/// sets from 2022/23 on were made for the upstream that reads `Height`, diagonals and floor
/// lines, and sends the line sensor.
const SETS: [(&str, Compat, [usize; 3]); 26] = [
    ("CiberRato2001", Compat::V2022, [2, 1, 0]),
    ("CiberRato2002", Compat::V2022, [3, 4, 0]),
    ("CiberRato2003", Compat::V2022, [4, 4, 0]),
    ("CiberRato2004", Compat::V2022, [4, 4, 0]),
    ("CiberRato2005", Compat::V2022, [4, 4, 0]),
    ("CiberRato2006", Compat::V2022, [4, 4, 0]),
    ("CiberRato2008", Compat::V2022, [3, 3, 0]),
    ("CiberRato2009", Compat::V2022, [3, 3, 0]),
    ("CiberRato2010", Compat::V2022, [1, 1, 0]),
    ("CiberRato2011", Compat::V2022, [3, 3, 0]),
    ("CiberRato2012", Compat::V2022, [2, 2, 0]),
    ("CiberRato2013", Compat::V2022, [3, 3, 0]),
    ("CiberRato2014", Compat::V2022, [2, 2, 0]),
    ("CiberRTSS2006", Compat::V2022, [3, 3, 0]),
    ("CiberRTSS2007", Compat::V2022, [3, 3, 0]),
    ("CiberRTSS2008", Compat::V2022, [3, 3, 0]),
    ("CyberRescue2009", Compat::V2022, [3, 3, 0]),
    ("misc", Compat::V2022, [4, 3, 0]),
    ("pathfinder", Compat::V2022, [7, 4, 3]),
    ("rmi-2122", Compat::V2022, [8, 5, 7]),
    ("rmi-2223", Compat::V2026, [6, 6, 6]),
    ("rmi-2324", Compat::V2026, [7, 4, 6]),
    ("rmi-2425", Compat::V2026, [4, 4, 4]),
    ("pc-2324", Compat::V2026, [1, 1, 1]),
    ("pc-2425", Compat::V2026, [1, 1, 2]),
    ("ir-mapi-2425", Compat::V2026, [1, 1, 2]),
];

/// The `.xml` files of a set with their kind, sorted by name.
fn files_of(set: &str) -> Vec<(String, Kind)> {
    shared_listing(&format!("labs/{set}"))
        .into_iter()
        .filter(|name| name.ends_with(".xml"))
        .map(|name| {
            let kind = kind_of(&name);
            (format!("labs/{set}/{name}"), kind)
        })
        .collect()
}

#[test]
fn every_file_of_every_set_parses_at_its_level() {
    let mut totals = [0; 3];
    for (set, compat, expected) in SETS {
        let files = files_of(set);
        let mut counts = [0; 3];
        for (path, kind) in &files {
            let bytes = shared_bytes(path);
            let text = String::from_utf8_lossy(&bytes);
            match kind {
                Kind::Lab => {
                    let (lab, warnings) = Lab::parse_bytes_with_warnings_at(&bytes, path, compat)
                        .unwrap_or_else(|e| panic!("{e}"));
                    assert!(warnings.is_empty(), "{path}: {warnings:?}");
                    assert!(!lab.walls.is_empty(), "{path} has no walls");
                    counts[0] += 1;
                }
                Kind::Grid => {
                    let grid = Grid::parse(&text, path).unwrap_or_else(|e| panic!("{e}"));
                    assert!(!grid.positions.is_empty(), "{path} has no positions");
                    counts[1] += 1;
                }
                Kind::Params => {
                    Params::default()
                        .parse_over(&text, path)
                        .unwrap_or_else(|e| panic!("{e}"));
                    counts[2] += 1;
                }
            }
        }
        assert_eq!(counts, expected, "{set}: labs, grids, parameter files");
        for (total, count) in totals.iter_mut().zip(counts) {
            *total += count;
        }
    }
    assert_eq!(totals, [89, 79, 31], "labs, grids, parameter files");
}

/// The corners and height of each wall as bits.
fn wall_bits(walls: &[Wall]) -> Vec<(u64, Vec<(u64, u64)>)> {
    walls
        .iter()
        .map(|wall| {
            let corners = wall
                .corners
                .iter()
                .map(|p| (p.x.to_bits(), p.y.to_bits()))
                .collect();
            (wall.height.to_bits(), corners)
        })
        .collect()
}

/// Every lab of `set`, read at 2022 and at 2026.
fn labs_at_both_levels(set: &str) -> Vec<(String, Lab, Lab)> {
    files_of(set)
        .into_iter()
        .filter(|(_, kind)| *kind == Kind::Lab)
        .map(|(path, _)| {
            let bytes = shared_bytes(&path);
            let at = |compat| {
                Lab::parse_bytes_at(&bytes, &path, compat).unwrap_or_else(|e| panic!("{e}"))
            };
            let (old, new) = (at(Compat::V2022), at(Compat::V2026));
            (path, old, new)
        })
        .collect()
}

#[test]
fn every_old_lab_gives_the_same_walls_bit_for_bit_at_both_levels() {
    let mut labs = 0;
    let mut walls = 0;
    for (set, compat, _) in SETS {
        if compat != Compat::V2022 {
            continue;
        }
        for (path, old, new) in labs_at_both_levels(set) {
            assert_eq!(wall_bits(&old.walls), wall_bits(&new.walls), "{path}");
            assert_eq!(old, new, "{path}");
            labs += 1;
            walls += old.walls.len();
        }
    }
    // 69 labs; the 1193 walls are those of the 15 Row labs of pathfinder and rmi-2122 and the
    // polygons of the competition labs.
    assert_eq!((labs, walls), (69, 1193));
}

/// The labs with a construct that 2022 reads differently (`upstream-2026.md` §1.2: diagonals in
/// rmi-2324, floor lines in pc-2425).
const NEW_CONSTRUCTS: [&str; 6] = [
    "labs/rmi-2324/C1-lab.xml",
    "labs/rmi-2324/C1a-lab.xml",
    "labs/rmi-2324/C2-lab.xml",
    "labs/rmi-2324/C3-lab.xml",
    "labs/rmi-2324/C4-lab.xml",
    "labs/pc-2425/C1-lab.xml",
];

#[test]
fn only_the_diagonal_and_floor_line_labs_get_other_corners_at_2026() {
    let corner_bits = |lab: &Lab| -> Vec<Vec<(u64, u64)>> {
        wall_bits(&lab.walls).into_iter().map(|(_, c)| c).collect()
    };
    let mut differing = Vec::new();
    for (set, _, _) in SETS {
        for (path, old, new) in labs_at_both_levels(set) {
            if corner_bits(&old) != corner_bits(&new) {
                differing.push(path.clone());
            }
            // 2022 ignores a Row's Height: every Row wall is 4 high there.
            assert!(old.walls.iter().all(|w| w.height >= 1.0), "{path}");
        }
    }
    assert_eq!(differing, NEW_CONSTRUCTS);
}

#[test]
fn line_sensor_probabilities_are_the_spec_table() {
    // upstream-2026.md §13: the line configs set LineSensorTrueProb; every other config lacks
    // it, so the default 0.98 applies.
    let table = [
        ("rmi-2223/C1-config.xml", 0.98),
        ("rmi-2223/C2-config.xml", 1.0),
        ("rmi-2223/C2a-config.xml", 1.0),
        ("rmi-2223/C3-config.xml", 1.0),
        ("rmi-2223/C4-config.xml", 1.0),
        ("rmi-2223/C4XL-config.xml", 0.99),
        ("rmi-2324/C1-config.xml", 0.98),
        ("rmi-2324/C2-config.xml", 1.0),
        ("rmi-2324/C2-config-min.xml", 1.0),
        ("rmi-2324/C3-config.xml", 1.0),
        ("rmi-2324/C3-config-min.xml", 1.0),
        ("rmi-2324/C4-config.xml", 1.0),
    ];
    let mut configs = 0;
    for (set, _, _) in SETS {
        for (path, kind) in files_of(set) {
            if kind != Kind::Params {
                continue;
            }
            let text = String::from_utf8_lossy(&shared_bytes(&path)).into_owned();
            let params = Params::default()
                .parse_over(&text, &path)
                .unwrap_or_else(|e| panic!("{e}"));
            let expected = table
                .iter()
                .find(|(name, _)| path == format!("labs/{name}"))
                .map_or(0.98, |&(_, p)| p);
            assert_eq!(params.line_sensor_true_prob, expected, "{path}");
            configs += 1;
        }
    }
    assert_eq!(configs, 31);
}

#[test]
fn the_builtin_grid_was_path_grid_0_and_is_its_last_position_at_2026() {
    let path = "labs/pathfinder/pathGrid0.xml";
    let text = String::from_utf8_lossy(&shared_bytes(path)).into_owned();
    let shipped = Grid::parse(&text, path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(Grid::builtin(Compat::V2022), shipped);
    assert_eq!(
        Grid::builtin(Compat::V2026).positions,
        shipped.positions[4..]
    );
}

#[test]
fn line_labs_at_2026_have_lines_and_only_the_border_is_physical() {
    // upstream-2026.md §1.3: every Row of the rmi-2223/2324 labs is 0 high; pc-2425/C1 is the
    // rmi-2122 C1 maze plus floor lines in even rows (§13).
    for set in ["rmi-2223", "rmi-2324"] {
        for (path, kind) in files_of(set) {
            if kind == Kind::Lab {
                let lab = Lab::parse_bytes_at(&shared_bytes(&path), &path, Compat::V2026)
                    .unwrap_or_else(|e| panic!("{e}"));
                assert!(lab.walls.iter().all(|w| w.height == 0.0), "{path}");
            }
        }
    }
    let at = |path: &str, compat| {
        Lab::parse_bytes_at(&shared_bytes(path), path, compat).unwrap_or_else(|e| panic!("{e}"))
    };
    let pc = at("labs/pc-2425/C1-lab.xml", Compat::V2026);
    let c1 = at("labs/rmi-2122/C1-lab.xml", Compat::V2026);
    let solid: Vec<&Wall> = pc.walls.iter().filter(|w| w.height > 0.0).collect();
    let lines = pc.walls.len() - solid.len();
    assert_eq!(solid, c1.walls.iter().collect::<Vec<_>>());
    assert!(lines > 0);
    // 2022 reads the same file without its lines.
    assert_eq!(at("labs/pc-2425/C1-lab.xml", Compat::V2022).walls, c1.walls);
    // The 9 `\` and `/` of the rmi-2324 C1 patterns: 2022 drops them.
    // A Row rectangle's first side is horizontal; a diagonal's is not.
    let diagonal = |w: &&Wall| w.corners[0].y != w.corners[1].y;
    let c1_2324 = at("labs/rmi-2324/C1-lab.xml", Compat::V2026);
    assert_eq!(c1_2324.walls.iter().filter(diagonal).count(), 9);
    // The `/` at row 10, col 33 as a viewer receives it (§1.6, verified on the original).
    let dump = "\t<Wall Height=\"0\">\n\
                \t\t<Corner X=\"21.9293\" Y=\"10.0707\"/>\n\
                \t\t<Corner X=\"22.0707\" Y=\"9.92929\"/>\n\
                \t\t<Corner X=\"24.0707\" Y=\"11.9293\"/>\n\
                \t\t<Corner X=\"23.9293\" Y=\"12.0707\"/>\n";
    assert!(c1_2324.to_xml().contains(dump));
    let old = at("labs/rmi-2324/C1-lab.xml", Compat::V2022);
    assert_eq!(old.walls.iter().filter(diagonal).count(), 0);
}

#[test]
fn rmi_2425_c1_keeps_its_short_row_open_under_the_last_two_cells() {
    // upstream-2026.md §13: Pos 1 is 38 characters and ends in spaces, so its run ends at
    // col 33 (x = 24); the decorative `XX` of Pos 10 builds nothing.
    let path = "labs/rmi-2425/C1-lab.xml";
    for compat in Compat::ALL {
        let lab = Lab::parse_bytes_at(&shared_bytes(path), path, compat)
            .unwrap_or_else(|e| panic!("{e}"));
        let on_y2: Vec<(f64, f64)> = lab
            .walls
            .iter()
            .filter(|w| w.corners[0].y == 1.9 && w.corners[2].y == 2.1)
            .map(|w| (w.corners[0].x, w.corners[1].x))
            .collect();
        assert_eq!(on_y2, [(0.0, 24.0)], "{compat}");
    }
}

#[test]
fn a_broken_official_file_names_file_line_element_attribute_and_value() {
    let path = "labs/rmi-2223/C1-lab.xml";
    let text = String::from_utf8_lossy(&shared_bytes(path)).into_owned();
    let line = 1 + text
        .lines()
        .position(|l| l.contains("Height=\"0.0\""))
        .expect("a line row");
    let broken = text.replacen("Height=\"0.0\"", "Height=\"zero\"", 1);
    let err = Lab::parse_at(&broken, path, Compat::V2026).expect_err("unreadable height");
    assert_eq!(
        err.to_string(),
        format!("{path}:{line}: <Row Height=\"zero\">: expected a finite number"),
    );
    // 2022 never reads a Row's Height, as the 2022 original.
    assert!(Lab::parse_at(&broken, path, Compat::V2022).is_ok());
}
