//! Replacing a file atomically: a reader sees the old content or the new, never a
//! mix, and a failed write leaves the old file untouched.

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes `bytes` to `path`: into a new temporary file in the same folder, synced to
/// disk, then renamed over `path`. With `backup`, an existing file is first kept as
/// `<path>.bak` (replacing an older backup, itself atomically). A symbolic link at
/// `path` is followed (the file it points to is replaced, the link kept). The file's
/// permissions are kept. On failure no temporary file is left behind.
pub(crate) fn write_replacing(path: &Path, bytes: &[u8], backup: bool) -> io::Result<()> {
    let target = resolve_link(path);
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target.file_name().ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "the path names no file"))?.to_string_lossy().into_owned();
    let existing = match fs::metadata(&target) {
        Ok(m) if m.is_file() => Some(m),
        // A FIFO, device, socket or folder is never replaced by a regular file.
        Ok(m) => {
            let what = if m.is_dir() { "a folder" } else { "not a regular file (a pipe, device or socket)" };
            return Err(io::Error::new(io::ErrorKind::InvalidInput, format!("{} is {what}: refusing to replace it", target.display())));
        }
        Err(_) => None,
    };

    let tmp = temp_path(&dir, &name);
    let result = (|| {
        let mut file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        file.write_all(bytes)?;
        if let Some(meta) = &existing {
            file.set_permissions(meta.permissions())?;
        }
        file.sync_all()?;
        drop(file);
        if backup && existing.is_some() {
            keep_backup(&target, &dir, &name)?;
        }
        fs::rename(&tmp, &target)?;
        sync_dir(&dir);
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// `Err` saying why `out` cannot be a command's output file: it is one of the
/// command's `inputs` (the same file, through any path or link — a command must not
/// overwrite what it reads), or it exists and is not a regular file (a pipe, device,
/// socket or folder is never replaced). Checked before the work starts.
pub(crate) fn check_output(out: &Path, inputs: &[&Path]) -> Result<(), String> {
    let Ok(out_real) = fs::canonicalize(out) else { return Ok(()) }; // does not exist yet
    if inputs.iter().any(|input| fs::canonicalize(input).is_ok_and(|p| p == out_real)) {
        return Err(format!("{} is also an input of this command: refusing to overwrite it (choose another output file)", out.display()));
    }
    match fs::metadata(&out_real) {
        Ok(m) if m.is_dir() => Err(format!("{} is a folder, not a file", out.display())),
        Ok(m) if !m.is_file() => Err(format!("{} is not a regular file (a pipe, device or socket): refusing to replace it", out.display())),
        _ => Ok(()),
    }
}

/// Makes `<target>.bak` a copy of `target` (a hard link where the file system allows),
/// swapped in by a rename so an older backup is never half replaced.
fn keep_backup(target: &Path, dir: &Path, name: &str) -> io::Result<()> {
    let bak = dir.join(format!("{name}.bak"));
    let tmp = temp_path(dir, &format!("{name}.bak"));
    let result = fs::hard_link(target, &tmp).or_else(|_| fs::copy(target, &tmp).and_then(|_| File::open(&tmp)?.sync_all())).and_then(|_| fs::rename(&tmp, &bak));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// A fresh hidden name next to the file: `.<name>.tmp.<pid>.<n>`.
fn temp_path(dir: &Path, name: &str) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    dir.join(format!(".{name}.tmp.{}.{n}", std::process::id()))
}

/// The file a symbolic link points to (the path itself when it is no link or dangles).
fn resolve_link(path: &Path) -> PathBuf {
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
        _ => path.to_path_buf(),
    }
}

/// Syncs the folder so the rename itself is durable (best effort; not on every platform).
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        v.sort();
        v
    }

    #[test]
    fn writes_then_replaces_keeping_one_backup() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        write_replacing(&p, b"one", true).unwrap();
        assert_eq!(names(dir.path()), ["a.json"]);
        write_replacing(&p, b"two", true).unwrap();
        write_replacing(&p, b"three", true).unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"three");
        assert_eq!(fs::read(dir.path().join("a.json.bak")).unwrap(), b"two");
        assert_eq!(names(dir.path()), ["a.json", "a.json.bak"]);
    }

    #[test]
    fn a_failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("missing-folder").join("a.json");
        assert!(write_replacing(&p, b"x", true).is_err());
        assert!(names(dir.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn follows_a_symlink() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.json");
        fs::write(&real, b"old").unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_replacing(&link, b"new", false).unwrap();
        assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(fs::read(&real).unwrap(), b"new");
    }
}
