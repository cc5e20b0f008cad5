//! The `agent` command line as data ([`AgentOptions`], [`Challenge`]), its parsers (`R,C` cells,
//! the two output names of `-f`) and its check ([`prepare`]): what the options mean once every
//! file and flag is known to be good, before any datagram is sent (`protocol.md` §4.5; see the
//! parent module for the rules).
use std::path::{Path, PathBuf};
use std::time::Duration;

use ciberpath_agent::known_map::{from_lab, token_of};
use ciberpath_agent::mission::{ExploreOrder, MissionOptions};
use ciberpath_agent::AgentConfig;
use ciberpath_proto::{Lab, LabCell};
use serde::Serialize;

use super::{REPLY_TIMEOUT, SILENCE};
use crate::challenge::Challenge as Rmi2122;
use crate::error::{read_file, CliError};
use crate::output::check_file;

/// Which assignment `-c` numbers the challenges of (`--assignment`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, clap::ValueEnum)]
pub enum Assignment {
    /// The Pathfinder challenges 1–3 (the default).
    #[default]
    #[value(name = "pathfinder")]
    Pathfinder,
    /// The rmi-2122 challenges C1–C5 (`protocol.md` §3.4).
    #[value(name = "rmi2122")]
    Rmi2122,
}

/// The message for `-c number` of the rmi-2122 assignment when it names no challenge (`None`
/// for C1 to C5, which this agent plays).
pub fn rmi2122_not_yet(number: u32) -> Option<String> {
    match number {
        1..=5 => None,
        _ => Some(format!(
            "--assignment rmi2122 -c {number}: the rmi-2122 challenges are 1 to 5 (C1 -c 1, the control loop; C2 -c 2, the mapping; C3 -c 3, the tour; C4 -c 4 and C5 -c 5, the map and the tour)"
        )),
    }
}

/// Which challenge the agent plays (`-c 1|2|3`, parsed by clap).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, clap::ValueEnum)]
pub enum Challenge {
    /// 1: the map is known (`-m`); GPS used when sent.
    #[value(name = "1", help = "map known (-m LAB.xml -s R,C)")]
    KnownMap,
    /// 2: the map is unknown; GPS used when sent.
    #[value(name = "2", help = "map unknown, GPS used")]
    Gps,
    /// 3: the map is unknown; no GPS.
    #[value(name = "3", help = "map unknown, no GPS")]
    NoGps,
    /// 4: rmi-2122 only (`--assignment rmi2122 -c 4`), parsed as [`Challenge::TourMapping`].
    #[value(
        name = "4",
        help = "rmi2122 only: C4, the map and the tour without GPS"
    )]
    Four,
    /// 5: rmi-2122 only (`--assignment rmi2122 -c 5`), parsed as [`Challenge::BeaconTourMapping`].
    #[value(
        name = "5",
        help = "rmi2122 only: C5, the map and the tour without GPS nor compass, by the beacons"
    )]
    Five,
    /// rmi-2122 C1 (`--assignment rmi2122 -c 1`): learn the closed loop and lap it until the
    /// end, never EndLed ([`ciberpath_agent::lap`]).
    #[value(skip)]
    Control,
    /// rmi-2122 C2 (`--assignment rmi2122 -c 2`): map the whole maze with the GPS, EndLed
    /// where the map is complete ([`ciberpath_agent::survey`]).
    #[value(skip)]
    Mapping,
    /// rmi-2122 C3 (`--assignment rmi2122 -c 3`): find every target with the GPS, prove the
    /// shortest closed tour, back to the start, EndLed ([`ciberpath_agent::planning`]).
    #[value(skip)]
    Touring,
    /// rmi-2122 C4 (`--assignment rmi2122 -c 4`): C2's mapping and C3's tour without the GPS,
    /// with the compass ([`ciberpath_agent::planning`]).
    #[value(skip)]
    TourMapping,
    /// rmi-2122 C5 (`--assignment rmi2122 -c 5`): C4's mission without the compass, the heading
    /// from the beacons ([`ciberpath_agent::estimate::beacons`]).
    #[value(skip)]
    BeaconTourMapping,
}

