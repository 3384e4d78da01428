//! Writing result files atomically: each file goes to a temporary name in the same folder and
//! is renamed when the whole run has succeeded ([`Batch::commit`]), so a failed run never leaves a
//! half-written file and the previous results stay intact. An interrupted run (Ctrl-C, SIGTERM)
//! removes its temporary files too, once [`remove_temporaries_on_interrupt`] is installed. And
//! reading a file with a one-line error naming it ([`read_text`]).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{Error, Result};

/// Temporary files not yet committed or removed, with the folders their creation made: what an
/// interrupt handler must take away.
static PENDING: Mutex<Vec<(PathBuf, Vec<PathBuf>)>> = Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<(PathBuf, Vec<PathBuf>)>> {
    PENDING.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Removes `tmp`, then the `dirs` (innermost first) as long as they are empty.
fn remove_with_dirs(tmp: &Path, dirs: &[PathBuf]) {
    let _ = std::fs::remove_file(tmp);
    for dir in dirs {
        if std::fs::remove_dir(dir).is_err() {
            break;
        }
    }
}

/// Installs a handler for Ctrl-C and SIGTERM that removes every temporary result file of this
/// process (and the folders creating them made) and exits with code 130. For the command line;
/// a library user with a handler of its own can ignore it.
#[cfg(feature = "cli")]
pub fn remove_temporaries_on_interrupt() {
    let _ = ctrlc::set_handler(|| {
        for (tmp, dirs) in pending().drain(..) {
            remove_with_dirs(&tmp, &dirs);
        }
        eprintln!("error: interrupted; no result written");
        std::process::exit(130);
    });
}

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

/// Creates the folder `dir` and whichever of its ancestors are missing, one at a time, and
/// returns those this call created, innermost first. Going component by component (rather than
/// judging from the path's text) keeps `a/../b` from being mistaken for a folder we made.
fn create_dirs(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut created = Vec::new();
    let mut at = PathBuf::new();
    for part in dir.components() {
        at.push(part);
        match std::fs::create_dir(&at) {
            Ok(()) => created.push(at.clone()),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
            // Roots, prefixes and `..` of an existing path cannot be created and need not be.
            Err(_) if at.is_dir() => {}
            Err(e) => {
                created.reverse();
                remove_with_dirs(Path::new(""), &created);
                return Err(e);
            }
        }
    }
    if !dir.is_dir() {
        created.reverse();
        remove_with_dirs(Path::new(""), &created);
        return Err(std::io::Error::other("something that is not a folder is in the way"));
    }
    created.reverse();
    Ok(created)
}

impl AtomicFile {
    /// Creates the temporary file for `path` (and its folder if missing).
    pub fn create(path: &Path) -> Result<AtomicFile> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let created_dirs = create_dirs(&dir)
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
        pending().push((out.tmp.clone(), out.created_dirs.clone()));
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
        let name = self
            .tmp
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let aside = self.tmp.with_file_name(name.replacen(".tmp", ".old", 1));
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
            remove_with_dirs(&self.tmp, &self.created_dirs);
        }
        pending().retain(|(tmp, _)| *tmp != self.tmp);
    }
}

/// Writes `contents` under a temporary name for `path`, to be committed later with the others
/// of the run ([`Batch`]).
pub fn prepare(path: &Path, contents: &[u8]) -> Result<AtomicFile> {
    let mut f = AtomicFile::create(path)?;
    f.write(contents)?;
    Ok(f)
}

/// The files of one run, prepared under temporary names and put in place together by
/// [`Batch::commit`]. Dropped uncommitted, or when a rename fails, the files not yet in place
/// are removed, and then the folders made for them (a folder made for several, the plots, is
/// empty only once all of them are gone).
#[derive(Debug, Default)]
pub struct Batch(Vec<AtomicFile>);

impl Batch {
    /// Adds a prepared file.
    pub fn push(&mut self, file: AtomicFile) {
        self.0.push(file);
    }

