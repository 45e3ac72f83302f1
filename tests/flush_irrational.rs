//! Palms flush on edges of irrational length. On random convex polygons with integer vertices
//! and no Pythagorean edge, every flush configuration is an exact scene: palm 1 flush on an
//! edge at a random orientation (so its angle has an irrational tan-half), palm 2 at a random
//! rational angle. Its label is decided exactly, and compared with the labels at exact rational
//! palm-1 angles 10⁻⁹ rad on either side, where palm 1 touches one end of the edge alone:
//!
//! - the flush contact is the edge, and the sides touch its two ends;
//! - the edge's two ends carry every force either end alone can, so wherever one side is in
//!   equilibrium so is the flush configuration, with at least that side's sliding modes;
//! - the same holds at the orientations at which the part rests on another edge of irrational
//!   length, which have irrational tan-halves and rational tangents: the planner starts a part
//!   resting on such an edge there.
//!
//! A case is compared only where no other boundary passes between: each side's label is the
//! same at 10⁻⁹ and 2·10⁻⁹ rad.

mod common;

use num_bigint::BigInt;
use num_rational::BigRational as Q;
use num_traits::Signed;
use twopalm::algebra::Angle;
use twopalm::mechanics::{flush_angle, ContactKind, Scene, StaticOutcome, Support, Surface};
use twopalm::task::{Part, Point};

