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
use smallvec::SmallVec;

use super::bounded::Bounded;
use super::interval::Interval;
use super::kernel::Scalar;
use super::outcome::{record, FilterOutcome};
use super::poly::sign_variations;
use super::rational::dyadic;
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
    isolate_real(p).1
}

/// The real roots of `p`, with the polynomial their intervals are certified for: `p` itself
/// when the filtered pass isolated them, its square-free part when the exact pass had to. Either
/// way each open interval holds exactly one root of that polynomial, a simple one, and the
/// polynomial is nonzero at both ends.
pub(crate) fn isolate_real(p: &ZPoly) -> (ZPoly, Vec<RootInterval>) {
    if p.degree().unwrap_or(0) == 0 {
        return (p.clone(), Vec::new());
    }
    let p = p.clone();
    // Descartes' bisection cannot finish on a multiple real root (its count never drops to 1),
    // so the filtered pass runs on p directly and fails over to the square-free part.
    if let Some(roots) = isolate_real_with(&p, Pass::Filtered) {
        record(FilterOutcome::Filtered);
        return (p, roots);
    }
    record(FilterOutcome::Exact);
    let sf = p.square_free_part();
    let roots = isolate_real_with(&sf, Pass::Exact).expect("exact signs always decide");
    (sf, roots)
}

fn isolate_real_with(p: &ZPoly, pass: Pass) -> Option<Vec<RootInterval>> {
    let mut out = Vec::new();
    // A root at 0 is reported here; the two half-line searches see it as a root at the end of
    // their interval and keep their isolating intervals clear of it.
    if p.coeff(0).is_zero() {
        out.push(RootInterval::Exact(BigRational::zero()));
    }
    let b = root_bound_log2(p);
    let bound = pow2(b);
    for reflect in [true, false] {
        let q = if reflect { p.reflect() } else { p.clone() };
        let q = q.compose_affine(&BigRational::zero(), &bound);
        for f in isolate_unit(&q, pass)? {
            let (lo, hi) = (dyadic(&f.c, b - i64::from(f.k)), f.exact);
            out.push(match (hi, reflect) {
                (true, false) => RootInterval::Exact(lo),
                (true, true) => RootInterval::Exact(-lo),
                (false, r) => {
                    let hi = dyadic(&(&f.c + 1u32), b - i64::from(f.k));
                    if r {
                        RootInterval::Open(-hi, -lo)
                    } else {
                        RootInterval::Open(lo, hi)
                    }
                }
            });
        }
    }
    out.sort_by(|a, b| a.lo().cmp(b.lo()));
    Some(out)
}

/// Isolates the roots of `p` in the open interval `(lo, hi)`, in increasing order.
pub fn isolate_roots_in(p: &ZPoly, lo: &BigRational, hi: &BigRational) -> Vec<RootInterval> {
    if lo >= hi || p.degree().unwrap_or(0) == 0 {
        return Vec::new();
    }
    let w = hi - lo;
    let map = |found: Vec<Found>| {
        let mut out: Vec<RootInterval> =
            found.into_iter().map(|f| f.map(|x| lo + &w * x)).collect();
        out.sort_by(|a, b| a.lo().cmp(b.lo()));
        out
    };
    if let Some(found) = isolate_unit(&p.compose_affine(lo, &w), Pass::Filtered) {
        record(FilterOutcome::Filtered);
        return map(found);
    }
    record(FilterOutcome::Exact);
    let sf = p.square_free_part();
    map(isolate_unit(&sf.compose_affine(lo, &w), Pass::Exact).expect("exact signs always decide"))
}

/// The number of distinct real roots of `p` in the open interval `(lo, hi)`.
pub fn count_roots_in(p: &ZPoly, lo: &BigRational, hi: &BigRational) -> usize {
    isolate_roots_in(p, lo, hi).len()
}

/// Whether `p` certainly has no real root in the open interval `(lo, hi)`, whose ends are
/// f64 values (exact dyadics) or infinite: decided by Descartes' rule of signs on `p` carried
/// onto the positive half-line, in f64 interval arithmetic. `false` means "not shown", never
/// "there is a root".
///
/// The map onto `(0, ∞)` is `t = (lo + hi·x)/(1 + x)` for a bounded interval, `t = lo + x` or
/// `t = hi − x` for a half-line; no sign variation in the carried coefficients means no positive
/// root, hence no root of `p` in `(lo, hi)`. This rejects most of a slice's candidate event
/// polynomials, whose roots lie outside the vertex arc being decomposed, without big-integer
/// arithmetic.
pub(crate) fn certainly_no_root_in(p: &ZPoly, lo: f64, hi: f64) -> bool {
    let Some(n) = p.degree() else {
        return false;
    };
    if lo.is_nan() || hi.is_nan() || lo >= hi || (lo.is_infinite() && hi.is_infinite()) {
        return false;
    }
    // Error-bounded f64 first (a few flops an operation), outward-rounded intervals when that
    // leaves a sign open.
    let signs =
        carried_signs::<Bounded>(p, n, lo, hi).or_else(|| carried_signs::<Interval>(p, n, lo, hi));
    let excluded = signs.is_some_and(|s| sign_variations(s.into_iter()) == 0);
    if excluded {
        record(FilterOutcome::Filtered);
    }
    excluded
}

