//! Exact angles, held as tan-half-angles.
//!
//! An angle φ in (−180°, 180°] is stored as `t = tan(φ/2)`, with `t = ∞` for 180°. The map is
//! monotone, so angles compare around the circle by comparing `t`, with 180° last. For rational
//! `t` the unit vector and the rotation are rational:
//! `(cos φ, sin φ) = ((1 − t²), 2t) / (1 + t²)`.

use std::cmp::Ordering;
use std::fmt;

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use super::rational::{cmp_rational, f64_to_rational, limit_denominator};
use super::{Algebraic, Sign, ZPoly};

/// The default bound on the denominator of a tan-half-angle made from degrees. A best
/// approximation `p/q` with `q ≤ N` is within `1/(qN)` of `tan(φ/2)`, so the angle moves by at
/// most `2/N` radians (1.2·10⁻⁴ degrees for N = 10⁶) and usually by far less; the error is
/// always reported.
pub const DEFAULT_MAX_DENOMINATOR: u64 = 1_000_000;

/// An exact angle.
///
/// ```
/// use twopalm::algebra::Angle;
/// let right = Angle::from_degrees(90.0).angle;
/// assert_eq!(right.to_string(), "tan(φ/2) = 1");
/// assert!(Angle::from_degrees(-170.0).angle < right);
/// assert!(right < Angle::HalfTurn);
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Angle {
    /// An angle in (−180°, 180°), given by `t = tan(φ/2)`.
    TanHalf(Algebraic),
    /// 180°, where `tan(φ/2)` is infinite.
    HalfTurn,
}

/// An angle made from a request in degrees, with how far it is from the request.
#[derive(Clone, Debug)]
pub struct ApproxAngle {
    /// The exact angle used from here on.
    pub angle: Angle,
    /// The request, normalised to (−180°, 180°].
    pub requested_deg: f64,
    /// `exact − requested`, in degrees (computed in f64).
    pub error_deg: f64,
}

/// An exact rotation by a rational-tan-half angle: `[[cos, −sin], [sin, cos]]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rotation {
    /// cos φ, rational.
    pub cos: BigRational,
    /// sin φ, rational.
    pub sin: BigRational,
}

impl Rotation {
    /// Rotates the vector `(x, y)`.
    pub fn apply(&self, x: &BigRational, y: &BigRational) -> (BigRational, BigRational) {
        let n = self.cos.denom();
        if n != self.sin.denom() {
            return (&self.cos * x - &self.sin * y, &self.sin * x + &self.cos * y);
        }
        // cos and sin share their denominator n (as they do unless a common factor cancels
        // from one of them): over n·b·d each coordinate is one integer, reduced once, where
        // the rational operations would take a gcd at every product and sum.
        let (c, s) = (self.cos.numer(), self.sin.numer());
        let (xn, xd, yn, yd) = (x.numer(), x.denom(), y.numer(), y.denom());
        let (xs, ys) = (xn * yd, yn * xd);
        let den = n * xd * yd;
        (
            BigRational::new(c * &xs - s * &ys, den.clone()),
            BigRational::new(s * &xs + c * &ys, den),
        )
    }
}

impl Angle {
    /// The zero angle.
    pub fn zero() -> Self {
        Angle::TanHalf(Algebraic::from_i64(0))
    }

    /// The angle with `tan(φ/2) = t`.
    pub fn from_tan_half(t: BigRational) -> Self {
        Angle::TanHalf(Algebraic::from_rational(t))
    }

    /// The nearest angle to `deg` degrees whose tan-half is a rational with denominator at most
    /// [`DEFAULT_MAX_DENOMINATOR`].
    pub fn from_degrees(deg: f64) -> ApproxAngle {
        Self::from_degrees_bounded(deg, DEFAULT_MAX_DENOMINATOR)
    }

    /// The nearest angle to `deg` degrees whose tan-half is a rational with denominator at most
    /// `max_den`. Non-finite requests give the zero angle with a NaN error.
    pub fn from_degrees_bounded(deg: f64, max_den: u64) -> ApproxAngle {
        let requested = normalise_degrees(deg);
        if requested == 180.0 {
            return ApproxAngle {
                angle: Angle::HalfTurn,
                requested_deg: requested,
                error_deg: 0.0,
            };
        }
        let t = (requested.to_radians() / 2.0).tan();
        let Some(t_exact) = f64_to_rational(t) else {
            return ApproxAngle {
                angle: Angle::zero(),
                requested_deg: requested,
                error_deg: f64::NAN,
            };
        };
        let t = limit_denominator(&t_exact, &BigInt::from(max_den.max(1)));
        let angle = Angle::from_tan_half(t);
        let error_deg = angle.to_degrees() - requested;
        ApproxAngle {
            angle,
            requested_deg: requested,
            error_deg,
        }
    }

