//! The methods `twopalm compare` runs, each a [`Method`] of the comparison harness
//! ([`crate::compare`]):
//!
//! - **exact**: the certified planner ([`plan`]) and the exact kernel's labels;
//! - **f64**: the numeric twin: the same planner with every predicate decided by the plain f64
//!   kernel ([`F64Kernel`], [`PlanOptions::kernel`]), its plan judged by [`check_plan`], and
//!   that kernel's labels;
//! - **grid N**: the grid-sampling baseline ([`grid_plan`]), which labels N×N palm angles per
//!   slice in f64 and plans on the grid graph; its label at a point is the label of the grid
//!   point nearest it: what the grid planner believes there.
//!
//! They live here, beside the planner they share a start with, so that the harness knows no
//! planner: [`compare_task`] builds the planner's slice stack once, decomposes the label
//! slices and hands every method to [`measure`].

mod grid;

use crate::algebra::{Angle, ExactKernel, F64Kernel, KernelChoice};
use crate::arrangement::Slice;
use crate::compare::{measure, Method, Probes, TaskReport, Verdict};
use crate::mechanics::StaticLabel;
use crate::plan::{check_plan, Plan};
use crate::search::{plan, planner_start, PlanError, PlanOptions, SliceStack};
use crate::task::Task;

pub use grid::{grid_plan, judge, GridError, GridOptions, GridPlan, GridStats};

use grid::Grid;

/// What a comparison runs.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOptions {
    /// The grid sizes N of the baseline (N×N points per slice).
    pub grids: Vec<usize>,
    /// How many of the planner's slices the label comparison decomposes, spread evenly over
    /// the stack (0: none).
    pub label_slices: usize,
    /// The offsets of the near-boundary points from the exact boundaries, radians.
    pub offsets_rad: Vec<f64>,
    /// The exact planner's options (the grid shares its slices and TILT).
    pub plan: PlanOptions,
    /// The grid search's expansion budget.
    pub grid_max_expansions: usize,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            grids: vec![16, 32, 64, 128],
            label_slices: 6,
            offsets_rad: vec![1e-9, 1e-12],
            plan: PlanOptions::default(),
            grid_max_expansions: GridOptions::new(16).max_expansions,
        }
    }
}

/// The certified planner with one kernel deciding its predicates: `exact`, or its f64 twin.
struct Planner<'a> {
    options: PlanOptions,
    stack: Option<&'a SliceStack>,
}

impl Method for Planner<'_> {
    type Plan = Plan;
    type NoPlan = PlanError;

    fn name(&self) -> String {
        self.options.kernel.name().into()
    }

    fn plan(&self, task: &Task) -> Result<Plan, PlanError> {
        plan(task, &self.options)
    }

    fn judge(&self, task: &Task, plan: &Plan) -> (usize, Verdict) {
        let verdict = match check_plan(task, plan) {
            Ok(()) => Verdict::Passes,
            Err(e) => Verdict::Fails(e.into()),
        };
        (plan.steps.len(), verdict)
    }

    fn label(&self, k: usize, phi: &[Angle; 2]) -> Option<StaticLabel> {
        let scene = self.stack?.slice(k).ok()?.scene().with_phis(phi).ok()?;
        Some(if self.options.kernel.is_exact() {
            scene.static_outcome::<ExactKernel>().label()
        } else {
            scene.static_outcome::<F64Kernel>().label()
        })
    }
}

/// The grid baseline at one N; its labels are read off a grid of its own over the stack.
struct GridMethod<'a> {
    options: GridOptions,
    labels: Option<Grid<'a>>,
}

impl Method for GridMethod<'_> {
    type Plan = GridPlan;
    type NoPlan = GridError;

    fn name(&self) -> String {
        format!("grid {}", self.options.n)
    }

    fn plan(&self, task: &Task) -> Result<GridPlan, GridError> {
        grid_plan(task, &self.options)
    }

    fn judge(&self, task: &Task, plan: &GridPlan) -> (usize, Verdict) {
        let verdict = match judge(task, plan) {
            Ok(_) => Verdict::Passes,
            Err(f) => Verdict::Fails(f),
        };
        (plan.steps.len(), verdict)
    }

    fn label(&self, k: usize, phi: &[Angle; 2]) -> Option<StaticLabel> {
        let grid = self.labels.as_ref()?;
        let at = (k, grid.nearest(&phi[0]), grid.nearest(&phi[1]));
        grid.outcome(at).map(|o| o.label)
    }
}

/// The slices of the label comparison, decomposed, with their index in the stack, and the
/// number that could not be decomposed.
fn label_slices(stack: &SliceStack, count: usize) -> (Vec<(usize, &Slice)>, usize) {
    let len = stack.len();
    let mut picked: Vec<usize> = (0..count.min(len))
        .map(|s| s * len / count.min(len))
        .collect();
    picked.dedup();
    let mut failed = 0;
    let mut out = Vec::new();
    for k in picked {
        match stack.slice(k) {
            Ok(slice) => out.push((k, slice)),
            Err(_) => failed += 1,
        }
    }
    (out, failed)
}

/// Runs every method on one task: exact, f64, then the grids in order. `progress` is told
/// each method as it starts.
pub fn compare_task(task: &Task, options: &CompareOptions, progress: &dyn Fn(&str)) -> TaskReport {
    // Without a start (the part does not rest, or the TILT does not slide it) no method plans
    // and there are no slices to compare labels on.
    let stack = planner_start(task, &options.plan)
        .ok()
        .map(|(_, stack)| stack);
    let (mut decomposed, mut failed) = (0, 0);
    let mut probes = Probes::default();
    if let Some(stack) = &stack {
        progress("decomposing the label slices");
        let (slices, not) = label_slices(stack, options.label_slices);
        (decomposed, failed) = (slices.len(), not);
        probes = Probes::new(slices, &options.offsets_rad);
    }
    let mut methods = Vec::new();
    // The exact planner, then its numeric twin: the same planner and options, every
    // predicate in f64. Both plans are judged by the exact checker.
    for kernel in [KernelChoice::Exact, KernelChoice::F64] {
        let twin = Planner {
            options: PlanOptions {
                kernel,
                ..options.plan.clone()
            },
            stack: stack.as_ref(),
        };
        methods.push(measure(&twin, task, &probes, progress));
    }
    for &n in &options.grids {
        let grid = GridMethod {
            options: GridOptions {
                max_expansions: options.grid_max_expansions,
                plan: options.plan.clone(),
                ..GridOptions::new(n)
            },
            labels: stack.as_ref().map(|s| Grid::new(task, s, n)),
        };
        methods.push(measure(&grid, task, &probes, progress));
    }
    TaskReport {
        task: task.name.clone(),
        label_slices: decomposed,
        failed_slices: failed,
        methods,
    }
}
