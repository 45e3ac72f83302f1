//! Bivariate integer polynomials: the critical curves of a slice live in (t₁, t₂) as such
//! polynomials, biquadratic at most (docs/MECHANICS.md §5).

use std::fmt;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};

use super::linalg::bareiss_det;
use super::{Algebraic, Sign, ZPoly};

/// A polynomial `Σⱼ cⱼ(x)·yʲ` with integer coefficients, stored as its coefficients in `y`, each
/// a [`ZPoly`] in `x`, low degree first with no trailing zeros.
///
/// ```
/// use twopalm::algebra::{BiPoly, ZPoly};
/// // y − x and y² − 2: the resultant in y is x² − 2.
/// let p = BiPoly::from_terms(&[(0, 1, 1), (1, 0, -1)]);
/// let q = BiPoly::from_terms(&[(0, 2, 1), (0, 0, -2)]);
/// assert_eq!(p.resultant_y(&q), ZPoly::from_i64s(&[-2, 0, 1]));
/// ```
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct BiPoly {
    by_y: Vec<ZPoly>,
}

impl BiPoly {
    /// The polynomial with these coefficients in `y` (each a polynomial in `x`), low degree first.
    pub fn new(mut by_y: Vec<ZPoly>) -> Self {
        while by_y.last().is_some_and(ZPoly::is_zero) {
            by_y.pop();
        }
        BiPoly { by_y }
    }

    /// The sum of the terms `c·xⁱ·yʲ` given as `(i, j, c)`.
    pub fn from_terms(terms: &[(usize, usize, i64)]) -> Self {
        let dy = terms.iter().map(|t| t.1).max().map_or(0, |d| d + 1);
        let mut rows: Vec<Vec<BigInt>> = vec![Vec::new(); dy];
        for &(i, j, c) in terms {
            if rows[j].len() <= i {
                rows[j].resize(i + 1, BigInt::zero());
            }
            rows[j][i] += c;
        }
        Self::new(rows.into_iter().map(ZPoly::new).collect())
    }

    /// The polynomial `p(x)`, constant in `y`.
    pub fn from_x(p: ZPoly) -> Self {
        Self::new(vec![p])
    }

    /// The polynomial `p(y)`, constant in `x`.
    pub fn from_y(p: &ZPoly) -> Self {
        Self::new(
            p.coeffs()
                .iter()
                .map(|c| ZPoly::constant(c.clone()))
                .collect(),
        )
    }

    /// The product `p(x)·q(y)`.
    pub fn outer(p: &ZPoly, q: &ZPoly) -> Self {
        Self::new(q.coeffs().iter().map(|c| p.scale(c)).collect())
    }

    /// The constant `c`.
    pub fn constant(c: BigInt) -> Self {
        Self::from_x(ZPoly::constant(c))
    }

    /// Whether the polynomial involves `x` only (a vertical line family in the (x, y) plane).
    pub fn is_in_x_only(&self) -> bool {
        self.by_y.len() <= 1
    }

    /// Whether the polynomial involves `y` only.
    pub fn is_in_y_only(&self) -> bool {
        self.by_y.iter().all(|c| c.degree().unwrap_or(0) == 0)
    }

    /// The coefficient of `yʲ`, a polynomial in `x`.
    pub fn coeff_y(&self, j: usize) -> ZPoly {
        self.by_y.get(j).cloned().unwrap_or_default()
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.by_y.is_empty()
    }

    /// Degree in `y`, or `None` for the zero polynomial.
    pub fn degree_y(&self) -> Option<usize> {
        self.by_y.len().checked_sub(1)
    }

    /// Degree in `x`, or `None` for the zero polynomial.
    pub fn degree_x(&self) -> Option<usize> {
        self.by_y.iter().filter_map(ZPoly::degree).max()
    }

    /// The same polynomial with `x` and `y` exchanged.
    pub fn swap(&self) -> BiPoly {
        let dx = self.degree_x().map_or(0, |d| d + 1);
        let rows: Vec<ZPoly> = (0..dx)
            .map(|i| ZPoly::new(self.by_y.iter().map(|c| c.coeff(i)).collect()))
            .collect();
        BiPoly::new(rows)
    }

    /// `∂/∂y`.
    pub fn derivative_y(&self) -> BiPoly {
        BiPoly::new(
            self.by_y
                .iter()
                .enumerate()
                .skip(1)
                .map(|(j, c)| c.scale(&BigInt::from(j)))
                .collect(),
        )
    }

