//! The certified slice decomposition of (φ₁, φ₂) space at a fixed part orientation θ
//! (docs/MECHANICS.md §5, the paper's section 6.1 and Figure 20).
//!
//! The torus of palm orientations is cut into vertex-pair rectangles: palm 1 touches vertex `a`
//! for φ₁ in an open arc, palm 2 touches vertex `b` for φ₂ in another. Rectangles with `a = b`
//! (both palms on one vertex) are invalid, the paper's white squares. Inside each valid rectangle
//! the boundary set of the mechanics ([`Scene::boundary_set`]) gives the curves where the static
//! label can change. The decomposition is cylindrical over φ₁:
//!
//! - **events** along φ₁, exact algebraic angles: vertical boundary lines, crossings of two
//!   curves, curves meeting a side of the rectangle, and 180°;
//! - **strips** between events, each with a rational sample φ₁, and the curves over it sorted
//!   exactly along φ₂ (each curve is the graph of a continuous function of φ₁ in the rectangle);
//! - **cells** between consecutive curves of a strip, each with an exact rational sample point
//!   and the label decided there by the slice's kernel (exact unless asked otherwise:
//!   [`Slice::with_kernel`]; the events and the curves' order are exact either way);
//! - **adjacency** in a `petgraph` graph: across a curve inside a strip, across an event (cells
//!   whose intervals over the event stay open), and across the sides of rectangles; cells of
//!   equal static label that touch are merged into **regions**.
//!
//! The static label ([`StaticLabel`]: equilibrium with its sliding modes, or none) is certified
//! constant on every cell (decided by the exact kernel; the f64 kernel's label is only what
//! plain f64 computes at the cell's sample). The motion letter of a no-equilibrium region
//! ([`Slice::region_letter`]) is the one at its sample point: its own boundaries are not in the
//! decomposition.

mod curves;
mod error;
mod exact_text;
mod query;
mod text;

use std::cmp::Ordering;

use num_rational::BigRational;

use petgraph::graph::{NodeIndex, UnGraph};
use serde::Serialize;

use crate::algebra::{integer_difference, Angle, KernelChoice, Sign};
use crate::mechanics::{BoundaryKind, ContactKind, Label, Scene, StaticLabel};
use crate::task::Task;

pub use curves::{Bound, Curve, Direction, Vertical};
pub use error::DecompositionError;
pub use exact_text::{angle_text, direction_text};
pub use query::{Axis, Location};

pub(crate) use curves::sort_along;
use curves::{
    angle_between, cmp_along, cross, pair_of, strictly_inside, FibrePoint, RectCurves, Source,
};

/// One strip of a rectangle: an open arc of φ₁ between two events.
#[derive(Clone, Debug)]
pub struct Strip {
    /// The arc `(from, to)`, counter-clockwise.
    pub x_range: (Angle, Angle),
    /// A rational φ₁ strictly inside.
    pub sample: Angle,
    /// From the lower side up: `Lower`, the curves in order, `Upper`.
    pub bounds: Vec<Bound>,
    /// The curves' φ₂ over the sample as exact directions (integer vectors along
    /// `(cos φ₂, sin φ₂)`), in the same order as the curves in `bounds`.
    pub positions: Vec<Direction>,
    /// The cells from the lower side up (`bounds.len() − 1` of them).
    pub cells: Vec<usize>,
}

/// A valid vertex-pair rectangle: palm 1 on vertex `a`, palm 2 on vertex `b ≠ a`.
#[derive(Clone, Debug)]
pub struct Rectangle {
    /// `(a, b)`.
    pub pair: (usize, usize),
    /// The φ₁ arc (open, counter-clockwise) where palm 1 touches vertex `a`.
    pub x_arc: (Angle, Angle),
    /// The φ₂ arc where palm 2 touches vertex `b`.
    pub y_arc: (Angle, Angle),
    pub(crate) curves: RectCurves,
    /// The events strictly inside `x_arc`, in order.
    pub events: Vec<Angle>,
    /// For each event, the polynomials of `curves` found to vanish there.
    event_sources: Vec<Vec<Source>>,
    /// The strips, in order along `x_arc`.
    pub strips: Vec<Strip>,
}

