//! `twopalm plan` from the command line: the built-in Figure 3 task, outputs, and exit codes.

mod common;

use std::process::Command;

fn run(args: &[&str], dir: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Runs `twopalm` in `dir`, asserts that it succeeds (showing its stderr when not), and
/// returns its stdout.
fn succeeds(args: &[&str], dir: &std::path::Path) -> String {
    let out = run(args, dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("twopalm-cli-plan-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn plan_without_a_task_writes_the_figure3_plan_and_filmstrip() {
    let dir = scratch("default");
    let out = run(&["plan"], &dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // By default a funnel comes first, and Figure 3's left corner of 90°, turning at the
    // search's first rate, tumbles the block straight onto its goal edge in both engines,
    // nominally and in all 20 judging runs.
    assert!(
        stdout.starts_with("figure3: a funnel plan of 4 steps"),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "the left corner of 90°, turned 120° at 30°/s tumbles the part from edge 0 onto \
             edge 3 (20 of 20 perturbed runs"
        ),
        "{stdout}"
    );
    assert!(stdout.contains(" 0. TUMBLE"), "{stdout}");
    assert!(
        stdout.contains("ends on the goal edge in both engines' nominal worlds"),
        "{stdout}"
    );
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("figure3.plan.json")).unwrap())
            .unwrap();
    assert_eq!(plan["format"], "twopalm-plan/1");
    assert_eq!(plan["task"]["friction"][0], "287/1000");
    assert_eq!(plan["funnel"]["side"], "left");
    let svg = std::fs::read_to_string(dir.join("figure3.filmstrip.svg")).unwrap();
    assert!(svg.starts_with("<svg"));
    // The viewer beside the plan file, and it says so.
    let html = std::fs::read_to_string(dir.join("figure3.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(stdout.contains("and the viewer figure3.html"), "{stdout}");
    // Piped, stderr has the one line that says what is planned, and no progress display.
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("planning figure3"), "{stderr}");
    // `twopalm check` builds the funnel plan again and says what it cannot decide.
    let check = run(&["check", "figure3.plan.json"], &dir);
    let said = String::from_utf8_lossy(&check.stdout);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    assert!(
        said.contains("a funnel plan of 4 steps, built again from its task and corner"),
        "{said}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_certified_search_is_one_flag_away() {
    let dir = scratch("search");
    let stdout = succeeds(&["plan", "--strategy", "search"], &dir);
    assert!(stdout.starts_with("figure3: a plan of"), "{stdout}");
    assert!(stdout.contains("0. TILT"), "{stdout}");
    // By default the dynamic steps run in the engine: here the six catches tried.
    assert!(
        stdout.contains("[dynamic: confirmed in simulation]"),
        "{stdout}"
    );
    assert!(
        stdout.contains("; 6 steps simulated, 0 rejected)"),
        "{stdout}"
    );
    assert!(stdout.contains("checked: every step holds"), "{stdout}");
    // Then both engines replay it, and the report says what they found: Figure 3's certified
    // plan, palms driven by position, loses the block in Box2D's nominal world.
    assert!(
        stdout.contains(
            "executed: the plan FAILS in the nominal world in Box2D v3 (boxdd): the part fell \
             away from the palms in step 25"
        ),
        "{stdout}"
    );
    assert!(!stdout.contains("in rapier2d-f64:"), "{stdout}");
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("figure3.plan.json")).unwrap())
            .unwrap();
    assert!(plan.get("funnel").is_none_or(serde_json::Value::is_null));
    // A search flag asks for the search too: no funnel is tried.
    let out = run(
        &["plan", "--catch-gap-mm", "5", "--heuristic-weight", "4"],
        &dir,
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.starts_with("figure3: a plan of"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_funnel_that_does_not_execute_is_not_kept() {
    // The Figure 3 block at μ 0.05 on both palms: with `--strategy funnel` the answer is
    // no plan (exit 3), saying why.
    let err = common::twopalm_fails(
        &[
            "plan",
            "tests/no_plan/block_mu005.json",
            "--strategy",
            "funnel",
            "-o",
            "/dev/null",
            "--svg",
            "/dev/null",
        ],
        3,
    );
    let line = common::error_line(&err).unwrap_or_default();
    assert!(line.starts_with("error: no plan: "), "{err}");
    assert!(
        line.contains("perturbed runs") || line.contains("nominal worlds"),
        "{err}"
    );
}

#[test]
fn plan_writes_where_it_is_told() {
    let dir = scratch("paths");
    let fixture = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/figure4.json");
    succeeds(
        // Statics and geometry alone: with its gravity release simulated, the Figure 4 task
        // has no plan today.
        &[
            "plan",
            fixture,
            "--simulate",
            "none",
            "-o",
            "out/p.json",
            "--svg",
            "out/f.svg",
        ],
        &dir,
    );
    assert!(dir.join("out/p.json").is_file());
    assert!(dir.join("out/f.svg").is_file());
    assert!(dir.join("out/p.html").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn no_plan_exits_3_and_says_what_was_explored() {
    // A tiny expansion budget: the search stops and says so (after its progress line). With
    // -v the planner's logs come too.
    let err = common::twopalm_fails(
        &[
            "plan",
            "fixtures/figure3.json",
            "-v",
            "--max-expansions",
            "1",
            "-o",
            "/dev/null",
            "--svg",
            "/dev/null",
        ],
        3,
    );
    assert!(
        err.contains("no plan: the search expanded 1 configurations"),
        "{err}"
    );
    assert!(err.contains("budget ran out"), "{err}");
    assert!(
        err.contains("the TILT's catches are the search's roots"),
        "{err}"
    );
    assert!(err.contains("plan{task=figure3}"), "{err}");
}

#[test]
fn bad_task_and_bad_options_fail_cleanly() {
    let err = common::twopalm_fails(&["plan", "fixtures/missing.json"], 1);
    assert!(err.contains("missing.json"), "{err}");
    let err = common::twopalm_fails(&["plan", "--catch-gap-mm", "-1"], 2);
    assert!(err.contains("--catch-gap-mm"), "{err}");
    let err = common::twopalm_fails(&["plan", "--slice-spacing-deg", "nan"], 2);
    assert!(err.contains("--slice-spacing-deg"), "{err}");
    let err = common::twopalm_fails(&["plan", "--slide-cost", "-0.5"], 2);
    assert!(err.contains("--slide-cost"), "{err}");
}

#[test]
fn margins_from_the_command_line_are_validated() {
    let err = common::twopalm_fails(&["plan", "--friction-factor", "3"], 1);
    assert!(err.contains("--friction-factor"), "{err}");
    let err = common::twopalm_fails(&["plan", "--margin-deg", "abc"], 1);
    assert!(err.contains("--margin-deg"), "{err}");
    for (flag, value, reason) in [
        ("--turn-margin-deg", "-1", "is negative"),
        ("--turn-margin-deg", "45", "is not below 45°"),
        ("--turn-margin-deg", "inf", "is not a finite number"),
        ("--turn-friction-factor", "0.9", "is not between 1 and 2"),
        ("--turn-friction-factor", "2.5", "is not between 1 and 2"),
        ("--turn-friction-factor", "x", "is not a number"),
        ("--slide-friction-factor", "0", "is not between 1 and 2"),
        ("--unambiguous-samples", "65", "not in 0..=64"),
        ("--unambiguous-samples", "x", "invalid digit"),
    ] {
        let err = common::twopalm_fails(&["plan", "--turns", flag, value], 2);
        assert!(
            err.contains(flag) && err.contains(reason),
            "{flag} {value}: {err}"
        );
    }
}

#[test]
fn plan_with_the_f64_kernel_answers_no_plan_and_writes_nothing() {
    // The numeric twin on the Figure 3 task: plain f64 does not see palm 1 lying flush after
    // the TILT, so it finds no catch (tests/numeric_twin.rs), and says so with exit 3.
    f64_plan_is_refused(
        "f64",
        None,
        3,
        "no palm 2 angle catches the part",
        &["p.json"],
    );
}

/// Runs `plan [TASK] --kernel f64 --simulate none -o p.json` in scratch directory `name`, with
/// the task file `task` (a name and its JSON) written there first, and asserts the exit
/// code, a piece of the message and that none of `unwritten` exists afterwards.
fn f64_plan_is_refused(
    name: &str,
    task: Option<(&str, &str)>,
    code: i32,
    message: &str,
    unwritten: &[&str],
) {
    let dir = scratch(name);
    let mut args = vec!["plan".to_string()];
    if let Some((file, json)) = task {
        args.push(common::plan_file(&dir, file, json));
    }
    args.extend(["--kernel", "f64", "--simulate", "none", "-o", "p.json"].map(String::from));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = run(&args, &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{stderr}");
    assert!(stderr.contains(message), "{stderr}");
    for file in unwritten {
        assert!(!dir.join(file).exists(), "{file} was written");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_kernel_option_is_documented_and_checked() {
    let err = common::twopalm_fails(&["plan", "--kernel", "f32"], 2);
    assert!(err.contains("invalid value 'f32' for '--kernel"), "{err}");
    assert!(err.contains("[possible values: exact, f64]"), "{err}");
    let help = Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(["plan", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(help.contains("--kernel <KERNEL>"), "{help}");
    assert!(help.contains("the numeric twin"), "{help}");
    assert!(help.contains("4 with --kernel f64"), "{help}");
}

#[test]
fn an_f64_plan_the_exact_checker_refuses_exits_4_and_writes_nothing() {
    // The quadrilateral of tests/numeric_twin.rs: the twin plans it, and the exact checker
    // refuses the certificate of its step 29.
    f64_plan_is_refused(
        "f64-refused",
        Some((
            "quad.json",
            r#"{"name": "quad", "part": {"vertices_mm": [[26, 0], [25, 11], [18, 30], [-26, 0]]}, "friction": {"palm1": 0.65, "palm2": 0.43}, "start_edge": 3, "goal_edge": 1}"#,
        )),
        4,
        "the f64 kernel's plan (31 steps) fails the exact checker, so it is not written: step 29 (REGRIP)",
        &["p.json", "quad.filmstrip.svg"],
    );
}

#[test]
fn the_search_pruning_options_refuse_bad_values_naming_the_option() {
    for (args, message) in [
        (
            &["plan", "--angle-grain-deg", "-5"][..],
            "invalid value '-5' for '--angle-grain-deg",
        ),
        (
            &["plan", "--phi-range-deg", "1,2,3"][..],
            "is not four angles LO1,HI1,LO2,HI2",
        ),
    ] {
        let err = common::twopalm_fails(args, 2);
        assert!(err.contains(message), "{err}");
    }
}

/// A corpus hexagon that no funnel turns gets the certified search's plan, and both engines'
/// nominal replays of it end on the goal edge, which the report says.
#[test]
fn a_search_plan_that_executes_nominally_says_so() {
    let dir = scratch("hexagon");
    let task = dir.join("hexagon.json");
    std::fs::write(
        &task,
        r#"{"name": "hexagon-r25-0.3-0.8-e1-e2", "part": {"vertices_mm": [[-12.5, -21.65], [12.5, -21.65], [25, 0], [12.5, 21.65], [-12.5, 21.65], [-25, 0]]}, "friction": {"palm1": 0.3, "palm2": 0.8}, "start_edge": 1, "goal_edge": 2}"#,
    )
    .unwrap();
    let stdout = succeeds(
        &["plan", task.to_str().unwrap(), "--strategy", "search"],
        &dir,
    );
    assert!(
        stdout.contains("executed: the plan ends on the goal edge in both engines' nominal worlds"),
        "{stdout}"
    );
    // With --simulate none nothing is replayed, and nothing is claimed.
    let stdout = succeeds(
        &[
            "plan",
            task.to_str().unwrap(),
            "--strategy",
            "search",
            "--simulate",
            "none",
        ],
        &dir,
    );
    assert!(!stdout.contains("executed:"), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}
