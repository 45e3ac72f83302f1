//! Conversions between exact rationals and f64: directed rounding, and best rational
//! approximations with a bounded denominator.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// `m` and `e` with `x = m·2^e` exactly, for finite `x`.
fn decompose(x: f64) -> Option<(BigInt, i64)> {
    let (negative, m, e) = decompose_words(x)?;
    let m = BigInt::from(m);
    Some((if negative { -m } else { m }, e))
}

/// The sign, the magnitude's mantissa `m` and the exponent `e` with `|x| = m·2^e`, for finite
/// `x`.
fn decompose_words(x: f64) -> Option<(bool, u64, i64)> {
    if !x.is_finite() {
        return None;
    }
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1 << 52) - 1);
    let (m, e) = if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), exp - 1075)
    };
    Some((x < 0.0, m, e))
}

/// `m·2^e` in lowest terms, without a gcd: only powers of two can cancel.
pub(crate) fn dyadic(m: &BigInt, e: i64) -> BigRational {
    if m.is_zero() {
        return BigRational::zero();
    }
    if e >= 0 {
        return BigRational::from_integer(m << e as u64);
    }
    let shift = m.trailing_zeros().unwrap_or(0).min(e.unsigned_abs());
    BigRational::new_raw(m >> shift, BigInt::one() << (e.unsigned_abs() - shift))
}

/// Compares two rationals exactly, faster than `BigRational`'s own `Ord`, which expands
/// continued fractions (a big division per step) and which its `==` goes through too. Every
/// `BigRational` here is in lowest terms with a positive denominator (`Ratio::new` and its
/// arithmetic keep it so, and so do the crate's `new_raw` calls), so equal denominators
/// compare by numerators and otherwise the cross products decide, in `i128` when every part
/// fits in an `i64`.
pub(crate) fn cmp_rational(a: &BigRational, b: &BigRational) -> std::cmp::Ordering {
    let (an, ad, bn, bd) = (a.numer(), a.denom(), b.numer(), b.denom());
    if ad == bd {
        return an.cmp(bn);
    }
    if let (Some(an), Some(ad), Some(bn), Some(bd)) =
        (an.to_i64(), ad.to_i64(), bn.to_i64(), bd.to_i64())
    {
        return (i128::from(an) * i128::from(bd)).cmp(&(i128::from(bn) * i128::from(ad)));
    }
    let sign = |n: &BigInt| n.sign();
    match sign(an).cmp(&sign(bn)) {
        std::cmp::Ordering::Equal => (an * bd).cmp(&(bn * ad)),
        unequal => unequal,
    }
}

/// The least common multiple of two integers, nonnegative, as `Integer::lcm` gives it, from
/// [`gcd`](super::integer::gcd): num-bigint's own goes through its binary gcd, a big shift and
/// subtraction per bit.
pub(crate) fn lcm(a: &BigInt, b: &BigInt) -> BigInt {
    if a.is_zero() || b.is_zero() {
        return BigInt::zero();
    }
    (a / super::integer::gcd(a, b) * b).abs()
}

/// `(p − q)·l` for `l` the least common multiple of the denominators of the two coordinates
/// of `p − q` in lowest terms: the difference as the shortest integer vector along it.
///
/// The same integers as subtracting the `BigRational`s and clearing their denominators, but
/// with one gcd instead of a binary gcd per subtraction and per lcm: over any common
/// denominator `D > 0`, `p − q = (N₀, N₁)/D`, and `l = D/g` for `g = gcd(N₀, N₁, D)`.
pub(crate) fn integer_difference(p: &[BigRational; 2], q: &[BigRational; 2]) -> [BigInt; 2] {
    // Each coordinate as an unreduced fraction n/d, d > 0.
    let sub = |a: &BigRational, b: &BigRational| -> (BigInt, BigInt) {
        if a.denom() == b.denom() {
            (a.numer() - b.numer(), a.denom().clone())
        } else {
            (
                a.numer() * b.denom() - b.numer() * a.denom(),
                a.denom() * b.denom(),
            )
        }
    };
    let ((n0, d0), (n1, d1)) = (sub(&p[0], &q[0]), sub(&p[1], &q[1]));
    let (n0, n1, d) = if d0 == d1 {
        (n0, n1, d0)
    } else {
        (n0 * &d1, n1 * &d0, d0 * d1)
    };
    let g = super::integer::gcd(&super::integer::gcd(&n0, &n1), &d);
    [n0 / &g, n1 / &g]
}

/// Whether two rationals are equal: in lowest terms with positive denominators (see
/// [`cmp_rational`]) they are equal exactly when their numerators and denominators are.
pub(crate) fn eq_rational(a: &BigRational, b: &BigRational) -> bool {
    a.denom() == b.denom() && a.numer() == b.numer()
}

