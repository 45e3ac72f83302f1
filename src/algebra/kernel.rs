//! The arithmetic kernels: one exact (filtered), one plain f64.
//!
//! A predicate is written once, generically over a [`Scalar`], and a [`Kernel`] decides it:
//!
//! - [`ExactKernel`] evaluates it first in f64 with a certified error bound ([`Bounded`]), then,
//!   if a sign was too close to call, in f64 interval arithmetic ([`Interval`], rounded
//!   outward), and only then in exact rationals. Each stage either decides every sign it reads
//!   or hands over, so the answers are always the exact ones.
//! - [`F64Kernel`] evaluates it once in plain f64 and trusts every sign. It is the numeric
//!   planner that the exact one is compared against, and it can be wrong near degeneracies.
//!
//! The shape follows geo's `Kernel` with `RobustKernel` and `SimpleKernel`.
//!
//! ```
//! use twopalm::algebra::{ExactKernel, F64Kernel, Kernel, Predicate, Rat, Scalar, Sign};
//!
//! /// The sign of a·b − c·d.
//! struct Cross([Rat; 4]);
//! impl Predicate for Cross {
//!     type Output = Sign;
//!     fn eval<S: Scalar>(&self) -> Option<Sign> {
//!         let [a, b, c, d] = self.0.each_ref().map(S::from_rat);
//!         (a * b - c * d).sign()
//!     }
//! }
//! let p = Cross([3, 4, 6, 2].map(Rat::from_i64));
//! assert_eq!(ExactKernel::decide(&p), Sign::Zero);
//! assert_eq!(F64Kernel::decide(&p), Sign::Zero);
//! ```

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::ops::{Add, Mul, Neg, Sub};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::ToPrimitive;

use super::bounded::Bounded;
use super::integer::bigint_to_f64;
use super::interval::Interval;
use super::outcome::{record, FilterOutcome};
use super::rational::{eq_rational, f64_to_rational, small_quotient};
use super::Sign;

/// A number type that predicates can be evaluated in.
pub trait Scalar:
    Clone
    + fmt::Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Neg<Output = Self>
{
    /// This representation of a filtered rational input.
    fn from_rat(x: &Rat) -> Self;
    /// This representation of an integer.
    fn from_integer(x: &BigInt) -> Self;
    /// This representation of a small integer.
    fn from_i64(x: i64) -> Self {
        Self::from_integer(&BigInt::from(x))
    }
    /// This representation of a finite f64, taken as an exact dyadic rational.
    fn from_exact_f64(x: f64) -> Self {
        Self::from_rat(&Rat::new(
            f64_to_rational(x).expect("from_exact_f64 takes finite values"),
        ))
    }
    /// The sign, or `None` when this representation cannot decide it.
    fn sign(&self) -> Option<Sign>;
}

impl Scalar for BigRational {
    fn from_rat(x: &Rat) -> Self {
        x.exact.clone()
    }
    fn from_integer(x: &BigInt) -> Self {
        BigRational::from_integer(x.clone())
    }
    fn sign(&self) -> Option<Sign> {
        Some(Sign::from(self))
    }
}

/// An exact rational as a fraction `n/d` with `d > 0`, never reduced: the exact stage of
/// [`ExactKernel`]. A predicate only reads signs, and the sign of `n/d` is the sign of `n`
/// whatever common factor the two keep; `BigRational` instead takes a gcd at every product
/// and sum, which cost more than a predicate's few products of somewhat larger integers.
#[derive(Clone, Debug)]
struct Fraction {
    n: BigInt,
    d: BigInt,
}

impl Fraction {
    fn of(x: &BigRational) -> Self {
        Fraction {
            n: x.numer().clone(),
            d: x.denom().clone(),
        }
    }
}

impl Add for Fraction {
    type Output = Fraction;
    fn add(self, o: Fraction) -> Fraction {
        if self.d == o.d {
            return Fraction {
                n: self.n + o.n,
                d: self.d,
            };
        }
        Fraction {
            n: self.n * &o.d + o.n * &self.d,
            d: self.d * o.d,
        }
    }
}

impl Sub for Fraction {
    type Output = Fraction;
    fn sub(self, o: Fraction) -> Fraction {
        self + -o
    }
}

impl Mul for Fraction {
    type Output = Fraction;
    fn mul(self, o: Fraction) -> Fraction {
        Fraction {
            n: self.n * o.n,
            d: self.d * o.d,
        }
    }
}

