//! The two-palm planner (the paper's sections 2 and 6): TILT, then certified REGRIP and ROTATE
//! motions, then RELEASE, from the start edge to the goal edge.
//!
//! # The plan's shape
//!
//! 1. **TILT.** The part rests on horizontal palm 1 on the start edge. Palm 1 tilts clockwise
//!    to its friction angle plus the task's tilt margin, so the part slides down towards palm 2,
//!    which waits at a chosen angle and catches it. The catch must end in a two-palm
//!    equilibrium, decided exactly; the slide itself is dynamic and is marked for simulation.
//! 2. **Middle.** A best-first search (primitives so far plus a weighted guess of those still
//!    needed: the remaining turn, or with [`PlanOptions::frictionless_preplan`] the length of
//!    the paper's zero-friction plan, [`Frictionless`]) over exact configurations.
//!    From each it tries every REGRIP (each palm, each way, into each region the turn reaches)
//!    and the ROTATEs to the neighbouring slices of the [`SliceStack`], each certified by
//!    a [`Certifier`] shared by all the motions from one configuration; one [`MotionCache`]
//!    keeps the exact answers all of them share. A configuration in a slice's equilibrium
//!    region stands for the region: the search enters each region once.
//! 3. **RELEASE.** Either careful (palm 1 lies flush on the goal edge and holds the part alone:
//!    [`edge_rest`]; a REGRIP or ROTATE onto the goal edge gets there) or by gravity (palm 1
//!    touches one end of the goal edge and the part falls onto it: [`gravity_release`]). Then
//!    palm 1 tilts back to horizontal.
//!
//! Every step is replayed from its exact data by [`check_plan`], which shares nothing with the
//! search but the motion checker [`check`](super::check).
//!
//! # The numeric twin
//!
//! [`PlanOptions::kernel`] chooses what decides the search's predicates: the exact kernel (the
//! default), or plain f64 ([`KernelChoice::F64`]), the numeric planner the exact one is
//! measured against. With f64, every sign the search reads is f64's: the slices' cell labels,
//! the static outcome at every configuration and at every certificate's piece samples, the
//! catch, the rest and release tests. What stays exact is what is not a sign of a predicate:
//! the θ events, the slices' events and curve order, the roots that cut every motion into
//! pieces, and the contact-mode dynamics (the gravity release's pivot test, and
//! [`PlanOptions::unambiguous`]'s contact modes). A plan found with f64 carries certificates
//! whose labels are f64's, so it is a certified plan only once [`check_plan`], which is exact
//! whatever the planner used, accepts it.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet};
use std::fmt;

use num_rational::BigRational;
use num_traits::{Signed, Zero};
use serde::Serialize;

use crate::algebra::to_f64 as f;
use crate::algebra::{Angle, KernelChoice};
use crate::mechanics::{
    edge_rest, edge_rest_by, gravity_release, gravity_release_by, ContactKind, EdgeRest,
    ReleaseFailure, Scene, SlipDir, StaticLabel,
};
use crate::task::Task;
use crate::HashMap;

use super::events::{resting_orientation, SliceStack};
use super::motion::{
    check, config_key, Certificate, Certifier, Config, ConfigKey, Motion, MotionCache, MotionKind,
    Rejection,
};
use super::pickup::{push_holds, pushes};
use super::preplan::Frictionless;
use super::world::{Kinematics, Sample, State, Violation, CLEARANCE_MM};

/// Planner settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOptions {
    /// The most configurations the search expands before it answers "no plan".
    pub max_expansions: usize,
    /// Extra slices every this many degrees of θ, besides the critical-event slices (0 for
    /// none). Rotations end on slices, so denser slices give finer rotations.
    pub slice_spacing_deg: f64,
    /// How far the part slides down palm 1 before palm 2 catches it, mm; 0 is the gentler
    /// variant, palm 2 touching the part before palm 1 tilts.
    pub catch_gap_mm: f64,
    /// How strongly the search is drawn towards the goal orientation: it ranks a
    /// configuration by its primitives so far plus this weight times its remaining turn in
    /// units of 30°. 0 is plain fewest-primitives-first (slow); larger is greedier.
    pub heuristic_weight: f64,
    /// The range of each palm's normal angle φ, degrees, counter-clockwise from the first to
    /// the second: where the arms can hold the palms. Equal ends (0° to 360°, the default)
    /// allow every angle; `[(0, 180), (90, 270)]` keeps palm 1 facing up and palm 2 facing
    /// left, as in the paper's figures (the paper's fixtures find no plan that way yet).
    pub phi_range_deg: [(f64, f64); 2],
    /// Build only on configurations where the part, at rest, can only stay
    /// ([`Scene::stays_unambiguously`], decided exactly at the configuration; the motions
    /// between them are not certified for it). Off by default.
    pub unambiguous: bool,
    /// What a SLIDE costs the search, in primitives (1 by default, like every other step).
    /// Below 1 the search prefers plans that slide the part along a palm over plans that
    /// regrip and rotate instead, as in the paper's Figure 5.
    pub slide_cost: f64,
    /// The search's wall-clock budget, seconds ([`DEFAULT_TIME_BUDGET_S`]); past it the
    /// search stops with [`PlanError::OverBudget`].
    pub time_budget_s: f64,
    /// The search's memory budget: the process's resident set size, MB
    /// ([`DEFAULT_MEMORY_BUDGET_MB`]), read from `/proc/self/status` every [`MEMORY_CHECK_EVERY`] expansions; past
    /// it the search stops with [`PlanError::OverBudget`]. Where the system does not report
    /// it (not Linux), only the time and expansion budgets apply.
    pub memory_budget_mb: u64,
    /// Rank configurations by the paper's frictionless pre-planner ([`Frictionless`]): the
    /// length of a zero-friction plan from the configuration's slice and contacts replaces the
    /// remaining turn as the guess of what is still to do. Off by default (see
    /// `benches/plan.rs` for its effect on the paper's tasks).
    pub frictionless_preplan: bool,
    /// What decides the search's predicates (see the module's "numeric twin"): exact by
    /// default; [`KernelChoice::F64`] plans as a plain-f64 numeric planner would, and its plan
    /// must then pass [`check_plan`] to be certified.
    pub kernel: KernelChoice,
    /// Tell configurations of one region apart by their palms' angles, rounded to this grain,
    /// degrees (0, the default, for none). The search enters each region once per contact
    /// pair and contact placement, and the first way in it finds may turn a palm far round;
    /// with a grain it also keeps other ways in, with the palms at other angles (counted with
    /// their whole turns), which a device that cannot turn a palm far needs. It costs many
    /// more expansions.
    pub angle_grain_deg: f64,
    /// Also try TURNs ([`Step::Turn`]): the part and both palms turning together, the grasp
    /// unchanged and only gravity's direction turning in it. Off by default.
    pub turns: bool,
    /// How far every TURN keeps from where the part would no longer be held
    /// ([`TurnMargin`]); none by default.
    pub turn_margin: TurnMargin,
    /// With [`PlanOptions::unambiguous`]: also check this many configurations inside each
    /// REGRIP, ROTATE and TURN, evenly spaced (at angles with short dyadic tan-halves), and
    /// build on the motion only when the part can only stay at every one of them. 0, the
    /// default, checks the configurations the search reaches, not the motions between them.
    /// A sampled check, not a certificate: it finds motions that pass through ambiguous
    /// grasps, where the engine often rolls the part with the turning palm.
    pub unambiguous_samples: usize,
    /// Robustness of SLIDEs: every SLIDE's slip must stay possible with the slipping palm's
    /// friction coefficient multiplied or divided by this and the other palm's divided by it
    /// (1, the default, asks for nothing more than the label at the task's friction). A real
    /// world's friction is never known exactly, and a SLIDE certified at one friction may
    /// stick where the part should slip, or slip where it should stick.
    pub slide_friction_factor: f64,
}

impl PlanOptions {
    /// Checks every option's range, as the command line's flags do: the budgets and lengths
    /// finite, the time budget above 0, the spacings, weights, gap and costs not negative, a
    /// TURN margin in [0°, 45°) and the friction factors in [1, 2]. The error names the field.
    ///
    /// ```
    /// use twopalm::search::{PlanError, PlanOptions};
    /// assert!(PlanOptions::default().validate().is_ok());
    /// let bad = PlanOptions { catch_gap_mm: -1.0, ..PlanOptions::default() };
    /// assert!(matches!(bad.validate(), Err(PlanError::BadOption { field: "catch_gap_mm", .. })));
    /// ```
    pub fn validate(&self) -> Result<(), PlanError> {
        let bad = |field: &'static str, reason: String| Err(PlanError::BadOption { field, reason });
        if !(self.time_budget_s.is_finite() && self.time_budget_s > 0.0) {
            return bad(
                "time_budget_s",
                format!("{} is not a finite number above 0", self.time_budget_s),
            );
        }
        for (field, x) in [
            ("catch_gap_mm", self.catch_gap_mm),
            ("slice_spacing_deg", self.slice_spacing_deg),
            ("heuristic_weight", self.heuristic_weight),
            ("angle_grain_deg", self.angle_grain_deg),
            ("slide_cost", self.slide_cost),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return bad(field, format!("{x} is not a finite number of at least 0"));
            }
        }
        if self
            .phi_range_deg
            .iter()
            .any(|(a, b)| !(a.is_finite() && b.is_finite()))
        {
            return bad(
                "phi_range_deg",
                format!("{:?} is not finite", self.phi_range_deg),
            );
        }
        let deg = self.turn_margin.deg;
        if !(deg.is_finite() && (0.0..45.0).contains(&deg)) {
            return bad(
                "turn_margin.deg",
                format!("{deg} is not at least 0 and below 45"),
            );
        }
        for (field, f) in [
            (
                "turn_margin.friction_factor",
                self.turn_margin.friction_factor,
            ),
            ("slide_friction_factor", self.slide_friction_factor),
        ] {
            if !(1.0..=2.0).contains(&f) {
                return bad(field, format!("{f} is not between 1 and 2"));
            }
        }
        Ok(())
    }
}

/// A TURN's robustness margin. The arc of gravity's directions in the grasp that a TURN
/// sweeps, widened by `deg` degrees at each end, must lie where the part is held with the
/// same contacts when each palm's friction coefficient is divided by `friction_factor`.
///
/// By the argument of the TURN's certificate (the directions of gravity the grasp holds form
/// one arc), the two widened ends decide it. The certificate itself asks only for the plain
/// TURN at the task's friction; the margin is the planner's, for the errors of a real world
/// (a palm's angle turns gravity in the grasp; friction is never known exactly). `0` and `1`,
/// the default, ask for nothing more.
#[derive(Clone, Debug, PartialEq)]
pub struct TurnMargin {
    /// How far beyond each end of the TURN gravity may turn, degrees: at least 0 and below
    /// 45, as [`PlanOptions::validate`] and `twopalm plan --turn-margin-deg` check (0 widens
    /// nothing).
    pub deg: f64,
    /// The friction coefficients are divided by this: 1 to 2, as [`PlanOptions::validate`]
    /// and `twopalm plan --turn-friction-factor` check.
    pub friction_factor: f64,
}

impl Default for TurnMargin {
    fn default() -> Self {
        TurnMargin {
            deg: 0.0,
            friction_factor: 1.0,
        }
    }
}

impl TurnMargin {
    /// Whether the margin asks for nothing beyond the certificate.
    pub fn is_none(&self) -> bool {
        self.deg == 0.0 && self.friction_factor == 1.0
    }
}

/// The default [`PlanOptions::time_budget_s`]: ten minutes, several times what the paper's
/// tasks need in a release build.
pub const DEFAULT_TIME_BUDGET_S: f64 = 600.0;

