//! Univariate polynomials with integer coefficients.
//!
//! Every event of a slice (docs/MECHANICS.md §5) is a root of such a polynomial, of degree at most four
//! in a tan-half-angle. Coefficients are [`BigInt`]s; rationals appear only at the boundary, where
//! [`ZPoly::from_rational_coeffs`] clears denominators.

use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::integer::{bigint_to_f64, gcd};
use super::interval::Interval;
use super::outcome::{record, FilterOutcome};
use super::Sign;

/// A polynomial `c₀ + c₁x + … + cₙxⁿ` over ℤ, stored low degree first with no trailing zeros.
///
/// ```
/// use twopalm::algebra::ZPoly;
/// let p = ZPoly::from_i64s(&[-2, 0, 1]); // x² − 2
/// assert_eq!(p.to_string(), "x^2 - 2");
/// assert_eq!(p.degree(), Some(2));
/// ```
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct ZPoly {
    coeffs: Vec<BigInt>,
}

impl ZPoly {
    /// The polynomial with these coefficients, low degree first.
    pub fn new(mut coeffs: Vec<BigInt>) -> Self {
        while coeffs.last().is_some_and(Zero::is_zero) {
            coeffs.pop();
        }
        ZPoly { coeffs }
    }

    /// The polynomial with these small coefficients, low degree first.
    pub fn from_i64s(coeffs: &[i64]) -> Self {
        Self::new(coeffs.iter().map(|&c| BigInt::from(c)).collect())
    }

    /// The primitive integer polynomial with the same roots as one with rational coefficients
    /// (low degree first): denominators are cleared and the content divided out.
    pub fn from_rational_coeffs(coeffs: &[BigRational]) -> Self {
        let l = coeffs.iter().fold(BigInt::one(), |l, c| l.lcm(c.denom()));
        Self::new(
            coeffs
                .iter()
                .map(|c| c.numer() * (&l / c.denom()))
                .collect(),
        )
        .primitive_part()
    }

    /// The constant polynomial `c`.
    pub fn constant(c: BigInt) -> Self {
        Self::new(vec![c])
    }

    /// The polynomial `x`.
    pub fn x() -> Self {
        Self::from_i64s(&[0, 1])
    }

    /// The linear polynomial `q·x − p`, whose root is `p/q`.
    pub fn linear_root(r: &BigRational) -> Self {
        Self::new(vec![-r.numer().clone(), r.denom().clone()])
    }

    /// Coefficients, low degree first.
    pub fn coeffs(&self) -> &[BigInt] {
        &self.coeffs
    }

    /// The coefficient of `xⁱ` (zero beyond the degree).
    pub fn coeff(&self, i: usize) -> BigInt {
        self.coeffs.get(i).cloned().unwrap_or_default()
    }

    /// The degree, or `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.coeffs.len().checked_sub(1)
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// Whether this is a nonzero constant.
    pub fn is_constant(&self) -> bool {
        self.coeffs.len() == 1
    }

    /// The leading coefficient (zero for the zero polynomial).
    pub fn leading(&self) -> BigInt {
        self.coeffs.last().cloned().unwrap_or_default()
    }

    /// The gcd of the coefficients, non-negative.
    pub fn content(&self) -> BigInt {
        let mut g = BigInt::zero();
        for c in &self.coeffs {
            g = gcd(&g, c);
            if g.is_one() {
                break;
            }
        }
        g
    }

    /// The polynomial divided by its content, with a positive leading coefficient.
    pub fn primitive_part(&self) -> ZPoly {
        if self.is_zero() {
            return self.clone();
        }
        let mut c = self.content();
        let negative = self.coeffs.last().is_some_and(Signed::is_negative);
        if c.is_one() && !negative {
            return self.clone();
        }
        if negative {
            c = -c;
        }
        ZPoly::new(self.coeffs.iter().map(|a| a / &c).collect())
    }

    /// Multiplies every coefficient by `k`.
    pub fn scale(&self, k: &BigInt) -> ZPoly {
        ZPoly::new(self.coeffs.iter().map(|a| a * k).collect())
    }

