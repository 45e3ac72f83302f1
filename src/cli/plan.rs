//! `twopalm plan`: plan a task, check the plan from its exact data, and write the plan file and
//! its filmstrip.

use std::path::PathBuf;
use std::time::Instant;

use num_rational::BigRational;
use twopalm::algebra::{parse_decimal, KernelChoice};
use twopalm::plan::{check_plan, AcceptAll, Lineage, PlanFile, Sample, Step, StepJudge};
use twopalm::render::{filmstrip_svg, viewer_html};
use twopalm::search::{plan_judged, PlanError, PlanOptions, TurnMargin};
use twopalm::sim::{ExecuteOptions, SimJudge};
use twopalm::task::{Margins, Task, TaskError, MAX_DECIMAL_EXPONENT};
use twopalm::zebra::{FourDof, FourDofJudge, ZebraCell, ZebraJudge};

use super::common::{beside, emit, progress, write_output, KernelArg, WriteError};
use super::parse;

/// The paper's Figure 3 task, planned when no task file is given.
const FIGURE3: &str = include_str!("../../fixtures/figure3.json");

/// The flags of `twopalm plan`.
#[derive(Debug, clap::Args)]
pub(crate) struct PlanArgs {
    /// The task file; the paper's Figure 3 task when absent.
    task: Option<PathBuf>,
    /// Where to write the plan file [default: NAME.plan.json].
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Where to write the filmstrip [default: NAME.filmstrip.svg].
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Where to write the animated viewer (HTML, as `twopalm animate` writes it)
    /// [default: NAME.html beside the plan file].
    #[arg(long)]
    html: Option<PathBuf>,
    /// The most configurations the search expands before it answers "no plan".
    #[arg(long, default_value_t = PlanOptions::default().max_expansions)]
    max_expansions: usize,
    /// The search's wall-clock budget, seconds; past it the answer is "no plan" (exit 3).
    #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().time_budget_s, value_parser = parse::positive)]
    time_budget_s: f64,
    /// The search's memory budget, MB of resident memory (read from /proc/self/status on
    /// Linux, not enforced elsewhere); past it the answer is "no plan" (exit 3).
    #[arg(long, default_value_t = PlanOptions::default().memory_budget_mb, value_parser = clap::value_parser!(u64).range(1..))]
    memory_budget_mb: u64,
    /// How far the part slides down palm 1 before palm 2 catches it, mm (0: palm 2 touches
    /// first, then palm 1 tilts).
    #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().catch_gap_mm, value_parser = parse::non_negative)]
    catch_gap_mm: f64,
    /// Extra slices every this many degrees of part orientation (0: only the critical-event
    /// slices).
    #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().slice_spacing_deg, value_parser = parse::non_negative)]
    slice_spacing_deg: f64,
    /// How greedily the search heads for the goal orientation (0: fewest primitives first).
    #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().heuristic_weight, value_parser = parse::non_negative)]
    heuristic_weight: f64,
    /// Keep palm 1 facing up and palm 2 facing left, as in the paper's figures (by default
    /// the palms may take any angle).
    #[arg(long)]
    paper_workspace: bool,
    /// Keep each palm's normal angle in a window, degrees counter-clockwise from each
    /// first to each second value: LO1,HI1,LO2,HI2 (overrides --paper-workspace). A window
    /// short of a whole turn keeps a palm from turning round, which an arm holding it at
    /// a fixed placement cannot follow.
    #[arg(long, allow_hyphen_values = true, value_parser = parse::phi_ranges)]
    phi_range_deg: Option<[(f64, f64); 2]>,
    /// Also tell configurations of one region apart by their palms' angles, rounded to
    /// this many degrees (0: not at all). Finds plans the default pruning hides, such as
    /// ones that keep the palms in a window, at many times the expansions.
    #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().angle_grain_deg, value_parser = parse::non_negative)]
    angle_grain_deg: f64,
    /// Robustness: every configuration on vertex contacts keeps its label and contacts for
    /// this many degrees either way along θ, φ₁ and φ₂ (overrides the task's
    /// margins.boundary_deg; 0 ≤ X < 10).
    #[arg(long)]
    margin_deg: Option<String>,
    /// Robustness: equilibria are certified with μ/F and the TILT must slide the part with
    /// μ₁·F (overrides the task's margins.friction_factor; 1 ≤ F ≤ 2; above 1 the plan has
    /// no SLIDEs).
    #[arg(long)]
    friction_factor: Option<String>,
    /// Which candidate steps also run in the physics engine (rapier2d-f64), from rest at
    /// their planned start: the planner builds only on steps the part really follows
    /// (within 1 mm and 1°; dynamic steps at their settled end).
    #[arg(long, value_enum, default_value = "dynamic")]
    simulate: Simulate,
    /// Build only on configurations where the part, at rest, can only stay put (an exact
    /// contact-mode analysis at each configuration): statics alone allows grasps where
    /// the part could also slide or roll, and the engine then often does.
    #[arg(long)]
    unambiguous: bool,
    /// With --unambiguous: also check N configurations inside every REGRIP, ROTATE and
    /// TURN, evenly spaced, and build only on motions where the part can only stay at each
    /// (a sampled check, not a certificate; 0 checks only the configurations reached).
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=64))]
    unambiguous_samples: u16,
    /// Also try TURNs: the part and both palms turning together as one body, so the grasp
    /// stays as it is and only gravity turns in it (certified by equilibrium at both ends
    /// with the same contacts, a turn of under a half turn).
    #[arg(long)]
    turns: bool,
    /// Robustness of TURNs (with --turns): gravity may turn this many degrees beyond each
    /// end of every TURN and the part is still held there with the same contacts
    /// (0 ≤ X < 45).
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.0, value_parser = parse::turn_margin_deg)]
    turn_margin_deg: f64,
    /// Robustness of TURNs (with --turns): the part is held all along every TURN, widened
    /// by --turn-margin-deg, with each palm's friction coefficient divided by F (1 ≤ F ≤ 2).
    #[arg(long, allow_hyphen_values = true, default_value_t = 1.0, value_parser = parse::friction_margin)]
    turn_friction_factor: f64,
    /// Robustness of SLIDEs: every SLIDE's slip stays possible with the slipping palm's
    /// friction coefficient multiplied or divided by F and the other palm's divided by F
    /// (1 ≤ F ≤ 2).
    #[arg(long, allow_hyphen_values = true, default_value_t = 1.0, value_parser = parse::friction_margin)]
    slide_friction_factor: f64,
    /// Prefer plans a device can execute: the planner builds only on steps the device can
    /// make. zebra: the two-arm cell of fixtures/zebra.json reaches every palm pose with
    /// the plan's origin at one placement for the whole plan. 4dof: the paper's four-degree-of-freedom
    /// device, palm 1 turning about its starting centre and palm 2 within the limits of
    /// fixtures/four_dof.json. Compile the plan with `twopalm zebra PLAN --device ...`.
    #[arg(long, value_enum, default_value = "any")]
    device: PlanDevice,
    /// What a SLIDE costs the search, in primitives (below 1 the search prefers slides,
    /// as in the paper's Figure 5).
    #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().slide_cost, value_parser = parse::non_negative)]
    slide_cost: f64,
    /// Rank configurations by the paper's frictionless pre-planner: the length of a
    /// zero-friction plan from a configuration's slice and contacts replaces its remaining
    /// turn as the guess of what is still to do.
    #[arg(long)]
    frictionless_preplan: bool,
    /// What decides the planner's predicates (labels, contacts, equilibrium, rest and
    /// release tests). exact: certified f64 filters with an exact fallback. f64: plain
    /// f64, the numeric twin that the exact planner is measured against (events and the
    /// roots that cut each motion stay exact). Either way the plan is written only if the
    /// exact checker accepts it; the plan file records "kernel": "f64".
    #[arg(long, value_enum, default_value = "exact")]
    kernel: KernelArg,
}

