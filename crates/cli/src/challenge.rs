//! The rmi-2122 challenges C1–C5 as data (`protocol.md` §3.4, §4.2–4.5): each one's scoring
//! mode, its parameters (the shipped `Cn-config.xml`: SimTime 5000, CycleTime 50, MotorsNoise
//! 1.5, ObstacleNoise 0.1, BeaconNoise 2, GPSLinNoise 0, CollisionRobotPenalty 0, and per
//! challenge GPS / compass / beacon sensor, CompassNoise, CollisionWallPenalty), which of the
//! agent's files it scores and against which reference, the official lab's file names, and the
//! labs `gen --challenge` makes for it ([`ciberpath_maze::LabPlan`]).
//!
//! | challenge | scoring | GPS | compass (noise) | beacon sensor | wall penalty | map scored against | path | generated lab |
//! |---|---|---|---|---|---|---|---|---|
//! | C1 | 1 control | off | off | off | 5 | – | – | one corridor loop |
//! | C2 | 2 mapping | on | on (0) | off | 0 | `mapping.out` | – | maze, target 0 on the start |
//! | C3 | 3 planning | on | on (0) | off | 0 | – | `planning.out` | maze, start + 2 targets |
//! | C4 | 3 planning | off | on (2°) | off | 0 | `planning.out` | `planning.out` | maze, start + 3 targets |
//! | C5 | 3 planning | off | off (2°) | on, aperture 1.5708 | 0 | `planning.out` | `planning.out` | as C4, beacons 5 (start) and 3 high |
//!
//! The official labs are `DIR/Cn-lab.xml` and `DIR/Cn-grid.xml` of the rmi-2122 folder of the
//! CiberRato tools ([`official_dir`]); they are read from there, never copied.
use std::path::{Path, PathBuf};

use ciberpath_agent::planning::touring_control;
use ciberpath_agent::{AgentConfig, Assignment};
use ciberpath_maze::{Heading, LabPlan};
use ciberpath_proto::Params;
use ciberpath_sim::ScoringMode;

pub use crate::args::Challenge;

/// What an agent's map file is scored against (`protocol.md` §4.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapReference {
    /// `mapping.out`, with `I` at the start (C2).
    Mapping,
    /// The map lines of `planning.out`, with the target digits (C4, C5).
    Planning,
}

/// Every challenge, in order.
pub const ALL: [Challenge; 5] = [
    Challenge::C1,
    Challenge::C2,
    Challenge::C3,
    Challenge::C4,
    Challenge::C5,
];

/// `BeaconAperture` of C1–C4's configs: π as the files round it (the simulator reads this number,
/// not π).
#[allow(clippy::approx_constant)]
pub const APERTURE_HALF_TURN: f64 = 3.141593;
/// `BeaconAperture` of C5's config: π/2 as the file rounds it.
#[allow(clippy::approx_constant)]
pub const APERTURE_C5: f64 = 1.5708;

/// The environment variable naming the folder of the official files (as the tests read it).
pub const SHARED_ENV: &str = "CIBERPATH_SHARED";

