//! Funnel plans: the two palms held as a corner that tumbles the part onto a new edge, then,
//! when that edge is next to the goal, a cradle that pivots palm 1 onto the goal edge
//! (`docs/ROBUSTNESS.md`, "Funnels"). [`funnel_plan`] builds one for a given corner,
//! [`search_funnel`] tries corners, and [`check_file`] checks a funnel plan file by building
//! it again (`twopalm funnel`, `twopalm verify`).
//!
//! The corner's tumble is not certified: it is dynamic, only the engine says where the part
//! ends, and the plan's expected poses for it are the nominal run's. The cradle is a
//! frictionless one: gravity is balanced by normal forces alone, all strictly positive, so
//! every motion of the part raises its centre of mass and the part can only stay, whatever
//! the friction. The search ranks cradles in f64 ([`cradle_margin`]); every end of the
//! cradle's steps is then confirmed in exact rationals
//! ([`crate::mechanics::frictionless_holds`]) before the plan is built. The gravity
//! directions confirmed are exact objects ([`ExactDirection`]): during the pivot, the
//! direction of the shortest dyadic tan-half-angle within [`GRAVITY_TOLERANCE_DEG`] of the
//! search's degree; at the release, the goal edge's exact outward normal turned by such an
//! angle; at rest, the edges' exact normals. The trajectory turns to the angles computed from
//! those same vectors ([`ExactDirection::degrees`]), so the direction checked is the one the
//! plan executes, to the f64 rounding of an angle. The exact checker of
//! planned files ([`PlanFile::check`]) refuses a funnel plan: its steps carry no
//! certificates of that kind.
//!
//! The cradle's steps, after the corner has turned back and palm 2 has backed away:
//! 1. palm 2 moves round to the part's side and comes in flush on a third edge `X`;
//! 2. the part and both palms TURN together until gravity lies where the cradle below holds
//!    it best;
//! 3. palm 1 REGRIPs about the vertex `w` that the resting edge and the goal edge share, from
//!    flush on the one to flush on the other, while palm 2 stays flush on `X`;
//! 4. all TURN on, until palm 1 is a few degrees from horizontal;
//! 5. palm 2 leaves, and palm 1 TILTs BACK, carrying the part, to horizontal.
//!
//! Each of steps 2 to 4 keeps its contacts, and the set of gravity directions (step 2 and 4)
//! or palm 1 normals (step 3) that a fixed set of frictionless contacts balances is one arc,
//! since both enter the balance linearly; so steps checked at both ends hold all along.

mod build;
mod check;
mod cradle;
mod geometry;
mod search;
mod trajectory;

pub use build::funnel_plan;
pub use check::check_file;
pub use cradle::{cradle_margin, describe_deg};
pub use search::{
    search_funnel, Accepts, JudgedFunnel, Tried, DEFAULT_TRIALS, SEARCH_CORNERS_DEG, SEARCH_SEED,
    SEARCH_TURNS_DEG, SEARCH_TURN_RATES_DEG_S,
};

use crate::mechanics::ExactDirection;
use crate::plan::{FunnelJson, PlanFile};
use crate::sim::ExecutionError;
use crate::task::TaskError;

