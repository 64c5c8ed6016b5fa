//! Output files written whole: a temporary file beside the final name, then a rename, so an
//! interrupted run never leaves half a file under the final name. The one writer every
//! crate of the workspace uses (records, campaign results, figures).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::SimError;

/// A buffered file that becomes `path` on [`WholeFile::commit`] and is removed if dropped
/// before (an error or a panic on the way leaves nothing behind).
#[derive(Debug)]
pub struct WholeFile {
    out: Option<BufWriter<File>>,
    tmp: PathBuf,
    path: PathBuf,
}

impl WholeFile {
    /// Starts writing `path` under a temporary name in the same directory (unique per
    /// process and call, so concurrent writers of one name never share a temporary file).
    pub fn create(path: &Path) -> Result<Self, SimError> {
        static SEQ: AtomicU64 = AtomicU64::new(0);
        let mut name = std::ffi::OsString::from(".");
        name.push(path.file_name().unwrap_or_default());
        name.push(format!(
            ".{}.{}.tmp",
            std::process::id(),
            SEQ.fetch_add(1, Ordering::Relaxed)
        ));
        let tmp = path.with_file_name(name);
        let file = File::create(&tmp).map_err(|source| SimError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(WholeFile {
            out: Some(BufWriter::new(file)),
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the file and renames it to its final name.
    pub fn commit(mut self) -> Result<PathBuf, SimError> {
        let io = |source| SimError::Io {
            path: self.path.clone(),
            source,
        };
        if let Some(out) = self.out.take() {
            let file = out.into_inner().map_err(|e| io(e.into_error()))?;
            drop(file);
            if let Err(e) = std::fs::rename(&self.tmp, &self.path) {
                let _ = std::fs::remove_file(&self.tmp);
                return Err(io(e));
            }
        }
        Ok(self.path.clone())
    }

    fn out(&mut self) -> std::io::Result<&mut BufWriter<File>> {
        self.out
            .as_mut()
            .ok_or_else(|| std::io::Error::other("file already committed"))
    }
}

impl Write for WholeFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out()?.write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out()?.flush()
    }
}

impl Drop for WholeFile {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `bytes` to `path` whole ([`WholeFile`]).
pub fn write_whole(path: &Path, bytes: &[u8]) -> Result<(), SimError> {
    let mut file = WholeFile::create(path)?;
    file.write_all(bytes).map_err(|source| SimError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    file.commit().map(drop)
}