impl Challenge {
    /// `c1` … `c5`, as the flag and the reports write it.
    pub fn name(self) -> &'static str {
        match self {
            Challenge::C1 => "c1",
            Challenge::C2 => "c2",
            Challenge::C3 => "c3",
            Challenge::C4 => "c4",
            Challenge::C5 => "c5",
        }
    }

    /// `C1` … `C5`, the official files' prefix.
    pub fn official_stem(self) -> &'static str {
        match self {
            Challenge::C1 => "C1",
            Challenge::C2 => "C2",
            Challenge::C3 => "C3",
            Challenge::C4 => "C4",
            Challenge::C5 => "C5",
        }
    }

    /// The scoring mode its start script runs the simulator with.
    pub fn scoring(self) -> ScoringMode {
        match self {
            Challenge::C1 => ScoringMode::Control,
            Challenge::C2 => ScoringMode::Mapping,
            _ => ScoringMode::Planning,
        }
    }

    /// What the map file is scored against, if the challenge scores a map.
    pub fn map_reference(self) -> Option<MapReference> {
        match self {
            Challenge::C1 | Challenge::C3 => None,
            Challenge::C2 => Some(MapReference::Mapping),
            Challenge::C4 | Challenge::C5 => Some(MapReference::Planning),
        }
    }

    /// The start heading of its generated labs when `--heading` is not given: east (0°) where
    /// the robot has no compass (C1, C5), as in the official grids (`Dir="0.0"`), since such an
    /// agent cannot tell which way it faces and its map must be in the lab's frame; random
    /// (one of 0, 90, 180, −90 per lab) where it has one.
    pub fn default_heading(self) -> Heading {
        if self.params().compass_sensor {
            Heading::Random
        } else {
            Heading::Fixed(0.0)
        }
    }

    /// Our agent at this challenge, from `base` (its filter, control and mission settings): C1
    /// laps ([`Assignment::Laps`]), C2 maps with the GPS ([`Assignment::Survey`]), C3 tours with
    /// the GPS ([`Assignment::Tour`]) and brakes later for its stops ([`touring_control`]), C4
    /// and C5 map and tour without ([`Assignment::SurveyTour`]; at C5, with no compass, the
    /// estimate takes the heading from the beacons, `ciberpath_agent::estimate::beacons`). The
    /// one mapping both `run`/`bench --challenge` and `agent --assignment rmi2122` use. C4's and
    /// C5's estimates weigh a lost command (`ciberpath_agent::estimate::lost`).
    pub fn agent_config(self, base: AgentConfig) -> AgentConfig {
        let assignment = match self {
            Challenge::C1 => Assignment::Laps,
            Challenge::C2 => Assignment::Survey,
            Challenge::C3 => Assignment::Tour,
            Challenge::C4 | Challenge::C5 => Assignment::SurveyTour,
        };
        let control = match self {
            Challenge::C3 => touring_control(base.control.clone()),
            _ => base.control.clone(),
        };
        // C4 and C5 weigh a lost command (`ciberpath_agent::estimate::lost`); C5, without a
        // compass, at a far lower prior and with each reading's weight in the comparison capped
        // lower (README "C5 over a lossy link").
        let mut filter = base.filter.clone();
        match self {
            Challenge::C4 => filter.command_loss = ciberpath_agent::estimate::lost::LOSSY_LINK,
            Challenge::C5 => {
                filter.command_loss = ciberpath_agent::estimate::lost::BLIND_LOSSY_LINK;
                filter.score_cap = ciberpath_agent::estimate::BLIND_SCORE_CAP;
            }
            _ => {}
        }
        AgentConfig {
            assignment,
            use_gps: matches!(self, Challenge::C2 | Challenge::C3),
            control,
            filter,
            ..base
        }
    }

    /// Whether the challenge scores a path file (against `planning.out`).
    pub fn scores_path(self) -> bool {
        matches!(self, Challenge::C3 | Challenge::C4 | Challenge::C5)
    }

    /// The parameters of its shipped `Cn-config.xml` (module documentation; a test compares
    /// them with the files).
    pub fn params(self) -> Params {
        let no_gps = matches!(self, Challenge::C1 | Challenge::C4 | Challenge::C5);
        Params {
            sim_time: 5000,
            cycle_time: 50,
            key_time: 5000,
            compass_noise: if no_gps && self != Challenge::C1 {
                2.0
            } else {
                0.0
            },
            beacon_noise: 2.0,
            obstacle_noise: 0.1,
            motors_noise: 1.5,
            gps: !no_gps,
            gps_lin_noise: 0.0,
            gps_dir_noise: 0.0,
            beacon_sensor: self == Challenge::C5,
            compass_sensor: !matches!(self, Challenge::C1 | Challenge::C5),
            score_sensor: false,
            beacon_aperture: if self == Challenge::C5 {
                APERTURE_C5
            } else {
                APERTURE_HALF_TURN
            },
            collision_wall_penalty: if self == Challenge::C1 { 5 } else { 0 },
            collision_robot_penalty: 0,
            ..Params::default()
        }
    }

    /// The labs `gen --challenge` makes for it: C1 a corridor loop; C2–C5 a maze with
    /// `loops` and the official number of targets, `min_distance` steps apart.
    pub fn lab_plan(self, loops: f64, min_distance: usize) -> LabPlan {
        let targets = |extra, start_beacon_height, beacon_height| LabPlan::Targets {
            loops,
            extra,
            min_distance,
            start_beacon_height,
            beacon_height,
        };
        match self {
            Challenge::C1 => LabPlan::Loop,
            Challenge::C2 => targets(0, 4.0, 4.0),
            Challenge::C3 => targets(2, 4.0, 4.0),
            Challenge::C4 => targets(3, 4.0, 4.0),
            Challenge::C5 => targets(3, 5.0, 3.0),
        }
    }

    /// The official lab and grid files in the rmi-2122 folder `dir`.
    pub fn official_files(self, dir: &Path) -> (PathBuf, PathBuf) {
        let stem = self.official_stem();
        (
            dir.join(format!("{stem}-lab.xml")),
            dir.join(format!("{stem}-grid.xml")),
        )
    }
}

