//! The CSV file of a `samples` path: header `time,x,y,z` or `time,x,y,z,roll,pitch,yaw`.

use std::collections::BTreeMap;
use std::path::{Path as FsPath, PathBuf};

use nalgebra::{Matrix3, Vector3};

use crate::error::{Error, Result};
use crate::spatial::rpy_matrix;

pub(crate) type Samples = (Vec<f64>, Vec<Vector3<f64>>, Option<Vec<Vector3<f64>>>);

/// A samples file read and parsed, before it is placed at the initial pose: what a sweep keeps
/// so that no variant reads or parses the file again (the placing depends on the variant's
/// initial angles, the numbers do not).
#[derive(Debug, Clone, PartialEq)]
pub struct SampleTable {
    /// The file as named, for messages.
    file: String,
    times: Vec<f64>,
    pts: Vec<Vector3<f64>>,
    /// Per row, its roll, pitch and yaw with its line, when the header has them.
    rpy: Option<Vec<([f64; 3], usize)>>,
}

/// The samples files a task document names, read and parsed once, by their path.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SampleFiles {
    tables: BTreeMap<PathBuf, SampleTable>,
}

impl SampleFiles {
    /// Reads every samples file that a path of `doc` (any mapping with `kind: samples` and a
    /// `file`) names, relative to `dir`. A file that cannot be read or parsed is left out: the
    /// task's own build then reports it, as it does for a task file.
    pub fn of_document(doc: &serde_yaml::Value, dir: &FsPath) -> SampleFiles {
        let mut names = Vec::new();
        samples_names(doc, &mut names);
        let mut tables = BTreeMap::new();
        for name in names {
            if let std::collections::btree_map::Entry::Vacant(e) = tables.entry(dir.join(name)) {
                if let Ok(table) = read_table(e.key()) {
                    e.insert(table);
                }
            }
        }
        SampleFiles { tables }
    }

    /// How many files are kept.
    pub fn len(&self) -> usize {
        self.tables.len()
    }

    /// Whether no file is kept.
    pub fn is_empty(&self) -> bool {
        self.tables.is_empty()
    }

    /// The paths of the files kept, in order.
    pub fn paths(&self) -> impl Iterator<Item = &FsPath> {
        self.tables.keys().map(PathBuf::as_path)
    }

    /// Keeps the samples file at `path` from its `text` (a study sent to another machine
    /// carries its samples files' texts, see [`crate::sweep::portable`]).
    pub fn insert_text(&mut self, path: PathBuf, text: &str) -> Result<()> {
        let table = parse_table(text, path.display().to_string())?;
        self.tables.insert(path, table);
        Ok(())
    }

    /// The parsed file at `path`, when it is kept.
    pub(crate) fn get(&self, path: &FsPath) -> Option<&SampleTable> {
        self.tables.get(path)
    }
}

/// The `file` of every mapping in `v` whose `kind` is `samples`, depth first.
fn samples_names<'v>(v: &'v serde_yaml::Value, out: &mut Vec<&'v str>) {
    match v {
        serde_yaml::Value::Mapping(m) => {
            let kind = m.get("kind").and_then(serde_yaml::Value::as_str);
            if let (Some("samples"), Some(file)) = (kind, m.get("file").and_then(serde_yaml::Value::as_str)) {
                out.push(file);
            }
            m.values().for_each(|x| samples_names(x, out));
        }
        serde_yaml::Value::Sequence(s) => s.iter().for_each(|x| samples_names(x, out)),
        _ => {}
    }
}

/// Reads and parses the samples file at `csv`: header `time,x,y,z`, or
/// `time,x,y,z,roll,pitch,yaw` for an orientation (URDF roll-pitch-yaw, rad), times increasing
/// from 0 ([`place`] then starts them at the initial pose).
pub(crate) fn read_table(csv: &FsPath) -> Result<SampleTable> {
    let file = csv.display().to_string();
    let text = std::fs::read_to_string(csv)
        .map_err(|e| Error::input(&file, "", format!("cannot read the samples file ({e})")))?;
    parse_table(&text, file)
}

/// The rows of a samples file's text (`file` names it in messages): the header, then each
/// row's numbers with its times checked.
fn parse_table(text: &str, file: String) -> Result<SampleTable> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let header: Vec<String> = match lines.next() {
        Some((_, h)) => h.split(',').map(|s| s.trim().to_string()).collect(),
        None => {
            return Err(Error::input(
                &file,
                "line 1",
                "empty samples file: expected a header time,x,y,z",
            ));
        }
    };
    let oriented = oriented_header(&header, &file)?;
    let (mut times, mut pts, mut rpy) = (Vec::new(), Vec::new(), Vec::new());
    for (i, line) in lines {
        let v = row(line, i + 1, &header, &file)?;
        check_time(v[0], times.last().copied(), i + 1, &file)?;
        times.push(v[0]);
        pts.push(Vector3::new(v[1], v[2], v[3]));
        if oriented {
            rpy.push(([v[4], v[5], v[6]], i + 1));
        }
    }
    Ok(SampleTable {
        file,
        times,
        pts,
        rpy: oriented.then_some(rpy),
    })
}

