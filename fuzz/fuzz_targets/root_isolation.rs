//! Real root isolation against exact checks of its intervals: for a random integer polynomial
//! (raw coefficients, or a product of linear and quadratic factors with repeated and nearly
//! equal roots), `isolate_real_roots` must return increasing, disjoint entries, each exact root
//! a root, each open interval with nonzero ends and exactly one distinct root inside (Sturm),
//! and as many entries as the polynomial has distinct real roots (Sturm). `isolate_roots_in`
//! must agree on a random subinterval.
#![no_main]

use libfuzzer_sys::fuzz_target;
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use twopalm::algebra::{isolate_real_roots, isolate_roots_in, RootInterval, ZPoly};
use twopalm_fuzz::{sturm_count, Bytes};

fn multiply(a: &[BigInt], b: &[BigInt]) -> Vec<BigInt> {
    let mut out = vec![BigInt::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn polynomial(b: &mut Bytes) -> Vec<BigInt> {
    if b.u8() % 2 == 0 {
        let degree = 1 + b.u8() as usize % 12;
        (0..=degree)
            .map(|_| match b.u8() % 4 {
                0 => BigInt::zero(),
                1 => BigInt::from(b.u64() as i64),
                _ => BigInt::from(b.small(50)),
            })
            .collect()
    } else {
        let mut p = vec![BigInt::one()];
        for _ in 0..1 + b.u8() % 4 {
            let factor = if b.u8() % 3 == 0 {
                // x² + bx + c: complex, double or a close real pair.
                vec![
                    BigInt::from(b.small(1000)),
                    BigInt::from(b.small(60)),
                    BigInt::one(),
                ]
            } else {
                // a·x − c with a up to 2¹⁶: roots close together.
                vec![
                    BigInt::from(b.small(1 << 15)),
                    BigInt::from(1 + i64::from(b.u16())),
                ]
            };
            for _ in 0..1 + b.u8() % 2 {
                p = multiply(&p, &factor);
            }
        }
        p
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let coeffs = polynomial(&mut b);
    let p = ZPoly::new(coeffs.clone());
    if p.is_zero() {
        return;
    }
    let roots = isolate_real_roots(&p);
    let check = |roots: &[RootInterval]| {
        for w in roots.windows(2) {
            assert!(w[0].hi() <= w[1].lo(), "out of order: {w:?} for {coeffs:?}");
            if let (RootInterval::Exact(x), RootInterval::Exact(y)) = (&w[0], &w[1]) {
                assert!(x < y, "a root twice: {x} for {coeffs:?}");
            }
        }
        for r in roots {
            match r {
                RootInterval::Exact(x) => {
                    assert!(
                        p.eval_rational(x).is_zero(),
                        "{x} is not a root of {coeffs:?}"
                    );
                }
                RootInterval::Open(lo, hi) => {
                    assert!(lo < hi, "empty interval {r:?}");
                    assert!(!p.eval_rational(lo).is_zero() && !p.eval_rational(hi).is_zero());
                    assert_eq!(
                        sturm_count(&coeffs, Some(lo), Some(hi)),
                        1,
                        "({lo}, {hi}) for {coeffs:?}"
                    );
                }
            }
        }
    };
    check(&roots);
    assert_eq!(
        roots.len(),
        sturm_count(&coeffs, None, None),
        "{coeffs:?}: {roots:?}"
    );
    let lo = b.rational(40, 64);
    let hi = &lo + b.rational(40, 64).abs() + BigRational::new(1.into(), 7.into());
    let inside = isolate_roots_in(&p, &lo, &hi);
    check(&inside);
    for r in &inside {
        // An open interval may share the ends of (lo, hi); an exact root lies strictly inside.
        let within = match r {
            RootInterval::Exact(x) => &lo < x && x < &hi,
            RootInterval::Open(a, b) => &lo <= a && b <= &hi,
        };
        assert!(within, "{r:?} outside ({lo}, {hi})");
    }
    // Sturm counts (lo, hi]; the isolation is on the open interval.
    let at_hi = usize::from(p.eval_rational(&hi).is_zero());
    assert_eq!(
        inside.len() + at_hi,
        sturm_count(&coeffs, Some(&lo), Some(&hi)),
        "roots of {coeffs:?} in ({lo}, {hi}): {inside:?}"
    );
});
