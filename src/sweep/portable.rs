//! Sweeps that cross processes and machines (a Dask or Ray worker, through the Python
//! package): a [`Study`] and a [`Grid`] as bytes that carry every file the study read (the task
//! text, its document with the crew and suit files in place, the robot file's text, the samples
//! files' texts), so that the receiving side reads no file; the solving of a chosen list of
//! variants ([`run_variants`]); rows as bytes, each its `sweep.csv` line and its warnings, read
//! back into the same rows (numbers are written in the shortest text that reads back to the
//! same value); and the two files of the whole sweep from the rows of every part ([`files`]),
//! the same bytes `evasolve sweep` writes.
//!
//! Each byte form starts with `evasolve`, its kind and [`VERSION`]; a reader refuses another
//! kind or version with a one-line error rather than reading it wrongly.

use std::path::{Path, PathBuf};

use super::keys::Key;
use super::range::{Axis, Grid};
use super::study::{Row, Study};
use super::table::{self, Meta};
use crate::error::{Error, Result};
use crate::task::{self, SampleFiles};
use crate::units::Dim;

/// The version of the byte forms written here.
pub const VERSION: u64 = 3;

/// The first field of every byte form.
const MAGIC: &str = "evasolve";

/// Writes a byte form: length-prefixed UTF-8 strings and little-endian numbers.
#[derive(Debug, Default)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    /// A byte form of `kind` (`study`, `grid`, `rows`, ...), at [`VERSION`].
    pub fn new(kind: &str) -> Writer {
        let mut w = Writer::default();
        w.str(MAGIC).str(kind).u64(VERSION);
        w
    }

    pub fn u64(&mut self, v: u64) -> &mut Self {
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A count (of bytes, numbers or texts; [`Reader::count`] checks it against the bytes left).
    pub fn count(&mut self, v: usize) -> &mut Self {
        self.u64(v as u64)
    }

    /// A number, by its exact bits.
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.u64(v.to_bits())
    }

    pub fn f64s(&mut self, v: &[f64]) -> &mut Self {
        self.count(v.len());
        v.iter().for_each(|&x| {
            self.f64(x);
        });
        self
    }

    pub fn str(&mut self, s: &str) -> &mut Self {
        self.count(s.len());
        self.buf.extend_from_slice(s.as_bytes());
        self
    }

    /// Another byte form, nested.
    pub fn bytes(&mut self, b: &[u8]) -> &mut Self {
        self.count(b.len());
        self.buf.extend_from_slice(b);
        self
    }

    pub fn strs(&mut self, v: &[String]) -> &mut Self {
        self.count(v.len());
        v.iter().for_each(|s| {
            self.str(s);
        });
        self
    }

    /// The bytes written.
    pub fn finish(self) -> Vec<u8> {
        self.buf
    }
}

/// Reads a byte form that [`Writer`] wrote.
#[derive(Debug)]
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    kind: String,
}

impl<'a> Reader<'a> {
    /// Starts reading `bytes`, refused unless they are a byte form of `kind` at [`VERSION`].
    pub fn new(bytes: &'a [u8], kind: &str) -> Result<Reader<'a>> {
        let mut r = Reader {
            bytes,
            at: 0,
            kind: kind.to_string(),
        };
        let magic = r.str().ok();
        let found = r.str().ok();
        if magic.as_deref() != Some(MAGIC) || found.as_deref() != Some(kind) {
            return Err(r.bad("these are not the bytes of an evasolve object of this kind"));
        }
        let version = r.u64()?;
        if version != VERSION {
            return Err(r.bad(&format!(
                "written at version {version}, and this evasolve reads version {VERSION}: use the same evasolve on both sides"
            )));
        }
        Ok(r)
    }

    /// An error naming the state being read.
    pub fn bad(&self, msg: &str) -> Error {
        Error::input("", format!("the {} state", self.kind), msg)
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| self.bad(&format!("cut short at byte {}", self.at)))?;
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    pub fn u64(&mut self) -> Result<u64> {
        let b = self.take(8)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    /// A count (of bytes, numbers or texts), refused when larger than the bytes left could hold.
    pub fn count(&mut self) -> Result<usize> {
        let v = self.u64()?;
        if v > (self.bytes.len() - self.at) as u64 {
            return Err(self.bad(&format!(
                "a count of {v} at byte {} is more than the bytes left",
                self.at
            )));
        }
        Ok(v as usize)
    }

    pub fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_bits(self.u64()?))
    }

    pub fn f64s(&mut self) -> Result<Vec<f64>> {
        let n = self.count()?;
        (0..n).map(|_| self.f64()).collect()
    }

    pub fn str(&mut self) -> Result<String> {
        let n = self.count()?;
        let at = self.at;
        let b = self.take(n)?;
        String::from_utf8(b.to_vec()).map_err(|_| self.bad(&format!("the text at byte {at} is not UTF-8")))
    }

