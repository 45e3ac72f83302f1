//! The caused-motion certificate of a static hold under the palm controller
//! (docs/MECHANICS.md §10): three grips where two contact modes are both consistent, each
//! refused with the competing mode named; the Figure 3 block as the committed robust plan grips
//! it, certified; and the certified squeeze interval against an independent exact solve of the
//! sticking forces.

use std::path::Path;
use std::sync::OnceLock;

use num_rational::BigRational;
use num_traits::{Signed, Zero};
use proptest::prelude::*;

use twopalm::algebra::{Angle, ExactKernel};
use twopalm::mechanics::{
    certify_hold, competing_modes, squeeze_interval, CompetingMode, ContactKind, ContactMode,
    HoldFailure, PalmController, PointMode, Scene, SlipDir, Support, Surface,
};
use twopalm::plan::{Config, PlanFile, Step};
use twopalm::task::{Part, Task};

const ROBUST: &str = "tests/plans/figure3_robust.plan.json";

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

fn controller(lo: BigRational, hi: BigRational) -> PalmController {
    PalmController::new(lo, hi, q(1, 10)).unwrap()
}

/// A 20 mm square standing on a corner: vertices right, top, left, bottom (0 to 3), each 10 mm
/// from the centre of mass, so the left and right corners lie at its height.
fn diamond() -> Part {
    let v = |x: i64, y: i64| [q(x, 1), q(y, 1)];
    Part::from_vertices(vec![v(10, 0), v(0, 10), v(-10, 0), v(0, -10)], None, None).unwrap()
}

fn scene(part: Part, phi: [Angle; 2], mu: [BigRational; 2]) -> Scene {
    let [phi1, phi2] = phi;
    let [mu1, mu2] = mu;
    Scene::new(
        part,
        Angle::zero(),
        vec![
            Surface {
                support: Support::Palm1,
                phi: phi1,
                mu: mu1,
            },
            Surface {
                support: Support::Palm2,
                phi: phi2,
                mu: mu2,
            },
        ],
    )
    .unwrap()
}

fn mode(surface: usize, vertex: usize, mode: PointMode) -> ContactMode {
    ContactMode {
        surface,
        vertex,
        mode,
    }
}

/// A 40 × 20 mm block, its centre of mass at its centre: vertices lower left, lower right,
/// upper right, upper left (0 to 3).
fn block() -> Part {
    let v = |x: i64, y: i64| [q(x, 1), q(y, 1)];
    Part::from_vertices(
        vec![v(-20, -10), v(20, -10), v(20, 10), v(-20, 10)],
        None,
        None,
    )
    .unwrap()
}

/// Every competing mode of `s` over `range`, each with the squeeze it was found at.
fn every_competitor(s: &Scene, range: &PalmController) -> Vec<(Vec<ContactMode>, BigRational)> {
    competing_modes(s, range)
        .unwrap()
        .into_iter()
        .map(|m| (m.modes, m.squeeze))
        .collect()
}

fn competing(result: Result<impl std::fmt::Debug, HoldFailure>) -> CompetingMode {
    match result {
        Err(HoldFailure::Competing(c)) => c,
        other => panic!("expected a competing mode, got {other:?}"),
    }
}

