//! An independent checker of plan files: every step decided again from the file's exact
//! numbers by methods that share no decision code with the planner.
//!
//! - **Equilibrium and sliding** by exact rational linear programming over the contact forces
//!   ([`crate::algebra::lp`]): at each configuration the plan relies on, the part's vertices
//!   and the palm normals are rebuilt as exact rational vectors from the tan-halves, the
//!   vertices each palm touches are those minimising the dot product with its normal, and the
//!   part is held when nonnegative weights on the friction-cone edges balance the weight, force
//!   and torque about the centre of mass; a slip is possible when forces on the slipping palm's
//!   cone edge opposing the slip, and anywhere in the other cone, do (`geometry`, `forces`).
//! - **No label boundary crossed during a REGRIP or ROTATE** (`motion`): the critical
//!   polynomials in the moving angle's tan-half are built afresh (contact changes, and the
//!   3×3 determinants among the weight and the cone-edge wrenches), their real roots isolated
//!   exactly, and the verdict at a rational sample between every two consecutive roots compared
//!   with the certificate's piece there.
//! - **The kinematics** of every trajectory sample, in f64 with a stated tolerance
//!   (`kinematics`), and the clearance its steps' controllers promise ([`check_clearance`]).
//!
//! Imports, and nothing else of the crate: `crate::algebra` (rationals, `Angle`, `Algebraic`,
//! `ZPoly`, root isolation, `lp`), `crate::task` (`Task`) and `crate::plan`'s data types and
//! file parsing (`PlanFile`, `StepJson`, `ConfigJson`, `AngleJson`, `CertificateJson`,
//! `PoseJson`, `SampleJson`, `ControllerJson`, the constants `CLEARANCE_MM` and
//! `PLAN_CLEARANCE_MM`). No `mechanics`, `arrangement` or
//! `search`, and none of `plan`'s decision code (`check`, `certify`, `check_plan`,
//! `keeps_margin`, `turn_end`, `MotionCache`): `tests/independent_checker.rs` greps for them.

mod clearance;
mod exact;
mod forces;
mod geometry;
mod kinematics;
mod labels;
mod motion;
mod report;
mod steps;

pub use clearance::{check_clearance, ClearanceError};
pub use report::{CheckError, CheckReport, StepCheck};

use crate::plan::PlanFile;

/// Checks a plan file: the task it echoes, then every step's mechanics and every trajectory
/// sample's geometry. The error names the first failing step, by index and kind.
pub fn check_file(file: &PlanFile) -> Result<CheckReport, CheckError> {
    let kind = |k: usize| {
        file.steps
            .get(k)
            .map_or_else(|| "END".to_string(), |s| s.kind.clone())
    };
    if file.funnel.is_some() {
        return Err(CheckError {
            step: 0,
            kind: "FILE".into(),
            reason: "a funnel plan carries no certificates; this checker does not decide it".into(),
        });
    }
    let task = file.task().map_err(|e| CheckError {
        step: 0,
        kind: "FILE".into(),
        reason: format!("the task: {e}"),
    })?;
    let statics = steps::check_steps(file, &task);
    let geometry = kinematics::check_trajectory(file, &task).and_then(|n| {
        check_clearance(file, &task)
            .map(|_| n)
            .map_err(|e| (e.step, format!("trajectory[{}]: {}", e.sample, e.reason)))
    });
    // The first failing step, the mechanics first when both fail at one step.
    let failure = match (&statics, &geometry) {
        (Err((a, e)), Err((b, g))) => Some(if a <= b { (*a, e) } else { (*b, g) }),
        (Err((a, e)), Ok(_)) | (Ok(_), Err((a, e))) => Some((*a, e)),
        (Ok(_), Ok(_)) => None,
    };
    if let Some((step, reason)) = failure {
        return Err(CheckError {
            step,
            kind: kind(step),
            reason: reason.clone(),
        });
    }
    let (Ok(said), Ok(samples)) = (statics, geometry) else {
        unreachable!("a failure returned above");
    };
    Ok(CheckReport {
        steps: said
            .into_iter()
            .enumerate()
            .map(|(k, checked)| StepCheck {
                step: k,
                kind: kind(k),
                checked,
            })
            .collect(),
        samples,
    })
}
