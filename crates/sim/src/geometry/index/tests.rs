//! The index against the core on hand-made labs: sweeps of poses, and lines of sight in random
//! mazes with walls that may give NaN (a triangle, a zero-length edge) and in a lab too large for
//! the cheap crossing distances. The official labs are in `crate::tests::geometry_index`.
use ciberpath_proto::{Lab, Point, Wall};

use super::WallIndex;
use crate::cmath::PI;
use crate::geometry::plane::{angle_to, distance};
use crate::geometry::sight::{Sight, SightLine};
use crate::geometry::walls::Walls;
use crate::test_labs::{lab, p, rect};
use std::f64::consts::FRAC_PI_2;

#[test]
fn index_equals_brute_force_on_a_sweep() {
    let l = lab(
        8.0,
        4.0,
        vec![
            rect(1.9, 0.0, 2.1, 2.0),
            rect(4.0, 1.9, 8.0, 2.1),
            rect(5.9, 2.0, 6.1, 4.0),
        ],
    );
    let idx = WallIndex::new(&l);
    let g = idx.walls();
    let mut k = 0u32;
    for ix in 0..40 {
        for iy in 0..20 {
            let q = p(0.05 + f64::from(ix) * 0.2, 0.05 + f64::from(iy) * 0.2);
            k += 1;
            assert_eq!(
                idx.wall_distance(q).to_bits(),
                g.wall_distance(q).to_bits(),
                "{q:?}"
            );
            assert_eq!(idx.wall_distance_below(q, 0.5), g.wall_distance(q) < 0.5);
            for j in 0..16 {
                let dir = -PI + f64::from(j) * PI / 8.0 + f64::from(k % 7) * 0.01;
                let d = p(dir.cos(), dir.sin());
                assert_eq!(
                    idx.ray_distance(q, dir, d, None).to_bits(),
                    g.ray_distance(q, dir, None).to_bits(),
                    "{q:?} {dir}"
                );
                assert_eq!(
                    idx.ir_walls(q, dir, d).to_bits(),
                    g.ir_walls(q, dir).to_bits(),
                    "{q:?} {dir}"
                );
            }
        }
    }
}

#[test]
fn lines_of_sight_agree_with_the_full_minimum() {
    // A C3-like jumble of pieces; probe a deterministic spread of points and bearings,
    // including points on edges and corners (where NaN and coincidences arise).
    let l = lab(
        28.0,
        14.0,
        vec![
            rect(1.9, 0.0, 2.1, 2.0),
            rect(0.0, 3.9, 6.0, 4.1),
            rect(5.9, 2.0, 6.1, 4.0),
            rect(9.9, 5.9, 14.1, 6.1),
        ],
    );
    let (index, core) = (WallIndex::new(&l), Walls::new(&l));
    let mut checked = 0;
    for xi in 0..=56 {
        for yi in 0..=28 {
            let q = p(
                f64::from(xi) * 0.5 - 0.1 * f64::from(xi % 3),
                f64::from(yi) * 0.5,
            );
            for limit in [0.4995, 0.9, 2.0] {
                assert_eq!(
                    index.wall_distance_below(q, limit),
                    core.wall_distance(q) < limit,
                    "{q:?}"
                );
            }
            for k in 0..16 {
                let dir = f64::from(k) * PI / 8.0 - PI;
                let d = core.ray_distance(q, dir, None);
                for limit in [0.5, 2.0, 7.0] {
                    let expected = d != -1.0 && d < limit;
                    let sight = SightLine::along(q, dir, limit);
                    assert_eq!(index.ray_blocked(&sight, None), expected, "{q:?} {dir}");
                    checked += 1;
                }
            }
        }
    }
    assert_eq!(checked, 57 * 29 * 16 * 3);
}

/// A small deterministic generator for the maze tests (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A 14 × 7 maze of 0.2-thick wall pieces on the cell lines, as Row patterns give (runs that
/// overlap at their ends, shared edge lines), plus `extra` walls.
fn maze_lab(rng: &mut Rng, extra: Vec<Wall>) -> Lab {
    let mut walls = Vec::new();
    for row in 0..7 {
        for col in 0..14 {
            let (x, y) = (2.0 * f64::from(col), 2.0 * f64::from(row));
            if col > 0 && rng.below(4) == 0 {
                walls.push(rect(x - 0.1, y - 0.1, x + 0.1, y + 2.1));
            }
            if row > 0 && rng.below(4) == 0 {
                walls.push(rect(x - 0.1, y - 0.1, x + 2.1, y + 0.1));
            }
        }
    }
    walls.extend(extra);
    lab(28.0, 14.0, walls)
}

