//! Boundary test: along random paths in (φ₁, φ₂) at random θ, every change of the static label
//! between neighbouring exact samples is explained by a boundary polynomial changing sign there,
//! or by a contact vertex changing. Without the axis-parallel lines this fails.

mod common;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;
use twopalm::algebra::{limit_denominator, Angle, BiPoly, ExactKernel, Sign};
use twopalm::mechanics::{Boundary, BoundaryKind, ContactKind, Scene};
use twopalm::task::Task;

type Q = BigRational;

/// An exact tan-half near `deg` degrees (denominator at most 10⁹, so samples are dense).
fn tan_half(deg: f64) -> Q {
    let t = BigRational::from_float((deg.to_radians() / 2.0).tan()).unwrap();
    limit_denominator(&t, &BigInt::from(1_000_000_000))
}

struct Sample {
    h: [[Q; 2]; 2],
    contacts: Vec<ContactKind>,
    label: twopalm::mechanics::StaticLabel,
}

/// Counts label changes between neighbouring samples that no kept boundary explains.
fn unexplained(
    task: &Task,
    seed: u64,
    paths: usize,
    steps: usize,
    keep: &dyn Fn(&Boundary) -> bool,
) -> (usize, usize) {
    let mut rng = common::Rng(seed);
    let (mut changes, mut bad) = (0, 0);
    for _ in 0..paths {
        let theta = Angle::from_tan_half(tan_half(rng.uniform(-179.0, 179.0)));
        let (a1, a2) = (rng.uniform(-179.0, 179.0), rng.uniform(-179.0, 179.0));
        let (b1, b2) = (rng.uniform(-179.0, 179.0), rng.uniform(-179.0, 179.0));
        let mut prev: Option<Sample> = None;
        for k in 0..=steps {
            let f = k as f64 / steps as f64;
            let t1 = tan_half(a1 + (b1 - a1) * f);
            let t2 = tan_half(a2 + (b2 - a2) * f);
            let scene = Scene::two_palms(
                task,
                theta.clone(),
                Angle::from_tan_half(t1.clone()),
                Angle::from_tan_half(t2.clone()),
            )
            .unwrap();
            let out = scene.static_outcome::<ExactKernel>();
            let label = if out.equilibrium {
                twopalm::mechanics::StaticLabel::Equilibrium(out.sliding)
            } else {
                twopalm::mechanics::StaticLabel::NoEquilibrium
            };
            let cur = Sample {
                h: [[Q::one(), t1], [Q::one(), t2]],
                contacts: out.contacts.clone(),
                label,
            };
            if let Some(p) = &prev {
                if p.label != cur.label {
                    changes += 1;
                    let explained = p.contacts != cur.contacts
                        || match cur.contacts.as_slice() {
                            [ContactKind::Vertex(a), ContactKind::Vertex(b)] => scene
                                .boundary_set(*a, *b)
                                .iter()
                                .filter(|b| keep(b))
                                .any(|b| {
                                    b.sign_at(&p.h[0], &p.h[1]) != b.sign_at(&cur.h[0], &cur.h[1])
                                }),
                            _ => true,
                        };
                    bad += usize::from(!explained);
                }
            }
            prev = Some(cur);
        }
    }
    (changes, bad)
}

fn is_axis_line(b: &Boundary) -> bool {
    matches!(b.kind, BoundaryKind::EdgeThroughOtherContact { .. })
}

#[test]
fn every_label_change_crosses_a_boundary() {
    for (path, seed) in [("fixtures/figure3.json", 11), ("fixtures/figure4.json", 12)] {
        let task = Task::load(path.as_ref()).unwrap();
        let (changes, bad) = unexplained(&task, seed, 40, 400, &|_| true);
        println!("{path}: {changes} label changes along 40 paths, {bad} unexplained");
        assert!(
            changes > 50,
            "too few label changes to test anything: {changes}"
        );
        assert_eq!(bad, 0);
    }
}

#[test]
fn dropping_the_axis_parallel_lines_breaks_it() {
    let mut total_bad = 0;
    for (path, seed) in [("fixtures/figure3.json", 11), ("fixtures/figure4.json", 12)] {
        let task = Task::load(path.as_ref()).unwrap();
        let (changes, bad) = unexplained(&task, seed, 40, 400, &|b| !is_axis_line(b));
        println!("{path}: without the axis-parallel lines, {bad} of {changes} label changes are unexplained");
        total_bad += bad;
    }
    assert!(total_bad > 0, "the axis-parallel lines should be needed");
}

