//! Benchmark of the region graph across θ slices for the paper's Figure 3 block and Figure 4
//! pentagon: every slice decomposed, every REGRIP and ROTATE edge certified. Single thread,
//! exact kernel. Targets (issue "Across part orientations"): under 100 ms for Figure 3 and
//! 250 ms for Figure 4. Each is also built with every label decided by the plain f64 kernel
//! (the numeric twin, ids `…/f64`; the θ events and the motions' cuts stay exact).
//!
//! Run with `cargo bench --bench region_graph`.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use twopalm::algebra::KernelChoice;
use twopalm::search::RegionGraph;
use twopalm::task::Task;

fn build(c: &mut Criterion) {
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        for kernel in [KernelChoice::Exact, KernelChoice::F64] {
            let g = RegionGraph::build_with(&task, kernel).unwrap();
            println!(
                "{} ({kernel}): {} slices, {} nodes, {} edges",
                task.name,
                g.stack.len(),
                g.graph.node_count(),
                g.graph.edge_count()
            );
        }
        c.bench_function(&format!("region graph/{}", task.name), |b| {
            b.iter(|| RegionGraph::build(&task).unwrap())
        });
        c.bench_function(&format!("region graph/{}/f64", task.name), |b| {
            b.iter(|| RegionGraph::build_with(&task, KernelChoice::F64).unwrap())
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = build
}
criterion_main!(benches);
