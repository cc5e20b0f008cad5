//! No parser panics, whatever the bytes (`STYLE.md` habit 5): arbitrary bytes, soups of XML
//! tokens, and valid messages and files with random mutations go through every parser. Whatever a
//! parser accepts, its writer turns into text the parser accepts again (and, for actions and
//! viewer commands, into the same value).
mod common;

use ciberpath_proto::{
    Actions, Grid, Lab, Measures, Params, Registration, Reply, RobotView, ViewCommand,
};
use common::{probe, shared_bytes};
use proptest::prelude::*;

/// Every parser of the crate on the same input; errors must also display.
fn every_parser(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    let shown = |e: ciberpath_proto::Error| {
        let message = e.to_string();
        assert!(message.contains(e.source_name()), "{message}");
        assert!(e.line() >= 1);
    };
    match Registration::parse(bytes) {
        Ok(reg) => {
            Registration::parse(reg.to_xml().as_bytes())
                .unwrap_or_else(|e| panic!("rewritten registration {:?}: {e}", reg.to_xml()));
        }
        Err(e) => shown(e),
    }
    match Actions::parse(bytes) {
        Ok(actions) => assert_eq!(
            Actions::parse(actions.to_xml().as_bytes()),
            Ok(actions.clone()),
            "rewritten {:?}",
            actions.to_xml()
        ),
        Err(e) => shown(e),
    }
    match ViewCommand::parse(bytes) {
        Ok(command) => assert_eq!(ViewCommand::parse(command.to_xml().as_bytes()), Ok(command)),
        Err(e) => shown(e),
    }
    match Measures::parse(bytes) {
        Ok(m) => {
            Measures::parse(m.to_xml().as_bytes())
                .unwrap_or_else(|e| panic!("rewritten measures {:?}: {e}", m.to_xml()));
        }
        Err(e) => shown(e),
    }
    match Reply::parse(bytes) {
        Ok(_) => {}
        Err(e) => shown(e),
    }
    match RobotView::parse(bytes) {
        Ok(view) => {
            RobotView::parse(view.to_xml().as_bytes())
                .unwrap_or_else(|e| panic!("rewritten view {:?}: {e}", view.to_xml()));
        }
        Err(e) => shown(e),
    }
    match Lab::parse_bytes_with_warnings(bytes, "fuzz lab") {
        Ok((lab, warnings)) => {
            for w in warnings {
                assert!(w.to_string().starts_with("fuzz lab:"));
            }
            Lab::parse(&lab.to_xml(), "dump")
                .unwrap_or_else(|e| panic!("rewritten lab {:?}: {e}", lab.to_xml()));
        }
        Err(e) => shown(e),
    }
    if let Ok(lab) = Lab::from_datagram(bytes) {
        Lab::parse(&lab.to_xml(), "dump").expect("rewritten lab datagram");
    }
    if let Ok(grid) = Grid::from_datagram(bytes) {
        Grid::parse(&grid.to_xml(), "dump").expect("rewritten grid");
    }
    match Grid::parse(&text, "fuzz grid") {
        Ok(grid) => {
            Grid::parse(&grid.to_xml(), "dump").expect("rewritten grid");
        }
        Err(e) => shown(e),
    }
    match Params::default().parse_over(&text, "fuzz params") {
        Ok(params) => {
            Params::default()
                .parse_over(&params.to_xml(3), "dump")
                .unwrap_or_else(|e| panic!("rewritten params {:?}: {e}", params.to_xml(3)));
        }
        Err(e) => shown(e),
    }
}

/// Valid inputs to mutate: every captured datagram, sample messages, and the C1 files.
fn seeds() -> Vec<Vec<u8>> {
    let mut seeds: Vec<Vec<u8>> = probe().into_values().collect();
    for text in [
        "<Actions LeftMotor=\"0.1\" RightMotor=\"-0.05\" EndLed=\"On\" ReturningLed=\"Off\" \
         VisitingLed=\"On\"><SensorRequests IRSensor0=\"Yes\" Compass=\"Yes\"/>\
         <Say><![CDATA[hello]]></Say></Actions>\n",
        "<Actions> <SensorRequests Ground=\"Yes\" /> </Actions>\n",
        "<Robot Id=\"2\" Removed=\"Yes\"/>",
        "<Start/>",
        "<LabReq/>",
        "<View/>\n",
        "<RobotBeacon Name=\"b\" Id=\"0\" Height=\"2\"/>",
        "<Reply Status=\"Refused\"></Reply>\n",
    ] {
        seeds.push(text.as_bytes().to_vec());
    }
    for file in [
        "labs/rmi-2122/C1-lab.xml",
        "labs/rmi-2122/C1-grid.xml",
        "labs/rmi-2122/C1-config.xml",
        "labs/pathfinder/pathFinderDefault_lab.xml",
    ] {
        seeds.push(shared_bytes(file));
    }
    seeds
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(512)
}

