//! Errors that reach the user: one line naming the file, the place and what is wrong.
//!
//! Bad input ([`Error::Input`]) and numerical failures of a solve ([`Error::Singular`],
//! [`Error::OutOfReach`], [`Error::PathDeparture`], [`Error::JointLimit`], [`Error::Diverged`],
//! [`Error::MassMatrix`])
//! exit with code 2; a check that ran and failed ([`Error::Check`]) with code 1. The numerical
//! variants carry their data (time, singular value, joints), so that a sweep can count them and
//! a Python caller can catch them by kind; every variant prints as one line.

/// An error with enough context to be printed on one line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The input is wrong: a file that cannot be read or parsed, an unknown name, a value out of
    /// range. `file` is the path as the user gave it, `place` the element, key, line or time
    /// where the problem sits.
    #[error("{}", located(file, place, msg))]
    Input { file: String, place: String, msg: String },
    /// A verification or a `--strict` limit check failed.
    #[error("{}", one_line(.0))]
    Check(String),
    /// A singular posture: the task rows cannot be moved independently at `time` (s), the
    /// smallest singular value of the task Jacobian being `sigma` (NaN when not computed).
    #[error("{}", timed(file, *time, msg))]
    Singular {
        file: String,
        time: f64,
        sigma: f64,
        msg: String,
    },
    /// A commanded target farther from the chain's first joint (`distance`, m) than the chain
    /// reaches (`reach`, m), found before solving.
    #[error("{}", timed(file, *time, msg))]
    OutOfReach {
        file: String,
        time: f64,
        distance: f64,
        reach: f64,
        msg: String,
    },
    /// The end-effector left the path by more than `max_path_error`: `position` (m) and
    /// `orientation` (rad) are the errors over the controlled rows at `time` (s).
    #[error("{}", timed(file, *time, msg))]
    PathDeparture {
        file: String,
        time: f64,
        position: f64,
        orientation: f64,
        msg: String,
    },
    /// `limits: keep`: the task cannot go on within the joint limits at `time` (s): `joint` is
    /// held on (or was pushed past) a limit that the other joints cannot relieve.
    #[error("{}", timed(file, *time, msg))]
    JointLimit {
        file: String,
        time: f64,
        joint: String,
        msg: String,
    },
    /// A joint value, velocity, acceleration or torque became non-finite at `time` (s).
    #[error("{}", timed(file, *time, msg))]
    Diverged { file: String, time: f64, msg: String },
    /// The mass matrix of `model` is not positive definite, so forward dynamics cannot run;
    /// `joints` lists the joints that move no mass (empty when no such joint explains it).
    #[error("{}", located(model, "forward dynamics", msg))]
    MassMatrix {
        model: String,
        joints: Vec<String>,
        msg: String,
    },
}

impl Error {
    /// Bad input in `file` at `place`.
    pub fn input(file: impl Into<String>, place: impl Into<String>, msg: impl Into<String>) -> Self {
        Error::Input {
            file: file.into(),
            place: place.into(),
            msg: msg.into(),
        }
    }

    /// The process exit code the command line uses for this error (README: "Exit codes").
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Check(_) => 1,
            _ => 2,
        }
    }

    /// True for the failures of a solve or a replay that the numbers caused (singular posture,
    /// out of reach, departure from the path, divergence, a mass matrix that is not positive
    /// definite), as opposed to bad input or a failed check.
    pub fn is_numerical(&self) -> bool {
        !matches!(self, Error::Input { .. } | Error::Check(_))
    }

    /// The time (s) of a numerical failure during a solve, when it has one.
    pub fn time(&self) -> Option<f64> {
        match self {
            Error::Singular { time, .. }
            | Error::OutOfReach { time, .. }
            | Error::PathDeparture { time, .. }
            | Error::JointLimit { time, .. }
            | Error::Diverged { time, .. } => Some(*time),
            _ => None,
        }
    }
}