impl Rectangle {
    /// The curves that depend on φ₂ (critical curves and horizontal lines).
    pub fn curves(&self) -> &[Curve] {
        &self.curves.curves
    }

    /// The vertical boundary lines.
    pub fn verticals(&self) -> &[Vertical] {
        &self.curves.verticals
    }

    /// Where curve `k` lies over the φ₁ value `phi1` (any exact angle in the closed φ₁ arc),
    /// within the closed φ₂ arc, if it is there.
    pub fn curve_over(&self, k: usize, phi1: &Angle) -> Result<Option<Angle>, DecompositionError> {
        self.curves.point_over(k, phi1, &self.y_arc)
    }
}

/// A 2-D cell of the decomposition.
#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    /// Its index in [`Slice::cells`].
    pub id: usize,
    /// Its rectangle's index in [`Slice::rectangles`].
    pub rect: usize,
    /// Its strip within the rectangle.
    pub strip: usize,
    /// Its place in the strip, from the lower side up.
    pub index: usize,
    /// An exact rational sample point `(t₁, t₂)`.
    #[serde(serialize_with = "ser_angles")]
    pub sample: (Angle, Angle),
    /// The static label, constant on the cell.
    pub label: StaticLabel,
    /// The region the cell belongs to.
    pub region: usize,
}

fn ser_angles<S: serde::Serializer>(a: &(Angle, Angle), s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(2))?;
    for x in [&a.0, &a.1] {
        seq.serialize_element(&exact_text::angle_text(x))?;
    }
    seq.end()
}

/// Why two cells are adjacent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Adjacency {
    /// They share a piece of this curve (a 1-D cell), inside one strip.
    Curve(BoundaryKind),
    /// They share a piece of the fibre over an event.
    Event,
    /// They lie in neighbouring rectangles and share a piece of the side between them.
    RectangleSide,
}

/// A 1-D cell: a piece of a curve over one strip, with the labels on either side.
#[derive(Clone, Debug, Serialize)]
pub struct CurvePiece {
    /// The rectangle.
    pub rect: usize,
    /// The strip.
    pub strip: usize,
    /// Which boundary.
    pub kind: BoundaryKind,
    /// The cell below (towards the lower side) and its label.
    pub below: (usize, StaticLabel),
    /// The cell above and its label.
    pub above: (usize, StaticLabel),
}

/// A region: a maximal connected union of cells with the same static label.
#[derive(Clone, Debug, Serialize)]
pub struct Region {
    /// Its index in [`Slice::regions`].
    pub id: usize,
    /// The static label.
    pub label: StaticLabel,
    /// Its cells, in increasing order.
    pub cells: Vec<usize>,
}

/// The decomposition of one θ slice.
#[derive(Clone, Debug)]
pub struct Slice {
    scene: Scene,
    /// What decides the cells' labels.
    kernel: KernelChoice,
    /// The φ arc of each vertex (the same for both palms), as
    /// [`vertex_phi_range`](crate::mechanics::vertex_phi_range) gives it.
    pub arcs: Vec<(Angle, Angle)>,
    /// The same arcs' ends as exact directions (the inward normals of the edges).
    pub arc_dirs: Vec<[Direction; 2]>,
    /// The valid rectangles.
    pub rectangles: Vec<Rectangle>,
    /// The 2-D cells.
    pub cells: Vec<Cell>,
    /// The 1-D cells inside strips.
    pub pieces: Vec<CurvePiece>,
    /// The regions.
    pub regions: Vec<Region>,
    /// Cell adjacency; node `i` is cell `i`.
    pub graph: UnGraph<usize, Adjacency>,
}

