//! Small exact linear algebra: determinants over any [`Scalar`], and Bareiss' fraction-free
//! elimination over integral domains (integers, integer polynomials) for resultants.
//!
//! nalgebra has no exact determinant for big rationals; these few functions are all the
//! mechanics and the decomposition need.

use std::ops::{Add, Mul, Sub};

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Zero};

use super::kernel::{Predicate, Rat, Scalar};
use super::{Sign, ZPoly};

/// What a determinant needs: a commutative ring's operations on owned values. Every
/// [`Scalar`], [`BigInt`], [`ZPoly`] and [`super::BiPoly`] is one.
pub trait Ring: Clone + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {}

impl<T: Clone + Add<Output = T> + Sub<Output = T> + Mul<Output = T>> Ring for T {}

/// `a·d − b·c`.
pub fn det2<S: Ring>(a: &S, b: &S, c: &S, d: &S) -> S {
    a.clone() * d.clone() - b.clone() * c.clone()
}

/// The determinant of a 3×3 matrix given by rows, by cofactor expansion along the first row.
pub fn det3<S: Ring>(m: &[[S; 3]; 3]) -> S {
    let minor = |c0: usize, c1: usize| det2(&m[1][c0], &m[1][c1], &m[2][c0], &m[2][c1]);
    m[0][0].clone() * minor(1, 2) - m[0][1].clone() * minor(0, 2) + m[0][2].clone() * minor(0, 1)
}

/// The orientation of three points: positive when `p, q, r` turn counter-clockwise.
pub struct Orient2d {
    p: [Rat; 2],
    q: [Rat; 2],
    r: [Rat; 2],
}

/// The orientation predicate of `p, q, r` (see [`Orient2d`]).
pub fn orient2d(p: [Rat; 2], q: [Rat; 2], r: [Rat; 2]) -> Orient2d {
    Orient2d { p, q, r }
}

impl Predicate for Orient2d {
    type Output = Sign;
    fn eval<S: Scalar>(&self) -> Option<Sign> {
        let [px, py] = self.p.each_ref().map(S::from_rat);
        let [qx, qy] = self.q.each_ref().map(S::from_rat);
        let [rx, ry] = self.r.each_ref().map(S::from_rat);
        det2(
            &(qx - px.clone()),
            &(qy - py.clone()),
            &(rx - px),
            &(ry - py),
        )
        .sign()
    }
}

/// A commutative ring without zero divisors in which exact division can be carried out: what
/// Bareiss' algorithm needs.
pub trait IntegralDomain: Clone + Zero + One + Sub<Output = Self> + Mul<Output = Self> {
    /// `self / d`, where `d` is known to divide `self`.
    fn div_exact(&self, d: &Self) -> Self;
}

impl IntegralDomain for BigInt {
    fn div_exact(&self, d: &Self) -> Self {
        let (q, r) = self.div_rem(d);
        debug_assert!(r.is_zero(), "Bareiss divisions are exact");
        q
    }
}

impl IntegralDomain for ZPoly {
    fn div_exact(&self, d: &Self) -> Self {
        ZPoly::div_exact(self, d).expect("Bareiss divisions are exact")
    }
}

