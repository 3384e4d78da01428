//! Tutorial: a sweep from code.
//!
//! What `evasolve sweep tasks/spartan_circle_envelope.yaml --vary duration=10,14,20
//! --vary path.period=10,14,20` does, as a program: the task file, its robot and its crew file are
//! read once (`Study`), the grid of variants is built from ranges written as on the command line,
//! and every variant is solved on every core and judged by the feasibility verdict, one row each.
//! It prints the rows and checks the physics on the variants that make one whole turn: in
//! microgravity the torques are inertial, and the min-norm motion follows the same joint-space
//! curve at any speed, so every peak torque falls as 1 / period^2. (Over several turns it would
//! not: min-norm motions drift, a closed path in space is not a closed one in the joints.) It also
//! solves one variant on its own, from the task document with the keys set, and finds the same
//! peaks.
//!
//! ```sh
//! cargo run --release --example sweep_from_code
//! ```

use std::path::Path;

use evasolve::sweep::{self, parse_range, Grid, Shard, Study};

fn main() -> Result<(), evasolve::Error> {
    let file = Path::new("tasks/spartan_circle_envelope.yaml");
    let study = Study::load(file)?;
    // Two keys make the full grid, 3 x 3 variants, the last key varying fastest.
    let grid = Grid::new(vec![
        parse_range("duration", "10,14,20")?,
        parse_range("path.period", "10,14,20")?,
    ])?;
    let keys = study.keys(&grid)?;
    // All variants (no shard), one thread per core (0), no progress bar.
    let rows = sweep::run(&study, &grid, &keys, Shard::whole(), 0, &|| ())?;

    let wrist = study.model.dof("wrist").expect("the astronaut has a wrist");
    println!("{} variants of {}", rows.len(), file.display());
    println!(
        "{:>12} {:>10} {:>9} {:>14} {:>16}  limiting",
        "duration (s)", "period (s)", "feasible", "min margin (%)", "wrist peak (N m)"
    );
    let mut one_turn = Vec::new();
    for row in &rows {
        let (duration, period) = (row.values[0], row.values[1]);
        let m = row
            .outcome
            .as_ref()
            .map_err(|e| evasolve::Error::input(&study.file, "", e.clone()))?;
        println!(
            "{duration:>12.1} {period:>10.1} {:>9} {:>14.2} {:>16.4}  {}",
            m.feasible,
            m.min_margin_pct.unwrap_or(f64::NAN),
            m.peak_tau[wrist],
            m.limiting.join(", ")
        );
        if duration == period {
            one_turn.push((period, m));
        }
    }

    // One whole turn in each diagonal variant. In microgravity the torques are inertial, and the
    // min-norm motion follows the same joint-space curve at any speed (qd = J+ v scales with v),
    // so every peak torque falls as 1 / period^2: peak x period^2 is the same for each.
    for (j, dof) in study.model.dofs.iter().enumerate() {
        let scaled: Vec<f64> = one_turn.iter().map(|(t, m)| m.peak_tau[j] * t * t).collect();
        let (lo, hi) = scaled
            .iter()
            .fold((f64::MAX, 0.0_f64), |(lo, hi), s| (lo.min(*s), hi.max(*s)));
        println!(
            "  {:<9} peak tau x period^2 over one turn within {:.1e} of each other",
            dof.name,
            (hi - lo) / hi
        );
        assert!(
            hi - lo <= 1e-4 * hi,
            "{}: peak tau x period^2 from {lo} to {hi}",
            dof.name
        );
    }
    // So a faster turn can only be harder: the verdict never improves as the period falls.
    for pair in one_turn.windows(2) {
        assert!(
            !pair[0].1.feasible || pair[1].1.feasible,
            "feasible faster but not slower"
        );
    }

    // One variant on its own: the task document with the keys set, built and solved.
    let text = std::fs::read_to_string(file).expect("the task file");
    let mut doc: serde_yaml::Value = serde_yaml::from_str(&text).expect("YAML");
    evasolve::task::builder::set_key(&mut doc, "duration", 14.0.into())?;
    evasolve::task::builder::set_key(&mut doc, "path.period", 14.0.into())?;
    let task = evasolve::task::from_value(&doc, "envelope_14s", file.parent().unwrap(), None)?;
    let solution = evasolve::solve::solve(&task)?;
    let nv = solution.nv;
    let (_, m) = one_turn.iter().find(|(t, _)| *t == 14.0).expect("a 14 s variant");
    for j in 0..nv {
        let alone = (0..solution.len())
            .map(|k| solution.tau[k * nv + j].abs())
            .fold(0.0, f64::max);
        assert_eq!(
            alone, m.peak_tau[j],
            "the 14 s variant alone and in the sweep differ at joint {j}"
        );
    }
    println!("the 14 s variant solved on its own has the sweep's peaks, bit for bit");
    Ok(())
}
