//! The expected IR reading for a believed wall geometry: the agent's own copy of the sensor model
//! of `physics.md` §5, with its derivatives, for the Kalman filter's wall-distance updates.
//!
//! A sensor at angle φ on the rim of the robot (x, y, θ) sits at p = (x, y) + 0.5·(cos(θ+φ),
//! sin(θ+φ)) and looks along ψ = θ + φ. Its distance d is the minimum over three rays (ψ, ψ ± π/6)
//! hitting wall faces, and over the wall corners whose bearing from p is within ±π/6 of ψ; the
//! ideal reading is 1/d. Geometry here is in the agent's frame (lab units, origin at the start
//! cell's centre, x east, y north) and made of axis-aligned faces, as every Row-pattern maze is.
//!
//! Invariant: [`predict`] only answers when the winning hit is on an *exact* face or corner and no
//! *uncertain* element (an unknown wall, or a wall whose thickness is not known) could be as
//! close; otherwise it returns `None` and the filter skips that sensor.

use std::f64::consts::FRAC_PI_6;

/// Distance margin by which a certain hit must beat every uncertain element.
const UNCERTAIN_MARGIN: f64 = 0.05;

/// Robot radius: sensors sit on the rim.
pub const SENSOR_RADIUS: f64 = 0.5;

/// The default IR sensors' rim angles (radians: 0°, +60°, −60°, 180°, `physics.md` §5), by id,
/// for the tests.
#[cfg(test)]
pub(crate) const DEFAULT_ANGLES: [f64; 4] = [
    0.0,
    std::f64::consts::FRAC_PI_3,
    -std::f64::consts::FRAC_PI_3,
    std::f64::consts::PI,
];

/// An axis-aligned wall face (a segment).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Face {
    /// x = `x`, for y in [`y0`, `y1`].
    Vertical {
        /// Abscissa.
        x: f64,
        /// Lower end.
        y0: f64,
        /// Upper end.
        y1: f64,
    },
    /// y = `y`, for x in [`x0`, `x1`].
    Horizontal {
        /// Ordinate.
        y: f64,
        /// Left end.
        x0: f64,
        /// Right end.
        x1: f64,
    },
}

impl Face {
    /// The squared distance from `p` to the face: no ray from `p` hits it nearer.
    fn distance_squared(&self, p: [f64; 2]) -> f64 {
        let gap = |v: f64, lo: f64, hi: f64| (lo - v).max(v - hi).max(0.0);
        let (along, across) = match *self {
            Face::Vertical { x, y0, y1 } => (gap(p[1], y0, y1), x - p[0]),
            Face::Horizontal { y, x0, x1 } => (gap(p[0], x0, x1), y - p[1]),
        };
        along * along + across * across
    }

    /// Whether every ray from `p` meets the face farther than `d` (by its distance, with a
    /// relative margin for the rays' rounding): it cannot be the nearest of distance `d`.
    fn beyond(&self, p: [f64; 2], d: f64) -> bool {
        self.distance_squared(p) > d * d * (1.0 + DISTANCE_MARGIN)
    }
}

/// The relative margin of [`Face::beyond`] (on squared distances).
const DISTANCE_MARGIN: f64 = 1e-9;

/// The believed geometry near the robot.
#[derive(Debug, Clone, Default)]
pub struct Scene {
    /// Faces known exactly.
    pub faces: Vec<Face>,
    /// Corners known exactly.
    pub corners: Vec<[f64; 2]>,
    /// Faces that may or may not be there, or not exactly there.
    pub uncertain_faces: Vec<Face>,
    /// Corners that may or may not be there.
    pub uncertain_corners: Vec<[f64; 2]>,
}

/// The six poses `doubt` from `pose`, one coordinate at a time: `doubt.0` along x, then along
/// y (each way), `doubt.1` of heading (each way). Where a reading must be read the same way for
/// it to count, whatever the estimate's error within that doubt.
pub fn poses_around(pose: Pose, (d, h): (f64, f64)) -> [Pose; 6] {
    [
        (d, 0.0, 0.0),
        (-d, 0.0, 0.0),
        (0.0, d, 0.0),
        (0.0, -d, 0.0),
        (0.0, 0.0, h),
        (0.0, 0.0, -h),
    ]
    .map(|(dx, dy, dt)| Pose {
        x: pose.x + dx,
        y: pose.y + dy,
        theta: pose.theta + dt,
    })
}

