//! The `.map` and `.path` writers against the simulator's own outputs (`protocol.md` §4.3–4.7).
//!
//! * The C2 lab fully explored gives exactly the golden `mapping.out` (`shared/golden`).
//! * On generated mazes (start anywhere), a fully explored map equals what the simulator's
//!   §4.3 fill rule writes, re-implemented here as an oracle from the true walls; the oracle is
//!   itself checked against the golden file.
//! * A `.path` tour of the mission's return path passes the `planning_score.awk` rules (§4.7)
//!   on that oracle map: starts and ends at `0 0`, one cell per step, every step's midpoint `X`.
use ciberpath_agent::map::{to_path_text, tour, Cell, Dir, GridMap};
use ciberpath_agent::mission::{Mission, State};
use ciberpath_agent::testmaze::TestMaze;

fn shared(path: &str) -> String {
    ciberpath_testdata::text(path)
}

/// The simulator's `mapping.out` for `maze` (§4.3 steps 1–6), from the true walls.
fn oracle_mapping_out(maze: &TestMaze) -> String {
    const H: usize = 27;
    const W: usize = 55;
    let mut l = vec![vec![' '; W]; H];
    let start = maze.start();
    let at = |twice_dy: i32, twice_dx: i32| {
        let ly = usize::try_from(twice_dy + 13).ok()?;
        let lx = usize::try_from(twice_dx + 27).ok()?;
        (ly < H && lx < W).then_some((ly, lx))
    };
    // Step 2: every wall, including the border (cells just outside the lab).
    for row in -1..=maze.rows() {
        for col in -1..=maze.cols() {
            let cell = Cell::new(row, col);
            let (dy, dx) = (2 * (row - start.row), 2 * (col - start.col));
            for (dir, c, (wy, wx)) in [(Dir::East, '|', (0, 1)), (Dir::North, '-', (1, 0))] {
                let next = cell.step(dir);
                let wall = if maze.contains(cell) && maze.contains(next) {
                    !maze.is_open(cell, dir)
                } else {
                    // A border segment lies between a lab cell and one outside.
                    maze.contains(cell) != maze.contains(next)
                };
                if let (true, Some((ly, lx))) = (wall, at(dy + wy, dx + wx)) {
                    l[ly][lx] = c;
                }
            }
        }
    }
    // Steps 3–4: flood X from the start through non-corner spaces.
    let corner = |ly: usize, lx: usize| ly % 2 == 0 && lx % 2 == 0;
    let mut stack = vec![(13usize, 27usize)];
    l[13][27] = 'X';
    while let Some((ly, lx)) = stack.pop() {
        let around = [
            (ly.wrapping_sub(1), lx),
            (ly + 1, lx),
            (ly, lx.wrapping_sub(1)),
            (ly, lx + 1),
        ];
        for (ny, nx) in around {
            if ny < H && nx < W && l[ny][nx] == ' ' && !corner(ny, nx) {
                l[ny][nx] = 'X';
                stack.push((ny, nx));
            }
        }
    }
    // Step 5: clear walls with no X across them.
    for ly in 0..H {
        for lx in 0..W {
            let across = match l[ly][lx] {
                '|' => [(ly, lx.wrapping_sub(1)), (ly, lx + 1)],
                '-' => [(ly.wrapping_sub(1), lx), (ly + 1, lx)],
                _ => continue,
            };
            let seen = across
                .iter()
                .any(|&(y, x)| y < H && x < W && l[y][x] == 'X');
            if !seen {
                l[ly][lx] = ' ';
            }
        }
    }
    // Step 6.
    l[13][27] = 'I';
    l.iter()
        .rev()
        .map(|line| line.iter().collect::<String>() + "\n")
        .collect()
}

/// The map after visiting every cell reachable from the start, observing its four walls.
fn fully_explored(maze: &TestMaze) -> GridMap {
    let mut map = GridMap::new();
    for abs in maze.cells() {
        if maze.distance(maze.start(), abs).is_none() {
            continue;
        }
        let cell = maze.to_rel(abs);
        map.mark_visited(cell);
        for dir in Dir::ALL {
            map.observe(cell, dir, maze.wall_rel(cell, dir));
        }
    }
    map
}

fn c2_maze() -> TestMaze {
    let lab = ciberpath_proto::Lab::parse(&shared("labs/rmi-2122/C2-lab.xml"), "C2-lab.xml")
        .expect("C2 lab parses");
    let grid = ciberpath_proto::Grid::parse(&shared("labs/rmi-2122/C2-grid.xml"), "C2-grid.xml")
        .expect("C2 grid parses");
    let p = grid.positions[0];
    let start = Cell::new((p.y / 2.0).floor() as i32, (p.x / 2.0).floor() as i32);
    TestMaze::from_lab(&lab, start, start)
}

