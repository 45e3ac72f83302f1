//! f64 with a certified forward error bound: the cheapest filter stage.
//!
//! A [`Bounded`] carries the computed value `v`, the "permanent" `perm` (the same expression
//! evaluated on absolute values, with every subtraction made an addition) and `d`, the most
//! roundings on any path from an input to this value. For expressions built from `+`, `−` and
//! `×`, the classical bound (Higham, *Accuracy and Stability of Numerical Algorithms*, §3.1) is
//! `|v − exact| ≤ γ_d · perm` with `γ_d = d·u / (1 − d·u)` and `u = 2⁻⁵³`. An input that is not an
//! f64 contributes one rounding of its own. A sign is decided when `|v|` clears the bound.
//!
//! This costs two or three f64 operations per operation, against about twenty for outward-rounded
//! interval arithmetic, and it is looser. The exact kernel tries it first, then intervals, then
//! exact rationals.

use std::ops::{Add, Mul, Neg, Sub};

use super::Sign;

/// An f64 value with a certified bound on its distance from the exact value.
#[derive(Clone, Copy, Debug)]
pub struct Bounded {
    v: f64,
    perm: f64,
    d: u32,
}

/// Products whose permanent falls below this may have underflowed: their bound is void.
const UNDERFLOW_GUARD: f64 = 1e-280;
/// The unit roundoff 2⁻⁵³.
const U: f64 = 1.0 / 9_007_199_254_740_992.0;

impl Bounded {
    /// An input value: `x` is the f64 nearest the exact input, `exact` says whether it is the
    /// input itself. An inexact input below the normal range (zero or subnormal, so off by
    /// more than `u` relative) never decides a sign.
    pub fn input(x: f64, exact: bool) -> Self {
        let perm = if !exact && x.abs() < f64::MIN_POSITIVE {
            f64::NAN
        } else {
            x.abs()
        };
        Bounded {
            v: x,
            perm,
            d: u32::from(!exact),
        }
    }

    /// The computed value.
    pub fn value(&self) -> f64 {
        self.v
    }

    /// The certified bound on `|value − exact|`, or NaN when there is none.
    pub fn error_bound(&self) -> f64 {
        // γ_d = d·u/(1 − d·u) ≤ d·u·(1 + 2d·u), and d ≤ 2²⁰ keeps 2d·u below 3·10⁻¹⁰; the factor
        // also covers the roundings of perm and of this product, without a division.
        f64::from(self.d) * U * self.perm * (1.0 + 1e-9)
    }

    /// The sign, when the bound decides it.
    pub fn sign(&self) -> Option<Sign> {
        if !self.perm.is_finite() || self.d > 1 << 20 {
            return None;
        }
        if self.perm == 0.0 {
            // Every term of the expression has a zero factor: the value is exactly zero.
            return Some(Sign::Zero);
        }
        let bound = self.error_bound();
        if self.v > bound {
            Some(Sign::Positive)
        } else if self.v < -bound {
            Some(Sign::Negative)
        } else {
            None
        }
    }
}

impl Add for Bounded {
    type Output = Bounded;
    fn add(self, rhs: Bounded) -> Bounded {
        Bounded {
            v: self.v + rhs.v,
            perm: self.perm + rhs.perm,
            d: self.d.max(rhs.d) + 1,
        }
    }
}

impl Sub for Bounded {
    type Output = Bounded;
    fn sub(self, rhs: Bounded) -> Bounded {
        Bounded {
            v: self.v - rhs.v,
            perm: self.perm + rhs.perm,
            d: self.d.max(rhs.d) + 1,
        }
    }
}

impl Neg for Bounded {
    type Output = Bounded;
    fn neg(self) -> Bounded {
        Bounded { v: -self.v, ..self }
    }
}

impl Mul for Bounded {
    type Output = Bounded;
    fn mul(self, rhs: Bounded) -> Bounded {
        let mut perm = self.perm * rhs.perm;
        // Two nonzero factors whose product is tiny (or underflowed to zero) lose the relative
        // bound; only a zero factor makes an exact zero.
        if perm < UNDERFLOW_GUARD && self.perm != 0.0 && rhs.perm != 0.0 {
            perm = f64::NAN;
        }
        Bounded {
            v: self.v * rhs.v,
            perm,
            d: self.d + rhs.d + 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decides_clear_signs_and_refuses_close_ones() {
        let a = Bounded::input(0.1, false);
        let b = Bounded::input(0.2, false);
        let c = Bounded::input(0.3, false);
        // 0.1 + 0.2 − 0.3 is 5.5e-17 in f64 but the inputs are only approximations.
        assert_eq!((a + b - c).sign(), None);
        assert_eq!((a + b).sign(), Some(Sign::Positive));
        let z = Bounded::input(0.0, true);
        assert_eq!((z * a - z).sign(), Some(Sign::Zero));
        assert_eq!(Bounded::input(0.0, false).sign(), None);
    }

    #[test]
    fn underflow_is_never_decided() {
        // A product that underflows to zero is not an exact zero.
        let tiny = Bounded::input(1e-170, true);
        assert_eq!((tiny * tiny).sign(), None);
        // Inexact subnormal inputs are off by more than u relative: 0.6, 0.6 and 1.4 times the
        // smallest subnormal all round to it, and a + b − c (truly negative) must not be called
        // positive.
        let s = Bounded::input(f64::from_bits(1), false);
        assert_eq!((s + s - s).sign(), None);
        // Exact subnormals and exact zeros still decide.
        let e = Bounded::input(f64::from_bits(3), true);
        assert_eq!((e + e).sign(), Some(Sign::Positive));
        assert_eq!((Bounded::input(0.0, true) * tiny).sign(), Some(Sign::Zero));
    }

    #[test]
    fn the_bound_covers_the_error() {
        // (1 + 2⁻³⁰)² − 1 − 2⁻²⁹ = 2⁻⁶⁰ exactly; f64 loses it.
        let x = Bounded::input(1.0 + 2f64.powi(-30), true);
        let e = x * x - Bounded::input(1.0, true) - Bounded::input(2f64.powi(-29), true);
        assert!((e.value() - 2f64.powi(-60)).abs() <= e.error_bound());
    }
}
