//! Where the results go: the --out directory, checked before any computation, and the files in it.

use rubsim::Error;
use std::path::{Path, PathBuf};

/// Creates the output directory and proves it writable by creating and removing a probe file, so that
/// a bad --out fails at once instead of after minutes of computation.
pub fn prepare(out: &Path) -> Result<(), Error> {
    let refuse = |reason: String| Error::Usage(format!("--out {}: {reason}", out.display()));
    if out.exists() && !out.is_dir() {
        return Err(refuse("is a file, not a directory".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| refuse(format!("cannot create the directory ({e})")))?;
    let probe = out.join(format!(".rubsim-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| refuse(format!("cannot write into it ({e})")))?;
    std::fs::remove_file(&probe).map_err(|e| refuse(format!("cannot remove a file from it ({e})")))?;
    Ok(())
}

/// Writes `contents` to `dir/name` (creating `dir`); returns the path.
pub fn write(dir: &Path, name: &str, contents: &str) -> Result<PathBuf, Error> {
    let fail = |path: &Path, e: std::io::Error| Error::Output {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e))?;
    let path = dir.join(name);
    std::fs::write(&path, contents).map_err(|e| fail(&path, e))?;
    Ok(path)
}

/// A drawn picture, or the error naming the file it was for.
pub fn picture(result: Result<String, String>, path: &str) -> Result<String, Error> {
    result.map_err(|reason| Error::Output { path: path.to_string(), reason })
}
