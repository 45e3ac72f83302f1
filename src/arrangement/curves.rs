//! The curves of one vertex-pair rectangle, and the exact questions the decomposition asks of
//! them: where they cross, where they leave the rectangle, where they lie over a given φ₁.
//!
//! Every curve that depends on φ₂ is, over each φ₁, a pair of antipodal points of the φ₂ circle
//! (a cone edge, or a palm normal, pointing along or against a fixed direction). A vertex's φ₂
//! range is shorter than a half turn, so inside one rectangle such a curve is the graph of a
//! continuous function of φ₁ where it is present at all.
//!
//! In `t₂ = tan(φ₂/2)` such a curve reads `c₂(t₁)·(t₂² − 1) + c₁(t₁)·t₂ = 0`: antipodal roots
//! multiply to −1. In `u = tan φ₂ = 2t₂/(1 − t₂²)` it is the single Möbius relation
//! `c₁·u − 2c₂ = 0`, so two curves meet (their antipodal pairs coincide) exactly where the 2×2
//! determinant `c₁c₂' − c₂c₁'` vanishes: a polynomial of degree at most 4 in `t₁` with simple
//! roots, where the resultant in `t₂` would be its square.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

use crate::algebra::{Algebraic, Angle, BiPoly, Bounded, Interval, Scalar, Sign, ZPoly};
use crate::mechanics::{Boundary, BoundaryKind, Scene};

use super::error::DecompositionError;

/// A boundary curve that depends on φ₂: over each φ₁ it is at most one point of the
/// rectangle's φ₂ range.
#[derive(Clone, Debug)]
pub struct Curve {
    /// Which boundary it is.
    pub kind: BoundaryKind,
    /// The polynomial in `(t₁, t₂)` with vertical-line factors removed.
    pub poly: BiPoly,
    /// Formal degrees in `t₁` and `t₂`.
    pub degrees: (usize, usize),
}

/// A vertical line: a polynomial in `t₁` alone whose roots are boundaries.
#[derive(Clone, Debug)]
pub struct Vertical {
    /// Which boundary it comes from.
    pub kind: BoundaryKind,
    /// The polynomial in `t₁`.
    pub poly: ZPoly,
}

/// One side of the rectangle in φ₂, as a polynomial in `t₂` (formal degree 2).
#[derive(Clone, Debug)]
pub(crate) struct RectSide {
    pub(crate) poly: ZPoly,
}

/// All curves of one rectangle, with their pairwise meeting polynomials.
#[derive(Clone, Debug)]
pub(crate) struct RectCurves {
    pub(crate) curves: Vec<Curve>,
    pub(crate) verticals: Vec<Vertical>,
    /// `pair[k][l]` (k < l): where curves k and l meet, with its formal degree in t₁.
    pair: Vec<Vec<(ZPoly, usize)>>,
    /// `side[k][s]`: where curve k meets side s, with its formal degree.
    side: Vec<[(ZPoly, usize); 2]>,
    /// Each curve's Möbius form `(c₁, c₂)`: over t₁ it points along `±(c₁, 2c₂)`.
    forms: Vec<(ZPoly, ZPoly)>,
}

/// The Möbius form `(c₁, c₂)` of an antipodal polynomial `c₂·(y² − 1) + c₁·y` in `y`.
fn mobius(p: &BiPoly) -> Result<(ZPoly, ZPoly), DecompositionError> {
    let (c0, c1, c2) = (p.coeff_y(0), p.coeff_y(1), p.coeff_y(2));
    if p.degree_y().unwrap_or(0) > 2 || &c0 + &c2 != ZPoly::default() {
        return Err(DecompositionError::Algebra(
            "a φ₂ curve without antipodal roots",
        ));
    }
    Ok((c1, c2))
}

/// Where two antipodal curves meet: `c₁c₂' − c₂c₁'` (the resultant of their Möbius forms).
fn meeting(p: &(ZPoly, ZPoly), q: &(ZPoly, ZPoly)) -> ZPoly {
    ZPoly::mul_sub(&p.0, &q.1, &p.1, &q.0)
}

/// A polynomial in `t₁` whose roots are events of a rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Source {
    /// Vertical line `i`.
    Vertical(usize),
    /// Where curves `k < l` meet.
    Pair(usize, usize),
    /// Where curve `k` meets side `s` (0 the lower, 1 the upper).
    Side(usize, usize),
}

