//! Grid files: the robots' start poses (`physics.md` §1.8, `protocol.md` §3.2).

/// One start pose. The robot with Id k starts at position k−1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPosition {
    /// Horizontal coordinate of the centre.
    pub x: f64,
    /// Vertical coordinate of the centre.
    pub y: f64,
    /// Heading in degrees, counter-clockwise from +x, not normalised.
    pub dir_deg: f64,
}

/// A parsed grid: the start positions, one robot slot each.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Positions in file order.
    pub positions: Vec<GridPosition>,
}
