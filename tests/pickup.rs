//! Picking the part up off a table: the PUSH, which puts it on palm 1 for the TILT, and the
//! TIP, certified but not planned with yet.
//!
//! `tests/plans/figure3_table.plan.json` is the plan of `twopalm plan
//! fixtures/figure3_table.json --turns --unambiguous --turn-margin-deg 5
//! --turn-friction-factor 1.1 --slide-friction-factor 1.2` (release build, 34–38 s): the Figure 3
//! block lying on a table (μ 0.3), pushed onto palm 1, lifted, and stood on a short edge.
//! Loading it re-certifies every step from the file's exact data.

use std::path::Path;

use num_rational::BigRational;

use twopalm::algebra::Angle;
use twopalm::mechanics::ContactKind;
use twopalm::plan::{
    certify_tip, check_plan, push_holds, resting_orientation, table_edge, Config, Motion,
    MotionKind, PlanFile, Rejection, Step, STEP_DOWN_MM,
};
use twopalm::search::{plan, PlanOptions};
use twopalm::sim::PerturbationModel;
use twopalm::sim::{execute, monte_carlo, Compliance, ExecuteOptions, Palm2Drive, Perturbation};
use twopalm::task::Task;

const PLAN: &str = "tests/plans/figure3_table.plan.json";
const TASK: &str = "fixtures/figure3_table.json";

fn task() -> Task {
    Task::load(Path::new(TASK)).unwrap()
}

/// The PUSH configuration: the block on its long edge, palm 2 at `deg`.
fn push_at(task: &Task, deg: f64) -> Config {
    Config {
        theta: resting_orientation(&task.part, task.start_edge),
        phi: [
            Angle::from_degrees(90.0).angle,
            Angle::from_degrees(deg).angle,
        ],
    }
}

#[test]
fn the_table_plan_pushes_the_block_onto_palm_1_then_tilts_and_passes_the_checker() {
    let file = PlanFile::load(Path::new(PLAN)).expect("the plan file parses");
    let (task, plan) = file.check().expect("the plan file holds for its task");
    check_plan(&task, &plan).unwrap();
    assert!(matches!(plan.steps[0], Step::Push { .. }));
    assert!(matches!(plan.steps[1], Step::Tilt { .. }));
    assert!(file.steps[0].needs_simulation, "the step down is dynamic");
    // At the start the block lies on the table, the task's 20 mm from its edge, palm 1
    // waiting horizontal beside the table STEP_DOWN_MM below its top.
    let first = &file.trajectory[0];
    let (edge, top) = table_edge(100.0);
    let part = &first.part;
    assert!((part.theta_deg - 0.0).abs() < 1e-9);
    assert!(
        (part.y_mm - 9.0 - top).abs() < 1e-6,
        "the block's centre is 9 mm above the top"
    );
    assert!(
        (part.x_mm - 41.5 - edge - 20.0).abs() < 1e-6,
        "{}",
        part.x_mm
    );
    let palm1 = first.palm1.as_ref().unwrap();
    assert!((palm1.phi_deg - 90.0).abs() < 1e-9);
    assert!((palm1.y_mm - (top - STEP_DOWN_MM)).abs() < 1e-6);
    assert!(
        palm1.x_mm + 50.0 < edge,
        "palm 1 ends before the table's edge"
    );
    assert!(
        first.palm2.is_some(),
        "palm 2 touches the block, ready to push"
    );
}

#[test]
fn without_its_push_the_plan_fails_the_checker_for_a_task_on_a_table() {
    let file = PlanFile::load(Path::new(PLAN)).unwrap();
    let (task, mut plan) = file.check().unwrap();
    plan.steps.remove(0);
    let err = check_plan(&task, &plan).unwrap_err();
    assert_eq!(err.step, 0);
    assert!(err.reason.contains("a PUSH must come first"), "{err}");
}

