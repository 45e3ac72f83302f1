//! Certified motions: REGRIP and ROTATE certificates, the independent checker, corrupted
//! motions, and a dense-sampling cross-check.

mod common;

use num_bigint::BigInt;
use num_rational::BigRational;
use twopalm::algebra::Angle;
use twopalm::arrangement::Slice;
use twopalm::mechanics::{Scene, StaticLabel};
use twopalm::plan::{certify, check, limit, Config, Motion, MotionKind, Rejection};
use twopalm::task::Task;

type Q = BigRational;

/// Equilibrium configurations: the samples of equilibrium cells of a slice.
fn starts(task: &Task, theta_deg: f64) -> Vec<Config> {
    let theta = Angle::from_degrees(theta_deg).angle;
    let slice = Slice::new(task, theta.clone()).unwrap();
    slice
        .cells
        .iter()
        .filter(|c| matches!(c.label, StaticLabel::Equilibrium(_)))
        .map(|c| Config {
            theta: theta.clone(),
            phi: [c.sample.0.clone(), c.sample.1.clone()],
        })
        .collect()
}

fn label_at(task: &Task, c: &Config) -> StaticLabel {
    Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
        .unwrap()
        .static_label::<twopalm::algebra::ExactKernel>()
}

/// A motion to somewhere strictly inside its limit (or a half turn short of itself).
fn motion_within(task: &Task, kind: MotionKind, start: &Config, ccw: bool) -> Option<Motion> {
    let from = match kind {
        MotionKind::Regrip { palm } => start.phi[palm].clone(),
        MotionKind::Rotate => start.theta.clone(),
    };
    let lim = limit(task, kind, start, ccw).unwrap()?;
    if lim == from {
        return None;
    }
    let to = if ccw {
        from.rational_between(&lim)
    } else {
        lim.rational_between(&from)
    };
    Some(Motion {
        kind,
        start: start.clone(),
        to,
        ccw,
    })
}

/// Motions from every fifth equilibrium cell sample of two slices, each kind, both ways.
fn motions(task: &Task) -> Vec<Motion> {
    let mut out = Vec::new();
    for theta in [20.0, -35.0] {
        for start in starts(task, theta).into_iter().step_by(5) {
            for kind in [
                MotionKind::Regrip { palm: 0 },
                MotionKind::Regrip { palm: 1 },
                MotionKind::Rotate,
            ] {
                for ccw in [true, false] {
                    out.extend(motion_within(task, kind, &start, ccw));
                }
            }
        }
    }
    out
}

#[test]
fn certified_motions_pass_the_checker() {
    let mut total = 0;
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let ms = motions(&task);
        for m in &ms {
            let cert = certify(&task, m).unwrap_or_else(|e| panic!("{m}: {e}"));
            check(&task, m, &cert).unwrap_or_else(|e| panic!("{m}: {e}"));
            total += 1;
        }
        println!("{path}: {} motions certified and checked", ms.len());
    }
    assert!(total > 400, "{total}");
}

#[test]
fn a_rotation_past_its_limit_is_rejected() {
    let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
    let mut rejected = 0;
    for start in starts(&task, 20.0).into_iter().take(30) {
        for ccw in [true, false] {
            let Some(lim) = limit(&task, MotionKind::Rotate, &start, ccw).unwrap() else {
                continue;
            };
            let Some(t) = lim
                .rational_tan_half()
                .cloned()
                .or_else(|| lim.tan_half().map(|t| t.bounds().1))
            else {
                continue;
            };
            if lim == start.theta {
                continue;
            }
            // 10⁻⁹ rad past the exact limit: dt = (1 + t²)/2 · 10⁻⁹ (a bound on the tan-half
            // interval end is within 10⁻¹⁵ of it, so this is beyond).
            let dphi = Q::new(BigInt::from(1), BigInt::from(1_000_000_000));
            let dt = (Q::from_integer(1.into()) + &t * &t) / Q::from_integer(2.into()) * dphi;
            let past = Angle::from_tan_half(if ccw { &t + &dt } else { &t - &dt });
            let m = Motion {
                kind: MotionKind::Rotate,
                start: start.clone(),
                to: past,
                ccw,
            };
            match certify(&task, &m) {
                Err(
                    Rejection::LeavesEquilibrium { .. }
                    | Rejection::SameVertex { .. }
                    | Rejection::ContactChanges { .. },
                ) => rejected += 1,
                Err(other) => panic!("{m}: rejected for the wrong reason: {other}"),
                Ok(_) => panic!("{m}: a rotation past its limit was certified"),
            }
            // Up to just inside the limit it certifies.
            let inside = Motion {
                to: if ccw {
                    start.theta.rational_between(&lim)
                } else {
                    lim.rational_between(&start.theta)
                },
                ..m.clone()
            };
            certify(&task, &inside).unwrap();
        }
    }
    assert!(rejected > 10, "{rejected}");
}

#[test]
fn a_forged_certificate_is_rejected() {
    let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
    let m = motions(&task)
        .into_iter()
        .find(|m| m.kind == MotionKind::Rotate)
        .unwrap();
    let mut cert = certify(&task, &m).unwrap();
    cert.cuts.push(Angle::zero());
    assert!(matches!(
        check(&task, &m, &cert),
        Err(Rejection::Mismatch(_))
    ));
}

#[test]
fn dense_sampling_along_certified_motions() {
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let ms: Vec<Motion> = motions(&task).into_iter().take(200).collect();
    let mut samples = 0;
    for m in &ms {
        certify(&task, m).unwrap();
        // 1000 exact points along the arc, by repeated subdivision.
        for p in common::points_along(m, 1000).iter().take(1000) {
            let label = label_at(&task, &m.at(p));
            assert!(
                matches!(label, StaticLabel::Equilibrium(_)),
                "{m}: {label:?} at {p}"
            );
            samples += 1;
        }
    }
    println!(
        "{} motions, {samples} exact samples, all in equilibrium",
        ms.len()
    );
    assert!(ms.len() >= 150);
}
