//! The boundary set: for a vertex pair at a fixed part orientation, the polynomials in
//! `(t₁, t₂) = (tan(φ₁/2), tan(φ₂/2))` whose zero sets are the only places the static label can
//! change (docs/MECHANICS.md §5).
//!
//! With palm 1 on vertex a and palm 2 on vertex b, the static label is a Boolean function of the
//! signs of the 3×3 determinants among the weight wrench `g` and the four edge wrenches
//! `w₁∓, w₂∓`. Up to factors without real zeros these are:
//!
//! - four **critical curves** `det(g, w₁^σ, w₂^τ)`: edge σ of cone 1 and edge τ of cone 2 meet on
//!   the centre-of-mass vertical (the paper's section 6.1 curve);
//! - four **axis-parallel lines**: an edge line of one cone passes through the other contact
//!   point (`det(w₁⁻, w₁⁺, w₂^τ)` depends on t₂ alone, and symmetrically);
//! - two constants, `det(g, wᵢ⁻, wᵢ⁺) ∝ pᵢₓ`: a contact on the centre-of-mass vertical, a θ event;
//! - the rectangle's sides, where a palm's contact vertex changes.

use std::sync::Arc;

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::One;

use crate::algebra::linalg::det3;
use crate::algebra::{integer_difference, lcm, Angle, BiPoly, ZPoly};

use super::boundary_poly::{Boundary, BoundaryKind};
use super::cone::ConeEdge;
use super::scene::Scene;

/// Integer polynomials in one tan-half `t` for the direction and tangent of a surface:
/// `n ∝ (1 − t², 2t)` and `t̂ ∝ (−2t, 1 − t²)`.
pub(super) fn normal_tangent() -> ([ZPoly; 2], [ZPoly; 2]) {
    let n = [ZPoly::from_i64s(&[1, 0, -1]), ZPoly::from_i64s(&[0, 2])];
    let t = [ZPoly::from_i64s(&[0, -2]), ZPoly::from_i64s(&[1, 0, -1])];
    (n, t)
}

fn lift(p: &ZPoly, in_x: bool) -> BiPoly {
    if in_x {
        BiPoly::from_x(p.clone())
    } else {
        BiPoly::from_y(p)
    }
}

fn constant(c: &BigInt) -> BiPoly {
    BiPoly::constant(c.clone())
}

impl Boundary {
    /// Whether the polynomial vanishes at the scene's palm angles, exactly. When both palm
    /// angles have irrational tan-halves (both flush on edges of irrational length, which
    /// makes no vertex pair) it is not decided, and reported as not vanishing.
    pub fn vanishes_at(&self, scene: &Scene) -> bool {
        let (dx, dy) = self.degrees;
        let [a1, a2] = [0, 1].map(|i| &scene.surfaces()[i].phi);
        // P with one tan-half substituted (in homogeneous form at 180°), as a polynomial in
        // the other: its sign there is then one exact univariate sign.
        let substituted = |p: &BiPoly, a: &Angle, formal: usize| {
            a.projective_rational_tan_half()
                .map(|t| t.map_or_else(|| p.at_x_infinity(formal), |t| p.eval_x(t)))
        };
        if let Some(q) = substituted(&self.poly, a1, dx) {
            return a2.sign_of(&q, dy).is_zero();
        }
        if let Some(q) = substituted(&self.poly.swap(), a2, dy) {
            return a1.sign_of(&q, dx).is_zero();
        }
        false
    }
}

impl Scene {
    /// [`Scene::boundary_set`], computed once per vertex pair and shared by the scene's copies
    /// (those made with [`Scene::with_phis`]).
    pub fn boundary_set_shared(&self, a: usize, b: usize) -> Arc<Vec<Boundary>> {
        if let Some(hit) = self
            .boundaries
            .lock()
            .ok()
            .and_then(|m| m.get(&(a, b)).cloned())
        {
            return hit;
        }
        let set = Arc::new(self.boundary_set(a, b));
        if let Ok(mut m) = self.boundaries.lock() {
            m.insert((a, b), Arc::clone(&set));
        }
        set
    }

