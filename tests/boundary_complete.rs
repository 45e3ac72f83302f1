//! Completeness of the boundary set (issue 31, item 3), checked with exact rational points on
//! either side of every boundary and at every cut.
//!
//! Random convex parts (3 to 6 small integer vertices, the centre of mass a positively weighted
//! average of them), random friction in [1/5, 1] and a rational tan(θ/2); half the parts have
//! edges of integer length and friction angles with rational tan-halves, so that many cuts
//! are rational. For the slice at θ (`arrangement::Slice`) every point below is an exact
//! rational (φ₁, φ₂), and its label is decided directly by the mechanics, on a fresh
//! `Scene::two_palms` with the exact kernel, never by the arrangement. The property: **the
//! label is constant on every cell**, and **every label change is explained by a boundary**.
//! Concretely:
//!
//! - **either side of every boundary**: in every strip of every rectangle, on five rational
//!   fibres φ₁ = c (just after the strip's first event, just before its last, its sample and
//!   two between), the rectangle's curves over c are found exactly: those in the strip lie in
//!   the strip's order, and no other lies inside the φ₂ range. In each cell's interval over c,
//!   points just above its lower bound, in its middle and just below its upper bound have
//!   the cell's label and contacts, and point location puts them in that cell;
//! - **at every cut**: on the fibre over each event of a rectangle that is rational (or 180°),
//!   the strips on either side cut the fibre into the same open pieces, the label is constant
//!   along each piece, and unless the event is a vertical boundary line (where the label may
//!   be neither side's) it is the label of the cells on both sides. Irrational cuts are
//!   approached from both sides by the fibres above;
//! - **independent probes**, which know nothing of the boundary set: lines of constant φ₁ and
//!   of constant φ₂ round the whole circle, through a grid of rational points, bisected
//!   (exact rational midpoints) wherever grid neighbours' labels differ, to close in on the
//!   label change. Every probe point that point location puts in a cell has the cell's label
//!   and contacts, so two points with different labels, however close, are never in one cell.
//!
//! The number of cases is `TWOPALM_BOUNDARY_CASES` (or `PROPTEST_CASES`), 48 by default; the
//! seed is fixed (`PROPTEST_RNG_SEED` overrides it). `--nocapture` prints what each case checked.

use std::cmp::Ordering;

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError, TestRunner};
use twopalm::algebra::{Angle, KernelChoice, Sign};
use twopalm::arrangement::{Bound, Location, Slice};
use twopalm::mechanics::{ContactKind, Scene, StaticLabel};
use twopalm::task::{Margins, Part, Task};

type Q = BigRational;

