//! The `ciberpath` command: parses the command line, runs the subcommand, and maps the outcome to
//! an exit code in one place (0 ok, 1 failure while running, 2 bad input).
use std::io::Write;
use std::net::IpAddr;
use std::path::PathBuf;
use std::process::ExitCode;

use ciberpath::agent_cmd::{AgentOptions, Assignment, Challenge};
use ciberpath::args::Scoring;
use ciberpath::scenario::ScenarioFiles;
use ciberpath::serve::{ServeConfig, Server};
use ciberpath::CliError;
use ciberpath_proto::LabCell;
use ciberpath_sim::SimOptions;
use clap::{Args, Parser, Subcommand};

/// A faithful, fast, headless CiberRato simulator and a Pathfinder agent for it.
#[derive(Debug, Parser)]
#[command(name = "ciberpath", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Serve the CiberRato UDP protocol, so any CiberRato agent or viewer can connect.
    Serve(ServeArgs),
    /// Run one robot on scripted motor inputs and print the golden-trace lines.
    Trace(TraceArgs),
    /// Run our simulator and the Pathfinder agent in one process, in lock-step.
    Run(RunArgs),
    /// Run the Pathfinder agent over UDP against a CiberRato simulator (the original or ours).
    #[command(disable_help_flag = true)]
    Agent(AgentArgs),
    /// Generate random 14 × 7 mazes as NAME-lab.xml + NAME-grid.xml (official Row format).
    Gen(ciberpath::gen::GenArgs),
    /// Run the agent on many cases × noise seeds in parallel and summarise (also `bench merge`).
    Bench(Box<ciberpath::bench::BenchArgs>),
    /// Draw a recorded run (`run --record`, `serve --record`): picture, error plot, replay page.
    Render(RenderArgs),
    /// Score an agent's map or path file with the official scorers' rules (no gawk needed).
    Score(ciberpath::score::ScoreArgs),
}

/// Picture files of a run (`run` and `render`).
#[derive(Debug, Args)]
struct PictureArgs {
    /// Write the picture of the run (true maze, believed walls, trajectories) here: .svg or .png.
    #[arg(long, value_name = "FILE")]
    render: Option<PathBuf>,
    /// Write the pose and heading error against the cycle here: .png or .svg.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Write a self-contained HTML page that replays the run here: .html.
    #[arg(long, value_name = "FILE")]
    replay: Option<PathBuf>,
}

impl PictureArgs {
    fn outputs(&self, record: Option<PathBuf>) -> ciberpath::render::Outputs {
        ciberpath::render::Outputs {
            render: self.render.clone(),
            plot: self.plot.clone(),
            replay: self.replay.clone(),
            record,
        }
    }
}

#[derive(Debug, Args)]
struct RenderArgs {
    /// The recording (`run --record FILE` or `serve --record FILE`).
    #[arg(value_name = "RUN.json")]
    recording: PathBuf,
    /// The picture (.svg or .png): another name for --render (give one of the two).
    #[arg(long, value_name = "FILE", conflicts_with = "render")]
    out: Option<PathBuf>,
    #[command(flatten)]
    pictures: PictureArgs,
}

fn render(args: RenderArgs) -> Result<(), CliError> {
    let mut outputs = args.pictures.outputs(None);
    let mut render_flag = "--render";
    if args.out.is_some() {
        outputs.render = args.out;
        render_flag = "--out";
    }
    if !outputs.any() {
        return Err(CliError::Usage(
            "nothing to draw: give --out, --render, --plot or --replay".into(),
        ));
    }
    ciberpath::output::check(&outputs.requested(render_flag), &[args.recording.as_path()])?;
    let rec = ciberpath::render::load(&args.recording)?;
    outputs.write(&rec)
}