/// A rational as the nearest f64, for drawing and reports (NaN if it is beyond f64's range,
/// which validated inputs never are). Never for deciding a sign: that is the kernel's job.
pub fn to_f64(x: &BigRational) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

/// The exact rational value of a finite f64, or `None` for NaN and infinities.
pub fn f64_to_rational(x: f64) -> Option<BigRational> {
    let (negative, m, e) = decompose_words(x)?;
    if m == 0 {
        return Some(BigRational::zero());
    }
    // The mantissa made odd in a machine word: the same lowest terms as `dyadic` gives, with
    // no big shifts.
    let tz = m.trailing_zeros();
    let (m, e) = (m >> tz, e + i64::from(tz));
    let m = if negative {
        -BigInt::from(m)
    } else {
        BigInt::from(m)
    };
    Some(if e >= 0 {
        BigRational::from_integer(m << e as u64)
    } else if e > -64 {
        BigRational::new_raw(m, BigInt::from(1u64 << -e))
    } else {
        BigRational::new_raw(m, BigInt::one() << e.unsigned_abs())
    })
}

/// Compares a finite f64 with a rational exactly, in integers.
fn cmp_f64(x: f64, r: &BigRational) -> Option<std::cmp::Ordering> {
    let (m, e) = decompose(x)?;
    let (n, d) = (r.numer(), r.denom());
    Some(if e >= 0 {
        ((m << e as u64) * d).cmp(n)
    } else {
        (m * d).cmp(&(n << e.unsigned_abs()))
    })
}

/// For `r = n/d` with `|n|, d ≤ 2⁵³`: the nearest f64 to `r` and how it compares with `r`,
/// with no big-integer work. Both are exact in f64, the quotient is correctly rounded, and
/// `f·d − n` is then exactly representable (the division remainder theorem), so the fused
/// multiply-add gives its sign exactly.
pub(crate) fn small_quotient(r: &BigRational) -> Option<(f64, std::cmp::Ordering)> {
    const EXACT: u64 = 1 << 53;
    let (n, d) = (r.numer().to_i64()?, r.denom().to_i64()?);
    if n.unsigned_abs() > EXACT || d <= 0 || d.unsigned_abs() > EXACT {
        return None;
    }
    let (nf, df) = (n as f64, d as f64);
    let f = nf / df;
    // f·d − n > 0 means f > r (d is positive); a remainder of −0 is an exact quotient.
    f.mul_add(df, -nf).partial_cmp(&0.0).map(|o| (f, o))
}

/// The largest f64 that is `≤ r` (−∞ when there is none).
pub fn floor_f64(r: &BigRational) -> f64 {
    use std::cmp::Ordering::Greater;
    if let Some((f, o)) = small_quotient(r) {
        return if o == Greater { f.next_down() } else { f };
    }
    let mut f = r.to_f64().unwrap_or(f64::NAN);
    if f.is_nan() {
        f = if r.is_negative() {
            f64::NEG_INFINITY
        } else {
            f64::MAX
        };
    }
    if f == f64::INFINITY {
        f = f64::MAX;
    }
    // `to_f64` is within half an ulp, so at most one step either way fixes the direction.
    while cmp_f64(f, r) == Some(Greater) {
        f = f.next_down();
    }
    while cmp_f64(f.next_up(), r).is_some_and(|o| o != Greater) && f.next_up().is_finite() {
        f = f.next_up();
    }
    f
}

/// The smallest f64 that is `≥ r` (+∞ when there is none).
pub fn ceil_f64(r: &BigRational) -> f64 {
    if let Some((f, o)) = small_quotient(r) {
        return if o == std::cmp::Ordering::Less {
            f.next_up()
        } else {
            f
        };
    }
    -floor_f64(&-r)
}

/// The rational closest to `r` whose denominator is at most `max_den` (≥ 1), by continued
/// fractions; ties go to the smaller denominator.
///
/// ```
/// use num_rational::BigRational;
/// use twopalm::algebra::limit_denominator;
/// let pi = BigRational::from_float(std::f64::consts::PI).unwrap();
/// assert_eq!(limit_denominator(&pi, &1000u32.into()).to_string(), "355/113");
/// ```
pub fn limit_denominator(r: &BigRational, max_den: &BigInt) -> BigRational {
    if r.denom() <= max_den {
        return r.clone();
    }
    let (mut p0, mut q0, mut p1, mut q1) =
        (BigInt::zero(), BigInt::one(), BigInt::one(), BigInt::zero());
    let (mut n, mut d) = (r.numer().clone(), r.denom().clone());
    loop {
        let a = n.div_floor(&d);
        let q2 = &q0 + &a * &q1;
        if &q2 > max_den {
            break;
        }
        let p2 = &p0 + &a * &p1;
        (p0, q0, p1, q1) = (p1, q1, p2, q2);
        let rem = &n - &a * &d;
        (n, d) = (d, rem);
    }
    let k = (max_den - &q0).div_floor(&q1);
    let bound1 = BigRational::new(&p0 + &k * &p1, &q0 + &k * &q1);
    let bound2 = BigRational::new(p1, q1);
    if (&bound2 - r).abs() <= (&bound1 - r).abs() {
        bound2
    } else {
        bound1
    }
}

