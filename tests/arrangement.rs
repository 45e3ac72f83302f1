//! The certified slice decomposition: consistency with the mechanics, topology, degenerate
//! slices and snapshots.

mod common;

use std::collections::{HashSet, VecDeque};

use num_bigint::BigInt;
use num_rational::BigRational;
use twopalm::algebra::Angle;
use twopalm::arrangement::{Location, Slice};
use twopalm::mechanics::BoundaryKind;
use twopalm::task::{Part, Task};

type Q = BigRational;

fn q(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

fn slices() -> Vec<(&'static str, Slice)> {
    let block = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let pentagon = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let deg = |d: f64| Angle::from_degrees(d).angle;
    vec![
        (
            "figure 20 block at 20°",
            Slice::new(&block, deg(20.0)).unwrap(),
        ),
        ("pentagon at 0°", Slice::new(&pentagon, deg(0.0)).unwrap()),
        ("pentagon at 35°", Slice::new(&pentagon, deg(35.0)).unwrap()),
        (
            "pentagon at -110°",
            Slice::new(&pentagon, deg(-110.0)).unwrap(),
        ),
    ]
}

/// Every cell's sample classifies to the cell's label, and point location agrees with the
/// mechanics at random rational points.
fn check_consistency(name: &str, slice: &Slice, points: usize, seed: u64) {
    for c in &slice.cells {
        let (label, contacts) = slice.label_at(&c.sample.0, &c.sample.1).unwrap();
        assert_eq!(label, c.label, "{name}: cell {} sample", c.id);
        let (a, b) = slice.rectangles[c.rect].pair;
        assert_eq!(
            contacts,
            [
                twopalm::mechanics::ContactKind::Vertex(a),
                twopalm::mechanics::ContactKind::Vertex(b)
            ]
        );
    }
    let mut rng = common::Rng(seed);
    let (mut located, mut invalid, mut on_boundary) = (0, 0, 0);
    for _ in 0..points {
        let (p1, p2) = (
            Angle::from_tan_half(rng.rational(5, 1000)),
            Angle::from_tan_half(rng.rational(5, 1000)),
        );
        match slice.locate(&p1, &p2).unwrap() {
            Location::Cell(c) => {
                let (label, _) = slice.label_at(&p1, &p2).unwrap();
                assert_eq!(
                    label, slice.cells[c].label,
                    "{name}: point ({p1}, {p2}) in cell {c}"
                );
                located += 1;
            }
            Location::Invalid { .. } => invalid += 1,
            _ => on_boundary += 1,
        }
    }
    println!("{name}: {} cells, {} regions; of {points} random points {located} located and checked, {invalid} on one vertex, {on_boundary} on a boundary", slice.cells.len(), slice.regions.len());
    assert!(located > points / 2);
}

#[test]
fn decompositions_agree_with_the_mechanics() {
    for (i, (name, slice)) in slices().iter().enumerate() {
        check_consistency(name, slice, 20_000, 100 + i as u64);
    }
}

fn components(slice: &Slice, keep: &dyn Fn(usize) -> bool) -> usize {
    let mut seen = vec![false; slice.cells.len()];
    let mut count = 0;
    for start in (0..slice.cells.len()).filter(|&c| keep(c)) {
        if seen[start] {
            continue;
        }
        count += 1;
        let mut queue = VecDeque::from([start]);
        seen[start] = true;
        while let Some(c) = queue.pop_front() {
            for n in slice.graph.neighbors(petgraph::graph::NodeIndex::new(c)) {
                let n = n.index();
                if keep(n) && !seen[n] {
                    seen[n] = true;
                    queue.push_back(n);
                }
            }
        }
    }
    count
}

/// The cell graph is connected, every region is connected, and cells just either side of the
/// seam φ₁ = 0 are one cell or neighbours.
fn check_topology(name: &str, slice: &Slice) {
    // Without the same-vertex squares the torus stays connected, across both seams.
    assert_eq!(
        components(slice, &|_| true),
        1,
        "{name}: the cell graph is connected"
    );
    for r in &slice.regions {
        let cells: HashSet<usize> = r.cells.iter().copied().collect();
        assert_eq!(
            components(slice, &|c| cells.contains(&c)),
            1,
            "{name}: region {} is connected",
            r.id
        );
    }
    // The seam φ₁ = 0° = 360°: cells just either side of it are one cell or neighbours.
    let eps = q(1, 1_000_000);
    for k in 0..36 {
        let phi2 = Angle::from_degrees(10.0 * f64::from(k) + 3.0).angle;
        let a = slice
            .locate(&Angle::from_tan_half(eps.clone()), &phi2)
            .unwrap();
        let b = slice
            .locate(&Angle::from_tan_half(-eps.clone()), &phi2)
            .unwrap();
        if let (Location::Cell(a), Location::Cell(b)) = (a, b) {
            let joined = a == b
                || slice.graph.contains_edge(
                    petgraph::graph::NodeIndex::new(a),
                    petgraph::graph::NodeIndex::new(b),
                );
            assert!(joined, "{name}: cells {a} and {b} across φ₁ = 0");
        }
    }
}

#[test]
fn topology() {
    for (name, slice) in slices() {
        check_topology(name, &slice);
    }
}

#[test]
fn counts_do_not_depend_on_the_starting_vertex() {
    for path in ["fixtures/figure18.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let theta = Angle::from_degrees(20.0).angle;
        let base = Slice::new(&task, theta.clone()).unwrap();
        let n = task.part.len();
        for shift in 1..n {
            let mut verts = task.part.input_vertices();
            verts.rotate_left(shift);
            let mut t2 = task.clone();
            t2.part =
                Part::from_vertices(verts, Some(task.part.input_center_of_mass().clone()), None)
                    .unwrap();
            let other = Slice::new(&t2, theta.clone()).unwrap();
            assert_eq!(
                (other.cells.len(), other.regions.len(), other.pieces.len()),
                (base.cells.len(), base.regions.len(), base.pieces.len()),
                "{path} starting at vertex {shift}"
            );
        }
    }
}

#[test]
fn a_contact_exactly_on_the_centre_of_mass_vertical() {
    // A 6 × 8 block centred on its centre of mass: at tan(θ/2) = 1/3 the corner (−3, −4) turns
    // to (0, −5), straight below the centre of mass.
    let mut task = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    task.part = Part::from_vertices(
        vec![
            [q(-3, 1), q(-4, 1)],
            [q(3, 1), q(-4, 1)],
            [q(3, 1), q(4, 1)],
            [q(-3, 1), q(4, 1)],
        ],
        None,
        None,
    )
    .unwrap();
    let theta = Angle::from_tan_half(q(1, 3));
    let slice = Slice::new(&task, theta).unwrap();
    // The constant boundary "contact on the centre-of-mass vertical" vanishes identically for
    // the rectangles with palm 1 (or palm 2) on vertex 0.
    let on_vertical =
        slice.scene().boundary_set(0, 1).into_iter().any(|b| {
            b.kind == BoundaryKind::ContactOnComVertical { surface: 0 } && b.poly.is_zero()
        });
    assert!(on_vertical);
    check_consistency("block with a contact on the vertical", &slice, 5_000, 7);
}

#[test]
fn three_curves_through_one_point() {
    // Where palm 1's e⁻ line passes through palm 2's contact (a vertical line) and palm 2's e⁺
    // line passes through palm 1's contact (a horizontal line), both edge lines are the line
    // through the contacts, so the critical curve (e⁻, e⁺) passes through the crossing too.
    let task = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let slice = Slice::new(&task, Angle::from_degrees(20.0).angle).unwrap();
    let mut found = 0;
    for (ri, r) in slice.rectangles.iter().enumerate() {
        let vertical = r.verticals().iter().find(|v| {
            v.kind
                == BoundaryKind::EdgeThroughOtherContact {
                    surface: 0,
                    edge: twopalm::mechanics::ConeEdge::Minus,
                }
        });
        let Some(v) = vertical else { continue };
        let xs: Vec<Angle> = Angle::roots_of(&v.poly, 2)
            .into_iter()
            .filter(|x| x.is_strictly_between_ccw(&r.x_arc.0, &r.x_arc.1))
            .collect();
        let curve = |kind: BoundaryKind| r.curves().iter().position(|c| c.kind == kind);
        let (Some(h), Some(c)) = (
            curve(BoundaryKind::EdgeThroughOtherContact {
                surface: 1,
                edge: twopalm::mechanics::ConeEdge::Plus,
            }),
            curve(BoundaryKind::CriticalCurve {
                edge1: twopalm::mechanics::ConeEdge::Minus,
                edge2: twopalm::mechanics::ConeEdge::Plus,
            }),
        ) else {
            continue;
        };
        for x in xs {
            let (Some(yh), Some(yc)) = (r.curve_over(h, &x).unwrap(), r.curve_over(c, &x).unwrap())
            else {
                continue;
            };
            if yh.is_strictly_between_ccw(&r.y_arc.0, &r.y_arc.1) {
                assert_eq!(
                    yh, yc,
                    "rectangle {ri}: the critical curve passes through the crossing exactly"
                );
                assert!(r.events.contains(&x), "the triple point is an event");
                found += 1;
                // Labels around it, located and computed directly, agree.
                for (dx, dy) in [(1, 1), (1, -1), (-1, 1), (-1, -1), (3, 1), (1, 3)] {
                    let d = q(1, 10_000);
                    let (tx, ty) = (
                        x.tan_half().unwrap().bounds().0,
                        yh.tan_half().unwrap().bounds().0,
                    );
                    let p1 = Angle::from_tan_half(tx + &d * Q::from_integer(dx.into()));
                    let p2 = Angle::from_tan_half(ty + &d * Q::from_integer(dy.into()));
                    if let Location::Cell(cell) = slice.locate(&p1, &p2).unwrap() {
                        assert_eq!(slice.label_at(&p1, &p2).unwrap().0, slice.cells[cell].label);
                    }
                }
            }
        }
    }
    assert!(found > 0, "the slice has a triple point inside a rectangle");
}

#[test]
fn snapshots() {
    let block = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let fig20 = Slice::new(&block, Angle::from_degrees(20.0).angle).unwrap();
    insta::assert_snapshot!("figure20_dump", fig20.canonical_dump());
    insta::assert_snapshot!(
        "figure20_svg",
        twopalm::render::slice_svg(&fig20, "figure 20")
    );
    let pentagon = Task::load("fixtures/figure4.json".as_ref()).unwrap();
    let p = Slice::new(&pentagon, Angle::from_degrees(35.0).angle).unwrap();
    insta::assert_snapshot!("pentagon35_dump", p.canonical_dump());
    insta::assert_snapshot!(
        "pentagon35_svg",
        twopalm::render::slice_svg(&p, "pentagon at 35°")
    );
}

/// Points spread through the open arc `(lo, hi)`, by repeated rational bisection.
fn points_in(lo: &Angle, hi: &Angle, depth: usize) -> Vec<Angle> {
    if depth == 0 {
        return Vec::new();
    }
    let m = lo.rational_between(hi);
    let mut out = points_in(lo, &m, depth - 1);
    out.push(m.clone());
    out.extend(points_in(&m, hi, depth - 1));
    out
}

/// Checks the rotation arc of palm `axis` through `(φ₁, φ₂)`, which lies in cell `cell`:
/// inside it the label is the cell's; just past either end (10⁻¹² in tan-half) it is another,
/// or the palms share a vertex. Returns the points checked inside and the ends checked.
fn check_rotation_arc(
    slice: &Slice,
    cell: usize,
    (phi1, phi2): (&Angle, &Angle),
    axis: twopalm::arrangement::Axis,
) -> (usize, usize) {
    use twopalm::arrangement::Axis;
    let c = &slice.cells[cell];
    let at = |m: &Angle| match axis {
        Axis::Phi1 => (m.clone(), phi2.clone()),
        Axis::Phi2 => (phi1.clone(), m.clone()),
    };
    let (lo, hi) = slice
        .rotation_arc(phi1, phi2, axis)
        .unwrap_or_else(|e| panic!("φ = ({phi1}, {phi2}), {axis:?}: {e}"))
        .unwrap();
    let mut inside = 0;
    for m in points_in(&lo, &hi, 4) {
        let (p1, p2) = at(&m);
        assert_eq!(
            slice.label_at(&p1, &p2).unwrap().0,
            c.label,
            "inside the arc"
        );
        inside += 1;
    }
    let own = match axis {
        Axis::Phi1 => slice.rectangles[c.rect].pair.1,
        Axis::Phi2 => slice.rectangles[c.rect].pair.0,
    };
    let tiny = q(1, 1_000_000_000_000);
    let mut ends = 0;
    for (end, sign) in [(&hi, 1), (&lo, -1)] {
        let Some(t) = end.tan_half() else { continue };
        let (a, b) = t.bounds();
        let past = if sign > 0 { b + &tiny } else { a - &tiny };
        let m = Angle::from_tan_half(past);
        let (p1, p2) = at(&m);
        let moving = if axis == Axis::Phi1 { &p1 } else { &p2 };
        let vertex = slice
            .arcs
            .iter()
            .position(|(l, h)| moving.is_strictly_between_ccw(l, h));
        if vertex != Some(own) {
            let label = slice.label_at(&p1, &p2).unwrap().0;
            assert_ne!(label, c.label, "just past the arc's end the label changes");
        }
        ends += 1;
    }
    (inside, ends)
}

#[test]
fn rotation_arcs_keep_the_label() {
    use twopalm::arrangement::{Axis, Location};
    let block = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let slice = Slice::new(&block, Angle::from_degrees(20.0).angle).unwrap();
    let (mut checked, mut ends_checked) = (0, 0);
    let equilibria = (0..slice.cells.len()).filter(|&k| {
        matches!(
            slice.cells[k].label,
            twopalm::mechanics::StaticLabel::Equilibrium(_)
        )
    });
    for k in equilibria.take(40) {
        let c = &slice.cells[k];
        for axis in [Axis::Phi1, Axis::Phi2] {
            let (i, e) = check_rotation_arc(&slice, k, (&c.sample.0, &c.sample.1), axis);
            checked += i;
            ends_checked += e;
        }
    }
    assert!(
        checked > 500 && ends_checked > 40,
        "{checked} {ends_checked}"
    );
    // With the fixed palm at 180° (tan-half ∞), as palm 2 often is.
    let mut at_half_turn = 0;
    for deg in (0..36).map(|i| 5.0 + 10.0 * i as f64) {
        let moving = Angle::from_degrees(deg).angle;
        for (axis, phis) in [
            (Axis::Phi1, (moving.clone(), Angle::HalfTurn)),
            (Axis::Phi2, (Angle::HalfTurn, moving.clone())),
        ] {
            let Ok(Location::Cell(k)) = slice.locate(&phis.0, &phis.1) else {
                continue;
            };
            if !matches!(
                slice.cells[k].label,
                twopalm::mechanics::StaticLabel::Equilibrium(_)
            ) {
                continue;
            }
            check_rotation_arc(&slice, k, (&phis.0, &phis.1), axis);
            at_half_turn += 1;
        }
    }
    assert!(
        at_half_turn > 3,
        "{at_half_turn} equilibrium points with a palm at 180°"
    );
}

#[test]
fn locate_at_irrational_angles() {
    // φ₁ along (1, 2) has an irrational tan-half; a rational point 10⁻¹² away in tan-half lies
    // in the same cell (no boundary is that close here), located the exact-direction way.
    let block = Task::load("fixtures/figure18.json".as_ref()).unwrap();
    let slice = Slice::new(&block, Angle::from_degrees(20.0).angle).unwrap();
    let phi1 = Angle::from_direction(&q(1, 1), &q(2, 1));
    let t = phi1.tan_half().unwrap().bounds().0;
    let near = Angle::from_tan_half(t);
    let mut compared = 0;
    for k in 0..72 {
        let phi2 = Angle::from_degrees(5.0 * f64::from(k) + 1.0).angle;
        if let (Location::Cell(a), Location::Cell(b)) = (
            slice.locate(&phi1, &phi2).unwrap(),
            slice.locate(&near, &phi2).unwrap(),
        ) {
            assert_eq!(a, b, "φ₂ = {}°", 5 * k + 1);
            compared += 1;
        }
    }
    assert!(compared > 20, "{compared}");
}

#[test]
fn many_orientations_decompose_consistently() {
    // Random and special orientations (0°, 90°, 180°, 270°) of both paper parts: every slice
    // decomposes, and located labels agree with the mechanics at random points.
    let mut rng = common::Rng(4242);
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let mut thetas: Vec<f64> = vec![0.0, 90.0, 180.0, 270.0];
        thetas.extend((0..8).map(|_| rng.uniform(0.0, 360.0)));
        for (i, deg) in thetas.into_iter().enumerate() {
            let slice = Slice::new(&task, Angle::from_degrees(deg).angle)
                .unwrap_or_else(|e| panic!("{path} θ = {deg}: {e}"));
            check_consistency(
                &format!("{path} θ = {deg:.2}°"),
                &slice,
                300,
                900 + i as u64,
            );
        }
    }
}

