//! The paper's Figure 18: a configuration exactly on a critical curve, where palm 1's right cone
//! edge (e₁⁻) and palm 2's left cone edge (e₂⁺) meet on the centre-of-mass vertical.
//!
//! With rational angles, the curve's points are generally irrational. An exact rational instance
//! is made by keeping the block, θ and both palm angles rational and moving the centre of mass
//! (horizontally in the world) onto the meeting point of the two edge lines, which is rational.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;
use twopalm::algebra::{Angle, ExactKernel, F64Kernel};
use twopalm::mechanics::{BoundaryKind, ConeEdge, ContactKind, Scene};
use twopalm::task::{Part, Task};

type Q = BigRational;

fn rational_angle(deg: f64) -> (Angle, Q) {
    let a = Angle::from_degrees(deg).angle;
    let t = a.rational_tan_half().unwrap().clone();
    (a, t)
}

fn unit(t: &Q) -> [Q; 2] {
    let one = Q::one();
    let den = &one + t * t;
    [
        (&one - t * t) / &den,
        (Q::from_integer(2.into()) * t) / &den,
    ]
}

struct Instance {
    task: Task,
    theta: Angle,
    t1: Q,
    phi2: Angle,
}

fn singular_instance() -> Instance {
    let mut task = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let (theta, s) = rational_angle(20.0);
    let (_, t1) = rational_angle(70.0);
    let (phi2, t2) = rational_angle(120.0);
    let r = unit(&s);
    let centre = [Q::new(83.into(), 2.into()), Q::from_integer(9.into())];
    let input = task.part.input_vertices();
    // World offsets from the block's centre.
    let world = |v: &[Q; 2]| {
        let (x, y) = (&v[0] - &centre[0], &v[1] - &centre[1]);
        [&r[0] * &x - &r[1] * &y, &r[1] * &x + &r[0] * &y]
    };
    let (p1, p2) = (world(&input[0]), world(&input[1]));
    let edge = |t: &Q, mu: &Q, sign: i64| {
        let n = unit(t);
        let k = Q::from_integer(sign.into()) * mu;
        [&n[0] - &k * &n[1], &n[1] + &k * &n[0]]
    };
    let d1 = edge(&t1, &task.friction[0], -1);
    let d2 = edge(&t2, &task.friction[1], 1);
    // p1 + a·d1 = p2 + b·d2: Cramer on a·d1 − b·d2 = p2 − p1.
    let rhs = [&p2[0] - &p1[0], &p2[1] - &p1[1]];
    let det = -(&d1[0] * &d2[1]) + &d1[1] * &d2[0];
    let a = (-(&rhs[0] * &d2[1]) + &rhs[1] * &d2[0]) / &det;
    let zx = &p1[0] + &a * &d1[0];
    // Move the centre of mass horizontally (in the world) to x = zx: in the part frame that is
    // R(−θ)·(zx, 0) from the centre.
    let com = [&centre[0] + &r[0] * &zx, &centre[1] - &r[1] * &zx];
    task.part = Part::from_vertices(input, Some(com), None).unwrap();
    Instance {
        task,
        theta,
        t1,
        phi2,
    }
}

fn scene_at(inst: &Instance, t1: Q) -> Scene {
    Scene::two_palms(
        &inst.task,
        inst.theta.clone(),
        Angle::from_tan_half(t1),
        inst.phi2.clone(),
    )
    .unwrap()
}

#[test]
fn exactly_on_the_critical_curve() {
    let inst = singular_instance();
    let scene = scene_at(&inst, inst.t1.clone());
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

    // 10⁻¹⁵ rad either way in φ₁: dt = (1 + t²)/2 · dφ.
    let dphi = Q::new(BigInt::one(), BigInt::from(10).pow(15));
    let dt = (Q::one() + &inst.t1 * &inst.t1) / Q::from_integer(2.into()) * dphi;
    let below = scene_at(&inst, &inst.t1 - &dt).label::<ExactKernel>();
    let above = scene_at(&inst, &inst.t1 + &dt).label::<ExactKernel>();
    assert_ne!(below, above, "the curve separates two regions");
    for side in [&below, &above] {
        assert_ne!(
            *side, exact.label,
            "on the curve the label is neither side's"
        );
    }
    let f64_here = scene.label::<F64Kernel>();
    let f64_below = scene_at(&inst, &inst.t1 - &dt).label::<F64Kernel>();
    let f64_above = scene_at(&inst, &inst.t1 + &dt).label::<F64Kernel>();
    println!(
        "Figure 18 instance: exact labels {} (φ₁ − 1e-15 rad) | {} (on the curve) | {} (φ₁ + 1e-15 rad); \
         f64 kernel {} | {} | {}",
        below, exact.label, above, f64_below, f64_here, f64_above
    );
    println!("  exact on-curve meaning: {}", exact.meaning);
}
