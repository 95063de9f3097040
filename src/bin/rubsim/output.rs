//! Where the results go: the --out directory, checked before any computation, and the files in it.

use rubsim::Error;
use rubsim::report::png::{PNG_SCALE, png_of_svg};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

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

/// Writes a drawn picture to `dir/name` (SVG) and beside it as PNG, for documents that take no SVG;
/// returns the paths. A drawing that failed is an error naming the file. A PNG that cannot be
/// rendered (a system without fonts) is left out with a warning, once: the SVG holds the picture.
pub fn write_picture(dir: &Path, name: &str, drawn: Result<String, String>) -> Result<Vec<PathBuf>, Error> {
    let svg = drawn.map_err(|reason| Error::Output { path: dir.join(name).display().to_string(), reason })?;
    let mut written = vec![write(dir, name, &svg)?];
    let png_name = Path::new(name).with_extension("png");
    match png_of_svg(&svg, PNG_SCALE) {
        Ok(png) => {
            let path = dir.join(&png_name);
            std::fs::write(&path, png)
                .map_err(|e| Error::Output { path: path.display().to_string(), reason: e.to_string() })?;
            written.push(path);
        }
        Err(reason) => {
            static WARNED: AtomicBool = AtomicBool::new(false);
            if !WARNED.swap(true, Ordering::Relaxed) {
                eprintln!(
                    "warning: pictures written as SVG only, {} and the others left out: {reason}",
                    png_name.display()
                );
            }
        }
    }
    Ok(written)
}
