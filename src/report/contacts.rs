//! The table's per-contact lines: each contact's peak force and moment over the run, from the
//! solution's contact wrenches (the `contact.<link>.*` columns). Contact limits are not judged
//! yet: the line says so, and the verdict claims nothing for them.

use std::fmt::Write;

use crate::algorithm::contact_split::ContactKind;
use crate::solve::Solution;
use crate::task::Task;

/// One line per contact: `contact 'left_foot' (weld): peak force 240.3 N at t = 0.000 s, peak
/// moment 8.69 N m at t = 0.000 s (limits not judged)`.
pub fn lines(task: &Task, sol: &Solution, s: &mut String) {
    let m: usize = task.contacts.iter().map(|c| c.kind.rows()).sum();
    if m == 0 || sol.contact.len() != m * sol.len() {
        return;
    }
    let mut col = 0;
    for c in &task.contacts {
        let (mut force, mut moment) = ((0.0f64, 0.0), (0.0f64, 0.0));
        for (k, row) in sol.contact.chunks_exact(m).enumerate() {
            let w = &row[col..col + c.kind.rows()];
            let f = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            if f > force.0 {
                force = (f, sol.time[k]);
            }
            if c.kind == ContactKind::Weld {
                let n = (w[3] * w[3] + w[4] * w[4] + w[5] * w[5]).sqrt();
                if n > moment.0 {
                    moment = (n, sol.time[k]);
                }
            }
        }
        let _ = write!(
            s,
            "contact '{}' ({}): peak force {:.4} N at t = {:.3} s",
            c.link,
            c.kind.key(),
            force.0,
            force.1
        );
        if c.kind == ContactKind::Weld {
            let _ = write!(s, ", peak moment {:.4} N m at t = {:.3} s", moment.0, moment.1);
        }
        let _ = writeln!(s, " (limits not judged)");
        col += c.kind.rows();
    }
}
