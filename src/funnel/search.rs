//! Trying corners: both sides, several corner angles and turns, each judged in the nominal
//! world and by perturbed runs, the first that always ends on the goal edge kept
//! ([`search_funnel`]).

use crate::sim::{execute, ExecuteOptions, Perturbation};
use crate::task::Task;

use super::build::funnel_plan;
use super::{Funnel, FunnelError, FunnelOptions, Side};

/// The corners [`search_funnel`] tries, in order: both sides, then corner angles, then turns.
pub const SEARCH_CORNERS_DEG: [f64; 6] = [60.0, 90.0, 45.0, 75.0, 105.0, 120.0];
/// The turns [`search_funnel`] tries for each corner.
pub const SEARCH_TURNS_DEG: [f64; 3] = [120.0, 90.0, 150.0];
/// The seed of the trials that judge a candidate: not `verify`'s default, so that the
/// trials that choose a funnel are not the ones that measure it.
pub const SEARCH_SEED: u64 = 1001;

/// A funnel plan found by trying corners: each side, corner angle and turn of
/// [`SEARCH_CORNERS_DEG`] and [`SEARCH_TURNS_DEG`] (the distances of `base`), each built with [`funnel_plan`], kept when its nominal run
/// ends on the goal edge and judged by `trials` perturbed runs at `verify`'s default
/// perturbations ([`SEARCH_SEED`]). It returns the first that succeeds in all of them, or
/// else the best, with how many succeeded; `progress` hears of every candidate.
/// [`FunnelError::NoCorner`] when no corner gives a plan that works in the nominal world.
pub fn search_funnel(
    task: &Task,
    base: &FunnelOptions,
    trials: usize,
    progress: &mut dyn FnMut(&FunnelOptions, Option<usize>),
) -> Result<(Funnel, usize), FunnelError> {
    base.validate()?;
    if task.table.is_some() {
        return Err(FunnelError::StartsOnTable);
    }
    let mut best: Option<(Funnel, usize)> = None;
    for side in [Side::Right, Side::Left] {
        for corner_deg in SEARCH_CORNERS_DEG {
            for turn_deg in SEARCH_TURNS_DEG {
                let o = FunnelOptions {
                    side,
                    corner_deg,
                    turn_deg,
                    ..base.clone()
                };
                let works = funnel_plan(task, &o).ok().filter(|f| {
                    execute(
                        &f.plan,
                        &Perturbation::default(),
                        &ExecuteOptions::default(),
                    )
                    .is_ok_and(|e| e.succeeded())
                });
                let Some(f) = works else {
                    progress(&o, None);
                    continue;
                };
                let model = crate::sim::PerturbationModel::default();
                let options = ExecuteOptions::default();
                let k =
                    crate::sim::monte_carlo(&f.plan, &model, trials, SEARCH_SEED, &options, &|| {})
                        .map_or(0, |s| s.successes);
                progress(&o, Some(k));
                if k == trials {
                    return Ok((f, k));
                }
                if best.as_ref().is_none_or(|(_, b)| k > *b) {
                    best = Some((f, k));
                }
            }
        }
    }
    best.ok_or(FunnelError::NoCorner)
}
