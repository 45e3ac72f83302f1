//! SLIDEs: the part slipping along one palm while the other holds still, where the static
//! label lets it slip that way (the paper's sliding labels), by a chosen distance.

use num_rational::BigRational;

use super::node::Node;
use crate::mechanics::StaticLabel;
use crate::plan::slip_of;
use crate::plan::Step;
use crate::plan::{Config, MotionCache};
use crate::plan::{Kinematics, State, CLEARANCE_MM};
use crate::task::Task;

/// A SLIDE at a node that brings palm `palm`'s contact to `target_mm` on it, when the label
/// there allows the slip.
pub(super) fn slide_to(
    task: &Task,
    memo: &MotionCache,
    kin: &Kinematics,
    node: &Node,
    palm: usize,
    target_mm: f64,
    drag: bool,
) -> Option<Step> {
    let label = memo.outcome(&node.config).ok()?.0;
    slide_step(
        task,
        kin,
        &node.state,
        &node.config,
        label,
        palm,
        target_mm,
        drag,
    )
}

/// A SLIDE at configuration `at` (with everything where `state` has it) that brings palm
/// `palm`'s contact to `target_mm` along it (from its centre), when `label`, the static label
/// at `at`, allows that slip: dragged by the other palm when `drag`, otherwise palm `palm`
/// sliding under the still part. `None` when the slip is under the planner's shortest (2 mm), the label
/// forbids it, or with a friction factor (a slip certified at one friction may stick at a
/// higher one).
#[allow(clippy::too_many_arguments)]
pub fn slide_step(
    task: &Task,
    kin: &Kinematics,
    state: &State,
    at: &Config,
    label: StaticLabel,
    palm: usize,
    target_mm: f64,
    drag: bool,
) -> Option<Step> {
    if task.margins.friction_factor != BigRational::from_integer(1.into()) {
        return None;
    }
    let offset = state.contact_offset(kin, palm)?;
    let by_mm = ((target_mm - offset) * 10.0).round() / 10.0;
    if by_mm.abs() < SLIDE_MIN_MM {
        return None;
    }
    match label {
        StaticLabel::Equilibrium(bits) if bits.allows(palm, slip_of(by_mm)) => Some(Step::Slide {
            palm,
            at: at.clone(),
            by_mm,
            drag,
        }),
        _ => None,
    }
}

/// The SLIDEs the planner tries at `at` (see [`slide_step`]): the part slips along a palm to
/// near either end of it or to its centre, dragged by the other palm or with this palm sliding
/// under it.
pub fn slides(
    task: &Task,
    kin: &Kinematics,
    state: &State,
    at: &Config,
    label: StaticLabel,
) -> Vec<Step> {
    let mut out = Vec::new();
    for palm in 0..2 {
        let reach = kin.half(palm) - CLEARANCE_MM - 3.0;
        for target in [-reach, 0.0, reach] {
            for drag in [true, false] {
                out.extend(slide_step(task, kin, state, at, label, palm, target, drag));
            }
        }
    }
    out
}

/// The shortest SLIDE the planner makes, mm.
pub(super) const SLIDE_MIN_MM: f64 = 2.0;
