//! The independent checker (`twopalm::check`): it accepts the paper's plans and every
//! committed plan, refuses corrupted plans at the corrupted step, and imports nothing of the
//! planner's decision code.

mod common;

use proptest::prelude::*;
use serde_json::Value;
use twopalm::check::{check_file, CheckError};
use twopalm::plan::PlanFile;

const TURNS: &str = "tests/plans/figure3_turns.plan.json";

fn read(path: &str) -> Value {
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn checked(plan: &Value) -> Result<usize, CheckError> {
    let file = PlanFile::from_json(&plan.to_string()).unwrap();
    check_file(&file).map(|r| r.steps.len())
}

/// The step a corrupted plan is refused at.
fn refused_at(plan: &Value) -> (usize, String) {
    match checked(plan) {
        Ok(_) => panic!("the corrupted plan was accepted"),
        Err(e) => (e.step, e.to_string()),
    }
}

#[test]
fn every_committed_plan_passes() {
    let mut n = 0;
    for entry in std::fs::read_dir("tests/plans").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let plan = read(path.to_str().unwrap());
            let steps = checked(&plan).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(steps, plan["steps"].as_array().unwrap().len());
            n += 1;
        }
    }
    assert!(n >= 3, "only {n} committed plans");
}

#[test]
fn both_paper_plans_pass_on_the_command_line() {
    let dir = common::scratch("independent_checker", "paper");
    for figure in ["figure3", "figure4"] {
        let out = dir.join(format!("{figure}.plan.json"));
        let out = out.to_str().unwrap();
        let fixture = format!("fixtures/{figure}.json");
        common::twopalm(&["plan", &fixture, "--simulate", "none", "-o", out]);
        let report = common::twopalm(&["check", out]);
        let steps = read(out)["steps"].as_array().unwrap().len();
        assert_eq!(
            report.lines().filter(|l| l.contains(": ok: ")).count(),
            steps,
            "{report}"
        );
        assert!(
            report.contains(&format!("{steps} steps checked")),
            "{report}"
        );
    }
}

#[test]
fn a_corrupted_plan_file_fails_the_command_naming_the_step() {
    let dir = common::scratch("independent_checker", "cli");
    let mut plan = read(TURNS);
    plan["steps"][6]["certificate"]["pieces"][1]["label"] = "6".into();
    let path = common::plan_file(&dir, "bad.plan.json", &plan.to_string());
    let err = common::twopalm_fails(&["check", &path], 1);
    assert!(err.contains("step 6 (REGRIP)"), "{err}");
}

/// Sets the exact tan-half of a configuration's angle.
fn set_angle(plan: &mut Value, step: usize, which: &str, angle: &str, tan_half: &str) {
    plan["steps"][step][which][angle]["tan_half"] = tan_half.into();
}

#[test]
fn a_regrip_ending_where_the_part_falls_is_refused_at_the_regrip() {
    // Step 3 turns palm 1 from 60° down to 0°; at −90° it no longer holds the part.
    let mut plan = read(TURNS);
    set_angle(&mut plan, 3, "end", "phi1", "-1");
    set_angle(&mut plan, 4, "start", "phi1", "-1");
    set_angle(&mut plan, 4, "end", "phi1", "-1");
    let (step, why) = refused_at(&plan);
    assert_eq!(step, 3, "{why}");
    assert!(why.starts_with("step 3 (REGRIP): "), "{why}");
}

#[test]
fn a_catch_with_palm_2_turned_far_is_refused_at_the_tilt() {
    let mut plan = read(TURNS);
    // φ₂ from 164.9° (tan-half 243/32) to 53.1° (tan-half 1/2): palm 2 under the part's
    // lower corner, which palm 1 touches too.
    set_angle(&mut plan, 0, "end", "phi2", "1/2");
    set_angle(&mut plan, 1, "start", "phi2", "1/2");
    let (step, why) = refused_at(&plan);
    assert_eq!(step, 0, "{why}");
    assert!(
        why.contains("no contact forces in the friction cones"),
        "{why}"
    );
}

#[test]
fn a_turn_whose_palms_do_not_turn_with_the_part_is_refused_at_the_turn() {
    let mut plan = read(TURNS);
    set_angle(&mut plan, 5, "end", "phi2", "-1");
    let (step, why) = refused_at(&plan);
    assert_eq!(step, 5, "{why}");
}

