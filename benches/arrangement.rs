//! Benchmark of the certified slice decomposition of the paper's Figure 20 case: the 83 × 18
//! block at θ = 20° with μ₁ = 0.25, μ₂ = 0.70. Target (issue "Certified slice
//! decomposition"): median below 2 ms with the exact filtered kernel. The same slice with its
//! cells labelled by the plain f64 kernel (the numeric twin, id `…/f64`) shows what the exact
//! labels cost: the events and sections are exact either way.
//!
//! Run with `cargo bench --bench arrangement`.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use twopalm::algebra::{filter_stats, reset_filter_stats, Angle, KernelChoice};
use twopalm::arrangement::Slice;
use twopalm::task::Task;

fn decomposition(c: &mut Criterion) {
    let task = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let theta = Angle::from_degrees(20.0).angle;
    reset_filter_stats();
    let slice = Slice::new(&task, theta.clone()).unwrap();
    let stats = filter_stats();
    println!(
        "figure 20 slice: {} cells, {} regions; {} of {} signs ({:.2}%) decided by the f64 filters",
        slice.cells.len(),
        slice.regions.len(),
        stats.filtered,
        stats.filtered + stats.exact,
        100.0 * stats.filter_rate()
    );
    c.bench_function("decompose/figure 20 slice (block, θ = 20°)", |b| {
        b.iter(|| Slice::new(&task, theta.clone()).unwrap())
    });
    c.bench_function("decompose/figure 20 slice (block, θ = 20°)/f64", |b| {
        b.iter(|| Slice::with_kernel(&task, theta.clone(), KernelChoice::F64).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = decomposition
}
criterion_main!(benches);
