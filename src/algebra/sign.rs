//! The three-valued sign every exact predicate returns.

use std::cmp::Ordering;
use std::ops::{Mul, Neg};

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
