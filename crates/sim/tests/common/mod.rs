//! Helpers shared by the integration tests: the official files under `../shared/`.
#![allow(dead_code)]

use ciberpath_proto::{Grid, Lab, Params};

/// The text of an official file `<shared>/<path>`; a missing file fails the test with the one
/// message of `ciberpath_testdata::Missing` (also outside CI: these tests are not optional).
pub fn shared(path: &str) -> String {
    ciberpath_testdata::text(path)
}

/// A lab file of `../shared/labs/`.
pub fn lab(path: &str) -> Lab {
    match Lab::parse(&shared(&format!("labs/{path}")), path) {
        Ok(lab) => lab,
        Err(e) => panic!("{path}: {e}"),
    }
}

/// A grid file of `../shared/labs/`.
pub fn grid(path: &str) -> Grid {
    match Grid::parse(&shared(&format!("labs/{path}")), path) {
        Ok(grid) => grid,
        Err(e) => panic!("{path}: {e}"),
    }
}

/// A parameters file of `../shared/labs/`, parsed over the defaults.
pub fn params(path: &str) -> Params {
    match Params::default().parse_over(&shared(&format!("labs/{path}")), path) {
        Ok(p) => p,
        Err(e) => panic!("{path}: {e}"),
    }
}

/// Every official lab file (relative to `../shared/labs/`).
pub const ALL_LABS: &[&str] = &[
    "rmi-2122/C1-lab.xml",
    "rmi-2122/C2-lab.xml",
    "rmi-2122/C2-lab-min.xml",
    "rmi-2122/C3-lab.xml",
    "rmi-2122/C3-lab-2.xml",
    "rmi-2122/C3-lab-min.xml",
    "rmi-2122/C4-lab.xml",
    "rmi-2122/C5-lab.xml",
    "pathfinder/pathFinderDefault_lab.xml",
    "pathfinder/pathFinderCorridor.xml",
    "pathfinder/pathFinderCorridor1.xml",
    "pathfinder/pathFinderEval1.xml",
    "pathfinder/pathFinderEval2.xml",
    "pathfinder/pathFinderEval3.xml",
    "pathfinder/pathFinder_PC_Scenario1_lab.xml",
];