    /// An angle within `tol_deg` degrees of `deg` whose tan-half is the shortest dyadic
    /// rational in that range (or 180° when the range holds it): exact in f64, so the filtered
    /// kernel decides predicates at it cheaply.
    ///
    /// ```
    /// use twopalm::algebra::Angle;
    /// let a = Angle::dyadic_near_degrees(10.0, 0.01);
    /// assert!((a.to_degrees() - 10.0).abs() <= 0.01);
    /// assert_eq!(a.to_string(), "tan(φ/2) = 179/2048");
    /// ```
    pub fn dyadic_near_degrees(deg: f64, tol_deg: f64) -> Angle {
        let requested = normalise_degrees(deg);
        let (lo, hi) = (requested - tol_deg.abs(), requested + tol_deg.abs());
        if hi >= 180.0 || lo <= -180.0 || !lo.is_finite() || !hi.is_finite() {
            return Angle::HalfTurn;
        }
        let tan_half = |d: f64| f64_to_rational((d.to_radians() / 2.0).tan());
        match (tan_half(lo), tan_half(hi)) {
            (Some(a), Some(b)) if a < b => Angle::from_tan_half(shortest_dyadic_between(&a, &b)),
            _ => Angle::from_degrees(requested).angle,
        }
    }

    /// The angle of the nonzero direction `(x, y)`, exactly. Its tan-half is the root of
    /// `y·t² + 2x·t − y` with the sign of `y`: rational when `x² + y²` is a rational square,
    /// of degree 2 otherwise.
    pub fn from_direction(x: &BigRational, y: &BigRational) -> Angle {
        if y.is_zero() {
            return if x.is_negative() {
                Angle::HalfTurn
            } else {
                Angle::zero()
            };
        }
        let two = BigRational::from_integer(2.into());
        let p = ZPoly::from_rational_coeffs(&[-y.clone(), two * x, y.clone()]);
        // The two roots multiply to −1: one has the sign of y.
        let positive = y.is_positive();
        let t = Algebraic::real_roots(&p)
            .into_iter()
            .find(|t| t.sign().is_positive() == positive)
            .expect("y·t² + 2x·t − y has a root of each sign");
        Angle::TanHalf(t)
    }

    /// The angle an exact text names, as plan files and certificates write them: a rational
    /// tan-half `p/q`, `inf` for 180°, or `root k of P(t) (…°)`, the k-th real root (from 0,
    /// smallest first) of the integer polynomial `P` in `t = tan(φ/2)`. The degrees in
    /// brackets are for people and are not read.
    ///
    /// ```
    /// use twopalm::algebra::Angle;
    /// let a = Angle::from_exact_text("root 1 of 2t^2 + 4t - 2 (45.000000000°)").unwrap();
    /// assert!((a.to_degrees() - 45.0).abs() < 1e-12);
    /// assert_eq!(Angle::from_exact_text("1").unwrap(), Angle::from_degrees(90.0).angle);
    /// assert!(Angle::from_exact_text("root 2 of t^2 - 2").is_err());
    /// ```
    pub fn from_exact_text(text: &str) -> Result<Angle, String> {
        let text = text.trim();
        if text == "inf" {
            return Ok(Angle::HalfTurn);
        }
        if let Some(rest) = text.strip_prefix("root ") {
            return root_text(rest).ok_or_else(|| format!("{text:?} is not an algebraic angle"));
        }
        text.parse::<BigRational>()
            .map(Angle::from_tan_half)
            .map_err(|e| format!("{text:?} is not an exact tan-half ({e})"))
    }

    /// The tan-half-angle, or `None` for 180°.
    pub fn tan_half(&self) -> Option<&Algebraic> {
        match self {
            Angle::TanHalf(t) => Some(t),
            Angle::HalfTurn => None,
        }
    }

    /// The tan-half-angle if it is a rational (or `None` for 180° or an irrational one).
    pub fn rational_tan_half(&self) -> Option<&BigRational> {
        self.tan_half().and_then(Algebraic::as_rational)
    }

    /// The tan-half-angle as a point of the rational projective line: `Some(Some(t))` for a
    /// rational `t`, `Some(None)` for 180° (`t = ∞`), `None` for an irrational angle.
    pub fn projective_rational_tan_half(&self) -> Option<Option<&BigRational>> {
        match self {
            Angle::HalfTurn => Some(None),
            Angle::TanHalf(t) => t.as_rational().map(Some),
        }
    }

    /// The angle in degrees, in (−180, 180], rounded to f64.
    pub fn to_degrees(&self) -> f64 {
        self.to_radians().to_degrees()
    }

    /// The angle in radians, in (−π, π], rounded to f64.
    pub fn to_radians(&self) -> f64 {
        match self {
            Angle::TanHalf(t) => 2.0 * t.to_f64().atan(),
            Angle::HalfTurn => std::f64::consts::PI,
        }
    }

