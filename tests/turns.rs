//! TURN: the part and both palms turning together as one body (`twopalm plan --turns`).
//!
//! `tests/plans/figure3_turns.plan.json` is the Figure 3 plan of
//! `twopalm plan fixtures/figure3.json --turns --unambiguous` (release build, 65 s). Loading
//! it re-certifies every step from the file's exact data.

use std::path::Path;

use twopalm::algebra::{Angle, ExactKernel};
use twopalm::mechanics::Scene;
use twopalm::plan::{check_plan, Config, Plan, PlanFile, Step};
use twopalm::sim::{
    execute, monte_carlo, Compliance, ExecuteOptions, Palm2Drive, Perturbation, PerturbationModel,
};
use twopalm::task::Task;

const PLAN: &str = "tests/plans/figure3_turns.plan.json";

/// The Figure 3 plan of `twopalm plan fixtures/figure3.json --turns --unambiguous
/// --turn-margin-deg 5 --turn-friction-factor 1.1 --slide-friction-factor 1.2` (release
/// build, 56 s): TURNs and a SLIDE planned with robustness margins.
const ROBUST: &str = "tests/plans/figure3_robust.plan.json";

fn checked() -> (PlanFile, Task, Plan) {
    let file = PlanFile::load(Path::new(PLAN)).expect("the plan file parses");
    let (task, plan) = file.check().expect("the plan file holds for its task");
    (file, task, plan)
}

/// Every TURN of the plan, with its start, end orientation and direction.
fn turns(plan: &Plan) -> Vec<(usize, Config, Angle, bool)> {
    plan.steps
        .iter()
        .enumerate()
        .filter_map(|(k, s)| match s {
            Step::Turn { from, to, ccw } => Some((k, from.clone(), to.clone(), *ccw)),
            _ => None,
        })
        .collect()
}

/// The configuration `c` with every angle turned by `by`.
fn turned_by(c: &Config, by: &Angle) -> Config {
    Config {
        theta: c.theta.checked_add(by).unwrap(),
        phi: [
            c.phi[0].checked_add(by).unwrap(),
            c.phi[1].checked_add(by).unwrap(),
        ],
    }
}

#[test]
fn the_figure3_turns_plan_turns_the_short_way_and_passes_the_checker() {
    let (_, task, plan) = checked();
    check_plan(&task, &plan).unwrap();
    let turns = turns(&plan);
    assert!(turns.len() >= 3, "{} TURNs", turns.len());
    // Lying (θ = 0°) to standing on edge 3 is a quarter turn counter-clockwise; the plan
    // ends there, palm 1 horizontal under the goal edge, after 9 steps.
    assert_eq!(plan.steps.len(), 9);
    let Some(Step::Release { at, .. }) = plan.steps.last() else {
        panic!("the plan ends with a RELEASE");
    };
    let quarter = Angle::from_degrees(90.0).angle;
    assert_eq!(at.theta, quarter);
    assert_eq!(at.phi[0], quarter);
}

