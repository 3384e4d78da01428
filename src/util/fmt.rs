//! Numbers as text: the shortest round-trip form for the CSV files, and a form with at least
//! three significant digits for people.

/// Appends `v` to a CSV line in the shortest text that reads back to the same number (Schubfach,
/// the `zmij` crate). Non-finite values are refused before anything is written, so they never
/// reach this point; they would print as `NaN`/`inf`.
#[inline]
pub fn push_number(line: &mut String, buf: &mut zmij::Buffer, v: f64) {
    line.push_str(buf.format(v));
}

/// `v` with at least three significant digits (and two decimals), scientific when tiny.
pub fn significant(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a < 1e-3 {
        return format!("{v:.2e}");
    }
    let decimals = if a == 0.0 {
        2
    } else {
        (2 - a.log10().floor() as i32).clamp(2, 6) as usize
    };
    format!("{v:.decimals$}")
}