    /// Adds prepared files.
    pub fn extend(&mut self, files: impl IntoIterator<Item = AtomicFile>) {
        self.0.extend(files);
    }

    /// Renames every file into place, in the order they were added.
    pub fn commit(mut self) -> Result<()> {
        let files = std::mem::take(&mut self.0);
        let mut files = files.into_iter();
        while let Some(f) = files.next() {
            if let Err(e) = f.commit() {
                self.0 = files.collect();
                return Err(e);
            }
        }
        Ok(())
    }
}

impl Drop for Batch {
    fn drop(&mut self) {
        // Every temporary file first, then the folders they made (several files may share one).
        let mut dirs: Vec<PathBuf> = self
            .0
            .iter_mut()
            .flat_map(|f| std::mem::take(&mut f.created_dirs))
            .collect();
        self.0.clear();
        // Deepest first, so a folder is empty when its turn comes.
        dirs.sort_by_key(|d| std::cmp::Reverse(d.components().count()));
        dirs.dedup();
        for d in dirs {
            let _ = std::fs::remove_dir(d);
        }
    }
}

/// Writes `contents` to `path` through a temporary file in the same folder, then renames it.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    prepare(path, contents)?.commit()
}

/// The file at `path` as text, with its name as given for messages; a missing or unreadable file
/// is one line naming it.
pub fn read_text(path: &Path) -> Result<(String, String)> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        let why = match e.kind() {
            std::io::ErrorKind::NotFound => "no such file".to_string(),
            _ => format!("cannot read the file ({e})"),
        };
        Error::input(&file, "", why)
    })?;
    Ok((file, text))
}

