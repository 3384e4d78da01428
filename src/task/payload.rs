//! The task's `payload` key: one mapping or a list, each replacing the inertial of a link the
//! robot has (`link`) or adding a link fixed to one (`attach` with `name`), turned into
//! [`Payload`]s and applied to the model ([`crate::multibody::payload::apply`]). Messages name the key as
//! `payload.mass` (one mapping) or `payload.1.mass` (a list), with its line in a file.

use nalgebra::{Matrix3, Vector3};

use super::raw::{PayloadFile, Payloads};
use super::reader::{line_of, Reader};
use crate::error::{Error, Result};
use crate::multibody::model::Model;
use crate::multibody::payload::{self, Mount, Payload, Shape};
use crate::spatial::Pose;
use crate::units::{Dim, Quantity};

/// `model` with the task's payloads applied; a mass given without `box` or `inertia` scales
/// the link's inertia, which adds a line to `warnings`. The payloads apply to the robot as its
/// file gives it: those already on `model` (a task built again with other values) are taken
/// off first. Without the key, `model` is kept as given.
pub(crate) fn apply(raw: Option<&Payloads>, model: Model, r: &Reader, warnings: &mut Vec<String>) -> Result<Model> {
    let Some(raw) = raw else {
        return Ok(model);
    };
    let model = if model.payloads.is_empty() {
        model
    } else {
        payload::removed(&model)
    };
    let places = Places::new(r, raw);
    let mut payloads = Vec::with_capacity(raw.entries.len());
    for (k, p) in raw.entries.iter().enumerate() {
        let one = read(p, &|key, msg| places.bad(k, key, msg))?;
        if let (Shape::Scaled { .. }, Mount::Replace) = (&one.shape, &one.mount) {
            let before = model.frame(&one.link).map(|f| model.frames[f].inertia.mass);
            if let Some(before) = before.filter(|&m| m > 0.0) {
                warnings.push(places.warn(
                    k,
                    "mass",
                    format!(
                        "link '{}' is given mass {} kg without 'box' or 'inertia': the robot file's inertia is scaled by {} (mass {before} kg), keeping its shape; give 'box' or 'inertia' when the shape changes too",
                        one.link,
                        one.mass,
                        one.mass / before
                    ),
                ));
            }
        }
        payloads.push(one);
    }
    payload::apply(&model, &payloads).map_err(|e| places.bad(e.index, e.key, e.message))
}

/// Refuses a unit of another kind than `want` among `qs`, naming `key`.
fn unit(key: &str, qs: &[Quantity], want: Dim, bad: Bad) -> Result<()> {
    match qs.iter().find(|q| q.1 != Dim::Plain && q.1 != want) {
        None => Ok(()),
        Some(q) => {
            let got = if want == Dim::Plain { "a unit" } else { q.1.noun() };
            Err(bad(
                key,
                format!("'{key}' is given with {got}; it takes {}", want.takes()),
            ))
        }
    }
}

/// The message for a key of the entry being read.
type Bad<'a> = &'a dyn Fn(&str, String) -> Error;

/// A triple in SI units, its units checked.
fn triple(key: &str, v: &Option<[Quantity; 3]>, want: Dim, bad: Bad) -> Result<Option<[f64; 3]>> {
    v.as_ref().map_or(Ok(None), |v| {
        unit(key, v, want, bad)?;
        Ok(Some(v.map(|q| q.0)))
    })
}

/// One entry as a [`Payload`], its units and key combinations checked.
fn read(p: &PayloadFile, bad: Bad) -> Result<Payload> {
    unit("mass", &[p.mass], Dim::Mass, bad)?;
    let (link, mount) = mount(p, bad)?;
    Ok(Payload {
        link,
        mount,
        mass: p.mass.0,
        shape: shape(p, bad)?,
    })
}

/// `link` (replace) or `attach` with `name`, `offset` and `rpy` (a new link).
fn mount(p: &PayloadFile, bad: Bad) -> Result<(String, Mount)> {
    let offset = triple("offset", &p.offset, Dim::Length, bad)?;
    let rpy = triple("rpy", &p.rpy, Dim::Angle, bad)?;
    match (&p.link, &p.attach) {
        (Some(_), Some(_)) => Err(bad(
            "attach",
            "a payload has 'link' (replace that link's inertial) or 'attach' (a new link fixed there), not both".into(),
        )),
        (None, None) => Err(bad(
            "",
            "a payload needs 'link' (a link of the robot whose inertial it replaces) or 'attach' with 'name' (a new link fixed to that link)".into(),
        )),
        (Some(link), None) => {
            let given = [("name", p.name.is_some()), ("offset", offset.is_some()), ("rpy", rpy.is_some())];
            if let Some((key, _)) = given.iter().find(|(_, g)| *g) {
                return Err(bad(
                    key,
                    format!("'{key}' belongs to a payload that attaches a new link ('attach'), not to one that replaces link '{link}'"),
                ));
            }
            Ok((link.clone(), Mount::Replace))
        }
        (None, Some(parent)) => {
            let Some(name) = &p.name else {
                return Err(bad("attach", "'attach' needs 'name', the new link's name".into()));
            };
            let origin = Pose::from_xyz_rpy(offset.unwrap_or_default(), rpy.unwrap_or_default());
            let parent = parent.clone();
            Ok((name.clone(), Mount::Attach { parent, origin }))
        }
    }
}

