//! f64 interval arithmetic with outward rounding: the fast half of every filtered predicate.
//!
//! Each operation returns an interval that is guaranteed to contain the exact result of the same
//! operation on any reals inside the operands. Additions and multiplications recover their exact
//! rounding error (TwoSum, Dekker's TwoProduct), so a result that f64 happens to compute exactly —
//! small integers, say — stays a point interval and a sign of zero can be decided without falling
//! back to big integers.

use std::ops::{Add, Div, Mul, Neg, Sub};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::Sign;

/// A closed interval `[lo, hi]` of reals with f64 ends, containing some exact value.
///
/// An interval whose ends are NaN is "everything": its sign is never decided.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    /// The interval of all reals: the result when an operation overflows into NaN.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// The point interval `[x, x]`; `x` is taken as exact.
    pub fn point(x: f64) -> Self {
        if x.is_nan() {
            Self::ENTIRE
        } else {
            Interval { lo: x, hi: x }
        }
    }

    /// The interval `[lo, hi]`. Returns [`Interval::ENTIRE`] when the ends are NaN or out of order.
    pub fn new(lo: f64, hi: f64) -> Self {
        if lo <= hi {
            Interval { lo, hi }
        } else {
            Self::ENTIRE
        }
    }

    /// Lower end.
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper end.
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// Midpoint, for drawing and for the plain-f64 kernel.
    pub fn mid(&self) -> f64 {
        if self.lo == self.hi {
            self.lo
        } else {
            0.5 * self.lo + 0.5 * self.hi
        }
    }

    /// An interval that contains the integer `n`.
    pub fn from_bigint(n: &BigInt) -> Self {
        if let Some(small) = n.to_i64() {
            // Integers below 2^53 in magnitude convert exactly.
            if small.unsigned_abs() <= 1 << 53 {
                return Self::point(small as f64);
            }
        }
        let bits = n.bits();
        if bits > 64 && bits < 1000 {
            // From the top 64 bits, without allocating: |n| lies in [h, h + 1)·2^s with
            // h ≥ 2^63, and rounding h to f64 moves it by at most 2^10, under one ulp (2^11).
            let s = bits - 64;
            let mut digits = n.magnitude().iter_u64_digits().skip((s / 64) as usize);
            let (low, high) = (digits.next().unwrap_or(0), digits.next().unwrap_or(0));
            let r = s % 64;
            let h = if r == 0 {
                low
            } else {
                (low >> r) | (high << (64 - r))
            };
            let f = h as f64;
            // 2^s exactly, from its bits (s < 936 here).
            let scale = f64::from_bits((1023 + s) << 52);
            let (lo, hi) = (f.next_down() * scale, f.next_up() * scale);
            return if n.is_negative() {
                Interval { lo: -hi, hi: -lo }
            } else {
                Interval { lo, hi }
            };
        }
        // num-bigint rounds to nearest; one step outward each way covers that.
        match n.to_f64() {
            Some(f) if f.is_finite() => Interval {
                lo: f.next_down(),
                hi: f.next_up(),
            },
            _ if n.is_negative() => Interval {
                lo: f64::NEG_INFINITY,
                hi: f64::MIN,
            },
            _ => Interval {
                lo: f64::MAX,
                hi: f64::INFINITY,
            },
        }
    }

    /// An interval that contains the rational `r`.
    pub fn from_rational(r: &BigRational) -> Self {
        // Both parts exact in f64: their quotient, rounded to nearest, then one step outward
        // unless it is exact (as the general path below gives, without its conversions).
        if let Some((f, o)) = super::rational::small_quotient(r) {
            return if o.is_eq() {
                Self::point(f)
            } else {
                Interval {
                    lo: f.next_down(),
                    hi: f.next_up(),
                }
            };
        }
        let n = Self::from_bigint(r.numer());
        let d = r.denom();
        if d.is_one() {
            return n;
        }
        // A dyadic rational with a short numerator is an f64, exactly.
        let k = d.bits() - 1;
        if n.lo == n.hi && d.trailing_zeros() == Some(k) && k < 1000 {
            let x = n.lo * 2f64.powi(-(k as i32));
            if x.is_normal() {
                return Self::point(x);
            }
        }
        n / Self::from_bigint(r.denom())
    }

    /// The sign of every point in the interval, or `None` when the interval contains zero but
    /// is not exactly zero (or is NaN).
    pub fn sign(&self) -> Option<Sign> {
        if self.lo > 0.0 {
            Some(Sign::Positive)
        } else if self.hi < 0.0 {
            Some(Sign::Negative)
        } else if self.lo == 0.0 && self.hi == 0.0 {
            Some(Sign::Zero)
        } else {
            None
        }
    }

    /// Whether the two intervals have no point in common.
    pub fn is_disjoint(&self, other: &Interval) -> bool {
        self.hi < other.lo || other.hi < self.lo
    }

    /// `self · 2^k`: exact while the ends stay normal, one step outward otherwise.
    pub fn scale_pow2(self, k: i32) -> Self {
        let f = 2f64.powi(k);
        if !f.is_normal() {
            return Self::ENTIRE;
        }
        let exact = |x: f64, y: f64| x == 0.0 || y.is_normal();
        let (lo, hi) = (self.lo * f, self.hi * f);
        if exact(self.lo, lo) && exact(self.hi, hi) {
            Interval { lo, hi }
        } else {
            Interval::new(lo.next_down(), hi.next_up())
        }
    }
}