/// Samples are this far apart, s.
const DT_S: f64 = 0.04;
/// How fast the corner and the cradle turn unless asked ([`FunnelOptions::turn_rate_deg_s`]),
/// °/s: what every funnel plan file without the option was built at.
pub const DEFAULT_TURN_RATE_DEG_S: f64 = 10.0;
/// The fastest turn rate accepted, °/s: a bound on the option, not a measured limit; no rate
/// above the search's 30°/s has been measured.
pub const MAX_TURN_RATE_DEG_S: f64 = 90.0;
/// Palm 1 tilts back alone at this fraction of the turn rate: there friction alone holds the
/// part on one palm.
const TILT_BACK_FRACTION: f64 = 0.5;
/// How fast palm 2 moves, mm/s, and turns, °/s, when it moves round the part touching
/// nothing: its speed there changes nothing the part feels, while the corner's and the
/// cradle's, which do, are the turn rate's ([`FunnelOptions::turn_rate_deg_s`]).
const FREE_MOVE_MM_S: f64 = 60.0;
/// See [`FREE_MOVE_MM_S`].
const FREE_TURN_DEG_S: f64 = 30.0;
/// How long each turn waits at its end, s.
const HOLD_S: f64 = 0.5;
/// How far palm 2 backs away from the part, mm.
const BACK_AWAY_MM: f64 = 60.0;
/// Where palm 2 starts its approach, mm along its normal.
const APPROACH_FROM_MM: f64 = 15.0;
/// How far palm 2's end stays from a vertex it shares with palm 1's edges, mm (rounded up
/// to a thousandth of the edge, so that its end is a rational point of the edge).
const SHARED_VERTEX_GAP_MM: f64 = 8.0;
/// How far apart the two palms' bodies must stay whenever both are there, mm.
const PALM_CLEARANCE_MM: f64 = 0.5;
/// How far palm 1 must reach beyond the goal edge's far vertex after the pivot, mm.
const REACH_MARGIN_MM: f64 = 2.0;
/// How far inside palm 2's wall every vertex of the part must start, mm.
const WALL_CLEARANCE_MM: f64 = 1.0;
/// The smallest normal force, in part weights, the search accepts for a cradle: a grasp
/// that barely balances is no funnel (and rounding could decide it).
const MIN_CRADLE_MARGIN: f64 = 0.05;
/// The release tilt keeps friction this many times what holds the part on tilted palm 1.
const RELEASE_FRICTION_FACTOR: f64 = 2.0;
/// How far, in degrees, the exact gravity directions a cradle uses lie from what its f64
/// search chose: the pivot's gravity has the shortest dyadic tan-half-angle within this of
/// the chosen degree, and the release's is the goal edge's exact normal turned by such an
/// angle near the chosen tilt.
pub const GRAVITY_TOLERANCE_DEG: f64 = 1e-9;

/// Which end of palm 1 the corner's wall (palm 2) stands at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// At palm 1's right end; the corner turns clockwise.
    Right,
    /// At palm 1's left end; the corner turns counter-clockwise.
    Left,
}

impl Side {
    /// +1 at palm 1's right end, −1 at its left: the sign of the crease's x from the part.
    pub(crate) fn sign(self) -> f64 {
        match self {
            Side::Right => 1.0,
            Side::Left => -1.0,
        }
    }

    /// `right` or `left`, as the plan file and the command line write it.
    pub fn name(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }
}

/// The point the corner turns about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pivot {
    /// The crease, where the wall meets palm 1.
    Crease,
    /// Palm 1's centre: every motion of the plan shifted, palms and part together, so that
    /// palm 1's centre stays where it starts and palm 1 only turns in place, as a device
    /// whose palm 1 turns about a fixed point (the paper's four-degree-of-freedom device)
    /// can follow. The corner and the cradle's TURNs turn about palm 1's centre; the
    /// cradle's REGRIP carries the part and palm 2 along while palm 1 turns; palm 1 tilts
    /// back about its centre. How the palms and the part lie to each other and to gravity
    /// is unchanged; the shift adds only the accelerations of points turning at the
    /// corner's turn rate a palm's length or less from palm 1's centre.
    Palm1Centre,
}

impl Pivot {
    /// `crease` or `palm1_centre`, as the plan file writes it.
    pub fn name(self) -> &'static str {
        match self {
            Pivot::Crease => "crease",
            Pivot::Palm1Centre => "palm1_centre",
        }
    }

    /// The point, in words: `its crease` or `palm 1's centre`.
    pub fn point(self) -> &'static str {
        match self {
            Pivot::Crease => "its crease",
            Pivot::Palm1Centre => "palm 1's centre",
        }
    }
}

/// The corner that tumbles the part.
#[derive(Clone, Debug, PartialEq)]
pub struct FunnelOptions {
    /// Where the wall stands.
    pub side: Side,
    /// The point the corner turns about.
    pub pivot: Pivot,
    /// The corner's inside angle between palm 1 (the floor) and palm 2 (the wall), degrees.
    pub corner_deg: f64,
    /// How far the corner turns about its pivot before turning back, degrees.
    pub turn_deg: f64,
    /// How far the start edge's end nearer the wall lies from the crease at the start, mm.
    pub from_crease_mm: f64,
    /// How far palm 1 runs on past the crease, under the wall's foot, mm.
    pub palm1_past_crease_mm: f64,
    /// How far up the wall from the crease palm 2's end lies, mm: palm 2 clears palm 1 by
    /// this much times the sine of the corner angle.
    pub wall_gap_mm: f64,
    /// How fast the corner turns, and the cradle's TURNs and REGRIP, °/s; palm 1 tilts back
    /// at half of it. A slower corner lets the tumbling part land and settle while the corner
    /// has turned less; a faster one makes a shorter plan, quicker to judge and to execute.
    pub turn_rate_deg_s: f64,
}