    /// The polynomial in `y` obtained at the rational `x = r`: a positive multiple of `P(r, y)`,
    /// with integer coefficients (not made primitive, which costs more than it saves).
    pub fn eval_x(&self, r: &BigRational) -> ZPoly {
        // Each coefficient, homogenised to the common degree dx, is an integer multiple of
        // its exact value by den^dx > 0; the weights of its terms are shared by all of them.
        let w = homogeneous_weights(r, self.degree_x().unwrap_or(0));
        ZPoly::new(self.by_y.iter().map(|c| weighted(c.coeffs(), &w)).collect())
    }

    /// The polynomial in `x` obtained at the rational `y = r`, as [`BiPoly::eval_x`]: a
    /// positive multiple of `P(x, r)` by den^dy.
    pub fn eval_y(&self, r: &BigRational) -> ZPoly {
        let w = homogeneous_weights(r, self.by_y.len().saturating_sub(1));
        let dx = self.degree_x().map_or(0, |d| d + 1);
        ZPoly::new(
            (0..dx)
                .map(|i| {
                    let mut acc = BigInt::zero();
                    for (c, w) in self.by_y.iter().zip(&w) {
                        if let Some(a) = c.coeffs().get(i) {
                            acc += a * w;
                        }
                    }
                    acc
                })
                .collect(),
        )
    }

    /// The exact sign of `P(x, y)` at an algebraic `x` and a rational `y`.
    pub fn sign_at(&self, x: &Algebraic, y: &BigRational) -> Sign {
        // P(x, p/q)·q^dy, an integer polynomial in x with the sign of P(x, y).
        let mut acc = ZPoly::default();
        let mut den_pow = BigInt::one();
        for c in self.by_y.iter().rev() {
            acc = &acc.scale(y.numer()) + &c.scale(&den_pow);
            den_pow *= y.denom();
        }
        x.sign_of(&acc)
    }

    /// The exact sign at a rational point.
    pub fn sign_at_rational(&self, x: &BigRational, y: &BigRational) -> Sign {
        self.sign_at(&Algebraic::from_rational(x.clone()), y)
    }

    /// The resultant with respect to `y`, a polynomial in `x` that vanishes wherever the two
    /// curves meet (or both leading coefficients vanish).
    pub fn resultant_y(&self, other: &BiPoly) -> ZPoly {
        let (Some(m), Some(n)) = (self.degree_y(), other.degree_y()) else {
            return ZPoly::default();
        };
        self.resultant_y_formal(other, m, n)
    }

    /// The resultant in `y` of the two polynomials read as binary forms of formal degrees `m` and
    /// `n` (at least their degrees in `y`): it also vanishes where both have a root at `y = ∞`,
    /// that is where both formal leading coefficients vanish. This is the resultant the
    /// tan-half-angle circle needs, where `y = ∞` is the angle 180°.
    pub fn resultant_y_formal(&self, other: &BiPoly, m: usize, n: usize) -> ZPoly {
        if m == 0 && n == 0 {
            return ZPoly::one();
        }
        if m == 2 && n == 2 {
            // The 4×4 Sylvester determinant of two quadratics, written out.
            let (a0, a1, a2) = (self.coeff_y(0), self.coeff_y(1), self.coeff_y(2));
            let (b0, b1, b2) = (other.coeff_y(0), other.coeff_y(1), other.coeff_y(2));
            let d20 = ZPoly::mul_sub(&a2, &b0, &a0, &b2);
            let d21 = ZPoly::mul_sub(&a2, &b1, &a1, &b2);
            let d10 = ZPoly::mul_sub(&a1, &b0, &a0, &b1);
            return ZPoly::mul_sub(&d20, &d20, &d21, &d10);
        }
        let size = m + n;
        let mut rows = vec![vec![ZPoly::default(); size]; size];
        // n shifted rows of self's coefficients, then m of other's, highest power first.
        for (r, row) in rows.iter_mut().enumerate().take(n) {
            for j in 0..=m {
                row[r + j] = self.coeff_y(m - j);
            }
        }
        for (r, row) in rows.iter_mut().skip(n).enumerate() {
            for j in 0..=n {
                row[r + j] = other.coeff_y(n - j);
            }
        }
        bareiss_det(rows)
    }

