//! Real root isolation by Descartes' rule of signs and bisection (the Vincent–Collins–Akritas
//! method), with an f64 interval filter in front of the big-integer arithmetic.
//!
//! The search runs on `(0, 1)`: a polynomial `q` stands for one dyadic subinterval of the
//! original range. `var((x+1)ⁿ q(1/(x+1)))`, the sign variations after a Taylor shift, bounds the
//! number of roots of `q` in `(0, 1)` and equals it when it is 0 or 1. Halving is `2ⁿ q(x/2)` for the
//! left half and a Taylor shift of that for the right. Every sign the search reads is certified: by
//! an interval that excludes zero, or by exact integers when the first pass cannot tell.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};

use super::interval::Interval;
use super::kernel::{self, Outcome};
use super::poly::sign_variations;
use super::{Sign, ZPoly};

/// Where one real root of a polynomial lies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RootInterval {
    /// The root is exactly this rational.
    Exact(BigRational),
    /// Exactly one root lies in the open interval `(lo, hi)`, and the polynomial is nonzero at
    /// both ends.
    Open(BigRational, BigRational),
}

impl RootInterval {
    /// The lower end (the root itself when exact).
    pub fn lo(&self) -> &BigRational {
        match self {
            RootInterval::Exact(r) => r,
            RootInterval::Open(lo, _) => lo,
        }
    }

    /// The upper end (the root itself when exact).
    pub fn hi(&self) -> &BigRational {
        match self {
            RootInterval::Exact(r) => r,
            RootInterval::Open(_, hi) => hi,
        }
    }
}

/// Isolates every real root of `p` (a nonzero polynomial), in increasing order, one entry per
/// distinct root.
///
/// ```
/// use twopalm::algebra::{isolate_real_roots, ZPoly};
/// let p = ZPoly::from_i64s(&[-2, 0, 1]); // x² − 2
/// let roots = isolate_real_roots(&p);
/// assert_eq!(roots.len(), 2);
/// ```
pub fn isolate_real_roots(p: &ZPoly) -> Vec<RootInterval> {
    let sf = p.square_free_part();
    if sf.degree().unwrap_or(0) == 0 {
        return Vec::new();
    }
    let mut out = Vec::new();
    // A root at 0 is reported here; the two half-line searches see it as a root at the end of
    // their interval and keep their isolating intervals clear of it.
    if sf.coeff(0).is_zero() {
        out.push(RootInterval::Exact(BigRational::zero()));
    }
    let b = root_bound_log2(&sf);
    let bound = pow2(b);
    let neg: Vec<RootInterval> = isolate_scaled(&sf.reflect(), &bound)
        .into_iter()
        .map(|r| match r {
            RootInterval::Exact(x) => RootInterval::Exact(-x),
            RootInterval::Open(lo, hi) => RootInterval::Open(-hi, -lo),
        })
        .collect();
    out.extend(neg);
    out.extend(isolate_scaled(&sf, &bound));
    out.sort_by(|a, b| a.lo().cmp(b.lo()));
    out
}

/// Isolates the roots of `p` in the open interval `(lo, hi)`, in increasing order.
pub fn isolate_roots_in(p: &ZPoly, lo: &BigRational, hi: &BigRational) -> Vec<RootInterval> {
    if lo >= hi {
        return Vec::new();
    }
    let sf = p.square_free_part();
    if sf.degree().unwrap_or(0) == 0 {
        return Vec::new();
    }
    let w = hi - lo;
    let q = sf.compose_affine(lo, &w);
    let mut out: Vec<RootInterval> = isolate_unit(&q)
        .into_iter()
        .map(|f| f.map(|x| lo + &w * x))
        .collect();
    out.sort_by(|a, b| a.lo().cmp(b.lo()));
    out
}

/// The number of distinct real roots of `p` in the open interval `(lo, hi)`.
pub fn count_roots_in(p: &ZPoly, lo: &BigRational, hi: &BigRational) -> usize {
    isolate_roots_in(p, lo, hi).len()
}

/// Positive roots of the square-free `p`, all below `bound`.
fn isolate_scaled(p: &ZPoly, bound: &BigRational) -> Vec<RootInterval> {
    let q = p.compose_affine(&BigRational::zero(), bound);
    isolate_unit(&q)
        .into_iter()
        .map(|f| f.map(|x| bound * x))
        .collect()
}

