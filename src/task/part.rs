//! The part: a convex polygon with its centre of mass, and its resting edges.

use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

/// A point or vector with exact rational coordinates, in mm.
pub type Point = [BigRational; 2];

/// The tipping margin (degrees) below which [`EdgeStability`] calls an edge barely stable. The
/// exact decision is stable or not; this only names a small margin in reports.
pub const BARELY_STABLE_DEG: f64 = 5.0;

/// A validated convex part.
///
/// Vertices are stored relative to the centre of mass, counter-clockwise, as the pose convention
/// needs: a part point `v` sits at `R(θ)·v + (x, y)` in the world.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    vertices: Vec<Point>,
    input_center_of_mass: Point,
    area: BigRational,
    centroid: Point,
    inertia: BigRational,
    inertia_given: bool,
}

/// How a part can rest on one of its edges on a horizontal palm.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeStability {
    /// The edge index `k` (from vertex `k` to vertex `k + 1`).
    pub edge: usize,
    /// Where the centre of mass projects onto the edge, as a fraction of the way from vertex
    /// `k` to vertex `k + 1`. Exact.
    pub foot: BigRational,
    /// Whether the part rests on this edge without tipping: the foot lies strictly inside.
    pub stable: bool,
    /// Edge length, mm.
    pub length_mm: f64,
    /// Height of the centre of mass above the edge, mm.
    pub height_mm: f64,
    /// Signed distance from the foot to the nearer end of the edge, mm: negative when the
    /// foot lies beyond the edge.
    pub margin_mm: f64,
    /// The angle the part must be tilted about the nearer end before it tips over, degrees
    /// (negative when unstable).
    pub margin_deg: f64,
}

impl EdgeStability {
    /// Stable, with a tipping margin below [`BARELY_STABLE_DEG`].
    pub fn is_barely_stable(&self) -> bool {
        self.stable && self.margin_deg < BARELY_STABLE_DEG
    }

    /// `"stable"`, `"barely stable"`, `"balanced"` (foot exactly at a vertex) or `"unstable"`.
    pub fn class(&self) -> &'static str {
        if self.is_barely_stable() {
            "barely stable"
        } else if self.stable {
            "stable"
        } else if self.foot.is_zero() || self.foot == BigRational::from_integer(1.into()) {
            "balanced"
        } else {
            "unstable"
        }
    }
}

fn sub(a: &Point, b: &Point) -> Point {
    [&a[0] - &b[0], &a[1] - &b[1]]
}

fn cross(a: &Point, b: &Point) -> BigRational {
    &a[0] * &b[1] - &a[1] * &b[0]
}

fn dot(a: &Point, b: &Point) -> BigRational {
    &a[0] * &b[0] + &a[1] * &b[1]
}

fn to_f(x: &BigRational) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

/// Area, centroid and polar second moment of area about the origin of a simple polygon,
/// counter-clockwise (the shoelace formulas).
fn mass_properties(v: &[Point]) -> (BigRational, Point, BigRational) {
    let n = v.len();
    let (mut a2, mut cx6, mut cy6, mut j12) = (
        BigRational::zero(),
        BigRational::zero(),
        BigRational::zero(),
        BigRational::zero(),
    );
    for i in 0..n {
        let (p, q) = (&v[i], &v[(i + 1) % n]);
        let c = cross(p, q);
        cx6 += &c * (&p[0] + &q[0]);
        cy6 += &c * (&p[1] + &q[1]);
        j12 += &c
            * (&p[0] * &p[0]
                + &p[0] * &q[0]
                + &q[0] * &q[0]
                + &p[1] * &p[1]
                + &p[1] * &q[1]
                + &q[1] * &q[1]);
        a2 += c;
    }
    let area = &a2 / BigRational::from_integer(2.into());
    let six_a = &area * BigRational::from_integer(6.into());
    let centroid = [&cx6 / &six_a, &cy6 / &six_a];
    (area, centroid, j12 / BigRational::from_integer(12.into()))
}

