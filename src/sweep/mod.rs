//! Sweeps: many variants of one task at once, on every core and across machines.
//!
//! A sweep varies numeric values of a task file (dotted keys such as `path.period`,
//! `initial.knee`, `gravity.1`) over ranges ([`range`]), solves each variant exactly as
//! `evasolve solve` would and judges it by the feasibility verdict, one row per variant
//! ([`Row`], written as `sweep.csv` by [`table`]). The task, its robot and its crew and suit
//! files are read once ([`Study`]); each thread keeps its own copy of the task document and
//! scratch, and rows are collected by variant index, so the results do not depend on the number
//! of threads. A sweep may be split into shards (variant index modulo N) run on several machines
//! and joined again ([`table::merge`]), checked by a hash of the task and the ranges. [`find`]
//! bisects one key for the feasibility boundary; [`crate::plot::sweep`] draws the results; [`warnings`]
//! groups the warnings of variants that the task as written does not give; [`portable`] sends a
//! study to another process or machine and solves a chosen list of its variants there.

pub mod find;
pub mod keys;
pub mod portable;
pub mod range;
pub mod reuse;
pub mod study;
pub mod table;
pub mod warnings;

use rayon::prelude::*;

pub use keys::{Class, Key};
pub use range::{parse_range, Axis, Grid, Shard};
pub use study::{Metrics, Row, Study};

use crate::error::{Error, Result};

/// Solves the variants of `grid` that `shard` holds on `jobs` threads (0: one per core),
/// calling `progress` after each; the rows come back in variant order, whatever `jobs`.
///
/// With keys that do not change the motion ([`Class`]), the variants are grouped by the values
/// of those that do: each group's first variant is solved, and the others, on every thread,
/// take its motion ([`Study::evaluate`]), whatever the order of the axes.
pub fn run(
    study: &Study,
    grid: &Grid,
    keys: &[Key],
    shard: Shard,
    jobs: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>> {
    let total = grid.len();
    let count = shard.variants(total).count();
    let pool = thread_pool(jobs)?;
    let index = |j: usize| shard.index + j * shard.count;
    if keys.iter().all(|k| study.class(k) == Class::Motion) {
        return Ok(pool.install(|| {
            (0..count)
                .into_par_iter()
                .map_init(
                    || study.scratch(),
                    |scratch, j| {
                        let i = index(j);
                        let row = study.evaluate(scratch, keys, i, &grid.point(i));
                        progress();
                        row
                    },
                )
                .collect()
        }));
    }
    // The variants by the grid indices of their motion keys (mixed radix), stably: runs of
    // one motion each, without a map.
    let motion: Vec<bool> = keys.iter().map(|k| study.class(k) == Class::Motion).collect();
    let mut order: Vec<(usize, usize)> = (0..count)
        .map(|j| {
            let i = index(j);
            let m = grid
                .digits(i)
                .iter()
                .zip(&grid.axes)
                .zip(&motion)
                .filter(|(_, &m)| m)
                .fold(0, |acc, ((&d, a), _)| acc * a.values.len() + d);
            (m, i)
        })
        .collect();
    order.sort_unstable();
    let groups: Vec<&[(usize, usize)]> = order.chunk_by(|a, b| a.0 == b.0).collect();
    let mut rows: Vec<Row> = pool.install(|| {
        groups
            .par_iter()
            .flat_map(|group| {
                let mut first = study.scratch();
                let head = study.evaluate(&mut first, keys, group[0].1, &grid.point(group[0].1));
                progress();
                let motion = first.motion();
                let mut rows: Vec<Row> = group[1..]
                    .par_iter()
                    .map_init(
                        || study.scratch_with(motion.clone()),
                        |scratch, &(_, i)| {
                            let row = study.evaluate(scratch, keys, i, &grid.point(i));
                            progress();
                            row
                        },
                    )
                    .collect();
                rows.insert(0, head);
                rows
            })
            .collect()
    });
    rows.sort_by_key(|r| r.variant);
    Ok(rows)
}

/// A pool of `jobs` threads (0: as many as the machine has cores).
pub fn thread_pool(jobs: usize) -> Result<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("evasolve-sweep-{i}"))
        .build()
        .map_err(|e| Error::input("", "--jobs", format!("cannot start the threads ({e})")))
}

/// Number of threads `jobs` means (0: one per core).
pub fn threads(jobs: usize) -> usize {
    if jobs > 0 {
        jobs
    } else {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    }
}
