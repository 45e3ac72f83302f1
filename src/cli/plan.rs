//! `twopalm plan`: plan a task, check the plan from its exact data, and write the plan file and
//! its filmstrip.

use std::path::PathBuf;
use std::time::Instant;

use num_rational::BigRational;
use twopalm::algebra::{parse_decimal, KernelChoice};
use twopalm::plan::{check_plan, AcceptAll, Lineage, PlanFile, Sample, Step, StepJudge};
use twopalm::render::{filmstrip_svg, viewer_html};
use twopalm::search::{plan_judged, PlanError, PlanOptions};
use twopalm::sim::{ExecuteOptions, SimJudge};
use twopalm::task::{Margins, Task, TaskError, MAX_DECIMAL_EXPONENT};
use twopalm::zebra::{FourDof, FourDofJudge, ZebraCell, ZebraJudge};

/// The paper's Figure 3 task, planned when no task file is given.
const FIGURE3: &str = include_str!("../../fixtures/figure3.json");

/// What `plan` was asked for.
pub(crate) struct Request {
    pub(crate) task: Option<PathBuf>,
    pub(crate) out: Option<PathBuf>,
    pub(crate) svg: Option<PathBuf>,
    pub(crate) html: Option<PathBuf>,
    pub(crate) options: PlanOptions,
    /// Overrides of the task's margins, as decimal text.
    pub(crate) margin_deg: Option<String>,
    /// See `margin_deg`.
    pub(crate) friction_factor: Option<String>,
    /// Which steps must also execute in the physics engine.
    pub(crate) simulate: Simulate,
    /// Which device the plan must suit.
    pub(crate) device: PlanDevice,
}

/// Which device the planner's steps must suit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum PlanDevice {
    /// Any: palms that take any pose.
    Any,
    /// The two-Zebra cell (fixtures/zebra.json), with the plan's origin at one placement for
    /// the whole plan.
    Zebra,
    /// The paper's four-degree-of-freedom device (fixtures/four_dof.json): palm 1 only turns
    /// about its starting centre, palm 2 within the device's limits.
    #[value(name = "4dof")]
    FourDof,
}

/// Which candidate steps the planner runs in the physics engine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Simulate {
    /// None: statics and geometry alone.
    None,
    /// The dynamic ones: the TILT's slide and catch, and a gravity release with what follows.
    Dynamic,
    /// Every step, each from rest at its planned start.
    All,
}

/// Why `plan` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum Failure {
    /// The task is bad.
    #[error("{0}")]
    Task(#[from] TaskError),
    /// There is no plan.
    #[error("{0}")]
    NoPlan(#[from] PlanError),
    /// A plan was found but failed its own check: a bug, never an uncertified plan.
    #[error("the plan failed its check, so it is not written: {0}")]
    Check(String),
    /// The planner with a non-exact kernel found a plan that the exact checker refuses: the
    /// numeric twin was wrong somewhere, and an uncertified plan is never written.
    #[error(
        "the {kernel} kernel's plan ({steps} steps) fails the exact checker, so it is not \
         written: {reason}"
    )]
    Uncertified {
        /// The kernel that planned.
        kernel: KernelChoice,
        /// The plan's length.
        steps: usize,
        /// The checker's refusal.
        reason: String,
    },
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] super::WriteError),
}

/// A judge that counts, for the progress display, what the planner asks it about: the
/// planner asks once per configuration it is about to expand or release from
/// ([`StepJudge`]'s contract), so the count is the search's progress.
struct Watched<'a> {
    judge: &'a dyn StepJudge,
    bar: &'a indicatif::ProgressBar,
}

impl StepJudge for Watched<'_> {
    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        self.judge.accepts(steps, samples, ends)
    }

    fn accepts_at(&self, at: Lineage, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        self.judge.accepts_at(at, steps, samples, ends)
    }

    fn wants(&self, steps: &[Step]) -> bool {
        self.bar.inc(1);
        self.judge.wants(steps)
    }
}