/// Ray origins that stress the index: random points, points exactly on and just beside wall
/// lines and corners, and tangent points of the 0.5 circles round corners.
fn origins(rng: &mut Rng, corners: &[Point], n: usize) -> Vec<Point> {
    (0..n)
        .map(|_| {
            let c = corners[rng.below(corners.len())];
            let angle = rng.uniform(-PI, PI);
            match rng.below(6) {
                0 => p(rng.uniform(-0.5, 28.5), rng.uniform(-0.5, 14.5)),
                1 => p(c.x, rng.uniform(0.0, 14.0)),
                2 => p(
                    rng.uniform(0.0, 28.0),
                    c.y + [0.0, 1e-7, -1e-7, 2e-6][rng.below(4)],
                ),
                3 => c,
                _ => p(c.x + 0.5 * angle.cos(), c.y + 0.5 * angle.sin()),
            }
        })
        .collect()
}

/// Every answer of the index equals the core's: lines of sight towards random points, corners
/// (the bearing exactly through them) and along the axes, with random limits and limits exactly
/// at corner distances; point distances below a limit.
fn compare_lines_of_sight(lab: &Lab, rng: &mut Rng, n_origins: usize) -> (usize, usize) {
    let index = WallIndex::new(lab);
    let core = index.walls();
    let corners = core.corners.clone();
    let (mut compared, mut blocked) = (0, 0);
    for o in origins(rng, &corners, n_origins) {
        for _ in 0..12 {
            let c = corners[rng.below(corners.len())];
            let (dir, limit) = match rng.below(5) {
                0 => (angle_to(o, c), distance(o, c)),
                1 => (angle_to(o, c), rng.uniform(0.0, 35.0)),
                2 => (
                    [0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI][rng.below(5)],
                    rng.uniform(0.0, 35.0),
                ),
                _ => {
                    let f = p(rng.uniform(0.0, 28.0), rng.uniform(0.0, 14.0));
                    (angle_to(o, f), distance(o, f))
                }
            };
            let sight = SightLine::along(o, dir, limit);
            let got = index.ray_blocked(&sight, None);
            assert_eq!(
                got,
                core.ray_blocked(&sight, None),
                "origin {o:?} bearing {dir} limit {limit}"
            );
            compared += 1;
            blocked += usize::from(got);
        }
        for limit in [0.4995, 0.5, 0.9, rng.uniform(0.0, 3.0)] {
            assert_eq!(
                index.wall_distance_below(o, limit),
                core.wall_distance_below(o, limit),
                "origin {o:?} limit {limit}"
            );
        }
    }
    (compared, blocked)
}

#[test]
fn a_lab_beyond_the_cheap_distances_gives_the_same_answers() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let mut l = maze_lab(&mut rng, vec![]);
    (l.width, l.height) = (300.0, 300.0);
    assert!(!WallIndex::new(&l).approx_ok, "every crossing is exact");
    let (compared, _) = compare_lines_of_sight(&l, &mut rng, 300);
    assert_eq!(compared, 300 * 12);
}

#[test]
fn lines_of_sight_in_random_mazes_agree_with_the_core() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut total = 0;
    for k in 0..12 {
        // Some labs hold a triangle and a wall with a zero-length edge: walls that may give
        // NaN, where the index must fall back to the core.
        let extra = if k % 3 == 2 {
            vec![
                Wall {
                    height: 4.0,
                    corners: vec![p(8.3, 1.2), p(11.0, 2.5), p(9.0, 5.1)],
                },
                Wall {
                    height: 4.0,
                    corners: vec![p(20.1, 6.1), p(21.9, 6.1), p(21.9, 6.1), p(20.1, 7.9)],
                },
            ]
        } else {
            vec![]
        };
        let l = maze_lab(&mut rng, extra);
        let (compared, blocked) = compare_lines_of_sight(&l, &mut rng, 1500);
        assert!(
            blocked > compared / 20 && blocked < compared * 19 / 20,
            "both answers occur: {blocked} of {compared}"
        );
        total += compared;
    }
    assert_eq!(total, 12 * 1500 * 12);
}

