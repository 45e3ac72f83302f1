//! Benchmark of the planner on the paper's Figure 3 and Figure 4 tasks, single thread, exact
//! kernel, statics and geometry alone ([`plan`], which accepts every step: no physics engine,
//! unlike `twopalm plan`'s default `--simulate dynamic`), default options (weighted best-first
//! search). Each plan decomposes its own slices: nothing is shared between iterations. It also
//! plans each task once with plain fewest-primitives-first search (heuristic weight 0; on
//! Figure 3 it runs out of its 4000 expansions), to show what the heuristic buys, and once
//! with the frictionless pre-planner ranking the search (`PlanOptions::frictionless_preplan`),
//! which is also timed.
//! Targets (issue "The two-palm planner"): Figure 3 under 200 ms, Figure 4 under 500 ms.
//!
//! The numeric twin (`PlanOptions::kernel` = f64, ids `…/f64`) runs the same planner with
//! every predicate in plain f64. On both paper tasks it answers "no plan" at the TILT's catch
//! (f64 does not see palm 1 lying flush), so its time is the time to that answer, not to a
//! plan; the bench says which answer it timed.
//!
//! `plan/NAME/default` times what `twopalm plan` does by default for the paper tasks: it tries
//! funnel corners, each built and run nominally in both engines and judged by 10 perturbed
//! runs in each, at 30°/s and, where that lands but fails a judging run, at 10°/s, and keeps
//! the first that always ends on the goal edge ([`search_funnel`]);
//! both paper tasks get one, so the certified search is not run. Targets (issue "Plans that
//! execute"): Figure 3 under 1 s, Figure 4 under 2 s. This bench uses both cores (rayon).
//!
//! Run with `cargo bench --bench plan`.

use std::time::Instant;

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use twopalm::algebra::KernelChoice;
use twopalm::funnel::{search_funnel, FunnelOptions, DEFAULT_TRIALS};
use twopalm::search::{plan, PlanOptions};
use twopalm::task::Task;

fn planning(c: &mut Criterion) {
    let weighted = PlanOptions::default();
    let preplanned = PlanOptions {
        frictionless_preplan: true,
        ..PlanOptions::default()
    };
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let plain = PlanOptions {
            heuristic_weight: 0.0,
            ..PlanOptions::default()
        };
        for (what, options) in [
            ("plain", &plain),
            ("weighted", &weighted),
            ("weighted, frictionless pre-planner", &preplanned),
        ] {
            let weight = options.heuristic_weight;
            let started = Instant::now();
            match plan(&task, options) {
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
        c.bench_function(&format!("plan/{}/default", task.name), |b| {
            b.iter(|| {
                let judged = search_funnel(
                    &task,
                    &FunnelOptions::default(),
                    DEFAULT_TRIALS,
                    &|_| true,
                    &mut |_, _| {},
                )
                .unwrap();
                assert!(judged.always_succeeded(), "the default plan is a funnel");
            })
        });
        c.bench_function(&format!("plan/{}", task.name), |b| {
            b.iter(|| plan(&task, &weighted).unwrap())
        });
        c.bench_function(
            &format!("plan/{} (frictionless pre-planner)", task.name),
            |b| b.iter(|| plan(&task, &preplanned).unwrap()),
        );
        let twin = PlanOptions {
            kernel: KernelChoice::F64,
            ..weighted.clone()
        };
        let answer = match plan(&task, &twin) {
            Ok(p) => format!("a plan of {} steps", p.steps.len()),
            Err(e) => e.to_string(),
        };
        println!("{} (weighted, f64 kernel): {answer}", task.name);
        c.bench_function(&format!("plan/{}/f64", task.name), |b| {
            b.iter(|| plan(&task, &twin))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = planning
}
criterion_main!(benches);