impl Slice {
    /// Decomposes the slice of `task` at part orientation `theta` (rational tan-half).
    pub fn new(task: &Task, theta: Angle) -> Result<Slice, DecompositionError> {
        Slice::with_kernel(task, theta, KernelChoice::Exact)
    }

    /// [`Slice::new`], with the cells' labels decided by `kernel`. Only the labels change:
    /// the events, the curves' order in each strip and the cells are exact whatever the
    /// kernel, since root isolation and algebraic numbers are not kernel predicates.
    pub fn with_kernel(
        task: &Task,
        theta: Angle,
        kernel: KernelChoice,
    ) -> Result<Slice, DecompositionError> {
        let phi = Angle::from_tan_half(BigRational::from_integer(1.into()));
        let scene = Scene::two_palms(task, theta, phi.clone(), phi)
            .map_err(|_| DecompositionError::IrrationalTheta)?;
        Slice::from_scene_with(scene, kernel)
    }

    /// Decomposes the slice of a two-palm scene (its palm angles are ignored).
    pub fn from_scene(scene: Scene) -> Result<Slice, DecompositionError> {
        Slice::from_scene_with(scene, KernelChoice::Exact)
    }

    /// [`Slice::from_scene`], with the cells' labels decided by `kernel`.
    pub fn from_scene_with(
        scene: Scene,
        kernel: KernelChoice,
    ) -> Result<Slice, DecompositionError> {
        let n = scene.part().len();
        // The inward normal of edge k, as an integer vector: the edge turned a quarter left.
        let normals: Vec<Direction> = (0..n)
            .map(|k| {
                let (p, q) = (scene.world_offset(k), scene.world_offset(k + 1));
                let [p0, p1] = p;
                let [q0, q1] = q;
                integer_difference(&[p1, q0], &[q1, p0])
            })
            .collect();
        // Vertex j's φ arc runs between the normals of its two edges ([`vertex_phi_range`]);
        // each normal's angle is found once, from the integer vector.
        let normal_angles: Vec<Angle> = normals
            .iter()
            .map(|[x, y]| {
                let q = |c: &num_bigint::BigInt| BigRational::from_integer(c.clone());
                Angle::from_direction(&q(x), &q(y))
            })
            .collect();
        let arcs = (0..n)
            .map(|j| {
                let i = (j + n - 1) % n;
                (normal_angles[i].clone(), normal_angles[j].clone())
            })
            .collect();
        let arc_dirs = (0..n)
            .map(|j| [normals[(j + n - 1) % n].clone(), normals[j].clone()])
            .collect();
        let mut slice = Slice {
            scene,
            kernel,
            arcs,
            arc_dirs,
            rectangles: Vec::with_capacity(n * (n - 1)),
            cells: Vec::new(),
            pieces: Vec::new(),
            regions: Vec::new(),
            graph: UnGraph::default(),
        };
        for a in 0..n {
            for b in (0..n).filter(|&b| b != a) {
                slice.add_rectangle(a, b)?;
            }
        }
        slice.connect_within_rectangles()?;
        slice.connect_rectangles()?;
        slice.merge_regions();
        Ok(slice)
    }

    /// The scene the slice labels with.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The kernel that decided the cells' labels.
    pub fn kernel(&self) -> KernelChoice {
        self.kernel
    }

    /// The part orientation θ.
    pub fn theta(&self) -> &Angle {
        self.scene.theta()
    }

    /// The static label at a rational point, decided directly by the mechanics (with the
    /// slice's kernel), with the contacts there.
    pub fn label_at(&self, phi1: &Angle, phi2: &Angle) -> Option<(StaticLabel, Vec<ContactKind>)> {
        let s = self.scene.with_phis(&[phi1.clone(), phi2.clone()]).ok()?;
        Some(static_label(&s, self.kernel))
    }

