//! The plan's steps, by the paper's names (TILT, REGRIP, ROTATE, SLIDE, RELEASE, TILT BACK,
//! with the TURN and the PUSH), and the plan they make, with what the search did to find it.

use std::fmt;

use serde::Serialize;

use super::motion::{Certificate, Config, Motion, MotionKind};
use crate::algebra::{Angle, KernelChoice};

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
    /// table and on palm 1: [`push_holds`](super::push_holds) certifies both. The step down from the table onto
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
    /// The kernel that decided the planner's predicates ([`PlanOptions::kernel`](crate::search::PlanOptions::kernel)).
    pub kernel: KernelChoice,
    /// What the search explored.
    pub stats: SearchStats,
}

/// What a search explored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SearchStats {
    /// Best-first searches run: 1, or 2 when the first explored everything its motions reach
    /// and a second also turned a palm beside a flush one. Each has its own expansion budget.
    pub searches: usize,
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
    /// Candidate steps the [`StepJudge`](super::StepJudge) ran, and those it rejected.
    pub judged: usize,
    /// See `judged`.
    pub rejected: usize,
    /// Configurations passed over as ambiguous ([`PlanOptions::unambiguous`](crate::search::PlanOptions::unambiguous)).
    pub ambiguous: usize,
    /// How far, degrees, the expanded configuration nearest the goal orientation was from it.
    pub closest_deg: f64,
}

impl SearchStats {
    /// What two searches of one task explored, `self` then `later`: the counts summed and the
    /// nearer approach to the goal; the catches and the slices are the later search's (both
    /// start from the same ones).
    pub fn then(&self, later: &SearchStats) -> SearchStats {
        SearchStats {
            searches: self.searches + later.searches,
            catches: later.catches,
            expanded: self.expanded + later.expanded,
            reached: self.reached + later.reached,
            certified: self.certified + later.certified,
            slices: later.slices,
            judged: self.judged + later.judged,
            rejected: self.rejected + later.rejected,
            ambiguous: self.ambiguous + later.ambiguous,
            closest_deg: self.closest_deg.min(later.closest_deg),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::SearchStats;

    /// Two searches' expansions are summed, and so are the searches, so that a "no plan"
    /// past the per-search budget can say it came from two.
    #[test]
    fn two_searches_are_counted() {
        let one = SearchStats {
            searches: 1,
            expanded: 4000,
            closest_deg: 3.0,
            ..SearchStats::default()
        };
        let both = one.then(&SearchStats {
            searches: 1,
            expanded: 2266,
            closest_deg: 5.0,
            ..SearchStats::default()
        });
        assert_eq!(
            (both.searches, both.expanded, both.closest_deg),
            (2, 6266, 3.0)
        );
    }
}