    /// The gcd of the coefficients in `y`: a polynomial in `x` whose real roots are vertical
    /// lines contained in the curve.
    pub fn content_x(&self) -> ZPoly {
        // gcd tries a modular coprimality test first, which settles the usual case.
        let mut nonzero = self.by_y.iter().filter(|c| !c.is_zero());
        let Some(first) = nonzero.next() else {
            return ZPoly::default();
        };
        let mut g = first.clone();
        for c in nonzero {
            g = g.gcd(c);
            if g.is_constant() {
                break;
            }
        }
        g.primitive_part()
    }

    /// Divides every coefficient in `y` by the polynomial `d(x)`, which must divide them all.
    pub fn div_x(&self, d: &ZPoly) -> Option<BiPoly> {
        self.by_y
            .iter()
            .map(|c| c.div_exact(d))
            .collect::<Option<Vec<_>>>()
            .map(BiPoly::new)
    }

    /// The polynomial on a line where one variable is fixed and the other (`free`: 0 for `x`,
    /// 1 for `y`) moves, with its formal degree in the moving one. The fixed value is a
    /// rational tan-half, or `None` for ∞ (the angle 180°), where the formal degrees
    /// `degrees = (dx, dy)` pick the coefficient that survives. One palm turning while the
    /// other stays is such a line.
    ///
    /// ```
    /// # use twopalm::algebra::{BiPoly, ZPoly};
    /// # use num_rational::BigRational;
    /// // P = x·y + 1, formal degrees (1, 1). On y = 2: 2x + 1. On y = ∞: x.
    /// let p = BiPoly::new(vec![ZPoly::from_i64s(&[1]), ZPoly::from_i64s(&[0, 1])]);
    /// let two = BigRational::from_integer(2.into());
    /// assert_eq!(p.on_line((1, 1), 0, Some(&two)), (ZPoly::from_i64s(&[1, 2]), 1));
    /// assert_eq!(p.on_line((1, 1), 0, None), (ZPoly::from_i64s(&[0, 1]), 1));
    /// ```
    pub fn on_line(
        &self,
        (dx, dy): (usize, usize),
        free: usize,
        fixed: Option<&BigRational>,
    ) -> (ZPoly, usize) {
        match (free, fixed) {
            (0, Some(r)) => (self.eval_y(r), dx),
            (0, None) => (self.coeff_y(dy), dx),
            (_, Some(r)) => (self.eval_x(r), dy),
            (_, None) => (self.at_x_infinity(dx), dy),
        }
    }

    /// [`BiPoly::on_line`] on a line where the fixed coordinate is the algebraic number
    /// `fixed`, a root of its defining polynomial `q` of degree k: the resultant in the fixed
    /// variable of `P` and `q`, an integer polynomial in the free one of formal degree k times
    /// the free degree. It vanishes wherever `P` does on the line, and where it does on the
    /// lines of `fixed`'s conjugates too: extra roots, never a missing one. (For a rational
    /// `fixed`, [`BiPoly::on_line`] gives `P`'s own restriction.)
    ///
    /// ```
    /// use twopalm::algebra::{Algebraic, BiPoly, ZPoly};
    /// // P = x − y on y = √2: the resultant is x² − 2, whose roots are ±√2.
    /// let p = BiPoly::new(vec![ZPoly::from_i64s(&[0, 1]), ZPoly::from_i64s(&[-1])]);
    /// let sqrt2 = Algebraic::real_roots(&ZPoly::from_i64s(&[-2, 0, 1]))[1].clone();
    /// let (r, formal) = p.on_algebraic_line((1, 1), 0, &sqrt2).unwrap();
    /// assert_eq!((r.degree(), formal), (Some(2), 2));
    /// assert!(sqrt2.sign_of(&r).is_zero());
    /// ```
    pub fn on_algebraic_line(
        &self,
        (dx, dy): (usize, usize),
        free: usize,
        fixed: &Algebraic,
    ) -> Option<(ZPoly, usize)> {
        let q = fixed.poly()?;
        let k = q.degree()?;
        let q = BiPoly::from_y(q);
        Some(if free == 0 {
            (self.resultant_y(&q), dx * k)
        } else {
            (self.swap().resultant_y(&q), dy * k)
        })
    }

    /// The polynomial in `y` at `x = ∞` for formal degree `dx` in `x`: the coefficient of
    /// `x^dx` in each coefficient in `y`.
    pub fn at_x_infinity(&self, dx: usize) -> ZPoly {
        ZPoly::new(self.by_y.iter().map(|c| c.coeff(dx)).collect())
    }

