//! The Zebra executive on the paper's plans: the Figure 3 and Figure 4 plans that `plan
//! --device zebra` finds compile for the default two-Zebra cell, and forward kinematics of
//! each exported joint trajectory, computed from the exported URDF as parsed by `urdf-rs`, gives the plan's palm
//! poses back; no point or spline segment breaks a limit; the URDF's joints are the
//! trajectory's; the default plans, and a part far larger than the arms, get an error naming
//! the step and the joint; and the four-degree-of-freedom device's verdict on both paper
//! tasks.

mod common;

use std::collections::HashMap;
use std::sync::OnceLock;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use twopalm::plan::{trajectory, Lineage, Palm2Control, PlanFile, StepJudge};
use twopalm::search::{plan, plan_judged, PlanError, PlanOptions};
use twopalm::task::Task;
use twopalm::zebra::{
    compile, CompileError, Compiled, Device, FourDof, FourDofJudge, JointTrajectory, Palm2Segment,
    PalmPath, ZebraCell, ZebraJudge,
};

/// The memo of paper task `name` ("figure3" or "figure4") among its two.
fn paper_task<T>(
    name: &str,
    figure3: &'static OnceLock<T>,
    figure4: &'static OnceLock<T>,
) -> &'static OnceLock<T> {
    match name {
        "figure3" => figure3,
        "figure4" => figure4,
        _ => unreachable!("the paper tasks are figure3 and figure4"),
    }
}