/// A pose in the agent's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// East.
    pub x: f64,
    /// North.
    pub y: f64,
    /// Heading, radians counter-clockwise from east.
    pub theta: f64,
}

/// A predicted sensor distance with its gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrPrediction {
    /// Distance from the sensor to the nearest hit.
    pub d: f64,
    /// ∂d/∂(x, y, θ).
    pub grad: [f64; 3],
}

impl IrPrediction {
    /// The ideal reading 1/d.
    pub fn reading(&self) -> f64 {
        1.0 / self.d
    }

    /// ∂(1/d)/∂(x, y, θ) = −∇d / d².
    pub fn reading_grad(&self) -> [f64; 3] {
        let k = -1.0 / (self.d * self.d);
        [k * self.grad[0], k * self.grad[1], k * self.grad[2]]
    }
}

/// Distance along a ray from `p` with direction (cos α, sin α) = (`c`, `s`) to `face`, with its
/// gradient with respect to the pose (through p and α). `dp_dtheta` = ∂p/∂θ.
fn ray_hit(
    p: [f64; 2],
    dp_dtheta: [f64; 2],
    (s, c): (f64, f64),
    face: &Face,
) -> Option<IrPrediction> {
    match *face {
        Face::Vertical { x, y0, y1 } => {
            if c.abs() < 1e-12 {
                return None;
            }
            let t = (x - p[0]) / c;
            if t <= 0.0 {
                return None;
            }
            let y = p[1] + t * s;
            if y < y0 || y > y1 {
                return None;
            }
            // t = (x − p_x)/cos α: ∂t/∂X = −1/c; ∂t/∂θ = −p_x'/c + (x − p_x)·sin α/c².
            let dt_dtheta = -dp_dtheta[0] / c + (x - p[0]) * s / (c * c);
            Some(IrPrediction {
                d: t,
                grad: [-1.0 / c, 0.0, dt_dtheta],
            })
        }
        Face::Horizontal { y, x0, x1 } => {
            if s.abs() < 1e-12 {
                return None;
            }
            let t = (y - p[1]) / s;
            if t <= 0.0 {
                return None;
            }
            let x = p[0] + t * c;
            if x < x0 || x > x1 {
                return None;
            }
            let dt_dtheta = -dp_dtheta[1] / s - (y - p[1]) * c / (s * s);
            Some(IrPrediction {
                d: t,
                grad: [0.0, -1.0 / s, dt_dtheta],
            })
        }
    }
}

/// Distance to a corner inside the cone (bearing within ±π/6 of the axis (cos ψ, sin ψ) =
/// `axis`), with its gradient.
fn corner_hit(
    p: [f64; 2],
    dp_dtheta: [f64; 2],
    axis: (f64, f64),
    q: [f64; 2],
) -> Option<IrPrediction> {
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let along = dx * axis.1 + dy * axis.0;
    let d2 = dx * dx + dy * dy;
    // cos(bearing − ψ) ≥ cos π/6  ⇔  along ≥ 0 and along² ≥ cos²(π/6)·d².
    if along <= 0.0 || along * along < 0.75 * d2 {
        return None;
    }
    let d = d2.sqrt();
    Some(IrPrediction {
        d,
        grad: [
            -dx / d,
            -dy / d,
            -(dx * dp_dtheta[0] + dy * dp_dtheta[1]) / d,
        ],
    })
}

/// The sensor's position and ∂p/∂θ.
fn sensor_origin(pose: Pose, phi: f64) -> ([f64; 2], [f64; 2]) {
    let (s, c) = (pose.theta + phi).sin_cos();
    (
        [pose.x + SENSOR_RADIUS * c, pose.y + SENSOR_RADIUS * s],
        [-SENSOR_RADIUS * s, SENSOR_RADIUS * c],
    )
}