/// Where something lies on the rectangle's φ₂ range: a side, or a curve.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Bound {
    /// The lower side (the surface starts touching this vertex).
    Lower,
    /// Curve `k` of the rectangle.
    Curve(usize),
    /// The upper side.
    Upper,
}

fn y_only(b: &BiPoly) -> ZPoly {
    ZPoly::new(
        (0..=b.degree_y().unwrap_or(0))
            .map(|j| b.coeff_y(j).coeff(0))
            .collect(),
    )
}

impl RectCurves {
    /// The curves of rectangle `(a, b)`, from the scene's boundary set (cached in the scene,
    /// where the motions along the slice find it again). `lower_neighbour` and
    /// `upper_neighbour` are the vertices palm 2 moves to across the lower and upper sides.
    pub(crate) fn new(scene: &Scene, a: usize, b: usize) -> Result<RectCurves, DecompositionError> {
        let n = scene.part().len();
        let mut curves = Vec::new();
        let mut verticals = Vec::new();
        let mut sides: [Option<RectSide>; 2] = [None, None];
        // The critical curve of palm 1's edge σ and palm 2's edge τ is −(a_σ(t₁)·e_τy(t₂) +
        // b_σ(t₁)·e_τx(t₂)) (see `Scene::boundary_set`), and for either τ its coefficients in t₂
        // span the same rational combinations of a_σ and b_σ: their content, a primitive gcd
        // with a positive leading coefficient, depends on σ alone. Found once for each σ.
        let mut contents: [Option<ZPoly>; 2] = [None, None];
        for Boundary {
            kind,
            poly,
            degrees,
        } in scene.boundary_set_shared(a, b).iter().cloned()
        {
            match kind {
                BoundaryKind::CriticalCurve { edge1, .. } => {
                    let content = contents[edge1 as usize]
                        .get_or_insert_with(|| poly.content_x())
                        .clone();
                    debug_assert_eq!(content, poly.content_x());
                    if !content.is_constant() && !content.is_zero() {
                        verticals.push(Vertical {
                            kind,
                            poly: content.clone(),
                        });
                    }
                    // A constant content is 1 (it is primitive): nothing to divide by.
                    let rest = if content.is_zero() || content.is_constant() {
                        poly
                    } else {
                        poly.div_x(&content)
                            .ok_or(DecompositionError::Algebra("content division"))?
                    };
                    // The factor c(t₁) takes its own degree; what vanishes at t₁ = ∞ stays here.
                    let dx = degrees.0 - content.degree().unwrap_or(0).min(degrees.0);
                    if rest.degree_y().unwrap_or(0) > 0 {
                        curves.push(Curve {
                            kind,
                            poly: rest,
                            degrees: (dx, degrees.1),
                        });
                    }
                }
                BoundaryKind::EdgeThroughOtherContact { surface: 0, .. } => {
                    verticals.push(Vertical {
                        kind,
                        poly: poly.coeff_y(0),
                    });
                }
                BoundaryKind::EdgeThroughOtherContact { .. } => {
                    if !poly.is_zero() {
                        curves.push(Curve {
                            kind,
                            poly,
                            degrees,
                        });
                    }
                }
                BoundaryKind::ContactChange {
                    surface: 1,
                    neighbour,
                } => {
                    let s = RectSide {
                        poly: y_only(&poly),
                    };
                    if neighbour == (b + n - 1) % n {
                        sides[0] = Some(s);
                    } else {
                        sides[1] = Some(s);
                    }
                }
                BoundaryKind::ContactChange { .. } | BoundaryKind::ContactOnComVertical { .. } => {}
            }
        }
        let [Some(lower), Some(upper)] = sides else {
            return Err(DecompositionError::Algebra("a rectangle side is missing"));
        };
        // Every pair's meeting polynomial, computed once: it finds the curves that coincide
        // (one boundary: keep the first) and then where the kept ones cross.
        let all_forms = curves
            .iter()
            .map(|c| mobius(&c.poly))
            .collect::<Result<Vec<_>, _>>()?;
        let mut all_pairs: Vec<Vec<ZPoly>> = (0..curves.len())
            .map(|i| {
                (0..curves.len())
                    .map(|j| {
                        if j > i {
                            meeting(&all_forms[i], &all_forms[j])
                        } else {
                            ZPoly::default()
                        }
                    })
                    .collect()
            })
            .collect();
        let kept: Vec<usize> = (0..curves.len()).fold(Vec::new(), |mut kept, j| {
            if !kept.iter().any(|&i: &usize| all_pairs[i][j].is_zero()) {
                kept.push(j);
            }
            kept
        });
        let forms: Vec<(ZPoly, ZPoly)> = kept.iter().map(|&i| all_forms[i].clone()).collect();
        let degrees: Vec<usize> = kept.iter().map(|&i| curves[i].degrees.0).collect();
        let pair = (0..kept.len())
            .map(|k| {
                (0..kept.len())
                    .map(|l| {
                        if l > k {
                            let poly = std::mem::take(&mut all_pairs[kept[k]][kept[l]]);
                            (poly, degrees[k] + degrees[l])
                        } else {
                            (ZPoly::default(), 0)
                        }
                    })
                    .collect()
            })
            .collect();
        let curves: Vec<Curve> = curves
            .into_iter()
            .enumerate()
            .filter(|(i, _)| kept.contains(i))
            .map(|(_, c)| c)
            .collect();
        let side_forms = [
            mobius(&BiPoly::from_y(&lower.poly))?,
            mobius(&BiPoly::from_y(&upper.poly))?,
        ];
        let side = (0..curves.len())
            .map(|k| [0, 1].map(|s| (meeting(&forms[k], &side_forms[s]), curves[k].degrees.0)))
            .collect();
        Ok(RectCurves {
            curves,
            verticals,
            pair,
            side,
            forms,
        })
    }