impl Neg for Fraction {
    type Output = Fraction;
    fn neg(self) -> Fraction {
        Fraction {
            n: -self.n,
            d: self.d,
        }
    }
}

impl Scalar for Fraction {
    fn from_rat(x: &Rat) -> Self {
        Fraction::of(&x.exact)
    }
    fn from_integer(x: &BigInt) -> Self {
        Fraction {
            n: x.clone(),
            d: BigInt::from(1),
        }
    }
    fn from_exact_f64(x: f64) -> Self {
        Fraction::of(&f64_to_rational(x).expect("from_exact_f64 takes finite values"))
    }
    fn sign(&self) -> Option<Sign> {
        Some(Sign::from(&self.n))
    }
}

impl Scalar for Bounded {
    fn from_rat(x: &Rat) -> Self {
        Bounded::input(x.approx, x.approx_exact)
    }
    fn from_integer(x: &BigInt) -> Self {
        let f = bigint_to_f64(x);
        let exact = x.to_i64().is_some_and(|n| n.unsigned_abs() <= 1 << 53);
        Bounded::input(f, exact)
    }
    fn from_i64(x: i64) -> Self {
        Bounded::input(x as f64, x.unsigned_abs() <= 1 << 53)
    }
    fn from_exact_f64(x: f64) -> Self {
        Bounded::input(x, true)
    }
    fn sign(&self) -> Option<Sign> {
        Bounded::sign(self)
    }
}

impl Scalar for Interval {
    fn from_rat(x: &Rat) -> Self {
        x.enclosure
    }
    fn from_integer(x: &BigInt) -> Self {
        Interval::from_bigint(x)
    }
    fn from_i64(x: i64) -> Self {
        if x.unsigned_abs() <= 1 << 53 {
            Interval::point(x as f64)
        } else {
            Interval::from_bigint(&BigInt::from(x))
        }
    }
    fn from_exact_f64(x: f64) -> Self {
        Interval::point(x)
    }
    fn sign(&self) -> Option<Sign> {
        Interval::sign(self)
    }
}

impl Scalar for f64 {
    fn from_rat(x: &Rat) -> Self {
        x.approx
    }
    fn from_integer(x: &BigInt) -> Self {
        bigint_to_f64(x)
    }
    fn from_exact_f64(x: f64) -> Self {
        x
    }
    /// Plain f64 trusts the computed value; NaN counts as zero.
    fn sign(&self) -> Option<Sign> {
        Some(if *self > 0.0 {
            Sign::Positive
        } else if *self < 0.0 {
            Sign::Negative
        } else {
            Sign::Zero
        })
    }
}

/// An exact rational input together with its f64 enclosure and nearest f64, computed once so
/// that the filtered kernel's fast path costs no big-number work.
#[derive(Clone)]
pub struct Rat {
    exact: BigRational,
    enclosure: Interval,
    approx: f64,
    approx_exact: bool,
}

impl Rat {
    /// Wraps an exact rational.
    pub fn new(exact: BigRational) -> Self {
        let enclosure = Interval::from_rational(&exact);
        // Both parts exact in f64 (strip and cell samples are short dyadics): the quotient is
        // the nearest f64, as `to_f64` gives it, and it is the value itself exactly when the
        // remainder vanishes. The value is then in lowest terms equal to its dyadic form when
        // the denominator is a power of two and the numerator odd (or the denominator 1).
        if let Some((approx, o)) = small_quotient(&exact) {
            let parts = (exact.numer().to_i64(), exact.denom().to_i64());
            let approx_exact = o.is_eq()
                && matches!(parts, (Some(n), Some(d)) if d == 1 || (n % 2 != 0 && d.count_ones() == 1));
            return Rat {
                exact,
                enclosure,
                approx,
                approx_exact,
            };
        }
        let approx = exact.to_f64().unwrap_or(f64::NAN);
        let approx_exact = f64_to_rational(approx).is_some_and(|a| eq_rational(&a, &exact));
        Rat {
            exact,
            enclosure,
            approx,
            approx_exact,
        }
    }

    /// The integer `x`.
    pub fn from_i64(x: i64) -> Self {
        Self::new(BigRational::from_integer(x.into()))
    }

    /// The exact value.
    pub fn exact(&self) -> &BigRational {
        &self.exact
    }

    /// An f64 interval containing the exact value.
    pub fn enclosure(&self) -> Interval {
        self.enclosure
    }

    /// The nearest f64, for drawing and for the plain-f64 kernel.
    pub fn to_f64(&self) -> f64 {
        self.approx
    }
}

