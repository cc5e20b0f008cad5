//! Sensor latency FIFOs (`physics.md` §11, `cbsensor.cpp:83-106`).
//!
//! A sensor with latency L keeps L+1 entries, initially "empty". Each update pops the front,
//! pushes the new measurement and reports the new front: the measurement from L updates ago.
//! L = 0 reports the current value. An empty entry reads as the sensor's default.

/// A fixed-size FIFO of `latency + 1` measurements (no allocation after creation).
#[derive(Debug, Clone, PartialEq)]
pub struct Latency<T: Copy> {
    slots: Vec<Option<T>>,
    /// Index of the front (oldest) entry.
    front: usize,
}

impl<T: Copy> Latency<T> {
    /// A FIFO for `latency` steps of delay, filled with empty entries.
    pub fn new(latency: usize) -> Latency<T> {
        Latency {
            slots: vec![None; latency + 1],
            front: 0,
        }
    }

    /// Pops the front, pushes `value` at the back.
    pub fn push(&mut self, value: T) {
        // The back is the slot just before the front; after popping the front it becomes the
        // back, so overwrite it and advance.
        self.slots[self.front] = Some(value);
        self.front += 1;
        if self.front == self.slots.len() {
            self.front = 0;
        }
    }

    /// The reported value: the front entry, `None` while it is still empty.
    pub fn read(&self) -> Option<T> {
        self.slots[self.front]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_latency_reports_the_current_value() {
        let mut f = Latency::new(0);
        assert_eq!(f.read(), None);
        f.push(1);
        assert_eq!(f.read(), Some(1));
        f.push(2);
        assert_eq!(f.read(), Some(2));
    }

    #[test]
    fn latency_two_reports_two_updates_late() {
        let mut f = Latency::new(2);
        f.push(10);
        assert_eq!(f.read(), None);
        f.push(20);
        assert_eq!(f.read(), None);
        f.push(30);
        assert_eq!(f.read(), Some(10));
        f.push(40);
        assert_eq!(f.read(), Some(20));
    }
}
