//! The simulator's random numbers: glibc's `rand()` (TYPE_3 additive feedback generator) and the
//! two distributions built on it, exactly as `physics.md` §12 describes them.
//!
//! * [`GlibcRand`] reproduces `srand(s)` / `rand()` of glibc bit for bit (RAND_MAX = 2³¹−1).
//! * [`GlibcRand::uniform`] is `cbutils.cpp`'s `randUniform`: `min + rand()/(RAND_MAX+1)·(max−min)`.
//! * [`GlibcRand::normal`] is `randNormal`: the Marsaglia polar method that keeps only one of the
//!   two values it could produce, so each call consumes an even number of `rand()` outputs.
//!
//! There is no global generator: the simulator owns one and passes it to every stage that draws.

/// Number of words of glibc's TYPE_3 state (the lag r).
const DEGREE: usize = 31;
/// The short lag s of the feedback `r[i] = r[i−31] + r[i−3]`.
const SEPARATION: usize = 3;
/// Feedback steps glibc discards after seeding (`10·31`): the first output is r344.
const WARM_UP: usize = 310;
/// `RAND_MAX + 1.0`, the divisor of both distributions.
const RAND_MAX_PLUS_ONE: f64 = 2_147_483_648.0;

/// glibc's `random()`/`rand()` generator (TYPE_3), seeded like `srand`.
///
/// The state is the ring of the last 31 words `r[i−31] … r[i−1]`; one output is
/// `r[i] = r[i−31] + r[i−3] (mod 2³²)`, reported as `r[i] >> 1`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GlibcRand {
    ring: [u32; DEGREE],
    /// Index in `ring` of `r[i−31]`, which is overwritten by `r[i]`.
    next: usize,
}

impl GlibcRand {
    /// `srand(seed)`: a seed of 0 is treated as 1, as glibc does.
    pub fn new(seed: u32) -> GlibcRand {
        let mut r = [0u32; DEGREE];
        let seed = if seed == 0 { 1 } else { seed };
        // r0 = seed; r_i = 16807·r_{i−1} mod (2³¹−1), computed with Schrage's method on i32.
        let mut word = seed as i32;
        r[0] = word as u32;
        for slot in r.iter_mut().skip(1) {
            let hi = word / 127_773;
            let lo = word % 127_773;
            word = 16_807_i32
                .wrapping_mul(lo)
                .wrapping_sub(2_836_i32.wrapping_mul(hi));
            if word < 0 {
                word = word.wrapping_add(2_147_483_647);
            }
            *slot = word as u32;
        }
        // r31..r33 = r0..r2 are copies; the feedback starts at r34 = r3 + r31. The ring holds
        // r[i−31..i−1] for i = 34, i.e. r3..r30 followed by r31..r33.
        let ring: [u32; DEGREE] = std::array::from_fn(|k| r[(k + SEPARATION) % DEGREE]);
        let mut generator = GlibcRand { ring, next: 0 };
        for _ in 0..WARM_UP {
            generator.next_word();
        }
        generator
    }

    /// One step of the feedback; returns the new 32-bit word.
    fn next_word(&mut self) -> u32 {
        let i = self.next;
        let j = if i >= SEPARATION {
            i - SEPARATION
        } else {
            i + DEGREE - SEPARATION
        };
        let word = self.ring[i].wrapping_add(self.ring[j]);
        self.ring[i] = word;
        self.next = if i + 1 == DEGREE { 0 } else { i + 1 };
        word
    }

    /// `rand()`: a value in `0 ..= 2³¹−1`.
    pub fn rand(&mut self) -> u32 {
        self.next_word() >> 1
    }

    /// `randUniform(min, max)` (`cbutils.cpp:48-52`): `min + u·(max−min)` with `u = rand()/2³¹`.
    pub fn uniform(&mut self, min: f64, max: f64) -> f64 {
        let u = f64::from(self.rand()) / RAND_MAX_PLUS_ONE;
        min + u * (max - min)
    }

