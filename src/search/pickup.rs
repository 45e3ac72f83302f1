//! Picking the part up off a table, before the TILT (the paper's section 7.1).
//!
//! - PUSH: palm 2 pushes the part, lying on the table on the start edge, along the table and
//!   onto palm 1, which waits beside the table's edge. [`push_holds`] certifies it; the
//!   planner starts a task on a table with it.
//! - TIP: palm 2 pivots the part about its table contact. [`certify_tip`] certifies it as a
//!   ROTATE with the table in palm 1's place. The planner does not use it yet.

use crate::algebra::{Angle, KernelChoice};
use crate::task::Task;

use crate::plan::{horizontal, push_holds, resting_orientation, Config, ANGLE_TOLERANCE_DEG};

use super::no_plan::PlanError;

/// The palm 2 angles tried for a PUSH, in order: nearly square to the table, leaning onto the
/// part's upper corner, first, then steeper (rational, from degrees).
fn push_angles() -> Vec<Angle> {
    [185.0, 190.0, 200.0, 210.0, 225.0]
        .map(|deg| Angle::dyadic_near_degrees(deg, ANGLE_TOLERANCE_DEG))
        .to_vec()
}

/// The PUSH configurations that [`push_holds`] certifies, in the order [`push_angles`] tries
/// them, when the task starts on a table (`None` otherwise). `task` is the task as given.
pub(super) fn pushes(task: &Task, kernel: KernelChoice) -> Result<Option<Vec<Config>>, PlanError> {
    if task.table.is_none() {
        return Ok(None);
    }
    let mut found = Vec::new();
    let mut why = Vec::new();
    for phi2 in push_angles() {
        let at = Config {
            theta: resting_orientation(&task.part, task.start_edge),
            phi: [horizontal(), phi2],
        };
        match push_holds(task, &at, kernel) {
            Ok(()) => found.push(at),
            Err(e) => why.push(format!("φ₂ = {:.0}°: {e}", at.phi[1].to_degrees())),
        }
    }
    if found.is_empty() {
        return Err(PlanError::NoPush(why.join("; ")));
    }
    Ok(Some(found))
}
