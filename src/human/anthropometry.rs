//! Published body-segment parameter tables: de Leva (1996) for men and women, and Dempster (1955)
//! as tabulated by Winter, with the Drillis-Contini segment lengths as fractions of stature.
//!
//! Every number below is a published fraction, copied from the publication cited on its table:
//!
//! - de Leva, P. (1996). "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters".
//!   Journal of Biomechanics 29(9), 1223-1230, Table 4 (mass fractions, centre-of-mass
//!   positions and radii of gyration as fractions of segment length, segment lengths of the
//!   reference subjects: male 1.741 m / 73.0 kg, female 1.735 m / 61.9 kg).
//! - Dempster, W. T. (1955). "Space requirements of the seated operator". WADC Technical Report
//!   55-159, Wright-Patterson Air Force Base; as tabulated by Winter, D. A. (2009),
//!   Biomechanics and Motor Control of Human Movement, 4th ed., Wiley, Table 4.1.
//! - Drillis, R. and Contini, R. (1966). "Body segment parameters". Report 1166-03, Office of
//!   Vocational Rehabilitation, New York University; segment lengths as fractions of stature H,
//!   as drawn in Winter (2009), Fig. 4.1.
//!
//! Radii of gyration are mapped onto evasolve's segment axes (x antero-posterior, y along the
//! segment, z medio-lateral): de Leva's "sagittal" radius is about the sagittal
//! (antero-posterior) axis, x; the "transverse" radius about the transverse (medio-lateral)
//! axis, z, the axis of a sagittal-plane model; the "longitudinal" radius about the long axis,
//! y. For the foot, whose long axis is antero-posterior, the longitudinal radius is about x and
//! the sagittal one about the vertical, y.

/// The segments the tables cover, by evasolve's names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Foot,
    LowerLeg,
    UpperLeg,
    Trunk,
    Head,
    UpperArm,
    Forearm,
    Hand,
}

impl Part {
    /// All parts, from the foot up and out to the hand.
    pub const ALL: [Part; 8] = [
        Part::Foot,
        Part::LowerLeg,
        Part::UpperLeg,
        Part::Trunk,
        Part::Head,
        Part::UpperArm,
        Part::Forearm,
        Part::Hand,
    ];

    /// The name used in body files and URDF links.
    pub fn name(self) -> &'static str {
        match self {
            Part::Foot => "foot",
            Part::LowerLeg => "lower_leg",
            Part::UpperLeg => "upper_leg",
            Part::Trunk => "trunk",
            Part::Head => "head",
            Part::UpperArm => "upper_arm",
            Part::Forearm => "forearm",
            Part::Hand => "hand",
        }
    }

    /// The part called `name`.
    pub fn from_name(name: &str) -> Option<Part> {
        Part::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The end a segment's centre of mass is measured from in body files (the proximal end):
    /// the heel, knee, hip, hip (mid-hip), the neck (C7), shoulder, elbow and wrist.
    pub fn proximal_end(self) -> &'static str {
        match self {
            Part::Foot => "heel",
            Part::LowerLeg => "knee",
            Part::UpperLeg | Part::Trunk => "hip",
            Part::Head => "neck (C7)",
            Part::UpperArm => "shoulder",
            Part::Forearm => "elbow",
            Part::Hand => "wrist",
        }
    }
}

/// Which published table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Table {
    DeLevaMale,
    DeLevaFemale,
    Dempster,
}

impl Table {
    /// The names a body file uses.
    pub const NAMES: [&'static str; 3] = ["de-leva-male", "de-leva-female", "dempster"];

    /// The table called `name` in a body file.
    pub fn from_name(name: &str) -> Option<Table> {
        match name {
            "de-leva-male" => Some(Table::DeLevaMale),
            "de-leva-female" => Some(Table::DeLevaFemale),
            "dempster" => Some(Table::Dempster),
            _ => None,
        }
    }

    /// The citation written into the URDF.
    pub fn citation(self) -> &'static str {
        match self {
            Table::DeLevaMale => {
                "de Leva 1996, J. Biomech. 29(9):1223-1230, Table 4, males (reference 1.741 m, 73.0 kg)"
            }
            Table::DeLevaFemale => {
                "de Leva 1996, J. Biomech. 29(9):1223-1230, Table 4, females (reference 1.735 m, 61.9 kg)"
            }
            Table::Dempster => {
                "Dempster 1955, WADC TR 55-159, in Winter 2009 Table 4.1; lengths Drillis and Contini 1966, in Winter 2009 Fig. 4.1"
            }
        }
    }
}