/// The default [`PlanOptions::memory_budget_mb`]: 4 GB.
pub const DEFAULT_MEMORY_BUDGET_MB: u64 = 4096;

/// A budget the search stopped at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Limit {
    /// The wall-clock budget, seconds.
    Time {
        /// The budget.
        budget_s: f64,
    },
    /// The memory budget: the resident set size, MB.
    Memory {
        /// The budget.
        budget_mb: u64,
        /// The resident set size when the search stopped.
        resident_mb: u64,
    },
}

impl fmt::Display for Limit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Limit::Time { budget_s } => write!(f, "time budget of {budget_s} s"),
            Limit::Memory {
                budget_mb,
                resident_mb,
            } => write!(
                f,
                "memory budget of {budget_mb} MB (the process holds {resident_mb} MB)"
            ),
        }
    }
}

/// The process's resident set size in MB, where the system reports it (`VmRSS` in
/// `/proc/self/status` on Linux).
fn resident_mb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024)
}

/// How many expansions apart the search reads its resident set size: reading
/// `/proc/self/status` costs about as much as a cheap expansion, and memory grows slowly.
pub const MEMORY_CHECK_EVERY: usize = 8;

/// Which budget, if any, a search started at `started` has used up after `expanded`
/// expansions (the memory only every [`MEMORY_CHECK_EVERY`] expansions).
fn over_budget(
    options: &PlanOptions,
    started: std::time::Instant,
    expanded: usize,
) -> Option<Limit> {
    if started.elapsed().as_secs_f64() > options.time_budget_s {
        return Some(Limit::Time {
            budget_s: options.time_budget_s,
        });
    }
    if expanded % MEMORY_CHECK_EVERY != 0 {
        return None;
    }
    resident_mb()
        .filter(|&mb| mb > options.memory_budget_mb)
        .map(|resident_mb| Limit::Memory {
            budget_mb: options.memory_budget_mb,
            resident_mb,
        })
}

/// The palm angles the arms can reach, exactly.
struct Workspace {
    ranges: [(Angle, Angle); 2],
}

impl Workspace {
    fn new(options: &PlanOptions) -> Workspace {
        let exact = |d: f64| Angle::dyadic_near_degrees(d, ANGLE_TOLERANCE_DEG);
        Workspace {
            ranges: options.phi_range_deg.map(|(lo, hi)| (exact(lo), exact(hi))),
        }
    }

    fn contains(&self, palm: usize, a: &Angle) -> bool {
        let (lo, hi) = &self.ranges[palm];
        // Equal ends: the whole circle.
        lo == hi || a == lo || a == hi || a.is_strictly_between_ccw(lo, hi)
    }

    /// Whether palm `palm` may turn from `a` to `b` the way `ccw` says, staying in range.
    fn allows_turn(&self, palm: usize, a: &Angle, b: &Angle, ccw: bool) -> bool {
        let (lo, hi) = &self.ranges[palm];
        if lo == hi {
            return true;
        }
        let (from, to) = if ccw { (a, b) } else { (b, a) };
        self.contains(palm, a)
            && self.contains(palm, b)
            && !hi.is_strictly_between_ccw(from, to)
            && !lo.is_strictly_between_ccw(from, to)
    }
}

/// How far the planner's own round angles (slice orientations, catch and tilt angles,
/// workspace limits) may sit from the round number of degrees: they are dyadic tan-halves
/// within this, exact in f64 and so cheap for the filtered kernel.
pub(super) const ANGLE_TOLERANCE_DEG: f64 = 0.01;

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            max_expansions: 4000,
            slice_spacing_deg: 10.0,
            catch_gap_mm: 5.0,
            heuristic_weight: 5.0,
            phi_range_deg: [(0.0, 360.0), (0.0, 360.0)],
            unambiguous: false,
            slide_cost: 1.0,
            time_budget_s: DEFAULT_TIME_BUDGET_S,
            memory_budget_mb: DEFAULT_MEMORY_BUDGET_MB,
            frictionless_preplan: false,
            kernel: KernelChoice::Exact,
            angle_grain_deg: 0.0,
            turns: false,
            turn_margin: TurnMargin::default(),
            unambiguous_samples: 0,
            slide_friction_factor: 1.0,
        }
    }
}

/// How palm 2 lets go at the end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReleaseMode {
    /// The part already rests on palm 1 on the goal edge; palm 2 moves away.
    Careful,
    /// Palm 1 touches vertex `pivot`, an end of the goal edge; palm 2 moves away and the part
    /// pivots onto the goal edge under gravity. Dynamic.
    Gravity {
        /// The pivot vertex.
        pivot: usize,
    },
}

/// One step of a plan.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// The pick-up, first when the part starts on a table: palm 2, at `at.phi[1]`, pushes the
    /// part, lying on the start edge (θ = `at.theta`), along the table and onto palm 1, which
    /// waits horizontal beside the table's edge, a little below its top; palm 2 backs away
    /// and palm 1 lifts the part for the TILT. Palm 2 sticks while the part slips, on the
    /// table and on palm 1: [`push_holds`] certifies both. The step down from the table onto
    /// palm 1 is dynamic.
    Push {
        /// The configuration: the part on the start edge, the surface under it horizontal
        /// (`at.phi[0]` = 90°), palm 2 at `at.phi[1]`.
        at: Config,
    },
    /// Palm 1 tilts from horizontal (φ₁ = 90°, the part at its start orientation) to
    /// `catch.phi[0]`, turning the part with it until it slides onto palm 2, which waits at
    /// `catch.phi[1]`; the part ends at `catch`, flush on palm 1. The slide is dynamic.
    Tilt {
        /// The configuration after the catch.
        catch: Config,
    },
    /// A certified REGRIP or ROTATE.
    Move {
        /// The motion.
        motion: Motion,
        /// Its certificate (boxed: it is the bulk of a step).
        certificate: Box<Certificate>,
    },
    /// The part slips by `by_mm` along palm `palm` (along its tangent `t = (−sin φ, cos φ)`),
    /// the other contact sticking: the label at `at` must allow that slip. When `drag`, the
    /// other palm drags the part along palm `palm`, which stays still; otherwise palm `palm`
    /// slides the other way, out from under the still part or back under it.
    Slide {
        /// The palm the part slips on (0 or 1).
        palm: usize,
        /// The configuration, unchanged by the slide.
        at: Config,
        /// The slip, mm (a multiple of 0.1 mm).
        by_mm: f64,
        /// Whether the other palm drags the part (rather than palm `palm` sliding).
        drag: bool,
    },
    /// The part and both palms turn together, as one rigid body about the part's centre of
    /// mass, from `from` until the part's orientation is `to`, counter-clockwise when `ccw`,
    /// by less than a half turn: the contacts stay where they are on the part and the palms,
    /// and only gravity turns in the part's frame. Certified by equilibrium at both ends with
    /// the same contacts (`turn_end`).
    Turn {
        /// The configuration at the start.
        from: Config,
        /// The part's orientation θ at the end.
        to: Angle,
        /// The direction.
        ccw: bool,
    },
    /// Palm 2 leaves the part at `at`.
    Release {
        /// Where.
        at: Config,
        /// How.
        mode: ReleaseMode,
    },
    /// Palm 1, carrying the part on the goal edge, tilts from `from` back to horizontal.
    TiltBack {
        /// Palm 1's angle at the start.
        from: Angle,
    },
}

impl Step {
    /// The step's name, as the paper writes it.
    pub fn name(&self) -> &'static str {
        match self {
            Step::Push { .. } => "PUSH",
            Step::Tilt { .. } => "TILT",
            Step::Move { motion, .. } => match motion.kind {
                MotionKind::Regrip { .. } => "REGRIP",
                MotionKind::Rotate => "ROTATE",
            },
            Step::Slide { .. } => "SLIDE",
            Step::Turn { .. } => "TURN",
            Step::Release { .. } => "RELEASE",
            Step::TiltBack { .. } => "TILT BACK",
        }
    }

    /// Whether the step is dynamic, so that only simulation can confirm it.
    pub fn needs_simulation(&self) -> bool {
        matches!(
            self,
            Step::Push { .. }
                | Step::Tilt { .. }
                | Step::Release {
                    mode: ReleaseMode::Gravity { .. },
                    ..
                }
        )
    }
}

impl fmt::Display for Step {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let deg = |a: &Angle| a.to_degrees();
        match self {
            Step::Push { at } => write!(
                f,
                "PUSH: palm 2 at φ₂ = {:.6}° pushes the part along the table onto palm 1, which lifts it",
                deg(&at.phi[1])
            ),
            Step::Tilt { catch } => write!(
                f,
                "TILT palm 1 to φ₁ = {:.6}°; the part slides onto palm 2 at φ₂ = {:.6}° (θ = {:.6}°)",
                deg(&catch.phi[0]),
                deg(&catch.phi[1]),
                deg(&catch.theta)
            ),
            Step::Move { motion, .. } => write!(f, "{motion}"),
            Step::Slide {
                palm,
                by_mm,
                drag: true,
                ..
            } => write!(
                f,
                "SLIDE: palm {} drags the part {by_mm:.1} mm along palm {}",
                2 - palm,
                palm + 1
            ),
            Step::Slide { palm, by_mm, .. } => write!(
                f,
                "SLIDE palm {} by {:.1} mm along itself, under the still part",
                palm + 1,
                -by_mm
            ),
            Step::Turn { from, to, ccw } => write!(
                f,
                "TURN the part and both palms together from θ = {:.6}° {} to {:.6}°",
                deg(&from.theta),
                if *ccw { "counter-clockwise" } else { "clockwise" },
                deg(to)
            ),
            Step::Release { mode, .. } => match mode {
                ReleaseMode::Careful => write!(f, "RELEASE: palm 2 leaves; the part rests on palm 1"),
                ReleaseMode::Gravity { pivot } => write!(
                    f,
                    "RELEASE: palm 2 leaves; the part pivots on vertex {pivot} onto the goal edge"
                ),
            },
            Step::TiltBack { from } => write!(
                f,
                "TILT BACK palm 1 from φ₁ = {:.6}° to 90°, carrying the part",
                deg(from)
            ),
        }
    }
}

/// A plan: its steps, each certified, and what the search did.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The steps in order.
    pub steps: Vec<Step>,
    /// How far the part slides down palm 1 in the TILT, mm.
    pub catch_gap_mm: f64,
    /// The kernel that decided the planner's predicates ([`PlanOptions::kernel`]).
    pub kernel: KernelChoice,
    /// What the search explored.
    pub stats: SearchStats,
}

/// What a search explored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SearchStats {
    /// Catch configurations tried (palm 2 angles giving a two-palm equilibrium).
    pub catches: usize,
    /// Configurations expanded.
    pub expanded: usize,
    /// Configurations reached (regions entered, or configurations off any region).
    pub reached: usize,
    /// Motions certified out of the configurations expanded. A configuration expanded again
    /// (the contacts elsewhere on the palms) counts its motions again, though they are
    /// certified once and kept.
    pub certified: usize,
    /// Slices of the stack.
    pub slices: usize,
    /// Candidate steps the [`StepJudge`] ran, and those it rejected.
    pub judged: usize,
    /// See `judged`.
    pub rejected: usize,
    /// Configurations passed over as ambiguous ([`PlanOptions::unambiguous`]).
    pub ambiguous: usize,
    /// How far, degrees, the expanded configuration nearest the goal orientation was from it.
    pub closest_deg: f64,
}

/// An outside judge of candidate steps. The planner certifies the statics and geometry of
/// every step itself; a judge adds what only simulation can say: whether the part, starting
/// at rest where the plan has it, really follows the planned trajectory. The physics engine
/// implements it (`sim::SimJudge`); the planner asks it lazily, once per configuration it
/// is about to expand and once per release it is about to accept.
pub trait StepJudge {
    /// Whether `steps` keep the part on its planned trajectory. `samples` are their samples
    /// in order (the first is the start, at rest), and `ends[k]` is the index of step `k`'s
    /// last sample.
    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool;