impl Default for FunnelOptions {
    /// The corner that tumbles the Figure 4 block from edge 0 to edge 1.
    fn default() -> FunnelOptions {
        FunnelOptions {
            side: Side::Right,
            pivot: Pivot::Crease,
            corner_deg: 60.0,
            turn_deg: 120.0,
            from_crease_mm: 20.0,
            palm1_past_crease_mm: 15.0,
            wall_gap_mm: 6.0,
            turn_rate_deg_s: DEFAULT_TURN_RATE_DEG_S,
        }
    }
}

impl FunnelOptions {
    /// The corner, in words: `the left corner of 90°, turned 120°`, and the pivot and the
    /// turn rate when they are not the defaults.
    pub fn describe(&self) -> String {
        let about = match self.pivot {
            Pivot::Crease => String::new(),
            p => format!(" about {}", p.point()),
        };
        let rate = if self.turn_rate_deg_s == DEFAULT_TURN_RATE_DEG_S {
            String::new()
        } else {
            format!(" at {}°/s", self.turn_rate_deg_s)
        };
        format!(
            "the {} corner of {}°, turned {}°{about}{rate}",
            self.side.name(),
            self.corner_deg,
            self.turn_deg
        )
    }

    /// Checks every option's range; the error names the option.
    pub fn validate(&self) -> Result<(), FunnelError> {
        let o = self;
        let bad =
            |field: &'static str, reason: String| Err(FunnelError::BadOption { field, reason });
        if !(o.corner_deg > 0.0 && o.corner_deg < 180.0) {
            return bad(
                "corner_deg",
                format!("{} is not between 0 and 180", o.corner_deg),
            );
        }
        if !(0.0..=180.0).contains(&o.turn_deg) {
            return bad(
                "turn_deg",
                format!("{} is not between 0 and 180", o.turn_deg),
            );
        }
        for (field, x) in [
            ("from_crease_mm", o.from_crease_mm),
            ("palm1_past_crease_mm", o.palm1_past_crease_mm),
            ("wall_gap_mm", o.wall_gap_mm),
        ] {
            if !(0.0..=100.0).contains(&x) {
                return bad(field, format!("{x} is not a distance from 0 to 100 mm"));
            }
        }
        if !(o.turn_rate_deg_s > 0.0 && o.turn_rate_deg_s <= MAX_TURN_RATE_DEG_S) {
            return bad(
                "turn_rate_deg_s",
                format!(
                    "{} is not a rate above 0 and at most {MAX_TURN_RATE_DEG_S} °/s",
                    o.turn_rate_deg_s
                ),
            );
        }
        Ok(())
    }
}

impl From<&FunnelOptions> for FunnelJson {
    fn from(o: &FunnelOptions) -> FunnelJson {
        FunnelJson {
            side: o.side.name().into(),
            pivot: (o.pivot != Pivot::Crease).then(|| o.pivot.name().into()),
            corner_deg: o.corner_deg,
            turn_deg: o.turn_deg,
            from_crease_mm: o.from_crease_mm,
            palm1_past_crease_mm: o.palm1_past_crease_mm,
            wall_gap_mm: o.wall_gap_mm,
            turn_rate_deg_s: (o.turn_rate_deg_s != DEFAULT_TURN_RATE_DEG_S)
                .then_some(o.turn_rate_deg_s),
        }
    }
}

impl TryFrom<&FunnelJson> for FunnelOptions {
    type Error = TaskError;
    fn try_from(j: &FunnelJson) -> Result<FunnelOptions, TaskError> {
        let side = match j.side.as_str() {
            "right" => Side::Right,
            "left" => Side::Left,
            other => {
                return Err(TaskError::Invalid {
                    field: "funnel.side".into(),
                    reason: format!("{other:?} is not \"right\" or \"left\""),
                })
            }
        };
        let pivot = match j.pivot.as_deref() {
            None | Some("crease") => Pivot::Crease,
            Some("palm1_centre") => Pivot::Palm1Centre,
            Some(other) => {
                return Err(TaskError::Invalid {
                    field: "funnel.pivot".into(),
                    reason: format!("{other:?} is not \"crease\" or \"palm1_centre\""),
                })
            }
        };
        Ok(FunnelOptions {
            side,
            pivot,
            corner_deg: j.corner_deg,
            turn_deg: j.turn_deg,
            from_crease_mm: j.from_crease_mm,
            palm1_past_crease_mm: j.palm1_past_crease_mm,
            wall_gap_mm: j.wall_gap_mm,
            turn_rate_deg_s: j.turn_rate_deg_s.unwrap_or(DEFAULT_TURN_RATE_DEG_S),
        })
    }
}

