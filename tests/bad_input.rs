//! The bad-input suite: every malformed or hostile task and plan file we could think of. Each
//! is refused with exit 1 (bad input, as every command documents) and a message on stderr that
//! names the field first and gives the reason, never a panic.
//!
//! - Task files are in tests/bad_input/tasks/, one per case, listed in [`TASKS`] with the field
//!   and reason expected. Every command that reads a task file runs on every one of them:
//!   `check`, `plan`, `classify`, `decompose` and `events`.
//! - Plan files are made here by editing a plan the planner writes in this run (a committed
//!   plan would go stale whenever the planner changes), and each runs through `verify`, which
//!   re-checks a plan against its task before executing it.

mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::{error_line, twopalm_fails};
use serde_json::{json, Value};
use twopalm::plan::PlanFile;

/// Each bad task file (tests/bad_input/tasks/NAME.json), the field its error names first, and
/// the reason the error gives. `a|b` accepts either reason, for a file that commands reading
/// it differently (as a task, or first as any JSON) refuse for different reasons.
const TASKS: &[(&str, &str, &str)] = &[
    // Every validation rule of the task format (src/task).
    (
        "two_vertices",
        "part.vertices_mm",
        "at least 3 vertices, got 2",
    ),
    (
        "no_vertices",
        "part.vertices_mm",
        "at least 3 vertices, got 0",
    ),
    (
        "coordinate_too_big",
        "part.vertices_mm[1]",
        "exceeds the bound of 100000 mm",
    ),
    ("repeated_vertex", "part.vertices_mm[2]", "repeats vertex 1"),
    (
        "repeated_first_last",
        "part.vertices_mm[0]",
        "repeats vertex 4",
    ),
    (
        "collinear_vertex",
        "part.vertices_mm[1]",
        "collinear with its neighbours",
    ),
    (
        "all_collinear",
        "part.vertices_mm[0]",
        "collinear with its neighbours",
    ),
    (
        "clockwise",
        "part.vertices_mm",
        "clockwise; list them counter-clockwise",
    ),
    ("not_convex", "part.vertices_mm[2]", "not convex"),
    ("pentagram", "part.vertices_mm", "winds 2 times"),
    (
        "self_overlapping_square",
        "part.vertices_mm",
        "winds 2 times",
    ),
    ("com_too_big", "part.center_of_mass_mm", "exceeds the bound"),
    ("com_outside", "part.center_of_mass_mm", "strictly inside"),
    ("com_on_edge", "part.center_of_mass_mm", "strictly inside"),
    ("com_at_vertex", "part.center_of_mass_mm", "strictly inside"),
    ("inertia_zero", "part.inertia_mm2", "must be positive"),
    ("inertia_negative", "part.inertia_mm2", "must be positive"),
    ("friction_zero", "friction.palm1", "must be positive"),
    ("friction_negative", "friction.palm2", "must be positive"),
    (
        "friction_negative_zero",
        "friction.palm2",
        "must be positive",
    ),
    ("friction_absurd", "friction.palm2", "absurd: at most 10"),
    (
        "palm_length_zero",
        "palm_length_mm.palm1",
        "must be positive",
    ),
    (
        "palm_length_huge",
        "palm_length_mm.palm2",
        "at most 100000 mm",
    ),
    (
        "start_edge_missing_edge",
        "start_edge",
        "edge 5 does not exist",
    ),
    (
        "goal_edge_missing_edge",
        "goal_edge",
        "edge 7 does not exist",
    ),
    ("start_edge_unstable", "start_edge", "edge 4 is unstable"),
    ("goal_edge_unstable", "goal_edge", "edge 4 is unstable"),
    ("goal_edge_balanced", "goal_edge", "edge 1 is balanced"),
    ("start_is_goal", "goal_edge", "equals start_edge"),
    (
        "tilt_margin_too_big",
        "margins.tilt_deg",
        "between 0 and 45",
    ),
    ("tilt_margin_zero", "margins.tilt_deg", "between 0 and 45"),
    (
        "boundary_margin_negative",
        "margins.boundary_deg",
        "at least 0 and below 10",
    ),
    (
        "boundary_margin_too_big",
        "margins.boundary_deg",
        "at least 0 and below 10",
    ),
    (
        "friction_factor_below_one",
        "margins.friction_factor",
        "between 1 and 2",
    ),
    (
        "friction_factor_too_big",
        "margins.friction_factor",
        "between 1 and 2",
    ),
    // The table a part may start on.
    ("table_mu_zero", "table.mu", "must be positive"),
    ("table_mu_absurd", "table.mu", "absurd: at most 10"),
    ("table_x_negative", "table.x_mm", "between 0 and"),
    (
        "table_unknown_field",
        "table.height_mm",
        "unknown field `height_mm`",
    ),
    ("table_missing_mu", "table", "missing field `mu`"),
    (
        "table_array",
        "table",
        "invalid type: sequence, expected an object",
    ),
    // Unknown, missing and repeated fields.
    ("unknown_top_field", "gravity", "unknown field `gravity`"),
    (
        "unknown_part_field",
        "part.colour",
        "unknown field `colour`",
    ),
    (
        "unknown_friction_field",
        "friction.palm3",
        "unknown field `palm3`",
    ),
    (
        "unknown_margins_field",
        "margins.tilt",
        "unknown field `tilt`",
    ),
    ("missing_part", "(document)", "missing field `part`"),
    ("missing_vertices", "part", "missing field `vertices_mm`"),
    ("missing_palm2", "friction", "missing field `palm2`"),
    (
        "missing_goal_edge",
        "(document)",
        "missing field `goal_edge`",
    ),
    ("duplicate_field", "(document)", "duplicate field `part`"),
    // Found by the task_file fuzz target: the empty key once gave an error naming no field.
    ("empty_key", "\"\"", "unknown field ``"),
    ("empty_nested_key", "part.\"\"", "unknown field ``"),
    // Malformed JSON.
    ("truncated", "(document)", "is the file truncated?"),
    (
        "truncated_in_number",
        "friction.?",
        "is the file truncated?",
    ),
    ("empty", "(document)", "is the file truncated?"),
    ("whitespace_only", "(document)", "is the file truncated?"),
    ("unquoted_key", "(document)", "key must be a string"),
    ("trailing_garbage", "(document)", "trailing characters"),
    ("trailing_comma", "(document)", "trailing comma"),
    ("not_utf8", "cannot read", "did not contain valid UTF-8"),
    (
        "deeply_nested",
        "name",
        "invalid type: sequence, expected a string|recursion limit exceeded",
    ),
    (
        "top_level_array",
        "(document)",
        "invalid type: sequence, expected an object",
    ),
    (
        "top_level_number",
        "(document)",
        "invalid type: integer `42`",
    ),
    ("top_level_null", "(document)", "invalid type: null"),
    // Wrong types.
    (
        "friction_string",
        "friction.palm1",
        "expected a JSON number",
    ),
    ("friction_bool", "friction.palm1", "invalid type: boolean"),
    ("friction_null", "friction.palm1", "invalid type: null"),
    ("vertices_object", "part.vertices_mm", "invalid type: map"),
    (
        "vertex_triple",
        "part.vertices_mm[0]",
        "two numbers, but more were given",
    ),
    (
        "vertex_single",
        "part.vertices_mm[0]",
        "two numbers, but 1 were given",
    ),
    (
        "vertex_number",
        "part.vertices_mm[0]",
        "invalid type: integer",
    ),
    (
        "vertex_strings",
        "part.vertices_mm[0][0]",
        "expected a JSON number",
    ),
    (
        "edge_float",
        "start_edge",
        "invalid type: floating point `0.5`",
    ),
    ("edge_negative", "goal_edge", "invalid value: integer `-1`"),
    ("edge_string", "goal_edge", "invalid type: string"),
    (
        "part_array",
        "part",
        "invalid type: sequence, expected an object",
    ),
    ("name_number", "name", "invalid type: integer"),
    (
        "margins_array",
        "margins",
        "invalid type: sequence, expected an object",
    ),
    // Huge and tiny numbers.
    ("coordinate_1e300", "part.vertices_mm[1][0]", "out of range"),
    (
        "coordinate_10_300_integer",
        "part.vertices_mm[1]",
        "exceeds the bound",
    ),
    ("friction_10_300_integer", "friction.palm2", "absurd"),
    ("edge_10_300_integer", "goal_edge", "expected usize"),
    ("friction_1e-300", "friction.palm1", "out of range"),
    (
        "coordinate_1e-300",
        "part.vertices_mm[1][1]",
        "out of range",
    ),
    ("long_exponent", "friction.palm1", "malformed exponent"),
    ("many_decimals", "friction.palm1", "out of range"),
    (
        "many_digits_integer",
        "part.vertices_mm[1]",
        "a number of 10000 digits",
    ),
    ("inertia_1e31", "part.inertia_mm2", "out of range"),
    // NaN and infinities.
    (
        "nan_string",
        "friction.palm1",
        "invalid type: string \"NaN\"",
    ),
    ("nan_bare", "friction.palm1", "expected value"),
    ("infinity_bare", "friction.palm1", "expected value"),
    (
        "infinity_string",
        "part.vertices_mm[1][0]",
        "invalid type: string \"inf\"",
    ),
    (
        "negative_infinity",
        "part.vertices_mm[1][0]",
        "invalid number",
    ),
];

