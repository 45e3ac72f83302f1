//! The caused-motion certificate under position control (`certify_rigid_hold`): both palms
//! driven by position, gravity turning through an arc of the part's frame. It agrees with the
//! world-frame contact-mode enumeration of `Scene::stays_unambiguously` where they meet, it
//! finds a competing motion strictly inside an arc whose ends are both certified, and it
//! certifies the TURNs of the paper's funnel cradle.

use num_rational::BigRational;
use twopalm::algebra::{Angle, ExactKernel};
use twopalm::mechanics::{certify_rigid_hold, HoldContact, HoldPoint, RigidHoldFailure, Scene};
use twopalm::task::{Point, Task};

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

/// `(cos, sin)` of the angle whose tan-half is `t`.
fn cos_sin(t: &BigRational) -> (BigRational, BigRational) {
    let one = q(1, 1);
    let d = &one + t * t;
    ((&one - t * t) / &d, (q(2, 1) * t) / d)
}

/// The Figure 4 block at θ, palm 1 at φ₁ and palm 2 at φ₂ (tan-halves): the world-frame
/// scene, and the same hold in the part's frame with gravity there.
fn hold(theta: TanHalf, phi1: TanHalf, phi2: TanHalf) -> (Scene, Vec<HoldContact>, Point) {
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let th = q(theta.0, theta.1);
    let angle = |(n, d): TanHalf| Angle::from_tan_half(q(n, d));
    let scene = Scene::two_palms(&task, angle(theta), angle(phi1), angle(phi2)).unwrap();
    let contacts = scene.static_outcome::<ExactKernel>().contacts;
    let (c, s) = cos_sin(&th);
    // A world vector in the part's frame: turned by −θ.
    let to_part = |x: BigRational, y: BigRational| [&c * &x + &s * &y, -&s * &x + &c * &y];
    let n = task.part.len();
    let mut held = Vec::new();
    for (palm, (kind, phi)) in contacts.iter().zip([phi1, phi2]).enumerate() {
        let (pc, ps) = cos_sin(&q(phi.0, phi.1));
        let normal = to_part(pc, ps);
        for j in kind.vertices(n) {
            held.push(HoldContact {
                palm,
                at: HoldPoint::Vertex(j),
                normal: normal.clone(),
            });
        }
    }
    let g = to_part(q(0, 1), q(-1, 1));
    (scene, held, g)
}

/// A tan-half, numerator and denominator.
type TanHalf = (i64, i64);

/// The configurations compared: the Figure 4 cradle after the TILT and a REGRIP of palm 1,
/// and the end of its next ROTATE (`tests/sim_plans.rs`), and four others of the block
/// between two palms; tan-halves of θ, φ₁ and φ₂.
const HOLDS: [(TanHalf, TanHalf, TanHalf); 6] = [
    ((-983, 4096), (13, 64), (4096, 983)),
    ((-955, 2048), (13, 64), (4096, 983)),
    ((0, 1), (1, 10), (-1, 10)),
    ((1, 5), (1, 3), (-2, 1)),
    ((1, 3), (1, 4), (5, 1)),
    ((-1, 7), (2, 9), (7, 2)),
];

/// Gravity's direction in degrees.
fn degrees(g: &Point) -> f64 {
    let f = twopalm::algebra::to_f64;
    f(&g[1]).atan2(f(&g[0])).to_degrees()
}

#[test]
fn the_part_frame_enumeration_agrees_with_the_scene_s_where_gravity_is_one_direction() {
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let mut verdicts = Vec::new();
    for (theta, phi1, phi2) in HOLDS {
        let (scene, held, g) = hold(theta, phi1, phi2);
        let certified = certify_rigid_hold(&task, &held, [&g, &g]);
        assert_eq!(
            certified.is_ok(),
            scene.stays_unambiguously(),
            "θ {theta:?}: {certified:?}"
        );
        verdicts.push(certified.is_ok());
    }
    // The cradle stays, and the ROTATE's end may slide down both palms; the others hold
    // both verdicts too.
    assert_eq!(verdicts[..2], [true, false]);
    assert!(verdicts[2..].contains(&true) && verdicts[2..].contains(&false));
    let (_, held, g) = hold(HOLDS[1].0, HOLDS[1].1, HOLDS[1].2);
    assert_eq!(
        certify_rigid_hold(&task, &held, [&g, &g]),
        Err(RigidHoldFailure::Competing(
            "palm 1's contact at vertex 0 slides −t, palm 2's contact at vertex 2 slides +t".into()
        ))
    );
}

