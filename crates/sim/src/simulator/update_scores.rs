//! Stage 5, UpdateScores (`physics.md` §13, §4 "Counting and penalties";
//! `cbsimulator.cpp:955-973`): control scoring in mode 1, competitive otherwise
//! (`crate::scoring`). Only in RUNNING steps.
use super::{ScoringMode, Simulator};
use crate::scoring::{update_score_competitive, update_score_control, ScoreContext};

impl Simulator {
    /// UpdateScores: control scoring in mode 1, competitive otherwise.
    pub(super) fn update_scores(&mut self) {
        let ctx = ScoreContext {
            time: self.time,
            sim_time: self.params.sim_time,
            // The distance graph sees the physical walls only (`crate::geometry::solid`).
            lab: self.physical.as_ref().unwrap_or(&self.lab),
            wall_penalty: self.params.collision_wall_penalty,
            robot_penalty: self.params.collision_robot_penalty,
            fields: self.distance_fields.as_ref(),
        };
        for r in self.robots.iter_mut().flatten() {
            match self.options.scoring {
                ScoringMode::Control => update_score_control(r, &ctx),
                _ => update_score_competitive(r, &self.lab.targets, &ctx),
            }
        }
    }
}
