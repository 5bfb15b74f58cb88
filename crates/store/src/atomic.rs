//! Atomic file replacement: all content goes into a temporary file in the destination's directory,
//! which is closed, synced and renamed over the destination only when writing succeeded. `rename(2)`
//! within one file system is atomic, so a reader (or a crash) sees either the old file or the new one,
//! never a half-written one. The temporary file lives in the same directory because a rename across
//! file systems is a copy and would not be atomic.

use crate::error::{Context, Result, StoreError};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Serialises read-modify-write cycles (study appends) inside one process, so two threads appending
/// to the same study cannot both copy the old file and lose each other's case.
pub(crate) static MODIFY_LOCK: Mutex<()> = Mutex::new(());

fn io_err(path: &Path, source: std::io::Error) -> StoreError {
    StoreError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn temp_path(path: &Path) -> Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| StoreError::Invalid {
        field: "path".into(),
        problem: format!("'{}' does not name a file", path.display()),
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    // Name the destination, not the temporary file, when its directory is not there.
    if !dir.is_dir() {
        return Err(io_err(
            path,
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("the directory {} does not exist", dir.display()),
            ),
        ));
    }
    if path.is_dir() {
        return Err(io_err(
            path,
            std::io::Error::new(std::io::ErrorKind::IsADirectory, "is a directory"),
        ));
    }
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    Ok(dir.join(format!(
        ".{}.{}-{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        n
    )))
}

/// Removes the temporary file on every exit path except a successful rename.
struct TempGuard(Option<PathBuf>);

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = std::fs::remove_file(p);
        }
    }
}

fn finish(tmp: &Path, path: &Path) -> Result<()> {
    // fsync before the rename: otherwise a power cut can leave the new name pointing at empty blocks.
    std::fs::File::open(tmp)
        .and_then(|f| f.sync_all())
        .map_err(|e| io_err(tmp, e))?;
    std::fs::rename(tmp, path).map_err(|e| io_err(path, e))?;
    if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        // Persist the directory entry too; failure to open a directory (some platforms) is harmless.
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// Creates a new HDF5 file at `path` (replacing any existing one) through a temporary file.
/// `fill` writes the content; if it fails, the existing file at `path` is untouched.
pub fn write_atomic<F>(path: impl AsRef<Path>, fill: F) -> Result<()>
where
    F: FnOnce(&hdf5::File) -> Result<()>,
{
    write_through_temp(path.as_ref(), fill, true)
}

/// As [`write_atomic`] without the fsync: the rename still makes the file appear whole or not at all to
/// readers and survives the writer being killed (SIGKILL), but a power cut may lose or truncate it. For
/// files that can be recomputed (a study's journaled cases: a journal file that cannot be read is a case
/// to run again), where an fsync per file would cost more than the computation.
pub fn write_atomic_unsynced<F>(path: impl AsRef<Path>, fill: F) -> Result<()>
where
    F: FnOnce(&hdf5::File) -> Result<()>,
{
    write_through_temp(path.as_ref(), fill, false)
}

fn write_through_temp<F>(path: &Path, fill: F, sync: bool) -> Result<()>
where
    F: FnOnce(&hdf5::File) -> Result<()>,
{
    let tmp = temp_path(path)?;
    let mut guard = TempGuard(Some(tmp.clone()));
    let file = hdf5::File::create(&tmp).ctx(|| format!("creating {}", tmp.display()))?;
    fill(&file)?;
    file.close().ctx(|| format!("closing {}", tmp.display()))?;
    if sync {
        finish(&tmp, path)?;
    } else {
        std::fs::rename(&tmp, path).map_err(|e| io_err(path, e))?;
    }
    guard.0 = None;
    Ok(())
}

/// Writes a text file (CSV, JSON) atomically: a reader sees the old content or all of the new one.
pub fn write_text_atomic(path: impl AsRef<Path>, text: &str) -> Result<()> {
    let path = path.as_ref();
    let tmp = temp_path(path)?;
    let mut guard = TempGuard(Some(tmp.clone()));
    std::fs::write(&tmp, text).map_err(|e| io_err(&tmp, e))?;
    finish(&tmp, path)?;
    guard.0 = None;
    Ok(())
}

/// Read-modify-write of an existing HDF5 file (or a new one if `path` does not exist): the current
/// file is copied to a temporary file, `modify` edits the copy, and the copy replaces the original.
pub fn modify_atomic<F>(path: impl AsRef<Path>, modify: F) -> Result<()>
where
    F: FnOnce(&hdf5::File, bool) -> Result<()>,
{
    let path = path.as_ref();
    let _lock = MODIFY_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = temp_path(path)?;
    let mut guard = TempGuard(Some(tmp.clone()));
    let existed = path.exists();
    let file = if existed {
        std::fs::copy(path, &tmp).map_err(|e| io_err(path, e))?;
        hdf5::File::open_rw(&tmp).ctx(|| format!("opening {}", tmp.display()))?
    } else {
        hdf5::File::create(&tmp).ctx(|| format!("creating {}", tmp.display()))?
    };
    modify(&file, existed)?;
    file.close().ctx(|| format!("closing {}", tmp.display()))?;
    finish(&tmp, path)?;
    guard.0 = None;
    Ok(())
}

/// Opens a file for reading with an error that names it.
pub fn open_read(path: impl AsRef<Path>) -> Result<hdf5::File> {
    let path = path.as_ref();
    if !path.exists() {
        return Err(io_err(
            path,
            std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
        ));
    }
    hdf5::File::open(path).ctx(|| format!("opening {}", path.display()))
}
