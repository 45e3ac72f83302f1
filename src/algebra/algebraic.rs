//! Real algebraic numbers: an integer polynomial of which the number is a simple root, and an
//! isolating interval.
//!
//! Equality is decided by a gcd and a sign change on the overlap of the two intervals, never by
//! refining alone (which does not terminate on equal numbers). Refinement jumps to f64 precision
//! with a certified Newton step — an f64 guess whose bracket is checked exactly — and bisects
//! from there.

use std::cmp::Ordering;
use std::fmt;
use std::sync::Arc;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

use super::bounded::Bounded;
use super::integer::bigint_to_f64;
use super::interval::Interval;
use super::kernel::Scalar;
use super::rational::{ceil_f64, cmp_rational, f64_to_rational, floor_f64, limit_denominator};
use super::roots::{count_roots_in, isolate_real, RootInterval};
use super::{Sign, ZPoly};

/// A real algebraic number, held exactly.
///
/// ```
/// use twopalm::algebra::{Algebraic, ZPoly};
/// let roots = Algebraic::real_roots(&ZPoly::from_i64s(&[-2, 0, 1])); // ±√2
/// let sqrt2 = &roots[1];
/// assert!((sqrt2.to_f64() - 2f64.sqrt()).abs() <= f64::EPSILON * 2.0);
/// let also = Algebraic::real_roots(&ZPoly::from_i64s(&[4, 0, -6, 0, 2]))[3].clone(); // roots ±1, ±√2
/// assert_eq!(sqrt2, &also);
/// assert!(Algebraic::from_i64(1) < *sqrt2);
/// ```
#[derive(Clone)]
pub struct Algebraic {
    repr: Repr,
}

#[derive(Clone)]
enum Repr {
    Rational(BigRational),
    Root(Root),
}

/// The unique root of `poly` in the open interval `(lo, hi)`, a simple root, where `poly` is
/// nonzero at both ends and has sign `sign_lo` at `lo`. (`poly` need not be square-free or
/// primitive: only its roots inside the interval matter.)
#[derive(Clone)]
struct Root {
    poly: Arc<ZPoly>,
    lo: BigRational,
    hi: BigRational,
    sign_lo: Sign,
    /// `[lo, hi]` rounded outward to f64: most comparisons end here.
    enc: Interval,
}

/// What a refinement step found.
enum Refinement {
    /// The interval shrank.
    Narrower,
    /// The root turned out to be exactly this rational.
    Exact(BigRational),
    /// The step could not improve the interval.
    Stuck,
}

impl Root {
    fn new(poly: Arc<ZPoly>, lo: BigRational, hi: BigRational) -> Root {
        let sign_lo = poly.sign_at(&lo);
        Self::with_sign(poly, lo, hi, sign_lo)
    }

    fn with_sign(poly: Arc<ZPoly>, lo: BigRational, hi: BigRational, sign_lo: Sign) -> Root {
        let enc = Interval::new(floor_f64(&lo), ceil_f64(&hi));
        Self::with_enclosure(poly, lo, hi, sign_lo, enc)
    }

    /// As [`Root::with_sign`] with the f64 enclosure of `[lo, hi]` already known.
    fn with_enclosure(
        poly: Arc<ZPoly>,
        lo: BigRational,
        hi: BigRational,
        sign_lo: Sign,
        enc: Interval,
    ) -> Root {
        Root {
            poly,
            lo,
            hi,
            sign_lo,
            enc,
        }
    }

    /// Narrows the interval to `(lo, hi)`.
    fn set(&mut self, lo: BigRational, hi: BigRational) {
        self.enc = Interval::new(floor_f64(&lo), ceil_f64(&hi));
        self.lo = lo;
        self.hi = hi;
    }

    fn width(&self) -> BigRational {
        &self.hi - &self.lo
    }

    /// Halves the interval.
    fn bisect(&mut self) -> Refinement {
        let m = (&self.lo + &self.hi) / BigRational::from_integer(2.into());
        self.split_at(m)
    }

