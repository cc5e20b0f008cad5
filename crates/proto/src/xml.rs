//! The XML layer shared by every parser and writer: quick-xml events turned into a checked list
//! of start tags, end tags and text, each start tag with its 1-based line.
//!
//! What it guarantees, as the original's QXmlSimpleReader does (`protocol.md` §1.2 "Encoding"):
//! element and attribute names are case-sensitive; attribute values may be in single or double
//! quotes; end tags match their start tags; attributes are unique within a tag; entity and
//! character references are expanded; a document has exactly one root element, no unclosed
//! element and no text other than white space outside the root. Line ends in text and attribute
//! values are normalised as XML requires (CR LF → LF in text; TAB, CR and LF → space in attribute
//! values). Comments, processing instructions, the XML declaration and a DOCTYPE are skipped; an
//! `encoding=` in the declaration is not honoured (all text is read as UTF-8).
//!
//! Datagrams are first cut at their first NUL byte and decoded as UTF-8 with invalid bytes
//! replaced by U+FFFD ([`datagram_text`]), as the original copies each datagram into a C string
//! and hands it to Qt, which decodes UTF-8.
//!
//! Writers use [`escape_attr`] and [`cdata`] for text that comes from outside.
use std::borrow::Cow;

use quick_xml::events::Event;
use quick_xml::Reader;

use crate::Error;

/// A start tag: name, attributes in document order, and its line.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Element {
    /// The element name.
    pub name: String,
    /// `(name, value)` in document order, values expanded.
    pub attrs: Vec<(String, String)>,
    /// 1-based line of the `<`.
    pub line: usize,
}

impl Element {
    /// The value of an attribute, if present.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| value.as_str())
    }
}

/// One item of a document in order. An empty-element tag gives a `Start` and an `End`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Node {
    /// A start tag.
    Start(Element),
    /// An end tag.
    End,
    /// Character data (text or CDATA) inside the root element.
    Text(String),
}

/// A well-formed document and the name its errors carry.
#[derive(Debug, Clone)]
pub(crate) struct Document {
    /// The source name given to [`parse`].
    pub source_name: String,
    /// Start tags, end tags and text, in document order.
    pub nodes: Vec<Node>,
}

/// An element with its child elements and its own text (direct text children concatenated).
#[derive(Debug, Clone)]
pub(crate) struct Tree<'a> {
    /// The start tag.
    pub element: &'a Element,
    /// Child elements in order.
    pub children: Vec<Tree<'a>>,
    /// The element's direct character data.
    pub text: String,
}

/// The part of a datagram before its first NUL, as text (invalid UTF-8 → U+FFFD).
pub(crate) fn datagram_text(bytes: &[u8]) -> Cow<'_, str> {
    let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    String::from_utf8_lossy(&bytes[..end])
}

/// Deepest element nesting accepted. CiberRato documents nest at most 3 levels; the limit keeps
/// adversarial input from exhausting memory or the stack of recursive walks.
pub(crate) const MAX_DEPTH: usize = 256;

