//! The one error type of this crate: what is wrong, and where (`STYLE.md` habit 4).
//!
//! Every variant names the source ("lab file C1-lab.xml", "Actions datagram", …) and the 1-based
//! line; the element, attribute and value variants also carry those names and the offending text,
//! so a caller can print one line that points at the problem.

/// What went wrong while reading CiberRato text.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The text is not well-formed XML (or is empty, or has more than one root element).
    #[error("{source_name}:{line}: not well-formed XML: {message}")]
    Xml {
        /// File name or message kind ("lab file foo.xml", "Actions datagram").
        source_name: String,
        /// 1-based line.
        line: usize,
        /// What the XML reader found.
        message: String,
    },
    /// An element that the format does not allow at that place (or at all).
    #[error("{source_name}:{line}: unexpected element <{element}>: {expected}")]
    UnexpectedElement {
        /// File name or message kind.
        source_name: String,
        /// 1-based line of the element's start tag.
        line: usize,
        /// The element's name.
        element: String,
        /// What the format expects instead.
        expected: &'static str,
    },
    /// A required attribute is absent.
    #[error("{source_name}:{line}: <{element}> has no {attribute} attribute")]
    MissingAttribute {
        /// File name or message kind.
        source_name: String,
        /// 1-based line of the element's start tag.
        line: usize,
        /// The element's name.
        element: String,
        /// The attribute that is required.
        attribute: String,
    },
    /// An attribute value that cannot be used.
    #[error("{source_name}:{line}: <{element} {attribute}=\"{value}\">: {problem}")]
    InvalidValue {
        /// File name or message kind.
        source_name: String,
        /// 1-based line of the element's start tag.
        line: usize,
        /// The element's name.
        element: String,
        /// The attribute's name.
        attribute: String,
        /// The value as written (after entity expansion).
        value: String,
        /// What is wrong with it ("expected a finite number", …).
        problem: &'static str,
    },
}

impl Error {
    /// The source named when parsing started.
    pub fn source_name(&self) -> &str {
        match self {
            Error::Xml { source_name, .. }
            | Error::UnexpectedElement { source_name, .. }
            | Error::MissingAttribute { source_name, .. }
            | Error::InvalidValue { source_name, .. } => source_name,
        }
    }

    /// The 1-based line the error points at.
    pub fn line(&self) -> usize {
        match self {
            Error::Xml { line, .. }
            | Error::UnexpectedElement { line, .. }
            | Error::MissingAttribute { line, .. }
            | Error::InvalidValue { line, .. } => *line,
        }
    }
}