    /// Every φ₁ in the open arc `x_arc` where the rectangle's structure may change: vertical
    /// lines, crossings of two curves, curves meeting a side, and 180°; in order, each with the
    /// polynomials found to vanish there.
    pub(crate) fn events(
        &self,
        x_arc: &(Angle, Angle),
        y_arc: &(Angle, Angle),
    ) -> (Vec<Angle>, Vec<Vec<Source>>) {
        let mut out: Vec<Angle> = Vec::new();
        let mut sources: Vec<Vec<Source>> = Vec::new();
        // Each root goes in at its place (an equal one already there stays, with this source
        // added), so that equal events from several polynomials are compared once.
        let mut add = |p: &ZPoly, formal: usize, source: Source, keep: &dyn Fn(&Angle) -> bool| {
            for r in Angle::roots_in_arc(p, formal, &x_arc.0, &x_arc.1) {
                if keep(&r) {
                    match out.binary_search_by(|e| cmp_along(&x_arc.0, e, &r)) {
                        Ok(i) => sources[i].push(source),
                        Err(i) => {
                            out.insert(i, r);
                            sources.insert(i, vec![source]);
                        }
                    }
                }
            }
        };
        for (i, v) in self.verticals.iter().enumerate() {
            add(&v.poly, 2, Source::Vertical(i), &|_| true);
        }
        let ends = [direction_enclosure(&y_arc.0), direction_enclosure(&y_arc.1)];
        for (k, row) in self.pair.iter().enumerate() {
            for (l, (r, d)) in row.iter().enumerate().skip(k + 1) {
                // Two curves whose antipodal pairs coincide outside the vertex's φ₂ range
                // change nothing in the rectangle.
                add(r, *d, Source::Pair(k, l), &|x| {
                    !self.certainly_outside(k, x, &ends)
                });
            }
        }
        for (k, pair) in self.side.iter().enumerate() {
            for (s, (r, d)) in pair.iter().enumerate() {
                add(r, *d, Source::Side(k, s), &|_| true);
            }
        }
        (out, sources)
    }

