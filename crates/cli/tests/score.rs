//! `ciberpath score` (issue 10 item 4): the official scorers' rules on real files — our agent's
//! map and path after a mission, the golden `mapping.out` — through the real binary.
//!
//! The expected values are computed by hand from the rules of `protocol.md` §4.6–4.7: a map
//! whose every non-space character is right scores 10 per character at offset (0, 0); a
//! start → token → start path along the shortest way scores 1 on a `planning.out` whose tour is
//! that way there and back. (The same files were checked against gawk and the upstream scripts
//! when this was written; the tests do not need gawk.)
mod common;

use std::path::Path;
use std::process::Output;

use ciberpath::scenario::{DEFAULT_GRID_XML, DEFAULT_LAB_XML};
use common::shared;

fn ciberpath(args: &[&str], dir: &Path) -> Output {
    common::ciberpath_in(dir, args)
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The built-in default maze as files, `lab.xml` / `grid.xml`, and the same maze with a second
/// target at the start cell put first (`two-lab.xml`): the C3 convention, target 0 at the start,
/// so its `planning.out` holds the tour ` 0 1 0` (start → token → start).
fn write_mazes(dir: &Path) {
    std::fs::write(dir.join("lab.xml"), DEFAULT_LAB_XML).expect("write");
    std::fs::write(dir.join("grid.xml"), DEFAULT_GRID_XML).expect("write");
    // The grid's one position is X="25" Y="5".
    assert!(
        DEFAULT_GRID_XML.contains(r#"X="25" Y="5""#),
        "{DEFAULT_GRID_XML}"
    );
    let at_start =
        "\t<Beacon X=\"25\" Y=\"5\" Height=\"4\"/>\n\t<Target X=\"25\" Y=\"5\" Radius=\"1\"/>\n";
    let two = DEFAULT_LAB_XML.replacen("\t<Beacon", &format!("{at_start}\t<Beacon"), 1);
    assert_ne!(two, DEFAULT_LAB_XML);
    std::fs::write(dir.join("two-lab.xml"), two).expect("write");
}

#[test]
fn our_agents_files_after_a_mission_score_as_the_official_scorers_expect() {
    let dir = tempfile::tempdir().expect("tmp");
    write_mazes(dir.path());
    let run = ciberpath(
        &["run", "--map", "run.map", "--path", "run.path"],
        dir.path(),
    );
    assert_eq!(run.status.code(), Some(0), "{}", stdout(&run));
    let map = std::fs::read_to_string(dir.path().join("run.map")).expect("map written");
    // Only map characters: the return path is in the path file, not drawn with `*`.
    assert!(map.chars().all(|c| " X|-I\n".contains(c)), "{map}");
    let marks = map.chars().filter(|c| !c.is_whitespace()).count();
    assert!(
        marks > 100,
        "the mission explored part of the maze: {marks}"
    );
    for compat in ["2022", "2026"] {
        let scored = ciberpath(
            &[
                "score", "--map", "run.map", "--lab", "lab.xml", "--grid", "grid.xml", "--compat",
                compat,
            ],
            dir.path(),
        );
        assert_eq!(scored.status.code(), Some(0));
        // Every character right, no warning: 10 per character.
        assert_eq!(stdout(&scored), format!("mapping score:{}\n", 10 * marks));

        let path = ciberpath(
            &[
                "score",
                "--path",
                "run.path",
                "--lab",
                "two-lab.xml",
                "--grid",
                "grid.xml",
                "--compat",
                compat,
            ],
            dir.path(),
        );
        let text = stdout(&path);
        assert!(text.starts_with("x 0 y 0\n"), "{text}");
        assert!(text.ends_with("x 0 y 0\nPlanning score: 1\n"), "{text}");
        // The Pathfinder lab itself (one target): scored against the same tour, start and
        // token as targets 0 and 1, with the same result.
        let pathfinder = ciberpath(
            &[
                "score", "--path", "run.path", "--lab", "lab.xml", "--grid", "grid.xml",
                "--compat", compat,
            ],
            dir.path(),
        );
        assert_eq!(pathfinder.status.code(), Some(0));
        assert_eq!(stdout(&pathfinder), text);
    }
    // The original's own planning.out for this lab (one beacon) has no tour line, so
    // planning_score.awk would read no best length and score every path 0; `score` uses the
    // Pathfinder reference instead (above), and says what it scored against in its help.
}

#[test]
fn the_golden_mapping_out_scores_3110_and_a_bad_path_scores_0() {
    let dir = tempfile::tempdir().expect("tmp");
    let lab = shared("labs/rmi-2122/C2-lab.xml");
    let grid = shared("labs/rmi-2122/C2-grid.xml");
    let golden = shared("golden/sim-outputs/C2-mapping.out");
    let (lab, grid, golden) = (
        lab.to_str().unwrap(),
        grid.to_str().unwrap(),
        golden.to_str().unwrap(),
    );
    let out = ciberpath(
        &["score", "--map", golden, "--lab", lab, "--grid", grid],
        dir.path(),
    );
    assert_eq!(stdout(&out), "mapping score:3110\n");
    // The C2 lab's one target is at the start: its planning.out has `0` where mapping.out has
    // `I`, one character wrong, −5 instead of +10.
    let c4 = ciberpath(
        &[
            "score",
            "--map",
            golden,
            "--lab",
            lab,
            "--grid",
            grid,
            "--against",
            "planning",
        ],
        dir.path(),
    );
    assert_eq!(stdout(&c4), "mapping score:3095\n");
    // A map shorter than 27 lines warns, in each version's words.
    std::fs::write(dir.path().join("short.map"), "X\n").expect("write");
    let old = ciberpath(
        &[
            "score",
            "--map",
            "short.map",
            "--lab",
            lab,
            "--grid",
            grid,
            "--compat",
            "2022",
        ],
        dir.path(),
    );
    assert!(
        stdout(&old).starts_with("line length is not correct!\nnumber of lines is not correct!\n")
    );
    let new = ciberpath(
        &["score", "--map", "short.map", "--lab", lab, "--grid", grid],
        dir.path(),
    );
    assert!(stdout(&new).starts_with("length of line 1 is not correct!\n"));

    // A path through a wall: one score line in 2026, two in 2022 — both 0.
    let c3_lab = shared("labs/rmi-2122/C3-lab.xml");
    let c3_grid = shared("labs/rmi-2122/C3-grid.xml");
    let (c3_lab, c3_grid) = (c3_lab.to_str().unwrap(), c3_grid.to_str().unwrap());
    std::fs::write(dir.path().join("bad.path"), "0 0\n0 2\n0 0\n").expect("write");
    for (compat, lines) in [("2026", 1), ("2022", 2)] {
        let out = ciberpath(
            &[
                "score", "--path", "bad.path", "--lab", c3_lab, "--grid", c3_grid, "--compat",
                compat,
            ],
            dir.path(),
        );
        let text = stdout(&out);
        assert!(text.contains("Error in path\n"), "{text}");
        assert_eq!(text.matches("Planning score: 0\n").count(), lines, "{text}");
    }
}

#[test]
fn bad_input_is_refused_with_a_sentence() {
    let dir = tempfile::tempdir().expect("tmp");
    write_mazes(dir.path());
    let missing = ciberpath(
        &[
            "score", "--map", "none.map", "--lab", "lab.xml", "--grid", "grid.xml",
        ],
        dir.path(),
    );
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("cannot read none.map"));
    std::fs::write(dir.path().join("m.map"), "").expect("write");
    let pos = ciberpath(
        &[
            "score", "--map", "m.map", "--lab", "lab.xml", "--grid", "grid.xml", "--pos", "2",
        ],
        dir.path(),
    );
    assert_eq!(pos.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&pos.stderr).contains("--pos 2: the grid has 1 position"));
    let compat = ciberpath(
        &[
            "score", "--map", "m.map", "--lab", "lab.xml", "--compat", "2024",
        ],
        dir.path(),
    );
    assert_eq!(compat.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&compat.stderr).contains("must be 2022 or 2026"));
    let nothing = ciberpath(&["score", "--lab", "lab.xml"], dir.path());
    assert_eq!(nothing.status.code(), Some(2));
}