/// Nearest hit among `faces` and `corners`, every ray against every face: the reference
/// [`predict`] is tested against.
#[cfg(test)]
fn nearest(pose: Pose, phi: f64, faces: &[Face], corners: &[[f64; 2]]) -> Option<IrPrediction> {
    let (p, dp) = sensor_origin(pose, phi);
    let psi = pose.theta + phi;
    let mut best: Option<IrPrediction> = None;
    let mut consider = |hit: Option<IrPrediction>| {
        if let Some(h) = hit {
            if best.is_none_or(|b| h.d < b.d) {
                best = Some(h);
            }
        }
    };
    for alpha in [psi, psi + FRAC_PI_6, psi - FRAC_PI_6] {
        let direction = alpha.sin_cos();
        for face in faces {
            consider(ray_hit(p, dp, direction, face));
        }
    }
    let axis = psi.sin_cos();
    for q in corners {
        consider(corner_hit(p, dp, axis, *q));
    }
    best
}

/// One sensor at one pose, for measuring many elements one at a time (the wall classifier's
/// hypotheses, [`crate::perception`]): the same rays and cone as [`predict`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sensor {
    /// The sensor's position on the rim.
    pub(crate) origin: [f64; 2],
    dp_dtheta: [f64; 2],
    /// (sin, cos) of the three rays ψ, ψ + π/6, ψ − π/6.
    rays: [(f64, f64); 3],
    /// (sin, cos) of the axis ψ.
    axis: (f64, f64),
}

/// The relative margin (of the distance) by which a face's ends must lie beyond an edge of the
/// cone for [`Sensor::face_ray`] to skip the face's rays.
const CONE_MARGIN: f64 = 1e-9;

impl Sensor {
    /// The sensor at rim angle `phi` (radians) of a robot at `pose`.
    pub(crate) fn new(pose: Pose, phi: f64) -> Sensor {
        let (origin, dp_dtheta) = sensor_origin(pose, phi);
        let psi = pose.theta + phi;
        let rays = [psi, psi + FRAC_PI_6, psi - FRAC_PI_6].map(f64::sin_cos);
        Sensor {
            origin,
            dp_dtheta,
            rays,
            axis: rays[0],
        }
    }

    /// The distance at which the sensor sees `face` (the nearest of its three rays' hits).
    pub(crate) fn face(&self, face: &Face) -> Option<f64> {
        self.face_ray(face).map(|(d, _)| d)
    }

    /// [`Sensor::face`] and the first of the three rays (ψ, ψ + π/6, ψ − π/6) that hits at
    /// that distance.
    fn face_ray(&self, face: &Face) -> Option<(f64, usize)> {
        // Every ray hit lies ahead of the sensor along its axis (the rays are within ±30° of
        // it): a face wholly behind cannot be hit.
        let ((ax, ay), (bx, by)) = match *face {
            Face::Vertical { x, y0, y1 } => ((x, y0), (x, y1)),
            Face::Horizontal { y, x0, x1 } => ((x0, y), (x1, y)),
        };
        let ahead = |x: f64, y: f64| {
            (x - self.origin[0]) * self.axis.1 + (y - self.origin[1]) * self.axis.0 > 0.0
        };
        if !ahead(ax, ay) && !ahead(bx, by) {
            return None;
        }
        // Nor a face wholly beyond either edge of the cone (the rays ψ ± π/6): a segment with
        // both ends clearly to the left of the left ray's line misses every ray, the other two
        // lying clockwise of it and ahead, and the same on the right. The margin keeps the
        // faces whose ends lie on an edge to the rays themselves.
        let past_edge = |(s, c): (f64, f64), side: f64| {
            let cross = |x: f64, y: f64| {
                let (dx, dy) = (x - self.origin[0], y - self.origin[1]);
                side * (c * dy - s * dx) > CONE_MARGIN * (dx.abs() + dy.abs())
            };
            cross(ax, ay) && cross(bx, by)
        };
        if past_edge(self.rays[1], 1.0) || past_edge(self.rays[2], -1.0) {
            return None;
        }
        self.rays_hit(face)
    }

