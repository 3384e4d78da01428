//! The values a sweep gives one key: `KEY=a..b:n` (n values from a to b inclusive, evenly
//! spaced), `KEY=a..b:n:log` (evenly spaced in the logarithm), or a list `KEY=a,b,c`; values
//! take units as the task does (`30 deg`, `20 s`) and are kept in SI. Several keys make the full
//! grid ([`Grid`]), row-major in the order the keys were given.

use crate::error::{Error, Result};
use crate::units::{parse_quantity, Dim};

/// The largest number of variants one sweep takes.
pub const MAX_VARIANTS: usize = 10_000_000;

/// One varied key and its values (SI), with the kind of unit the values were written with.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub key: String,
    pub values: Vec<f64>,
    /// The unit kind of the values as written (`Plain` when they carried no unit).
    pub dim: Dim,
}

/// Splits `KEY=RANGE` at its first `=`; `flag` names the option in messages.
pub fn split_assignment<'a>(text: &'a str, flag: &str) -> Result<(&'a str, &'a str)> {
    let (key, range) = text.split_once('=').ok_or_else(|| {
        Error::input(
            "",
            flag,
            format!("'{text}' is not KEY=RANGE (e.g. path.period=15..25:11, payload.mass=100,200,400)"),
        )
    })?;
    let key = key.trim();
    if key.is_empty() {
        return Err(Error::input("", flag, format!("'{text}' names no key before '='")));
    }
    Ok((key, range.trim()))
}

/// One value of a range: a number with an optional unit, in SI.
fn quantity(text: &str, flag: &str, key: &str) -> Result<(f64, Dim)> {
    parse_quantity(text).map_err(|m| Error::input("", format!("{flag} {key}"), m))
}

/// The one unit kind of several values (plain numbers fit any).
fn common_dim(dims: &[Dim], flag: &str, key: &str) -> Result<Dim> {
    let mut dim = Dim::Plain;
    for &d in dims {
        if d == Dim::Plain {
            continue;
        }
        if dim != Dim::Plain && d != dim {
            return Err(Error::input(
                "",
                format!("{flag} {key}"),
                format!("the range mixes {} and {}", dim.noun(), d.noun()),
            ));
        }
        dim = d;
    }
    Ok(dim)
}

/// Parses the values of `range` for `key` (see the module's doc).
pub fn parse_range(key: &str, range: &str) -> Result<Axis> {
    let flag = "--vary";
    let bad = |msg: String| Error::input("", format!("{flag} {key}"), msg);
    if range.is_empty() {
        return Err(bad("no values after '=' (write a..b:n, a..b:n:log or a,b,c)".into()));
    }
    let Some((from, rest)) = range.split_once("..") else {
        if range.contains(':') {
            return Err(bad(format!(
                "'{range}' is not a range: write a..b:n, a..b:n:log or a,b,c"
            )));
        }
        let parsed = range
            .split(',')
            .map(|v| quantity(v, flag, key))
            .collect::<Result<Vec<_>>>()?;
        let dims: Vec<Dim> = parsed.iter().map(|p| p.1).collect();
        return Ok(Axis {
            key: key.into(),
            values: parsed.iter().map(|p| p.0).collect(),
            dim: common_dim(&dims, flag, key)?,
        });
    };
    let mut parts = rest.split(':');
    let to = parts.next().unwrap_or("");
    let count = parts.next().ok_or_else(|| {
        bad(format!(
            "'{range}' gives no number of values: write {from}..{to}:n (or a list a,b,c)"
        ))
    })?;
    let log = match parts.next() {
        None => false,
        Some("log") => true,
        Some(other) => return Err(bad(format!("unknown spacing '{other}' in '{range}' (only 'log')"))),
    };
    if let Some(extra) = parts.next() {
        return Err(bad(format!("'{range}' has an extra part ':{extra}'")));
    }
    let n: i64 = count
        .trim()
        .parse()
        .map_err(|_| bad(format!("'{count}' is not a whole number of values in '{range}'")))?;
    if n < 1 {
        return Err(bad(format!("n must be at least 1, not {n}, in '{range}'")));
    }
    if n as u64 > MAX_VARIANTS as u64 {
        return Err(bad(format!("{n} values is more than a sweep takes ({MAX_VARIANTS})")));
    }
    let (a, da) = quantity(from, flag, key)?;
    let (b, db) = quantity(to, flag, key)?;
    let dim = common_dim(&[da, db], flag, key)?;
    let values = if log {
        if a == 0.0 || b == 0.0 || (a < 0.0) != (b < 0.0) {
            return Err(bad(format!(
                "a log range cannot include or cross zero ('{range}'): both ends must have the same sign"
            )));
        }
        log_spaced(a, b, n as usize)
    } else {
        linear(a, b, n as usize)
    };
    Ok(Axis {
        key: key.into(),
        values,
        dim,
    })
}

