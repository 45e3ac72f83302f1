//! `twopalm verify` from the command line: a report for a plan that works, exit 3 for one
//! that does not, and a clear error for every kind of bad plan file or parameter. The plans
//! here are hand-made trajectories that no planner certified, so they run `--unchecked`;
//! tests/bad_input.rs checks that a plan is re-checked against its task without it.

mod common;

use std::path::PathBuf;

use common::{block_plan, plan_file, twopalm, twopalm_fails};

fn scratch(name: &str) -> PathBuf {
    common::scratch("cli-verify", name)
}

#[test]
fn verify_reports_a_plan_that_works_and_the_report_is_reproducible() {
    let dir = scratch("works");
    let plan = plan_file(&dir, "block.plan.json", &block_plan(0.0).to_string());
    let report = dir.join("r.json").display().to_string();
    let run = || {
        twopalm(&[
            "verify",
            &plan,
            "--unchecked",
            "--trials",
            "8",
            "--seed",
            "3",
            "--report",
            &report,
        ])
    };
    let out = run();
    assert!(
        out.contains("nominal world: the part ends on its goal edge"),
        "{out}"
    );
    assert!(out.contains("8 trials (seed 3;"), "{out}");
    assert!(out.contains("8 succeeded, 100.0%"), "{out}");
    let first = std::fs::read_to_string(&report).unwrap();
    let json: serde_json::Value = serde_json::from_str(&first).unwrap();
    assert_eq!(json["format"], "twopalm-verify/1");
    assert_eq!(json["nominal"]["success"], true);
    assert_eq!(json["monte_carlo"]["trials"], 8);
    assert_eq!(json["monte_carlo"]["results"].as_array().unwrap().len(), 8);
    run();
    assert_eq!(std::fs::read_to_string(&report).unwrap(), first);
    // The default report goes beside the plan.
    twopalm(&["verify", &plan, "--unchecked", "--trials", "1"]);
    assert!(dir.join("block.verify.json").exists());
}

#[test]
fn verify_exits_3_when_the_plan_fails_in_the_nominal_world() {
    let dir = scratch("fails");
    let plan = plan_file(&dir, "tilt.plan.json", &block_plan(40.0).to_string());
    let err = twopalm_fails(&["verify", &plan, "--unchecked", "--trials", "2"], 3);
    assert!(err.contains("fails in the nominal world"), "{err}");
    assert!(err.contains("step 0 TILT BACK"), "{err}");
}

#[test]
fn verify_exits_3_below_min_success() {
    let dir = scratch("min");
    let plan = plan_file(&dir, "block.plan.json", &block_plan(0.0).to_string());
    // Palm angle errors of σ 5° tip the goal edge beyond its 2° tolerance in most trials.
    let err = twopalm_fails(
        &[
            "verify",
            &plan,
            "--unchecked",
            "--trials",
            "6",
            "--palm-angle-sigma-deg",
            "5",
            "--min-success",
            "0.95",
        ],
        3,
    );
    assert!(err.contains("below --min-success 95.0%"), "{err}");
}

/// Edits the good plan file's JSON and expects exit 1 with a message naming `field`.
fn bad_plan(name: &str, edit: impl Fn(&mut serde_json::Value), field: &str) {
    let dir = scratch(name);
    let mut v = block_plan(0.0);
    edit(&mut v);
    let plan = plan_file(&dir, "bad.plan.json", &v.to_string());
    let err = twopalm_fails(&["verify", &plan, "--unchecked", "--trials", "1"], 1);
    assert!(err.contains(field), "{name}: {err}");
}

#[test]
fn bad_plan_files_are_refused_with_the_field_named() {
    bad_plan(
        "format",
        |v| v["format"] = "twopalm-plan/0".into(),
        "format",
    );
    bad_plan(
        "end",
        |v| v["steps"][0]["trajectory_end"] = 99.into(),
        "steps[0].trajectory_end",
    );
    bad_plan(
        "clock",
        |v| v["trajectory"][3]["t_s"] = 0.01.into(),
        "trajectory[3].t_s",
    );
    bad_plan(
        "friction",
        |v| v["task"]["friction"][0] = "0".into(),
        "task.friction[0]",
    );
    bad_plan(
        "vertex",
        |v| v["task"]["vertices_mm"][1][0] = "forty".into(),
        "task.vertices_mm[1][0]",
    );
    bad_plan(
        "goal",
        |v| v["task"]["goal_edge"] = 4.into(),
        "task.goal_edge",
    );
    bad_plan(
        "pose",
        |v| v["trajectory"][2]["part"]["x_mm"] = 1e9.into(),
        "trajectory[2].part",
    );
    bad_plan(
        "unknown",
        |v| v["steps"][0]["colour"] = "red".into(),
        "unknown field `colour`",
    );
    bad_plan(
        "type",
        |v| v["trajectory"][0]["t_s"] = "zero".into(),
        "trajectory[0].t_s",
    );
    bad_plan("empty", |v| v["steps"] = serde_json::json!([]), "steps");
}

#[test]
fn truncated_missing_and_nonsense_inputs_are_refused() {
    let dir = scratch("truncated");
    let text = block_plan(0.0).to_string();
    let plan = plan_file(&dir, "cut.plan.json", &text[..text.len() / 2]);
    let err = twopalm_fails(&["verify", &plan], 1);
    assert!(err.contains("truncated"), "{err}");
    let err = twopalm_fails(&["verify", "no/such/plan.json"], 1);
    assert!(err.contains("no/such/plan.json"), "{err}");
    let good = plan_file(&dir, "good.plan.json", &text);
    let err = twopalm_fails(&["verify", &good, "--friction-spread", "1.5"], 1);
    assert!(err.contains("friction_spread"), "{err}");
    let err = twopalm_fails(&["verify", &good, "--squeeze-mm", "5"], 1);
    assert!(err.contains("--squeeze-mm"), "{err}");
    let err = twopalm_fails(
        &["verify", &good, "--palm2-compliance-mm-per-weight", "0"],
        1,
    );
    assert!(err.contains("--palm2-compliance-mm-per-weight"), "{err}");
    let err = twopalm_fails(
        &[
            "verify",
            &good,
            "--palm2-compliance-mm-per-weight",
            "2",
            "--palm2-preload-weights",
            "11",
        ],
        1,
    );
    assert!(err.contains("--palm2-preload-weights"), "{err}");
    twopalm_fails(&["verify", &good, "--trials", "-1"], 2);
    twopalm_fails(&["verify", &good, "--palm-angle-sigma-deg", "nan"], 2);
}

#[test]
fn piped_there_is_no_progress_bar_and_verbose_logs_each_trial() {
    let dir = scratch("quiet");
    let plan = plan_file(&dir, "block.plan.json", &block_plan(0.0).to_string());
    let run = |extra: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_twopalm"))
            // The hand-made plan has no certificates to re-check.
            .args(["verify", &plan, "--trials", "4", "--unchecked"])
            .args(extra)
            .output()
            .unwrap()
    };
    let quiet = run(&[]);
    assert!(quiet.status.success());
    assert_eq!(String::from_utf8_lossy(&quiet.stderr), "");
    let verbose = run(&["--verbose"]);
    assert!(verbose.status.success());
    let log = String::from_utf8_lossy(&verbose.stderr);
    for index in 0..4 {
        assert!(log.contains(&format!("trial{{index={index}}}")), "{log}");
    }
    // -v is the main events only: not every step of every trial.
    assert!(!log.contains("step begins"), "{log}");
}