    /// The boundary set of the vertex pair `(a, b)` (surface 1 on vertex `a`, surface 2 on `b`)
    /// at this scene's θ and friction: see the module documentation.
    pub fn boundary_set(&self, a: usize, b: usize) -> Vec<Boundary> {
        let n_vertices = self.part().len();
        let rot = |j: usize| self.world_offset(j);
        // Scale both contact points by one positive integer so the wrenches have integer
        // coefficients: a uniform scaling of the torque axis cannot change a cone test.
        let pts = [rot(a), rot(b)];
        let den = pts
            .iter()
            .flatten()
            .fold(BigInt::one(), |l, c| lcm(&l, c.denom()));
        // den is a multiple of every denominator: the products are integers, with no gcd.
        let int = |x: &BigRational| x.numer() * (&den / x.denom());
        let p: Vec<[BigInt; 2]> = pts.iter().map(|q| [int(&q[0]), int(&q[1])]).collect();
        let (n, t) = normal_tangent();
        // q·e∓ = q·n ∓ m·t̂ for μ = m/q.
        let edge = |surface: usize, e: ConeEdge| -> [BiPoly; 2] {
            let mu = &self.surfaces()[surface].mu;
            let (m, q) = (mu.numer().clone(), mu.denom().clone());
            let m = if e == ConeEdge::Minus { -m } else { m };
            let in_x = surface == 0;
            [0, 1].map(|k| lift(&(&n[k].scale(&q) + &t[k].scale(&m)), in_x))
        };
        let wrench = |surface: usize, e: ConeEdge| -> [BiPoly; 3] {
            let [dx, dy] = edge(surface, e);
            let [px, py] = &p[surface];
            let torque = constant(px) * dy.clone() - constant(py) * dx.clone();
            [dx, dy, torque]
        };
        let g = [
            BiPoly::default(),
            BiPoly::constant(BigInt::one()),
            BiPoly::default(),
        ];
        // The edge directions as polynomials in one tan-half each.
        let dir = |surface: usize, e: ConeEdge| -> [ZPoly; 2] {
            let mu = &self.surfaces()[surface].mu;
            let (m, q) = (mu.numer().clone(), mu.denom().clone());
            let m = if e == ConeEdge::Minus { -m } else { m };
            [0, 1].map(|k| ZPoly::scale_add(&n[k], &q, &t[k], &m))
        };
        let mut out = Vec::new();
        for e1 in ConeEdge::BOTH {
            let [d1x, d1y] = dir(0, e1);
            // det(g, w₁, w₂) = −(d₁ₓ·p₂ₓ·d₂ᵧ + (d₁ₓ·(p₁ᵧ − p₂ᵧ) − d₁ᵧ·p₁ₓ)·d₂ₓ): a sum of two
            // products of a polynomial in t₁ and one in t₂.
            let a = d1x.scale(&p[1][0]);
            let b = ZPoly::scale_add(&d1x, &(&p[0][1] - &p[1][1]), &d1y, &-&p[0][0]);
            for e2 in ConeEdge::BOTH {
                let [d2x, d2y] = dir(1, e2);
                // The coefficient of t₂ʲ is −(a·d₂ᵧ[j] + b·d₂ₓ[j]).
                let poly = BiPoly::new(
                    (0..d2x.coeffs().len().max(d2y.coeffs().len()))
                        .map(|j| ZPoly::scale_add(&a, &-d2y.coeff(j), &b, &-d2x.coeff(j)))
                        .collect(),
                );
                debug_assert_eq!(poly, det3(&[g.clone(), wrench(0, e1), wrench(1, e2)]));
                out.push(Boundary {
                    kind: BoundaryKind::CriticalCurve {
                        edge1: e1,
                        edge2: e2,
                    },
                    poly,
                    degrees: (2, 2),
                });
            }
        }
        for surface in 0..2 {
            let other = 1 - surface;
            for e in ConeEdge::BOTH {
                // The edge line through this contact passes through the other contact point.
                let [dx, dy] = dir(surface, e);
                let off = [&p[other][0] - &p[surface][0], &p[other][1] - &p[surface][1]];
                let poly = lift(
                    &ZPoly::scale_add(&dx, &off[1], &dy, &-&off[0]),
                    surface == 0,
                );
                out.push(Boundary {
                    kind: BoundaryKind::EdgeThroughOtherContact { surface, edge: e },
                    poly,
                    degrees: if surface == 0 { (2, 0) } else { (0, 2) },
                });
            }
            out.push(Boundary {
                kind: BoundaryKind::ContactOnComVertical { surface },
                poly: constant(&p[surface][0]),
                degrees: (0, 0),
            });
            let v = if surface == 0 { a } else { b };
            for nb in [(v + n_vertices - 1) % n_vertices, (v + 1) % n_vertices] {
                // n·(p_v − p_nb) with n = (1 − t², 2t), over a positive denominator (its sign
                // says which vertex is lower against the palm).
                let [dx, dy] = integer_difference(&pts[surface], &self.world_offset(nb));
                let poly = lift(
                    &ZPoly::new(vec![dx.clone(), BigInt::from(2) * dy, -dx]),
                    surface == 0,
                );
                out.push(Boundary {
                    kind: BoundaryKind::ContactChange {
                        surface,
                        neighbour: nb,
                    },
                    poly,
                    degrees: if surface == 0 { (2, 0) } else { (0, 2) },
                });
            }
        }
        out
    }
}

/// The same boundaries as polynomials in `s = tan(θ/2)`, at the scene's fixed palm angles: what
/// certifies a rotation of the part. Each has formal degree 2 in `s` (contact points move as
/// `(1 + s²)·R(θ)·v`, quadratic in `s`; directions are fixed).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ThetaBoundary {
    /// What it is.
    pub kind: BoundaryKind,
    /// The polynomial in `s`, formal degree 2.
    pub poly: ZPoly,
}

