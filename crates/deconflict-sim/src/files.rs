//! Output files written whole: a temporary file beside the final name, then a rename, so an
//! interrupted run never leaves half a file under the final name. The one writer every
//! crate of the workspace uses (records, campaign results, figures).
//!
//! Temporary files are named `.NAME.PID.SEQ.tmp`. Every one this process has open is listed
//! (see [`remove_temp_files`]), so a signal handler can remove them before the process
//! exits; those of an earlier process that was killed outright (SIGKILL, power loss) are
//! removed by the next [`DirLock::acquire`] of their directory.

use std::collections::BTreeSet;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use crate::error::SimError;

/// The temporary files this process has open, and whether the process is shutting down
/// (no new ones are started then).
struct TempFiles {
    open: BTreeSet<PathBuf>,
    closed: bool,
}

static TEMP_FILES: Mutex<TempFiles> = Mutex::new(TempFiles {
    open: BTreeSet::new(),
    closed: false,
});

fn temp_files() -> MutexGuard<'static, TempFiles> {
    // A panic while the list is held leaves a list that is still right.
    TEMP_FILES.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes every temporary file of an unfinished [`WholeFile`] of this process and refuses
/// new ones from then on; returns the paths removed. For a signal handler that is about to
/// end the process (`deconflict` calls it on SIGINT, SIGTERM and SIGHUP): a `commit` in
/// progress on another thread either completes first or waits, so no file is left half
/// renamed.
pub fn remove_temp_files() -> Vec<PathBuf> {
    let mut files = temp_files();
    files.closed = true;
    let open = std::mem::take(&mut files.open);
    open.into_iter()
        .filter(|tmp| std::fs::remove_file(tmp).is_ok())
        .collect()
    // The guard is dropped here; the caller exits, and a writer that then takes the list
    // finds it closed.
}

/// The buffered sink of a [`WholeFile`]: the temporary file, or (in tests) a file that
/// fails once `room` bytes are written, as a full disk does.
#[derive(Debug)]
enum Sink {
    File(File),
    #[cfg(test)]
    Full {
        file: File,
        room: usize,
    },
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::File(f) => f.write(buf),
            #[cfg(test)]
            Sink::Full { file, room } => {
                if *room == 0 {
                    return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
                }
                let n = buf.len().min(*room);
                *room -= n;
                file.write(&buf[..n])
            }
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::File(f) => f.flush(),
            #[cfg(test)]
            Sink::Full { file, .. } => file.flush(),
        }
    }
}

/// A buffered file that becomes `path` on [`WholeFile::commit`] and is removed if dropped
/// before or if the commit fails (an error, a panic or a full disk on the way leaves nothing
/// behind; a signal handler removes it with [`remove_temp_files`]).
#[derive(Debug)]
pub struct WholeFile {
    out: Option<BufWriter<Sink>>,
    tmp: PathBuf,
    path: PathBuf,
}

impl WholeFile {
    /// Starts writing `path` under a temporary name in the same directory (unique per
    /// process and call, so concurrent writers of one name never share a temporary file).
    pub fn create(path: &Path) -> Result<Self, SimError> {
        Self::create_with(path, Sink::File)
    }

