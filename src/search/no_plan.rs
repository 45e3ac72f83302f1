//! Why there is no plan: [`PlanError`], each variant a reason a user can act on (the
//! catch, the search space exhausted, a bound hit, a task the planner cannot take).

use std::fmt;

use crate::mechanics::EdgeRest;
use crate::plan::Rejection;
use crate::plan::SearchStats;

/// Why there is no plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start edge does not hold the part on a horizontal palm.
    #[error("no plan: the part does not rest on the start edge: on a horizontal palm 1 it {0}")]
    StartUnstable(EdgeRest),
    /// Tilting palm 1 past its friction angle tips the part instead of sliding it.
    #[error("no plan: tilted past its friction angle, palm 1 does not slide the part onto palm 2: it {0}")]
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
         release: no sequence of the motions it tries keeps the part held by friction from the \
         catch to the goal. The search tries a few motions from one configuration per region, contacts and \
         palm placement, so this is not a proof that no plan exists: TURNs (--turns) and other \
         catches (--catch-gap-mm) reach configurations it did not try" }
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
    /// An option is out of its range ([`PlanOptions::validate`](super::PlanOptions::validate)).
    #[error("bad planner option {field}: {reason}")]
    BadOption {
        /// The [`PlanOptions`](super::PlanOptions) field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A motion could not be examined at all.
    #[error("motion: {0}")]
    Motion(#[from] Rejection),
}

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
