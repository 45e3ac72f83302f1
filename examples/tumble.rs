//! A corner tumble in the engine (`docs/ROBUSTNESS.md`, "A funnel: the corner tumble"). The
//! two palms make a fixed corner: palm 1 is the floor under the part, which lies on its start
//! edge, and palm 2 a wall rising from palm 1's right end at `--corner-deg` (the corner's
//! inside angle). The corner turns as one body about its crease, clockwise by `--turn-deg`
//! at 10°/s, waits 0.5 s, and turns back until palm 1 is horizontal again; then palm 2 backs
//! away. Nothing here is planned or certified: the engine alone says where the part ends,
//! in the nominal world and in `--trials` worlds drawn like `twopalm verify`'s.
//!
//! ```text
//! cargo run --release --example tumble -- [TASK] [--corner-deg 60] [--turn-deg 120]
//!     [--trials 100] [--seed 1]
//! ```
//!
//! It prints how many runs end resting on each edge, and how many lose the part. The palms
//! stop 2 mm short of the crease, so they never touch; the part starts with its start edge's
//! right end 8 mm from the crease.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use num_traits::ToPrimitive;
use twopalm::search::{plan, PartJson, PlanFile, PlanOptions, PoseJson, SampleJson, StepJson};
use twopalm::sim::{execute, monte_carlo, ExecuteOptions, Perturbation, PerturbationModel};
use twopalm::task::Task;

/// Samples are this far apart, s.
const DT_S: f64 = 0.04;
/// The corner's turning rate, °/s.
const TURN_RATE_DEG_S: f64 = 10.0;
/// How far short of the crease each palm stops, mm.
const CREASE_GAP_MM: f64 = 2.0;
/// How far the start edge's right end lies from the crease, mm.
const START_FROM_CREASE_MM: f64 = 8.0;

/// A point turned by `deg` about `c`.
fn turned(p: [f64; 2], c: [f64; 2], deg: f64) -> [f64; 2] {
    let (s, k) = deg.to_radians().sin_cos();
    let (x, y) = (p[0] - c[0], p[1] - c[1]);
    [c[0] + k * x - s * y, c[1] + s * x + k * y]
}

/// The corner's trajectory and its three steps' last samples (turn, turn back, palm 2 away).
fn corner_trajectory(task: &Task, corner_deg: f64, turn_deg: f64) -> (Vec<SampleJson>, Vec<usize>) {
    let f = |x: &num_rational::BigRational| x.to_f64().unwrap_or(0.0);
    let v: Vec<[f64; 2]> = task
        .part
        .vertices()
        .iter()
        .map(|p| [f(&p[0]), f(&p[1])])
        .collect();
    // The part at rest on its start edge: that edge horizontal, the part above it. The
    // vertices are relative to the centre of mass, which the samples place.
    let (a, b) = (v[task.start_edge], v[(task.start_edge + 1) % v.len()]);
    let theta0 = -(b[1] - a[1]).atan2(b[0] - a[0]).to_degrees();
    let crease = [0.0, 0.0];
    let right_end = turned(b, [0.0, 0.0], theta0);
    let shift = [-START_FROM_CREASE_MM - right_end[0], -right_end[1]];
    let part0 = shift;
    let half = |i: usize| f(&task.palm_length_mm[i]) / 2.0;
    let palm1 = [-CREASE_GAP_MM - half(0), 0.0];
    let wall = (180.0 - corner_deg).to_radians();
    let (ws, wc) = wall.sin_cos();
    let palm2 = [
        wc * (CREASE_GAP_MM + half(1)),
        ws * (CREASE_GAP_MM + half(1)),
    ];
    // Palm 2's normal points into the corner: its direction turned a quarter turn.
    let phi2 = (180.0 - corner_deg + 90.0).rem_euclid(360.0);
    let mut out = Vec::new();
    let sample = |index: usize, alpha: f64, away_mm: f64, present: bool| {
        let p1 = turned(palm1, crease, alpha);
        let (ns, nc) = (phi2 + alpha).to_radians().sin_cos();
        let p2 = turned(palm2, crease, alpha);
        let part = turned(part0, crease, alpha);
        let pose = |p: [f64; 2], phi: f64| PoseJson {
            x_mm: p[0],
            y_mm: p[1],
            phi_deg: phi,
        };
        SampleJson {
            t_s: index as f64 * DT_S,
            palm1: Some(pose(p1, 90.0 + alpha)),
            palm2: present
                .then(|| pose([p2[0] - away_mm * nc, p2[1] - away_mm * ns], phi2 + alpha)),
            part: PartJson {
                x_mm: part[0],
                y_mm: part[1],
                theta_deg: theta0 + alpha,
            },
        }
    };
    let mut push = |alpha: f64, away_mm: f64, present: bool| {
        out.push(sample(out.len(), alpha, away_mm, present));
        out.len() - 1
    };
    let mut ends = Vec::new();
    let n = (turn_deg.abs() / (TURN_RATE_DEG_S * DT_S)).ceil() as usize;
    let hold = (0.5 / DT_S) as usize;
    for (from, to) in [(0.0, -turn_deg), (-turn_deg, 0.0)] {
        for k in 0..=n {
            push(from + (to - from) * k as f64 / n as f64, 0.0, true);
        }
        let mut last = 0;
        for _ in 0..hold {
            last = push(to, 0.0, true);
        }
        ends.push(last);
    }
    for k in 1..=50 {
        push(0.0, 1.2 * k as f64, true);
    }
    let mut last = 0;
    for _ in 0..25 {
        last = push(0.0, 60.0, false);
    }
    ends.push(last);
    (out, ends)
}

