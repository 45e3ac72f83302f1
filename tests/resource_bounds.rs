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

/// Thin slabs on the default 100 mm palms. The 100 mm one is longer than the 96 mm of palm 1
/// that a flush edge may cover: no TILT lays it on palm 1. The 90 mm one fits, and palm 2 would
/// hold it at most catch angles, but the TILT's layout takes it past palm 1's usable length.
/// Each answer names the lengths, rather than blaming friction.
#[test]
fn slabs_too_long_for_the_palms_are_refused_naming_the_lengths() {
    let err = no_plan("tests/no_plan/slab_100x8.json", &["--strategy", "search"]);
    assert_eq!(
        err,
        "error: no plan: the start edge is 100.0 mm long, and palm 1 holds at most 96.0 mm of \
         an edge flush (its length of 100.0 mm, palm_length_mm.palm1, less 2 mm at each end): \
         no TILT can lay the part on it"
    );
    let err = no_plan("tests/no_plan/slab_90x8.json", &["--strategy", "search"]);
    assert!(
        err.starts_with("error: no plan: no palm 2 angle catches the part after the tilt: at "),
        "{err}"
    );
    assert!(
        err.contains(
            "they would hold it, but the catch does not fit on the palms, of lengths 100.0 and \
             100.0 mm (palm_length_mm), with a start edge of 90.0 mm: palm 1's contact would be"
        ),
        "{err}"
    );
    assert!(
        err.ends_with(
            "(the TILT starts the part 5 mm up palm 1 from where palm 2 catches it: a smaller \
             --catch-gap-mm, or longer palms, may leave it room)"
        ),
        "{err}"
    );
    // It does: with no gap, palm 2 catches it.
    let err = no_plan(
        "tests/no_plan/slab_90x8.json",
        &["--strategy", "search", "--catch-gap-mm", "0"],
    );
    assert!(err.contains("catches"), "{err}");
    assert!(!err.contains("no palm 2 angle catches"), "{err}");
}
