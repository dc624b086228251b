//! Every file chassis writes is written whole or not at all: into a
//! temporary file beside it, synced, then renamed over it. A failed or
//! killed write leaves no file that looks complete.

use crate::Error;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file being written: a buffered writer into `<path>.partial`, which
/// [`AtomicFile::commit`] syncs and renames to `path`. Dropped without a
/// commit (an error on the way), it removes the temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates `path`'s temporary file, and `path`'s directory if missing.
    pub fn create(path: &Path) -> Result<AtomicFile, Error> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| io(dir, "create", &e))?;
        }
        let tmp = temporary(path);
        let file = File::create(&tmp).map_err(|e| io(&tmp, "write", &e))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            writer: Some(BufWriter::with_capacity(1 << 16, file)),
        })
    }

    /// The file the writes end up in.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The writer; its errors are turned into [`Error::Io`] naming the
    /// file by [`AtomicFile::error`].
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.writer
            .as_mut()
            .expect("a file is written until it is committed")
    }

    /// A write error of this file.
    pub fn error(&self, e: &std::io::Error) -> Error {
        io(&self.path, "write", e)
    }

    /// Flushes, syncs and renames the temporary file to the path.
    pub fn commit(mut self) -> Result<(), Error> {
        let writer = self.writer.take().expect("committed once");
        let file = writer
            .into_inner()
            .map_err(|e| io(&self.path, "write", e.error()))?;
        file.sync_all().map_err(|e| io(&self.path, "write", &e))?;
        drop(file);
        std::fs::rename(&self.tmp, &self.path).map_err(|e| io(&self.path, "write", &e))
    }
}

/// Writes go to the temporary file; an encoder that owns its output (a
/// Parquet writer) can own an `AtomicFile` and hand it back to be committed.
impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer().write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.writer().flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `contents` to `path` whole or not at all.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), Error> {
    let mut file = AtomicFile::create(path)?;
    let written = file.writer().write_all(contents);
    written.map_err(|e| file.error(&e))?;
    file.commit()
}

/// The temporary name of `path` while it is written: hidden (a leading
/// dot), so that readers of a folder of parts (PyArrow, DuckDB's globs)
/// skip it, and ending in `.partial`.
pub fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.partial"))
}

fn io(path: &Path, doing: &'static str, e: &std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        doing,
        message: e.to_string(),
    }
}
