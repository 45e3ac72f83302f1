//! The clearance a plan file's controllers promise, checked at every trajectory sample from
//! the file's numbers alone, in f64 with the kinematics' tolerance.
//!
//! A plan never commands interference. At every sample:
//! - no palm's surface cuts into the part at its expected pose;
//! - a position-controlled palm never closes in on the part, by its own motion, nearer than the
//!   step's clearance, touching included: it stops that far short, or keeps touching a part
//!   it already touches (it holds it, or the part came to rest on it), or moves away; nor
//!   does it appear that near;
//! - the two palms keep the step's clearance between them.
//!
//! Only a force-controlled palm 2 comes in to touch, and along its normal it is exempt from
//! the part's clearance: its controller limits what it presses with. In a dynamic step (the
//! TILT's slide, a release's fall, a tumble) the part moves by itself and its expected poses
//! are an engine's, so only cutting in is checked there.

use crate::plan::{ControllerJson, PlanFile, SampleJson};
use crate::task::Task;

use super::kinematics::{
    apart, depth, dot, outline, part_at, point_segment, sub, surfaces, Surface, P2, TOLERANCE_MM,
};

/// Why a trajectory breaks its clearance: the step (0-based), the sample and the reason.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("step {step}, trajectory[{sample}]: {reason}")]
pub struct ClearanceError {
    /// The step the sample belongs to.
    pub step: usize,
    /// The trajectory sample.
    pub sample: usize,
    /// What is wrong.
    pub reason: String,
}

/// The signed gap between a palm's surface and the part: the distance between them when
/// apart, minus how deep the surface cuts into the part when it does, mm.
fn gap(surface: &Surface, part: &[P2]) -> f64 {
    let (a, b) = (surface.end(-surface.half), surface.end(surface.half));
    let mut cut: f64 = 0.0;
    for v in part {
        let h = dot(surface.normal, sub(*v, surface.centre));
        let along = dot(surface.tangent, sub(*v, surface.centre));
        if h < 0.0 && along.abs() <= surface.half {
            cut = cut.max(-h);
        }
    }
    let steps = (2.0 * surface.half / 0.25).ceil().max(1.0) as usize;
    for k in 0..=steps {
        let p = surface.end(-surface.half + 2.0 * surface.half * k as f64 / steps as f64);
        cut = cut.max(depth(part, p));
    }
    if cut > 0.0 {
        return -cut;
    }
    let n = part.len();
    let to_part = (0..n)
        .flat_map(|k| {
            let (p, q) = (part[k], part[(k + 1) % n]);
            [point_segment(a, p, q), point_segment(b, p, q)]
        })
        .fold(f64::INFINITY, f64::min);
    part.iter()
        .map(|v| point_segment(*v, a, b))
        .fold(to_part, f64::min)
}

/// Checks every sample of `file`'s trajectory against its steps' controllers (a step that
/// records none is held to both palms position-controlled and
/// [`crate::plan::PLAN_CLEARANCE_MM`]). Returns the number of samples checked.
pub fn check_clearance(file: &PlanFile, task: &Task) -> Result<usize, ClearanceError> {
    let (part, lengths) = outline(task);
    let palms = |s: &SampleJson| surfaces(s, lengths);
    let mut first = 0;
    for (k, step) in file.steps.iter().enumerate() {
        let position = ControllerJson::position();
        let controller = step.controller.as_ref().unwrap_or(&position);
        let force = [false, controller.palm2_force().is_some()];
        let clearance = controller.clearance_mm;
        for i in first
            ..=step
                .trajectory_end
                .min(file.trajectory.len().saturating_sub(1))
        {
            let fail = |reason: String| ClearanceError {
                step: k,
                sample: i,
                reason,
            };
            let s = &file.trajectory[i];
            let world = part_at(&part, s);
            let now = palms(s);
            let before = (i > 0).then(|| (palms(&file.trajectory[i - 1]), &file.trajectory[i - 1]));
            for j in 0..2 {
                let Some(surface) = &now[j] else { continue };
                if force[j] {
                    continue;
                }
                let g = gap(surface, &world);
                if g < -TOLERANCE_MM {
                    return Err(fail(format!(
                        "palm {} cuts {:.3} mm into the part",
                        j + 1,
                        -g
                    )));
                }
                if g >= clearance - TOLERANCE_MM || step.needs_simulation {
                    continue;
                }
                // Nearer than the clearance, or touching: allowed when the palm touched the
                // part already (it holds it, or leaves it), or when the part, not the palm,
                // closed the gap. The palm's own motion is where it is against the part where
                // it was.
                let closing = match &before {
                    None => true,
                    Some((was, s0)) => match &was[j] {
                        None => true,
                        Some(w) => {
                            let then = part_at(&part, s0);
                            let was = gap(w, &then);
                            was > TOLERANCE_MM && gap(surface, &then) < was - 1e-9
                        }
                    },
                };
                if closing {
                    return Err(fail(format!(
                        "position-controlled palm {} closes in to {:.3} mm of the part \
                         (clearance {clearance} mm)",
                        j + 1,
                        g.max(0.0)
                    )));
                }
            }
            if let [Some(a), Some(b)] = &now[..] {
                let d = apart(a, b);
                if d < clearance - TOLERANCE_MM {
                    return Err(fail(format!(
                        "the palms come {d:.3} mm apart (clearance {clearance} mm)"
                    )));
                }
            }
        }
        first = step.trajectory_end + 1;
    }
    Ok(file.trajectory.len())
}