/// The samples of `table` starting at the initial pose `start`, `rot0`: the orientations as
/// turns from `rot0`; the first sample must be the initial pose (within 1 mm and 1 mrad) and is
/// replaced by it exactly.
pub(crate) fn place(table: &SampleTable, start: Vector3<f64>, rot0: &Matrix3<f64>) -> Result<Samples> {
    let file = &table.file;
    let turns = match &table.rpy {
        Some(rows) => Some(
            rows.iter()
                .map(|&(a, line)| {
                    turn_to(rpy_matrix(a), rot0).map_err(|m| Error::input(file, format!("line {line}"), m))
                })
                .collect::<Result<Vec<_>>>()?,
        ),
        None => None,
    };
    if table.times.len() < 2 {
        return Err(Error::input(file, "", "a samples file needs at least two samples"));
    }
    let mut pts = table.pts.clone();
    let mut turns = turns;
    start_at(&mut pts, turns.as_mut(), start, file)?;
    Ok((table.times.clone(), pts, turns))
}

/// Whether the header carries an orientation; any other header is refused.
fn oriented_header(header: &[String], file: &str) -> Result<bool> {
    match header.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["time", "x", "y", "z"] => Ok(false),
        ["time", "x", "y", "z", "roll", "pitch", "yaw"] => Ok(true),
        _ => Err(Error::input(
            file,
            "line 1",
            format!(
                "header is '{}', expected time,x,y,z or time,x,y,z,roll,pitch,yaw{}",
                header.join(","),
                crate::error::separator_hint(&header.join(","))
            ),
        )),
    }
}

/// The numbers of one row (line `line`), as many as the header has columns.
fn row(text: &str, line: usize, header: &[String], file: &str) -> Result<[f64; 7]> {
    let cells: Vec<&str> = text.split(',').map(str::trim).collect();
    if cells.len() != header.len() {
        return Err(Error::input(
            file,
            format!("line {line}"),
            format!(
                "{} cells, expected {}{}",
                cells.len(),
                header.len(),
                crate::error::separator_hint(text)
            ),
        ));
    }
    let mut v = [0.0; 7];
    for (k, c) in cells.iter().enumerate() {
        v[k] = c.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| {
            Error::input(
                file,
                format!("line {line}, column '{}'", header[k]),
                format!("'{c}' is not a finite number{}", crate::error::separator_hint(c)),
            )
        })?;
    }
    Ok(v)
}

/// Times start at 0 and increase.
fn check_time(t: f64, last: Option<f64>, line: usize, file: &str) -> Result<()> {
    match last {
        Some(last) if t <= last => Err(Error::input(
            file,
            format!("line {line}"),
            format!("time {t} is not after {last}"),
        )),
        None if t != 0.0 => Err(Error::input(
            file,
            format!("line {line}"),
            "the first sample must be at time 0",
        )),
        _ => Ok(()),
    }
}

/// The first sample is the initial pose (1 mm, 1 mrad) and becomes it exactly.
fn start_at(
    pts: &mut [Vector3<f64>],
    turns: Option<&mut Vec<Vector3<f64>>>,
    start: Vector3<f64>,
    file: &str,
) -> Result<()> {
    if (pts[0] - start).norm() > 1e-3 {
        return Err(Error::input(
            file,
            "line 2",
            format!(
                "the first sample [{:.4}, {:.4}, {:.4}] is not the initial end-effector position [{:.4}, {:.4}, {:.4}]",
                pts[0].x, pts[0].y, pts[0].z, start.x, start.y, start.z
            ),
        ));
    }
    pts[0] = start;
    if let Some(turns) = turns {
        if turns[0].norm() > 1e-3 {
            return Err(Error::input(
                file,
                "line 2",
                format!(
                    "the first sample's orientation is {:.4} rad from the initial one",
                    turns[0].norm()
                ),
            ));
        }
        turns[0] = Vector3::zeros();
    }
    Ok(())
}

/// The rotation vector psi with `exp(psi) R0 = target`, refused beyond 179 degrees, where it
/// would wrap and the spline through it would turn the long way.
pub(crate) fn turn_to(target: Matrix3<f64>, rot0: &Matrix3<f64>) -> std::result::Result<Vector3<f64>, String> {
    checked_turn(crate::spatial::rotation_log(&(target * rot0.transpose())))
}

/// A turn of at most 179 degrees.
pub(super) fn checked_turn(psi: Vector3<f64>) -> std::result::Result<Vector3<f64>, String> {
    if psi.norm() > 179f64.to_radians() {
        return Err(format!(
            "the orientation is {:.1} deg from the initial one; evasolve follows turns of up to 179 deg",
            psi.norm().to_degrees()
        ));
    }
    Ok(psi)
}
