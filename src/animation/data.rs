//! The data block the animation page embeds: a JSON object whose numeric tables are stored as
//! little-endian 32-bit floats in base64 ([`Series`]), so that a 20,001-sample run stays a few
//! megabytes and the page decodes it in milliseconds.
//!
//! The block's layout (`"format": "evasolve-animation"`, `"version": 1`):
//!
//! - `task`: names, duration, rate, gravity;
//! - `view`: `planar` (every joint axis parallel), the plane's `normal`, `right` and `up`
//!   directions, and the world `up` of the orbit view;
//! - `model`: `bodies` (parent, joint origin, axis, kind, driving degree of freedom, mimic scale and
//!   offset, centre of mass, mass), `frames` (body and offset), `dofs` (name, kind, limits, effort
//!   limit) and the `end_effector` frame;
//! - `boxes`: boxes to draw (the payload), each fixed in a frame;
//! - `series`: `time` `[n]`, `q` and `tau` `[n, nv]`, `ee` and `target` `[n, 3]`, every sample;
//! - `optional`: series a page draws when present and ignores when absent: `base_force` `[n, 3]`
//!   (N, world axes: the world's force on the root link, an arrow at the base), `replayed_ee`
//!   (`verify`), and `capacity` (`positive` and `negative`, each `[n, nv]` or `[1, nv]` for
//!   constants, N m or N, both positive numbers), which replaces the URDF effort limit in the
//!   effort colouring when it is given.

use base64::Engine as _;
use serde::{Deserialize, Serialize};

/// A table of numbers, row-major, stored as little-endian `f32` in standard base64 with padding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Rows, then values per row (`[n]` for a plain list).
    pub shape: Vec<usize>,
    /// Always `"f32"`.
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

    /// The points `p`, one row of three per point.
    pub fn points(p: &[nalgebra::Vector3<f64>]) -> Series {
        Series::new(vec![p.len(), 3], p.iter().flat_map(|v| [v.x, v.y, v.z]))
    }

    /// The values, decoded; `None` when the block is not valid base64 of the stated size.
    pub fn values(&self) -> Option<Vec<f32>> {
        let bytes = base64::engine::general_purpose::STANDARD.decode(&self.data).ok()?;
        let n: usize = self.shape.iter().product();
        if self.dtype != "f32" || self.encoding != "base64-le" || bytes.len() != 4 * n {
            return None;
        }
        Some(
            bytes
                .chunks_exact(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect(),
        )
    }
}

/// A pose as the page takes it: `rot` row-major 3 x 3, `pos` in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseData {
    pub rot: [f64; 9],
    pub pos: [f64; 3],
}

impl From<&crate::spatial::Pose> for PoseData {
    fn from(p: &crate::spatial::Pose) -> Self {
        let r = &p.rot;
        PoseData {
            rot: [
                r[(0, 0)],
                r[(0, 1)],
                r[(0, 2)],
                r[(1, 0)],
                r[(1, 1)],
                r[(1, 2)],
                r[(2, 0)],
                r[(2, 1)],
                r[(2, 2)],
            ],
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
    /// World up for the orbit view and its ground grid: against gravity, else +z.
    pub world_up: [f64; 3],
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

/// The solved motion, every sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesData {
    pub time: Series,
    pub q: Series,
    pub tau: Series,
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
    pub series: SeriesData,
    pub optional: OptionalData,
}