/// Each bad scene file (tests/bad_input/scenes/NAME.json; only `classify` reads scenes), the
/// field its error names first, and the reason.
const SCENES: &[(&str, &str, &str)] = &[
    ("no_surfaces", "surfaces", "one or two surfaces, got 0"),
    ("three_surfaces", "surfaces", "one or two surfaces, got 3"),
    (
        "table_with_angle",
        "surfaces[0].phi_deg",
        "a table is horizontal",
    ),
    ("palm_without_angle", "surfaces[1].phi_deg", "a palm needs"),
    (
        "unknown_support",
        "surfaces[0].support",
        "unknown variant `floor`",
    ),
    (
        "bad_sliding",
        "surfaces[1].sliding",
        "unknown variant `sideways`",
    ),
    ("mu_negative", "surfaces[1].mu", "must be positive"),
    ("theta_huge", "theta_deg", "1e30° is beyond ±3600°"),
    ("theta_nan", "theta_deg", "invalid type: string \"NaN\""),
    ("part_clockwise", "part.vertices_mm", "clockwise"),
    ("truncated", "description", "is the file truncated?"),
    ("surfaces_object", "surfaces", "invalid type: map"),
    // serde would take a struct from an array of its field values; a scene never means that.
    (
        "surface_array",
        "surfaces[0]",
        "invalid type: sequence, expected an object",
    ),
    (
        "part_array",
        "part",
        "invalid type: sequence, expected an object",
    ),
];

