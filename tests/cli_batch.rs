//! `twopalm generate` and `twopalm batch`: reproducible tasks; a batch cut short resumes and
//! ends with every task exactly once, as if run straight through; shards split the work and
//! agree with the whole; a pipe from `generate` has its results on standard output; bad shards
//! and bad lines get clear answers; the planner's flags are taken and bad values refused
//! naming the flag; `--verify` writes each plan's success count in each engine; the batch
//! plans as `plan` does, a funnel first unless a flag asks for the search.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{twopalm, twopalm_fails};
use twopalm::batch::{BatchResult, NoPlanClass, Outcome, PlanKind};
use twopalm::task::Task;

/// The planner's budget in these tests: small, so each task takes a fraction of a second.
const BUDGET: &str = "20";

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("twopalm-cli-batch-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn path(p: &Path) -> String {
    p.display().to_string()
}

/// The results in a batch output, by input line; asserts each line appears once.
fn results(out: &Path) -> BTreeMap<usize, BatchResult> {
    let mut by_line = BTreeMap::new();
    for text in std::fs::read_to_string(out).unwrap().lines() {
        let r: BatchResult = serde_json::from_str(text).unwrap();
        let line = r.line;
        assert!(by_line.insert(line, r).is_none(), "line {line} twice");
    }
    by_line
}

fn batch(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .arg("batch")
        .args(args)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "batch {args:?}: {err}");
    err
}

/// Writes `twopalm generate --count COUNT --seed SEED` to `dir/file`, and returns its path.
fn generated(dir: &Path, file: &str, count: u32, seed: u32) -> PathBuf {
    let tasks = dir.join(file);
    let (count, seed) = (count.to_string(), seed.to_string());
    twopalm(&[
        "generate",
        "--count",
        &count,
        "--seed",
        &seed,
        "-o",
        &path(&tasks),
    ]);
    tasks
}

#[test]
fn generated_tasks_are_reproducible_valid_and_start_on_a_horizontal_edge() {
    let a = twopalm(&["generate", "--count", "30", "--seed", "5"]);
    assert_eq!(a, twopalm(&["generate", "--count", "30", "--seed", "5"]));
    assert_ne!(a, twopalm(&["generate", "--count", "30", "--seed", "6"]));
    assert_eq!(a.lines().count(), 30);
    for (i, line) in a.lines().enumerate() {
        let task = Task::from_json(line, "generated").unwrap();
        assert_eq!(task.name, format!("gen-5-{}", i + 1));
        let e = task.part.edge_vector(task.start_edge);
        assert!(
            num_traits::Zero::is_zero(&e[1]),
            "{line}: the start edge is not horizontal"
        );
        assert!(task.part.edge_stability(task.start_edge).stable, "{line}");
        assert!(task.part.edge_stability(task.goal_edge).stable, "{line}");
        assert_ne!(task.start_edge, task.goal_edge);
    }
}

