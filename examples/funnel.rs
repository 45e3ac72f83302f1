//! A funnel plan in the engine (`docs/ROBUSTNESS.md`, "Funnels"): the two palms as a corner
//! that tumbles the part onto a new edge, then, when that edge is next to the goal, a
//! frictionless cradle that pivots palm 1 onto the goal edge ([`twopalm::sim::funnel`]).
//! Nothing in it is certified; the engine alone judges it, in the nominal world and in
//! `--trials` worlds drawn as `twopalm verify` draws them.
//!
//! ```text
//! cargo run --release --example funnel -- [TASK] [--side right|left] [--corner-deg 60]
//!     [--turn-deg 120] [--from-crease-mm 8] [--past-crease-mm 15] [--wall-gap-mm 6]
//!     [--trials 100] [--seed 1] [-o PLAN.json]
//! ```
//!
//! `-o` writes the plan file, which `twopalm verify --unchecked` runs (the exact checker
//! does not accept it: its steps carry no certificates).

use std::path::PathBuf;
use std::time::Instant;

use twopalm::sim::funnel::{funnel_plan, FunnelOptions, Side};
use twopalm::sim::{execute, monte_carlo, ExecuteOptions, Perturbation, PerturbationModel};
use twopalm::task::Task;

fn main() -> Result<(), String> {
    let mut task_path = PathBuf::from("fixtures/figure4.json");
    let mut o = FunnelOptions::default();
    let (mut trials, mut seed, mut out) = (100usize, 1u64, None::<PathBuf>);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if !a.starts_with('-') {
            task_path = PathBuf::from(a);
            continue;
        }
        let value = args.next().ok_or(format!("{a} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{a}: {value:?}: {e}");
        match a.as_str() {
            "--side" => {
                o.side = match value.as_str() {
                    "right" => Side::Right,
                    "left" => Side::Left,
                    _ => return Err(bad(&"is not right or left")),
                }
            }
            "--corner-deg" => o.corner_deg = value.parse().map_err(|e| bad(&e))?,
            "--turn-deg" => o.turn_deg = value.parse().map_err(|e| bad(&e))?,
            "--from-crease-mm" => o.from_crease_mm = value.parse().map_err(|e| bad(&e))?,
            "--past-crease-mm" => o.palm1_past_crease_mm = value.parse().map_err(|e| bad(&e))?,
            "--wall-gap-mm" => o.wall_gap_mm = value.parse().map_err(|e| bad(&e))?,
            "--trials" => trials = value.parse().map_err(|e| bad(&e))?,
            "--seed" => seed = value.parse().map_err(|e| bad(&e))?,
            "-o" => out = Some(PathBuf::from(value)),
            _ => return Err(format!("unknown option {a}")),
        }
    }
    let task = Task::load(&task_path).map_err(|e| e.to_string())?;
    let funnel = funnel_plan(&task, &o).map_err(|e| e.to_string())?;
    println!(
        "{}: the {:?} corner of {}° turned {}° and back tumbles the part from edge {} onto edge {}",
        task.name, o.side, o.corner_deg, o.turn_deg, task.start_edge, funnel.tumbled_onto
    );
    if let Some(c) = &funnel.cradle {
        println!(
            "cradle: palm 2 flush on edge {}, palm 1 turns about vertex {} with gravity at {}° \
             in the part (smallest normal force {:.3} part weights); palm 2 leaves at {}° and \
             palm 1 tilts back",
            c.palm2_edge, c.pivot, c.gravity_deg, c.margin, c.release_tilt_deg
        );
    }
    let plan = &funnel.plan;
    let steps: Vec<&str> = plan.steps.iter().map(|s| s.kind.as_str()).collect();
    println!("{} steps: {}", steps.len(), steps.join(", "));
    if let Some(path) = &out {
        let text = serde_json::to_string_pretty(plan).map_err(|e| e.to_string())?;
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    let options = ExecuteOptions::default();
    let nominal = execute(plan, &Perturbation::default(), &options).map_err(|e| e.to_string())?;
    println!(
        "nominal world: {}; largest tracking error in quasi-static steps {:.2} mm, {:.2}°",
        nominal
            .failure
            .as_ref()
            .map_or("the part ends on its goal edge".to_string(), |f| f
                .to_string()),
        nominal.max_error.0,
        nominal.max_error.1
    );
    let started = Instant::now();
    let study = monte_carlo(
        plan,
        &PerturbationModel::default(),
        trials,
        seed,
        &options,
        &|| {},
    )
    .map_err(|e| e.to_string())?;
    let (lo, hi) = study.ci95;
    println!(
        "{trials} trials at `verify`'s default perturbations (seed {seed}, {:.1} s): {} succeeded \
         (95% CI {:.1}–{:.1}%)",
        started.elapsed().as_secs_f64(),
        study.successes,
        100.0 * lo,
        100.0 * hi
    );
    for (mode, k) in &study.modes {
        println!("  {k:4}  {mode}");
    }
    Ok(())
}
