//! A REGRIP while the other palm lies flush on an edge (the motion out of every catch that keeps
//! the edge on palm 1): its certificate follows the edge and vertex contacts' own boundary
//! polynomials along the turning palm's angle.
//!
//! On the paper's parts and the irrational-edge fixtures, at several orientations, with each
//! palm flush on each edge and the other palm at several angles, every walk that certifies a
//! piece is checked against the exact labels at 400 points along its motion: at every point
//! that is not a cut, the contacts and the label are the ones its certificate gives the piece
//! the point lies in. A cut set that misses a place where the label changes fails here.
//!
//! And a task of the corpus whose search certified no motion out of its catches, before these
//! turns were certified, now plans with one.

mod common;

use twopalm::algebra::{Angle, KernelChoice};
use twopalm::mechanics::{flush_angle, ContactKind, Scene, StaticLabel};
use twopalm::plan::{check, check_plan, walk, Certificate, Config, Motion, MotionKind, Step};
use twopalm::search::{plan, PlanOptions};
use twopalm::task::Task;

/// Whether the motion, going from `a`, passes `x` strictly before `b`.
fn passes(m: &Motion, a: &Angle, x: &Angle, b: &Angle) -> bool {
    if m.ccw {
        x.is_strictly_between_ccw(a, b)
    } else {
        x.is_strictly_between_ccw(b, a)
    }
}

/// Checks the certificate against the exact outcome at points along the motion; returns how
/// many points it compared.
fn compare_along(task: &Task, m: &Motion, cert: &Certificate) -> usize {
    let mut compared = 0;
    for p in common::points_along(m, 400).into_iter().skip(1) {
        if cert.cuts.contains(&p) {
            continue;
        }
        let piece = cert
            .cuts
            .iter()
            .filter(|c| passes(m, m.from(), c, &p))
            .count();
        let c = m.at(&p);
        let out = Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
            .unwrap()
            .static_outcome_by(KernelChoice::Exact);
        let want = &cert.pieces[piece];
        assert_eq!(
            (out.label(), &out.contacts),
            (want.label, &want.contacts),
            "{m}: at {:.9}°, piece {piece} of {}",
            p.to_degrees(),
            cert.pieces.len()
        );
        compared += 1;
    }
    compared
}

#[test]
fn regrips_beside_a_flush_palm_are_certified_with_every_cut() {
    let (mut walks, mut multi, mut points, mut vertex_changes) = (0, 0, 0, 0);
    for path in [
        "fixtures/figure3.json",
        "fixtures/figure4.json",
        "fixtures/flush/octagon.json",
        "fixtures/flush/right_triangle.json",
    ] {
        let task = Task::load(path.as_ref()).unwrap();
        let n = task.part.len();
        for theta_deg in [-150.0, -100.0, -35.0, 10.0, 62.5, 120.0] {
            let theta = Angle::from_degrees(theta_deg).angle;
            for k in 0..n {
                let flush = flush_angle(task.part.vertices(), &theta, k).unwrap();
                for still in 0..2 {
                    for other_deg in [-160.0, -95.0, -20.0, 45.0, 100.0, 170.0] {
                        let mut phi = [flush.clone(), flush.clone()];
                        phi[1 - still] = Angle::from_degrees(other_deg).angle;
                        let start = Config {
                            theta: theta.clone(),
                            phi,
                        };
                        let Ok(scene) = Scene::two_palms(
                            &task,
                            start.theta.clone(),
                            start.phi[0].clone(),
                            start.phi[1].clone(),
                        ) else {
                            continue;
                        };
                        let out = scene.static_outcome_by(KernelChoice::Exact);
                        if out.contacts[still] != ContactKind::Edge(k)
                            || !matches!(out.label(), StaticLabel::Equilibrium(_))
                        {
                            continue;
                        }
                        for ccw in [true, false] {
                            let kind = MotionKind::Regrip { palm: 1 - still };
                            let w = walk(&task, kind, &start, ccw)
                                .unwrap_or_else(|e| panic!("{path}: walk from {start:?}: {e}"));
                            let Some((m, cert)) = w.farthest else {
                                continue;
                            };
                            check(&task, &m, &cert).unwrap_or_else(|e| panic!("{path}: {m}: {e}"));
                            walks += 1;
                            multi += usize::from(cert.pieces.len() > 1);
                            vertex_changes += usize::from(
                                cert.pieces
                                    .windows(2)
                                    .any(|p| p[0].contacts != p[1].contacts),
                            );
                            points += compare_along(&task, &m, &cert);
                        }
                    }
                }
            }
        }
    }
    println!(
        "{walks} walks ({multi} with several pieces, {vertex_changes} where the turning palm \
         changes vertex), {points} points compared"
    );
    assert!(walks >= 100, "only {walks} walks");
    assert!(multi >= 50, "only {multi} walks with several pieces");
    assert!(
        vertex_changes >= 10,
        "only {vertex_changes} walks change vertex"
    );
}