    /// Whether curve `k`'s antipodal pair over `x` certainly misses the closed φ₂ arc whose
    /// ends point along `ends`: decided in f64 interval arithmetic, `false` when unsure.
    fn certainly_outside(&self, k: usize, x: &Angle, ends: &[[Interval; 2]; 2]) -> bool {
        let (c1, c2) = &self.forms[k];
        let d = match x {
            Angle::HalfTurn => [
                Interval::from_bigint(&c1.coeff(self.curves[k].degrees.0)),
                Interval::from_bigint(&c2.coeff(self.curves[k].degrees.0)),
            ],
            Angle::TanHalf(t) => {
                let e = t.enclosure();
                [c1.eval_interval(e), c2.eval_interval(e)]
            }
        };
        let d = [d[0], d[1] * Interval::point(2.0)];
        let cross = |a: &[Interval; 2], b: &[Interval; 2]| a[0] * b[1] - a[1] * b[0];
        // Inside the closed arc (shorter than a half turn) from e₀ to e₁ means
        // cross(e₀, v) ≥ 0 and cross(v, e₁) ≥ 0.
        let misses = |v: &[Interval; 2]| {
            cross(&ends[0], v).sign() == Some(Sign::Negative)
                || cross(v, &ends[1]).sign() == Some(Sign::Negative)
        };
        misses(&d) && misses(&[-d[0], -d[1]])
    }

    /// The direction of curve `k`'s point over the rational φ₁ with tan-half pair `h`, within
    /// the closed φ₂ arc `arc`, if the curve is there.
    pub(crate) fn direction_over(
        &self,
        k: usize,
        h: &[BigInt; 2],
        arc: &[Direction; 2],
    ) -> Option<Direction> {
        let (c1, c2) = &self.forms[k];
        let dx = self.curves[k].degrees.0;
        let d = [hom_eval(c1, dx, h), BigInt::from(2) * hom_eval(c2, dx, h)];
        if d[0].is_zero() && d[1].is_zero() {
            return None;
        }
        if in_closed_arc(&d, arc) {
            return Some(d);
        }
        // The antipode, negated only when it is needed.
        let [x, y] = d;
        Some([-x, -y]).filter(|v| in_closed_arc(v, arc))
    }

    /// Whether two bounds (sides or curves) meet over the φ₁ value `x`, where the polynomials
    /// `known` are known to vanish (the sources of an event): decided exactly either way.
    pub(crate) fn meet(&self, u: Bound, v: Bound, x: &Angle, known: &[Source]) -> bool {
        let zero = |source: Source, (r, d): &(ZPoly, usize)| {
            known.contains(&source) || x.sign_of(r, *d) == Sign::Zero
        };
        match (u.min(v), u.max(v)) {
            (Bound::Curve(k), Bound::Curve(l)) if k != l => {
                zero(Source::Pair(k, l), &self.pair[k][l])
            }
            (Bound::Lower, Bound::Curve(k)) => zero(Source::Side(k, 0), &self.side[k][0]),
            (Bound::Curve(k), Bound::Upper) => zero(Source::Side(k, 1), &self.side[k][1]),
            (a, b) => a == b,
        }
    }

    /// The point of curve `k` over the φ₁ value `x` inside the closed φ₂ arc, if there is one.
    pub(crate) fn point_over(
        &self,
        k: usize,
        x: &Angle,
        y_arc: &(Angle, Angle),
    ) -> Result<Option<Angle>, DecompositionError> {
        let c = &self.curves[k];
        let inside = |y: &Angle| {
            y == &y_arc.0 || y == &y_arc.1 || y.is_strictly_between_ccw(&y_arc.0, &y_arc.1)
        };
        let exact_fibre = |p: ZPoly| -> Vec<Angle> {
            Angle::roots_of(&p, c.degrees.1)
                .into_iter()
                .filter(inside)
                .collect()
        };
        let found = match x {
            Angle::HalfTurn => exact_fibre(c.poly.at_x_infinity(c.degrees.0)),
            Angle::TanHalf(t) => match t.as_rational() {
                Some(r) => exact_fibre(c.poly.eval_x(r)),
                None => fibre_over_algebraic(c, t, inside)?,
            },
        };
        match found.as_slice() {
            [] => Ok(None),
            [y] => Ok(Some(y.clone())),
            _ => Err(DecompositionError::Algebra(
                "a curve meets a vertex range twice over one φ₁",
            )),
        }
    }
}

