//! Across part orientations: critical θ events, the slice stack, certified motions, and the
//! region graph (DESIGN section 6). The plan search comes next.
//!
//! - [`theta_events`] and [`SliceStack`]: the orientations where a slice's structure changes
//!   (the covered classes are listed in `events`), and a lazily decomposed slice per gap.
//! - [`Motion`]s (REGRIP and ROTATE) with exact [`Certificate`]s, the independent checker
//!   [`check`], and [`walk`]/[`limit`], how far a motion can go.
//! - [`RegionGraph`]: equilibrium regions of every slice, joined by certified REGRIP and ROTATE
//!   edges.
//! - [`plan`]: the planner, with the paper's frictionless pre-planner ([`Frictionless`]) as an
//!   optional heuristic.
//! - Picking the part up off a table: the PUSH ([`push_holds`]), which the planner starts a
//!   task on a table with, and the TIP ([`certify_tip`]).

mod events;
mod file;
mod graph;
mod motion;
mod pickup;
mod plan;
mod preplan;
mod world;

pub use events::{resting_orientation, theta_events, EventKind, SliceStack, ThetaEvent};
pub use file::{
    trajectory, AngleJson, CertificateJson, ConfigJson, FrameJson, FunnelJson, MarginsJson,
    PartJson, PieceJson, PlanFile, PoseJson, SampleJson, StepJson, TableJson, TaskJson,
    MAX_EXACT_BITS, PLAN_FORMAT,
};
pub use graph::{GraphError, RegionEdge, RegionGraph, RegionNode};
pub use motion::{
    certify, certify_by, certify_with, check, limit, walk, walk_with, Certificate, Certifier,
    Config, Motion, MotionCache, MotionKind, Piece, Rejection, Walk,
};
pub use pickup::{certify_tip, push_holds};
pub use plan::{
    check_plan, closing_steps, keeps_margin, landing_angles, plan, plan_judged, planner_start,
    release_moves, slide_step, slides, AcceptAll, Limit, Lineage, Plan, PlanError, PlanOptions,
    PlanRejection, ReleaseMode, SearchStats, Start, Step, StepJudge, TurnMargin,
    DEFAULT_MEMORY_BUDGET_MB, DEFAULT_TIME_BUDGET_S, MEMORY_CHECK_EVERY,
};
pub use preplan::{Frictionless, GOAL_WINDOW_DEG};
pub use world::{
    table_edge, Frame, Kinematics, PalmPose, PartPose, Sample, State, Violation, CLEARANCE_MM,
    LIFT_MM, MAX_SPEED_MM_S, MAX_TURN_DEG_S, RETREAT_MM, SETTLE_S, STEP_DOWN_MM, SUB_STEP_DEG,
    SUB_STEP_MM, TABLE_GAP_MM, TABLE_LENGTH_MM,
};