/// `file: place: msg`, leaving out the empty parts.
fn located(file: &str, place: &str, msg: &str) -> String {
    let msg = one_line(msg);
    match (file.is_empty(), place.is_empty()) {
        (false, false) => format!("{file}: {place}: {msg}"),
        (false, true) => format!("{file}: {msg}"),
        (true, false) => format!("{place}: {msg}"),
        (true, true) => msg,
    }
}

/// `file: t = 1.2345 s: msg`.
fn timed(file: &str, time: f64, msg: &str) -> String {
    located(file, &format!("t = {time:.4} s"), msg)
}

/// Folds a message onto one line, so that every error stays one line however it was built.
fn one_line(msg: &str) -> String {
    scientific(&msg.split_whitespace().collect::<Vec<_>>().join(" "))
}

/// The message with every number of more than 17 digits (an absurd input such as `1e300`
/// printed by `{}` as 301 digits) in scientific notation, shortest round-trip (`1e300`).
fn scientific(msg: &str) -> String {
    let mut out = String::with_capacity(msg.len());
    let mut rest = msg;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let mut end = tail.find(|c: char| !c.is_ascii_digit()).unwrap_or(tail.len());
        if tail[end..].starts_with('.') && tail[end + 1..].starts_with(|c: char| c.is_ascii_digit()) {
            end += 1 + tail[end + 1..]
                .find(|c: char| !c.is_ascii_digit())
                .unwrap_or(tail.len() - end - 1);
        }
        let number = &tail[..end];
        let digits = number.bytes().filter(u8::is_ascii_digit).count();
        match number.parse::<f64>() {
            Ok(x) if digits > 17 && x.is_finite() => out.push_str(&format!("{x:e}")),
            _ => out.push_str(number),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// A note for a CSV cell or header that holds another separator: ` (the file separates its
/// values with ';', evasolve reads comma-separated CSV: write 0.1,0.2 rather than 0.1;0.2)`,
/// or nothing.
pub fn separator_hint(text: &str) -> String {
    [(';', "';'"), ('\t', "tabs"), ('|', "'|'")]
        .iter()
        .find(|(c, _)| text.contains(*c))
        .map(|(_, name)| {
            format!(" (the file separates its values with {name}; evasolve reads comma-separated CSV: separate them with ',')")
        })
        .unwrap_or_default()
}

/// Result with evasolve's error.
pub type Result<T> = std::result::Result<T, Error>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absurd_numbers_print_in_scientific_notation() {
        let huge = format!("mass must be at most 1e6 kg, not {}", 1e300);
        let e = Error::input("t.yaml", "line 3", format!("{huge} (or {} m)", -2.5e40));
        assert_eq!(
            e.to_string(),
            "t.yaml: line 3: mass must be at most 1e6 kg, not 1e300 (or -2.5e40 m)"
        );
        let plain = Error::input("t.yaml", "line 12", "0.075 m at t = 12.25 s, 1234567890123 ns");
        assert_eq!(
            plain.to_string(),
            "t.yaml: line 12: 0.075 m at t = 12.25 s, 1234567890123 ns"
        );
    }

    #[test]
    fn every_kind_prints_on_one_line_with_its_place() {
        let e = Error::input("task.yaml", "line 3, key 'rate'", "rate must be\n  positive");
        assert_eq!(e.to_string(), "task.yaml: line 3, key 'rate': rate must be positive");
        assert_eq!(e.exit_code(), 2);
        assert!(!e.is_numerical());
        let s = Error::Singular {
            file: "t.yaml".into(),
            time: 1.5,
            sigma: 0.0,
            msg: "singular posture".into(),
        };
        assert_eq!(s.to_string(), "t.yaml: t = 1.5000 s: singular posture");
        assert!(s.is_numerical() && s.exit_code() == 2 && s.time() == Some(1.5));
        let m = Error::MassMatrix {
            model: "arm".into(),
            joints: vec!["j".into()],
            msg: "singular".into(),
        };
        assert_eq!(m.to_string(), "arm: forward dynamics: singular");
        assert_eq!(Error::Check("a\nb".into()).exit_code(), 1);
    }
}
