//! Shards of a bench: `--shard I/N`, what makes two bench files parts of the same bench, and the
//! checks `bench merge` makes before it combines them.
//!
//! Every bench JSON, sharded or not, records
//!
//! * `"shard"`: `"I/N"` for the file of `--shard I/N`, `null` for a whole bench (and for the
//!   result of `bench merge`, which is the whole bench);
//! * `"bench"`: the [`BenchIdentity`] of the whole case list (not only the shard's cases): the
//!   number of cases, a digest of the case list, a digest of the parameter file and the number
//!   of noise seeds.
//!
//! The case-list digest covers, for every case in case-index order, exactly what goes into its
//! runs: its name, its lab and grid as named in the reports (the path as given, or the generated
//! maze's name), the bytes of the lab and grid (the files' contents, or the generated XML, which
//! the maze options and the set's seed determine) and the start position. The parameter digest
//! covers the bytes of the `--param` file (`null` without one: the built-in Pathfinder
//! parameters). Two files are shards of the same bench when their identities are equal. The
//! digest is 64-bit FNV-1a over length-prefixed fields: stable across platforms and versions,
//! enough to tell different benches apart, not a defence against a forged file.
//!
//! `bench merge` takes either one whole bench, or shards `0/N` … `N−1/N` of one bench, each
//! exactly once, each holding every run of its cases (`cases` × `seeds`) and no other.
use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::plural;
use crate::error::CliError;

/// `--shard I/N`: the cases whose index is `I` modulo `N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Shard {
    /// This shard, `0..count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Whether case `case_index` belongs to this shard.
    pub fn holds(&self, case_index: usize) -> bool {
        case_index % self.count == self.index
    }

    /// How many of cases `0..cases` this shard holds.
    pub fn cases_of(&self, cases: usize) -> usize {
        (0..cases).filter(|&c| self.holds(c)).count()
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Serialize for Shard {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Shard {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Shard, D::Error> {
        let text = String::deserialize(deserializer)?;
        parse_shard(&text).map_err(serde::de::Error::custom)
    }
}

/// Parses `I/N` with `0 ≤ I < N` (clap value parser).
pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let bad = || format!("`{text}` is not a shard I/N of two whole numbers (e.g. 0/4)");
    let (i, n) = text.split_once('/').ok_or_else(bad)?;
    let index: usize = i.trim().parse().map_err(|_| bad())?;
    let count: usize = n.trim().parse().map_err(|_| bad())?;
    if count == 0 {
        return Err(format!(
            "`{text}`: the number of shards N must be at least 1"
        ));
    }
    if index >= count {
        return Err(format!(
            "`{text}`: shards of {count} are 0/{count} to {}/{count} (I counts from 0)",
            count - 1
        ));
    }
    Ok(Shard { index, count })
}

/// What makes two bench files parts of one bench (module documentation).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct BenchIdentity {
    /// Number of cases of the whole bench.
    pub cases: usize,
    /// Digest of the case list: names, lab and grid names and bytes, positions.
    pub case_list: String,
    /// Digest of the `--param` file's bytes; `None` for the built-in Pathfinder parameters.
    pub param: Option<String>,
    /// Noise seeds 1..=`seeds` per case.
    pub seeds: u32,
    /// `--agent CMD` as given; absent for our agent in process (so its files read as before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub agent: Option<String>,
    /// `--compat`, the year (`"2022"` or `"2026"`); files written before the level existed
    /// read as `"2022"`, the only level there was.
    #[serde(default = "level_before_compat")]
    pub compat: String,
    /// `--challenge` (`"c1"` … `"c5"`); absent for the Pathfinder (so its files read as before).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub challenge: Option<String>,
    /// `--strategy` of our agent in process when it is not `seed`; absent for the seed's
    /// strategy (so its files read as before the flag existed, when it was the only one) and for
    /// an external agent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strategy: Option<String>,
    /// The link's faults (`--drop-actions`, `--late-actions`, `--fault-seed`) when any are
    /// injected; absent over a perfect link (so its files read as before the flags existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<String>,
}

/// The level of a bench file that does not record one.
fn level_before_compat() -> String {
    ciberpath_proto::Compat::V2022.year().to_string()
}

