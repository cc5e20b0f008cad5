//! The command line of `ciberpath bench` and `bench merge`, and the case list and plan it
//! describes.
use std::path::PathBuf;

use ciberpath_proto::Params;

use super::cases::{self, labs_in, parse_case, Case, CaseSpec};
use super::shard::{self, parse_shard, BenchIdentity, Shard};
use crate::args::{at_least, between, Challenge, Strategy};
use crate::error::{read_file, CliError};
use crate::gen::{self, GenOptions, Heading, MAX_DISTANCE};
use crate::scenario::pathfinder_params;

/// `ciberpath bench`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct BenchArgs {
    /// `merge`.
    #[command(subcommand)]
    pub command: Option<BenchCommand>,
    /// Running cases.
    #[command(flatten)]
    pub run: BenchRunArgs,
}

/// `ciberpath bench` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum BenchCommand {
    /// Combine the shard files of one bench (every shard once) into the JSON of the whole bench.
    Merge(MergeArgs),
    /// Compare two bench results run by run (paired by case and noise seed).
    Compare(crate::compare::CompareArgs),
}

/// `ciberpath bench merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard JSON files written by `bench --shard I/N --json FILE`, every I from 0 to N−1 once.
    #[arg(required = true, value_name = "SHARD.json")]
    pub shards: Vec<PathBuf>,
    /// Write the merged JSON here.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Write the merged runs as CSV here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// Options of `ciberpath bench` (without a subcommand).
#[derive(Debug, clap::Args)]
pub struct BenchRunArgs {
    /// Every NAME-lab.xml of DIR with its NAME-grid.xml.
    #[arg(long, value_name = "DIR")]
    pub labs: Option<PathBuf>,
    /// A case LAB,GRID or LAB,GRID,POS (grid position, default 1); repeatable.
    #[arg(long = "case", value_name = "LAB,GRID[,POS]", value_parser = parse_case)]
    pub cases: Vec<CaseSpec>,
    /// Generate N mazes (as `ciberpath gen --seed S --count N`).
    #[arg(long, value_name = "N", value_parser = at_least(1usize),
          allow_negative_numbers = true)]
    pub generate: Option<usize>,
    /// With --generate: seed of the set (not a noise seed: those are 1..=--seeds) [default: 1].
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// With --generate: fraction of the spanning tree's remaining inner walls removed, for
    /// loops, from 0 (perfect mazes) to 1 [default: 0.1].
    #[arg(long, value_name = "FRACTION", value_parser = between(0.0, 1.0),
          allow_negative_numbers = true)]
    pub loops: Option<f64>,
    /// With --generate: least token–start distance, in cell steps, from 1 to 97 [default: 6].
    #[arg(long, value_name = "CELLS", value_parser = between(1, MAX_DISTANCE),
          allow_negative_numbers = true)]
    pub min_distance: Option<usize>,
    /// With --generate: start heading, random (one of 0, 90, 180, -90 per maze) or one of them
    /// for all [default: random; 0 with --challenge c1 or c5, which have no compass].
    #[arg(long, value_parser = gen::parse_heading, allow_hyphen_values = true)]
    pub heading: Option<Heading>,
    /// Parameters file (default: the effective defaults with SimTime 5000); its Lab= and Grid=
    /// are not used, every case names its own.
    #[arg(long, value_name = "FILE")]
    pub param: Option<PathBuf>,
    /// `--compat`.
    #[command(flatten)]
    pub compat: crate::args::CompatArg,
    /// `--strategy` (our agent only).
    #[command(flatten)]
    pub strategy: crate::args::StrategyArg,
    /// `--drop-actions`, `--late-actions`, `--fault-seed`: a lossy link, in process and over UDP.
    #[command(flatten)]
    pub link: crate::args::LinkArgs,
    /// Noise seeds per case (1..=K).
    #[arg(long, value_name = "K", default_value_t = 3, value_parser = at_least(1u32),
          allow_negative_numbers = true)]
    pub seeds: u32,
    /// Threads (default: one per core).
    #[arg(long, value_name = "N", value_parser = at_least(1usize),
          allow_negative_numbers = true)]
    pub jobs: Option<usize>,
    /// Write {"bench": ..., "shard": ..., "runs": [...], "summary": {...}} here.
    #[arg(long, value_name = "FILE")]
    pub json: Option<PathBuf>,
    /// Write one CSV line per run here.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Run only the cases whose index is I modulo N (0 ≤ I < N); the JSON records it for
    /// `bench merge`.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    pub shard: Option<Shard>,
    /// Keep every run's recording (as `run --record` writes it, for `ciberpath render`) as
    /// DIR/CASE/seed-S.json.
    #[arg(long, value_name = "DIR")]
    pub record_dir: Option<PathBuf>,
    /// With --record-dir: draw the K worst runs (failed first, then the highest ratio) there,
    /// as DIR/CASE/seed-S.svg and .html.
    #[arg(long, value_name = "K", value_parser = at_least(1usize),
          allow_negative_numbers = true, requires = "record_dir")]
    pub worst: Option<usize>,
    /// The external agent (`--agent` and its options).
    #[command(flatten)]
    pub external: crate::external::ExternalArgs,
    /// Play this rmi-2122 challenge (with --agent CMD; without it our agent plays c1 only): its
    /// scoring mode, sensors and noise
    /// (SimTime 5000; a --param file is read over them); without --labs, --case or --generate
    /// its official lab; --generate N makes `gen --challenge` labs.
    #[arg(long, value_name = "c1..c5")]
    pub challenge: Option<Challenge>,
    /// With --challenge: the rmi-2122 folder of the official labs (Cn-lab.xml, Cn-grid.xml)
    /// [default: $CIBERPATH_SHARED/labs/rmi-2122, else ../shared/labs/rmi-2122].
    #[arg(long, value_name = "DIR", requires = "challenge")]
    pub official_labs: Option<PathBuf>,
    /// Seconds between two progress lines when stderr is not a terminal.
    #[arg(long, value_name = "SECONDS", hide = true, default_value_t = 5.0,
          value_parser = between(0.01, 86_400.0))]
    pub progress_every: f64,
}

