//! Atomic file replacement: write a temporary file beside the target, fsync it, rename it over.
//!
//! A reader of the final path sees either the previous file or the complete new one, never a partial
//! write, even if the writer fails, panics or the process is killed (a stray temporary file is the
//! worst case, and it is removed on failure and on panic).

use std::fs::{self, File};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of concurrent writes within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Removes the temporary file unless it was renamed into place.
struct TempGuard {
    path: PathBuf,
    armed: bool,
}

impl Drop for TempGuard {
    fn drop(&mut self) {
        if self.armed {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// Writes `path` atomically: `write` fills a fresh temporary file in the same directory, which is
/// then flushed to disk and renamed over `path`. On any error the previous file is left untouched.
pub fn write_atomically<F>(path: &Path, write: F) -> Result<(), String>
where
    F: FnOnce(&mut File) -> Result<(), String>,
{
    let name = path
        .file_name()
        .ok_or_else(|| format!("{}: not a file path", path.display()))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let tmp_name = format!(
        ".{}.tmp-{}-{}",
        name.to_string_lossy(),
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    );
    let tmp = dir.join(tmp_name);
    let mut file = File::create(&tmp)
        .map_err(|e| format!("{}: cannot create temporary file: {e}", tmp.display()))?;
    let mut guard = TempGuard {
        path: tmp.clone(),
        armed: true,
    };
    write(&mut file).map_err(|e| format!("{}: {e}", path.display()))?;
    file.sync_all()
        .map_err(|e| format!("{}: cannot flush to disk: {e}", tmp.display()))?;
    drop(file);
    fs::rename(&tmp, path)
        .map_err(|e| format!("cannot rename {} to {}: {e}", tmp.display(), path.display()))?;
    guard.armed = false;
    // Make the rename itself durable; not every platform can open a directory, so this is best-effort.
    if let Ok(d) = File::open(&dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("cherenkov-film-atomic-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    fn leftovers(path: &Path) -> Vec<String> {
        let stem = path.file_name().unwrap().to_string_lossy().to_string();
        fs::read_dir(path.parent().unwrap())
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.contains(&stem) && n.contains(".tmp-"))
            .collect()
    }

    #[test]
    fn failed_or_panicking_write_keeps_the_previous_file() {
        let path = scratch("a.bin");
        write_atomically(&path, |f| f.write_all(b"first").map_err(|e| e.to_string())).unwrap();
        let err = write_atomically(&path, |f| {
            f.write_all(b"partial").unwrap();
            Err("interrupted".to_string())
        });
        assert!(err.unwrap_err().contains("interrupted"));
        assert_eq!(fs::read(&path).unwrap(), b"first");
        let panicked = std::panic::catch_unwind(|| {
            let _ = write_atomically(&path, |f| {
                f.write_all(b"partial").unwrap();
                panic!("killed mid-write");
            });
        });
        assert!(panicked.is_err());
        assert_eq!(fs::read(&path).unwrap(), b"first");
        assert!(leftovers(&path).is_empty(), "{:?}", leftovers(&path));
        write_atomically(&path, |f| f.write_all(b"second").map_err(|e| e.to_string())).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        assert!(leftovers(&path).is_empty());
    }

    #[test]
    fn missing_directory_is_an_error() {
        let path = scratch("no-such-dir").join("x.bin");
        assert!(write_atomically(&path, |_| Ok(())).is_err());
        assert!(write_atomically(Path::new("/"), |_| Ok(())).is_err());
    }
}