/// Which device the planner's steps must suit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum PlanDevice {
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
enum Simulate {
    /// None: statics and geometry alone.
    None,
    /// The dynamic ones: the TILT's slide and catch, and a gravity release with what follows.
    Dynamic,
    /// Every step, each from rest at its planned start.
    All,
}

/// Why `plan` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum PlanCommandError {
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
    Write(#[from] WriteError),
}

/// No plan is an answer of "no" (exit 3), and a plan of the f64 kernel that the exact checker
/// refuses exits 4; any other failure exits 1.
impl super::common::CommandError for PlanCommandError {
    fn exit_code(&self) -> u8 {
        match self {
            PlanCommandError::NoPlan(_) => 3,
            PlanCommandError::Uncertified { .. } => 4,
            _ => 1,
        }
    }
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

impl PlanArgs {
    /// The planner's options, from the flags.
    fn options(&self) -> PlanOptions {
        let mut options = PlanOptions {
            kernel: self.kernel.into(),
            unambiguous: self.unambiguous,
            unambiguous_samples: usize::from(self.unambiguous_samples),
            turns: self.turns,
            turn_margin: TurnMargin {
                deg: self.turn_margin_deg,
                friction_factor: self.turn_friction_factor,
            },
            slide_friction_factor: self.slide_friction_factor,
            slide_cost: self.slide_cost,
            frictionless_preplan: self.frictionless_preplan,
            max_expansions: self.max_expansions,
            time_budget_s: self.time_budget_s,
            memory_budget_mb: self.memory_budget_mb,
            catch_gap_mm: self.catch_gap_mm,
            slice_spacing_deg: self.slice_spacing_deg,
            heuristic_weight: self.heuristic_weight,
            angle_grain_deg: self.angle_grain_deg,
            ..PlanOptions::default()
        };
        if self.paper_workspace {
            options.phi_range_deg = [(0.0, 180.0), (90.0, 270.0)];
        }
        if let Some(ranges) = self.phi_range_deg {
            options.phi_range_deg = ranges;
        }
        options
    }