    fn split_at(&mut self, m: BigRational) -> Refinement {
        match self.poly.sign_at(&m) {
            Sign::Zero => Refinement::Exact(m),
            s if s == self.sign_lo => {
                let hi = self.hi.clone();
                self.set(m, hi);
                Refinement::Narrower
            }
            _ => {
                let lo = self.lo.clone();
                self.set(lo, m);
                Refinement::Narrower
            }
        }
    }

    /// Jumps to f64 precision: locate the root in f64, then check exactly that a bracket a few
    /// ulps wide around the guess still changes sign.
    fn tighten(&mut self) -> Refinement {
        let (mut a, mut b) = (self.enc.lo(), self.enc.hi());
        // Within 4 ulps even the last-resort bracket cannot narrow it: bisection's turn.
        if !(a.is_finite() && b.is_finite()) || b <= a.next_up().next_up().next_up().next_up() {
            return Refinement::Stuck;
        }
        // Newton's method kept inside a shrinking bracket, in plain f64.
        let c: Vec<f64> = self.poly.coeffs().iter().map(bigint_to_f64).collect();
        let sa = self.sign_lo.to_i32() as f64;
        let mut x = 0.5 * a + 0.5 * b;
        for _ in 0..200 {
            let (v, dv) = c
                .iter()
                .rev()
                .fold((0.0, 0.0), |(v, dv), &ci| (v * x + ci, dv * x + v));
            if !v.is_finite() {
                return Refinement::Stuck;
            }
            if v == 0.0 {
                break;
            }
            if v * sa > 0.0 {
                a = x;
            } else {
                b = x;
            }
            let newton = x - v / dv;
            let next = if newton > a && newton < b {
                newton
            } else {
                0.5 * a + 0.5 * b
            };
            if next == x || b <= a.next_up() {
                break;
            }
            x = next;
        }
        let guess = x;
        let ulp = (guess.abs().next_up() - guess.abs()).max(f64::MIN_POSITIVE);
        // A bracket 64 ulps wide is tight, and the f64 filter usually decides its end signs;
        // wider ones catch a poor guess, and 2 ulps is the last resort.
        for spread in [64.0, 4096.0, 16_777_216.0, 2.0] {
            let (Some(lo), Some(hi)) = (
                f64_to_rational(guess - spread * ulp),
                f64_to_rational(guess + spread * ulp),
            ) else {
                return Refinement::Stuck;
            };
            if cmp_rational(&lo, &self.lo).is_le() || cmp_rational(&hi, &self.hi).is_ge() {
                continue;
            }
            let (s_lo, s_hi) = (self.poly.sign_at(&lo), self.poly.sign_at(&hi));
            if s_lo.is_zero() {
                return Refinement::Exact(lo);
            }
            if s_hi.is_zero() {
                return Refinement::Exact(hi);
            }
            if s_lo == self.sign_lo && s_hi == -self.sign_lo {
                self.set(lo, hi);
                return Refinement::Narrower;
            }
        }
        Refinement::Stuck
    }

    /// An f64 interval containing the root.
    fn enclosure(&self) -> Interval {
        self.enc
    }

    /// Compares the root with a rational.
    fn cmp_rational(&self, r: &BigRational) -> Ordering {
        let ri = Interval::from_rational(r);
        if ri.hi() < self.enc.lo() {
            return Ordering::Greater;
        }
        if ri.lo() > self.enc.hi() {
            return Ordering::Less;
        }
        if cmp_rational(r, &self.lo).is_le() {
            return Ordering::Greater;
        }
        if cmp_rational(r, &self.hi).is_ge() {
            return Ordering::Less;
        }
        match self.poly.sign_at(r) {
            Sign::Zero => Ordering::Equal,
            // Same sign as at lo: r lies between lo and the root.
            s if s == self.sign_lo => Ordering::Greater,
            _ => Ordering::Less,
        }
    }
}

