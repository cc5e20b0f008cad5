//! A wheel motor: input clamping and the noisy first-order filter (`physics.md` §3.1–3.2,
//! `cbmotor.cpp`).
//!
//! ```text
//! g_k   = N(100, MotorsNoise) / 100
//! out_k = (0.5·in_k + 0.5·out_{k−1}) · g_k        (the noisy output is fed back)
//! ```
//!
//! The filter state starts at 0 when the robot is created and is never reset.
use crate::rng::GlibcRand;

/// `MAX_POWER`: inputs are clamped to ±0.15.
pub const MAX_POWER: f64 = 0.15;

/// One motor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motor {
    /// The clamped input (`inpower`), kept until a new command arrives.
    pub input: f64,
    /// The last output (`prevpower`), fed back into the next one.
    pub output: f64,
}

impl Motor {
    /// `cbMotor::setInPower`: clamp to [−0.15, 0.15] with the original's comparisons (a NaN
    /// input is kept as is).
    pub fn set_input(&mut self, power: f64) {
        // Same as the original's two comparisons, NaN included.
        self.input = power.clamp(-MAX_POWER, MAX_POWER);
    }

    /// `cbMotor::outPower`: one filter step with one normal draw. Call once per RUNNING cycle.
    pub fn step(&mut self, rng: &mut GlibcRand, noise_percent: f64) -> f64 {
        let gain = rng.normal(100.0, noise_percent) / 100.0;
        self.output = (0.5 * self.input + 0.5 * self.output) * gain;
        self.output
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamps_and_keeps_nan() {
        let mut m = Motor::default();
        m.set_input(0.3);
        assert_eq!(m.input, 0.15);
        m.set_input(-1.0);
        assert_eq!(m.input, -0.15);
        m.set_input(0.1);
        assert_eq!(m.input, 0.1);
        m.set_input(f64::NAN);
        assert!(m.input.is_nan());
    }

    #[test]
    fn noiseless_step_response() {
        let mut rng = GlibcRand::new(1);
        let mut m = Motor::default();
        m.set_input(0.1);
        let outs: Vec<f64> = (0..3).map(|_| m.step(&mut rng, 0.0)).collect();
        let mut expect = Vec::new();
        let mut prev = 0.0;
        for _ in 0..3 {
            prev = 0.5 * 0.1 + 0.5 * prev;
            expect.push(prev);
        }
        assert_eq!(outs, expect);
        assert!((outs[2] - 0.0875).abs() < 1e-15);
    }
}