#[test]
fn the_push_is_certified_on_the_table_and_on_palm_1_and_refused_where_it_cannot_slide() {
    let task = task();
    push_holds(&task, &push_at(&task, 185.0), Default::default()).unwrap();
    // A grippy table (μ 5; 3 still slides): pushed at its upper corner, the block would tip
    // rather than slide.
    let mut grippy = task.clone();
    grippy.table.as_mut().unwrap().mu = BigRational::from_integer(5.into());
    let err = push_holds(&grippy, &push_at(&grippy, 185.0), Default::default()).unwrap_err();
    assert!(err.contains("the table"), "{err}");
    // Palm 1 as grippy: the push would stop at the table's edge.
    let mut sticky_palm = task.clone();
    sticky_palm.friction[0] = BigRational::from_integer(5.into());
    let err = push_holds(&sticky_palm, &push_at(&task, 185.0), Default::default()).unwrap_err();
    assert!(err.contains("palm 1"), "{err}");
    // Not a task on a table.
    let mut no_table = task.clone();
    no_table.table = None;
    let err = push_holds(&no_table, &push_at(&task, 185.0), Default::default()).unwrap_err();
    assert!(err.contains("needs a table"), "{err}");
}

#[test]
fn a_task_on_a_table_is_planned_from_a_push_with_the_default_options() {
    let task = task();
    let found = plan(&task, &PlanOptions::default()).unwrap();
    assert!(matches!(found.steps[0], Step::Push { .. }));
    check_plan(&task, &found).unwrap();
    // Without the table the same task is planned from the TILT, as before.
    let mut on_palm = task.clone();
    on_palm.table = None;
    let found = plan(&on_palm, &PlanOptions::default()).unwrap();
    assert!(matches!(found.steps[0], Step::Tilt { .. }));
}

/// Palm 2 compliant along its normal, 2.5 mm per part weight, preload 1 weight: the setting
/// the robust Figure 3 plan is measured at (docs/ROBUSTNESS.md).
fn compliant() -> ExecuteOptions {
    ExecuteOptions {
        palm2: Palm2Drive::Compliant(Compliance {
            mm_per_weight: 2.5,
            preload_weights: 1.0,
        }),
        ..ExecuteOptions::default()
    }
}

#[test]
fn in_the_engine_the_block_is_picked_up_off_the_table_and_stood_on_its_goal_edge() {
    let file = PlanFile::load(Path::new(PLAN)).unwrap();
    let nominal = execute(&file, &Perturbation::default(), &compliant()).unwrap();
    assert_eq!(nominal.failure, None, "the part ends on its goal edge");
    // Measured (release build): 20 of the first 20 trials of seed 1; over 100 trials, 95 of
    // seed 1 and 95 of seed 2 (docs/ROBUSTNESS.md).
    let study = monte_carlo(
        &file,
        &PerturbationModel::default(),
        20,
        1,
        &compliant(),
        &|| {},
    )
    .unwrap();
    assert!(study.successes >= 18, "{} of 20", study.successes);
}

#[test]
fn every_task_fixture_follows_the_task_schema() {
    let schema: serde_json::Value =
        serde_json::from_str(include_str!("../schemas/task.schema.json")).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    for path in ["fixtures/figure3.json", "fixtures/figure4.json", TASK] {
        let task: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let errors: Vec<String> = validator
            .iter_errors(&task)
            .map(|e| e.to_string())
            .collect();
        assert!(errors.is_empty(), "{path}: {errors:?}");
    }
    for bad in [
        "table_x_negative",
        "table_unknown_field",
        "table_missing_mu",
    ] {
        let path = format!("tests/bad_input/tasks/{bad}.json");
        let task: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        assert!(
            !validator.is_valid(&task),
            "{path} should not follow the schema"
        );
    }
}
/// A TIP of the Figure 3 block standing on its short edge 1 on the table, turned `by_deg`
/// counter-clockwise about its table corner, palm 2 at `palm2_deg` on its upper corner.
fn tip(task: &Task, palm2_deg: f64, by_deg: f64) -> Motion {
    let upright = resting_orientation(&task.part, 1);
    Motion {
        kind: MotionKind::Rotate,
        start: Config {
            theta: upright.clone(),
            phi: [
                Angle::from_degrees(90.0).angle,
                Angle::from_degrees(palm2_deg).angle,
            ],
        },
        to: upright
            .checked_add(&Angle::from_degrees(by_deg).angle)
            .unwrap(),
        ccw: true,
    }
}

