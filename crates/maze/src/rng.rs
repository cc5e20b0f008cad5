//! SplitMix64 (Steele, Lea & Flood 2014; Vigna's reference C code): the maze generator's seeded
//! random source, a [`rand::RngCore`] so that `rand`'s distributions can use it too.
//!
//! The maze's own draws are [`SplitMix64::below`] (multiply-shift) and [`SplitMix64::chance`]
//! (53 bits against a probability), written here and not taken from `rand`'s distributions,
//! whose algorithms differ: every maze generated so far depends on these exact numbers.
use rand::rand_core::impls::fill_bytes_via_next;
use rand::{RngCore, SeedableRng};

/// SplitMix64: a 64-bit state advanced by a Weyl constant and mixed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from its seed (the seed is the initial state).
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// A number in `0..n` (0 when `n` is 0), by multiply-shift of the next 64 bits.
    pub fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }

    /// `true` with probability `p` (53-bit uniform in [0, 1) compared with `p`).
    pub fn chance(&mut self, p: f64) -> bool {
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) < p
    }
}

impl RngCore for SplitMix64 {
    /// The upper 32 bits of [`RngCore::next_u64`].
    fn next_u32(&mut self) -> u32 {
        (self.next_u64() >> 32) as u32
    }

    /// The next 64 random bits.
    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn fill_bytes(&mut self, dst: &mut [u8]) {
        fill_bytes_via_next(self, dst);
    }
}

impl SeedableRng for SplitMix64 {
    type Seed = [u8; 8];

    /// The state from the seed's bytes, little-endian.
    fn from_seed(seed: [u8; 8]) -> SplitMix64 {
        SplitMix64::new(u64::from_le_bytes(seed))
    }

    /// [`SplitMix64::new`]: the number is the state, not expanded first.
    fn seed_from_u64(state: u64) -> SplitMix64 {
        SplitMix64::new(state)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix64_matches_the_reference_sequence() {
        // First outputs for seed 1234567 of the reference C implementation (Vigna).
        let mut rng = SplitMix64::new(1234567);
        assert_eq!(rng.next_u64(), 6457827717110365317);
        assert_eq!(rng.next_u64(), 3203168211198807973);
        assert_eq!(rng.next_u64(), 9817491932198370423);
    }

    #[test]
    fn every_seeding_gives_the_same_stream() {
        let first = |mut r: SplitMix64| r.next_u64();
        let n = 0x0123_4567_89AB_CDEF;
        assert_eq!(
            first(SplitMix64::seed_from_u64(n)),
            first(SplitMix64::new(n))
        );
        assert_eq!(
            first(SplitMix64::from_seed(n.to_le_bytes())),
            first(SplitMix64::new(n))
        );
    }

    #[test]
    fn u32_and_bytes_come_from_the_same_64_bits() {
        let mut a = SplitMix64::new(9);
        let mut b = SplitMix64::new(9);
        let word = a.next_u64();
        assert_eq!(b.next_u32(), (word >> 32) as u32);
        let mut bytes = [0u8; 8];
        SplitMix64::new(9).fill_bytes(&mut bytes);
        assert_eq!(u64::from_le_bytes(bytes), word);
    }

    #[test]
    fn draws_stay_in_range_and_follow_the_probability() {
        let mut rng = SplitMix64::new(5);
        assert!((0..1000).all(|_| rng.below(7) < 7));
        assert_eq!(rng.below(0), 0);
        let hits = (0..10_000).filter(|_| rng.chance(0.25)).count();
        assert!((2300..2700).contains(&hits), "{hits}");
        assert!(!(0..100).any(|_| rng.chance(0.0)));
    }
}
