//! Executing plans in the physics engine: the executor's judgement, the Monte Carlo study's
//! determinism, the planner's simulation judge, and the paper plans' TILT and catch.

mod common;

use twopalm::plan::{Kinematics, PlanFile, Step, StepJudge};
use twopalm::search::{plan, PlanOptions};
use twopalm::sim::{
    execute, monte_carlo, ExecuteOptions, ExecutionFailure, Perturbation, PerturbationModel,
    SimJudge,
};
use twopalm::task::Task;

fn block(tilt_deg: f64) -> PlanFile {
    PlanFile::from_json(&common::block_plan(tilt_deg).to_string()).unwrap()
}

#[test]
fn a_block_held_still_on_its_goal_edge_succeeds() {
    let e = execute(
        &block(0.0),
        &Perturbation::default(),
        &ExecuteOptions::default(),
    )
    .unwrap();
    assert!(e.succeeded(), "{:?}", e.failure);
    assert!(e.first_deviation.is_none());
    assert!(
        e.max_error.0 < 0.01 && e.max_error.1 < 0.01,
        "{:?}",
        e.max_error
    );
}

#[test]
fn a_block_tilted_past_its_friction_angle_slides_off_and_the_executor_says_where() {
    // μ = 0.5: the block slides once palm 1 passes 26.6°; the plan pretends it does not.
    let e = execute(
        &block(40.0),
        &Perturbation::default(),
        &ExecuteOptions::default(),
    )
    .unwrap();
    let d = e
        .first_deviation
        .clone()
        .expect("the block leaves the plan");
    assert_eq!(d.step, 0);
    // It leaves between the friction angle and the end of the tilt.
    assert!(d.t_s > 2.6 && d.t_s < 4.0, "{d:?}");
    assert!(!e.succeeded());
    assert!(
        matches!(
            e.failure,
            Some(ExecutionFailure::PalmOneTilted { .. } | ExecutionFailure::Lost { .. })
        ),
        "{:?}",
        e.failure
    );
}

#[test]
fn the_same_seed_gives_the_same_study_and_perturbations_matter() {
    let plan = block(0.0);
    let options = ExecuteOptions::default();
    let model = PerturbationModel::default();
    let a = monte_carlo(&plan, &model, 6, 7, &options, &|| {}).unwrap();
    let b = monte_carlo(&plan, &model, 6, 7, &options, &|| {}).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.successes, 6, "{:?}", a.modes);
    // Different trials see different worlds, and another seed another set.
    let p = |s: &twopalm::sim::Study, k: usize| s.results[k].perturbation.palm_angle_deg;
    assert_ne!(p(&a, 0), p(&a, 1));
    let c = monte_carlo(&plan, &model, 6, 8, &options, &|| {}).unwrap();
    assert_ne!(p(&a, 0), p(&c, 0));
    // No perturbation: every trial is the nominal run.
    let none = monte_carlo(&plan, &PerturbationModel::none(), 2, 7, &options, &|| {}).unwrap();
    assert!(none
        .results
        .iter()
        .all(|t| t.perturbation.friction_scale == [1.0, 1.0] && t.success));
}

#[test]
fn an_impossible_tilt_fails_the_monte_carlo_study_with_its_mode() {
    let s = monte_carlo(
        &block(40.0),
        &PerturbationModel::default(),
        4,
        1,
        &ExecuteOptions::default(),
        &|| {},
    )
    .unwrap();
    assert_eq!(s.successes, 0);
    assert!(s.ci95.1 < 0.61 && s.ci95.0 == 0.0, "{:?}", s.ci95);
    assert!(
        s.modes[0].0 == "fell away in step 0 TILT BACK"
            && s.departures[0].0.starts_with("step 0 TILT BACK"),
        "{:?}",
        s.modes
    );
}

fn figure(name: &str) -> Task {
    Task::load(format!("fixtures/{name}.json").as_ref()).unwrap()
}