impl Algebraic {
    /// The rational `r`.
    pub fn from_rational(r: BigRational) -> Self {
        Algebraic {
            repr: Repr::Rational(r),
        }
    }

    /// The integer `n`.
    pub fn from_i64(n: i64) -> Self {
        Self::from_rational(BigRational::from_integer(n.into()))
    }

    /// Every real root of `p`, in increasing order.
    pub fn real_roots(p: &ZPoly) -> Vec<Algebraic> {
        if p.degree() == Some(2) {
            if let Some(r) = quadratic_roots(p) {
                return r;
            }
        }
        let (q, roots) = isolate_real(p);
        let q = Arc::new(q);
        roots
            .into_iter()
            .map(|r| Self::from_isolated(&q, r))
            .collect()
    }

    /// The root of `p` in the open interval `(lo, hi)`, if it has exactly one there.
    pub fn root_in(p: &ZPoly, lo: &BigRational, hi: &BigRational) -> Option<Algebraic> {
        let sf = p.square_free_part();
        let roots = super::roots::isolate_roots_in(&sf, lo, hi);
        match <[RootInterval; 1]>::try_from(roots) {
            Ok([r]) => Some(Self::from_isolated(&Arc::new(sf), r)),
            Err(_) => None,
        }
    }

    /// From an interval holding exactly one root of `sf`, a simple one, with `sf` nonzero at
    /// both ends.
    ///
    /// The interval is tightened to f64 precision at once (a certified Newton step), so that
    /// later comparisons between distinct numbers are decided by disjoint intervals without
    /// refining copies again and again.
    pub(crate) fn from_isolated(sf: &Arc<ZPoly>, r: RootInterval) -> Self {
        match r {
            RootInterval::Exact(x) => Self::from_rational(x),
            RootInterval::Open(..) if sf.degree() == Some(1) => {
                Self::from_rational(BigRational::new(-sf.coeff(0), sf.coeff(1)))
            }
            RootInterval::Open(lo, hi) => {
                let mut root = Root::new(Arc::clone(sf), lo, hi);
                match root.tighten() {
                    Refinement::Exact(x) => Self::from_rational(x),
                    Refinement::Narrower | Refinement::Stuck => Algebraic {
                        repr: Repr::Root(root),
                    },
                }
            }
        }
    }

    /// A defining polynomial, of which the number is a simple root (not necessarily square-free
    /// or primitive), or `None` when the number is held as a rational.
    pub fn poly(&self) -> Option<&ZPoly> {
        match &self.repr {
            Repr::Rational(_) => None,
            Repr::Root(r) => Some(&r.poly),
        }
    }

    /// The current isolating interval `(lo, hi)`; for a rational both ends are the value.
    pub fn bounds(&self) -> (BigRational, BigRational) {
        match &self.repr {
            Repr::Rational(r) => (r.clone(), r.clone()),
            Repr::Root(r) => (r.lo.clone(), r.hi.clone()),
        }
    }

    /// The value, if it is held as a rational. See [`Algebraic::to_rational`] to find out
    /// whether a root is rational.
    pub fn as_rational(&self) -> Option<&BigRational> {
        match &self.repr {
            Repr::Rational(r) => Some(r),
            Repr::Root(_) => None,
        }
    }

    /// The value as a rational, if it is one (decided exactly by the rational root theorem).
    pub fn to_rational(&self) -> Option<BigRational> {
        let root = match &self.repr {
            Repr::Rational(r) => return Some(r.clone()),
            Repr::Root(r) => r,
        };
        // A rational root a/b of a primitive polynomial has b | lc. Distinct rationals with
        // denominators ≤ L are 1/L² apart, so once the interval is narrower than that, the
        // best approximation with denominator ≤ L of any point inside is the only candidate.
        let l = root.poly.leading().abs();
        let width = BigRational::new(1.into(), 2 * &l * &l);
        let mut me = self.clone();
        me.refine(&width);
        let (lo, hi) = match &me.repr {
            Repr::Rational(r) => return Some(r.clone()),
            Repr::Root(r) => (r.lo.clone(), r.hi.clone()),
        };
        let mid = (&lo + &hi) / BigRational::from_integer(2.into());
        let cand = limit_denominator(&mid, &l);
        (cand > lo && cand < hi && root.poly.sign_at(&cand).is_zero()).then_some(cand)
    }