#[test]
fn a_certificate_without_a_cut_is_refused_at_its_motion() {
    // Step 6's certificate: cuts at 98.2° and 70.6°, labels 5, 4, 4. Dropping the first cut
    // and its piece leaves the 5 region unclaimed.
    let mut plan = read(TURNS);
    let cert = &mut plan["steps"][6]["certificate"];
    cert["cuts"].as_array_mut().unwrap().remove(0);
    cert["pieces"].as_array_mut().unwrap().remove(0);
    let (step, why) = refused_at(&plan);
    assert_eq!(step, 6, "{why}");
}

#[test]
fn a_slide_on_the_palm_that_cannot_slip_is_refused_at_the_slide() {
    // Step 4: palm 2 drags the part along palm 1 (label 3: palm 1's slips only).
    let mut plan = read(TURNS);
    plan["steps"][4]["drag"] = false.into();
    let (step, why) = refused_at(&plan);
    assert_eq!(step, 4, "{why}");
}

/// The palms of a sample, and the indices of samples during which both palms hold the part,
/// with their steps.
fn holding_samples(plan: &Value) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut first = 0;
    for (k, s) in plan["steps"].as_array().unwrap().iter().enumerate() {
        let end = s["trajectory_end"].as_u64().unwrap() as usize;
        if ["REGRIP", "ROTATE", "TURN", "SLIDE"].contains(&s["kind"].as_str().unwrap()) {
            out.extend((first..=end).map(|i| (i, k)));
        }
        first = end + 1;
    }
    out
}

/// Moves palm `palm` (0 or 1) of sample `i` by `along` mm along its tangent and `into` mm
/// along its normal (into the part).
fn shift_palm(plan: &mut Value, i: usize, palm: usize, along: f64, into: f64) {
    let p = &mut plan["trajectory"][i][["palm1", "palm2"][palm]];
    let phi = p["phi_deg"].as_f64().unwrap().to_radians();
    let (x, y) = (p["x_mm"].as_f64().unwrap(), p["y_mm"].as_f64().unwrap());
    p["x_mm"] = (x - along * phi.sin() + into * phi.cos()).into();
    p["y_mm"] = (y + along * phi.cos() + into * phi.sin()).into();
}

#[test]
fn a_contact_off_its_palm_and_a_palm_in_the_part_are_refused_at_their_steps() {
    let plan = read(TURNS);
    // A sample in the REGRIP (step 3): palm 2 moved its whole length along itself.
    let mut off = plan.clone();
    shift_palm(&mut off, 300, 1, 100.0, 0.0);
    let (step, why) = refused_at(&off);
    assert_eq!(step, 3, "{why}");
    assert!(why.contains("beyond its half-length"), "{why}");
    // A sample in the TURN (step 5): palm 1 pushed 1 mm into the part.
    let mut into = plan.clone();
    shift_palm(&mut into, 700, 0, 0.0, 1.0);
    let (step, why) = refused_at(&into);
    assert_eq!(step, 5, "{why}");
    assert!(why.contains("into the part"), "{why}");
}

#[test]
fn the_checker_imports_no_decision_code_of_the_planner() {
    let allowed_plan = [
        "PlanFile",
        "StepJson",
        "ConfigJson",
        "AngleJson",
        "CertificateJson",
        "PoseJson",
        "SampleJson",
        "ControllerJson",
        "CLEARANCE_MM",
    ];
    let forbidden = [
        "mechanics",
        "arrangement",
        "search",
        "check_plan",
        "certify",
        "keeps_margin",
        "turn_end",
        "MotionCache",
        "plan::check",
        "sim::",
        "funnel::",
    ];
    for entry in std::fs::read_dir("src/check").unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        for line in text.lines().map(str::trim).filter(|l| !l.starts_with("//")) {
            for bad in forbidden {
                assert!(!line.contains(bad), "{}: {line}", path.display());
            }
            let mut rest = line;
            while let Some(at) = rest.find("crate::") {
                let path_text = &rest[at + "crate::".len()..];
                let ok = path_text.starts_with("algebra")
                    || path_text.starts_with("task")
                    || path_text.starts_with("plan::")
                        && allowed_plan.iter().any(|n| path_text.contains(n));
                assert!(ok, "{}: {line}", path.display());
                rest = path_text;
            }
        }
    }
}

