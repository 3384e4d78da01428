//! Draws `docs/src/figures/two_hand_grip.svg`: each hand's wrench on the box over time in
//! `tasks/two_hand_box.yaml` (the two-arm torso lifting, pushing and turning a 6 kg box with
//! both hands), forces above and moments below, and prints the peak joint torques of the
//! two-hand and one-hand Spartan carries for the README's table. Run from the repository root:
//! `cargo run --release --example two_hand_grip`.

use plotters::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let task = evasolve::task::load(std::path::Path::new("tasks/two_hand_box.yaml"))?;
    let sol = evasolve::solve::solve(&task)?;
    let grasp = task.grasp.as_ref().expect("a grasp task");
    let k = grasp.hands.len();
    let root = SVGBackend::new("docs/src/figures/two_hand_grip.svg", (900, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(330);
    let duration = task.duration;
    let components = [("x", RED), ("y", GREEN), ("z", BLUE)];
    for (area, offset, unit, what) in [(&top, 0, "N", "force"), (&bottom, 3, "N m", "moment")] {
        let value = |s: usize, i: usize, c: usize| sol.grip[s * k + i][offset + c];
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        for s in 0..sol.len() {
            for i in 0..k {
                for c in 0..3 {
                    lo = lo.min(value(s, i, c));
                    hi = hi.max(value(s, i, c));
                }
            }
        }
        let pad = 0.08 * (hi - lo).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("Each hand's {what} on the box (world axes)"),
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..duration, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc(format!("{what} ({unit})"))
            .draw()?;
        for (i, h) in grasp.hands.iter().enumerate() {
            let name = &task.model.frames[h.frame].name;
            for (c, (axis, colour)) in components.iter().enumerate() {
                let style = if i == 0 {
                    colour.stroke_width(2)
                } else {
                    colour.mix(0.6).stroke_width(1)
                };
                let points = (0..sol.len()).map(|s| (sol.time[s], value(s, i, c)));
                let label = format!("{name} {}{axis}", if offset == 0 { "f" } else { "m" });
                chart
                    .draw_series(DashedLineSeries::new(points, if i == 0 { 1000 } else { 6 }, 4, style))?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
    }
    root.present()?;
    println!("wrote docs/src/figures/two_hand_grip.svg ({} samples)", sol.len());
    peak_table()
}

/// The peak |tau| of the arm and leg joints, two hands against one.
fn peak_table() -> Result<(), Box<dyn std::error::Error>> {
    let peaks = |name: &str| -> Result<(evasolve::Task, Vec<f64>), Box<dyn std::error::Error>> {
        let task = evasolve::task::load(std::path::Path::new(&format!("tasks/{name}.yaml")))?;
        let sol = evasolve::solve::solve(&task)?;
        let n = task.model.nv();
        let p = (0..n)
            .map(|j| (0..sol.len()).fold(0.0f64, |a, s| a.max(sol.tau[s * n + j].abs())))
            .collect();
        Ok((task, p))
    };
    let (two, p2) = peaks("two_hand_spartan")?;
    let (one, p1) = peaks("two_hand_spartan_one_hand")?;
    println!("| joint | two hands (N m) | right hand alone (N m) |");
    println!("|---|---|---|");
    for (j, d) in two.model.dofs.iter().enumerate() {
        let k = one.model.dof(&d.name).expect("same joints");
        if p2[j].max(p1[k]) >= 1e-3 {
            println!("| `{}` | {:.3} | {:.3} |", d.name, p2[j], p1[k]);
        }
    }
    Ok(())
}
