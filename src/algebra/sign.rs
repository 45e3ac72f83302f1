//! The three-valued sign every exact predicate returns.

use std::cmp::Ordering;
use std::ops::{Mul, Neg};

use super::kernel::Scalar;

/// The sign of an exact real value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Sign {
    /// Strictly below zero.
    Negative,
    /// Exactly zero.
    Zero,
    /// Strictly above zero.
    Positive,
}

impl Sign {
    /// The sign of an ordering against zero: `Less` is negative.
    pub fn from_ordering(o: Ordering) -> Sign {
        match o {
            Ordering::Less => Sign::Negative,
            Ordering::Equal => Sign::Zero,
            Ordering::Greater => Sign::Positive,
        }
    }

    /// The sign as -1, 0 or 1.
    pub fn to_i32(self) -> i32 {
        match self {
            Sign::Negative => -1,
            Sign::Zero => 0,
            Sign::Positive => 1,
        }
    }

    /// Whether the value is strictly positive.
    pub fn is_positive(self) -> bool {
        self == Sign::Positive
    }

    /// Whether the value is strictly negative.
    pub fn is_negative(self) -> bool {
        self == Sign::Negative
    }

    /// Whether the value is exactly zero.
    pub fn is_zero(self) -> bool {
        self == Sign::Zero
    }
}

impl Neg for Sign {
    type Output = Sign;
    fn neg(self) -> Sign {
        match self {
            Sign::Negative => Sign::Positive,
            Sign::Zero => Sign::Zero,
            Sign::Positive => Sign::Negative,
        }
    }
}

impl Mul for Sign {
    type Output = Sign;
    fn mul(self, rhs: Sign) -> Sign {
        Sign::from_ordering((self.to_i32() * rhs.to_i32()).cmp(&0))
    }
}

impl<T: num_traits::Signed> From<&T> for Sign {
    fn from(x: &T) -> Sign {
        if x.is_positive() {
            Sign::Positive
        } else if x.is_negative() {
            Sign::Negative
        } else {
            Sign::Zero
        }
    }
}

/// The sign of `a + b·√n` for `n ≥ 0`, in the scalar `S` (`None` when a sign it reads is
/// undecided there): what comparing lengths (square roots of rational squared lengths) needs.
/// It reads only the signs of `a`, `b`, `n` and `a² − b²·n`, so a
/// [`Predicate`](super::Predicate) can use it and a kernel decide it; in `BigRational` it is
/// exact.
///
/// ```
/// use num_rational::BigRational;
/// use twopalm::algebra::{sign_plus_sqrt, Sign};
/// let q = |n: i64| BigRational::from_integer(n.into());
/// // 3 − √8 > 0, 3 − √9 = 0, 3 − √10 < 0.
/// assert_eq!(sign_plus_sqrt(&q(3), &q(-1), &q(8)), Some(Sign::Positive));
/// assert_eq!(sign_plus_sqrt(&q(3), &q(-1), &q(9)), Some(Sign::Zero));
/// assert_eq!(sign_plus_sqrt(&q(3), &q(-1), &q(10)), Some(Sign::Negative));
/// ```
pub fn sign_plus_sqrt<S: Scalar>(a: &S, b: &S, n: &S) -> Option<Sign> {
    let sa = a.sign()?;
    let sb = if n.sign()? == Sign::Zero {
        Sign::Zero
    } else {
        b.sign()?
    };
    if sb == Sign::Zero || sa == sb {
        return Some(if sa == Sign::Zero { sb } else { sa });
    }
    if sa == Sign::Zero {
        return Some(sb);
    }
    // Opposite signs: the larger magnitude wins, compared squared.
    let diff = a.clone() * a.clone() - b.clone() * b.clone() * n.clone();
    Some(match diff.sign()? {
        Sign::Positive => sa,
        Sign::Negative => sb,
        Sign::Zero => Sign::Zero,
    })
}
