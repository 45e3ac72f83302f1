//! How the exact pipeline scales with the number of vertices n (issue 10 item 4): for
//! regular and random convex n-gons, n = 3 … 32, the time to decompose one slice, to build
//! the region graph and to plan, and the growth exponent fitted to each.
//!
//! `cargo run --release --example scaling [MAX_GRAPH_N]`. Single thread; medians of a few
//! runs. Palm 1's friction falls with n, tan(0.6 · 180°/n) capped at 0.5, so that the TILT
//! slides a regular n-gon rather than rolling it (it rolls once tilted past 180°/n). The
//! whole region graph (which the planner never builds: it decomposes slices lazily) grows
//! fastest, so it is built only up to n = MAX_GRAPH_N (default 16).

use std::time::Instant;

// The benches' allocator, the command line's (its times are the same programs').
#[path = "../benches/common/mod.rs"]
mod common;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use twopalm::algebra::Angle;
use twopalm::arrangement::Slice;
use twopalm::batch::{exact_vertices, random_polygon, regular_polygon, task_line};
use twopalm::search::{plan, PlanOptions, RegionGraph};
use twopalm::task::{Part, Task};

const NS: [usize; 8] = [3, 4, 6, 8, 12, 16, 24, 32];
/// Coordinates are given to 0.01 mm.
const UNIT: i64 = 100;

/// The median wall time of `runs` calls, ms.
fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// A task on `vertices` starting on `start`, with the goal the stable edge nearest the
/// opposite one (a half turn for an even regular polygon).
fn task(name: &str, vertices: &[[i64; 2]], start: usize) -> Option<Task> {
    let n = vertices.len();
    let mu1 = format!(
        "{:.2}",
        (0.6 * 180.0 / n as f64).to_radians().tan().min(0.5)
    );
    let part = Part::from_vertices(exact_vertices(vertices, UNIT), None, None).ok()?;
    let opposite = start + n / 2;
    let goal = (0..n)
        .flat_map(|d| [opposite + d, opposite + n - d])
        .map(|g| g % n)
        .find(|&g| g != start && part.edge_stability(g).stable)?;
    Task::from_json(
        &task_line(name, vertices, UNIT, [&mu1, "0.60"], start, goal),
        name,
    )
    .ok()
}

/// The least-squares slope of log t against log n.
fn exponent(points: &[(usize, f64)]) -> f64 {
    let xy: Vec<(f64, f64)> = points
        .iter()
        .map(|&(n, t)| ((n as f64).ln(), t.max(1e-6).ln()))
        .collect();
    let m = xy.len() as f64;
    let (sx, sy) = xy.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let num: f64 = xy.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xy.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    num / den
}

fn main() {
    let max_graph_n: usize = std::env::args().nth(1).map_or(16, |a| {
        a.parse().unwrap_or_else(|_| {
            eprintln!("error: MAX_GRAPH_N must be a whole number, got {a:?}");
            std::process::exit(2)
        })
    });
    let theta = Angle::from_degrees(20.0).angle;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    println!("kind     n  slice ms  graph ms  plan ms  answer");
    for kind in ["regular", "random"] {
        let mut columns: [Vec<(usize, f64)>; 3] = Default::default();
        for n in NS {
            let t = if kind == "regular" {
                task(
                    &format!("regular {n}-gon"),
                    &regular_polygon(n, 30.0, UNIT),
                    0,
                )
            } else {
                // Draw until the rounded polygon is convex with a stable goal.
                std::iter::repeat_with(|| random_polygon(&mut rng, n, UNIT))
                    .find_map(|(v, start)| task(&format!("random {n}-gon"), &v, start))
            };
            let Some(t) = t else {
                println!("{kind:8} {n:2}  (no valid task)");
                continue;
            };
            let slice = median_ms(3, || drop(Slice::new(&t, theta.clone()).unwrap()));
            let graph = if n <= max_graph_n {
                median_ms(1, || drop(RegionGraph::build(&t).unwrap()))
            } else {
                f64::NAN
            };
            let mut answer = String::new();
            let planned = median_ms(1, || {
                answer = match plan(&t, &PlanOptions::default()) {
                    Ok(p) => format!("plan, {} steps", p.steps.len()),
                    Err(e) => format!("{}", e).chars().take(60).collect(),
                }
            });
            println!("{kind:8} {n:2}  {slice:8.2}  {graph:8.1}  {planned:7.1}  {answer}");
            for (c, v) in columns.iter_mut().zip([slice, graph, planned]) {
                if v.is_finite() {
                    c.push((n, v));
                }
            }
        }
        println!(
            "{kind}: fitted exponents (t ∝ n^k): slice {:.2}, graph {:.2}, plan {:.2}",
            exponent(&columns[0]),
            exponent(&columns[1]),
            exponent(&columns[2])
        );
    }
}
