//! The `ciberpath` command.
fn main() {}