/// Parses and checks a whole document.
pub(crate) fn parse(text: &str, source_name: &str) -> Result<Document, Error> {
    // A byte order mark is skipped here, so the reader's offsets and the line index agree.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let lines = LineIndex::new(text);
    let xml_error = |offset: u64, message: String| Error::Xml {
        source_name: source_name.to_string(),
        line: lines.line_of(offset),
        message,
    };

    let mut reader = Reader::from_str(text);
    let config = reader.config_mut();
    config.trim_text(false);
    config.expand_empty_elements = false;
    config.check_end_names = true;
    config.check_comments = true;
    config.allow_unmatched_ends = false;

    let mut nodes = Vec::new();
    let mut open: Vec<String> = Vec::new();
    let mut seen_root = false;
    loop {
        let offset = reader.buffer_position();
        let event = reader
            .read_event()
            .map_err(|e| xml_error(reader.error_position(), e.to_string()))?;
        let is_empty = matches!(event, Event::Empty(_));
        match event {
            Event::Start(tag) | Event::Empty(tag) => {
                let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
                if open.is_empty() && seen_root {
                    return Err(xml_error(
                        offset,
                        format!("a second root element <{name}> after the first one"),
                    ));
                }
                seen_root = true;
                let mut attrs: Vec<(String, String)> = Vec::new();
                for attr in tag.attributes() {
                    let attr = attr.map_err(|e| {
                        xml_error(offset, format!("in the attributes of <{name}>: {e}"))
                    })?;
                    let key = String::from_utf8_lossy(attr.key.as_ref()).into_owned();
                    let raw = String::from_utf8_lossy(&attr.value);
                    let normalised = normalise_attribute(&raw);
                    let value = quick_xml::escape::unescape(&normalised)
                        .map_err(|e| {
                            xml_error(offset, format!("in <{name} {key}=\"{raw}\">: {e}"))
                        })?
                        .into_owned();
                    attrs.push((key, value));
                }
                nodes.push(Node::Start(Element {
                    name: name.clone(),
                    attrs,
                    line: lines.line_of(offset),
                }));
                if is_empty {
                    nodes.push(Node::End);
                } else if open.len() >= MAX_DEPTH {
                    return Err(xml_error(
                        offset,
                        format!("elements nested deeper than {MAX_DEPTH} levels"),
                    ));
                } else {
                    open.push(name);
                }
            }
            Event::End(tag) => {
                let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
                match open.pop() {
                    Some(expected) if expected == name => nodes.push(Node::End),
                    Some(expected) => {
                        return Err(xml_error(offset, format!("</{name}> closes <{expected}>")))
                    }
                    None => return Err(xml_error(offset, format!("</{name}> closes nothing"))),
                }
            }
            Event::Text(content) => {
                let text = content
                    .unescape()
                    .map_err(|e| xml_error(offset, format!("in character data: {e}")))?;
                push_text(&mut nodes, &open, &text, offset, &xml_error)?;
            }
            Event::CData(content) => {
                let text = content
                    .decode()
                    .map_err(|e| xml_error(offset, format!("in CDATA: {e}")))?;
                push_text(&mut nodes, &open, &text, offset, &xml_error)?;
            }
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
            Event::Eof => break,
        }
    }
    if let Some(name) = open.last() {
        return Err(xml_error(
            text.len() as u64,
            format!("<{name}> is not closed at the end of the text"),
        ));
    }
    if !seen_root {
        return Err(xml_error(text.len() as u64, "no root element".to_string()));
    }
    Ok(Document {
        source_name: source_name.to_string(),
        nodes,
    })
}

/// Character data: kept inside the root (CR LF → LF), an error outside it unless white space.
fn push_text(
    nodes: &mut Vec<Node>,
    open: &[String],
    text: &str,
    offset: u64,
    xml_error: &dyn Fn(u64, String) -> Error,
) -> Result<(), Error> {
    if open.is_empty() {
        if text.chars().all(is_xml_space) {
            return Ok(());
        }
        return Err(xml_error(
            offset,
            format!("text {:?} outside the root element", shorten(text)),
        ));
    }
    let text = text.replace("\r\n", "\n").replace('\r', "\n");
    match nodes.last_mut() {
        Some(Node::Text(previous)) => previous.push_str(&text),
        _ => nodes.push(Node::Text(text)),
    }
    Ok(())
}

fn is_xml_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\r')
}

fn shorten(text: &str) -> String {
    let trimmed = text.trim();
    if trimmed.chars().count() > 20 {
        let head: String = trimmed.chars().take(20).collect();
        format!("{head}…")
    } else {
        trimmed.to_string()
    }
}

/// XML attribute-value normalisation of literal white space (references are expanded later).
fn normalise_attribute(raw: &str) -> Cow<'_, str> {
    if raw.contains(['\t', '\r', '\n']) {
        Cow::Owned(raw.replace("\r\n", " ").replace(['\t', '\r', '\n'], " "))
    } else {
        Cow::Borrowed(raw)
    }
}

