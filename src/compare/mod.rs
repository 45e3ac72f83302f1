//! The exact planner against numeric ones (`twopalm compare`, issue 10): on the same task,
//!
//! - **exact**: the certified planner ([`plan`]) and the exact kernel's labels;
//! - **f64**: the numeric twin: the same planner with every predicate decided by the plain f64
//!   kernel ([`F64Kernel`], [`PlanOptions::kernel`]), its plan judged by [`check_plan`], and
//!   that kernel's labels;
//! - **grid N**: the grid-sampling baseline ([`grid_plan`]), which labels N×N palm angles per
//!   slice in f64 and plans on the grid graph.
//!
//! For each method it measures the time, whether a plan was found, whether the plan passes the
//! exact certificate checker ([`check_plan`]; for a grid plan, every motion certified exactly
//! first, see [`judge`]), and how many labels disagree with the exact decomposition at its
//! cells' sample points, at points a tiny angle off its boundaries, and exactly on the sides
//! where a palm lies flush on an edge. A grid's label at a point is the label of the grid
//! point nearest it: what the grid planner believes there.

mod grid;
mod labels;

use std::time::Instant;

use num_rational::BigRational;
use num_traits::{One, Zero};
use serde::Serialize;

use crate::algebra::{ExactKernel, F64Kernel, KernelChoice};
use crate::arrangement::Slice;
use crate::mechanics::StaticLabel;
use crate::plan::check_plan;
use crate::search::{plan, planner_start, PlanOptions, SliceStack};
use crate::task::{Task, TaskError};

pub use grid::{grid_plan, judge, GridError, GridFailure, GridOptions, GridPlan, GridStats};

use grid::Grid;
use labels::{probes, Probe, ProbeKind};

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

/// The task's margins, when they are not the ones the grid baseline plans with: it has no
/// boundary margin and no friction factor, so a comparison with them would not be like for
/// like.
pub fn check_margins(task: &Task) -> Result<(), TaskError> {
    let m = &task.margins;
    if !m.boundary_deg.is_zero() {
        return Err(TaskError::Json {
            field: "margins.boundary_deg".into(),
            message: "compare needs 0: the grid baseline keeps no boundary margin".into(),
        });
    }
    if m.friction_factor != BigRational::one() {
        return Err(TaskError::Json {
            field: "margins.friction_factor".into(),
            message: "compare needs 1: the grid baseline has no friction factor".into(),
        });
    }
    Ok(())
}

/// Label agreement over a set of points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct Agreement {
    /// Points compared.
    pub points: usize,
    /// Points where the method's static label differs from the exact decomposition's.
    pub wrong: usize,
}

impl Agreement {
    fn add(&mut self, other: Agreement) {
        self.points += other.points;
        self.wrong += other.wrong;
    }
}

/// A method's labels against the decomposition's.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct LabelReport {
    /// At the cells' sample points.
    pub samples: Agreement,
    /// At the near-boundary points, one entry per offset of [`CompareOptions::offsets_rad`].
    pub near: Vec<Agreement>,
    /// Exactly on the rectangles' sides, where a palm lies flush on an edge (the truth there
    /// is the exact kernel's, so the exact method agrees by construction).
    pub flush: Agreement,
    /// The time to label all those points, ms.
    pub millis: f64,
}

impl LabelReport {
    /// Adds another task's counts (for a summary).
    pub fn add(&mut self, other: &LabelReport) {
        self.samples.add(other.samples);
        self.flush.add(other.flush);
        self.near
            .resize(other.near.len().max(self.near.len()), Agreement::default());
        for (a, b) in self.near.iter_mut().zip(&other.near) {
            a.add(*b);
        }
        self.millis += other.millis;
    }
}

/// The exact checker's verdict on a plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "verdict")]
pub enum Verdict {
    /// Every step holds, replayed from its exact data.
    Passes,
    /// The first step that does not, and why.
    Fails(GridFailure),
}

