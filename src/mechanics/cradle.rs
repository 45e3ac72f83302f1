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
use num_traits::{Signed, Zero};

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

/// A direction in the plane as an exact rational vector: `deg` rounded to about 10⁻⁹ rad.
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