    /// The full label (with the motion letter when there is no equilibrium) at a region's
    /// sample point, its first cell's. The motion classification runs exact linear programs, so
    /// it is computed only on request.
    pub fn region_letter(&self, region: usize) -> Label {
        let c = &self.cells[self.regions[region].cells[0]];
        self.scene
            .with_phis(&[c.sample.0.clone(), c.sample.1.clone()])
            .map(|s| s.label_of(&s.static_outcome_by(self.kernel)))
            .unwrap_or(Label::NoEquilibrium(
                crate::mechanics::MotionCode::Inconsistent,
            ))
    }

    fn add_rectangle(&mut self, a: usize, b: usize) -> Result<(), DecompositionError> {
        let x_arc = self.arcs[a].clone();
        let y_arc = self.arcs[b].clone();
        let curves = RectCurves::new(&self.scene, a, b)?;
        let (events, event_sources) = curves.events(&x_arc, &y_arc);
        let rect = self.rectangles.len();
        let mut ends = Vec::with_capacity(events.len() + 2);
        ends.push(x_arc.0.clone());
        ends.extend(events.iter().cloned());
        ends.push(x_arc.1.clone());
        let mut strips = Vec::with_capacity(ends.len() - 1);
        // One scene turned in place from sample to sample: φ₁ once a strip, φ₂ once a cell.
        let mut labeller = self.scene.clone();
        let not_rational = DecompositionError::Algebra("a sample point is not rational");
        for (j, w) in ends.windows(2).enumerate() {
            let sample = w[0].rational_between(&w[1]);
            let h = pair_of(&sample).ok_or(DecompositionError::Algebra(
                "a strip sample is not rational",
            ))?;
            labeller
                .set_phi(0, &sample)
                .map_err(|_| not_rational.clone())?;
            let y_dirs = self.arc_dirs[b].clone();
            // Over a rational φ₁ each curve is one exact direction: no square roots.
            let mut over: Vec<(Direction, usize)> = Vec::new();
            for k in 0..curves.curves.len() {
                if let Some(d) = curves.direction_over(k, &h, &y_dirs) {
                    // A curve lying along a side over a whole strip is that side.
                    if strictly_inside(&d, &y_dirs) {
                        over.push((d, k));
                    }
                }
            }
            // Inside an arc shorter than a half turn, u comes before v when u × v > 0.
            over.sort_by(|p, q| cross(&q.0, &p.0).cmp(&Sign::Zero));
            over.dedup_by(|p, q| cross(&p.0, &q.0).is_zero());
            let mut bounds = Vec::with_capacity(over.len() + 2);
            bounds.push(Bound::Lower);
            bounds.extend(over.iter().map(|(_, k)| Bound::Curve(*k)));
            bounds.push(Bound::Upper);
            let positions: Vec<Direction> = over.into_iter().map(|(d, _)| d).collect();
            let mut ys = Vec::with_capacity(positions.len() + 2);
            ys.push(y_dirs[0].clone());
            ys.extend(positions.iter().cloned());
            ys.push(y_dirs[1].clone());
            let mut cells = Vec::with_capacity(ys.len() - 1);
            for (i, yw) in ys.windows(2).enumerate() {
                let sy = angle_between(&yw[0], &yw[1]);
                labeller.set_phi(1, &sy).map_err(|_| not_rational.clone())?;
                let (label, contacts) = static_label(&labeller, self.kernel);
                if contacts != [ContactKind::Vertex(a), ContactKind::Vertex(b)] {
                    return Err(DecompositionError::Inconsistent { a, b });
                }
                let id = self.cells.len();
                self.cells.push(Cell {
                    id,
                    rect,
                    strip: j,
                    index: i,
                    sample: (sample.clone(), sy),
                    label,
                    region: usize::MAX,
                });
                self.graph.add_node(id);
                cells.push(id);
            }
            for i in 1..bounds.len() - 1 {
                if let Bound::Curve(k) = bounds[i] {
                    let (lo, hi) = (cells[i - 1], cells[i]);
                    let kind = curves.curves[k].kind;
                    self.graph.add_edge(
                        NodeIndex::new(lo),
                        NodeIndex::new(hi),
                        Adjacency::Curve(kind),
                    );
                    self.pieces.push(CurvePiece {
                        rect,
                        strip: j,
                        kind,
                        below: (lo, self.cells[lo].label),
                        above: (hi, self.cells[hi].label),
                    });
                }
            }
            strips.push(Strip {
                x_range: (w[0].clone(), w[1].clone()),
                sample,
                bounds,
                positions,
                cells,
            });
        }
        self.rectangles.push(Rectangle {
            pair: (a, b),
            x_arc,
            y_arc,
            curves,
            events,
            event_sources,
            strips,
        });
        Ok(())
    }

