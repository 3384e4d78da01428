//! Writing result files atomically: each file goes to a temporary name in the same folder and
//! is renamed when complete, so a failed run never leaves a half-written file and the previous
//! results stay intact.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// A file being written under a temporary name beside its final one. [`AtomicFile::commit`]
/// renames it into place; dropped uncommitted (an error, a failed solve) it is removed, and so are
/// the folders that creating it created, as long as they are empty.
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    file: Option<std::fs::File>,
    committed: bool,
    /// The folders creating this file created, innermost first.
    created_dirs: Vec<PathBuf>,
}

impl AtomicFile {
    /// Creates the temporary file for `path` (and its folder if missing).
    pub fn create(path: &Path) -> Result<AtomicFile> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let created_dirs: Vec<PathBuf> = dir
            .ancestors()
            .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
            .map(Path::to_path_buf)
            .collect();
        std::fs::create_dir_all(&dir)
            .map_err(|e| Error::input(dir.display().to_string(), "", format!("cannot create the folder ({e})")))?;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
        let mut out = AtomicFile {
            path: path.to_path_buf(),
            tmp,
            file: None,
            committed: false,
            created_dirs,
        };
        out.file = Some(std::fs::File::create(&out.tmp).map_err(|e| out.error(e))?);
        Ok(out)
    }

    /// Appends `bytes`.
    pub fn write(&mut self, bytes: &[u8]) -> Result<()> {
        let file = self.file.as_mut().expect("written before commit");
        // No fsync: the rename already keeps readers from ever seeing a partial file, and a
        // result file is cheap to recompute after a power cut; fsync would triple the wall time.
        file.write_all(bytes).map_err(|e| {
            let file = self.path.display().to_string();
            Error::input(file, "", format!("cannot write the file ({e})"))
        })
    }

    /// Renames the complete file into place.
    pub fn commit(mut self) -> Result<()> {
        drop(self.file.take());
        // An earlier file is first moved aside and removed after the new one is in place, rather
        // than renamed over: ext4 writes a file renamed over another back to disk there and then
        // (its `auto_da_alloc` safeguard), about 5 ms for an 11 MB trajectory, more than the
        // rest of the commit. Readers still never see a partial file; for the instant between the
        // two renames they see none.
        let aside = self.tmp.with_extension("old");
        let moved_aside = std::fs::symlink_metadata(&self.path).is_ok_and(|m| m.is_file())
            && std::fs::rename(&self.path, &aside).is_ok();
        if let Err(e) = std::fs::rename(&self.tmp, &self.path) {
            if moved_aside {
                let _ = std::fs::rename(&aside, &self.path);
            }
            return Err(self.error(e));
        }
        if moved_aside {
            let _ = std::fs::remove_file(&aside);
        }
        self.committed = true;
        Ok(())
    }

    fn error(&self, e: std::io::Error) -> Error {
        Error::input(
            self.path.display().to_string(),
            "",
            format!("cannot write the file ({e})"),
        )
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        drop(self.file.take());
        if !self.committed {
            let _ = std::fs::remove_file(&self.tmp);
            for dir in &self.created_dirs {
                if std::fs::remove_dir(dir).is_err() {
                    break;
                }
            }
        }
    }
}

/// Writes `contents` to `path` through a temporary file in the same folder, then renames it.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write(contents)?;
    f.commit()
}

/// Appends `v` to a CSV line in the shortest text that reads back to the same number (Schubfach,
/// the `zmij` crate). Non-finite values are refused before anything is written, so they never
/// reach this point; they would print as `NaN`/`inf`.
#[inline]
pub fn push_number(line: &mut String, buf: &mut zmij::Buffer, v: f64) {
    line.push_str(buf.format(v));
}
