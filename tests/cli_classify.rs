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
    assert!(text.contains("label: 3 — equilibrium"), "{text}");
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
    let err = common::twopalm_fails(args, 1);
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

#[test]
fn decompose_the_figure20_slice() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let svg = dir.join("fig20.svg");
    let json = dir.join("fig20.json");
    let text = common::twopalm(&[
        "decompose",
        "fixtures/figure18.json",
        "--theta",
        "20",
        "--svg",
        svg.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(text.contains("12 valid rectangles"), "{text}");
    assert!(text.contains("regions"), "{text}");
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg") && svg_text.contains("<polygon"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["rectangles"].as_array().unwrap().len(), 12);
    let err = common::twopalm_fails(&["decompose", "fixtures/figure18.json"], 2);
    assert!(
        err.contains("--theta"),
        "a missing --theta is a usage error: {err}"
    );
}

#[test]
fn angles_that_are_not_finite_are_refused() {
    for bad in ["nan", "inf", "-inf", "ten"] {
        let err =
            common::twopalm_fails(&["decompose", "fixtures/figure18.json", "--theta", bad], 2);
        assert!(err.contains("--theta") && err.contains(bad), "{err}");
        let err = common::twopalm_fails(
            &[
                "classify",
                "fixtures/figure3.json",
                "--theta",
                "20",
                "--phi1",
                bad,
                "--phi2",
                "120",
            ],
            2,
        );
        assert!(err.contains("--phi1") && err.contains(bad), "{err}");
    }
}

#[test]
fn a_closed_pipe_ends_output_quietly() {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(["decompose", "fixtures/figure18.json", "--theta", "20"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the reading end before the command writes, as `| head -0` would.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(out.status.code(), Some(0), "{err}");
}
