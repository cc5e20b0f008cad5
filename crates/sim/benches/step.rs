//! Criterion benchmark of `Simulator::step` (written with the simulator).
fn main() {}