    fn create_with(path: &Path, sink: impl FnOnce(File) -> Sink) -> Result<Self, SimError> {
        static SEQ: AtomicU64 = AtomicU64::new(0);
        let mut name = std::ffi::OsString::from(".");
        name.push(path.file_name().unwrap_or_default());
        name.push(format!(
            ".{}.{}.tmp",
            std::process::id(),
            SEQ.fetch_add(1, Ordering::Relaxed)
        ));
        let tmp = path.with_file_name(name);
        let io = |source| SimError::Io {
            path: path.to_path_buf(),
            source,
        };
        // Listed before it exists, so a signal handler never misses it.
        let mut files = temp_files();
        if files.closed {
            return Err(io(std::io::Error::other("the process is shutting down")));
        }
        let file = File::create(&tmp).map_err(io)?;
        files.open.insert(tmp.clone());
        drop(files);
        Ok(WholeFile {
            out: Some(BufWriter::new(sink(file))),
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the file and renames it to its final name. On failure (a full disk, a
    /// rename refused) the temporary file is removed and the error names the final path.
    pub fn commit(mut self) -> Result<PathBuf, SimError> {
        let io = |source| SimError::Io {
            path: self.path.clone(),
            source,
        };
        let Some(out) = self.out.take() else {
            return Ok(self.path.clone());
        };
        let flushed = out.into_inner().map_err(|e| e.into_error());
        let mut files = temp_files();
        let result = flushed.and_then(|sink| {
            drop(sink);
            std::fs::rename(&self.tmp, &self.path)
        });
        files.open.remove(&self.tmp);
        if result.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        drop(files);
        result.map_err(io)?;
        Ok(self.path.clone())
    }

    fn out(&mut self) -> std::io::Result<&mut BufWriter<Sink>> {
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
            let mut files = temp_files();
            let _ = std::fs::remove_file(&self.tmp);
            files.open.remove(&self.tmp);
        }
    }
}

/// The largest input file read (scenario, campaign, snapshot), bytes: 256 MiB, about four
/// million snapshot rows. Larger files, and endless ones (`/dev/zero`, a pipe that never
/// closes its line), stop with an error instead of filling memory.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The longest line of an input file, bytes: 1 MiB (a snapshot row is under 200 bytes).
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Reads a text input file whole, within [`MAX_INPUT_BYTES`] and [`MAX_LINE_BYTES`]; the
/// error is the file's, with the line where a limit was passed or the text stopped being
/// UTF-8.
pub fn read_input(path: &Path) -> Result<String, SimError> {
    use std::io::Read;
    let fail = |message: String| SimError::file(path, message);
    let mut file = File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut bytes = Vec::new();
    let mut chunk = vec![0u8; 64 << 10];
    let (mut line, mut line_len) = (1usize, 0usize);
    loop {
        let n = match file.read(&mut chunk) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(fail(e.to_string())),
        };
        if (bytes.len() + n) as u64 > MAX_INPUT_BYTES {
            return Err(fail(format!(
                "larger than the input limit of {} MiB",
                MAX_INPUT_BYTES >> 20
            )));
        }
        for &b in &chunk[..n] {
            if b == b'\n' {
                line += 1;
                line_len = 0;
            } else {
                line_len += 1;
                if line_len > MAX_LINE_BYTES {
                    return Err(fail(format!(
                        "line {line}: longer than the limit of {} bytes",
                        MAX_LINE_BYTES
                    )));
                }
            }
        }
        bytes.extend_from_slice(&chunk[..n]);
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        fail(format!("line {line}: not UTF-8 text (byte {at})"))
    })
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
///
/// Taking the lock also clears the directory of the temporary files (`.NAME.PID.SEQ.tmp`)
/// that an earlier process killed outright left behind: they are ours by their name, and no
/// other process can be writing them while we hold the lock. One of a process that is still
/// running (it wrote without the lock) is kept and reported ([`DirLock::stale`]).
#[derive(Debug)]
pub struct DirLock {
    _file: File,
    stale: StaleTemps,
}

/// What [`DirLock::acquire`] found of earlier processes' temporary files.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StaleTemps {
    /// Removed: their process has ended.
    pub removed: Vec<PathBuf>,
    /// Kept: their process (by its id) is still running.
    pub kept: Vec<PathBuf>,
}

impl StaleTemps {
    /// `true` when nothing was found.
    pub fn is_empty(&self) -> bool {
        self.removed.is_empty() && self.kept.is_empty()
    }
}

/// The process id in a temporary file name of ours, `.NAME.PID.SEQ.tmp`.
fn temp_file_pid(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    let mut parts = rest.rsplitn(3, '.');
    let seq = parts.next()?;
    let pid = parts.next()?;
    let stem = parts.next()?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if stem.is_empty() || !digits(seq) || !digits(pid) {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` is running, where the system says (`/proc`); elsewhere every other
/// process counts as ended.
fn process_running(pid: u32) -> bool {
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}

fn sweep_stale_temps(dir: &Path) -> StaleTemps {
    let mut found = StaleTemps::default();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return found;
    };
    let open = temp_files().open.clone();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(temp_file_pid) else {
            continue;
        };
        let path = entry.path();
        if open.contains(&path) || !entry.file_type().is_ok_and(|t| t.is_file()) {
            continue;
        }
        if process_running(pid) {
            found.kept.push(path);
        } else if std::fs::remove_file(&path).is_ok() {
            found.removed.push(path);
        }
    }
    found.removed.sort();
    found.kept.sort();
    found
}

impl DirLock {
    /// Creates `dir` (and its parents) if missing and locks it, or fails at once if another
    /// process (or another lock of this one) holds it; then removes the stale temporary
    /// files of earlier processes ([`DirLock::stale`] lists them).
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
            Ok(()) => Ok(DirLock {
                _file: file,
                stale: sweep_stale_temps(dir),
            }),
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

    /// The temporary files of earlier processes found when the lock was taken.
    pub fn stale(&self) -> &StaleTemps {
        &self.stale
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

    /// Regression (issue 11): a full disk at commit (the buffer's flush fails) left a
    /// 0-byte temporary file behind, since the commit had already taken the buffer the drop
    /// cleans up. Now the error names the final file and nothing is left.
    #[test]
    fn a_full_disk_leaves_no_temporary_file() {
        let dir = std::env::temp_dir().join(format!("deconflict-full-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bench.json");
        for room in [0, 10, 99] {
            let mut f = WholeFile::create_with(&path, |file| Sink::Full { file, room }).unwrap();
            // Small writes stay in the buffer; the failure comes at commit.
            let written = f.write_all(&[b'x'; 100]);
            let result = written.map_err(|source| SimError::Io {
                path: path.clone(),
                source,
            });
            let err = result.and_then(|()| f.commit().map(drop)).unwrap_err();
            assert!(err.to_string().contains("bench.json"), "{err}");
            assert!(!path.exists());
            let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
            assert!(left.is_empty(), "room {room}: left {left:?}");
            assert!(
                !temp_files().open.iter().any(|p| p.starts_with(&dir)),
                "still listed"
            );
        }
        // Larger than the buffer: the failure comes at a write, and the drop cleans up.
        let mut f = WholeFile::create_with(&path, |file| Sink::Full { file, room: 10 }).unwrap();
        assert!(f.write_all(&[b'x'; 100_000]).is_err());
        drop(f);
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Temporary files of a process that has ended are removed when the directory is next
    /// locked; those of a running process, and files that only look alike, are kept.
    #[test]
    fn stale_temporary_files_are_removed_by_the_next_lock() {
        let dir = std::env::temp_dir().join(format!("deconflict-stale-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Above the kernel's pid_max (4194304 at most): no such process.
        let dead = dir.join(".trajectory.csv.4294967295.0.tmp");
        let running = dir.join(format!(".metrics.json.{}.7.tmp", std::process::id()));
        let alike = ["notes.tmp", ".x.12.tmp", ".a.b.c.tmp", "trajectory.csv"];
        for p in [&dead, &running] {
            std::fs::write(p, "half").unwrap();
        }
        for name in alike {
            std::fs::write(dir.join(name), "mine").unwrap();
        }
        let lock = DirLock::acquire(&dir).unwrap();
        assert_eq!(lock.stale().removed, vec![dead.clone()]);
        assert_eq!(lock.stale().kept, vec![running.clone()]);
        assert!(!dead.exists() && running.exists());
        for name in alike {
            assert!(dir.join(name).exists(), "{name} removed");
        }
        drop(lock);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(temp_file_pid(".trajectory.csv.12.3.tmp"), Some(12));
        assert_eq!(temp_file_pid(".trajectory.csv.12.tmp"), None);
    }

    /// A signal handler's cleanup removes every unfinished file and refuses new ones.
    /// (Run in a child process by the CLI's signal tests: here only the listing, since
    /// closing the list would fail the other tests of this binary.)
    #[test]
    fn unfinished_files_are_listed_until_committed_or_dropped() {
        let dir = std::env::temp_dir().join(format!("deconflict-listed-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let a = WholeFile::create(&dir.join("a.csv")).unwrap();
        let b = WholeFile::create(&dir.join("b.csv")).unwrap();
        let listed = |f: &WholeFile| temp_files().open.contains(&f.tmp);
        assert!(listed(&a) && listed(&b));
        let tmp_a = a.tmp.clone();
        a.commit().unwrap();
        assert!(!temp_files().open.contains(&tmp_a));
        let tmp_b = b.tmp.clone();
        drop(b);
        assert!(!temp_files().open.contains(&tmp_b));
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