#[test]
fn a_batch_cut_short_resumes_and_ends_with_every_task_once() {
    let dir = scratch("resume");
    let tasks = generated(&dir, "tasks.jsonl", 16, 3);
    let out = dir.join("results.jsonl");

    // A batch cut short: the output holds the results of the first 5 tasks (a complete run on
    // a file of those lines alone, so the same line numbers), as a batch stopped after them
    // leaves it, with no timing involved.
    let before = 5;
    let first: String = std::fs::read_to_string(&tasks)
        .unwrap()
        .lines()
        .take(before)
        .map(|l| format!("{l}\n"))
        .collect();
    let subset = dir.join("first.jsonl");
    std::fs::write(&subset, first).unwrap();
    batch(&[
        &path(&subset),
        "-o",
        &path(&out),
        "--max-expansions",
        BUDGET,
    ]);
    assert_eq!(
        results(&out).keys().copied().collect::<Vec<_>>(),
        (1..=before).collect::<Vec<_>>()
    );
    // A kill can cut the last line short; so does this, and resuming must mend it.
    std::fs::write(
        &out,
        std::fs::read_to_string(&out).unwrap() + r#"{"line": 9, "na"#,
    )
    .unwrap();

    let err = batch(&[&path(&tasks), "-o", &path(&out), "--max-expansions", BUDGET]);
    assert!(err.contains(&format!(", {before} already done;")), "{err}");
    assert!(err.contains("tasks/s"), "{err}");
    let all = results(&out);
    assert_eq!(
        all.keys().copied().collect::<Vec<_>>(),
        (1..=16).collect::<Vec<_>>()
    );
    for r in all.values() {
        if r.outcome == Outcome::Plan {
            assert_eq!(r.checked, Some(true), "{r:?}");
            assert_eq!(r.steps.as_ref().unwrap()[0], "TILT");
        } else {
            assert!(r.reason.is_some(), "{r:?}");
        }
    }
    // The resumed batch answers as one run straight through.
    let whole = dir.join("whole.jsonl");
    batch(&[
        &path(&tasks),
        "-o",
        &path(&whole),
        "--max-expansions",
        BUDGET,
    ]);
    for (line, r) in results(&whole) {
        let s = &all[&line];
        assert_eq!(
            (s.outcome, &s.steps, &s.reason),
            (r.outcome, &r.steps, &r.reason),
            "line {line}"
        );
    }
    // A finished batch run again does nothing.
    let err = batch(&[&path(&tasks), "-o", &path(&out), "--max-expansions", BUDGET]);
    assert!(err.contains("16 already done"), "{err}");
    assert_eq!(results(&out).len(), 16);
}

#[test]
fn shards_split_the_lines_and_agree_with_the_whole_batch() {
    let dir = scratch("shards");
    let tasks = generated(&dir, "tasks.jsonl", 6, 11);
    let whole = dir.join("whole.jsonl");
    batch(&[
        &path(&tasks),
        "-o",
        &path(&whole),
        "--max-expansions",
        BUDGET,
    ]);
    let base = dir.join("part.jsonl");
    for k in ["1/2", "2/2"] {
        batch(&[
            &path(&tasks),
            "-o",
            &path(&base),
            "--shard",
            k,
            "--max-expansions",
            BUDGET,
        ]);
    }
    let one = results(&dir.join("part.1-of-2.jsonl"));
    let two = results(&dir.join("part.2-of-2.jsonl"));
    assert_eq!(one.keys().copied().collect::<Vec<_>>(), [1, 3, 5]);
    assert_eq!(two.keys().copied().collect::<Vec<_>>(), [2, 4, 6]);
    for (line, r) in results(&whole) {
        let s = one.get(&line).or(two.get(&line)).unwrap();
        assert_eq!(
            (s.outcome, &s.steps, &s.reason),
            (r.outcome, &r.steps, &r.reason)
        );
    }
}

/// `twopalm generate | twopalm batch`: the tasks come on standard input and the result lines
/// go to standard output, the same results a batch with files writes.
#[test]
fn a_pipe_from_generate_is_planned_with_its_results_on_standard_output() {
    use std::io::Write;
    use std::process::Stdio;

    let dir = scratch("pipe");
    let tasks = generated(&dir, "tasks.jsonl", 4, 3);
    let file = dir.join("r.jsonl");
    batch(&[
        &path(&tasks),
        "-o",
        &path(&file),
        "--max-expansions",
        BUDGET,
    ]);
    for args in [
        &["--max-expansions", BUDGET][..],
        &["-", "--max-expansions", BUDGET],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_twopalm"))
            .arg("batch")
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let input = std::fs::read(&tasks).unwrap();
        child.stdin.take().unwrap().write_all(&input).unwrap();
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {err}");
        assert!(err.contains("standard output: 4 tasks"), "{args:?}: {err}");
        let piped = dir.join("piped.jsonl");
        std::fs::write(&piped, &out.stdout).unwrap();
        let (piped, written) = (results(&piped), results(&file));
        assert_eq!(piped.keys().copied().collect::<Vec<_>>(), [1, 2, 3, 4]);
        for (line, r) in written {
            let p = &piped[&line];
            assert_eq!(
                (p.outcome, &p.steps, &p.reason),
                (r.outcome, &r.steps, &r.reason)
            );
        }
    }
}

