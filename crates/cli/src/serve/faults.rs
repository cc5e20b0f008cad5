//! Fault injection for testing agents: lose a fraction of the robots' action datagrams, or apply
//! a fraction one cycle late. It draws from a ChaCha generator of its own, so the physics draws
//! (the glibc generator of `physics.md` §12) are unchanged by it.
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What happens to one action datagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    /// Applied in this step, as normal.
    OnTime,
    /// Lost.
    Dropped,
    /// Applied at the start of the next step.
    Late,
}

/// The injector.
#[derive(Debug, Clone)]
pub struct Faults {
    drop_fraction: f64,
    late_fraction: f64,
    rng: ChaCha8Rng,
}

impl Faults {
    /// `drop_fraction` and `late_fraction` in [0, 1]; `seed` fixes the draws.
    pub fn new(drop_fraction: f64, late_fraction: f64, seed: u64) -> Faults {
        Faults {
            drop_fraction,
            late_fraction,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// No faults at all.
    pub fn none() -> Faults {
        Faults::new(0.0, 0.0, 0)
    }

    /// Decides the fate of one datagram (draws nothing when both fractions are 0).
    pub fn fate(&mut self) -> Fate {
        if self.drop_fraction > 0.0 && self.rng.random::<f64>() < self.drop_fraction {
            return Fate::Dropped;
        }
        if self.late_fraction > 0.0 && self.rng.random::<f64>() < self.late_fraction {
            return Fate::Late;
        }
        Fate::OnTime
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_are_respected_and_reproducible() {
        let mut a = Faults::new(0.1, 0.2, 7);
        let mut b = Faults::new(0.1, 0.2, 7);
        let fates: Vec<Fate> = (0..20_000).map(|_| a.fate()).collect();
        assert!(fates
            .iter()
            .zip((0..20_000).map(|_| b.fate()))
            .all(|(x, y)| *x == y));
        let dropped = fates.iter().filter(|f| **f == Fate::Dropped).count() as f64 / 20_000.0;
        let late = fates.iter().filter(|f| **f == Fate::Late).count() as f64 / 20_000.0;
        assert!((dropped - 0.1).abs() < 0.01, "dropped {dropped}");
        // late is drawn only for datagrams not dropped: 0.9 × 0.2
        assert!((late - 0.18).abs() < 0.01, "late {late}");
    }

    #[test]
    fn no_faults_means_always_on_time() {
        let mut f = Faults::none();
        assert!((0..1000).all(|_| f.fate() == Fate::OnTime));
    }
}
