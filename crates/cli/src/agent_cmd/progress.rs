//! The agent's progress for a person watching a terminal: one line on stderr, updated in place,
//! with the cycle, the mission state in words and how much of the maze is known; cleared before
//! the final line. The line is redrawn at most 20 times a second, but the first cycle of each new
//! mission state is always drawn, so a short run still shows every state it went through. When
//! stderr is not a terminal (a log file, a pipe, a test) nothing is drawn.
use std::io::IsTerminal;

use ciberpath_agent::map::GridMap;
use ciberpath_agent::mission::State;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The line in place, or nothing when stderr is not a terminal.
#[derive(Debug)]
pub(super) struct Progress {
    bar: Option<ProgressBar>,
    sim_time: u32,
    /// The state last shown, to draw a change at once.
    shown: Option<State>,
}

impl Progress {
    /// A progress line if stderr is a terminal; `sim_time` is the run's time limit (SimTime).
    pub(super) fn on_terminal(sim_time: u32) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template("{spinner} {msg}") {
                bar.set_style(style);
            }
            bar
        });
        Progress {
            bar,
            sim_time,
            shown: None,
        }
    }

    /// Shows the state after the Measures of cycle `time`.
    pub(super) fn update(&mut self, time: u32, state: State, map: &GridMap) {
        if let Some(bar) = &self.bar {
            bar.set_message(progress_text(time, self.sim_time, state, map));
            if self.shown.replace(state) == Some(state) {
                bar.tick();
            } else {
                bar.force_draw();
            }
        }
    }

    /// Removes the line (before the final line is printed).
    pub(super) fn clear(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// An error that ends the run early leaves no half line behind.
impl Drop for Progress {
    fn drop(&mut self) {
        self.clear();
    }
}

/// `cycle 523 of 5000, exploring, 34 cells known (21 visited)`.
pub(super) fn progress_text(time: u32, sim_time: u32, state: State, map: &GridMap) -> String {
    let known = map.cells().filter(|&c| map.is_known_free(c)).count();
    let visited = map.cells().filter(|&c| map.is_visited(c)).count();
    let cells = if known == 1 { "cell" } else { "cells" };
    format!(
        "ciberpath agent: cycle {time} of {sim_time}, {}, {known} {cells} known ({visited} visited)",
        state_words(state)
    )
}

/// The mission state as a person reads it.
pub fn state_words(state: State) -> &'static str {
    match state {
        State::Exploring => "exploring, looking for the token",
        State::ExploringAfterToken => "token found, exploring to prove the shortest way home",
        State::ReturningToToken => "shortest way proven, going back to the token",
        State::ReturningHome => "returning home along the proven path",
        State::Done => "home, EndLed on",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_gives_cycle_state_and_cells_known() {
        let map = GridMap::new();
        assert_eq!(
            progress_text(12, 5000, State::Exploring, &map),
            "ciberpath agent: cycle 12 of 5000, exploring, looking for the token, 1 cell known \
             (1 visited)"
        );
        assert!(progress_text(900, 5000, State::ReturningHome, &map).contains("returning home"));
    }
}
