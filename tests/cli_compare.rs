//! `twopalm compare`: on a small task the exact rows show no checker failure and no wrong
//! label, the f64 twin's answer is reported, the grid baseline's plan that crosses a label
//! boundary is caught by the exact checker (and a plan that does not is passed), and bad
//! input gets a clear error.

mod common;

use common::{plan_file, scratch, twopalm, twopalm_fails};
use twopalm::baseline::{judge, GridPlan, GridStats};
use twopalm::plan::{Certificate, MotionKind, Step};
use twopalm::search::{plan, PlanOptions};
use twopalm::task::Task;

/// A triangle resting on its long base (from `twopalm generate --seed 7`): the exact planner
/// finds a 10-step plan quickly.
const TRIANGLE: &str = r#"{"name": "triangle", "part": {"vertices_mm": [[10, 6], [-10, 0], [10, 0]]}, "friction": {"palm1": 0.75, "palm2": 0.60}, "start_edge": 1, "goal_edge": 0}"#;

fn triangle_file(test: &str) -> String {
    plan_file(&scratch("cli-compare", test), "triangle.json", TRIANGLE)
}

fn method<'a>(report: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    report["tasks"][0]["methods"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["method"] == name)
        .unwrap_or_else(|| panic!("no method {name}"))
}

#[test]
fn exact_rows_are_right_and_the_grid_plan_is_caught() {
    let task = triangle_file("runs");
    let out = twopalm(&[
        "compare",
        &task,
        "--grid",
        "16",
        "--label-slices",
        "1",
        "--offset-rad",
        "1e-9,1e-15",
        "--json",
    ]);
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    let exact = method(&report, "exact");
    assert_eq!(exact["found"], true, "{exact}");
    assert_eq!(exact["checker"]["verdict"], "passes", "{exact}");
    let labels = &exact["labels"];
    let counted = |a: &serde_json::Value| (a["points"].as_u64().unwrap(), a["wrong"].as_u64());
    let (points, wrong) = counted(&labels["samples"]);
    assert!(points > 10, "{labels}");
    assert_eq!(wrong, Some(0), "{labels}");
    for near in labels["near"].as_array().unwrap() {
        let (points, wrong) = counted(near);
        assert!(points > 10, "{labels}");
        assert_eq!(wrong, Some(0), "{labels}");
    }
    assert_eq!(labels["flush"]["wrong"], 0, "{labels}");
    // The numeric twin plans too, with every predicate in f64: after the TILT palm 1 lies
    // flush on the start edge, a tie f64 does not see, so it finds no catch.
    let twin = method(&report, "f64");
    assert_eq!(twin["found"], false, "{twin}");
    assert!(twin["plan_millis"].as_f64().is_some(), "{twin}");
    assert!(
        twin["no_plan"]
            .as_str()
            .unwrap()
            .contains("no palm 2 angle catches the part"),
        "{twin}"
    );
    // The 16 × 16 grid trusts a REGRIP whose ends f64 labels as held; in between the part
    // falls, and the checker names the motion and the label it crosses into.
    let grid = method(&report, "grid 16");
    assert_eq!(grid["found"], true, "{grid}");
    let checker = &grid["checker"];
    assert_eq!(checker["verdict"], "fails", "{grid}");
    assert_eq!(checker["class"], "leaves_equilibrium", "{grid}");
    assert!(
        checker["reason"]
            .as_str()
            .unwrap()
            .contains("NoEquilibrium"),
        "{grid}"
    );
    // The grid's labels, read at the nearest grid point, are wrong somewhere.
    assert!(
        grid["labels"]["samples"]["wrong"].as_u64().unwrap() > 0,
        "{grid}"
    );
}

#[test]
fn the_tables_name_every_method_and_the_failure() {
    let task = triangle_file("tables");
    let out = twopalm(&["compare", &task, "--grid", "16", "--label-slices", "1"]);
    for row in [
        "| triangle | exact |",
        "| triangle | f64 |",
        "| triangle | grid 16 |",
    ] {
        assert!(out.contains(row), "{out}");
    }
    assert!(out.contains("Why the checker refused plans"), "{out}");
    assert!(
        out.contains("| grid 16 | 1 | 1 | 0 | 1 (1 leaves_equilibrium) |"),
        "{out}"
    );
    assert!(out.contains("| f64 | 1 | 0 | 0 | 0 |"), "{out}");
}

#[test]
fn the_judge_passes_a_certified_plan_and_catches_a_crossing() {
    let task = Task::from_json(TRIANGLE, "triangle").unwrap();
    let exact = plan(&task, &PlanOptions::default()).unwrap();
    let as_grid = |steps: Vec<Step>| GridPlan {
        steps,
        catch_gap_mm: exact.catch_gap_mm,
        stats: GridStats::default(),
    };
    assert!(judge(&task, &as_grid(exact.steps.clone())).is_ok());
    // The same plan with its first REGRIP turned on by a half turn and a claimed certificate
    // of one piece: the part cannot be held all the way round.
    let k = exact
        .steps
        .iter()
        .position(|s| matches!(s, Step::Move { motion, .. } if matches!(motion.kind, MotionKind::Regrip { .. })))
        .expect("a REGRIP");
    let mut steps = exact.steps.clone();
    let Step::Move {
        motion,
        certificate,
    } = &steps[k]
    else {
        unreachable!()
    };
    let mut motion = motion.clone();
    let half = twopalm::algebra::Angle::HalfTurn;
    motion.to = motion.to.checked_add(&half).unwrap();
    let claim: Certificate = Certificate {
        cuts: Vec::new(),
        pieces: certificate.pieces[..1].to_vec(),
        ends: certificate.ends,
    };
    steps[k] = Step::Move {
        motion,
        certificate: Box::new(claim),
    };
    let failure = judge(&task, &as_grid(steps)).unwrap_err();
    assert_eq!(failure.step, k, "{failure:?}");
    assert_ne!(failure.class, "plan", "{failure:?}");
}

#[test]
fn bad_input_is_refused_with_a_reason() {
    let err = twopalm_fails(&["compare", "no/such/task.json"], 1);
    assert!(err.contains("no/such/task.json"), "{err}");
    let dir = scratch("cli-compare", "bad");
    let margins = plan_file(
        &dir,
        "margins.json",
        &TRIANGLE.replace(
            r#""goal_edge": 0}"#,
            r#""goal_edge": 0, "margins": {"boundary_deg": 1}}"#,
        ),
    );
    let err = twopalm_fails(&["compare", &margins], 1);
    assert!(err.contains("margins.boundary_deg"), "{err}");
    let lines = plan_file(
        &dir,
        "tasks.jsonl",
        &format!("{TRIANGLE}\n{{\"name\": 3}}\n"),
    );
    let err = twopalm_fails(&["compare", &lines], 1);
    assert!(err.contains("tasks.jsonl line 2"), "{err}");
    let task = triangle_file("bad-usage");
    let err = twopalm_fails(&["compare", &task, "--grid", "2"], 2);
    assert!(err.contains("--grid"), "{err}");
    let err = twopalm_fails(&["compare", &task, "--offset-rad", "0.5"], 2);
    assert!(err.contains("not below 0.01"), "{err}");
    twopalm_fails(&["compare"], 2);
}
