//! `ciberpath agent`: the Pathfinder agent over UDP against any CiberRato simulator — the
//! original or `ciberpath serve` — with the assignment's command line (`protocol.md` §4.5).
//!
//! The conversation is `protocol.md` §1:
//!
//! 1. **Registration** (§1.4): one `<Robot Id Name>` with the four `<IRSensor Id Angle>` children
//!    of [`AgentConfig::ir_angles_deg`] goes to HOST:PORT from a socket bound on an ephemeral
//!    port (127.0.0.1 for a loopback host, else 0.0.0.0). It is sent once (a second one would be
//!    refused as a duplicate id); with no Reply within [`AgentOptions::reply_timeout`] the
//!    command fails naming HOST:PORT. `Refused` fails too.
//! 2. **The loop** (§1.3, §1.5, §1.6): every later datagram must come from the Reply's source
//!    address (the per-robot port, §1.1); everything goes back there. Each Measures is given to
//!    [`Agent::tick`] — the same pure call as the in-process [`crate::run`] loop — and the
//!    Actions go back without NUL (the simulator accepts both framings, §1.2). Measures before
//!    Start (`Start="Off"`) are ticked too: the agent answers zero motors.
//! 3. **A slow agent** finds several Measures queued. They are drained and **only the newest is
//!    ticked**: the agent predicts the Time gap with the command it last sent, which is exactly
//!    what the simulator applied meanwhile (§1.3: the motor keeps the last value), and its answer
//!    is fresh instead of one cycle late per queued datagram. The skipped ones are counted.
//!    A Measures older than the last one ticked (reordering) is skipped; a malformed datagram is
//!    logged and skipped, never fatal.
//! 4. **The end.** EndLed seen in the Measures → success. Both buttons Off while EndLed is off
//!    (the simulator is FINISHED, §1.5) → the mission failed. No datagram for
//!    [`AgentOptions::silence`] (at least four cycles) → the simulator is lost. In every case the
//!    map and path files and the `--json` summary are written first (each named on stderr,
//!    `wrote run.map`); failures then return [`CliError::Mission`] (exit code 1), success an
//!    [`AgentSummary`] whose [`AgentSummary::final_line`] `main` prints.
//!
//! **Progress**: while running, a terminal on stderr shows the cycle, the mission state and the
//! cells known, updated in place ([`progress`]); nothing is drawn when stderr is not a terminal.
//!
//! **Cycles in the summary**: the agent answers the Measures of cycle t and the simulator applies
//! the answer in cycle t+1 (`physics.md` §2). `cycles` is the simulator's side, the Time of the
//! Measures that showed EndLed (as `serve --json`'s `end_led_cycle` and `run --json`'s `cycles`);
//! the `*_cycle` fields are the agent's side, the Time of the Measures it answered with that
//! step, so `end_cycle` is normally `cycles − 1` (more if the answer was late or lost).
//!
//! **Output files** (`-f NAME`, default `map.out`): the map text (27 × 55, §4.3) goes to NAME
//! and the path text (§4.5) to NAME with the extension `.path` (`map.out` → `map.path`). A NAME
//! without extension is a basename, as in the grading scripts: `run` → `run.map` + `run.path`
//! (and `x.path` → `x.map` + `x.path`, so the two never collide). They are rewritten every
//! [`WRITE_EVERY_CYCLES`] cycles and whenever the mission state changes, through a temporary
//! file and a rename so a reader never sees half a file, so a run cut short still leaves files.
//!
//! **Challenges** (`-c`): 1 = the map is known from `-m LAB.xml`, placed by `-s R,C` (the
//! start cell, row 0 at the bottom), the token at `-t R,C` or else the lab's first target outside
//! the start cell, and the GPS is used when the simulator sends it; 2 = map unknown, GPS used;
//! 3 (default) = map unknown, GPS ignored even if sent. `-m`, `-s` and `-t` belong to
//! challenge 1 only; anything else is a usage error (exit code 2).
use std::path::{Path, PathBuf};
use std::time::Duration;

use ciberpath_agent::estimate::FilterParams;
use ciberpath_agent::known_map::{from_lab, token_of};
use ciberpath_agent::{Agent, AgentConfig};
use ciberpath_proto::{Lab, LabCell};
use serde::Serialize;

use crate::error::{announce_written, read_file, CliError};
use crate::human::maybe;
use crate::output::check_file;
use link::register;
use progress::Progress;

mod link;
pub mod progress;

/// The map and path files are rewritten at least this often (in simulator cycles).
pub const WRITE_EVERY_CYCLES: u32 = 100;
/// How long to wait for the Reply to the registration.
pub const REPLY_TIMEOUT: Duration = Duration::from_secs(3);
/// How long without any datagram means the simulator is gone (raised to four cycles for slow
/// CycleTimes).
pub const SILENCE: Duration = Duration::from_secs(2);
/// Malformed datagrams logged at `warn` before the rest go to `debug`.
const WARN_MALFORMED: u64 = 5;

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
}