/// The assignment's agent command line (`protocol.md` §4.5); `-h` is the host, help is `--help`.
#[derive(Debug, Args)]
struct AgentArgs {
    /// Simulator host.
    #[arg(short = 'h', long, default_value_t = AgentOptions::default().host)]
    host: String,
    /// Grid position = robot id (0: the first free one).
    #[arg(short = 'p', long, default_value_t = AgentOptions::default().position)]
    pos: u32,
    /// Robot name.
    #[arg(short = 'r', long, default_value_t = AgentOptions::default().name)]
    robname: String,
    /// A known lab file (challenge 1).
    #[arg(short = 'm', long, value_name = "LAB.xml")]
    map: Option<PathBuf>,
    /// Start cell R,C in the -m lab (row 0 at the bottom).
    #[arg(short = 's', long, value_name = "R,C", requires = "map",
          value_parser = ciberpath::agent_cmd::parse_cell)]
    start: Option<LabCell>,
    /// Target cell R,C in the -m lab (default: the lab's target outside the start cell).
    #[arg(short = 't', long, value_name = "R,C", requires = "map",
          value_parser = ciberpath::agent_cmd::parse_cell)]
    target: Option<LabCell>,
    /// Challenge: 1 map known (-m), 2 unknown map with GPS, 3 no GPS; with --assignment
    /// rmi2122: 1 the C1 control loop, 2 the C2 mapping, 3 the C3 tour, 4 the C4 map and tour,
    /// 5 the C5 map and tour (no compass: the beacons give the heading).
    #[arg(short = 'c', long, value_enum, value_name = "1|2|3|4|5",
          default_value_t = AgentOptions::default().challenge)]
    challenge: Challenge,
    #[command(flatten)]
    strategy: ciberpath::args::StrategyArg,
    /// Whose challenges -c numbers: the Pathfinder's, or the rmi-2122 assignment's (-c 1..5).
    #[arg(long, value_enum, default_value_t = Assignment::Pathfinder)]
    assignment: Assignment,
    /// Map file (27 × 55), rewritten while running; the path file goes beside it with the
    /// extension .path. A name without extension is a basename: `-f run` writes run.map and
    /// run.path; the default writes map.out and map.path.
    #[arg(short = 'f', long, default_value_os_t = AgentOptions::default().file, value_name = "FILE")]
    file: PathBuf,
    /// Simulator receptionist port.
    #[arg(long, default_value_t = AgentOptions::default().port,
          value_parser = ciberpath::args::at_least(1u16))]
    port: u16,
    /// Write a JSON summary of the run to FILE at the end. Its `cycles` is the simulator's cycle
    /// whose Measures showed EndLed (as `serve --json`'s `end_led_cycle`); `end_cycle` and the
    /// other `*_cycle` fields are the cycles whose Measures the agent answered with that step,
    /// so `end_cycle` is normally `cycles` − 1.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Print help.
    #[arg(long, action = clap::ArgAction::Help)]
    help: Option<bool>,
}

impl AgentArgs {
    fn run(self) -> Result<(), CliError> {
        let options = AgentOptions {
            host: self.host,
            port: self.port,
            position: self.pos,
            name: self.robname,
            map: self.map,
            start: self.start,
            target: self.target,
            challenge: Challenge::of(self.assignment, self.challenge)?,
            explore_order: self.strategy.strategy.into(),
            file: self.file,
            json: self.json,
            ..Default::default()
        };
        let summary = ciberpath::agent_cmd::run(&options)?;
        ciberpath::out::line(&summary.final_line())
    }
}

#[derive(Debug, Args)]
struct RunArgs {
    #[command(flatten)]
    files: FileArgs,
    /// Seed of the simulator's noise generator.
    #[arg(long, default_value_t = SimOptions::default().seed)]
    seed: u32,
    /// Print the outcome as one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Grid position (robot id) to start from.
    #[arg(long, default_value_t = 1, value_parser = ciberpath::args::at_least(1u32))]
    pos: u32,
    #[command(flatten)]
    strategy: ciberpath::args::StrategyArg,
    /// Write the agent's map file (27 × 55) here.
    #[arg(long, value_name = "FILE")]
    map: Option<PathBuf>,
    /// Write the agent's path file (start → token → start) here.
    #[arg(long, value_name = "FILE")]
    path: Option<PathBuf>,
    #[command(flatten)]
    pictures: PictureArgs,
    /// Write the run's recording (for `ciberpath render`) here: .json.
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// Play this rmi-2122 challenge (c1 to c5) instead of the Pathfinder: its scoring
    /// mode and parameters (a --param file is read over them), its official lab when no --lab is
    /// given (in --official-labs DIR, else the shared rmi-2122 folder); at c1 the agent learns
    /// the loop and laps it, at c2 it maps the maze (GPS on) and lights EndLed where the map is
    /// complete, at c3 it finds the targets (GPS on) and proves the shortest closed tour, at c4 it
    /// does both without the GPS, at c5 without the compass either (the beacon sensor instead).
    #[arg(long, value_enum, value_name = "c1..c5")]
    challenge: Option<ciberpath::args::Challenge>,
    /// With --challenge: the rmi-2122 folder of the official labs.
    #[arg(long, value_name = "DIR", requires = "challenge")]
    official_labs: Option<PathBuf>,
    #[command(flatten)]
    link: ciberpath::args::LinkArgs,
}