#[test]
fn bad_lines_are_results_and_bad_shards_are_usage_errors() {
    let dir = scratch("bad");
    let tasks = dir.join("tasks.jsonl");
    std::fs::write(
        &tasks,
        "{\"part\": 3}\n\n{\"name\": \"x\", \"part\": {\"vertices_mm\": [[0,0],[1,0]]}, \
         \"friction\": {\"palm1\": 0.5, \"palm2\": 0.5}, \"start_edge\": 0, \"goal_edge\": 1}\n",
    )
    .unwrap();
    let out = dir.join("r.jsonl");
    let err = batch(&[&path(&tasks), "-o", &path(&out)]);
    assert!(err.contains("2 invalid lines"), "{err}");
    let all = results(&out);
    assert_eq!(
        all.keys().copied().collect::<Vec<_>>(),
        [1, 3],
        "a blank line is no task"
    );
    assert!(all.values().all(|r| r.outcome == Outcome::Invalid));
    assert!(
        all[&1].reason.as_ref().unwrap().contains("part"),
        "{:?}",
        all[&1]
    );
    assert!(
        all[&3].reason.as_ref().unwrap().contains("vertices"),
        "{:?}",
        all[&3]
    );

    for shard in ["0/2", "3/2", "2", "a/b", "1/0"] {
        let err = twopalm_fails(
            &["batch", &path(&tasks), "-o", &path(&out), "--shard", shard],
            2,
        );
        assert!(err.contains("shard"), "{shard}: {err}");
    }
    let err = twopalm_fails(&["batch", "no/such/tasks.jsonl", "-o", &path(&out)], 1);
    assert!(err.contains("no/such/tasks.jsonl"), "{err}");
}

#[test]
fn the_planners_flags_are_accepted_and_bad_values_are_refused_naming_the_flag() {
    let dir = scratch("flags");
    let tasks = generated(&dir, "tasks.jsonl", 2, 7);
    let out = dir.join("r.jsonl");
    batch(&[
        &path(&tasks),
        "-o",
        &path(&out),
        "--max-expansions",
        BUDGET,
        "--time-budget-s",
        "60",
        "--turns",
        "--margin-deg",
        "0.5",
        "--friction-factor",
        "1.05",
        "--turn-margin-deg",
        "1",
        "--turn-friction-factor",
        "1.05",
        "--slide-friction-factor",
        "1.05",
        "--kernel",
        "f64",
        "--simulate",
        "none",
        "--unambiguous",
    ]);
    let all = results(&out);
    assert_eq!(all.len(), 2);
    for r in all.values() {
        assert_ne!(r.outcome, Outcome::Invalid, "{r:?}");
        if r.outcome == Outcome::NoPlan {
            assert!(r.no_plan_class.is_some(), "{r:?}");
        }
        assert_eq!(r.trials, None, "no --verify, no trials: {r:?}");
    }

    // Flags whose values clap reads refuse them as usage errors (exit 2); the margins, read
    // exactly as the task file's, as bad input (exit 1); either way before any task runs.
    for (flag, value, code) in [
        ("--margin-deg", "10", 1),
        ("--margin-deg", "abc", 1),
        ("--friction-factor", "3", 1),
        ("--turn-margin-deg", "45", 2),
        ("--turn-friction-factor", "0.9", 2),
        ("--slide-friction-factor", "2.5", 2),
        ("--time-budget-s", "0", 2),
        ("--max-expansions", "many", 2),
        ("--kernel", "quad", 2),
        ("--verify", "some", 2),
    ] {
        let fresh = dir.join("refused.jsonl");
        let err = twopalm_fails(
            &["batch", &path(&tasks), "-o", &path(&fresh), flag, value],
            code,
        );
        assert!(err.contains(flag), "{flag} {value}: {err}");
        assert!(
            !fresh.exists(),
            "{flag} {value}: a refused batch writes nothing"
        );
    }
}

