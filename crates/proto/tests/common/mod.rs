//! Helpers shared by the integration tests: the official files beside the workspace
//! (`../shared/`, never copied into the repository) and the captured datagrams of the golden
//! probe, which are stored as Python `repr` of bytes.
#![allow(dead_code, reason = "each test binary uses a different subset")]

use std::collections::BTreeMap;

/// The bytes of an official file, e.g. `labs/rmi-2122/C1-lab.xml`. A missing file fails the test
/// with the one message of `ciberpath_testdata::Missing` (always: these tests are the claim that
/// the files parse, so they must not pass vacuously).
pub fn shared_bytes(relative: &str) -> Vec<u8> {
    ciberpath_testdata::bytes(relative)
}

/// [`shared_bytes`] as text (lossy UTF-8).
pub fn shared_text(relative: &str) -> String {
    ciberpath_testdata::text(relative)
}

/// Every file name in a shared directory, sorted.
pub fn shared_listing(relative_dir: &str) -> Vec<String> {
    ciberpath_testdata::listing(relative_dir)
}

/// Decodes a Python bytes literal such as `b'<a>\n\x00'` (single or double quotes).
pub fn python_bytes(repr: &str) -> Vec<u8> {
    let repr = repr.trim();
    let body = repr
        .strip_prefix("b'")
        .and_then(|r| r.strip_suffix('\''))
        .or_else(|| repr.strip_prefix("b\"").and_then(|r| r.strip_suffix('"')))
        .unwrap_or_else(|| panic!("not a Python bytes literal: {repr:.40}"));
    let mut out = Vec::with_capacity(body.len());
    let mut chars = body.bytes();
    while let Some(b) = chars.next() {
        if b != b'\\' {
            out.push(b);
            continue;
        }
        match chars.next() {
            Some(b'n') => out.push(b'\n'),
            Some(b't') => out.push(b'\t'),
            Some(b'r') => out.push(b'\r'),
            Some(b'0') => out.push(0),
            Some(b'\\') => out.push(b'\\'),
            Some(b'\'') => out.push(b'\''),
            Some(b'"') => out.push(b'"'),
            Some(b'x') => {
                let hex: Vec<u8> = chars.by_ref().take(2).collect();
                let text = std::str::from_utf8(&hex).expect("ascii hex");
                out.push(u8::from_str_radix(text, 16).expect("two hex digits"));
            }
            other => panic!("unsupported escape \\{other:?} in a Python bytes literal"),
        }
    }
    out
}

/// The captured datagrams of `golden/sim-outputs/probe1-C1-registration-cycle.txt`, by section
/// name (`LAB`, `ROBOT-REPLY`, …); only the sections holding bytes.
pub fn probe() -> BTreeMap<String, Vec<u8>> {
    let text = shared_text("golden/sim-outputs/probe1-C1-registration-cycle.txt");
    let lines: Vec<&str> = text.lines().collect();
    let mut sections = BTreeMap::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(header) = line.strip_prefix("===== ") else {
            continue;
        };
        let name = header.split(' ').next().unwrap_or_default().to_string();
        if let Some(value) = lines
            .get(i + 1)
            .filter(|v| v.starts_with("b'") || v.starts_with("b\""))
        {
            sections.insert(name, python_bytes(value));
        }
    }
    assert!(
        sections.len() > 20,
        "the probe file has {} byte sections",
        sections.len()
    );
    sections
}

/// One probe section; fails with the known names if it is absent.
pub fn probe_section(name: &str) -> Vec<u8> {
    let sections = probe();
    let known: Vec<String> = sections.keys().cloned().collect();
    sections
        .get(name)
        .cloned()
        .unwrap_or_else(|| panic!("no section {name} in the probe; known: {known:?}"))
}

/// Bytes shown readably in assertion messages.
pub fn show(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn python_bytes_decodes_the_escapes_used() {
    assert_eq!(
        python_bytes(r"b'a\n\t\\\'\x00\xb7'"),
        b"a\n\t\\'\0\xb7".to_vec()
    );
    assert_eq!(python_bytes(r#"b"it's""#), b"it's".to_vec());
}