/// `n` values from `a` to `b`, evenly spaced, the ends exact. Each inner value is the number
/// with the fewest significant digits within a few rounding errors of `a + (b - a) i / (n - 1)`,
/// so that `0.05..0.15:6` gives 0.11 rather than 0.10999999999999999.
pub fn linear(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n == 1 {
        return vec![a];
    }
    let last = (n - 1) as f64;
    let tolerance = 8.0 * f64::EPSILON * a.abs().max(b.abs());
    (0..n)
        .map(|i| match i {
            0 => a,
            _ if i == n - 1 => b,
            _ => tidy(a + (b - a) * (i as f64 / last), tolerance),
        })
        .collect()
}

/// The number with the fewest significant digits within `tolerance` of `v` (`v` itself when
/// none is shorter).
fn tidy(v: f64, tolerance: f64) -> f64 {
    (1..17)
        .filter_map(|digits| format!("{v:.*e}", digits - 1).parse::<f64>().ok())
        .find(|r| (r - v).abs() <= tolerance)
        .unwrap_or(v)
}

/// `n` values from `a` to `b` (same sign, non-zero), evenly spaced in the logarithm.
fn log_spaced(a: f64, b: f64, n: usize) -> Vec<f64> {
    let sign = a.signum();
    let logs = linear(a.abs().ln(), b.abs().ln(), n);
    logs.iter()
        .enumerate()
        .map(|(i, l)| match i {
            0 => a,
            _ if i == n - 1 => b,
            _ => sign * l.exp(),
        })
        .collect()
}

/// The full grid of several axes: variant `i` takes, for each axis, the value at its digit of
/// `i` in the mixed radix of the axes' sizes, the last axis varying fastest (row-major in the
/// order given).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub axes: Vec<Axis>,
}

impl Grid {
    /// The grid of `axes`; refused when a key repeats or the grid holds more than
    /// [`MAX_VARIANTS`].
    pub fn new(axes: Vec<Axis>) -> Result<Grid> {
        for (i, a) in axes.iter().enumerate() {
            if axes[..i].iter().any(|b| b.key == a.key) {
                return Err(Error::input("", "--vary", format!("key '{}' is varied twice", a.key)));
            }
        }
        let mut total: usize = 1;
        for a in &axes {
            total = total
                .checked_mul(a.values.len())
                .filter(|&t| t <= MAX_VARIANTS)
                .ok_or_else(|| {
                    let sizes: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
                    Error::input(
                        "",
                        "--vary",
                        format!(
                            "the grid {} holds more than {MAX_VARIANTS} variants: split the study or use fewer values",
                            sizes.join(" x ")
                        ),
                    )
                })?;
        }
        Ok(Grid { axes })
    }