    /// The nearest of the three rays' hits on `face` and the first ray that hits at that
    /// distance, every ray tried.
    fn rays_hit(&self, face: &Face) -> Option<(f64, usize)> {
        let mut nearest: Option<(f64, usize)> = None;
        for (i, ray) in self.rays.iter().enumerate() {
            if let Some(hit) = ray_hit(self.origin, self.dp_dtheta, *ray, face) {
                if nearest.is_none_or(|(d, _)| hit.d < d) {
                    nearest = Some((hit.d, i));
                }
            }
        }
        nearest
    }

    /// The distance at which the sensor sees corner `q` (inside its cone).
    pub(crate) fn corner(&self, q: [f64; 2]) -> Option<f64> {
        corner_hit(self.origin, self.dp_dtheta, self.axis, q).map(|hit| hit.d)
    }

    /// The nearest of a scene's exact faces and corners.
    pub(crate) fn nearest(&self, scene: &Scene) -> Option<f64> {
        let mut nearest: Option<f64> = None;
        for face in &scene.faces {
            if nearest.is_some_and(|d| face.beyond(self.origin, d)) {
                continue;
            }
            if let Some(d) = self.face(face) {
                nearest = Some(nearest.map_or(d, |n| n.min(d)));
            }
        }
        let corners = scene.corners.iter().filter_map(|q| self.corner(*q));
        nearest.into_iter().chain(corners).reduce(f64::min)
    }

    /// [`Sensor::nearest`] and which element it is, ties broken as every ray against every face
    /// in turn, then the corners, would break them (the first hit of the least distance: rays
    /// ψ, ψ + π/6, ψ − π/6, each against the faces in order).
    fn nearest_element(&self, scene: &Scene) -> Option<(f64, Element)> {
        // (d, ray, face) of the faces' least, lexicographically.
        let mut best: Option<(f64, usize, usize)> = None;
        for (i, face) in scene.faces.iter().enumerate() {
            if best.is_some_and(|(b, _, _)| face.beyond(self.origin, b)) {
                continue;
            }
            let Some((d, ray)) = self.face_ray(face) else {
                continue;
            };
            if best.is_some_and(|(b, _, _)| d > b) {
                continue;
            }
            if best.is_none_or(|(b, r, _)| d < b || ray < r) {
                best = Some((d, ray, i));
            }
        }
        let mut nearest = best.map(|(d, ray, face)| (d, Element::Face { face, ray }));
        for (i, q) in scene.corners.iter().enumerate() {
            if let Some(d) = self.corner(*q) {
                if nearest.is_none_or(|(b, _)| d < b) {
                    nearest = Some((d, Element::Corner(i)));
                }
            }
        }
        nearest
    }

    /// Whether no uncertain face or corner of `scene` is seen nearer than `d`.
    fn no_uncertain_within(&self, scene: &Scene, d: f64) -> bool {
        let faces = (scene.uncertain_faces.iter())
            .filter(|f| !f.beyond(self.origin, d))
            .filter_map(|f| self.face(f));
        let corners = (scene.uncertain_corners.iter()).filter_map(|q| self.corner(*q));
        faces.chain(corners).all(|doubt| doubt >= d)
    }
}

/// The ideal reading of a distance: 1/d, 100 when d ≤ 0.01 (`physics.md` §5).
pub fn reading_of(d: f64) -> f64 {
    if d > 0.01 {
        1.0 / d
    } else {
        100.0
    }
}

/// The predicted distance of the sensor at rim angle `phi` (radians), if the scene determines it.
///
/// The nearest exact element is found on distances alone (`Sensor`), the uncertain ones
/// checked against it, and the gradient computed for that element only.
pub fn predict(scene: &Scene, pose: Pose, phi: f64) -> Option<IrPrediction> {
    let sensor = Sensor::new(pose, phi);
    let (d, element) = sensor.nearest_element(scene)?;
    if !sensor.no_uncertain_within(scene, d + UNCERTAIN_MARGIN) {
        return None;
    }
    match element {
        Element::Face { face, ray } => ray_hit(
            sensor.origin,
            sensor.dp_dtheta,
            sensor.rays[ray],
            &scene.faces[face],
        ),
        Element::Corner(i) => corner_hit(
            sensor.origin,
            sensor.dp_dtheta,
            sensor.axis,
            scene.corners[i],
        ),
    }
}

