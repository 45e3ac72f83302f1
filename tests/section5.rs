//! The paper's section 5 book-placing cases (Figures 8–17): a block between a table and a palm.
//! Each fixture's outcome is asserted as the paper states it, statically and in the
//! contact-mode dynamics.

use num_traits::{Signed, Zero};
use twopalm::algebra::ExactKernel;
use twopalm::mechanics::{load_scene, Classification, Label, MotionCode, SlipDir};

fn classify(name: &str) -> Classification {
    let l = load_scene(format!("fixtures/{name}.json").as_ref()).unwrap();
    l.scene.classify::<ExactKernel>(&l.initial)
}

const TABLE: usize = 0;
const PALM: usize = 1;

#[test]
fn figure8_the_block_falls_rotating_down() {
    let c = classify("figure8");
    assert!(!c.statics.equilibrium, "{c:?}");
    // The cone edges' crossings of the centre-of-mass vertical: the table's cone covers
    // y ≥ 79.4 mm, the palm's 19.8 to 53.5 mm. They do not meet.
    let ys: Vec<f64> = c.crossings.iter().map(|x| x.y_mm.unwrap()).collect();
    assert!(
        (ys[0] - 79.425).abs() < 1e-3 && (ys[2] - 53.549).abs() < 1e-3,
        "{ys:?}"
    );
    assert_eq!(c.label, Label::NoEquilibrium(MotionCode::SlidesBoth));
    assert_eq!(c.motions.len(), 1);
    let m = &c.motions[0];
    // Clockwise: the raised end comes down while the block falls.
    assert!(m.alpha.is_negative() && m.accel[1].is_negative(), "{m:?}");
}

#[test]
fn figure10_the_block_stays() {
    let c = classify("figure10");
    assert!(c.statics.equilibrium);
    // Its dynamics from rest: the only consistent start is to stay put.
    let l = load_scene("fixtures/figure10.json".as_ref()).unwrap();
    let motions = l.scene.consistent_motions(&c.contacts, &l.initial);
    assert_eq!(
        MotionCode::of_all(&motions, 2),
        MotionCode::Tracks,
        "{motions:?}"
    );
    // At rest in equilibrium the classification asks no motion of it: no motion code, and
    // the label is equilibrium's.
    assert_eq!(c.motion, None);
    assert!(c.motions.is_empty());
    assert_eq!(c.label, Label::Equilibrium(c.statics.sliding));
}

#[test]
fn figure12_dragging_fails() {
    let c = classify("figure12");
    assert!(
        c.statics.equilibrium,
        "the block rests before the palm moves"
    );
    // Dragging right slips the block −t (rightwards) on the table: impossible, and the key point
    // (the table's left cone edge on the vertical) lies outside the palm's cone.
    assert!(!c.statics.sliding.allows(TABLE, SlipDir::Minus));
    let key = c
        .key_points
        .iter()
        .find(|k| k.surface == TABLE && k.dir == SlipDir::Minus)
        .unwrap();
    assert_eq!(key.inside_other_cone, Some(false));
    // As the palm moves, the block slips down the palm and rotates down.
    assert_eq!(c.motion, Some(MotionCode::SlidesBoth));
    let m = &c.motions[0];
    assert!(m.alpha.is_negative(), "{m:?}");
}

#[test]
fn figure14_dragging_succeeds() {
    let c = classify("figure14");
    assert!(c.statics.equilibrium);
    assert!(c.statics.sliding.allows(TABLE, SlipDir::Minus));
    let key = c
        .key_points
        .iter()
        .find(|k| k.surface == TABLE && k.dir == SlipDir::Minus)
        .unwrap();
    assert_eq!(key.inside_other_cone, Some(true));
    // The block tracks the palm without rotating; equilibrium is still possible, so that is
    // its label.
    assert_eq!(c.motion, Some(MotionCode::Tracks));
    assert!(c.motions.iter().all(|m| m.alpha.is_zero()));
    assert_eq!(c.label, Label::Equilibrium(c.statics.sliding));
}

