//! `classify` on random rational configurations against the mechanics oracle of
//! tests/common/oracle.rs (the same independent check the oracle test runs): for a random
//! convex part (the paper's block, its pentagon, or a random convex polygon), random friction
//! and random rational tan-halves, the exact contacts, equilibrium and sliding labels must
//! match the oracle's.
#![no_main]

#[path = "../../tests/common/oracle.rs"]
#[allow(dead_code)]
mod oracle;

use libfuzzer_sys::fuzz_target;
use twopalm::task::Task;
use twopalm_fuzz::Bytes;

const FIGURE3: &str = include_str!("../../fixtures/figure3.json");
const FIGURE4: &str = include_str!("../../fixtures/figure4.json");

/// A random convex polygon: points on a circle of radius up to 60 mm at random increasing
/// angles (rational points on the unit circle), with random friction; `None` when it fails
/// validation. The part goes in through the exact API: the task format takes decimals only.
fn random_task(b: &mut Bytes) -> Option<Task> {
    let n = 3 + b.u8() as usize % 6;
    let mut ts: Vec<i64> = (0..n).map(|_| b.small(400)).collect();
    ts.sort_unstable();
    ts.dedup();
    let r = 10 + i64::from(b.u8() % 50);
    let mu = |b: &mut Bytes| i64::from(1 + b.u16() % 2000);
    // (1 − t², 2t)/(1 + t²) with t = k/100 runs once round the circle as k goes over ℤ.
    let q = |n: i64, d: i64| oracle::q(n, d);
    let points: Vec<[oracle::Q; 2]> = ts
        .iter()
        .map(|&k| {
            let (num, den) = (10_000 - k * k, 10_000 + k * k);
            [q(r * num, den), q(r * 200 * k, den)]
        })
        .collect();
    let part = twopalm::task::Part::from_vertices(points, None, None).ok()?;
    let mut task = Task::from_json(FIGURE3, "block").ok()?;
    task.part = part;
    task.friction = [q(mu(b), 1000), q(mu(b), 1000)];
    Some(task)
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let task = match b.u8() % 3 {
        0 => Task::from_json(FIGURE3, "figure3").unwrap(),
        1 => Task::from_json(FIGURE4, "figure4").unwrap(),
        _ => match random_task(&mut b) {
            Some(t) => t,
            None => return,
        },
    };
    let s = b.rational(4, 1000);
    let t1 = b.rational(4, 1000);
    let t2 = b.rational(4, 1000);
    oracle::check_case(&task, &s, &t1, &t2, "fuzz");
});
