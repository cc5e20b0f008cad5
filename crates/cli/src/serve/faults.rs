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

/// The faults of a link between the simulator and an agent: `--drop-actions P`,
/// `--late-actions P` and `--fault-seed S` of `serve`, and of `run` and `bench`, which draw them
/// in process the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkFaults {
    /// Fraction of the action datagrams lost.
    pub drop_actions: f64,
    /// Fraction of the action datagrams applied one cycle late.
    pub late_actions: f64,
    /// Seed of the fault-injection generator.
    pub fault_seed: u64,
}

impl LinkFaults {
    /// A perfect link (`serve`'s defaults).
    pub const NONE: LinkFaults = LinkFaults {
        drop_actions: 0.0,
        late_actions: 0.0,
        fault_seed: 1,
    };

    /// Whether any action can be lost or late.
    pub fn any(&self) -> bool {
        self.drop_actions > 0.0 || self.late_actions > 0.0
    }

    /// The injector, from the first action on.
    pub fn injector(&self) -> Faults {
        Faults::new(self.drop_actions, self.late_actions, self.fault_seed)
    }

    /// The faults of the run with noise seed `noise_seed` in a bench: fault seed
    /// `fault_seed + noise_seed − 1`, so that with the default `--fault-seed 1` each run draws
    /// the faults `serve --seed S --fault-seed S` draws, and runs with other noise seeds other
    /// faults.
    pub fn for_noise_seed(&self, noise_seed: u32) -> LinkFaults {
        LinkFaults {
            fault_seed: self
                .fault_seed
                .wrapping_add(u64::from(noise_seed))
                .wrapping_sub(1),
            ..*self
        }
    }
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