/// With the block held at vertices 4 and 2 (the fourth hold), turning gravity through the
/// part's frame, staying is the only motion on two separate stretches of directions and
/// another is consistent between them. An arc from one stretch to the other is refused,
/// though each of its ends is certified: the enumeration decides the whole arc, not its ends.
#[test]
fn a_competing_motion_strictly_inside_an_arc_is_found() {
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let (_, held, g) = hold(HOLDS[3].0, HOLDS[3].1, HOLDS[3].2);
    let at = |offset: f64| twopalm::mechanics::rational_direction(degrees(&g) + offset);
    let (a, b) = (at(-66.0), at(105.0));
    assert!(certify_rigid_hold(&task, &held, [&a, &a]).is_ok());
    assert!(certify_rigid_hold(&task, &held, [&b, &b]).is_ok());
    // Between them, at gravity's own direction in this hold, the part may also move.
    assert!(matches!(
        certify_rigid_hold(&task, &held, [&g, &g]),
        Err(RigidHoldFailure::Competing(_))
    ));
    for arc in [[&a, &b], [&b, &a]] {
        assert!(matches!(
            certify_rigid_hold(&task, &held, arc),
            Err(RigidHoldFailure::Competing(_))
        ));
    }
    // An arc inside one stretch is certified, every mode but staying refuted: 4² − 1.
    let c = at(-75.0);
    assert_eq!(
        certify_rigid_hold(&task, &held, [&c, &a]).map(|c| c.modes_refuted),
        Ok(15)
    );
}

#[test]
fn bad_contacts_and_arcs_are_named() {
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let up = [q(0, 1), q(1, 1)];
    let down = [q(0, 1), q(-1, 1)];
    let contact = |palm: usize, at: HoldPoint| HoldContact {
        palm,
        at,
        normal: up.clone(),
    };
    let fails = |contacts: &[HoldContact], arc: [&Point; 2]| {
        certify_rigid_hold(&task, contacts, arc)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        fails(&[contact(2, HoldPoint::Vertex(0))], [&down, &down]),
        "contact 0: palm 2 (0 or 1)"
    );
    assert_eq!(
        fails(
            &[
                contact(0, HoldPoint::Vertex(0)),
                contact(0, HoldPoint::Vertex(5))
            ],
            [&down, &down]
        ),
        "contact 1: vertex 5 is not on the part's 5 edges"
    );
    assert_eq!(
        fails(
            &[contact(
                0,
                HoldPoint::OnEdge {
                    edge: 0,
                    at: q(3, 2)
                }
            )],
            [&down, &down]
        ),
        "contact 0: the point 3/2 along edge 0 is not on the part's 5 edges"
    );
    let mut zero = contact(0, HoldPoint::Vertex(0));
    zero.normal = [q(0, 1), q(0, 1)];
    assert_eq!(fails(&[zero], [&down, &down]), "contact 0: a zero normal");
    let flush = [
        contact(0, HoldPoint::Vertex(0)),
        contact(0, HoldPoint::Vertex(1)),
    ];
    assert_eq!(
        fails(&flush, [&down, &up]),
        "gravity's arc must be less than a half turn"
    );
    // Gravity pulling the block off palm 1 at the arc's end.
    assert_eq!(
        fails(&flush, [&down, &[q(1, 1), q(1, 1)]]),
        "the part cannot stay at the last end of gravity's arc: no contact forces balance its weight"
    );
}

/// The Figure 4 funnel's TURN into its cradle (tests/funnel.rs): palm 1 flush on edge 1,
/// palm 2 on the first 843 thousandths of edge 0, gravity turning from edge 1's outward
/// normal to −79° in the part's frame. It is certified, every one of the 4⁴ − 1 other modes
/// refuted all along; without palm 2 the block cannot stay on palm 1 at the TURN's end,
/// 60° past its resting direction and beyond palm 1's friction angle (24°).
#[test]
fn the_figure4_cradle_s_turn_is_certified_and_needs_palm_2() {
    use twopalm::funnel::GRAVITY_TOLERANCE_DEG;
    use twopalm::mechanics::ExactDirection;
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let v = task.part.vertices();
    let inward = |e: usize| {
        let (a, b) = (&v[e], &v[(e + 1) % v.len()]);
        [&a[1] - &b[1], &b[0] - &a[0]]
    };
    let outward = |e: usize| inward(e).map(|c| -c);
    let palm1 = [1, 2].map(|j| HoldContact {
        palm: 0,
        at: HoldPoint::Vertex(j),
        normal: inward(1),
    });
    let palm2 = [q(0, 1), q(843, 1000)].map(|at| HoldContact {
        palm: 1,
        at: HoldPoint::OnEdge { edge: 0, at },
        normal: inward(0),
    });
    let g = ExactDirection::near_degrees(-79.0, GRAVITY_TOLERANCE_DEG);
    let arc = [&outward(1), g.vector()];
    let both = [palm1.clone(), palm2].concat();
    assert_eq!(
        certify_rigid_hold(&task, &both, arc).map(|c| c.modes_refuted),
        Ok(255)
    );
    assert_eq!(
        certify_rigid_hold(&task, &palm1, arc),
        Err(RigidHoldFailure::CannotStay { end: 1 })
    );
}
