//! Why there is no plan: [`PlanError`], each variant a reason a user can act on (the
//! catch, the search space exhausted, a bound hit, a task the planner cannot take).

use std::fmt;

use crate::algebra::to_f64;
use crate::mechanics::EdgeRest;
use crate::plan::Rejection;
use crate::plan::SearchStats;
use crate::plan::{Violation, CLEARANCE_MM};
use crate::task::Task;

/// Why there is no plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start edge does not hold the part on a horizontal palm.
    #[error("no plan: the part does not rest on the start edge: on a horizontal palm 1 it {0}")]
    StartUnstable(EdgeRest),
    /// The start edge is longer than palm 1 can hold flush, so no TILT can lay the part on it.
    #[error(
        "no plan: the start edge is {edge_mm:.1} mm long, and palm 1 holds at most {usable_mm:.1} \
         mm of an edge flush (its length of {palm_mm:.1} mm, palm_length_mm.palm1, less \
         {CLEARANCE_MM} mm at each end): no TILT can lay the part on it"
    )]
    StartEdgeTooLong {
        /// The start edge's length, mm.
        edge_mm: f64,
        /// Palm 1's length, mm.
        palm_mm: f64,
        /// What of it a flush edge may cover, mm.
        usable_mm: f64,
    },
    /// Tilting palm 1 past its friction angle tips the part instead of sliding it.
    #[error(
        "no plan: tilted past its friction angle, palm 1 does not slide the part onto palm 2: it \
         {rest}{}",
        .tips_deg.map_or(String::new(), |tips| format!(
            " at {tips:.1}° from horizontal, before the {tilt_deg:.1}° at which it would slide \
             (the friction angle, {friction_deg:.1}°, plus the task's tilt margin)"
        ))
    )]
    TiltDoesNotSlide {
        /// What the part does on palm 1 at the TILT's angle.
        rest: EdgeRest,
        /// When it tips: the tilt from horizontal at which its centre of mass passes over the
        /// start edge's lower end, degrees (found to 0.01°).
        tips_deg: Option<f64>,
        /// The TILT's angle from horizontal, degrees.
        tilt_deg: f64,
        /// Palm 1's friction angle, at the friction factor's higher μ₁, degrees.
        friction_deg: f64,
    },
    /// No palm 2 angle catches the sliding part in a two-palm equilibrium that fits the
    /// palms: what each angle tried did instead.
    #[error("no plan: no palm 2 angle catches the part after the tilt: {0}")]
    NoCatch(CatchMisses),
    /// The search ran out of configurations or of budget without reaching a release.
    #[error(
        "no plan: the search expanded {} configurations{} ({} reached, {} motions certified, \
         {} slices, {} catches{}; the nearest came within {:.0}° of the goal orientation){}",
        .stats.expanded, passes(.stats), .stats.reached, .stats.certified, .stats.slices, .stats.catches,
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
        "no plan: the search stopped at its {limit} after expanding {} configurations{} ({} \
         reached, {} motions certified, {} slices, {} catches; the nearest came within {:.0}° of \
         the goal orientation)",
        .stats.expanded, passes(.stats), .stats.reached, .stats.certified, .stats.slices, .stats.catches,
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

/// Why one palm 2 angle does not catch the part after the TILT.
#[derive(Clone, Debug, PartialEq)]
pub enum CatchMiss {
    /// The palms do not hold the part in a two-palm equilibrium, palm 1 flush on the start
    /// edge and palm 2 on a vertex off it.
    NoEquilibrium,
    /// They would, but the TILT cannot be placed on the palms: the part's contacts would
    /// leave their usable lengths, or the palms would come too close.
    Unplaceable(Violation),
}

/// What the palm 2 angles tried for the catch did instead of catching the part, counted, so
/// that "no catch" names the cause: too little friction, palms too short for the part, the
/// palm angle window, or a PUSH that reaches none of them.
#[derive(Clone, Debug, PartialEq)]
pub struct CatchMisses {
    /// The palm 2 angles tried.
    pub tried: usize,
    /// Of those, the angles outside the palms' angle window (`--phi-range-deg`, a device).
    pub outside_window: usize,
    /// The angles with no two-palm equilibrium.
    pub no_equilibrium: usize,
    /// The angles with an equilibrium that the palms cannot place.
    pub unplaceable: usize,
    /// The first of those angles' reasons.
    pub first_violation: Option<Violation>,
    /// The angles caught, but reached by no PUSH off the table.
    pub no_pickup: usize,
    /// The length of each palm, mm (`palm_length_mm`).
    pub palm_mm: [f64; 2],
    /// The length of the start edge, mm.
    pub start_edge_mm: f64,
    /// How far up palm 1 from where it is caught the part starts the TILT, mm
    /// ([`PlanOptions::catch_gap_mm`](super::PlanOptions::catch_gap_mm)).
    pub gap_mm: f64,
}

