//! The planner's option to prefer plans the four-degree-of-freedom device can execute: a
//! [`StepJudge`] the caller passes to [`plan_judged`](crate::search::plan_judged) (`search`
//! never uses `zebra`).

use crate::search::{Sample, Step, StepJudge};

use super::compile::{compile, PalmPath};
use super::model::{Device, FourDof};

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
        at_origin
            && compile(&path, &self.device).is_ok()
            && self
                .then
                .is_none_or(|j| !j.wants(steps) || j.accepts(steps, samples, ends))
    }
}
