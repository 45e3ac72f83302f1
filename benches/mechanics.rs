//! Benchmark of one full static label (contacts, equilibrium and the four sliding modes) in the
//! filtered exact kernel and in plain f64. Target (issue "Exact contact mechanics"): exact within
//! 3× of f64.
//!
//! Run with `cargo bench --bench mechanics`.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use twopalm::algebra::{filter_stats, reset_filter_stats, Angle, ExactKernel, F64Kernel};
use twopalm::mechanics::Scene;
use twopalm::task::Task;

fn scenes() -> Vec<(&'static str, Scene)> {
    let deg = |d: f64| Angle::from_degrees(d).angle;
    let block = Task::load("fixtures/figure3.json".as_ref()).unwrap();
    let pentagon = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    vec![
        // Palms under both ends of the tilted block, in equilibrium with sliding modes.
        (
            "block, equilibrium",
            Scene::two_palms(&block, deg(20.0), deg(70.0), deg(120.0)).unwrap(),
        ),
        (
            "pentagon, equilibrium",
            Scene::two_palms(&pentagon, deg(15.0), deg(75.0), deg(125.0)).unwrap(),
        ),
        (
            "block, no equilibrium",
            Scene::two_palms(&block, deg(20.0), deg(100.0), deg(160.0)).unwrap(),
        ),
    ]
}

fn label(c: &mut Criterion) {
    for (name, scene) in scenes() {
        reset_filter_stats();
        let exact = scene.static_outcome::<ExactKernel>();
        let stats = filter_stats();
        let f = scene.static_outcome::<F64Kernel>();
        assert_eq!(
            exact, f,
            "{name}: the kernels should agree on a generic configuration"
        );
        println!(
            "{name}: {:?}, filter decided {}/{}",
            exact.sliding,
            stats.filtered,
            stats.filtered + stats.exact
        );
        c.bench_function(&format!("static label/exact/{name}"), |b| {
            b.iter(|| scene.static_outcome::<ExactKernel>())
        });
        c.bench_function(&format!("static label/f64/{name}"), |b| {
            b.iter(|| scene.static_outcome::<F64Kernel>())
        });
    }
}

criterion_group!(benches, label);
criterion_main!(benches);
