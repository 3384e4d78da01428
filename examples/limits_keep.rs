//! Draws `docs/src/figures/limits_keep.svg`: the paper's task (`tasks/spartan_circle.yaml`, min-norm)
//! against the same task with `limits: keep` (`tasks/spartan_circle_keep.yaml`), each joint's
//! angle against time with its Table 2 range (and `docs/src/figures/limits_keep_torques.svg`, the
//! torques both ways), and prints, for it and for the forward push
//! (`tasks/paper_push_keep.yaml`), each joint's range and peak torque both ways as a Markdown
//! table. Run from the repository root: `cargo run --release --example limits_keep`.

use plotters::prelude::*;

use evasolve::solve::Solution;
use evasolve::task::Task;

/// The task in `tasks/` as written, and with `limits` set to `mode`.
fn load(name: &str, mode: &str) -> Result<Task, Box<dyn std::error::Error>> {
    let dir = std::path::Path::new("tasks");
    let text = std::fs::read_to_string(dir.join(format!("{name}.yaml")))?;
    let text = text.replace("limits: keep", &format!("limits: {mode}")).replace(
        "{ method: min-norm }",
        &format!("{{ method: min-norm, limits: {mode} }}"),
    );
    Ok(evasolve::task::parse(&text, &format!("{name}.yaml"), dir, name)?)
}

/// Joint `j`'s angles (deg) over the solution.
fn angles(sol: &Solution, j: usize) -> Vec<f64> {
    (0..sol.len()).map(|k| sol.q_at(k)[j].to_degrees()).collect()
}

fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)))
}

fn peak_torque(sol: &Solution, j: usize) -> f64 {
    (0..sol.len()).fold(0.0f64, |a, k| a.max(sol.tau[k * sol.nv + j].abs()))
}

/// The Markdown table of the two solutions of one task.
fn table(title: &str, task: &Task, report: &Solution, keep: &Solution) {
    println!("{title}\n");
    println!("| joint | range (deg) | min-norm min .. max (deg) | keep min .. max (deg) | min-norm peak abs(tau) (N m) | keep peak abs(tau) (N m) |");
    println!("|---|---|---|---|---|---|");
    for (j, d) in task.model.dofs.iter().enumerate() {
        let (a, b) = range(&angles(report, j));
        let (c, e) = range(&angles(keep, j));
        let mark = |lo: f64, hi: f64| {
            if lo < d.lower.to_degrees() - 1e-9 || hi > d.upper.to_degrees() + 1e-9 {
                " (outside)"
            } else {
                ""
            }
        };
        println!(
            "| {} | {:.1} .. {:.1} | {a:.2} .. {b:.2}{} | {c:.2} .. {e:.2}{} | {:.2} | {:.2} |",
            d.name,
            d.lower.to_degrees(),
            d.upper.to_degrees(),
            mark(a, b),
            mark(c, e),
            peak_torque(report, j),
            peak_torque(keep, j)
        );
    }
    let path = keep.position_error.iter().fold(0.0f64, |a, &b| a.max(b));
    println!("\nlargest path error with limits: keep {path:.1e} m\n");
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let report_task = load("spartan_circle", "report")?;
    let keep_task = load("spartan_circle_keep", "keep")?;
    let report = evasolve::solve::solve(&report_task)?;
    let keep = evasolve::solve::solve(&keep_task)?;
    table(
        "The paper's task (tasks/spartan_circle_keep.yaml)",
        &keep_task,
        &report,
        &keep,
    );
    let push_report = load("paper_push_keep", "report")?;
    let push_keep = load("paper_push_keep", "keep")?;
    table(
        "The forward push (tasks/paper_push_keep.yaml)",
        &push_keep,
        &evasolve::solve::solve(&push_report)?,
        &evasolve::solve::solve(&push_keep)?,
    );

    let root = SVGBackend::new("docs/src/figures/limits_keep.svg", (1000, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(40);
    top.titled(
        "The paper's task: joint angles, min-norm (red, dashed) and limits: keep (blue), Table 2 range outside shaded",
        ("sans-serif", 17),
    )?;
    let panels = body.split_evenly((3, 2));
    for (j, (panel, d)) in panels.iter().zip(&keep_task.model.dofs).enumerate() {
        let (a, b) = (angles(&report, j), angles(&keep, j));
        let (lo, hi) = (d.lower.to_degrees(), d.upper.to_degrees());
        let (ra, rb) = (range(&a), range(&b));
        let (mut y0, mut y1) = (ra.0.min(rb.0) - 1.0, ra.1.max(rb.1) + 1.0);
        // Show a limit that lies within 5 deg of the motion.
        if lo > y0 - 5.0 {
            y0 = y0.min(lo - 1.0);
        }
        if hi < y1 + 5.0 {
            y1 = y1.max(hi + 1.0);
        }
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{} (deg), range {lo:.1} .. {hi:.1}", d.name),
                ("sans-serif", 15),
            )
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(48)
            .build_cartesian_2d(0f64..keep_task.duration, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .light_line_style(WHITE)
            .draw()?;
        let shade = RED.mix(0.12).filled();
        let t1 = keep_task.duration;
        if lo > y0 {
            chart.draw_series([Rectangle::new([(0.0, y0), (t1, lo)], shade)])?;
        }
        if hi < y1 {
            chart.draw_series([Rectangle::new([(0.0, hi), (t1, y1)], shade)])?;
        }
        let time = &report.time;
        let dashed: Vec<(f64, f64)> = time.iter().cloned().zip(a).collect();
        chart.draw_series(DashedLineSeries::new(dashed, 6, 4, RED.stroke_width(2)))?;
        chart.draw_series(LineSeries::new(keep.time.iter().cloned().zip(b), BLUE.stroke_width(2)))?;
    }
    root.present()?;
    println!("wrote docs/src/figures/limits_keep.svg");
    torques(&keep_task, &report, &keep)?;
    Ok(())
}

/// `docs/src/figures/limits_keep_torques.svg`: each joint's torque against time, both ways.
fn torques(task: &Task, report: &Solution, keep: &Solution) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new("docs/src/figures/limits_keep_torques.svg", (1000, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, body) = root.split_vertically(40);
    top.titled(
        "The paper's task: joint torques, min-norm (red, dashed) and limits: keep (blue)",
        ("sans-serif", 17),
    )?;
    for (j, (panel, d)) in body.split_evenly((3, 2)).iter().zip(&task.model.dofs).enumerate() {
        let series = |sol: &Solution| -> Vec<(f64, f64)> {
            (0..sol.len()).map(|k| (sol.time[k], sol.tau[k * sol.nv + j])).collect()
        };
        let (a, b) = (series(report), series(keep));
        let peak = a.iter().chain(&b).fold(0.0f64, |m, p| m.max(p.1.abs())) * 1.1;
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{} torque (N m)", d.name), ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(48)
            .build_cartesian_2d(0f64..task.duration, -peak..peak)?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .light_line_style(WHITE)
            .draw()?;
        chart.draw_series(DashedLineSeries::new(a, 6, 4, RED.stroke_width(2)))?;
        chart.draw_series(LineSeries::new(b, BLUE.stroke_width(2)))?;
    }
    root.present()?;
    println!("wrote docs/src/figures/limits_keep_torques.svg");
    Ok(())
}