/// (1) A wedge. Palm 1's normal at tan(φ₁/2) = 1/3 (sin φ₁ = 3/5) and palm 2's mirrored,
/// tan(φ₂/2) = 3: a V opening upwards whose sides stand 53° from horizontal, steeper than the
/// friction angle of μ = 1/2 lets them wedge for ever. The diamond sits in it on its left and
/// right corners. Sticking holds for squeezes in [1/2, 5/2]; at 5/2 palm 2 presses so hard that
/// the part is also squeezed out, sliding up palm 1 while palm 2 gives way: both modes are
/// consistent, and a range reaching 5/2 is refused, naming the slide.
#[test]
fn a_wedged_part_squeezed_hard_may_stay_or_be_squeezed_out() {
    let s = scene(
        diamond(),
        [Angle::from_tan_half(q(1, 3)), Angle::from_tan_half(q(3, 1))],
        [q(1, 2), q(1, 2)],
    );
    let interval = squeeze_interval(&s).unwrap().unwrap();
    assert_eq!(
        (interval.min.clone(), interval.max.clone()),
        (q(1, 2), Some(q(5, 2)))
    );
    let range = controller(q(1, 1), q(5, 2));
    let c = competing(certify_hold(&s, &range));
    // Up palm 1 is +t₁ = (−3/5, 4/5). The first competitor found turns the part about its
    // corner on palm 2, which sticks there while palm 2 gives way along its normal.
    assert_eq!(
        c.modes,
        [
            mode(0, 2, PointMode::Slips(SlipDir::Plus)),
            mode(1, 0, PointMode::Sticks),
        ]
    );
    assert_eq!(c.squeeze, q(5, 2));
    assert_eq!(
        c.to_string(),
        "palm 1's vertex 2 slides +t, palm 2's vertex 0 sticks"
    );
    // Every competitor, all at 5/2, where both frictions saturate: the turn about palm 2's
    // corner above, its mirror image (the turn about palm 1's corner, palm 2's corner sliding
    // up it, which is −t₂, t₂ = (−3/5, −4/5)), and the part squeezed straight out, up both
    // palms. Nothing else: with both corners sticking the part could only turn about palm 1's,
    // moving palm 2's corner straight up, and palm 2 gives way only along its normal, which is
    // not vertical; separating from either palm leaves the weight unbalanced.
    assert_eq!(
        every_competitor(&s, &range),
        [
            (
                vec![
                    mode(0, 2, PointMode::Slips(SlipDir::Plus)),
                    mode(1, 0, PointMode::Sticks),
                ],
                q(5, 2)
            ),
            (
                vec![
                    mode(0, 2, PointMode::Sticks),
                    mode(1, 0, PointMode::Slips(SlipDir::Minus)),
                ],
                q(5, 2)
            ),
            (
                vec![
                    mode(0, 2, PointMode::Slips(SlipDir::Plus)),
                    mode(1, 0, PointMode::Slips(SlipDir::Minus)),
                ],
                q(5, 2)
            ),
        ]
    );
    // Short of 5/2 the wedge is certified, with the whole interval.
    let ok = certify_hold(&s, &controller(q(1, 1), q(2, 1))).unwrap();
    assert_eq!(ok.interval, interval);
    assert_eq!(ok.interval.width(), Some(q(2, 1)));
    assert_eq!(
        ok.tolerance_mm(&controller(q(1, 1), q(2, 1))),
        Some(q(20, 1))
    );
}

/// (2) Stick or slide under a squeeze. The diamond between two upright palms, palm 1 (μ = 1/2)
/// on the left and palm 2 (μ = 1) on the right: the torque about the centre of mass splits the
/// weight evenly between the two frictions, so palm 1, the slipperier, needs a squeeze of 1 to
/// hold its half. A range across that threshold is refused: at exactly 1 the part may also
/// turn about palm 2's corner, palm 1's corner sliding down.
#[test]
fn a_squeeze_range_across_the_slip_threshold_may_stick_or_slide() {
    let s = scene(
        diamond(),
        [Angle::zero(), Angle::from_degrees(180.0).angle],
        [q(1, 2), q(1, 1)],
    );
    let interval = squeeze_interval(&s).unwrap().unwrap();
    assert_eq!(
        (interval.min.clone(), interval.max.clone()),
        (q(1, 1), None)
    );
    let range = controller(q(3, 4), q(2, 1));
    let c = competing(certify_hold(&s, &range));
    // Down palm 1 is −t₁, t₁ = (0, 1).
    assert_eq!(
        c.modes,
        [
            mode(0, 2, PointMode::Slips(SlipDir::Minus)),
            mode(1, 0, PointMode::Sticks),
        ]
    );
    assert_eq!(c.squeeze, q(1, 1));
    // It is the only competitor: sliding on both palms at once cannot balance the torque.
    assert_eq!(competing_modes(&s, &range).unwrap(), [c]);
    // Above the threshold the grip is caused; below it nothing quasi-static is consistent.
    assert!(certify_hold(&s, &controller(q(3, 2), q(4, 1))).is_ok());
    assert_eq!(
        certify_hold(&s, &controller(q(1, 4), q(3, 4))),
        Err(HoldFailure::PlannedFails {
            interval: Some(Box::new(interval))
        })
    );
}