    /// The derivative.
    pub fn derivative(&self) -> ZPoly {
        ZPoly::new(
            self.coeffs
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, a)| a * BigInt::from(i))
                .collect(),
        )
    }

    /// `p(−x)`.
    pub fn reflect(&self) -> ZPoly {
        ZPoly::new(
            self.coeffs
                .iter()
                .enumerate()
                .map(|(i, a)| if i % 2 == 1 { -a } else { a.clone() })
                .collect(),
        )
    }

    /// `xⁿ·p(1/x)` for `n` the degree: the roots are inverted. This is the chart at infinity of a
    /// tan-half-angle: `t = ∞` is a root of `p` "at infinity" exactly when 0 is a root of this.
    pub fn reverse(&self) -> ZPoly {
        let mut c = self.coeffs.clone();
        c.reverse();
        ZPoly::new(c)
    }

    /// Pseudo-remainder of `self` by `d`: `lc(d)^k · self mod d`, with integer coefficients.
    fn pseudo_rem(&self, d: &ZPoly) -> ZPoly {
        let (Some(dd), Some(_)) = (d.degree(), self.degree()) else {
            return self.clone();
        };
        let lc = d.leading();
        let mut r = self.coeffs.clone();
        while r.len() > dd && !r.is_empty() {
            let top = r.len() - 1;
            let q = r[top].clone();
            for c in r.iter_mut() {
                *c *= &lc;
            }
            let shift = top - dd;
            for (j, dc) in d.coeffs.iter().enumerate() {
                r[shift + j] -= &q * dc;
            }
            while r.last().is_some_and(Zero::is_zero) {
                r.pop();
            }
        }
        ZPoly::new(r)
    }

    /// Divides exactly by `d`, or returns `None` when `d` does not divide `self` in ℤ\[x\].
    pub fn div_exact(&self, d: &ZPoly) -> Option<ZPoly> {
        let dd = d.degree()?;
        if self.is_zero() {
            return Some(ZPoly::default());
        }
        let lc = d.leading();
        let mut r = self.coeffs.clone();
        if r.len() <= dd {
            return None;
        }
        let mut q = vec![BigInt::zero(); r.len() - dd];
        for top in (dd..r.len()).rev() {
            if r[top].is_zero() {
                continue;
            }
            let (c, rem) = r[top].div_rem(&lc);
            if !rem.is_zero() {
                return None;
            }
            let shift = top - dd;
            for (j, dc) in d.coeffs.iter().enumerate() {
                r[shift + j] -= &c * dc;
            }
            q[shift] = c;
        }
        r.iter().all(Zero::is_zero).then(|| ZPoly::new(q))
    }

    /// The greatest common divisor, primitive with positive leading coefficient (primitive PRS).
    pub fn gcd(&self, other: &ZPoly) -> ZPoly {
        if !self.is_zero() && !other.is_zero() && self.coprime_modular(other) {
            return ZPoly::one();
        }
        let (mut a, mut b) = (self.primitive_part(), other.primitive_part());
        if a.degree() < b.degree() {
            std::mem::swap(&mut a, &mut b);
        }
        while !b.is_zero() {
            let r = a.pseudo_rem(&b).primitive_part();
            a = b;
            b = r;
        }
        a
    }

    /// Whether `self` and `other` certainly have no common factor of positive degree, decided
    /// cheaply modulo a prime: if `P ∤ lc(self)`, the gcd modulo `P` has at least the degree of
    /// the gcd over ℤ, so a constant gcd modulo `P` proves coprimality. `false` means "unknown".
    pub fn coprime_modular(&self, other: &ZPoly) -> bool {
        super::modular::coprime(&self.coeffs, &other.coeffs)
    }

    /// The square-free part: the primitive product of the distinct irreducible factors.
    pub fn square_free_part(&self) -> ZPoly {
        if self.degree().unwrap_or(0) == 0 {
            return self.primitive_part();
        }
        // `gcd` tries the cheap modular coprimality test first.
        let g = self.gcd(&self.derivative());
        if g.is_constant() {
            return self.primitive_part();
        }
        // Gauss's lemma: the primitive gcd of p and p' divides the primitive part of p over ℤ.
        self.primitive_part()
            .div_exact(&g)
            .expect("gcd(p, p') divides p")
            .primitive_part()
    }

    /// Exact value at a rational point.
    pub fn eval_rational(&self, x: &BigRational) -> BigRational {
        self.coeffs
            .iter()
            .rev()
            .fold(BigRational::zero(), |acc, c| {
                acc * x + BigRational::from_integer(c.clone())
            })
    }

    /// `qⁿ·p(p/q)` for `x = p/q` in lowest terms with `q > 0`: an integer with the sign of `p(x)`.
    pub fn eval_homogeneous(&self, x: &BigRational) -> BigInt {
        let (num, den) = (x.numer(), x.denom());
        let mut acc = BigInt::zero();
        let mut den_pow = BigInt::one();
        for c in self.coeffs.iter().rev() {
            acc = acc * num + c * &den_pow;
            den_pow *= den;
        }
        // Horner from the top: the coefficient cᵢ ends up multiplied by numⁱ·den^(n−i).
        acc
    }

    /// An enclosure of the value over an interval (Horner in interval arithmetic).
    pub fn eval_interval(&self, x: Interval) -> Interval {
        self.coeffs.iter().rev().fold(Interval::zero(), |acc, c| {
            acc * x + Interval::from_bigint(c)
        })
    }

    /// The exact sign at a rational point: interval arithmetic first, big integers when the
    /// interval cannot decide.
    pub fn sign_at(&self, x: &BigRational) -> Sign {
        if let Some(s) = self.eval_interval(Interval::from_rational(x)).sign() {
            record(FilterOutcome::Filtered);
            return s;
        }
        record(FilterOutcome::Exact);
        Sign::from(&self.eval_homogeneous(x))
    }

    /// Value at an f64 point in plain f64 arithmetic, for drawing and root polishing.
    pub fn eval_f64(&self, x: f64) -> f64 {
        self.coeffs
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * x + bigint_to_f64(c))
    }

    /// A positive integer multiple of `p(a + b·x)`, for rational `a` and `b ≠ 0`: moves the
    /// interval `(a, a + b)` onto `(0, 1)`. (Not made primitive: the content's gcds cost more
    /// than root isolation saves by them.)
    pub fn compose_affine(&self, a: &BigRational, b: &BigRational) -> ZPoly {
        let Some(n) = self.degree() else {
            return ZPoly::default();
        };
        // a + b·x = (u + v·x)/D over a common denominator, and p((u + v·x)/D)·Dⁿ
        // = Σ cᵢ (u + v·x)ⁱ D^(n−i) stays in ℤ[x].
        let d = a.denom() * b.denom();
        let u = a.numer() * b.denom();
        let v = a.denom() * b.numer();
        let d_pows: Vec<BigInt> = std::iter::successors(Some(BigInt::one()), |p| Some(p * &d))
            .take(n + 1)
            .collect();
        if u.is_zero() {
            let mut v_pow = BigInt::one();
            let mut out = Vec::with_capacity(n + 1);
            for (i, c) in self.coeffs.iter().enumerate() {
                out.push(c * &v_pow * &d_pows[n - i]);
                v_pow *= &v;
            }
            return ZPoly::new(out);
        }
        let mut acc: Vec<BigInt> = vec![self.coeffs[n].clone()];
        for i in (0..n).rev() {
            let mut next = vec![BigInt::zero(); acc.len() + 1];
            for (j, x) in acc.iter().enumerate() {
                next[j] += x * &u;
                next[j + 1] += x * &v;
            }
            next[0] += &self.coeffs[i] * &d_pows[n - i];
            acc = next;
        }
        ZPoly::new(acc)
    }

    /// Number of sign changes in the coefficient sequence, zeros skipped (Descartes' bound on the
    /// number of positive roots).
    pub fn sign_variations(&self) -> usize {
        sign_variations(self.coeffs.iter().map(Sign::from))
    }

    /// The product of the linear factors `qᵢ·x − pᵢ` for the given roots `pᵢ/qᵢ`.
    pub fn from_roots(roots: &[BigRational]) -> ZPoly {
        roots.iter().fold(ZPoly::constant(BigInt::one()), |acc, r| {
            &acc * &ZPoly::linear_root(r)
        })
    }

    /// Displays with the given variable name.
    pub fn display_in<'a>(&'a self, var: &'a str) -> impl fmt::Display + 'a {
        struct D<'a>(&'a ZPoly, &'a str);
        impl fmt::Display for D<'_> {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.fmt_with(f, self.1)
            }
        }
        D(self, var)
    }

    fn fmt_with(&self, f: &mut fmt::Formatter<'_>, var: &str) -> fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        let mut first = true;
        for (i, c) in self.coeffs.iter().enumerate().rev() {
            if c.is_zero() {
                continue;
            }
            let mag = c.abs();
            match (first, c.is_negative()) {
                (true, true) => write!(f, "-")?,
                (true, false) => {}
                (false, true) => write!(f, " - ")?,
                (false, false) => write!(f, " + ")?,
            }
            first = false;
            let show_mag = i == 0 || !mag.is_one();
            if show_mag {
                write!(f, "{mag}")?;
            }
            match i {
                0 => {}
                1 => write!(f, "{var}")?,
                _ => write!(f, "{var}^{i}")?,
            }
        }
        Ok(())
    }
}