    pub fn bytes(&mut self) -> Result<&'a [u8]> {
        let n = self.count()?;
        self.take(n)
    }

    pub fn strs(&mut self) -> Result<Vec<String>> {
        let n = self.count()?;
        (0..n).map(|_| self.str()).collect()
    }

    /// Checks that every byte was read.
    pub fn end(&self) -> Result<()> {
        if self.at != self.bytes.len() {
            return Err(self.bad(&format!("{} bytes left over", self.bytes.len() - self.at)));
        }
        Ok(())
    }
}

/// A path as text (lossy only for a path that is not UTF-8).
fn path_text(p: &Path) -> String {
    p.to_string_lossy().into_owned()
}

impl Study {
    /// The study as bytes that carry every file it read. The samples files' texts are read
    /// again here (the study keeps them parsed), so call this where the task's files are.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut w = Writer::new("study");
        w.str(&self.file).str(&self.text).str(&path_text(&self.dir));
        w.str(&path_text(&self.task.robot_file)).str(&self.robot_text);
        w.str(&self.doc_text);
        write_samples(&mut w, &self.samples)?;
        Ok(w.finish())
    }

    /// The study that [`Study::to_bytes`] wrote, built without reading a file: its variants
    /// give the rows the original gives. Its `task` is built from the document, so its
    /// warnings name keys where the file's name lines.
    pub fn from_bytes(bytes: &[u8]) -> Result<Study> {
        let mut r = Reader::new(bytes, "study")?;
        let (file, text, dir) = (r.str()?, r.str()?, PathBuf::from(r.str()?));
        let (robot_file, robot_text) = (r.str()?, r.str()?);
        let doc_text = r.str()?;
        let samples = read_samples(&mut r)?;
        r.end()?;
        let yaml = |t: &str, what: &str| {
            serde_yaml::from_str(t).map_err(|e| Error::input(&file, what, format!("cannot be read as YAML ({e})")))
        };
        let original = yaml(&text, "")?;
        let doc = yaml(&doc_text, "the document with its files in place")?;
        let robot = crate::parsers::urdf::parse(&robot_text, &robot_file)?;
        let task = task::from_value_with(&doc, &file, &dir, Some(&robot), &samples)?;
        let base_warnings = task::from_value_with(&doc, &file, &dir, Some(&task.model), &samples)?.warnings;
        Ok(Study {
            file,
            text,
            dir,
            model: task.model.clone(),
            robot_text,
            task,
            doc,
            doc_text,
            original,
            samples,
            base_warnings,
            reuse: true,
        })
    }
}

/// The texts of the samples files `samples` holds, read again, by their path.
pub fn write_samples(w: &mut Writer, samples: &SampleFiles) -> Result<()> {
    let paths: Vec<&Path> = samples.paths().collect();
    w.count(paths.len());
    for p in paths {
        let (_, text) = task::read_text(p)?;
        w.str(&path_text(p)).str(&text);
    }
    Ok(())
}

/// The samples files that [`write_samples`] wrote, parsed.
pub fn read_samples(r: &mut Reader<'_>) -> Result<SampleFiles> {
    let mut samples = SampleFiles::default();
    for _ in 0..r.count()? {
        let (path, text) = (r.str()?, r.str()?);
        samples.insert_text(PathBuf::from(path), &text)?;
    }
    Ok(samples)
}

/// The code of a unit kind in the byte forms.
fn dim_code(d: Dim) -> u64 {
    match d {
        Dim::Plain => 0,
        Dim::Angle => 1,
        Dim::Length => 2,
        Dim::Time => 3,
        Dim::Rate => 4,
        Dim::Mass => 5,
    }
}

const DIMS: [Dim; 6] = [Dim::Plain, Dim::Angle, Dim::Length, Dim::Time, Dim::Rate, Dim::Mass];

/// A grid as bytes: each key with its values' exact bits and unit kind.
pub fn grid_to_bytes(grid: &Grid) -> Vec<u8> {
    let mut w = Writer::new("grid");
    w.count(grid.axes.len());
    for a in &grid.axes {
        w.str(&a.key).f64s(&a.values).u64(dim_code(a.dim));
    }
    w.finish()
}

/// The grid that [`grid_to_bytes`] wrote.
pub fn grid_from_bytes(bytes: &[u8]) -> Result<Grid> {
    let mut r = Reader::new(bytes, "grid")?;
    let mut axes = Vec::new();
    for _ in 0..r.count()? {
        let (key, values) = (r.str()?, r.f64s()?);
        let code = r.u64()?;
        let dim = *DIMS
            .get(code as usize)
            .ok_or_else(|| r.bad(&format!("unit kind {code} is unknown")))?;
        axes.push(Axis { key, values, dim });
    }
    r.end()?;
    Grid::new(axes)
}

