//! Criterion benches of sweeps, side by side in one run: the paper's task at 100 Hz (2001
//! samples) swept over `path.period` on one and on two threads (throughput in variants per
//! second), against running the `evasolve solve` command once per variant (the process, its
//! files and plots), which a sweep replaces.

use std::path::PathBuf;
use std::process::Command;

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

use evasolve::sweep::{self, Grid, Shard, Study};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The paper's task as bundled (100 Hz), its robot path made absolute, written to a temporary
/// folder.
fn paper_task() -> PathBuf {
    let text = std::fs::read_to_string(root().join("tasks/spartan_circle.yaml")).expect("bundled task");
    let text = text.replace("../robots", &root().join("robots").display().to_string());
    let dir = std::env::temp_dir().join("evasolve-bench-sweep");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("spartan_circle.yaml");
    std::fs::write(&path, text).expect("write task");
    path
}

fn sweeps(c: &mut Criterion) {
    let path = paper_task();
    let study = Study::load(&path).expect("task");
    let variants = 40;
    let grid = Grid::new(vec![
        sweep::parse_range("path.period", &format!("15..25:{variants}")).expect("range")
    ])
    .expect("grid");
    let keys = study.keys(&grid).expect("keys");
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.throughput(Throughput::Elements(variants as u64));
    for jobs in [1, 2] {
        g.bench_function(format!("spartan_circle_100hz_period_{jobs}_threads"), |b| {
            b.iter(|| {
                black_box(
                    sweep::run(&study, &grid, &keys, Shard::whole(), jobs, &|| {})
                        .expect("sweep")
                        .len(),
                )
            })
        });
    }
    // One variant the old way: the solve command as a process, with its files and plots.
    g.throughput(Throughput::Elements(1));
    let out = std::env::temp_dir().join("evasolve-bench-sweep").join("solve");
    g.bench_function("spartan_circle_100hz_solve_command_per_variant", |b| {
        b.iter(|| {
            let status = Command::new(env!("CARGO_BIN_EXE_evasolve"))
                .args([
                    "solve",
                    path.to_str().expect("utf-8 path"),
                    "-o",
                    out.to_str().expect("utf-8 path"),
                ])
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .status()
                .expect("run evasolve");
            assert!(status.success());
        })
    });
    g.finish();
}

criterion_group!(benches, sweeps);
criterion_main!(benches);