/// One method's results on one task.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodReport {
    /// `exact`, `f64` or `grid N`.
    pub method: String,
    /// The planner's wall time, ms.
    pub plan_millis: Option<f64>,
    /// Whether a plan was found.
    pub found: Option<bool>,
    /// The number of steps of the plan found.
    pub steps: Option<usize>,
    /// Why there is no plan.
    pub no_plan: Option<String>,
    /// The exact checker's verdict on the plan found.
    pub checker: Option<Verdict>,
    /// The labels against the decomposition's.
    pub labels: LabelReport,
}

/// All methods on one task.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TaskReport {
    /// The task's name.
    pub task: String,
    /// How many slices the label comparison decomposed.
    pub label_slices: usize,
    /// How many of the slices it picked could not be decomposed (their points are left out).
    pub failed_slices: usize,
    /// One entry per method: exact, f64, then the grids in order.
    pub methods: Vec<MethodReport>,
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

/// Counts a method's wrong labels over the probes; `label` gives the method's label at
/// probe `p` of slice `k`.
fn count(
    probes: &[(usize, Probe)],
    offsets: usize,
    mut label: impl FnMut(usize, &Probe) -> Option<StaticLabel>,
) -> LabelReport {
    let started = Instant::now();
    let mut r = LabelReport {
        near: vec![Agreement::default(); offsets],
        ..LabelReport::default()
    };
    for (k, p) in probes {
        let bucket = match p.kind {
            ProbeKind::Sample => &mut r.samples,
            ProbeKind::Near(i) => &mut r.near[i],
            ProbeKind::Flush => &mut r.flush,
        };
        bucket.points += 1;
        if label(*k, p) != Some(p.truth) {
            bucket.wrong += 1;
        }
    }
    r.millis = started.elapsed().as_secs_f64() * 1e3;
    r
}

/// A planning method's report: its plan's length and the checker's verdict, or why there is
/// no plan.
fn planner_report(
    method: String,
    plan_millis: f64,
    judged: Result<(usize, Verdict), impl std::fmt::Display>,
    labels: LabelReport,
) -> MethodReport {
    let (steps, checker, no_plan) = match judged {
        Ok((steps, verdict)) => (Some(steps), Some(verdict), None),
        Err(e) => (None, None, Some(e.to_string())),
    };
    MethodReport {
        method,
        plan_millis: Some(plan_millis),
        found: Some(steps.is_some()),
        steps,
        no_plan,
        checker,
        labels,
    }
}