#[test]
fn figure16_the_palm_slips_out_and_the_block_stays() {
    let c = classify("figure16");
    assert!(c.statics.equilibrium);
    // The palm slides up and right along itself: the block slips +t relative to the palm.
    assert!(c.statics.sliding.allows(PALM, SlipDir::Plus));
    let key = c
        .key_points
        .iter()
        .find(|k| k.surface == PALM && k.dir == SlipDir::Plus)
        .unwrap();
    assert_eq!(key.inside_other_cone, Some(true));
    assert_eq!(c.motion, Some(MotionCode::Tracks));
}

/// The heights the classification reports, in millimetres, are the true heights, also where
/// the exact offsets carry a scale: the Figure 4 block resting on edge 1 (of length √360 mm),
/// at an orientation whose tan-half is irrational, held by two palms at rational angles. Each
/// cone-edge line's crossing of the centre-of-mass vertical is computed again here in f64
/// from the block's rotated vertex and the palm's cone edge, and every key point lies on one
/// of those crossings.
#[test]
fn crossing_heights_are_true_heights_at_an_irrational_orientation() {
    use num_traits::ToPrimitive;
    use twopalm::algebra::Angle;
    use twopalm::mechanics::{ConeEdge, InitialMotion, Scene};
    use twopalm::task::Task;
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let q = |n: i64| num_rational::BigRational::from_integer(n.into());
    // Edge 1 runs along (6, 18): turned by −atan 3 it lies along +x.
    let theta = Angle::from_direction(&q(6), &q(-18));
    assert!(theta.rational_tan_half().is_none());
    let phis = [85.0, -125.0];
    let scene = Scene::two_palms(
        &task,
        theta.clone(),
        Angle::from_degrees(phis[0]).angle,
        Angle::from_degrees(phis[1]).angle,
    )
    .unwrap();
    assert_ne!(scene.offset_scale_sq(), q(1));
    let c = scene.classify::<ExactKernel>(&[InitialMotion::AtRest; 2]);
    assert!(!c.crossings.is_empty());
    let th = theta.to_radians();
    for x in &c.crossings {
        let v = task.part.vertices()[x.vertex]
            .clone()
            .map(|c| c.to_f64().unwrap());
        let p = [
            v[0] * th.cos() - v[1] * th.sin(),
            v[0] * th.sin() + v[1] * th.cos(),
        ];
        let phi = Angle::from_degrees(phis[x.surface]).angle.to_radians();
        let mu = task.friction[x.surface].to_f64().unwrap();
        let k = match x.edge {
            ConeEdge::Minus => -mu,
            ConeEdge::Plus => mu,
        };
        let d = [phi.cos() - k * phi.sin(), phi.sin() + k * phi.cos()];
        let y = p[1] - p[0] * d[1] / d[0];
        let got = x.y_mm.expect("no cone edge here is vertical");
        assert!((got - y).abs() < 1e-9, "{x:?}: {got} mm, not {y} mm");
    }
    // Two vertex contacts: the key points of their slides, each on its edge line's crossing.
    assert!(!c.key_points.is_empty());
    for k in &c.key_points {
        let y = k.y_mm.unwrap();
        assert!(
            c.crossings
                .iter()
                .any(|x| x.surface == k.surface && (x.y_mm.unwrap() - y).abs() < 1e-12),
            "{k:?}"
        );
    }
}