/// A point of the φ₂ circle over a fixed φ₁ = x, as a direction. Over a rational x it is an
/// integer vector (see [`RectCurves::direction_over`]); over an irrational x a vector of
/// polynomials in t₁ (formal degree `deg`) evaluated at x, so with coordinates in ℚ(x):
/// comparing two points is then the sign of one polynomial at x, with no fibre polynomial to
/// build and no root to isolate.
#[derive(Clone, Debug)]
pub(crate) enum FibrePoint {
    /// Over a rational φ₁.
    Exact(Direction),
    /// Over an irrational φ₁.
    Over { v: [ZPoly; 2], deg: usize },
}

impl FibrePoint {
    /// The sign of `self × other` over x (both over the same x): positive when `other` lies
    /// less than a half turn counter-clockwise of `self`.
    pub(crate) fn cross(&self, other: &FibrePoint, x: &Angle) -> Sign {
        let over = |p: &FibrePoint| match p {
            FibrePoint::Exact(d) => (d.clone().map(ZPoly::constant), 0),
            FibrePoint::Over { v, deg } => (v.clone(), *deg),
        };
        match (self, other) {
            (FibrePoint::Exact(a), FibrePoint::Exact(b)) => cross(a, b),
            _ => {
                let ((u, du), (v, dv)) = (over(self), over(other));
                x.sign_of(&ZPoly::mul_sub(&u[0], &v[1], &u[1], &v[0]), du + dv)
            }
        }
    }
}

impl RectCurves {
    /// Curve `k`'s point over `x` inside the closed φ₂ arc whose ends point along `arc`, if it
    /// has one there: of its antipodal pair `±(c₁, 2c₂)` over `x`, the one in the arc. The
    /// same point as [`RectCurves::point_over`] finds, as a direction.
    pub(crate) fn fibre_point(
        &self,
        k: usize,
        x: &Angle,
        arc: &[Direction; 2],
    ) -> Option<FibrePoint> {
        if let Some(h) = pair_of(x) {
            return self.direction_over(k, &h, arc).map(FibrePoint::Exact);
        }
        let (c1, c2) = &self.forms[k];
        let deg = self.curves[k].degrees.0;
        let d = FibrePoint::Over {
            v: [c1.clone(), c2.scale(&BigInt::from(2))],
            deg,
        };
        let [from, to] = arc.clone().map(FibrePoint::Exact);
        // d is in the closed arc when from × d ≥ 0 and d × to ≥ 0, and −d when both are ≤ 0.
        // Both zero would make d parallel to both ends of an arc shorter than a half turn:
        // d vanishes over x, and the curve has no point there.
        match (from.cross(&d, x), d.cross(&to, x)) {
            (Sign::Zero, Sign::Zero) => None,
            (s, t) if s != Sign::Negative && t != Sign::Negative => Some(d),
            (s, t) if s != Sign::Positive && t != Sign::Positive => Some(FibrePoint::Over {
                v: [-c1, c2.scale(&BigInt::from(-2))],
                deg,
            }),
            _ => None,
        }
    }
}

/// A direction: a nonzero integer vector standing for the angle it points at. Fibre points over
/// rational φ₁ are directions, exactly, with no square roots: comparing two is the sign of a
/// cross product.
pub type Direction = [BigInt; 2];

/// The sign of `a × b`: in `i128` when every entry fits an `i64` (each product is then below
/// 2¹²⁶ in magnitude, so neither it nor the difference overflows), else by f64 with a certified
/// error bound when that decides, in big integers otherwise.
pub(crate) fn cross(a: &Direction, b: &Direction) -> Sign {
    let small = |x: &BigInt| x.to_i64().map(i128::from);
    if let (Some(a0), Some(a1), Some(b0), Some(b1)) =
        (small(&a[0]), small(&a[1]), small(&b[0]), small(&b[1]))
    {
        return Sign::from_ordering((a0 * b1).cmp(&(a1 * b0)));
    }
    let f = |x: &BigInt| <Bounded as Scalar>::from_integer(x);
    if let Some(s) = (f(&a[0]) * f(&b[1]) - f(&a[1]) * f(&b[0])).sign() {
        return s;
    }
    Sign::from(&(&a[0] * &b[1] - &a[1] * &b[0]))
}

