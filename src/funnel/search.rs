//! Trying corners: both sides, the one towards the goal first, several corner angles and
//! turns, each judged in the nominal world and by perturbed runs in both engines, the first
//! that always ends on the goal edge kept ([`search_funnel`]).

use rayon::prelude::*;

use crate::plan::PlanFile;
use crate::sim::{execute, EngineKind, ExecuteOptions, Perturbation, PerturbationModel};
use crate::task::Task;

use super::build::{funnel_plan, least_from_crease};
use super::{Funnel, FunnelError, FunnelOptions, Pivot, Side, DEFAULT_TURN_RATE_DEG_S};

/// The corners [`search_funnel`] tries, in order, on each side in turn (first the side that
/// tips the part towards the goal edge the shorter way round), each with every turn of
/// [`SEARCH_TURNS_DEG`].
pub const SEARCH_CORNERS_DEG: [f64; 6] = [60.0, 90.0, 45.0, 75.0, 105.0, 120.0];
/// The turns [`search_funnel`] tries for each corner.
pub const SEARCH_TURNS_DEG: [f64; 3] = [120.0, 90.0, 150.0];
/// The turn rates [`search_funnel`] tries for each corner and turn, °/s: first fast, a plan
/// under half as long to judge and to execute; then, for a corner whose fast tumble lands
/// nominally but not in every perturbed world, the default, slow enough for a part whose
/// tumble the fast corner overruns (the Figure 4 block's, at 60°).
pub const SEARCH_TURN_RATES_DEG_S: [f64; 2] = [30.0, DEFAULT_TURN_RATE_DEG_S];
/// The seed of the trials that judge a candidate: not `verify`'s default, so that the
/// trials that choose a funnel are not the ones that measure it.
pub const SEARCH_SEED: u64 = 1001;

/// The perturbed runs, in each engine, that judge each corner when `twopalm plan` and
/// `twopalm funnel` search by default.
pub const DEFAULT_TRIALS: usize = 10;

/// A funnel that [`search_funnel`] chose, and how its perturbed runs went.
#[derive(Clone, Debug)]
pub struct JudgedFunnel {
    /// The plan.
    pub funnel: Funnel,
    /// How many of the perturbed runs ended on the goal edge.
    pub successes: usize,
    /// How many perturbed runs judged it: the trials in each engine, or fewer where the
    /// judging stopped at a failure because a slower turn rate was to be tried next.
    pub runs: usize,
}

impl JudgedFunnel {
    /// Whether every perturbed run ended on the goal edge.
    pub fn always_succeeded(&self) -> bool {
        self.successes == self.runs
    }
}

/// The sides in the order they are tried: first the one that tips the part towards the goal
/// edge the shorter way round. A corner at palm 1's right end tips the part over the start
/// edge's right end, the vertex it shares with the next edge counter-clockwise, so the
/// right corner rolls the part through edges `start + 1, start + 2, …` and the left one
/// through `start − 1, start − 2, …`. Ties go right first.
fn sides(task: &Task) -> [Side; 2] {
    let n = task.part.len();
    let right = (task.goal_edge + n - task.start_edge) % n;
    let left = (task.start_edge + n - task.goal_edge) % n;
    if left < right {
        [Side::Left, Side::Right]
    } else {
        [Side::Right, Side::Left]
    }
}

/// The candidates in the order they are tried: each side of [`sides`], then each corner
/// angle of [`SEARCH_CORNERS_DEG`], then each turn of [`SEARCH_TURNS_DEG`], at the first rate
/// of [`SEARCH_TURN_RATES_DEG_S`], with `base`'s distances, except that the part starts
/// farther from the crease where a corner leaning over it needs that to start clear of its
/// wall: a whole millimetre more than the least.
fn candidates(task: &Task, base: &FunnelOptions) -> Vec<FunnelOptions> {
    let mut all = Vec::new();
    for side in sides(task) {
        for corner_deg in SEARCH_CORNERS_DEG {
            for turn_deg in SEARCH_TURNS_DEG {
                let o = FunnelOptions {
                    side,
                    corner_deg,
                    turn_deg,
                    ..base.clone()
                };
                let least = least_from_crease(task, &o);
                all.push(FunnelOptions {
                    from_crease_mm: o.from_crease_mm.max(least.ceil() + 1.0),
                    turn_rate_deg_s: SEARCH_TURN_RATES_DEG_S[0],
                    ..o
                });
            }
        }
    }
    all
}

/// The candidate's plan, if it builds, `accepts` it, and its nominal run ends on the goal edge
/// in every engine: the tumble is dynamic, and a tumble that only one contact model carries
/// through is no funnel. A corner turning about its crease that `accepts` refuses (a device
/// that cannot move palm 1's centre, say) is tried again turning about palm 1's centre.
fn nominal(task: &Task, o: &FunnelOptions, accepts: &Accepts<'_>) -> Option<Funnel> {
    let corner = format!("{}, {} mm from the crease", o.describe(), o.from_crease_mm);
    let built = funnel_plan(task, o)
        .inspect_err(|e| tracing::debug!("funnel refused: {corner}: {e}"))
        .ok()?;
    let f = if accepts(&built.plan) {
        built
    } else if o.pivot == Pivot::Crease {
        let centred = FunnelOptions {
            pivot: Pivot::Palm1Centre,
            ..o.clone()
        };
        let f = funnel_plan(task, &centred)
            .ok()
            .filter(|f| accepts(&f.plan));
        if f.is_none() {
            tracing::debug!("funnel refused: {corner}: the device cannot execute it");
        }
        f?
    } else {
        tracing::debug!("funnel refused: {corner}: the device cannot execute it");
        return None;
    };
    for engine in EngineKind::ALL {
        match execute(
            &f.plan,
            &Perturbation::default(),
            &ExecuteOptions::in_engine(engine),
        ) {
            Ok(e) if e.succeeded() => {}
            Ok(e) => {
                let why = e.failure.map_or_else(String::new, |f| f.to_string());
                tracing::debug!(
                    "funnel refused: {corner}: fails in {}: {why}",
                    engine.name()
                );
                return None;
            }
            Err(e) => {
                tracing::debug!(
                    "funnel refused: {corner}: {} cannot run it: {e}",
                    engine.name()
                );
                return None;
            }
        }
    }
    Some(f)
}