/// `random-7-8`, line 476 of `fixtures/corpus/tasks.jsonl`. At 365f77b, before REGRIPs beside a
/// flush palm were certified, `twopalm plan TASK --strategy search --simulate none` answered
/// "no plan" with 0 motions certified: out of every catch, a REGRIP of palm 1 or a ROTATE takes
/// palm 1 off the start edge and loses equilibrium at once. Now the plan's first motion is palm
/// 2 turning while palm 1 lies flush on that edge.
#[test]
fn a_task_whose_catches_certified_no_motion_plans_by_turning_palm_2_beside_the_flush_palm_1() {
    let tasks = std::fs::read_to_string("fixtures/corpus/tasks.jsonl").unwrap();
    let task = Task::from_json(tasks.lines().nth(475).unwrap(), "line 476").unwrap();
    assert_eq!(task.name, "random-7-8");
    let p = plan(&task, &PlanOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    check_plan(&task, &p).unwrap();
    let Step::Move {
        motion,
        certificate,
    } = &p.steps[1]
    else {
        panic!("step 1 is {}", p.steps[1].name())
    };
    assert_eq!(motion.kind, MotionKind::Regrip { palm: 1 }, "{motion}");
    for piece in &certificate.pieces {
        assert_eq!(
            piece.contacts[0],
            ContactKind::Edge(task.start_edge),
            "{motion}"
        );
    }
}

/// Each polynomial of a flush boundary set comes with a formal degree that bounds its degree:
/// 2 for each wrench of the turning palm in its determinant (so 2 or 4). A smaller one would
/// hide a root at φ = 180°, where the homogeneous form's leading coefficient vanishes.
#[test]
fn flush_boundary_polynomials_are_bounded_by_their_formal_degrees() {
    let (mut polys, mut quartic) = (0, 0);
    for path in [
        "fixtures/figure3.json",
        "fixtures/figure4.json",
        "fixtures/flush/octagon.json",
    ] {
        let task = Task::load(path.as_ref()).unwrap();
        let n = task.part.len();
        for theta_deg in [-100.0, 10.0, 120.0] {
            let theta = Angle::from_degrees(theta_deg).angle;
            for edge in 0..n {
                let flush = flush_angle(task.part.vertices(), &theta, edge).unwrap();
                for still in 0..2 {
                    let mut phi = [flush.clone(), flush.clone()];
                    phi[1 - still] = Angle::from_degrees(33.0).angle;
                    let scene =
                        Scene::two_palms(&task, theta.clone(), phi[0].clone(), phi[1].clone())
                            .unwrap();
                    for b in (0..n).filter(|&b| b != edge && b != (edge + 1) % n) {
                        let set = scene.flush_boundary_set(1 - still, edge, b).unwrap();
                        for (p, formal) in &set {
                            let degree = p.degree().unwrap();
                            assert!(
                                degree > 0 && degree <= *formal,
                                "{path}: degree {degree} over {formal}"
                            );
                            assert!(
                                *formal == 2 || *formal == 4,
                                "{path}: formal degree {formal}"
                            );
                            polys += 1;
                            quartic += usize::from(degree > 2);
                        }
                    }
                }
            }
        }
    }
    assert!(
        polys > 1000 && quartic > 0,
        "{polys} polynomials, {quartic} of degree above 2"
    );
}