    /// A rational positive multiple of `(cos φ, sin φ)`, when there is one: for every angle
    /// whose tangent is rational (or infinite). That is `(1 − t², 2t)` for a rational
    /// tan-half `t`, `(−1, 0)` for 180°, and `(x, y)` for the tan-half of a direction `(x, y)`
    /// with irrational length, the root of `y·t² + 2x·t − y` that [`Angle::from_direction`]
    /// makes: a palm flush on an edge whose length is irrational. `None` for other angles.
    ///
    /// These are the angles the exact scenes take: every sign they decide is homogeneous in
    /// each direction, so a positive multiple does as well as the unit vector.
    ///
    /// ```
    /// use num_rational::BigRational;
    /// use twopalm::algebra::Angle;
    /// let q = |n: i64| BigRational::from_integer(n.into());
    /// // The direction (2, 1) has length √5: its tan-half is irrational, its tangent is not.
    /// let a = Angle::from_direction(&q(2), &q(1));
    /// assert!(a.rational_tan_half().is_none());
    /// assert_eq!(a.direction(), Some((q(2), q(1))));
    /// ```
    pub fn direction(&self) -> Option<(BigRational, BigRational)> {
        let t = match self {
            Angle::HalfTurn => return Some((-BigRational::one(), BigRational::zero())),
            Angle::TanHalf(t) => t,
        };
        if let Some(t) = t.as_rational() {
            return Some((
                BigRational::one() - t * t,
                t * BigRational::from_integer(2.into()),
            ));
        }
        // t is a root of a·t² + b·t − a (times any nonzero integer): the two roots multiply
        // to −1, so they are φ and φ + 180°, and tan φ = 2t/(1 − t²) = a/(b/2). The root with
        // the sign of a is the direction (b/2, a); the other one, (−b/2, −a).
        let p = t.poly()?;
        if p.degree() != Some(2) || p.coeff(0) != -p.coeff(2) {
            return None;
        }
        let (a, half_b) = (
            BigRational::from_integer(p.coeff(2)),
            BigRational::new(p.coeff(1), 2.into()),
        );
        Some(if t.sign() == Sign::from(&a) {
            (half_b, a)
        } else {
            (-half_b, -a)
        })
    }

    /// The exact rotation by this angle, when its tan-half is rational (or it is 180°).
    pub fn rotation(&self) -> Option<Rotation> {
        let Some(t) = self.projective_rational_tan_half()? else {
            return Some(Rotation {
                cos: -BigRational::one(),
                sin: BigRational::zero(),
            });
        };
        // With t = p/q in lowest terms, cos = (q² − p²)/(q² + p²) and sin = 2pq/(q² + p²).
        // Both fractions share the factor 2 when p and q are odd, and no other (a prime
        // dividing q² + p² and pq would divide both p and q): they are reduced in integers,
        // where rational operations would take a gcd of big numbers at every step.
        let (p, q) = (t.numer(), t.denom());
        let (pp, qq) = (p * p, q * q);
        let (mut c, mut s, mut n) = (&qq - &pp, BigInt::from(2) * p * q, qq + pp);
        if p.is_odd() && q.is_odd() {
            for x in [&mut c, &mut s, &mut n] {
                *x >>= 1;
            }
        }
        let reduced = |x: BigInt, n: &BigInt| {
            if x.is_zero() {
                BigRational::zero()
            } else {
                BigRational::new_raw(x, n.clone())
            }
        };
        Some(Rotation {
            cos: reduced(c, &n),
            sin: reduced(s, &n),
        })
    }

    /// The sum of two angles whose tangents are rational (or infinite), exactly; `None` when
    /// either has no rational [`Angle::direction`]. With rational tan-halves `d₁/c₁` and
    /// `d₂/c₂`, the sum's tan-half is `(d₁c₂ + c₁d₂)/(c₁c₂ − d₁d₂)`, rational again; otherwise
    /// the sum's direction is the product of the two as complex numbers, rational again, and
    /// the sum is the angle of that direction.
    ///
    /// ```
    /// use twopalm::algebra::Angle;
    /// let a = Angle::from_degrees(90.0).angle;
    /// assert_eq!(a.checked_add(&a), Some(Angle::HalfTurn));
    /// assert_eq!(a.checked_add(&Angle::HalfTurn).unwrap().to_degrees(), -90.0);
    /// ```
    pub fn checked_add(&self, other: &Angle) -> Option<Angle> {
        // In integers: t = d/c with c > 0 is the pair (c, d), and 180° is (0, 1). Scaling a
        // pair by a positive number scales c and d alike, so d/c is reduced once, at the end.
        let pair = |a: &Angle| -> Option<[BigInt; 2]> {
            Some(match a.projective_rational_tan_half()? {
                Some(t) => [t.denom().clone(), t.numer().clone()],
                None => [BigInt::zero(), BigInt::one()],
            })
        };
        let (Some([c1, d1]), Some([c2, d2])) = (pair(self), pair(other)) else {
            let ((x1, y1), (x2, y2)) = (self.direction()?, other.direction()?);
            return Some(Angle::from_direction(
                &(&x1 * &x2 - &y1 * &y2),
                &(&x1 * &y2 + &y1 * &x2),
            ));
        };
        let c = &c1 * &c2 - &d1 * &d2;
        let d = &d1 * &c2 + &c1 * &d2;
        Some(if c.is_zero() {
            Angle::HalfTurn
        } else {
            Angle::from_tan_half(BigRational::new(d, c))
        })
    }