impl Challenge {
    /// The challenge `-c` names for `assignment`, from what clap parsed (`1|2|3|4|5`); `-c 4`
    /// and `-c 5` are rmi-2122's only (the Pathfinder challenges are 1 to 3).
    pub fn of(assignment: Assignment, parsed: Challenge) -> Result<Challenge, CliError> {
        match (assignment, parsed) {
            (Assignment::Pathfinder, Challenge::Four) => Err(CliError::Usage(
                "-c 4: the Pathfinder challenges are 1 to 3; -c 4 is rmi-2122's C4 (--assignment rmi2122 -c 4)".into(),
            )),
            (Assignment::Pathfinder, Challenge::Five) => Err(CliError::Usage(
                "-c 5: the Pathfinder challenges are 1 to 3; -c 5 is rmi-2122's C5 (--assignment rmi2122 -c 5)".into(),
            )),
            (Assignment::Pathfinder, parsed) => Ok(parsed),
            (Assignment::Rmi2122, Challenge::KnownMap | Challenge::Control) => {
                Ok(Challenge::Control)
            }
            (Assignment::Rmi2122, Challenge::Gps | Challenge::Mapping) => Ok(Challenge::Mapping),
            (Assignment::Rmi2122, Challenge::NoGps | Challenge::Touring) => Ok(Challenge::Touring),
            (Assignment::Rmi2122, Challenge::Four | Challenge::TourMapping) => {
                Ok(Challenge::TourMapping)
            }
            (Assignment::Rmi2122, Challenge::Five | Challenge::BeaconTourMapping) => {
                Ok(Challenge::BeaconTourMapping)
            }
        }
    }

    /// The rmi-2122 challenge this is, `None` for the Pathfinder's.
    pub(super) fn rmi2122(self) -> Option<Rmi2122> {
        match self {
            Challenge::Control => Some(Rmi2122::C1),
            Challenge::Mapping => Some(Rmi2122::C2),
            Challenge::Touring => Some(Rmi2122::C3),
            Challenge::TourMapping => Some(Rmi2122::C4),
            Challenge::BeaconTourMapping => Some(Rmi2122::C5),
            Challenge::KnownMap
            | Challenge::Gps
            | Challenge::NoGps
            | Challenge::Four
            | Challenge::Five => None,
        }
    }
}

impl Challenge {
    /// Whether the GPS is fused when the Measures carry it.
    pub fn uses_gps(self) -> bool {
        !matches!(
            self,
            Challenge::NoGps
                | Challenge::Control
                | Challenge::Four
                | Challenge::TourMapping
                | Challenge::Five
                | Challenge::BeaconTourMapping
        )
    }
}

/// The `agent` command line, as data (defaults as documented on the flags).
#[derive(Debug, Clone)]
pub struct AgentOptions {
    /// `-h`: the simulator's host name or address.
    pub host: String,
    /// `--port`: the simulator's receptionist port.
    pub port: u16,
    /// `-p`: grid position = robot id (0 = the first free slot, `protocol.md` §1.4.1).
    pub position: u32,
    /// `-r`: the robot's name.
    pub name: String,
    /// `-m`: a lab file whose walls are the known map (challenge 1).
    pub map: Option<PathBuf>,
    /// `-s`: the start cell in the lab (row 0 at the bottom).
    pub start: Option<LabCell>,
    /// `-t`: the token cell in the lab.
    pub target: Option<LabCell>,
    /// `-c`.
    pub challenge: Challenge,
    /// `--strategy`: how the agent explores before the token.
    pub explore_order: ExploreOrder,
    /// `-f`: the output name (see the parent module's documentation for the two files it names; default `map.out`,
    /// which names `map.out` and `map.path`).
    pub file: PathBuf,
    /// `--json`: where to write the [`AgentSummary`](super::AgentSummary).
    pub json: Option<PathBuf>,
    /// How long to wait for the Reply ([`REPLY_TIMEOUT`]).
    pub reply_timeout: Duration,
    /// Silence that means the simulator is lost ([`SILENCE`]).
    pub silence: Duration,
}

impl Default for AgentOptions {
    fn default() -> Self {
        AgentOptions {
            host: "127.0.0.1".into(),
            port: 6000,
            position: 1,
            name: "ciberpath".into(),
            map: None,
            start: None,
            target: None,
            challenge: Challenge::NoGps,
            explore_order: MissionOptions::default().explore_order,
            file: PathBuf::from("map.out"),
            json: None,
            reply_timeout: REPLY_TIMEOUT,
            silence: SILENCE,
        }
    }
}

/// Parses `R,C` (row, column; row 0 at the bottom) into a lab cell.
///
/// ```
/// use ciberpath::agent_cmd::parse_cell;
/// assert_eq!(parse_cell("3, 2").map(|c| (c.row(), c.col())), Ok((3, 2)));
/// assert!(parse_cell("x,y").is_err());
/// ```
pub fn parse_cell(text: &str) -> Result<LabCell, String> {
    let number = |part: Option<&str>, what: &str| -> Result<i32, String> {
        let part = part.map(str::trim).unwrap_or("");
        part.parse::<u16>()
            .map(i32::from)
            .map_err(|_| format!("{what} {part:?} in {text:?} is not a cell number (R,C)"))
    };
    let mut parts = text.split(',');
    let row = number(parts.next(), "row")?;
    let col = number(parts.next(), "column")?;
    if parts.next().is_some() {
        return Err(format!("{text:?}: a cell is R,C (two numbers)"));
    }
    Ok(LabCell::new(row, col))
}