#[test]
fn a_tip_is_certified_up_to_the_balance_point_and_no_further() {
    let mut task = task();
    task.start_edge = 1;
    // The centre of mass is over the corner 12.24° (atan(9 / 41.5)) from upright.
    for by in [2.0, 10.0, 12.0] {
        let c = certify_tip(&task, &tip(&task, 200.0, by)).unwrap();
        assert!(c
            .pieces
            .iter()
            .all(|p| p.contacts == [ContactKind::Vertex(1), ContactKind::Vertex(3)]));
    }
    match certify_tip(&task, &tip(&task, 200.0, 14.0)) {
        Err(Rejection::LeavesEquilibrium { at_deg, .. }) => {
            assert!(at_deg + 90.0 > 12.24, "{at_deg}")
        }
        other => panic!("{other:?}"),
    }
    // Palm 2 at 185° leans on the upper corner only for 5°, then on the lower one.
    assert!(matches!(
        certify_tip(&task, &tip(&task, 185.0, 10.0)),
        Err(Rejection::ContactChanges { .. })
    ));
    // A TIP turns about the table, and needs one.
    let mut not_about_table = tip(&task, 200.0, 10.0);
    not_about_table.start.phi[0] = Angle::from_degrees(60.0).angle;
    assert!(certify_tip(&task, &not_about_table).is_err());
    let mut no_table = task.clone();
    no_table.table = None;
    let err = certify_tip(&no_table, &tip(&task, 200.0, 10.0)).unwrap_err();
    assert!(err.to_string().contains("needs a table"), "{err}");
}

/// The committed table plan's JSON, edited by `edit`, checked against its task: the error.
fn edited(edit: impl Fn(&mut serde_json::Value)) -> twopalm::task::TaskError {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(PLAN).unwrap()).unwrap();
    edit(&mut v);
    match PlanFile::from_json(&v.to_string()) {
        Ok(file) => file.check().map(|_| ()).unwrap_err(),
        Err(e) => e,
    }
}

#[test]
fn a_table_plan_edited_is_refused_naming_the_field() {
    // The plan with one edit is refused, naming `field` (or a field under it, for an empty
    // `reason`) with a message that says `reason`.
    let refused = |edit: &dyn Fn(&mut serde_json::Value), field: &str, reason: &str| {
        let e = edited(edit);
        let (f, why) = (e.field().to_string(), e.to_string());
        let named = if reason.is_empty() {
            f.starts_with(field)
        } else {
            f == field
        };
        assert!(named && why.contains(reason), "{f}: {why}");
    };
    // Without its table the PUSH has nothing to push along.
    refused(
        &|v| {
            v["task"].as_object_mut().unwrap().remove("table");
        },
        "steps[0]",
        "a PUSH needs a table",
    );
    // On a table this grippy the block tips rather than slides.
    refused(
        &|v| v["task"]["table"]["mu"] = "5".into(),
        "steps[0]",
        "does not let palm 2 push",
    );
    // The part elsewhere on the table: a longer push, so the steps' samples are not where the
    // file has them.
    refused(
        &|v| v["task"]["table"]["x_mm"] = "30".into(),
        "steps[0]",
        "is not the step",
    );
    refused(
        &|v| v["task"]["table"]["mu"] = "-1".into(),
        "task.table.mu",
        "must be positive",
    );
    refused(
        &|v| v["task"]["table"]["colour"] = "grey".into(),
        "task.table",
        "",
    );
}

