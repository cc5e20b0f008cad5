//! The files a command line asked for, checked before any work is done: a run, a bench or a
//! server that would end in "cannot write" is refused at once (exit 2) instead of after the work.
//! Every command's output flags go through here (`run`, `render`, `bench`, `serve`, `agent`).
//!
//! Each requested file names its flag (for the message) and the extensions it can be written
//! as. The checks: the path is not a folder, its extension is one of them (so a `.svg` never
//! gets PNG bytes), its folder exists and is a folder, the file can be opened for writing (an
//! existing file is opened for appending, which changes nothing; a new one is created and
//! removed again), no two outputs name the same file, and no output names an input file of the
//! command.
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// One output file as the command line named it.
#[derive(Debug, Clone, Copy)]
pub struct Requested<'a> {
    /// The flag that named it, e.g. `--render`.
    pub flag: &'static str,
    /// The path given.
    pub path: &'a Path,
    /// The extensions it can be written as, lower case without the dot; empty: any name.
    pub extensions: &'static [&'static str],
}

/// [`check`] for one output file of any name (no extension required, no inputs to compare).
pub fn check_file(flag: &'static str, path: &Path) -> Result<(), CliError> {
    check(
        &[Requested {
            flag,
            path,
            extensions: &[],
        }],
        &[],
    )
}

/// Every check of the module documentation, in the order the outputs are given; `inputs` are
/// the files the command reads. The first problem is the error (exit 2), naming the flag and
/// the path.
pub fn check(requested: &[Requested<'_>], inputs: &[&Path]) -> Result<(), CliError> {
    for (i, out) in requested.iter().enumerate() {
        check_one(out)?;
        if let Some(earlier) = requested[..i].iter().find(|e| same_file(e.path, out.path)) {
            return Err(CliError::Usage(format!(
                "{} and {} both name {}: give each output its own file",
                earlier.flag,
                out.flag,
                out.path.display()
            )));
        }
        if let Some(input) = inputs.iter().find(|input| same_file(input, out.path)) {
            return Err(CliError::Usage(format!(
                "{} {}: that is an input of the command ({}); it would be overwritten",
                out.flag,
                out.path.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

fn check_one(out: &Requested<'_>) -> Result<(), CliError> {
    let problem =
        |what: String| CliError::Usage(format!("{} {}: {what}", out.flag, out.path.display()));
    if out.path.is_dir() {
        return Err(problem("is a folder; give a file name".into()));
    }
    if !out.extensions.is_empty() {
        let extension = out
            .path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if !extension.is_some_and(|e| out.extensions.contains(&e.as_str())) {
            return Err(problem(format!(
                "the file name must end in {}",
                alternatives(out.extensions)
            )));
        }
    }
    let folder = folder_of(out.path);
    if !folder.exists() {
        return Err(problem(format!(
            "the folder {} does not exist",
            folder.display()
        )));
    }
    if !folder.is_dir() {
        return Err(problem(format!("{} is not a folder", folder.display())));
    }
    let cannot_write = |e: std::io::Error| problem(format!("cannot write it: {e}"));
    if out.path.exists() {
        std::fs::OpenOptions::new()
            .append(true)
            .open(out.path)
            .map(drop)
            .map_err(cannot_write)
    } else {
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(out.path)
            .map_err(cannot_write)?;
        std::fs::remove_file(out.path).map_err(cannot_write)
    }
}

/// `.svg or .png`, `.png, .svg or .jpg`.
fn alternatives(extensions: &[&str]) -> String {
    let dotted: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
    match dotted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

/// The folder a file goes into (`.` for a bare name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The two paths name one file: equal as written, or (for files that exist, or in folders that
/// do) equal once resolved.
fn same_file(a: &Path, b: &Path) -> bool {
    if a == b {
        return true;
    }
    let resolve = |p: &Path| -> Option<PathBuf> {
        let folder = folder_of(p).canonicalize().ok()?;
        Some(folder.join(p.file_name()?))
    };
    matches!((resolve(a), resolve(b)), (Some(x), Some(y)) if x == y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(path: &Path) -> Requested<'_> {
        Requested {
            flag: "--render",
            path,
            extensions: &["svg", "png"],
        }
    }

    #[test]
    fn a_wrong_extension_names_the_flag_the_path_and_the_formats() {
        let err = check(&[picture(Path::new("run.gif"))], &[]).expect_err("gif");
        assert_eq!(err.exit_code(), 2);
        assert_eq!(
            err.to_string(),
            "--render run.gif: the file name must end in .svg or .png"
        );
        assert!(check(&[picture(Path::new("RUN.PNG"))], &[]).is_ok());
        assert!(check(&[picture(Path::new("run"))], &[]).is_err());
        assert_eq!(alternatives(&["png", "svg", "jpg"]), ".png, .svg or .jpg");
        assert_eq!(alternatives(&["html"]), ".html");
    }

    #[test]
    fn missing_folders_folders_and_files_as_folders_are_refused() {
        let dir = tempfile::tempdir().expect("temp dir");
        let missing = dir.path().join("nodir/out.svg");
        let err = check(&[picture(&missing)], &[]).expect_err("no folder");
        let text = err.to_string();
        assert!(text.starts_with("--render "), "{text}");
        assert!(text.contains("nodir/out.svg"), "{text}");
        assert!(text.contains("does not exist"), "{text}");
        let folder = dir.path().join("pictures.svg");
        std::fs::create_dir(&folder).expect("mkdir");
        let err = check(&[picture(&folder)], &[]).expect_err("a folder");
        assert!(err.to_string().contains("is a folder"), "{err}");
        let file = dir.path().join("plain");
        std::fs::write(&file, "x").expect("write");
        let err = check(&[picture(&file.join("run.svg"))], &[]).expect_err("file as folder");
        assert!(err.to_string().contains("is not a folder"), "{err}");
        assert!(check(&[picture(&dir.path().join("run.svg"))], &[]).is_ok());
    }

    #[test]
    fn the_write_check_keeps_an_existing_file_and_leaves_no_probe() {
        let dir = tempfile::tempdir().expect("dir");
        let fresh = dir.path().join("fresh.json");
        assert!(check_file("--json", &fresh).is_ok());
        assert!(!fresh.exists(), "the probe is removed");
        std::fs::write(&fresh, "kept").expect("writes");
        assert!(check_file("--json", &fresh).is_ok());
        assert_eq!(std::fs::read_to_string(&fresh).expect("reads"), "kept");
        let err = check_file("--csv", dir.path()).expect_err("a folder");
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().starts_with("--csv "), "{err}");
    }

    #[test]
    fn two_outputs_or_an_output_and_an_input_on_one_file_are_refused() {
        let map = |path| Requested {
            flag: "--map",
            path,
            extensions: &[],
        };
        let path = |path| Requested {
            flag: "--path",
            path,
            extensions: &[],
        };
        let err = check(&[map(Path::new("a.out")), path(Path::new("./a.out"))], &[])
            .expect_err("same file");
        assert_eq!(
            err.to_string(),
            "--map and --path both name ./a.out: give each output its own file"
        );
        let err = check(&[map(Path::new("lab.xml"))], &[Path::new("lab.xml")]).expect_err("input");
        assert!(err.to_string().contains("input"), "{err}");
        assert!(check(&[map(Path::new("a.map")), path(Path::new("a.path"))], &[]).is_ok());
    }
}