/// `box` or `inertia` at `com` along `axes`, or the file's inertia scaled (neither given).
fn shape(p: &PayloadFile, bad: Bad) -> Result<Shape> {
    let size = triple("box", &p.size, Dim::Length, bad)?;
    let com = triple("com", &p.com, Dim::Length, bad)?;
    let axes = triple("axes", &p.axes, Dim::Angle, bad)?;
    let frame = Pose::from_xyz_rpy(com.unwrap_or_default(), axes.unwrap_or_default());
    match (size, &p.inertia) {
        (Some(_), Some(_)) => Err(bad("inertia", "give 'box' or 'inertia', not both".into())),
        (Some(size), None) => Ok(Shape::Box { size, frame }),
        (None, Some(i)) => {
            let all = [Some(i.ixx), Some(i.iyy), Some(i.izz), i.ixy, i.ixz, i.iyz];
            unit(
                "inertia",
                &all.iter().flatten().copied().collect::<Vec<_>>(),
                Dim::Plain,
                bad,
            )?;
            let v = |q: Option<Quantity>| q.map_or(0.0, |q| q.0);
            let (xy, xz, yz) = (v(i.ixy), v(i.ixz), v(i.iyz));
            let tensor = Matrix3::new(i.ixx.0, xy, xz, xy, i.iyy.0, yz, xz, yz, i.izz.0);
            Ok(Shape::Tensor { tensor, frame })
        }
        (None, None) if axes.is_some() => Err(bad(
            "axes",
            "'axes' turns a 'box' or an 'inertia': give one of them".into(),
        )),
        (None, None) => Ok(Shape::Scaled {
            com: com.map(Vector3::from),
        }),
    }
}

/// Where each entry's keys are, for messages.
struct Places<'a> {
    r: &'a Reader<'a>,
    listed: bool,
    /// The line of `payload:` and, for a list, the line each entry starts on, with the line
    /// after the last (1-based).
    payload_line: Option<usize>,
    starts: Vec<usize>,
}

impl<'a> Places<'a> {
    fn new(r: &'a Reader<'a>, raw: &Payloads) -> Places<'a> {
        let payload_line = line_of(r.text, "payload", 1);
        let mut starts = Vec::new();
        if let Some(at) = payload_line {
            let lines: Vec<&str> = r.text.lines().collect();
            let indent = |l: &str| l.len() - l.trim_start().len();
            let own = indent(lines[at - 1]);
            let mut end = lines.len() + 1;
            let mut dash = None;
            for (i, l) in lines.iter().enumerate().skip(at) {
                let t = l.trim_start();
                if t.is_empty() || t.starts_with('#') {
                    continue;
                }
                if indent(l) <= own && !t.starts_with('-') {
                    end = i + 1;
                    break;
                }
                // Entries start with a dash at the first dash's indentation.
                if t.starts_with('-') && raw.listed && *dash.get_or_insert(indent(l)) == indent(l) {
                    starts.push(i + 1);
                }
            }
            if !raw.listed {
                starts.push(at);
            }
            starts.push(end);
        }
        Places {
            r,
            listed: raw.listed,
            payload_line,
            starts,
        }
    }

    /// `payload.key`, or `payload.k.key` for entry `k` of a list; `payload`/`payload.k` for no key.
    fn key(&self, k: usize, key: &str) -> String {
        let entry = if self.listed {
            format!("payload.{k}")
        } else {
            "payload".into()
        };
        if key.is_empty() {
            entry
        } else {
            format!("{entry}.{key}")
        }
    }

    /// The line of `key` in entry `k`, else the entry's line, else `payload`'s.
    fn line(&self, k: usize, key: &str) -> Option<usize> {
        let (from, to) = match (self.starts.get(k), self.starts.get(k + 1)) {
            (Some(&a), Some(&b)) => (a, b),
            _ => return self.payload_line,
        };
        let found = (!key.is_empty())
            .then(|| line_of(self.r.text, key, from))
            .flatten()
            .filter(|&l| l < to);
        found.or(Some(from))
    }

    fn place(&self, k: usize, key: &str) -> String {
        let name = self.key(k, key);
        match self.line(k, key) {
            Some(l) => format!("line {l}, key '{name}'"),
            None => format!("key '{name}'"),
        }
    }

    fn bad(&self, k: usize, key: &str, msg: String) -> Error {
        Error::input(self.r.file, self.place(k, key), msg)
    }

    fn warn(&self, k: usize, key: &str, msg: String) -> String {
        self.bad(k, key, msg).to_string()
    }
}
