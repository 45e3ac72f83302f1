//! Plans never command interference, and say how their palms are driven: every sample of the default plans of both paper tasks,
//! and of every plan the generated corpus yields, keeps the clearance its steps' controllers
//! state (`twopalm::check::check_clearance`), and the check refuses a palm moved into the
//! part or closing in on it under position control.

mod common;

use rayon::prelude::*;
use twopalm::batch::generate_tasks;
use twopalm::check::check_clearance;
use twopalm::plan::{Palm2Control, PlanFile};
use twopalm::search::{plan, PlanOptions};
use twopalm::task::Task;

/// The default plan of a paper task, as `twopalm plan` writes it.
fn default_plan(name: &str) -> PlanFile {
    let dir = common::scratch("clearance", name);
    let out = dir.join("p.plan.json");
    let said = common::twopalm(&[
        "plan",
        &format!("fixtures/{name}.json"),
        "-o",
        &out.display().to_string(),
        "--svg",
        &dir.join("p.svg").display().to_string(),
    ]);
    assert!(said.contains("a funnel plan"), "{said}");
    let file = PlanFile::load(&out).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    file
}

#[test]
fn the_default_paper_plans_keep_their_clearance_and_palm_2_comes_in_under_force() {
    let schema: serde_json::Value =
        serde_json::from_str(include_str!("../schemas/plan.schema.json")).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    for name in ["figure3", "figure4"] {
        let file = default_plan(name);
        // The funnel plan, its corner and its steps' controllers follow the schema.
        let value = serde_json::to_value(&file).unwrap();
        let errors: Vec<String> = validator
            .iter_errors(&value)
            .map(|e| e.to_string())
            .collect();
        assert!(errors.is_empty(), "{name}: {errors:?}");
        let task = file.task().unwrap();
        let n = check_clearance(&file, &task).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(n, file.trajectory.len());
        // Every step states its controller; a force-controlled palm 2 only where it comes in.
        for s in &file.steps {
            let c = s
                .controller
                .as_ref()
                .expect("every step records its controller");
            assert_eq!(c.clearance_mm, twopalm::plan::PLAN_CLEARANCE_MM);
            assert_eq!(
                c.palm2 == Palm2Control::Force,
                s.kind == "APPROACH",
                "{name}: {}",
                s.description
            );
        }
    }
}

#[test]
fn the_check_refuses_a_palm_in_the_part_and_one_that_closes_in_by_position() {
    let mut file = default_plan("figure4");
    let task = file.task().unwrap();
    let approach = file
        .steps
        .iter()
        .position(|s| s.kind == "APPROACH")
        .unwrap();
    let end = file.steps[approach].trajectory_end;
    // Palm 2 driven by position where it comes in: it closes in inside its clearance.
    let mut by_position = file.clone();
    by_position.steps[approach].controller = Some(twopalm::plan::ControllerJson::position());
    let e = check_clearance(&by_position, &task).unwrap_err();
    assert_eq!(e.step, approach, "{e}");
    assert!(e.reason.contains("closes in"), "{e}");
    // Palm 1 moved 1 mm into the part in the middle of the TURN after the approach.
    let i = end + 5;
    let p1 = file.trajectory[i].palm1.as_mut().unwrap();
    let phi = p1.phi_deg.to_radians();
    p1.x_mm += phi.cos();
    p1.y_mm += phi.sin();
    let e = check_clearance(&file, &task).unwrap_err();
    assert_eq!((e.step, e.sample), (approach + 1, i), "{e}");
    assert!(e.reason.contains("palm 1 cuts 1.0"), "{e}");
}

/// The corpus of `twopalm generate --count 200 --seed 7 | twopalm batch`: every plan the
/// certified search finds for it keeps its clearance (`twopalm batch` checks the same when it
/// marks a plan `checked`).
#[test]
fn every_plan_of_the_generated_corpus_keeps_its_clearance() {
    let planned: Vec<usize> = generate_tasks(200, 7)
        .par_iter()
        .enumerate()
        .filter_map(|(k, line)| {
            let task = Task::from_json(line, &format!("generated-{k}")).unwrap();
            let p = plan(&task, &PlanOptions::default()).ok()?;
            let file = PlanFile::new(&task, &p).unwrap();
            check_clearance(&file, &task).unwrap_or_else(|e| panic!("task {k}: {e}"));
            Some(k)
        })
        .collect();
    println!(
        "{} of 200 generated tasks planned, all within their clearance",
        planned.len()
    );
    assert!(planned.len() >= 20, "only {} plans to check", planned.len());
}