impl Scene {
    /// The boundary set of the vertex pair `(a, b)` as polynomials in `s = tan(θ/2)` with both
    /// palm angles fixed at the scene's (rational) values: where, as the part rotates, the static
    /// label can change or a contact can move to a neighbouring vertex.
    pub fn boundary_set_in_theta(&self, a: usize, b: usize) -> Option<Vec<ThetaBoundary>> {
        let part = self.part();
        let n_vertices = part.len();
        // Vertex positions as polynomials in s, over one common positive denominator.
        let den = part
            .vertices()
            .iter()
            .flatten()
            .fold(BigInt::one(), |l, c| l.lcm(c.denom()));
        // den is a multiple of every denominator: the products are integers, with no gcd.
        let int = |x: &BigRational| x.numer() * (&den / x.denom());
        let at = |j: usize| -> [ZPoly; 2] {
            let v = part.vertex(j);
            let (x, y) = (int(&v[0]), int(&v[1]));
            // (1 − s²)·v + 2s·(−v_y, v_x)
            [
                ZPoly::new(vec![x.clone(), -BigInt::from(2) * &y, -x.clone()]),
                ZPoly::new(vec![y.clone(), BigInt::from(2) * &x, -y]),
            ]
        };
        // Fixed directions, as integer vectors: each palm's normal and its friction cone's
        // edges, positive multiples of the exact ones (only the signs of the polynomials below
        // matter, and each is linear in every direction it uses): φ's rational direction
        // (`Angle::direction`; for a tan-half p/q, a multiple of (q² − p², 2pq)) times the
        // least common denominator. In integers, with no gcd: the rational form reduced every
        // product.
        let dirs = |i: usize| -> Option<([BigInt; 2], [[BigInt; 2]; 2])> {
            let s = &self.surfaces()[i];
            let (x, y) = s.phi.direction()?;
            let den = lcm(x.denom(), y.denom());
            let n = [&x, &y].map(|v| v.numer() * (&den / v.denom()));
            let t = [-&n[1], n[0].clone()];
            // μ = m/k with k > 0: k·n ± m·t, a positive multiple of n ± μ·t.
            let (m, k) = (s.mu.numer(), s.mu.denom());
            let kn = [k * &n[0], k * &n[1]];
            let e = [-m, m.clone()].map(|m| [&kn[0] + &m * &t[0], &kn[1] + &m * &t[1]]);
            Some((n, e))
        };
        let (n1, e1) = dirs(0)?;
        let (n2, e2) = dirs(1)?;
        let (p1, p2) = (at(a), at(b));
        let lin = |d: &[BigInt; 2], p: &[ZPoly; 2]| &p[0].scale(&d[0]) + &p[1].scale(&d[1]);
        let cross = |d: &[BigInt; 2], p: &[ZPoly; 2]| &p[1].scale(&d[0]) - &p[0].scale(&d[1]);
        let diff = |p: &[ZPoly; 2], q: &[ZPoly; 2]| [&p[0] - &q[0], &p[1] - &q[1]];
        let mut out = Vec::new();
        for (i1, edge1) in ConeEdge::BOTH.into_iter().enumerate() {
            for (i2, edge2) in ConeEdge::BOTH.into_iter().enumerate() {
                let (d1, d2) = (&e1[i1], &e2[i2]);
                // −(d₁ₓ·p₂ₓ·d₂ᵧ + (d₁ₓ·(p₁ᵧ − p₂ᵧ) − d₁ᵧ·p₁ₓ)·d₂ₓ), as in the slice form.
                let poly = -&(&p2[0].scale(&(&d1[0] * &d2[1]))
                    + &(&(&p1[1] - &p2[1]).scale(&(&d1[0] * &d2[0]))
                        - &p1[0].scale(&(&d1[1] * &d2[0]))));
                out.push(ThetaBoundary {
                    kind: BoundaryKind::CriticalCurve { edge1, edge2 },
                    poly,
                });
            }
        }
        // Per surface, in the order of the slice form: its edge lines through the other contact,
        // its contact on the vertical, its contact changes.
        for (surface, (e, n, v, p, q)) in [(&e1, &n1, a, &p1, &p2), (&e2, &n2, b, &p2, &p1)]
            .into_iter()
            .enumerate()
        {
            for (k, edge) in ConeEdge::BOTH.into_iter().enumerate() {
                out.push(ThetaBoundary {
                    kind: BoundaryKind::EdgeThroughOtherContact { surface, edge },
                    poly: cross(&e[k], &diff(q, p)),
                });
            }
            out.push(ThetaBoundary {
                kind: BoundaryKind::ContactOnComVertical { surface },
                poly: p[0].clone(),
            });
            for nb in [(v + n_vertices - 1) % n_vertices, (v + 1) % n_vertices] {
                out.push(ThetaBoundary {
                    kind: BoundaryKind::ContactChange {
                        surface,
                        neighbour: nb,
                    },
                    poly: lin(n, &diff(&at(v), &at(nb))),
                });
            }
        }
        Some(out)
    }
}