impl BenchIdentity {
    /// What differs between two identities, for a message; `None` when they are equal.
    pub fn difference(&self, other: &BenchIdentity) -> Option<String> {
        let mut what = Vec::new();
        if self.cases != other.cases {
            what.push(format!("{} cases against {}", self.cases, other.cases));
        } else if self.case_list != other.case_list {
            what.push("other cases (names, files or positions)".to_string());
        }
        if self.param != other.param {
            let name = |p: &Option<String>| match p {
                Some(_) => "a --param file",
                None => "the built-in parameters",
            };
            if self.param.is_some() && other.param.is_some() {
                what.push("different --param files".to_string());
            } else {
                what.push(format!(
                    "{} against {}",
                    name(&self.param),
                    name(&other.param)
                ));
            }
        }
        if self.seeds != other.seeds {
            what.push(format!(
                "seeds 1 to {} against 1 to {}",
                self.seeds, other.seeds
            ));
        }
        if self.compat != other.compat {
            what.push(format!(
                "--compat {} against --compat {}",
                self.compat, other.compat
            ));
        }
        if self.challenge != other.challenge {
            let name = |c: &Option<String>| match c {
                Some(c) => format!("--challenge {c}"),
                None => "the Pathfinder".to_string(),
            };
            what.push(format!(
                "{} against {}",
                name(&self.challenge),
                name(&other.challenge)
            ));
        }
        if self.strategy != other.strategy {
            let name = |s: &Option<String>| match s {
                Some(strategy) => format!("--strategy {strategy}"),
                None => "the seed's strategy".to_string(),
            };
            what.push(format!(
                "{} against {}",
                name(&self.strategy),
                name(&other.strategy)
            ));
        }
        if self.link != other.link {
            let name = |l: &Option<String>| l.clone().unwrap_or_else(|| "a perfect link".into());
            what.push(format!(
                "{} against {}",
                name(&self.link),
                name(&other.link)
            ));
        }
        if self.agent != other.agent {
            let name = |a: &Option<String>| match a {
                Some(cmd) => format!("--agent {cmd:?}"),
                None => "our agent in process".to_string(),
            };
            what.push(format!(
                "{} against {}",
                name(&self.agent),
                name(&other.agent)
            ));
        }
        (!what.is_empty()).then(|| what.join(", "))
    }
}

/// 64-bit FNV-1a over length-prefixed fields, so that `("ab", "c")` and `("a", "bc")` differ.
#[derive(Debug, Clone)]
pub struct Digest(u64);

impl Default for Digest {
    fn default() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }
}

impl Digest {
    /// Adds one field.
    pub fn field(&mut self, bytes: &[u8]) -> &mut Digest {
        let length = (bytes.len() as u64).to_le_bytes();
        for &byte in length.iter().chain(bytes) {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
        self
    }

    /// The digest as written in the JSON: `fnv1a64:` and 16 hex digits.
    pub fn text(&self) -> String {
        format!("fnv1a64:{:016x}", self.0)
    }
}

/// What `bench merge` knows of one input file.
#[derive(Debug, Clone, Copy)]
pub struct Part<'a> {
    /// The file, as named on the command line.
    pub file: &'a str,
    /// Its bench.
    pub identity: &'a BenchIdentity,
    /// Its shard (`None`: a whole bench).
    pub shard: Option<Shard>,
}

