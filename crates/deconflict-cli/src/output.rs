//! The output directory: every file is written whole (a temporary file in the same directory,
//! renamed over the final name), so a reader never sees half a file.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// An output directory that exists.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
}

impl OutDir {
    /// Creates `path` (and its parents) if missing.
    pub fn create(path: &Path) -> Result<Self> {
        std::fs::create_dir_all(path)
            .with_context(|| format!("{}: cannot create the output directory", path.display()))?;
        Ok(OutDir {
            path: path.to_path_buf(),
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `DIR/name`.
    pub fn join(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Writes `DIR/name` whole.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf> {
        let mut f = self.pending(name)?;
        f.write_all(bytes)
            .with_context(|| format!("{}: cannot write", f.path.display()))?;
        f.commit()
    }

    /// A buffered file that becomes `DIR/name` on [`Pending::commit`] and is removed if
    /// dropped before.
    pub fn pending(&self, name: &str) -> Result<Pending> {
        let path = self.join(name);
        let tmp = self
            .path
            .join(format!(".{name}.{}.tmp", std::process::id()));
        let file =
            File::create(&tmp).with_context(|| format!("{}: cannot create", path.display()))?;
        Ok(Pending {
            out: Some(BufWriter::new(file)),
            tmp,
            path,
        })
    }
}

/// A file being written under a temporary name.
#[derive(Debug)]
pub struct Pending {
    out: Option<BufWriter<File>>,
    tmp: PathBuf,
    path: PathBuf,
}

impl Pending {
    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes and renames the file to its final name.
    pub fn commit(mut self) -> Result<PathBuf> {
        let out = self.out.take().expect("a pending file is committed once");
        let file = out
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("{}: cannot write", self.path.display()))?;
        drop(file);
        std::fs::rename(&self.tmp, &self.path)
            .with_context(|| format!("{}: cannot write", self.path.display()))?;
        Ok(self.path.clone())
    }
}

impl Write for Pending {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out.as_mut().expect("not committed").write(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out.as_mut().expect("not committed").flush()
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}
