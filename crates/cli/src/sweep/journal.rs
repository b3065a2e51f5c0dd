//! The journal of a sweep (issue 26): every finished run appended as one JSON line, flushed,
//! so that `sweep --resume` after a killed sweep plans only the runs not yet done and writes
//! outputs byte-identical to an uninterrupted sweep. A cut last line (the kill came mid-write)
//! is ignored; a journal of another sweep (other scenarios, seeds, counts, presets, shard or
//! timing) is refused. The journal is removed once the sweep's outputs are written.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::{SweepError, SweepRecord};

/// A sweep's journal file and the runs it already holds, by position in the sweep.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Mutex<std::fs::File>,
    done: BTreeMap<usize, SweepRecord>,
}

/// One journal line.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
enum Line {
    /// The first line: what sweep this is.
    Sweep(String),
    /// A finished run at its position in the sweep.
    Run(usize, SweepRecord),
}

impl Journal {
    /// Opens the journal at `path` for the sweep described by `key`: with `resume`, the runs an
    /// earlier, killed sweep of the same `key` finished are kept; otherwise it starts empty.
    ///
    /// # Errors
    /// [`SweepError::Journal`] for a journal of another sweep, [`SweepError::Write`] when the
    /// file cannot be read or written.
    pub fn open(path: &Path, key: &str, resume: bool) -> Result<Journal, SweepError> {
        let mut done = BTreeMap::new();
        let text = if resume {
            std::fs::read_to_string(path).unwrap_or_default()
        } else {
            String::new()
        };
        let mut lines = text
            .lines()
            .filter_map(|line| serde_json::from_str::<Line>(line).ok());
        let fresh = match lines.next() {
            None => true,
            Some(Line::Sweep(found)) if found == key => {
                for line in lines {
                    if let Line::Run(position, record) = line {
                        done.insert(position, record);
                    }
                }
                false
            }
            Some(_) => {
                return Err(SweepError::Journal {
                    path: path.display().to_string(),
                });
            }
        };
        let file = if fresh {
            let mut file = std::fs::File::create(path).map_err(SweepError::Write)?;
            let header = serde_json::to_string(&Line::Sweep(key.to_owned()))
                .map_err(|e| SweepError::Write(e.into()))?;
            writeln!(file, "{header}").map_err(SweepError::Write)?;
            file.sync_data().map_err(SweepError::Write)?;
            file
        } else {
            // Start the next line cleanly after a cut one.
            let mut file = std::fs::OpenOptions::new()
                .append(true)
                .open(path)
                .map_err(SweepError::Write)?;
            if !text.ends_with('\n') {
                writeln!(file).map_err(SweepError::Write)?;
            }
            file
        };
        Ok(Journal {
            path: path.to_path_buf(),
            file: Mutex::new(file),
            done,
        })
    }

    /// The record of the run at `position`, if the journal holds it.
    pub fn done(&self, position: usize) -> Option<&SweepRecord> {
        self.done.get(&position)
    }

    /// How many runs the journal held when it was opened.
    pub fn len(&self) -> usize {
        self.done.len()
    }

    /// Whether the journal held no run when it was opened.
    pub fn is_empty(&self) -> bool {
        self.done.is_empty()
    }

    /// Appends the finished run at `position` (one line, flushed).
    ///
    /// # Errors
    /// [`SweepError::Write`].
    pub fn append(&self, position: usize, record: &SweepRecord) -> Result<(), SweepError> {
        let line = serde_json::to_string(&Line::Run(position, record.clone()))
            .map_err(|e| SweepError::Write(e.into()))?;
        let mut file = self
            .file
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        file.write_all(format!("{line}\n").as_bytes())
            .map_err(SweepError::Write)
    }

    /// Removes the journal: the sweep's outputs are written.
    pub fn finish(self) {
        drop(self.file);
        let _ = std::fs::remove_file(&self.path);
    }
}
