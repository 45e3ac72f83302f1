//! `--strategy`, shared by `plan` and `batch`: whether a funnel plan is tried before the
//! certified search, and the funnel search both commands run.

use twopalm::funnel::{search_funnel, FunnelError, FunnelOptions, JudgedFunnel, DEFAULT_TRIALS};
use twopalm::funnel::{SEARCH_CORNERS_DEG, SEARCH_TURNS_DEG, SEARCH_TURN_RATES_DEG_S};
use twopalm::task::Task;

use super::planner::{PlannerArgs, Simulate};

/// The flag that chooses between the funnel and the certified search.
#[derive(Clone, Debug, clap::Args)]
pub(crate) struct StrategyArgs {
    /// How to plan. auto: a funnel plan first, kept only when it executes in both engines
    /// in the nominal world and in every perturbed run that judges it, then the certified
    /// search; it tries the funnel only when none of the search's flags below but --device is
    /// given, the part does not start on a table, and --simulate is not none. With --device a
    /// funnel is kept only if the device can execute it. search: the certified
    /// search alone. funnel: a funnel plan alone (as `twopalm funnel` finds).
    #[arg(long, value_enum, default_value = "auto")]
    pub(crate) strategy: Strategy,
}

/// How a task is planned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Strategy {
    /// A funnel that executes, else the certified search.
    Auto,
    /// The certified search alone.
    Search,
    /// A funnel plan alone.
    Funnel,
}

impl StrategyArgs {
    /// Whether a funnel is tried for `task` before (or, with `funnel`, instead of) the search:
    /// `auto` tries one only where the search's own flags, a table under the part or
    /// `--simulate none` do not ask for the certified search alone.
    pub(crate) fn funnel_first(&self, planner: &PlannerArgs, task: &Task) -> bool {
        match self.strategy {
            Strategy::Auto => {
                !planner.asks_for_search()
                    && task.table.is_none()
                    && planner.simulate != Simulate::None
            }
            Strategy::Search => false,
            Strategy::Funnel => true,
        }
    }

    /// Whether a task with no funnel plan is answered "no plan" rather than searched.
    pub(crate) fn funnel_only(&self) -> bool {
        self.strategy == Strategy::Funnel
    }
}

/// How many corners [`find_funnel`] may try: both sides, each corner, turn and rate (a
/// slower rate only where the faster one lands but not always).
pub(crate) fn corner_count() -> usize {
    2 * SEARCH_CORNERS_DEG.len() * SEARCH_TURNS_DEG.len() * SEARCH_TURN_RATES_DEG_S.len()
}

/// A funnel plan that ends on the goal edge in both engines, nominally and in every one of
/// [`DEFAULT_TRIALS`] perturbed runs in each, and that `--device` can execute; `Err` says why
/// there is none. `tried` hears of each corner judged.
pub(crate) fn find_funnel(
    task: &Task,
    planner: &PlannerArgs,
    tried: &mut dyn FnMut(),
) -> Result<JudgedFunnel, String> {
    let found = search_funnel(
        task,
        &FunnelOptions::default(),
        DEFAULT_TRIALS,
        &|plan| planner.device_executes(plan),
        &mut |_, _| tried(),
    );
    match found {
        Ok(judged) if judged.always_succeeded() => Ok(judged),
        Ok(judged) => Err(format!(
            "the best corner's plan ends on the goal edge in {} of {} perturbed runs, \
             and a funnel is kept only when all do",
            judged.successes, judged.runs
        )),
        Err(FunnelError::NoCorner) => Err(format!(
            "no corner's tumble ends on the goal edge in both engines' nominal worlds{}",
            if planner.device_executes_all() {
                ""
            } else {
                ", among the plans the device (--device) can execute"
            }
        )),
        Err(e) => Err(e.to_string()),
    }
}
