//! The planner's flags, written once for the commands that plan: `twopalm plan` and
//! `twopalm batch`.

use num_rational::BigRational;
use twopalm::algebra::parse_decimal;
use twopalm::plan::{AcceptAll, PlanFile, StepJudge};
use twopalm::search::{PlanOptions, TurnMargin};
use twopalm::sim::{ExecuteOptions, SimJudge};
use twopalm::task::{Margins, Task, TaskError, MAX_DECIMAL_EXPONENT};
use twopalm::zebra::{compile, Device, FourDof, FourDofJudge, PalmPath, ZebraCell, ZebraJudge};

use super::common::KernelArg;
use super::parse;

/// The planner's flags: its options and budgets, the task's margins overridden, and the
/// judges its steps must pass.
#[derive(Clone, Debug, PartialEq, clap::Args)]
pub(crate) struct PlannerArgs {
    /// The most configurations the search expands before it answers "no plan"; where a
    /// second search also turns a palm beside a flush one, it has as many again.
    #[arg(long, default_value_t = PlanOptions::default().max_expansions)]
    pub(crate) max_expansions: usize,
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
    pub(crate) simulate: Simulate,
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
    /// fixtures/four_dof.json (a funnel's motions are then shifted to keep palm 1's centre
    /// still). Compile the plan with `twopalm zebra PLAN --device ...`.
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
pub(crate) enum Simulate {
    /// None: statics and geometry alone.
    None,
    /// The dynamic ones: the TILT's slide and catch, and a gravity release with what follows.
    Dynamic,
    /// Every step, each from rest at its planned start.
    All,
}

impl PlannerArgs {
    /// Whether any of these flags but `--device` is given a value other than its default:
    /// each shapes the certified search, so giving one asks for it. (`--device` asks for
    /// plans the device can execute, which a funnel may be: see [`Self::device_executes`].)
    pub(crate) fn asks_for_search(&self) -> bool {
        use clap::{Args, FromArgMatches};
        let command = PlannerArgs::augment_args(clap::Command::new("plan"));
        // The flags' own defaults always parse: clap's debug assertions test this command.
        let defaults = command
            .try_get_matches_from(["plan"])
            .ok()
            .and_then(|m| PlannerArgs::from_arg_matches(&m).ok());
        defaults.is_none_or(|d| {
            d != PlannerArgs {
                device: d.device,
                ..self.clone()
            }
        })
    }

    /// Whether `--device` is `any`: palms that take any pose execute every plan.
    pub(crate) fn device_executes_all(&self) -> bool {
        self.device == PlanDevice::Any
    }

    /// Whether `--device` can execute a whole plan file: any plan for palms that take any
    /// pose; otherwise the device's compiler must accept its palm trajectory.
    pub(crate) fn device_executes(&self, plan: &PlanFile) -> bool {
        let device = match self.device {
            PlanDevice::Any => return true,
            PlanDevice::Zebra => Device::Zebra(Box::new(ZebraCell::default_cell())),
            PlanDevice::FourDof => Device::FourDof(Box::new(FourDof::default_device())),
        };
        compile(&PalmPath::from_plan_file(plan), &device).is_ok()
    }

    /// The planner's options, from the flags.
    pub(crate) fn options(&self) -> PlanOptions {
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

    /// Overrides the task's margins with `--margin-deg` and `--friction-factor`.
    pub(crate) fn apply_margins(&self, task: &mut Task) -> Result<(), TaskError> {
        task.margins = self.margins(&task.margins)?;
        Ok(())
    }

    /// `now` with `--margin-deg` and `--friction-factor` in place of its boundary margin and
    /// friction factor, read exactly and validated like the task file's; an error names the
    /// flag.
    pub(crate) fn margins(&self, now: &Margins) -> Result<Margins, TaskError> {
        let exact = |text: &Option<String>, field: &str, now: &BigRational| match text {
            None => Ok(now.clone()),
            Some(t) => {
                parse_decimal(t, MAX_DECIMAL_EXPONENT).map_err(|reason| TaskError::Invalid {
                    field: format!("--{field}"),
                    reason,
                })
            }
        };
        Margins::new(
            now.tilt_deg.clone(),
            exact(&self.margin_deg, "margin-deg", &now.boundary_deg)?,
            exact(
                &self.friction_factor,
                "friction-factor",
                &now.friction_factor,
            )?,
        )
        .map_err(|e| match e {
            // `now` was valid, so an out-of-range margin is the flag's.
            TaskError::Invalid { field, reason } => TaskError::Invalid {
                field: match field.as_str() {
                    "margins.boundary_deg" => "--margin-deg".to_string(),
                    "margins.friction_factor" => "--friction-factor".to_string(),
                    _ => field,
                },
                reason,
            },
            e => e,
        })
    }

    /// Calls `f` with the judge of `--simulate` and `--device` for `task`: the judges borrow
    /// one another, so they live on this call's stack.
    pub(crate) fn with_judge<R>(&self, task: &Task, f: impl FnOnce(&dyn StepJudge) -> R) -> R {
        let sim = || SimJudge::new(task, &ExecuteOptions::default());
        let sim_judge: Box<dyn StepJudge> = match self.simulate {
            Simulate::None => Box::new(AcceptAll),
            Simulate::Dynamic => Box::new(sim().dynamic_only()),
            Simulate::All => Box::new(sim()),
        };
        match self.device {
            PlanDevice::Any => f(sim_judge.as_ref()),
            PlanDevice::FourDof => {
                f(&FourDofJudge::new(FourDof::default_device()).then(sim_judge.as_ref()))
            }
            PlanDevice::Zebra => {
                f(&ZebraJudge::new(ZebraCell::default_cell()).then(sim_judge.as_ref()))
            }
        }
    }
}