    /// Narrows the isolating interval below `width` (a positive rational).
    pub fn refine(&mut self, width: &BigRational) {
        let Repr::Root(root) = &mut self.repr else {
            return;
        };
        while &root.width() >= width {
            let step = refine_step(root);
            if let Refinement::Exact(x) = step {
                self.repr = Repr::Rational(x);
                return;
            }
        }
    }

    /// The sign of the number.
    pub fn sign(&self) -> Sign {
        match &self.repr {
            Repr::Rational(r) => Sign::from(r),
            // An enclosure clear of zero decides without building a zero to compare with.
            Repr::Root(r) if r.enc.lo() > 0.0 => Sign::Positive,
            Repr::Root(r) if r.enc.hi() < 0.0 => Sign::Negative,
            Repr::Root(_) => Sign::from_ordering(self.cmp(&Algebraic::from_i64(0))),
        }
    }

    /// An f64 interval containing the number.
    pub fn enclosure(&self) -> Interval {
        match &self.repr {
            Repr::Rational(r) => Interval::new(floor_f64(r), ceil_f64(r)),
            Repr::Root(r) => r.enclosure(),
        }
    }

    /// An f64 within one ulp of the exact value (the nearest f64 for rationals).
    pub fn to_f64(&self) -> f64 {
        let mut me = self.clone();
        loop {
            let root = match &mut me.repr {
                Repr::Rational(r) => {
                    return num_traits::ToPrimitive::to_f64(r).unwrap_or(f64::NAN);
                }
                Repr::Root(root) => root,
            };
            let (a, b) = (floor_f64(&root.lo), ceil_f64(&root.hi));
            if b <= a.next_up() {
                // The root lies in [a, next_up(a)]: a is within one ulp of it.
                return a;
            }
            if b == a.next_up().next_up() {
                // Two ulps: the root may be exactly the float in the middle.
                let m = a.next_up();
                if let Some(mq) = f64_to_rational(m) {
                    if root.poly.sign_at(&mq).is_zero() {
                        return m;
                    }
                    if let Refinement::Exact(x) = root.split_at(mq) {
                        me.repr = Repr::Rational(x);
                    }
                    continue;
                }
            }
            if let Refinement::Exact(x) = refine_step(root) {
                me.repr = Repr::Rational(x);
            }
        }
    }

    /// The exact sign of `q` at this number.
    pub fn sign_of(&self, q: &ZPoly) -> Sign {
        let root = match &self.repr {
            Repr::Rational(r) => return q.sign_at(r),
            Repr::Root(r) => r,
        };
        if let Some(s) = q.eval_interval(root.enclosure()).sign() {
            return s;
        }
        if *q == *root.poly {
            return Sign::Zero;
        }
        // Zero exactly when q shares the root: the gcd changes sign on the interval. (The gcd
        // divides the defining polynomial, which is nonzero at both ends.)
        let g = q.gcd(&root.poly);
        if !g.is_constant() && g.sign_at(&root.lo) != g.sign_at(&root.hi) {
            return Sign::Zero;
        }
        let mut root = root.clone();
        if let Refinement::Exact(x) = root.tighten() {
            return q.sign_at(&x);
        }
        let mut i = 0u32;
        loop {
            i += 1;
            if let Some(s) = q.eval_interval(root.enclosure()).sign() {
                return s;
            }
            // Past f64 resolution only exact root counting can tell.
            if i.is_multiple_of(4) {
                let s_lo = q.sign_at(&root.lo);
                if !s_lo.is_zero()
                    && q.sign_at(&root.hi) == s_lo
                    && count_roots_in(q, &root.lo, &root.hi) == 0
                {
                    return s_lo;
                }
            }
            if let Refinement::Exact(x) = root.bisect() {
                return q.sign_at(&x);
            }
        }
    }
}