/// The files of a folder under tests/bad_input, checked against a table's names so that none
/// is skipped unnoticed.
fn listed_files(folder: &str, table: &[(&str, &str, &str)]) -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/bad_input")
        .join(folder);
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut listed: Vec<String> = table.iter().map(|(n, ..)| format!("{n}.json")).collect();
    listed.sort();
    assert_eq!(
        files, listed,
        "tests/bad_input/{folder} and its table differ"
    );
    dir
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("bad_input")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs a command expecting exit 1 and an error line that names `field` first and gives one
/// of the `|`-separated `reasons`.
fn assert_refused(args: &[&str], field: &str, reasons: &str) {
    let err = twopalm_fails(args, 1);
    let line = error_line(&err).unwrap();
    assert!(
        line.starts_with(&format!("error: {field}")),
        "twopalm {args:?}: expected the error to name `{field}` first: {err}"
    );
    assert!(
        reasons.split('|').any(|r| line.contains(r)),
        "twopalm {args:?}: expected `{reasons}` in: {err}"
    );
}

/// Every command that reads a task file, with what else it needs.
fn task_commands(task: &str, out: &Path) -> Vec<Vec<String>> {
    let out = |f: &str| out.join(f).display().to_string();
    [
        vec!["check", task],
        vec!["events", task],
        vec!["decompose", task, "--theta", "0"],
        vec![
            "classify", task, "--theta", "0", "--phi1", "90", "--phi2", "180",
        ],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .chain([vec![
        "plan".into(),
        task.into(),
        "--simulate".into(),
        "none".into(),
        "-o".into(),
        out("plan.json"),
        "--svg".into(),
        out("filmstrip.svg"),
    ]])
    .collect()
}

fn refused_by_every_command(task: &Path, field: &str, reasons: &str) {
    let out = scratch("task_outputs");
    for args in task_commands(task.to_str().unwrap(), &out) {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_refused(&args, field, reasons);
    }
    assert!(!out.join("plan.json").exists(), "a bad task was planned");
}

#[test]
fn every_bad_task_file_is_refused_by_every_command() {
    let dir = listed_files("tasks", TASKS);
    for (name, field, reasons) in TASKS {
        refused_by_every_command(&dir.join(format!("{name}.json")), field, reasons);
    }
}

#[test]
fn every_bad_scene_file_is_refused() {
    let dir = listed_files("scenes", SCENES);
    for (name, field, reasons) in SCENES {
        let path = dir.join(format!("{name}.json"));
        assert_refused(&["classify", path.to_str().unwrap()], field, reasons);
    }
}

#[test]
fn angles_beyond_ten_turns_are_refused() {
    for flag in ["--theta", "--phi1", "--phi2"] {
        let mut args = vec![
            "classify",
            "fixtures/figure4.json",
            "--theta",
            "0",
            "--phi1",
            "90",
            "--phi2",
            "180",
        ];
        let at = args.iter().position(|a| *a == flag).unwrap();
        args[at + 1] = "1e30";
        let err = twopalm_fails(&args, 2);
        assert!(err.contains("`1e30` is beyond ±3600°"), "{err}");
    }
}

#[test]
fn a_missing_task_file_is_refused_by_every_command() {
    refused_by_every_command(
        Path::new("/nonexistent/task.json"),
        "cannot read /nonexistent/task.json",
        "No such file",
    );
}

#[test]
fn ten_to_the_five_vertices_are_refused_by_the_size_bound_not_by_a_hang() {
    let n = 100_000;
    let vertices: Vec<String> = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            format!("[{:.6}, {:.6}]", 1000.0 * a.cos(), 1000.0 * a.sin())
        })
        .collect();
    let text = format!(
        r#"{{"part": {{"vertices_mm": [{}]}}, "friction": {{"palm1": 0.5, "palm2": 0.5}}, "start_edge": 0, "goal_edge": 1}}"#,
        vertices.join(", ")
    );
    let path = scratch("many_vertices").join("task.json");
    std::fs::write(&path, text).unwrap();
    refused_by_every_command(
        &path,
        "part.vertices_mm",
        "at most 1000 vertices are accepted, got 100000",
    );
}