    /// Whether it judges these steps at all. For the steps it would accept unseen, it says
    /// no, and the planner skips building their samples.
    fn wants(&self, steps: &[Step]) -> bool {
        let _ = steps;
        true
    }

    /// [`accepts`](StepJudge::accepts), told where the steps sit in the search, which is how
    /// the planner asks. A judge whose verdict depends on the steps before them (a device
    /// that must keep one placement for the whole plan) remembers what it found for the node
    /// `at.to` and builds on what it found for `at.from`: the planner judges a node's steps
    /// only after it accepted those of the node they lead from. By default, `accepts`.
    fn accepts_at(&self, at: Lineage, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        let _ = at;
        self.accepts(steps, samples, ends)
    }
}

/// Where candidate steps sit in a search, for a [`StepJudge`]: the planner's numbers for the
/// node they lead from and the node they lead to, unique within one search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lineage {
    /// The node the steps start from; `None` for a TILT, which starts the plan.
    pub from: Option<usize>,
    /// The node they lead to; `None` for the closing steps, which lead nowhere further.
    pub to: Option<usize>,
}

/// The judge that accepts every step: planning by statics and geometry alone.
#[derive(Clone, Copy, Debug, Default)]
pub struct AcceptAll;

impl StepJudge for AcceptAll {
    fn accepts(&self, _: &[Step], _: &[Sample], _: &[usize]) -> bool {
        true
    }

    fn wants(&self, _: &[Step]) -> bool {
        false
    }
}