fn q(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

/// How many times a point "just beside" a boundary is pulled towards it from the middle of
/// its interval.
const PUSH: usize = 4;
/// Grid points per probe fibre (one every 360°/GRID, starting at 180°).
const GRID: usize = 72;
/// Bisection steps between two grid points whose labels differ.
const BISECT: usize = 24;
/// Probe fibres of each kind (constant φ₁, constant φ₂) per case.
const PROBES: usize = 6;

/// One generated case, small enough to print.
#[derive(Clone, Debug)]
struct Case {
    /// Counter-clockwise, strictly convex, integer millimetres.
    vertices: Vec<[i64; 2]>,
    /// The centre of mass is the vertices' average with these positive weights.
    weights: Vec<i64>,
    /// μ₁ and μ₂ as (numerator, denominator).
    mu: [(i64, i64); 2],
    /// tan(θ/2) as (numerator, denominator).
    theta: (i64, i64),
    /// How far the probe lines are moved round the circle (a few degrees each).
    probe_shift: i64,
}

fn cross(o: [i64; 2], a: [i64; 2], b: [i64; 2]) -> i64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// The strictly convex hull, counter-clockwise (Andrew's monotone chain, exact integers).
fn hull(mut pts: Vec<[i64; 2]>) -> Vec<[i64; 2]> {
    pts.sort();
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut lower: Vec<[i64; 2]> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<[i64; 2]> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Friction coefficients in [1/5, 1] whose friction angle has a rational tan-half
/// (μ = 2s/(1 − s²)): with them, and with edges of rational length, many cuts are rational.
const PYTHAGOREAN: [(i64, i64); 8] = [
    (3, 4),
    (5, 12),
    (8, 15),
    (7, 24),
    (20, 21),
    (12, 35),
    (28, 45),
    (33, 56),
];

/// A rational in [1/5, 1]: any with denominator at most 12, or a Pythagorean one.
fn friction() -> impl Strategy<Value = (i64, i64)> {
    prop_oneof![
        (1i64..=12, 0i64..1000).prop_map(|(d, k)| {
            let lo = (d + 4) / 5;
            (lo + k % (d - lo + 1), d)
        }),
        prop::sample::select(&PYTHAGOREAN[..]),
    ]
}

/// 3 to 6 integer points: anywhere in a square, or near a circle (so that the hull keeps
/// most of them).
fn points() -> impl Strategy<Value = Vec<[i64; 2]>> {
    prop_oneof![
        prop::collection::vec([-7i64..=7, -7i64..=7], 3..=6),
        (3usize..=6)
            .prop_flat_map(|n| prop::collection::vec((-20i32..=20, 4i64..=8), n))
            .prop_map(|polar| {
                let n = polar.len() as f64;
                polar
                    .into_iter()
                    .enumerate()
                    .map(|(k, (jitter, r))| {
                        let a = (360.0 * k as f64 / n + f64::from(jitter)).to_radians();
                        [
                            (r as f64 * a.cos()).round() as i64,
                            (r as f64 * a.sin()).round() as i64,
                        ]
                    })
                    .collect()
            }),
    ]
}

/// A part whose edges all have integer lengths: a 3-4-5 triangle (scaled, turned a quarter
/// some number of times), or a `w × h` rectangle with up to two opposite corners cut off
/// along a 3-4-5 hypotenuse.
fn pythagorean_points() -> impl Strategy<Value = Vec<[i64; 2]>> {
    prop_oneof![
        (1i64..=2, 0usize..4).prop_map(|(k, quarter)| {
            let mut pts = vec![[0, 0], [4 * k, 0], [0, 3 * k]];
            for _ in 0..quarter {
                pts = pts.into_iter().map(|[x, y]| [-y, x]).collect();
            }
            pts
        }),
        (
            5i64..=9,
            5i64..=9,
            any::<bool>(),
            any::<bool>(),
            any::<bool>()
        )
            .prop_map(|(w, h, lower, upper, tall)| {
                let (cx, cy) = if tall { (3, 4) } else { (4, 3) };
                let mut pts = Vec::new();
                if lower {
                    pts.extend([[0, cy], [cx, 0]]);
                } else {
                    pts.push([0, 0]);
                }
                pts.push([w, 0]);
                if upper {
                    pts.extend([[w, h - cy], [w - cx, h]]);
                } else {
                    pts.push([w, h]);
                }
                pts.push([0, h]);
                pts
            }),
    ]
}

fn case() -> impl Strategy<Value = Case> {
    let pythagorean = || prop::sample::select(&PYTHAGOREAN[..]);
    let any_part = (points(), [friction(), friction()]);
    let nice_part = (pythagorean_points(), [pythagorean(), pythagorean()]);
    (
        prop_oneof![any_part, nice_part],
        prop::collection::vec(1i64..=4, 6),
        (-30i64..=30, 1i64..=10),
        -7i64..=7,
    )
        .prop_filter_map(
            "a polygon with an area",
            |((pts, mu), weights, theta, shift)| {
                let vertices = hull(pts);
                (vertices.len() >= 3).then(|| Case {
                    weights: weights[..vertices.len()].to_vec(),
                    vertices,
                    mu,
                    theta,
                    probe_shift: shift,
                })
            },
        )
}

fn task_of(case: &Case) -> Task {
    let vertices: Vec<[Q; 2]> = case
        .vertices
        .iter()
        .map(|v| [q(v[0], 1), q(v[1], 1)])
        .collect();
    let total: i64 = case.weights.iter().sum();
    let com = [0, 1].map(|k| {
        let s: i64 = case
            .vertices
            .iter()
            .zip(&case.weights)
            .map(|(v, w)| v[k] * w)
            .sum();
        q(s, total)
    });
    let part = Part::from_vertices(vertices, Some(com), None).expect("a valid part");
    Task {
        name: "boundary_complete".into(),
        description: None,
        part,
        friction: case.mu.map(|(n, d)| q(n, d)),
        palm_length_mm: [q(100, 1), q(100, 1)],
        start_edge: 0,
        goal_edge: 0,
        margins: Margins::default(),
        table: None,
    }
}

/// The order of `a` and `b` counter-clockwise from `start` (`start` itself first).
fn along(start: &Angle, a: &Angle, b: &Angle) -> Ordering {
    (a < start).cmp(&(b < start)).then_with(|| a.cmp(b))
}

/// A rational angle strictly inside the counter-clockwise arc `(lo, hi)`, close to `lo`.
fn near_start(lo: &Angle, hi: &Angle) -> Angle {
    let mut m = lo.rational_between(hi);
    for _ in 0..PUSH {
        m = match (lo, m.rational_tan_half()) {
            // From 180°, `rational_between` steps by whole units: double the tan-half instead.
            (Angle::HalfTurn, Some(t)) if t < &Q::zero() => Angle::from_tan_half(t * q(2, 1)),
            _ => lo.rational_between(&m),
        };
    }
    m
}

/// A rational angle strictly inside the counter-clockwise arc `(lo, hi)`, close to `hi`.
fn near_end(lo: &Angle, hi: &Angle) -> Angle {
    let mut m = lo.rational_between(hi);
    for _ in 0..PUSH {
        m = match (hi, m.rational_tan_half()) {
            // Up to 180°: double the tan-half.
            (Angle::HalfTurn, Some(t)) if t > &Q::zero() => Angle::from_tan_half(t * q(2, 1)),
            // The arc from m to hi passes through 180°: step over it first.
            _ if &m >= hi => Angle::HalfTurn.rational_between(hi),
            _ => m.rational_between(hi),
        };
    }
    m
}

/// The exact midpoint of a short counter-clockwise arc between two rational angles, in the
/// tan-half chart, or in the chart `u = −1/t` (0 at 180°) when the arc holds 180°.
fn midpoint(a: &Angle, b: &Angle) -> Angle {
    fn t(x: &Angle) -> Option<&Q> {
        x.projective_rational_tan_half().expect("a rational angle")
    }
    match (t(a), t(b)) {
        (Some(x), Some(y)) if x < y => Angle::from_tan_half((x + y) / q(2, 1)),
        (ta, tb) => {
            let u = |t: Option<&Q>| t.map_or(Q::zero(), |t| -Q::one() / t);
            let m = (u(ta) + u(tb)) / q(2, 1);
            if m.is_zero() {
                Angle::HalfTurn
            } else {
                Angle::from_tan_half(-Q::one() / m)
            }
        }
    }
}

/// The label and contacts at `(φ₁, φ₂)`, decided by the mechanics on a fresh scene, exactly.
type Decided = (StaticLabel, Vec<ContactKind>);

struct Checker<'a> {
    task: &'a Task,
    theta: Angle,
    slice: &'a Slice,
    /// What was checked, for the report.
    points: usize,
    cut_points: usize,
    cuts_on_vertical_lines: usize,
    irrational_cuts: usize,
    label_changes: usize,
}

fn text(a: &Angle) -> String {
    match a.projective_rational_tan_half() {
        Some(Some(t)) => format!("tan/2 = {t} ({:.6}°)", a.to_degrees()),
        Some(None) => "180°".into(),
        None => format!("{a} ({:.6}°)", a.to_degrees()),
    }
}

impl Checker<'_> {
    fn decide(&self, p1: &Angle, p2: &Angle) -> Decided {
        let scene = Scene::two_palms(self.task, self.theta.clone(), p1.clone(), p2.clone())
            .expect("rational angles");
        let out = scene.static_outcome_by(KernelChoice::Exact);
        (out.label(), out.contacts)
    }

    fn locate(&self, p1: &Angle, p2: &Angle) -> Result<Location, TestCaseError> {
        self.slice.locate(p1, p2).map_err(|e| {
            TestCaseError::fail(format!("locate({}, {}) failed: {e}", text(p1), text(p2)))
        })
    }

    /// A point built inside cell `cell`: its directly decided label and contacts must be the
    /// cell's, and point location must find the cell.
    fn in_cell(&mut self, cell: usize, p1: &Angle, p2: &Angle) -> Result<(), TestCaseError> {
        self.points += 1;
        let c = &self.slice.cells[cell];
        let (a, b) = self.slice.rectangles[c.rect].pair;
        let (label, contacts) = self.decide(p1, p2);
        prop_assert_eq!(
            &contacts,
            &[ContactKind::Vertex(a), ContactKind::Vertex(b)],
            "contacts at ({}, {}) in cell {}",
            text(p1),
            text(p2),
            cell
        );
        prop_assert_eq!(
            label,
            c.label,
            "the label at ({}, {}) differs from cell {}'s (rectangle {:?}, strip {}, index {})",
            text(p1),
            text(p2),
            cell,
            (a, b),
            c.strip,
            c.index
        );
        let at = self.locate(p1, p2)?;
        prop_assert_eq!(
            at,
            Location::Cell(cell),
            "point location at ({}, {})",
            text(p1),
            text(p2)
        );
        Ok(())
    }

    /// Where the bounds of strip `j` of rectangle `ri` lie over the φ₁ value `x` (in the closed
    /// strip), from the lower side up.
    fn fibre(&self, ri: usize, j: usize, x: &Angle) -> Result<Vec<Angle>, TestCaseError> {
        let r = &self.slice.rectangles[ri];
        let s = &r.strips[j];
        let mut ys = Vec::with_capacity(s.bounds.len());
        for b in &s.bounds {
            ys.push(match b {
                Bound::Lower => r.y_arc.0.clone(),
                Bound::Upper => r.y_arc.1.clone(),
                Bound::Curve(k) => r
                    .curve_over(*k, x)
                    .map_err(|e| TestCaseError::fail(format!("curve_over: {e}")))?
                    .ok_or_else(|| {
                        TestCaseError::fail(format!(
                            "curve {k} of rectangle {:?} is not over {} in strip {j}",
                            r.pair,
                            text(x)
                        ))
                    })?,
            });
        }
        Ok(ys)
    }

    /// Either side of every boundary: fibres inside each strip, points at both ends and in
    /// the middle of each cell's interval.
    fn strips(&mut self) -> Result<(), TestCaseError> {
        for ri in 0..self.slice.rectangles.len() {
            for j in 0..self.slice.rectangles[ri].strips.len() {
                let s = &self.slice.rectangles[ri].strips[j];
                let (from, to) = s.x_range.clone();
                let xs = [
                    near_start(&from, &to),
                    from.rational_between(&s.sample),
                    s.sample.clone(),
                    s.sample.rational_between(&to),
                    near_end(&from, &to),
                ];
                let cells = s.cells.clone();
                let start = self.slice.rectangles[ri].y_arc.0.clone();
                for x in &xs {
                    let ys = self.fibre(ri, j, x)?;
                    for w in ys.windows(2) {
                        prop_assert_eq!(
                            along(&start, &w[0], &w[1]),
                            Ordering::Less,
                            "rectangle {:?}, strip {}: the bounds over {} are out of order \
                             ({} then {}): a crossing with no event",
                            self.slice.rectangles[ri].pair,
                            j,
                            text(x),
                            text(&w[0]),
                            text(&w[1])
                        );
                    }
                    // Every curve of the rectangle over x inside its φ₂ range is a bound of
                    // the strip: none is left out of the cells.
                    let r = &self.slice.rectangles[ri];
                    for k in 0..r.curves().len() {
                        let y = r
                            .curve_over(k, x)
                            .map_err(|e| TestCaseError::fail(format!("curve_over: {e}")))?;
                        if let Some(y) = y {
                            prop_assert!(
                                !y.is_strictly_between_ccw(&r.y_arc.0, &r.y_arc.1)
                                    || ys.contains(&y),
                                "rectangle {:?}, strip {}: curve {} ({:?}) passes {} over {} \
                                 but bounds no cell",
                                r.pair,
                                j,
                                k,
                                r.curves()[k].kind,
                                text(&y),
                                text(x)
                            );
                        }
                    }
                    for (i, &cell) in cells.iter().enumerate() {
                        let (lo, hi) = (&ys[i], &ys[i + 1]);
                        for y in [
                            near_start(lo, hi),
                            lo.rational_between(hi),
                            near_end(lo, hi),
                        ] {
                            self.in_cell(cell, x, &y)?;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The open pieces of strip `j`'s cells over the cut `e` (an end of the strip), as
    /// `(lower end, upper end, cell)`: cells whose two bounds meet over `e` are left out.
    fn pieces(
        &self,
        ri: usize,
        j: usize,
        e: &Angle,
    ) -> Result<Vec<(Angle, Angle, usize)>, TestCaseError> {
        let r = &self.slice.rectangles[ri];
        let ys = self.fibre(ri, j, e)?;
        let mut out = Vec::new();
        for (i, &cell) in r.strips[j].cells.iter().enumerate() {
            let (lo, hi) = (&ys[i], &ys[i + 1]);
            let order = along(&r.y_arc.0, lo, hi);
            prop_assert!(
                order != Ordering::Greater,
                "rectangle {:?}: over the cut {} the bounds of strip {} are out of order",
                r.pair,
                text(e),
                j
            );
            if order == Ordering::Less {
                out.push((lo.clone(), hi.clone(), cell));
            }
        }
        Ok(out)
    }

    /// At every cut: on the fibre over each rational event (or 180°) of each rectangle, the
    /// open pieces seen from the strips on either side are the same, the label is constant
    /// along each piece, and, unless the cut is a vertical boundary line (where the label may
    /// be neither side's), it is the label of the cells on both sides.
    fn cuts(&mut self) -> Result<(), TestCaseError> {
        for ri in 0..self.slice.rectangles.len() {
            let (a, b) = self.slice.rectangles[ri].pair;
            for (j, e) in self.slice.rectangles[ri].events.clone().iter().enumerate() {
                let exact = match e {
                    Angle::HalfTurn => Some(Angle::HalfTurn),
                    Angle::TanHalf(t) => t.to_rational().map(Angle::from_tan_half),
                };
                let Some(e) = exact else {
                    self.irrational_cuts += 1;
                    continue;
                };
                let vertical = self.slice.rectangles[ri]
                    .verticals()
                    .iter()
                    .any(|v| e.sign_of(&v.poly, 2) == Sign::Zero);
                self.cuts_on_vertical_lines += usize::from(vertical);
                let (left, right) = (self.pieces(ri, j, &e)?, self.pieces(ri, j + 1, &e)?);
                let ends = |p: &[(Angle, Angle, usize)]| -> Vec<(Angle, Angle)> {
                    p.iter().map(|(l, h, _)| (l.clone(), h.clone())).collect()
                };
                prop_assert_eq!(
                    ends(&left),
                    ends(&right),
                    "rectangle {:?}: the strips either side of the cut {} cut its fibre apart \
                     differently",
                    (a, b),
                    text(&e)
                );
                for ((lo, hi, cl), (_, _, cr)) in left.iter().zip(&right) {
                    let mut seen: Option<(StaticLabel, Angle)> = None;
                    for y in [
                        near_start(lo, hi),
                        lo.rational_between(hi),
                        near_end(lo, hi),
                    ] {
                        self.cut_points += 1;
                        let (label, contacts) = self.decide(&e, &y);
                        prop_assert_eq!(
                            &contacts,
                            &[ContactKind::Vertex(a), ContactKind::Vertex(b)],
                            "contacts on the cut {} at {}",
                            text(&e),
                            text(&y)
                        );
                        let at = self.locate(&e, &y)?;
                        prop_assert_eq!(
                            at,
                            Location::Event { rect: ri },
                            "point location on the cut {} at {}",
                            text(&e),
                            text(&y)
                        );
                        if let Some((first, y0)) = &seen {
                            prop_assert_eq!(
                                label,
                                *first,
                                "rectangle {:?}: on the cut {}{}, the label changes along one \
                                 piece, between {} and {}",
                                (a, b),
                                text(&e),
                                if vertical { " (a vertical line)" } else { "" },
                                text(y0),
                                text(&y)
                            );
                        } else {
                            seen = Some((label, y.clone()));
                        }
                        if !vertical {
                            for cell in [*cl, *cr] {
                                prop_assert_eq!(
                                    label,
                                    self.slice.cells[cell].label,
                                    "rectangle {:?}: on the cut {} at {}, inside cell {}'s \
                                     piece, the label differs from the cell's",
                                    (a, b),
                                    text(&e),
                                    text(&y),
                                    cell
                                );
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// One probe point: its label, decided directly, and where point location puts it.
    fn probe_point(
        &mut self,
        p1: &Angle,
        p2: &Angle,
    ) -> Result<(Decided, Location), TestCaseError> {
        self.points += 1;
        Ok((self.decide(p1, p2), self.locate(p1, p2)?))
    }

    /// A probe point that point location puts in a cell has the cell's label.
    fn agrees(&self, p: &(Angle, Angle), at: &(Decided, Location)) -> Result<(), TestCaseError> {
        if let Location::Cell(c) = at.1 {
            let cell = &self.slice.cells[c];
            let (a, b) = self.slice.rectangles[cell.rect].pair;
            prop_assert_eq!(
                &at.0 .1,
                &[ContactKind::Vertex(a), ContactKind::Vertex(b)],
                "contacts at ({}, {}) in cell {}",
                text(&p.0),
                text(&p.1),
                c
            );
            prop_assert_eq!(
                at.0 .0,
                cell.label,
                "the label at ({}, {}) differs from that of cell {} (rectangle {:?}, strip {}, \
                 index {}), which point location puts it in",
                text(&p.0),
                text(&p.1),
                c,
                self.slice.rectangles[cell.rect].pair,
                cell.strip,
                cell.index
            );
        }
        Ok(())
    }

    /// Two probe points with different labels are never in one cell.
    fn separated(
        &self,
        p: &(Angle, Angle),
        p_at: &(Decided, Location),
        q: &(Angle, Angle),
        q_at: &(Decided, Location),
    ) -> Result<(), TestCaseError> {
        if let (Location::Cell(u), Location::Cell(v)) = (&p_at.1, &q_at.1) {
            prop_assert!(
                u != v || p_at.0 .0 == q_at.0 .0,
                "({}, {}) and ({}, {}) both lie in cell {} (rectangle {:?}) but their labels \
                 differ: {:?} with contacts {:?}, and {:?} with contacts {:?}; the cell's is {:?}",
                text(&p.0),
                text(&p.1),
                text(&q.0),
                text(&q.1),
                u,
                self.slice.rectangles[self.slice.cells[*u].rect].pair,
                p_at.0 .0,
                p_at.0 .1,
                q_at.0 .0,
                q_at.0 .1,
                self.slice.cells[*u].label
            );
        }
        Ok(())
    }

    /// A probe fibre: `fixed` for palm 1 (`phi1_fixed`) or palm 2, the other palm round the
    /// circle through a grid, with bisection wherever neighbouring labels differ.
    fn probe(&mut self, fixed: &Angle, phi1_fixed: bool) -> Result<(), TestCaseError> {
        let point = |m: &Angle| -> (Angle, Angle) {
            if phi1_fixed {
                (fixed.clone(), m.clone())
            } else {
                (m.clone(), fixed.clone())
            }
        };
        let grid: Vec<Angle> = (0..GRID)
            .map(|k| Angle::from_degrees(-180.0 + 360.0 * k as f64 / GRID as f64).angle)
            .collect();
        let mut at = Vec::with_capacity(GRID);
        for g in &grid {
            let p = point(g);
            let p_at = self.probe_point(&p.0, &p.1)?;
            self.agrees(&p, &p_at)?;
            at.push(p_at);
        }
        for k in 0..GRID {
            let l = (k + 1) % GRID;
            if at[k].0 == at[l].0 {
                continue;
            }
            self.label_changes += 1;
            let (mut lo, mut hi) = (grid[k].clone(), grid[l].clone());
            let (mut lo_at, mut hi_at) = (at[k].clone(), at[l].clone());
            for _ in 0..BISECT {
                let m = midpoint(&lo, &hi);
                let p = point(&m);
                let m_at = self.probe_point(&p.0, &p.1)?;
                self.separated(&point(&lo), &lo_at, &p, &m_at)?;
                self.separated(&p, &m_at, &point(&hi), &hi_at)?;
                self.agrees(&p, &m_at)?;
                if m_at.0 == lo_at.0 {
                    (lo, lo_at) = (m, m_at);
                } else {
                    (hi, hi_at) = (m, m_at);
                }
            }
        }
        Ok(())
    }

    fn probes(&mut self, shift: i64) -> Result<(), TestCaseError> {
        let shift = shift as f64;
        for k in 0..PROBES {
            // Fibres spread round the circle, moved by the case (exact rational tan-halves
            // near these degrees), and palm 1 at exactly 180° once.
            let deg = 360.0 * k as f64 / PROBES as f64;
            let x = if k == 0 {
                Angle::HalfTurn
            } else {
                Angle::from_degrees(deg + 2.5 * shift + 1.0).angle
            };
            let y = Angle::from_degrees(deg - 3.5 * shift + 7.0).angle;
            self.probe(&x, true)?;
            self.probe(&y, false)?;
        }
        Ok(())
    }
}

/// What one case checked.
#[derive(Clone, Debug, Default)]
struct Counts {
    cells: usize,
    points: usize,
    rational_cuts: usize,
    cut_points: usize,
    cuts_on_vertical_lines: usize,
    irrational_cuts: usize,
    label_changes: usize,
}

/// The whole property for one case.
fn check(case: &Case) -> Result<Counts, TestCaseError> {
    let task = task_of(case);
    let theta = Angle::from_tan_half(q(case.theta.0, case.theta.1));
    let slice = Slice::new(&task, theta.clone())
        .map_err(|e| TestCaseError::fail(format!("Slice::new failed: {e}")))?;
    let mut c = Checker {
        task: &task,
        theta,
        slice: &slice,
        points: 0,
        cut_points: 0,
        cuts_on_vertical_lines: 0,
        irrational_cuts: 0,
        label_changes: 0,
    };
    // Each cell's own sample, decided afresh.
    for cell in &slice.cells {
        let (s1, s2) = cell.sample.clone();
        c.in_cell(cell.id, &s1, &s2)?;
    }
    c.strips()?;
    c.cuts()?;
    c.probes(case.probe_shift)?;
    let events: usize = slice.rectangles.iter().map(|r| r.events.len()).sum();
    Ok(Counts {
        cells: slice.cells.len(),
        points: c.points,
        rational_cuts: events - c.irrational_cuts,
        cut_points: c.cut_points,
        cuts_on_vertical_lines: c.cuts_on_vertical_lines,
        irrational_cuts: c.irrational_cuts,
        label_changes: c.label_changes,
    })
}

/// `TWOPALM_BOUNDARY_CASES`, else `PROPTEST_CASES`, else 48.
fn cases() -> u32 {
    ["TWOPALM_BOUNDARY_CASES", "PROPTEST_CASES"]
        .iter()
        .find_map(|v| std::env::var(v).ok().and_then(|s| s.parse().ok()))
        .unwrap_or(48)
}

fn seed() -> u64 {
    std::env::var("PROPTEST_RNG_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x7061_6c6d_3331)
}

#[test]
fn the_label_is_constant_on_every_cell_and_changes_only_across_boundaries() {
    let config = ProptestConfig {
        cases: cases(),
        rng_seed: RngSeed::Fixed(seed()),
        failure_persistence: None,
        max_shrink_iters: 200,
        ..ProptestConfig::default()
    };
    let mut runner = TestRunner::new(config);
    let done = std::sync::Mutex::new(Vec::new());
    let started = std::time::Instant::now();
    let result = runner.run(&case(), |case| {
        let t = std::time::Instant::now();
        let counts = check(&case)?;
        done.lock().unwrap().push((case, counts, t.elapsed()));
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let done = done.into_inner().unwrap();
    let mut total = Counts::default();
    for (case, c, t) in &done {
        println!(
            "{:?} (weights {:?}), μ {:?}, tan(θ/2) = {}/{}: {} cells, {} points; {} rational \
             cuts ({} on vertical lines), {} points on them; {} irrational cuts approached; {} \
             label changes bisected; {:.2} s",
            case.vertices,
            case.weights,
            case.mu,
            case.theta.0,
            case.theta.1,
            c.cells,
            c.points,
            c.rational_cuts,
            c.cuts_on_vertical_lines,
            c.cut_points,
            c.irrational_cuts,
            c.label_changes,
            t.as_secs_f64()
        );
        total.cells += c.cells;
        total.points += c.points;
        total.rational_cuts += c.rational_cuts;
        total.cut_points += c.cut_points;
        total.cuts_on_vertical_lines += c.cuts_on_vertical_lines;
        total.irrational_cuts += c.irrational_cuts;
        total.label_changes += c.label_changes;
    }
    println!(
        "{} cases in {:.1} s: {total:?}",
        done.len(),
        started.elapsed().as_secs_f64()
    );
    // Not vacuous: labels change along every case's probes, and with the default cases
    // (measured: 4050 label changes bisected; 254 rational cuts, 16 off the vertical lines)
    // cuts are visited on and off the vertical lines.
    assert!(total.label_changes >= done.len(), "{total:?}");
    if done.len() >= 48 {
        assert!(total.cuts_on_vertical_lines > 0, "{total:?}");
        assert!(
            total.rational_cuts > total.cuts_on_vertical_lines,
            "{total:?}"
        );
    }
}