/// A convex polygon with integer vertices on a rough circle, counter-clockwise, none of whose
/// edges has a rational length.
fn random_part(rng: &mut common::Rng) -> Option<Part> {
    let n = 3 + (rng.next() % 4) as usize;
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.uniform(0.0, std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    let r = rng.uniform(15.0, 45.0);
    let v: Vec<Point> = angles
        .iter()
        .map(|a| [(r * a.cos()).round() as i64, (r * a.sin()).round() as i64])
        .map(|[x, y]| [Q::from_integer(x.into()), Q::from_integer(y.into())])
        .collect();
    let pythagorean = (0..n).any(|k| {
        let (a, b) = (&v[k], &v[(k + 1) % n]);
        let l2 = ((&b[0] - &a[0]).pow(2) + (&b[1] - &a[1]).pow(2)).to_integer();
        let s: BigInt = l2.sqrt();
        &s * &s == l2
    });
    if pythagorean {
        return None;
    }
    Part::from_vertices(v, None, None).ok()
}

fn outcome(part: &Part, theta: &Angle, phi1: &Angle, phi2: &Angle, mu: &[Q; 2]) -> StaticOutcome {
    let surfaces = vec![
        Surface {
            support: Support::Palm1,
            phi: phi1.clone(),
            mu: mu[0].clone(),
        },
        Surface {
            support: Support::Palm2,
            phi: phi2.clone(),
            mu: mu[1].clone(),
        },
    ];
    Scene::new(part.clone(), theta.clone(), surfaces)
        .expect("angles of rational tangent are exact scene inputs")
        .static_outcome_by(twopalm::algebra::KernelChoice::Exact)
}

/// The rational palm angle `offset` radians from `phi` (ten significant digits of its
/// tan-half are more than enough at 10⁻⁹ rad).
fn beside(phi: &Angle, offset: f64) -> Angle {
    Angle::from_degrees_bounded((phi.to_radians() + offset).to_degrees(), 1 << 40).angle
}

/// Whether `flush` carries every force `side` can: in equilibrium wherever `side` is, with
/// its sliding modes.
fn covers(flush: &StaticOutcome, side: &StaticOutcome) -> bool {
    !side.equilibrium || flush.equilibrium && flush.sliding.0 & side.sliding.0 == side.sliding.0
}

#[test]
fn flush_labels_on_irrational_edges_agree_with_their_rational_neighbours() {
    let mut rng = common::Rng(0x5EED_F1A5);
    let (mut cases, mut compared, mut held) = (0, 0, 0);
    // The signs of the flush configurations' own labels: by the filters, and exact.
    let (mut filtered, mut exact) = (0, 0);
    while cases < 400 {
        let Some(part) = random_part(&mut rng) else {
            continue;
        };
        let n = part.len();
        let k = (rng.next() % n as u64) as usize;
        let mu = [rng.rational(1, 97), rng.rational(1, 97)]
            .map(|m| m.abs() + Q::new(1.into(), 10.into()));
        // A random rational orientation, or one at which the part rests on another edge j
        // (an irrational tan-half, a rational tangent).
        let j = (k + 1 + (rng.next() % (n as u64 - 1)) as usize) % n;
        let theta = if rng.next().is_multiple_of(2) {
            Angle::from_degrees(rng.uniform(-180.0, 180.0)).angle
        } else {
            let e = part.edge_vector(j);
            Angle::from_direction(&e[0], &-e[1].clone())
        };
        let phi1 = flush_angle(part.vertices(), &theta, k).expect("θ has a rational tangent");
        if phi1.rational_tan_half().is_some() {
            // Two irrational lengths whose product is rational: a rational flush angle.
            continue;
        }
        let phi2 = Angle::from_degrees(rng.uniform(-180.0, 180.0)).angle;
        cases += 1;
        twopalm::algebra::reset_filter_stats();
        let flush = outcome(&part, &theta, &phi1, &phi2, &mu);
        let stats = twopalm::algebra::filter_stats();
        (filtered, exact) = (filtered + stats.filtered, exact + stats.exact);
        assert_eq!(flush.contacts[0], ContactKind::Edge(k), "case {cases}");
        let side = |sign: f64| {
            let [a, b] =
                [1e-9, 2e-9].map(|d| outcome(&part, &theta, &beside(&phi1, sign * d), &phi2, &mu));
            (a == b).then_some(a)
        };
        let (Some(minus), Some(plus)) = (side(-1.0), side(1.0)) else {
            continue;
        };
        if minus.contacts[1] != flush.contacts[1] || plus.contacts[1] != flush.contacts[1] {
            continue;
        }
        compared += 1;
        held += usize::from(flush.equilibrium);
        let ends: Vec<ContactKind> = [minus.contacts[0], plus.contacts[0]].to_vec();
        assert!(
            ends.contains(&ContactKind::Vertex(k))
                && ends.contains(&ContactKind::Vertex((k + 1) % n)),
            "case {cases}: beside the flush on edge {k}, palm 1 touches {ends:?}"
        );
        for s in [&minus, &plus] {
            assert!(
                covers(&flush, s),
                "case {cases}: edge {k} flush gives {flush:?}, beside it {s:?}"
            );
        }
    }
    println!(
        "{cases} flush configurations, {compared} compared with their neighbours, {held} held"
    );
    println!("their labels: {filtered} signs by the filters, {exact} exact");
    // Each flush contact is a tie, an exact zero no filter decides: one exact decision a case
    // at least. The statics after it go to the filters first.
    assert!(
        exact >= cases && filtered > 0,
        "{filtered} filtered, {exact} exact"
    );
    // The comparison must see both outcomes, or it means little.
    assert!(compared > 300, "only {compared} cases compared");
    assert!(
        held > 20 && held < compared - 20,
        "{held} of {compared} held"
    );
}

/// How often the f64 filters decide the signs at orientations of irrational tan-half: Figure
/// 4's pentagon decomposed resting on its goal edge (edge 2, of length √657 mm), against the
/// rational orientations a degree either side; docs/PERFORMANCE.md quotes the printed shares.
#[test]
fn the_filters_decide_at_orientations_of_irrational_tan_half() {
    use twopalm::algebra::{filter_stats, reset_filter_stats};
    use twopalm::arrangement::Slice;
    use twopalm::plan::resting_orientation;
    use twopalm::task::Task;
    let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let goal = resting_orientation(&task.part, 2);
    assert!(goal.rational_tan_half().is_none() && goal.direction().is_some());
    let share = |theta: Angle| {
        reset_filter_stats();
        let slice = Slice::new(&task, theta).expect("the slice decomposes");
        let s = filter_stats();
        (slice.cells.len(), s.filtered, s.exact)
    };
    let near = |d: f64| Angle::from_degrees(goal.to_degrees() + d).angle;
    for (what, theta) in [
        ("the goal orientation", goal.clone()),
        ("1° before", near(-1.0)),
        ("1° after", near(1.0)),
    ] {
        let (cells, filtered, exact) = share(theta);
        println!("{what}: {cells} cells, {filtered} signs by the filters, {exact} exact");
        // Almost every sign is far from zero, at an irrational orientation as at a rational one.
        assert!(
            filtered >= 20 * exact,
            "{what}: {filtered} filtered, {exact} exact"
        );
    }
}

/// The same flush configurations on a rectangle, whose edges all have rational lengths: the
/// filters decide about as often there (docs/PERFORMANCE.md quotes both printed shares), so
/// an irrational flush angle costs the filters nothing a rational one does not.
#[test]
fn flush_configurations_on_rational_edges_cost_the_filters_alike() {
    let q = |n: i64| Q::from_integer(n.into());
    let rectangle = vec![[q(0), q(0)], [q(40), q(0)], [q(40), q(30)], [q(0), q(30)]];
    let rectangle = Part::from_vertices(rectangle, None, None).unwrap();
    let mut rng = common::Rng(0x5EED_F1A5);
    let share = |part: &Part, rng: &mut common::Rng| {
        let (mut filtered, mut exact) = (0, 0);
        for _ in 0..400 {
            let k = (rng.next() % part.len() as u64) as usize;
            let theta = Angle::from_degrees(rng.uniform(-180.0, 180.0)).angle;
            let phi1 = flush_angle(part.vertices(), &theta, k).unwrap();
            let phi2 = Angle::from_degrees(rng.uniform(-180.0, 180.0)).angle;
            let mu = [rng.rational(1, 97), rng.rational(1, 97)]
                .map(|m| m.abs() + Q::new(1.into(), 10.into()));
            twopalm::algebra::reset_filter_stats();
            outcome(part, &theta, &phi1, &phi2, &mu);
            let s = twopalm::algebra::filter_stats();
            (filtered, exact) = (filtered + s.filtered, exact + s.exact);
        }
        filtered as f64 / (filtered + exact) as f64
    };
    let rational = share(&rectangle, &mut rng);
    let irrational = loop {
        if let Some(part) = random_part(&mut rng) {
            break share(&part, &mut rng);
        }
    };
    println!(
        "share decided by the filters at flush configurations: {:.1}% on rational edges, {:.1}% \
         on irrational ones",
        100.0 * rational,
        100.0 * irrational
    );
    assert!(
        (rational - irrational).abs() < 0.1,
        "{rational} against {irrational}"
    );
}