impl BenchRunArgs {
    /// The `--generate` options; the maze flags without `--generate` are refused (they would
    /// change nothing).
    fn generation(&self) -> Result<Option<GenOptions>, CliError> {
        let Some(count) = self.generate else {
            let given = [
                ("--seed", self.seed.is_some()),
                ("--loops", self.loops.is_some()),
                ("--min-distance", self.min_distance.is_some()),
                ("--heading", self.heading.is_some()),
            ];
            if let Some((flag, _)) = given.iter().find(|(_, given)| *given) {
                return Err(CliError::Usage(format!(
                    "{flag} describes the mazes of --generate N, and no --generate was given (the noise seeds are 1..=--seeds)"
                )));
            }
            return Ok(None);
        };
        let defaults = GenOptions::default();
        Ok(Some(GenOptions {
            seed: self.seed.unwrap_or(defaults.seed),
            count,
            loops: self.loops.unwrap_or(defaults.loops),
            min_distance: self.min_distance.unwrap_or(defaults.min_distance),
            heading: self.heading.unwrap_or(gen::default_heading(self.challenge)),
        }))
    }

    /// The case list (unloaded), in case-index order.
    pub fn specs(&self) -> Result<Vec<CaseSpec>, CliError> {
        let generation = self.generation()?;
        if let Some(challenge) = self.challenge {
            gen::refuse_loop_flags(challenge, self.loops, self.min_distance)?;
        }
        let mut specs = Vec::new();
        if let Some(dir) = &self.labs {
            specs.extend(labs_in(dir)?);
        }
        specs.extend(self.cases.iter().cloned());
        match (generation, self.challenge) {
            (Some(options), None) => {
                let mazes = gen::generate(&options)?;
                specs.extend(mazes.into_iter().map(CaseSpec::Generated));
            }
            (Some(options), Some(challenge)) => {
                let labs = gen::generate_challenge(challenge, &options)?;
                specs.extend(labs.into_iter().map(CaseSpec::GeneratedChallenge));
            }
            (None, _) => {}
        }
        if let (true, Some(challenge)) = (specs.is_empty(), self.challenge) {
            specs.push(self.official_case(challenge)?);
        }
        if specs.is_empty() {
            return Err(CliError::Usage(
                "nothing to run: give --labs DIR, --case LAB,GRID or --generate N".into(),
            ));
        }
        Ok(specs)
    }