impl From<BigRational> for Rat {
    fn from(exact: BigRational) -> Self {
        Rat::new(exact)
    }
}

impl PartialEq for Rat {
    fn eq(&self, other: &Self) -> bool {
        self.exact == other.exact
    }
}

impl Eq for Rat {}

impl PartialOrd for Rat {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Rat {
    fn cmp(&self, other: &Self) -> Ordering {
        self.exact.cmp(&other.exact)
    }
}

impl Hash for Rat {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.exact.hash(state);
    }
}

impl fmt::Debug for Rat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.exact)
    }
}

impl fmt::Display for Rat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.exact)
    }
}

/// A predicate: a computation over some [`Scalar`] that reads signs. It returns `None` as soon
/// as a sign it needs is undecided in that scalar.
pub trait Predicate {
    /// What the predicate decides.
    type Output;
    /// Evaluates in the scalar `S`.
    fn eval<S: Scalar>(&self) -> Option<Self::Output>;
}

/// A way of deciding predicates.
pub trait Kernel: Copy + Default + fmt::Debug + Send + Sync + 'static {
    /// A short name for reports: `"exact"` or `"f64"`.
    const NAME: &'static str;
    /// Decides the predicate.
    fn decide<P: Predicate>(p: &P) -> P::Output;
}

/// The exact kernel: error-bounded f64, then f64 intervals, then exact rationals (as
/// unreduced fractions).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExactKernel;

/// The plain f64 kernel: fast, and wrong near degeneracies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct F64Kernel;

impl Kernel for ExactKernel {
    const NAME: &'static str = "exact";
    fn decide<P: Predicate>(p: &P) -> P::Output {
        if let Some(out) = p.eval::<Bounded>().or_else(|| p.eval::<Interval>()) {
            record(FilterOutcome::Filtered);
            return out;
        }
        record(FilterOutcome::Exact);
        p.eval::<Fraction>()
            .expect("exact rational signs are always decided")
    }
}

impl Kernel for F64Kernel {
    const NAME: &'static str = "f64";
    fn decide<P: Predicate>(p: &P) -> P::Output {
        // f64 signs are always "decided"; the exact fallback only guards against a predicate
        // that returns None for its own reasons.
        p.eval::<f64>()
            .or_else(|| p.eval::<BigRational>())
            .expect("exact rational signs are always decided")
    }
}

/// A kernel chosen at run time: what a slice, a motion cache or the planner decides its
/// predicates with. One enum rather than a type parameter on every stage, so that the
/// pipeline's types stay as they are; the choice is read once per predicate, which costs
/// nothing next to the predicate.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum KernelChoice {
    /// [`ExactKernel`]: every sign exact.
    #[default]
    Exact,
    /// [`F64Kernel`]: every sign as plain f64 computes it.
    F64,
}

impl KernelChoice {
    /// The kernel's [`Kernel::NAME`]: `"exact"` or `"f64"`.
    pub fn name(self) -> &'static str {
        match self {
            KernelChoice::Exact => ExactKernel::NAME,
            KernelChoice::F64 => F64Kernel::NAME,
        }
    }

    /// Whether this is the exact kernel.
    pub fn is_exact(&self) -> bool {
        *self == KernelChoice::Exact
    }

    /// Decides the predicate with the chosen kernel.
    pub fn decide<P: Predicate>(self, p: &P) -> P::Output {
        match self {
            KernelChoice::Exact => ExactKernel::decide(p),
            KernelChoice::F64 => F64Kernel::decide(p),
        }
    }
}

impl fmt::Display for KernelChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_rationals_wrap_as_the_general_conversion_does() {
        let q = |n: i64, d: i64| BigRational::new_raw(n.into(), d.into());
        for exact in [
            q(0, 1),
            q(0, 4),
            q(1, 1),
            q(-3, 4),
            q(6, 4),
            q(6, 3),
            q(1, 3),
            q(-170453, 966687),
            q((1 << 53) - 1, 1 << 20),
        ] {
            let approx = exact.to_f64().unwrap();
            let approx_exact = f64_to_rational(approx).is_some_and(|a| eq_rational(&a, &exact));
            let r = Rat::new(exact.clone());
            assert_eq!(r.approx.to_bits(), approx.to_bits(), "{exact}");
            assert_eq!(r.approx_exact, approx_exact, "{exact}");
            assert_eq!(r.enclosure, Interval::from_rational(&exact), "{exact}");
        }
    }
}