    /// The angle turned the other way, exactly, when it has a rational
    /// [`Angle::direction`]: `−φ`, with 180° its own opposite.
    pub fn checked_neg(&self) -> Option<Angle> {
        match self {
            Angle::HalfTurn => Some(Angle::HalfTurn),
            Angle::TanHalf(t) => match t.as_rational() {
                Some(t) => Some(Angle::from_tan_half(-t)),
                None => {
                    let (x, y) = self.direction()?;
                    Some(Angle::from_direction(&x, &-y))
                }
            },
        }
    }

    /// Whether this angle lies strictly inside the counter-clockwise arc from `from` to `to`.
    /// When `from == to` the arc is the whole circle but that point.
    pub fn is_strictly_between_ccw(&self, from: &Angle, to: &Angle) -> bool {
        if self == from || self == to {
            return false;
        }
        match from.cmp(to) {
            Ordering::Less => from < self && self < to,
            // The arc wraps through 180°/−180°.
            _ => self > from || self < to,
        }
    }
}

impl Angle {
    /// The roots of `p` (a polynomial in `t = tan(φ/2)` of formal degree `formal`) as angles:
    /// its real roots, and 180° when its degree falls short of the formal degree (a root at
    /// `t = ∞`). Sorted around the circle from 0°.
    pub fn roots_of(p: &ZPoly, formal: usize) -> Vec<Angle> {
        if p.is_zero() {
            return Vec::new();
        }
        let mut out: Vec<Angle> = Algebraic::real_roots(p)
            .into_iter()
            .map(Angle::TanHalf)
            .collect();
        if p.degree().unwrap_or(0) < formal {
            out.push(Angle::HalfTurn);
        }
        out.sort_by(|a, b| a.cmp_from_zero(b));
        out
    }

    /// The roots of `p` (formal degree `formal` in `t`) strictly inside the counter-clockwise
    /// arc from `from` to `to`: those of [`Angle::roots_of`] there, in the same order.
    ///
    /// Most polynomials asked about have no root in the arc, and an f64 interval test
    /// (Descartes' rule on the arc's tan-half range) shows that without isolating any root.
    pub fn roots_in_arc(p: &ZPoly, formal: usize, from: &Angle, to: &Angle) -> Vec<Angle> {
        if p.is_zero() {
            return Vec::new();
        }
        let at_infinity = p.degree().unwrap_or(0) < formal;
        let lower = |a: &Angle| {
            a.tan_half()
                .map_or(f64::NEG_INFINITY, |t| t.enclosure().lo())
        };
        let upper = |a: &Angle| a.tan_half().map_or(f64::INFINITY, |t| t.enclosure().hi());
        // The arc's finite tan-halves, covered by one or two ranges with f64 ends.
        let ranges = match from.cmp(to) {
            Ordering::Less => vec![(lower(from), upper(to))],
            Ordering::Equal => Vec::new(),
            // Through 180°: above `from` and below `to` (an end at 180° leaves one side).
            Ordering::Greater => vec![(lower(from), f64::INFINITY), (f64::NEG_INFINITY, upper(to))]
                .into_iter()
                .filter(|(lo, hi)| lo < hi)
                .collect(),
        };
        let none_finite = from != to
            && ranges
                .iter()
                .all(|&(lo, hi)| super::roots::certainly_no_root_in(p, lo, hi));
        if none_finite && !(at_infinity && Angle::HalfTurn.is_strictly_between_ccw(from, to)) {
            return Vec::new();
        }
        Self::roots_of(p, formal)
            .into_iter()
            .filter(|r| r.is_strictly_between_ccw(from, to))
            .collect()
    }

    /// The exact sign of `p` (formal degree `formal` in `t`) at this angle, in homogeneous
    /// form: `c^formal · p(d/c)` for the tan-half pair `(c, d)`.
    pub fn sign_of(&self, p: &ZPoly, formal: usize) -> Sign {
        match self {
            Angle::TanHalf(t) => t.sign_of(p),
            Angle::HalfTurn => Sign::from(&p.coeff(formal)),
        }
    }