#[test]
fn theta_form_agrees_with_slice_form() {
    // At random rational (θ, φ₁, φ₂) and every vertex pair, each boundary polynomial in s (palm
    // angles fixed) has the sign of the same boundary in (t₁, t₂) (θ fixed).
    let mut rng = common::Rng(77);
    for path in ["fixtures/figure3.json", "fixtures/figure4.json"] {
        let task = Task::load(path.as_ref()).unwrap();
        let n = task.part.len();
        for _ in 0..60 {
            let (s, t1, t2) = (
                rng.rational(3, 500),
                rng.rational(4, 500),
                rng.rational(4, 500),
            );
            let scene = Scene::two_palms(
                &task,
                Angle::from_tan_half(s.clone()),
                Angle::from_tan_half(t1.clone()),
                Angle::from_tan_half(t2.clone()),
            )
            .unwrap();
            for a in 0..n {
                for b in (0..n).filter(|&b| b != a) {
                    let slice_form = scene.boundary_set(a, b);
                    let theta_form = scene.boundary_set_in_theta(a, b).unwrap();
                    assert_eq!(slice_form.len(), theta_form.len());
                    for (x, y) in slice_form.iter().zip(&theta_form) {
                        assert_eq!(x.kind, y.kind);
                        let hs = [Q::one(), t1.clone()];
                        let ht = [Q::one(), t2.clone()];
                        let sign_t = x.sign_at(&hs, &ht);
                        let sign_s = twopalm::algebra::Sign::from(&y.poly.eval_rational(&s));
                        assert_eq!(sign_t, sign_s, "{path} {:?} at pair ({a}, {b})", x.kind);
                    }
                }
            }
        }
    }
}

// --- Boundary::sign_at, the homogeneous evaluation the cuts are decided by ---

fn q(n: i64, d: i64) -> Q {
    Q::new(n.into(), d.into())
}

/// `t₁·t₂ + 2·t₂ − 3`, formal degrees (1, 1).
fn boundary() -> Boundary {
    Boundary {
        kind: BoundaryKind::ContactOnComVertical { surface: 0 },
        poly: BiPoly::from_terms(&[(1, 1, 1), (0, 1, 2), (0, 0, -3)]),
        degrees: (1, 1),
    }
}

#[test]
fn the_sign_at_180_degrees_is_the_leading_form_in_that_palm() {
    let b = boundary();
    let infinity = [q(0, 1), q(1, 1)];
    // φ₂ = 180°: only the t₂¹ terms are left, t₁ + 2.
    assert_eq!(b.sign_at(&[q(1, 1), q(-3, 1)], &infinity), Sign::Negative);
    assert_eq!(b.sign_at(&[q(1, 1), q(0, 1)], &infinity), Sign::Positive);
    assert_eq!(b.sign_at(&[q(1, 1), q(-2, 1)], &infinity), Sign::Zero);
    // φ₁ = 180°: only the t₁¹ terms, t₂.
    assert_eq!(b.sign_at(&infinity, &[q(1, 1), q(-1, 5)]), Sign::Negative);
    assert_eq!(b.sign_at(&infinity, &[q(1, 1), q(1, 5)]), Sign::Positive);
    // Both: the t₁·t₂ coefficient.
    assert_eq!(b.sign_at(&infinity, &infinity), Sign::Positive);
}

#[test]
fn the_sign_is_the_polynomials_at_finite_angles_and_ignores_a_positive_scale() {
    let b = boundary();
    for (t1, t2) in [(0, 1), (1, 1), (-1, 3), (5, -2), (-7, -1), (3, 1)] {
        let (t1, t2) = (q(t1, 2), q(t2, 3));
        let direct = Sign::from(&(&t1 * &t2 + q(2, 1) * &t2 - q(3, 1)));
        assert_eq!(
            b.sign_at(&[q(1, 1), t1.clone()], &[q(1, 1), t2.clone()]),
            direct
        );
        // (c, c·t) is the same angle for c > 0.
        let (c1, c2) = (q(3, 1), q(2, 7));
        let scaled = b.sign_at(&[c1.clone(), &c1 * &t1], &[c2.clone(), &c2 * &t2]);
        assert_eq!(scaled, direct, "at t = ({t1}, {t2})");
    }
}
