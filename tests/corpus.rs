//! The benchmark corpus `fixtures/corpus/tasks.jsonl`: every line a valid task, named and
//! described, the names unique, its size within what a full batch runs in minutes, and the
//! file what `scripts/corpus.py` writes.

use std::collections::BTreeSet;
use std::process::Command;

use twopalm::task::Task;

const CORPUS: &str = include_str!("../fixtures/corpus/tasks.jsonl");

#[test]
fn every_corpus_line_is_a_valid_named_and_described_task() {
    let mut names = BTreeSet::new();
    for (i, line) in CORPUS.lines().enumerate() {
        let task = Task::from_json(line, &format!("corpus line {}", i + 1))
            .unwrap_or_else(|e| panic!("corpus line {}: {e}", i + 1));
        assert!(
            task.description.as_deref().is_some_and(|d| !d.is_empty()),
            "{}: no description",
            task.name
        );
        assert_ne!(task.start_edge, task.goal_edge, "{}", task.name);
        assert!(
            task.name
                .ends_with(&format!("-e{}-e{}", task.start_edge, task.goal_edge))
                || task.name.starts_with("random-"),
            "{}: the name does not end with its edges",
            task.name
        );
        assert!(names.insert(task.name.clone()), "{} twice", task.name);
    }
    assert!(
        (300..=600).contains(&names.len()),
        "{} tasks: the corpus should hold 300 to 600",
        names.len()
    );
}

/// Runs the generator with this build's binary for its random parts and compares; needs
/// `python3` (standard library only).
#[test]
fn the_corpus_is_what_its_generator_writes() {
    let out = Command::new("python3")
        .arg("scripts/corpus.py")
        .env("TWOPALM", env!("CARGO_BIN_EXE_twopalm"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("python3 runs scripts/corpus.py");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        String::from_utf8(out.stdout).unwrap() == CORPUS,
        "fixtures/corpus/tasks.jsonl differs from `python3 scripts/corpus.py`: regenerate it"
    );
}