#[test]
fn the_unedited_task_is_accepted() {
    // The edits above, not the base task, are what the commands refuse.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/figure4.json");
    common::twopalm(&["check", path.to_str().unwrap()]);
}

/// A plan the planner writes in this run, for the Figure 3 block, as JSON. The search alone
/// (no simulation) keeps it quick.
fn good_plan() -> &'static Value {
    static PLAN: OnceLock<Value> = OnceLock::new();
    PLAN.get_or_init(|| {
        let dir = scratch("good_plan");
        let out = dir.join("figure3.json").display().to_string();
        let svg = dir.join("figure3.svg").display().to_string();
        common::twopalm(&[
            "plan",
            "fixtures/figure3.json",
            "--simulate",
            "none",
            "-o",
            &out,
            "--svg",
            &svg,
        ]);
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap()
    })
}

/// Writes plan JSON text to a file and returns its path.
fn write_plan(name: &str, text: &str) -> String {
    let path = scratch("plans").join(format!("{name}.json"));
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// The index of the first step of `kind` (with a certificate that has cuts, when `cuts`).
fn first_step(plan: &Value, kind: &str, cuts: bool) -> usize {
    plan["steps"]
        .as_array()
        .unwrap()
        .iter()
        .position(|s| {
            s["kind"] == kind && (!cuts || !s["certificate"]["cuts"].as_array().unwrap().is_empty())
        })
        .unwrap_or_else(|| panic!("the plan has no {kind} step to edit"))
}

/// Edits the good plan and expects every command that executes or compiles a plan file
/// (`verify`, `zebra`, `animate`) to refuse it naming `field` with one of `reasons`.
fn bad_plan(name: &str, edit: impl Fn(&mut Value), field: &str, reasons: &str) {
    let mut plan = good_plan().clone();
    edit(&mut plan);
    let path = write_plan(name, &plan.to_string());
    for command in [
        &["verify", &path, "--trials", "1"][..],
        &["zebra", &path, "-o", "/dev/null"],
        &["animate", &path, "-o", "/dev/null"],
    ] {
        assert_refused(command, field, reasons);
    }
}

#[test]
fn the_unedited_plan_passes_its_check() {
    // The edits below, not the plan, are what `verify` refuses. (Executing the plan is
    // tests/sim_plans.rs's business.)
    let text = good_plan().to_string();
    let (task, plan) = PlanFile::from_json(&text).unwrap().check().unwrap();
    assert_eq!(task.name, "figure3");
    assert!(plan.steps.len() > 3);
}

#[test]
fn plans_edited_to_break_a_certificate_are_refused() {
    let plan = good_plan();
    let k = first_step(plan, "ROTATE", true);
    bad_plan(
        "certificate_label",
        |v| {
            let l = &mut v["steps"][k]["certificate"]["pieces"][0]["label"];
            *l = if l == "f" { "e" } else { "f" }.into();
        },
        &format!("steps[{k}].certificate"),
        "is not the ROTATE's certificate",
    );
    bad_plan(
        "certificate_cut_removed",
        |v| {
            v["steps"][k]["certificate"]["cuts"]
                .as_array_mut()
                .unwrap()
                .pop();
        },
        &format!("steps[{k}].certificate"),
        "is not the ROTATE's certificate",
    );
    bad_plan(
        "certificate_removed",
        |v| v["steps"][k]["certificate"] = Value::Null,
        &format!("steps[{k}].certificate"),
        "is not the ROTATE's certificate",
    );
    bad_plan(
        "ccw_flipped",
        |v| {
            let ccw = v["steps"][k]["ccw"].as_bool().unwrap();
            v["steps"][k]["ccw"] = (!ccw).into();
        },
        &format!("steps[{k}]"),
        "is not the ROTATE's certificate|cannot be certified",
    );
    let r = first_step(plan, "REGRIP", false);
    bad_plan(
        "regrip_end_moved",
        |v| {
            // The palm that does not turn cannot end elsewhere.
            let still = if v["steps"][r]["palm"] == 1 {
                "phi2"
            } else {
                "phi1"
            };
            v["steps"][r]["end"][still]["tan_half"] = "1/7".into();
        },
        &format!("steps[{r}].end"),
        "is not where the REGRIP from `start` ends",
    );
    bad_plan(
        "chain_broken",
        |v| {
            // The step before takes over the removed step's samples, so the trajectory indices
            // stay consistent and only the chain of configurations is broken.
            let end = v["steps"][k]["trajectory_end"].clone();
            v["steps"].as_array_mut().unwrap().remove(k);
            v["steps"][k - 1]["trajectory_end"] = end;
        },
        &format!("steps[{k}]"),
        "does not start where the last step ended",
    );
    bad_plan(
        "kind_unknown",
        |v| v["steps"][k]["kind"] = "JUMP".into(),
        &format!("steps[{k}].kind"),
        "\"JUMP\" is not a step kind",
    );
    bad_plan(
        "palm_unknown",
        |v| v["steps"][r]["palm"] = 7.into(),
        &format!("steps[{r}].palm"),
        "is not a palm a REGRIP step can have",
    );
    bad_plan(
        "release_pivot_forged",
        |v| {
            let k = first_step(v, "RELEASE", false);
            v["steps"][k]["pivot"] = 2.into();
        },
        "steps[",
        "does not hold for its task",
    );
    bad_plan(
        "trajectory_moved",
        |v| {
            let x = v["trajectory"][5]["part"]["x_mm"].as_f64().unwrap();
            v["trajectory"][5]["part"]["x_mm"] = (x + 1.0).into();
        },
        "trajectory[5]",
        "is not where the plan puts the palms and the part",
    );
    bad_plan(
        "frame_moved",
        |v| {
            let x = v["frames"][1]["sample"]["palm1"]["x_mm"].as_f64().unwrap();
            v["frames"][1]["sample"]["palm1"]["x_mm"] = (x - 0.5).into();
        },
        "frames",
        "are not the plan's frames",
    );
    bad_plan(
        "catch_gap_changed",
        |v| v["catch_gap_mm"] = 7.0.into(),
        // The TILT's slide is longer: it has more samples.
        "steps[0]",
        "is not the step its exact data gives",
    );
    bad_plan(
        "catch_gap_negative",
        |v| v["catch_gap_mm"] = (-5.0).into(),
        "catch_gap_mm",
        "not a distance",
    );
}

#[test]
fn plans_with_hostile_exact_numbers_are_refused() {
    let k = first_step(good_plan(), "ROTATE", false);
    let field = format!("steps[{k}].end.theta.tan_half");
    for (name, text, reason) in [
        (
            "zero_denominator",
            "1/0".to_string(),
            "is not an exact number",
        ),
        (
            // √2 is a tan-half, but of an angle of irrational tangent: no flush angle.
            "algebraic",
            "root 1 of t^2 - 2".into(),
            "names an angle of irrational tangent",
        ),
        ("decimal", "0.5".into(), "is not an exact number"),
        (
            "huge",
            format!("1{}", "0".repeat(300)),
            "more than 512 bits",
        ),
        (
            "huge_denominator",
            format!("1/3{}", "0".repeat(300)),
            "more than 512 bits",
        ),
    ] {
        bad_plan(
            name,
            |v| v["steps"][k]["end"]["theta"]["tan_half"] = text.clone().into(),
            &field,
            reason,
        );
    }
    bad_plan(
        "vertex_huge",
        |v| v["task"]["vertices_mm"][1][0] = format!("1{}", "0".repeat(300)).into(),
        "task.vertices_mm[1][0]",
        "more than 512 bits",
    );
}

/// Why a plan is refused for another task than its own: where the first step that no longer
/// holds is found first.
const ANOTHER_TASK: &str = "certificate: is not the|cannot be certified|does not hold for its task";

#[test]
fn plans_for_another_task_are_refused() {
    bad_plan(
        "other_friction",
        |v| v["task"]["friction"][0] = "3/10".into(),
        "steps[",
        ANOTHER_TASK,
    );
    bad_plan(
        "other_part",
        |v| v["task"]["vertices_mm"][1][0] = "84".into(),
        "steps[",
        ANOTHER_TASK,
    );
    bad_plan(
        "forged_margins",
        |v| {
            v["task"]["margins"] =
                json!({ "tilt_deg": "3", "boundary_deg": "0", "friction_factor": "2" })
        },
        "steps[",
        ANOTHER_TASK,
    );
    bad_plan(
        "figure4_task",
        |v| {
            v["task"] = json!({
                "name": "figure4",
                "vertices_mm": [["0", "0"], ["51", "0"], ["57", "18"], ["33", "27"], ["-8", "7"]],
                "center_of_mass_mm": ["65123/2310", "24749/2310"],
                "friction": ["89/200", "277/500"],
                "palm_length_mm": ["100", "100"],
                "start_edge": 0,
                "goal_edge": 2
            })
        },
        "steps[",
        ANOTHER_TASK,
    );
    bad_plan(
        "task_start_is_goal",
        |v| v["task"]["goal_edge"] = v["task"]["start_edge"].clone(),
        "task.goal_edge",
        "equals start_edge",
    );
    bad_plan(
        "task_friction_absurd",
        |v| v["task"]["friction"][1] = "11".into(),
        "task.friction[1]",
        "absurd",
    );
    bad_plan(
        "task_not_convex",
        |v| v["task"]["vertices_mm"][1] = json!(["40", "30"]),
        "task.vertices_mm[1]",
        "not convex",
    );
    // A hand-made trajectory that no planner certified is refused unless asked for.
    let path = write_plan("hand_made", &common::block_plan(0.0).to_string());
    for command in ["verify", "zebra", "animate"] {
        assert_refused(&[command, &path], "task.goal_edge", "equals start_edge");
    }
}

#[test]
fn malformed_plan_files_are_refused() {
    let text = good_plan().to_string();
    for (name, text, field, reason) in [
        (
            "truncated",
            text[..text.len() / 2].to_string(),
            "",
            "is the file truncated?",
        ),
        (
            "empty",
            String::new(),
            "(document)",
            "is the file truncated?",
        ),
        (
            "trailing",
            format!("{text} ]"),
            "(document)",
            "trailing characters",
        ),
        (
            "array",
            "[]".into(),
            "(document)",
            "invalid type: sequence, expected an object",
        ),
        (
            "object",
            "{}".into(),
            "(document)",
            "missing field `format`",
        ),
    ] {
        let path = write_plan(name, &text);
        assert_refused(&["verify", &path, "--trials", "1"], field, reason);
    }
    bad_plan(
        "nan_string",
        |v| v["trajectory"][3]["t_s"] = "NaN".into(),
        "trajectory[3].t_s",
        "invalid type: string \"NaN\"",
    );
    bad_plan(
        "pose_1e300",
        |v| v["trajectory"][2]["palm1"]["y_mm"] = 1e300.into(),
        "trajectory[2].palm1",
        "beyond 1 km",
    );
    // serde would take a struct from an array of its field values in order; a plan file
    // never means that, so every nested object must be an object.
    let as_array = |v: &mut Value| {
        let fields: Vec<Value> = v.as_object().unwrap().values().cloned().collect();
        *v = Value::Array(fields);
    };
    let rotate = first_step(good_plan(), "ROTATE", true);
    for (name, path, field) in [
        ("task_array", vec!["task"], "task".to_string()),
        (
            "end_array",
            vec!["steps", "R", "end"],
            format!("steps[{rotate}].end"),
        ),
        (
            "angle_array",
            vec!["steps", "R", "end", "theta"],
            format!("steps[{rotate}].end.theta"),
        ),
        (
            "certificate_array",
            vec!["steps", "R", "certificate"],
            format!("steps[{rotate}].certificate"),
        ),
        (
            "piece_array",
            vec!["steps", "R", "certificate", "pieces", "0"],
            format!("steps[{rotate}].certificate.pieces[0]"),
        ),
        (
            "sample_array",
            vec!["trajectory", "2"],
            "trajectory[2]".to_string(),
        ),
        (
            "part_pose_array",
            vec!["trajectory", "2", "part"],
            "trajectory[2].part".to_string(),
        ),
        ("frame_array", vec!["frames", "1"], "frames[1]".to_string()),
    ] {
        bad_plan(
            name,
            |v| {
                let mut at = v;
                for key in &path {
                    at = match *key {
                        "R" => &mut at[rotate],
                        k => match k.parse::<usize>() {
                            Ok(i) => &mut at[i],
                            Err(_) => &mut at[k],
                        },
                    };
                }
                as_array(at);
            },
            &field,
            "invalid type: sequence, expected an object",
        );
    }
    bad_plan(
        "steps_map",
        |v| v["steps"] = json!({}),
        "steps",
        "invalid type: map",
    );
    bad_plan(
        "format",
        |v| v["format"] = "twopalm-plan/9".into(),
        "format",
        "this program reads",
    );
}
