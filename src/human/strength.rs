//! The crew (strength) file a generated body gets: a capacity for every joint it can find
//! published strength for, scaled to the body, each number with a comment saying where it comes
//! from ([`crew_file`]).
//!
//! - Hip, knee and ankle flexion/extension: Anderson, Madigan and Nussbaum 2007 (J. Biomech.
//!   40(14):3105-3113, Table 3 means, as transcribed in RBDL's Millard2016TorqueMuscle):
//!   peak `c1 m g h` by sex and age group, with the paper's angle (`c2`, `c3`) and concentric
//!   velocity (`c4`, `c5`) terms ([`crate::human::capacity::Curve`]).
//! - Shoulder, elbow and wrist flexion/extension: the paper's Table 3 suited EVA references
//!   (its Refs. 11-12), scaled from the de Leva reference male (73.0 kg, 1.741 m) by `m h`, the
//!   rule Anderson's `c1 m g h` uses.
//! - The other arm joints of the whole-body layout (shoulder rotation, forearm rotation, wrist
//!   deviation): one elite male gymnast (RBDL GymnastWholeBody, 69.6 kg, 1.732 m) scaled by
//!   `m h`: an upper bound, not a crew percentile.
//! - No published strength was found for hip abduction and rotation, shoulder abduction and
//!   ankle inversion: those joints are left out, and the verdict says they were not judged.
//!
//! Suited strength ([`Suited`]): the paper's suited knee against Anderson's unsuited knee for
//! the de Leva reference male gives a measured ratio (extension 65.1 / 203.2, flexion
//! 41.5 / 108.5); `suited: emu` applies it to the knee and, as an assumption, to the hip,
//! ankle and gymnast joints. The paper's own upper-limb values are suited already.

use std::fmt::Write;

use super::urdf_out::num;

/// Standard gravity in Anderson's `c1 m g h` (m/s^2).
pub const G: f64 = 9.81;