/// Runs every method on one task. `progress` is told each method as it starts.
pub fn compare_task(task: &Task, options: &CompareOptions, progress: &dyn Fn(&str)) -> TaskReport {
    // Without a start (the part does not rest, or the TILT does not slide it) no method plans
    // and there are no slices to compare labels on.
    let stack = planner_start(task, &options.plan)
        .ok()
        .map(|(_, stack)| stack);
    let (mut decomposed, mut failed) = (0, 0);
    let mut all: Vec<(usize, Probe)> = Vec::new();
    if let Some(stack) = &stack {
        progress("decomposing the label slices");
        let (slices, not) = label_slices(stack, options.label_slices);
        (decomposed, failed) = (slices.len(), not);
        for (k, s) in slices {
            all.extend(probes(s, &options.offsets_rad).into_iter().map(|p| (k, p)));
        }
    }
    let offsets = options.offsets_rad.len();
    let label_with = |k: usize, p: &Probe, exact: bool| {
        let slice = stack.as_ref()?.slice(k).ok()?;
        let scene = slice.scene().with_phis(&p.phi).ok()?;
        Some(if exact {
            scene.static_outcome::<ExactKernel>().label()
        } else {
            scene.static_outcome::<F64Kernel>().label()
        })
    };
    let mut methods = Vec::new();

    // The exact planner, then its numeric twin: the same planner and options, every
    // predicate in f64. Both plans are judged by the exact checker.
    for kernel in [KernelChoice::Exact, KernelChoice::F64] {
        progress(kernel.name());
        let twin = PlanOptions {
            kernel,
            ..options.plan.clone()
        };
        let started = Instant::now();
        let planned = plan(task, &twin);
        let plan_millis = started.elapsed().as_secs_f64() * 1e3;
        let labels = count(&all, offsets, |k, p| label_with(k, p, kernel.is_exact()));
        let judged = planned.map(|p| {
            let verdict = match check_plan(task, &p) {
                Ok(()) => Verdict::Passes,
                Err(e) => Verdict::Fails(GridFailure::from(e)),
            };
            (p.steps.len(), verdict)
        });
        methods.push(planner_report(
            kernel.name().into(),
            plan_millis,
            judged,
            labels,
        ));
    }

    for &n in &options.grids {
        progress(&format!("grid {n}"));
        let grid_options = GridOptions {
            max_expansions: options.grid_max_expansions,
            plan: options.plan.clone(),
            ..GridOptions::new(n)
        };
        let started = Instant::now();
        let planned = grid_plan(task, &grid_options);
        let plan_millis = started.elapsed().as_secs_f64() * 1e3;
        let labels = match &stack {
            Some(stack) => {
                let grid = Grid::new(task, stack, n);
                count(&all, offsets, |k, p| {
                    let at = (k, grid.nearest(&p.phi[0]), grid.nearest(&p.phi[1]));
                    grid.outcome(at).map(|o| o.label)
                })
            }
            None => count(&[], offsets, |_, _| None),
        };
        let judged = planned.map(|g| {
            let verdict = match judge(task, &g) {
                Ok(_) => Verdict::Passes,
                Err(f) => Verdict::Fails(f),
            };
            (g.steps.len(), verdict)
        });
        methods.push(planner_report(
            format!("grid {n}"),
            plan_millis,
            judged,
            labels,
        ));
    }
    TaskReport {
        task: task.name.clone(),
        label_slices: decomposed,
        failed_slices: failed,
        methods,
    }
}

/// One method over many tasks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MethodSummary {
    /// The method.
    pub method: String,
    /// Tasks run.
    pub tasks: usize,
    /// Plans found.
    pub found: usize,
    /// Plans that pass the exact checker.
    pub passed: usize,
    /// Plans the exact checker refuses, by [`GridFailure::class`].
    pub failed: std::collections::BTreeMap<String, usize>,
    /// The labels against the decomposition's, summed over the tasks.
    pub labels: LabelReport,
    /// The median planning time, ms (methods that plan).
    pub median_plan_millis: Option<f64>,
}

/// Sums the reports of many tasks per method, in the order the methods first appear.
pub fn summarize(reports: &[TaskReport]) -> Vec<MethodSummary> {
    let mut out: Vec<MethodSummary> = Vec::new();
    let mut times: Vec<Vec<f64>> = Vec::new();
    for m in reports.iter().flat_map(|r| &r.methods) {
        let at = match out.iter().position(|s| s.method == m.method) {
            Some(at) => at,
            None => {
                out.push(MethodSummary {
                    method: m.method.clone(),
                    tasks: 0,
                    found: 0,
                    passed: 0,
                    failed: Default::default(),
                    labels: LabelReport::default(),
                    median_plan_millis: None,
                });
                times.push(Vec::new());
                out.len() - 1
            }
        };
        let s = &mut out[at];
        s.tasks += 1;
        s.found += usize::from(m.found == Some(true));
        match &m.checker {
            Some(Verdict::Passes) => s.passed += 1,
            Some(Verdict::Fails(f)) => *s.failed.entry(f.class.to_string()).or_default() += 1,
            None => {}
        }
        s.labels.add(&m.labels);
        times[at].extend(m.plan_millis);
    }
    for (s, mut t) in out.iter_mut().zip(times) {
        t.sort_by(f64::total_cmp);
        let mid = t.len() / 2;
        s.median_plan_millis = match t.len() {
            0 => None,
            n if n % 2 == 1 => Some(t[mid]),
            _ => Some((t[mid - 1] + t[mid]) / 2.0),
        };
    }
    out
}
