//! The binary's error type: library errors with the context of what was being done, and the
//! mapping of outcomes to exit codes in one place.
use std::path::PathBuf;

/// Everything that can stop a `ciberpath` command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A file could not be read or written.
    #[error("{action} {path}: {source}")]
    File {
        /// "cannot read" / "cannot write".
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A lab, grid, parameter or message text is malformed.
    #[error(transparent)]
    Format(#[from] ciberpath_proto::Error),
    /// The simulator refused the configuration.
    #[error("simulator: {0}")]
    Sim(#[from] ciberpath_sim::Error),
    /// A socket could not be bound or used.
    #[error("{action}: {source}")]
    Net {
        /// What was being done, e.g. "cannot bind UDP 127.0.0.1:6000".
        action: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// An address could not be bound for a known reason (in use, not this machine's, needs
    /// privileges): bad input, exit 2. `advice` says what to do.
    #[error("cannot bind UDP {addr}: {source}; {advice}")]
    Bind {
        /// The address.
        addr: std::net::SocketAddr,
        /// The OS error.
        source: std::io::Error,
        /// What to do about it.
        advice: String,
    },
    /// A command-line value is out of range or inconsistent.
    #[error("{0}")]
    Usage(String),
    /// A mission over the network failed: refused, the run ended without EndLed, the simulator
    /// went silent.
    #[error("{0}")]
    Mission(String),
    /// The command ran to its end and printed its outcome, and the outcome is a failure (`run`
    /// whose mission did not succeed): exit 1.
    #[error("the mission failed (the summary says how)")]
    MissionFailed,
    /// A result could not be encoded (JSON, PNG, a picture's SVG): `what` names it.
    #[error("cannot encode {what}: {message}")]
    Encoding {
        /// What was being encoded, e.g. "the recording".
        what: String,
        /// The encoder's error.
        message: String,
    },
    /// Something that cannot happen unless ciberpath has a bug (e.g. the simulator refusing the
    /// in-process agent's actions); the message says what.
    #[error("internal error (a bug in ciberpath): {0}")]
    Internal(String),
    /// Ctrl-C (or SIGTERM) stopped the command; exit code 130, as a shell reports SIGINT.
    #[error("{0}")]
    Interrupted(String),
    /// An input file (e.g. the trace inputs) has a bad line.
    #[error("{path}:{line}: {message}")]
    Input {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

impl CliError {
    /// The process exit code: 2 for bad input (files, flags), 1 for failures while running.
    /// `main` maps every command's error through this, in one place.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Format(_) | CliError::Usage(_) | CliError::Input { .. } => 2,
            CliError::Bind { .. } => 2,
            CliError::File { action, .. } if *action == READ => 2,
            CliError::Sim(_) => 2,
            CliError::File { .. }
            | CliError::Net { .. }
            | CliError::Mission(_)
            | CliError::MissionFailed
            | CliError::Encoding { .. }
            | CliError::Internal(_) => 1,
            CliError::Interrupted(_) => 130,
        }
    }

    /// A [`CliError::Encoding`] of `what` (e.g. "the recording") with the encoder's `error`.
    pub fn encoding(what: impl Into<String>, error: impl std::fmt::Display) -> CliError {
        CliError::Encoding {
            what: what.into(),
            message: error.to_string(),
        }
    }
}

/// The `action` of a [`CliError::File`] for reads.
pub const READ: &str = "cannot read";
/// The `action` of a [`CliError::File`] for writes.
pub const WRITE: &str = "cannot write";

/// Reads a whole file, with the path in the error.
pub fn read_file(path: &std::path::Path) -> Result<Vec<u8>, CliError> {
    std::fs::read(path).map_err(|source| CliError::File {
        action: READ,
        path: path.to_path_buf(),
        source,
    })
}

/// Writes a whole file, with the path in the error.
pub fn write_file(path: &std::path::Path, contents: &[u8]) -> Result<(), CliError> {
    std::fs::write(path, contents).map_err(|source| CliError::File {
        action: WRITE,
        path: path.to_path_buf(),
        source,
    })
}

/// Says on stderr that a file the user asked for was written (`wrote run.svg`): every output file
/// of a command is named this way once, when it is complete.
pub fn announce_written(path: &std::path::Path) {
    eprintln!("wrote {}", path.display());
}

/// [`write_file`], then [`announce_written`]: for a command's final output files (not for files
/// rewritten periodically while running, which are announced once at the end).
pub fn write_output(path: &std::path::Path, contents: &[u8]) -> Result<(), CliError> {
    write_file(path, contents)?;
    announce_written(path);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_is_two_and_failures_while_running_are_one() {
        let io = || std::io::Error::other("x");
        let file = |action| CliError::File {
            action,
            path: PathBuf::from("f"),
            source: io(),
        };
        for e in [file(READ), CliError::Usage("u".into())] {
            assert_eq!(e.exit_code(), 2, "{e}");
        }
        for e in [
            file(WRITE),
            CliError::Mission("m".into()),
            CliError::MissionFailed,
            CliError::encoding("the report", "bad float"),
            CliError::Internal("i".into()),
        ] {
            assert_eq!(e.exit_code(), 1, "{e}");
        }
        assert_eq!(
            CliError::encoding("the report", "bad float").to_string(),
            "cannot encode the report: bad float"
        );
    }
}