/// (3) Loose between the palms. The Figure 3 block lying on a horizontal palm 1, palm 2
/// upright and flush on its right end. A squeeze range reaching 0 lets palm 1 hold the block
/// alone while palm 2 drifts away from it, as consistent as the planned hold.
#[test]
fn a_part_loose_between_the_palms_may_lose_palm_2() {
    let task = Task::load(Path::new("fixtures/figure3.json")).unwrap();
    let s = Scene::two_palms(
        &task,
        Angle::zero(),
        Angle::from_degrees(90.0).angle,
        Angle::from_degrees(180.0).angle,
    )
    .unwrap();
    assert_eq!(
        s.static_outcome::<ExactKernel>().contacts,
        [ContactKind::Edge(0), ContactKind::Edge(1)]
    );
    let c = competing(certify_hold(&s, &controller(q(0, 1), q(1, 10))));
    assert_eq!(
        c.modes,
        [
            mode(0, 0, PointMode::Sticks),
            mode(0, 1, PointMode::Sticks),
            mode(1, 1, PointMode::Separates),
            mode(1, 2, PointMode::Separates),
        ]
    );
    assert!(c.squeeze.is_zero());
    // Pressing at least a little, palm 2 cannot leave, and the hold is caused up to the squeeze
    // palm 1's friction can resist: f ≤ μ₁·(1 + μ₂·f), palm 2's friction pressing the block
    // down onto palm 1, so f ≤ μ₁/(1 − μ₁μ₂) = 0.287/0.76753.
    let ok = certify_hold(&s, &controller(q(1, 100), q(1, 10))).unwrap();
    assert_eq!(ok.interval.min, q(0, 1));
    assert_eq!(ok.interval.max, Some(q(28700, 76753)));
}

/// (4) Where the kinematics decide. A 40 × 20 mm block flush against an upright palm 1 on its
/// left edge (vertices 3 above, 0 below), palm 2 under its lower right corner (vertex 1)
/// at tan(φ₂/2) = 2, so n₂ = (−3/5, 4/5), sloping 37° up to the left; μ = 1/2 on both. The
/// one competitor, at the sticking interval's end 9/10, turns the block about palm 2's
/// corner, its upper left corner sliding down palm 1 and its lower left one leaving it.
/// Turning about its lower left corner instead (the upper one lifting off palm 1, ω < 0)
/// drives the lower right corner down palm 2's slope. Palm 2's friction then points up the
/// slope, and the torque balances only at N = 5/11, where palm 1's corner would need a
/// tangential force of 1/2 against a normal force of 1/11, outside its cone. With the
/// friction down the slope the forces do balance, at N = 1 on palm 1's cone edge, but that
/// needs the corner to slide up the slope, which no turn about the lower left corner does,
/// and palm 2 moves only along its normal. Only the velocities tell the two apart.
#[test]
fn a_turn_the_velocities_forbid_is_not_a_competitor() {
    let s = scene(
        block(),
        [Angle::zero(), Angle::from_tan_half(q(2, 1))],
        [q(1, 2), q(1, 2)],
    );
    assert_eq!(
        s.static_outcome::<ExactKernel>().contacts,
        [ContactKind::Edge(3), ContactKind::Vertex(1)]
    );
    let interval = squeeze_interval(&s).unwrap().unwrap();
    assert_eq!((interval.min, interval.max), (q(9, 10), None));
    assert_eq!(
        every_competitor(&s, &controller(q(1, 20), q(8, 1))),
        [(
            vec![
                mode(0, 3, PointMode::Slips(SlipDir::Minus)),
                mode(0, 0, PointMode::Separates),
                mode(1, 1, PointMode::Sticks),
            ],
            q(9, 10)
        )]
    );
}