/// Each paper task is planned once per test binary: planning takes seconds.
fn planned(name: &'static str) -> &'static (Task, twopalm::plan::Plan, PlanFile) {
    static FIG3: OnceLock<(Task, twopalm::plan::Plan, PlanFile)> = OnceLock::new();
    static FIG4: OnceLock<(Task, twopalm::plan::Plan, PlanFile)> = OnceLock::new();
    paper_task(name, &FIG3, &FIG4).get_or_init(|| {
        let task = Task::load(format!("fixtures/{name}.json").as_ref()).unwrap();
        let p = plan(&task, &PlanOptions::default()).unwrap();
        let file = PlanFile::new(&task, &p).unwrap();
        (task, p, file)
    })
}

/// The planner's options for each paper task on the default two-Zebra cell. Figure 3 takes
/// the defaults. For Figure 4 the search keeps the palms in a window (palm 1 from −60° to
/// 240°, palm 2 from 30° to 330°) and tells configurations apart by their palm angles to
/// 20°, with room for the expansions that costs: with the default pruning it finds no plan
/// for the cell (docs/ZEBRA.md). The command line is `twopalm plan fixtures/figure4.json
/// --device zebra --angle-grain-deg 20 --phi-range-deg -60,240,30,330 --max-expansions 40000`.
fn zebra_options(name: &str) -> PlanOptions {
    match name {
        "figure4" => PlanOptions {
            angle_grain_deg: 20.0,
            phi_range_deg: [(-60.0, 240.0), (30.0, 330.0)],
            max_expansions: 40_000,
            ..PlanOptions::default()
        },
        _ => PlanOptions::default(),
    }
}

/// What the planner finds for each paper task when it builds only on steps the default
/// two-Zebra cell can make (`twopalm plan --device zebra`, without the simulation judge, with
/// [`zebra_options`]): a plan and its file, or why there is none. Planned once per test
/// binary.
fn zebra_planned(name: &'static str) -> &'static Result<(Task, PlanFile), PlanError> {
    static FIG3: OnceLock<Result<(Task, PlanFile), PlanError>> = OnceLock::new();
    static FIG4: OnceLock<Result<(Task, PlanFile), PlanError>> = OnceLock::new();
    paper_task(name, &FIG3, &FIG4).get_or_init(|| {
        let task = Task::load(format!("fixtures/{name}.json").as_ref()).unwrap();
        let judge = ZebraJudge::new(ZebraCell::default_cell());
        let p = plan_judged(&task, &zebra_options(name), &judge)?;
        let file = PlanFile::new(&task, &p).unwrap();
        Ok((task, file))
    })
}

/// Forward kinematics from a parsed URDF: the pose of `link` in the root frame for the given
/// joint positions (ROS units).
fn urdf_pose(robot: &urdf_rs::Robot, link: &str, q: &HashMap<String, f64>) -> Isometry3<f64> {
    let mut t = Isometry3::identity();
    let mut at = link.to_string();
    while let Some(j) = robot.joints.iter().find(|j| j.child.link == at) {
        let o = &j.origin;
        let origin = Isometry3::from_parts(
            Translation3::new(o.xyz.0[0], o.xyz.0[1], o.xyz.0[2]),
            UnitQuaternion::from_euler_angles(o.rpy.0[0], o.rpy.0[1], o.rpy.0[2]),
        );
        let axis = Vector3::from(j.axis.xyz.0);
        let motion = match j.joint_type {
            urdf_rs::JointType::Revolute => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_scaled_axis(axis.normalize() * q[&j.name]),
            ),
            urdf_rs::JointType::Prismatic => Isometry3::from_parts(
                Translation3::from(axis.normalize() * q[&j.name]),
                UnitQuaternion::identity(),
            ),
            urdf_rs::JointType::Fixed => Isometry3::identity(),
            ref other => panic!("unexpected joint type {other:?}"),
        };
        t = origin * motion * t;
        at = j.parent.link.clone();
    }
    assert_eq!(at, "world", "{link} hangs from the root");
    t
}

/// The palm pose `(x_mm, y_mm, φ_deg)` of a URDF palm frame: origin at the surface centre,
/// x the contact normal, the plan's plane x–z.
fn palm_pose(t: &Isometry3<f64>) -> [f64; 3] {
    let p = t.translation.vector;
    let n = t.rotation * Vector3::x();
    assert!(
        n.y.abs() < 1e-9 && p.y.abs() < 1e-9,
        "the palm leaves the plane"
    );
    [p.x * 1000.0, p.z * 1000.0, n.z.atan2(n.x).to_degrees()]
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// The acceptance checks on one compiled plan, through the exports only: the JSON trajectory
/// and the URDF. Returns the largest tracking errors (mm, degrees).
fn check_exports(
    device: &Device,
    file: &PlanFile,
    compiled: &Compiled,
    palm_links: [&str; 2],
) -> (f64, f64) {
    let palm_length_mm = [100.0, 100.0];
    let urdf = device.urdf(palm_length_mm);
    let robot = urdf_rs::read_from_string(&urdf).expect("the URDF parses");
    let trajectory: JointTrajectory =
        serde_json::from_str(&compiled.joint_trajectory().to_json()).unwrap();
    // The URDF's moving joints are exactly the trajectory's, in the same order.
    let moving: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| !matches!(j.joint_type, urdf_rs::JointType::Fixed))
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(moving, trajectory.joint_names);
    // The YAML is the same message.
    let yaml: JointTrajectory =
        serde_norway::from_str(&compiled.joint_trajectory().to_yaml()).expect("the YAML parses");
    // The same message, to the last bits the two text parsers round differently.
    assert_eq!(yaml.header, trajectory.header);
    assert_eq!(yaml.joint_names, trajectory.joint_names);
    assert_eq!(yaml.points.len(), trajectory.points.len());
    for (k, (a, b)) in yaml.points.iter().zip(&trajectory.points).enumerate() {
        assert_eq!(a.time_from_start, b.time_from_start);
        for (x, y) in a
            .positions
            .iter()
            .chain(&a.velocities)
            .zip(b.positions.iter().chain(&b.velocities))
        {
            assert!(
                (x - y).abs() <= 1e-12,
                "point {k} differs in the YAML: {x} {y}"
            );
        }
    }
    let csv = compiled.to_csv();
    assert_eq!(csv.lines().count(), trajectory.points.len() + 1);
    assert!(csv
        .lines()
        .next()
        .unwrap()
        .starts_with(&format!("time_s,step,kind,{}", moving.join(","))));

    assert_eq!(trajectory.points.len(), file.trajectory.len());
    let limits: HashMap<&str, &urdf_rs::JointLimit> = robot
        .joints
        .iter()
        .map(|j| (j.name.as_str(), &j.limit))
        .collect();
    let accel: HashMap<&str, f64> = device
        .joints()
        .iter()
        .enumerate()
        .map(|(k, j)| {
            let si = if device.is_prismatic(k) { 1e-3 } else { 1.0 };
            (j.name.as_str(), j.acceleration * si)
        })
        .collect();
    let mut worst = (0.0f64, 0.0f64);
    for (k, point) in trajectory.points.iter().enumerate() {
        let q: HashMap<String, f64> = trajectory
            .joint_names
            .iter()
            .cloned()
            .zip(point.positions.iter().copied())
            .collect();
        for (j, name) in trajectory.joint_names.iter().enumerate() {
            let l = limits[name.as_str()];
            let (p, v) = (point.positions[j], point.velocities[j]);
            assert!(
                p >= l.lower && p <= l.upper,
                "point {k}: {name} = {p} outside [{}, {}]",
                l.lower,
                l.upper
            );
            assert!(v.abs() <= l.velocity, "point {k}: {name} at {v}/s");
        }
        let sample = &file.trajectory[k];
        for (i, planned) in [&sample.palm1, &sample.palm2].into_iter().enumerate() {
            let Some(planned) = planned else { continue };
            let got = palm_pose(&urdf_pose(&robot, palm_links[i], &q));
            let want = [
                planned.x_mm + compiled.placement_mm[0],
                planned.y_mm + compiled.placement_mm[1],
                planned.phi_deg,
            ];
            let mm = (got[0] - want[0]).hypot(got[1] - want[1]);
            let deg = angle_diff(got[2], want[2]);
            assert!(
                mm <= 0.1 && deg <= 0.1,
                "point {k}, palm {}: {got:?} against {want:?}",
                i + 1
            );
            worst = (worst.0.max(mm), worst.1.max(deg));
        }
    }
    // Every spline segment: the mean speed, and the cubic Hermite accelerations at both ends
    // (they are extreme there: the acceleration is linear along a segment).
    for k in 0..trajectory.points.len() - 1 {
        let (a, b) = (&trajectory.points[k], &trajectory.points[k + 1]);
        let h = b.time_from_start.secs() - a.time_from_start.secs();
        assert!(h > 0.0, "time stands still at point {k}");
        for (j, name) in trajectory.joint_names.iter().enumerate() {
            let l = limits[name.as_str()];
            let m = (b.positions[j] - a.positions[j]) / h;
            assert!(m.abs() <= l.velocity, "segment {k}: {name} at {m}/s");
            let (v0, v1) = (a.velocities[j], b.velocities[j]);
            let a0 = (6.0 * m - 4.0 * v0 - 2.0 * v1) / h;
            let a1 = (-6.0 * m + 2.0 * v0 + 4.0 * v1) / h;
            let limit = accel[name.as_str()] * (1.0 + 1e-6);
            assert!(
                a0.abs() <= limit && a1.abs() <= limit,
                "segment {k}: {name} accelerates {a0} / {a1} (limit {limit})"
            );
        }
    }
    worst
}

/// The acceptance test of one paper task's plan for the default cell: it holds, compiles,
/// replays through the URDF within 0.1 mm and 0.1° at every exported point, and breaks no
/// limit.
fn the_plan_for_the_zebra_cell_compiles_and_the_exports_replay_it(name: &'static str) {
    let Ok((_, file)) = zebra_planned(name) else {
        panic!("plan --device zebra finds no {name} plan");
    };
    // The plan holds: every motion certified again, and the independent checker.
    file.check().unwrap();
    let device = Device::Zebra(Box::new(ZebraCell::default_cell()));
    let path = PalmPath::from_plan_file(file);
    let compiled = compile(&path, &device).unwrap();
    // Forward kinematics at every exported point, and every limit on the splines.
    let (mm, deg) = check_exports(&device, file, &compiled, ["left_palm", "right_palm"]);
    eprintln!(
        "{name}: {} steps, {} points, placement {:?} mm, tracking within {mm:.2e} mm and \
         {deg:.2e}°, {:.1} s, closest to a limit {:.1}% of a range, peak velocity {:.0}% and \
         acceleration {:.0}% of their limits",
        file.steps.len(),
        compiled.times_s.len(),
        compiled.placement_mm,
        compiled.times_s.last().unwrap(),
        100.0 * compiled.min_margin,
        100.0 * compiled.peaks.velocity,
        100.0 * compiled.peaks.acceleration
    );
    // The library's own forward kinematics agrees with the URDF's.
    let (lib_mm, lib_deg) = compiled.tracking_error(&device, &path);
    assert!(lib_mm <= 0.1 && lib_deg <= 0.1, "{lib_mm} mm, {lib_deg}°");
    assert!(compiled.min_margin >= 0.0, "{}", compiled.min_margin);
    // One elbow branch per arm for the whole plan: the elbow never changes sign.
    for elbow in [1, 4] {
        let signs: Vec<bool> = compiled.positions.iter().map(|q| q[elbow] > 0.0).collect();
        assert!(signs.windows(2).all(|w| w[0] == w[1]), "an elbow flips");
    }
    // The device is never faster than the plan: its quasi-static speeds bound the time.
    let planned_s = file.trajectory.last().unwrap().t_s;
    assert!(*compiled.times_s.last().unwrap() >= planned_s - 1e-6);
}

#[test]
fn the_figure3_plan_for_the_zebra_cell_compiles_for_the_default_cell_and_the_exports_replay_it() {
    the_plan_for_the_zebra_cell_compiles_and_the_exports_replay_it("figure3");
}

#[test]
fn the_figure4_plan_for_the_zebra_cell_compiles_for_the_default_cell_and_the_exports_replay_it() {
    the_plan_for_the_zebra_cell_compiles_and_the_exports_replay_it("figure4");
}

#[test]
fn the_search_plans_of_the_paper_tasks_are_out_of_reach_of_the_default_zebra_cell_and_the_error_says_where(
) {
    // The plans the certified search finds for any palms turn palm 1 a whole turn, while its centre moves
    // little. The wrist, 85 mm from the palm centre, would sweep a circle 170 mm across, but
    // the elbow's −1.6 to 0.4 rad keeps the wrist in a ring 350 to 490 mm from the shoulder,
    // 140 mm wide.
    let cell = ZebraCell::default_cell();
    let names: Vec<String> = cell
        .arms
        .iter()
        .flat_map(|a| a.joints().map(|j| j.name.clone()))
        .collect();
    let mut report = String::new();
    for name in ["figure3", "figure4"] {
        let (_, _, file) = planned(name);
        let turn: Vec<f64> = file
            .trajectory
            .iter()
            .filter_map(|s| s.palm1.as_ref().map(|p| p.phi_deg))
            .collect();
        let span = turn.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - turn.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(span >= 359.0, "{name}: palm 1 turns {span}°");
        let e = compile(
            &PalmPath::from_plan_file(file),
            &Device::Zebra(Box::new(cell.clone())),
        )
        .unwrap_err();
        let CompileError::Unreachable(u) = &e else {
            panic!("{name}: {e}");
        };
        assert!(u.step < file.steps.len() && names.contains(&u.joint), "{e}");
        assert_eq!(u.kind, file.steps[u.step].kind);
        report.push_str(&format!("{name}: {e}\n"));
    }
    insta::assert_snapshot!("default_cell_verdict", report);
}

/// The Figure 3 plan file scaled by `k`: the same plan for a part `k` times larger (statics
/// does not depend on size), with palms `k` times longer.
fn scaled(file: &PlanFile, k: f64) -> PlanFile {
    let mut f = file.clone();
    for s in &mut f.trajectory {
        for p in [&mut s.palm1, &mut s.palm2].into_iter().flatten() {
            p.x_mm *= k;
            p.y_mm *= k;
        }
        s.part.x_mm *= k;
        s.part.y_mm *= k;
    }
    f
}

#[test]
fn a_part_far_larger_than_the_arms_is_out_of_reach_at_a_named_step_and_joint() {
    let (_, _, file) = planned("figure3");
    // A 2.5 m block: the palms are metres apart.
    let big = scaled(file, 30.0);
    let device = Device::Zebra(Box::new(ZebraCell::default_cell()));
    let e = compile(&PalmPath::from_plan_file(&big), &device).unwrap_err();
    let CompileError::Unreachable(u) = &e else {
        panic!("{e}");
    };
    let text = e.to_string();
    assert!(u.joint.ends_with("_elbow"), "{text}");
    assert!(text.contains("cannot reach"), "{text}");
    assert!(
        text.starts_with(&format!("step {} ({})", u.step, u.kind)),
        "{text}"
    );
}

#[test]
fn the_four_dof_device_needs_more_freedom_for_palm_1_regrips_and_slides() {
    let device = Device::FourDof(Box::new(FourDof::default_device()));
    let mut report = String::new();
    for name in ["figure3", "figure4"] {
        let (_, _, file) = planned(name);
        let e = compile(&PalmPath::from_plan_file(file), &device).unwrap_err();
        let CompileError::NeedsFreedom(steps) = &e else {
            panic!("{name}: {e}");
        };
        // Only palm 1 moving can need more freedom: its REGRIPs about a contact off its centre
        // and the SLIDEs it makes. A ROTATE, palm 2's REGRIPs, the TILT, the TILT BACK and the
        // release leave palm 1's centre where it is.
        for s in steps {
            let plan_step = &file.steps[s.step];
            assert!(
                plan_step.palm == Some(1) && ["REGRIP", "SLIDE"].contains(&s.kind.as_str()),
                "{name}: {s}"
            );
        }
        // Every SLIDE of palm 1 moves it.
        for (k, st) in file.steps.iter().enumerate() {
            if st.kind == "SLIDE" && st.palm == Some(1) {
                assert!(steps.iter().any(|s| s.step == k), "{name}: step {k}");
            }
        }
        report.push_str(&format!("{name}: {e}\n"));
    }
    insta::assert_snapshot!("four_dof_verdict", report);
}

#[test]
fn the_four_dof_judge_accepts_the_tilt_and_rejects_a_step_that_moves_palm_1() {
    let (task, p, file) = planned("figure3");
    let judge = FourDofJudge::new(FourDof::default_device());
    let (samples, ends) = trajectory(task, p).unwrap();
    // The TILT turns palm 1 about its centre.
    assert!(judge.accepts(&p.steps[..1], &samples[..=ends[0]], &ends[..1]));
    // The whole plan moves palm 1 (see the four-DOF verdict).
    assert!(!judge.accepts(&p.steps, &samples, &ends));
    // A plan in which palm 1 only turns compiles, and its exports replay it.
    let block = PlanFile::from_json(&common::block_plan(30.0).to_string()).unwrap();
    let device = Device::FourDof(Box::new(FourDof::default_device()));
    let compiled = compile(&PalmPath::from_plan_file(&block), &device).unwrap();
    check_exports(&device, &block, &compiled, ["palm1", "palm2"]);
    assert!(file.steps.len() > 1);
}

#[test]
fn the_zebra_judge_builds_each_step_on_the_placements_it_kept_for_the_steps_before() {
    let (task, p, _) = planned("figure3");
    let (samples, ends) = trajectory(task, p).unwrap();
    let judge = ZebraJudge::new(ZebraCell::default_cell());
    // Step `k` alone, from where step `k - 1` left everything, as the planner hands it over.
    let alone = |k: usize| {
        let from = if k == 0 { 0 } else { ends[k - 1] };
        let end = vec![ends[k] - from];
        (&p.steps[k..=k], &samples[from..=ends[k]], end)
    };
    let at = |from: Option<usize>, to: usize| Lineage { from, to: Some(to) };
    let (steps, s, e) = alone(0);
    assert!(
        judge.accepts_at(at(None, 0), steps, s, &e),
        "the TILT fits somewhere"
    );
    // Step by step, the judge says what it says of the whole plan so far.
    let mut accepted = 1;
    for k in 1..p.steps.len() {
        let (steps, s, e) = alone(k);
        let chained = judge.accepts_at(at(Some(k - 1), k), steps, s, &e);
        let whole = judge.accepts(&p.steps[..=k], &samples[..=ends[k]], &ends[..=k]);
        assert_eq!(chained, whole, "step {k}");
        if !chained {
            break;
        }
        accepted += 1;
    }
    eprintln!("the judge accepts the first {accepted} steps");
    // Both verdicts come up: the plan's first steps fit, and it turns palm 1 round later.
    assert!(
        accepted >= 2 && accepted < p.steps.len(),
        "{accepted} steps"
    );
    // Nothing builds on a node it never accepted, and only a TILT starts a plan.
    let (steps, s, e) = alone(1);
    assert!(!judge.accepts_at(at(Some(1000), 1001), steps, s, &e));
    assert!(!judge.accepts_at(at(None, 1002), steps, s, &e));
    // The whole plan turns palm 1 round: no placement reaches it.
    assert!(!judge.accepts(&p.steps, &samples, &ends));
}

#[test]
fn bad_models_name_the_field() {
    let text = serde_json::to_string(&ZebraCell::default_cell()).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["arms"][0]["elbow"]["upper"] = serde_json::json!(-2.0);
    let e = ZebraCell::from_json(&v.to_string()).unwrap_err();
    assert!(e.to_string().starts_with("arms[0].elbow.upper:"), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["arms"][1]["wrist"]["name"] = serde_json::json!("left_wrist");
    let e = ZebraCell::from_json(&v.to_string()).unwrap_err();
    assert!(e.to_string().starts_with("arms[1].wrist.name:"), "{e}");
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["arms"][0]["forearm_mm"] = serde_json::json!(-1);
    let e = ZebraCell::from_json(&v.to_string()).unwrap_err();
    assert!(e.to_string().starts_with("arms[0].forearm_mm:"), "{e}");
    let e = FourDof::from_json("{\"name\": 1}").unwrap_err();
    assert!(e.to_string().starts_with("name:"), "{e}");
}

#[test]
fn the_command_line_compiles_writes_and_refuses_with_exit_codes() {
    let dir = std::env::temp_dir().join(format!("twopalm-zebra-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let Ok((_, zebra_file)) = zebra_planned("figure3") else {
        panic!("plan --device zebra finds no Figure 3 plan");
    };
    std::fs::write(dir.join("figure3.plan.json"), zebra_file.to_json()).unwrap();
    let (_, _, file) = planned("figure4");
    std::fs::write(dir.join("figure4.plan.json"), file.to_json()).unwrap();
    // The default model, as a file.
    let model = dir.join("zebra.json");
    std::fs::write(
        &model,
        serde_json::to_string(&ZebraCell::default_cell()).unwrap(),
    )
    .unwrap();
    let p = |f: &str| dir.join(f).display().to_string();
    let out = common::twopalm(&[
        "zebra",
        &p("figure3.plan.json"),
        "--model",
        &p("zebra.json"),
        "--yaml",
        &p("j.yaml"),
        "--csv",
        &p("j.csv"),
        "--urdf",
        &p("cell.urdf"),
    ]);
    assert!(out.contains("placement"), "{out}");
    for f in ["figure3.joints.json", "j.yaml", "j.csv", "cell.urdf"] {
        assert!(dir.join(f).exists(), "{f}: {out}");
    }
    let urdf = std::fs::read_to_string(dir.join("cell.urdf")).unwrap();
    urdf_rs::read_from_string(&urdf).unwrap();
    // The default cell cannot reach the plan found for any palms: exit 3, naming the step and
    // the joint.
    let err = common::twopalm_fails(&["zebra", &p("figure4.plan.json")], 3);
    let joints = ZebraCell::default_cell()
        .arms
        .map(|a| a.joints().map(|j| j.name.clone()));
    assert!(
        err.contains("step ") && joints.iter().flatten().any(|j| err.contains(j.as_str())),
        "{err}"
    );
    let err = common::twopalm_fails(&["zebra", &p("figure4.plan.json"), "--device", "4dof"], 3);
    assert!(err.contains("need more freedom"), "{err}");
    // Bad input: exit 1, naming the field.
    std::fs::write(dir.join("bad.json"), "{\"format\": \"twopalm-plan/1\"}").unwrap();
    let err = common::twopalm_fails(&["zebra", &p("bad.json")], 1);
    assert!(err.contains("task"), "{err}");
    let err = common::twopalm_fails(
        &["zebra", &p("figure4.plan.json"), "--model", &p("bad.json")],
        1,
    );
    assert!(err.contains("format"), "{err}");
    common::twopalm_fails(&["zebra", &p("figure4.plan.json"), "--device", "6dof"], 2);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_for_the_zebra_cell_gives_the_figure3_funnel_and_zebra_compiles_it() {
    // By default a funnel comes first, kept only if the cell executes it: Figure 3's left
    // corner tumbles the block straight onto its goal edge within the arms' reach.
    let dir = std::env::temp_dir().join(format!("twopalm-zebra-funnel-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = |name: &str| dir.join(name).display().to_string();
    let out = common::twopalm(&[
        "plan",
        "fixtures/figure3.json",
        "--device",
        "zebra",
        "-o",
        &p("z.plan.json"),
        "--svg",
        &p("z.svg"),
    ]);
    assert!(
        out.starts_with("figure3: a funnel plan of 4 steps"),
        "{out}"
    );
    let file = PlanFile::load(dir.join("z.plan.json").as_ref()).unwrap();
    let device = Device::Zebra(Box::new(ZebraCell::default_cell()));
    let compiled = compile(&PalmPath::from_plan_file(&file), &device).expect("the cell reaches it");
    assert_eq!(compiled.times_s.len(), file.trajectory.len());
    let said = common::twopalm(&[
        "zebra",
        &p("z.plan.json"),
        "-o",
        &p("z.ros.json"),
        "--csv",
        &p("z.csv"),
    ]);
    assert!(said.contains("wrote"), "{said}");
    // The plan's controller goes with the joints: one segment per step beside the ROS
    // trajectory, and per point in the CSV. The corner's tumble drives both palms by position.
    let segments: Vec<Palm2Segment> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("z.ros.palm2.json")).unwrap())
            .unwrap();
    assert_eq!(segments.len(), file.steps.len());
    for (s, step) in segments.iter().zip(&file.steps) {
        let c = step
            .controller
            .as_ref()
            .expect("the plan records its controller");
        assert_eq!((s.palm2, s.clearance_mm), (c.palm2, Some(c.clearance_mm)));
        assert_eq!(s.palm2, Palm2Control::Position);
    }
    let csv = std::fs::read_to_string(dir.join("z.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().ends_with(
        "palm2_control,palm2_stiffness_weights_per_mm,palm2_force_weights,palm2_normal_x,palm2_normal_y"
    ));
    assert!(lines.all(|l| l.contains(",position,,,")));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_for_the_four_dof_device_turns_the_paper_funnels_about_palm_1s_centre() {
    // The four-DOF device's palm 1 only turns about a fixed point, so the funnel's motions
    // are shifted to keep palm 1's centre in place: the corner turns about it, and the
    // cradle's REGRIP carries the part and palm 2 along while palm 1 turns.
    for (name, steps) in [("figure3", 4), ("figure4", 10)] {
        four_dof_funnel(name, steps);
    }
}

fn four_dof_funnel(name: &str, steps: usize) {
    let dir = std::env::temp_dir().join(format!("twopalm-4dof-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = |file: &str| dir.join(file).display().to_string();
    let out = common::twopalm(&[
        "plan",
        &format!("fixtures/{name}.json"),
        "--device",
        "4dof",
        "-o",
        &p("f.plan.json"),
        "--svg",
        &p("f.svg"),
    ]);
    assert!(
        out.starts_with(&format!("{name}: a funnel plan of {steps} steps")),
        "{out}"
    );
    assert!(out.contains("about palm 1's centre"), "{out}");
    let file = PlanFile::load(dir.join("f.plan.json").as_ref()).unwrap();
    assert_eq!(
        file.funnel.as_ref().and_then(|f| f.pivot.as_deref()),
        Some("palm1_centre")
    );
    let start = file.trajectory[0].palm1.clone().unwrap();
    for s in &file.trajectory {
        let p1 = s.palm1.as_ref().unwrap();
        assert!(
            (p1.x_mm - start.x_mm).hypot(p1.y_mm - start.y_mm) < 1e-9,
            "palm 1's centre moves at t = {} s",
            s.t_s
        );
    }
    let device = Device::FourDof(Box::new(FourDof::default_device()));
    compile(&PalmPath::from_plan_file(&file), &device).expect("the device follows it");
    let said = common::twopalm(&["zebra", &p("f.plan.json"), "--device", "4dof"]);
    assert!(said.contains("wrote"), "{said}");
    // `verify` builds it again from the corner the file records, pivot included.
    let verified = common::twopalm(&["verify", &p("f.plan.json"), "--trials", "0"]);
    assert_eq!(
        verified.matches("the part ends on its goal edge").count(),
        2,
        "in both engines: {verified}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn planning_for_a_device_builds_only_on_steps_it_can_execute() {
    let mut report = String::new();
    for name in ["figure3", "figure4"] {
        let task = Task::load(format!("fixtures/{name}.json").as_ref()).unwrap();
        let four_dof = FourDofJudge::new(FourDof::default_device());
        let results = [
            (
                "4dof",
                plan_judged(&task, &PlanOptions::default(), &four_dof)
                    .map(|p| PlanFile::new(&task, &p).unwrap()),
                Device::FourDof(Box::new(FourDof::default_device())),
            ),
            (
                "zebra",
                zebra_planned(name).clone().map(|(_, file)| file),
                Device::Zebra(Box::new(ZebraCell::default_cell())),
            ),
        ];
        for (device_name, result, device) in results {
            match result {
                // A plan made of accepted steps compiles to the device as a whole.
                Ok(file) => {
                    compile(&PalmPath::from_plan_file(&file), &device).unwrap();
                    report.push_str(&format!(
                        "{name}, {device_name}: a plan of {} steps\n",
                        file.steps.len()
                    ));
                }
                Err(PlanError::NotFound { stats, exhausted }) => {
                    assert!(stats.rejected > 0, "{name}: the judge rejected nothing");
                    report.push_str(&format!(
                        "{name}, {device_name}: no plan ({} configurations expanded, {} of {} \
                         judged steps rejected, exhausted: {exhausted}, nearest {:.0}° from the \
                         goal)\n",
                        stats.expanded, stats.rejected, stats.judged, stats.closest_deg
                    ));
                }
                Err(e) => panic!("{name}: {e}"),
            }
        }
    }
    insta::assert_snapshot!("device_planning", report);
}
