//! `ciberpath agent`: the Pathfinder agent over UDP against any CiberRato simulator — the
//! original or `ciberpath serve` — with the assignment's command line (`protocol.md` §4.5).
//!
//! The conversation is `protocol.md` §1:
//!
//! 1. **Registration** (§1.4): one `<Robot Id Name>` with the four `<IRSensor Id Angle>` children
//!    of [`AgentConfig::ir_angles_deg`](ciberpath_agent::AgentConfig::ir_angles_deg) goes to
//!    HOST:PORT from a socket bound on an ephemeral port (127.0.0.1 for a loopback host, else
//!    0.0.0.0). It is sent once (a second one would be refused as a duplicate id); with no Reply
//!    within [`AgentOptions::reply_timeout`] the command fails naming HOST:PORT. `Refused` fails
//!    too. The Reply's parameters give the filter its noises ([`FilterParams::from_params`]).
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
//! file and a rename so a reader never sees half a file, so a run cut short still leaves files;
//! by a thread of their own, so a slow disk never delays an answer.
//!
//! **Challenges** (`-c`): 1 = the map is known from `-m LAB.xml`, placed by `-s R,C` (the
//! start cell, row 0 at the bottom), the token at `-t R,C` or else the lab's first target outside
//! the start cell, and the GPS is used when the simulator sends it; 2 = map unknown, GPS used;
//! 3 (default) = map unknown, GPS ignored even if sent. `-m`, `-s` and `-t` belong to
//! challenge 1 only; anything else is a usage error (exit code 2). With `--assignment rmi2122`,
//! `-c` numbers the rmi-2122 challenges: 1 = C1, the control loop (learnt and lapped until the
//! simulator ends the run, which is then the success; EndLed is never lit); 2 = C2, the mapping
//! (the whole maze mapped with the GPS, EndLed where the last wall is learnt: the success); 3 =
//! C3, the tour (every target found with the GPS, the shortest closed tour proven, back to the
//! start, EndLed: the success); 4 = C4, C2's map and C3's tour without the GPS (the compass
//! only); 5 = C5, C4's mission without the compass either, the heading from the beacons. The
//! Reply's `NBeacons` tells C3–C5 how many targets there are.
use std::time::Duration;

use ciberpath_agent::estimate::FilterParams;
use ciberpath_agent::Agent;

use crate::error::{announce_written, CliError};
use files::{write_outputs, Texts, Writer};
use link::register;
use options::prepare;
use progress::Progress;

mod files;
mod link;
mod options;
pub mod progress;
mod summary;

pub use options::{output_files, parse_cell, rmi2122_not_yet, AgentOptions, Assignment, Challenge};
pub use summary::{AgentSummary, Ending};

/// The map and path files are rewritten at least this often (in simulator cycles).
pub const WRITE_EVERY_CYCLES: u32 = 100;
/// How long to wait for the Reply to the registration.
pub const REPLY_TIMEOUT: Duration = Duration::from_secs(3);
/// How long without any datagram means the simulator is gone (raised to four cycles for slow
/// CycleTimes).
pub const SILENCE: Duration = Duration::from_secs(2);
/// Malformed datagrams logged at `warn` before the rest go to `debug`.
const WARN_MALFORMED: u64 = 5;

/// The texts of the map and path files now.
fn texts(agent: &Agent) -> Texts {
    Texts {
        map: agent.map_text(),
        path: agent.path_text(),
    }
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
    // The filter's noises are the simulator's, from the Reply's parameters, and so is the number
    // of targets a planning challenge looks for; the challenge's settings go over them, as
    // `run --challenge` puts them over the parameters file's.
    config.filter = FilterParams::from_params(&params.params);
    if let Some(challenge) = options.challenge.rmi2122() {
        config = challenge.agent_config(config);
    }
    config.targets = params.n_beacons as usize;
    let mut agent = Agent::new(config);
    let mut progress = Progress::on_terminal(params.params.sim_time);

    let mut received = 0u64;
    let mut skipped = 0u64;
    let mut malformed = 0u64;
    let mut last_time: Option<u32> = None;
    let mut last_state = None;
    let mut last_write: Option<u32> = None;
    let writer = Writer::start(&prepared);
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
            writer.write(texts(&agent));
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
    // rmi-2122 C1 never lights EndLed (it would throw the lap points away): the run ends at
    // SimTime, lapping; a simulator that goes quiet once SimTime is reached (`serve
    // --exit-on-finish`) ended it too.
    let laps = options.challenge == Challenge::Control;
    let at_sim_time = time + 1 >= params.params.sim_time;
    let lapped =
        laps && (ending == Ending::RunEnded || (ending == Ending::SimulatorLost && at_sim_time));
    let message = match ending {
        _ if lapped => format!(
            "success: C1 lapped until the simulator ended the run at cycle {time}, EndLed never \
             lit (the loop of {} cells {})",
            agent.lap().map_or(0, |lap| lap.route().len()),
            if agent.lap().is_some_and(|lap| lap.closed()) {
                "learnt"
            } else {
                "not learnt in full"
            }
        ),
        Ending::EndLed if options.challenge == Challenge::Mapping => format!(
            "success: C2 mapped ({}), EndLed at cycle {time}",
            if ciberpath_agent::survey::Survey::is_complete(agent.map()) {
                "every reachable cell's walls known"
            } else {
                "some walls left unknown"
            }
        ),
        Ending::EndLed if agent.planning().is_some() => {
            let planning = agent.planning();
            let found = planning.map_or(0, |p| p.targets().iter().flatten().count());
            let all = planning.map_or(0, |p| p.targets().len());
            format!(
                "success: {} toured ({found} of {all} targets found, the tour of {} {}), EndLed at cycle {time}",
                match options.challenge {
                    Challenge::TourMapping => "C4 mapped and",
                    Challenge::BeaconTourMapping => "C5 mapped and",
                    _ => "C3",
                },
                planning
                    .and_then(|p| p.tour())
                    .map_or(0, |t| t.length),
                if planning.and_then(|p| p.proven_tour(agent.map())).is_some() {
                    "proven shortest"
                } else {
                    "not proven shortest"
                }
            )
        }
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
    let on_disk = writer.finish();
    let last = texts(&agent);
    let written = if on_disk.as_ref() == Some(&last) {
        Ok(())
    } else {
        write_outputs(&prepared, &last)
    };
    if written.is_ok() {
        announce_written(&prepared.map_file);
        announce_written(&prepared.path_file);
    }
    let summary = AgentSummary {
        success: if laps {
            lapped
        } else {
            ending == Ending::EndLed
        },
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
