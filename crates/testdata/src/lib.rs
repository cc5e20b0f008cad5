//! Where the tests find the official CiberRato files (labs, golden traces, specs): the folder
//! `shared/` beside the checkout, never copied into the repository.
//!
//! The place is found at run time, not fixed at compile time, so a target folder shared by two
//! clones reads each clone's own files:
//!
//! 1. the environment variable [`ENV`] (`CIBERPATH_SHARED=/path/to/shared`), if set;
//! 2. else `../shared` beside the workspace root, the root being the nearest folder above the
//!    current directory (cargo runs tests and benches in the package's folder) or above the
//!    running executable whose `Cargo.toml` declares `[workspace]`.
//!
//! A test that needs a file calls [`path`], [`bytes`], [`text`] or [`listing`]; when the folder or
//! the file is missing, the test fails with the one message of [`Missing`], the same everywhere:
//! what is missing, where it was expected, and how to point the tests at it. Tests that need no
//! official file never call this crate, so they run and pass without it.
//!
//! ```
//! // Point at a folder that is not there: the message says what and where.
//! std::env::set_var(ciberpath_testdata::ENV, "/nonexistent/shared");
//! let missing = ciberpath_testdata::try_path("labs/rmi-2122/C1-lab.xml").unwrap_err();
//! assert!(missing.to_string().contains("/nonexistent/shared"));
//! assert!(missing.to_string().contains("CIBERPATH_SHARED"));
//! ```
#![deny(missing_docs)]

use std::fmt;
use std::path::{Path, PathBuf};

/// The environment variable that names the folder of the official files.
pub const ENV: &str = "CIBERPATH_SHARED";

/// An official file or the whole folder is not where the tests look for it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Missing {
    /// The file asked for, relative to the folder (e.g. `labs/rmi-2122/C1-lab.xml`).
    pub relative: String,
    /// The folder looked in.
    pub shared: PathBuf,
    /// How the folder was chosen: from [`ENV`], or beside the workspace root.
    pub chosen_by: ChosenBy,
    /// The folder exists (only the file is missing).
    pub folder_exists: bool,
}

/// How the folder of the official files was chosen.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ChosenBy {
    /// Named by [`ENV`].
    Env,
    /// `../shared` beside this workspace root.
    BesideWorkspace(PathBuf),
    /// No workspace root was found above the current directory or the executable.
    NoWorkspace,
}

impl fmt::Display for Missing {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = if self.folder_exists {
            format!("the official file {} is not in", self.relative)
        } else {
            format!(
                "this test needs the official CiberRato files ({}), but there is no folder",
                self.relative
            )
        };
        let why = match &self.chosen_by {
            ChosenBy::Env => format!("named by {ENV}"),
            ChosenBy::BesideWorkspace(root) => {
                format!("the folder shared/ beside the checkout {}", root.display())
            }
            ChosenBy::NoWorkspace => "no workspace root found above the current directory".into(),
        };
        write!(
            f,
            "official files missing: {what} {} ({why}). \
             Put the official shared/ folder (labs/, golden/, spec/) beside the checkout, or point \
             the tests at it: {ENV}=/path/to/shared cargo test --workspace. Tests that need no \
             official file still pass: add --no-fail-fast to see them all.",
            self.shared.display()
        )
    }
}

impl std::error::Error for Missing {}

/// The folder of the official files and how it was chosen (it may not exist).
pub fn shared_dir() -> (PathBuf, ChosenBy) {
    if let Some(dir) = std::env::var_os(ENV).filter(|v| !v.is_empty()) {
        return (PathBuf::from(dir), ChosenBy::Env);
    }
    match workspace_root() {
        Some(root) => {
            let beside = root.parent().unwrap_or(&root).join("shared");
            (beside, ChosenBy::BesideWorkspace(root))
        }
        None => (PathBuf::from("../shared"), ChosenBy::NoWorkspace),
    }
}

/// The nearest folder above the current directory, else above the executable, whose
/// `Cargo.toml` declares `[workspace]`.
fn workspace_root() -> Option<PathBuf> {
    let starts = [
        std::env::current_dir().ok(),
        std::env::current_exe()
            .ok()
            .and_then(|exe| exe.canonicalize().ok()),
    ];
    starts.into_iter().flatten().find_map(|start| {
        start
            .ancestors()
            .find(|dir| declares_workspace(dir))
            .map(Path::to_path_buf)
    })
}

fn declares_workspace(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("Cargo.toml"))
        .is_ok_and(|text| text.lines().any(|line| line.trim() == "[workspace]"))
}

/// The path of an official file or folder, or why it cannot be had.
pub fn try_path(relative: &str) -> Result<PathBuf, Missing> {
    let (shared, chosen_by) = shared_dir();
    let path = shared.join(relative);
    if path.exists() {
        Ok(path)
    } else {
        Err(Missing {
            relative: relative.to_string(),
            folder_exists: shared.join("labs").is_dir(),
            shared,
            chosen_by,
        })
    }
}

/// The path of an official file or folder, e.g. `labs/pathfinder/pathGrid0.xml`. Fails the test
/// with the [`Missing`] message when it is not there.
pub fn path(relative: &str) -> PathBuf {
    try_path(relative).unwrap_or_else(|missing| panic!("{missing}"))
}

/// The bytes of an official file.
pub fn bytes(relative: &str) -> Vec<u8> {
    let file = path(relative);
    std::fs::read(&file).unwrap_or_else(|e| panic!("cannot read {}: {e}", file.display()))
}

/// The text of an official file (lossy UTF-8: some historic labs are Latin-1).
pub fn text(relative: &str) -> String {
    String::from_utf8_lossy(&bytes(relative)).into_owned()
}

/// The names of the entries of an official folder, sorted; an empty folder fails the test.
pub fn listing(relative_dir: &str) -> Vec<String> {
    let dir = path(relative_dir);
    let entries =
        std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()));
    let mut names: Vec<String> = entries
        .filter_map(|entry| entry.ok())
        .map(|entry| entry.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert!(!names.is_empty(), "{} is empty", dir.display());
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_workspace_root_is_found_from_the_package_folder() {
        let root = workspace_root().expect("cargo runs tests inside the workspace");
        assert!(
            root.join("crates/testdata/Cargo.toml").is_file(),
            "{root:?}"
        );
    }

    #[test]
    fn a_missing_folder_says_what_where_and_how() {
        let missing = Missing {
            relative: "labs/rmi-2122/C1-lab.xml".into(),
            shared: PathBuf::from("/w/shared"),
            chosen_by: ChosenBy::BesideWorkspace(PathBuf::from("/w/main")),
            folder_exists: false,
        };
        let text = missing.to_string();
        for part in [
            "labs/rmi-2122/C1-lab.xml",
            "/w/shared",
            "beside the checkout /w/main",
            "CIBERPATH_SHARED=/path/to/shared",
            "--no-fail-fast",
        ] {
            assert!(text.contains(part), "{part:?} in {text}");
        }
        let file_only = Missing {
            folder_exists: true,
            chosen_by: ChosenBy::Env,
            ..missing
        };
        let text = file_only.to_string();
        assert!(text.contains("the official file labs/rmi-2122/C1-lab.xml is not in /w/shared"));
        assert!(text.contains("named by CIBERPATH_SHARED"), "{text}");
    }
}
