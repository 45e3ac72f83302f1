//! The planner on the paper's tasks and on twenty others: plans pass the independent checker,
//! a corrupted plan fails it, low friction gives "no plan" with a reason, and the plan file
//! follows its schema and is byte-identical from run to run.

mod common;

use std::sync::OnceLock;

use num_rational::BigRational;
use twopalm::algebra::Angle;
use twopalm::mechanics::{gravity_release, ContactKind, EdgeRest};
use twopalm::plan::{check_plan, MotionKind, Plan, PlanFile, ReleaseMode, Step};
use twopalm::render::filmstrip_svg;
use twopalm::search::{plan, PlanError, PlanOptions};
use twopalm::task::{Part, Task};

fn load(name: &str) -> Task {
    Task::load(format!("fixtures/{name}.json").as_ref()).unwrap()
}

/// Each paper task is planned once per test binary: planning takes seconds.
fn planned(name: &'static str) -> &'static (Task, Plan) {
    static FIG3: OnceLock<(Task, Plan)> = OnceLock::new();
    static FIG4: OnceLock<(Task, Plan)> = OnceLock::new();
    let cell = match name {
        "figure3" => &FIG3,
        "figure4" => &FIG4,
        _ => unreachable!(),
    };
    cell.get_or_init(|| {
        let task = load(name);
        let p = plan(&task, &PlanOptions::default()).unwrap();
        (task, p)
    })
}

fn step_list(p: &Plan) -> String {
    p.steps
        .iter()
        .enumerate()
        .map(|(k, s)| format!("{k:2}. {s}\n"))
        .collect()
}

#[test]
fn figure3_plan_passes_the_checker() {
    let (task, p) = planned("figure3");
    check_plan(task, p).unwrap();
    // The shape of the paper's plans: a TILT first, motions, then palm 2 lets go and palm 1
    // ends horizontal with the part on its goal edge.
    assert_eq!(p.steps[0].name(), "TILT");
    assert!(p.steps.iter().any(|s| s.name() == "ROTATE"));
    assert!(p.steps.iter().any(|s| s.name() == "REGRIP"));
    assert!(p.steps.iter().any(|s| s.name() == "RELEASE"));
    insta::assert_snapshot!("figure3_steps", step_list(p));
}

#[test]
fn figure4_plan_passes_the_checker_and_falls_onto_the_barely_stable_edge() {
    let (task, p) = planned("figure4");
    check_plan(task, p).unwrap();
    // The paper's Figure 4 ends with a gravity release onto edge 2: the release configuration
    // passes the exact release test on its own, and the pivot is an end of edge 2.
    let Some(Step::Release {
        at,
        mode: ReleaseMode::Gravity { pivot },
    }) = p.steps.iter().find(|s| s.name() == "RELEASE")
    else {
        panic!("the Figure 4 plan ends with a gravity release");
    };
    assert!([2, 3].contains(pivot));
    let got = gravity_release(&task.part, &at.theta, &at.phi[0], &task.friction[0], 2).unwrap();
    assert_eq!(got, *pivot);
    insta::assert_snapshot!("figure4_steps", step_list(p));
}

/// Whether edge `e` of `task`'s part has an irrational length: its direction's tan-half, and
/// so every flush on it at a rational orientation, is irrational.
fn has_irrational_length(task: &Task, e: usize) -> bool {
    let v = task.part.vertices();
    let (a, b) = (&v[e], &v[(e + 1) % v.len()]);
    let d2 = (&b[0] - &a[0]) * (&b[0] - &a[0]) + (&b[1] - &a[1]) * (&b[1] - &a[1]);
    let square = |n: &num_bigint::BigInt| &(n.sqrt() * n.sqrt()) == n;
    !(square(d2.numer()) && square(d2.denom()))
}

#[test]
fn figure4_regrips_pass_palm_flushes_on_its_edges_of_irrational_length() {
    let (task, p) = planned("figure4");
    let n = task.part.len();
    // Edge 0 is the only edge of rational length (51 mm).
    let irrational: Vec<usize> = (0..n).filter(|&e| has_irrational_length(task, e)).collect();
    assert_eq!(irrational, [1, 2, 3, 4]);
    // Where a REGRIP's palm passes a flush, its contact moves from one end of the edge to the
    // other between two pieces, at a cut: on an irrational edge the cut's tan-half is
    // irrational, and the certificate (checked above, and by `check_plan` here) decides both
    // pieces exactly.
    check_plan(task, p).unwrap();
    let mut passed = Vec::new();
    for s in &p.steps {
        let Step::Move {
            motion,
            certificate,
        } = s
        else {
            continue;
        };
        let MotionKind::Regrip { palm } = motion.kind else {
            continue;
        };
        for (k, w) in certificate.pieces.windows(2).enumerate() {
            let (ContactKind::Vertex(a), ContactKind::Vertex(b)) =
                (w[0].contacts[palm], w[1].contacts[palm])
            else {
                continue;
            };
            if a == b {
                continue;
            }
            let edge = if (a + 1) % n == b { a } else { b };
            assert_eq!((edge + 1) % n, if edge == a { b } else { a }, "{s}");
            let rational = certificate.cuts[k].projective_rational_tan_half().is_some();
            assert_eq!(rational, !irrational.contains(&edge), "{s}: edge {edge}");
            passed.push(edge);
        }
    }
    assert!(
        passed.iter().filter(|e| irrational.contains(e)).count() >= 2,
        "flushes passed: {passed:?}"
    );
}

#[test]
fn filmstrips_are_snapshots() {
    for name in ["figure3", "figure4"] {
        let (task, p) = planned(name);
        let file = PlanFile::new(task, p).unwrap();
        let svg = filmstrip_svg(task, &file);
        // One panel per frame: the start and one after each step.
        assert_eq!(
            svg.matches("font-weight=\"bold\"").count(),
            p.steps.len() + 1
        );
        insta::assert_snapshot!(format!("{name}_filmstrip"), svg);
    }
}

/// The fastest any palm moves and turns between two trajectory samples where it is present,
/// mm/s and °/s. The file rounds times to 1 ms, positions to 1 µm and angles to 10⁻⁴°: each
/// difference is taken at its most favourable rounding (time up to 1 ms longer, distances and
/// turns up to two rounding units shorter), so that a trajectory at exactly the limits passes.
fn palm_speeds(traj: &[serde_json::Value]) -> (f64, f64) {
    let (mut travel, mut turn) = (0.0f64, 0.0f64);
    for w in traj.windows(2) {
        let dt = w[1]["t_s"].as_f64().unwrap() - w[0]["t_s"].as_f64().unwrap();
        assert!(dt >= 0.0, "time runs backwards: {} then {}", w[0], w[1]);
        for palm in ["palm1", "palm2"] {
            let (a, b) = (&w[0][palm], &w[1][palm]);
            if a.is_null() || b.is_null() {
                continue;
            }
            let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
            let moved = f(a, "x_mm") - f(b, "x_mm");
            let moved = moved.hypot(f(a, "y_mm") - f(b, "y_mm"));
            let turned = (f(b, "phi_deg") - f(a, "phi_deg") + 180.0).rem_euclid(360.0) - 180.0;
            let moved = (moved - 2e-3).max(0.0);
            let turned = (turned.abs() - 2e-4).max(0.0);
            let dt = dt + 1e-3;
            travel = travel.max(moved / dt);
            turn = turn.max(turned / dt);
        }
    }
    (travel, turn)
}

#[test]
fn the_plan_file_follows_its_schema_and_is_reproducible() {
    let schema: serde_json::Value =
        serde_json::from_str(include_str!("../schemas/plan.schema.json")).unwrap();
    let validator = jsonschema::validator_for(&schema).unwrap();
    let (task, p) = planned("figure4");
    let text = PlanFile::new(task, p).unwrap().to_json();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    let errors: Vec<String> = validator
        .iter_errors(&value)
        .map(|e| e.to_string())
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    // Quasi-static speeds between samples (docs/MECHANICS.md, "Plan files"): palms move at
    // most 20 mm/s and turn at most 10°/s, and the trajectory runs at those limits.
    let traj = value["trajectory"].as_array().unwrap();
    assert!(traj.len() > 100);
    // Measured: 19.858 mm/s and 9.984°/s, at the limits within the file's rounding.
    let (travel, turn) = palm_speeds(traj);
    eprintln!("fastest palm: {travel:.3} mm/s, {turn:.4}°/s");
    assert!(
        travel <= 20.0,
        "a palm moves at {travel} mm/s, more than 20 mm/s"
    );
    assert!(turn <= 10.0, "a palm turns at {turn}°/s, more than 10°/s");
    assert!(
        travel > 19.5,
        "no palm ever moves at 20 mm/s (at most {travel} mm/s)"
    );
    assert!(
        turn > 9.9,
        "no palm ever turns at 10°/s (at most {turn}°/s)"
    );
    // A second plan of the same task writes the same bytes.
    let again = plan(task, &PlanOptions::default()).unwrap();
    assert_eq!(PlanFile::new(task, &again).unwrap().to_json(), text);
}

#[test]
fn the_checker_rejects_a_rotation_stretched_past_its_certificate() {
    let (task, p) = planned("figure3");
    let mut broken = p.clone();
    let k = broken
        .steps
        .iter()
        .position(|s| matches!(s, Step::Move { motion, .. } if motion.kind == MotionKind::Rotate))
        .unwrap();
    let Step::Move { motion, .. } = &mut broken.steps[k] else {
        unreachable!()
    };
    // Turn one ROTATE a little further (10⁻⁹ in tan-half, about 10⁻⁷ degrees): the next step
    // no longer starts where it ends.
    let t = motion.to.rational_tan_half().unwrap().clone();
    let nudge = BigRational::new(1.into(), 1_000_000_000.into());
    motion.to = Angle::from_tan_half(if motion.ccw { t + nudge } else { t - nudge });
    let err = check_plan(task, &broken).unwrap_err();
    assert_eq!(err.step, k + 1, "{err}");
    assert!(err.reason.contains("does not start where"), "{err}");
}

#[test]
fn the_checker_rejects_a_broken_chain_and_a_missing_release() {
    let (task, p) = planned("figure4");
    let mut gap = p.clone();
    gap.steps.remove(1);
    let err = check_plan(task, &gap).unwrap_err();
    assert!(err.reason.contains("does not start where"), "{err}");
    let mut short = p.clone();
    short.steps.truncate(short.steps.len() - 2);
    let err = check_plan(task, &short).unwrap_err();
    assert_eq!(err.name, "END", "{err}");
}

#[test]
fn very_low_friction_gives_no_plan_with_a_reason() {
    let mut task = load("figure3");
    task.friction = [0.05, 0.05].map(|m| BigRational::new(((m * 100.0) as i64).into(), 100.into()));
    let err = plan(&task, &PlanOptions::default()).unwrap_err();
    let text = err.to_string();
    match err {
        PlanError::NotFound { stats, .. } => assert!(stats.expanded > 0, "{text}"),
        PlanError::NoCatch(_) => {}
        other => panic!("unexpected answer: {other}"),
    }
    assert!(text.contains("friction"), "{text}");
}

/// What stops thin slabs on the default 100 mm palms is palm 1's length, not friction. A
/// 100 mm start edge is longer than the 96 mm a flush edge may cover, and 96 mm is just
/// enough. A 90 mm slab fits, but at the angles where palm 2 would hold it in equilibrium the
/// TILT's layout takes its upper end past palm 1's usable length. On 150 mm palms the same
/// angles catch it.
#[test]
fn slabs_longer_than_palm_1_can_hold_are_refused_and_caught_on_longer_palms() {
    let slab = |length: i64| {
        let mut task = Task::load("tests/no_plan/slab_90x8.json".as_ref()).unwrap();
        let q = |v: i64| BigRational::from_integer(v.into());
        task.part = Part::from_vertices(
            vec![
                [q(0), q(0)],
                [q(length), q(0)],
                [q(length), q(8)],
                [q(0), q(8)],
            ],
            None,
            None,
        )
        .unwrap();
        task
    };
    let options = PlanOptions::default();
    match plan(&slab(100), &options) {
        Err(PlanError::StartEdgeTooLong {
            edge_mm,
            palm_mm,
            usable_mm,
        }) => assert_eq!((edge_mm, palm_mm, usable_mm), (100.0, 100.0, 96.0)),
        other => panic!("{other:?}"),
    }
    for length in [96, 90] {
        match plan(&slab(length), &options) {
            Err(PlanError::NoCatch(m)) => {
                assert!(m.unplaceable > 0, "{length}: {m}");
                assert_eq!(m.tried, m.no_equilibrium + m.unplaceable, "{length}: {m}");
                assert!(
                    matches!(
                        m.first_violation,
                        Some(twopalm::plan::Violation::OffPalm { palm: 0, offset_mm, half_mm })
                            if offset_mm.abs() > half_mm - twopalm::plan::CLEARANCE_MM
                    ),
                    "{length}: {m}"
                );
            }
            other => panic!("{length}: {other:?}"),
        }
    }
    let mut task = slab(90);
    task.palm_length_mm = [150, 150].map(|l| BigRational::from_integer(l.into()));
    let (catches, _) = twopalm::search::planner_start(&task, &options).unwrap();
    assert!(!catches.is_empty(), "no catch on 150 mm palms");
}

/// A tall, narrow block standing on its short edge tips over long before palm 1 reaches its
/// friction angle (tipping at atan(5/30) ≈ 9.5°, sliding at atan(0.8) + 3° ≈ 41.7°): the answer
/// says so in words, not as a Rust enum.
#[test]
fn a_tilt_that_tips_the_part_says_so() {
    let t = task(
        "tall",
        &[(0, 0), (10, 0), (10, 60), (0, 60)],
        (80, 80),
        0,
        1,
    );
    let err = plan(&t, &PlanOptions::default()).unwrap_err();
    match err {
        PlanError::TiltDoesNotSlide {
            rest: EdgeRest::Tips,
            tips_deg: Some(tips),
            tilt_deg,
            friction_deg,
        } => {
            // The centre of mass is 5 mm in from the lower end and 30 mm up.
            assert!(
                (tips - (5.0f64 / 30.0).atan().to_degrees()).abs() <= 0.01,
                "{tips}"
            );
            assert!((friction_deg - 0.8f64.atan().to_degrees()).abs() < 1e-9);
            // The 3° margin, up to the TILT's slack above it or the angle tolerance below.
            let short = twopalm::plan::ANGLE_TOLERANCE_DEG;
            assert!(
                (3.0 - short..=3.5).contains(&(tilt_deg - friction_deg)),
                "{tilt_deg}"
            );
        }
        ref other => panic!("{other:?}"),
    }
    assert!(
        err.to_string().starts_with(
            "no plan: tilted past its friction angle, palm 1 does not slide the part onto palm \
             2: it tips over at 9.5° from horizontal, before the 41.7° at which it would slide \
             (the friction angle, 38.7°, plus the task's tilt margin)"
        ),
        "{err}"
    );
}

/// A task from vertices (mm), friction and edges.
fn task(name: &str, vertices: &[(i64, i64)], mu: (i64, i64), start: usize, goal: usize) -> Task {
    let vs: Vec<String> = vertices
        .iter()
        .map(|(x, y)| format!("[{x}, {y}]"))
        .collect();
    let json = format!(
        r#"{{"name": "{name}", "part": {{"vertices_mm": [{}]}}, "friction": {{"palm1": 0.{:02}, "palm2": 0.{:02}}}, "start_edge": {start}, "goal_edge": {goal}}}"#,
        vs.join(", "),
        mu.0,
        mu.1
    );
    Task::from_json(&json, name).unwrap()
}

#[test]
fn twenty_other_tasks_plan_or_say_no_plan() {
    let parts: [(&str, &[(i64, i64)]); 10] = [
        ("right triangle", &[(0, 0), (60, 0), (0, 40)]),
        ("isosceles triangle", &[(0, 0), (50, 0), (25, 40)]),
        ("square", &[(0, 0), (40, 0), (40, 40), (0, 40)]),
        ("block 60x30", &[(0, 0), (60, 0), (60, 30), (0, 30)]),
        ("trapezoid", &[(0, 0), (60, 0), (45, 30), (15, 30)]),
        ("kite", &[(0, 0), (50, 0), (60, 30), (10, 35)]),
        (
            "hexagon",
            &[(20, 0), (40, 0), (50, 17), (40, 34), (20, 34), (10, 17)],
        ),
        (
            "irregular hexagon",
            &[(0, 0), (45, 0), (60, 15), (50, 35), (15, 40), (-5, 20)],
        ),
        ("slab 70x8", &[(0, 0), (70, 0), (70, 8), (0, 8)]),
        ("slab 50x5", &[(0, 0), (50, 0), (50, 5), (0, 5)]),
    ];
    let frictions = [(30, 80), (50, 50)];
    let options = PlanOptions {
        max_expansions: 30,
        ..PlanOptions::default()
    };
    let mut runs = Vec::new();
    for (name, vertices) in parts {
        let part = Part::from_vertices(
            vertices
                .iter()
                .map(|&(x, y)| [x, y].map(|c| BigRational::from_integer(c.into())))
                .collect(),
            None,
            None,
        )
        .unwrap();
        let stable: Vec<usize> = part
            .stabilities()
            .iter()
            .filter(|s| s.stable)
            .map(|s| s.edge)
            .collect();
        for mu in frictions {
            for &start in &stable {
                for &goal in stable.iter().filter(|&&g| g != start) {
                    runs.push(task(name, vertices, mu, start, goal));
                }
            }
        }
    }
    let tasks = parts.len() * frictions.len();
    // Two threads: each plan is independent and deterministic.
    let outcomes: Vec<(String, Result<Plan, PlanError>)> = std::thread::scope(|scope| {
        let (a, b) = runs.split_at(runs.len() / 2);
        let run = |chunk: &[Task]| -> Vec<(String, Result<Plan, PlanError>)> {
            chunk
                .iter()
                .map(|t| {
                    (
                        format!(
                            "{} {:?} {}->{}",
                            t.name, t.friction, t.start_edge, t.goal_edge
                        ),
                        plan(t, &options),
                    )
                })
                .collect::<Vec<_>>()
        };
        let first = scope.spawn(move || run(a));
        let mut out = run(b);
        out.splice(0..0, first.join().unwrap());
        out
    });
    let (mut plans, mut none) = (0, 0);
    for ((what, outcome), t) in outcomes.into_iter().zip(&runs) {
        match outcome {
            Ok(p) => {
                check_plan(t, &p).unwrap_or_else(|e| panic!("{what}: {e}"));
                plans += 1;
            }
            Err(e) => {
                assert!(!matches!(e, PlanError::Motion(_)), "{what}: {e}");
                none += 1;
            }
        }
    }
    println!(
        "{tasks} tasks, {} start/goal pairs: {plans} plans, {none} without a plan",
        runs.len()
    );
    // Every start/goal pair between stable edges is tried; the planner is deterministic, so
    // the counts are exact (a change to the planner that moves them must update them here).
    assert_eq!(tasks, 20);
    assert_eq!(
        (runs.len(), plans, none),
        (268, 49, 219),
        "start/goal pairs, plans, without a plan"
    );
}

#[test]
fn a_boundary_margin_is_kept_and_checked() {
    let (task, p) = planned("figure4");
    let mut strict = task.clone();
    strict.margins.boundary_deg = BigRational::new(1.into(), 4.into());
    // A plan asked to keep 0.25° from boundaries passes the checker, which measures it.
    let robust = plan(&strict, &PlanOptions::default()).unwrap();
    check_plan(&strict, &robust).unwrap();
    // Every motion's end keeps its label and contacts for 0.25° along each axis.
    for s in &robust.steps {
        if let Step::Move { motion, .. } = s {
            assert!(twopalm::plan::keeps_margin(
                &strict,
                &motion.end(),
                0.25,
                twopalm::algebra::KernelChoice::Exact
            )
            .unwrap());
        }
    }
    // Checked against a margin it was not planned for, the default plan fails, at the first
    // motion that ends nearer a boundary (its REGRIP, step 1), and the reason names the margin.
    strict.margins.boundary_deg = BigRational::from_integer(5.into());
    let e = check_plan(&strict, p).unwrap_err();
    assert_eq!((e.step, e.name), (1, "REGRIP"), "{e}");
    assert!(e.reason.contains("closer than 5°"), "{e}");
}

#[test]
fn a_friction_factor_certifies_with_less_friction_and_tilts_past_more() {
    // A 40 mm square with μ = 0.5 on both palms, from edge 0 to edge 3, plans with a friction
    // factor of 1.1 (within the twenty tasks' budget of 30 expansions).
    let square = [(0, 0), (40, 0), (40, 40), (0, 40)];
    let mut t = task("square", &square, (50, 50), 0, 3);
    t.margins.friction_factor = BigRational::new(11.into(), 10.into());
    let options = PlanOptions {
        max_expansions: 30,
        ..PlanOptions::default()
    };
    let p = plan(&t, &options).unwrap();
    check_plan(&t, &p).unwrap();
    // No SLIDE: a slide needs the friction the factor takes away.
    assert!(
        p.steps.iter().all(|s| s.name() != "SLIDE"),
        "{}",
        step_list(&p)
    );
    // The TILT slides the part even with μ₁·1.1: palm 1 tilts to the friction angle of μ₁·1.1
    // plus the 3° margin (docs/MECHANICS.md §6, "TILT"), at an angle the planner rounds to
    // within 0.01° (`ANGLE_TOLERANCE_DEG`), or up to 0.5° further (`TILT_SLACK_DEG`). Measured:
    // 31.8058°, 0.0050° short of atan(0.55) + 3°; atan(0.5) + 3° would be 29.57°.
    let Step::Tilt { catch } = &p.steps[0] else {
        panic!("a plan starts with its TILT")
    };
    let tilt = 90.0 - catch.phi[0].to_degrees();
    let target = (0.5f64 * 1.1).atan().to_degrees() + 3.0;
    assert!(
        tilt >= target - 0.01 && tilt <= target + 0.5,
        "tilted {tilt}°, not at atan(0.55) + 3° = {target}°"
    );

    // docs/ROBUSTNESS.md ("Results"): Figure 3 with `--friction-factor 1.05` has no plan, after
    // 1058 configurations expanded: 225 by the first search and 833 by the second, which also
    // turns a palm beside a flush one (the answer counts both).
    let mut figure3 = load("figure3");
    figure3.margins.friction_factor = BigRational::new(21.into(), 20.into());
    match plan(&figure3, &PlanOptions::default()) {
        Err(PlanError::NotFound { stats, .. }) => assert_eq!(stats.expanded, 1058),
        Ok(p) => panic!(
            "Figure 3 plans with a friction factor of 1.05:\n{}",
            step_list(&p)
        ),
        Err(e) => panic!("Figure 3 with a friction factor of 1.05: {e}"),
    }
}