/// One segment's published fractions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fractions {
    /// Segment mass / body mass.
    pub mass: f64,
    /// Segment length / stature.
    pub length: f64,
    /// Centre of mass from the proximal end ([`Part::proximal_end`]) / segment length.
    pub com: f64,
    /// Radii of gyration about the centre of mass / segment length, about the segment's x
    /// (antero-posterior), y (long) and z (medio-lateral) axes.
    pub gyration: [f64; 3],
    /// Where each number comes from, for the URDF comments.
    pub note: &'static str,
}

/// de Leva 1996, Table 4: (mass, CoM from the table's origin landmark, r_sag, r_trans, r_long,
/// reference length in mm), male then female, for each part.
struct DeLevaRow {
    mass: [f64; 2],
    com: [f64; 2],
    r_sag: [f64; 2],
    r_trans: [f64; 2],
    r_long: [f64; 2],
    length_mm: [f64; 2],
    /// Whether the table's origin landmark is the distal end in evasolve's terms (trunk: C7;
    /// head: vertex), so that the centre of mass from the proximal end is `1 - com`.
    origin_distal: bool,
}

fn de_leva_row(part: Part) -> DeLevaRow {
    let row = |mass, com, r_sag, r_trans, r_long, length_mm, origin_distal| DeLevaRow {
        mass,
        com,
        r_sag,
        r_trans,
        r_long,
        length_mm,
        origin_distal,
    };
    match part {
        // heel - toe tip
        Part::Foot => row(
            [0.0137, 0.0129],
            [0.4415, 0.4014],
            [0.257, 0.299],
            [0.245, 0.279],
            [0.124, 0.139],
            [258.1, 228.3],
            false,
        ),
        // knee - ankle joint centre
        Part::LowerLeg => row(
            [0.0433, 0.0481],
            [0.4395, 0.4352],
            [0.251, 0.267],
            [0.246, 0.263],
            [0.102, 0.092],
            [434.0, 432.3],
            false,
        ),
        // hip - knee joint centre
        Part::UpperLeg => row(
            [0.1416, 0.1478],
            [0.4095, 0.3612],
            [0.329, 0.369],
            [0.329, 0.364],
            [0.149, 0.162],
            [422.2, 368.5],
            false,
        ),
        // C7 - mid-hip (origin at the top)
        Part::Trunk => row(
            [0.4346, 0.4257],
            [0.5138, 0.4964],
            [0.328, 0.307],
            [0.306, 0.292],
            [0.169, 0.147],
            [603.3, 614.8],
            true,
        ),
        // vertex - C7 (origin at the top)
        Part::Head => row(
            [0.0694, 0.0668],
            [0.5002, 0.4841],
            [0.303, 0.271],
            [0.315, 0.295],
            [0.261, 0.261],
            [242.9, 243.7],
            true,
        ),
        // shoulder - elbow joint centre
        Part::UpperArm => row(
            [0.0271, 0.0255],
            [0.5772, 0.5754],
            [0.285, 0.278],
            [0.269, 0.260],
            [0.158, 0.148],
            [281.7, 275.1],
            false,
        ),
        // elbow - wrist joint centre
        Part::Forearm => row(
            [0.0162, 0.0138],
            [0.4574, 0.4559],
            [0.276, 0.261],
            [0.265, 0.257],
            [0.121, 0.094],
            [268.9, 264.3],
            false,
        ),
        // wrist - 3rd metacarpal
        Part::Hand => row(
            [0.0061, 0.0056],
            [0.7900, 0.7474],
            [0.628, 0.531],
            [0.513, 0.454],
            [0.401, 0.335],
            [86.2, 78.0],
            false,
        ),
    }
}

/// de Leva's reference statures (m): male, female.
pub const DE_LEVA_STATURE: [f64; 2] = [1.741, 1.735];