impl Challenge {
    /// Whether the GPS is fused when the Measures carry it.
    pub fn uses_gps(self) -> bool {
        !matches!(self, Challenge::NoGps)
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
    /// `-f`: the output name (see the module doc for the two files it names; default `map.out`,
    /// which names `map.out` and `map.path`).
    pub file: PathBuf,
    /// `--json`: where to write the [`AgentSummary`].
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

/// The two output files named by `-f` (see the module doc).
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

fn append_extension(file: &Path, extension: &str) -> PathBuf {
    let mut name = file.as_os_str().to_os_string();
    name.push(".");
    name.push(extension);
    PathBuf::from(name)
}

/// How the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Ending {
    /// EndLed was seen in the Measures.
    EndLed,
    /// The simulator finished the run (both buttons Off) without EndLed.
    RunEnded,
    /// No datagram for the silence limit.
    SimulatorLost,
}

/// What `--json` writes (and what [`run`] returns on success). The cycle fields: see "Cycles in
/// the summary" in the module documentation.
#[derive(Debug, Clone, Serialize)]
pub struct AgentSummary {
    /// EndLed was seen.
    pub success: bool,
    /// How the run ended.
    pub ending: Ending,
    /// One sentence about the ending.
    pub message: String,
    /// The simulator, `host:port` as given.
    pub simulator: String,
    /// The robot's per-robot simulator address (the Reply's source).
    pub robot_address: String,
    /// The robot id asked for.
    pub robot_id: u32,
    /// The challenge played.
    pub challenge: Challenge,
    /// The simulator's side: the Time of the Measures that showed EndLed (the cycle the simulator
    /// lit it, `serve --json`'s `end_led_cycle`), else of the last Measures.
    pub cycles: u32,
    /// The agent's side: the Time of the Measures in which it first saw the token.
    pub token_found_cycle: Option<u32>,
    /// The agent's side: the Time of the Measures after which the return path was proven.
    pub proven_cycle: Option<u32>,
    /// The agent's side: the Time of the Measures it answered with ReturningLed on (the
    /// simulator lights it in the next cycle).
    pub returning_cycle: Option<u32>,
    /// The agent's side: the Time of the Measures it answered with EndLed on; the simulator
    /// lights it in the next cycle, so this is normally `cycles − 1`.
    pub end_cycle: Option<u32>,
    /// The final mission state.
    pub final_state: String,
    /// Measures datagrams received (ticked or skipped).
    pub measures_received: u64,
    /// Measures skipped because a newer one was already queued (or older than one ticked).
    pub measures_skipped: u64,
    /// Datagrams that were not Measures.
    pub malformed_datagrams: u64,
    /// The map file.
    pub map_file: PathBuf,
    /// The path file.
    pub path_file: PathBuf,
    /// Both files were written at the end.
    pub files_written: bool,
}

impl AgentSummary {
    /// The line printed at the end of the run, e.g. `ciberpath agent: success: EndLed at cycle
    /// 1724 (token found at cycle 602, path proven at 1203, ReturningLed at 1290)`; for a failure
    /// the [`message`](AgentSummary::message).
    pub fn final_line(&self) -> String {
        if !self.success {
            return format!("ciberpath agent: {}", self.message);
        }
        format!(
            "ciberpath agent: success: EndLed at cycle {} (token found at cycle {}, path proven \
             at {}, ReturningLed at {})",
            self.cycles,
            maybe(self.token_found_cycle),
            maybe(self.proven_cycle),
            maybe(self.returning_cycle),
        )
    }
}

/// What the options mean once checked: the agent's configuration and where things go.
#[derive(Debug, Clone)]
struct Prepared {
    config: AgentConfig,
    simulator: String,
    map_file: PathBuf,
    path_file: PathBuf,
}

/// Checks the options and builds the agent's configuration (no network yet).
fn prepare(options: &AgentOptions) -> Result<Prepared, CliError> {
    let mut config = AgentConfig {
        use_gps: options.challenge.uses_gps(),
        ..AgentConfig::default()
    };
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

/// Writes `text` to `path` through a temporary file and a rename.
fn write_atomically(path: &Path, text: &str) -> Result<(), CliError> {
    let tmp = append_extension(path, "tmp");
    crate::error::write_file(&tmp, text.as_bytes())?;
    std::fs::rename(&tmp, path).map_err(|source| CliError::File {
        action: crate::error::WRITE,
        path: path.to_path_buf(),
        source,
    })
}

/// Writes the map and path files.
fn write_outputs(agent: &Agent, prepared: &Prepared) -> Result<(), CliError> {
    write_atomically(&prepared.map_file, &agent.map_text())?;
    write_atomically(&prepared.path_file, &agent.path_text())
}

/// Runs the agent until EndLed, the end of the run, or the simulator's silence. Writes the files
/// and the JSON summary in every case once registered; returns [`CliError::Mission`] when the
/// mission did not end with EndLed.
pub fn run(options: &AgentOptions) -> Result<AgentSummary, CliError> {
    let prepared = prepare(options)?;
    let (mut link, params) = register(options, &prepared.config, &prepared.simulator)?;
    let cycle = Duration::from_millis(u64::from(params.params.cycle_time));
    let silence = options.silence.max(cycle * 4);
    let mut config = prepared.config.clone();
    // The filter's noises are the simulator's, from the Reply's parameters.
    config.filter = FilterParams::from_params(&params.params);
    let mut agent = Agent::new(config);
    let progress = Progress::on_terminal(params.params.sim_time);

    let mut received = 0u64;
    let mut skipped = 0u64;
    let mut malformed = 0u64;
    let mut last_time: Option<u32> = None;
    let mut last_state = None;
    let mut last_write: Option<u32> = None;
    let mut write_failed = false;
    let ending = loop {
        let Some(batch) = link.next_batch(silence)? else {
            break Ending::SimulatorLost;
        };
        received += batch.measures;
        if malformed < WARN_MALFORMED && malformed + batch.malformed >= WARN_MALFORMED {
            tracing::warn!("further malformed datagrams are logged at debug level only");
        }
        malformed += batch.malformed;
        let Some(measures) = batch.newest else {
            continue;
        };
        skipped += batch.measures.saturating_sub(1);
        if last_time.is_some_and(|t| measures.time < t) {
            tracing::debug!(
                time = measures.time,
                "Measures older than the last one, skipped"
            );
            skipped += 1;
            continue;
        }
        last_time = Some(measures.time);
        let actions = agent.tick(&measures);
        link.send(&actions.to_xml())?;

        let status = agent.status();
        progress.update(measures.time, status.progress.state, agent.map());
        let due = last_write.is_none_or(|t| measures.time >= t + WRITE_EVERY_CYCLES);
        if due || last_state != Some(status.progress.state) {
            match write_outputs(&agent, &prepared) {
                Ok(()) => {}
                Err(e) if !write_failed => {
                    tracing::warn!("{e} (the run goes on)");
                    write_failed = true;
                }
                Err(_) => {}
            }
            last_write = Some(measures.time);
            last_state = Some(status.progress.state);
        }
        if measures.leds.end {
            break Ending::EndLed;
        }
        if !measures.buttons.start && !measures.buttons.stop {
            break Ending::RunEnded;
        }
    };

    progress.clear();
    let status = agent.status();
    let time = last_time.unwrap_or(0);
    let message = match ending {
        Ending::EndLed => format!("EndLed at cycle {time}"),
        Ending::RunEnded => format!(
            "mission failed: the simulator at {} ended the run at cycle {time} without EndLed \
             (the agent was {})",
            prepared.simulator,
            progress::state_words(status.progress.state)
        ),
        Ending::SimulatorLost => format!(
            "mission failed: the simulator at {} went silent: no datagram for {:.1} s after \
             cycle {time}; the simulator is lost (the agent was {})",
            prepared.simulator,
            silence.as_secs_f64(),
            progress::state_words(status.progress.state)
        ),
    };
    let written = write_outputs(&agent, &prepared);
    if written.is_ok() {
        announce_written(&prepared.map_file);
        announce_written(&prepared.path_file);
    }
    let summary = AgentSummary {
        success: ending == Ending::EndLed,
        ending,
        message,
        simulator: prepared.simulator.clone(),
        robot_address: link.robot.to_string(),
        robot_id: options.position,
        challenge: options.challenge,
        cycles: time,
        token_found_cycle: status.token_found_cycle,
        proven_cycle: status.progress.proven_cycle,
        returning_cycle: status.progress.returning_cycle,
        end_cycle: status.progress.end_cycle,
        final_state: format!("{:?}", status.progress.state),
        measures_received: received,
        measures_skipped: skipped,
        malformed_datagrams: malformed,
        map_file: prepared.map_file.clone(),
        path_file: prepared.path_file.clone(),
        files_written: written.is_ok(),
    };
    if let Some(path) = &options.json {
        let text = serde_json::to_string_pretty(&summary)
            .map_err(|e| CliError::encoding(format!("the summary for {}", path.display()), e))?;
        crate::error::write_output(path, format!("{text}\n").as_bytes())?;
    }
    written?;
    if summary.success {
        Ok(summary)
    } else {
        Err(CliError::Mission(summary.message))
    }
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
