//! How numbers and values read in the messages of the URDF reader.

/// A number for a message: up to 6 significant digits, no trailing zeros, no `-0`.
pub(super) fn num(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let magnitude = x.abs().log10().floor();
    if !(-4.0..6.0).contains(&magnitude) {
        return format!("{x:.5e}");
    }
    let decimals = (5.0 - magnitude).max(0.0) as usize;
    let text = format!("{x:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".to_string()
    } else {
        text.to_string()
    }
}

/// The first line of a possibly multi-line message.
pub(super) fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or(s)
}

/// What a value that cannot be read as `count` numbers looks like to a person, or `None` when
/// it can.
pub(super) fn number_problem(value: &str, count: usize) -> Option<String> {
    let parts: Vec<&str> = value.split_whitespace().collect();
    let parsed = parts.iter().all(|p| p.parse::<f64>().is_ok());
    if parts.len() == count && parsed {
        return None;
    }
    let hint = if value.contains("${") || value.contains("$(") {
        " (a xacro expression: run xacro to expand the file first)"
    } else {
        ""
    };
    Some(if count == 1 {
        format!("is not a number{hint}")
    } else if parsed {
        format!("has {} numbers, {count} expected{hint}", parts.len())
    } else {
        format!("is not {count} numbers{hint}")
    })
}

pub(super) fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

pub(super) fn vec_text(v: &[f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

/// An `<origin>` with a NaN or infinite number, said with the numbers.
pub(super) fn origin_problem(what: &str, origin: &urdf_rs::Pose) -> Option<String> {
    for (attr, v) in [("xyz", &origin.xyz.0), ("rpy", &origin.rpy.0)] {
        if !finite3(v) {
            return Some(format!(
                "{what} {attr}=\"{}\" has a NaN or infinite number",
                vec_text(v)
            ));
        }
    }
    None
}

/// The 1-based line of byte offset `pos` in `text`.
pub(super) fn line_at(text: &str, pos: usize) -> u32 {
    let end = pos.min(text.len());
    1 + text.as_bytes()[..end].iter().filter(|&&b| b == b'\n').count() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_at_counts_newlines() {
        assert_eq!(line_at("a\nb\nc", 0), 1);
        assert_eq!(line_at("a\nb\nc", 2), 2);
        assert_eq!(line_at("a\nb\nc", 100), 3);
    }

    #[test]
    fn numbers_read_short() {
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(3e-6), "3.00000e-6");
    }
}
