//! Draws `docs/src/figures/replay_window.svg`: the dynamic replay's end-effector error against time on the
//! standing astronaut under gravity (`tasks/spartan_circle_ground.yaml`, first 5 s), replayed in
//! one window and with the automatic window. Run from the repository root:
//! `cargo run --release --example replay_window`.

use plotters::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string("tasks/spartan_circle_ground.yaml")?;
    let base: String = text
        .lines()
        .filter(|l| !l.starts_with("replay_window:") && !l.starts_with("duration:"))
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        + "duration: 5\n";
    let dir = std::path::Path::new("tasks");
    let automatic = evasolve::task::parse(&base, "ground.yaml", dir, "ground")?;
    let single = evasolve::task::parse(&(base.clone() + "replay_window: 5\n"), "ground.yaml", dir, "ground")?;
    let sol = evasolve::solve::solve(&automatic)?;
    let mut series = Vec::new();
    for (task, colour) in [(&single, RED), (&automatic, BLUE)] {
        let replay = evasolve::verify::verify(task, &sol)?;
        let w = replay.window.expect("the replay ran");
        let label = if w.single {
            format!("one window of 5 s (growth {:.0} /s)", w.growth)
        } else {
            format!("automatic: restarted every {:.2} s (e^3 per window)", w.seconds)
        };
        let error: Vec<(f64, f64)> = sol
            .time
            .iter()
            .zip(sol.ee.iter().zip(&replay.ee))
            .map(|(&t, (a, b))| (t, (a - b).norm().max(1e-16)))
            .collect();
        let worst = error.iter().fold(0.0f64, |a, p| a.max(p.1));
        println!("{label}: largest error {worst:.2e} m over {} samples", error.len());
        series.push((label, colour, error));
    }
    let root = SVGBackend::new("docs/src/figures/replay_window.svg", (900, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Dynamic replay of the standing astronaut under gravity",
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0f64..5f64, (1e-16f64..10f64).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("end-effector error (m)")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    for (label, colour, error) in series {
        chart
            .draw_series(LineSeries::new(error, colour.stroke_width(2)))?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    chart
        .draw_series(LineSeries::new([(0.0, 1e-4), (5.0, 1e-4)], BLACK.stroke_width(1)))?
        .label("tolerance 1e-4 m")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
