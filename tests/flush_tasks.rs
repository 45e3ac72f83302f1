//! `twopalm plan`, as a user types it, on parts with edges of irrational length
//! (fixtures/flush): each starts resting on such an edge, where the part's orientation has an
//! irrational tan-half. The planner takes them all: a plan whose configurations include the
//! exact flush on the irrational edge and which the independent checker passes, or a "no plan"
//! that names the mechanics, never "unsupported".

mod common;

use common::{error_line, scratch, twopalm, twopalm_fails};

/// The configurations' exact angles in a plan file with an irrational tan-half: the `root k
/// of P(t)` texts, where `P` is a quadratic `a·t² + b·t − a` (a flush angle).
fn irrational_angles(plan: &serde_json::Value) -> Vec<String> {
    let mut out = Vec::new();
    for step in plan["steps"].as_array().unwrap() {
        for end in ["start", "end"] {
            let Some(c) = step[end].as_object() else {
                continue;
            };
            for a in ["theta", "phi1", "phi2"] {
                let t = c[a]["tan_half"].as_str().unwrap();
                if t.starts_with("root ") {
                    out.push(t.to_string());
                }
            }
        }
    }
    out
}

fn plans(task: &str) -> serde_json::Value {
    let dir = scratch("flush_tasks", task);
    let path = dir.join(format!("{task}.plan.json"));
    let path = path.to_str().unwrap();
    twopalm(&["plan", &format!("fixtures/flush/{task}.json"), "-o", path]);
    let out = twopalm(&["check", path]);
    assert!(out.contains("steps checked"), "{out}");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_octagon_and_the_trapezoid_plan_from_their_irrational_edges() {
    for task in ["octagon", "trapezoid"] {
        let plan = plans(task);
        let irrational = irrational_angles(&plan);
        // The TILT ends with the part flush on palm 1 along its start edge: θ is the resting
        // orientation turned by the tilt, a root of a quadratic.
        let tilt_end = plan["steps"][0]["end"]["theta"]["tan_half"]
            .as_str()
            .unwrap();
        assert!(tilt_end.starts_with("root "), "{task}: {tilt_end}");
        assert!(
            irrational
                .iter()
                .all(|t| t.contains("t^2 ") && !t.contains("t^3")),
            "{task}: {irrational:?}"
        );
        println!(
            "{task}: {} irrational angles, the first {}",
            irrational.len(),
            irrational[0]
        );
    }
}

#[test]
fn the_right_triangle_gets_a_mechanical_no_plan_not_unsupported() {
    let err = twopalm_fails(
        &[
            "plan",
            "fixtures/flush/right_triangle.json",
            "-o",
            "/dev/null",
        ],
        3,
    );
    let line = error_line(&err).unwrap();
    assert!(!line.contains("unsupported"), "{line}");
    // The search ran from the catch on the hypotenuse: it certified motions there.
    assert!(line.contains("motions certified"), "{line}");
    assert!(!line.contains(" 0 motions certified"), "{line}");
}

/// A generated part (`twopalm generate --count 1000 --seed 7`, line 543) whose certified plan
/// turns the part with palm 1 flush on an edge of irrational length (a ROTATE between palms,
/// one at an angle of irrational tan-half), then regrips from there: the search certifies
/// motions whose fixed coordinates are irrational, and the independent checker passes them.
#[test]
fn motions_from_a_palm_flush_on_an_irrational_edge_are_certified_and_checked() {
    let task = r#"{"name": "gen-7-543", "part": {"vertices_mm": [[0, 31], [-5, 30], [-17, 0], [17, 0], [17, 4], [16, 10], [15, 15]]}, "friction": {"palm1": 0.65, "palm2": 0.57}, "start_edge": 2, "goal_edge": 0}"#;
    let dir = scratch("flush_tasks", "gen-7-543");
    let task_path = common::plan_file(&dir, "task.json", task);
    let path = dir.join("p.plan.json");
    let path = path.to_str().unwrap();
    twopalm(&[
        "plan",
        &task_path,
        "--strategy",
        "search",
        "--simulate",
        "none",
        "-o",
        path,
    ]);
    let out = twopalm(&["check", path]);
    assert!(out.contains("steps checked"), "{out}");
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let moves_from_a_flush = plan["steps"].as_array().unwrap().iter().any(|s| {
        matches!(s["kind"].as_str(), Some("ROTATE" | "REGRIP"))
            && ["phi1", "phi2"].iter().any(|a| {
                s["start"][a]["tan_half"]
                    .as_str()
                    .is_some_and(|t| t.starts_with("root "))
            })
    });
    assert!(
        moves_from_a_flush,
        "no certified motion starts at an irrational palm angle"
    );
}