/// (5) A slide the velocities allow. The same block against the same upright palm 1, palm 2
/// now above its upper right corner (vertex 2) at tan(φ₂/2) = −3, so n₂ = (−4/5, −3/5);
/// μ = 1/2 on both. Sticking holds from a squeeze of 20/7 up. Just there the block may also
/// slide straight down palm 1, both left corners sliding, while palm 2 gives way along its
/// normal and the upper right corner slides along it: with friction against each slide,
/// palm 1's force is N₁(1, 1/2) and palm 2's N(−11/10, −1/5); across, N₁ = 11N/10, and up,
/// N₁/2 − N/5 = 1, so N = 20/7, and the torque is balanced by splitting palm 1's force 7 : 15
/// between its upper and lower corners. It is the one competitor.
#[test]
fn a_slide_the_velocities_allow_is_a_competitor() {
    let s = scene(
        block(),
        [Angle::zero(), Angle::from_tan_half(q(-3, 1))],
        [q(1, 2), q(1, 2)],
    );
    assert_eq!(
        s.static_outcome::<ExactKernel>().contacts,
        [ContactKind::Edge(3), ContactKind::Vertex(2)]
    );
    let interval = squeeze_interval(&s).unwrap().unwrap();
    assert_eq!((interval.min, interval.max), (q(20, 7), None));
    assert_eq!(
        every_competitor(&s, &controller(q(1, 20), q(8, 1))),
        [(
            vec![
                mode(0, 3, PointMode::Slips(SlipDir::Minus)),
                mode(0, 0, PointMode::Slips(SlipDir::Minus)),
                mode(1, 2, PointMode::Slips(SlipDir::Plus)),
            ],
            q(20, 7)
        )]
    );
}

/// The grips inside the robust Figure 3 plan's REGRIPs: each piece's sample of each REGRIP,
/// with the step's number and the configuration it starts at, loaded and checked once for
/// every test and case.
fn regrip_grips() -> &'static [(usize, Config, Config)] {
    static GRIPS: OnceLock<Vec<(usize, Config, Config)>> = OnceLock::new();
    GRIPS.get_or_init(load_regrip_grips)
}

fn load_regrip_grips() -> Vec<(usize, Config, Config)> {
    let file = PlanFile::load(Path::new(ROBUST)).expect("the plan file parses");
    let (_, plan) = file.check().expect("the plan file holds for its task");
    let mut out = Vec::new();
    for (k, s) in plan.steps.iter().enumerate() {
        if let Step::Move {
            motion,
            certificate,
        } = s
        {
            for piece in &certificate.pieces {
                out.push((k, motion.at(&piece.sample), motion.start.clone()));
            }
        }
    }
    out
}

fn figure3_scene(c: &Config) -> Scene {
    let task = Task::load(Path::new("fixtures/figure3.json")).unwrap();
    Scene::two_palms(&task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone()).unwrap()
}

/// The first REGRIP of the robust plan turns palm 1 clockwise from flush on edge 0 (≈ 60°)
/// with the block at θ ≈ −30° and palm 2 at ≈ 154° on vertex 2. Inside its first piece palm 1
/// touches vertex 0 alone, and the squeeze interval there is certified for a controller
/// pressing anywhere in its middle half.
#[test]
fn the_figure3_regrip_grip_is_caused_over_its_squeeze_interval() {
    let grips = regrip_grips();
    assert_eq!(grips.len(), 6, "three REGRIPs of two pieces");
    let (k, config, start) = &grips[0];
    assert_eq!(*k, 3);
    let s = figure3_scene(config);
    assert_eq!(
        s.static_outcome::<ExactKernel>().contacts,
        [ContactKind::Vertex(0), ContactKind::Vertex(2)]
    );
    let interval = squeeze_interval(&s).unwrap().expect("the grip holds");
    let max = interval.max.clone().expect("a bounded interval");
    let quarter = (&max - &interval.min) / q(4, 1);
    let range = controller(&interval.min + &quarter, &max - &quarter);
    let certificate = certify_hold(&s, &range).unwrap();
    assert_eq!(certificate.interval, interval);
    // Every other mode was refuted: the 4² − 1 other combinations of the two vertices'
    // modes (stick, slide either way, separate), and all sticking while the part turns
    // either way.
    assert_eq!(certificate.modes_refuted, 4 * 4 - 1 + 2);
    eprintln!(
        "step {k}: squeeze interval {interval} ≈ [{:.4}, {:.4}] weights, width {:.4}, {} modes refuted",
        f(&interval.min),
        f(&max),
        f(&(&max - &interval.min)),
        certificate.modes_refuted
    );
    // The ends are where a contact reaches its cone's edge: a range reaching either is
    // refused with a slide.
    let c = competing(certify_hold(
        &s,
        &controller(interval.min.clone(), max.clone()),
    ));
    assert!(c
        .modes
        .iter()
        .any(|m| matches!(m.mode, PointMode::Slips(_))));
    // At the REGRIP's start palm 1 lies flush on edge 0: three contact points, so the forces
    // are no longer determined by the squeeze, and the interval is reported as it is.
    let flush = figure3_scene(start);
    assert_eq!(
        flush.static_outcome::<ExactKernel>().contacts,
        [ContactKind::Edge(0), ContactKind::Vertex(2)]
    );
    let at_start = squeeze_interval(&flush).unwrap().expect("the grip holds");
    eprintln!("step {k} start (flush): squeeze interval {at_start}");
}