    /// Compares two angles by their position counter-clockwise from 0° (so 0° ≤ φ < 360°).
    pub fn cmp_from_zero(&self, other: &Angle) -> Ordering {
        let key = |a: &Angle| match a {
            Angle::TanHalf(t) if t.sign() != Sign::Negative => 0,
            Angle::HalfTurn => 1,
            Angle::TanHalf(_) => 2,
        };
        key(self).cmp(&key(other)).then_with(|| self.cmp(other))
    }

    /// The angle in degrees in [0, 360), for drawing.
    pub fn to_degrees_from_zero(&self) -> f64 {
        let d = self.to_degrees();
        if d < 0.0 {
            d + 360.0
        } else {
            d
        }
    }

    /// A rational-tan-half angle strictly inside the counter-clockwise arc from `self` to `to`
    /// (the whole circle but `self` when they are equal): the shortest dyadic rational in the
    /// gap, which is exact in f64 and so cheap for the filtered kernel.
    pub fn rational_between(&self, to: &Angle) -> Angle {
        let one = BigRational::one();
        let upper = |t: &Algebraic| t.bounds().1;
        let lower = |t: &Algebraic| t.bounds().0;
        match (self, to) {
            // From 180° round to `to`: tan-halves below `to`.
            (Angle::HalfTurn, Angle::TanHalf(b)) => Angle::from_tan_half(lower(b).floor() - &one),
            // Up to 180°: tan-halves above `self`.
            (Angle::TanHalf(a), Angle::HalfTurn) => Angle::from_tan_half(upper(a).ceil() + &one),
            (Angle::HalfTurn, Angle::HalfTurn) => Angle::zero(),
            (Angle::TanHalf(a), Angle::TanHalf(b)) => {
                if a >= b {
                    // The arc passes through 180°.
                    return Angle::from_tan_half(upper(a).ceil() + &one);
                }
                let (mut a, mut b) = (a.clone(), b.clone());
                loop {
                    let (lo, hi) = (upper(&a), lower(&b));
                    if cmp_rational(&lo, &hi).is_lt() {
                        return Angle::from_tan_half(shortest_dyadic_between(&lo, &hi));
                    }
                    // Not separated yet: halve both intervals.
                    let wa = &a.bounds().1 - &a.bounds().0;
                    let wb = &b.bounds().1 - &b.bounds().0;
                    a.refine(&(wa / BigRational::from_integer(2.into())));
                    b.refine(&(wb / BigRational::from_integer(2.into())));
                }
            }
        }
    }
}

/// The dyadic rational `m/2ᵏ` with the smallest `k ≥ 0` strictly between `lo < hi`.
pub fn shortest_dyadic_between(lo: &BigRational, hi: &BigRational) -> BigRational {
    // In f64 when the gap holds several floats: scaling by powers of two is exact there.
    let (lf, hf) = (super::ceil_f64(lo), super::floor_f64(hi));
    if lf.is_finite() && hf.is_finite() && lf < hf && lf.abs() < 1e15 && hf.abs() < 1e15 {
        let mut scale = 1.0f64;
        for _ in 0..1000 {
            // The first grid point at or above lf, and the next: lf or hf themselves may lie
            // strictly inside (lo, hi), which only the exact test can tell.
            let first = (lf * scale).ceil() / scale;
            for cand in [first, first + 1.0 / scale] {
                if cand > hf {
                    break;
                }
                if let Some(q) = f64_to_rational(cand) {
                    if cmp_rational(&q, lo).is_gt() && cmp_rational(&q, hi).is_lt() {
                        return q;
                    }
                }
            }
            scale *= 2.0;
        }
    }
    // Grids coarser than half the gap's width rarely fit one; start just below that.
    let width = num_traits::ToPrimitive::to_f64(&(hi - lo)).unwrap_or(1.0);
    let start = if width > 0.0 && width < 1.0 {
        (-width.log2()).floor().max(1.0) as u32 - 1
    } else {
        0
    };
    let mut scale = BigInt::one() << start;
    loop {
        let s = BigRational::from_integer(scale.clone());
        let m = (lo * &s).floor() + BigRational::one();
        let cand = m / &s;
        if cmp_rational(&cand, hi).is_lt() {
            return cand;
        }
        scale <<= 1;
    }
}

/// `deg` reduced to (−180, 180].
fn normalise_degrees(deg: f64) -> f64 {
    let r = deg.rem_euclid(360.0);
    if r > 180.0 {
        r - 360.0
    } else {
        r
    }
}

