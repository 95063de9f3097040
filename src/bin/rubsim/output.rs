//! Where the results go: the --out directory, checked before any computation, and the files in it.

use rubsim::Error;
use rubsim::report::png::{PNG_SCALE, PngError, png_of_svg};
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

/// Writes the text `contents` to `dir/name` (creating `dir`); returns the path.
pub fn write(dir: &Path, name: &str, contents: &str) -> Result<PathBuf, Error> {
    write_bytes(dir, name, contents.as_bytes())
}

/// Writes `contents` to `dir/name` (creating `dir`); returns the path.
fn write_bytes(dir: &Path, name: &str, contents: &[u8]) -> Result<PathBuf, Error> {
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
/// rendered is left out with a warning (once for a system without fonts), and an older PNG of that
/// name removed: the SVG holds the picture.
pub fn write_picture(dir: &Path, name: &str, drawn: Result<String, String>) -> Result<Vec<PathBuf>, Error> {
    let svg = drawn.map_err(|reason| Error::Output { path: dir.join(name).display().to_string(), reason })?;
    let mut written = vec![write(dir, name, &svg)?];
    let png_name = Path::new(name).with_extension("png").display().to_string();
    match png_of_svg(&svg, PNG_SCALE) {
        Ok(png) => written.push(write_bytes(dir, &png_name, &png)?),
        Err(error) => {
            let stale = dir.join(&png_name);
            let _ = std::fs::remove_file(&stale); // none there is as good
            static WARNED_NO_FONTS: AtomicBool = AtomicBool::new(false);
            if error != PngError::NoFonts {
                eprintln!("warning: {} left out: {error}", stale.display());
            } else if !WARNED_NO_FONTS.swap(true, Ordering::Relaxed) {
                eprintln!("warning: the pictures' PNGs left out, {} the first: {error}", stale.display());
            }
        }
    }
    Ok(written)
}
