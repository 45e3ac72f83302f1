//! Exact angles and directions as canonical text: rationals as `p/q`, irrational angles as
//! "root k of P" (the k-th real root, counted from the smallest, of the integer polynomial P in
//! the tan-half-angle), each with its angle in degrees rounded for reading. The slice's dump,
//! its JSON form and its cells' serialisation all write angles this way.

use crate::algebra::{Algebraic, Angle, ZPoly};

use super::curves::Direction;

/// An exact angle as canonical text.
pub fn angle_text(a: &Angle) -> String {
    match a {
        Angle::HalfTurn => "∞ (180°)".to_string(),
        Angle::TanHalf(t) => {
            let deg = a.to_degrees_from_zero();
            match t.as_rational() {
                Some(r) => format!("{r} ({deg:.6}°)"),
                None => {
                    // Whichever multiple of its polynomial the number carries, the text names
                    // the same one: square-free, primitive, positive leading coefficient.
                    let p = t.poly().map(ZPoly::square_free_part).unwrap_or_default();
                    let k = Algebraic::real_roots(&p)
                        .iter()
                        .position(|r| r == t)
                        .unwrap_or(usize::MAX);
                    format!("root {k} of {} ({deg:.9}°)", p.display_in("t"))
                }
            }
        }
    }
}

/// An exact direction as canonical text: the primitive integer vector and its angle.
pub fn direction_text(d: &Direction) -> String {
    use num_integer::Integer;
    let g = d[0].gcd(&d[1]);
    let f = |x: &num_bigint::BigInt| num_traits::ToPrimitive::to_f64(x).unwrap_or(f64::NAN);
    let deg = f(&d[1]).atan2(f(&d[0])).to_degrees().rem_euclid(360.0);
    format!("along ({}, {}) ({deg:.9}°)", &d[0] / &g, &d[1] / &g)
}