/// The squares modulo `m ≤ 128`, as a bit mask: bit `x` is set when `x ≡ k²` for some `k`.
const fn squares_mod(m: u32) -> u128 {
    let mut mask = 0u128;
    let mut k = 0;
    while k < m {
        mask |= 1 << (k * k % m);
        k += 1;
    }
    mask
}

const SQUARES_MOD_63: u128 = squares_mod(63);
const SQUARES_MOD_65: u128 = squares_mod(65);

/// The real roots of a quadratic, in increasing order, without root isolation: the exact
/// discriminant decides how many there are and whether they are rational; irrational roots get
/// brackets a few thousand ulps wide around their f64 values, checked exactly. `None` when a
/// bracket check fails (the caller then isolates the usual way).
fn quadratic_roots(p: &ZPoly) -> Option<Vec<Algebraic>> {
    let (c, b, a) = (p.coeff(0), p.coeff(1), p.coeff(2));
    let disc = &b * &b - BigInt::from(4) * &a * &c;
    let two_a = BigInt::from(2) * &a;
    if disc.is_negative() {
        return Some(Vec::new());
    }
    if disc.is_zero() {
        return Some(vec![Algebraic::from_rational(BigRational::new(-b, two_a))]);
    }
    // Squares are 0, 1, 4 or 9 mod 16 and quadratic residues mod 63 and 65: most non-squares
    // are rejected here without a square root.
    // One reduction modulo 16·63·65 gives all three residues (disc is positive here).
    let r = (&disc % 65_520u32).to_u32().unwrap_or(0);
    let residue = |m: u32| r % m;
    let qr = |x: u32, squares: u128| (squares >> x) & 1 == 1;
    if [0, 1, 4, 9].contains(&residue(16))
        && qr(residue(63), SQUARES_MOD_63)
        && qr(residue(65), SQUARES_MOD_65)
    {
        let r = disc.sqrt();
        if &r * &r == disc {
            let mut roots = vec![
                BigRational::new(-&b - &r, two_a.clone()),
                BigRational::new(-&b + &r, two_a),
            ];
            roots.sort();
            return Some(roots.into_iter().map(Algebraic::from_rational).collect());
        }
    }
    // Two irrational roots (−b ± √disc)/2a. Computed in f64 the stable way, then bracketed.
    let f = |x: &BigInt| x.to_f64().unwrap_or(f64::NAN);
    let (fa, fb, fd) = (f(&a), f(&b), f(&disc));
    let q = -0.5 * (fb + fb.signum() * fd.sqrt());
    let mut approx = [q / fa, f(&c) / q];
    approx.sort_by(f64::total_cmp);
    if !approx.iter().all(|x| x.is_finite()) {
        return None;
    }
    let poly = Arc::new(p.clone());
    // The signs at the bracket ends, which are f64 values: the coefficients' conversions are
    // found once for all four. The bracket ends lie thousands of ulps from the roots, so the
    // error-bounded f64 evaluation (a few flops an operation) nearly always decides;
    // outward-rounded intervals, then exact evaluation, are the fallbacks.
    let cb = [&c, &b, &a].map(<Bounded as Scalar>::from_integer);
    let sign_at = |x: f64, exact: &BigRational| {
        let xb = Bounded::input(x, true);
        let vb = (cb[2] * xb + cb[1]) * xb + cb[0];
        let v = || {
            let ci = [&c, &b, &a].map(Interval::from_bigint);
            (ci[2] * Interval::point(x) + ci[1]) * Interval::point(x) + ci[0]
        };
        match vb.sign().or_else(|| v().sign()) {
            Some(s) => {
                super::outcome::record(super::outcome::FilterOutcome::Filtered);
                s
            }
            None => p.sign_at(exact),
        }
    };
    let mut out = Vec::new();
    let mut prev_hi = f64::NEG_INFINITY;
    for r in approx {
        let ulp = (r.abs().next_up() - r.abs()).max(f64::MIN_POSITIVE);
        let (lf, hf) = (r - 4096.0 * ulp, r + 4096.0 * ulp);
        // The ends are exact dyadics: comparing them in f64 is comparing the rationals.
        if lf <= prev_hi {
            return None;
        }
        let (lo, hi) = (f64_to_rational(lf)?, f64_to_rational(hf)?);
        let (sl, sh) = (sign_at(lf, &lo), sign_at(hf, &hi));
        if sl.is_zero() || sh.is_zero() || sl == sh {
            return None;
        }
        prev_hi = hf;
        out.push(Algebraic {
            repr: Repr::Root(Root::with_enclosure(
                Arc::clone(&poly),
                lo,
                hi,
                sl,
                Interval::new(lf, hf),
            )),
        });
    }
    Some(out)
}

