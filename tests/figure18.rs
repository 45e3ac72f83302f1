//! The paper's Figure 18: a configuration exactly on a critical curve, where palm 1's right cone
//! edge (e₁⁻) and palm 2's left cone edge (e₂⁺) meet on the centre-of-mass vertical.
//!
//! With rational angles, the curve's points are generally irrational. The exact rational
//! instance ([`figure18_configuration`], also drawn as the paper's Figure 18) keeps the block,
//! θ and both palm angles rational and moves the centre of mass (horizontally in the world)
//! onto the meeting point of the two edge lines, which is rational.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;
use twopalm::algebra::{Angle, ExactKernel, F64Kernel};
use twopalm::figures::{figure18_configuration, Figure18};
use twopalm::mechanics::{BoundaryKind, ConeEdge, ContactKind, Scene, SlipDir};

type Q = BigRational;

fn t1(inst: &Figure18) -> Q {
    inst.phi[0].rational_tan_half().unwrap().clone()
}

fn scene_at(inst: &Figure18, t1: Q) -> Scene {
    Scene::two_palms(
        &inst.task,
        inst.theta.clone(),
        Angle::from_tan_half(t1),
        inst.phi[1].clone(),
    )
    .unwrap()
}

#[test]
fn exactly_on_the_critical_curve() {
    let inst = figure18_configuration().unwrap();
    let t1 = t1(&inst);
    let scene = scene_at(&inst, t1.clone());
    let exact = scene.classify::<ExactKernel>(&[]);
    assert_eq!(
        exact.contacts,
        vec![ContactKind::Vertex(0), ContactKind::Vertex(1)]
    );
    let on = BoundaryKind::CriticalCurve {
        edge1: ConeEdge::Minus,
        edge2: ConeEdge::Plus,
    };
    assert!(
        exact.on_boundaries.contains(&on),
        "{:?}",
        exact.on_boundaries
    );
    // The two edge lines cross the vertical at exactly the same height.
    let y = |surface: usize, edge: ConeEdge| {
        exact
            .crossings
            .iter()
            .find(|c| c.surface == surface && c.edge == edge)
            .unwrap()
            .y_exact
            .clone()
    };
    assert_eq!(y(0, ConeEdge::Minus), y(1, ConeEdge::Plus));
    // So the key point of each contact's slip along that edge lies exactly on the other
    // contact's edge line, the boundary of its two-sided cone, which counts as inside.
    for (surface, dir) in [(0, SlipDir::Plus), (1, SlipDir::Minus)] {
        let k = exact
            .key_points
            .iter()
            .find(|k| k.surface == surface && k.dir == dir)
            .unwrap();
        assert_eq!(k.inside_other_cone, Some(true), "{k:?}");
    }

    // 10⁻¹⁵ rad either way in φ₁: dt = (1 + t²)/2 · dφ.
    let dphi = Q::new(BigInt::one(), BigInt::from(10).pow(15));
    let dt = (Q::one() + &t1 * &t1) / Q::from_integer(2.into()) * dphi;
    let below = scene_at(&inst, &t1 - &dt).label::<ExactKernel>();
    let above = scene_at(&inst, &t1 + &dt).label::<ExactKernel>();
    assert_ne!(below, above, "the curve separates two regions");
    for side in [&below, &above] {
        assert_ne!(
            *side, exact.label,
            "on the curve the label is neither side's"
        );
    }
    let f64_here = scene.label::<F64Kernel>();
    let f64_below = scene_at(&inst, &t1 - &dt).label::<F64Kernel>();
    let f64_above = scene_at(&inst, &t1 + &dt).label::<F64Kernel>();
    println!(
        "Figure 18 instance: exact labels {} (φ₁ − 1e-15 rad) | {} (on the curve) | {} (φ₁ + 1e-15 rad); \
         f64 kernel {} | {} | {}",
        below, exact.label, above, f64_below, f64_here, f64_above
    );
    println!("  exact on-curve meaning: {}", exact.meaning);
}
