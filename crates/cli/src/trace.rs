//! `ciberpath trace`: one robot from grid position 1 driven by a file of motor inputs, one line
//! per cycle in the format of the golden traces (`../shared/golden/README.md`).
//!
//! Without `--param` every noise is 0 (the other parameters keep their defaults).
//!
//! The lines stream into any [`Write`]: a reader that goes away (`ciberpath trace … | head`) ends
//! the trace quietly ([`crate::out::is_closed_pipe`]), and inputs beyond the time limit (SimTime)
//! are said to be unused on stderr rather than dropped in silence.
use std::io::Write;
use std::path::Path;

use crate::error::{read_file, CliError};
use crate::out::is_closed_pipe;
use crate::scenario::ScenarioFiles;

/// Reads an inputs file: one `left right` pair per line. Blank lines and lines starting with
/// `#` are skipped.
pub fn read_inputs(path: &Path) -> Result<Vec<(f64, f64)>, CliError> {
    let bytes = read_file(path)?;
    let text = String::from_utf8_lossy(&bytes);
    parse_inputs(&text).map_err(|(line, message)| CliError::Input {
        path: path.to_path_buf(),
        line,
        message,
    })
}

/// Parses the inputs text; errors give the 1-based line and what is wrong.
pub fn parse_inputs(text: &str) -> Result<Vec<(f64, f64)>, (usize, String)> {
    let mut inputs = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let line_no = index + 1;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = trimmed.split_whitespace().collect();
        if fields.len() != 2 {
            return Err((
                line_no,
                format!("expected two numbers `left right`, found {:?}", trimmed),
            ));
        }
        let number = |s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| (line_no, format!("{s:?} is not a finite number")))
        };
        inputs.push((number(fields[0])?, number(fields[1])?));
    }
    Ok(inputs)
}

/// Runs the trace and writes its lines to `out`; returns how many were written. A closed pipe
/// ends it early, quietly (`Ok`).
pub fn run(
    files: &ScenarioFiles,
    inputs_path: &Path,
    seed: u32,
    out: &mut impl Write,
) -> Result<usize, CliError> {
    let scenario = files.load()?;
    let params = if files.param.is_some() {
        scenario.params
    } else {
        ciberpath_sim::noiseless(scenario.params)
    };
    let sim_time = params.sim_time;
    let inputs = read_inputs(inputs_path)?;
    let mut counted = LineCounter { out, lines: 0 };
    match ciberpath_sim::run_trace(
        scenario.lab,
        scenario.grid,
        params,
        &inputs,
        seed,
        scenario.compat,
        &mut counted,
    ) {
        Err(ciberpath_sim::Error::Io(e)) if is_closed_pipe(&e) => return Ok(counted.lines),
        result => result?,
    }
    let lines = counted.lines;
    if lines < inputs.len() {
        eprintln!(
            "ciberpath trace: the run ended at SimTime {sim_time}: {} of the {} input lines of {} \
             were not used",
            inputs.len() - lines,
            inputs.len(),
            inputs_path.display()
        );
    }
    Ok(lines)
}

/// Counts the lines that go through it.
struct LineCounter<'a, W: Write> {
    out: &'a mut W,
    lines: usize,
}

impl<W: Write> Write for LineCounter<'_, W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.out.write(buf)?;
        self.lines += buf
            .get(..n)
            .unwrap_or(buf)
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_parse_and_bad_lines_are_located() {
        assert_eq!(
            parse_inputs("0.1 0.1\n\n# comment\n-0.05\t0.05\n"),
            Ok(vec![(0.1, 0.1), (-0.05, 0.05)])
        );
        let err = parse_inputs("0.1 0.1\n0.1\n").expect_err("one number");
        assert_eq!(err.0, 2);
        let err = parse_inputs("0.1 x\n").expect_err("not a number");
        assert_eq!(err.0, 1);
        assert!(err.1.contains("\"x\""), "{}", err.1);
        assert!(parse_inputs("nan 0\n").is_err());
    }
}
