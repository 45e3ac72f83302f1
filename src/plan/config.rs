//! Exact configurations turned rigidly: the orientation a part rests at on an edge, palm 1
//! horizontal, a configuration turned as one body (a TURN's end) or tilted back until palm 1
//! is horizontal (a TILT BACK with palm 2 riding along). Every angle keeps a rational
//! tangent ([`Angle::direction`]), so each result is an exact scene input.

use num_rational::BigRational;

use super::motion::Config;
use crate::algebra::Angle;

/// How far the planner's own round angles (slice orientations, catch and tilt angles,
/// workspace limits) may sit from the round number of degrees: they are dyadic tan-halves
/// within this, exact in f64 and so cheap for the filtered kernel.
pub const ANGLE_TOLERANCE_DEG: f64 = 0.01;

/// A configuration turned rigidly until palm 1 is horizontal: the part and both palms turn
/// together by 90° − φ₁ (about palm 1's centre in the world), as in a TILT BACK with palm 2
/// riding along. `None` when an angle has an irrational tangent.
pub(crate) fn tilted_back(c: &Config) -> Option<Config> {
    let by = horizontal().checked_add(&c.phi[0].checked_neg()?)?;
    Some(Config {
        theta: c.theta.checked_add(&by)?,
        phi: [horizontal(), c.phi[1].checked_add(&by)?],
    })
}

/// Where a TURN from `from` to the part orientation `to` ends (every angle of `from` turned by
/// the same amount), when it turns less than a half turn in direction `ccw` and every angle has
/// a rational tangent; `None` otherwise.
pub(crate) fn turned(from: &Config, to: &Angle, ccw: bool) -> Option<Config> {
    let by = to.checked_add(&from.theta.checked_neg()?)?;
    // Less than a half turn the stated way: the turn's tan-half has the direction's sign.
    match by.tan_half().map(|t| t.sign()) {
        Some(s) if !s.is_zero() && s.is_positive() == ccw => {}
        _ => return None,
    }
    Some(Config {
        theta: to.clone(),
        phi: [from.phi[0].checked_add(&by)?, from.phi[1].checked_add(&by)?],
    })
}

pub(crate) fn horizontal() -> Angle {
    Angle::from_tan_half(BigRational::from_integer(1.into()))
}

/// The orientation at which the part rests on edge `edge` on a horizontal palm 1.
pub fn resting_orientation(part: &crate::task::Part, edge: usize) -> Angle {
    let e = part.edge_vector(edge);
    Angle::from_direction(&e[0], &-e[1].clone())
}