/// Sign changes in a sequence of signs, zeros skipped.
pub(crate) fn sign_variations(signs: impl Iterator<Item = Sign>) -> usize {
    let mut last = Sign::Zero;
    let mut count = 0;
    for s in signs.filter(|s| !s.is_zero()) {
        if last != Sign::Zero && s != last {
            count += 1;
        }
        last = s;
    }
    count
}

impl fmt::Display for ZPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_with(f, "x")
    }
}

impl fmt::Debug for ZPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ZPoly({self})")
    }
}

/// `a ± b` coefficient by coefficient, without cloning either side's coefficients.
fn add_or_sub(a: &ZPoly, b: &ZPoly, subtract: bool) -> ZPoly {
    let n = a.coeffs.len().max(b.coeffs.len());
    ZPoly::new(
        (0..n)
            .map(|i| match (a.coeffs.get(i), b.coeffs.get(i)) {
                (Some(x), Some(y)) if subtract => x - y,
                (Some(x), Some(y)) => x + y,
                (Some(x), None) => x.clone(),
                (None, Some(y)) if subtract => -y,
                (None, Some(y)) => y.clone(),
                (None, None) => BigInt::zero(),
            })
            .collect(),
    )
}

impl Add for &ZPoly {
    type Output = ZPoly;
    fn add(self, rhs: &ZPoly) -> ZPoly {
        add_or_sub(self, rhs, false)
    }
}