/// Checks that `parts` are one whole bench, or every shard of one bench exactly once. The runs
/// of each part are checked by [`check_runs`].
pub fn check_set(parts: &[Part]) -> Result<(), CliError> {
    let Some(first) = parts.first() else {
        return Err(CliError::Usage("bench merge: no files given".into()));
    };
    for part in &parts[1..] {
        if let Some(difference) = first.identity.difference(part.identity) {
            return Err(CliError::Usage(format!(
                "{} and {} are not shards of the same bench: {difference}",
                first.file, part.file
            )));
        }
    }
    let wholes: Vec<&Part> = parts.iter().filter(|p| p.shard.is_none()).collect();
    if let Some(whole) = wholes.first() {
        if parts.len() == 1 {
            return Ok(());
        }
        let other = parts.iter().find(|p| p.file != whole.file).unwrap_or(whole);
        let what = match other.shard {
            Some(shard) => format!("{} is shard {shard}", other.file),
            None => format!("{} is a whole bench too", other.file),
        };
        return Err(CliError::Usage(format!(
            "{} is a whole bench, not a shard, and {what}: merge the shard files of one bench, or give a whole bench alone",
            whole.file
        )));
    }
    let mut by_shard: BTreeMap<Shard, &str> = BTreeMap::new();
    for part in parts {
        let Some(shard) = part.shard else { continue };
        let Some(first_shard) = first.shard else {
            continue;
        };
        if shard.count != first_shard.count {
            return Err(CliError::Usage(format!(
                "{} is shard {first_shard} and {} is shard {shard}: the shards of one bench share their N",
                first.file, part.file
            )));
        }
        if let Some(earlier) = by_shard.insert(shard, part.file) {
            return Err(CliError::Usage(format!(
                "shard {shard} given twice: {earlier} and {}",
                part.file
            )));
        }
    }
    let count = first.shard.map_or(1, |s| s.count);
    let missing: Vec<String> = (0..count)
        .map(|index| Shard { index, count })
        .filter(|s| !by_shard.contains_key(s))
        .map(|s| s.to_string())
        .collect();
    if !missing.is_empty() {
        let given: Vec<String> = by_shard
            .iter()
            .map(|(shard, file)| format!("{shard} in {file}"))
            .collect();
        return Err(CliError::Usage(format!(
            "{} {} missing (given: {})",
            if missing.len() == 1 {
                "shard"
            } else {
                "shards"
            },
            missing.join(", "),
            given.join(", ")
        )));
    }
    Ok(())
}

