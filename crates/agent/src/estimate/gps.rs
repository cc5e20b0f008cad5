//! The GPS offset (challenges 1 and 2): the simulator's GPS reports the robot's position plus a
//! constant unknown offset plus noise (`physics.md` §9), so the reading is a position fix only
//! once the offset is known.
//!
//! The offset is learnt against the filter's own estimate: it is the running mean of
//! (GPS − estimate), over the last [`GPS_WINDOW`] readings at most (an exponential mean from then
//! on), and the fix is the reading minus that mean. The first reading sets the offset exactly,
//! so the first fix is the estimate itself.
use crate::ir_model::Pose;

/// Readings over which the GPS offset is averaged.
pub const GPS_WINDOW: u32 = 400;

/// The GPS offset estimate: see the module documentation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GpsOffset {
    /// The offset (x, y), once a reading has been seen.
    offset: Option<(f64, f64)>,
    /// Readings behind it.
    readings: u32,
}

impl GpsOffset {
    /// Learns from the reading `(gps_x, gps_y)` taken where the filter believes the robot is
    /// (`estimate`), and returns the position fix: the reading minus the offset.
    pub fn fix(&mut self, gps_x: f64, gps_y: f64, estimate: Pose) -> (f64, f64) {
        let (dx, dy) = (gps_x - estimate.x, gps_y - estimate.y);
        let (ox, oy) = self.offset.get_or_insert((dx, dy));
        self.readings += 1;
        let alpha = 1.0 / f64::from(self.readings.min(GPS_WINDOW));
        *ox += alpha * (dx - *ox);
        *oy += alpha * (dy - *oy);
        (gps_x - *ox, gps_y - *oy)
    }

    /// The offset learnt so far, `None` before the first reading.
    pub fn offset(&self) -> Option<(f64, f64)> {
        self.offset
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64, y: f64) -> Pose {
        Pose { x, y, theta: 0.0 }
    }

    #[test]
    fn the_first_reading_sets_the_offset_and_fixes_on_the_estimate() {
        let mut gps = GpsOffset::default();
        assert_eq!(gps.offset(), None);
        assert_eq!(gps.fix(13.25, -4.5, at(1.0, 0.5)), (1.0, 0.5));
        assert_eq!(gps.offset(), Some((12.25, -5.0)));
    }

    #[test]
    fn the_offset_is_the_mean_of_the_differences_within_the_window() {
        let mut gps = GpsOffset::default();
        // Readings 10 ± 1 away from the estimate: the mean of +1 and −1 errors is the offset.
        gps.fix(11.0, 0.0, at(0.0, 0.0));
        gps.fix(9.0, 0.0, at(0.0, 0.0));
        assert_eq!(gps.offset(), Some((10.0, 0.0)));
        let (x, _) = gps.fix(10.5, 0.0, at(0.5, 0.0));
        assert!((x - 0.5).abs() < 1e-12, "{x}");
    }

    #[test]
    fn past_the_window_each_reading_weighs_one_window_th() {
        let mut gps = GpsOffset::default();
        for _ in 0..GPS_WINDOW + 10 {
            gps.fix(5.0, 5.0, at(0.0, 0.0));
        }
        // A jump of the difference by 4 moves the mean by 4 / GPS_WINDOW, not 4 / (n + 1).
        gps.fix(9.0, 5.0, at(0.0, 0.0));
        let (ox, oy) = gps.offset().expect("learnt");
        assert!(
            (ox - (5.0 + 4.0 / f64::from(GPS_WINDOW))).abs() < 1e-12,
            "{ox}"
        );
        assert_eq!(oy, 5.0);
    }
}
