//! The UDP messages between agents, viewers and the simulator (`protocol.md` §1–2).
//!
//! One module per message: [`registration`] (client → receptionist), [`reply`] (the answer),
//! [`measures`] (simulator → robot every step), [`actions`] (robot → simulator), [`view`]
//! (viewer commands and the per-robot view update).
//!
//! **Framing** (`protocol.md` §1.2): the simulator ends every datagram with exactly one NUL after
//! the closing `\n`; [`frame`] adds it. Every parser of an incoming datagram takes the raw bytes,
//! ignores everything from the first NUL on, decodes UTF-8 leniently, and returns an [`Error`]
//! for anything it cannot accept — none of them panics, whatever the bytes.
//!
//! **Encoding**: the original converts every outgoing string with `QString::toLatin1`, so
//! [`frame`] writes Latin-1: characters up to U+00FF are one byte each, any other character
//! becomes `?`. For ASCII text this is identical to UTF-8.
//!
//! [`Error`]: crate::Error
pub mod actions;
pub mod measures;
pub mod registration;
pub mod reply;
pub mod view;

pub use actions::{Actions, MAX_SAY_CHARS};
pub use measures::{
    BeaconReading, BeaconValue, Buttons, GpsReading, HeardMessage, IrReading, Leds, LineReading,
    Measures, ScoreReport, LINE_ELEMENTS,
};
pub use registration::{Registration, RequestedId, RobotBeaconRegistration, RobotRegistration};
pub use reply::{reply_ok, Reply, ReplyParams, REPLY_REFUSED};
pub use view::{RobotState, RobotView, ViewCommand, RESTART};

/// The datagram for `text`: its Latin-1 bytes followed by the single trailing NUL.
///
/// ```
/// assert_eq!(ciberpath_proto::frame("<Start/>"), b"<Start/>\0");
/// ```
pub fn frame(text: &str) -> Vec<u8> {
    let mut bytes = latin1(text);
    bytes.push(0);
    bytes
}

/// `QString::toLatin1`: one byte per character up to U+00FF, `?` for any other character.
pub fn latin1(text: &str) -> Vec<u8> {
    text.chars()
        .map(|c| u8::try_from(u32::from(c)).unwrap_or(b'?'))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_adds_one_nul_and_writes_latin1() {
        assert_eq!(frame("<a/>\n"), b"<a/>\n\0".to_vec());
        assert_eq!(frame("é·€"), vec![0xE9, 0xB7, b'?', 0]);
    }
}
