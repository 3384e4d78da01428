//! The data block the animation page embeds: a JSON object whose numeric tables are stored as
//! little-endian 32-bit floats in base64 ([`Series`]), so that a 20,001-sample run stays a few
//! megabytes and the page decodes it in milliseconds.
//!
//! The block's layout (`"format": "evasolve-animation"`, `"version": 1`):
//!
//! - `task`: names, duration, rate, gravity;
//! - `view`: `planar` (every joint axis parallel), the plane's `normal`, `right` and `up`
//!   directions, the world `up` of the orbit view and where it comes from (`up_source`);
//! - `model`: `bodies` (parent, joint origin, axis, kind, driving degree of freedom, mimic scale and
//!   offset, centre of mass, mass), `frames` (body and offset), `dofs` (name, kind, limits, effort
//!   limit) and the `end_effector` frame;
//! - `boxes`: boxes to draw (the payload), each fixed in a frame;
//! - `shapes`: the links' shapes (`box` or `capsule`), each fixed in a frame;
//! - `series`: `time` `[n]`, `q`, `tau` and `effort` (`tau + suit`) `[n, nv]`, `ee` and
//!   `target` `[n, 3]`, every sample;
//! - `optional`: series a page draws when present and ignores when absent: `base_force` `[n, 3]`
//!   (N, world axes: the world's force on the root link, an arrow at the base), `replayed_ee`
//!   (`verify`), and `capacity` (`positive` and `negative`, each `[n, nv]` or `[1, nv]` for
//!   constants, N m or N, both positive numbers), which replaces the URDF effort limit in the
//!   effort colouring when it is given; `share` (`[n, nv]`, f64, %: each joint's effort against
//!   its capacity on the side used, `100 - margin` of the verdict, NaN without a capacity),
//!   which the page colours and tabulates by when present; and `grasp_payload` (a `grasp`'s
//!   payload: `size`, `axes` in the payload's axes, `source`, and its pose at every sample,
//!   `pos` `[n, 3]` and `rot` `[n, 9]`, f64); `contacts` (a task's contacts: `link`, its `frame`
//!   index in `model.frames`, and `force` `[n, 3]`, N, world axes: the world's force on the held
//!   link, an arrow at the link, all contacts on one scale).

use base64::Engine as _;
use serde::{Deserialize, Serialize};

/// A table of numbers, row-major, stored as little-endian `f32` (or `f64` where `dtype` says so)
/// in standard base64 with padding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Rows, then values per row (`[n]` for a plain list).
    pub shape: Vec<usize>,
    /// `"f32"`, or `"f64"` for the series that need its precision.
    pub dtype: String,
    /// Always `"base64-le"`.
    pub encoding: String,
    pub data: String,
}

impl Series {
    /// A series of `values` laid out as `shape` (its product must be `values.len()`).
    pub fn new(shape: Vec<usize>, values: impl IntoIterator<Item = f64>) -> Series {
        let mut bytes = Vec::with_capacity(4 * shape.iter().product::<usize>());
        for v in values {
            bytes.extend_from_slice(&(v as f32).to_le_bytes());
        }
        assert_eq!(
            bytes.len(),
            4 * shape.iter().product::<usize>(),
            "series of the wrong size"
        );
        Series {
            shape,
            dtype: "f32".into(),
            encoding: "base64-le".into(),
            data: base64::engine::general_purpose::STANDARD.encode(&bytes),
        }
    }