/// `k of P (…°)`.
fn root_text(rest: &str) -> Option<Angle> {
    let (k, rest) = rest.split_once(" of ")?;
    let k: usize = k.trim().parse().ok()?;
    let poly = rest.rsplit_once(" (").map_or(rest, |(p, _)| p);
    let p = polynomial(poly.trim())?;
    let roots = Algebraic::real_roots(&p.square_free_part());
    roots.into_iter().nth(k).map(Angle::TanHalf)
}

/// An integer polynomial in `t` as `ZPoly`'s display writes it: `3t^2 + 8t - 3`.
fn polynomial(text: &str) -> Option<ZPoly> {
    let mut coeffs: Vec<BigInt> = Vec::new();
    let spaced = text.replace(" - ", " + -");
    for term in spaced.split(" + ") {
        let term = term.trim();
        let (negative, term) = match term.strip_prefix('-') {
            Some(t) => (true, t),
            None => (false, term),
        };
        let (c, power) = match term.split_once('t') {
            None => (term, 0),
            Some((c, p)) => {
                let power = match p.strip_prefix('^') {
                    Some(e) => e.parse().ok()?,
                    None if p.is_empty() => 1,
                    None => return None,
                };
                (c, power)
            }
        };
        let mut c: BigInt = if c.is_empty() {
            1.into()
        } else {
            c.parse().ok()?
        };
        if negative {
            c = -c;
        }
        if coeffs.len() <= power {
            coeffs.resize(power + 1, 0.into());
        }
        coeffs[power] += c;
    }
    Some(ZPoly::new(coeffs))
}

impl Ord for Angle {
    fn cmp(&self, other: &Self) -> Ordering {
        match (self, other) {
            (Angle::TanHalf(a), Angle::TanHalf(b)) => a.cmp(b),
            (Angle::TanHalf(_), Angle::HalfTurn) => Ordering::Less,
            (Angle::HalfTurn, Angle::TanHalf(_)) => Ordering::Greater,
            (Angle::HalfTurn, Angle::HalfTurn) => Ordering::Equal,
        }
    }
}

impl PartialOrd for Angle {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl fmt::Display for Angle {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Angle::TanHalf(t) => write!(f, "tan(φ/2) = {t}"),
            Angle::HalfTurn => write!(f, "tan(φ/2) = ∞"),
        }
    }
}

impl ApproxAngle {
    /// The exact angle's degrees, for reports.
    pub fn exact_deg(&self) -> f64 {
        self.angle.to_degrees()
    }

    /// The tan-half-angle as text (`p/q`, or `∞`).
    pub fn tan_half_text(&self) -> String {
        match &self.angle {
            Angle::TanHalf(t) => t.to_string(),
            Angle::HalfTurn => "∞".to_string(),
        }
    }