impl RunArgs {
    /// Every output file asked for, the pictures' and the agent's.
    fn requested<'a>(
        &'a self,
        outputs: &'a ciberpath::render::Outputs,
    ) -> Vec<ciberpath::output::Requested<'a>> {
        let mut requested = outputs.requested("--render");
        for (flag, path) in [("--map", &self.map), ("--path", &self.path)] {
            if let Some(path) = path {
                requested.push(ciberpath::output::Requested {
                    flag,
                    path,
                    extensions: &[],
                });
            }
        }
        requested
    }
}

#[derive(Debug, Args)]
struct FileArgs {
    /// Lab file (the maze). Needs its grid: --grid, or for a lab named X-lab.xml the file
    /// X-grid.xml beside it when it exists. Without --lab and --grid: the built-in default maze
    /// and its grid. The parameter file's Lab= counts like --lab.
    #[arg(long, value_name = "FILE")]
    lab: Option<PathBuf>,
    /// Grid file (the start positions) of the --lab maze; a grid without a lab is refused. The
    /// parameter file's Grid= counts like --grid.
    #[arg(long, value_name = "FILE")]
    grid: Option<PathBuf>,
    /// Parameters file. Without it the original's effective defaults apply, except that `run`
    /// uses the Pathfinder challenge's SimTime of 5000 cycles and `trace` sets every noise to 0.
    #[arg(long, value_name = "FILE")]
    param: Option<PathBuf>,
    #[command(flatten)]
    compat: ciberpath::args::CompatArg,
}

impl FileArgs {
    fn files(&self) -> ScenarioFiles {
        ScenarioFiles {
            lab: self.lab.clone(),
            grid: self.grid.clone(),
            param: self.param.clone(),
            compat: self.compat.compat,
        }
    }
}

#[derive(Debug, Args)]
struct ServeArgs {
    #[command(flatten)]
    files: FileArgs,
    /// Receptionist UDP port (0 picks a free one; the address is printed on stdout).
    #[arg(long, default_value_t = ServeConfig::default().port)]
    port: u16,
    /// Address to bind.
    #[arg(long, default_value_t = ServeConfig::default().bind, value_name = "ADDR")]
    bind: IpAddr,
    /// Seed of the simulator's glibc-compatible generator.
    #[arg(long, default_value_t = SimOptions::default().seed, value_name = "S")]
    seed: u32,
    /// Lock-step: step as soon as every running robot answered (at the latest after CycleTime).
    #[arg(long)]
    sync: bool,
    /// Start the run once N robots have registered (at most the grid's positions).
    #[arg(long, value_name = "N", value_parser = ciberpath::args::at_least(1u32))]
    autostart: Option<u32>,
    /// Exit when the run ends (SimTime reached or every robot finished); without it the server
    /// keeps serving the final state until Ctrl-C.
    #[arg(long)]
    exit_on_finish: bool,
    /// Write the original's log format to FILE (complete when the run ends).
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
    /// Write the per-robot outcome as JSON to FILE when the run ends (or is interrupted).
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Scoring: 0 competitive, 1 control, 2 mapping, 3 planning; at --compat 2026 also the line
    /// challenges 4 line control, 5 line mapping, 6 line planning, 7 line control with 45° lines.
    #[arg(long, value_enum, value_name = "0..7",
          default_value_t = Scoring::from(SimOptions::default().scoring))]
    scoring: Scoring,
    /// Force the GPS on (as the original's --gps).
    #[arg(long)]
    gps: bool,
    /// Force the beacon sensors on (as the original's --beacon).
    #[arg(long)]
    beacon: bool,
    /// Force the compass on (as the original's --compass).
    #[arg(long)]
    compass: bool,
    #[command(flatten)]
    link: ciberpath::args::LinkArgs,
    /// Directory for mapping.out / planning.out (scoring 2, 3, 5 and 6).
    #[arg(long, default_value_os_t = ServeConfig::default().output_dir, value_name = "DIR")]
    output_dir: PathBuf,
    /// Record the first robot's run (any agent) here, for `ciberpath render`: .json.
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// The agent's map file (27 × 55): the recording's belief map, read as the agent rewrites it.
    #[arg(long, value_name = "FILE", requires = "record")]
    agent_map: Option<PathBuf>,
}