    /// The discriminant-like polynomial `Res_y(P, ∂P/∂y)` in `x`: it vanishes where a branch of
    /// the curve is vertical in `y` or two branches meet. (It is the discriminant times the
    /// leading coefficient, which has the same roots plus those where the degree drops.)
    pub fn discriminant_y(&self) -> ZPoly {
        self.resultant_y(&self.derivative_y())
    }
}

/// `numⁱ·den^(d−i)` for `i = 0, …, d`, where `r = num/den`: a polynomial of degree at most `d`
/// takes the value `P(r)·den^d` as the sum of its coefficients times these.
fn homogeneous_weights(r: &BigRational, d: usize) -> Vec<BigInt> {
    let mut den_pows = vec![BigInt::one()];
    for k in 0..d {
        let next = &den_pows[k] * r.denom();
        den_pows.push(next);
    }
    let mut num_pow = BigInt::one();
    let mut w = Vec::with_capacity(d + 1);
    for i in 0..=d {
        w.push(&num_pow * &den_pows[d - i]);
        if i < d {
            num_pow *= r.numer();
        }
    }
    w
}

/// `Σ cᵢ·wᵢ`.
fn weighted(c: &[BigInt], w: &[BigInt]) -> BigInt {
    let mut acc = BigInt::zero();
    for (c, w) in c.iter().zip(w) {
        acc += c * w;
    }
    acc
}

/// `a ± b`, coefficient by coefficient in `y`, reusing `a`'s storage.
fn add_or_sub(a: BiPoly, b: BiPoly, subtract: bool) -> BiPoly {
    let mut out = a.by_y;
    if out.len() < b.by_y.len() {
        out.resize(b.by_y.len(), ZPoly::default());
    }
    for (x, y) in out.iter_mut().zip(&b.by_y) {
        *x = if subtract { &*x - y } else { &*x + y };
    }
    BiPoly::new(out)
}

impl std::ops::Add for BiPoly {
    type Output = BiPoly;
    fn add(self, rhs: BiPoly) -> BiPoly {
        add_or_sub(self, rhs, false)
    }
}

impl std::ops::Sub for BiPoly {
    type Output = BiPoly;
    fn sub(self, rhs: BiPoly) -> BiPoly {
        add_or_sub(self, rhs, true)
    }
}

impl std::ops::Neg for BiPoly {
    type Output = BiPoly;
    fn neg(self) -> BiPoly {
        BiPoly::new(self.by_y.iter().map(|c| -c).collect())
    }
}

impl std::ops::Mul for BiPoly {
    type Output = BiPoly;
    fn mul(self, rhs: BiPoly) -> BiPoly {
        if self.is_zero() || rhs.is_zero() {
            return BiPoly::default();
        }
        let mut out = vec![ZPoly::default(); self.by_y.len() + rhs.by_y.len() - 1];
        for (i, a) in self.by_y.iter().enumerate() {
            for (j, b) in rhs.by_y.iter().enumerate() {
                out[i + j] = &out[i + j] + &(a * b);
            }
        }
        BiPoly::new(out)
    }
}

impl fmt::Display for BiPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        let mut first = true;
        for (j, c) in self.by_y.iter().enumerate().rev() {
            if c.is_zero() {
                continue;
            }
            if !first {
                write!(f, " + ")?;
            }
            first = false;
            match j {
                0 => write!(f, "({c})")?,
                1 => write!(f, "({c})·y")?,
                _ => write!(f, "({c})·y^{j}")?,
            }
        }
        Ok(())
    }
}