/// The paper plans' TILT and catch is dynamic, and the planner only predicts where the part
/// ends: the engine confirms it, within the tracking tolerances, at the end of the settling
/// dwell, and the simulation judge accepts the step.
#[test]
fn the_paper_plans_tilt_and_catch_execute_in_the_engine() {
    for name in ["figure3", "figure4"] {
        let task = figure(name);
        let found = plan(&task, &PlanOptions::default()).unwrap();
        let Step::Tilt { catch } = &found.steps[0] else {
            panic!("{name}: a plan starts with its TILT");
        };
        let kin = Kinematics::new(&task);
        let (samples, _) = kin.tilt(catch, found.catch_gap_mm).unwrap();
        let judge = SimJudge::new(&task, &ExecuteOptions::default());
        let tilt = &found.steps[..1];
        assert!(
            judge.accepts(tilt, &samples, &[samples.len() - 1]),
            "{name}: the engine does not confirm the catch"
        );
        // The judge can say no: the same samples, but the part expected 5 mm higher at the
        // end, where nothing holds it.
        let mut wrong = samples.clone();
        wrong.last_mut().unwrap().frame.part.y_mm += 5.0;
        assert!(!judge.accepts(tilt, &wrong, &[wrong.len() - 1]), "{name}");
        // The whole plan, executed: the catch holds (the first deviation, if any, is later).
        let file = PlanFile::new(&task, &found).unwrap();
        let e = execute(&file, &Perturbation::default(), &ExecuteOptions::default()).unwrap();
        if let Some(d) = &e.first_deviation {
            eprintln!("{name}: first deviation {d:?}; outcome {:?}", e.failure);
            assert!(d.step > 0, "{name}: {d:?}");
        }
        // Palm 1 tilts back the short way (φ₁ accumulates whole turns over a plan): a few
        // degrees, not most of a turn with the part on it.
        let mut from = 0;
        for step in &file.steps {
            if step.kind == "TILT BACK" {
                let phi = |i: usize| file.trajectory[i].palm1.as_ref().unwrap().phi_deg;
                let turned: f64 = (from + 1..=step.trajectory_end)
                    .map(|i| (phi(i) - phi(i - 1) + 180.0).rem_euclid(360.0) - 180.0)
                    .sum();
                assert!(turned.abs() < 45.0, "{name}: palm 1 tilts back {turned}°");
            }
            from = step.trajectory_end;
        }
        // The Figure 3 plan executes: with palm 2 riding along in the tilt back, the block is
        // let go on a horizontal palm 1, with its whole tipping margin.
        if name == "figure3" {
            assert!(e.succeeded(), "figure3: {:?}", e.failure);
        }
    }
}

/// The engine's verdicts on the planner's steps follow the exact dynamic test: where statics
/// says the part can stay but the contact-mode analysis finds another consistent motion from
/// rest, the part often takes it.
#[test]
fn ambiguous_grasps_are_told_apart_exactly() {
    use twopalm::algebra::Angle;
    use twopalm::mechanics::{load_scene, Scene};
    let tan_half =
        |p: i64, q: i64| Angle::from_tan_half(num_rational::BigRational::new(p.into(), q.into()));
    let task = figure("figure4");
    // The Figure 4 cradle after the TILT and a REGRIP of palm 1 (θ ≈ −27°, φ₁ ≈ 23°,
    // φ₂ ≈ 153°), and the configuration its next ROTATE ends at (θ ≈ −50°).
    let cradle = Scene::two_palms(
        &task,
        tan_half(-983, 4096),
        tan_half(13, 64),
        tan_half(4096, 983),
    )
    .unwrap();
    let rotated = Scene::two_palms(
        &task,
        tan_half(-955, 2048),
        tan_half(13, 64),
        tan_half(4096, 983),
    )
    .unwrap();
    eprintln!(
        "cradle: {}; rotated: {}",
        cradle.stays_unambiguously(),
        rotated.stays_unambiguously()
    );
    // The cradle can only stay; at the ROTATE's end the part could also start another motion
    // from rest, and that ROTATE (step 2) is where the engine drops the part in the nominal
    // world (docs/ROBUSTNESS.md, "Results": "fails: falls away in step 2 ROTATE").
    assert!(cradle.stays_unambiguously(), "the cradle is ambiguous");
    assert!(
        !rotated.stays_unambiguously(),
        "the end of the ROTATE is unambiguous"
    );
    // The section 5 scenes: Figure 10 stays, and only stays; Figure 8 cannot stay.
    let scene = |n: &str| {
        load_scene(format!("fixtures/{n}.json").as_ref())
            .unwrap()
            .scene
    };
    assert!(scene("figure10").stays_unambiguously());
    assert!(!scene("figure8").stays_unambiguously());
}