fn f(x: &BigRational) -> f64 {
    use num_traits::ToPrimitive;
    x.to_f64().unwrap()
}

/// An independent decision of the sticking mode at one squeeze of a two-vertex grip: palm 2's
/// normal force is the squeeze, which leaves three unknowns (palm 1's normal force and both
/// tangential forces) for the three balance equations. Solved by Cramer's rule, then checked
/// against the friction cones.
fn sticks_at(s: &Scene, squeeze: &BigRational) -> bool {
    let contacts = s.static_outcome::<ExactKernel>().contacts;
    let [ContactKind::Vertex(a), ContactKind::Vertex(b)] = contacts[..] else {
        panic!("a two-vertex grip");
    };
    let (p1, p2) = (s.world_offset(a), s.world_offset(b));
    let frame = |i: usize| {
        let n = s.surfaces()[i].normal();
        let t = [-n[1].clone(), n[0].clone()];
        (n, t, s.surfaces()[i].mu.clone())
    };
    let ((n1, t1, mu1), (n2, t2, mu2)) = (frame(0), frame(1));
    let cross = |p: &[BigRational; 2], d: &[BigRational; 2]| &p[0] * &d[1] - &p[1] * &d[0];
    // Columns N₁, τ₁, τ₂ of [Fx; Fy; torque]; the right side moves f·n₂ across.
    let col =
        |p: &[BigRational; 2], d: &[BigRational; 2]| [d[0].clone(), d[1].clone(), cross(p, d)];
    let m = [col(&p1, &n1), col(&p1, &t1), col(&p2, &t2)];
    let w2 = col(&p2, &n2);
    let rhs: Vec<BigRational> = (0..3)
        .map(|r| q(i64::from(r == 1), 1) - squeeze * &w2[r])
        .collect();
    let det = |c: &[[BigRational; 3]; 3]| {
        let e = |r: usize, k: usize| &c[k][r];
        e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
            - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
            + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
    };
    let d = det(&m);
    assert!(!d.is_zero(), "a determinate grip");
    let solve = |k: usize| {
        let mut c = m.clone();
        c[k] = [rhs[0].clone(), rhs[1].clone(), rhs[2].clone()];
        det(&c) / &d
    };
    let (n1f, tau1, tau2) = (solve(0), solve(1), solve(2));
    !n1f.is_negative() && tau1.abs() <= &mu1 * &n1f && tau2.abs() <= &mu2 * squeeze
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    /// For rational squeezes across and around the certified interval of every REGRIP grip of
    /// the robust plan, the interval and the independent solve agree, and a controller
    /// pressing at exactly that squeeze is certified strictly inside the interval.
    #[test]
    fn the_squeeze_interval_agrees_with_an_independent_solve(
        step in 0usize..6,
        num in 0i64..=1200,
    ) {
        let grips = regrip_grips();
        let (_, config, _) = &grips[step % grips.len()];
        let s = figure3_scene(config);
        let interval = squeeze_interval(&s).unwrap().expect("the grip holds");
        // From a tenth of the width below the interval to a tenth above it; an unbounded
        // interval is sampled as if it were 10 weights wide.
        let width = interval.width().unwrap_or_else(|| q(10, 1));
        let squeeze = &interval.min - &width / q(10, 1) + &width * q(num, 1000);
        prop_assume!(!squeeze.is_negative());
        prop_assert_eq!(interval.contains(&squeeze), sticks_at(&s, &squeeze));
        let inside = interval.min < squeeze && interval.max.as_ref().is_none_or(|m| squeeze < *m);
        if inside {
            let at = controller(squeeze.clone(), squeeze.clone());
            prop_assert!(certify_hold(&s, &at).is_ok());
        }
    }
}

