//! Funnel plans (`funnel`): a corner of the two palms tumbles the part, and a
//! frictionless cradle pivots palm 1 onto the goal edge. The engine judges them; these tests
//! assert what it says about both paper tasks, and the errors.

use std::path::Path;

use num_traits::ToPrimitive;
use twopalm::funnel::{
    funnel_plan, search_funnel, FunnelError, FunnelOptions, Pivot, Side, GRAVITY_TOLERANCE_DEG,
};
use twopalm::mechanics::{frictionless_holds, rational_direction};
use twopalm::sim::{execute, monte_carlo, ExecuteOptions, Perturbation, PerturbationModel};
use twopalm::task::Task;

fn task(name: &str) -> Task {
    Task::load(Path::new(&format!("fixtures/{name}.json"))).expect("the fixture loads")
}

/// The task of the benchmark corpus named `name`.
fn corpus_task(name: &str) -> Task {
    let quoted = format!(r#""name": "{name}""#);
    let line = std::fs::read_to_string("fixtures/corpus/tasks.jsonl")
        .unwrap()
        .lines()
        .find(|l| l.contains(&quoted))
        .expect("the corpus task")
        .to_string();
    Task::from_json(&line, "corpus").unwrap()
}

/// The Figure 3 corner: the wall at palm 1's left end, square to it.
fn figure3_options() -> FunnelOptions {
    FunnelOptions {
        side: Side::Left,
        corner_deg: 90.0,
        ..FunnelOptions::default()
    }
}

/// Runs the plan nominally and in the first `trials` worlds of seed 1; the nominal tracking
/// error and the successes.
fn judged(funnel: &twopalm::funnel::Funnel, trials: usize) -> ((f64, f64), usize) {
    let options = ExecuteOptions::default();
    let nominal = execute(&funnel.plan, &Perturbation::default(), &options).expect("it runs");
    assert!(nominal.succeeded(), "nominal world: {:?}", nominal.failure);
    let study = monte_carlo(
        &funnel.plan,
        &PerturbationModel::default(),
        trials,
        1,
        &options,
        &|| {},
    )
    .expect("it runs");
    (nominal.max_error, study.successes)
}

#[test]
fn figure4_tumbles_onto_edge_1_and_a_cradle_on_edge_0_turns_palm_1_onto_edge_2() {
    let t = task("figure4");
    let funnel = funnel_plan(&t, &FunnelOptions::default()).expect("a funnel plan");
    assert_eq!(funnel.tumbled_onto, 1);
    let c = funnel.cradle.as_ref().expect("edge 1 is not the goal");
    assert_eq!((c.palm2_edge, c.pivot), (0, 2));
    assert!(
        c.margin > 0.15,
        "the cradle's smallest normal force: {}",
        c.margin
    );
    let kinds: Vec<&str> = funnel.plan.steps.iter().map(|s| s.kind.as_str()).collect();
    assert_eq!(
        kinds,
        [
            "TUMBLE",
            "TUMBLE",
            "RELEASE",
            "MOVE",
            "APPROACH",
            "TURN",
            "REGRIP",
            "TURN",
            "RELEASE",
            "TILT BACK"
        ]
    );
    // Measured: 100 of 100 at seeds 1 and 2 (`twopalm verify`, docs/ROBUSTNESS.md); the
    // first 20 here.
    let ((mm, deg), successes) = judged(&funnel, 20);
    assert!(mm < 1.0 && deg < 1.0, "tracking {mm} mm, {deg}°");
    assert!(successes >= 19, "{successes} of 20");
}

/// The angle of an exact direction, from its vector alone.
fn angle_deg(v: &twopalm::task::Point) -> f64 {
    let f = |x: &num_rational::BigRational| x.to_f64().unwrap();
    f(&v[1]).atan2(f(&v[0])).to_degrees()
}

/// `a − b` in degrees, reduced to (−180, 180].
fn turn_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

#[test]
fn figure4_turns_to_the_exact_gravity_directions_its_cradle_was_checked_at() {
    let t = task("figure4");
    let funnel = funnel_plan(&t, &FunnelOptions::default()).expect("a funnel plan");
    let c = funnel.cradle.as_ref().expect("edge 1 is not the goal");
    let v = t.part.vertices();
    let n = v.len();
    let inward = |e: usize| {
        let (a, b) = (&v[e], &v[(e + 1) % n]);
        [&a[1] - &b[1], &b[0] - &a[0]]
    };
    // The orientation the part ends each step at, from the plan's trajectory.
    let theta_after = |kind: &str, nth: usize| {
        let step = funnel
            .plan
            .steps
            .iter()
            .filter(|s| s.kind == kind)
            .nth(nth)
            .expect("the step");
        funnel.plan.trajectory[step.trajectory_end].part.theta_deg
    };
    // θ puts gravity along −90° − θ in the part's frame: the TURN into the cradle ends with
    // gravity along the exact direction, and the TURN out along the exact release direction,
    // to f64 rounding (the search's own degree is 1.75·10⁻¹⁰° away).
    for (nth, exact) in [(0, &c.gravity), (1, &c.release_gravity)] {
        let turned_to = -90.0 - theta_after("TURN", nth);
        let d = turn_between(turned_to, angle_deg(exact.vector()));
        assert!(d.abs() < 1e-12, "TURN {nth}: {d}° from the exact direction");
        assert_eq!(exact.degrees(), angle_deg(exact.vector()));
    }
    // The exact directions are within the tolerance of the search's whole degrees.
    assert!((c.gravity.degrees() + 79.0).abs() <= GRAVITY_TOLERANCE_DEG);
    assert_eq!(c.release_tilt_deg, 12.0);
    // And they are the directions that hold: palm 2 on its span of edge 0 and palm 1 on
    // vertex 2 at either end of the pivot, strictly, at the exact gravity direction.
    let at = |k: i64| {
        let t = num_rational::BigRational::new(k.into(), 1000.into());
        let (a, b) = (&v[0], &v[1]);
        [&a[0] + &t * (&b[0] - &a[0]), &a[1] + &t * (&b[1] - &a[1])]
    };
    let span = c.palm2_span.map(|s| (s * 1000.0).round() as i64);
    assert_eq!(span, [0, 843]);
    // Edges 1 and 2, which palm 1 lies flush on, have irrational lengths (√360 and √657 mm):
    // their flushes have no rational tan-half, and the checks below take their exact normals
    // in the part's frame instead.
    for (e, length_sq) in [(1, 360), (2, 657)] {
        let [x, y] = inward(e);
        assert_eq!(
            &x * &x + &y * &y,
            num_rational::BigRational::from_integer(length_sq.into())
        );
    }
    for e in [1, 2] {
        let three = [
            (at(span[0]), inward(0)),
            (at(span[1]), inward(0)),
            (v[2].clone(), inward(e)),
        ];
        assert!(
            frictionless_holds(&three, c.gravity.vector(), true),
            "the pivot on edge {e}"
        );
    }
    // At the release, palm 1 flush on edge 2 and palm 2 on its span: three of the four
    // contacts hold the part at the exact release direction.
    let wedge = [
        (v[2].clone(), inward(2)),
        (v[3].clone(), inward(2)),
        (at(span[0]), inward(0)),
        (at(span[1]), inward(0)),
    ];
    let held = (0..4).any(|skip| {
        let three: Vec<_> = (0..4)
            .filter(|&i| i != skip)
            .map(|i| wedge[i].clone())
            .collect();
        let three: [_; 3] = three.try_into().unwrap();
        frictionless_holds(&three, c.release_gravity.vector(), false)
    });
    assert!(held, "the release");
}

#[test]
fn figure3_tumbles_straight_onto_its_goal_edge() {
    let t = task("figure3");
    let funnel = funnel_plan(&t, &figure3_options()).expect("a funnel plan");
    assert_eq!(funnel.tumbled_onto, 3);
    assert!(funnel.cradle.is_none());
    let ((mm, deg), successes) = judged(&funnel, 20);
    assert!(mm < 1.0 && deg < 1.0, "tracking {mm} mm, {deg}°");
    assert!(successes >= 19, "{successes} of 20");
}

#[test]
fn turning_about_palm_1s_centre_shifts_the_corner_and_keeps_the_palms_as_they_lie() {
    // The same corner, shifted at every sample so that palm 1's centre stays put: palm 1
    // turns through the same angles, and palm 2 lies to it exactly as before.
    let t = task("figure3");
    let crease = funnel_plan(&t, &figure3_options()).expect("a funnel plan");
    let centred = funnel_plan(
        &t,
        &FunnelOptions {
            pivot: Pivot::Palm1Centre,
            ..figure3_options()
        },
    )
    .expect("a funnel plan");
    assert_eq!(centred.tumbled_onto, 3);
    let (a, b) = (&crease.plan.trajectory, &centred.plan.trajectory);
    assert_eq!(a.len(), b.len());
    let origin = b[0].palm1.clone().unwrap();
    let mut moved = 0.0_f64;
    for (sa, sb) in a.iter().zip(b) {
        let (p1a, p1b) = (sa.palm1.as_ref().unwrap(), sb.palm1.as_ref().unwrap());
        assert!((p1a.phi_deg - p1b.phi_deg).abs() < 1e-12, "t = {}", sa.t_s);
        assert!((p1b.x_mm - origin.x_mm).hypot(p1b.y_mm - origin.y_mm) < 1e-9);
        moved = moved.max((p1a.x_mm - origin.x_mm).hypot(p1a.y_mm - origin.y_mm));
        match (&sa.palm2, &sb.palm2) {
            (Some(p2a), Some(p2b)) => {
                let da = [p2a.x_mm - p1a.x_mm, p2a.y_mm - p1a.y_mm];
                let db = [p2b.x_mm - p1b.x_mm, p2b.y_mm - p1b.y_mm];
                assert!(
                    (da[0] - db[0]).hypot(da[1] - db[1]) < 1e-9,
                    "t = {}",
                    sa.t_s
                );
                assert!((p2a.phi_deg - p2b.phi_deg).abs() < 1e-12);
            }
            (None, None) => {}
            _ => panic!("palm 2 comes and goes alike, t = {}", sa.t_s),
        }
    }
    // Turning about the crease, palm 1's centre swings far from where it starts.
    assert!(
        moved > 50.0,
        "palm 1's centre moves {moved} mm about the crease"
    );
}

#[test]
fn a_tumble_onto_an_edge_away_from_the_goal_is_an_error() {
    // The Figure 3 block tipped the other way stands on edge 1, opposite its goal edge 3.
    let t = task("figure3");
    let o = FunnelOptions {
        side: Side::Right,
        ..figure3_options()
    };
    match funnel_plan(&t, &o) {
        Err(FunnelError::NotNextToGoal { edge: 1, goal: 3 }) => {}
        other => panic!("expected NotNextToGoal, got {other:?}"),
    }
}

#[test]
fn bad_options_name_the_field() {
    let t = task("figure4");
    let cases: [(&str, FunnelOptions); 8] = [
        (
            "corner_deg",
            FunnelOptions {
                corner_deg: 0.0,
                ..Default::default()
            },
        ),
        (
            "corner_deg",
            FunnelOptions {
                corner_deg: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "turn_deg",
            FunnelOptions {
                turn_deg: 200.0,
                ..Default::default()
            },
        ),
        (
            "from_crease_mm",
            FunnelOptions {
                from_crease_mm: -1.0,
                ..Default::default()
            },
        ),
        (
            // The 60° wall leans over the block: 8 mm from the crease, vertex 2 would start
            // inside palm 2.
            "from_crease_mm",
            FunnelOptions {
                from_crease_mm: 8.0,
                ..Default::default()
            },
        ),
        (
            "wall_gap_mm",
            FunnelOptions {
                wall_gap_mm: 1e3,
                ..Default::default()
            },
        ),
        (
            "turn_rate_deg_s",
            FunnelOptions {
                turn_rate_deg_s: 0.0,
                ..Default::default()
            },
        ),
        (
            "turn_rate_deg_s",
            FunnelOptions {
                turn_rate_deg_s: 91.0,
                ..Default::default()
            },
        ),
    ];
    for (field, o) in cases {
        match funnel_plan(&t, &o) {
            Err(FunnelError::BadOption { field: f, reason }) => {
                assert_eq!(f, field, "{reason}")
            }
            other => panic!("{field}: expected BadOption, got {other:?}"),
        }
    }
}

#[test]
fn the_exact_cradle_test_tells_a_cradle_from_a_ledge() {
    // The Figure 4 cradle: palm 2 flush on edge 0, palm 1 on vertex 2 with the normal of
    // edge 1 (the pivot's start); gravity at −71° in the part holds it, gravity at +109°
    // (the other way) does not.
    let t = task("figure4");
    let v = t.part.vertices();
    let inward = |e: usize| {
        let (a, b) = (&v[e], &v[(e + 1) % v.len()]);
        [&a[1] - &b[1], &b[0] - &a[0]]
    };
    let three = [
        (v[0].clone(), inward(0)),
        (v[1].clone(), inward(0)),
        (v[2].clone(), inward(1)),
    ];
    assert!(frictionless_holds(&three, &rational_direction(-71.0), true));
    assert!(!frictionless_holds(
        &three,
        &rational_direction(109.0),
        false
    ));
}

#[test]
fn trying_corners_finds_both_paper_funnels() {
    // The side that tips the part towards the goal the shorter way round is tried first:
    // Figure 4 goes two edges round to the right, Figure 3 one to the left, whose 60°
    // corners (three turns) give no plan that works nominally. Each corner turns fast first:
    // Figure 3's 90° corner keeps that, while Figure 4's block, tumbled at 30°/s, lands
    // nominally but not in every perturbed world, so its corner is tried again at 10°/s.
    for (name, side, corner_deg, rate, corners_tried) in [
        ("figure4", Side::Right, 60.0, 10.0, 2),
        ("figure3", Side::Left, 90.0, 30.0, 4),
    ] {
        let mut tried = 0;
        let judged = search_funnel(
            &task(name),
            &FunnelOptions::default(),
            10,
            &|_| true,
            &mut |_, _| tried += 1,
        )
        .expect("a funnel");
        let (funnel, k) = (judged.funnel, judged.successes);
        assert_eq!(judged.runs, 20, "ten runs in each of the two engines");
        let o: FunnelOptions = funnel.plan.funnel.as_ref().unwrap().try_into().unwrap();
        assert_eq!(
            (o.side, o.corner_deg, o.turn_deg, o.turn_rate_deg_s),
            (side, corner_deg, 120.0, rate),
            "{name}"
        );
        assert_eq!(k, 20, "{name}: {k} of 20 after {tried} corners");
        assert_eq!(tried, corners_tried, "{name}: corners tried");
    }
}

#[test]
fn a_part_on_a_table_is_refused() {
    let t = task("figure3_table");
    assert!(matches!(
        funnel_plan(&t, &figure3_options()),
        Err(FunnelError::StartsOnTable)
    ));
    assert!(matches!(
        search_funnel(&t, &FunnelOptions::default(), 1, &|_| true, &mut |_, _| {}),
        Err(FunnelError::StartsOnTable)
    ));
}

#[test]
fn a_corner_that_leans_over_the_part_starts_it_farther_from_the_crease() {
    // A corpus task, the Figure 4 part resting on edge 3 to be stood on edge 2, at μ 0.5 at
    // both palms: its funnel's wall leans over the part, and at the default 20 mm from the
    // crease the part would start inside it.
    let task = corpus_task("figure4-0.5-0.5-e3-e1");
    let judged = search_funnel(
        &task,
        &FunnelOptions::default(),
        10,
        &|_| true,
        &mut |_, _| {},
    )
    .expect("a funnel");
    assert!(judged.always_succeeded(), "{} of 20", judged.successes);
    let o: FunnelOptions = judged
        .funnel
        .plan
        .funnel
        .as_ref()
        .unwrap()
        .try_into()
        .unwrap();
    assert!(
        o.corner_deg < 90.0,
        "a corner that leans over the part: {o:?}"
    );
    assert!(
        o.from_crease_mm > FunnelOptions::default().from_crease_mm,
        "the part starts farther from the crease: {o:?}"
    );
    let closer = FunnelOptions {
        from_crease_mm: FunnelOptions::default().from_crease_mm,
        ..o.clone()
    };
    match funnel_plan(&task, &closer) {
        Err(FunnelError::BadOption { field, reason }) => {
            assert_eq!(field, "from_crease_mm", "{reason}");
            assert!(reason.contains("from palm 2's wall"), "{reason}");
        }
        other => panic!("expected the part inside the wall at 20 mm, got {other:?}"),
    }
    // A millimetre more than the least whole number of millimetres that clears the wall:
    // one less still clears it, two less do not.
    for (less, clears) in [(1.0, true), (2.0, false)] {
        let nearer = FunnelOptions {
            from_crease_mm: o.from_crease_mm - less,
            ..o.clone()
        };
        let refused = matches!(
            funnel_plan(&task, &nearer),
            Err(FunnelError::BadOption {
                field: "from_crease_mm",
                ..
            })
        );
        assert_eq!(refused, !clears, "at {} mm", nearer.from_crease_mm);
    }
}

#[test]
fn a_corner_whose_tumble_cuts_into_the_part_is_refused() {
    // A corpus slab, 100 by 8 mm, stood up from its short edge 3 onto its long edge 0 at
    // μ 0.8/0.3. With the wall at palm 1's left end at 60°, 60 mm out, the engine's own
    // nominal tumble (whose poses are the plan's) brings palm 2 0.011 mm into the part at
    // sample 178: a plan that commands interference is not emitted.
    let task = corpus_task("slab-100x8-0.8-0.3-e3-e0");
    let o = FunnelOptions {
        side: Side::Left,
        corner_deg: 60.0,
        from_crease_mm: 60.0,
        ..FunnelOptions::default()
    };
    match funnel_plan(&task, &o) {
        Err(FunnelError::Clearance(why)) => {
            assert!(why.contains("step 0, trajectory[178]"), "{why}");
            assert!(why.contains("palm 2 cuts"), "{why}");
        }
        other => panic!("expected the clearance refused, got {other:?}"),
    }
    // The search goes on to a corner that keeps its clearance.
    let judged = search_funnel(
        &task,
        &FunnelOptions::default(),
        10,
        &|_| true,
        &mut |_, _| {},
    )
    .expect("a funnel");
    twopalm::check::check_clearance(&judged.funnel.plan, &task).expect("its clearance kept");
    let found: FunnelOptions = judged
        .funnel
        .plan
        .funnel
        .as_ref()
        .unwrap()
        .try_into()
        .unwrap();
    assert_ne!(found, o, "not the corner refused");
}
