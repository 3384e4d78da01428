//! Where a series of "beyond the limit" values is beyond it: the first crossing and the time
//! outside, with the series linear between samples (every item of the verdict uses it).

/// Where a series `beyond[k]` (positive: outside) is outside: the first crossing time, the
/// total time outside and the worst sample, with the series linear between samples. `None`
/// when it never goes above `slack`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excursion {
    pub first_time: f64,
    pub time_outside: f64,
    pub worst: usize,
}

/// The [`Excursion`] of `beyond` over `time`.
pub fn excursion(beyond: &[f64], time: &[f64], slack: f64) -> Option<Excursion> {
    let worst = (0..beyond.len()).max_by(|&a, &b| beyond[a].total_cmp(&beyond[b]))?;
    if beyond[worst] <= slack {
        return None;
    }
    let (mut first, mut outside) = (None, 0.0);
    if beyond[0] > 0.0 {
        first = Some(time[0]);
    }
    for k in 1..beyond.len() {
        let (b0, b1, t0, t1) = (beyond[k - 1], beyond[k], time[k - 1], time[k]);
        let (enter, share) = match (b0 > 0.0, b1 > 0.0) {
            (true, true) => (t0, t1 - t0),
            (false, true) => {
                let at = t0 + (t1 - t0) * (-b0) / (b1 - b0);
                (at, t1 - at)
            }
            (true, false) => (t0, (t1 - t0) * b0 / (b0 - b1)),
            (false, false) => continue,
        };
        first.get_or_insert(enter);
        outside += share;
    }
    Some(Excursion {
        first_time: first.unwrap_or(time[worst]),
        time_outside: outside,
        worst,
    })
}
