//! Output files written whole or not at all (issue 26): each is written beside its final path
//! under a hidden temporary name, then renamed over it, so a run killed mid-write leaves the
//! earlier file (or none), never a truncated one.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("datamule-atomic-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let path = dir.join("plan.json");
//! datamule_cli::atomic::write_atomic(&path, b"{}")?;
//! assert_eq!(std::fs::read(&path)?, b"{}");
//! // Nothing but the file itself is left in the folder.
//! assert_eq!(std::fs::read_dir(&dir)?.count(), 1);
//! std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), std::io::Error>(())
//! ```

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` whole: into a temporary file beside it, flushed to disk, then
/// renamed over `path`.
///
/// # Errors
/// Any IO error of creating, writing or renaming; the temporary file is removed then.
pub fn write_atomic(path: &Path, bytes: impl AsRef<[u8]>) -> io::Result<()> {
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes.as_ref())?;
    file.commit()
}

/// A file being written under a temporary name beside `path`; [`AtomicFile::commit`] renames
/// it over `path`. Dropped without a commit (an error, a panic), it is removed and `path` is
/// left as it was.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    temporary: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Starts writing `path`.
    ///
    /// # Errors
    /// The IO error of creating the temporary file (the folder missing or not writable).
    pub fn create(path: &Path) -> io::Result<AtomicFile> {
        let name = path
            .file_name()
            .map(|name| name.to_string_lossy().into_owned())
            .unwrap_or_default();
        // A run killed mid-write left its own temporary file: clear those first.
        let prefix = format!(".{name}.");
        if let Some(dir) = path.parent().filter(|dir| !dir.as_os_str().is_empty())
            && let Ok(entries) = std::fs::read_dir(dir)
        {
            for entry in entries.flatten() {
                let stale = entry.file_name().to_string_lossy().into_owned();
                if stale.starts_with(&prefix) && stale.ends_with(".partial") {
                    let _ = std::fs::remove_file(entry.path());
                }
            }
        }
        let temporary = path.with_file_name(format!(".{name}.{}.partial", std::process::id()));
        let file = File::create(&temporary)?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            temporary,
            writer: Some(BufWriter::new(file)),
        })
    }

    /// Flushes the file to disk and renames it over the final path.
    ///
    /// # Errors
    /// The IO error of flushing, syncing or renaming (the temporary file is removed).
    pub fn commit(mut self) -> io::Result<()> {
        let writer = self.writer.take().expect("written once");
        let file = writer
            .into_inner()
            .map_err(io::IntoInnerError::into_error)?;
        file.sync_all()?;
        drop(file);
        std::fs::rename(&self.temporary, &self.path)
    }
}

impl Write for AtomicFile {
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        self.writer.as_mut().expect("not committed").write(bytes)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer.as_mut().expect("not committed").flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("datamule-atomic-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("folder");
        dir
    }

    #[test]
    fn an_uncommitted_file_leaves_the_old_one_whole() {
        let dir = folder("uncommitted");
        let path = dir.join("out.json");
        write_atomic(&path, "old").expect("written");
        {
            let mut file = AtomicFile::create(&path).expect("created");
            file.write_all(b"new but cut").expect("written");
            // Dropped here without a commit, as a failed run would.
        }
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "old");
        assert_eq!(std::fs::read_dir(&dir).expect("listed").count(), 1);
        write_atomic(&path, "new").expect("replaced");
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "new");
        std::fs::remove_dir_all(&dir).expect("removed");
    }

    #[test]
    fn a_missing_folder_is_an_error_and_leaves_nothing() {
        let dir = folder("missing");
        let path = dir.join("no-such-folder").join("out.json");
        assert!(write_atomic(&path, "x").is_err());
        assert_eq!(std::fs::read_dir(&dir).expect("listed").count(), 0);
        std::fs::remove_dir_all(&dir).expect("removed");
    }
}