/// Anderson 2007 Table 3 means: (joint, direction, sex, age) -> c1..c5. Joints 0 hip, 1 knee,
/// 2 ankle; direction 0 extension (plantarflexion), 1 flexion (dorsiflexion); sex 0 male, 1
/// female; age 0: 18-25, 1: 55-65, 2: over 65.
#[rustfmt::skip]
const ANDERSON: [[f64; 9]; 36] = [
    [0.0, 0.0, 0.0, 0.0, 0.161, 0.958, 0.932, 1.578, 3.19],
    [0.0, 0.0, 1.0, 0.0, 0.181, 0.697, 1.242, 1.567, 3.164],
    [0.0, 0.0, 0.0, 1.0, 0.171, 0.922, 1.176, 1.601, 3.236],
    [0.0, 0.0, 1.0, 1.0, 0.14, 0.83, 1.241, 1.444, 2.919],
    [0.0, 0.0, 0.0, 2.0, 0.144, 0.896, 1.125, 1.561, 3.152],
    [0.0, 0.0, 1.0, 2.0, 0.138, 0.707, 1.542, 1.613, 3.256],
    [0.0, 1.0, 0.0, 0.0, 0.113, 0.738, -0.214, 2.095, 4.267],
    [0.0, 1.0, 1.0, 0.0, 0.127, 0.65, -0.35, 2.136, 4.349],
    [0.0, 1.0, 0.0, 1.0, 0.107, 0.712, -0.192, 2.038, 4.145],
    [0.0, 1.0, 1.0, 1.0, 0.091, 0.812, -0.196, 2.145, 4.366],
    [0.0, 1.0, 0.0, 2.0, 0.101, 0.762, -0.269, 1.875, 3.819],
    [0.0, 1.0, 1.0, 2.0, 0.081, 0.625, -0.422, 2.084, 4.245],
    [1.0, 0.0, 0.0, 0.0, 0.163, 1.258, 1.133, 1.517, 3.952],
    [1.0, 0.0, 1.0, 0.0, 0.159, 1.187, 1.274, 1.393, 3.623],
    [1.0, 0.0, 0.0, 1.0, 0.156, 1.225, 1.173, 1.518, 3.954],
    [1.0, 0.0, 1.0, 1.0, 0.128, 1.286, 1.141, 1.332, 3.469],
    [1.0, 0.0, 0.0, 2.0, 0.137, 1.31, 1.067, 1.141, 3.152],
    [1.0, 0.0, 1.0, 2.0, 0.124, 1.347, 1.14, 1.066, 2.855],
    [1.0, 1.0, 0.0, 0.0, 0.087, 0.869, 0.522, 2.008, 5.233],
    [1.0, 1.0, 1.0, 0.0, 0.08, 0.873, 0.635, 1.698, 4.412],
    [1.0, 1.0, 0.0, 1.0, 0.081, 0.986, 0.523, 1.83, 4.777],
    [1.0, 1.0, 1.0, 1.0, 0.06, 0.967, 0.402, 1.693, 4.41],
    [1.0, 1.0, 0.0, 2.0, 0.069, 0.838, 0.437, 1.718, 4.476],
    [1.0, 1.0, 1.0, 2.0, 0.06, 0.897, 0.445, 1.121, 2.922],
    [2.0, 0.0, 0.0, 0.0, 0.095, 1.391, 0.408, 0.987, 3.558],
    [2.0, 0.0, 1.0, 0.0, 0.104, 1.399, 0.424, 0.862, 3.109],
    [2.0, 0.0, 0.0, 1.0, 0.114, 1.444, 0.551, 0.593, 2.128],
    [2.0, 0.0, 1.0, 1.0, 0.093, 1.504, 0.381, 0.86, 3.126],
    [2.0, 0.0, 0.0, 2.0, 0.106, 1.465, 0.498, 0.49, 1.767],
    [2.0, 0.0, 1.0, 2.0, 0.125, 1.299, 0.58, 0.587, 1.819],
    [2.0, 1.0, 0.0, 0.0, 0.033, 1.51, -0.187, 0.699, 1.94],
    [2.0, 1.0, 1.0, 0.0, 0.027, 1.079, -0.302, 0.864, 2.399],
    [2.0, 1.0, 0.0, 1.0, 0.028, 1.293, -0.284, 0.634, 1.759],
    [2.0, 1.0, 1.0, 1.0, 0.024, 1.308, -0.254, 0.596, 1.654],
    [2.0, 1.0, 0.0, 2.0, 0.029, 1.419, -0.174, 0.561, 1.558],
    [2.0, 1.0, 1.0, 2.0, 0.022, 1.096, -0.369, 0.458, 1.242],
];

/// Sex of Anderson's subject groups.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sex {
    Male,
    Female,
}

/// Anderson's age groups.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Age {
    Young,
    Middle,
    Old,
}

impl Age {
    /// `18-25`, `55-65` or `over-65`.
    pub fn from_name(s: &str) -> Option<Age> {
        match s {
            "18-25" => Some(Age::Young),
            "55-65" => Some(Age::Middle),
            "over-65" | ">65" => Some(Age::Old),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Age::Young => "18-25",
            Age::Middle => "55-65",
            Age::Old => "over 65",
        }
    }
}

/// How suited strength is derived from unsuited.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Suited {
    /// Unsuited strength (factor 1).
    None,
    /// The paper's suited-knee ratio (see the module doc).
    Emu,
    /// One factor for every unsuited number.
    Factor(f64),
}

/// The paper's suited knee (+65.1 / -41.5 N m) over Anderson's unsuited male 18-25 knee for
/// the de Leva reference male (c1 m g h = 203.2 and 108.5 N m): extension, flexion.
pub fn emu_knee_ratio() -> (f64, f64) {
    let mgh = 73.0 * G * 1.741;
    (65.1 / (0.163 * mgh), 41.5 / (0.087 * mgh))
}

/// Anderson's c1..c5 for `joint` (0 hip, 1 knee, 2 ankle), `direction` (0 extension or
/// plantarflexion, 1 flexion or dorsiflexion), `sex` and `age`.
pub fn anderson(joint: usize, direction: usize, sex: Sex, age: Age) -> [f64; 5] {
    let key = [
        joint as f64,
        direction as f64,
        (sex == Sex::Female) as u8 as f64,
        age as u8 as f64,
    ];
    let row = ANDERSON
        .iter()
        .find(|r| r[..4] == key)
        .expect("every joint, direction, sex and age is in the table");
    [row[4], row[5], row[6], row[7], row[8]]
}