pub(crate) fn run(req: &Request) -> Result<(), Failure> {
    let mut task = match &req.task {
        Some(path) => Task::load(path)?,
        None => Task::from_json(FIGURE3, "figure3")?,
    };
    // Margins from the command line, read exactly and validated like the task file's.
    let exact = |text: &Option<String>, field: &str, now: &BigRational| match text {
        None => Ok(now.clone()),
        Some(t) => parse_decimal(t, MAX_DECIMAL_EXPONENT).map_err(|reason| TaskError::Invalid {
            field: format!("--{field}"),
            reason,
        }),
    };
    let m = &task.margins;
    task.margins = Margins::new(
        m.tilt_deg.clone(),
        exact(&req.margin_deg, "margin-deg", &m.boundary_deg)?,
        exact(&req.friction_factor, "friction-factor", &m.friction_factor)?,
    )?;
    eprintln!(
        "planning {}: edge {} to edge {}, μ₁ = {}, μ₂ = {} …",
        task.name, task.start_edge, task.goal_edge, task.friction[0], task.friction[1]
    );
    let started = Instant::now();
    let sim = || SimJudge::new(&task, &ExecuteOptions::default());
    let sim_judge: Box<dyn StepJudge> = match req.simulate {
        Simulate::None => Box::new(AcceptAll),
        Simulate::Dynamic => Box::new(sim().dynamic_only()),
        Simulate::All => Box::new(sim()),
    };
    let (four_dof, zebra);
    let judge: &dyn StepJudge = match req.device {
        PlanDevice::Any => sim_judge.as_ref(),
        PlanDevice::FourDof => {
            four_dof = FourDofJudge::new(FourDof::default_device()).then(sim_judge.as_ref());
            &four_dof
        }
        PlanDevice::Zebra => {
            zebra = ZebraJudge::new(ZebraCell::default_cell()).then(sim_judge.as_ref());
            &zebra
        }
    };
    let bar = super::progress(
        None,
        "{spinner} planning: {pos} configurations taken up, {elapsed}",
    );
    let watched = Watched { judge, bar: &bar };
    let found = plan_judged(&task, &req.options, &watched);
    bar.finish_and_clear();
    let found = found?;
    let planned = started.elapsed();
    check_plan(&task, &found).map_err(|e| match found.kernel {
        KernelChoice::Exact => Failure::Check(e.to_string()),
        kernel => Failure::Uncertified {
            kernel,
            steps: found.steps.len(),
            reason: e.to_string(),
        },
    })?;
    let file = PlanFile::new(&task, &found).map_err(|e| Failure::Check(e.to_string()))?;
    let out = req
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.plan.json", task.name)));
    let svg = req
        .svg
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.filmstrip.svg", task.name)));
    super::write_output(&out, &file.to_json())?;
    super::write_output(&svg, &filmstrip_svg(&task, &file))?;
    let html = req
        .html
        .clone()
        .unwrap_or_else(|| super::beside(&out, "html"));
    let viewer = viewer_html(&file, &[]).map_err(|e| Failure::Check(e.to_string()))?;
    super::write_output(&html, &viewer)?;
    let s = &found.stats;
    let mut text = format!(
        "{}: a plan of {} steps, found with the {} kernel in {:.2} s ({} configurations expanded, {} reached, {} motions certified, {} slices{})\n",
        task.name,
        found.steps.len(),
        found.kernel,
        planned.as_secs_f64(),
        s.expanded,
        s.reached,
        s.certified,
        s.slices,
        if s.judged > 0 {
            format!("; {} steps simulated, {} rejected", s.judged, s.rejected)
        } else {
            String::new()
        }
    );
    for (k, step) in found.steps.iter().enumerate() {
        let dynamic = if step.needs_simulation() && req.simulate != Simulate::None {
            "  [dynamic: confirmed in simulation]"
        } else if step.needs_simulation() {
            "  [dynamic: to be confirmed in simulation]"
        } else {
            ""
        };
        text.push_str(&format!("  {k:2}. {step}{dynamic}\n"));
    }
    let duration = file.trajectory.last().map_or(0.0, |s| s.t_s);
    text.push_str(&format!(
        "checked: every step holds, replayed from its exact data by the exact checker\nwrote {} ({} trajectory samples, {:.1} s at ≤ 20 mm/s and ≤ 10°/s), {} and the viewer {}\n",
        out.display(),
        file.trajectory.len(),
        duration,
        svg.display(),
        html.display()
    ));
    super::emit(&text);
    Ok(())
}
