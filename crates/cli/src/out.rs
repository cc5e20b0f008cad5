//! Standard output for the commands' results, where a closed pipe is the reader saying "enough"
//! (`ciberpath trace … | head`), not an error: the output stops quietly instead of the panic
//! `println!` gives. Any other write error is a [`CliError::File`] on `<stdout>`.
use std::io::{self, Write};
use std::path::PathBuf;

use crate::error::{CliError, WRITE};

/// Writes `text` and a newline to stdout and flushes it. A closed pipe is `Ok`.
pub fn line(text: &str) -> Result<(), CliError> {
    let mut stdout = io::stdout().lock();
    quiet_on_closed_pipe(writeln!(stdout, "{text}").and_then(|()| stdout.flush()))
}

/// Writes `text` as it is (no newline added) to stdout and flushes it. A closed pipe is `Ok`.
pub fn text(text: &str) -> Result<(), CliError> {
    let mut stdout = io::stdout().lock();
    quiet_on_closed_pipe(
        stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush()),
    )
}

/// The result of a write to stdout: a closed pipe (`BrokenPipe`) is `Ok`, anything else a
/// [`CliError::File`] naming `<stdout>`. For commands that stream into their own writer.
pub fn quiet_on_closed_pipe(result: io::Result<()>) -> Result<(), CliError> {
    match result {
        Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(()),
        Err(source) => Err(CliError::File {
            action: WRITE,
            path: PathBuf::from("<stdout>"),
            source,
        }),
        Ok(()) => Ok(()),
    }
}

/// True when `error` is a write to stdout that failed because the reader went away: a streaming
/// command stops there and exits quietly.
pub fn is_closed_pipe(error: &io::Error) -> bool {
    error.kind() == io::ErrorKind::BrokenPipe
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_pipe_is_quiet_and_other_errors_name_stdout() {
        let closed = io::Error::new(io::ErrorKind::BrokenPipe, "closed");
        assert!(is_closed_pipe(&closed));
        assert!(quiet_on_closed_pipe(Err(closed)).is_ok());
        let full = io::Error::new(io::ErrorKind::StorageFull, "full");
        let err = quiet_on_closed_pipe(Err(full)).expect_err("not quiet");
        assert!(err.to_string().contains("<stdout>"), "{err}");
        assert_eq!(err.exit_code(), 1);
    }
}
