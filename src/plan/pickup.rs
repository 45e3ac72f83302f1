//! The certificates of picking the part up off a table, before the TILT (the paper's section 7.1).
//!
//! - PUSH: palm 2 pushes the part, lying on the table on the start edge, along the table and
//!   onto palm 1, which waits beside the table's edge. [`push_holds`] certifies it; the
//!   planner starts a task on a table with it.
//! - TIP: palm 2 pivots the part about its table contact. [`certify_tip`] certifies it as a
//!   ROTATE with the table in palm 1's place. The planner does not use it yet.

use crate::algebra::KernelChoice;
use crate::mechanics::{edge_rest_by, ContactKind, EdgeRest, SlipDir, StaticLabel};
use crate::task::Task;

use super::config::{horizontal, resting_orientation};
use super::margin::pessimistic;
use super::motion::{certify, Certificate, Config, Motion, MotionCache, MotionKind, Rejection};

/// Whether palm 2, at `at.phi[1]`, can push the part lying on the start edge along the
/// surface under it towards palm 1 (along the horizontal surface's tangent `+t`), sticking
/// while the part slips: decided by `kernel` on the table and on palm 1, each time with the
/// slipping surface's friction multiplied by the task's friction factor and palm 2's divided
/// by it, so that the margin covers both ways. The part must also rest on the table on the
/// start edge. `task` is the task as given, not the pessimistic one the search plans with. `Err` says why not.
pub fn push_holds(task: &Task, at: &Config, kernel: KernelChoice) -> Result<(), String> {
    let table = task
        .table
        .as_ref()
        .ok_or("a PUSH needs a table, and the task has none")?;
    let part = &task.part;
    if at.theta != resting_orientation(part, task.start_edge) || at.phi[0] != horizontal() {
        return Err("the part does not lie on the start edge on a horizontal surface".into());
    }
    match edge_rest_by(kernel, part, task.start_edge, &horizontal(), &table.mu) {
        Some(EdgeRest::Rests) => {}
        other => {
            return Err(format!(
                "the part does not rest on the table on the start edge: {other:?}"
            ))
        }
    }
    let factor = &task.margins.friction_factor;
    for (mu, surface) in [(&table.mu, "the table"), (&task.friction[0], "palm 1")] {
        let mut t = task.clone();
        t.friction = [mu * factor, &task.friction[1] / factor];
        let (label, cs) = MotionCache::with_kernel(&t, kernel)
            .outcome(at)
            .map_err(|e| e.to_string())?;
        if cs.first() != Some(&ContactKind::Edge(task.start_edge)) {
            return Err(format!("on {surface}, the part touches it at {cs:?}"));
        }
        match label {
            StaticLabel::Equilibrium(bits) if bits.allows(0, SlipDir::Plus) => {}
            _ => {
                return Err(format!(
                    "on {surface}, the label {} does not let palm 2 push the part towards palm 1",
                    label.letter()
                ))
            }
        }
    }
    Ok(())
}

/// The task whose surface 1 is the table: palm 1's friction replaced by the table's, each
/// divided by the task's friction factor as the certificates decide equilibria. `None`
/// without a table.
fn on_table(task: &Task) -> Option<Task> {
    let mut t = task.clone();
    t.friction[0] = task.table.as_ref()?.mu.clone();
    Some(pessimistic(&t))
}

/// Certifies a TIP: palm 2 pivots the part about its table contact, turning it from
/// `motion.start` to `motion.to`, the part's table contact sticking and palm 2 translating
/// with its own contact, as in a ROTATE. `motion` is a ROTATE whose `start.phi[0]` is the
/// table (90°); the certificate is the ROTATE's, with the table in palm 1's place, so along
/// the whole turn the part is in equilibrium between the table and palm 2, with friction
/// divided by the task's friction factor. `task` is the task as given.
///
/// ```
/// use twopalm::algebra::Angle;
/// use twopalm::plan::{certify_tip, resting_orientation, Config, Motion, MotionKind};
/// use twopalm::task::Task;
/// // The Figure 3 block standing on a short edge on the table, palm 2 leaning on its upper
/// // corner.
/// let mut task = Task::load("fixtures/figure3_table.json".as_ref()).unwrap();
/// task.start_edge = 1;
/// let upright = resting_orientation(&task.part, 1);
/// let tip = |by: f64| Motion {
///     kind: MotionKind::Rotate,
///     start: Config {
///         theta: upright.clone(),
///         phi: [Angle::from_degrees(90.0).angle, Angle::from_degrees(200.0).angle],
///     },
///     to: upright
///         .checked_add(&Angle::from_degrees(by).angle)
///         .unwrap(),
///     ccw: true,
/// };
/// // Up to 10° the push holds it; past its balance point (12.2°) nothing can.
/// assert!(certify_tip(&task, &tip(10.0)).is_ok());
/// assert!(certify_tip(&task, &tip(14.0)).is_err());
/// ```
pub fn certify_tip(task: &Task, motion: &Motion) -> Result<Certificate, Rejection> {
    let table = on_table(task)
        .ok_or_else(|| Rejection::Malformed("a TIP needs a table, and the task has none".into()))?;
    if motion.kind != MotionKind::Rotate || motion.start.phi[0] != horizontal() {
        return Err(Rejection::Malformed(
            "a TIP is a ROTATE about the part's contact with the table (φ₁ = 90°)".into(),
        ));
    }
    certify(&table, motion)
}