/// The homogeneous integer tan-half pair `(c, d)` of a rational angle: `(q, p)` for
/// `tan(φ/2) = p/q`, `(0, 1)` for 180°; `None` for an irrational angle.
pub(crate) fn pair_of(x: &Angle) -> Option<[BigInt; 2]> {
    match x {
        Angle::HalfTurn => Some([BigInt::zero(), BigInt::from(1)]),
        Angle::TanHalf(t) => t
            .as_rational()
            .map(|r| [r.denom().clone(), r.numer().clone()]),
    }
}

/// The direction `(c² − d², 2cd)` of a homogeneous tan-half pair.
pub(crate) fn pair_direction(h: &[BigInt; 2]) -> Direction {
    let [c, d] = h;
    [c * c - d * d, BigInt::from(2) * c * d]
}

/// `Σ aⱼ dʲ c^(deg−j)`: the value of `p` (formal degree `deg`) at the pair `(c, d)`, times
/// `c^deg`.
fn hom_eval(p: &ZPoly, deg: usize, h: &[BigInt; 2]) -> BigInt {
    if let Some(v) = hom_eval_small(p, deg, h) {
        return BigInt::from(v);
    }
    let [c, d] = h;
    let mut acc = BigInt::zero();
    for j in (0..=deg).rev() {
        acc = acc * d + p.coeff(j) * num_traits::pow(c.clone(), deg - j);
    }
    acc
}

/// [`hom_eval`] in checked `i128` arithmetic, when the inputs fit an `i64` and nothing
/// overflows (the usual case: strip samples are short dyadics).
fn hom_eval_small(p: &ZPoly, deg: usize, h: &[BigInt; 2]) -> Option<i128> {
    let (c, d) = (i128::from(h[0].to_i64()?), i128::from(h[1].to_i64()?));
    // The curves' formal degrees in t₁ are at most 4.
    let mut c_pows = [1i128; 9];
    let c_pows = c_pows.get_mut(..=deg)?;
    for i in 1..=deg {
        c_pows[i] = c_pows[i - 1].checked_mul(c)?;
    }
    let mut acc = 0i128;
    for j in (0..=deg).rev() {
        let a = p
            .coeffs()
            .get(j)
            .map_or(Some(0), |a| a.to_i64())
            .map(i128::from)?;
        acc = acc
            .checked_mul(d)?
            .checked_add(a.checked_mul(c_pows[deg - j])?)?;
    }
    Some(acc)
}

/// Whether `d` lies in the closed arc from `arc[0]` counter-clockwise to `arc[1]` (shorter than a
/// half turn).
fn in_closed_arc(d: &Direction, arc: &[Direction; 2]) -> bool {
    cross(&arc[0], d) != Sign::Negative && cross(d, &arc[1]) != Sign::Negative
}

/// Whether `d` lies strictly inside the arc.
pub(crate) fn strictly_inside(d: &Direction, arc: &[Direction; 2]) -> bool {
    cross(&arc[0], d) == Sign::Positive && cross(d, &arc[1]) == Sign::Positive
}

/// A rational-tan-half angle pointing strictly between the directions `u` and `v` (`v` less
/// than a half turn counter-clockwise of `u`): an f64 guess at the bisector, rounded to the
/// shortest dyadic that still checks out exactly.
pub(crate) fn angle_between(u: &Direction, v: &Direction) -> Angle {
    let f = |x: &BigInt| num_traits::ToPrimitive::to_f64(x).unwrap_or(0.0);
    let (au, mut av) = (f(&u[1]).atan2(f(&u[0])), f(&v[1]).atan2(f(&v[0])));
    if av <= au {
        av += std::f64::consts::TAU;
    }
    let t = ((au + av) / 4.0).tan();
    if t.is_finite() {
        let arc = [u.clone(), v.clone()];
        let small_arc = [&u[0], &u[1], &v[0], &v[1]].map(|x| x.to_i64().map(i128::from));
        let mut scale = 1.0f64;
        for k in 0..64u32 {
            let m = (t * scale).round();
            // The candidate m/2ᵏ in lowest terms, in integers when they are small.
            if let (true, [Some(u0), Some(u1), Some(v0), Some(v1)]) =
                (m.abs() < 9.0e15 && k < 62, small_arc)
            {
                let m = m as i64;
                let shift = m.trailing_zeros().min(k);
                let (num, den) = (i128::from(m >> shift), 1i128 << (k - shift));
                if let Some(inside) = strictly_inside_small(num, den, [u0, u1], [v0, v1]) {
                    if inside {
                        // Already in lowest terms: den is a power of two and num odd (or
                        // den = 1).
                        let q = BigRational::new_raw(num.into(), den.into());
                        return Angle::from_tan_half(q);
                    }
                    scale *= 2.0;
                    continue;
                }
            }
            if let Some(q) = crate::algebra::f64_to_rational(m / scale) {
                let h = [q.denom().clone(), q.numer().clone()];
                if strictly_inside(&pair_direction(&h), &arc) {
                    return Angle::from_tan_half(q);
                }
            }
            scale *= 2.0;
        }
    }
    // The exact way, through the tan-halves of both directions.
    let q = |x: &BigInt| BigRational::from_integer(x.clone());
    Angle::from_direction(&q(&u[0]), &q(&u[1]))
        .rational_between(&Angle::from_direction(&q(&v[0]), &q(&v[1])))
}

