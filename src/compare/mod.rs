//! The exact planner against numeric ones (`twopalm compare`, issue 10): the harness that runs
//! planning methods on a task and measures each the same way.
//!
//! A method ([`Method`]) plans a task and says what it believes the static label is at a point
//! of a slice. The methods themselves live with the planners (`crate::baseline`: the certified
//! planner, its f64 twin and the grid-sampling baseline), so this harness knows plans and
//! labels, and no planner.
//!
//! For each method it measures the time, whether a plan was found, whether the plan passes the
//! exact certificate checker ([`check_plan`]; a method that plans on beliefs certifies its
//! motions exactly first), and how many labels disagree with the exact decomposition at its
//! cells' sample points, at points a tiny angle off its boundaries, and exactly on the sides
//! where a palm lies flush on an edge.

mod labels;

use std::time::Instant;

use num_rational::BigRational;
use num_traits::{One, Zero};
use serde::Serialize;

use crate::algebra::Angle;
use crate::arrangement::Slice;
use crate::mechanics::StaticLabel;
#[cfg(doc)]
use crate::plan::check_plan;
use crate::plan::PlanRejection;
use crate::task::{Task, TaskError};

use labels::{probes, Probe, ProbeKind};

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
    /// At the near-boundary points, one entry per offset the probes were made with
    /// ([`Probes::new`]).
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
    Fails(CheckFailure),
}

/// Why the exact checker refuses a plan: a motion a method certified only by belief, or any
/// plan's step.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CheckFailure {
    /// The failing step (0-based, in the plan as the method emitted it).
    pub step: usize,
    /// The step, as the plan prints it.
    pub motion: String,
    /// The class of failure: `leaves_equilibrium` (the motion crosses into a label without
    /// equilibrium), `same_vertex`, `contact_changes` (a ROTATE's pivot changes),
    /// `still_palm_flush`, `malformed`, `slide` (the label forbids a SLIDE's slip), or `plan`
    /// (the rest of the plan-level check: TILT, release, geometry).
    pub class: &'static str,
    /// The checker's reason, with where along the motion and which label.
    pub reason: String,
}

impl From<PlanRejection> for CheckFailure {
    /// A plan-level failure of [`check_plan`].
    fn from(e: PlanRejection) -> CheckFailure {
        CheckFailure {
            step: e.step,
            motion: e.name.to_string(),
            class: if e.name == "SLIDE" { "slide" } else { "plan" },
            reason: e.reason,
        }
    }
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
    /// One entry per method, in the order they ran.
    pub methods: Vec<MethodReport>,
}

/// A planning method as the harness runs it: it plans, its plan is judged exactly, and it
/// says which static label it believes at a point.
pub trait Method {
    /// What the method plans.
    type Plan;
    /// Why it has no plan.
    type NoPlan: std::fmt::Display;

    /// The method's name in the reports: `exact`, `f64`, `grid N`.
    fn name(&self) -> String;

    /// Plans the task (the harness times this call alone).
    fn plan(&self, task: &Task) -> Result<Self::Plan, Self::NoPlan>;

    /// The plan's number of steps, and the exact checker's verdict on it.
    fn judge(&self, task: &Task, plan: &Self::Plan) -> (usize, Verdict);

    /// The static label the method believes at palm angles `phi` of slice `k` of the
    /// comparison's stack, or `None` when it has none there.
    fn label(&self, k: usize, phi: &[Angle; 2]) -> Option<StaticLabel>;
}

/// The points of the label comparison: every probe of the decomposed slices, with the
/// slice's index in the stack.
#[derive(Clone, Debug, Default)]
pub struct Probes {
    points: Vec<(usize, Probe)>,
    offsets: usize,
}

impl Probes {
    /// The probes of `slices` (each with its index in the stack), at the near-boundary
    /// offsets `offsets_rad`.
    pub fn new<'s>(
        slices: impl IntoIterator<Item = (usize, &'s Slice)>,
        offsets_rad: &[f64],
    ) -> Probes {
        let mut points = Vec::new();
        for (k, s) in slices {
            points.extend(probes(s, offsets_rad).into_iter().map(|p| (k, p)));
        }
        Probes {
            points,
            offsets: offsets_rad.len(),
        }
    }

    /// Counts a method's wrong labels over the probes; `label` gives the method's label at
    /// palm angles `phi` of slice `k`.
    fn count(
        &self,
        mut label: impl FnMut(usize, &[Angle; 2]) -> Option<StaticLabel>,
    ) -> LabelReport {
        let started = Instant::now();
        let mut r = LabelReport {
            near: vec![Agreement::default(); self.offsets],
            ..LabelReport::default()
        };
        for (k, p) in &self.points {
            let bucket = match p.kind {
                ProbeKind::Sample => &mut r.samples,
                ProbeKind::Near(i) => &mut r.near[i],
                ProbeKind::Flush => &mut r.flush,
            };
            bucket.points += 1;
            if label(*k, &p.phi) != Some(p.truth) {
                bucket.wrong += 1;
            }
        }
        r.millis = started.elapsed().as_secs_f64() * 1e3;
        r
    }
}

/// Runs one method on a task: times its planning, counts its wrong labels over `probes`, and
/// judges its plan exactly. `progress` is told the method's name as it starts.
pub fn measure<M: Method>(
    method: &M,
    task: &Task,
    probes: &Probes,
    progress: &dyn Fn(&str),
) -> MethodReport {
    let name = method.name();
    progress(&name);
    let started = Instant::now();
    let planned = method.plan(task);
    let plan_millis = started.elapsed().as_secs_f64() * 1e3;
    let labels = probes.count(|k, phi| method.label(k, phi));
    let (steps, checker, no_plan) = match planned {
        Ok(p) => {
            let (steps, verdict) = method.judge(task, &p);
            (Some(steps), Some(verdict), None)
        }
        Err(e) => (None, None, Some(e.to_string())),
    };
    MethodReport {
        method: name,
        plan_millis: Some(plan_millis),
        found: Some(steps.is_some()),
        steps,
        no_plan,
        checker,
        labels,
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
    /// Plans the exact checker refuses, by [`CheckFailure::class`].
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
