//! A boundary polynomial and what it is: one curve of a vertex pair's boundary set, in the
//! palms' tan-half angles. The scene caches these and the slice cuts along them; the set itself
//! is computed in `boundary`, from the scene.

use num_rational::BigRational;
use num_traits::Zero;
use serde::Serialize;

use crate::algebra::{BiPoly, Sign};

use super::cone::ConeEdge;

/// Which boundary a polynomial is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryKind {
    /// Edge `edge1` of cone 1 and edge `edge2` of cone 2 meet on the centre-of-mass vertical.
    CriticalCurve {
        /// Palm 1's edge.
        edge1: ConeEdge,
        /// Palm 2's edge.
        edge2: ConeEdge,
    },
    /// The edge line `edge` of surface `surface`'s cone passes through the other contact point:
    /// a line of constant φ of that surface.
    EdgeThroughOtherContact {
        /// The surface whose cone edge it is (0 or 1).
        surface: usize,
        /// The edge.
        edge: ConeEdge,
    },
    /// Surface `surface`'s contact point lies on the centre-of-mass vertical (constant in the
    /// slice: a θ event).
    ContactOnComVertical {
        /// The surface.
        surface: usize,
    },
    /// Surface `surface` lies flush on the edge towards vertex `neighbour`: its contact vertex
    /// changes (a side of the vertex-pair rectangle).
    ContactChange {
        /// The surface.
        surface: usize,
        /// The neighbouring vertex that becomes the contact.
        neighbour: usize,
    },
}

/// One boundary polynomial `P(t₁, t₂)` (`x = t₁`, `y = t₂`) with its formal degrees, so that it
/// can be evaluated at `t = ∞` (φ = 180°) in homogeneous form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Boundary {
    /// What it is.
    pub kind: BoundaryKind,
    /// The polynomial, integer coefficients.
    pub poly: BiPoly,
    /// Its formal degrees in `t₁` and `t₂`.
    pub degrees: (usize, usize),
}

impl Boundary {
    /// The exact sign at homogeneous tan-half pairs `(c₁, d₁)`, `(c₂, d₂)` (see
    /// [`Angle`](crate::algebra::Angle): `(1, t)` or `(0, 1)` for 180°).
    pub fn sign_at(&self, h1: &[BigRational; 2], h2: &[BigRational; 2]) -> Sign {
        let (dx, dy) = self.degrees;
        let mut total = BigRational::zero();
        for j in 0..=dy {
            let cj = self.poly.coeff_y(j);
            let wy = h2[1].pow(j as i32) * h2[0].pow((dy - j) as i32);
            if wy.is_zero() {
                continue;
            }
            for i in 0..=dx {
                let a = cj.coeff(i);
                if a.is_zero() {
                    continue;
                }
                let wx = h1[1].pow(i as i32) * h1[0].pow((dx - i) as i32);
                total += BigRational::from_integer(a) * wx * &wy;
            }
        }
        Sign::from(&total)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::Sign;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    /// `t₁·t₂ + 2·t₂ − 3`, formal degrees (1, 1).
    fn boundary() -> Boundary {
        Boundary {
            kind: BoundaryKind::ContactOnComVertical { surface: 0 },
            poly: BiPoly::from_terms(&[(1, 1, 1), (0, 1, 2), (0, 0, -3)]),
            degrees: (1, 1),
        }
    }

    #[test]
    fn the_sign_at_180_degrees_is_the_leading_form_in_that_palm() {
        let b = boundary();
        let infinity = [q(0, 1), q(1, 1)];
        // φ₂ = 180°: only the t₂¹ terms are left, t₁ + 2.
        assert_eq!(b.sign_at(&[q(1, 1), q(-3, 1)], &infinity), Sign::Negative);
        assert_eq!(b.sign_at(&[q(1, 1), q(0, 1)], &infinity), Sign::Positive);
        assert_eq!(b.sign_at(&[q(1, 1), q(-2, 1)], &infinity), Sign::Zero);
        // φ₁ = 180°: only the t₁¹ terms, t₂.
        assert_eq!(b.sign_at(&infinity, &[q(1, 1), q(-1, 5)]), Sign::Negative);
        assert_eq!(b.sign_at(&infinity, &[q(1, 1), q(1, 5)]), Sign::Positive);
        // Both: the t₁·t₂ coefficient.
        assert_eq!(b.sign_at(&infinity, &infinity), Sign::Positive);
    }

    #[test]
    fn the_sign_is_the_polynomials_at_finite_angles_and_ignores_a_positive_scale() {
        let b = boundary();
        for (t1, t2) in [(0, 1), (1, 1), (-1, 3), (5, -2), (-7, -1), (3, 1)] {
            let (t1, t2) = (q(t1, 2), q(t2, 3));
            let direct = Sign::from(&(&t1 * &t2 + q(2, 1) * &t2 - q(3, 1)));
            assert_eq!(
                b.sign_at(&[q(1, 1), t1.clone()], &[q(1, 1), t2.clone()]),
                direct
            );
            // (c, c·t) is the same angle for c > 0.
            let (c1, c2) = (q(3, 1), q(2, 7));
            let scaled = b.sign_at(&[c1.clone(), &c1 * &t1], &[c2.clone(), &c2 * &t2]);
            assert_eq!(scaled, direct, "at t = ({t1}, {t2})");
        }
    }
}