/// The unit kind of `axis`'s values for `key`, refused when the values are written in a unit
/// that the key does not take (a time for an angle).
pub fn axis_dim(study: &Study, axis: &Axis, key: &Key) -> Result<Dim> {
    let takes = study.dim_of(key, Dim::Plain);
    if axis.dim != Dim::Plain && takes != Dim::Plain && axis.dim != takes {
        return Err(Error::input(
            "",
            format!("--vary {}", key.name),
            format!(
                "the values are {}, but the key takes {}",
                axis.dim.noun(),
                takes.takes()
            ),
        ));
    }
    Ok(study.dim_of(key, axis.dim))
}

/// What `sweep.json` says of a whole (unsharded) sweep of `grid`, before its rows' warnings.
pub fn meta(study: &Study, grid: &Grid, keys: &[Key]) -> Result<Meta> {
    let mut units = Vec::with_capacity(keys.len());
    for (axis, key) in grid.axes.iter().zip(keys) {
        units.push(axis_dim(study, axis, key)?.si_unit().to_string());
    }
    Ok(Meta {
        task: study.file.clone(),
        hash: table::hash(study, grid),
        keys: grid.keys().iter().map(|k| k.to_string()).collect(),
        values: grid.axes.iter().map(|a| a.values.clone()).collect(),
        units,
        joints: study.joints(),
        variants: grid.len(),
        shard: None,
        warnings: Vec::new(),
    })
}

/// Solves the variants `variants` of `grid` (indices into it, in any order) one after the
/// other on this thread, as [`super::run`] solves each: the rows do not depend on how a grid
/// is split. They are solved grouped by their motion keys' values (stably), so each motion is
/// solved once in the chunk ([`Study::evaluate`]), and returned in the order given.
pub fn run_variants(study: &Study, grid: &Grid, keys: &[Key], variants: &[usize]) -> Result<Vec<Row>> {
    if let Some(&i) = variants.iter().find(|&&i| i >= grid.len()) {
        return Err(Error::input(
            "",
            "variants",
            format!("variant {i} does not exist: the grid holds {}", grid.len()),
        ));
    }
    let mut scratch = study.scratch();
    let mut order: Vec<(Vec<u64>, usize)> = variants
        .iter()
        .enumerate()
        .map(|(at, &i)| (study.signature(keys, &grid.point(i)), at))
        .collect();
    order.sort();
    let mut rows: Vec<Option<Row>> = vec![None; variants.len()];
    for (_, at) in order {
        let i = variants[at];
        rows[at] = Some(study.evaluate(&mut scratch, keys, i, &grid.point(i)));
    }
    Ok(rows.into_iter().flatten().collect())
}

/// Rows as bytes: each its variant, its `sweep.csv` line and its warnings.
pub fn rows_to_bytes(rows: &[Row], joints: usize) -> Vec<u8> {
    let mut w = Writer::new("rows");
    let mut buf = zmij::Buffer::new();
    w.count(rows.len());
    for r in rows {
        w.u64(r.variant as u64)
            .str(&table::line(r, joints, &mut buf))
            .strs(&r.warnings);
    }
    w.finish()
}

/// The rows that [`rows_to_bytes`] wrote, read against `meta` (its keys and joints).
pub fn rows_from_bytes(bytes: &[u8], meta: &Meta) -> Result<Vec<Row>> {
    let mut r = Reader::new(bytes, "rows")?;
    let n = r.count()?;
    let mut text = table::header(&meta.keys, &meta.joints);
    let mut extra = Vec::with_capacity(n);
    for _ in 0..n {
        let variant = r.u64()? as usize;
        text.push_str(&r.str()?);
        extra.push((variant, r.strs()?));
    }
    r.end()?;
    let mut rows = table::read_csv(&text, "the rows state", meta)?;
    for (row, (variant, warnings)) in rows.iter_mut().zip(extra) {
        if row.variant != variant {
            return Err(r.bad(&format!("row of variant {} is filed as variant {variant}", row.variant)));
        }
        row.warnings = warnings;
    }
    Ok(rows)
}

/// `sweep.csv` and `sweep.json` of the whole sweep `meta` describes from `rows`, gathered in
/// any order: the bytes `evasolve sweep` writes. Refused when a variant is missing or given
/// twice.
pub fn files(meta: &Meta, mut rows: Vec<Row>) -> Result<(String, String)> {
    rows.sort_by_key(|r| r.variant);
    let bad = |why: String| Error::input("", "sweep", format!("{why} (the sweep has {} variants)", meta.variants));
    for (i, r) in rows.iter().enumerate() {
        if r.variant != i {
            return Err(bad(match i.checked_sub(1).map(|p| rows[p].variant) {
                Some(p) if p == r.variant => format!("variant {p} is given twice"),
                _ => format!("variant {i} is missing"),
            }));
        }
    }
    if rows.len() != meta.variants {
        return Err(bad(match rows.len() > meta.variants {
            true => format!("variant {} does not exist", meta.variants),
            false => format!("variant {} is missing", rows.len()),
        }));
    }
    let meta = Meta {
        warnings: super::warnings::collect(&rows),
        ..meta.clone()
    };
    Ok((
        table::csv(&meta.keys, &meta.joints, &rows),
        table::meta_json(&meta, &rows),
    ))
}