#[test]
fn verify_executes_each_plan_and_writes_its_success_count() {
    let dir = scratch("verify");
    // Of these two, the second has a plan at the default budget and the first has none.
    let tasks = generated(&dir, "tasks.jsonl", 2, 7);
    let out = dir.join("r.jsonl");
    let err = batch(&[&path(&tasks), "-o", &path(&out), "--verify", "2"]);
    assert!(err.contains("1 plans executed"), "{err}");
    let all = results(&out);
    let plan = &all[&2];
    assert_eq!(plan.outcome, Outcome::Plan, "{plan:?}");
    assert_eq!(plan.checked, Some(true), "{plan:?}");
    assert_eq!(plan.trials, Some(2), "{plan:?}");
    // Both engines ran by default, and `successes` is the engine where fewest succeeded.
    let by_engine = plan
        .engine_successes
        .clone()
        .expect("each engine's successes");
    assert_eq!(
        by_engine.keys().map(String::as_str).collect::<Vec<_>>(),
        ["box2d", "rapier"],
        "{plan:?}"
    );
    assert!(by_engine.values().all(|&s| s <= 2), "{plan:?}");
    assert_eq!(
        plan.successes,
        by_engine.values().copied().min(),
        "{plan:?}"
    );
    assert_eq!(plan.execution_error, None, "{plan:?}");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("\"trials\":2,\"successes\":"), "{text}");
    assert!(
        err.contains(" of 4 trials succeeded"),
        "two trials in each engine: {err}"
    );
    let none = &all[&1];
    assert_eq!(none.outcome, Outcome::NoPlan, "{none:?}");
    assert_eq!((none.trials, none.successes), (None, None), "{none:?}");

    // --engine rapier runs one engine only.
    let rapier = dir.join("rapier.jsonl");
    batch(&[
        &path(&tasks),
        "-o",
        &path(&rapier),
        "--verify",
        "1",
        "--engine",
        "rapier",
    ]);
    let plan = &results(&rapier)[&2];
    let by_engine = plan.engine_successes.clone().expect("rapier's successes");
    assert_eq!(by_engine.keys().collect::<Vec<_>>(), ["rapier"], "{plan:?}");
}

/// A batch input in `dir` of one line: the task file `fixtures/NAME.json`.
fn one_line_batch(dir: &Path, name: &str) -> PathBuf {
    let file = format!("{}/fixtures/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let task: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    let tasks = dir.join(format!("{name}.jsonl"));
    std::fs::write(&tasks, format!("{task}\n")).unwrap();
    tasks
}

#[test]
fn the_batch_plans_as_plan_does_a_funnel_first_unless_the_search_is_asked_for() {
    let dir = scratch("strategy");
    // The paper's Figure 3 task: `twopalm plan` finds it a funnel plan.
    let tasks = one_line_batch(&dir, "figure3");
    for (strategy, planner, first) in [
        (None, PlanKind::Funnel, "TUMBLE"),
        (Some("search"), PlanKind::Search, "TILT"),
    ] {
        let out = dir.join(format!("{planner:?}.jsonl"));
        let mut args = vec![path(&tasks), "-o".into(), path(&out)];
        if let Some(s) = strategy {
            args.extend(["--strategy".into(), s.into()]);
        }
        batch(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let r = &results(&out)[&1];
        assert_eq!(r.outcome, Outcome::Plan, "{strategy:?}: {r:?}");
        assert_eq!(r.planner, Some(planner), "{strategy:?}: {r:?}");
        assert_eq!(r.checked, Some(true), "{strategy:?}: {r:?}");
        let steps = r.steps.as_ref().expect("the steps");
        assert_eq!(steps[0], first, "{strategy:?}: {r:?}");
        assert_eq!(steps.last().map(String::as_str), Some("RELEASE"), "{r:?}");
    }
    // A funnel alone, for a part that starts on a table, is a "no funnel" answer.
    let slab = one_line_batch(&dir, "figure3_table");
    let out = dir.join("slab-out.jsonl");
    batch(&[&path(&slab), "-o", &path(&out), "--strategy", "funnel"]);
    let r = &results(&out)[&1];
    assert_eq!(r.outcome, Outcome::NoPlan, "{r:?}");
    assert_eq!(r.no_plan_class, Some(NoPlanClass::NoFunnel), "{r:?}");
    assert!(
        r.reason
            .as_deref()
            .is_some_and(|w| w.starts_with("no funnel plan: ")),
        "{r:?}"
    );
}