/// The TIP of [`tip`] (palm 2 at 200°) by `by_deg` as a hand-made trajectory: the block
/// standing on edge 1 on the table, its bottom-left corner 50 mm from the table's edge, turned
/// about that corner in steps of 0.25° at 10°/s, palm 2 moving with the corner it touches,
/// then held still for 0.5 s. No planner made it, so it runs unchecked.
fn tip_trajectory(by_deg: f64) -> PlanFile {
    use twopalm::plan::{PartJson, PoseJson, SampleJson, StepJson};
    let mut file = PlanFile::load(Path::new(PLAN)).unwrap();
    file.task.start_edge = 1;
    let (edge, top) = table_edge(100.0);
    let pivot = (edge + 50.0, top);
    // Block vertices about the centre of mass, world frame, standing on edge 1 (θ = −90°):
    // the bottom-left corner is vertex 1 and the top-right one vertex 3.
    let com0 = (pivot.0 + 9.0, pivot.1 + 41.5);
    let corner0 = (pivot.0 + 18.0, pivot.1 + 83.0);
    let (phi2, half) = (200f64.to_radians(), 50.0);
    let tangent = (-phi2.sin(), phi2.cos());
    // Palm 2's centre puts the corner 5 mm from its lower end.
    let centre0 = (
        corner0.0 + tangent.0 * (half - 5.0) * tangent.1.signum(),
        corner0.1 + tangent.1 * (half - 5.0) * tangent.1.signum(),
    );
    let turned = |p: (f64, f64), by: f64| {
        let (s, c) = by.sin_cos();
        let (dx, dy) = (p.0 - pivot.0, p.1 - pivot.1);
        (pivot.0 + c * dx - s * dy, pivot.1 + s * dx + c * dy)
    };
    let sample = |t_s: f64, by_deg: f64| {
        let by = by_deg.to_radians();
        let (com, corner) = (turned(com0, by), turned(corner0, by));
        SampleJson {
            t_s,
            palm1: None,
            palm2: Some(PoseJson {
                x_mm: centre0.0 + corner.0 - corner0.0,
                y_mm: centre0.1 + corner.1 - corner0.1,
                phi_deg: 200.0,
            }),
            part: PartJson {
                x_mm: com.0,
                y_mm: com.1,
                theta_deg: -90.0 + by_deg,
            },
        }
    };
    let count = (by_deg / 0.25).round() as usize;
    let mut trajectory: Vec<SampleJson> = (0..=count)
        .map(|k| sample(k as f64 * 0.025, k as f64 * 0.25))
        .collect();
    trajectory.push(sample(count as f64 * 0.025 + 0.5, by_deg));
    file.steps.truncate(1);
    let step: &mut StepJson = &mut file.steps[0];
    step.kind = "TIP".into();
    step.needs_simulation = false;
    step.trajectory_end = trajectory.len() - 1;
    file.frames.truncate(1);
    file.trajectory = trajectory;
    file
}

#[test]
fn in_the_engine_a_certified_tip_is_followed_within_1_mm_and_1_degree() {
    let mut task = task();
    task.start_edge = 1;
    certify_tip(&task, &tip(&task, 200.0, 10.0)).unwrap();
    let run = execute(
        &tip_trajectory(10.0),
        &Perturbation::default(),
        &ExecuteOptions::default(),
    )
    .unwrap();
    let (mm, deg) = run.max_error;
    assert!(run.first_deviation.is_none(), "{:?}", run.first_deviation);
    assert!(mm < 1.0 && deg < 1.0, "tracking error {mm} mm, {deg}°");
    assert!(
        (run.final_pose.angle_deg + 80.0).abs() < 1.0,
        "{:?}",
        run.final_pose
    );
    // Past its balance point the block falls away from palm 2, as the certificate says.
    certify_tip(&task, &tip(&task, 200.0, 20.0)).unwrap_err();
    let run = execute(
        &tip_trajectory(20.0),
        &Perturbation::default(),
        &ExecuteOptions::default(),
    )
    .unwrap();
    assert!(run.first_deviation.is_some(), "{:?}", run.max_error);
}