    /// Cells on either side of an event inside a rectangle touch when their intervals over the
    /// event stay open: a cell between two curves that meet there shrinks to a point.
    fn connect_within_rectangles(&mut self) -> Result<(), DecompositionError> {
        let mut edges = Vec::new();
        for r in &self.rectangles {
            for (j, e) in r.events.iter().enumerate() {
                let open = |s: &Strip| -> Vec<usize> {
                    (0..s.cells.len())
                        .filter(|&i| {
                            !r.curves
                                .meet(s.bounds[i], s.bounds[i + 1], e, &r.event_sources[j])
                        })
                        .map(|i| s.cells[i])
                        .collect()
                };
                let (left, right) = (open(&r.strips[j]), open(&r.strips[j + 1]));
                if left.len() != right.len() {
                    return Err(DecompositionError::Inconsistent {
                        a: r.pair.0,
                        b: r.pair.1,
                    });
                }
                edges.extend(left.into_iter().zip(right));
            }
        }
        for (u, v) in edges {
            self.graph
                .add_edge(NodeIndex::new(u), NodeIndex::new(v), Adjacency::Event);
        }
        Ok(())
    }

    /// Cells of neighbouring rectangles touch across the side between them when their
    /// intervals along that side overlap.
    fn connect_rectangles(&mut self) -> Result<(), DecompositionError> {
        let n = self.arcs.len();
        let index = |a: usize, b: usize| self.rectangles.iter().position(|r| r.pair == (a, b));
        let mut edges = Vec::new();
        for (ri, r) in self.rectangles.iter().enumerate() {
            let (a, b) = r.pair;
            // Across palm 1's side: φ₁ = the end of vertex a's arc, into vertex a + 1.
            if let Some(rj) = index((a + 1) % n, b) {
                let x = &r.x_arc.1;
                let (left, left_ends) = self.side_intervals(ri, r.strips.len() - 1, x)?;
                let (right, right_ends) = self.side_intervals(rj, 0, x)?;
                // Along the φ₂ arc (shorter than a half turn), u comes before v when u × v > 0.
                let order = |i: usize, j: usize| match left_ends[i].cross(&right_ends[j], x) {
                    Sign::Positive => Ordering::Less,
                    Sign::Zero => Ordering::Equal,
                    Sign::Negative => Ordering::Greater,
                };
                for (i, j) in overlapping(left_ends.len(), right_ends.len(), order) {
                    edges.push((left[i], right[j]));
                }
            }
            // Across palm 2's side: φ₂ = the end of vertex b's arc, into vertex b + 1.
            if let Some(rj) = index(a, (b + 1) % n) {
                let other = &self.rectangles[rj];
                let ends = |r: &'_ Rectangle| -> Vec<Angle> {
                    let mut e = vec![r.x_arc.0.clone()];
                    e.extend(r.strips.iter().map(|s| s.x_range.1.clone()));
                    e
                };
                let (p, q) = (ends(r), ends(other));
                let order = |i: usize, j: usize| cmp_along(&r.x_arc.0, &p[i], &q[j]);
                for (i, j) in overlapping(p.len(), q.len(), order) {
                    let (s, t) = (&r.strips[i], &other.strips[j]);
                    edges.push((*s.cells.last().unwrap_or(&0), t.cells[0]));
                }
            }
        }
        for (u, v) in edges {
            self.graph.add_edge(
                NodeIndex::new(u),
                NodeIndex::new(v),
                Adjacency::RectangleSide,
            );
        }
        Ok(())
    }

    /// The cells of strip `j` of rectangle `ri` whose closed φ₂ intervals over `x` (the strip's
    /// end) do not shrink to a point there, from the lower side up, with the ends of those
    /// intervals: cell `i` spans `ends[i]..ends[i + 1]`.
    fn side_intervals(
        &self,
        ri: usize,
        j: usize,
        x: &Angle,
    ) -> Result<(Vec<usize>, Vec<FibrePoint>), DecompositionError> {
        let r = &self.rectangles[ri];
        let s = &r.strips[j];
        let arc = &self.arc_dirs[r.pair.1];
        let mut ys = Vec::new();
        for b in &s.bounds {
            ys.push(match b {
                Bound::Lower => FibrePoint::Exact(arc[0].clone()),
                Bound::Upper => FibrePoint::Exact(arc[1].clone()),
                Bound::Curve(k) => {
                    r.curves
                        .fibre_point(*k, x, arc)
                        .ok_or(DecompositionError::Inconsistent {
                            a: r.pair.0,
                            b: r.pair.1,
                        })?
                }
            });
        }
        let mut cells = Vec::new();
        let mut ends = vec![ys[0].clone()];
        for i in 0..s.cells.len() {
            if ys[i].cross(&ys[i + 1], x) != Sign::Zero {
                cells.push(s.cells[i]);
                ends.push(ys[i + 1].clone());
            }
        }
        Ok((cells, ends))
    }

    fn merge_regions(&mut self) {
        let n = self.cells.len();
        let mut parent: Vec<usize> = (0..n).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        for e in self.graph.edge_indices() {
            let (u, v) = self
                .graph
                .edge_endpoints(e)
                .map(|(u, v)| (u.index(), v.index()))
                .unwrap_or((0, 0));
            if self.cells[u].label == self.cells[v].label {
                let (ru, rv) = (find(&mut parent, u), find(&mut parent, v));
                if ru != rv {
                    parent[ru.max(rv)] = ru.min(rv);
                }
            }
        }
        let mut region_of_root = vec![usize::MAX; n];
        self.regions.clear();
        for c in 0..n {
            let root = find(&mut parent, c);
            if region_of_root[root] == usize::MAX {
                region_of_root[root] = self.regions.len();
                self.regions.push(Region {
                    id: self.regions.len(),
                    label: self.cells[c].label,
                    cells: Vec::new(),
                });
            }
            let r = region_of_root[root];
            self.regions[r].cells.push(c);
            self.cells[c].region = r;
        }
    }
}

/// The static label of a scene, decided by `kernel`, with its contacts.
fn static_label(scene: &Scene, kernel: KernelChoice) -> (StaticLabel, Vec<ContactKind>) {
    let out = scene.static_outcome_by(kernel);
    (out.label(), out.contacts)
}

/// The pairs `(i, j)` of overlapping open arcs when one arc is cut at `p` and at `q` (both in
/// order along it, with the same first and last ends, `p_len` and `q_len` cuts): arc `i` runs
/// from `p[i]` to `p[i + 1]`, and `cmp(i, j)` orders `p[i]` against `q[j]` along the arc. In
/// increasing order of `i`, then `j`, found by one merge.
fn overlapping(
    p_len: usize,
    q_len: usize,
    cmp: impl Fn(usize, usize) -> Ordering,
) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let (mut i, mut j) = (0, 0);
    // Arcs i and j overlap: both start before either ends. Step past whichever ends first.
    while i + 1 < p_len && j + 1 < q_len {
        out.push((i, j));
        match cmp(i + 1, j + 1) {
            Ordering::Less => i += 1,
            Ordering::Greater => j += 1,
            Ordering::Equal => {
                i += 1;
                j += 1;
            }
        }
    }
    out
}
