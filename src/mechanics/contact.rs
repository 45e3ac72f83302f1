//! Contacts: which vertex or edge of the part each surface touches, and the φ range over which a
//! vertex stays the contact.

use num_rational::BigRational;
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

use crate::algebra::{Angle, Scalar, Sign};

use super::scene::Inputs;

/// What a surface touches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactKind {
    /// A single vertex of the part.
    Vertex(usize),
    /// Edge `k`, from vertex `k` to vertex `k + 1`, lies flush on the surface (line contact).
    Edge(usize),
}

impl ContactKind {
    /// The part vertices in contact: one, or the two ends of the edge.
    pub fn vertices(self, n: usize) -> Vec<usize> {
        match self {
            ContactKind::Vertex(j) => vec![j],
            ContactKind::Edge(k) => vec![k, (k + 1) % n],
        }
    }
}

/// The scene's geometry in a scalar type: world offsets of the vertices and each surface's normal
/// and tangent, all scaled by positive factors (which no cone or sign test can see).
///
/// A frame is built for every predicate a slice's cell asks (two a cell), and its few vertices
/// and surfaces are kept inline: the heap allocations cost more than the f64 filter's
/// arithmetic.
pub(crate) struct ContactFrame<S> {
    /// `k·R(θ)·vⱼ` for θ's direction `k·(cos θ, sin θ)`.
    pub(crate) p: SmallVec<[[S; 2]; 8]>,
    /// A positive multiple of each surface's contact normal `(cos φ, sin φ)`.
    pub(crate) n: SmallVec<[[S; 2]; 2]>,
    /// The same multiple of each tangent `(−sin φ, cos φ)`.
    pub(crate) t: SmallVec<[[S; 2]; 2]>,
    /// Each surface's μ.
    pub(crate) mu: SmallVec<[S; 2]>,
}

/// `(c² − d², 2cd)`: a positive multiple of `(cos φ, sin φ)` for `tan(φ/2) = d/c`.
pub(crate) fn direction<S: Scalar>(h: &[S; 2]) -> [S; 2] {
    let [c, d] = h;
    let two = S::from_i64(2);
    [
        c.clone() * c.clone() - d.clone() * d.clone(),
        two * c.clone() * d.clone(),
    ]
}

pub(crate) fn dot<S: Scalar>(a: &[S; 2], b: &[S; 2]) -> S {
    a[0].clone() * b[0].clone() + a[1].clone() * b[1].clone()
}

impl<S: Scalar> ContactFrame<S> {
    pub(crate) fn new(inputs: &Inputs) -> Self {
        let [c, s] = inputs.theta.each_ref().map(S::from_rat);
        let p = inputs
            .vertices
            .iter()
            .map(|v| {
                let [x, y] = v.each_ref().map(S::from_rat);
                [
                    c.clone() * x.clone() - s.clone() * y.clone(),
                    s.clone() * x + c.clone() * y,
                ]
            })
            .collect();
        let n: SmallVec<[[S; 2]; 2]> = inputs
            .phi
            .iter()
            .map(|d| d.each_ref().map(S::from_rat))
            .collect();
        let t = n.iter().map(|[x, y]| [-y.clone(), x.clone()]).collect();
        let mu = inputs.mu.iter().map(S::from_rat).collect();
        ContactFrame { p, n, t, mu }
    }

    /// What surface `i` touches: the vertex minimising `nᵢ·pⱼ`, or the edge when two tie.
    pub(crate) fn contact(&self, i: usize) -> Option<ContactKind> {
        let n = &self.n[i];
        let mut vertices = self.p.iter();
        let mut lowest = dot(n, vertices.next()?);
        // The vertices tied lowest so far: the first two, and how many.
        let (mut ties, mut count) = ([0, 0], 1);
        for (j, p) in vertices.enumerate().map(|(j, p)| (j + 1, p)) {
            let height = dot(n, p);
            match (height.clone() - lowest.clone()).sign()? {
                Sign::Negative => {
                    lowest = height;
                    (ties, count) = ([j, 0], 1);
                }
                Sign::Zero => {
                    if count < 2 {
                        ties[count] = j;
                    }
                    count += 1;
                }
                Sign::Positive => {}
            }
        }
        let m = self.p.len();
        let [a, b] = ties;
        Some(match count {
            1 => ContactKind::Vertex(a),
            // A strictly convex polygon has at most two vertices on a supporting line, and
            // they are neighbours.
            2 if (a + 1) % m == b => ContactKind::Edge(a),
            2 if (b + 1) % m == a => ContactKind::Edge(b),
            _ => return None,
        })
    }
}

/// The open range of contact-normal angles φ over which a surface touches vertex `j` alone when
/// the part is at orientation θ: counter-clockwise from the inward normal of edge `j − 1` to the
/// inward normal of edge `j`. At either end the surface lies flush on that edge.
///
/// The ends are exact flush angles ([`flush_angle`]). `None` when θ has no rational tangent.
pub fn vertex_phi_range(
    vertices: &[[BigRational; 2]],
    theta: &Angle,
    j: usize,
) -> Option<(Angle, Angle)> {
    let n = vertices.len();
    Some((
        flush_angle(vertices, theta, j + n - 1)?,
        flush_angle(vertices, theta, j)?,
    ))
}

/// The angle of edge `k`'s inward normal at orientation θ, exact: the palm angle at which a
/// surface lies flush on that edge. It is θ plus the normal's angle in the part's frame, and
/// its tangent is rational whenever θ's is: its tan-half is rational when the edge has a
/// rational length and θ a rational tan-half, of degree 2 otherwise ([`Angle::direction`]).
/// `None` when θ has no rational tangent.
pub fn flush_angle(vertices: &[[BigRational; 2]], theta: &Angle, k: usize) -> Option<Angle> {
    let (x, y) = inward_normal(vertices, k);
    theta.checked_add(&Angle::from_direction(&x, &y))
}

/// Edge `k`'s inward normal in the part's frame: the edge vector turned a quarter left, which
/// points into a counter-clockwise polygon.
fn inward_normal(vertices: &[[BigRational; 2]], k: usize) -> (BigRational, BigRational) {
    let n = vertices.len();
    let (a, b) = (&vertices[k % n], &vertices[(k + 1) % n]);
    (&a[1] - &b[1], &b[0] - &a[0])
}