/// The classification's geometry comes from the exact contacts whatever kernel decides its
/// statics: the Figure 4 block at θ = −150° (to a rational tan-half), palm 1 flush on edge
/// 0. In f64 palm 1 touches one end of the edge; exactly, it lies flush, and the cone-edge
/// crossings are those of both ends.
#[test]
fn the_crossings_are_the_exact_contacts_whatever_the_kernel() {
    use twopalm::algebra::{Angle, F64Kernel};
    use twopalm::mechanics::{flush_angle, ContactKind, InitialMotion, Scene};
    use twopalm::task::Task;
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let theta = Angle::from_degrees(-150.0).angle;
    let flush = flush_angle(task.part.vertices(), &theta, 0).unwrap();
    let scene = Scene::two_palms(&task, theta, flush, Angle::from_degrees(-125.0).angle).unwrap();
    let exact = scene.classify::<ExactKernel>(&[InitialMotion::AtRest; 2]);
    let f64s = scene.classify::<F64Kernel>(&[InitialMotion::AtRest; 2]);
    assert_eq!(exact.contacts[0], ContactKind::Edge(0));
    assert_eq!(f64s.contacts[0], ContactKind::Vertex(0));
    let palm1 = |c: &Classification| {
        let mut v: Vec<usize> = c
            .crossings
            .iter()
            .filter(|x| x.surface == 0)
            .map(|x| x.vertex)
            .collect();
        v.dedup();
        v
    };
    assert_eq!(palm1(&exact), [0, 1]);
    assert_eq!(palm1(&f64s), [0, 1]);
}

/// The paper's key-point picture, drawn again in f64: for two vertex contacts, the slipping
/// contact's opposing cone-edge line meets the centre-of-mass vertical at the key point, and
/// the classification says whether that point lies inside the other contact's two-sided
/// cone. Here the offset from the other contact to the key point is taken from the vertex's
/// f64 position and tested against that contact's f64 cone edges, on the Figure 3 and
/// Figure 4 blocks at many orientations and palm angles (ties within rounding skipped).
#[test]
fn key_points_lie_in_the_other_cone_as_drawn() {
    use num_traits::ToPrimitive;
    use twopalm::algebra::Angle;
    use twopalm::mechanics::{ContactKind, InitialMotion, Scene};
    use twopalm::task::Task;
    let (mut compared, mut inside) = (0, 0);
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        for th in (-170..180).step_by(60) {
            for p1 in (-170..180).step_by(30) {
                for p2 in (-175..180).step_by(40) {
                    let deg = [f64::from(p1), f64::from(p2)];
                    let Ok(scene) = Scene::two_palms(
                        &task,
                        Angle::from_degrees(f64::from(th)).angle,
                        Angle::from_degrees(deg[0]).angle,
                        Angle::from_degrees(deg[1]).angle,
                    ) else {
                        continue;
                    };
                    let c = scene.classify::<ExactKernel>(&[InitialMotion::AtRest; 2]);
                    let [ContactKind::Vertex(a), ContactKind::Vertex(b)] = c.contacts[..] else {
                        continue;
                    };
                    let at = [scene.world_offset_f64(a), scene.world_offset_f64(b)];
                    for k in &c.key_points {
                        let (Some(y), Some(said)) = (k.y_mm, k.inside_other_cone) else {
                            continue;
                        };
                        let other = 1 - k.surface;
                        let phi = Angle::from_degrees(deg[other]).angle.to_radians();
                        let mu = task.friction[other].to_f64().unwrap();
                        let edge = |s: f64| {
                            [
                                phi.cos() - s * mu * phi.sin(),
                                phi.sin() + s * mu * phi.cos(),
                            ]
                        };
                        let off = [-at[other][0], y - at[other][1]];
                        let cross = |e: [f64; 2]| e[0] * off[1] - e[1] * off[0];
                        let (c0, c1) = (cross(edge(-1.0)), cross(edge(1.0)));
                        let size = off[0].hypot(off[1]) * (1.0 + mu);
                        if c0.abs() < 1e-9 * size || c1.abs() < 1e-9 * size {
                            continue;
                        }
                        assert_eq!(
                            said,
                            (c0 > 0.0) != (c1 > 0.0),
                            "{path} θ {th} φ {deg:?}: {k:?}"
                        );
                        compared += 1;
                        inside += usize::from(said);
                    }
                }
            }
        }
    }
    // Both answers occur, often.
    assert!(
        compared > 200 && inside > 50 && compared - inside > 50,
        "{compared}, {inside} inside"
    );
}