/// Parses exact decimal text such as `-12.5e-3` into a rational.
///
/// The exponent may be at most `max_exponent` in magnitude, so hostile input such as `1e999999999`
/// is rejected before any big number is built.
pub fn parse_decimal(text: &str, max_exponent: u32) -> Result<BigRational, String> {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], &text[i + 1..]),
        None => (text, ""),
    };
    let exponent: i64 = if exponent.is_empty() {
        0
    } else {
        exponent
            .parse()
            .map_err(|_| format!("`{text}` has a malformed exponent"))?
    };
    let (negative, digits) = match mantissa.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, mantissa.strip_prefix('+').unwrap_or(mantissa)),
    };
    let (int_part, frac_part) = digits.split_once('.').unwrap_or((digits, ""));
    if int_part.is_empty() && frac_part.is_empty()
        || !int_part
            .bytes()
            .chain(frac_part.bytes())
            .all(|b| b.is_ascii_digit())
    {
        return Err(format!("`{text}` is not a decimal number"));
    }
    let scale = exponent - frac_part.len() as i64;
    if scale.unsigned_abs() > u64::from(max_exponent) {
        return Err(format!(
            "`{text}` is out of range: twopalm reads numbers exactly and accepts powers of ten up to 10^±{max_exponent}"
        ));
    }
    let all_digits = format!("{int_part}{frac_part}");
    let m: BigInt = all_digits
        .trim_start_matches('0')
        .parse()
        .unwrap_or_else(|_| BigInt::zero());
    let m = if negative { -m } else { m };
    let ten = BigInt::from(10);
    let pow = num_traits::pow(ten, scale.unsigned_abs() as usize);
    Ok(if scale >= 0 {
        BigRational::from_integer(m * pow)
    } else {
        BigRational::new(m, pow)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn f64_to_rational_gives_the_lowest_terms_of_the_big_integer_way() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -3.0,
            0.25,
            -0.1,
            1e300,
            -1e-300,
            f64::MIN_POSITIVE,
            5e-324,
            2f64.powi(63),
            2f64.powi(-63),
            2f64.powi(-64),
            123456.789,
        ] {
            let (m, e) = decompose(x).unwrap();
            let want = dyadic(&m, e);
            let got = f64_to_rational(x).unwrap();
            assert!(
                got.numer() == want.numer() && got.denom() == want.denom(),
                "{x}"
            );
        }
        assert!(f64_to_rational(f64::NAN).is_none());
    }

    #[test]
    fn directed_rounding() {
        let third = q(1, 3);
        let lo = floor_f64(&third);
        let hi = ceil_f64(&third);
        assert!(f64_to_rational(lo).unwrap() < third);
        assert!(f64_to_rational(hi).unwrap() > third);
        assert_eq!(lo.next_up(), hi);
        assert_eq!(floor_f64(&q(3, 4)), 0.75);
        assert_eq!(ceil_f64(&q(-3, 4)), -0.75);
    }

    #[test]
    fn decimals_parse_exactly() {
        assert_eq!(parse_decimal("0.287", 30).unwrap(), q(287, 1000));
        assert_eq!(parse_decimal("-12.5e-1", 30).unwrap(), q(-5, 4));
        assert_eq!(parse_decimal("83", 30).unwrap(), q(83, 1));
        assert_eq!(parse_decimal("1E2", 30).unwrap(), q(100, 1));
        assert_eq!(parse_decimal("0.000", 30).unwrap(), q(0, 1));
        assert!(parse_decimal("1e300", 30).is_err());
        assert!(parse_decimal("1e-999999999999", 30).is_err());
        assert!(parse_decimal("NaN", 30).is_err());
        assert!(parse_decimal("1.2.3", 30).is_err());
        assert!(parse_decimal(".", 30).is_err());
    }

    #[test]
    fn best_approximations() {
        assert_eq!(limit_denominator(&q(3, 7), &BigInt::from(10)), q(3, 7));
        assert_eq!(
            limit_denominator(&q(-1001, 1000), &BigInt::from(10)),
            q(-1, 1)
        );
        let x = f64_to_rational(0.1f64.tan()).unwrap();
        let r = limit_denominator(&x, &BigInt::from(1_000_000));
        assert!(r.denom() <= &BigInt::from(1_000_000));
        assert!((r.to_f64().unwrap() - 0.1f64.tan()).abs() < 1e-11);
    }
}
