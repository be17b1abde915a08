//! One writer per run directory. A process that works on a run holds an advisory lock
//! (`flock`) on the run's `run.lock` for as long as it does; a second process — a resubmitted
//! array task, a second `--resume` — finds the lock held, says who holds it and leaves the run
//! alone, touching none of its files. The kernel drops the lock when its holder dies, however it
//! dies, so a stale lock file (a killed process's) is simply taken over; the note it holds then
//! names the dead holder.

use std::fs::{self, File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::{FrothError, Result};

/// Name of the lock file inside a run directory.
pub const FILE_NAME: &str = "run.lock";

/// A held lock on a run directory; released (and its file removed) when dropped.
#[derive(Debug)]
pub struct RunLock {
    file: File,
    path: PathBuf,
    /// The note of an earlier holder that died without releasing (its file was left behind).
    stale: Option<String>,
}

/// Who holds a lock: the note its holder wrote (`pid N on HOST since TIME`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Holder(pub String);

impl RunLock {
    /// Takes the lock of the run directory `dir` (which must exist), or says who holds it.
    pub fn try_acquire(dir: &Path) -> Result<std::result::Result<RunLock, Holder>> {
        let path = dir.join(FILE_NAME);
        let io = |e| FrothError::io(format!("cannot lock {}", path.display()), e);
        // A releasing holder removes the file; a process that opened it just before then
        // holds a lock on a file no longer there. Locking again on the fresh file settles it.
        for _ in 0..100 {
            let mut file = OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(&path)
                .map_err(io)?;
            match file.try_lock() {
                Ok(()) => {}
                Err(TryLockError::WouldBlock) => {
                    let note = read_note(&mut file);
                    return Ok(Err(Holder(if note.is_empty() {
                        "a process that has not yet said who it is".into()
                    } else {
                        note
                    })));
                }
                Err(TryLockError::Error(e)) => return Err(io(e)),
            }
            if !same_file(&file, &path) {
                continue;
            }
            let previous = read_note(&mut file);
            let note = format!(
                "pid {} on {} since {} UTC",
                std::process::id(),
                hostname(),
                crate::io::clock::utc_stamp()
            );
            file.set_len(0).map_err(io)?;
            file.seek(SeekFrom::Start(0)).map_err(io)?;
            file.write_all(format!("{note}\n").as_bytes()).map_err(io)?;
            file.sync_data().map_err(io)?;
            return Ok(Ok(RunLock {
                file,
                path,
                stale: (!previous.is_empty()).then_some(previous),
            }));
        }
        Err(io(std::io::Error::other(
            "the lock file keeps being replaced under us",
        )))
    }

    /// Takes the lock of `dir`, or fails with [`FrothError::Busy`] naming its holder.
    pub fn acquire(dir: &Path) -> Result<RunLock> {
        Self::try_acquire(dir)?.map_err(|holder| FrothError::Busy {
            path: dir.to_path_buf(),
            holder: holder.0,
        })
    }

    /// The note of a holder that died holding this lock, if there was one.
    pub fn stale_holder(&self) -> Option<&str> {
        self.stale.as_deref()
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        // Removed while still held, so nobody can lock the old file and believe it current;
        // the lock itself goes with the descriptor.
        let _ = fs::remove_file(&self.path);
        let _ = self.file.unlock();
    }
}

fn read_note(file: &mut File) -> String {
    let mut text = String::new();
    let _ = file.seek(SeekFrom::Start(0));
    let _ = file.read_to_string(&mut text);
    text.trim().to_string()
}

#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &File, path: &Path) -> bool {
    path.exists()
}

/// This machine's name, for the lock's note.
fn hostname() -> String {
    fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .or_else(|| std::env::var("HOSTNAME").ok())
        .map(|h| h.trim().to_string())
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "an unnamed host".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_is_refused_until_the_first_lets_go() {
        let tmp = tempfile::tempdir().unwrap();
        let first = RunLock::try_acquire(tmp.path()).unwrap().unwrap();
        assert!(first.stale_holder().is_none());
        let holder = RunLock::try_acquire(tmp.path()).unwrap().unwrap_err();
        assert!(
            holder
                .0
                .starts_with(&format!("pid {} on ", std::process::id())),
            "{holder:?}"
        );
        drop(first);
        assert!(
            !tmp.path().join(FILE_NAME).exists(),
            "released locks leave no file"
        );
        let again = RunLock::try_acquire(tmp.path()).unwrap();
        assert!(again.is_ok());
    }

    #[test]
    fn a_stale_lock_file_is_taken_over_and_named() {
        let tmp = tempfile::tempdir().unwrap();
        fs::write(
            tmp.path().join(FILE_NAME),
            "pid 999999 on gone since then UTC\n",
        )
        .unwrap();
        let lock = RunLock::acquire(tmp.path()).unwrap();
        assert_eq!(
            lock.stale_holder(),
            Some("pid 999999 on gone since then UTC")
        );
    }
}
