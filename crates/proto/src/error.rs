//! The one error type of this crate.

/// What went wrong while reading CiberRato text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The text is not well-formed XML, or an element or attribute breaks the format.
    #[error("{source_name}:{line}: {message}")]
    Syntax {
        /// File name or message kind ("lab file foo.xml", "Actions datagram").
        source_name: String,
        /// 1-based line.
        line: usize,
        /// What is wrong, naming the element, attribute and value.
        message: String,
    },
}
