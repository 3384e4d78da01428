//! Bounds of a human body, so that a unit slip (`height: 188` meant as cm) or a typo
//! (`mass: 9800`) is refused with a hint instead of building a giant.
//!
//! The bounds enclose every subject of ANSUR II, the US Army's 2012 anthropometric survey
//! (4082 men and 1986 women; figures from its public raw data): stature 1409-1993 mm, body
//! mass 35.8-144.2 kg, BMI 15.4-43.5. They are rounded outward, so that anyone inside the
//! survey passes; NASA's crew design population (1st percentile female to 99th percentile
//! male, OCHMO-HB-004 Table 1) is 148.6-194.6 cm, well inside.

/// Stature bounds (m): ANSUR II's 1.409-1.993 m rounded outward.
pub const HEIGHT: (f64, f64) = (1.40, 2.00);
/// Body mass bounds (kg): ANSUR II's 35.8-144.2 kg rounded outward.
pub const MASS: (f64, f64) = (35.0, 150.0);
/// Body mass index bounds (kg/m^2): ANSUR II's 15.4-43.5 rounded outward.
pub const BMI: (f64, f64) = (15.0, 45.0);

const SURVEY: &str = "ANSUR II, US Army 2012";

/// A height (m) inside [`HEIGHT`], else why not, with the unit it was likely meant in.
pub fn height(h: f64) -> Result<(), String> {
    if (HEIGHT.0..=HEIGHT.1).contains(&h) {
        return Ok(());
    }
    let shown = super::urdf_out::num(h);
    let hint = [(100.0, "cm"), (1000.0, "mm")]
        .iter()
        .find(|(per_m, _)| (HEIGHT.0..=HEIGHT.1).contains(&(h / per_m)))
        .map_or_else(
            || " is not a human stature".to_string(),
            |(_, unit)| format!(": did you mean {shown} {unit}?"),
        );
    Err(format!(
        "height {shown} m{hint} (a human stature is {}-{} m, {SURVEY}; height takes m, cm or mm)",
        HEIGHT.0, HEIGHT.1
    ))
}

/// A body mass (kg) inside [`MASS`], else why not, with the unit it was likely meant in.
pub fn mass(m: f64) -> Result<(), String> {
    if (MASS.0..=MASS.1).contains(&m) {
        return Ok(());
    }
    let shown = super::urdf_out::num(m);
    let hint = if (MASS.0..=MASS.1).contains(&(m / 1000.0)) {
        format!(": did you mean {shown} g?")
    } else if (MASS.0..=MASS.1).contains(&(m * 0.453_592_37)) {
        format!(
            ": in pounds that is {} kg",
            crate::util::fmt::rounded(m * 0.453_592_37, 3)
        )
    } else {
        " is not a human body mass".into()
    };
    Err(format!(
        "mass {shown} kg{hint} (a human body is {}-{} kg, {SURVEY}; the suit and payload go under `suit` and `payload`)",
        MASS.0, MASS.1
    ))
}

/// A body mass index inside [`BMI`] for height `h` (m) and mass `m` (kg), else why not.
pub fn bmi(h: f64, m: f64) -> Result<(), String> {
    let b = m / (h * h);
    if (BMI.0..=BMI.1).contains(&b) {
        return Ok(());
    }
    Err(format!(
        "mass {} kg at height {} m is a body mass index of {}, not a human one ({}-{} kg/m^2, {SURVEY})",
        super::urdf_out::num(m),
        super::urdf_out::num(h),
        crate::util::fmt::rounded(b, 3),
        BMI.0,
        BMI.1
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_slips_are_refused_with_the_unit_meant() {
        assert!(height(1.88).is_ok() && height(1.409).is_ok() && height(1.993).is_ok());
        let e = height(188.0).unwrap_err();
        assert!(e.starts_with("height 188 m: did you mean 188 cm?"), "{e}");
        let e = height(1880.0).unwrap_err();
        assert!(e.starts_with("height 1880 m: did you mean 1880 mm?"), "{e}");
        let e = height(3.0).unwrap_err();
        assert!(e.starts_with("height 3 m is not a human stature"), "{e}");
        assert!(mass(98.0).is_ok() && mass(35.8).is_ok() && mass(144.2).is_ok());
        let e = mass(9800.0).unwrap_err();
        assert!(e.starts_with("mass 9800 kg is not a human body mass"), "{e}");
        let e = mass(98000.0).unwrap_err();
        assert!(e.starts_with("mass 98000 kg: did you mean 98000 g?"), "{e}");
        assert!(mass(250.0).unwrap_err().contains("in pounds that is 113 kg"));
        assert!(bmi(1.741, 73.0).is_ok());
        let e = bmi(1.90, 40.0).unwrap_err();
        assert!(e.contains("body mass index of 11.1"), "{e}");
    }
}