/// Compares two roots known to be distinct or equal only through their polynomials.
fn cmp_roots(a: &Root, b: &Root) -> Ordering {
    if a.enc.hi() < b.enc.lo() {
        return Ordering::Less;
    }
    if b.enc.hi() < a.enc.lo() {
        return Ordering::Greater;
    }
    if cmp_rational(&a.hi, &b.lo).is_le() {
        return Ordering::Less;
    }
    if cmp_rational(&b.hi, &a.lo).is_le() {
        return Ordering::Greater;
    }
    let (mut a, mut b) = (a.clone(), b.clone());
    // One polynomial (the common case: copies of one number) needs no gcd.
    let same = Arc::ptr_eq(&a.poly, &b.poly) || a.poly == b.poly;
    let g = if same {
        (*a.poly).clone()
    } else {
        a.poly.gcd(&b.poly)
    };
    if !g.is_constant() {
        let lo = if cmp_rational(&a.lo, &b.lo).is_ge() {
            &a.lo
        } else {
            &b.lo
        };
        let hi = if cmp_rational(&a.hi, &b.hi).is_le() {
            &a.hi
        } else {
            &b.hi
        };
        // Neither end of the overlap is a root of g: each end is an end of one of the intervals.
        if g.sign_at(lo) != g.sign_at(hi) {
            return Ordering::Equal;
        }
    }
    loop {
        // A step that lands exactly on a root turns that side into a rational.
        match refine_step(&mut a) {
            Refinement::Exact(x) => return b.cmp_rational(&x).reverse(),
            Refinement::Narrower | Refinement::Stuck => {}
        }
        match refine_step(&mut b) {
            Refinement::Exact(y) => return a.cmp_rational(&y),
            Refinement::Narrower | Refinement::Stuck => {}
        }
        if cmp_rational(&a.hi, &b.lo).is_le() {
            return Ordering::Less;
        }
        if cmp_rational(&b.hi, &a.lo).is_le() {
            return Ordering::Greater;
        }
    }
}

/// One refinement step: a certified Newton jump while one still narrows the interval (brackets
/// of 64 down to 2 ulps), bisection once f64 can do no more.
fn refine_step(r: &mut Root) -> Refinement {
    match r.tighten() {
        Refinement::Stuck => r.bisect(),
        s => s,
    }
}

impl Ord for Algebraic {
    fn cmp(&self, other: &Self) -> Ordering {
        match (&self.repr, &other.repr) {
            (Repr::Rational(a), Repr::Rational(b)) => cmp_rational(a, b),
            (Repr::Root(a), Repr::Rational(b)) => a.cmp_rational(b),
            (Repr::Rational(a), Repr::Root(b)) => b.cmp_rational(a).reverse(),
            (Repr::Root(a), Repr::Root(b)) => cmp_roots(a, b),
        }
    }
}

