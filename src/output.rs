//! Writing result files atomically: each file goes to a temporary name in the same folder and
//! is renamed when complete, so a failed run never leaves a half-written file and the previous
//! results stay intact.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};

/// Writes `contents` to `path` through a temporary file in the same folder, then renames it.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    write_atomic_parts(path, &[contents])
}

/// [`write_atomic`] of the concatenation of `parts`, without joining them in memory first.
pub fn write_atomic_parts(path: &Path, parts: &[&[u8]]) -> Result<()> {
    let file = path.display().to_string();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir)
        .map_err(|e| Error::input(dir.display().to_string(), "", format!("cannot create the folder ({e})")))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        // No fsync: the rename already keeps readers from ever seeing a partial file, and a
        // result file is cheap to recompute after a power cut; fsync would triple the wall time.
        for part in parts {
            f.write_all(part)?;
        }
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        Error::input(file, "", format!("cannot write the file ({e})"))
    })
}

/// Appends `v` to a CSV line in the shortest text that reads back to the same number (Schubfach,
/// the `zmij` crate). Non-finite values are refused before anything is written, so they never
/// reach this point; they would print as `NaN`/`inf`.
#[inline]
pub fn push_number(line: &mut String, buf: &mut zmij::Buffer, v: f64) {
    line.push_str(buf.format(v));
}