/// Why there is no plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start edge does not hold the part on a horizontal palm.
    #[error("no plan: the part does not rest on the start edge: {0:?}")]
    StartUnstable(EdgeRest),
    /// Tilting palm 1 past its friction angle tips the part instead of sliding it.
    #[error("no plan: tilted past its friction angle, palm 1 lets the part {0:?}, not slide")]
    TiltDoesNotSlide(EdgeRest),
    /// No palm 2 angle catches the sliding part in a two-palm equilibrium.
    #[error(
        "no plan: no palm 2 angle catches the part in a two-palm equilibrium after the tilt \
         (friction too low to hold it between the palms)"
    )]
    NoCatch,
    /// The search ran out of configurations or of budget without reaching a release.
    #[error(
        "no plan: the search expanded {} configurations ({} reached, {} motions certified, \
         {} slices, {} catches{}; the nearest came within {:.0}° of the goal orientation){}",
        .stats.expanded, .stats.reached, .stats.certified, .stats.slices, .stats.catches,
        if .stats.judged > 0 { format!(", {} of {} judged steps rejected", .stats.rejected, .stats.judged) } else { String::new() }
            + &if .stats.ambiguous > 0 { format!(", {} ambiguous configurations passed over", .stats.ambiguous) } else { String::new() },
        .stats.closest_deg,
        if !*.exhausted { "; the expansion budget ran out" }
        else if .stats.rejected + .stats.ambiguous > 0 { "; the search explored every \
         configuration its motions reach, and none of the sequences that pass the step judge \
         (simulation or device) and the ambiguity filter leads to a release" }
        else { "; the search explored every configuration its motions reach, and none leads to a \
         release: friction may be too low to hold the part while it turns. (The search tries a \
         few motions from one configuration per region, contacts and palm placement, so this is \
         not a proof that no plan exists)" }
    )]
    NotFound {
        /// What was explored.
        stats: SearchStats,
        /// Whether every configuration the search's motions reach was explored (rather than the
        /// budget running out).
        exhausted: bool,
    },
    /// The search stopped at its time or memory budget before it reached a release.
    #[error(
        "no plan: the search stopped at its {limit} after expanding {} configurations ({} reached, \
         {} motions certified, {} slices, {} catches; the nearest came within {:.0}° of the goal \
         orientation)",
        .stats.expanded, .stats.reached, .stats.certified, .stats.slices, .stats.catches,
        .stats.closest_deg
    )]
    OverBudget {
        /// What was explored.
        stats: SearchStats,
        /// The budget used up.
        limit: Limit,
    },
    /// The part starts on a table, and palm 2 cannot push it onto palm 1 at any angle tried.
    #[error("no PUSH gets the part off the table onto palm 1: {0}")]
    NoPush(String),
    /// An option is out of its range ([`PlanOptions::validate`]).
    #[error("bad planner option {field}: {reason}")]
    BadOption {
        /// The [`PlanOptions`] field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The task is outside what the planner handles yet.
    #[error("unsupported task: {0}")]
    Unsupported(String),
    /// A motion could not be examined at all.
    #[error("motion: {0}")]
    Motion(#[from] Rejection),
}

/// The palm 2 angles tried for the catch, in order: the wall square to palm 1 first, then a
/// fan from shallow to steep. The angles are rational (from degrees, exactly as reported).
fn catch_angles(phi1: &Angle) -> Vec<Angle> {
    let mut out = vec![phi1
        .checked_add(&Angle::from_tan_half(BigRational::from_integer(1.into())))
        .expect("rational angles add")];
    for deg in (105..=255).step_by(15) {
        let a = Angle::dyadic_near_degrees(deg as f64, ANGLE_TOLERANCE_DEG);
        if !out.contains(&a) {
            out.push(a);
        }
    }
    out
}

/// The task whose equilibria the certificates decide: friction divided by the task's friction
/// factor.
pub(crate) fn pessimistic(task: &Task) -> Task {
    let mut t = task.clone();
    let f = &task.margins.friction_factor;
    t.friction = task.friction.each_ref().map(|m| m / f);
    t
}

/// `count` configurations inside a REGRIP, ROTATE or TURN, evenly spaced along its sweep,
/// each at the angle with the shortest dyadic tan-half within 0.01° of its place (none for
/// other steps). A turn of exactly a half turn, which no motion makes, has none.
fn inside_samples(step: &Step, count: usize) -> Vec<Config> {
    let sweep = |from: f64, to: f64, ccw: bool| {
        let d = if ccw {
            (to - from).rem_euclid(360.0)
        } else {
            -(from - to).rem_euclid(360.0)
        };
        (1..=count).map(move |i| {
            let deg = from + d * i as f64 / (count + 1) as f64;
            Angle::dyadic_near_degrees(deg, ANGLE_TOLERANCE_DEG)
        })
    };
    match step {
        Step::Move { motion, .. } => sweep(
            motion.from().to_degrees(),
            motion.to.to_degrees(),
            motion.ccw,
        )
        .map(|x| motion.at(&x))
        .collect(),
        Step::Turn { from, to, ccw } => sweep(from.theta.to_degrees(), to.to_degrees(), *ccw)
            .filter_map(|x| turned(from, &x, *ccw))
            .collect(),
        _ => Vec::new(),
    }
}

/// The task with palm `i`'s friction coefficient multiplied by `factors[i]` (each exact: the
/// binary value of the f64).
fn friction_scaled(task: &Task, factors: [f64; 2]) -> Task {
    let mut t = task.clone();
    for (mu, f) in t.friction.iter_mut().zip(factors) {
        if let Some(f) = BigRational::from_float(f) {
            *mu = &*mu * f;
        }
    }
    t
}

/// The tasks at the corners of a SLIDE's friction margin `f`, for a slip on palm 0 and for
/// one on palm 1: the slipping palm's friction times `f` and divided by it, the other's
/// divided by it (the second corner is the same for both palms).
fn slide_corner_tasks(task: &Task, f: f64) -> [Task; 3] {
    [
        friction_scaled(task, [f, 1.0 / f]),
        friction_scaled(task, [1.0 / f, 1.0 / f]),
        friction_scaled(task, [1.0 / f, f]),
    ]
}

/// Whether a SLIDE's slip stays possible at the corners of its friction margin: `corners`
/// decide at [`slide_corner_tasks`].
fn slide_keeps_margin(corners: &[MotionCache; 3], step: &Step) -> Result<bool, Rejection> {
    let Step::Slide {
        palm, at, by_mm, ..
    } = step
    else {
        return Ok(true);
    };
    let slip = slip_of(*by_mm);
    for memo in [&corners[2 * palm], &corners[1]] {
        match memo.outcome(at)?.0 {
            StaticLabel::Equilibrium(bits) if bits.allows(*palm, slip) => {}
            _ => return Ok(false),
        }
    }
    Ok(true)
}

/// Whether a configuration keeps its static label and its contacts for `margin_deg` degrees
/// either way along each of θ, φ₁ and φ₂: each of the six short motions is certified exactly
/// and all its pieces must match. Configurations in line contact are exempt (any turn ends the
/// flush contact; the edge's two vertex pairs are what is checked after it). Labels are
/// decided by `kernel`.
pub fn keeps_margin(
    task: &Task,
    c: &Config,
    margin_deg: f64,
    kernel: KernelChoice,
) -> Result<bool, Rejection> {
    if margin_deg <= 0.0 {
        return Ok(true);
    }
    let (label, cs) = MotionCache::with_kernel(task, kernel).outcome(c)?;
    if cs.iter().any(|k| matches!(k, ContactKind::Edge(_))) {
        return Ok(true);
    }
    let kinds = [
        MotionKind::Rotate,
        MotionKind::Regrip { palm: 0 },
        MotionKind::Regrip { palm: 1 },
    ];
    for kind in kinds {
        for sign in [1.0, -1.0] {
            let mut m = Motion {
                kind,
                start: c.clone(),
                to: Angle::zero(),
                ccw: sign > 0.0,
            };
            let from = m.from().to_degrees();
            m.to = Angle::dyadic_near_degrees(from + sign * margin_deg, ANGLE_TOLERANCE_DEG);
            let cert = match super::motion::certify_by(task, &m, kernel) {
                Ok(cert) => cert,
                Err(e) if e.is_refusal() => return Ok(false),
                Err(e) => return Err(e),
            };
            let same = cert
                .pieces
                .iter()
                .all(|p| p.label == label && p.contacts == cs);
            if !same || cert.ends[1] != label {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The configuration after the TILT: palm 1 at its friction angle plus the task's margin,
/// the part turned with it, palm 2 not chosen yet.
fn tilted(task: &Task, mu1: &BigRational) -> Result<(Angle, Angle), PlanError> {
    let friction_deg = f(mu1).atan().to_degrees();
    let margin = f(&task.margins.tilt_deg);
    let start = resting_orientation(&task.part, task.start_edge);
    // An edge of irrational length rests at an irrational orientation, and then the part lies
    // flush on the tilted palm at an irrational configuration, which the exact scenes do not
    // take.
    if start.projective_rational_tan_half().is_none() {
        return Err(PlanError::Unsupported(format!(
            "start edge {} has an irrational length, so the part rests on it at an irrational \
             orientation; the TILT's catch must be a rational configuration",
            task.start_edge
        )));
    }
    let target = -(friction_deg + margin);
    let minus_90 = Angle::from_tan_half(BigRational::from_integer((-1).into()));
    let after = |phi1: &Angle| {
        let tilt = phi1.checked_add(&minus_90).expect("rational angles add");
        start.checked_add(&tilt).expect("rational angles add")
    };
    // Every configuration until palm 1 regrips has the catch's θ and φ₁, so both should be
    // exact in f64, where the kernel's fastest filter decides: the palm angle nearest the
    // target (within TILT_SLACK_DEG, never below it) whose tan-half and the part's are both
    // dyadic, with the shortest denominators.
    let dyadic = |a: &Angle| match a.projective_rational_tan_half() {
        Some(Some(t)) => t.denom().trailing_zeros() == Some(t.denom().bits() - 1),
        Some(None) => true,
        None => false,
    };
    let lo = target - TILT_SLACK_DEG;
    let tan_half = |deg: f64| ((90.0 + deg).to_radians() / 2.0).tan();
    for k in 2..=16u32 {
        let scale = f64::from(1u32 << k);
        let (a, b) = (tan_half(lo) * scale, tan_half(target) * scale);
        let mut best: Option<(f64, Angle)> = None;
        for n in (a.ceil() as i64)..=(b.floor() as i64) {
            let phi1 = Angle::from_tan_half(BigRational::new(n.into(), (1i64 << k).into()));
            let theta = after(&phi1);
            let miss = (phi1.to_degrees() - 90.0 - target).abs();
            if dyadic(&theta) && best.as_ref().is_none_or(|(m, _)| miss < *m) {
                best = Some((miss, phi1));
            }
        }
        if let Some((_, phi1)) = best {
            return Ok((after(&phi1), phi1));
        }
    }
    let phi1 = horizontal().checked_add(&Angle::dyadic_near_degrees(target, ANGLE_TOLERANCE_DEG));
    let phi1 = phi1.expect("rational angles add");
    Ok((after(&phi1), phi1))
}

/// How much further than its friction angle plus the task's margin the TILT may go, degrees,
/// to find exact-in-f64 angles for the catch.
const TILT_SLACK_DEG: f64 = 0.5;

/// A configuration turned rigidly until palm 1 is horizontal: the part and both palms turn
/// together by 90° − φ₁ (about palm 1's centre in the world), as in a TILT BACK with palm 2
/// riding along. `None` when that turn has no rational tan-half.
pub(crate) fn tilted_back(c: &Config) -> Option<Config> {
    let by = match &c.phi[0] {
        // φ₁ = 180°: turn by −90°.
        Angle::HalfTurn => Angle::from_tan_half(BigRational::from_integer((-1).into())),
        Angle::TanHalf(t) => {
            // tan((90° − φ₁)/2) = (1 − t)/(1 + t).
            let t = t.as_rational()?;
            let one = BigRational::from_integer(1.into());
            let below = &one + t;
            if below == BigRational::from_integer(0.into()) {
                Angle::HalfTurn
            } else {
                Angle::from_tan_half((&one - t) / below)
            }
        }
    };
    Some(Config {
        theta: c.theta.checked_add(&by)?,
        phi: [horizontal(), c.phi[1].checked_add(&by)?],
    })
}

/// The angle `-a`, when `a` has a rational tan-half (or is 180°).
fn negated(a: &Angle) -> Option<Angle> {
    Some(match a.projective_rational_tan_half()? {
        Some(t) => Angle::from_tan_half(-t),
        None => Angle::HalfTurn,
    })
}

/// Where a TURN from `from` to the part orientation `to` ends (every angle of `from` turned by
/// the same amount), when it turns less than a half turn in direction `ccw` and every angle is
/// rational; `None` otherwise.
pub(crate) fn turned(from: &Config, to: &Angle, ccw: bool) -> Option<Config> {
    let by = to.checked_add(&negated(&from.theta)?)?;
    // Less than a half turn the stated way: the turn's tan-half has the direction's sign.
    match by.projective_rational_tan_half()? {
        Some(t) if !t.is_zero() && t.is_positive() == ccw => {}
        _ => return None,
    }
    Some(Config {
        theta: to.clone(),
        phi: [from.phi[0].checked_add(&by)?, from.phi[1].checked_add(&by)?],
    })
}

/// The end of a TURN when the part is held all along it, decided by `memo`'s kernel: `None`
/// when the turn is not less than a half turn the stated way, or an end has no equilibrium,
/// or the ends' contacts differ.
///
/// Both ends suffice. The part, the palms and so the contacts and their friction cones are
/// fixed relative to one another; only gravity's direction turns in the part's frame. The
/// directions of gravity that some contact forces in the cones balance (with no torque
/// about the centre of mass) form a convex cone of directions: an arc of at most a half turn,
/// or the whole circle. A turn of less than a half turn whose two ends lie on that arc lies
/// on it all along, since the arc holds one of the two ways between them and cannot hold the
/// way longer than a half turn.
pub(crate) fn turn_end(
    memo: &MotionCache,
    from: &Config,
    to: &Angle,
    ccw: bool,
) -> Result<Option<Config>, Rejection> {
    let Some(end) = turned(from, to, ccw) else {
        return Ok(None);
    };
    Ok(held_alike(memo, from, &end)?.then_some(end))
}

/// Whether the part is held at both configurations, with the same contacts, as `memo`
/// decides.
fn held_alike(memo: &MotionCache, a: &Config, b: &Config) -> Result<bool, Rejection> {
    let ((l0, c0), (l1, c1)) = (memo.outcome(a)?, memo.outcome(b)?);
    let held = |l: &StaticLabel| matches!(l, StaticLabel::Equilibrium(_));
    Ok(held(&l0) && held(&l1) && c0 == c1)
}

/// The check of a [`TurnMargin`]: the widening angle and a cache deciding outcomes at the
/// margin's lowered friction.
struct TurnCheck<'a> {
    /// The margin as an exact angle (a dyadic tan-half near it), or `None` for no widening.
    widen: Option<Angle>,
    /// Decides at the lowered friction.
    memo: &'a MotionCache<'a>,
}

impl TurnCheck<'_> {
    /// Whether the TURN from `from` to `end` (the `ccw` way) keeps the margin: gravity's arc,
    /// widened at both ends and still less than a half turn, holds the part at the lowered
    /// friction with `from`'s contacts.
    fn keeps(&self, from: &Config, end: &Config, ccw: bool) -> Result<bool, Rejection> {
        let (back, ahead) = match &self.widen {
            None => (Some(from.clone()), Some(end.clone())),
            Some(m) => {
                let minus = negated(m).expect("a rational angle negates");
                let (b, a) = if ccw { (&minus, m) } else { (m, &minus) };
                let back = from
                    .theta
                    .checked_add(b)
                    .and_then(|to| turned(from, &to, !ccw));
                let ahead = end
                    .theta
                    .checked_add(a)
                    .and_then(|to| turned(end, &to, ccw));
                (back, ahead)
            }
        };
        let (Some(back), Some(ahead)) = (back, ahead) else {
            return Ok(false);
        };
        if self.widen.is_some() && turned(&back, &ahead.theta, ccw).is_none() {
            return Ok(false);
        }
        Ok(held_alike(self.memo, &back, &ahead)?
            && self.memo.outcome(&back)?.1 == self.memo.outcome(from)?.1)
    }
}

pub(super) fn horizontal() -> Angle {
    Angle::from_tan_half(BigRational::from_integer(1.into()))
}

/// The contacts at a two-palm configuration.
fn contacts(task: &Task, c: &Config) -> Result<(StaticLabel, Vec<ContactKind>), Rejection> {
    MotionCache::new(task).outcome(c)
}

/// A search node: a configuration, where everything is, and how it was reached.
struct Node {
    /// Its key in the search's `seen` set.
    key: String,
    /// The cost of the steps from the start: one per primitive, [`PlanOptions::slide_cost`]
    /// per SLIDE.
    cost: f64,
    config: Config,
    state: State,
    parent: Option<usize>,
    steps: Vec<Step>,
}

/// The direction of a slip of `by_mm` along a palm's tangent.
fn slip_of(by_mm: f64) -> SlipDir {
    if by_mm > 0.0 {
        SlipDir::Plus
    } else {
        SlipDir::Minus
    }
}

/// A SLIDE at a node that brings palm `palm`'s contact to `target_mm` on it, when the label
/// there allows the slip.
fn slide_to(
    task: &Task,
    memo: &MotionCache,
    kin: &Kinematics,
    node: &Node,
    palm: usize,
    target_mm: f64,
    drag: bool,
) -> Option<Step> {
    let label = memo.outcome(&node.config).ok()?.0;
    slide_step(
        task,
        kin,
        &node.state,
        &node.config,
        label,
        palm,
        target_mm,
        drag,
    )
}

/// A SLIDE at configuration `at` (with everything where `state` has it) that brings palm
/// `palm`'s contact to `target_mm` along it (from its centre), when `label`, the static label
/// at `at`, allows that slip: dragged by the other palm when `drag`, otherwise palm `palm`
/// sliding under the still part. `None` when the slip is under the planner's shortest (2 mm), the label
/// forbids it, or with a friction factor (a slip certified at one friction may stick at a
/// higher one).
#[allow(clippy::too_many_arguments)]
pub fn slide_step(
    task: &Task,
    kin: &Kinematics,
    state: &State,
    at: &Config,
    label: StaticLabel,
    palm: usize,
    target_mm: f64,
    drag: bool,
) -> Option<Step> {
    if task.margins.friction_factor != BigRational::from_integer(1.into()) {
        return None;
    }
    let offset = state.contact_offset(kin, palm)?;
    let by_mm = ((target_mm - offset) * 10.0).round() / 10.0;
    if by_mm.abs() < SLIDE_MIN_MM {
        return None;
    }
    match label {
        StaticLabel::Equilibrium(bits) if bits.allows(palm, slip_of(by_mm)) => Some(Step::Slide {
            palm,
            at: at.clone(),
            by_mm,
            drag,
        }),
        _ => None,
    }
}

/// The SLIDEs the planner tries at `at` (see [`slide_step`]): the part slips along a palm to
/// near either end of it or to its centre, dragged by the other palm or with this palm sliding
/// under it.
pub fn slides(
    task: &Task,
    kin: &Kinematics,
    state: &State,
    at: &Config,
    label: StaticLabel,
) -> Vec<Step> {
    let mut out = Vec::new();
    for palm in 0..2 {
        let reach = kin.half(palm) - CLEARANCE_MM - 3.0;
        for target in [-reach, 0.0, reach] {
            for drag in [true, false] {
                out.extend(slide_step(task, kin, state, at, label, palm, target, drag));
            }
        }
    }
    out
}

/// The shortest SLIDE the planner makes, mm.
const SLIDE_MIN_MM: f64 = 2.0;

/// Replays steps from a state, one after another.
fn replay_all(kin: &Kinematics, from: &State, steps: &[Step]) -> Result<State, Violation> {
    let mut s = *from;
    for step in steps {
        s = kin.replay_end(&s, step)?;
    }
    Ok(s)
}

/// Replays a motion from a node; when a contact would run off its palm, tries sliding that
/// palm back under its contact first.
fn placed(
    task: &Task,
    memo: &MotionCache,
    kin: &Kinematics,
    node: &Node,
    step: Step,
) -> Option<(Vec<Step>, State)> {
    match kin.replay_end(&node.state, &step) {
        Ok(end) => Some((vec![step], end)),
        Err(Violation::OffPalm { palm, .. }) => {
            let slide = slide_to(task, memo, kin, node, palm, 0.0, false)?;
            let steps = vec![slide, step];
            let end = replay_all(kin, &node.state, &steps).ok()?;
            Some((steps, end))
        }
        Err(_) => None,
    }
}

/// The samples of `steps` from `from` (the TILT from the start when `from` is `None`), with
/// each step's last sample index.
fn samples_of(
    kin: &Kinematics,
    from: Option<&State>,
    steps: &[Step],
    gap_mm: f64,
) -> Option<(Vec<Sample>, Vec<usize>)> {
    kin.replay_steps(from, steps, gap_mm).ok()
}

/// Where the TILT leaves the part, `(θ, φ₁)`, after checking that the part rests on the start
/// edge and that tilting palm 1 slides it (with the friction factor's higher μ₁).
fn tilt_start(task: &Task, kernel: KernelChoice) -> Result<(Angle, Angle), PlanError> {
    let mu1_high = &task.friction[0] * &task.margins.friction_factor;
    let task = &pessimistic(task);
    let part = &task.part;
    match edge_rest_by(
        kernel,
        part,
        task.start_edge,
        &horizontal(),
        &task.friction[0],
    ) {
        Some(EdgeRest::Rests) => {}
        other => {
            return Err(PlanError::StartUnstable(
                other.unwrap_or(EdgeRest::NotUnder),
            ))
        }
    }
    let (theta_c, phi1_t) = tilted(task, &mu1_high)?;
    match edge_rest_by(kernel, part, task.start_edge, &phi1_t, &mu1_high) {
        Some(EdgeRest::Slides) => {}
        other => {
            return Err(PlanError::TiltDoesNotSlide(
                other.unwrap_or(EdgeRest::NotUnder),
            ))
        }
    }
    Ok((theta_c, phi1_t))
}

/// The planner's slices: the critical-event slices, the start and goal orientations, the
/// catch orientation `theta_c`, and one every [`PlanOptions::slice_spacing_deg`].
fn planner_stack(task: &Task, theta_c: &Angle, options: &PlanOptions) -> SliceStack {
    let mut extra = vec![theta_c.clone()];
    let spacing = options.slice_spacing_deg;
    if spacing > 0.0 {
        let count = (360.0 / spacing).ceil() as usize;
        extra.extend(
            (0..count).map(|k| {
                Angle::dyadic_near_degrees(-180.0 + spacing * k as f64, ANGLE_TOLERANCE_DEG)
            }),
        );
    }
    SliceStack::with_orientations(task, &extra, options.kernel)
}

/// The state after the TILT when palm 2, waiting at `catch`, catches the part: palm 1 flush
/// on the start edge and palm 2 on a vertex off it (at one of the edge's ends the palms would
/// meet in the corner), in a two-palm equilibrium decided exactly, the replayed TILT keeping
/// to the palms. `None` when it does not catch it so.
fn caught(
    task: &Task,
    memo: &MotionCache,
    kin: &Kinematics,
    catch: &Config,
    gap_mm: f64,
) -> Result<Option<State>, PlanError> {
    let (label, cs) = memo.outcome(catch)?;
    let off_edge = match cs.as_slice() {
        [ContactKind::Edge(e), ContactKind::Vertex(v)] => {
            *e == task.start_edge && !ContactKind::Edge(*e).vertices(task.part.len()).contains(v)
        }
        _ => false,
    };
    if !off_edge || !matches!(label, StaticLabel::Equilibrium(_)) {
        return Ok(None);
    }
    Ok(kin.tilt(catch, gap_mm).ok().map(|(_, state)| state))
}

/// A start of the search, as [`planner_start`] gives it: the TILT's catch, the steps that
/// reach it, and the state after them.
pub type Start = (Config, Vec<Step>, State);

/// The steps that bring the part from its start to `catch`: the TILT, after the first of
/// `pushes` whose pick-up reaches the TILT's start when the part starts on a table. `None`
/// when none does.
fn steps_to(
    kin: &Kinematics,
    pushes: Option<&[Config]>,
    catch: &Config,
    gap_mm: f64,
) -> Option<Vec<Step>> {
    let tilt = Step::Tilt {
        catch: catch.clone(),
    };
    let Some(pushes) = pushes else {
        return Some(vec![tilt]);
    };
    let at = pushes
        .iter()
        .find(|at| kin.pickup(at, catch, gap_mm).is_ok())?;
    Some(vec![Step::Push { at: at.clone() }, tilt])
}

/// Where the planner starts, for other planners to start from the same place (the grid
/// baseline of `compare`): the TILT's catches the planner accepts, in the order it tries
/// them (palm 1 at its friction angle plus the tilt margin, the part turned with it, palm 2
/// at each waiting angle that catches the part), each with the steps that reach it (the
/// TILT, after the PUSH off the table when the part starts on one) and the replayed state
/// after the TILT, and the planner's slice stack (nothing decomposed yet), all decided by
/// `options.kernel`. Fails as [`plan`] does when the start does not rest, the TILT does not
/// slide the part, or no PUSH gets it off its table.
pub fn planner_start(
    task: &Task,
    options: &PlanOptions,
) -> Result<(Vec<Start>, SliceStack), PlanError> {
    options.validate()?;
    let (theta_c, phi1_t) = tilt_start(task, options.kernel)?;
    let pushes = pushes(task, options.kernel)?;
    let task = &pessimistic(task);
    let stack = planner_stack(task, &theta_c, options);
    let (memo, kin) = (
        MotionCache::with_kernel(task, options.kernel),
        Kinematics::new(task),
    );
    let mut catches = Vec::new();
    for phi2 in catch_angles(&phi1_t) {
        let catch = Config {
            theta: theta_c.clone(),
            phi: [phi1_t.clone(), phi2],
        };
        let Some(state) = caught(task, &memo, &kin, &catch, options.catch_gap_mm)? else {
            continue;
        };
        if let Some(steps) = steps_to(&kin, pushes.as_deref(), &catch, options.catch_gap_mm) {
            catches.push((catch, steps, state));
        }
    }
    Ok((catches, stack))
}

/// The planner's closing steps from a configuration (RELEASE, and TILT BACK), when a careful
/// or gravity release works there, decided exactly, as [`plan`] decides them with the exact
/// kernel.
pub fn closing_steps(task: &Task, c: &Config) -> Result<Option<Vec<Step>>, PlanError> {
    let task = &pessimistic(task);
    release(task, &MotionCache::new(task), c)
}

/// Plans a task by statics and geometry alone: [`plan_judged`] with [`AcceptAll`].
pub fn plan(task: &Task, options: &PlanOptions) -> Result<Plan, PlanError> {
    plan_judged(task, options, &AcceptAll)
}

/// Plans a task, asking `judge` about every step before it builds on it.
///
/// The task's margins make the plan robust. With friction factor F, every equilibrium is
/// certified with friction μ/F (what holds with less friction holds with more), the TILT must
/// slide the part even with μ₁·F, and there are no SLIDEs (a slip would need certifying at
/// the highest friction too). With a boundary margin X > 0, every configuration the search
/// reaches on vertex contacts keeps its label and contacts for X degrees either way along each
/// of θ, φ₁ and φ₂ ([`keeps_margin`]).
pub fn plan_judged(
    task: &Task,
    options: &PlanOptions,
    judge: &dyn StepJudge,
) -> Result<Plan, PlanError> {
    let _span = tracing::info_span!("plan", task = %task.name).entered();
    let started = std::time::Instant::now();
    options.validate()?;
    let (theta_c, phi1_t) = tilt_start(task, options.kernel)?;
    let pushes = pushes(task, options.kernel)?;
    let task = &pessimistic(task);
    let part = &task.part;
    let stack = planner_stack(task, &theta_c, options);
    let kin = Kinematics::new(task);
    let mut stats = SearchStats {
        slices: stack.len(),
        closest_deg: 180.0,
        ..SearchStats::default()
    };
    let mut nodes: Vec<Node> = Vec::new();
    let mut seen: HashSet<String> = HashSet::new();
    // The search's configurations, and the lines its motions run along, recur: every exact
    // answer about them is found once.
    let memo = MotionCache::with_kernel(task, options.kernel);
    let lowered = 1.0 / options.turn_margin.friction_factor;
    let turn_task = friction_scaled(task, [lowered; 2]);
    let corner_tasks = slide_corner_tasks(task, options.slide_friction_factor);
    let corners = corner_tasks
        .each_ref()
        .map(|t| MotionCache::with_kernel(t, options.kernel));
    let turn_memo = MotionCache::with_kernel(&turn_task, options.kernel);
    let turn_check = (!options.turn_margin.is_none()).then(|| TurnCheck {
        widen: (options.turn_margin.deg > 0.0)
            .then(|| Angle::dyadic_near_degrees(options.turn_margin.deg, ANGLE_TOLERANCE_DEG)),
        memo: &turn_memo,
    });
    let landing = landing_angles(task, options.kernel);
    let margin = f(&task.margins.boundary_deg);
    // Best first: primitives so far plus a guess of those still needed , ties
    // in order of discovery.
    let mut queue: BinaryHeap<Reverse<(u64, usize)>> = BinaryHeap::new();
    let goal_deg = resting_orientation(part, task.goal_edge).to_degrees();
    let left = |c: &Config| {
        let turn = (c.theta.to_degrees() - goal_deg).rem_euclid(360.0);
        turn.min(360.0 - turn)
    };
    let pre = options.frictionless_preplan.then(|| {
        let pre = Frictionless::new(task, &stack.thetas);
        tracing::debug!(
            states = pre.reaching(),
            "the frictionless pre-planner reaches the goal from these (slice, contacts) states"
        );
        pre
    });
    let priority = |cost: f64, c: &Config| -> Result<u64, PlanError> {
        let guess = match &pre {
            None => options.heuristic_weight * 1000.0 * left(c) / 30.0,
            Some(pre) => {
                let still = frictionless_estimate(pre, &stack, &memo, c)?;
                let still = still.unwrap_or(left(c) / 30.0 + NO_FRICTIONLESS_PLAN);
                options.heuristic_weight * 1000.0 * still
            }
        };
        Ok((cost * 1000.0 + guess) as u64)
    };
    let cost_of = |steps: &[Step]| -> f64 {
        steps
            .iter()
            .map(|s| match s {
                Step::Slide { .. } => options.slide_cost,
                _ => 1.0,
            })
            .sum()
    };

    let space = Workspace::new(options);
    let mut motions_from = MotionsFrom::default();
    for phi2 in catch_angles(&phi1_t) {
        if !space.contains(0, &phi1_t) || !space.contains(1, &phi2) {
            continue;
        }
        let catch = Config {
            theta: theta_c.clone(),
            phi: [phi1_t.clone(), phi2],
        };
        let Some(state) = caught(task, &memo, &kin, &catch, options.catch_gap_mm)? else {
            continue;
        };
        let Some(steps) = steps_to(&kin, pushes.as_deref(), &catch, options.catch_gap_mm) else {
            continue;
        };
        stats.catches += 1;
        let key = node_key(&stack, &memo, &kin, options, &catch, &state)?;
        if !seen.insert(key.clone()) {
            continue;
        }
        queue.push(Reverse((priority(1.0, &catch)?, nodes.len())));
        nodes.push(Node {
            key,
            cost: 1.0,
            config: catch.clone(),
            state,
            parent: None,
            steps,
        });
    }
    tracing::debug!(
        slices = stats.slices,
        catches = stats.catches,
        "the TILT's catches are the search's roots"
    );
    if nodes.is_empty() {
        return Err(PlanError::NoCatch);
    }

    // Asks the judge about steps from a state (or the start), lazily: only for what the search
    // is about to build on.
    let judged = |stats: &mut SearchStats, at: Lineage, from: Option<&State>, steps: &[Step]| {
        if !judge.wants(steps) {
            return true;
        }
        let Some((samples, ends)) = samples_of(&kin, from, steps, options.catch_gap_mm) else {
            return false;
        };
        stats.judged += steps.len();
        let ok = judge.accepts_at(at, steps, &samples, &ends);
        if !ok {
            stats.rejected += steps.len();
            tracing::debug!(
                steps = steps.len(),
                first = steps.first().map(Step::name),
                "the judge rejected candidate steps"
            );
        }
        ok
    };
    while let Some(Reverse((_, at))) = queue.pop() {
        if options.unambiguous && nodes[at].parent.is_some() {
            let inside = nodes[at]
                .steps
                .iter()
                .flat_map(|s| inside_samples(s, options.unambiguous_samples));
            let mut ambiguous = false;
            for c in std::iter::once(nodes[at].config.clone()).chain(inside) {
                let scene =
                    Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
                        .map_err(|e| Rejection::Malformed(e.to_string()))?;
                if !scene.stays_unambiguously_by(options.kernel) {
                    ambiguous = true;
                    break;
                }
            }
            if ambiguous {
                stats.ambiguous += 1;
                seen.remove(&nodes[at].key);
                continue;
            }
        }
        let parent = nodes[at].parent.map(|p| nodes[p].state);
        let lineage = Lineage {
            from: nodes[at].parent,
            to: Some(at),
        };
        if !judged(&mut stats, lineage, parent.as_ref(), &nodes[at].steps) {
            // Another way into the same region may still work.
            seen.remove(&nodes[at].key);
            continue;
        }
        if let Some(end) = release(task, &memo, &nodes[at].config)? {
            if replay_all(&kin, &nodes[at].state, &end).is_ok()
                && judged(
                    &mut stats,
                    Lineage {
                        from: Some(at),
                        to: None,
                    },
                    Some(&nodes[at].state),
                    &end,
                )
            {
                let mut chain = vec![end];
                let mut i = Some(at);
                while let Some(k) = i {
                    chain.push(nodes[k].steps.clone());
                    i = nodes[k].parent;
                }
                stats.reached = nodes.len();
                tracing::info!(
                    expanded = stats.expanded,
                    reached = stats.reached,
                    certified = stats.certified,
                    "a plan reaches the goal edge"
                );
                return Ok(Plan {
                    steps: chain.into_iter().rev().flatten().collect(),
                    catch_gap_mm: options.catch_gap_mm,
                    kernel: options.kernel,
                    stats,
                });
            }
        }
        if stats.expanded >= options.max_expansions {
            stats.reached = nodes.len();
            return Err(PlanError::NotFound {
                stats,
                exhausted: false,
            });
        }
        if let Some(limit) = over_budget(options, started, stats.expanded) {
            stats.reached = nodes.len();
            return Err(PlanError::OverBudget { stats, limit });
        }
        stats.expanded += 1;
        let config = nodes[at].config.clone();
        stats.closest_deg = stats.closest_deg.min(left(&config));
        tracing::trace!(
            expanded = stats.expanded,
            cost = nodes[at].cost,
            theta_deg = config.theta.to_degrees(),
            turn_left_deg = left(&config),
            queued = queue.len(),
            "expanding a configuration"
        );
        let mut next: Vec<(Config, Vec<Step>, State)> = Vec::new();
        let here = Here {
            stack: &stack,
            space: &space,
            memo: &memo,
            landing: &landing,
        };
        for (motion, certificate) in motions_from.get(task, &here, &config, &mut stats)? {
            let end = motion.end();
            let step = Step::Move {
                motion,
                certificate: Box::new(certificate),
            };
            if let Some((steps, state)) = placed(task, &memo, &kin, &nodes[at], step) {
                next.push((end, steps, state));
            }
        }
        if let Ok((label, _)) = memo.outcome(&config) {
            let node = &nodes[at];
            for step in slides(task, &kin, &node.state, &config, label) {
                if options.slide_friction_factor != 1.0 && !slide_keeps_margin(&corners, &step)? {
                    continue;
                }
                if let Ok(state) = replay_all(&kin, &node.state, std::slice::from_ref(&step)) {
                    next.push((config.clone(), vec![step], state));
                }
            }
        }
        if options.turns {
            let node = &nodes[at];
            for (end, step) in turns(&memo, turn_check.as_ref(), &stack, &space, &config)? {
                if let Ok(state) = replay_all(&kin, &node.state, std::slice::from_ref(&step)) {
                    next.push((end, vec![step], state));
                }
            }
        }
        for (end, steps, state) in next {
            let key = node_key(&stack, &memo, &kin, options, &end, &state)?;
            if seen.contains(&key) || !keeps_margin(task, &end, margin, options.kernel)? {
                continue;
            }
            seen.insert(key.clone());
            let cost = nodes[at].cost + cost_of(&steps);
            queue.push(Reverse((priority(cost, &end)?, nodes.len())));
            nodes.push(Node {
                key,
                cost,
                config: end,
                state,
                parent: Some(at),
                steps,
            });
        }
    }
    stats.reached = nodes.len();
    tracing::info!(
        expanded = stats.expanded,
        closest_deg = stats.closest_deg,
        "the search space is exhausted"
    );
    Err(PlanError::NotFound {
        stats,
        exhausted: true,
    })
}

/// What the frictionless pre-planner guesses is still to do from a configuration on a slice:
/// the shortest of its plans from the slice with the configuration's contacts (a palm flush on
/// an edge stands for either end of it). `None` when it has none.
fn frictionless_estimate(
    pre: &Frictionless,
    stack: &SliceStack,
    memo: &MotionCache,
    c: &Config,
) -> Result<Option<f64>, PlanError> {
    let Some(k) = stack.index_of(&c.theta) else {
        return Ok(None);
    };
    let (_, cs) = memo.outcome(c)?;
    let n = stack.task().part.len();
    let [on1, on2] = match cs.as_slice() {
        [p1, p2] => [p1, p2].map(|contact| contact.vertices(n)),
        _ => return Ok(None),
    };
    Ok(on1
        .iter()
        .flat_map(|&a| on2.iter().filter_map(move |&b| pre.remaining(k, a, b)))
        .min_by(f64::total_cmp))
}

/// What the frictionless pre-planner's guess adds, in primitives, for a configuration from
/// which it has no plan, on top of its remaining turn: friction holds the part in many more
/// places than no friction does, so such a configuration is not hopeless, only less promising.
const NO_FRICTIONLESS_PLAN: f64 = 2.0;

/// The search's name for what a configuration stands for: its slice's region (with the
/// contacts, since one region may span several vertex pairs), or the exact configuration when
/// it lies in no region of a slice.
fn key_of(stack: &SliceStack, memo: &MotionCache, c: &Config) -> Result<String, PlanError> {
    // A slice that fails to decompose only costs the pruning: its configurations stand for
    // themselves.
    if let Some(i) = stack.index_of(&c.theta) {
        if let Some(region) = stack.region_at(i, &c.phi) {
            let (_, cs) = memo.outcome(c)?;
            return Ok(format!("{i}/{region}/{cs:?}"));
        }
    }
    Ok(format!("{} {} {}", c.theta, c.phi[0], c.phi[1]))
}

/// The search's `seen` key of a node: what its configuration stands for ([`key_of`]), where
/// the contacts lie on the palms, and with [`PlanOptions::angle_grain_deg`] the palms' angles
/// in the world, whole turns included, rounded to the grain.
fn node_key(
    stack: &SliceStack,
    memo: &MotionCache,
    kin: &Kinematics,
    options: &PlanOptions,
    c: &Config,
    state: &State,
) -> Result<String, PlanError> {
    let mut key = format!("{} @{}", key_of(stack, memo, c)?, kin.placement(state));
    let grain = options.angle_grain_deg;
    if grain > 0.0 {
        for palm in state.frame().palms.iter().flatten() {
            key += &format!(" {}", (palm.phi_deg / grain).round() as i64);
        }
    }
    Ok(key)
}

/// Palm-1 angles at which the part would rest on its goal edge, most robust first: the middle
/// of the band of whole degrees where it rests (each decided by `kernel`), and its quartiles.
pub fn landing_angles(task: &Task, kernel: KernelChoice) -> Vec<Angle> {
    let band: Vec<Angle> = (-60..=60)
        .map(|k| Angle::dyadic_near_degrees(90.0 + f64::from(k), ANGLE_TOLERANCE_DEG))
        .filter(|phi| {
            let rest = edge_rest_by(kernel, &task.part, task.goal_edge, phi, &task.friction[0]);
            rest == Some(EdgeRest::Rests)
        })
        .collect();
    let n = band.len();
    let mut out: Vec<Angle> = Vec::new();
    for i in [n / 2, n / 4, 3 * n / 4] {
        if let Some(a) = band.get(i).filter(|a| !out.contains(a)) {
            out.push(a.clone());
        }
    }
    out
}

/// Part orientations a few degrees either side of the balance over vertex `v` (the centre
/// of mass straight above it), where the release test is worth trying.
fn past_balance(task: &Task, v: usize) -> Vec<Angle> {
    let p = task.part.vertex(v);
    let (x, y) = (-f(&p[0]), -f(&p[1]));
    let balance = 90.0 - y.atan2(x).to_degrees();
    [3.0, -3.0]
        .map(|d| Angle::dyadic_near_degrees(balance + d, ANGLE_TOLERANCE_DEG))
        .to_vec()
}

/// The palm-1 angle that lays edge `edge` flush on palm 1 at orientation `theta`.
fn flush_phi(task: &Task, theta: &Angle, edge: usize) -> Option<Angle> {
    crate::mechanics::flush_angle(task.part.vertices(), theta, edge)
        .filter(|a| a.projective_rational_tan_half().is_some())
}

/// The motions the planner tries from `c` towards a release, not yet certified: onto the goal
/// edge (palm 1 turns about its contact to lie flush on it, or the part turns until it does),
/// and, with palm 1 on an end of the goal edge (`palm1` is palm 1's contact), towards a
/// gravity release (palm 1 turns to an angle of `landing`, from [`landing_angles`], at which
/// the part would rest on the goal edge, or the part turns just past its balance over that
/// end).
pub fn release_moves(
    task: &Task,
    c: &Config,
    palm1: Option<&ContactKind>,
    landing: &[Angle],
) -> Vec<Motion> {
    let mut out = Vec::new();
    let goal = task.goal_edge;
    if let Some(phi) = flush_phi(task, &c.theta, goal).filter(|p| p != &c.phi[0]) {
        out.extend([true, false].map(|ccw| Motion {
            kind: MotionKind::Regrip { palm: 0 },
            start: c.clone(),
            to: phi.clone(),
            ccw,
        }));
    }
    let goal_theta = resting_orientation(&task.part, goal);
    let tilt = c.phi[0].checked_add(&Angle::from_tan_half(BigRational::from_integer(
        (-1).into(),
    )));
    if let Some(theta) = tilt.and_then(|t| goal_theta.checked_add(&t)) {
        if theta != c.theta {
            out.extend([true, false].map(|ccw| Motion {
                kind: MotionKind::Rotate,
                start: c.clone(),
                to: theta.clone(),
                ccw,
            }));
        }
    }
    let n = task.part.len();
    let ends = [goal, (goal + 1) % n];
    let on_palm1 = palm1.map(|k| k.vertices(n)).unwrap_or_default();
    for v in on_palm1.into_iter().filter(|v| ends.contains(v)) {
        for to in past_balance(task, v) {
            out.extend([true, false].map(|ccw| Motion {
                kind: MotionKind::Rotate,
                start: c.clone(),
                to: to.clone(),
                ccw,
            }));
        }
        for to in landing {
            out.extend([true, false].map(|ccw| Motion {
                kind: MotionKind::Regrip { palm: 0 },
                start: c.clone(),
                to: to.clone(),
                ccw,
            }));
        }
    }
    out
}

/// What the successors of a configuration are found with.
struct Here<'a> {
    stack: &'a SliceStack,
    space: &'a Workspace,
    memo: &'a MotionCache<'a>,
    /// [`landing_angles`] of the task.
    landing: &'a [Angle],
}

/// [`successors`] found once per configuration: the search comes back to many configurations
/// with the contacts elsewhere on the palms (after a SLIDE), and the certified motions out of
/// a configuration do not depend on where the contacts lie.
#[derive(Default)]
struct MotionsFrom(HashMap<ConfigKey, (Vec<(Motion, Certificate)>, usize)>);

impl MotionsFrom {
    /// [`successors`] of `c`, counting the motions certified into `stats` as if they were
    /// certified again.
    fn get(
        &mut self,
        task: &Task,
        here: &Here,
        c: &Config,
        stats: &mut SearchStats,
    ) -> Result<Vec<(Motion, Certificate)>, PlanError> {
        let key = config_key(c);
        if let Some((out, certified)) = key.as_ref().and_then(|k| self.0.get(k)) {
            stats.certified += certified;
            return Ok(out.clone());
        }
        let before = stats.certified;
        let out = successors(task, here, c, stats)?;
        if let Some(key) = key {
            self.0.insert(key, (out.clone(), stats.certified - before));
        }
        Ok(out)
    }
}

/// The certified motions out of a configuration: every REGRIP into each region it reaches,
/// the ROTATEs to the neighbouring slices, and the moves that lay the goal edge on palm 1.
fn successors(
    task: &Task,
    here: &Here,
    c: &Config,
    stats: &mut SearchStats,
) -> Result<Vec<(Motion, Certificate)>, PlanError> {
    let (stack, space) = (here.stack, here.space);
    let scene = Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
        .map_err(|e| Rejection::Malformed(e.to_string()))?;
    // The slice's scene shares the boundary sets its decomposition cached; a slice that failed
    // to decompose leaves the REGRIPs without regions, one per change of contacts or label.
    let slice_index = stack.index_of(&c.theta);
    let slice = slice_index.and_then(|i| stack.slice(i).ok());
    let base = slice.map_or(&scene, |s| s.scene());
    // One certifier for every motion from here: they share their roots.
    let certifier = Certifier::new(here.memo, base, c)?;
    let mut out = Vec::new();
    let mut attempt = |m: Motion, out: &mut Vec<(Motion, Certificate)>| -> Result<(), PlanError> {
        if m.from() == &m.to {
            return Ok(());
        }
        if let MotionKind::Regrip { palm } = m.kind {
            if !space.allows_turn(palm, &c.phi[palm], &m.to, m.ccw) {
                return Ok(());
            }
        }
        match certifier.certify(&m) {
            Ok(cert) => {
                stats.certified += 1;
                out.push((m, cert));
                Ok(())
            }
            Err(e) if e.is_refusal() => Ok(()),
            Err(e) => Err(e.into()),
        }
    };
    let (_, contacts) = here.memo.outcome(c)?;
    for m in release_moves(task, c, contacts.first(), here.landing) {
        attempt(m, &mut out)?;
    }
    if slice_index.is_none() {
        return Ok(out);
    }
    // ROTATE: as far as the part can turn each way, to the nearest and the farthest slice
    // before that, and to the stop itself when a contact changes there at a rational angle
    // (a palm comes to lie flush on an edge).
    for ccw in [true, false] {
        let walked = certifier.walk(MotionKind::Rotate, ccw)?;
        let inside = stack.passed(&c.theta, walked.stop.as_ref(), ccw);
        let mut targets = nearest_and_farthest(&inside);
        if let (Some(stop), Some(Rejection::ContactChanges { .. })) = (&walked.stop, &walked.why) {
            if stop.projective_rational_tan_half().is_some() {
                targets.push(stop.clone());
            }
        }
        targets.dedup();
        for to in targets {
            let m = Motion {
                kind: MotionKind::Rotate,
                start: c.clone(),
                to,
                ccw,
            };
            attempt(m, &mut out)?;
        }
    }
    for palm in 0..2 {
        for ccw in [true, false] {
            let walked = match certifier.walk(MotionKind::Regrip { palm }, ccw) {
                Err(Rejection::StillPalmFlush { .. }) => continue,
                other => other?,
            };
            let Some((_, cert)) = walked.farthest else {
                continue;
            };
            let mut regions = Vec::new();
            for (k, piece) in cert.pieces.iter().enumerate() {
                if !space.allows_turn(palm, &c.phi[palm], &piece.sample, ccw) {
                    break;
                }
                let mut at = c.phi.clone();
                at[palm] = piece.sample.clone();
                let region = match slice_index.filter(|_| slice.is_some()) {
                    Some(i) => match stack.region_at(i, &at) {
                        Some(region) => format!("{region}"),
                        None => continue,
                    },
                    None => format!("{:?} {:?}", piece.contacts, piece.label),
                };
                if regions.contains(&region) {
                    continue;
                }
                regions.push(region);
                stats.certified += 1;
                out.push((
                    Motion {
                        kind: MotionKind::Regrip { palm },
                        start: c.clone(),
                        to: piece.sample.clone(),
                        ccw,
                    },
                    cert.prefix(k),
                ));
            }
        }
    }
    Ok(out)
}

/// The first and the last of a motion's targets along its line, in order: the nearest and
/// the farthest (the same one twice when there is one).
fn nearest_and_farthest<T: Clone>(targets: &[T]) -> Vec<T> {
    targets
        .first()
        .into_iter()
        .chain(targets.last())
        .cloned()
        .collect()
}

/// The TURNs the planner tries from `c` ([`Step::Turn`]), with where each ends: each way,
/// within a half turn, to the nearest slice and to the farthest slice at which the part is
/// still held, and to where palm 1 is horizontal, when the palms' workspace allows.
fn turns(
    memo: &MotionCache,
    margin: Option<&TurnCheck>,
    stack: &SliceStack,
    space: &Workspace,
    c: &Config,
) -> Result<Vec<(Config, Step)>, PlanError> {
    let mut out = Vec::new();
    let opposite = c.theta.checked_add(&Angle::HalfTurn);
    let level = tilted_back(c).map(|l| l.theta);
    for ccw in [true, false] {
        // The ends where the part is held are the slices before the first one where it is
        // not: they lie on one arc from the start (see `turn_end`).
        // So do the ends that keep the margin, since the widened arcs grow with the turn.
        let end_at = |to: &Angle| -> Result<Option<Config>, PlanError> {
            let Some(end) = turn_end(memo, c, to, ccw)? else {
                return Ok(None);
            };
            match margin {
                Some(m) if !m.keeps(c, &end, ccw)? => Ok(None),
                _ => Ok(Some(end)),
            }
        };
        let mut held = Vec::new();
        for to in stack.passed(&c.theta, opposite.as_ref(), ccw) {
            match end_at(&to)? {
                Some(end) => held.push(end),
                None => break,
            }
        }
        let mut ends = nearest_and_farthest(&held);
        if let Some(to) = &level {
            ends.extend(end_at(to)?);
        }
        ends.dedup();
        for end in ends {
            if (0..2).all(|p| space.allows_turn(p, &c.phi[p], &end.phi[p], ccw)) {
                let step = Step::Turn {
                    from: c.clone(),
                    to: end.theta.clone(),
                    ccw,
                };
                out.push((end, step));
            }
        }
    }
    Ok(out)
}

/// The closing steps from a configuration, when a release works there, decided by the
/// cache's kernel.
fn release(task: &Task, memo: &MotionCache, c: &Config) -> Result<Option<Vec<Step>>, PlanError> {
    let (_, cs) = memo.outcome(c)?;
    let goal = task.goal_edge;
    let (part, mu1, kernel) = (&task.part, &task.friction[0], memo.kernel());
    let mode = if cs.first() == Some(&ContactKind::Edge(goal)) {
        match edge_rest_by(kernel, part, goal, &c.phi[0], mu1) {
            Some(EdgeRest::Rests) => ReleaseMode::Careful,
            _ => return Ok(None),
        }
    } else {
        match gravity_release_by(kernel, part, &c.theta, &c.phi[0], mu1, goal) {
            Ok(pivot) => ReleaseMode::Gravity { pivot },
            Err(ReleaseFailure::Scene(e)) => return Err(Rejection::Malformed(e.to_string()).into()),
            Err(_) => return Ok(None),
        }
    };
    if c.phi[0] == horizontal() {
        return Ok(Some(vec![Step::Release {
            at: c.clone(),
            mode,
        }]));
    }
    let tilt_back = Step::TiltBack {
        from: c.phi[0].clone(),
    };
    // A careful release lets go on a horizontal palm 1: palm 2 rides along during the tilt
    // back, so the part keeps its full tipping margin when it is left alone. A gravity
    // release must let go where the fall was planned.
    Ok(Some(match (mode, tilted_back(c)) {
        (ReleaseMode::Careful, Some(level)) => vec![tilt_back, Step::Release { at: level, mode }],
        _ => vec![
            Step::Release {
                at: c.clone(),
                mode,
            },
            tilt_back,
        ],
    }))
}

/// Why a plan fails the check.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("step {step} ({name}): {reason}")]
pub struct PlanRejection {
    /// The failing step (0-based).
    pub step: usize,
    /// Its name.
    pub name: &'static str,
    /// Why.
    pub reason: String,
}

/// Replays a plan from its exact data alone: the start rests, the TILT slides the part and
/// the catch holds it, every motion's certificate is valid and each motion starts where the
/// last ended, the release works, and the part ends on the goal edge on a horizontal palm 1.
pub fn check_plan(task: &Task, plan: &Plan) -> Result<(), PlanRejection> {
    let given = task;
    let mu1_high = &task.friction[0] * &task.margins.friction_factor;
    let margin = f(&task.margins.boundary_deg);
    let task = &pessimistic(task);
    let part = &task.part;
    let mu1 = &task.friction[0];
    let mut at: Option<Config> = None;
    let mut released_on: Option<Angle> = None;
    let mut done = false;
    let kin = Kinematics::new(task);
    let mut state: Option<State> = None;
    for (k, step) in plan.steps.iter().enumerate() {
        let fail = |reason: String| PlanRejection {
            step: k,
            name: step.name(),
            reason,
        };
        if done {
            return Err(fail(
                "the plan goes on after palm 1 is back to horizontal".into(),
            ));
        }
        if k == 0 && task.table.is_some() && !matches!(step, Step::Push { .. }) {
            return Err(fail(
                "the part starts on the table: a PUSH must come first".into(),
            ));
        }
        match step {
            Step::Push { at } => {
                if k != 0 {
                    return Err(fail("a PUSH must come first".into()));
                }
                push_holds(given, at, KernelChoice::Exact).map_err(fail)?;
            }
            Step::Tilt { catch } => {
                if k != usize::from(task.table.is_some()) {
                    return Err(fail(
                        "a TILT must come first, or right after the PUSH off a table".into(),
                    ));
                }
                if edge_rest(part, task.start_edge, &horizontal(), mu1) != Some(EdgeRest::Rests) {
                    return Err(fail("the part does not rest on the start edge".into()));
                }
                let tilt = catch.phi[0].checked_add(&Angle::from_tan_half(
                    BigRational::from_integer((-1).into()),
                ));
                let start = resting_orientation(part, task.start_edge);
                if tilt.and_then(|t| start.checked_add(&t)).as_ref() != Some(&catch.theta) {
                    return Err(fail("the part does not turn with palm 1".into()));
                }
                let rest = edge_rest(part, task.start_edge, &catch.phi[0], &mu1_high);
                if rest != Some(EdgeRest::Slides) {
                    return Err(fail(format!("tilted, the part does not slide: {rest:?}")));
                }
                let (label, cs) = contacts(task, catch).map_err(|e| fail(e.to_string()))?;
                if cs.first() != Some(&ContactKind::Edge(task.start_edge)) {
                    return Err(fail(format!("palm 1 touches {cs:?} after the catch")));
                }
                if !matches!(label, StaticLabel::Equilibrium(_)) {
                    return Err(fail("the catch does not hold the part".into()));
                }
                at = Some(catch.clone());
            }
            Step::Move {
                motion,
                certificate,
            } => {
                if at.as_ref() != Some(&motion.start) {
                    return Err(fail(
                        "the motion does not start where the last step ended".into(),
                    ));
                }
                check(task, motion, certificate).map_err(|e| fail(e.to_string()))?;
                let keeps = keeps_margin(task, &motion.end(), margin, KernelChoice::Exact);
                if !keeps.map_err(|e| fail(e.to_string()))? {
                    return Err(fail(format!(
                        "the end is closer than {margin}° to a label boundary"
                    )));
                }
                at = Some(motion.end());
            }
            Step::Turn { from, to, ccw } => {
                if at.as_ref() != Some(from) {
                    return Err(fail(
                        "the turn does not start where the last step ended".into(),
                    ));
                }
                let end = turn_end(&MotionCache::new(task), from, to, *ccw)
                    .map_err(|e| fail(e.to_string()))?
                    .ok_or_else(|| {
                        fail(
                            "the turn is not less than a half turn the stated way, or the part \
                             is not held at both ends with the same contacts"
                                .into(),
                        )
                    })?;
                let keeps = keeps_margin(task, &end, margin, KernelChoice::Exact);
                if !keeps.map_err(|e| fail(e.to_string()))? {
                    return Err(fail(format!(
                        "the end is closer than {margin}° to a label boundary"
                    )));
                }
                at = Some(end);
            }
            Step::Slide {
                palm,
                at: here,
                by_mm,
                ..
            } => {
                if at.as_ref() != Some(here) {
                    return Err(fail("the slide is not where the last step ended".into()));
                }
                let (label, _) = contacts(task, here).map_err(|e| fail(e.to_string()))?;
                let dir = slip_of(*by_mm);
                match label {
                    StaticLabel::Equilibrium(bits) if *palm < 2 && bits.allows(*palm, dir) => {}
                    _ => {
                        return Err(fail(format!(
                            "the label {} does not let the part slip {} on palm {}",
                            label.letter(),
                            dir.symbol(),
                            palm + 1
                        )))
                    }
                }
            }
            Step::Release { at: here, mode } => {
                if at.as_ref() != Some(here) {
                    return Err(fail("the release is not where the last step ended".into()));
                }
                let goal = task.goal_edge;
                match mode {
                    ReleaseMode::Careful => {
                        let (_, cs) = contacts(task, here).map_err(|e| fail(e.to_string()))?;
                        if cs.first() != Some(&ContactKind::Edge(goal)) {
                            return Err(fail(format!("palm 1 touches {cs:?}, not the goal edge")));
                        }
                        let rest = edge_rest(part, goal, &here.phi[0], mu1);
                        if rest != Some(EdgeRest::Rests) {
                            return Err(fail(format!("alone on palm 1 the part {rest:?}")));
                        }
                    }
                    ReleaseMode::Gravity { pivot } => {
                        let got = gravity_release(part, &here.theta, &here.phi[0], mu1, goal)
                            .map_err(|e| fail(e.to_string()))?;
                        if got != *pivot {
                            return Err(fail(format!("the pivot is vertex {got}, not {pivot}")));
                        }
                    }
                }
                released_on = Some(here.phi[0].clone());
                done = here.phi[0] == horizontal();
                at = None;
            }
            Step::TiltBack { from } => {
                // With palm 2 still holding, it rides along; otherwise palm 1 carries the part
                // alone from where it let go.
                let riding = at.as_ref().map(|c| (c, &c.phi[0]));
                let start = riding.map(|(_, phi)| phi).or(released_on.as_ref());
                if start != Some(from) {
                    return Err(fail(
                        "palm 1 does not tilt back from where the last step ended".into(),
                    ));
                }
                if let Some((c, _)) = riding {
                    let (_, cs) = contacts(task, c).map_err(|e| fail(e.to_string()))?;
                    if cs.first() != Some(&ContactKind::Edge(task.goal_edge)) {
                        return Err(fail(format!("palm 1 touches {cs:?}, not the goal edge")));
                    }
                }
                // Resting at both ends suffices: between them the weight turns monotonically in
                // the part's frame, so its line sweeps the edge monotonically and the friction
                // demand stays below the larger end's.
                for phi in [from.clone(), horizontal()] {
                    let rest = edge_rest(part, task.goal_edge, &phi, mu1);
                    if rest != Some(EdgeRest::Rests) {
                        return Err(fail(format!(
                            "at φ₁ = {:.3}° the part {rest:?}",
                            phi.to_degrees()
                        )));
                    }
                }
                match riding {
                    Some((c, _)) => {
                        at = Some(tilted_back(c).ok_or_else(|| {
                            fail("the tilt back has no rational tan-half".into())
                        })?);
                    }
                    None => done = true,
                }
            }
        }
        // Where everything is: the geometric checks of every step, after its mechanics.
        state = Some(
            kin.replay_nth(state.as_ref(), &plan.steps, k, plan.catch_gap_mm)
                .map_err(|e| fail(e.to_string()))?
                .1,
        );
    }
    if !done {
        return Err(PlanRejection {
            step: plan.steps.len(),
            name: "END",
            reason: "the plan does not end with the part on the goal edge on a horizontal palm 1"
                .into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::PlanFile;

    #[test]
    fn every_option_out_of_range_is_refused_naming_its_field() {
        let d = PlanOptions::default;
        let cases: Vec<(PlanOptions, &str)> = vec![
            (
                PlanOptions {
                    time_budget_s: 0.0,
                    ..d()
                },
                "time_budget_s",
            ),
            (
                PlanOptions {
                    time_budget_s: f64::NAN,
                    ..d()
                },
                "time_budget_s",
            ),
            (
                PlanOptions {
                    catch_gap_mm: -1.0,
                    ..d()
                },
                "catch_gap_mm",
            ),
            (
                PlanOptions {
                    slice_spacing_deg: f64::INFINITY,
                    ..d()
                },
                "slice_spacing_deg",
            ),
            (
                PlanOptions {
                    heuristic_weight: -0.5,
                    ..d()
                },
                "heuristic_weight",
            ),
            (
                PlanOptions {
                    angle_grain_deg: f64::NAN,
                    ..d()
                },
                "angle_grain_deg",
            ),
            (
                PlanOptions {
                    slide_cost: -1.0,
                    ..d()
                },
                "slide_cost",
            ),
            (
                PlanOptions {
                    phi_range_deg: [(0.0, f64::NAN), (0.0, 360.0)],
                    ..d()
                },
                "phi_range_deg",
            ),
            (
                PlanOptions {
                    turn_margin: TurnMargin {
                        deg: 45.0,
                        friction_factor: 1.0,
                    },
                    ..d()
                },
                "turn_margin.deg",
            ),
            (
                PlanOptions {
                    turn_margin: TurnMargin {
                        deg: 0.0,
                        friction_factor: 0.9,
                    },
                    ..d()
                },
                "turn_margin.friction_factor",
            ),
            (
                PlanOptions {
                    slide_friction_factor: 2.5,
                    ..d()
                },
                "slide_friction_factor",
            ),
        ];
        let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
        for (options, field) in cases {
            match options.validate() {
                Err(PlanError::BadOption { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
            // The planner refuses them before it starts.
            assert!(matches!(
                plan(&task, &options),
                Err(PlanError::BadOption { .. })
            ));
        }
        assert!(d().validate().is_ok());
    }

    /// A committed plan (`tests/plans/NAME`) and its task.
    fn committed(name: &str) -> (Task, Plan) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/plans")
            .join(name);
        PlanFile::load(&path).unwrap().check().unwrap()
    }

    /// Whether each TURN of `plan` keeps the margin of `deg` degrees at friction / `factor`.
    fn turns_keep(task: &Task, plan: &Plan, deg: f64, factor: f64) -> Vec<bool> {
        let lowered = friction_scaled(task, [1.0 / factor; 2]);
        let memo = MotionCache::new(&lowered);
        let check = TurnCheck {
            widen: (deg > 0.0).then(|| Angle::dyadic_near_degrees(deg, ANGLE_TOLERANCE_DEG)),
            memo: &memo,
        };
        plan.steps
            .iter()
            .filter_map(|s| match s {
                Step::Turn { from, to, ccw } => {
                    let end = turned(from, to, *ccw).unwrap();
                    Some(check.keeps(from, &end, *ccw).unwrap())
                }
                _ => None,
            })
            .collect()
    }

    /// Whether each SLIDE of `plan` keeps the friction margin `factor`.
    fn slides_keep(task: &Task, plan: &Plan, factor: f64) -> Vec<bool> {
        let tasks = slide_corner_tasks(task, factor);
        let corners = tasks.each_ref().map(MotionCache::new);
        plan.steps
            .iter()
            .filter(|s| matches!(s, Step::Slide { .. }))
            .map(|s| slide_keeps_margin(&corners, s).unwrap())
            .collect()
    }

    #[test]
    fn a_turn_margin_widens_gravitys_arc_and_lowers_friction() {
        // The plan of `--turns --unambiguous` without margins: its third TURN, −30° to 70°
        // on the block's diagonal corners, ends within 5° of where the grasp lets go, and the
        // engine drops the part there in 14 of 100 perturbed trials.
        let (task, plan) = committed("figure3_turns.plan.json");
        assert_eq!(turns_keep(&task, &plan, 0.0, 1.0), [true; 4]);
        assert_eq!(turns_keep(&task, &plan, 2.0, 1.05), [true; 4]);
        assert_eq!(
            turns_keep(&task, &plan, 5.0, 1.0),
            [true, true, false, true]
        );
        assert_eq!(
            turns_keep(&task, &plan, 0.0, 1.2),
            [true, true, false, true]
        );
        // The plan found with margins 5° and 1.1 keeps more than it was asked for.
        let (task, plan) = committed("figure3_robust.plan.json");
        assert_eq!(turns_keep(&task, &plan, 10.0, 1.1), [true; 6]);
        assert_eq!(turns_keep(&task, &plan, 5.0, 1.2), [true; 6]);
        assert!(!turns_keep(&task, &plan, 20.0, 1.0)[3]);
    }

    #[test]
    fn inside_samples_lie_strictly_inside_each_motion() {
        let (_, plan) = committed("figure3_robust.plan.json");
        let mut seen = (0, 0);
        for step in &plan.steps {
            let inside = inside_samples(step, 3);
            match step {
                Step::Move { motion, .. } => {
                    seen.0 += 1;
                    assert_eq!(inside.len(), 3);
                    for c in &inside {
                        // Only the moving coordinate moves, and it lies strictly between.
                        let x = match motion.kind {
                            MotionKind::Regrip { palm } => &c.phi[palm],
                            MotionKind::Rotate => &c.theta,
                        };
                        assert_eq!(&motion.at(x), c);
                        let (a, b) = (motion.from(), &motion.to);
                        let between = if motion.ccw {
                            x.is_strictly_between_ccw(a, b)
                        } else {
                            x.is_strictly_between_ccw(b, a)
                        };
                        assert!(between, "{x:?} outside {a:?}..{b:?}");
                    }
                }
                Step::Turn { from, to, ccw } => {
                    seen.1 += 1;
                    assert_eq!(inside.len(), 3);
                    for c in &inside {
                        assert_eq!(turned(from, &c.theta, *ccw).as_ref(), Some(c));
                        assert_eq!(turned(c, to, *ccw), turned(from, to, *ccw));
                    }
                }
                _ => assert!(inside.is_empty()),
            }
            assert!(inside_samples(step, 0).is_empty());
        }
        assert!(seen.0 >= 2 && seen.1 >= 4, "{seen:?}");
    }

    #[test]
    fn a_slide_margin_asks_for_the_slip_at_the_friction_corners() {
        let (task, plan) = committed("figure3_robust.plan.json");
        assert_eq!(slides_keep(&task, &plan, 1.0), [true]);
        assert_eq!(slides_keep(&task, &plan, 1.2), [true]);
        assert_eq!(slides_keep(&task, &plan, 1.5), [true]);
        assert_eq!(slides_keep(&task, &plan, 1.8), [false]);
    }
}