impl Part {
    /// Builds a part from vertices already checked to be a strictly convex counter-clockwise
    /// polygon with the centre of mass strictly inside (see [`super::Task::from_file`]).
    pub(crate) fn new(
        vertices: Vec<Point>,
        com: Option<Point>,
        inertia: Option<BigRational>,
    ) -> Part {
        let (area, centroid, polar) = mass_properties(&vertices);
        let com = com.unwrap_or_else(|| centroid.clone());
        let inertia_given = inertia.is_some();
        // Uniform density about the centre of mass, per unit mass: ∫|r − c|² / A
        // = J₀/A − 2 c·g + |c|², with g the centroid (c = g for uniform density).
        let inertia = inertia.unwrap_or_else(|| {
            &polar / &area - BigRational::from_integer(2.into()) * dot(&com, &centroid)
                + dot(&com, &com)
        });
        Part {
            vertices: vertices.iter().map(|p| sub(p, &com)).collect(),
            input_center_of_mass: com,
            area,
            centroid,
            inertia,
            inertia_given,
        }
    }

    /// Number of vertices (and edges).
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a part has at least three vertices.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// Vertices relative to the centre of mass, counter-clockwise.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// Vertex `i` (indices wrap around).
    pub fn vertex(&self, i: usize) -> &Point {
        &self.vertices[i % self.vertices.len()]
    }

    /// The vertices in the task file's frame.
    pub fn input_vertices(&self) -> Vec<Point> {
        self.vertices
            .iter()
            .map(|v| {
                [
                    &v[0] + &self.input_center_of_mass[0],
                    &v[1] + &self.input_center_of_mass[1],
                ]
            })
            .collect()
    }

    /// The centre of mass in the task file's frame.
    pub fn input_center_of_mass(&self) -> &Point {
        &self.input_center_of_mass
    }

    /// Area, mm². Exact.
    pub fn area(&self) -> &BigRational {
        &self.area
    }

    /// The centroid (centre of area) in the task file's frame. Exact.
    pub fn centroid(&self) -> &Point {
        &self.centroid
    }

    /// Moment of inertia about the centre of mass per unit mass, mm². Exact.
    pub fn inertia(&self) -> &BigRational {
        &self.inertia
    }

    /// Whether the inertia came from the task file rather than the uniform-density formula.
    pub fn inertia_given(&self) -> bool {
        self.inertia_given
    }

    /// The edge vector of edge `k`, from vertex `k` to vertex `k + 1`.
    pub fn edge_vector(&self, k: usize) -> Point {
        sub(self.vertex(k + 1), self.vertex(k))
    }

    /// How the part rests on edge `k`.
    pub fn edge_stability(&self, k: usize) -> EdgeStability {
        let a = self.vertex(k);
        let e = self.edge_vector(k);
        let len2 = dot(&e, &e);
        // The centre of mass is the origin of the part frame.
        let to_com = [-&a[0], -&a[1]];
        let foot = dot(&to_com, &e) / &len2;
        let one = BigRational::from_integer(1.into());
        let stable = foot.is_positive() && foot < one;
        let length = to_f(&len2).sqrt();
        let height = to_f(&cross(&e, &to_com)) / length;
        let nearer = if foot < BigRational::new(1.into(), 2.into()) {
            foot.clone()
        } else {
            &one - &foot
        };
        let margin_mm = to_f(&nearer) * length;
        EdgeStability {
            edge: k,
            stable,
            length_mm: length,
            height_mm: height,
            margin_mm,
            margin_deg: margin_mm.atan2(height).to_degrees(),
            foot,
        }
    }

    /// Every edge's stability, in edge order.
    pub fn stabilities(&self) -> Vec<EdgeStability> {
        (0..self.len()).map(|k| self.edge_stability(k)).collect()
    }
}