/// `2^b` as a rational.
fn pow2(b: i64) -> BigRational {
    let p = BigInt::one() << b.unsigned_abs();
    if b >= 0 {
        BigRational::from_integer(p)
    } else {
        BigRational::new(BigInt::one(), p)
    }
}

/// `b` with every root of `p` (nonzero, degree ≥ 1) of modulus below `2^b`: Fujiwara's bound
/// `2·max |aₙ₋ᵢ/aₙ|^(1/i)`, read off the bit lengths.
fn root_bound_log2(p: &ZPoly) -> i64 {
    let c = p.coeffs();
    let n = c.len() - 1;
    let lc_bits = c[n].bits() as i64;
    let mut k = i64::MIN;
    for i in 1..=n {
        let a = &c[n - i];
        if a.is_zero() {
            continue;
        }
        // |a / lc| < 2^e, so |a / lc|^(1/i) < 2^⌈e/i⌉.
        let e = a.bits() as i64 - lc_bits + 1;
        k = k.max(e.div_euclid(i as i64) + i64::from(e.rem_euclid(i as i64) != 0));
    }
    if k == i64::MIN {
        0
    } else {
        k + 1
    }
}

/// A root found on `(0, 1)`: the dyadic interval `(c/2^k, (c+1)/2^k)`, or the exact point `c/2^k`.
struct Found {
    k: u32,
    c: BigInt,
    exact: bool,
}

impl Found {
    fn map(self, f: impl Fn(BigRational) -> BigRational) -> RootInterval {
        let scale = BigInt::one() << self.k;
        let at = |c: BigInt| f(BigRational::new(c, scale.clone()));
        if self.exact {
            RootInterval::Exact(at(self.c))
        } else {
            let hi = at(&self.c + 1u32);
            RootInterval::Open(at(self.c), hi)
        }
    }
}

/// Roots of `q` in the open interval `(0, 1)`; `q` is square-free.
fn isolate_unit(q: &ZPoly) -> Vec<Found> {
    let mut q = q.clone();
    let hi_root = q.coeffs().iter().fold(BigInt::zero(), |s, c| s + c).is_zero();
    let lo_root = q.coeff(0).is_zero();
    if lo_root {
        q = q.div_exact(&ZPoly::x()).expect("x divides a polynomial without constant term");
    }
    let intervals: Vec<Interval> = q.coeffs().iter().map(Interval::from_bigint).collect();
    if let Some(found) = descartes(intervals, lo_root, hi_root) {
        kernel::record(Outcome::Filtered);
        return found;
    }
    kernel::record(Outcome::Exact);
    descartes(q.coeffs().to_vec(), lo_root, hi_root)
        .expect("exact signs always decide")
}

/// Coefficient arithmetic the bisection needs: exact integers, or f64 intervals whose signs may
/// be undecided.
trait Coeff: Clone {
    fn add_assign(&mut self, rhs: &Self);
    fn mul_pow2(&mut self, k: u32);
    fn sign(&self) -> Option<Sign>;
}

impl Coeff for BigInt {
    fn add_assign(&mut self, rhs: &Self) {
        *self += rhs;
    }
    fn mul_pow2(&mut self, k: u32) {
        *self <<= k;
    }
    fn sign(&self) -> Option<Sign> {
        Some(Sign::from(self))
    }
}

impl Coeff for Interval {
    fn add_assign(&mut self, rhs: &Self) {
        *self = *self + *rhs;
    }
    fn mul_pow2(&mut self, k: u32) {
        *self = self.scale_pow2(k as i32);
    }
    fn sign(&self) -> Option<Sign> {
        Interval::sign(self)
    }
}

/// `c(x) ← c(x + 1)` in place.
fn taylor_shift_1<C: Coeff>(c: &mut [C]) {
    let n = c.len();
    for i in 0..n.saturating_sub(1) {
        for j in (i..n - 1).rev() {
            let next = c[j + 1].clone();
            c[j].add_assign(&next);
        }
    }
}

/// Descartes' bound for the roots of `q` in `(0, 1)`, or `None` if a sign is undecided.
fn descartes_bound<C: Coeff>(q: &[C]) -> Option<usize> {
    let mut r: Vec<C> = q.iter().rev().cloned().collect();
    let before = r.iter().map(C::sign).collect::<Option<Vec<_>>>()?;
    if sign_variations(before.into_iter()) == 0 {
        // A shift keeps a sign-constant coefficient sequence sign-constant.
        return Some(0);
    }
    taylor_shift_1(&mut r);
    let signs = r.iter().map(C::sign).collect::<Option<Vec<_>>>()?;
    Some(sign_variations(signs.into_iter()))
}

