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

/// `a` and `b` with `min` decimals, or as many more (up to 9) as it takes for the two texts to
/// differ when the numbers do: a failing effort must not read as equal to its capacity
/// (`13.1005` against `13.1000`, not `13.1` against `13.1`).
pub fn apart(a: f64, b: f64, min: usize) -> (String, String) {
    let mut d = min;
    loop {
        let (x, y) = (format!("{a:.d$}"), format!("{b:.d$}"));
        if x != y || a == b || d >= 9 {
            return (x, y);
        }
        d += 1;
    }
}

/// A share in % of a limit, with the decimals it takes to show which side of 100 it is on
/// (`100.04`, not `100`), at least `min`.
pub fn share_pct(share: f64, min: usize) -> String {
    apart(share, 100.0, min).0
}

/// Appends `x` in the shortest form that reads back exactly: plain decimals for magnitudes in
/// [1e-4, 1e15) and zero, scientific notation (`1.5e-7`) otherwise, so that no number spells
/// out hundreds of zeros.
pub fn format_number(s: &mut String, x: f64) {
    crate::util::io::push_shortest(s, &mut zmij::Buffer::new(), x);
}

/// `v` to `digits` significant digits, for rates and counts a person reads (`163`, `12.3`,
/// `0.812`), never in exponent form for ordinary magnitudes.
pub fn rounded(v: f64, digits: i32) -> String {
    if !v.is_finite() || v == 0.0 {
        return if v.is_finite() { "0".into() } else { "-".into() };
    }
    let decimals = (digits - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let scale = 10f64.powi(v.abs().log10().floor() as i32 + 1 - digits);
    let r = if decimals == 0 { (v / scale).round() * scale } else { v };
    format!("{r:.decimals$}")
}

#[cfg(test)]
mod boundary_tests {
    use super::*;

    #[test]
    fn failing_values_read_apart_from_their_limit() {
        assert_eq!(apart(13.1004, 13.1, 1), ("13.1004".into(), "13.1000".into()));
        assert_eq!(apart(12.0, 13.1, 1), ("12.0".into(), "13.1".into()));
        assert_eq!(apart(13.1, 13.1, 1), ("13.1".into(), "13.1".into()));
        assert_eq!(share_pct(100.04, 0), "100.04");
        assert_eq!(share_pct(99.96, 0), "99.96");
        assert_eq!(share_pct(87.3, 0), "87");
        assert_eq!(share_pct(100.0, 0), "100");
    }

    #[test]
    fn rates_keep_three_digits() {
        assert_eq!(rounded(162.9568, 3), "163");
        assert_eq!(rounded(12.345, 3), "12.3");
        assert_eq!(rounded(0.81234, 3), "0.812");
        assert_eq!(rounded(15678.0, 3), "15700");
        assert_eq!(rounded(0.0, 3), "0");
    }
}
