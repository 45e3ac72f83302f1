//! The planner's option to prefer plans a device can execute: a [`StepJudge`] the caller
//! passes to [`plan_judged`](crate::search::plan_judged) (`search` never uses `zebra`).

use std::collections::HashMap;
use std::sync::Mutex;

use crate::plan::{Lineage, Sample, Step, StepJudge};

use super::compile::{compile, reaching_placements, PalmPath};
use super::model::{Device, FourDof, ZebraCell};
use super::placement::{placement_grid, PLACEMENT_GRID_MM};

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

/// Accepts the steps the two-Zebra cell can execute with the plan's origin at one placement
/// for the whole plan, each arm on its elbow-negative branch ([`zebra_reaches`](super::zebra_reaches)). It tries
/// the placements of a grid [`PLACEMENT_GRID_MM`] apart ([`placement_grid`]) and remembers,
/// for every search node it accepts, those at which all the steps from the start to it are
/// reachable; a node's steps are accepted when some of its parent's placements reach them
/// too. So a plan made of accepted steps is reachable as a whole at some placement of the
/// grid, and the placement is not settled before the plan is: the first TILT fits many.
pub struct ZebraJudge<'a> {
    cell: ZebraCell,
    grid: Vec<[f64; 2]>,
    /// For each node accepted, the indices into `grid` of the placements that reach every
    /// step up to it.
    reaching: Mutex<HashMap<usize, Vec<u32>>>,
    then: Option<&'a dyn StepJudge>,
}

impl std::fmt::Debug for ZebraJudge<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ZebraJudge")
            .field("cell", &self.cell.name)
            .field("placements", &self.grid.len())
            .field("then", &self.then.is_some())
            .finish()
    }
}

impl<'a> ZebraJudge<'a> {
    /// A judge for `cell`.
    pub fn new(cell: ZebraCell) -> ZebraJudge<'a> {
        ZebraJudge {
            grid: placement_grid(&cell, PLACEMENT_GRID_MM),
            cell,
            reaching: Mutex::default(),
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
}

impl StepJudge for ZebraJudge<'_> {
    /// Whether the steps, as a plan of their own from the start, are reachable at some
    /// placement.
    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        self.accepts_at(Lineage::default(), steps, samples, ends)
    }

    fn accepts_at(&self, at: Lineage, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        let before: Vec<u32> = match at.from {
            // Only a TILT, or a PUSH off a table, can start a plan.
            None if matches!(steps.first(), Some(Step::Tilt { .. } | Step::Push { .. })) => {
                (0..self.grid.len() as u32).collect()
            }
            None => return false,
            // A parent it never accepted has no placements.
            Some(parent) => self
                .reaching
                .lock()
                .expect("no judge panics holding the lock")
                .get(&parent)
                .cloned()
                .unwrap_or_default(),
        };
        let path = PalmPath::from_samples(steps, samples, ends);
        let candidates: Vec<[f64; 2]> = before.iter().map(|&k| self.grid[k as usize]).collect();
        let reached = reaching_placements(&self.cell, &path, &candidates);
        if reached.is_empty() || !also(self.then, steps, samples, ends) {
            return false;
        }
        if let Some(node) = at.to {
            let kept = reached.into_iter().map(|k| before[k]).collect();
            self.reaching
                .lock()
                .expect("no judge panics holding the lock")
                .insert(node, kept);
        }
        true
    }
}
