//! Execution in a physics engine (docs/MECHANICS.md §7): plans run in `rapier2d-f64` or in
//! Box2D v3, with both palms as kinematic bodies driven along the plan's dense trajectory and
//! the part as a dynamic body that knows nothing of the planner.
//!
//! - [`physics`]: the engine interface the executor uses, and the choice of engine.
//! - [`engine`]: the rapier setup (the settings of docs/MECHANICS.md §7) at a millimetre and
//!   degree interface.
//! - [`mod@box2d`]: the Box2D setup, its units and settings, at the same interface.
//! - [`mod@execute`]: a plan file's trajectory run once, in a possibly perturbed world, and judged.
//! - `error`: why a plan file cannot be executed ([`ExecutionError`]).
//! - [`palm2`]: how palm 2 is driven along its normal, as the plan's controllers say.
//! - [`mod@monte_carlo`]: many perturbed executions, the success rate and the failure modes.
//! - [`flip`]: the paper's Figure 6, one accelerating palm flipping a block upright.
//! - [`section5`]: the paper's section 5 book-placing figures (table and palm) run and judged.

pub mod box2d;
pub mod engine;
mod error;
pub mod execute;
pub mod flip;
pub mod monte_carlo;
pub mod palm2;
pub mod physics;
pub mod section5;

pub use box2d::{Box2dBody, Box2dEngine, Box2dSettings};
pub use engine::{BodyId, Engine, EngineSettings};
pub use error::ExecutionError;
pub use execute::{
    execute, Deviation, ExecuteOptions, Execution, ExecutionFailure, Perturbation, SimJudge,
    SimSample,
};
pub use flip::{
    run_flip, FlipError, FlipOptions, FlipOutcome, FlipRun, FlipSample, FlipTrajectory, Phase,
};
pub use monte_carlo::{
    failure_mode, monte_carlo, wilson95, PerturbationJson, PerturbationModel, Study, Trial,
};
pub use palm2::{Compliance, Palm2Drive};
pub use physics::{EngineKind, PartShape, PhysicsEngine, Pose2};