/// `a + b` as a tight enclosure `(lo, hi)` (TwoSum recovers the exact rounding error).
fn sum_bounds(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    if !s.is_finite() {
        return (s.next_down(), s.next_up());
    }
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    if err > 0.0 {
        (s, s.next_up())
    } else if err < 0.0 {
        (s.next_down(), s)
    } else {
        (s, s)
    }
}

/// Splits `a` into two halves of 26 significant bits each (Dekker).
fn split(a: f64) -> (f64, f64) {
    let c = 134_217_729.0 * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// `a · b` as a tight enclosure `(lo, hi)` (Dekker's TwoProduct recovers the exact error when
/// nothing overflows or underflows; otherwise both ends step outward).
fn product_bounds(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    if a == 0.0 || b == 0.0 {
        return (p, p);
    }
    const SAFE: f64 = 1e150;
    const TINY: f64 = 1e-140;
    let safe = |x: f64| x.abs() < SAFE && x.abs() > TINY;
    if !(safe(a) && safe(b) && p.is_finite()) {
        return (p.next_down(), p.next_up());
    }
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let err = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    if err > 0.0 {
        (p, p.next_up())
    } else if err < 0.0 {
        (p.next_down(), p)
    } else {
        (p, p)
    }
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, rhs: Interval) -> Interval {
        Interval::new(sum_bounds(self.lo, rhs.lo).0, sum_bounds(self.hi, rhs.hi).1)
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, rhs: Interval) -> Interval {
        self + (-rhs)
    }
}

impl Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Mul for Interval {
    type Output = Interval;
    fn mul(self, rhs: Interval) -> Interval {
        // A point factor makes the four end products two pairs of equal ones; two points make
        // them all equal.
        let (a, b) = match (self.lo == self.hi, rhs.lo == rhs.hi) {
            (true, true) => {
                let p = product_bounds(self.lo, rhs.lo);
                (p, p)
            }
            (_, true) => (
                product_bounds(self.lo, rhs.lo),
                product_bounds(self.hi, rhs.lo),
            ),
            (true, false) => (
                product_bounds(self.lo, rhs.lo),
                product_bounds(self.lo, rhs.hi),
            ),
            (false, false) => return self.mul_general(rhs),
        };
        if [a.0, a.1, b.0, b.1].iter().any(|x| x.is_nan()) {
            return Interval::ENTIRE;
        }
        Interval::new(a.0.min(b.0), a.1.max(b.1))
    }
}

impl Interval {
    /// The product of two intervals of positive width: the hull of the four end products.
    fn mul_general(self, rhs: Interval) -> Interval {
        let cands = [
            product_bounds(self.lo, rhs.lo),
            product_bounds(self.lo, rhs.hi),
            product_bounds(self.hi, rhs.lo),
            product_bounds(self.hi, rhs.hi),
        ];
        if cands.iter().any(|(l, h)| l.is_nan() || h.is_nan()) {
            return Interval::ENTIRE;
        }
        let lo = cands.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
        let hi = cands.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
        Interval::new(lo, hi)
    }
}

impl Div for Interval {
    type Output = Interval;
    /// Division; a divisor interval that contains zero gives [`Interval::ENTIRE`].
    fn div(self, rhs: Interval) -> Interval {
        if rhs.lo <= 0.0 && rhs.hi >= 0.0 || rhs.lo.is_nan() || rhs.hi.is_nan() {
            return Interval::ENTIRE;
        }
        let q = [
            self.lo / rhs.lo,
            self.lo / rhs.hi,
            self.hi / rhs.lo,
            self.hi / rhs.hi,
        ];
        if q.iter().any(|x| x.is_nan()) {
            return Interval::ENTIRE;
        }
        let lo = q.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        // Quotients are rounded to nearest: one step outward each way contains the truth.
        Interval::new(lo.next_down(), hi.next_up())
    }
}

impl Zero for Interval {
    fn zero() -> Self {
        Interval::point(0.0)
    }
    fn is_zero(&self) -> bool {
        self.lo == 0.0 && self.hi == 0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_integer_arithmetic_stays_a_point() {
        let a = Interval::point(3.0);
        let b = Interval::point(-7.0);
        assert_eq!(a * b + Interval::point(21.0), Interval::point(0.0));
        assert_eq!((a * b + Interval::point(21.0)).sign(), Some(Sign::Zero));
    }

    #[test]
    fn rounding_is_outward() {
        let third = Interval::from_rational(&BigRational::new(1.into(), 3.into()));
        assert!(third.lo() < 1.0 / 3.0 + 1e-17 && third.hi() > 1.0 / 3.0 - 1e-17);
        let one = third * Interval::point(3.0);
        assert!(one.lo() <= 1.0 && one.hi() >= 1.0);
        // 0.1 + 0.2 is not 0.3 in f64, but the enclosure must contain the exact sum.
        let s = Interval::point(0.1) + Interval::point(0.2);
        let exact = BigRational::from_float(0.1).unwrap() + BigRational::from_float(0.2).unwrap();
        assert!(BigRational::from_float(s.lo()).unwrap() <= exact);
        assert!(BigRational::from_float(s.hi()).unwrap() >= exact);
    }

    #[test]
    fn overflow_gives_undecided_not_wrong() {
        let big = Interval::point(f64::MAX);
        let inf = big * big - big * big;
        assert_eq!(inf.sign(), None);
    }
}
