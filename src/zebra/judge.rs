//! The planner's option to prefer plans a device can execute: a [`StepJudge`] the caller
//! passes to [`plan_judged`](crate::search::plan_judged) (`search` never uses `zebra`).

use crate::search::{Sample, Step, StepJudge};

use super::compile::{compile, placement, zebra_reaches, PalmPath};
use super::model::{Device, FourDof, ZebraCell};

/// Whether an optional second judge accepts the steps (when it wants them at all).
fn also(then: Option<&dyn StepJudge>, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
    then.is_none_or(|j| !j.wants(steps) || j.accepts(steps, samples, ends))
}

/// Accepts the steps the four-DOF device can execute: palm 1 only turns about its surface
/// centre's starting point (where every plan's TILT turns it), and both palms stay within the
/// device's joint limits. Every step is judged on its own, from the plan's world, where palm
/// 1 starts at the origin; so a plan made of accepted steps compiles as a whole.
///
/// It can ask a second judge (such as `sim::SimJudge`) about the steps it accepts.
pub struct FourDofJudge<'a> {
    device: Device,
    then: Option<&'a dyn StepJudge>,
}

impl std::fmt::Debug for FourDofJudge<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FourDofJudge")
            .field("device", &self.device)
            .field("then", &self.then.is_some())
            .finish()
    }
}

impl<'a> FourDofJudge<'a> {
    /// A judge for `device`.
    pub fn new(device: FourDof) -> FourDofJudge<'a> {
        FourDofJudge {
            device: Device::FourDof(Box::new(device)),
            then: None,
        }
    }

    /// The same judge, which also asks `judge` about the steps it accepts (when `judge`
    /// wants them).
    pub fn then(self, judge: &'a dyn StepJudge) -> FourDofJudge<'a> {
        FourDofJudge {
            then: Some(judge),
            ..self
        }
    }
}

impl StepJudge for FourDofJudge<'_> {
    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        let path = PalmPath::from_samples(steps, samples, ends);
        // The pivot is palm 1's start, the plan world's origin: a step starting elsewhere
        // needs palm 1 to have moved already.
        let at_origin = path
            .samples
            .iter()
            .find_map(|s| s.palms[0])
            .is_none_or(|p| p[0].hypot(p[1]) <= super::compile::TRACK_MM);
        at_origin && compile(&path, &self.device).is_ok() && also(self.then, steps, samples, ends)
    }
}

/// Accepts the steps the two-Zebra cell can execute with the plan's origin at one fixed
/// placement, each arm on its elbow-negative branch ([`zebra_reaches`]). The placement is
/// the one [`compile`] would choose for the first TILT the planner asks about (the planner
/// asks about a TILT before anything else); every later step is judged on its own at that
/// placement, so a plan made of accepted steps compiles as a whole.
pub struct ZebraJudge<'a> {
    cell: ZebraCell,
    placement: std::sync::OnceLock<[f64; 2]>,
    then: Option<&'a dyn StepJudge>,
}

impl std::fmt::Debug for ZebraJudge<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ZebraJudge")
            .field("cell", &self.cell.name)
            .field("placement", &self.placement)
            .field("then", &self.then.is_some())
            .finish()
    }
}

impl<'a> ZebraJudge<'a> {
    /// A judge for `cell`.
    pub fn new(cell: ZebraCell) -> ZebraJudge<'a> {
        ZebraJudge {
            placement: std::sync::OnceLock::new(),
            cell,
            then: None,
        }
    }

    /// The same judge, which also asks `judge` about the steps it accepts.
    pub fn then(self, judge: &'a dyn StepJudge) -> ZebraJudge<'a> {
        ZebraJudge {
            then: Some(judge),
            ..self
        }
    }

    /// Where it puts the plan's origin in the cell, mm, once it has seen a TILT.
    pub fn placement(&self) -> Option<[f64; 2]> {
        self.placement.get().copied()
    }
}

impl StepJudge for ZebraJudge<'_> {
    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        let path = PalmPath::from_samples(steps, samples, ends);
        let at = match (self.placement.get(), steps.first()) {
            (Some(at), _) => *at,
            (None, Some(Step::Tilt { .. })) => {
                *self.placement.get_or_init(|| placement(&self.cell, &path))
            }
            // Nothing but a TILT can come first.
            (None, _) => return false,
        };
        zebra_reaches(&self.cell, &path, at) && also(self.then, steps, samples, ends)
    }
}
