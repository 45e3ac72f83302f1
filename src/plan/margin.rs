//! The robustness margins a certificate is decided at: equilibria with each palm's friction
//! divided by the task's friction factor ([`pessimistic`]), and a configuration that keeps its
//! label and contacts for a margin either way along θ, φ₁ and φ₂ ([`keeps_margin`]).

use super::config::ANGLE_TOLERANCE_DEG;
use super::motion::{Config, Motion, MotionCache, MotionKind, Rejection};
use crate::algebra::{Angle, KernelChoice};
use crate::mechanics::ContactKind;
use crate::task::Task;

/// The task whose equilibria the certificates decide: friction divided by the task's friction
/// factor.
pub(crate) fn pessimistic(task: &Task) -> Task {
    let mut t = task.clone();
    let f = &task.margins.friction_factor;
    t.friction = task.friction.each_ref().map(|m| m / f);
    t
}

/// Whether a configuration keeps its static label and its contacts for `margin_deg` degrees
/// either way along each of θ, φ₁ and φ₂: each of the six short motions is certified exactly
/// and all its pieces must match. Configurations in line contact are exempt (any turn ends the
/// flush contact; the edge's two vertex pairs are what is checked after it). Labels are
/// decided by `kernel`.
pub fn keeps_margin(
    task: &Task,
    c: &Config,
    margin_deg: f64,
    kernel: KernelChoice,
) -> Result<bool, Rejection> {
    if margin_deg <= 0.0 {
        return Ok(true);
    }
    let (label, cs) = MotionCache::with_kernel(task, kernel).outcome(c)?;
    if cs.iter().any(|k| matches!(k, ContactKind::Edge(_))) {
        return Ok(true);
    }
    let kinds = [
        MotionKind::Rotate,
        MotionKind::Regrip { palm: 0 },
        MotionKind::Regrip { palm: 1 },
    ];
    // The margin as one exact angle (the shortest dyadic tan-half near it), added to each
    // rational start exactly: the end is not rounded through degrees.
    let ahead = Angle::dyadic_near_degrees(margin_deg, ANGLE_TOLERANCE_DEG);
    let back = ahead.checked_neg().expect("a dyadic angle negates");
    for kind in kinds {
        for (ccw, by) in [(true, &ahead), (false, &back)] {
            let mut m = Motion {
                kind,
                start: c.clone(),
                to: Angle::zero(),
                ccw,
            };
            // From an algebraic start (a flush angle), whose sum with the margin is no rational
            // angle, the end is the shortest dyadic angle within the tolerance of the sum.
            m.to = m.from().checked_add(by).unwrap_or_else(|| {
                let sign = if ccw { 1.0 } else { -1.0 };
                Angle::dyadic_near_degrees(
                    m.from().to_degrees() + sign * margin_deg,
                    ANGLE_TOLERANCE_DEG,
                )
            });
            let cert = match super::motion::certify_by(task, &m, kernel) {
                Ok(cert) => cert,
                Err(e) if e.is_refusal() => return Ok(false),
                Err(e) => return Err(e),
            };
            let same = cert
                .pieces
                .iter()
                .all(|p| p.label == label && p.contacts == cs);
            if !same || cert.ends[1] != label {
                return Ok(false);
            }
        }
    }
    Ok(true)
}