/// Dempster via Winter Table 4.1: (mass, CoM from the proximal end, Rg about the CoM) and the
/// Drillis-Contini length fraction of stature.
fn dempster_row(part: Part) -> (f64, f64, f64, f64) {
    match part {
        // lateral malleolus - head of 2nd metatarsal; length: foot length 0.152 H
        Part::Foot => (0.0145, 0.500, 0.475, 0.152),
        // femoral condyles - medial malleolus; length: shank 0.246 H
        Part::LowerLeg => (0.0465, 0.433, 0.302, 0.246),
        // greater trochanter - femoral condyles; length: thigh 0.245 H
        Part::UpperLeg => (0.100, 0.433, 0.323, 0.245),
        // greater trochanter - glenohumeral joint; length: trunk 0.288 H; no Rg in Table 4.1
        Part::Trunk => (0.497, 0.500, f64::NAN, 0.288),
        // head and neck: CoM at the ear canal (1.000 from C7-T1); length: neck 0.052 H + head 0.130 H
        Part::Head => (0.081, 1.000, 0.495, 0.182),
        // glenohumeral joint - elbow axis; length: upper arm 0.186 H
        Part::UpperArm => (0.028, 0.436, 0.322, 0.186),
        // elbow axis - ulnar styloid; length: forearm 0.146 H
        Part::Forearm => (0.016, 0.430, 0.303, 0.146),
        // wrist axis - knuckle II; length: hand 0.108 H
        Part::Hand => (0.006, 0.506, 0.297, 0.108),
    }
}

/// The fractions of `part` in `table`.
pub fn fractions(table: Table, part: Part) -> Fractions {
    match table {
        Table::DeLevaMale | Table::DeLevaFemale => {
            let k = usize::from(table == Table::DeLevaFemale);
            let r = de_leva_row(part);
            let com = if r.origin_distal { 1.0 - r.com[k] } else { r.com[k] };
            let gyration = if part == Part::Foot {
                [r.r_long[k], r.r_sag[k], r.r_trans[k]]
            } else {
                [r.r_sag[k], r.r_long[k], r.r_trans[k]]
            };
            Fractions {
                mass: r.mass[k],
                length: r.length_mm[k] / 1000.0 / DE_LEVA_STATURE[k],
                com,
                gyration,
                note: if r.origin_distal {
                    "de Leva Table 4 (centre of mass measured from the top landmark there)"
                } else {
                    "de Leva Table 4"
                },
            }
        }
        Table::Dempster => {
            let (mass, com, rg, length) = dempster_row(part);
            // Winter's Table 4.1 has one radius about the centre of mass (the transverse axes)
            // and none about the long axis, nor any for the trunk: de Leva's male values stand in.
            let dl = fractions(Table::DeLevaMale, part);
            let (gyration, note) = if rg.is_nan() {
                (
                    dl.gyration,
                    "Dempster/Winter Table 4.1; radii of gyration de Leva male (Winter has none for the trunk)",
                )
            } else if part == Part::Foot {
                (
                    [dl.gyration[0], rg, rg],
                    "Dempster/Winter Table 4.1; long-axis radius de Leva male",
                )
            } else {
                (
                    [rg, dl.gyration[1], rg],
                    "Dempster/Winter Table 4.1; long-axis radius de Leva male",
                )
            };
            Fractions {
                mass,
                length,
                com,
                gyration,
                note,
            }
        }
    }
}

/// Drillis-Contini widths as fractions of stature (Winter Fig. 4.1): hip width and shoulder
/// width, and the ankle height.
pub const HIP_WIDTH: f64 = 0.191;
pub const SHOULDER_WIDTH: f64 = 0.259;
pub const ANKLE_HEIGHT: f64 = 0.039;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_fractions_sum_to_one_over_a_whole_body() {
        for table in [Table::DeLevaMale, Table::DeLevaFemale, Table::Dempster] {
            let paired = [
                Part::Foot,
                Part::LowerLeg,
                Part::UpperLeg,
                Part::UpperArm,
                Part::Forearm,
                Part::Hand,
            ];
            let sum: f64 = paired.iter().map(|&p| 2.0 * fractions(table, p).mass).sum::<f64>()
                + fractions(table, Part::Trunk).mass
                + fractions(table, Part::Head).mass;
            assert!((sum - 1.0).abs() < 2e-4, "{table:?}: {sum}");
        }
    }
}
