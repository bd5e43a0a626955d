//! Writing result files so that a failure never leaves half a file.

use std::path::{Path, PathBuf};

/// The temporary name `path` is written under first: the full file name plus `.tmp`, beside it.
fn temporary(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes `bytes` beside `path` and renames the result over it: readers see the old file or the
/// whole new one, never a part.
pub fn write_replacing(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temporary(path);
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}

#[cfg(test)]
mod tests {
    #[test]
    fn replaces_the_whole_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.toml");
        std::fs::write(&p, "old").unwrap();
        super::write_replacing(&p, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert!(!super::temporary(&p).exists());
        assert_eq!(super::temporary(&p).file_name().unwrap(), "a.toml.tmp");
    }
}
