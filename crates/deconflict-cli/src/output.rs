//! The output directory: every file is written whole by the engine's one writer
//! ([`deconflict_sim::WholeFile`]: a temporary file in the same directory, renamed over the
//! final name), so a reader never sees half a file.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use deconflict_sim::{write_whole, DirLock, StaleTemps, WholeFile};

/// The note of a run's summary for the files [`OutDir::remove_stale`] removed: empty, or
/// `; removed the earlier trajectories.svg, trajectories.png (not of this run)`.
pub fn removed_note(removed: &[String]) -> String {
    if removed.is_empty() {
        String::new()
    } else {
        format!(
            "; removed the earlier {} (not of this run)",
            removed.join(", ")
        )
    }
}

/// Says on stderr which temporary files of an earlier, killed process [`DirLock::acquire`]
/// removed (or kept, their process still running).
fn report_stale(dir: &Path, stale: &StaleTemps) {
    let names = |paths: &[PathBuf]| {
        let mut text: Vec<String> = (paths.iter().take(3))
            .map(|p| {
                p.file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned()
            })
            .collect();
        if paths.len() > 3 {
            text.push(format!("and {} more", paths.len() - 3));
        }
        text.join(", ")
    };
    let count = |n: usize| {
        if n == 1 {
            "1 temporary file".to_string()
        } else {
            format!("{n} temporary files")
        }
    };
    if !stale.removed.is_empty() {
        eprintln!(
            "warning: {}: removed {} of an earlier run that was killed ({})",
            dir.display(),
            count(stale.removed.len()),
            names(&stale.removed)
        );
    }
    if !stale.kept.is_empty() {
        eprintln!(
            "warning: {}: kept {} of a process that is still running ({}); remove them once it has ended",
            dir.display(),
            count(stale.kept.len()),
            names(&stale.kept)
        );
    }
}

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
        report_stale(path, lock.stale());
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

    /// Removes `DIR/name` for each of `names` that exists (files of an earlier run that this
    /// run did not write, which would no longer match its data); returns the names removed.
    pub fn remove_stale(&self, names: &[String]) -> Result<Vec<String>> {
        let mut removed = Vec::new();
        for name in names {
            let path = self.join(name);
            match std::fs::remove_file(&path) {
                Ok(()) => removed.push(name.clone()),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => {
                    return Err(e).with_context(|| {
                        format!("{}: cannot remove the earlier run's file", path.display())
                    })
                }
            }
        }
        Ok(removed)
    }

    /// A buffered file that becomes `DIR/name` on [`WholeFile::commit`] and is removed if
    /// dropped before.
    pub fn pending(&self, name: &str) -> Result<WholeFile> {
        Ok(WholeFile::create(&self.join(name))?)
    }
}