    /// `randNormal(mean, stddev)` (`cbutils.cpp:35-46`): draw `a = 2u₁−1`, `b = 2u₂−1` until
    /// `r = a²+b² ≤ 1`, then return `a·√(−2 ln r / r)·stddev + mean`. It draws even when
    /// `stddev` is 0.
    pub fn normal(&mut self, mean: f64, stddev: f64) -> f64 {
        let (a, r) = loop {
            let a = 2.0 * (f64::from(self.rand()) / RAND_MAX_PLUS_ONE) - 1.0;
            let b = 2.0 * (f64::from(self.rand()) / RAND_MAX_PLUS_ONE) - 1.0;
            let r = a * a + b * b;
            if r <= 1.0 {
                break (a, r);
            }
        };
        if stddev == 0.0 && r != 0.0 {
            // Same bits without the logarithm: r ≥ 2⁻⁶⁰ (a and b are multiples of 2⁻³⁰), so the
            // factor √(−2 ln r / r) is finite and positive, and a·factor·0 is a zero with a's
            // sign, exactly like a·0. Only r = 0 (a = b = 0) would make the product NaN.
            return a * stddev + mean;
        }
        a * ((-2.0 * r.ln()) / r).sqrt() * stddev + mean
    }
}

impl Default for GlibcRand {
    /// The generator of a program that never called `srand` (equivalent to `srand(1)`).
    fn default() -> GlibcRand {
        GlibcRand::new(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_1_matches_glibc_first_outputs() {
        let mut g = GlibcRand::new(1);
        assert_eq!(
            [g.rand(), g.rand(), g.rand(), g.rand(), g.rand()],
            [
                1_804_289_383,
                846_930_886,
                1_681_692_777,
                1_714_636_915,
                1_957_747_793
            ]
        );
    }

    #[test]
    fn seed_0_is_seed_1() {
        let mut zero = GlibcRand::new(0);
        let mut one = GlibcRand::new(1);
        for _ in 0..100 {
            assert_eq!(zero.rand(), one.rand());
        }
    }

    #[test]
    fn seed_12345_matches_glibc() {
        // glibc 2.36: srand(12345); rand() x3.
        let mut g = GlibcRand::new(12345);
        assert_eq!(
            [g.rand(), g.rand(), g.rand()],
            [383_100_999, 858_300_821, 357_768_173]
        );
    }

    #[test]
    fn gps_offsets_of_an_unseeded_program() {
        // physics.md §9: 840.1877171… and 394.3829268….
        let mut g = GlibcRand::default();
        let x = g.uniform(0.0, 1000.0);
        let y = g.uniform(0.0, 1000.0);
        assert!((x - 840.187_717_1).abs() < 1e-6, "{x}");
        assert!((y - 394.382_926_8).abs() < 1e-6, "{y}");
    }

    #[test]
    fn normal_consumes_an_even_number_of_outputs_and_scales() {
        let mut a = GlibcRand::new(7);
        let mut b = GlibcRand::new(7);
        let z0 = a.normal(0.0, 0.0);
        assert_eq!(z0, 0.0);
        let z = b.normal(3.0, 2.0);
        let mut c = GlibcRand::new(7);
        let unit = c.normal(0.0, 1.0);
        assert_eq!(z, unit * 2.0 + 3.0);
        // a and b consumed the same number of outputs.
        assert_eq!(a.rand(), b.rand());
    }

    #[test]
    fn zero_deviation_shortcut_is_bit_exact() {
        let mut g = GlibcRand::new(99);
        for mean in [0.0, 100.0, -3.5] {
            for _ in 0..10_000 {
                let mut probe = g.clone();
                let fast = g.normal(mean, 0.0);
                // The full formula on the same draws.
                let (a, r) = loop {
                    let a = 2.0 * (f64::from(probe.rand()) / RAND_MAX_PLUS_ONE) - 1.0;
                    let b = 2.0 * (f64::from(probe.rand()) / RAND_MAX_PLUS_ONE) - 1.0;
                    let r = a * a + b * b;
                    if r <= 1.0 {
                        break (a, r);
                    }
                };
                let full = a * ((-2.0 * r.ln()) / r).sqrt() * 0.0 + mean;
                assert_eq!(fast.to_bits(), full.to_bits());
                assert_eq!(probe, g);
            }
        }
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut g = GlibcRand::new(42);
        let n = 200_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let z = g.normal(0.0, 1.0);
            sum += z;
            sum2 += z * z;
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "variance {var}");
    }
}