/// The certificate of a TURN is equilibrium at its two ends with the same contacts, by the
/// convexity of the directions of gravity a fixed grasp balances. Dense sampling along every
/// TURN of the plan finds the part held with the same contacts everywhere.
#[test]
fn along_every_turn_the_part_is_held_with_the_same_contacts_at_400_exact_points() {
    let (_, task, plan) = checked();
    for (k, from, to, ccw) in turns(&plan) {
        let turn_deg = {
            let d = to.to_degrees() - from.theta.to_degrees();
            let d = d.rem_euclid(360.0);
            if ccw {
                d
            } else {
                d - 360.0
            }
        };
        assert!(turn_deg.abs() < 180.0, "step {k} turns {turn_deg}°");
        let at = |c: &Config| {
            Scene::two_palms(&task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
                .unwrap()
                .static_outcome::<ExactKernel>()
        };
        let start = at(&from);
        assert!(start.equilibrium, "step {k} starts unheld");
        for i in 1..400 {
            let by = Angle::dyadic_near_degrees(turn_deg * f64::from(i) / 400.0, 1e-6);
            let out = at(&turned_by(&from, &by));
            assert!(
                out.equilibrium,
                "step {k}: no equilibrium {by} into the turn"
            );
            assert_eq!(
                out.contacts, start.contacts,
                "step {k}: contacts change at {by}"
            );
        }
    }
}

#[test]
fn in_the_nominal_world_the_turns_plan_is_followed_within_1_mm_and_1_degree() {
    let (file, _, _) = checked();
    let run = execute(&file, &Perturbation::default(), &ExecuteOptions::default()).unwrap();
    assert_eq!(run.failure, None, "the part ends on its goal edge");
    let (mm, deg) = run.max_error;
    assert!(mm < 1.0 && deg < 1.0, "tracking error {mm} mm, {deg}°");
    assert_eq!(run.first_deviation, None);
}

/// A TURN's end must be every angle of its start turned by the same amount.
#[test]
fn a_turn_whose_palm_does_not_turn_with_the_part_is_refused_naming_the_field() {
    let text = std::fs::read_to_string(PLAN).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let steps = json["steps"].as_array_mut().unwrap();
    let k = steps.iter().position(|s| s["kind"] == "TURN").unwrap();
    // Palm 2 ends where it started: it did not turn with the part and palm 1.
    steps[k]["end"]["phi2"] = steps[k]["start"]["phi2"].clone();
    let err = PlanFile::from_json(&json.to_string())
        .and_then(|f| f.check())
        .unwrap_err()
        .to_string();
    assert!(err.contains(&format!("steps[{k}].end")), "{err}");
}

/// A TURN that goes on past where the part is held is refused by the checker.
#[test]
fn the_checker_refuses_a_turn_past_where_the_grasp_holds() {
    let (_, task, mut plan) = checked();
    let (k, from, _, ccw) = turns(&plan).into_iter().next().unwrap();
    // Turn on the same way by 170°: gravity then pulls the part out of the grasp.
    let far = Angle::dyadic_near_degrees(if ccw { 170.0 } else { -170.0 }, 1e-6);
    let to = from.theta.checked_add(&far).unwrap();
    plan.steps[k] = Step::Turn { from, to, ccw };
    let err = check_plan(&task, &plan).unwrap_err();
    assert_eq!(err.step, k);
    assert!(err.reason.contains("not held"), "{}", err.reason);
}

/// A compliant palm 2 (`verify --palm2-compliance-mm-per-weight 2`) carries the plan to its
/// goal in the nominal world too, pressing with one part weight while both palms grip.
#[test]
fn a_compliant_palm_2_carries_the_turns_plan_to_its_goal() {
    let (file, _, _) = checked();
    let options = ExecuteOptions {
        palm2: Palm2Drive::Compliant(Compliance {
            mm_per_weight: 2.0,
            preload_weights: 1.0,
        }),
        ..ExecuteOptions::default()
    };
    let run = execute(&file, &Perturbation::default(), &options).unwrap();
    assert_eq!(run.failure, None, "the part ends on its goal edge");
    let (mm, deg) = run.max_error;
    assert!(mm < 2.0 && deg < 1.0, "tracking error {mm} mm, {deg}°");
}

#[test]
fn compliance_out_of_range_is_refused_naming_the_field() {
    let bad = |mm_per_weight, preload_weights| {
        Compliance {
            mm_per_weight,
            preload_weights,
        }
        .validate()
        .unwrap_err()
    };
    assert!(bad(0.0, 1.0).contains("mm_per_weight"));
    assert!(bad(f64::NAN, 1.0).contains("mm_per_weight"));
    assert!(bad(2.0, -1.0).contains("preload_weights"));
    assert!(bad(2.0, 11.0).contains("preload_weights"));
    let (file, _, _) = checked();
    let options = ExecuteOptions {
        palm2: Palm2Drive::Compliant(Compliance {
            mm_per_weight: -1.0,
            preload_weights: 1.0,
        }),
        ..ExecuteOptions::default()
    };
    let err = execute(&file, &Perturbation::default(), &options).unwrap_err();
    assert_eq!(err.field, "palm2_compliance.mm_per_weight");
    assert!(Compliance {
        mm_per_weight: 2.0,
        preload_weights: 1.0
    }
    .validate()
    .is_ok());
}

/// Successes in the first 20 trials of seed 1 at the default perturbations, palm 2
/// compliant (2.5 mm per weight, preload 1 weight).
fn successes_of_20(path: &str) -> usize {
    let file = PlanFile::load(Path::new(path)).unwrap();
    let options = ExecuteOptions {
        palm2: Palm2Drive::Compliant(Compliance {
            mm_per_weight: 2.5,
            preload_weights: 1.0,
        }),
        ..ExecuteOptions::default()
    };
    let study = monte_carlo(
        &file,
        &PerturbationModel::default(),
        20,
        1,
        &options,
        &|| {},
    );
    study.unwrap().successes
}

#[test]
fn the_margins_make_the_turns_plan_survive_perturbed_worlds() {
    let file = PlanFile::load(Path::new(ROBUST)).expect("the plan file parses");
    let (task, plan) = file.check().expect("the plan file holds for its task");
    check_plan(&task, &plan).unwrap();
    assert!(turns(&plan).len() >= 4);
    let nominal = execute(&file, &Perturbation::default(), &ExecuteOptions::default()).unwrap();
    assert_eq!(nominal.failure, None, "the part ends on its goal edge");
    let (mm, deg) = nominal.max_error;
    assert!(mm < 1.0 && deg < 1.0, "tracking error {mm} mm, {deg}°");
    // Measured (release build): 20 of 20 with the margins, 14 of 20 without; over 100 trials
    // 96 against 74 (docs/ROBUSTNESS.md).
    let (robust, plain) = (successes_of_20(ROBUST), successes_of_20(PLAN));
    assert!(robust >= 19, "{robust} of 20 with the margins");
    assert!(plain <= 17, "{plain} of 20 without them");
}