/// What the crew file is for.
#[derive(Debug, Clone, Copy)]
pub struct Body {
    pub sex: Sex,
    pub age: Age,
    pub height: f64,
    pub mass: f64,
    pub suited: Suited,
}

impl Body {
    /// The derating of an unsuited number: the knee's measured ratio for `extension` (or
    /// flexion), the assumed one elsewhere.
    fn derating(&self, extension: bool) -> f64 {
        match self.suited {
            Suited::None => 1.0,
            Suited::Factor(f) => f,
            Suited::Emu => {
                let (e, f) = emu_knee_ratio();
                if extension {
                    e
                } else {
                    f
                }
            }
        }
    }

    fn suited_words(&self) -> String {
        match self.suited {
            Suited::None => "unsuited (no derating): optimistic for a suited crew member".into(),
            Suited::Factor(f) => format!("derated by the body file's suited factor {}", num(f)),
            Suited::Emu => {
                let (e, f) = emu_knee_ratio();
                format!(
                    "derated by the paper's suited/unsuited knee ratio, extension {} and flexion {} (measured for the knee; an ASSUMPTION for the other joints until suited measurements replace it)",
                    num(e),
                    num(f)
                )
            }
        }
    }
}

/// One Anderson side as crew-file YAML, with its comment.
fn anderson_side(out: &mut String, key: &str, b: &Body, joint: usize, direction: usize, negative: bool, sign: f64) {
    let [c1, c2, c3, c4, c5] = anderson(joint, direction, b.sex, b.age);
    let mgh = b.mass * G * b.height;
    let extension = direction == 0;
    let k = b.derating(extension);
    let peak = if negative { -c1 * mgh * k } else { c1 * mgh * k };
    let what = match (joint, direction) {
        (0, 0) => "hip extension",
        (0, _) => "hip flexion",
        (1, 0) => "knee extension",
        (1, _) => "knee flexion",
        (_, 0) => "ankle plantarflexion",
        _ => "ankle dorsiflexion",
    };
    let _ = writeln!(
        out,
        "  {key}: {{ peak: {}, c2: {c2}, c3: {c3}, c4: {c4}, c5: {c5}, sign: {} }}   # {what}: c1 {c1} x m g h {} N m x {}",
        num(peak),
        num(sign),
        num(mgh),
        num(k)
    );
}

/// A lower-limb joint: `name`, Anderson `joint`, the URDF sign of flexion (`flexion_positive`)
/// and of the paper's angle (`sign`, `theta = sign q`).
fn leg_joint(out: &mut String, name: &str, b: &Body, joint: usize, flexion_positive: bool, sign: f64) {
    let _ = writeln!(out, "{name}:");
    // Flexion (dorsiflexion) is direction 1; it is the positive side when flexion is positive.
    let (lower, upper) = if flexion_positive { (0, 1) } else { (1, 0) };
    anderson_side(out, "lower", b, joint, lower, true, sign);
    anderson_side(out, "upper", b, joint, upper, false, sign);
}

/// An arm joint from the paper's Table 3 (suited), scaled by `m h` from the reference male.
fn paper_joint(out: &mut String, name: &str, b: &Body, lower: f64, upper: f64, what: &str) {
    let s = b.mass * b.height / (73.0 * 1.741);
    let _ = writeln!(
        out,
        "{name}: [{}, {}]   # {what}: the paper's Table 3 {} / +{} N m (suited, its Refs. 11-12) x m h / (73.0 kg x 1.741 m) = {}",
        num(lower * s),
        num(upper * s),
        num(lower),
        num(upper),
        num(s)
    );
}

/// An arm joint from the gymnast (unsuited upper bound), scaled by `m h` and derated.
fn gymnast_joint(out: &mut String, name: &str, b: &Body, negative: f64, positive: f64, what: &str) {
    let s = b.mass * b.height / (69.6 * 1.732);
    let k = b.derating(false);
    let _ = writeln!(
        out,
        "{name}: [{}, {}]   # {what}: gymnast (RBDL GymnastWholeBody) {} / {} N m x m h / (69.6 kg x 1.732 m) = {} x suited {}: an upper bound",
        num(-negative * s * k),
        num(positive * s * k),
        num(negative),
        num(positive),
        num(s),
        num(k)
    );
}