impl Document {
    /// The root element with its descendants.
    pub fn tree(&self) -> Tree<'_> {
        let mut stack: Vec<Tree<'_>> = Vec::new();
        let mut root: Option<Tree<'_>> = None;
        for node in &self.nodes {
            match node {
                Node::Start(element) => stack.push(Tree {
                    element,
                    children: Vec::new(),
                    text: String::new(),
                }),
                Node::End => {
                    if let Some(done) = stack.pop() {
                        match stack.last_mut() {
                            Some(parent) => parent.children.push(done),
                            None => root = Some(done),
                        }
                    }
                }
                Node::Text(text) => {
                    if let Some(current) = stack.last_mut() {
                        current.text.push_str(text);
                    }
                }
            }
        }
        // `parse` guarantees exactly one closed root; an empty placeholder is never reached.
        root.unwrap_or_else(|| Tree {
            element: &EMPTY_ELEMENT,
            children: Vec::new(),
            text: String::new(),
        })
    }

    /// The root element's start tag.
    #[cfg(test)]
    pub fn root(&self) -> Option<&Element> {
        self.nodes.iter().find_map(|node| match node {
            Node::Start(element) => Some(element),
            _ => None,
        })
    }

    /// "Element not allowed here".
    pub fn unexpected(&self, element: &Element, expected: &'static str) -> Error {
        Error::UnexpectedElement {
            source_name: self.source_name.clone(),
            line: element.line,
            element: element.name.clone(),
            expected,
        }
    }

    /// "Required attribute absent".
    pub fn missing(&self, element: &Element, attribute: &str) -> Error {
        Error::MissingAttribute {
            source_name: self.source_name.clone(),
            line: element.line,
            element: element.name.clone(),
            attribute: attribute.to_string(),
        }
    }

    /// "Attribute value unusable".
    pub fn invalid(
        &self,
        element: &Element,
        attribute: &str,
        value: &str,
        problem: &'static str,
    ) -> Error {
        Error::InvalidValue {
            source_name: self.source_name.clone(),
            line: element.line,
            element: element.name.clone(),
            attribute: attribute.to_string(),
            value: value.to_string(),
            problem,
        }
    }

    /// A required attribute.
    pub fn required<'e>(&self, element: &'e Element, attribute: &str) -> Result<&'e str, Error> {
        element
            .attr(attribute)
            .ok_or_else(|| self.missing(element, attribute))
    }

    /// An optional finite number; present but not a number is an error.
    pub fn f64_attr(&self, element: &Element, attribute: &str) -> Result<Option<f64>, Error> {
        element
            .attr(attribute)
            .map(|text| {
                number_text(text)
                    .parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        self.invalid(element, attribute, text, "expected a finite number")
                    })
            })
            .transpose()
    }

    /// An optional unsigned 32-bit integer; present but not one is an error.
    pub fn u32_attr(&self, element: &Element, attribute: &str) -> Result<Option<u32>, Error> {
        element
            .attr(attribute)
            .map(|text| {
                number_text(text).parse::<u32>().map_err(|_| {
                    self.invalid(
                        element,
                        attribute,
                        text,
                        "expected a whole number from 0 to 4294967295",
                    )
                })
            })
            .transpose()
    }

    /// An optional signed 32-bit integer; present but not one is an error.
    pub fn i32_attr(&self, element: &Element, attribute: &str) -> Result<Option<i32>, Error> {
        element
            .attr(attribute)
            .map(|text| {
                number_text(text).parse::<i32>().map_err(|_| {
                    self.invalid(
                        element,
                        attribute,
                        text,
                        "expected a whole number from -2147483648 to 2147483647",
                    )
                })
            })
            .transpose()
    }
}

static EMPTY_ELEMENT: Element = Element {
    name: String::new(),
    attrs: Vec::new(),
    line: 1,
};

/// The number part of an attribute: surrounding white space is allowed, as Qt's conversions
/// allow it.
fn number_text(text: &str) -> &str {
    text.trim_matches(is_xml_space)
}

/// `QString::toDouble` as the original reads datagram numbers: the number, or 0.0 when the text
/// is not one. Non-finite results (`inf`, `nan`, overflow) also give 0.0, so no NaN reaches the
/// physics — a deliberate choice documented where it is used.
pub(crate) fn lenient_f64(text: &str) -> f64 {
    number_text(text)
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .unwrap_or(0.0)
}

/// `QString::toUInt` as the original reads datagram ids: the number, or 0 when the text is not a
/// whole number in 0..=4294967295.
pub(crate) fn lenient_u32(text: &str) -> u32 {
    number_text(text).parse::<u32>().unwrap_or(0)
}

/// Escapes text for a double-quoted attribute value. The original writes names raw; escaping
/// changes nothing for names without `&`, `<` or `"`, and keeps the output well-formed for the
/// rest.
pub(crate) fn escape_attr(text: &str) -> Cow<'_, str> {
    if text.contains(['&', '<', '"']) {
        Cow::Owned(
            text.replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('"', "&quot;"),
        )
    } else {
        Cow::Borrowed(text)
    }
}