/// The parameter file of `params` as the shipped configs write it (every attribute they have,
/// numbers in Rust's shortest form that reads back exactly, e.g. `BeaconAperture="3.141593"`),
/// with `NBeacons="n_beacons"`.
pub fn config_xml(params: &Params, n_beacons: usize) -> String {
    let on_off = |b: bool| if b { "On" } else { "Off" };
    format!(
        "<Parameters SimTime=\"{}\" CycleTime=\"{}\"\n\
         \t\tCompassNoise=\"{}\" BeaconNoise=\"{}\" ObstacleNoise=\"{}\"\n\
         \t\tMotorsNoise=\"{}\" KeyTime=\"{}\"\n\
         \t\tGPS=\"{}\" GPSLinNoise=\"{}\" GPSDirNoise=\"{}\"\n\
         \t\tBeaconSensor=\"{}\"\n\
         \t\tCompassSensor=\"{}\"\n\
         \t\tScoreSensor=\"{}\" ShowActions=\"{}\" NBeacons=\"{n_beacons}\"\n\
         \t\tNRequestsPerCycle=\"{}\"\n\
         \t\tObstacleRequestable=\"{}\" BeaconRequestable=\"{}\"\n\
         \t\tGroundRequestable=\"{}\" CompassRequestable=\"{}\"\n\
         \t\tCollisionRequestable=\"{}\"\n\
         \t\tObstacleLatency=\"{}\" BeaconLatency=\"{}\"\n\
         \t\tGroundLatency=\"{}\" CompassLatency=\"{}\"\n\
         \t\tcollisionLatency=\"{}\"\n\
         \t\tBeaconAperture=\"{}\"\n\
         \t\tReturnTimePenalty=\"{}\" ArrivalTimePenalty=\"{}\"\n\
         \t\tCollisionWallPenalty=\"{}\" CollisionRobotPenalty=\"{}\"\n\
         \t\tTargetReward=\"{}\" HomeReward=\"{}\"\n/>\n",
        params.sim_time,
        params.cycle_time,
        params.compass_noise,
        params.beacon_noise,
        params.obstacle_noise,
        params.motors_noise,
        params.key_time,
        on_off(params.gps),
        params.gps_lin_noise,
        params.gps_dir_noise,
        on_off(params.beacon_sensor),
        on_off(params.compass_sensor),
        on_off(params.score_sensor),
        if params.show_actions { "True" } else { "False" },
        params.n_requests_per_cycle,
        on_off(params.obstacle_requestable),
        on_off(params.beacon_requestable),
        on_off(params.ground_requestable),
        on_off(params.compass_requestable),
        on_off(params.collision_requestable),
        params.obstacle_latency,
        params.beacon_latency,
        params.ground_latency,
        params.compass_latency,
        params.collision_latency,
        params.beacon_aperture,
        params.return_time_penalty,
        params.arrival_time_penalty,
        params.collision_wall_penalty,
        params.collision_robot_penalty,
        params.target_reward,
        params.home_reward,
    )
}

/// The rmi-2122 folder of the official labs: `flag` when given, else `$CIBERPATH_SHARED/labs/rmi-2122`
/// when the variable is set, else `../shared/labs/rmi-2122` (the shared folder beside a checkout).
pub fn official_dir(flag: Option<&Path>) -> PathBuf {
    if let Some(dir) = flag {
        return dir.to_path_buf();
    }
    let shared = std::env::var_os(SHARED_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared"));
    shared.join("labs").join("rmi-2122")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parameters_are_the_shipped_configs() {
        for challenge in ALL {
            let name = format!("labs/rmi-2122/{}-config.xml", challenge.official_stem());
            let text = ciberpath_testdata::text(&name);
            let shipped = Params::default().parse_over(&text, &name).expect("parses");
            assert_eq!(challenge.params(), shipped, "{name}");
        }
    }

    #[test]
    fn the_written_configs_read_back_as_the_same_parameters() {
        for challenge in ALL {
            let params = challenge.params();
            let text = config_xml(&params, 3);
            let back = Params::default()
                .parse_over(&text, "written")
                .expect("parses");
            assert_eq!(back, params, "{}\n{text}", challenge.name());
        }
        assert!(config_xml(&Challenge::C1.params(), 0).contains("BeaconAperture=\"3.141593\""));
    }

    #[test]
    fn the_scores_follow_the_assignments() {
        let scored: Vec<(Option<MapReference>, bool)> = ALL
            .iter()
            .map(|c| (c.map_reference(), c.scores_path()))
            .collect();
        assert_eq!(
            scored,
            [
                (None, false),
                (Some(MapReference::Mapping), false),
                (None, true),
                (Some(MapReference::Planning), true),
                (Some(MapReference::Planning), true),
            ]
        );
        let modes: Vec<u8> = ALL.iter().map(|c| c.scoring().number()).collect();
        assert_eq!(modes, [1, 2, 3, 3, 3]);
    }

    #[test]
    fn the_official_folder_is_the_flag_or_the_shared_one() {
        let flag = Path::new("/x/rmi");
        assert_eq!(official_dir(Some(flag)), flag);
        assert!(official_dir(None).ends_with("labs/rmi-2122"));
        assert_eq!(
            Challenge::C3.official_files(flag),
            (flag.join("C3-lab.xml"), flag.join("C3-grid.xml"))
        );
    }
}
