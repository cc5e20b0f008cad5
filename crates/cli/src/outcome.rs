//! The per-run outcome `serve --json FILE` writes when the run ends: one JSON object with a
//! `robots` array (see the README for the field list).
use serde::Serialize;

/// The whole file.
#[derive(Debug, Clone, Serialize)]
pub struct RunOutcome {
    /// Where the lab came from.
    pub lab: String,
    /// The noise seed.
    pub seed: u32,
    /// The last cycle simulated.
    pub time: u32,
    /// One entry per registered robot, in id order.
    pub robots: Vec<RobotResult>,
}

/// One robot's outcome.
#[derive(Debug, Clone, Serialize)]
pub struct RobotResult {
    /// Grid slot (1-based).
    pub id: u32,
    /// Registered name.
    pub name: String,
    /// Final state ("Finished", "Running", ...).
    pub state: String,
    /// Final score.
    pub score: i64,
    /// Number of collision edges.
    pub collisions: i64,
    /// Cycles the robot ran: the cycle at which it finished, else the last cycle.
    pub cycles: u32,
    /// First cycle at which VisitingLed was on.
    pub visiting_led_cycle: Option<u32>,
    /// First cycle at which ReturningLed was on.
    pub returning_led_cycle: Option<u32>,
    /// First cycle at which EndLed was on.
    pub end_led_cycle: Option<u32>,
    /// `[x, y, heading_deg]` at the end.
    pub final_pose: [f64; 3],
    /// Distance travelled (sum of committed displacements).
    pub distance: f64,
}

impl RunOutcome {
    /// Collects the outcome from a simulator.
    pub fn from_sim(sim: &ciberpath_sim::Simulator, lab: &str, seed: u32) -> RunOutcome {
        let robots = sim
            .robot_outcomes()
            .into_iter()
            .map(|r| RobotResult {
                id: r.id,
                name: r.name,
                state: r.state.as_str().to_string(),
                score: r.score,
                collisions: r.collisions,
                cycles: r.cycles,
                visiting_led_cycle: r.visiting_led_cycle,
                returning_led_cycle: r.returning_led_cycle,
                end_led_cycle: r.end_led_cycle,
                final_pose: [r.final_pose.0, r.final_pose.1, r.final_pose.2],
                distance: r.distance,
            })
            .collect();
        RunOutcome {
            lab: lab.to_string(),
            seed,
            time: sim.time(),
            robots,
        }
    }
}