#[test]
fn the_fully_explored_c2_lab_is_the_golden_mapping_out() {
    let golden = shared("golden/sim-outputs/C2-mapping.out");
    let maze = c2_maze();
    assert_eq!(oracle_mapping_out(&maze), golden, "the oracle follows §4.3");
    assert_eq!(fully_explored(&maze).to_map_text(), golden);
}

#[test]
fn fully_explored_generated_mazes_match_the_simulator_rule_wherever_the_start_is() {
    for seed in 0..100 {
        let maze = TestMaze::generate(seed, [0.0, 0.1, 0.3][seed as usize % 3]);
        assert_eq!(
            fully_explored(&maze).to_map_text(),
            oracle_mapping_out(&maze),
            "seed {seed}\n{}",
            maze.picture()
        );
    }
}

/// The mission's return path after a perfect-perception run (as in `discrete_mission.rs`).
fn mission_return_path(maze: &TestMaze) -> (GridMap, Vec<Cell>) {
    let mut map = GridMap::new();
    let mut mission = Mission::default();
    let (mut robot, mut heading) = (Cell::START, Dir::East);
    let observe = |map: &mut GridMap, cell: Cell| {
        map.mark_visited(cell);
        for dir in Dir::ALL {
            map.observe(cell, dir, maze.wall_rel(cell, dir));
        }
    };
    observe(&mut map, robot);
    for _ in 0..5000 {
        let seen = robot == maze.token_rel();
        if seen {
            map.set_token(robot);
        }
        let decision = mission.decide(&map, robot, heading, seen);
        if decision.state == State::Done {
            break;
        }
        if let Some(&next) = decision.path.get(1) {
            heading = robot.dir_to(next).expect("adjacent");
            robot = next;
            observe(&mut map, robot);
        }
    }
    assert_eq!(mission.state(), State::Done);
    (map, mission.return_path().to_vec())
}

/// `planning_score.awk`'s checks (§4.7) of a `.path` text on a reference map text.
fn planning_rules_hold(path_text: &str, reference: &str) -> Result<usize, String> {
    let lines: Vec<Vec<char>> = reference.lines().map(|l| l.chars().collect()).collect();
    // mapref[28 − line][col], 1-based: the bottom line is mapref[1].
    let mapref = |y: i32, x: i32| -> char {
        // Line 28 − y from the top (1-based), i.e. index 27 − y.
        usize::try_from(27 - y)
            .ok()
            .and_then(|i| lines.get(i))
            .and_then(|l| usize::try_from(x - 1).ok().and_then(|j| l.get(j)))
            .copied()
            .unwrap_or(' ')
    };
    let mut points = Vec::new();
    for line in path_text.split_terminator('\n') {
        let mut fields = line.split_whitespace();
        let x: i32 = fields.next().and_then(|f| f.parse().ok()).ok_or("bad x")?;
        let y: i32 = fields.next().and_then(|f| f.parse().ok()).ok_or("bad y")?;
        points.push((x, y));
    }
    if points.first() != Some(&(0, 0)) {
        return Err("Path does not start at 0 0".into());
    }
    for pair in points.windows(2) {
        let ((px, py), (x, y)) = (pair[0], pair[1]);
        if mapref(py + (y - py) / 2 + 14, px + (x - px) / 2 + 28) != 'X' {
            return Err(format!("Error in path at {x} {y}"));
        }
    }
    if points.last() != Some(&(0, 0)) {
        return Err("Path does not finish at 0 0".into());
    }
    Ok(points.len() - 1)
}

#[test]
fn the_path_file_of_the_return_passes_the_planning_score_rules() {
    for seed in 0..60 {
        let maze = TestMaze::generate(seed, 0.15);
        let (map, return_path) = mission_return_path(&maze);
        let text = to_path_text(&tour(&return_path));
        let optimum = maze.true_shortest_len().expect("connected");
        let reference = oracle_mapping_out(&maze);
        assert_eq!(
            planning_rules_hold(&text, &reference),
            Ok(2 * optimum),
            "seed {seed}\n{text}"
        );
        // The map the agent hands in scores only matches on the explored part: every
        // non-space character it writes is the reference character (mapping_score's +10).
        let agent = map.to_map_text();
        for (a, r) in agent.lines().zip(reference.lines()) {
            for (ca, cr) in a.chars().zip(r.chars()) {
                assert!(
                    ca == ' ' || ca == cr,
                    "seed {seed}: {ca:?} vs {cr:?}\n{agent}"
                );
            }
        }
    }
}

#[test]
fn the_map_file_carries_no_path_marks() {
    // The return path goes to the path file only: the map holds nothing mapping_score.awk
    // would count against it (only `X`, `|`, `-`, `I` and spaces).
    let maze = TestMaze::generate(11, 0.1);
    let (map, return_path) = mission_return_path(&maze);
    assert!(return_path.len() > 1);
    let text = map.to_map_text();
    assert!(text.chars().all(|c| " X|-I\n".contains(c)), "{text}");
}
