//! Every kind of bad task file gets a clear error naming the field and the reason, and a non-zero
//! exit from `twopalm check`, never a panic.

mod common;

use std::path::PathBuf;

/// A valid task (the Figure 4 pentagon) as text, for edits.
const GOOD: &str = r#"{
  "part": { "vertices_mm": [[0, 0], [51, 0], [57, 18], [33, 27], [-8, 7]] },
  "friction": { "palm1": 0.445, "palm2": 0.554 },
  "start_edge": 0,
  "goal_edge": 2
}"#;

fn write_task(name: &str, text: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("task_errors");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `twopalm check` on `text` and returns stderr, asserting a clean non-zero exit.
fn check_fails(name: &str, text: &str) -> String {
    let path = write_task(name, text);
    common::twopalm_fails(&["check", path.to_str().unwrap()], 1)
}

fn assert_error(name: &str, text: &str, field: &str, reason: &str) {
    let err = check_fails(name, text);
    // The field comes first, so a reason that merely mentions it cannot pass for it.
    assert!(
        err.starts_with(&format!("error: {field}")),
        "{name}: expected the error to name `{field}` first: {err}"
    );
    assert!(
        err.contains(reason),
        "{name}: expected `{reason}` in: {err}"
    );
}

fn with_vertices(v: &str) -> String {
    GOOD.replace("[[0, 0], [51, 0], [57, 18], [33, 27], [-8, 7]]", v)
}

#[test]
fn the_good_task_passes() {
    let path = write_task("good", GOOD);
    common::twopalm(&["check", path.to_str().unwrap()]);
}

#[test]
fn not_convex() {
    let t = with_vertices("[[0, 0], [10, 0], [5, 2], [10, 10], [0, 10]]");
    assert_error("not_convex", &t, "part.vertices_mm[2]", "not convex");
}

#[test]
fn clockwise() {
    let t = with_vertices("[[0, 0], [0, 10], [10, 10], [10, 0]]");
    assert_error(
        "clockwise",
        &t,
        "part.vertices_mm",
        "clockwise; list them counter-clockwise",
    );
}

#[test]
fn repeated_vertex() {
    let t = with_vertices("[[0, 0], [10, 0], [10, 0], [10, 10], [0, 10]]");
    assert_error("repeated", &t, "part.vertices_mm[2]", "repeats vertex 1");
}

#[test]
fn collinear_vertex() {
    let t = with_vertices("[[0, 0], [5, 0], [10, 0], [10, 10], [0, 10]]");
    assert_error(
        "collinear",
        &t,
        "part.vertices_mm[1]",
        "collinear with its neighbours",
    );
}

#[test]
fn winds_twice() {
    // A pentagram turns left at every vertex but goes round twice.
    let t = with_vertices("[[10, 0], [3, 9], [-8, 6], [-8, -6], [3, -9]]").replace(
        "[[10, 0], [3, 9], [-8, 6], [-8, -6], [3, -9]]",
        "[[100, 0], [-81, 59], [31, -95], [31, 95], [-81, -59]]",
    );
    assert_error("pentagram", &t, "part.vertices_mm", "winds 2 times");
}

#[test]
fn fewer_than_three_vertices() {
    let t = with_vertices("[[0, 0], [10, 0]]");
    assert_error(
        "two_vertices",
        &t,
        "part.vertices_mm",
        "at least 3 vertices, got 2",
    );
}

#[test]
fn centre_of_mass_outside() {
    let t = GOOD.replace(
        r#""vertices_mm": [[0, 0], [51, 0], [57, 18], [33, 27], [-8, 7]] }"#,
        r#""vertices_mm": [[0, 0], [51, 0], [57, 18], [33, 27], [-8, 7]], "center_of_mass_mm": [60, 0] }"#,
    );
    assert_error(
        "com_outside",
        &t,
        "part.center_of_mass_mm",
        "strictly inside",
    );
}

#[test]
fn centre_of_mass_on_the_boundary() {
    let t = GOOD.replace(
        r#""vertices_mm": [[0, 0], [51, 0], [57, 18], [33, 27], [-8, 7]] }"#,
        r#""vertices_mm": [[0, 0], [51, 0], [57, 18], [33, 27], [-8, 7]], "center_of_mass_mm": [20, 0] }"#,
    );
    assert_error(
        "com_on_edge",
        &t,
        "part.center_of_mass_mm",
        "strictly inside",
    );
}

#[test]
fn friction_not_positive() {
    assert_error(
        "mu_zero",
        &GOOD.replace("0.445", "0"),
        "friction.palm1",
        "must be positive",
    );
    assert_error(
        "mu_negative",
        &GOOD.replace("0.554", "-0.5"),
        "friction.palm2",
        "must be positive",
    );
}

#[test]
fn friction_absurd() {
    assert_error(
        "mu_absurd",
        &GOOD.replace("0.554", "11"),
        "friction.palm2",
        "absurd",
    );
}

#[test]
fn unstable_start_edge() {
    let t = GOOD.replace(r#""start_edge": 0"#, r#""start_edge": 4"#);
    assert_error("unstable_start", &t, "start_edge", "edge 4 is unstable");
}

#[test]
fn unstable_goal_edge() {
    let t = GOOD.replace(r#""goal_edge": 2"#, r#""goal_edge": 4"#);
    assert_error("unstable_goal", &t, "goal_edge", "edge 4 is unstable");
}

#[test]
fn start_equals_goal() {
    let t = GOOD.replace(r#""goal_edge": 2"#, r#""goal_edge": 0"#);
    assert_error("start_is_goal", &t, "goal_edge", "equals start_edge");
}

#[test]
fn edge_out_of_range() {
    let t = GOOD.replace(r#""goal_edge": 2"#, r#""goal_edge": 7"#);
    assert_error("edge_range", &t, "goal_edge", "edge 7 does not exist");
    let t = GOOD.replace(r#""goal_edge": 2"#, r#""goal_edge": -1"#);
    assert_error("edge_negative", &t, "goal_edge", "invalid value");
}

#[test]
fn unknown_field() {
    let t = GOOD.replace(r#""start_edge": 0"#, r#""start_edge": 0, "gravity": 9.81"#);
    assert_error("unknown_top", &t, "gravity", "unknown field `gravity`");
    let t = GOOD.replace(r#""palm1": 0.445"#, r#""palm1": 0.445, "palm3": 1"#);
    assert_error(
        "unknown_nested",
        &t,
        "friction.palm3",
        "unknown field `palm3`",
    );
}

#[test]
fn malformed_json() {
    assert_error("truncated", &GOOD[..GOOD.len() / 2], "", "truncated");
    assert_error(
        "garbage",
        "{ part: 1 }",
        "(document)",
        "key must be a string",
    );
    assert_error("empty", "", "(document)", "truncated");
}

#[test]
fn wrong_types() {
    assert_error(
        "mu_string",
        &GOOD.replace("0.445", r#""0.445""#),
        "friction.palm1",
        "expected a JSON number",
    );
    assert_error(
        "vertex_triple",
        &with_vertices("[[0, 0, 1], [10, 0], [0, 10]]"),
        "part.vertices_mm[0]",
        "two numbers, but more were given",
    );
    assert_error(
        "vertex_single",
        &with_vertices("[[0], [10, 0], [0, 10]]"),
        "part.vertices_mm[0]",
        "two numbers, but 1 were given",
    );
    assert_error(
        "edge_float",
        &GOOD.replace(r#""start_edge": 0"#, r#""start_edge": 0.5"#),
        "start_edge",
        "invalid type",
    );
    assert_error(
        "part_array",
        &GOOD
            .replace(r#""part": {"#, r#""part": [{"#)
            .replace("] },", "] }],"),
        "part",
        "invalid type",
    );
}

#[test]
fn huge_numbers() {
    assert_error(
        "huge",
        &with_vertices("[[0, 0], [1e300, 0], [0, 10]]"),
        "part.vertices_mm[1][0]",
        "out of range",
    );
    assert_error(
        "tiny",
        &GOOD.replace("0.445", "1e-300"),
        "friction.palm1",
        "out of range",
    );
    assert_error(
        "long_exponent",
        &GOOD.replace("0.445", "1e99999999999999999999"),
        "friction.palm1",
        "exponent",
    );
    assert_error(
        "big_coordinate",
        &with_vertices("[[0, 0], [1e6, 0], [0, 10]]"),
        "part.vertices_mm[1]",
        "exceeds the bound",
    );
}

#[test]
fn nan_written_as_a_string() {
    assert_error(
        "nan",
        &GOOD.replace("0.445", r#""NaN""#),
        "friction.palm1",
        "invalid type: string \"NaN\"",
    );
    assert_error(
        "nan_bare",
        &GOOD.replace("0.445", "NaN"),
        "friction.palm1",
        "expected value",
    );
}

#[test]
fn too_many_vertices() {
    // 10⁵ vertices on a circle-like convex polygon: rejected by the size bound, not by a hang.
    let n = 100_000;
    let verts: Vec<String> = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            format!("[{:.6}, {:.6}]", 1000.0 * a.cos(), 1000.0 * a.sin())
        })
        .collect();
    let t = with_vertices(&format!("[{}]", verts.join(", ")));
    assert_error(
        "many_vertices",
        &t,
        "part.vertices_mm",
        "at most 1000 vertices",
    );
}

#[test]
fn bad_margins_and_lengths() {
    let t = GOOD.replace(
        r#""goal_edge": 2"#,
        r#""goal_edge": 2, "margins": { "tilt_deg": 50 }"#,
    );
    assert_error("tilt", &t, "margins.tilt_deg", "between 0 and 45");
    let t = GOOD.replace(
        r#""goal_edge": 2"#,
        r#""goal_edge": 2, "palm_length_mm": { "palm1": 0, "palm2": 100 }"#,
    );
    assert_error(
        "palm_length",
        &t,
        "palm_length_mm.palm1",
        "must be positive",
    );
    let t = GOOD.replace(r#""goal_edge": 2"#, r#""goal_edge": 2, "part": 3"#);
    assert_error("duplicate", &t, "(document)", "duplicate field `part`");
}

#[test]
fn missing_file() {
    let err = common::twopalm_fails(&["check", "/nonexistent/task.json"], 1);
    assert!(err.contains("cannot read /nonexistent/task.json"), "{err}");
}
