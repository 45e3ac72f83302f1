//! Benchmarks of execution in the physics engine: the cost of one engine step with a part
//! held between palms, and one nominal execution of each paper plan. It also prints the wall
//! time of 100 Monte Carlo trials of the Figure 3 plan on all cores, and what 100 trials would
//! take if every trial ran the whole trajectory (a failing trial stops once the part has
//! fallen 100 mm from the plan). Target (issue "Execute plans in a physics engine"): 100
//! trials of the Figure 3 plan under 30 s on 2 cores.
//!
//! Run with `cargo bench --bench sim`.

use std::time::Instant;

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use twopalm::plan::PlanFile;
use twopalm::search::{plan, PlanOptions};
use twopalm::sim::{
    execute, monte_carlo, Engine, EngineSettings, ExecuteOptions, PartShape, Perturbation,
    PerturbationModel, Pose2,
};
use twopalm::task::Task;

/// 1000 steps of an 83 × 18 mm block resting in a V of two palms.
fn thousand_steps() {
    let mut e = Engine::new(&EngineSettings::default());
    let part = PartShape {
        vertices_mm: vec![[-41.5, -9.0], [41.5, -9.0], [41.5, 9.0], [-41.5, 9.0]],
        center_of_mass_mm: [0.0, 0.0],
    };
    e.add_palm(100.0, 0.287, Pose2::new(0.0, -9.0, 90.0));
    let wall = e.add_palm(100.0, 0.81, Pose2::new(41.5, 0.0, 180.0));
    e.add_part(&part, Pose2::new(0.0, 0.0, 0.0)).unwrap();
    for k in 0..1000 {
        // The wall creeps: a kinematic body that moves, as the palms do during a plan.
        e.drive_palm(wall, Pose2::new(41.5 + 1e-5 * k as f64, 0.0, 180.0));
        e.step();
    }
}

fn executing(c: &mut Criterion) {
    c.bench_function("engine/1000 steps", |b| b.iter(thousand_steps));
    let started = Instant::now();
    thousand_steps();
    let per_step = started.elapsed().as_secs_f64() / 1000.0;
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let found = plan(&task, &PlanOptions::default()).unwrap();
        let file = PlanFile::new(&task, &found).unwrap();
        let options = ExecuteOptions::default();
        let duration = file.trajectory.last().map_or(0.0, |s| s.t_s);
        if task.name == "figure3" {
            let started = Instant::now();
            let study = monte_carlo(
                &file,
                &PerturbationModel::default(),
                100,
                1,
                &options,
                &|| {},
            )
            .unwrap();
            let threads = rayon::current_num_threads() as f64;
            println!(
                "figure3: 100 trials in {:.1} s on {threads} threads ({} succeeded); whole-trajectory trials would take about {:.1} s ({:.0} engine steps each at {:.1} µs)",
                started.elapsed().as_secs_f64(),
                study.successes,
                100.0 * duration / options.engine.dt_s * per_step / threads,
                duration / options.engine.dt_s,
                per_step * 1e6
            );
        }
        c.bench_function(&format!("execute/{}", task.name), |b| {
            b.iter(|| execute(&file, &Perturbation::default(), &options).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = executing
}
criterion_main!(benches);
