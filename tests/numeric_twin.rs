//! The numeric twin: the whole pipeline with every predicate decided in plain f64
//! (`KernelChoice::F64`), against the same pipeline with the exact kernel. The exact checker
//! judges the twin's plans and certificates, whatever kernel made them.

use num_bigint::BigInt;
use num_rational::BigRational;
use twopalm::algebra::{Angle, ExactKernel, F64Kernel, KernelChoice};
use twopalm::arrangement::Slice;
use twopalm::mechanics::{edge_rest, edge_rest_by, ContactKind, EdgeRest, Scene};
use twopalm::plan::{
    certify, certify_by, check, check_plan, MotionCache, PlanFile, Rejection, Step,
};
use twopalm::search::{plan, planner_start, PlanError, PlanOptions, SliceStack};
use twopalm::task::Task;

fn load(name: &str) -> Task {
    Task::load(format!("fixtures/{name}.json").as_ref()).unwrap()
}

fn f64_options() -> PlanOptions {
    PlanOptions {
        kernel: KernelChoice::F64,
        ..PlanOptions::default()
    }
}

/// On both paper tasks the twin never gets past the TILT: at every catch the exact planner
/// accepts, palm 1 lies flush on the start edge, a tie of two vertices' heights that f64
/// rounds away, so f64 puts palm 1 on one vertex and finds no catch. This is what happens;
/// were f64 to see the tie, the twin would plan and this test would fail.
#[test]
fn the_f64_twin_finds_no_catch_on_either_paper_task() {
    for name in ["figure3", "figure4"] {
        let task = load(name);
        let (catches, _) = planner_start(&task, &PlanOptions::default()).unwrap();
        assert!(!catches.is_empty(), "{name}: the exact planner catches");
        let f64_cache = MotionCache::with_kernel(&task, KernelChoice::F64);
        for (catch, _, _) in &catches {
            let (_, exact) = MotionCache::new(&task).outcome(catch).unwrap();
            let (_, f) = f64_cache.outcome(catch).unwrap();
            assert_eq!(exact[0], ContactKind::Edge(task.start_edge), "{name}");
            assert!(matches!(f[0], ContactKind::Vertex(_)), "{name}: f64 {f:?}");
        }
        match plan(&task, &f64_options()) {
            Err(PlanError::NoCatch(_)) => {}
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// Each cache answers with its own kernel, at the same configuration, in either order: a
/// cache never hands one kernel's answer to the other.
#[test]
fn caches_and_slices_keep_their_kernel() {
    let task = load("figure3");
    let (catches, _) = planner_start(&task, &PlanOptions::default()).unwrap();
    let c = &catches[0].0;
    let scene =
        Scene::two_palms(&task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone()).unwrap();
    let exact = scene.static_outcome::<ExactKernel>();
    let f = scene.static_outcome::<F64Kernel>();
    assert_ne!(
        exact.contacts, f.contacts,
        "a configuration where they differ"
    );
    for kernels in [
        [KernelChoice::Exact, KernelChoice::F64],
        [KernelChoice::F64, KernelChoice::Exact],
    ] {
        for kernel in kernels {
            let cache = MotionCache::with_kernel(&task, kernel);
            assert_eq!(cache.kernel(), kernel);
            let want = if kernel.is_exact() { &exact } else { &f };
            let got = cache.outcome(c).unwrap();
            assert_eq!((got.0, &got.1), (want.label(), &want.contacts), "{kernel}");
        }
    }
    let stack = SliceStack::with_orientations(&task, &[], KernelChoice::F64);
    assert_eq!(stack.kernel(), KernelChoice::F64);
    assert_eq!(stack.slice(0).unwrap().kernel(), KernelChoice::F64);
    assert_eq!(
        SliceStack::new(&task).slice(0).unwrap().kernel(),
        KernelChoice::Exact
    );
}

/// The Figure 20 slice decomposed with f64 labels has the exact slice's cells (events and
/// sections are exact either way) and, at those generic sample points, the same labels.
#[test]
fn the_f64_figure20_slice_has_the_exact_cells_and_labels() {
    let task = load("figure18");
    let theta = Angle::from_degrees(20.0).angle;
    let exact = Slice::new(&task, theta.clone()).unwrap();
    let f = Slice::with_kernel(&task, theta, KernelChoice::F64).unwrap();
    assert_eq!(f.kernel(), KernelChoice::F64);
    assert_eq!(exact.cells.len(), f.cells.len());
    for (a, b) in exact.cells.iter().zip(&f.cells) {
        assert_eq!(a.sample, b.sample);
        assert_eq!(a.label, b.label, "cell {}", a.id);
    }
    assert_eq!(exact.regions.len(), f.regions.len());
}

/// A motion certified with f64 labels carries f64's answer, and the exact motion checker
/// refuses a certificate it would not give: the first REGRIP or ROTATE of the exact Figure 3
/// plan starts at the catch, where f64 sees no equilibrium.
#[test]
fn an_f64_certificate_is_judged_exactly() {
    let task = load("figure3");
    let p = plan(&task, &PlanOptions::default()).unwrap();
    let Some(Step::Move { motion, .. }) = p.steps.get(1) else {
        panic!("the plan's second step is a motion: {:?}", p.steps.get(1));
    };
    let exact = certify(&task, motion).unwrap();
    check(&task, motion, &exact).unwrap();
    match certify_by(&task, motion, KernelChoice::F64) {
        Err(Rejection::LeavesEquilibrium { piece: -1, .. }) => {}
        other => panic!("{other:?}"),
    }
}

/// The rest test's signs go through the kernel: with μ exactly at the tilt's friction limit
/// (|cos φ| = μ·sin φ, so the part slides), the exact kernel always says so, and plain f64,
/// rounding both sides, says it rests at some of these angles.
#[test]
fn edge_rest_by_f64_misjudges_the_friction_limit() {
    let task = load("figure3");
    let mut wrong = 0;
    // Palm tilts from 12° to 78°, inside the range where the part does not tip.
    for k in 12..=88 {
        let t = BigRational::new(BigInt::from(k), BigInt::from(97));
        let one = BigRational::from_integer(1.into());
        let mu = (&one - &t * &t) / (BigRational::from_integer(2.into()) * &t);
        let phi = Angle::from_tan_half(t);
        assert_eq!(
            edge_rest(&task.part, 0, &phi, &mu),
            Some(EdgeRest::Slides),
            "k = {k}"
        );
        let f = edge_rest_by(KernelChoice::F64, &task.part, 0, &phi, &mu);
        wrong += usize::from(f != Some(EdgeRest::Slides));
    }
    println!("plain f64 misjudges {wrong} of 77 limit tilts");
    assert!(wrong > 0);
}

/// A plan file says which kernel planned it when that is not the exact kernel, and reads it
/// back; an exact plan's file has no such field, so exact plan files are as they were.
#[test]
fn the_plan_file_records_a_non_exact_kernel() {
    let task = load("figure3");
    let mut p = plan(&task, &PlanOptions::default()).unwrap();
    let exact = PlanFile::new(&task, &p).unwrap().to_json();
    assert!(!exact.contains("\"kernel\""));
    p.kernel = KernelChoice::F64;
    let file = PlanFile::new(&task, &p).unwrap();
    let text = file.to_json();
    assert!(text.contains("\"kernel\": \"f64\""), "{}", &text[..400]);
    let schema: serde_json::Value =
        serde_json::from_str(include_str!("../schemas/plan.schema.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(jsonschema::validator_for(&schema).unwrap().is_valid(&json));
    let back = PlanFile::from_json(&text).unwrap();
    assert_eq!(back.kernel, KernelChoice::F64);
    // Its steps are the exact plan's, so the exact re-check accepts it.
    let (_, again) = back.check().unwrap();
    assert_eq!(again.kernel, KernelChoice::F64);
}

/// A quadrilateral from `twopalm generate --count 400 --seed 2` (line 103) that the twin plans,
/// but whose plan the exact checker refuses: at the end of one REGRIP the f64 kernel's label is
/// not the exact one, so that certificate is not the motion's. The exact planner's plan of the
/// same task passes. (Of the 400, it is the one whose twin plan the checker refuses.)
const QUAD: &str = r#"{"name": "gen-2-103", "part": {"vertices_mm": [[26, 0], [25, 11], [18, 30], [-26, 0]]}, "friction": {"palm1": 0.65, "palm2": 0.43}, "start_edge": 3, "goal_edge": 1}"#;

#[test]
fn the_exact_checker_refuses_an_f64_plan_with_a_wrong_certificate() {
    let task = Task::from_json(QUAD, "gen-2-103").unwrap();
    let exact = plan(&task, &PlanOptions::default()).unwrap();
    check_plan(&task, &exact).unwrap();
    let twin = plan(&task, &f64_options()).unwrap();
    assert_eq!(twin.kernel, KernelChoice::F64);
    let refusal = check_plan(&task, &twin).unwrap_err();
    assert_eq!((refusal.step, refusal.name), (29, "REGRIP"), "{refusal}");
    assert!(
        refusal.reason.contains("the labels at the ends differ"),
        "{refusal}"
    );
}
