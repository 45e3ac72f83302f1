//! `twopalm funnel` from the command line: it writes a funnel plan that `twopalm verify`
//! checks by building it again and then runs, and it refuses bad options, a tampered plan
//! file and a task its corner cannot finish, each with a clear error.

mod common;

use common::{twopalm, twopalm_fails};

fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("cli-funnel", name)
}

/// Writes the Figure 4 funnel plan into `dir`; its path.
fn figure4(dir: &std::path::Path) -> String {
    let plan = dir.join("figure4.funnel.plan.json").display().to_string();
    let out = twopalm(&["funnel", "fixtures/figure4.json", "-o", &plan]);
    assert!(
        out.contains("tumbles the part from edge 0 onto edge 1"),
        "{out}"
    );
    assert!(out.contains("palm 2 flush on edge 0"), "{out}");
    plan
}

#[test]
fn a_funnel_plan_is_rebuilt_by_verify_and_ends_on_the_goal_edge() {
    let dir = scratch("works");
    let plan = figure4(&dir);
    let report = dir.join("r.json").display().to_string();
    let out = twopalm(&["verify", &plan, "--trials", "2", "--report", &report]);
    assert!(out.contains("re-checked: a funnel plan"), "{out}");
    assert!(
        out.contains("nominal world: the part ends on its goal edge"),
        "{out}"
    );
    assert!(out.contains("2 succeeded"), "{out}");
}

#[test]
fn a_tampered_funnel_plan_is_refused_with_the_field() {
    let dir = scratch("tampered");
    let plan = figure4(&dir);
    let text = std::fs::read_to_string(&plan).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let x = &mut json["trajectory"][1500]["palm1"]["x_mm"];
    let was = x.clone();
    *x = serde_json::json!(x.as_f64().unwrap() + 0.5);
    let moved = dir.join("moved.plan.json");
    std::fs::write(&moved, json.to_string()).unwrap();
    let err = twopalm_fails(
        &["verify", &moved.display().to_string(), "--trials", "1"],
        1,
    );
    assert!(err.contains("trajectory[1500]"), "{err}");
    json["funnel"]["pivot"] = serde_json::json!("elbow");
    std::fs::write(&moved, json.to_string()).unwrap();
    let err = twopalm_fails(
        &["verify", &moved.display().to_string(), "--trials", "1"],
        1,
    );
    assert!(err.contains("funnel.pivot"), "{err}");
    // A pivot the trajectory does not turn about: the plan built again differs from the
    // first sample the corner turns.
    json["trajectory"][1500]["palm1"]["x_mm"] = was;
    json["funnel"]["pivot"] = serde_json::json!("palm1_centre");
    std::fs::write(&moved, json.to_string()).unwrap();
    let err = twopalm_fails(
        &["verify", &moved.display().to_string(), "--trials", "1"],
        1,
    );
    assert!(err.contains("trajectory[1]"), "{err}");
    json["funnel"]["side"] = serde_json::json!("up");
    std::fs::write(&moved, json.to_string()).unwrap();
    let err = twopalm_fails(
        &["verify", &moved.display().to_string(), "--trials", "1"],
        1,
    );
    assert!(err.contains("funnel.side"), "{err}");
    // Without its `funnel` mark the exact checker gets it, and its steps carry no
    // certificates.
    json.as_object_mut().unwrap().remove("funnel");
    std::fs::write(&moved, json.to_string()).unwrap();
    let err = twopalm_fails(
        &["verify", &moved.display().to_string(), "--trials", "1"],
        1,
    );
    assert!(err.contains("steps"), "{err}");
}

#[test]
fn bad_funnel_options_are_refused() {
    let err = twopalm_fails(&["funnel", "fixtures/figure4.json", "--corner-deg", "0"], 1);
    assert!(err.contains("corner_deg"), "{err}");
    let err = twopalm_fails(&["funnel", "fixtures/figure4.json", "--turn-deg", "NaN"], 1);
    assert!(err.contains("turn_deg"), "{err}");
    let err = twopalm_fails(
        &["funnel", "fixtures/figure4.json", "--wall-gap-mm", "-1"],
        1,
    );
    assert!(err.contains("wall_gap_mm"), "{err}");
    let err = twopalm_fails(
        &["funnel", "fixtures/figure4.json", "--turn-rate-deg-s", "-5"],
        1,
    );
    assert!(err.contains("turn_rate_deg_s"), "{err}");
    let err = twopalm_fails(&["funnel", "fixtures/figure4.json", "--side", "up"], 2);
    assert!(err.contains("--side"), "{err}");
    let err = twopalm_fails(&["funnel", "fixtures/figure4.json", "--pivot", "wrist"], 2);
    assert!(err.contains("--pivot"), "{err}");
    let err = twopalm_fails(&["funnel", "fixtures/no-such-task.json"], 1);
    assert!(err.contains("no-such-task.json"), "{err}");
}

#[test]
fn a_corner_that_leaves_no_cradle_says_so() {
    // The Figure 3 block in Figure 4's corner: no frictionless cradle turns palm 1 onto its
    // goal edge from where the tumble leaves it.
    let err = twopalm_fails(
        &[
            "funnel",
            "fixtures/figure3.json",
            "--side",
            "right",
            "--corner-deg",
            "60",
            "-o",
            "/dev/null",
        ],
        1,
    );
    assert!(err.contains("no frictionless cradle"), "{err}");
}