#[derive(Debug, Clone)]
enum Mutation {
    Set(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    Duplicate(usize, usize),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let token = prop::sample::select(vec![
        &b"<"[..],
        b">",
        b"/>",
        b"</",
        b"=",
        b"\"",
        b"'",
        b" ",
        b"\0",
        b"&",
        b"&amp;",
        b"&#0;",
        b"<![CDATA[",
        b"]]>",
        b"<!--",
        b"-->",
        b"<?xml version='1.0'?>",
        b"Actions",
        b"Say",
        b"Robot",
        b"Lab",
        b"Wall",
        b"Corner",
        b"Row",
        b"Pattern=\"--+  |\"",
        b"X=\"1e308\"",
        b"Id=\"4294967296\"",
        b"NotVisible",
        b"-",
        b"|",
        b"\xb7",
        b"\xff",
        b"\xc3\xa9",
    ]);
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Set(i, b)),
        (any::<usize>(), token).prop_map(|(i, t)| Mutation::Insert(i, t.to_vec())),
        (any::<usize>(), 1usize..40).prop_map(|(i, n)| Mutation::Delete(i, n)),
        (any::<usize>(), 1usize..40).prop_map(|(i, n)| Mutation::Duplicate(i, n)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let len = bytes.len();
        let at = |i: usize| if len == 0 { 0 } else { i % (len + 1) };
        match m {
            Mutation::Set(i, b) => {
                if len > 0 {
                    bytes[i % len] = *b;
                }
            }
            Mutation::Insert(i, t) => {
                let at = at(*i);
                bytes.splice(at..at, t.iter().copied());
            }
            Mutation::Delete(i, n) => {
                let start = at(*i);
                let end = (start + n).min(len);
                bytes.drain(start..end);
            }
            Mutation::Duplicate(i, n) => {
                let start = at(*i);
                let end = (start + n).min(len);
                let copy: Vec<u8> = bytes[start..end].to_vec();
                bytes.splice(end..end, copy);
            }
            Mutation::Truncate(i) => bytes.truncate(at(*i)),
        }
    }
    bytes
}

proptest! {
    // 512 cases by default; PROPTEST_CASES=… for a longer run.
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn arbitrary_bytes(bytes in prop::collection::vec(any::<u8>(), 0..1500)) {
        every_parser(&bytes);
    }

    #[test]
    fn xml_token_soup(tokens in prop::collection::vec(prop::sample::select(vec![
        "<", ">", "/", "=", "\"", "'", " ", "\n", "\0", "&lt;", "&", "<![CDATA[", "]]>", "<!--",
        "-->", "<?", "?>", "Actions", "SensorRequests", "Say", "Robot", "IRSensor", "Measures",
        "Sensors", "Message", "Reply", "Parameters", "Lab", "Wall", "Corner", "Row", "Beacon",
        "Target", "Grid", "Position", "Start", "View", " Id=\"1\"", " Angle=\"x\"", " Pattern=\"-- |\"",
        " Pos=\"3\"", " X=\"2\"", " Y=\"-1e3\"", " Time=\"0\"", " Status=\"Ok\"", " NBeacons=\"1\"",
        " Removed=\"Yes\"", " LeftMotor=\"nan\"", " Value=\"NotVisible\"", " From=\"1\"", "hello",
    ]), 0..60)) {
        every_parser(tokens.concat().as_bytes());
    }

    #[test]
    fn mutated_valid_inputs(
        seed in any::<prop::sample::Index>(),
        mutations in prop::collection::vec(mutation(), 1..6),
    ) {
        let seeds = seeds();
        let bytes = apply(seed.get(&seeds).clone(), &mutations);
        every_parser(&bytes);
    }
}

#[test]
fn every_seed_is_accepted_by_some_parser() {
    for seed in seeds() {
        let text = String::from_utf8_lossy(&seed);
        let accepted = Registration::parse(&seed).is_ok()
            || Actions::parse(&seed).is_ok()
            || ViewCommand::parse(&seed).is_ok()
            || Measures::parse(&seed).is_ok()
            || Reply::parse(&seed).is_ok()
            || RobotView::parse(&seed).is_ok()
            || Lab::parse_bytes(&seed, "seed").is_ok()
            || Lab::from_datagram(&seed).is_ok()
            || Grid::parse(&text, "seed").is_ok()
            || Grid::from_datagram(&seed).is_ok()
            || Params::default().parse_over(&text, "seed").is_ok();
        assert!(accepted, "no parser accepts the seed {text:.80}");
    }
}

#[test]
fn deep_nesting_is_refused_without_overflow() {
    let deep = format!(
        "{}{}",
        "<Actions>".repeat(100_000),
        "</Actions>".repeat(100_000)
    );
    every_parser(deep.as_bytes());
    assert!(Actions::parse(deep.as_bytes()).is_err());
}