/// `trace`'s files: as [`FileArgs`], but without `--param` every noise is 0.
#[derive(Debug, Args)]
struct TraceArgs {
    /// Lab file, with its grid (as for `run`); without --lab and --grid the built-in default maze.
    #[arg(long, value_name = "FILE")]
    lab: Option<PathBuf>,
    /// Grid file of the --lab maze; the robot starts at its position 1.
    #[arg(long, value_name = "FILE")]
    grid: Option<PathBuf>,
    /// Parameters file, noise included (default: the original's defaults with every noise 0).
    #[arg(long, value_name = "FILE")]
    param: Option<PathBuf>,
    /// Motor inputs: one `left right` line per cycle (blank lines and `#` comments skipped).
    #[arg(long, value_name = "FILE")]
    inputs: PathBuf,
    /// Seed given to the generator just before cycle 1.
    #[arg(long, default_value_t = SimOptions::default().seed, value_name = "S")]
    seed: u32,
    #[command(flatten)]
    compat: ciberpath::args::CompatArg,
}

impl TraceArgs {
    fn files(&self) -> ScenarioFiles {
        ScenarioFiles {
            lab: self.lab.clone(),
            grid: self.grid.clone(),
            param: self.param.clone(),
            compat: self.compat.compat,
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            if let Some(message) = rmi2122_refusal(&e, std::env::args()) {
                eprintln!("ciberpath: {message}");
                return ExitCode::from(2);
            }
            e.exit()
        }
    };
    tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .with_ansi(std::io::IsTerminal::is_terminal(&std::io::stderr()))
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_env("CIBERPATH_LOG")
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info")),
        )
        .init();
    let result = match cli.command {
        Command::Serve(args) => serve(args),
        Command::Trace(args) => trace(args),
        Command::Run(args) => run(args),
        Command::Agent(args) => args.run(),
        Command::Gen(args) => ciberpath::gen::main(args),
        Command::Bench(args) => ciberpath::bench::main(*args),
        Command::Render(args) => render(args),
        Command::Score(args) => ciberpath::score::main(args),
    };
    // The one place where an outcome becomes an exit code.
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("ciberpath: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// `run`'s output files checked against its input files, then the scenario loaded.
fn checked_load(
    args: &RunArgs,
    outputs: &ciberpath::render::Outputs,
    files: &ciberpath::scenario::ScenarioFiles,
) -> Result<ciberpath::scenario::Scenario, CliError> {
    let inputs: Vec<&std::path::Path> = [&files.lab, &files.grid, &files.param]
        .into_iter()
        .flatten()
        .map(PathBuf::as_path)
        .collect();
    ciberpath::output::check(&args.requested(outputs), &inputs)?;
    files.load()
}

/// `run --challenge`: C1–C5 in process, the summary (or JSON with `challenge`, C1's
/// `lap_points`, C2's, C4's and C5's `map_score` and `map_score_max`, C3's, C4's and C5's
/// `path_score`, `targets` and `targets_visited`, and the challenge's `success`) printed, then
/// the agent's files written, then the pictures and the recording asked for (the challenge's
/// marks drawn: targets, C1's loop, the planned tour).
fn run_challenge(args: RunArgs, challenge: ciberpath::args::Challenge) -> Result<(), CliError> {
    use ciberpath::args::Challenge as Rmi;
    let outputs = args.pictures.outputs(args.record.clone());
    let mut files = args.files.files();
    if files.lab.is_none() && files.grid.is_none() {
        let dir = ciberpath::challenge::official_dir(args.official_labs.as_deref());
        let (lab, grid) = challenge.official_files(&dir);
        if !lab.is_file() {
            return Err(CliError::Usage(format!(
                "run --challenge {}: the official lab file {} does not exist; name the rmi-2122 folder with --official-labs DIR (or set {}), or give --lab",
                challenge.name(),
                lab.display(),
                ciberpath::challenge::SHARED_ENV
            )));
        }
        (files.lab, files.grid) = (Some(lab), Some(grid));
    }
    let mut scenario = checked_load(&args, &outputs, &files)?;
    scenario.params = match &files.param {
        Some(path) => {
            let text = String::from_utf8_lossy(&ciberpath::error::read_file(path)?).into_owned();
            challenge
                .params()
                .parse_over(&text, &path.display().to_string())?
        }
        None => challenge.params(),
    };
    let config = ciberpath::run::challenge_config(challenge, &scenario)
        .ok_or_else(|| CliError::Internal("a challenge without a configuration".into()))?;
    let (report, rec, scores, success) = if outputs.any() {
        let (report, rec, scores, success) = ciberpath::run::record_challenge_run(
            challenge,
            &scenario,
            args.seed,
            args.pos,
            config,
            args.link.faults(),
        )?;
        (report, Some(rec), scores, success)
    } else {
        let report = ciberpath::run::run_linked(
            &scenario,
            args.seed,
            args.pos,
            config,
            challenge.scoring(),
            args.link.faults(),
            |_| {},
        )?;
        let (scores, success) =
            ciberpath::run::judge_our_run(challenge, &scenario, args.pos, &report);
        (report, None, scores, success)
    };
    // C2 scores the map, C3–C5 the path (and the map), C1 no file.
    let (mapping, planning) = match (challenge, scores) {
        (Rmi::C2, scores) => (scores, None),
        (_, scores) => (None, scores),
    };
    if args.json {
        let mut value =
            serde_json::to_value(&report).map_err(|e| CliError::encoding("the report", e))?;
        if let Some(object) = value.as_object_mut() {
            object.insert("challenge".into(), challenge.name().into());
            match (&mapping, &planning) {
                (Some(scores), _) => {
                    object.insert("map_score".into(), scores.map_score.into());
                    object.insert("map_score_max".into(), scores.map_score_max.into());
                }
                (None, Some(scores)) => {
                    object.insert("map_score".into(), scores.map_score.into());
                    object.insert("map_score_max".into(), scores.map_score_max.into());
                    object.insert("path_score".into(), scores.path_score.into());
                    let targets = scenario.lab.targets.len();
                    object.insert("targets".into(), targets.into());
                    object.insert("targets_visited".into(), report.targets_visited.into());
                    object.insert("all_targets_cycle".into(), report.all_targets_cycle.into());
                }
                (None, None) => {
                    object.insert("lap_points".into(), report.score.into());
                }
            }
            object.insert("success".into(), success.into());
        }
        ciberpath::out::line(&value.to_string())?;
    } else {
        let line = match (&mapping, &planning) {
            (Some(scores), _) => ciberpath::run::c2_summary(&report, scores),
            (None, Some(scores)) => ciberpath::run::planning_summary(challenge, &report, scores),
            (None, None) => ciberpath::run::c1_summary(&report),
        };
        ciberpath::out::line(&line)?;
    }
    for (file, text) in [
        (&args.map, &report.map_text),
        (&args.path, &report.path_text),
    ] {
        if let Some(file) = file {
            ciberpath::error::write_output(file, text.as_bytes())?;
        }
    }
    rec.map_or(Ok(()), |rec| outputs.write(&rec))
        .map_err(|e| match e.exit_code() {
            // As for `run`: after the run, only a failure to write is expected (exit 1).
            1 => e,
            _ => CliError::Internal(e.to_string()),
        })?;
    if success {
        Ok(())
    } else {
        Err(CliError::MissionFailed)
    }
}

/// `agent --assignment rmi2122 -c 4|5` (or another number): clap refuses the number, as for the
/// Pathfinder's `-c 1|2|3`; this says what the rmi-2122 assignment has instead.
fn rmi2122_refusal(error: &clap::Error, args: impl Iterator<Item = String>) -> Option<String> {
    if error.kind() != clap::error::ErrorKind::InvalidValue {
        return None;
    }
    let args: Vec<String> = args.collect();
    let rmi2122 = args
        .windows(2)
        .any(|w| w[0] == "--assignment" && w[1] == "rmi2122")
        || args.iter().any(|a| a == "--assignment=rmi2122");
    let number = args
        .windows(2)
        .find(|w| w[0] == "-c" || w[0] == "--challenge")
        .and_then(|w| w[1].parse::<u32>().ok())?;
    (rmi2122 && args.get(1).is_some_and(|a| a == "agent"))
        .then(|| ciberpath::agent_cmd::rmi2122_not_yet(number))
        .flatten()
}

fn serve(args: ServeArgs) -> Result<(), CliError> {
    let mut scenario = args.files.files().load()?;
    scenario.params.gps |= args.gps;
    scenario.params.beacon_sensor |= args.beacon;
    scenario.params.compass_sensor |= args.compass;
    let options = SimOptions {
        scoring: args.scoring.into(),
        seed: args.seed,
        compat: scenario.compat,
    };
    let config = ServeConfig {
        bind: args.bind,
        port: args.port,
        sync: args.sync,
        autostart: args.autostart.map(|n| n as usize),
        exit_on_finish: args.exit_on_finish,
        log: args.log,
        json: args.json,
        link: args.link.faults(),
        output_dir: args.output_dir,
        record: args.record,
        agent_map: args.agent_map,
        ..ServeConfig::default()
    };
    let lab_source = scenario.lab_source.clone();
    let server = Server::new(scenario, options, config)?;
    stop_on_ctrl_c(server.stop_handle());
    if let Some(addr) = server.local_addr() {
        ciberpath::out::line(&format!(
            "ciberpath serve: listening on {addr} ({lab_source})"
        ))?;
    }
    ciberpath::serve::report::tell(&server.waiting_line());
    server.run()?;
    Ok(())
}

/// Ctrl-C (or SIGTERM, SIGHUP) ends the run cleanly: the server tells each robot's outcome and
/// completes its files. A second Ctrl-C, while that is under way, ends the process at once.
fn stop_on_ctrl_c(stop: ciberpath::serve::StopHandle) {
    let installed = ctrlc::set_handler(move || {
        if !stop.stop() {
            ciberpath::serve::report::tell("ciberpath serve: stopped at once (second Ctrl-C)");
            std::process::exit(1);
        }
    });
    if let Err(e) = installed {
        tracing::warn!("Ctrl-C will end serve without its end-of-run report: {e}");
    }
}

/// The trace lines go to stdout; a reader that goes away (`| head`) ends the trace quietly.
fn trace(args: TraceArgs) -> Result<(), CliError> {
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    ciberpath::trace::run(&args.files(), &args.inputs, args.seed, &mut out)?;
    ciberpath::out::quiet_on_closed_pipe(out.flush())
}

/// `run`: the outputs checked, the mission run, the summary (or JSON) printed, then the files
/// written. Bad input (before the run) is exit 2; a failed mission, or a file that cannot be
/// written after the run, exit 1 ([`CliError::MissionFailed`] once the summary is out).
fn run(args: RunArgs) -> Result<(), CliError> {
    if let Some(challenge) = args.challenge {
        return run_challenge(args, challenge);
    }
    let files = args.files.files();
    let outputs = args.pictures.outputs(args.record.clone());
    let mut scenario = checked_load(&args, &outputs, &files)?;
    if files.param.is_none() {
        scenario.params = ciberpath::scenario::pathfinder_params(scenario.params);
    }
    let mut config = ciberpath_agent::AgentConfig::from_params(&scenario.params);
    config.mission.explore_order = args.strategy.strategy.into();
    let link = args.link.faults();
    let (report, rec) = if outputs.any() {
        let (report, rec) =
            ciberpath::render::record_run_with(&scenario, args.seed, args.pos, config, link)?;
        (report, Some(rec))
    } else {
        let scoring = ciberpath_sim::ScoringMode::Competitive;
        let report = ciberpath::run::run_linked(
            &scenario,
            args.seed,
            args.pos,
            config,
            scoring,
            link,
            |_| {},
        )?;
        (report, None)
    };
    let printed = if args.json {
        serde_json::to_string(&report)
            .map_err(|e| CliError::encoding("the report", e))
            .and_then(|text| ciberpath::out::line(&text))
    } else {
        ciberpath::out::line(&report.summary())
    };
    printed
        .and_then(|()| {
            for (file, text) in [
                (&args.map, &report.map_text),
                (&args.path, &report.path_text),
            ] {
                if let Some(file) = file {
                    ciberpath::error::write_output(file, text.as_bytes())?;
                }
            }
            Ok(())
        })
        .and_then(|()| rec.map_or(Ok(()), |rec| outputs.write(&rec)))
        .map_err(|e| match e.exit_code() {
            // The run is over: the inputs were good, so what went wrong now is a failure while
            // running, and a "bad input" here (the recorded lab) can only be our own bug.
            1 => e,
            _ => CliError::Internal(e.to_string()),
        })?;
    if report.success {
        Ok(())
    } else {
        Err(CliError::MissionFailed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(args: &[&str]) -> Command {
        let mut full = vec!["ciberpath"];
        full.extend_from_slice(args);
        Cli::try_parse_from(full).expect("parses").command
    }

    #[test]
    fn the_agent_flags_default_to_agent_options_default() {
        let Command::Agent(args) = parse(&["agent"]) else {
            panic!("agent")
        };
        let want = AgentOptions::default();
        assert_eq!(args.host, want.host);
        assert_eq!(args.port, want.port);
        assert_eq!(args.pos, want.position);
        assert_eq!(args.robname, want.name);
        assert_eq!(args.challenge, want.challenge);
        assert_eq!(args.file, want.file);
        assert_eq!((args.map, args.start, args.target), (None, None, None));
        assert_eq!(args.json, want.json);
        assert_eq!(
            ciberpath_agent::mission::ExploreOrder::from(args.strategy.strategy),
            want.explore_order
        );
        let Command::Run(run) = parse(&["run"]) else {
            panic!("run")
        };
        assert_eq!(
            ciberpath_agent::mission::ExploreOrder::from(run.strategy.strategy),
            ciberpath_agent::AgentConfig::default()
                .mission
                .explore_order
        );
        let Command::Run(run) = parse(&["run", "--strategy", "expected"]) else {
            panic!("run")
        };
        assert_eq!(run.strategy.strategy, ciberpath::args::Strategy::Expected);
    }

    #[test]
    fn the_serve_flags_default_to_serve_config_and_sim_options_default() {
        let Command::Serve(args) = parse(&["serve"]) else {
            panic!("serve")
        };
        let want = ServeConfig::default();
        assert_eq!(args.bind, want.bind);
        assert_eq!(args.port, want.port);
        assert_eq!(args.sync, want.sync);
        assert_eq!(args.autostart.map(|n| n as usize), want.autostart);
        assert_eq!(args.exit_on_finish, want.exit_on_finish);
        assert_eq!((&args.log, &args.json), (&want.log, &want.json));
        assert_eq!(args.link.faults(), want.link);
        assert_eq!(args.output_dir, want.output_dir);
        let sim = SimOptions::default();
        assert_eq!(args.seed, sim.seed);
        let Command::Run(run) = parse(&["run"]) else {
            panic!("run")
        };
        assert_eq!(run.seed, sim.seed);
        let Command::Trace(trace) = parse(&["trace", "--inputs", "x"]) else {
            panic!("trace")
        };
        assert_eq!(trace.seed, sim.seed);
        assert_eq!(ciberpath_sim::ScoringMode::from(args.scoring), sim.scoring);
    }

    #[test]
    fn enum_flags_are_parsed_by_clap_by_number() {
        let Command::Agent(args) = parse(&["agent", "-c", "1", "-m", "lab.xml", "-s", "3,2"])
        else {
            panic!("agent")
        };
        assert_eq!(args.challenge, Challenge::KnownMap);
        assert_eq!(args.start, Some(LabCell::new(3, 2)));
        let Command::Serve(args) = parse(&["serve", "--scoring", "2"]) else {
            panic!("serve")
        };
        assert_eq!(args.scoring, Scoring::Mapping);
        // `-c 4` and `-c 5` are rmi-2122's C4 and C5: clap takes the number, and the
        // Pathfinder refuses it.
        for flag in ["4", "5"] {
            let Command::Agent(args) = parse(&["agent", "-c", flag]) else {
                panic!("agent")
            };
            assert!(matches!(
                Challenge::of(args.assignment, args.challenge),
                Err(CliError::Usage(m)) if m.contains(&format!("-c {flag}"))
            ));
        }
        for bad in [
            &["agent", "-c", "6"][..],
            &["agent", "-s", "1,1"],
            &["serve", "--scoring", "8"],
        ] {
            let mut full = vec!["ciberpath"];
            full.extend_from_slice(bad);
            assert!(Cli::try_parse_from(full).is_err(), "{bad:?}");
        }
    }
}