/// The cradle that pivots palm 1 onto the goal edge.
#[derive(Clone, Debug, PartialEq)]
pub struct Cradle {
    /// The edge palm 2 lies flush on.
    pub palm2_edge: usize,
    /// The stretch of that edge palm 2 touches, as fractions (thousandths) of the way from
    /// its first vertex: palm 2 ends short of a vertex the resting or goal edge shares.
    pub palm2_span: [f64; 2],
    /// The vertex palm 1 turns about.
    pub pivot: usize,
    /// The direction of gravity in the part's frame during the pivot, exactly: the search's
    /// degree moved by at most [`GRAVITY_TOLERANCE_DEG`] to an exact direction. The exact
    /// check decides at its vector; the TURN into the cradle turns to its angle.
    pub gravity: ExactDirection,
    /// The smallest normal force at either end of the pivot, in part weights: the search's
    /// f64 ranking, at its whole degree.
    pub margin: f64,
    /// Palm 1's angle from horizontal when palm 2 leaves, degrees: the search's whole
    /// degree, which `release_gravity` turns by to within [`GRAVITY_TOLERANCE_DEG`].
    pub release_tilt_deg: f64,
    /// The direction of gravity in the part's frame then, exactly: the goal edge's outward
    /// normal turned by an exact angle within [`GRAVITY_TOLERANCE_DEG`] of the tilt. The exact
    /// check decides at its vector; the TURN out to the release turns to its angle.
    pub release_gravity: ExactDirection,
}

/// A funnel plan and what its design found.
#[derive(Clone, Debug)]
pub struct Funnel {
    /// The plan, ready for [`execute()`](crate::sim::execute()) and [`crate::sim::monte_carlo()`].
    pub plan: PlanFile,
    /// The edge the nominal tumble leaves the part on.
    pub tumbled_onto: usize,
    /// The cradle, when the tumble does not already end on the goal edge.
    pub cradle: Option<Cradle>,
}

/// Why no funnel plan was built.
#[derive(Debug, thiserror::Error)]
pub enum FunnelError {
    /// An option is out of range.
    #[error("{field}: {reason}")]
    BadOption {
        /// The option.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The engine could not run the tumble.
    #[error(transparent)]
    Execute(#[from] ExecutionError),
    /// The nominal tumble does not leave the part resting on palm 1.
    #[error("the nominal tumble does not leave the part resting on palm 1: {0}")]
    Tumble(String),
    /// The tumble's edge is not next to the goal edge.
    #[error("the tumble leaves the part on edge {edge}, which is not next to goal edge {goal}")]
    NotNextToGoal {
        /// The edge.
        edge: usize,
        /// The goal edge.
        goal: usize,
    },
    /// No cradle holds the part all through the pivot.
    #[error("no frictionless cradle holds the part while palm 1 turns about vertex {pivot}")]
    NoCradle {
        /// The vertex.
        pivot: usize,
    },
    /// The exact statics does not confirm the cradle the floating-point search chose.
    #[error("the exact statics does not confirm the cradle: {0}")]
    NotCertified(String),
    /// The palms' bodies would come closer than 0.5 mm (or cross).
    #[error("the palms would come within {PALM_CLEARANCE_MM} mm of each other in step {step} ({kind}), at t = {t_s:.2} s")]
    PalmsMeet {
        /// The step.
        step: usize,
        /// Its kind.
        kind: String,
        /// When.
        t_s: f64,
    },
    /// The task's part starts on a table; a funnel plan starts with it on palm 1.
    #[error(
        "the part starts on a table (task.table); a funnel plan starts with it lying on palm 1"
    )]
    StartsOnTable,
    /// No corner tried gives a plan that works in the nominal world.
    #[error("no corner tried gives a funnel plan that works in both engines' nominal worlds")]
    NoCorner,
    /// A palm would come nearer the part than its step's controller allows, or cut into it
    /// ([`crate::check::check_clearance`]).
    #[error("the plan breaks its clearance: {0}")]
    Clearance(String),
    /// Palm 1 is too short for the pivot.
    #[error(
        "after the pivot palm 1 would not reach past vertex {vertex}: lengthen \
         palm1_past_crease_mm"
    )]
    TooShort {
        /// The vertex it must reach past.
        vertex: usize,
    },
}