/// [`strictly_inside`] for the direction of the tan-half `num/den` (`den > 0`) and the arc
/// from `u` to `v`, in checked `i128` arithmetic; `None` on overflow.
fn strictly_inside_small(num: i128, den: i128, u: [i128; 2], v: [i128; 2]) -> Option<bool> {
    let d = [
        den.checked_mul(den)?.checked_sub(num.checked_mul(num)?)?,
        num.checked_mul(den)?.checked_mul(2)?,
    ];
    let cross = |a: [i128; 2], b: [i128; 2]| -> Option<Sign> {
        let (x, y) = (a[0].checked_mul(b[1])?, a[1].checked_mul(b[0])?);
        Some(Sign::from_ordering(x.cmp(&y)))
    };
    Some(cross(u, d)? == Sign::Positive && cross(d, v)? == Sign::Positive)
}

/// An f64 enclosure of a positive multiple of `(cos φ, sin φ)`.
fn direction_enclosure(a: &Angle) -> [Interval; 2] {
    match a {
        Angle::HalfTurn => [Interval::point(-1.0), Interval::point(0.0)],
        Angle::TanHalf(t) => {
            let e = t.enclosure();
            [Interval::point(1.0) - e * e, Interval::point(2.0) * e]
        }
    }
}

/// Sorts angles by their counter-clockwise offset from `start`: those at or after `start` come
/// first, in increasing order, then those before it (past the wrap at 180°), in increasing
/// order: the order of [`cmp_along`].
pub(crate) fn sort_along(v: &mut [Angle], start: &Angle) {
    v.sort_by(|a, b| cmp_along(start, a, b));
}

/// Orders two angles by their counter-clockwise offset from `start`: those at or after
/// `start` come first (in the circle's order from −180°), then those before it.
pub(crate) fn cmp_along(start: &Angle, a: &Angle, b: &Angle) -> std::cmp::Ordering {
    (a < start).cmp(&(b < start)).then_with(|| a.cmp(b))
}

/// An exact rational interval, for certified range enclosures.
#[derive(Clone, Debug)]
struct QInterval {
    lo: BigRational,
    hi: BigRational,
}

impl QInterval {
    fn point(x: BigRational) -> Self {
        QInterval {
            lo: x.clone(),
            hi: x,
        }
    }
    fn add(&self, o: &QInterval) -> QInterval {
        QInterval {
            lo: &self.lo + &o.lo,
            hi: &self.hi + &o.hi,
        }
    }
    fn mul(&self, o: &QInterval) -> QInterval {
        let c = [
            &self.lo * &o.lo,
            &self.lo * &o.hi,
            &self.hi * &o.lo,
            &self.hi * &o.hi,
        ];
        let lo = c.iter().min().cloned().unwrap_or_default();
        let hi = c.iter().max().cloned().unwrap_or_default();
        QInterval { lo, hi }
    }
    fn contains_zero(&self) -> bool {
        !self.lo.is_positive() && !self.hi.is_negative()
    }
}

