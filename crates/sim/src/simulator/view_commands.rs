//! Stage 4, ViewCommands (`physics.md` §2.4, §13; `cbsimulator.cpp:725-795`): Start and Stop set
//! the next state, which takes effect in stage 8; a viewer's removal marks a robot REMOVED at
//! the end of the step; at the 2026 level a viewer's `<Reset/>` resets the simulator at once
//! (`upstream-2026.md` §7.1, `cbsimulator.cpp:218-264`).
use ciberpath_proto::Compat;

use super::{SimState, Simulator, GPS_OFFSET_RANGE};

impl Simulator {
    /// Stage 4: Start (acts only when STOPPED; takes effect at the end of the step).
    pub fn start(&mut self) {
        if self.state == SimState::Stopped {
            self.next_state = SimState::Running;
        }
    }

    /// Stage 4: Stop (acts only when RUNNING).
    pub fn stop(&mut self) {
        if self.state == SimState::Running {
            self.next_state = SimState::Stopped;
        }
    }

    /// Stage 4: a viewer's `<Robot Id="k" Removed="Yes"/>`: robot k becomes REMOVED at the end
    /// of the step. Unknown ids are ignored.
    pub fn remove_robot(&mut self, id: u32) {
        if let Some(r) = self.slot_mut(id) {
            r.removed = true;
        }
    }

    /// Stage 4: a viewer's `<Reset/>`, known from the 2026 level on (`false`, and nothing
    /// changes, at 2022, whose original has no such command). Every robot is deleted (its slot
    /// free for a new registration), Time is 0, the state and the next state are INIT, and two
    /// new GPS offsets are drawn from the generator (2 × `rand()`). The rest of the step runs as
    /// usual. Closing the log and telling the viewers `<Restart/>` is the server's part.
    pub fn reset(&mut self) -> bool {
        if self.options.compat == Compat::V2022 {
            return false;
        }
        self.robots.iter_mut().for_each(|slot| *slot = None);
        self.time = 0;
        self.state = SimState::Init;
        self.next_state = SimState::Init;
        self.final_log = None;
        self.challenge_files.clear();
        self.gps_offset = (
            self.rng.uniform(0.0, GPS_OFFSET_RANGE),
            self.rng.uniform(0.0, GPS_OFFSET_RANGE),
        );
        true
    }
}

#[cfg(test)]
mod tests {
    use ciberpath_proto::{
        Compat, Grid, Lab, Params, Registration, RequestedId, RobotRegistration,
    };

    use crate::{RegistrationOutcome, SimOptions, SimState, Simulator};

    fn running_sim(compat: Compat) -> Simulator {
        let lab = Lab::parse(
            r#"<Lab Name="open" Width="28" Height="14"><Target X="21" Y="7" Radius="1"/></Lab>"#,
            "lab",
        )
        .expect("lab");
        let grid =
            Grid::parse(r#"<Grid><Position X="3" Y="7" Dir="0"/></Grid>"#, "grid").expect("grid");
        let options = SimOptions {
            compat,
            ..SimOptions::default()
        };
        let mut sim = Simulator::new(lab, grid, Params::default(), options).expect("sim");
        assert_eq!(sim.register(&robot()), RegistrationOutcome::Robot(1));
        sim.step();
        sim.start();
        for _ in 0..4 {
            sim.begin_step();
            sim.step();
        }
        assert_eq!((sim.state(), sim.time()), (SimState::Running, 3));
        sim
    }

    fn robot() -> Registration {
        Registration::Robot(RobotRegistration {
            id: RequestedId::Slot(1),
            name: Some("r".into()),
            ir_angles: Vec::new(),
        })
    }

    #[test]
    fn reset_deletes_the_robots_and_starts_over_from_init_at_2026() {
        let mut sim = running_sim(Compat::V2026);
        let mut replica = sim.rng.clone();
        assert!(sim.reset());
        assert_eq!(
            (sim.state(), sim.next_state(), sim.time()),
            (SimState::Init, SimState::Init, 0)
        );
        assert!(sim.robot(1).is_none() && sim.measures(1).is_none());
        assert!(sim.robot_outcomes().is_empty());
        let offsets = (replica.uniform(0.0, 1000.0), replica.uniform(0.0, 1000.0));
        assert_eq!(
            sim.gps_offset, offsets,
            "two new offsets from the generator"
        );
        // The rest of the step runs; nobody gets Measures.
        sim.step();
        assert_eq!(sim.state(), SimState::Init);
        // A new registration takes slot 1 again and sees Time 0, Stop on.
        assert_eq!(sim.register(&robot()), RegistrationOutcome::Robot(1));
        sim.begin_step();
        sim.step();
        let measures = sim
            .measures(1)
            .expect("Measures after the new registration");
        assert_eq!(measures.time, 0);
        assert!(measures.buttons.stop && !measures.buttons.start);
    }

    #[test]
    fn reset_is_not_a_2022_command() {
        let mut sim = running_sim(Compat::V2022);
        let before = sim.robot_outcomes();
        assert!(!sim.reset());
        assert_eq!((sim.state(), sim.time()), (SimState::Running, 3));
        assert_eq!(sim.robot_outcomes(), before);
    }
}
