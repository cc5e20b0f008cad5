//! Lab files: the maze geometry (`physics.md` §1.3–1.7, `protocol.md` §3.1).
//!
//! A [`Lab`] holds the walls exactly as the original creates them, in creation order, without the
//! implicit zero-thickness border (the simulator adds that itself as wall 0).

/// A point in lab units; x grows to the right, y grows upwards, origin at the bottom-left corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Horizontal coordinate.
    pub x: f64,
    /// Vertical coordinate.
    pub y: f64,
}

/// A wall: a closed polygon, corners in counter-clockwise order (`physics.md` §1.4).
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    /// Height, default 4.0; walls lower than a beacon do not hide it.
    pub height: f64,
    /// The corners, counter-clockwise, at least 3.
    pub corners: Vec<Point>,
}

/// A point beacon (`physics.md` §1.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beacon {
    /// Centre.
    pub position: Point,
    /// Height, default 0.0.
    pub height: f64,
}

/// A circular target area (`physics.md` §1.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Centre.
    pub position: Point,
    /// Radius, default 2.0.
    pub radius: f64,
}

/// A parsed lab.
#[derive(Debug, Clone, PartialEq)]
pub struct Lab {
    /// `Name` attribute, default "NO NAMED LAB".
    pub name: String,
    /// `Width`, default 16.
    pub width: f64,
    /// `Height`, default 16.
    pub height: f64,
    /// Beacons in file order.
    pub beacons: Vec<Beacon>,
    /// Targets in file order.
    pub targets: Vec<Target>,
    /// Walls in creation (parse) order, border excluded.
    pub walls: Vec<Wall>,
}
