//! Shortest collision-free path distances for the competitive return score (`cbgraph.cpp`, `physics.md` §13).