/// The signs of the coefficients of `p` (degree `n`) carried onto the positive half-line as in
/// [`certainly_no_root_in`], or `None` when `S` cannot decide one of them.
fn carried_signs<S: Scalar>(p: &ZPoly, n: usize, lo: f64, hi: f64) -> Option<SmallVec<[Sign; 9]>> {
    // lo and hi are exact dyadics, and enter S exactly.
    let exact = |x: f64| x.is_finite().then(|| S::from_exact_f64(x));
    let (one, zero) = (S::from_i64(1), S::from_i64(0));
    // The carried polynomial Σ cᵢ·aⁱ·b^(n−i) for t = a/b, a and b linear in x.
    let (a, b) = if hi.is_infinite() {
        ([exact(lo)?, one.clone()], [one.clone(), zero.clone()])
    } else if lo.is_infinite() {
        ([exact(hi)?, S::from_i64(-1)], [one.clone(), zero.clone()])
    } else {
        ([exact(lo)?, exact(hi)?], [one.clone(), one.clone()])
    };
    // Multiplies the polynomial in q[..=deg] by the linear l, in place.
    let times = |q: &mut [S], deg: usize, l: &[S; 2]| {
        q[deg + 1] = q[deg].clone() * l[1].clone();
        for j in (1..=deg).rev() {
            q[j] = q[j].clone() * l[0].clone() + q[j - 1].clone() * l[1].clone();
        }
        q[0] = q[0].clone() * l[0].clone();
    };
    // Horner from the top, acc ← acc·a + cᵢ·b^(n−i), with the powers of b built alongside;
    // inline for a slice's polynomials (degree at most 8), which each get this test once.
    let mut acc: SmallVec<[S; 9]> = smallvec::smallvec![zero.clone(); n + 1];
    let mut b_pow: SmallVec<[S; 9]> = smallvec::smallvec![zero; n + 1];
    acc[0] = S::from_integer(&p.coeffs()[n]);
    b_pow[0] = one;
    for i in (0..n).rev() {
        let deg = n - 1 - i;
        times(&mut acc, deg, &a);
        times(&mut b_pow, deg, &b);
        let c = S::from_integer(&p.coeffs()[i]);
        for (x, y) in acc.iter_mut().zip(&b_pow) {
            *x = x.clone() + c.clone() * y.clone();
        }
    }
    acc.iter().map(S::sign).collect()
}

/// `2^b` as a rational.
fn pow2(b: i64) -> BigRational {
    dyadic(&BigInt::one(), b)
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
        let at = |c: &BigInt| f(dyadic(c, -i64::from(self.k)));
        if self.exact {
            RootInterval::Exact(at(&self.c))
        } else {
            RootInterval::Open(at(&self.c), at(&(&self.c + 1u32)))
        }
    }
}

/// Which arithmetic a bisection runs in.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pass {
    /// f64 intervals; gives up on an undecided sign or past [`FILTERED_MAX_DEPTH`].
    Filtered,
    /// Big integers; always finishes on a square-free polynomial.
    Exact,
}

/// How deep the filtered pass bisects before handing over to exact arithmetic: far beyond what
/// distinct roots of moderate polynomials need, and a cut-off for multiple roots, which keep the
/// sign count at 2 or more forever.
const FILTERED_MAX_DEPTH: u32 = 96;

/// Roots of `q` in the open interval `(0, 1)`, or `None` if the filtered pass gave up.
fn isolate_unit(q: &ZPoly, pass: Pass) -> Option<Vec<Found>> {
    let hi_root = q
        .coeffs()
        .iter()
        .fold(BigInt::zero(), |s, c| s + c)
        .is_zero();
    let zeros = q.coeffs().iter().take_while(|c| c.is_zero()).count();
    let lo_root = zeros > 0;
    let q = &q.coeffs()[zeros..];
    match pass {
        Pass::Filtered => {
            let intervals: Vec<Interval> = q.iter().map(Interval::from_bigint).collect();
            descartes(intervals, lo_root, hi_root, FILTERED_MAX_DEPTH)
        }
        Pass::Exact => descartes(q.to_vec(), lo_root, hi_root, u32::MAX),
    }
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
    let signs = q.iter().map(C::sign).collect::<Option<Vec<_>>>()?;
    match sign_variations(signs.iter().copied()) {
        // No positive roots at all.
        0 => return Some(0),
        // Exactly one positive root: it is inside (0, 1) when q changes sign there, which
        // costs a sum instead of a Taylor shift.
        1 => {
            let mut at_one = q[0].clone();
            for c in &q[1..] {
                at_one.add_assign(c);
            }
            let s1 = at_one.sign()?;
            let s0 = signs
                .iter()
                .copied()
                .find(|s| !s.is_zero())
                .unwrap_or(Sign::Zero);
            return Some(usize::from(!s1.is_zero() && s1 != s0));
        }
        _ => {}
    }
    let mut r: Vec<C> = q.iter().rev().cloned().collect();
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
fn descartes<C: Coeff>(
    q: Vec<C>,
    lo_root: bool,
    hi_root: bool,
    max_depth: u32,
) -> Option<Vec<Found>> {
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
        if node.k >= max_depth {
            return None;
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
