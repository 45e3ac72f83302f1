//! Benchmark of the planner on the paper's Figure 3 and Figure 4 tasks, single thread, exact
//! kernel, default options (weighted best-first search). It also times one plan of each task
//! with plain fewest-primitives-first search (heuristic weight 0), once each (it takes tens of
//! seconds), to show what the heuristic buys. Targets (issue "The two-palm planner"):
//! Figure 3 under 200 ms, Figure 4 under 500 ms.
//!
//! Run with `cargo bench --bench plan`.

use std::time::Instant;

use criterion::{criterion_group, criterion_main, Criterion};
use twopalm::search::{plan, PlanOptions};
use twopalm::task::Task;

fn planning(c: &mut Criterion) {
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        for (what, weight) in [
            ("plain", 0.0),
            ("weighted", PlanOptions::default().heuristic_weight),
        ] {
            let options = PlanOptions {
                heuristic_weight: weight,
                ..PlanOptions::default()
            };
            let started = Instant::now();
            match plan(&task, &options) {
                Ok(p) => println!(
                    "{} ({what}, weight {weight}): one plan in {:.2} s: {} steps, {} expanded, {} reached, {} motions certified, {} slices",
                    task.name,
                    started.elapsed().as_secs_f64(),
                    p.steps.len(),
                    p.stats.expanded,
                    p.stats.reached,
                    p.stats.certified,
                    p.stats.slices
                ),
                Err(e) => println!(
                    "{} ({what}, weight {weight}): {:.2} s: {e}",
                    task.name,
                    started.elapsed().as_secs_f64()
                ),
            }
        }
        let options = PlanOptions::default();
        c.bench_function(&format!("plan/{}", task.name), |b| {
            b.iter(|| plan(&task, &options).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = planning
}
criterion_main!(benches);
