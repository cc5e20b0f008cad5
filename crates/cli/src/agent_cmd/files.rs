//! The agent's map and path files (`protocol.md` §4.3, §4.5), each written through a temporary
//! file and a rename so that a reader never sees half a file.
//!
//! During the run the rewrites go to a thread of their own ([`Writer`]): a rename can wait for
//! the disk (on a file system mounted with `discard`, replacing a file waits for the old
//! blocks' discard, several milliseconds), and the agent's answers must not. The thread writes
//! the newest texts it was given, skips older ones still queued, and leaves a file alone when
//! its text has not changed since it was last written (the path, most of the run). The last
//! write, at the end of the run, is done by the agent itself once the thread has finished
//! ([`write_outputs`]), unless the thread's last writes already put those very texts on disk.
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Sender};
use std::thread::{self, JoinHandle};

use super::options::{append_extension, Prepared};
use crate::error::CliError;

/// Writes `text` to `path` through a temporary file and a rename.
fn write_atomically(path: &Path, text: &str) -> Result<(), CliError> {
    let tmp = append_extension(path, "tmp");
    crate::error::write_file(&tmp, text.as_bytes())?;
    std::fs::rename(&tmp, path).map_err(|source| CliError::File {
        action: crate::error::WRITE,
        path: path.to_path_buf(),
        source,
    })
}

/// Writes the map and path files now.
pub(super) fn write_outputs(prepared: &Prepared, texts: &Texts) -> Result<(), CliError> {
    write_atomically(&prepared.map_file, &texts.map)?;
    write_atomically(&prepared.path_file, &texts.path)
}

/// One file as the writer thread keeps it.
struct File {
    path: PathBuf,
    /// The text the file holds, when the thread's last write of it succeeded.
    on_disk: Option<String>,
}

impl File {
    /// Writes `text` unless the file already holds it.
    fn update(&mut self, text: String) -> Result<(), CliError> {
        if self.on_disk.as_ref() == Some(&text) {
            return Ok(());
        }
        self.on_disk = None;
        write_atomically(&self.path, &text)?;
        self.on_disk = Some(text);
        Ok(())
    }
}

/// The contents of the two files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Texts {
    /// The map file's text.
    pub(super) map: String,
    /// The path file's text.
    pub(super) path: String,
}

/// The thread that rewrites the files during the run.
pub(super) struct Writer {
    queue: Option<Sender<Texts>>,
    /// The thread; it ends with the texts of its last write if that write succeeded.
    thread: Option<JoinHandle<Option<Texts>>>,
}

impl Writer {
    /// Starts the thread for the files of `prepared`. The first failed write is logged as a
    /// warning (the run goes on), later ones are not.
    pub(super) fn start(prepared: &Prepared) -> Writer {
        let (queue, texts) = mpsc::channel::<Texts>();
        let file = |path: &PathBuf| File {
            path: path.clone(),
            on_disk: None,
        };
        let (mut map, mut path) = (file(&prepared.map_file), file(&prepared.path_file));
        let thread = thread::spawn(move || {
            let mut failed = false;
            while let Ok(mut newest) = texts.recv() {
                while let Ok(newer) = texts.try_recv() {
                    newest = newer;
                }
                let written = map.update(newest.map).and(path.update(newest.path));
                if let Err(e) = written {
                    if !failed {
                        tracing::warn!("{e} (the run goes on)");
                        failed = true;
                    }
                }
            }
            Some(Texts {
                map: map.on_disk?,
                path: path.on_disk?,
            })
        });
        Writer {
            queue: Some(queue),
            thread: Some(thread),
        }
    }

    /// Queues a rewrite; never waits.
    pub(super) fn write(&self, texts: Texts) {
        if let Some(queue) = &self.queue {
            // The thread only stops when the queue is closed, in `finish`.
            let _ = queue.send(texts);
        }
    }

    /// Waits until the queued rewrites are done; returns the texts now on disk, if the last
    /// rewrite succeeded.
    pub(super) fn finish(mut self) -> Option<Texts> {
        self.queue = None;
        self.thread
            .take()
            .and_then(|thread| thread.join().ok().flatten())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The options of an agent whose files are `run.map` and `run.path` in `dir`.
    fn files_in(dir: &Path) -> Prepared {
        Prepared {
            config: ciberpath_agent::AgentConfig::default(),
            simulator: "test".into(),
            map_file: dir.join("run.map"),
            path_file: dir.join("run.path"),
        }
    }

    #[test]
    fn the_newest_texts_are_on_disk_after_finish_and_no_temporary_file_is_left() {
        let dir = tempfile::tempdir().expect("tmp");
        let prepared = files_in(dir.path());
        let writer = Writer::start(&prepared);
        for i in 0..50 {
            writer.write(Texts {
                map: format!("map {i}\n"),
                path: format!("path {i}\n"),
            });
        }
        let on_disk = writer.finish().expect("written");
        assert_eq!(on_disk.map, "map 49\n");
        let read = |p: &Path| std::fs::read_to_string(p).expect("written");
        assert_eq!(read(&prepared.map_file), "map 49\n");
        assert_eq!(read(&prepared.path_file), "path 49\n");
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["run.map", "run.path"]);
    }

    #[test]
    fn a_file_whose_text_has_not_changed_is_not_written_again() {
        let dir = tempfile::tempdir().expect("tmp");
        let prepared = files_in(dir.path());
        let texts = |map: &str, path: &str| Texts {
            map: map.into(),
            path: path.into(),
        };
        let writer = Writer::start(&prepared);
        writer.write(texts("map 1\n", "path 1\n"));
        let began = std::time::Instant::now();
        while !prepared.path_file.exists() {
            assert!(began.elapsed().as_secs() < 10, "the first write never came");
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        std::fs::remove_file(&prepared.map_file).expect("removed");
        writer.write(texts("map 1\n", "path 2\n"));
        assert_eq!(writer.finish(), Some(texts("map 1\n", "path 2\n")));
        assert!(
            !prepared.map_file.exists(),
            "the same map text was written again"
        );
        let path = std::fs::read_to_string(&prepared.path_file).expect("written");
        assert_eq!(path, "path 2\n");
    }
}