    /// A series of `values` kept as little-endian `f64` (dtype `"f64"`), for numbers a reader
    /// compares with the library's to more than f32's seven digits (the effort shares, the
    /// grasped payload's poses).
    pub fn new_f64(shape: Vec<usize>, values: impl IntoIterator<Item = f64>) -> Series {
        let mut bytes = Vec::with_capacity(8 * shape.iter().product::<usize>());
        for v in values {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        assert_eq!(
            bytes.len(),
            8 * shape.iter().product::<usize>(),
            "series of the wrong size"
        );
        Series {
            shape,
            dtype: "f64".into(),
            encoding: "base64-le".into(),
            data: base64::engine::general_purpose::STANDARD.encode(&bytes),
        }
    }

    /// The points `p`, one row of three per point.
    pub fn points(p: &[nalgebra::Vector3<f64>]) -> Series {
        Series::new(vec![p.len(), 3], p.iter().flat_map(|v| [v.x, v.y, v.z]))
    }

    /// The values of an `f32` or `f64` series, decoded to `f64`; `None` when the block is not
    /// valid base64 of the stated size and type.
    pub fn values_f64(&self) -> Option<Vec<f64>> {
        if self.dtype == "f32" {
            return Some(self.values()?.into_iter().map(f64::from).collect());
        }
        let bytes = self.bytes("f64", 8)?;
        Some(
            bytes
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("chunks of 8")))
                .collect(),
        )
    }

    /// The values of an `f32` series, decoded; `None` when the block is not valid base64 of the
    /// stated size.
    pub fn values(&self) -> Option<Vec<f32>> {
        let bytes = self.bytes("f32", 4)?;
        Some(
            bytes
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().expect("chunks of 4")))
                .collect(),
        )
    }

    /// The block's bytes when it is little-endian base64 of `dtype`, `width` bytes per value,
    /// as many values as its shape says.
    fn bytes(&self, dtype: &str, width: usize) -> Option<Vec<u8>> {
        let bytes = base64::engine::general_purpose::STANDARD.decode(&self.data).ok()?;
        let n: usize = self.shape.iter().product();
        (self.dtype == dtype && self.encoding == "base64-le" && bytes.len() == width * n).then_some(bytes)
    }
}

/// A pose as the page takes it: `rot` row-major 3 x 3, `pos` in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseData {
    pub rot: [f64; 9],
    pub pos: [f64; 3],
}

impl PoseData {
    /// The rotation `r` row-major, as the page takes it.
    pub fn rot_of(r: &nalgebra::Matrix3<f64>) -> [f64; 9] {
        std::array::from_fn(|i| r[(i / 3, i % 3)])
    }
}

impl From<&crate::spatial::Pose> for PoseData {
    fn from(p: &crate::spatial::Pose) -> Self {
        PoseData {
            rot: PoseData::rot_of(&p.rot),
            pos: [p.pos.x, p.pos.y, p.pos.z],
        }
    }
}

/// The task facts the page shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskData {
    pub name: String,
    pub robot: String,
    pub end_effector: String,
    pub duration: f64,
    pub rate: f64,
    pub samples: usize,
    pub gravity: [f64; 3],
}

/// How to look at the motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewData {
    /// Every joint axis is parallel: the motion stays in planes normal to `normal`.
    pub planar: bool,
    /// Unit normal of the plane (toward the viewer), and the plane's right and up directions.
    pub normal: [f64; 3],
    pub right: [f64; 3],
    pub up: [f64; 3],
    /// World up for the orbit view and its ground grid
    /// ([`crate::animation::geometry::world_up`]).
    pub world_up: [f64; 3],
    /// Where `world_up` comes from: `task` (`view.up`), `gravity`, `robot file`
    /// (`<evasolve:view up>`), `model shape` (root to head) or `default` (+z).
    #[serde(default)]
    pub up_source: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyData {
    pub link: String,
    pub joint: String,
    pub parent: Option<usize>,
    pub origin: PoseData,
    pub axis: [f64; 3],
    /// `revolute`, `continuous` or `prismatic`.
    pub kind: String,
    pub dof: usize,
    pub scale: f64,
    pub offset: f64,
    /// Lumped centre of mass in the body frame, and mass.
    pub com: [f64; 3],
    pub mass: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameData {
    pub name: String,
    pub body: Option<usize>,
    pub offset: PoseData,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DofData {
    pub name: String,
    pub kind: String,
    /// Position limits (rad or m); `null` when unlimited.
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    /// URDF effort limit (N m or N); `null` when the URDF gives none.
    pub effort: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelData {
    pub bodies: Vec<BodyData>,
    pub frames: Vec<FrameData>,
    pub dofs: Vec<DofData>,
    /// Index into `frames` of the controlled frame.
    pub end_effector: usize,
}

/// A box fixed in a frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BoxData {
    /// The URDF link it belongs to.
    pub link: String,
    /// Index into `frames`.
    pub frame: usize,
    /// Edge lengths along the box's own axes (m).
    pub size: [f64; 3],
    /// The box centre and axes in the frame.
    pub pose: PoseData,
    /// `collision`, `visual` or `inertia` (the uniform box of the link's mass and inertia).
    pub source: String,
}

/// A link's shape, fixed in its frame ([`crate::animation::geometry::link_shapes`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeData {
    /// The URDF link it belongs to.
    pub link: String,
    /// Index into `frames`.
    pub frame: usize,
    /// `box` (edges `size`) or `capsule` (the points within `radius` of the segment of
    /// `length` along the shape's z axis, centred: a sphere when `length` is 0).
    pub kind: String,
    pub size: [f64; 3],
    pub radius: f64,
    pub length: f64,
    /// The shape's centre and axes in the frame.
    pub pose: PoseData,
    /// `collision`, `visual` or `inertia` (the uniform box of the link's mass and inertia).
    pub source: String,
}

/// The solved motion, every sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesData {
    pub time: Series,
    pub q: Series,
    pub tau: Series,
    /// The muscles' efforts `tau + suit` ([`crate::assess::feasibility::efforts`]).
    pub effort: Series,
    pub ee: Series,
    pub target: Series,
}