    /// Plans the task, checks the plan, writes its files and prints the steps.
    pub(crate) fn run(&self) -> Result<(), PlanCommandError> {
        let mut task = match &self.task {
            Some(path) => Task::load(path)?,
            None => Task::from_json(FIGURE3, "figure3")?,
        };
        // Margins from the command line, read exactly and validated like the task file's.
        let exact = |text: &Option<String>, field: &str, now: &BigRational| match text {
            None => Ok(now.clone()),
            Some(t) => {
                parse_decimal(t, MAX_DECIMAL_EXPONENT).map_err(|reason| TaskError::Invalid {
                    field: format!("--{field}"),
                    reason,
                })
            }
        };
        let m = &task.margins;
        task.margins = Margins::new(
            m.tilt_deg.clone(),
            exact(&self.margin_deg, "margin-deg", &m.boundary_deg)?,
            exact(&self.friction_factor, "friction-factor", &m.friction_factor)?,
        )?;
        eprintln!(
            "planning {}: edge {} to edge {}, μ₁ = {}, μ₂ = {} …",
            task.name, task.start_edge, task.goal_edge, task.friction[0], task.friction[1]
        );
        let started = Instant::now();
        let sim = || SimJudge::new(&task, &ExecuteOptions::default());
        let sim_judge: Box<dyn StepJudge> = match self.simulate {
            Simulate::None => Box::new(AcceptAll),
            Simulate::Dynamic => Box::new(sim().dynamic_only()),
            Simulate::All => Box::new(sim()),
        };
        let (four_dof, zebra);
        let judge: &dyn StepJudge = match self.device {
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
        let bar = progress(
            None,
            "{spinner} planning: {pos} configurations taken up, {elapsed}",
        );
        let watched = Watched { judge, bar: &bar };
        let found = plan_judged(&task, &self.options(), &watched);
        bar.finish_and_clear();
        let found = found?;
        let planned = started.elapsed();
        check_plan(&task, &found).map_err(|e| match found.kernel {
            KernelChoice::Exact => PlanCommandError::Check(e.to_string()),
            kernel => PlanCommandError::Uncertified {
                kernel,
                steps: found.steps.len(),
                reason: e.to_string(),
            },
        })?;
        let file =
            PlanFile::new(&task, &found).map_err(|e| PlanCommandError::Check(e.to_string()))?;
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{}.plan.json", task.name)));
        let svg = self
            .svg
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{}.filmstrip.svg", task.name)));
        write_output(&out, &file.to_json())?;
        write_output(&svg, &filmstrip_svg(&task, &file))?;
        let html = self.html.clone().unwrap_or_else(|| beside(&out, "html"));
        let viewer = viewer_html(&file, &[]).map_err(|e| PlanCommandError::Check(e.to_string()))?;
        write_output(&html, &viewer)?;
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
            let dynamic = if step.needs_simulation() && self.simulate != Simulate::None {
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
        emit(&text);
        Ok(())
    }
}