impl Sub for &ZPoly {
    type Output = ZPoly;
    fn sub(self, rhs: &ZPoly) -> ZPoly {
        add_or_sub(self, rhs, true)
    }
}

impl Neg for &ZPoly {
    type Output = ZPoly;
    fn neg(self) -> ZPoly {
        ZPoly::new(self.coeffs.iter().map(|c| -c).collect())
    }
}

impl Mul for &ZPoly {
    type Output = ZPoly;
    fn mul(self, rhs: &ZPoly) -> ZPoly {
        if self.is_zero() || rhs.is_zero() {
            return ZPoly::default();
        }
        if let Some(out) = mul_small(&self.coeffs, &rhs.coeffs) {
            return ZPoly::new(out);
        }
        let mut out = vec![BigInt::zero(); self.coeffs.len() + rhs.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            for (j, b) in rhs.coeffs.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        ZPoly::new(out)
    }
}

impl ZPoly {
    /// `a·b − c·d`: the 2 × 2 determinants that meeting polynomials and resultants are made
    /// of. In checked `i128` arithmetic when every coefficient fits an `i64`, with one
    /// big-integer conversion per coefficient of the result.
    pub fn mul_sub(a: &ZPoly, b: &ZPoly, c: &ZPoly, d: &ZPoly) -> ZPoly {
        if let Some(out) = mul_sub_small(a, b, c, d) {
            return ZPoly::new(out);
        }
        &(a * b) - &(c * d)
    }
}

impl ZPoly {
    /// `a·s + b·t` for integers `s` and `t`: the linear combinations a boundary polynomial is
    /// built of. In `i128` when every input fits an `i64` (each product then fits, and so does
    /// their sum), with one big-integer conversion per coefficient of the result.
    pub fn scale_add(a: &ZPoly, s: &BigInt, b: &ZPoly, t: &BigInt) -> ZPoly {
        use num_traits::ToPrimitive;
        let n = a.coeffs.len().max(b.coeffs.len());
        if let (Some(s), Some(t)) = (s.to_i64(), t.to_i64()) {
            let term = |p: &ZPoly, i: usize, k: i64| -> Option<i128> {
                p.coeffs.get(i).map_or(Some(0), |c| {
                    c.to_i64().map(|c| i128::from(c) * i128::from(k))
                })
            };
            let small: Option<Vec<BigInt>> = (0..n)
                .map(|i| Some(BigInt::from(term(a, i, s)? + term(b, i, t)?)))
                .collect();
            if let Some(out) = small {
                return ZPoly::new(out);
            }
        }
        &a.scale(s) + &b.scale(t)
    }
}

/// [`ZPoly::mul_sub`] in `i128`, or `None` when a coefficient is too large or a sum overflows.
fn mul_sub_small(a: &ZPoly, b: &ZPoly, c: &ZPoly, d: &ZPoly) -> Option<Vec<BigInt>> {
    use num_traits::ToPrimitive;
    let small = |p: &ZPoly| -> Option<Vec<i128>> {
        p.coeffs
            .iter()
            .map(|x| x.to_i64().map(i128::from))
            .collect()
    };
    let (a, b, c, d) = (small(a)?, small(b)?, small(c)?, small(d)?);
    let len = |x: &[i128], y: &[i128]| {
        if x.is_empty() || y.is_empty() {
            0
        } else {
            x.len() + y.len() - 1
        }
    };
    let mut out = vec![0i128; len(&a, &b).max(len(&c, &d))];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] = out[i + j].checked_add(x * y)?;
        }
    }
    for (i, x) in c.iter().enumerate() {
        for (j, y) in d.iter().enumerate() {
            out[i + j] = out[i + j].checked_sub(x * y)?;
        }
    }
    Some(out.into_iter().map(BigInt::from).collect())
}