/// Every two-palm configuration the robust Figure 3 plan holds the part in (a step's start or
/// end, and each REGRIP piece's sample), with the squeeze interval of its grip: a diagnostic of
/// how much squeeze error the plan's holds tolerate. A squeeze interval exists exactly where
/// the statics find equilibrium possible, since both ask for forces in the cones balancing the
/// weight.
#[test]
fn the_robust_plan_s_holds_report_their_squeeze_intervals() {
    let file = PlanFile::load(Path::new(ROBUST)).expect("the plan file parses");
    let (_, plan) = file.check().expect("the plan file holds for its task");
    let mut configs: Vec<(usize, &str, Config)> = Vec::new();
    for (k, s) in plan.steps.iter().enumerate() {
        match s {
            Step::Tilt { catch } => configs.push((k, "catch", catch.clone())),
            Step::Turn { from, .. } => configs.push((k, "start", from.clone())),
            Step::Slide { at, .. } => configs.push((k, "at", at.clone())),
            Step::Move {
                motion,
                certificate,
            } => {
                configs.push((k, "start", motion.start.clone()));
                for piece in &certificate.pieces {
                    configs.push((k, "piece", motion.at(&piece.sample)));
                }
                configs.push((k, "end", motion.at(&motion.to)));
            }
            _ => {}
        }
    }
    let task = Task::load(Path::new("fixtures/figure3.json")).unwrap();
    let (mut narrow, mut held) = (0, 0);
    // The greatest least squeeze and the least greatest one over every hold.
    let (mut floor, mut ceiling): (BigRational, Option<BigRational>) = (q(0, 1), None);
    for (k, what, c) in &configs {
        // A palm flush on an edge of irrational direction is no exact scene input.
        let Ok(s) = Scene::two_palms(&task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
        else {
            continue;
        };
        let statics = s.static_outcome::<ExactKernel>();
        let interval = squeeze_interval(&s).unwrap();
        assert_eq!(interval.is_some(), statics.equilibrium, "step {k} {what}");
        let Some(i) = interval else { continue };
        held += 1;
        floor = floor.max(i.min.clone());
        if let Some(m) = &i.max {
            ceiling = Some(ceiling.map_or(m.clone(), |c| c.min(m.clone())));
        }
        let width = i.width().map_or(f64::INFINITY, |w| f(&w));
        narrow += usize::from(width < 0.1);
        // Pressing at the interval's middle (or 1 weight above its least squeeze).
        let mid = match &i.max {
            Some(m) => (&i.min + m) / q(2, 1),
            None => &i.min + q(1, 1),
        };
        let verdict = match certify_hold(&s, &controller(mid.clone(), mid.clone())) {
            Ok(_) => "caused".to_string(),
            Err(e) => e.to_string(),
        };
        let max = i
            .max
            .as_ref()
            .map_or("∞".to_string(), |m| format!("{:.4}", f(m)));
        eprintln!(
            "step {k:>2} {what:<5} {:?}: squeeze [{:.4}, {max}], width {width:.4}; at {:.4}: {verdict}",
            statics.contacts,
            f(&i.min),
            f(&mid),
        );
    }
    eprintln!("{narrow} of {held} held configurations narrower than 0.1 weight");
    assert!(held >= 10, "{held} held configurations");
    // No one squeeze holds the whole plan: the first REGRIP's first piece holds only up to
    // ≈ 0.70 weight and its second piece only from ≈ 1.07, so palm 2's commanded squeeze
    // has to change along the plan.
    let ceiling = ceiling.expect("some interval is bounded");
    eprintln!(
        "greatest least squeeze {:.4}, least greatest squeeze {:.4} weights",
        f(&floor),
        f(&ceiling)
    );
    assert!(floor > ceiling);
}
