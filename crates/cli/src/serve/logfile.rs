//! The `--log FILE` writer: the original's log format (`protocol.md` §3.5), opened at the first
//! registration, one `<LogInfo>` per RUNNING step, closed with a last `<LogInfo>` without
//! actions and `</Log>` when the run ends. Text is written in Latin-1, as the original's
//! `toLatin1`.
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use ciberpath_proto::log::{log_header, log_info, LOG_FOOTER};
use ciberpath_proto::{latin1, LogRobot};
use ciberpath_sim::Simulator;

use crate::error::{CliError, WRITE};

/// An open log.
#[derive(Debug)]
pub struct LogFile {
    path: PathBuf,
    out: BufWriter<File>,
}

impl LogFile {
    /// Creates the file and writes the header (`<Log>`, Parameters, Lab, Grid).
    pub fn create(path: &Path, sim: &Simulator) -> Result<LogFile, CliError> {
        let file = File::create(path).map_err(|source| CliError::File {
            action: WRITE,
            path: path.to_path_buf(),
            source,
        })?;
        let mut log = LogFile {
            path: path.to_path_buf(),
            out: BufWriter::new(file),
        };
        let header = log_header(
            &ctime_now(),
            sim.params(),
            sim.lab().beacons.len(),
            sim.lab(),
            sim.grid(),
        );
        log.write(&latin1(&header))?;
        Ok(log)
    }

    /// Writes one `<LogInfo>` block.
    pub fn record(&mut self, time: u32, robots: &[LogRobot]) -> Result<(), CliError> {
        let block = log_info(time, robots);
        self.write(&latin1(&block))
    }

    /// Writes the closing record and `</Log>`, and flushes.
    pub fn finish(mut self, time: u32, robots: &[LogRobot]) -> Result<(), CliError> {
        self.record(time, robots)?;
        self.close()
    }

    /// Writes `</Log>` and flushes (a reset's `closeLog`, without a closing record).
    pub fn close(mut self) -> Result<(), CliError> {
        self.write(LOG_FOOTER.as_bytes())?;
        self.out.flush().map_err(|source| CliError::File {
            action: WRITE,
            path: self.path.clone(),
            source,
        })
    }

    fn write(&mut self, bytes: &[u8]) -> Result<(), CliError> {
        self.out.write_all(bytes).map_err(|source| CliError::File {
            action: WRITE,
            path: self.path.clone(),
            source,
        })
    }
}

/// The current time in C `ctime()` form without the newline, e.g. "Sun Dec 13 07:30:38 2026"
/// (in UTC: the server does not read the time-zone database).
pub fn ctime_now() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    ctime_utc(secs)
}

/// `ctime()` of a Unix time, in UTC.
pub fn ctime_utc(unix_secs: u64) -> String {
    const DAYS: [&str; 7] = ["Thu", "Fri", "Sat", "Sun", "Mon", "Tue", "Wed"];
    const MONTHS: [&str; 12] = [
        "Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec",
    ];
    let days = (unix_secs / 86_400) as i64;
    let rem = unix_secs % 86_400;
    let (h, m, s) = (rem / 3600, rem % 3600 / 60, rem % 60);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{} {} {:2} {:02}:{:02}:{:02} {}",
        DAYS[days.rem_euclid(7) as usize],
        MONTHS[(month - 1) as usize],
        day,
        h,
        m,
        s,
        year
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ctime_matches_c_for_known_instants() {
        // date -u -d @1797147038 → Sun Dec 13 07:30:38 UTC 2026 (the golden log's date).
        assert_eq!(ctime_utc(1_797_147_038), "Sun Dec 13 07:30:38 2026");
        assert_eq!(ctime_utc(0), "Thu Jan  1 00:00:00 1970");
        assert_eq!(ctime_utc(951_782_400), "Tue Feb 29 00:00:00 2000");
    }
}