/// Whether the scene determines the sensor at rim angle `phi` (radians) at `pose`, as
/// [`predict`] tells it (its exact elements seen, none of its uncertain ones nearer), on the
/// distances alone: what [`predict`] would answer `Some` to, without the gradients.
pub fn explains(scene: &Scene, pose: Pose, phi: f64) -> bool {
    let sensor = Sensor::new(pose, phi);
    sensor
        .nearest(scene)
        .is_some_and(|certain| sensor.no_uncertain_within(scene, certain + UNCERTAIN_MARGIN))
}

/// [`explains`] at every pose of `near` (poses near `pose`), the same answer computed faster: at
/// each, the exact element nearest at `pose`, when the sensor still sees it there, bounds the
/// nearest exact distance from above, and when no uncertain element is within that bound plus
/// the margin the answer is yes without the rest of the scene.
pub fn explains_near(scene: &Scene, pose: Pose, phi: f64, near: &[Pose]) -> bool {
    let element = Sensor::new(pose, phi)
        .nearest_element(scene)
        .map(|(_, element)| element);
    near.iter().all(|&moved| {
        let sensor = Sensor::new(moved, phi);
        let bound = element.and_then(|element| match element {
            Element::Face { face, .. } => sensor.face(&scene.faces[face]),
            Element::Corner(i) => sensor.corner(scene.corners[i]),
        });
        bound.is_some_and(|d| sensor.no_uncertain_within(scene, d + UNCERTAIN_MARGIN))
            || explains(scene, moved, phi)
    })
}

/// An exact element of a [`Scene`], by index: a face with the ray (of [`Sensor`]'s three) that
/// hits it nearest, or a corner.
#[derive(Debug, Clone, Copy)]
enum Element {
    Face { face: usize, ray: usize },
    Corner(usize),
}