impl fmt::Debug for BiPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "BiPoly({self})")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn evaluation_in_either_variable() {
        // P = x²y − 3xy² + 2
        let p = BiPoly::from_terms(&[(2, 1, 1), (1, 2, -3), (0, 0, 2)]);
        let at_x = p.eval_x(&q(1, 2)); // y/4 − 3y²/2 + 2, times 4
        assert_eq!(at_x, ZPoly::from_i64s(&[8, 1, -6]));
        for (x, y) in [(q(1, 2), q(3, 1)), (q(-2, 3), q(5, 7)), (q(0, 1), q(1, 1))] {
            let exact = &x * &x * &y - BigRational::from_integer(3.into()) * &x * &y * &y
                + BigRational::from_integer(2.into());
            assert_eq!(p.sign_at_rational(&x, &y), Sign::from(&exact));
            assert_eq!(p.eval_y(&y).sign_at(&x), Sign::from(&exact));
        }
    }

    #[test]
    fn evaluations_are_the_homogenised_values() {
        // Both are P at the rational times the denominator to the degree in that variable:
        // checked against Horner on each coefficient (eval_x) and through the swap (eval_y).
        let p = BiPoly::from_terms(&[(3, 1, 5), (1, 2, -3), (0, 0, 2), (2, 0, -7), (0, 3, 1)]);
        for r in [q(1, 2), q(-7, 3), q(0, 1), q(123_456_789, 987_654_321)] {
            let dx = p.degree_x().unwrap();
            let horner = p.by_y.iter().map(|c| {
                let pad = dx - c.degree().unwrap_or(0);
                c.eval_homogeneous(&r) * num_traits::pow(r.denom().clone(), pad)
            });
            assert_eq!(p.eval_x(&r), ZPoly::new(horner.collect()));
            assert_eq!(p.eval_y(&r), p.swap().eval_x(&r));
        }
        assert!(BiPoly::new(vec![]).eval_y(&q(1, 2)).is_zero());
    }

    #[test]
    fn resultant_and_discriminant() {
        // Circle x² + y² − 1 against the line y − x: meet where 2x² − 1 = 0.
        let circle = BiPoly::from_terms(&[(2, 0, 1), (0, 2, 1), (0, 0, -1)]);
        let line = BiPoly::from_terms(&[(0, 1, 1), (1, 0, -1)]);
        let r = circle.resultant_y(&line);
        assert_eq!(r.primitive_part(), ZPoly::from_i64s(&[-1, 0, 2]));
        // The circle is vertical in y at x = ±1.
        let d = circle.discriminant_y().primitive_part();
        assert_eq!(d, ZPoly::from_i64s(&[1, 0, -1]).primitive_part());
    }

    #[test]
    fn quadratic_resultant_matches_sylvester() {
        let p = BiPoly::from_terms(&[(2, 2, 3), (0, 2, 1), (1, 1, -2), (0, 0, 5), (2, 0, -1)]);
        let q = BiPoly::from_terms(&[(1, 2, 1), (0, 1, 7), (1, 0, -3), (2, 1, 2), (0, 2, 4)]);
        let fast = p.resultant_y_formal(&q, 2, 2);
        // The general Bareiss path, through formal degrees 3 and 2 with x·p (a zero-free factor
        // changes nothing but a power of x): compare values at a few points instead.
        let slow = {
            let size = 4;
            let mut rows = vec![vec![ZPoly::default(); size]; size];
            for r in 0..2 {
                for j in 0..=2 {
                    rows[r][r + j] = p.coeff_y(2 - j);
                    rows[2 + r][r + j] = q.coeff_y(2 - j);
                }
            }
            crate::algebra::linalg::bareiss_det(rows)
        };
        assert_eq!(fast, slow);
    }

    #[test]
    fn content_and_infinity() {
        // (x − 1)(y² + x y) has the vertical line x = 1.
        let p = BiPoly::from_terms(&[(1, 2, 1), (0, 2, -1), (2, 1, 1), (1, 1, -1)]);
        assert_eq!(p.content_x(), ZPoly::from_i64s(&[-1, 1]));
        let pp = p.div_x(&p.content_x()).unwrap();
        assert_eq!(pp, BiPoly::from_terms(&[(0, 2, 1), (1, 1, 1)]));
        // At x = ∞ with formal degree 1: only x·y survives.
        assert_eq!(pp.at_x_infinity(1), ZPoly::from_i64s(&[0, 1]));
    }

    #[test]
    fn swap_twice_is_identity() {
        let p = BiPoly::from_terms(&[(2, 1, 1), (1, 2, -3), (0, 0, 2), (3, 0, 5)]);
        assert_eq!(p.swap().swap(), p);
        assert_eq!(p.swap().degree_y(), p.degree_x());
    }

    #[test]
    fn sign_at_an_algebraic_point() {
        // y − x² at x = √2, y = 2 is exactly zero; at y = 3 it is positive.
        let p = BiPoly::from_terms(&[(0, 1, 1), (2, 0, -1)]);
        let sqrt2 = Algebraic::real_roots(&ZPoly::from_i64s(&[-2, 0, 1]))[1].clone();
        assert_eq!(p.sign_at(&sqrt2, &q(2, 1)), Sign::Zero);
        assert_eq!(p.sign_at(&sqrt2, &q(3, 1)), Sign::Positive);
    }
}
