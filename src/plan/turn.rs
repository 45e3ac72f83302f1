//! The TURN's certificate: the part and both palms turn together, so only gravity turns in
//! the part's frame, and equilibrium with the same contacts at both ends holds all along.

use super::config::turned;
use super::motion::{Config, MotionCache, Rejection};
use crate::algebra::Angle;
use crate::mechanics::StaticLabel;

/// The end of a TURN when the part is held all along it, decided by `memo`'s kernel: `None`
/// when the turn is not less than a half turn the stated way, or an end has no equilibrium,
/// or the ends' contacts differ.
///
/// Both ends suffice. The part, the palms and so the contacts and their friction cones are
/// fixed relative to one another; only gravity's direction turns in the part's frame. The
/// directions of gravity that some contact forces in the cones balance (with no torque
/// about the centre of mass) form a convex cone of directions: an arc of at most a half turn,
/// or the whole circle. A turn of less than a half turn whose two ends lie on that arc lies
/// on it all along, since the arc holds one of the two ways between them and cannot hold the
/// way longer than a half turn.
pub(crate) fn turn_end(
    memo: &MotionCache,
    from: &Config,
    to: &Angle,
    ccw: bool,
) -> Result<Option<Config>, Rejection> {
    let Some(end) = turned(from, to, ccw) else {
        return Ok(None);
    };
    Ok(held_alike(memo, from, &end)?.then_some(end))
}

/// Whether the part is held at both configurations, with the same contacts, as `memo`
/// decides.
pub(crate) fn held_alike(memo: &MotionCache, a: &Config, b: &Config) -> Result<bool, Rejection> {
    let ((l0, c0), (l1, c1)) = (memo.outcome(a)?, memo.outcome(b)?);
    let held = |l: &StaticLabel| matches!(l, StaticLabel::Equilibrium(_));
    Ok(held(&l0) && held(&l1) && c0 == c1)
}