/// The ideal reading (1/d, 100 when d ≤ 0.01) the simulator would produce for this scene, or
/// `None` if the scene cannot say. Used to classify walls.
pub fn ideal_reading(scene: &Scene, pose: Pose, phi: f64) -> Option<f64> {
    predict(scene, pose, phi).map(|h| reading_of(h.d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// [`predict`] as it was before it found the nearest element on distances alone: every ray
    /// against every face with its gradient, then the uncertain elements the same way.
    fn reference_predict(scene: &Scene, pose: Pose, phi: f64) -> Option<IrPrediction> {
        let certain = nearest(pose, phi, &scene.faces, &scene.corners)?;
        if let Some(doubt) = nearest(pose, phi, &scene.uncertain_faces, &scene.uncertain_corners) {
            if doubt.d < certain.d + UNCERTAIN_MARGIN {
                return None;
            }
        }
        Some(certain)
    }

    #[test]
    fn predict_is_the_reference_exactly_ties_included() {
        use crate::map::{Cell, Dir, GridMap, Wall};
        use crate::scene::{scene, Unknowns};
        // The start cell: walls North and South (a corridor, so that the ±30° rays of a sensor
        // on the centre line tie on them), Open East and West; the cells beyond partly known.
        let mut map = GridMap::new();
        map.observe(Cell::START, Dir::North, Wall::Closed);
        map.observe(Cell::START, Dir::South, Wall::Closed);
        map.observe(Cell::START, Dir::East, Wall::Open);
        map.observe(Cell::START, Dir::West, Wall::Open);
        map.observe(Cell::new(0, 1), Dir::North, Wall::Closed);
        map.observe(Cell::new(0, 1), Dir::East, Wall::Closed);
        map.observe(Cell::new(0, -1), Dir::South, Wall::Open);
        let believed = scene(&map, Cell::START, Unknowns::Uncertain, None);
        let mut compared = 0;
        for ix in -4..=4 {
            for iy in -4..=4 {
                for it in 0..24 {
                    let pose = Pose {
                        x: f64::from(ix) * 0.15,
                        y: f64::from(iy) * 0.15,
                        theta: f64::from(it) * std::f64::consts::PI / 12.0,
                    };
                    for phi in DEFAULT_ANGLES {
                        let fast = predict(&believed, pose, phi);
                        let reference = reference_predict(&believed, pose, phi);
                        let bits = |p: Option<IrPrediction>| {
                            p.map(|p| (p.d.to_bits(), p.grad.map(f64::to_bits)))
                        };
                        assert_eq!(bits(fast), bits(reference), "{pose:?} {phi}");
                        compared += usize::from(fast.is_some());
                        assert_eq!(explains(&believed, pose, phi), fast.is_some());
                        let near = poses_around(pose, (0.05, 0.05));
                        assert_eq!(
                            explains_near(&believed, pose, phi, &near),
                            near.iter()
                                .all(|&m| reference_predict(&believed, m, phi).is_some()),
                            "{pose:?} {phi}"
                        );
                    }
                }
            }
        }
        assert!(compared > 1000, "{compared} predictions compared");
    }

    /// The start cell of a corridor running east–west: walls north and south, 0.9 from the centre.
    fn corridor() -> Scene {
        Scene {
            faces: vec![
                Face::Horizontal {
                    y: 0.9,
                    x0: -11.0,
                    x1: 11.0,
                },
                Face::Horizontal {
                    y: -0.9,
                    x0: -11.0,
                    x1: 11.0,
                },
                Face::Vertical {
                    x: 9.9,
                    y0: -1.0,
                    y1: 1.0,
                },
            ],
            ..Scene::default()
        }
    }

    #[test]
    fn matches_the_simulators_sample_values_at_a_cell_centre() {
        // physics.md §18: at a cell centre in a corridor, front 0.6 (the ±30° rays hit the side
        // walls at 1.8), sides 2.1 (1/0.467).
        let scene = corridor();
        let pose = Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        };
        let front = ideal_reading(&scene, pose, 0.0).expect("determined");
        assert!((front - 1.0 / 1.8).abs() < 1e-12, "{front}");
        let left = ideal_reading(&scene, pose, 60f64.to_radians()).expect("determined");
        assert!((left - 1.0 / (0.9 - 0.5 * 60f64.to_radians().sin())).abs() < 1e-12);
        // Facing the end wall 0.4 from the sensor: 2.5.
        let near = Pose {
            x: 9.0,
            y: 0.0,
            theta: 0.0,
        };
        assert!((ideal_reading(&scene, near, 0.0).expect("d") - 2.5).abs() < 1e-9);
    }

    #[test]
    fn gradients_match_finite_differences() {
        let scene = Scene {
            corners: vec![[1.1, 1.0], [0.9, -1.0]],
            ..corridor()
        };
        let eps = 1e-6;
        let mut checked = 0;
        for &(x, y, th) in &[
            (0.1, 0.05, 0.1),
            (0.3, -0.2, -0.4),
            (8.7, 0.1, 0.05),
            (0.0, 0.0, FRAC_PI_2 + 0.2),
            (-0.2, 0.1, 2.0),
        ] {
            for phi in [
                0.0,
                60f64.to_radians(),
                -60f64.to_radians(),
                std::f64::consts::PI,
            ] {
                let pose = Pose { x, y, theta: th };
                let Some(h) = predict(&scene, pose, phi) else {
                    continue;
                };
                for k in 0..3 {
                    let mut plus = pose;
                    let mut minus = pose;
                    match k {
                        0 => {
                            plus.x += eps;
                            minus.x -= eps;
                        }
                        1 => {
                            plus.y += eps;
                            minus.y -= eps;
                        }
                        _ => {
                            plus.theta += eps;
                            minus.theta -= eps;
                        }
                    }
                    let (Some(a), Some(b)) =
                        (predict(&scene, plus, phi), predict(&scene, minus, phi))
                    else {
                        continue;
                    };
                    let fd = (a.d - b.d) / (2.0 * eps);
                    assert!(
                        (fd - h.grad[k]).abs() < 1e-5,
                        "pose {pose:?} phi {phi} k {k}: fd {fd} vs {}",
                        h.grad[k]
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 30, "only {checked} derivatives checked");
    }

    #[test]
    fn an_uncertain_element_as_close_as_the_hit_makes_the_sensor_unusable() {
        let mut scene = corridor();
        let pose = Pose {
            x: 9.0,
            y: 0.0,
            theta: 0.0,
        };
        assert!(predict(&scene, pose, 0.0).is_some());
        scene.uncertain_faces.push(Face::Vertical {
            x: 9.7,
            y0: -1.0,
            y1: 1.0,
        });
        assert!(predict(&scene, pose, 0.0).is_none());
        // Far behind the robot it does not matter.
        let mut scene = corridor();
        scene.uncertain_faces.push(Face::Vertical {
            x: -9.9,
            y0: -1.0,
            y1: 1.0,
        });
        assert!(predict(&scene, pose, 0.0).is_some());
    }
}

/// The sensor's answers with none of its shortcuts (the cone's edges, the faces' distances)
/// equal the answers taken element by element.
#[cfg(test)]
mod shortcut_properties {
    use super::*;
    use proptest::prelude::*;
    use std::f64::consts::PI;

    fn face() -> impl Strategy<Value = Face> {
        // Wall faces on the lab's lines and ends (multiples of 0.1 within a few cells), the
        // coordinates the scenes use, and any others.
        let coordinate = prop_oneof![(-40i32..40).prop_map(|k| f64::from(k) / 10.0), -4.0..4.0];
        (
            any::<bool>(),
            coordinate.clone(),
            coordinate.clone(),
            0.0..3.0,
        )
            .prop_map(|(vertical, at, from, length)| {
                if vertical {
                    Face::Vertical {
                        x: at,
                        y0: from,
                        y1: from + length,
                    }
                } else {
                    Face::Horizontal {
                        y: at,
                        x0: from,
                        x1: from + length,
                    }
                }
            })
    }

    proptest! {
        #[test]
        fn the_shortcuts_answer_as_every_ray_against_every_face(
            faces in prop::collection::vec(face(), 1..14),
            uncertain in prop::collection::vec(face(), 0..6),
            x in -1.0..1.0f64,
            y in -1.0..1.0f64,
            theta in -3.2..3.2f64,
            phi in prop_oneof![Just(0.0), Just(FRAC_PI_6 * 2.0), Just(-FRAC_PI_6 * 2.0), Just(PI), -PI..PI],
            margin in 0.0..0.5f64,
        ) {
            let sensor = Sensor::new(Pose { x, y, theta }, phi);
            // Every ray against every face, no face skipped.
            let plain: Vec<Option<(f64, usize)>> =
                faces.iter().map(|f| sensor.rays_hit(f)).collect();
            for (f, expected) in faces.iter().zip(&plain) {
                prop_assert_eq!(sensor.face_ray(f), *expected);
            }
            let scene = Scene {
                faces: faces.clone(),
                corners: Vec::new(),
                uncertain_faces: uncertain.clone(),
                uncertain_corners: Vec::new(),
            };
            let least = plain.iter().flatten().map(|(d, _)| *d).reduce(f64::min);
            prop_assert_eq!(sensor.nearest(&scene), least);
            // The first face (then ray) of the least distance.
            let first = plain
                .iter()
                .enumerate()
                .filter_map(|(i, hit)| hit.map(|(d, ray)| (d, ray, i)))
                .fold(None, |best: Option<(f64, usize, usize)>, (d, ray, i)| match best {
                    Some((b, r, _)) if d > b || (d == b && ray >= r) => best,
                    _ => Some((d, ray, i)),
                });
            let element = sensor.nearest_element(&scene).map(|(d, element)| match element {
                Element::Face { face, ray } => (d, ray, face),
                Element::Corner(_) => unreachable!("no corners"),
            });
            prop_assert_eq!(element, first);
            let d = least.unwrap_or(1.0) + margin;
            let clear = uncertain
                .iter()
                .filter_map(|f| sensor.rays_hit(f))
                .all(|(doubt, _)| doubt >= d);
            prop_assert_eq!(sensor.no_uncertain_within(&scene, d), clear);
        }
    }
}
