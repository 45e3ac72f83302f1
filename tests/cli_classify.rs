//! `twopalm classify` on the paper's fixtures: text and JSON reports, and bad input.

mod common;

use std::process::Command;

#[test]
fn classify_figure3_block_between_palms() {
    let text = common::twopalm(&[
        "classify",
        "fixtures/figure3.json",
        "--theta",
        "20",
        "--phi1",
        "70",
        "--phi2",
        "120",
    ]);
    assert!(text.contains("palm 1 (μ = 287/1000): vertex 0"), "{text}");
    assert!(text.contains("palm 2 (μ = 81/100): vertex 1"), "{text}");
    assert!(text.contains("label: "), "{text}");
    let json = common::twopalm(&[
        "classify",
        "fixtures/figure3.json",
        "--theta",
        "20",
        "--phi1",
        "70",
        "--phi2",
        "120",
        "--json",
    ]);
    insta::assert_snapshot!("classify_figure3", common::snapshot_json(&json));
}

#[test]
fn classify_figure4_pentagon() {
    let json = common::twopalm(&[
        "classify",
        "fixtures/figure4.json",
        "--theta",
        "15",
        "--phi1",
        "75",
        "--phi2",
        "125",
        "--json",
    ]);
    insta::assert_snapshot!("classify_figure4", common::snapshot_json(&json));
    // Without equilibrium the report lists the motions.
    let text = common::twopalm(&[
        "classify",
        "fixtures/figure4.json",
        "--theta",
        "15",
        "--phi1",
        "100",
        "--phi2",
        "170",
    ]);
    assert!(text.contains("no equilibrium"), "{text}");
    assert!(text.contains("motion: "), "{text}");
}

#[test]
fn classify_a_scene_file() {
    let json = common::twopalm(&["classify", "fixtures/figure12.json", "--json"]);
    insta::assert_snapshot!("classify_figure12", common::snapshot_json(&json));
    let text = common::twopalm(&["classify", "fixtures/figure12.json", "--kernel", "f64"]);
    assert!(text.contains("(f64 kernel)"), "{text}");
}

fn fails(args: &[&str], expect: &str) {
    let out = Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(
        err.contains(expect),
        "{args:?}: expected `{expect}` in {err}"
    );
}

#[test]
fn classify_bad_input() {
    fails(
        &[
            "classify",
            "fixtures/figure3.json",
            "--theta",
            "20",
            "--phi1",
            "70",
        ],
        "--phi2",
    );
    fails(
        &["classify", "fixtures/figure8.json", "--theta", "20"],
        "a scene file gives its own angles",
    );
    fails(&["classify", "fixtures/nonexistent.json"], "cannot read");
}
