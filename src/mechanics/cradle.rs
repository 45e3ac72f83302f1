//! Frictionless cradles, exactly: three contacts whose normal forces alone balance the part's
//! weight.
//!
//! When gravity is balanced by the normal forces of three contacts, all strictly positive,
//! every small motion that keeps the part on its palms raises its centre of mass. So the part
//! can only stay, whatever the friction, and three contacts fix its pose. Such a grasp needs
//! no friction estimate and no squeeze. With the contacts fixed, the directions of gravity it
//! balances form one arc, and, with gravity fixed, so do the normals of one contact turning
//! about its vertex: both enter the balance linearly. A motion along either arc (a TURN, or
//! a REGRIP of the palm on that vertex) therefore holds all along when it holds at both ends.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

use crate::algebra::Angle;
use crate::task::Point;

/// One frictionless contact: a point relative to the centre of mass and its inward normal
/// (any length).
pub type FrictionlessContact = (Point, Point);

fn cross(a: &Point, b: &Point) -> BigRational {
    &a[0] * &b[1] - &a[1] * &b[0]
}

fn det3(c: &[[BigRational; 3]; 3]) -> BigRational {
    // Columns c[0], c[1], c[2].
    &c[0][0] * (&c[1][1] * &c[2][2] - &c[2][1] * &c[1][2])
        - &c[1][0] * (&c[0][1] * &c[2][2] - &c[2][1] * &c[0][2])
        + &c[2][0] * (&c[0][1] * &c[1][2] - &c[1][1] * &c[0][2])
}

/// The normal forces (in units of each normal's length times the weight, over gravity's
/// length) that balance gravity along `gravity` with three frictionless contacts, exactly;
/// `None` when the three do not determine them.
///
/// ```
/// use num_rational::BigRational;
/// use twopalm::mechanics::frictionless_forces;
/// let q = |n: i64| BigRational::from_integer(n.into());
/// // A square of side 2 about its centre: its bottom edge flush on a palm (two contacts)
/// // and its bottom-right corner against a wall.
/// let up = [q(0), q(1)];
/// let left = [q(-1), q(0)];
/// let contacts = [
///     ([q(-1), q(-1)], up.clone()),
///     ([q(1), q(-1)], up),
///     ([q(1), q(-1)], left),
/// ];
/// // Gravity pointing down and a little right: all three push.
/// let f = frictionless_forces(&contacts, &[q(1), q(-10)]).unwrap();
/// assert!(f.iter().all(|x| x > &q(0)));
/// ```
pub fn frictionless_forces(
    contacts: &[FrictionlessContact; 3],
    gravity: &Point,
) -> Option<[BigRational; 3]> {
    let column = |(p, n): &FrictionlessContact| [n[0].clone(), n[1].clone(), cross(p, n)];
    let a = [
        column(&contacts[0]),
        column(&contacts[1]),
        column(&contacts[2]),
    ];
    let d = det3(&a);
    if d.is_zero() {
        return None;
    }
    let b = [
        -gravity[0].clone(),
        -gravity[1].clone(),
        BigRational::zero(),
    ];
    // Cramer's rule.
    let solve = |k: usize| {
        let mut m = a.clone();
        m[k] = b.clone();
        det3(&m) / &d
    };
    Some([solve(0), solve(1), solve(2)])
}

/// Whether three frictionless contacts balance gravity along `gravity` with every normal
/// force strictly positive (`strict`) or at least zero.
pub fn frictionless_holds(
    contacts: &[FrictionlessContact; 3],
    gravity: &Point,
    strict: bool,
) -> bool {
    frictionless_forces(contacts, gravity).is_some_and(|f| {
        f.iter()
            .all(|x| x.is_positive() || (!strict && x.is_zero()))
    })
}

/// A direction in the plane held exactly, with the angle derived from it: the rational
/// vector (any positive length) the exact statics decides at, and its angle in degrees, in
/// (−180, 180], computed from that vector alone. A plan that turns gravity to
/// [`degrees`](Self::degrees) and a check at [`vector`](Self::vector) use the one direction,
/// to the f64 rounding of the angle (about 10⁻¹⁴°); nothing is rounded between them.
///
/// ```
/// use twopalm::mechanics::ExactDirection;
/// let g = ExactDirection::near_degrees(-79.0, 1e-9);
/// assert!((g.degrees() + 79.0).abs() <= 1e-9);
/// // The angle is the vector's, whichever way it is asked.
/// let [x, y] = g.vector().clone().map(|c| twopalm::algebra::to_f64(&c));
/// assert_eq!(g.degrees(), y.atan2(x).to_degrees());
/// // Turned by an exact angle near 12°: the angle moves by 12° to within the tolerance.
/// let turned = g.turned_near_degrees(12.0, 1e-9);
/// assert!((turned.degrees() + 67.0).abs() <= 2e-9);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ExactDirection {
    vector: Point,
    deg: f64,
}

impl ExactDirection {
    /// The direction of the rational vector `v`; `None` for the zero vector.
    pub fn of_vector(v: Point) -> Option<ExactDirection> {
        if v[0].is_zero() && v[1].is_zero() {
            return None;
        }
        let f = |x: &BigRational| x.to_f64().unwrap_or(f64::NAN);
        let deg = f(&v[1]).atan2(f(&v[0])).to_degrees();
        Some(ExactDirection { vector: v, deg })
    }

    /// The direction `(1 − t², 2t)` of the shortest dyadic tan-half-angle `t` within
    /// `tol_deg` of `deg` ([`Angle::dyadic_near_degrees`]); `(−1, 0)` when that range
    /// holds 180°.
    pub fn near_degrees(deg: f64, tol_deg: f64) -> ExactDirection {
        let (x, y) = Angle::dyadic_near_degrees(deg, tol_deg)
            .direction()
            .expect("a dyadic tan-half, or 180°, is rational");
        ExactDirection::of_vector([x, y]).expect("(1 − t², 2t) is never zero")
    }

    /// This direction turned by the exact angle [`near_degrees`](Self::near_degrees)`(deg,
    /// tol_deg)` gives: a rational rotation of the rational vector.
    pub fn turned_near_degrees(&self, deg: f64, tol_deg: f64) -> ExactDirection {
        let r = Angle::dyadic_near_degrees(deg, tol_deg)
            .rotation()
            .expect("a dyadic tan-half, or 180°, is rational");
        let (x, y) = r.apply(&self.vector[0], &self.vector[1]);
        ExactDirection::of_vector([x, y]).expect("a rotation keeps a vector nonzero")
    }

    /// The exact vector, any positive length.
    pub fn vector(&self) -> &Point {
        &self.vector
    }

    /// Its angle in degrees, in (−180, 180], rounded to f64 from the vector.
    pub fn degrees(&self) -> f64 {
        self.deg
    }
}

/// A direction in the plane as an exact rational vector: `deg` rounded to about 10⁻⁹ rad.
/// The vector's own angle is not `deg`; where an angle and an exact check must agree, use
/// [`ExactDirection`], whose angle comes from its vector.
pub fn rational_direction(deg: f64) -> Point {
    let (s, c) = deg.to_radians().sin_cos();
    let k = |x: f64| {
        BigRational::new(
            BigInt::from((x * 1e9).round() as i64),
            BigInt::from(1_000_000_000i64),
        )
    };
    [k(c), k(s)]
}
