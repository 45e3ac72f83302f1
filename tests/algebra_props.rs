//! Property tests of the exact algebra kernel: root isolation against known roots, algebraic
//! comparison against rational arithmetic, and the filtered sign against exact evaluation.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use proptest::prelude::*;
use twopalm::algebra::linalg::orient2d;
use twopalm::algebra::{
    f64_to_rational, isolate_real_roots, Algebraic, ExactKernel, Kernel, Rat, RootInterval, Sign,
    ZPoly,
};

fn q(n: i64, d: i64) -> BigRational {
    BigRational::new(n.into(), d.into())
}

/// A random rational p/q with |p| ≤ 10⁶ and 1 ≤ q ≤ 10⁶.
fn rational() -> impl Strategy<Value = BigRational> {
    (-1_000_000i64..=1_000_000, 1i64..=1_000_000).prop_map(|(n, d)| q(n, d))
}

/// Roots for a product of linear factors: random rationals, some repeated, and some pairs closer
/// than 10⁻¹².
fn root_list() -> impl Strategy<Value = Vec<BigRational>> {
    (
        prop::collection::vec(rational(), 1..6),
        prop::collection::vec(0usize..6, 0..3),
        prop::collection::vec((0usize..6, 13u32..18), 0..2),
    )
        .prop_map(|(mut roots, repeats, close)| {
            let n = roots.len();
            for i in repeats {
                roots.push(roots[i % n].clone());
            }
            for (i, e) in close {
                let r =
                    &roots[i % n] + q(1, 1) / BigRational::from_integer(BigInt::from(10).pow(e));
                roots.push(r);
            }
            roots
        })
}

/// Checks that `intervals` isolate exactly the distinct values of `roots`, in order.
fn assert_isolates(p: &ZPoly, roots: &[BigRational], intervals: &[RootInterval]) {
    let mut distinct = roots.to_vec();
    distinct.sort();
    distinct.dedup();
    assert_eq!(intervals.len(), distinct.len(), "{p}: {intervals:?}");
    for (w, pair) in intervals.windows(2).enumerate() {
        assert!(
            pair[0].hi() <= pair[1].lo(),
            "intervals {w} and {} overlap",
            w + 1
        );
    }
    for (iv, r) in intervals.iter().zip(&distinct) {
        match iv {
            RootInterval::Exact(x) => assert_eq!(x, r),
            RootInterval::Open(lo, hi) => {
                assert!(lo < r && r < hi, "{r} not in ({lo}, {hi})");
                assert!(!p.eval_rational(lo).is_zero() && !p.eval_rational(hi).is_zero());
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn isolates_products_of_linear_factors(roots in root_list()) {
        let p = ZPoly::from_roots(&roots);
        assert_isolates(&p, &roots, &isolate_real_roots(&p));
    }

    #[test]
    fn isolation_ignores_factors_without_real_roots(roots in root_list(), c in 1i64..1000) {
        // (x² + c) has no real roots; the real roots stay those of the linear factors.
        let p = &ZPoly::from_roots(&roots) * &ZPoly::from_i64s(&[c, 0, 1]);
        assert_isolates(&p, &roots, &isolate_real_roots(&p));
    }

    #[test]
    fn algebraic_order_matches_rationals(a in rational(), b in rational(), c in 2i64..50) {
        // a and b as roots of (x − a)(x − b)(x² − c): the order and equality of the held
        // algebraic numbers must agree with rational arithmetic.
        let p = &ZPoly::from_roots(&[a.clone(), b.clone()]) * &ZPoly::from_i64s(&[-c, 0, 1]);
        let roots = Algebraic::real_roots(&p);
        let find = |x: &BigRational| {
            roots
                .iter()
                .find(|r| {
                    let (lo, hi) = r.bounds();
                    &lo <= x && x <= &hi && r.to_rational().as_ref() == Some(x)
                })
                .cloned()
                .expect("every rational root is found")
        };
        let (ra, rb) = (find(&a), find(&b));
        prop_assert_eq!(ra.cmp(&rb), a.cmp(&b));
        prop_assert_eq!(ra == rb, a == b);
        // Against the irrational roots ±√c as well, held through another polynomial.
        let sqrt_c = Algebraic::real_roots(&ZPoly::from_i64s(&[-c, 0, 1]))[1].clone();
        let exact_side = (&a * &a).cmp(&BigRational::from_integer(c.into()));
        let expected = if a <= BigRational::zero() {
            std::cmp::Ordering::Less
        } else {
            exact_side
        };
        prop_assert_eq!(ra.cmp(&sqrt_c), expected);
        prop_assert_eq!(Algebraic::from_rational(a.clone()).cmp(&ra), std::cmp::Ordering::Equal);
    }

    #[test]
    fn filtered_sign_is_exact_on_zero_and_one_ulp_away(
        px in -1000i32..1000, py in -1000i32..1000,
        dx in -64i32..64, dy in -64i32..64,
        k in 1i32..40, shift in -20i32..20, which in 0usize..4,
    ) {
        // Collinear points with f64-exact coordinates: p, p + d, p + k·d, scaled by 2^shift.
        let s = 2f64.powi(shift);
        let p = [f64::from(px) * s, f64::from(py) * s];
        let q = [p[0] + f64::from(dx) * s, p[1] + f64::from(dy) * s];
        let r = [p[0] + f64::from(k * dx) * s, p[1] + f64::from(k * dy) * s];
        let rat = |x: f64| Rat::new(f64_to_rational(x).unwrap());
        let exact_sign = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
            let e = |x: f64| f64_to_rational(x).unwrap();
            let v = (e(q[0]) - e(p[0])) * (e(r[1]) - e(p[1])) - (e(q[1]) - e(p[1])) * (e(r[0]) - e(p[0]));
            Sign::from(&v)
        };
        let decide = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
            ExactKernel::decide(&orient2d(p.map(rat), q.map(rat), r.map(rat)))
        };
        prop_assert_eq!(decide(p, q, r), Sign::Zero);
        prop_assert_eq!(decide(p, q, r), exact_sign(p, q, r));
        // One ulp off in one coordinate of r.
        let mut r2 = r;
        let i = which % 2;
        r2[i] = if which < 2 { r2[i].next_up() } else { r2[i].next_down() };
        prop_assert_eq!(decide(p, q, r2), exact_sign(p, q, r2));
    }

    #[test]
    fn polynomial_sign_is_exact_at_a_root_and_one_ulp_away(n in -1_000_000i64..1_000_000, e in 0i32..30) {
        // A root that is an f64 exactly, and its two f64 neighbours.
        let root = n as f64 / 2f64.powi(e);
        let x = f64_to_rational(root).unwrap();
        let p = &ZPoly::linear_root(&x) * &ZPoly::from_i64s(&[7, 0, 1]);
        prop_assert_eq!(p.sign_at(&x), Sign::Zero);
        for y in [root.next_up(), root.next_down()] {
            let y = f64_to_rational(y).unwrap();
            prop_assert_eq!(p.sign_at(&y), Sign::from(&p.eval_rational(&y)));
        }
    }
}

#[test]
fn roots_closer_than_1e_minus_12_are_separated() {
    let a = q(1, 3);
    let b = &a + BigRational::new(BigInt::one(), BigInt::from(10).pow(15));
    let p = ZPoly::from_roots(&[a.clone(), b.clone(), b.clone()]);
    let roots = isolate_real_roots(&p);
    assert_isolates(&p, &[a, b], &roots);
}
