//! The boundary set of a REGRIP while the other palm lies flush on an edge: the polynomials in
//! the turning palm's tan-half whose zeros are the only places, along that palm's turn, where
//! the static label can change (docs/MECHANICS.md §5).
//!
//! A vertex pair's boundary set does not cover this motion. With the still palm flush on edge
//! `(a, a + 1)` and the turning palm on vertex `b`, three points carry forces, and the label is
//! a Boolean function of the signs of the 3×3 determinants among the weight wrench and the six
//! cone-edge wrenches (the chirotope: while no sign changes, whether the weight lies in the
//! cone of any subset of them does not change, so neither does the equilibrium nor a slip
//! bit). The part and the still palm do not move, so only the determinants with a wrench of the
//! turning palm vary; those with two wrenches of the flush palm at different vertices are the
//! ones no vertex pair has.
//!
//! The still palm's direction is rational even when its angle is not (a flush on an edge of
//! irrational length has a rational direction, `Angle::direction`), and every determinant is
//! linear in each direction it uses, so the polynomials have integer coefficients in the
//! turning palm's tan-half alone.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::One;

use crate::algebra::linalg::det3;
use crate::algebra::{lcm, ZPoly};

use super::boundary::normal_tangent;
use super::scene::Scene;

/// A wrench `(fₓ, f_y, τ)` as polynomials in the turning palm's tan-half.
type Wrench = [ZPoly; 3];

impl Scene {
    /// The turning palm's contact changes along its turn at this scene's orientation: every
    /// polynomial whose zeros include each place the vertex it touches can change, with its
    /// formal degree.
    /// They are `n(t)·(p_k − p_{k+1})` for every edge `(k, k + 1)`, zero where the palm lies
    /// flush on it (formal degree 2): between consecutive zeros the vertex a palm touches does
    /// not change.
    pub fn turning_contact_changes(&self) -> Vec<(ZPoly, usize)> {
        let m = self.part().len();
        let (n, _) = normal_tangent();
        (0..m)
            .map(|k| {
                let [p, q] = [k, (k + 1) % m].map(|j| self.world_offset(j));
                let d = [&p[0] - &q[0], &p[1] - &q[1]];
                let den = lcm(d[0].denom(), d[1].denom());
                let int = |x: &BigRational| x.numer() * (&den / x.denom());
                (ZPoly::scale_add(&n[0], &int(&d[0]), &n[1], &int(&d[1])), 2)
            })
            .collect()
    }

    /// The boundary set of palm `turning` (0 or 1) turning about vertex `b` while the other
    /// palm lies flush on edge `edge`, at this scene's orientation and still palm angle: every
    /// determinant among the weight and the cone-edge wrenches that varies along the turn, as
    /// a polynomial in the turning palm's tan-half with its formal degree. `None` when the
    /// still palm's angle has no rational direction, or when some set of wrenches the label
    /// tests spans only a plane all along the turn (then these signs do not decide it).
    pub fn flush_boundary_set(
        &self,
        turning: usize,
        edge: usize,
        b: usize,
    ) -> Option<Vec<(ZPoly, usize)>> {
        let still = 1 - turning;
        let m = self.part().len();
        // Scale the three contact points by one positive integer so the wrenches have integer
        // coefficients: a uniform scaling of the torque axis cannot change a cone test.
        let pts = [edge, (edge + 1) % m, b].map(|j| self.world_offset(j));
        let den = pts
            .iter()
            .flatten()
            .fold(BigInt::one(), |l, c| lcm(&l, c.denom()));
        let int = |x: &BigRational| x.numer() * (&den / x.denom());
        let p = pts.map(|q| [int(&q[0]), int(&q[1])]);
        // μ = m/k with k > 0: k·n ± m·t is a positive multiple of the cone edge n ± μ·t.
        let mu = |surface: usize| {
            let mu = &self.surfaces()[surface].mu;
            (mu.numer().clone(), mu.denom().clone())
        };
        let (x, y) = self.surfaces()[still].phi.direction()?;
        let d = lcm(x.denom(), y.denom());
        let n1 = [&x, &y].map(|v| v.numer() * (&d / v.denom()));
        let t1 = [-&n1[1], n1[0].clone()];
        let (m1, k1) = mu(still);
        let still_edges =
            [-&m1, m1.clone()].map(|s| [0, 1].map(|i| ZPoly::constant(&k1 * &n1[i] + &s * &t1[i])));
        let (n2, t2) = normal_tangent();
        let (m2, k2) = mu(turning);
        let turning_edges =
            [-&m2, m2.clone()].map(|s| [0, 1].map(|i| ZPoly::scale_add(&n2[i], &k2, &t2[i], &s)));
        let wrench = |q: &[BigInt; 2], e: &[ZPoly; 2]| -> Wrench {
            let torque = &e[1].scale(&q[0]) - &e[0].scale(&q[1]);
            [e[0].clone(), e[1].clone(), torque]
        };
        // The generators: the flush palm's edges at both ends of its edge (indices 0–3, edge σ
        // at vertex j as 2j + σ), then the turning palm's (4, 5); the weight is index 6.
        let mut w: Vec<Wrench> = Vec::with_capacity(7);
        for q in &p[..2] {
            for e in &still_edges {
                w.push(wrench(q, e));
            }
        }
        for e in &turning_edges {
            w.push(wrench(&p[2], e));
        }
        w.push([
            ZPoly::constant(BigInt::from(0)),
            ZPoly::constant(BigInt::one()),
            ZPoly::constant(BigInt::from(0)),
        ]);
        let turning_in = |ix: &[usize]| ix.iter().filter(|&&i| i == 4 || i == 5).count();
        let mut out = Vec::new();
        let mut nonzero = Vec::new();
        for i in 0..7 {
            for j in i + 1..7 {
                for k in j + 1..7 {
                    let det = det3(&[w[i].clone(), w[j].clone(), w[k].clone()]);
                    if det.is_zero() {
                        continue;
                    }
                    nonzero.push([i, j, k]);
                    // Only a determinant with a wrench of the turning palm varies along the
                    // turn; each such wrench is of formal degree 2 in its tan-half.
                    if !det.is_constant() {
                        out.push((det, 2 * turning_in(&[i, j, k])));
                    }
                }
            }
        }
        // The sets of wrenches the label tests (statics: every contact's both edges, and each
        // contact slipping one way, with its opposing edge alone): each must span space off
        // finitely many points, or the low-rank tests, which these signs do not decide, take
        // over.
        let subsets: [&[usize]; 5] = [
            &[0, 1, 2, 3, 4, 5],
            &[0, 2, 4, 5],
            &[1, 3, 4, 5],
            &[0, 1, 2, 3, 4],
            &[0, 1, 2, 3, 5],
        ];
        let spans = |s: &[usize]| nonzero.iter().any(|t| t.iter().all(|i| s.contains(i)));
        subsets.iter().all(|s| spans(s)).then_some(out)
    }
}