/// Perturbed runs made at once by a judge that stops at the first failure: a fixed number,
/// not the pool's, so where it stops, and what it reports, is the same on every machine.
const JUDGE_CHUNK: usize = 2;

/// How `f`'s perturbed runs go, `trials` in each engine at `verify`'s default perturbations
/// ([`SEARCH_SEED`], the worlds [`PerturbationModel::world`] draws, as `verify` would): the
/// runs that end on the goal edge, and the runs made. With `stop_at_failure` they stop after
/// the [`JUDGE_CHUNK`] runs in which one first fails: a corner that is tried slower next
/// needs only to be seen failing.
fn judge(f: &Funnel, trials: usize, stop_at_failure: bool) -> (usize, usize) {
    let model = PerturbationModel::default();
    let chunk = if stop_at_failure {
        JUDGE_CHUNK
    } else {
        trials.max(1)
    };
    let (mut successes, mut runs) = (0, 0);
    for engine in EngineKind::ALL {
        let options = ExecuteOptions::in_engine(engine);
        for start in (0..trials).step_by(chunk) {
            let ended: Vec<bool> = (start..trials.min(start + chunk))
                .into_par_iter()
                .map(|i| {
                    execute(&f.plan, &model.world(SEARCH_SEED, i as u64), &options)
                        .is_ok_and(|e| e.succeeded())
                })
                .collect();
            let k = ended.iter().filter(|&&ok| ok).count();
            successes += k;
            runs += ended.len();
            if stop_at_failure && k < ended.len() {
                return (successes, runs);
            }
        }
    }
    (successes, runs)
}

/// What [`search_funnel`] tells a caller of each candidate tried: its corner, and `None`
/// when it is not accepted or fails nominally, else its successes and the perturbed runs
/// made.
pub type Tried<'a> = dyn FnMut(&FunnelOptions, Option<(usize, usize)>) + 'a;

/// What a caller asks of a candidate plan beyond executing, before it is run: that a device
/// can execute it, say.
pub type Accepts<'a> = dyn Fn(&PlanFile) -> bool + Sync + 'a;

/// A funnel plan found by trying corners: both sides, the one that tips the part towards the
/// goal edge the shorter way round first, each with the corners of [`SEARCH_CORNERS_DEG`]
/// and the turns of [`SEARCH_TURNS_DEG`], at the first rate of [`SEARCH_TURN_RATES_DEG_S`]
/// and, where that lands nominally but not in every perturbed run, at the slower ones in
/// turn. Each is built with [`funnel_plan`] and kept when
/// `accepts` takes it (turning about palm 1's centre if `accepts` refuses it turning about
/// its crease) and its nominal run ends on the goal edge in both engines; those are judged
/// by `trials` perturbed runs in each engine at `verify`'s default perturbations
/// ([`SEARCH_SEED`]). It returns the first, in the order tried, that succeeds in all of
/// them, or else the best; `progress` hears of every candidate judged, with its successes
/// and the runs made (`None`: it is not accepted or fails nominally). Candidates are built
/// and run nominally a few at a time, as many as rayon has threads, so the search stops soon
/// after the first that works. [`FunnelError::NoCorner`] when no corner gives a plan that
/// works in the nominal world.
pub fn search_funnel(
    task: &Task,
    base: &FunnelOptions,
    trials: usize,
    accepts: &Accepts<'_>,
    progress: &mut Tried<'_>,
) -> Result<JudgedFunnel, FunnelError> {
    base.validate()?;
    if task.table.is_some() {
        return Err(FunnelError::StartsOnTable);
    }
    let mut best: Option<JudgedFunnel> = None;
    let all = candidates(task, base);
    for chunk in all.chunks(rayon::current_num_threads().max(1)) {
        let built: Vec<Option<Funnel>> = chunk
            .par_iter()
            .map(|o| nominal(task, o, accepts))
            .collect();
        for (o, f) in chunk.iter().zip(built) {
            let mut built = f;
            let mut rates = SEARCH_TURN_RATES_DEG_S[1..].iter();
            let mut o = o.clone();
            loop {
                let Some(funnel) = built else {
                    progress(&o, None);
                    break;
                };
                let (successes, runs) = judge(&funnel, trials, !rates.as_slice().is_empty());
                let judged = JudgedFunnel {
                    successes,
                    funnel,
                    runs,
                };
                progress(&o, Some((successes, runs)));
                if judged.always_succeeded() {
                    return Ok(judged);
                }
                if best.as_ref().is_none_or(|b| judged.successes > b.successes) {
                    best = Some(judged);
                }
                // It lands nominally but not always: the same corner, turning slower.
                let Some(&turn_rate_deg_s) = rates.next() else {
                    break;
                };
                o = FunnelOptions {
                    turn_rate_deg_s,
                    ..o
                };
                built = nominal(task, &o, accepts);
            }
        }
    }
    best.ok_or(FunnelError::NoCorner)
}
