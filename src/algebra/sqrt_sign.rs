//! The sign of `a + b·√n` over any [`Scalar`]: how lengths (square roots of rational squared
//! lengths) are compared inside a predicate. It reads the kernel's scalars and returns a
//! [`Sign`], so it sits above both.

use super::kernel::Scalar;
use super::Sign;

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