#[test]
fn a_ray_along_a_far_slanted_side_is_asked_of_the_core() {
    // Origins on the line of the triangle's side (20, 5.3) → (24.1, 7.7), rays within a few ulps
    // of its bearing. The original intersects that nearly collinear side wherever it lies and may
    // report a "hit" nearer than the true one on the wall in between (x = 15): the index, which
    // would stop at that wall, must give the core's answer.
    let triangle = Wall {
        height: 4.0,
        corners: vec![p(20.0, 5.3), p(24.1, 7.7), p(19.0, 9.0)],
    };
    let wall = rect(14.9, 0.0, 15.1, 6.0);
    let l = lab(28.0, 14.0, vec![triangle, wall.clone()]);
    let index = WallIndex::new(&l);
    let core = index.walls();
    let without_triangle = Walls::new(&lab(28.0, 14.0, vec![wall]));
    let (a, b) = (p(20.0, 5.3), p(24.1, 7.7));
    let mut spurious = 0;
    for i in 0..2000 {
        let t = -0.3 - 1.5 * f64::from(i) / 2000.0;
        let q = p(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
        let bearing = angle_to(q, a);
        for k in -4i64..=4 {
            let theta = f64::from_bits(bearing.to_bits().wrapping_add_signed(k));
            let d = p(theta.cos(), theta.sin());
            let slow = core.ray_distance(q, theta, None);
            assert_eq!(
                index.ray_distance(q, theta, d, None).to_bits(),
                slow.to_bits(),
                "{q:?} θ={theta}"
            );
            let sight = SightLine::along(q, theta, 1.9);
            assert_eq!(
                index.ray_blocked(&sight, None),
                core.ray_blocked(&sight, None)
            );
            let true_hit = without_triangle.ray_distance(q, theta, None);
            spurious += usize::from(slow < true_hit);
        }
    }
    assert!(
        spurious > 0,
        "some rays meet the far side's spurious hit first"
    );
}

#[test]
fn a_ray_along_a_far_axis_parallel_face_is_asked_of_the_core() {
    // Origins an ulp or a few off the line of the faces y = 5.9 and y = 6.1 of the wall at
    // x ∈ [16, 24], rays within the angle its ends subtend (about 1e-16 from horizontal): the
    // original's tan formulation may then put a "hit" on that face nearer than the true one on
    // the wall in between (x = 10.9).
    let face = rect(16.0, 5.9, 24.0, 6.1);
    let wall = rect(10.9, 4.0, 11.1, 8.0);
    let index = WallIndex::new(&lab(28.0, 14.0, vec![face, wall.clone()]));
    let core = index.walls();
    let without_face = Walls::new(&lab(28.0, 14.0, vec![wall]));
    let mut spurious = 0;
    for i in 0..100 {
        let x = 2.0 + 8.0 * f64::from(i) / 100.0;
        for k in -3i64..=3 {
            for (line, ends) in [
                (5.9f64, [p(24.0, 5.9), p(16.0, 5.9)]),
                (6.1, [p(16.0, 6.1), p(24.0, 6.1)]),
            ] {
                let q = p(x, f64::from_bits(line.to_bits().wrapping_add_signed(k)));
                let (alpha, beta) = (angle_to(q, ends[0]), angle_to(q, ends[1]));
                for s in 0..=20 {
                    let theta = alpha + (beta - alpha) * f64::from(s) / 20.0;
                    let d = p(theta.cos(), theta.sin());
                    let slow = core.ray_distance(q, theta, None);
                    assert_eq!(
                        index.ray_distance(q, theta, d, None).to_bits(),
                        slow.to_bits(),
                        "{q:?} θ={theta:e}"
                    );
                    assert_eq!(
                        index.ir_walls(q, theta, d).to_bits(),
                        core.ir_walls(q, theta).to_bits(),
                        "IR {q:?} θ={theta:e}"
                    );
                    spurious += usize::from(slow < without_face.ray_distance(q, theta, None));
                }
            }
        }
    }
    assert!(
        spurious > 0,
        "some rays meet the far face's spurious hit first"
    );
}
