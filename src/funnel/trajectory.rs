//! A funnel plan's trajectory as it is built: dense samples of the part's and the palms'
//! poses, the frames where each step starts, and the steps themselves.

//! ([`funnel_plan`]).

use crate::plan::{
    ControllerJson, FrameJson, PartJson, PlanFile, PoseJson, SampleJson, StepJson, TaskJson,
    PLAN_FORMAT,
};
use crate::task::Task;

use super::geometry::{add, turned, V2};
use super::{FunnelOptions, DT_S};

/// The trajectory being built, with its steps.
pub(super) struct Builder {
    pub(super) samples: Vec<SampleJson>,
    pub(super) steps: Vec<StepJson>,
    /// Whether every sample is shifted so that palm 1's centre stays where the first sample
    /// has it ([`super::Pivot::Palm1Centre`]). A shift of the palms and the part together
    /// keeps how they lie to each other and to gravity: a turn about any point becomes the
    /// same turn about palm 1's centre.
    pub(super) pin_palm1: bool,
    /// How fast the corner and the cradle turn, °/s ([`FunnelOptions::turn_rate_deg_s`]).
    pub(super) turn_rate_deg_s: f64,
}

/// The world pose of a palm given in the part's frame (its surface centre and outward
/// normal's angle) when the part's centre of mass is at `com` with orientation `theta`.
pub(super) fn palm_pose(com: V2, theta: f64, centre: V2, normal_deg: f64) -> PoseJson {
    let c = add(com, turned(centre, theta));
    PoseJson {
        x_mm: c[0],
        y_mm: c[1],
        phi_deg: theta + normal_deg + 180.0,
    }
}

impl Builder {
    pub(super) fn push(
        &mut self,
        mut palm1: Option<PoseJson>,
        mut palm2: Option<PoseJson>,
        mut part: PartJson,
    ) {
        let pinned = self.samples.first().and_then(|s| s.palm1.as_ref());
        if let (true, Some(at), Some(p1)) = (self.pin_palm1, pinned, &palm1) {
            let shift = [at.x_mm - p1.x_mm, at.y_mm - p1.y_mm];
            for p in [&mut palm1, &mut palm2].into_iter().flatten() {
                p.x_mm += shift[0];
                p.y_mm += shift[1];
            }
            part.x_mm += shift[0];
            part.y_mm += shift[1];
        }
        let t_s = self.samples.len() as f64 * DT_S;
        self.samples.push(SampleJson {
            t_s,
            palm1,
            palm2,
            part,
        });
    }
    pub(super) fn end_step(&mut self, kind: &str, description: String, dynamic: bool) {
        let end = self.samples.len() - 1;
        self.steps.push(StepJson {
            controller: Some(controller(kind)),
            ..StepJson::bare(kind, description, dynamic, end)
        });
    }
    pub(super) fn last(&self) -> &SampleJson {
        self.samples.last().expect("a funnel starts with a sample")
    }
    pub(super) fn file(&self, task: &Task, o: &FunnelOptions) -> PlanFile {
        PlanFile {
            format: PLAN_FORMAT.to_string(),
            task: TaskJson::of(task),
            catch_gap_mm: 0.0,
            kernel: Default::default(),
            steps: self.steps.clone(),
            // One frame before the first step and one after each, as a planned file has.
            frames: std::iter::once((None, 0))
                .chain(
                    self.steps
                        .iter()
                        .enumerate()
                        .map(|(k, s)| (Some(k), s.trajectory_end)),
                )
                .map(|(after_step, i)| FrameJson {
                    after_step,
                    sample: self.samples[i].clone(),
                })
                .collect(),
            trajectory: self.samples.clone(),
            funnel: Some(o.into()),
        }
    }
}

/// The controller of a funnel step of kind `kind`. Palm 2 comes in flush on the cradle's
/// third edge under force control with no commanded force, a guarded move: it stops where it
/// touches, wherever its position error puts the part. Then it holds its pose while the part
/// turns and palm 1 pivots: the frictionless cradle's forces are gravity's, so no squeeze is
/// commanded. Everywhere else (the corner's tumble, the moves away and round the part) both
/// palms are driven by position.
fn controller(kind: &str) -> ControllerJson {
    match kind {
        "APPROACH" => ControllerJson::force(0.0),
        _ => ControllerJson::position(),
    }
}

/// How many sub-steps a move of `amount` takes at `per_sample` per sample (at least one).
pub(super) fn count(amount: f64, per_sample: f64) -> usize {
    ((amount.abs() / per_sample).ceil() as usize).max(1)
}