/// The product of two coefficient lists in checked `i128` arithmetic, when every coefficient
/// fits an `i64` (each product then fits, and only the sums can overflow): the usual case for
/// a slice's curves, whose coefficients have about 53 bits, without a big-integer allocation
/// per term.
fn mul_small(a: &[BigInt], b: &[BigInt]) -> Option<Vec<BigInt>> {
    use num_traits::ToPrimitive;
    let small = |c: &[BigInt]| -> Option<Vec<i128>> {
        c.iter().map(|x| x.to_i64().map(i128::from)).collect()
    };
    let (a, b) = (small(a)?, small(b)?);
    let mut out = vec![0i128; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] = out[i + j].checked_add(x * y)?;
        }
    }
    Some(out.into_iter().map(BigInt::from).collect())
}

impl Zero for ZPoly {
    fn zero() -> Self {
        ZPoly::default()
    }
    fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }
}

impl One for ZPoly {
    fn one() -> Self {
        ZPoly::constant(BigInt::one())
    }
}

impl Add for ZPoly {
    type Output = ZPoly;
    fn add(self, rhs: ZPoly) -> ZPoly {
        &self + &rhs
    }
}

impl Sub for ZPoly {
    type Output = ZPoly;
    fn sub(self, rhs: ZPoly) -> ZPoly {
        &self - &rhs
    }
}

