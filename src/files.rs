//! Writing result files so that a failed or interrupted run never replaces a good earlier one.
//!
//! Every output is written under a *partial* name beside its final one (`lap.rrd` is written as
//! `lap.partial.rrd`, `run.csv` as `run.partial.csv`: the extension stays, so the viewer or a
//! spreadsheet opens it as it is) and renamed over the final name only when the run has
//! succeeded. A rename within one folder is atomic on POSIX file systems: a reader sees the old
//! file or the whole new one. A run that fails or is killed leaves the old file untouched and
//! its own output, as far as it got, under the partial name.
//!
//! A path that is not a regular file (`/dev/stdout`, a named pipe) is written directly, and a
//! symbolic link to a regular file is replaced at the file it points to, keeping the link.

use std::path::{Path, PathBuf};

/// The word put before the extension of a file being written.
pub const PARTIAL_MARK: &str = "partial";

/// The partial name of `path`: `dir/stem.partial.ext`, or `dir/name.partial` without an
/// extension.
pub fn partial_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = match path.extension() {
        Some(ext) => format!("{stem}.{PARTIAL_MARK}.{}", ext.to_string_lossy()),
        None => format!("{stem}.{PARTIAL_MARK}"),
    };
    path.with_file_name(name)
}

/// An output file being written: where the bytes go now, and where they go on success.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Output {
    /// The file the user named (after following a symbolic link to a regular file).
    target: PathBuf,
    /// Where the bytes are written; `None` when written directly to `target`.
    partial: Option<PathBuf>,
}

impl Output {
    /// Plans writing `path`: beside it under its partial name, or directly when `path` exists
    /// and is not a regular file.
    pub fn new(path: &Path) -> Self {
        let resolved = match std::fs::symlink_metadata(path) {
            Ok(m) if m.file_type().is_symlink() => {
                std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
            }
            _ => path.to_path_buf(),
        };
        let direct = std::fs::metadata(&resolved).is_ok_and(|m| !m.is_file());
        Self {
            partial: (!direct).then(|| partial_path(&resolved)),
            target: resolved,
        }
    }

    /// The path to create and write now.
    pub fn write_path(&self) -> &Path {
        self.partial.as_deref().unwrap_or(&self.target)
    }

    /// The partial file, when there is one.
    pub fn partial(&self) -> Option<&Path> {
        self.partial.as_deref()
    }

    /// The final path.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Renames the finished partial file over the target (nothing to do for a direct write).
    pub fn commit(&self) -> std::io::Result<()> {
        match &self.partial {
            Some(p) => std::fs::rename(p, &self.target),
            None => Ok(()),
        }
    }
}

/// Writes `bytes` under `path`'s partial name and renames the result over it: readers see the
/// old file or the whole new one, never a part.
pub fn write_replacing(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let out = Output::new(path);
    std::fs::write(out.write_path(), bytes)?;
    out.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_the_whole_file_and_leaves_no_partial() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.toml");
        std::fs::write(&p, "old").unwrap();
        write_replacing(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert!(!partial_path(&p).exists());
        assert_eq!(partial_path(&p).file_name().unwrap(), "a.partial.toml");
        assert_eq!(
            partial_path(Path::new("d/noext")).file_name().unwrap(),
            "noext.partial"
        );
    }

    #[test]
    fn a_failed_write_leaves_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        std::fs::write(&p, "old").unwrap();
        // A folder in the way of the partial file makes the write fail.
        std::fs::create_dir(partial_path(&p)).unwrap();
        assert!(write_replacing(&p, b"new").is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_keeps_pointing_at_the_replaced_file() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.csv");
        let link = dir.path().join("link.csv");
        std::fs::write(&real, "old").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_replacing(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_directly() {
        let out = Output::new(Path::new("/dev/null"));
        assert_eq!(out.write_path(), Path::new("/dev/null"));
        assert!(out.partial().is_none());
        out.commit().unwrap();
    }
}