    /// The official lab of `challenge` as a case named `Cn`, from `--official-labs`
    /// ([`crate::challenge::official_dir`]); missing files are bad input.
    fn official_case(&self, challenge: Challenge) -> Result<CaseSpec, CliError> {
        let dir = crate::challenge::official_dir(self.official_labs.as_deref());
        let (lab, grid) = challenge.official_files(&dir);
        if let Some(missing) = [&lab, &grid].into_iter().find(|f| !f.is_file()) {
            return Err(CliError::Usage(format!(
                "--challenge {}: the official lab file {} does not exist; name the rmi-2122 folder of the CiberRato labs with --official-labs DIR (or set {}), or give --labs, --case or --generate",
                challenge.name(),
                missing.display(),
                crate::challenge::SHARED_ENV
            )));
        }
        Ok(CaseSpec::Files {
            name: challenge.official_stem().to_string(),
            lab,
            grid,
            position: 1,
        })
    }

    /// Loads and checks every case, keeps this shard's, and records the bench's identity.
    pub fn plan(&self) -> Result<Plan, CliError> {
        let param_bytes = self.param.as_deref().map(read_file).transpose()?;
        let base = match self.challenge {
            Some(challenge) => challenge.params(),
            None => Params::default(),
        };
        let params = match (&self.param, &param_bytes) {
            (Some(path), Some(bytes)) => {
                base.parse_over(&String::from_utf8_lossy(bytes), &path.display().to_string())?
            }
            _ if self.challenge.is_some() => base,
            _ => pathfinder_params(base),
        };
        let specs = self.specs()?;
        let mut cases = specs
            .iter()
            .enumerate()
            .map(|(i, spec)| spec.load_for(i, &params, self.compat.compat, self.challenge))
            .collect::<Result<Vec<Case>, CliError>>()?;
        let link = self.link.faults();
        let identity = BenchIdentity {
            cases: specs.len(),
            case_list: cases::case_list_digest(&specs)?,
            param: param_bytes.map(|b| shard::Digest::default().field(&b).text()),
            seeds: self.seeds,
            agent: self.external.agent.clone(),
            compat: self.compat.compat.year().to_string(),
            challenge: self.challenge.map(|c| c.name().to_string()),
            strategy: match (&self.external.agent, self.strategy.strategy) {
                (None, Strategy::Seed) | (Some(_), _) => None,
                (None, strategy) => Some(strategy.name().to_string()),
            },
            link: link.any().then(|| {
                format!(
                    "--drop-actions {} --late-actions {} --fault-seed {}",
                    link.drop_actions, link.late_actions, link.fault_seed
                )
            }),
        };
        if let Some(shard) = self.shard {
            cases.retain(|case| shard.holds(case.index));
        }
        Ok(Plan {
            cases,
            all_cases: specs.len(),
            identity,
            shard: self.shard,
        })
    }
}

/// A bench ready to run: this shard's cases, checked, and what the report records.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The cases of this shard (all of them without `--shard`).
    pub cases: Vec<Case>,
    /// The number of cases of the whole bench.
    pub all_cases: usize,
    /// The whole bench.
    pub identity: BenchIdentity,
    /// `--shard`.
    pub shard: Option<Shard>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Args as _;

    #[test]
    fn the_identity_records_a_strategy_other_than_the_seeds() {
        use clap::FromArgMatches as _;
        let identity = |args: &[&str]| {
            let command = BenchRunArgs::augment_args(clap::Command::new("bench"));
            let matches = command
                .try_get_matches_from(args)
                .expect("bench flags parse");
            let args = BenchRunArgs::from_arg_matches(&matches).expect("bench args");
            args.plan().expect("a plan").identity
        };
        let seed = identity(&["bench", "--generate", "1"]);
        assert_eq!(seed.strategy, None, "the seed's strategy reads as before");
        let expected = identity(&["bench", "--generate", "1", "--strategy", "expected"]);
        assert_eq!(expected.strategy.as_deref(), Some("expected"));
        assert_eq!(
            seed.difference(&expected).as_deref(),
            Some("the seed's strategy against --strategy expected")
        );
    }

    #[test]
    fn the_maze_flags_document_the_generator_defaults() {
        let command = BenchRunArgs::augment_args(clap::Command::new("bench"));
        let help = |id: &str| {
            command
                .get_arguments()
                .find(|a| a.get_id() == id)
                .and_then(|a| a.get_help())
                .map(|h| h.to_string())
                .unwrap_or_default()
        };
        let defaults = GenOptions::default();
        assert!(help("seed").contains(&format!("[default: {}]", defaults.seed)));
        assert!(help("loops").contains(&format!("[default: {}]", defaults.loops)));
        assert!(help("min_distance").contains(&format!("[default: {}]", defaults.min_distance)));
        assert_eq!(defaults.heading, Heading::Random);
        assert!(help("heading").contains("[default: random; 0 with --challenge c1 or c5"));
    }
}
