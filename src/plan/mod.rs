//! The plan's vocabulary: what a two-palm plan is, what makes each of its steps certified,
//! and where everything is while it runs. The planners ([`crate::search`], [`crate::funnel`])
//! build plans out of these types; the executors ([`crate::sim`], [`crate::zebra`]) and the
//! drawings ([`crate::render`]) read them and nothing of the planners.
//!
//! - [`Step`] and [`Plan`]: the paper's primitives (TILT, REGRIP, ROTATE, SLIDE, RELEASE,
//!   TILT BACK), with the TURN (the part and both palms turning as one body) and the PUSH
//!   off a table.
//! - [`Config`], [`Motion`] and [`Certificate`]: an exact configuration (θ, φ₁, φ₂), a
//!   REGRIP or ROTATE out of it, and the certificate that the motion keeps the part in
//!   equilibrium with the stated contacts all along ([`certify`], [`check`]).
//! - [`check_plan`]: every step of a plan replayed from its exact data, with the TURN
//!   ([`Step::Turn`]), margin ([`keeps_margin`]) and PUSH ([`push_holds`]) certificates.
//! - [`Kinematics`]: where the part and the palms are at every moment (the replay kinematics
//!   and the trajectory), with the geometric checks: contacts on the palms, clearance, no
//!   palm through the other.
//! - [`PlanFile`]: the plan file, its schema (`schemas/plan.schema.json`) and its exact
//!   numbers; [`PlanFile::check`] is the check entry point for a file.
//! - [`ControllerJson`]: the palm controller each step of a plan file states, which executors
//!   follow.
//! - [`StepJudge`]: how an executor is asked about candidate steps while a planner searches.

mod check;
mod config;
mod controller;
mod file;
mod judge;
mod margin;
mod motion;
mod pickup;
mod step;
mod turn;
mod world;

pub use check::{check_plan, PlanRejection};
pub use config::{resting_orientation, ANGLE_TOLERANCE_DEG};
pub use controller::{
    ControllerJson, Palm2Control, PALM2_STIFFNESS_WEIGHTS_PER_MM, PLAN_CLEARANCE_MM,
};
pub use file::{
    trajectory, AngleJson, CertificateJson, ConfigJson, FrameJson, FunnelJson, MarginsJson,
    PartJson, PieceJson, PlanFile, PoseJson, SampleJson, StepJson, TableJson, TaskJson,
    MAX_EXACT_BITS, PLAN_FORMAT,
};
pub use judge::{AcceptAll, Lineage, StepJudge};
pub use margin::keeps_margin;
pub use motion::{
    certify, certify_by, certify_with, check, limit, walk, walk_with, Certificate, Certifier,
    Config, Motion, MotionCache, MotionKind, Piece, Rejection, Walk,
};
pub use pickup::{certify_tip, push_holds};
pub use step::{Plan, ReleaseMode, SearchStats, Step};
pub use world::{
    table_edge, Frame, Kinematics, PalmPose, PartPose, Sample, State, Violation, CLEARANCE_MM,
    LIFT_MM, MAX_SPEED_MM_S, MAX_TURN_DEG_S, RETREAT_MM, SETTLE_S, STEP_DOWN_MM, SUB_STEP_DEG,
    SUB_STEP_MM, TABLE_GAP_MM, TABLE_LENGTH_MM,
};

pub(crate) use check::slip_of;
pub(crate) use config::{horizontal, tilted_back, turned};
pub(crate) use margin::pessimistic;
pub(crate) use motion::{angle_key, ccw_arc, config_key, AngleKey, ConfigKey};
pub(crate) use turn::{held_alike, turn_end};