    /// Number of variants.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    /// True when some axis has no values (never, for a grid from [`parse_range`]).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The index of each axis's value in variant `i`.
    pub fn digits(&self, mut i: usize) -> Vec<usize> {
        let mut d = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            d[k] = i % a.values.len();
            i /= a.values.len();
        }
        d
    }

    /// The values of variant `i`, one per axis.
    pub fn point(&self, i: usize) -> Vec<f64> {
        self.digits(i)
            .iter()
            .zip(&self.axes)
            .map(|(&k, a)| a.values[k])
            .collect()
    }

    /// The keys, in order.
    pub fn keys(&self) -> Vec<&str> {
        self.axes.iter().map(|a| a.key.as_str()).collect()
    }
}

/// Which share of a grid one machine solves: the variants whose index is `index` modulo
/// `count` (`--shard K/N`, for a batch scheduler's job array).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` with `0 <= K < N`.
    pub fn parse(text: &str) -> Result<Shard> {
        let bad = |msg: String| Error::input("", "--shard", msg);
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad(format!("'{text}' is not K/N (e.g. 0/4: the first of four shards)")))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| bad(format!("'{k}' in '{text}' is not a whole number")))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| bad(format!("'{n}' in '{text}' is not a whole number")))?;
        if n == 0 {
            return Err(bad(format!("'{text}': the number of shards must be at least 1")));
        }
        if k >= n {
            return Err(bad(format!(
                "shard {k} of {n} does not exist: K runs from 0 to {} (K < N)",
                n - 1
            )));
        }
        Ok(Shard { index: k, count: n })
    }

    /// The whole grid as one shard.
    pub fn whole() -> Shard {
        Shard { index: 0, count: 1 }
    }

    /// The variants of a grid of `total` this shard solves.
    pub fn variants(&self, total: usize) -> impl Iterator<Item = usize> + '_ {
        (self.index..total).step_by(self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_lists_and_log_spacing() {
        let a = parse_range("path.period", "15..25:3").unwrap();
        assert_eq!(a.values, vec![15.0, 20.0, 25.0]);
        let a = parse_range("path.radius", "0.05..0.15:6").unwrap();
        assert_eq!(a.values, vec![0.05, 0.07, 0.09, 0.11, 0.13, 0.15]);
        let a = parse_range("k", "1..100:3:log").unwrap();
        assert_eq!(a.values[0], 1.0);
        assert!((a.values[1] - 10.0).abs() < 1e-12);
        assert_eq!(a.values[2], 100.0);
        let a = parse_range("initial.knee", "30 deg,45 deg").unwrap();
        assert_eq!(a.dim, Dim::Angle);
        assert!((a.values[1] - std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        let a = parse_range("gravity.1", "-9.81..0:2").unwrap();
        assert_eq!(a.values, vec![-9.81, 0.0]);
        for bad in [
            "1..2",
            "1..2:0",
            "1..2:x",
            "-1..1:3:log",
            "0..1:3:log",
            "1..2:3:lin",
            "a,b",
            "1 deg..2 s:2",
        ] {
            assert!(parse_range("k", bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn grid_is_row_major_and_shards_partition_it() {
        let g = Grid::new(vec![
            parse_range("a", "1,2").unwrap(),
            parse_range("b", "10,20,30").unwrap(),
        ])
        .unwrap();
        assert_eq!(g.len(), 6);
        assert_eq!(g.point(0), vec![1.0, 10.0]);
        assert_eq!(g.point(1), vec![1.0, 20.0]);
        assert_eq!(g.point(3), vec![2.0, 10.0]);
        let mut seen: Vec<usize> = (0..4)
            .flat_map(|k| Shard { index: k, count: 4 }.variants(6).collect::<Vec<_>>())
            .collect();
        seen.sort_unstable();
        assert_eq!(seen, (0..6).collect::<Vec<_>>());
        assert!(Shard::parse("4/4").is_err());
        assert!(Shard::parse("1/0").is_err());
        assert_eq!(Shard::parse("3/4").unwrap(), Shard { index: 3, count: 4 });
        let big = parse_range("c", "0..1:10000").unwrap();
        assert!(Grid::new(vec![big.clone(), big]).is_err());
    }
}