    /// The absolute error in degrees, finite or NaN.
    pub fn abs_error_deg(&self) -> f64 {
        self.error_deg.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn special_angles_are_exact() {
        assert_eq!(Angle::from_degrees(0.0).angle, Angle::zero());
        let r = Angle::from_degrees(90.0);
        assert_eq!(r.angle, Angle::from_tan_half(BigRational::one()));
        assert_eq!(r.error_deg, 0.0);
        assert_eq!(
            Angle::from_degrees(-90.0).angle,
            Angle::from_tan_half(-BigRational::one())
        );
        assert_eq!(Angle::from_degrees(180.0).angle, Angle::HalfTurn);
        assert_eq!(Angle::from_degrees(-180.0).angle, Angle::HalfTurn);
        assert_eq!(Angle::from_degrees(540.0).angle, Angle::HalfTurn);
    }

    #[test]
    fn degrees_round_trip_within_the_reported_error() {
        let bound = (2.0 / DEFAULT_MAX_DENOMINATOR as f64).to_degrees();
        for deg in [20.0, -37.5, 123.456, 179.99, -179.99, 1e-7] {
            let a = Angle::from_degrees(deg);
            assert!(a.abs_error_deg() <= bound, "{deg}: error {}", a.error_deg);
            assert!((a.exact_deg() - deg).abs() <= a.abs_error_deg() + 1e-12);
            let t = a.angle.rational_tan_half().unwrap();
            assert!(t.denom() <= &BigInt::from(DEFAULT_MAX_DENOMINATOR));
        }
    }

    #[test]
    fn rotations_are_exact_and_orthonormal() {
        let a = Angle::from_degrees(20.0).angle;
        let r = a.rotation().unwrap();
        assert_eq!(&r.cos * &r.cos + &r.sin * &r.sin, BigRational::one());
        let half = Angle::HalfTurn.rotation().unwrap();
        assert_eq!(half.cos, -BigRational::one());
        let (x, y) = half.apply(&BigRational::one(), &BigRational::zero());
        assert_eq!((x, y), (-BigRational::one(), BigRational::zero()));
    }

    #[test]
    fn rationals_between_angles() {
        let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
        assert_eq!(shortest_dyadic_between(&q(1, 3), &q(1, 2)), q(3, 8));
        assert_eq!(shortest_dyadic_between(&q(0, 1), &q(1, 1)), q(1, 2));
        assert_eq!(shortest_dyadic_between(&q(-7, 2), &q(10, 1)), q(-3, 1));
        assert_eq!(shortest_dyadic_between(&q(3, 1), &q(7, 2)), q(13, 4));
        // The ends' nearest floats may themselves be the answer.
        let below_half = q(1, 2) - BigRational::new(1.into(), BigInt::from(10).pow(30));
        assert_eq!(shortest_dyadic_between(&below_half, &q(3, 4)), q(1, 2));
        assert_eq!(
            shortest_dyadic_between(&q(1, 4), &(q(1, 2) + (q(1, 2) - &below_half))),
            q(1, 2)
        );
        assert_eq!(shortest_dyadic_between(&q(1, 2), &q(3, 4)), q(5, 8));
        // Against the plain exact search: the first grid 2⁻ᵏ with a point inside.
        let reference = |lo: &BigRational, hi: &BigRational| {
            let mut s = BigRational::one();
            loop {
                let cand = ((lo * &s).floor() + BigRational::one()) / &s;
                if cmp_rational(&cand, hi).is_lt() {
                    return cand;
                }
                s *= q(2, 1);
            }
        };
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..2000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let lo = q((x % 20_001) as i64 - 10_000, 1 + (x >> 20) as i64 % 999);
            let hi = &lo + q(1 + (x >> 40) as i64 % 97, 1 + (x >> 50) as i64 % 1013);
            assert_eq!(
                shortest_dyadic_between(&lo, &hi),
                reference(&lo, &hi),
                "({lo}, {hi})"
            );
        }
        let d = |x: f64| Angle::from_degrees(x).angle;
        for (a, b) in [(10.0, 20.0), (170.0, -170.0), (-20.0, 10.0), (179.0, 181.0)] {
            let m = d(a).rational_between(&d(b));
            assert!(m.is_strictly_between_ccw(&d(a), &d(b)), "{a} {b}: {m}");
        }
        let sqrt2 =
            Angle::TanHalf(Algebraic::real_roots(&ZPoly::from_i64s(&[-2, 0, 1]))[1].clone());
        let near = Angle::from_tan_half(q(141_422, 100_000));
        let m = sqrt2.rational_between(&near);
        assert!(m.is_strictly_between_ccw(&sqrt2, &near));
        assert!(Angle::HalfTurn
            .rational_between(&d(-170.0))
            .is_strictly_between_ccw(&Angle::HalfTurn, &d(-170.0)));
    }

    #[test]
    fn directions() {
        let q = |n: i64| BigRational::from_integer(n.into());
        assert_eq!(
            Angle::from_direction(&q(0), &q(5)),
            Angle::from_tan_half(q(1))
        );
        assert_eq!(Angle::from_direction(&q(-2), &q(0)), Angle::HalfTurn);
        // 3² + 4² is a square, so the tan-half is rational: exactly −1/2.
        let r = Angle::from_direction(&q(3), &q(-4));
        assert_eq!(
            r.rational_tan_half(),
            Some(&BigRational::new((-1).into(), 2.into()))
        );
        // 1² + 2² is not: an irrational tan-half, −(√5 − 1)/2.
        let i = Angle::from_direction(&q(1), &q(-2));
        assert_eq!(i.rational_tan_half(), None);
        assert!((i.tan_half().unwrap().to_f64() + (5f64.sqrt() - 1.0) / 2.0).abs() < 1e-15);
        let a = Angle::from_direction(&q(1), &q(1));
        assert!((a.to_degrees() - 45.0).abs() < 1e-12);
    }