impl Mul for ZPoly {
    type Output = ZPoly;
    fn mul(self, rhs: ZPoly) -> ZPoly {
        &self * &rhs
    }
}

impl Neg for ZPoly {
    type Output = ZPoly;
    fn neg(self) -> ZPoly {
        -&self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn detects_coprime_and_not() {
        let a = ZPoly::from_i64s(&[-2, 0, 1]);
        let b = ZPoly::from_i64s(&[-3, 0, 1]);
        assert!(a.coprime_modular(&b));
        let ab = &a * &b;
        assert!(!ab.coprime_modular(&a));
    }

    #[test]
    fn gcd_and_square_free() {
        // (x − 1)²(x + 2)(2x − 3)
        let p = ZPoly::from_roots(&[q(1, 1), q(1, 1), q(-2, 1), q(3, 2)]);
        let sf = p.square_free_part();
        assert_eq!(sf, ZPoly::from_roots(&[q(1, 1), q(-2, 1), q(3, 2)]));
        let g = p.gcd(&ZPoly::from_roots(&[q(1, 1), q(5, 1)]));
        assert_eq!(g, ZPoly::from_i64s(&[-1, 1]));
        assert!(p.gcd(&ZPoly::from_i64s(&[7, 1])).is_constant());
    }

    #[test]
    fn mul_sub_matches_the_products() {
        let big = ZPoly::new(vec![BigInt::from(1) << 70, BigInt::from(-3)]);
        let near = ZPoly::from_i64s(&[i64::MAX, i64::MIN, 5]);
        let cases = [
            ZPoly::from_i64s(&[1, -2, 3]),
            ZPoly::from_i64s(&[0, 7]),
            ZPoly::default(),
            near.clone(),
            big,
        ];
        for a in &cases {
            for b in &cases {
                for c in &cases {
                    let expected = &(a * b) - &(c * &near);
                    assert_eq!(ZPoly::mul_sub(a, b, c, &near), expected);
                    assert_eq!(ZPoly::mul_sub(a, b, a, b), ZPoly::default());
                }
            }
        }
    }

    #[test]
    fn exact_division() {
        let a = ZPoly::from_i64s(&[1, 2, 3]);
        let b = ZPoly::from_i64s(&[-5, 0, 2]);
        let ab = &a * &b;
        assert_eq!(ab.div_exact(&b), Some(a.clone()));
        assert_eq!(ab.div_exact(&ZPoly::from_i64s(&[1, 1])), None);
    }

    #[test]
    fn homogeneous_evaluation_matches_rational() {
        let p = ZPoly::from_i64s(&[3, -7, 0, 2, -1]);
        for x in [q(0, 1), q(5, 3), q(-7, 2), q(1, 1000)] {
            let den_pow = BigRational::from_integer(x.denom().pow(4));
            assert_eq!(
                BigRational::from_integer(p.eval_homogeneous(&x)),
                p.eval_rational(&x) * den_pow
            );
            assert_eq!(p.sign_at(&x), Sign::from(&p.eval_rational(&x)));
        }
    }

    #[test]
    fn affine_composition() {
        let p = ZPoly::from_roots(&[q(1, 3), q(2, 1)]);
        // p(1/3 + 5/3 x) has roots 0 and 1.
        let c = p.compose_affine(&q(1, 3), &q(5, 3));
        assert_eq!(c.primitive_part(), ZPoly::from_roots(&[q(0, 1), q(1, 1)]));
    }

    #[test]
    fn display() {
        assert_eq!(
            ZPoly::from_i64s(&[1, -1, 0, -3]).to_string(),
            "-3x^3 - x + 1"
        );
        assert_eq!(ZPoly::default().to_string(), "0");
        assert_eq!(ZPoly::from_i64s(&[0, 2]).display_in("t").to_string(), "2t");
    }
}
