//! The output directory: every file is written whole by the engine's one writer
//! ([`deconflict_sim::WholeFile`]: a temporary file in the same directory, renamed over the
//! final name), so a reader never sees half a file.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use deconflict_sim::{write_whole, DirLock, WholeFile};

/// An output directory that exists, locked for this process while the value lives (a
/// second `deconflict` writing it is refused: [`DirLock`]).
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    _lock: DirLock,
}

impl OutDir {
    /// Creates `path` (and its parents) if missing, and locks it.
    pub fn create(path: &Path) -> Result<Self> {
        let lock = DirLock::acquire(path)
            .with_context(|| format!("{}: cannot use the output directory", path.display()))?;
        Ok(OutDir {
            path: path.to_path_buf(),
            _lock: lock,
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
        let path = self.join(name);
        write_whole(&path, bytes)?;
        Ok(path)
    }

    /// Writes a rendered figure as `DIR/stem.svg` and `DIR/stem.png`, each whole.
    pub fn figure(&self, stem: &str, figure: &deconflict_plot::Rendered) -> Result<()> {
        self.write(&format!("{stem}.svg"), figure.svg.as_bytes())?;
        self.write(&format!("{stem}.png"), &figure.png)?;
        Ok(())
    }

    /// A buffered file that becomes `DIR/name` on [`WholeFile::commit`] and is removed if
    /// dropped before.
    pub fn pending(&self, name: &str) -> Result<WholeFile> {
        Ok(WholeFile::create(&self.join(name))?)
    }
}