#[test]
fn a_curve_through_180_degrees_over_an_irrational_event() {
    // At these orientations of the kite, palm 2's cone edge e⁺ lines up with the line through
    // both contacts (vertices 0 and 2) exactly at φ₂ = 180° (tan-half ∞), for every φ₁: a
    // horizontal curve at 180°. Over an irrational strip end the fibre is found through the norm
    // Res(P, m), whose root at 180° must be read with the norm's own formal degree
    // (deg_y P · deg m), not P's; the old code lost it and failed with "inconsistent cells".
    let json = r#"{"name": "kite", "part": {"vertices_mm": [[0, 0], [50, 0], [60, 30], [10, 35]]}, "friction": {"palm1": 0.50, "palm2": 0.50}, "start_edge": 0, "goal_edge": 1}"#;
    let task = Task::from_json(json, "kite").unwrap();
    let thetas = [
        ("0", Angle::zero()),
        ("180°", Angle::HalfTurn),
        ("tan-half 2", Angle::from_tan_half(q(2, 1))),
        ("tan-half -1/2", Angle::from_tan_half(q(-1, 2))),
    ];
    for (i, (name, theta)) in thetas.into_iter().enumerate() {
        let name = format!("kite at θ = {name}");
        let slice = Slice::new(&task, theta).unwrap_or_else(|e| panic!("{name}: {e}"));
        // The degenerate case is really there: a curve at exactly 180° over an irrational event.
        let at_half_turn = slice.rectangles.iter().any(|r| {
            r.events.iter().any(|x| {
                x.tan_half().is_some_and(|t| t.as_rational().is_none())
                    && (0..r.curves().len())
                        .any(|k| r.curve_over(k, x).unwrap() == Some(Angle::HalfTurn))
            })
        });
        assert!(
            at_half_turn,
            "{name}: a curve at 180° over an irrational event"
        );
        check_consistency(&name, &slice, 3_000, 7_000 + i as u64);
        check_topology(&name, &slice);
    }
}
