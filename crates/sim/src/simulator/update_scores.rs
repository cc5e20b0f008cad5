//! Stage 5, UpdateScores (`physics.md` §13, §4 "Counting and penalties";
//! `cbsimulator.cpp:955-973`; `upstream-2026.md` §8.1 for the dispatch at 2026): control
//! scoring in mode 1, the line scores in modes 4–7 (`crate::scoring::lines`), competitive
//! otherwise (`crate::scoring`). Only in RUNNING steps.
use super::{ScoringMode, Simulator};
use crate::scoring::lines::{
    update_score_line_control_2022, update_score_line_control_2023,
    update_score_line_mapping_planning,
};
use crate::scoring::{update_score_competitive, update_score_control, ScoreContext};

impl Simulator {
    /// UpdateScores: the score update of the scoring mode, for every robot.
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
                ScoringMode::LineControl2022 => update_score_line_control_2022(r, &ctx),
                ScoringMode::LineControl2023 => update_score_line_control_2023(r, &ctx),
                ScoringMode::LineMapping | ScoringMode::LinePlanning => {
                    let walls = self.line_walls.as_ref().unwrap_or(self.walls.walls());
                    update_score_line_mapping_planning(r, &ctx, walls)
                }
                ScoringMode::Competitive | ScoringMode::Mapping | ScoringMode::Planning => {
                    update_score_competitive(r, &self.lab.targets, &ctx)
                }
            }
        }
    }
}