impl PartialOrd for Algebraic {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl PartialEq for Algebraic {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Algebraic {}

impl From<BigRational> for Algebraic {
    fn from(r: BigRational) -> Self {
        Self::from_rational(r)
    }
}

impl From<BigInt> for Algebraic {
    fn from(n: BigInt) -> Self {
        Self::from_rational(BigRational::from_integer(n))
    }
}

impl fmt::Display for Algebraic {
    /// `p/q` when the number is rational; otherwise `root of P in (lo, hi)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(r) = self.to_rational() {
            return write!(f, "{r}");
        }
        match &self.repr {
            Repr::Rational(r) => write!(f, "{r}"),
            Repr::Root(r) => write!(f, "root of {} in ({}, {})", r.poly, r.lo, r.hi),
        }
    }
}

impl fmt::Debug for Algebraic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self} ≈ {}", self.to_f64())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn rational_roots_display_as_fractions() {
        // (3x − 1)(x² − 3): the rational root is found although bisection never lands on 1/3.
        let p = &ZPoly::from_i64s(&[-1, 3]) * &ZPoly::from_i64s(&[-3, 0, 1]);
        let roots = Algebraic::real_roots(&p);
        assert_eq!(roots.len(), 3);
        let shown: Vec<String> = roots.iter().map(|r| r.to_string()).collect();
        assert_eq!(shown[1], "1/3");
        assert!(
            shown[0].starts_with("root of 3x^3 - x^2 - 9x + 3 in ("),
            "{}",
            shown[0]
        );
        assert_eq!(roots[1].to_rational(), Some(q(1, 3)));
        assert_eq!(roots[2].to_rational(), None);
    }

    #[test]
    fn equality_by_gcd() {
        let a = Algebraic::real_roots(&ZPoly::from_i64s(&[-2, 0, 1]))[1].clone();
        // x⁴ − 5x² + 6 = (x² − 2)(x² − 3): its second-largest root is √2.
        let b = Algebraic::real_roots(&ZPoly::from_i64s(&[6, 0, -5, 0, 1]))[2].clone();
        let c = Algebraic::real_roots(&ZPoly::from_i64s(&[6, 0, -5, 0, 1]))[3].clone();
        assert_eq!(a, b);
        assert!(a < c);
        assert_eq!(a.sign_of(&ZPoly::from_i64s(&[-2, 0, 1])), Sign::Zero);
        assert_eq!(a.sign_of(&ZPoly::from_i64s(&[-3, 0, 1])), Sign::Negative);
    }

    #[test]
    fn close_roots_compare() {
        // √2 and a rational 1e-20 above it.
        let sqrt2 = Algebraic::real_roots(&ZPoly::from_i64s(&[-2, 0, 1]))[1].clone();
        let mut near = sqrt2.clone();
        near.refine(&q(1, 10i64.pow(18)));
        let (_, hi) = near.bounds();
        let r = Algebraic::from_rational(hi.clone());
        assert!(sqrt2 < r);
        assert!(r > sqrt2);
        // A second quadratic with a root just above √2: 2·10^20 x² − … built from hi.
        let p = ZPoly::from_roots(&[hi.clone(), q(-7, 1)]);
        let other = Algebraic::real_roots(&p)[1].clone();
        assert!(sqrt2 < other);
    }

    #[test]
    fn to_f64_is_within_an_ulp() {
        for n in [2i64, 3, 5, 1_000_003] {
            let r = Algebraic::real_roots(&ZPoly::from_i64s(&[-n, 0, 1]))[1].to_f64();
            let exact = (n as f64).sqrt();
            assert!(
                (r - exact).abs() <= exact.next_up() - exact,
                "√{n}: {r} vs {exact}"
            );
        }
        // A root that is exactly an f64.
        let p = &ZPoly::from_i64s(&[-3, 8]) * &ZPoly::from_i64s(&[-5, 0, 1]);
        assert_eq!(Algebraic::real_roots(&p)[1].to_f64(), 0.375);
    }
}
