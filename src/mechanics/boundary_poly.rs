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
