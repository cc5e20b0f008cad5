//! Small helpers over quick-xml shared by the parsers: events with line numbers.