/// `<![CDATA[text]]>`. A `]]>` inside the text (which would end the section early) is split
/// across two sections, the standard encoding; the original writes it raw and breaks the XML.
pub(crate) fn cdata(text: &str) -> String {
    format!("<![CDATA[{}]]>", text.replace("]]>", "]]]]><![CDATA[>"))
}

/// Maps byte offsets to 1-based line numbers.
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex { starts }
    }

    fn line_of(&self, offset: u64) -> usize {
        let offset = usize::try_from(offset).unwrap_or(usize::MAX);
        self.starts.partition_point(|&start| start <= offset).max(1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn starts(doc: &Document) -> Vec<(String, usize)> {
        doc.nodes
            .iter()
            .filter_map(|n| match n {
                Node::Start(e) => Some((e.name.clone(), e.line)),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn start_tags_carry_their_line() {
        let doc = parse("<a>\n  <b/>\n\n<c x='1'/></a>\n", "t").expect("well-formed");
        assert_eq!(
            starts(&doc),
            vec![("a".into(), 1), ("b".into(), 2), ("c".into(), 4)]
        );
    }

    #[test]
    fn single_and_double_quotes_and_entities() {
        let doc = parse(r#"<a x='1' y="&lt;2&amp;" z='&#65;'/>"#, "t").expect("ok");
        let root = doc.root().expect("root");
        assert_eq!(root.attr("x"), Some("1"));
        assert_eq!(root.attr("y"), Some("<2&"));
        assert_eq!(root.attr("z"), Some("A"));
    }

    #[test]
    fn well_formedness_errors_name_the_line() {
        let cases = [
            ("<a/><b/>", 1, "second root"),
            ("<a>\n</b>", 2, "</b>"),
            ("<a>\n<b>", 2, "not closed"),
            ("", 1, "no root"),
            ("x<a/>", 1, "outside the root"),
            ("<a x='1' x='2'/>", 1, "attributes"),
            ("<a x=1/>", 1, "attributes"),
            ("<a>&bogus;</a>", 1, "character data"),
        ];
        for (text, line, needle) in cases {
            let err = parse(text, "src").expect_err(text);
            assert_eq!(err.line(), line, "{text:?}: {err}");
            assert_eq!(err.source_name(), "src");
            assert!(err.to_string().contains(needle), "{text:?}: {err}");
        }
    }

    #[test]
    fn text_and_cdata_are_joined_and_outside_space_is_fine() {
        let doc = parse("\n <a>x<![CDATA[<y>]]>z</a>\n\n", "t").expect("ok");
        assert_eq!(doc.tree().text, "x<y>z");
    }

    #[test]
    fn a_byte_order_mark_and_crlf_line_ends_are_fine() {
        let doc = parse("\u{feff}<a>\r\n<b/>x\r\ny</a>\r\n", "t").expect("ok");
        assert_eq!(starts(&doc), vec![("a".into(), 1), ("b".into(), 2)]);
        assert_eq!(doc.tree().text, "\nx\ny");
    }

    #[test]
    fn datagram_text_stops_at_the_first_nul() {
        assert_eq!(datagram_text(b"<a/>\0<b/>"), "<a/>");
        assert_eq!(datagram_text(b"<a/>"), "<a/>");
        assert_eq!(datagram_text(b"\xb7"), "\u{fffd}");
    }

    #[test]
    fn lenient_numbers_read_like_qt() {
        assert_eq!(lenient_f64(" 0.1 "), 0.1);
        assert_eq!(lenient_f64("1e-05"), 1e-5);
        assert_eq!(lenient_f64("abc"), 0.0);
        assert_eq!(lenient_f64("1e400"), 0.0);
        assert_eq!(lenient_u32("7"), 7);
        assert_eq!(lenient_u32("-1"), 0);
    }

    #[test]
    fn escaping_for_writers() {
        assert_eq!(escape_attr("a\"<&b"), "a&quot;&lt;&amp;b");
        assert_eq!(escape_attr("plain"), "plain");
        assert_eq!(cdata("a]]>b"), "<![CDATA[a]]]]><![CDATA[>b]]>");
        let doc = parse(&format!("<m>{}</m>", cdata("a]]>b")), "t").expect("ok");
        assert_eq!(doc.tree().text, "a]]>b");
    }
}
