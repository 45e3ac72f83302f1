//! Integer helpers below every exact type: a gcd fast on word-sized values and the nearest f64
//! of a big integer. The polynomials, the rationals and the kernels all use them, so they sit in
//! a file of their own that uses nothing else of the folder.

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{Signed, Zero};

/// The greatest common divisor of two integers, nonnegative, as `Integer::gcd` gives it.
/// num-bigint's gcd is binary (a big shift and subtraction per bit) and slow on word-sized
/// values, which most coefficients are; here Euclid's remainders bring a big operand down to
/// the size of the other at once (a content's running gcd is soon small), and machine words
/// finish.
pub(crate) fn gcd(a: &BigInt, b: &BigInt) -> BigInt {
    use num_traits::ToPrimitive;
    let (mut a, mut b) = (a.abs(), b.abs());
    loop {
        if b.is_zero() {
            return a;
        }
        if let (Some(x), Some(y)) = (a.to_u64(), b.to_u64()) {
            return BigInt::from(x.gcd(&y));
        }
        if let (Some(x), Some(y)) = (a.to_u128(), b.to_u128()) {
            return BigInt::from(x.gcd(&y));
        }
        let r = &a % &b;
        (a, b) = (b, r);
    }
}

/// f64 nearest to an integer (infinite beyond the f64 range).
pub(crate) fn bigint_to_f64(c: &BigInt) -> f64 {
    num_traits::ToPrimitive::to_f64(c).unwrap_or(if c.is_negative() {
        f64::NEG_INFINITY
    } else {
        f64::INFINITY
    })
}