    /// Angles of rational tangent: every direction comes back as a positive multiple of
    /// itself, the sum is the angle of the product of the directions, and the negation is the
    /// conjugate, whichever quadrant and whether or not the length is rational.
    #[test]
    fn rational_tangent_angles_keep_their_directions_under_sums() {
        let q = |n: i64| BigRational::from_integer(n.into());
        let positive_multiple = |(x, y): (BigRational, BigRational), (a, b): (i64, i64)| {
            let (a, b) = (q(a), q(b));
            (&x * &b - &y * &a).is_zero() && (&x * &a + &y * &b).is_positive()
        };
        let dirs = [
            (2, 1),
            (-2, 1),
            (-2, -1),
            (2, -1),
            (1, 3),
            (3, 4),
            (0, 7),
            (-5, 0),
            (5, 0),
        ];
        for &(x, y) in &dirs {
            let a = Angle::from_direction(&q(x), &q(y));
            let d = a.direction().expect("a rational direction");
            assert!(positive_multiple(d, (x, y)), "({x}, {y})");
            let neg = a.checked_neg().expect("a rational direction");
            assert!(
                positive_multiple(neg.direction().unwrap(), (x, -y)),
                "−({x}, {y})"
            );
            for &(u, v) in &dirs {
                let b = Angle::from_direction(&q(u), &q(v));
                let sum = a.checked_add(&b).expect("rational tangents add");
                let (sx, sy) = (x * u - y * v, x * v + y * u);
                assert!(positive_multiple(sum.direction().unwrap(), (sx, sy)));
                let want = (a.to_degrees() + b.to_degrees() + 540.0).rem_euclid(360.0) - 180.0;
                let got = sum.to_degrees();
                assert!(
                    (got - want).abs() < 1e-9 || (got - want).abs() > 360.0 - 1e-9,
                    "({x}, {y}) + ({u}, {v}): {got} against {want}"
                );
            }
        }
        // A root of a quartic is no flush angle: it has no rational direction.
        let quartic = Angle::roots_of(&ZPoly::from_i64s(&[-2, 0, 0, 0, 1]), 4);
        assert!(quartic.iter().all(|a| a.direction().is_none()));
    }

    #[test]
    fn roots_in_an_arc_are_those_of_the_whole_circle_there() {
        // Random quadratics and quartics (some with a root at 180°, some sharing the arc's
        // ends) against every kind of arc: plain, through 180°, ending at 180°.
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = |m: i64| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x % (2 * m as u64 + 1)) as i64 - m
        };
        let d = |v: f64| Angle::from_degrees(v).angle;
        let arcs = [
            (d(20.0), d(110.0)),
            (d(110.0), d(-160.0)),
            (d(-70.0), d(20.0)),
            (Angle::HalfTurn, d(-100.0)),
            (d(100.0), Angle::HalfTurn),
            (d(-45.0), d(45.0)),
        ];
        let mut found = 0;
        for _ in 0..400 {
            let degree = if next(1) == 0 { 4 } else { 2 };
            let p = ZPoly::from_i64s(&(0..=degree).map(|_| next(40)).collect::<Vec<_>>());
            let formal = degree + usize::from(next(1) == 0);
            for (from, to) in &arcs {
                let all: Vec<Angle> = Angle::roots_of(&p, formal)
                    .into_iter()
                    .filter(|r| r.is_strictly_between_ccw(from, to))
                    .collect();
                found += all.len();
                assert_eq!(
                    Angle::roots_in_arc(&p, formal, from, to),
                    all,
                    "{p} on {from}..{to}"
                );
            }
        }
        // The arcs do hold roots, so the test compares more than empty lists.
        assert!(found > 100, "{found}");
    }

    #[test]
    fn rotations_are_the_reduced_cosine_and_sine() {
        // Against the rational formulas, for odd and even parts, signs, 0, ±1 and 180°.
        for (p, q) in [
            (0, 1),
            (1, 1),
            (-1, 1),
            (1, 3),
            (3, 5),
            (-7, 9),
            (2, 3),
            (-4, 7),
            (5, 2),
        ] {
            let t = BigRational::new(p.into(), q.into());
            let norm = BigRational::one() + &t * &t;
            let r = Angle::from_tan_half(t.clone()).rotation().unwrap();
            assert_eq!(r.cos, (BigRational::one() - &t * &t) / &norm, "cos at {t}");
            assert_eq!(
                r.sin,
                BigRational::from_integer(2.into()) * &t / &norm,
                "sin at {t}"
            );
            // Lowest terms, as the rational operations give.
            for x in [&r.cos, &r.sin] {
                assert!(x.numer().gcd(x.denom()).is_one(), "{x} at {t}");
            }
        }
        let half = Angle::HalfTurn.rotation().unwrap();
        assert_eq!(
            (half.cos, half.sin),
            (-BigRational::one(), BigRational::zero())
        );
    }

    #[test]
    fn circular_order() {
        let d = |x: f64| Angle::from_degrees(x).angle;
        assert!(d(-179.0) < d(-90.0) && d(-90.0) < d(0.0) && d(0.0) < d(179.0));
        assert!(d(179.0) < Angle::HalfTurn);
        assert!(d(10.0).is_strictly_between_ccw(&d(0.0), &d(20.0)));
        assert!(!d(30.0).is_strictly_between_ccw(&d(0.0), &d(20.0)));
        // The arc from 170° to −170° passes through 180°.
        assert!(Angle::HalfTurn.is_strictly_between_ccw(&d(170.0), &d(-170.0)));
        assert!(d(175.0).is_strictly_between_ccw(&d(170.0), &d(-170.0)));
        assert!(!d(0.0).is_strictly_between_ccw(&d(170.0), &d(-170.0)));
    }
}