impl CatchMisses {
    /// No angle tried yet, for `task` and a TILT that slides the part `gap_mm` before the
    /// catch.
    pub fn new(task: &Task, gap_mm: f64) -> CatchMisses {
        let [dx, dy] = task.part.edge_vector(task.start_edge).map(|c| to_f64(&c));
        CatchMisses {
            tried: 0,
            outside_window: 0,
            no_equilibrium: 0,
            unplaceable: 0,
            first_violation: None,
            no_pickup: 0,
            palm_mm: task.palm_length_mm.each_ref().map(to_f64),
            start_edge_mm: dx.hypot(dy),
            gap_mm,
        }
    }

    /// Counts one angle's miss.
    pub fn note(&mut self, miss: CatchMiss) {
        match miss {
            CatchMiss::NoEquilibrium => self.no_equilibrium += 1,
            CatchMiss::Unplaceable(v) => {
                self.unplaceable += 1;
                self.first_violation.get_or_insert(v);
            }
        }
    }
}

impl fmt::Display for CatchMisses {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if self.no_equilibrium > 0 {
            parts.push((
                self.no_equilibrium,
                "the palms hold it in no two-palm equilibrium with palm 1 flush on the start edge \
                 and palm 2 on a vertex off it (friction too low to hold it between the palms)"
                    .to_string(),
            ));
        }
        if self.unplaceable > 0 {
            let mut why = self
                .first_violation
                .as_ref()
                .map_or(String::new(), |v| format!(": {v}"));
            if self.gap_mm > 0.0
                && matches!(
                    self.first_violation,
                    Some(Violation::OffPalm { palm: 0, .. })
                )
            {
                why += &format!(
                    " (the TILT starts the part {} mm up palm 1 from where palm 2 catches it: a \
                     smaller --catch-gap-mm, or longer palms, may leave it room)",
                    self.gap_mm
                );
            }
            parts.push((
                self.unplaceable,
                format!(
                    "they would hold it, but the catch does not fit on the palms, of lengths \
                     {:.1} and {:.1} mm (palm_length_mm), with a start edge of {:.1} mm{why}",
                    self.palm_mm[0], self.palm_mm[1], self.start_edge_mm
                ),
            ));
        }
        if self.outside_window > 0 {
            parts.push((
                self.outside_window,
                "palm 2 is outside the palms' angle window".to_string(),
            ));
        }
        if self.no_pickup > 0 {
            parts.push((
                self.no_pickup,
                "no PUSH off the table reaches the catch".to_string(),
            ));
        }
        for (k, (n, what)) in parts.iter().enumerate() {
            match k {
                0 if *n == self.tried => write!(f, "at all {} angles tried, {what}", self.tried)?,
                0 => write!(f, "at {n} of the {} angles tried, {what}", self.tried)?,
                _ => write!(f, "; at {n}, {what}")?,
            }
        }
        Ok(())
    }
}

/// How the expansions split between searches, for a "no plan" message: nothing for one
/// search, else that the count is over several, each with its own budget.
fn passes(stats: &SearchStats) -> String {
    if stats.searches > 1 {
        format!(
            " over {} searches, each with its own expansion budget, the second also turning a \
             palm while the other lies flush on an edge",
            stats.searches
        )
    } else {
        String::new()
    }
}

#[cfg(test)]
mod tests {
    use super::{PlanError, SearchStats};

    /// A count of expansions summed over two searches says so; one search's says nothing.
    #[test]
    fn two_searches_say_so() {
        let message = |searches| {
            PlanError::NotFound {
                stats: SearchStats {
                    searches,
                    expanded: 6266,
                    ..SearchStats::default()
                },
                exhausted: true,
            }
            .to_string()
        };
        assert!(message(2).starts_with(
            "no plan: the search expanded 6266 configurations over 2 searches, each with its \
             own expansion budget"
        ));
        assert!(message(1).starts_with("no plan: the search expanded 6266 configurations ("));
    }
}