/// How many random corruptions the property test tries: `TWOPALM_CORRUPTIONS`, 50 by default.
fn corruptions() -> u32 {
    std::env::var("TWOPALM_CORRUPTIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(50)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: corruptions(), ..ProptestConfig::default() })]

    /// A random corruption that always breaks the plan: a holding palm moved off its contact's
    /// reach along itself, or into or away from the part, at one sample; a certificate piece's
    /// label changed; one palm's angle at a TURN's end moved. Each is refused at the step it
    /// corrupts. A motion's end moved to a random angle is refused at that motion or, when the
    /// certificate still covers the new end, at the next step, which starts elsewhere.
    #[test]
    fn random_corruptions_are_refused_at_the_corrupted_step(
        kind in 0usize..6,
        pick in any::<prop::sample::Index>(),
        palm in 0usize..2,
        size in 0.1f64..3.0,
        digit in 0u32..16,
    ) {
        let mut plan = read(TURNS);
        let expected = match kind {
            0..=2 => {
                let samples = holding_samples(&plan);
                let (i, k) = samples[pick.index(samples.len())];
                let (along, into) = match kind {
                    // At least the palm's whole length along it, either way.
                    0 => ((100.0 + 20.0 * size) * if digit % 2 == 0 { 1.0 } else { -1.0 }, 0.0),
                    1 => (0.0, size),
                    _ => (0.0, -size),
                };
                shift_palm(&mut plan, i, palm, along, into);
                k
            }
            4 | 5 => {
                // A motion's end (4), or one palm's angle at a TURN's end (5), moved to a
                // random angle: tan-half `digit/4 - 2` plus a small odd offset.
                let wanted: &[&str] = if kind == 4 { &["REGRIP", "ROTATE"] } else { &["TURN"] };
                let steps: Vec<usize> = plan["steps"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .enumerate()
                    .filter(|(_, s)| wanted.contains(&s["kind"].as_str().unwrap()))
                    .map(|(k, _)| k)
                    .collect();
                let k = steps[pick.index(steps.len())];
                let step = &plan["steps"][k];
                let angle = match (kind, step["palm"].as_u64()) {
                    (4, Some(p)) => ["phi1", "phi2"][p as usize - 1],
                    (4, None) => "theta",
                    _ => ["phi1", "phi2"][palm],
                };
                let tan_half = format!("{}/{}", 2 * digit as i64 - 31, 8 + (size * 1000.0) as i64 * 2 + 1);
                if step["end"][angle]["tan_half"].as_str() == Some(&tan_half) {
                    return Ok(());
                }
                set_angle(&mut plan, k, "end", angle, &tan_half);
                k
            }
            _ => {
                let motions: Vec<(usize, usize)> = plan["steps"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .enumerate()
                    .filter_map(|(k, s)| s["certificate"]["pieces"].as_array().map(|p| (k, p.len())))
                    .flat_map(|(k, n)| (0..n).map(move |p| (k, p)))
                    .collect();
                let (k, p) = motions[pick.index(motions.len())];
                let label = &mut plan["steps"][k]["certificate"]["pieces"][p]["label"];
                let old = u32::from_str_radix(label.as_str().unwrap(), 16).unwrap();
                let new = if digit == old { (digit + 1) % 16 } else { digit };
                *label = char::from_digit(new, 16).unwrap().to_string().into();
                k
            }
        };
        let (step, why) = refused_at(&plan);
        if kind == 4 {
            // A motion's new end may still be certified by its certificate: the next step, which
            // starts at the old end, is refused then.
            prop_assert!(step == expected || step == expected + 1, "{}", why);
        } else {
            prop_assert_eq!(step, expected, "{}", why);
        }
    }
}

#[test]
fn the_json_report_has_one_object_per_step() {
    let report: Value =
        serde_json::from_str(&common::twopalm(&["check", TURNS, "--json"])).unwrap();
    let steps = report["steps"].as_array().unwrap();
    assert_eq!(steps.len(), read(TURNS)["steps"].as_array().unwrap().len());
    assert_eq!(steps[3]["kind"], "REGRIP");
    assert!(report["samples"].as_u64().unwrap() > 1000);
}