/// The two output files named by `-f` (see the parent module's documentation).
pub fn output_files(file: &Path) -> (PathBuf, PathBuf) {
    match file.extension().and_then(|e| e.to_str()) {
        None => (
            append_extension(file, "map"),
            append_extension(file, "path"),
        ),
        Some("path") => (file.with_extension("map"), file.to_path_buf()),
        Some(_) => (file.to_path_buf(), file.with_extension("path")),
    }
}

pub(super) fn append_extension(file: &Path, extension: &str) -> PathBuf {
    let mut name = file.as_os_str().to_os_string();
    name.push(".");
    name.push(extension);
    PathBuf::from(name)
}

/// What the options mean once checked: the agent's configuration and where things go.
#[derive(Debug, Clone)]
pub(super) struct Prepared {
    pub(super) config: AgentConfig,
    pub(super) simulator: String,
    pub(super) map_file: PathBuf,
    pub(super) path_file: PathBuf,
}

/// Checks the options and builds the agent's configuration (no network yet).
pub(super) fn prepare(options: &AgentOptions) -> Result<Prepared, CliError> {
    let mut config = AgentConfig {
        use_gps: options.challenge.uses_gps(),
        ..AgentConfig::default()
    };
    config.mission.explore_order = options.explore_order;
    match (&options.map, options.challenge) {
        (Some(path), Challenge::KnownMap) => {
            let bytes = read_file(path)?;
            let name = path.display().to_string();
            let lab = Lab::parse_bytes(&bytes, &name)?;
            let start = options.start.ok_or_else(|| {
                CliError::Usage(format!(
                    "-m {name} needs -s R,C: the start cell in that lab"
                ))
            })?;
            let rows = (lab.height / 2.0).round() as i32;
            let cols = (lab.width / 2.0).round() as i32;
            let check = |cell: LabCell, flag: &str| {
                if (0..rows).contains(&cell.row()) && (0..cols).contains(&cell.col()) {
                    Ok(cell)
                } else {
                    Err(CliError::Usage(format!(
                        "{flag} {},{} is outside {name} ({rows} rows × {cols} columns)",
                        cell.row(),
                        cell.col()
                    )))
                }
            };
            let start = check(start, "-s")?;
            let token = match options.target {
                Some(t) => check(t, "-t")?,
                None => token_of(&lab, start).ok_or_else(|| {
                    CliError::Usage(format!(
                        "{name} has no target outside the start cell: give -t R,C"
                    ))
                })?,
            };
            config.known_map = Some(from_lab(&lab, start, Some(token)));
        }
        (Some(_), Challenge::Control) => {
            return Err(CliError::Usage(
                "-m LAB.xml is the Pathfinder's known map (--assignment pathfinder -c 1); rmi-2122 C1 learns its loop while driving it".into(),
            ))
        }
        (None, Challenge::KnownMap) => {
            return Err(CliError::Usage(
                "-c 1 (map known) needs -m LAB.xml and -s R,C".into(),
            ))
        }
        (Some(_), _) => {
            return Err(CliError::Usage(
                "-m LAB.xml is the known map of challenge 1: use -c 1".into(),
            ))
        }
        (None, _) => {
            if options.start.is_some() || options.target.is_some() {
                return Err(CliError::Usage(
                    "-s and -t place a known map: use them with -c 1 -m LAB.xml".into(),
                ));
            }
        }
    }
    if let Some(challenge) = options.challenge.rmi2122() {
        config = challenge.agent_config(config);
    }
    if options.name.is_empty() {
        return Err(CliError::Usage("-r: the robot name is empty".into()));
    }
    check_file("-f", &options.file)?;
    if let Some(json) = &options.json {
        check_file("--json", json)?;
    }
    let (map_file, path_file) = output_files(&options.file);
    Ok(Prepared {
        config,
        simulator: format!("{}:{}", options.host, options.port),
        map_file,
        path_file,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_parse_as_row_then_column_and_reject_garbage() {
        let cell = parse_cell("3,2").expect("cell");
        assert_eq!(cell, LabCell::new(3, 2));
        let cell = parse_cell(" 0 , 13 ").expect("cell");
        assert_eq!(cell, LabCell::new(0, 13));
        for bad in ["x,y", "3", "3,", ",2", "-1,2", "1,2,3", ""] {
            let err = parse_cell(bad).expect_err(bad);
            assert!(err.contains("cell") || err.contains("R,C"), "{bad}: {err}");
        }
    }

    #[test]
    fn output_names_follow_the_extension_rule() {
        let names = |f: &str| {
            let (m, p) = output_files(Path::new(f));
            (m.display().to_string(), p.display().to_string())
        };
        assert_eq!(names("map.out"), ("map.out".into(), "map.path".into()));
        assert_eq!(
            names("dir/run"),
            ("dir/run.map".into(), "dir/run.path".into())
        );
        assert_eq!(names("x.path"), ("x.map".into(), "x.path".into()));
        assert_eq!(names("a.map"), ("a.map".into(), "a.path".into()));
    }

    #[test]
    fn rmi2122_c1_laps_c2_maps_c3_tours_and_c4_and_c5_map_and_tour() {
        // C1 (-c 1) laps and C2 (-c 2) maps, C3 (-c 3) tours, the three with the GPS but C1's;
        // C4 (-c 4) and C5 (-c 5) map and tour without.
        for (parsed, challenge, assignment, gps) in [
            (
                Challenge::KnownMap,
                Challenge::Control,
                ciberpath_agent::Assignment::Laps,
                false,
            ),
            (
                Challenge::Gps,
                Challenge::Mapping,
                ciberpath_agent::Assignment::Survey,
                true,
            ),
            (
                Challenge::NoGps,
                Challenge::Touring,
                ciberpath_agent::Assignment::Tour,
                true,
            ),
            (
                Challenge::Four,
                Challenge::TourMapping,
                ciberpath_agent::Assignment::SurveyTour,
                false,
            ),
            (
                Challenge::Five,
                Challenge::BeaconTourMapping,
                ciberpath_agent::Assignment::SurveyTour,
                false,
            ),
        ] {
            let of = Challenge::of(Assignment::Rmi2122, parsed).expect("c1 to c5");
            assert_eq!(of, challenge);
            let options = AgentOptions {
                challenge: of,
                ..AgentOptions::default()
            };
            let prepared = prepare(&options).expect("rmi-2122 c1 to c5");
            assert_eq!(prepared.config.assignment, assignment);
            assert_eq!(prepared.config.use_gps, gps);
        }
        for (parsed, flag) in [(Challenge::Four, "-c 4"), (Challenge::Five, "-c 5")] {
            let err = Challenge::of(Assignment::Pathfinder, parsed).expect_err(flag);
            assert_eq!(err.exit_code(), 2);
            assert!(err.to_string().contains(flag), "{err}");
        }
        for n in 1..=5 {
            assert_eq!(rmi2122_not_yet(n), None);
        }
        assert!(rmi2122_not_yet(6).is_some_and(|m| m.contains("1 to 5")));
        assert_eq!(
            Challenge::of(Assignment::Pathfinder, Challenge::Gps).expect("pathfinder"),
            Challenge::Gps
        );
        // A known map is C1's alone: C2 with -m is refused.
        let with_map = AgentOptions {
            challenge: Challenge::Mapping,
            map: Some(PathBuf::from("lab.xml")),
            ..AgentOptions::default()
        };
        assert!(matches!(prepare(&with_map), Err(CliError::Usage(m)) if m.contains("-m")));
    }

    #[test]
    fn known_map_flags_are_challenge_one_only() {
        let usage = |options: AgentOptions| match prepare(&options) {
            Err(e @ CliError::Usage(_)) => {
                assert_eq!(e.exit_code(), 2);
                e.to_string()
            }
            other => panic!("expected a usage error, got {other:?}"),
        };
        let c1 = AgentOptions {
            challenge: Challenge::KnownMap,
            ..AgentOptions::default()
        };
        assert!(usage(c1.clone()).contains("-m"));
        let lab = ciberpath_testdata::path("labs/pathfinder/pathFinderCorridor.xml");
        let with_map = AgentOptions {
            map: Some(lab),
            ..c1.clone()
        };
        assert!(usage(with_map.clone()).contains("-s"));
        let outside = AgentOptions {
            start: Some(LabCell::new(7, 2)),
            ..with_map.clone()
        };
        assert!(usage(outside).contains("outside"));
        let placed = AgentOptions {
            start: Some(LabCell::new(3, 2)),
            ..with_map.clone()
        };
        let prepared = prepare(&placed).expect("c1 with a lab and a start");
        let known = prepared.config.known_map.expect("a known map");
        assert_eq!(
            known.token(),
            Some(ciberpath_agent::map::Cell::new(0, 10)),
            "target at (25, 7)"
        );
        assert!(prepared.config.use_gps);
        let c3_with_map = AgentOptions {
            challenge: Challenge::NoGps,
            ..placed
        };
        assert!(usage(c3_with_map).contains("-c 1"));
        let c3_with_start = AgentOptions {
            start: Some(LabCell::new(1, 1)),
            ..AgentOptions::default()
        };
        assert!(usage(c3_with_start).contains("-s"));
        assert!(
            !prepare(&AgentOptions::default())
                .expect("defaults")
                .config
                .use_gps
        );
    }
}