/// Where one run ended, in words: the executor's failure, or the goal.
fn outcome(failure: Option<String>, goal: usize) -> String {
    failure.unwrap_or_else(|| format!("the part rests on edge {goal}, the goal edge"))
}

fn main() -> Result<(), String> {
    let mut task_path = PathBuf::from("fixtures/figure4.json");
    let (mut corner_deg, mut turn_deg, mut trials, mut seed) = (60.0, 120.0, 100usize, 1u64);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if !a.starts_with("--") {
            task_path = PathBuf::from(a);
            continue;
        }
        let value = args.next().ok_or(format!("{a} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{a}: {value:?}: {e}");
        match a.as_str() {
            "--corner-deg" => corner_deg = value.parse().map_err(|e| bad(&e))?,
            "--turn-deg" => turn_deg = value.parse().map_err(|e| bad(&e))?,
            "--trials" => trials = value.parse().map_err(|e| bad(&e))?,
            "--seed" => seed = value.parse().map_err(|e| bad(&e))?,
            _ => return Err(format!("unknown option {a}")),
        }
    }
    if !(0.0 < corner_deg && corner_deg < 180.0) {
        return Err(format!(
            "--corner-deg: {corner_deg} is not between 0 and 180"
        ));
    }
    let task = Task::load(&task_path).map_err(|e| e.to_string())?;
    // Any plan of the task gives the file its task echo; its steps are replaced.
    let planned = plan(&task, &PlanOptions::default()).map_err(|e| e.to_string())?;
    let mut file = PlanFile::new(&task, &planned).map_err(|e| e.to_string())?;
    let (trajectory, ends) = corner_trajectory(&task, corner_deg, turn_deg);
    let shell = file.steps[0].clone();
    file.steps = ends
        .iter()
        .zip(["TURN the corner", "TURN it back", "palm 2 leaves"])
        .map(|(&end, what)| StepJson {
            kind: "TURN".into(),
            description: what.into(),
            needs_simulation: true,
            start: None,
            end: None,
            certificate: None,
            trajectory_end: end,
            ..shell.clone()
        })
        .collect();
    file.frames.truncate(1);
    file.trajectory = trajectory;
    let options = ExecuteOptions::default();
    let goal = task.goal_edge;
    let nominal = execute(&file, &Perturbation::default(), &options).map_err(|e| e.to_string())?;
    println!(
        "{}: corner {corner_deg}°, turned {turn_deg}° clockwise and back; nominal world: ends {}",
        task.name,
        outcome(nominal.failure.map(|f| f.to_string()), goal)
    );
    let started = Instant::now();
    let study = monte_carlo(
        &file,
        &PerturbationModel::default(),
        trials,
        seed,
        &options,
        &|| {},
    )
    .map_err(|e| e.to_string())?;
    let mut counts = BTreeMap::<String, usize>::new();
    for r in &study.results {
        *counts.entry(outcome(r.failure.clone(), goal)).or_default() += 1;
    }
    println!(
        "{trials} trials at `verify`'s default perturbations (seed {seed}, {:.1} s):",
        started.elapsed().as_secs_f64()
    );
    for (what, k) in counts {
        println!("  {k:4}  {what}");
    }
    Ok(())
}
