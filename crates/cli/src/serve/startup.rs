//! The server's start-up checks: everything that would make a run impossible or lose its output
//! is refused before the receptionist is bound, as bad input (exit code 2), instead of a server
//! that waits for ever or fails at the end of the run.
//!
//! * `--autostart N` with fewer than N grid positions (the run could never start);
//! * `--log` / `--json` / `--record` in a folder that does not exist (or `--record` not `.json`),
//!   `--output-dir` that is not a folder;
//! * `--drop-actions` / `--late-actions` outside 0–1;
//! * a receptionist port that cannot be bound, with what to do (port in use, address not local).
use std::net::SocketAddr;

use super::ServeConfig;
use crate::error::CliError;
use crate::scenario::Scenario;

/// An `--autostart` the grid cannot satisfy would leave the server waiting for ever. (A grid
/// without positions is refused where it is loaded, `scenario::load_grid`.)
pub(super) fn check_grid(scenario: &Scenario, autostart: Option<usize>) -> Result<(), CliError> {
    let grid = scenario.params.grid.as_deref().map_or_else(
        || "the built-in default grid".to_string(),
        |g| format!("grid {g}"),
    );
    let positions = scenario.grid.positions.len();
    match autostart {
        Some(n) if n > positions => Err(CliError::Usage(format!(
            "--autostart {n}: {grid} has only {positions} start position{}, so {n} robots can \
             never register and the run would never start",
            if positions == 1 { "" } else { "s" }
        ))),
        _ => Ok(()),
    }
}

/// The output files' folders must exist before the run, not be found missing at its end.
pub(super) fn check_outputs(config: &ServeConfig) -> Result<(), CliError> {
    for (flag, path) in [("--log", &config.log), ("--json", &config.json)] {
        if let Some(path) = path {
            crate::output::check_file(flag, path)?;
        }
    }
    if let Some(path) = &config.record {
        crate::output::check(
            &[crate::output::Requested {
                flag: "--record",
                path,
                extensions: crate::render::RECORD_EXTENSIONS,
            }],
            &[],
        )?;
    }
    if !config.output_dir.is_dir() {
        return Err(CliError::Usage(format!(
            "--output-dir {}: no such folder",
            config.output_dir.display()
        )));
    }
    Ok(())
}

/// The receptionist's bind error, with what to do about the usual causes.
pub(super) fn explain_bind_error(error: CliError, addr: SocketAddr) -> CliError {
    let CliError::Net { action, source } = error else {
        return error;
    };
    let advice = match source.kind() {
        std::io::ErrorKind::AddrInUse => format!(
            "another simulator or `ciberpath serve` is using port {}: stop it, or choose another \
             port with --port (--port 0 picks a free one)",
            addr.port()
        ),
        std::io::ErrorKind::AddrNotAvailable => format!(
            "{} is not an address of this machine: give --bind one of its addresses (default \
             127.0.0.1)",
            addr.ip()
        ),
        std::io::ErrorKind::PermissionDenied => format!(
            "port {} needs privileges: choose a port above 1023 with --port",
            addr.port()
        ),
        _ => return CliError::Net { action, source },
    };
    CliError::Bind {
        addr,
        source,
        advice,
    }
}

/// A fraction of datagrams (`--drop-actions`, `--late-actions`), worded like the command line's
/// range errors.
pub(super) fn check_fraction(flag: &str, value: f64) -> Result<(), CliError> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(CliError::Usage(format!(
            "{flag} {value}: must be from 0 to 1"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_port_in_use_says_what_to_do() {
        let addr = SocketAddr::from(([127, 0, 0, 1], 6000));
        let in_use = CliError::Net {
            action: "cannot bind UDP 127.0.0.1:6000".into(),
            source: std::io::Error::from(std::io::ErrorKind::AddrInUse),
        };
        let err = explain_bind_error(in_use, addr);
        let text = err.to_string();
        assert!(
            text.contains("`ciberpath serve`") && text.contains("--port"),
            "{text}"
        );
        assert_eq!(err.exit_code(), 2);
        assert!(check_fraction("--drop-actions", 1.5)
            .expect_err("over 1")
            .to_string()
            .contains("must be from 0 to 1"));
    }
}
