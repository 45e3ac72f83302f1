//! What the planner is asked to do and within what bounds: [`PlanOptions`] with their
//! validation, the TURN margin, the palms' angle windows, and the time and memory budgets
//! that stop a search.

use super::no_plan::{Limit, PlanError};
use crate::algebra::{Angle, KernelChoice};
use crate::plan::ANGLE_TOLERANCE_DEG;

/// Planner settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOptions {
    /// The most configurations a search expands before it answers "no plan". The planner
    /// may search twice (the second time also turning a palm beside a flush one), each
    /// with this budget.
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
    /// ([`Scene::stays_unambiguously`](crate::mechanics::Scene::stays_unambiguously), decided exactly at the configuration; the motions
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
    /// Rank configurations by the paper's frictionless pre-planner ([`Frictionless`](super::Frictionless)): the
    /// length of a zero-friction plan from the configuration's slice and contacts replaces the
    /// remaining turn as the guess of what is still to do. Off by default (see
    /// `benches/plan.rs` for its effect on the paper's tasks).
    pub frictionless_preplan: bool,
    /// What decides the search's predicates (see the module's "numeric twin"): exact by
    /// default; [`KernelChoice::F64`] plans as a plain-f64 numeric planner would, and its plan
    /// must then pass [`check_plan`](crate::plan::check_plan) to be certified.
    pub kernel: KernelChoice,
    /// Tell configurations of one region apart by their palms' angles, rounded to this grain,
    /// degrees (0, the default, for none). The search enters each region once per contact
    /// pair and contact placement, and the first way in it finds may turn a palm far round;
    /// with a grain it also keeps other ways in, with the palms at other angles (counted with
    /// their whole turns), which a device that cannot turn a palm far needs. It costs many
    /// more expansions.
    pub angle_grain_deg: f64,
    /// Also try TURNs ([`Step::Turn`](crate::plan::Step::Turn)): the part and both palms turning together, the grasp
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

/// The process's resident set size in MB, where the system reports it (`VmRSS` in
/// `/proc/self/status` on Linux).
pub(super) fn resident_mb() -> Option<u64> {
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
pub(super) fn over_budget(
    options: &PlanOptions,
    started: std::time::Instant,
    expanded: usize,
) -> Option<Limit> {
    if started.elapsed().as_secs_f64() > options.time_budget_s {
        return Some(Limit::Time {
            budget_s: options.time_budget_s,
        });
    }
    if !expanded.is_multiple_of(MEMORY_CHECK_EVERY) {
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
pub(super) struct Workspace {
    ranges: [(Angle, Angle); 2],
}

impl Workspace {
    pub(super) fn new(options: &PlanOptions) -> Workspace {
        let exact = |d: f64| Angle::dyadic_near_degrees(d, ANGLE_TOLERANCE_DEG);
        Workspace {
            ranges: options.phi_range_deg.map(|(lo, hi)| (exact(lo), exact(hi))),
        }
    }

    pub(super) fn contains(&self, palm: usize, a: &Angle) -> bool {
        let (lo, hi) = &self.ranges[palm];
        // Equal ends: the whole circle.
        lo == hi || a == lo || a == hi || a.is_strictly_between_ccw(lo, hi)
    }

    /// Whether palm `palm` may turn from `a` to `b` the way `ccw` says, staying in range.
    pub(super) fn allows_turn(&self, palm: usize, a: &Angle, b: &Angle, ccw: bool) -> bool {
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