/// The determinant of a square matrix by Bareiss' fraction-free elimination: every intermediate
/// entry is a minor of the input, so nothing leaves the ring and nothing grows needlessly.
pub fn bareiss_det<R: IntegralDomain>(mut m: Vec<Vec<R>>) -> R {
    let n = m.len();
    let mut sign_flip = false;
    let mut prev = None::<R>;
    for k in 0..n {
        if m[k][k].is_zero() {
            match (k + 1..n).find(|&i| !m[i][k].is_zero()) {
                Some(i) => {
                    m.swap(k, i);
                    sign_flip = !sign_flip;
                }
                None => return R::zero(),
            }
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let v = m[k][k].clone() * m[i][j].clone() - m[i][k].clone() * m[k][j].clone();
                m[i][j] = match &prev {
                    Some(p) => v.div_exact(p),
                    None => v,
                };
            }
        }
        prev = Some(m[k][k].clone());
    }
    let d = match n {
        0 => R::one(),
        _ => m[n - 1][n - 1].clone(),
    };
    if sign_flip {
        R::zero() - d
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::{filter_stats, reset_filter_stats, ExactKernel, F64Kernel, Kernel};
    use num_rational::BigRational;

    #[test]
    fn bareiss_matches_cofactors() {
        let rows = [
            [2i64, -3, 5, 1],
            [0, 4, -1, 7],
            [3, 3, 0, -2],
            [1, -5, 6, 2],
        ];
        let m: Vec<Vec<BigInt>> = rows
            .iter()
            .map(|r| r.iter().map(|&x| BigInt::from(x)).collect())
            .collect();
        let d = bareiss_det(m);
        // Cofactor expansion along the first row, with det3 over rationals.
        let q = |x: i64| BigRational::from_integer(x.into());
        let mut expect = BigRational::zero();
        for c in 0..4 {
            let minor: Vec<[BigRational; 3]> = rows[1..]
                .iter()
                .map(|r| {
                    let v: Vec<_> = (0..4).filter(|&j| j != c).map(|j| q(r[j])).collect();
                    [v[0].clone(), v[1].clone(), v[2].clone()]
                })
                .collect();
            let m3 = [minor[0].clone(), minor[1].clone(), minor[2].clone()];
            let term = q(rows[0][c]) * det3(&m3);
            expect = if c % 2 == 0 {
                expect + term
            } else {
                expect - term
            };
        }
        assert_eq!(BigRational::from_integer(d), expect);
    }

    #[test]
    fn bareiss_pivots_past_a_zero() {
        let m = vec![
            vec![BigInt::from(0), BigInt::from(1)],
            vec![BigInt::from(1), BigInt::from(0)],
        ];
        assert_eq!(bareiss_det(m), BigInt::from(-1));
    }

    fn rat(x: f64) -> Rat {
        Rat::new(BigRational::from_float(x).unwrap())
    }

    // The kernels deciding orient2d: the predicate every kernel test reads.

    /// The classic near-collinear orientation test (after Kettner et al., "Classroom examples
    /// of robustness problems in geometric computations"): points near (0.5, 0.5) against
    /// (12, 12) and (24, 24). The inputs are exact f64 values, so both kernels see the same
    /// numbers; only the arithmetic differs.
    #[test]
    fn f64_kernel_gets_a_near_degenerate_sign_wrong() {
        let ulp = 0.5f64.next_up() - 0.5;
        let q = [rat(12.0), rat(12.0)];
        let r = [rat(24.0), rat(24.0)];
        let mut wrong = None;
        'search: for i in 0..64 {
            for j in 0..64 {
                let p = [rat(0.5 + i as f64 * ulp), rat(0.5 + j as f64 * ulp)];
                let exact = {
                    let [px, py] = p.each_ref().map(|x| x.exact().clone());
                    let [qx, qy] = q.each_ref().map(|x| x.exact().clone());
                    let [rx, ry] = r.each_ref().map(|x| x.exact().clone());
                    Sign::from(&((&qx - &px) * (&ry - &py) - (&qy - &py) * (&rx - &px)))
                };
                let pred = orient2d(p.clone(), q.clone(), r.clone());
                assert_eq!(
                    ExactKernel::decide(&pred),
                    exact,
                    "exact kernel at ({i}, {j})"
                );
                if F64Kernel::decide(&pred) != exact {
                    wrong = Some((i, j, exact, F64Kernel::decide(&pred)));
                    break 'search;
                }
            }
        }
        let (i, j, exact, f) = wrong.expect("the f64 kernel should fail somewhere on this grid");
        println!("p = (0.5 + {i} ulp, 0.5 + {j} ulp): exact {exact:?}, f64 {f:?}");
        assert_ne!(exact, f);
    }

    #[test]
    fn an_underflowing_product_gets_its_exact_sign() {
        // A product that underflows in f64 is not zero.
        let tiny = rat(1e-170);
        let zero = Rat::from_i64(0);
        let p = orient2d(
            [zero.clone(), zero.clone()],
            [tiny.clone(), zero.clone()],
            [zero.clone(), tiny.clone()],
        );
        assert_eq!(ExactKernel::decide(&p), Sign::Positive);
        // Inexact subnormal inputs are covered in `bounded`'s own tests.
    }

    #[test]
    fn counters_count() {
        reset_filter_stats();
        let p = orient2d(
            [Rat::from_i64(0), Rat::from_i64(0)],
            [Rat::from_i64(1), Rat::from_i64(0)],
            [Rat::from_i64(0), Rat::from_i64(1)],
        );
        assert_eq!(ExactKernel::decide(&p), Sign::Positive);
        assert_eq!(filter_stats().filtered, 1);
        let third = Rat::new(BigRational::new(1.into(), 3.into()));
        let collinear = orient2d(
            [Rat::from_i64(0), Rat::from_i64(0)],
            [third.clone(), third],
            [Rat::from_i64(1), Rat::from_i64(1)],
        );
        assert_eq!(ExactKernel::decide(&collinear), Sign::Zero);
        assert_eq!(filter_stats().exact, 1);
    }
}
