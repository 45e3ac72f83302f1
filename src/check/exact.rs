//! The plan file's exact numbers read back: a tan-half `p/q`, `inf` for 180°, or an algebraic
//! cut written as `root k of P(t) (…°)`, the k-th real root (from 0, smallest first) of the
//! integer polynomial P. Only the text is read; the degrees beside it are ignored.

use crate::algebra::Angle;
use crate::plan::{AngleJson, ConfigJson};

/// A configuration `(θ, φ₁, φ₂)` whose angles have rational tangents.
pub(crate) type Pose = [Angle; 3];

/// The exact angle a plan file writes, or why it cannot be read.
pub(crate) fn angle(a: &AngleJson) -> Result<Angle, String> {
    Angle::from_exact_text(&a.tan_half)
}

/// A configuration whose three angles have rational tangents (a rational direction,
/// [`Angle::direction`]), as every configuration a plan rests at has.
pub(crate) fn pose(c: &ConfigJson) -> Result<Pose, String> {
    let p = [angle(&c.theta)?, angle(&c.phi1)?, angle(&c.phi2)?];
    if p.iter().any(|a| a.direction().is_none()) {
        return Err("a configuration has an angle of irrational tangent".into());
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_rational::BigRational as Q;

    #[test]
    fn a_cut_is_read_back_as_the_root_its_text_names() {
        let a = AngleJson {
            tan_half: "root 1 of t^2 - 2 (109.47°)".into(),
            deg: 0.0,
        };
        let r = angle(&a).unwrap();
        let x = Q::new(141.into(), 100.into());
        assert!(Angle::from_tan_half(x) < r);
        assert!(r < Angle::from_tan_half(Q::new(142.into(), 100.into())));
    }
}