/// The crew file for a generated body with joint names `joints` (sagittal or whole-body
/// names, with `left_`/`right_` prefixes), or `None` for a layout it does not know.
pub fn crew_file(b: &Body, joints: &[String], urdf: &str) -> String {
    let mut out = String::new();
    let sex = if b.sex == Sex::Male { "male" } else { "female" };
    let _ = writeln!(
        out,
        "# Joint strength (capacity) for {urdf}, written by `evasolve model`: edit the body file's\n# `strength:` and regenerate, or replace numbers with measured ones.\n#\n# Body: {sex}, age {}, height {} m, mass {} kg (m g h = {} N m).\n# Lower limb: Anderson, Madigan and Nussbaum 2007, J. Biomech. 40(14):3105-3113, Table 3\n# means ({sex} {}), peak c1 m g h with the angle (c2, c3) and concentric velocity (c4, c5)\n# terms; `sign` maps the URDF angle to the paper's (flexion, dorsiflexion positive).\n# Unsuited numbers are {}.\n# Sides are [lower, upper] in the URDF joint's sign: a positive torque drives the joint value up.",
        b.age.name(),
        num(b.height),
        num(b.mass),
        num(b.mass * G * b.height),
        b.age.name(),
        b.suited_words()
    );
    let _ = writeln!(
        out,
        "body: {{ sex: {sex}, age: {}, height: {}, mass: {} }}",
        b.age.name().replace(' ', "-"),
        num(b.height),
        num(b.mass)
    );
    let mut missing = Vec::new();
    for j in joints {
        let base = j.trim_start_matches("left_").trim_start_matches("right_");
        match base {
            // Sagittal: hip flexion is negative, the paper's angle is -q.
            "hip" => leg_joint(&mut out, j, b, 0, false, -1.0),
            "hip_flexion" => leg_joint(&mut out, j, b, 0, true, 1.0),
            "knee" => leg_joint(&mut out, j, b, 1, true, 1.0),
            "ankle" | "ankle_flexion" => leg_joint(&mut out, j, b, 2, true, 1.0),
            "shoulder" | "shoulder_flexion" => paper_joint(&mut out, j, b, -66.4, 71.2, "shoulder"),
            "elbow" => paper_joint(&mut out, j, b, -48.1, 45.6, "elbow"),
            "wrist" | "wrist_flexion" => paper_joint(&mut out, j, b, -17.2, 13.1, "wrist"),
            "shoulder_rotation" => gymnast_joint(&mut out, j, b, 43.584, 50.522, "external / internal rotation"),
            "forearm_rotation" => gymnast_joint(&mut out, j, b, 13.536, 12.976, "supination / pronation"),
            "wrist_deviation" => gymnast_joint(&mut out, j, b, 31.422, 23.835, "ulnar / radial deviation"),
            _ => missing.push(j.as_str()),
        }
    }
    if !missing.is_empty() {
        let _ = writeln!(
            out,
            "# No published strength was found for: {}. They have no capacity, so a task that moves them\n# is UNDETERMINED until measured values are added here, e.g. `{}: [-30, 30]`, or they are\n# waived with `{}: none  # not loaded in this task`.",
            missing.join(", "),
            missing[0],
            missing[0]
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_gives_the_published_examples() {
        // strength.md: male 18-25, 1.80 m, 80 kg: hip extension 227 N m, knee extension 230.
        let mgh = 80.0 * G * 1.80;
        assert!((anderson(0, 0, Sex::Male, Age::Young)[0] * mgh - 227.4).abs() < 0.1);
        assert!((anderson(1, 0, Sex::Male, Age::Young)[0] * mgh - 230.3).abs() < 0.1);
        assert_eq!(
            anderson(2, 1, Sex::Female, Age::Old),
            [0.022, 1.096, -0.369, 0.458, 1.242]
        );
        let (e, f) = emu_knee_ratio();
        assert!((e - 0.3204).abs() < 1e-4 && (f - 0.3825).abs() < 1e-4, "{e} {f}");
    }
}