/// A range enclosure of `p` over the box `x × y`.
fn enclose(p: &BiPoly, x: &QInterval, y: &QInterval) -> QInterval {
    let horner = |c: &ZPoly, v: &QInterval| {
        c.coeffs()
            .iter()
            .rev()
            .fold(QInterval::point(BigRational::zero()), |acc, a| {
                acc.mul(v)
                    .add(&QInterval::point(BigRational::from_integer(a.clone())))
            })
    };
    let deg = p.degree_y().unwrap_or(0);
    (0..=deg)
        .rev()
        .fold(QInterval::point(BigRational::zero()), |acc, j| {
            acc.mul(y).add(&horner(&p.coeff_y(j), x))
        })
}

/// The points of curve `c` over an irrational `x = t` in the closed arc: the candidates are the
/// roots of `Res_x(P, m)` for `m` the polynomial of `t` (which also carries the conjugates of
/// `t`); those that are not roots over `t` itself are excluded by exact range enclosures on
/// ever smaller boxes.
fn fibre_over_algebraic(
    c: &Curve,
    t: &Algebraic,
    inside: impl Fn(&Angle) -> bool,
) -> Result<Vec<Angle>, DecompositionError> {
    let m = t.poly().ok_or(DecompositionError::Algebra(
        "an irrational number without a polynomial",
    ))?;
    let norm = c.poly.swap().resultant_y(&BiPoly::from_y(m));
    // The norm is (up to a constant) the product of P(α, t₂) over the roots α of m, each of
    // formal degree `degrees.1` in t₂: its formal degree is their sum, so that a root at 180°
    // over any conjugate (a formal leading coefficient vanishing there) is a candidate.
    let formal = c.degrees.1 * m.degree().unwrap_or(0);
    let mut candidates: Vec<Angle> = Angle::roots_of(&norm, formal)
        .into_iter()
        .filter(&inside)
        .collect();
    // A root at 180° is exact: the formal leading coefficient in t₂ vanishes at t.
    candidates.retain(|y| match y {
        Angle::HalfTurn => t.sign_of(&c.poly.coeff_y(c.degrees.1)).is_zero(),
        Angle::TanHalf(_) => true,
    });
    let mut tx = t.clone();
    let mut ys: Vec<Angle> = candidates;
    for _ in 0..400 {
        if ys.len() <= 1 {
            return Ok(ys);
        }
        let (xl, xh) = tx.bounds();
        let xi = QInterval {
            lo: xl.clone(),
            hi: xh.clone(),
        };
        ys.retain(|y| match y {
            Angle::HalfTurn => true,
            Angle::TanHalf(v) => {
                let (yl, yh) = v.bounds();
                enclose(&c.poly, &xi, &QInterval { lo: yl, hi: yh }).contains_zero()
            }
        });
        let w = (&xh - &xl) / BigRational::from_integer(BigInt::from(16));
        tx.refine(&w);
        for y in ys.iter_mut() {
            if let Angle::TanHalf(v) = y {
                let (l, h) = v.bounds();
                v.refine(&((h - l) / BigRational::from_integer(BigInt::from(16))));
            }
        }
    }
    Err(DecompositionError::Algebra(
        "could not separate a fibre point from its conjugates",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::ConeEdge;

    fn z(c: &[i64]) -> ZPoly {
        ZPoly::new(c.iter().map(|&v| BigInt::from(v)).collect())
    }

    #[test]
    fn a_horizontal_curve_at_180_degrees_over_an_irrational_phi1() {
        // 9900·t₂ = 0 with formal degree 2 in t₂: φ₂ = 0° and φ₂ = 180° over every φ₁. Over an
        // irrational φ₁ the norm Res(P, m) = (9900 t₂)² has degree 2 but formal degree 4, so
        // 180° is one of its roots.
        let c = Curve {
            kind: BoundaryKind::EdgeThroughOtherContact {
                surface: 1,
                edge: ConeEdge::Plus,
            },
            poly: BiPoly::new(vec![z(&[0]), z(&[9900])]),
            degrees: (0, 2),
        };
        let roots = Algebraic::real_roots(&z(&[-1, -7, 1]));
        let t = roots.iter().find(|r| r.sign() == Sign::Negative).unwrap();
        assert!(t.as_rational().is_none());
        let away_from_zero = |y: &Angle| y != &Angle::zero();
        assert_eq!(
            fibre_over_algebraic(&c, t, away_from_zero).unwrap(),
            vec![Angle::HalfTurn]
        );
    }
}