/// Per-joint capacities replacing the URDF effort limit in the effort colouring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Capacity {
    /// Largest positive effort, `[n, nv]` or `[1, nv]`.
    pub positive: Series,
    /// Largest negative effort as a positive number, same shape.
    pub negative: Series,
}

/// Series drawn when present.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OptionalData {
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub replayed_ee: Option<Series>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub base_force: Option<Series>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub capacity: Option<Capacity>,
    /// Each joint's effort as a share of its capacity on the side used, `100 - margin` of the
    /// verdict's effort margin (%), `[n, nv]` `f64`; NaN where the joint has no capacity.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub share: Option<Series>,
    /// The payload a `grasp` holds, its box at every sample.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub grasp_payload: Option<GraspPayload>,
    /// The verdict, as the table's first line and summary.json give it.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub verdict: Option<VerdictData>,
    /// The contacts' forces, one entry per contact (none without contacts).
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub contacts: Vec<ContactForce>,
}

/// A contact's force at every sample: the world's force on the held link (N, world axes, the
/// `contact.<link>.fx fy fz` columns), drawn as an arrow at the link's frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactForce {
    pub link: String,
    /// The link's index in `model.frames`.
    pub frame: usize,
    /// `[n, 3]`.
    pub force: Series,
}

/// The verdict on the page: `feasible`, `not_feasible` or `undetermined`, and the headline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerdictData {
    pub status: String,
    pub headline: String,
}

/// A grasped payload: a box whose pose follows the payload's path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GraspPayload {
    /// Edge lengths along the box's axes (m).
    pub size: [f64; 3],
    /// The box's axes in the payload's axes (row-major; identity for the task's `box`).
    pub axes: [f64; 9],
    /// `box` (the task gives the sides) or `inertia` (the uniform box of its mass and inertia).
    pub source: String,
    /// The centre of mass (the box's centre), world, `[n, 3]` `f64`.
    pub pos: Series,
    /// The payload's axes in the world, row-major, `[n, 9]` `f64`.
    pub rot: Series,
}

/// The whole data block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnimationData {
    pub format: String,
    pub version: u32,
    pub task: TaskData,
    pub view: ViewData,
    pub model: ModelData,
    pub boxes: Vec<BoxData>,
    /// The links' shapes, drawn in place of the sticks where given.
    #[serde(default)]
    pub shapes: Vec<ShapeData>,
    pub series: SeriesData,
    pub optional: OptionalData,
}

impl AnimationData {
    /// The length of every series' base64 text together: most of the block's JSON, what a
    /// writer reserves before serialising it.
    pub fn series_bytes(&self) -> usize {
        let s = &self.series;
        let o = &self.optional;
        let main = [&s.time, &s.q, &s.tau, &s.effort, &s.ee, &s.target];
        let capacity = o.capacity.iter().flat_map(|c| [&c.positive, &c.negative]);
        let grasp = o.grasp_payload.iter().flat_map(|g| [&g.pos, &g.rot]);
        main.into_iter()
            .chain(o.replayed_ee.iter())
            .chain(o.base_force.iter())
            .chain(capacity)
            .chain(o.share.iter())
            .chain(grasp)
            .chain(o.contacts.iter().map(|c| &c.force))
            .map(|series| series.data.len())
            .sum()
    }
}
