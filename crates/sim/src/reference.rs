//! Reference outputs computed from the lab at the start of a run: the control loop (scoring 1), `mapping.out` (scoring 2) and `planning.out` (scoring 3), `protocol.md` §4.
