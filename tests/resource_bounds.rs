//! Honest failure within the resource bounds: tasks with too little friction end in a clear
//! "no plan" (exit 3) within the default budget, having explored everything; and the time and
//! memory budgets stop a search with a clear message and exit 3 too.

mod common;

use std::path::PathBuf;

use common::{error_line, twopalm_fails};

fn scratch(name: &str) -> String {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("resource_bounds")
        .join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir.display().to_string()
}

/// Plans `task` with the default options (and `extra`), expecting exit 3; returns the error
/// line.
fn no_plan(task: &str, extra: &[&str]) -> String {
    let dir = scratch(task.rsplit('/').next().unwrap());
    let (out, svg) = (format!("{dir}/plan.json"), format!("{dir}/filmstrip.svg"));
    let mut args = vec!["plan", task, "-o", &out, "--svg", &svg];
    args.extend(extra);
    let err = twopalm_fails(&args, 3);
    assert!(!std::path::Path::new(&out).exists(), "a plan was written");
    error_line(&err).unwrap().to_string()
}

#[test]
fn the_figure3_block_with_friction_005_has_no_plan() {
    let err = no_plan("tests/no_plan/block_mu005.json", &[]);
    assert!(
        err.starts_with("error: no plan: the search expanded"),
        "{err}"
    );
    // Everything the search's motions reach was explored: the answer is not a budget running
    // out, and it says that it is not a proof.
    assert!(
        err.contains("the search explored every configuration its motions reach, and none leads")
            && err.contains("not a proof that no plan exists"),
        "{err}"
    );
}

#[test]
fn a_sliver_triangle_with_friction_01_has_no_plan() {
    let err = no_plan("tests/no_plan/sliver_mu01.json", &[]);
    assert!(
        err.starts_with("error: no plan: no palm 2 angle catches the part"),
        "{err}"
    );
}

#[test]
fn the_time_budget_stops_the_search() {
    let err = no_plan("fixtures/figure3.json", &["--time-budget-s", "0.001"]);
    assert!(
        err.starts_with("error: no plan: the search stopped at its time budget of 0.001 s"),
        "{err}"
    );
}

#[cfg(target_os = "linux")]
#[test]
fn the_memory_budget_stops_the_search() {
    let err = no_plan("fixtures/figure3.json", &["--memory-budget-mb", "1"]);
    assert!(
        err.starts_with("error: no plan: the search stopped at its memory budget of 1 MB"),
        "{err}"
    );
    assert!(err.contains("(the process holds"), "{err}");
}

#[test]
fn budgets_must_be_positive() {
    for args in [
        ["--time-budget-s", "0"],
        ["--time-budget-s", "nan"],
        ["--time-budget-s", "-5"],
        ["--memory-budget-mb", "0"],
        ["--memory-budget-mb", "lots"],
    ] {
        let err = twopalm_fails(&["plan", "fixtures/figure3.json", args[0], args[1]], 2);
        assert!(err.contains(args[0]), "{args:?}: {err}");
    }
}

/// A thin slab as long as the palms (100 × 8 mm on 100 mm palms): palm 2 would hold it at
/// most catch angles, but the caught slab does not fit on palm 1. The answer says so, with the
/// lengths, rather than blaming friction for every angle.
#[test]
fn a_slab_as_long_as_the_palms_has_no_catch_and_the_answer_names_the_palm_length() {
    let err = no_plan("tests/no_plan/slab_100x8.json", &["--strategy", "search"]);
    assert!(
        err.starts_with("error: no plan: no palm 2 angle catches the part after the tilt: at "),
        "{err}"
    );
    assert!(
        err.contains(
            "they would hold it, but the catch does not fit on the palms, of usable lengths \
             100.0 and 100.0 mm (palm_length_mm), with a start edge of 100.0 mm: palm 1's \
             contact would be"
        ),
        "{err}"
    );
}