/// Appends `x` exactly as `format!("{x}")` would for magnitudes in [1e-4, 1e15) and zero, and as
/// `format!("{x:e}")` otherwise (`1.5e-7`), so that no number spells out hundreds of zeros: the
/// shortest digits that read back to the same `f64`, found by `zmij` (Schubfach) instead of the
/// standard library's Grisu, about five times faster, and laid out the standard library's way so
/// the files keep their bytes. `tests/it/number_text.rs` compares the two on millions of values.
pub fn push_shortest(out: &mut String, buf: &mut zmij::Buffer, x: f64) {
    if x == 0.0 {
        out.push_str(if x.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    if !x.is_finite() {
        out.push_str(buf.format(x));
        return;
    }
    if ambiguous(x) {
        // The standard library and Schubfach break exact ties differently (up, and to even):
        // the rare number where a tie can occur is written by the standard library itself.
        if (1e-4..1e15).contains(&x.abs()) {
            let _ = std::fmt::Write::write_fmt(out, format_args!("{x}"));
        } else {
            let _ = std::fmt::Write::write_fmt(out, format_args!("{x:e}"));
        }
        return;
    }
    let text = buf.format_finite(x);
    // Plain digits with a fraction are laid out as the standard library lays them out for the
    // magnitudes it writes plainly: taken as they are.
    if (1e-4..1e15).contains(&x.abs()) && !text.contains(['e', 'E']) && !text.ends_with(".0") && text.contains('.') {
        out.push_str(text);
        return;
    }
    let (digits, point) = decimal_digits(text);
    let mut line = [0u8; 48];
    let mut n = 0;
    let mut put = |bytes: &[u8]| {
        line[n..n + bytes.len()].copy_from_slice(bytes);
        n += bytes.len();
    };
    if x < 0.0 {
        put(b"-");
    }
    let d = &digits.0[..digits.1];
    let len = d.len() as i32;
    if (1e-4..1e15).contains(&x.abs()) {
        if point <= 0 {
            put(b"0.");
            for _ in 0..-point {
                put(b"0");
            }
            put(d);
        } else if point >= len {
            put(d);
            for _ in 0..point - len {
                put(b"0");
            }
        } else {
            put(&d[..point as usize]);
            put(b".");
            put(&d[point as usize..]);
        }
    } else {
        put(&d[..1]);
        if len > 1 {
            put(b".");
            put(&d[1..]);
        }
        put(b"e");
        let mut exp = itoa_buffer(point - 1);
        put(exp.text());
    }
    out.push_str(std::str::from_utf8(&line[..n]).expect("ASCII digits"));
}

/// The significant digits (no leading or trailing zeros) of a finite, nonzero number's text as
/// `zmij` writes it (`-1.25`, `1.5e-7`, `12e20`), and where the decimal point goes: the value is
/// `0.DIGITS × 10^point`.
fn decimal_digits(text: &str) -> (([u8; 24], usize), i32) {
    let text = text.strip_prefix('-').unwrap_or(text);
    let (mantissa, exp) = match text.find(['e', 'E']) {
        Some(at) => (
            &text[..at],
            text[at + 1..].parse::<i32>().expect("zmij writes an integer exponent"),
        ),
        None => (text, 0),
    };
    let mut digits = [0u8; 24];
    let mut len = 0;
    let mut point = exp;
    let mut before_point = true;
    for &c in mantissa.as_bytes() {
        if c == b'.' {
            before_point = false;
            continue;
        }
        if len == 0 && c == b'0' {
            // A leading zero: after the point it moves the point left, before it it is nothing.
            if !before_point {
                point -= 1;
            }
            continue;
        }
        if before_point {
            point += 1;
        }
        digits[len] = c;
        len += 1;
    }
    while len > 1 && digits[len - 1] == b'0' {
        len -= 1;
    }
    ((digits, len), point)
}

/// A small signed integer's decimal text, without allocating.
struct SmallInt {
    bytes: [u8; 8],
    start: usize,
}

impl SmallInt {
    fn text(&mut self) -> &[u8] {
        &self.bytes[self.start..]
    }
}

fn itoa_buffer(v: i32) -> SmallInt {
    let mut bytes = [0u8; 8];
    let mut at = bytes.len();
    let mut m = v.unsigned_abs();
    loop {
        at -= 1;
        bytes[at] = b'0' + (m % 10) as u8;
        m /= 10;
        if m == 0 {
            break;
        }
    }
    if v < 0 {
        at -= 1;
        bytes[at] = b'-';
    }
    SmallInt { bytes, start: at }
}

/// True when the shortest digits of `x` might be decided by an exact tie: `x` itself, or the
/// midpoint to a neighbouring `f64`, has a decimal expansion of at most 18 significant digits
/// (a short dyadic fraction such as 0.5, or a large integer). Everywhere else the shortest
/// round-tripping digits closest to `x` are unique, so any correct algorithm writes the same.
fn ambiguous(x: f64) -> bool {
    let a = x.abs();
    if a >= 9_007_199_254_740_992.0 {
        return true;
    }
    let bits = a.to_bits();
    let (raw_exp, fraction) = ((bits >> 52) as i32, bits & ((1 << 52) - 1));
    let (m, k) = if raw_exp == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), raw_exp - 1075)
    };
    (k < 0 && short_decimal(m, k)) || short_decimal(2 * m + 1, k - 1) || short_decimal(2 * m - 1, k - 1)
}

/// True when `m · 2^k` has at most 18 significant decimal digits (conservatively true for
/// `k ≥ 0`).
fn short_decimal(m: u64, k: i32) -> bool {
    if m == 0 {
        return false;
    }
    let zeros = m.trailing_zeros();
    let (m, k) = (m >> zeros, k + zeros as i32);
    if k >= 0 {
        return true;
    }
    // m odd: m · 2^k = m · 5^j / 10^j, whose digits are those of m · 5^j (no trailing zero).
    let j = k.unsigned_abs();
    // 5^26 alone has 19 digits.
    if j >= 26 {
        return false;
    }
    5u128
        .checked_pow(j)
        .and_then(|p| p.checked_mul(u128::from(m)))
        .is_some_and(|v| v < 1_000_000_000_000_000_000)
}
