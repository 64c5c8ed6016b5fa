//! Output files written whole: a temporary file beside the final name, then a rename, so an
//! interrupted run never leaves half a file under the final name. The one writer every
//! crate of the workspace uses (records, campaign results, figures).

use std::fs::{File, OpenOptions, TryLockError};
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

/// The lock file [`DirLock`] holds in an output directory.
pub const LOCK_FILE: &str = ".deconflict.lock";

/// An exclusive lock on an output directory, held while the value lives: two processes
/// writing one directory would interleave its rows (a campaign's `results.csv`) or its
/// files, so the second is refused with an error naming the directory. The lock is the
/// operating system's advisory file lock on `DIR/.deconflict.lock`, released when the value
/// is dropped or the process ends (however it ends).
#[derive(Debug)]
pub struct DirLock {
    _file: File,
}

impl DirLock {
    /// Creates `dir` (and its parents) if missing and locks it, or fails at once if another
    /// process (or another lock of this one) holds it.
    pub fn acquire(dir: &Path) -> Result<Self, SimError> {
        let io = |source| SimError::Io {
            path: dir.to_path_buf(),
            source,
        };
        std::fs::create_dir_all(dir).map_err(io)?;
        let file = OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(dir.join(LOCK_FILE))
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => Ok(DirLock { _file: file }),
            Err(TryLockError::WouldBlock) => Err(SimError::invalid(
                "out",
                format!(
                    "{}: another deconflict process is writing this directory; wait for it or \
                     choose another --out",
                    dir.display()
                ),
            )),
            Err(TryLockError::Error(e)) => Err(io(e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression (issue 11): two writers of one directory both went ahead and doubled its
    /// rows. The second lock is refused while the first lives, and granted after.
    #[test]
    fn a_directory_has_one_writer_at_a_time() {
        let dir = std::env::temp_dir().join(format!("deconflict-lock-{}", std::process::id()));
        let first = DirLock::acquire(&dir).unwrap();
        let second = DirLock::acquire(&dir).unwrap_err().to_string();
        assert!(second.contains("another deconflict process"), "{second}");
        assert!(second.contains(&dir.display().to_string()), "{second}");
        drop(first);
        let third = DirLock::acquire(&dir);
        assert!(third.is_ok(), "released on drop: {third:?}");
        drop(third);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A file written whole appears at once, and a dropped one leaves nothing.
    #[test]
    fn whole_files_appear_at_once_or_not_at_all() {
        let dir = std::env::temp_dir().join(format!("deconflict-whole-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.txt");
        let mut f = WholeFile::create(&path).unwrap();
        f.write_all(b"half").unwrap();
        assert!(!path.exists(), "visible before commit");
        drop(f);
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            0,
            "temporary file left"
        );
        write_whole(&path, b"whole").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"whole");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
