//! `twopalm animate` from the command line: a self-contained viewer for a plan file, with and
//! without the simulated part, and clear errors for bad plan files.

mod common;

use std::path::PathBuf;

use common::{block_plan, plan_file, twopalm, twopalm_fails};

fn scratch(name: &str) -> PathBuf {
    common::scratch("cli-animate", name)
}

/// The JSON the viewer's script plays.
fn data(html: &str) -> serde_json::Value {
    let start = html.find("const DATA = ").unwrap() + "const DATA = ".len();
    let end = start + html[start..].find(";\n").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

#[test]
fn the_viewer_is_one_self_contained_file_with_the_plan_in_it() {
    let dir = scratch("plain");
    let plan = plan_file(&dir, "block.plan.json", &block_plan(30.0).to_string());
    let out = twopalm(&["animate", &plan, "--unchecked"]);
    assert!(out.starts_with("wrote "), "{out}");
    assert!(out.contains("block: 1 steps, 21 samples"), "{out}");
    // The default goes beside the plan.
    let html = std::fs::read_to_string(dir.join("block.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    // Offline: nothing is fetched, no script, style, font or image from elsewhere.
    for outside in ["src=", "href=", "@import", "url(", "http://", "https://"] {
        let hits: Vec<&str> = html
            .lines()
            .filter(|l| l.contains(outside) && !l.contains("xmlns=\"http://www.w3.org/2000/svg\""))
            .collect();
        assert!(hits.is_empty(), "{outside}: {hits:?}");
    }
    for part in [
        r#"id="play""#,
        r#"id="slider" type="range""#,
        r#"id="step""#,
        r#"<g id="part""#,
        r#"<g id="palm1""#,
        r#"<g id="palm2""#,
    ] {
        assert!(html.contains(part), "{part}");
    }
    assert!(!html.contains(r#"<g id="sim""#));
    // Palm 2 is away for the whole plan: hidden from the start.
    assert!(
        html.contains(r#"<g id="palm2" transform="translate(0 0) rotate(0)" visibility="hidden">"#)
    );
    // The slider spans the plan's 3 s, in milliseconds.
    assert!(html.contains(r#"max="3000""#));
    let d = data(&html);
    assert_eq!(d["t"].as_array().unwrap().len(), 21);
    assert_eq!(d["steps"][0]["kind"], "TILT BACK");
    assert_eq!(
        d["steps"][0]["description"],
        "palm 1 turns, carrying the block"
    );
    assert_eq!(d["steps"][0]["end"], 20);
    assert!(d["sim"].is_null());
    // The part turns with palm 1 by 30° clockwise, which the screen (y down) shows as +30.
    let angle = |k: usize| d["part"][k][2].as_f64().unwrap();
    assert_eq!(angle(0), 0.0);
    assert_eq!(angle(20), 30.0);
    // Palm 1 (normal at 90°, then 60°) is drawn at φ = 0 and turned by −φ; it touches vertex 0
    // or 1 of the block's bottom edge.
    assert_eq!(d["palms"][0][0][2].as_f64().unwrap(), -90.0);
    assert_eq!(d["palms"][0][20][2].as_f64().unwrap(), -60.0);
    assert!(d["palms"][1][0].is_null());
    assert!([0, 1].contains(&d["contact"][0][0].as_i64().unwrap()));
    assert_eq!(d["contact"][0][1], -1);
    // Same plan, same file.
    let again = dir.join("again.html").display().to_string();
    twopalm(&["animate", &plan, "--unchecked", "-o", &again]);
    assert_eq!(std::fs::read_to_string(&again).unwrap(), html);
}

#[test]
fn with_simulate_the_engine_part_is_drawn_beside_the_planned_one() {
    let dir = scratch("simulate");
    let plan = plan_file(&dir, "block.plan.json", &block_plan(0.0).to_string());
    let html_path = dir.join("sub/viewer.html").display().to_string();
    let args = [
        "animate",
        &plan,
        "--unchecked",
        "-o",
        &html_path,
        "--simulate",
    ];
    let out = twopalm(&args);
    assert!(
        out.contains("simulated in rapier2d-f64, nominal world: the part ends on its goal edge"),
        "{out}"
    );
    let html = std::fs::read_to_string(&html_path).unwrap();
    assert!(html.contains(r#"<g id="sim""#));
    // -vv logs the executor's work: each step, and how the execution ended.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_twopalm"))
        .args(args)
        .arg("-vv")
        .output()
        .unwrap();
    assert!(out.status.success());
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(log.contains("execute{samples=21 steps=1}"), "{log}");
    assert!(log.contains("executed"), "{log}");
    assert!(log.contains("outcome=\"success\""), "{log}");
    assert!(html.contains("simulated part"));
    let d = data(&html);
    let sim = d["sim"].as_array().unwrap();
    assert_eq!(sim.len(), 21);
    // The block rests on a still palm: the engine keeps it within a pixel of the plan.
    for (s, p) in sim.iter().zip(d["part"].as_array().unwrap()) {
        for c in 0..2 {
            let gap = (s[c].as_f64().unwrap() - p[c].as_f64().unwrap()).abs();
            assert!(gap < 1.0, "{s} against {p}");
        }
    }
}

#[test]
fn a_description_cannot_end_the_script_early() {
    let dir = scratch("escape");
    let mut plan = block_plan(0.0);
    plan["steps"][0]["description"] = "</script><b>bold</b> & more".into();
    let plan = plan_file(&dir, "x.plan.json", &plan.to_string());
    twopalm(&["animate", &plan, "--unchecked"]);
    let html = std::fs::read_to_string(dir.join("x.html")).unwrap();
    assert_eq!(html.matches("</script>").count(), 1);
    assert!(html.contains("&lt;/script&gt;&lt;b&gt;bold&lt;/b&gt; &amp; more"));
    assert_eq!(
        data(&html)["steps"][0]["description"],
        "</script><b>bold</b> & more"
    );
}

#[test]
fn bad_plan_files_get_a_clear_error() {
    let dir = scratch("bad");
    let missing = dir.join("none.plan.json").display().to_string();
    twopalm_fails(&["animate", &missing], 1);
    let garbage = plan_file(&dir, "garbage.plan.json", "{ not json");
    twopalm_fails(&["animate", &garbage], 1);
    let mut plan = block_plan(0.0);
    plan["task"]["palm_length_mm"][1] = "x".into();
    let bad = plan_file(&dir, "bad.plan.json", &plan.to_string());
    let err = twopalm_fails(&["animate", &bad, "--unchecked"], 1);
    assert!(err.contains("task.palm_length_mm[1]"), "{err}");
    let mut plan = block_plan(0.0);
    plan["trajectory"][3]["part"]["x_mm"] = 1e9.into();
    let far = plan_file(&dir, "far.plan.json", &plan.to_string());
    let err = twopalm_fails(&["animate", &far, "--unchecked", "--simulate"], 1);
    assert!(err.contains("trajectory[3].part"), "{err}");
    // An output that cannot be written.
    let ok = plan_file(&dir, "ok.plan.json", &block_plan(0.0).to_string());
    let err = twopalm_fails(
        &["animate", &ok, "--unchecked", "-o", "/proc/twopalm/x.html"],
        1,
    );
    assert!(err.contains("cannot write"), "{err}");
}