struct Node<C> {
    q: Vec<C>,
    k: u32,
    c: BigInt,
    lo_root: bool,
    hi_root: bool,
}

/// The bisection. `lo_root`/`hi_root` say that the ends of `(0, 1)` are roots of the original
/// polynomial, so an interval touching them is split further until its ends are not roots.
fn descartes<C: Coeff>(q: Vec<C>, lo_root: bool, hi_root: bool) -> Option<Vec<Found>> {
    let mut found = Vec::new();
    let mut stack = vec![Node {
        q,
        k: 0,
        c: BigInt::zero(),
        lo_root,
        hi_root,
    }];
    while let Some(node) = stack.pop() {
        let v = descartes_bound(&node.q)?;
        if v == 0 {
            continue;
        }
        if v == 1 && !node.lo_root && !node.hi_root {
            found.push(Found {
                k: node.k,
                c: node.c,
                exact: false,
            });
            continue;
        }
        let n = node.q.len() - 1;
        let mut left = node.q;
        for (i, a) in left.iter_mut().enumerate() {
            a.mul_pow2((n - i) as u32);
        }
        let mut right = left.clone();
        taylor_shift_1(&mut right);
        let mid_root = right[0].sign()? == Sign::Zero;
        let k = node.k + 1;
        let c_left: BigInt = &node.c << 1;
        let c_right: BigInt = &c_left + 1u32;
        if mid_root {
            found.push(Found {
                k,
                c: c_right.clone(),
                exact: true,
            });
            right.remove(0);
        }
        stack.push(Node {
            q: right,
            k,
            c: c_right,
            lo_root: mid_root,
            hi_root: node.hi_root,
        });
        stack.push(Node {
            q: left,
            k,
            c: c_left,
            lo_root: node.lo_root,
            hi_root: mid_root,
        });
    }
    Some(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    fn check(p: &ZPoly, expected: &[BigRational]) {
        let roots = isolate_real_roots(p);
        assert_eq!(roots.len(), expected.len(), "{p}: {roots:?}");
        for (r, e) in roots.iter().zip(expected) {
            match r {
                RootInterval::Exact(x) => assert_eq!(x, e),
                RootInterval::Open(lo, hi) => {
                    assert!(lo < e && e < hi, "{e} not in ({lo}, {hi})");
                    assert!(!p.square_free_part().sign_at(lo).is_zero());
                    assert!(!p.square_free_part().sign_at(hi).is_zero());
                }
            }
        }
    }

    #[test]
    fn rational_roots() {
        let rs = [q(-3, 2), q(0, 1), q(1, 3), q(1, 2), q(7, 1)];
        check(&ZPoly::from_roots(&rs), &rs);
    }

    #[test]
    fn repeated_and_close_roots() {
        let a = q(1_000_000_000_000, 1_000_000_000_001);
        let b = q(1, 1);
        let p = ZPoly::from_roots(&[a.clone(), b.clone(), b.clone(), q(-5, 7)]);
        check(&p, &[q(-5, 7), a, b]);
    }

    #[test]
    fn irrational_roots() {
        let p = ZPoly::from_i64s(&[-2, 0, 1]);
        let roots = isolate_real_roots(&p);
        assert_eq!(roots.len(), 2);
        let sqrt2 = std::f64::consts::SQRT_2;
        let to_f = |x: &BigRational| num_traits::ToPrimitive::to_f64(x).unwrap();
        assert!(to_f(roots[1].lo()) < sqrt2 && sqrt2 < to_f(roots[1].hi()));
        assert!(isolate_real_roots(&ZPoly::from_i64s(&[1, 0, 1])).is_empty());
    }

    #[test]
    fn roots_in_an_interval_with_root_ends() {
        let p = ZPoly::from_roots(&[q(0, 1), q(1, 2), q(1, 1)]);
        assert_eq!(count_roots_in(&p, &q(0, 1), &q(1, 1)), 1);
        assert_eq!(count_roots_in(&p, &q(-1, 1), &q(2, 1)), 3);
        assert_eq!(count_roots_in(&p, &q(1, 4), &q(3, 4)), 1);
        assert_eq!(count_roots_in(&p, &q(3, 4), &q(1, 4)), 0);
    }
}
