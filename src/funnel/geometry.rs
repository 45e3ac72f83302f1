//! Plane geometry in f64 for designing a funnel plan: vectors, angles, the part's outline in
//! its own frame, and the distance between two palms' bodies. The outline's edge normals are
//! the angles of the exact edges' normals, the directions the exact checks decide at.

use num_traits::ToPrimitive;

use crate::mechanics::ExactDirection;
use crate::plan::PoseJson;
use crate::task::{Point, Task};

pub(super) type V2 = [f64; 2];

pub(super) fn turned(p: V2, deg: f64) -> V2 {
    let (s, c) = deg.to_radians().sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}
pub(super) fn add(a: V2, b: V2) -> V2 {
    [a[0] + b[0], a[1] + b[1]]
}
pub(super) fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}
pub(super) fn scale(a: V2, k: f64) -> V2 {
    [a[0] * k, a[1] * k]
}
pub(super) fn dot(a: V2, b: V2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
pub(super) fn unit(deg: f64) -> V2 {
    let (s, c) = deg.to_radians().sin_cos();
    [c, s]
}
pub(super) fn angle(v: V2) -> f64 {
    v[1].atan2(v[0]).to_degrees()
}
/// `a − b` in (−180, 180].
pub(super) fn diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

/// The outward normal of the task's edge `e`, exactly: the direction of gravity when the part
/// rests on that edge.
pub(super) fn outward_normal(task: &Task, e: usize) -> ExactDirection {
    let v = task.part.vertices();
    let (a, b) = (&v[e], &v[(e + 1) % v.len()]);
    let n: Point = [&b[1] - &a[1], &a[0] - &b[0]];
    ExactDirection::of_vector(n).expect("a polygon's edge has length")
}

/// The part's geometry in f64, relative to its centre of mass.
pub(super) struct Outline {
    pub(super) v: Vec<V2>,
    /// Each edge's outward normal's angle, from its exact normal.
    normal: Vec<f64>,
}

impl Outline {
    pub(super) fn new(task: &Task) -> Outline {
        let f = |x: &num_rational::BigRational| x.to_f64().unwrap_or(0.0);
        let v: Vec<V2> = task
            .part
            .vertices()
            .iter()
            .map(|p| [f(&p[0]), f(&p[1])])
            .collect();
        let normal = (0..v.len())
            .map(|e| outward_normal(task, e).degrees())
            .collect();
        Outline { v, normal }
    }
    pub(super) fn n(&self) -> usize {
        self.v.len()
    }
    pub(super) fn ends(&self, e: usize) -> (V2, V2) {
        (self.v[e], self.v[(e + 1) % self.n()])
    }
    /// The outward normal's angle of edge `e`, from its exact normal.
    pub(super) fn normal_deg(&self, e: usize) -> f64 {
        self.normal[e]
    }
    /// The two contacts of a palm flush on edge `e`.
    pub(super) fn flush(&self, e: usize) -> [(V2, f64); 2] {
        let (a, b) = self.ends(e);
        let m = self.normal_deg(e) + 180.0;
        [(a, m), (b, m)]
    }
    /// The two contacts of a palm flush on edge `e` over the stretch `span` (fractions of
    /// the way from its first vertex).
    pub(super) fn flush_span(&self, e: usize, span: [f64; 2]) -> [(V2, f64); 2] {
        let (a, b) = self.ends(e);
        let m = self.normal_deg(e) + 180.0;
        let at = |t: f64| add(a, scale(sub(b, a), t));
        [(at(span[0]), m), (at(span[1]), m)]
    }
    /// The orientation θ at which gravity points along `gravity_deg` in the part's frame.
    pub(super) fn theta_for(gravity_deg: f64) -> f64 {
        -90.0 - gravity_deg
    }
}

/// A palm's body as the engine builds it: its contact surface and, behind it, its thickness.
pub(super) fn palm_body(p: &PoseJson, length_mm: f64, thickness_mm: f64) -> [V2; 4] {
    let n = unit(p.phi_deg);
    let t = [-n[1], n[0]];
    let c = [p.x_mm, p.y_mm];
    let (a, b) = (
        sub(c, scale(t, length_mm / 2.0)),
        add(c, scale(t, length_mm / 2.0)),
    );
    let back = scale(n, -thickness_mm);
    [a, b, add(b, back), add(a, back)]
}

/// The distance between two convex quadrilaterals, 0 when they overlap.
pub(super) fn quad_distance(p: &[V2; 4], q: &[V2; 4]) -> f64 {
    let edges = |r: &[V2; 4]| {
        (0..4)
            .map(move |i| (r[i], r[(i + 1) % 4]))
            .collect::<Vec<_>>()
    };
    // Separating axes: the edge normals of both.
    let separated = edges(p).iter().chain(&edges(q)).any(|(a, b)| {
        let axis = [b[1] - a[1], a[0] - b[0]];
        let span = |r: &[V2; 4]| {
            r.iter()
                .map(|&v| dot(v, axis))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                })
        };
        let ((p0, p1), (q0, q1)) = (span(p), span(q));
        p1 < q0 || q1 < p0
    });
    if !separated {
        return 0.0;
    }
    let point_segment = |x: V2, (a, b): (V2, V2)| {
        let d = sub(b, a);
        let t = (dot(sub(x, a), d) / dot(d, d)).clamp(0.0, 1.0);
        let e = sub(x, add(a, scale(d, t)));
        dot(e, e).sqrt()
    };
    let mut best = f64::INFINITY;
    for e in edges(q) {
        for &v in p {
            best = best.min(point_segment(v, e));
        }
    }
    for e in edges(p) {
        for &v in q {
            best = best.min(point_segment(v, e));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palm_bodies_that_cross_are_at_distance_zero_and_apart_ones_at_their_gap() {
        let pose = |x_mm: f64, y_mm: f64, phi_deg: f64| PoseJson {
            x_mm,
            y_mm,
            phi_deg,
        };
        // Palm 1 horizontal, its body 4 mm below y = 0; palm 2 vertical through it, and then
        // 10 mm above it facing down (its body above its surface).
        let p1 = palm_body(&pose(0.0, 0.0, 90.0), 100.0, 4.0);
        let crossing = palm_body(&pose(0.0, 0.0, 180.0), 100.0, 4.0);
        let above = palm_body(&pose(0.0, 10.0, -90.0), 100.0, 4.0);
        assert_eq!(quad_distance(&p1, &crossing), 0.0);
        assert!((quad_distance(&p1, &above) - 10.0).abs() < 1e-9);
    }
}