/// Checks that the `(case_index, noise_seed)` of a part's runs are exactly those of its shard:
/// every case it holds, every seed, once.
pub fn check_runs(part: &Part, runs: &[(usize, u32)]) -> Result<(), CliError> {
    let BenchIdentity { cases, seeds, .. } = *part.identity;
    let shard = part.shard.unwrap_or(Shard { index: 0, count: 1 });
    let what = match part.shard {
        Some(s) => format!("shard {s}"),
        None => "the whole bench".to_string(),
    };
    for &(case, seed) in runs {
        if case >= cases || !shard.holds(case) || seed == 0 || seed > seeds {
            return Err(CliError::Usage(format!(
                "{}: holds a run of case {case} seed {seed}, which is not in {what} ({cases} cases, seeds 1 to {seeds})",
                part.file
            )));
        }
    }
    let mut sorted = runs.to_vec();
    sorted.sort_unstable();
    if let Some(pair) = sorted.windows(2).find(|pair| pair[0] == pair[1]) {
        let (case, seed) = pair[0];
        return Err(CliError::Usage(format!(
            "{}: holds the run of case {case} seed {seed} twice",
            part.file
        )));
    }
    let held = shard.cases_of(cases);
    let expected = held * seeds as usize;
    if runs.len() != expected {
        return Err(CliError::Usage(format!(
            "{}: {what} should hold {} ({} × {}), the file holds {}",
            part.file,
            plural(expected, "run"),
            plural(held, "case"),
            plural(seeds as usize, "seed"),
            runs.len()
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn identity(cases: usize) -> BenchIdentity {
        BenchIdentity {
            cases,
            case_list: Digest::default().field(b"x").text(),
            param: None,
            seeds: 2,
            agent: None,
            compat: "2026".into(),
            challenge: None,
            strategy: None,
            link: None,
        }
    }

    #[test]
    fn shards_parse_print_and_partition() {
        assert_eq!(parse_shard("1/4"), Ok(Shard { index: 1, count: 4 }));
        assert_eq!(Shard { index: 1, count: 4 }.to_string(), "1/4");
        for bad in ["4/4", "1/0", "x/2", "1", "-1/3", "1/2/3"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
        assert_eq!(
            parse_shard("4/4"),
            Err("`4/4`: shards of 4 are 0/4 to 3/4 (I counts from 0)".into())
        );
        let shards: Vec<Shard> = (0..3).map(|index| Shard { index, count: 3 }).collect();
        for case in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.holds(case)).count(), 1);
        }
        assert_eq!(shards[0].cases_of(7), 3);
        assert_eq!(shards[2].cases_of(7), 2);
    }

    #[test]
    fn the_digest_separates_fields_and_is_stable() {
        let text = |fields: &[&str]| {
            let mut d = Digest::default();
            for f in fields {
                d.field(f.as_bytes());
            }
            d.text()
        };
        assert_ne!(text(&["ab", "c"]), text(&["a", "bc"]));
        assert_eq!(text(&["ab", "c"]), text(&["ab", "c"]));
        // Fixed forever: files written today must merge with files written later.
        assert_eq!(text(&[]), "fnv1a64:cbf29ce484222325");
        // 64-bit FNV-1a of eight zero bytes (the length of ""), and of 1u64 LE then "a".
        assert_eq!(text(&[""]), "fnv1a64:a8c7f832281a39c5");
        assert_eq!(text(&["a"]), "fnv1a64:529a4ddc8ff56bbf");
    }

    #[test]
    fn a_set_is_complete_once_or_refused_with_the_files_named() {
        let id = identity(5);
        let part = |file, index| Part {
            file,
            identity: &id,
            shard: Some(Shard { index, count: 3 }),
        };
        let refused = |parts: &[Part]| check_set(parts).expect_err("refused").to_string();
        assert!(check_set(&[part("a", 0), part("c", 2), part("b", 1)]).is_ok());
        assert_eq!(
            refused(&[part("a", 0), part("b", 1)]),
            "shard 2/3 missing (given: 0/3 in a, 1/3 in b)"
        );
        assert_eq!(
            refused(&[part("a", 0), part("b", 1), part("c", 1), part("d", 2)]),
            "shard 1/3 given twice: b and c"
        );
        let other = identity(6);
        let foreign = Part {
            identity: &other,
            ..part("x", 2)
        };
        assert_eq!(
            refused(&[part("a", 0), part("b", 1), foreign]),
            "a and x are not shards of the same bench: 5 cases against 6"
        );
        let whole = Part {
            shard: None,
            ..part("w", 0)
        };
        assert!(check_set(&[whole]).is_ok(), "a whole bench alone");
        assert!(refused(&[part("a", 0), whole]).contains("w is a whole bench"));
        let quarter = Part {
            shard: Some(Shard { index: 1, count: 4 }),
            ..part("q", 0)
        };
        assert!(refused(&[part("a", 0), quarter]).contains("share their N"));
    }

    #[test]
    fn a_part_holds_exactly_its_runs() {
        let id = identity(5);
        let part = Part {
            file: "s1",
            identity: &id,
            shard: Some(Shard { index: 1, count: 3 }),
        };
        assert!(check_runs(&part, &[(1, 1), (1, 2), (4, 1), (4, 2)]).is_ok());
        let short = check_runs(&part, &[(1, 1), (1, 2), (4, 1)]).expect_err("short");
        assert_eq!(
            short.to_string(),
            "s1: shard 1/3 should hold 4 runs (2 cases × 2 seeds), the file holds 3"
        );
        assert!(
            check_runs(&part, &[(2, 1)]).is_err(),
            "case of another shard"
        );
        assert!(check_runs(&part, &[(1, 3)]).is_err(), "seed out of range");
        let twice = check_runs(&part, &[(1, 1), (1, 1), (4, 1), (4, 2)]).expect_err("twice");
        assert!(twice.to_string().contains("case 1 seed 1 twice"), "{twice}");
    }

    #[test]
    fn differences_are_named() {
        let a = identity(5);
        let b = BenchIdentity {
            param: Some("fnv1a64:0".into()),
            seeds: 3,
            ..a.clone()
        };
        assert_eq!(a.difference(&a), None);
        assert_eq!(
            a.difference(&b).as_deref(),
            Some("the built-in parameters against a --param file, seeds 1 to 2 against 1 to 3")
        );
        let old = BenchIdentity {
            compat: "2022".into(),
            ..a.clone()
        };
        assert_eq!(
            a.difference(&old).as_deref(),
            Some("--compat 2026 against --compat 2022")
        );
        let c4 = BenchIdentity {
            challenge: Some("c4".into()),
            ..a.clone()
        };
        assert_eq!(
            a.difference(&c4).as_deref(),
            Some("the Pathfinder against --challenge c4")
        );
        let expected = BenchIdentity {
            strategy: Some("expected".into()),
            link: None,
            ..a.clone()
        };
        assert_eq!(
            a.difference(&expected).as_deref(),
            Some("the seed's strategy against --strategy expected")
        );
    }
}
