//! Execution in a physics engine (docs/MECHANICS.md §7): plans run in `rapier2d-f64`, with both
//! palms as kinematic, position-based bodies driven along the plan's dense trajectory and the
//! part as a dynamic body that knows nothing of the planner.
//!
//! - [`engine`]: the engine setup (the settings of docs/MECHANICS.md §7) at a millimetre and
//!   degree interface.
//! - [`mod@execute`]: a plan file's trajectory run once, in a possibly perturbed world, and judged.
//! - [`mod@monte_carlo`]: many perturbed executions, the success rate and the failure modes.
//! - [`flip`]: the paper's Figure 6, one accelerating palm flipping a block upright.
//! - [`section5`]: the paper's section 5 book-placing figures (table and palm) run and judged.

pub mod engine;
pub mod execute;
pub mod flip;
pub mod monte_carlo;
pub mod section5;

pub use engine::{BodyId, Engine, EngineSettings, PartShape, Pose2};
pub use execute::{
    execute, Compliance, Deviation, ExecuteOptions, Execution, ExecutionError, ExecutionFailure,
    Perturbation, SimJudge, SimSample,
};
pub use flip::{
    run_flip, FlipError, FlipOptions, FlipOutcome, FlipRun, FlipSample, FlipTrajectory, Phase,
};
pub use monte_carlo::{
    failure_mode, monte_carlo, wilson95, PerturbationJson, PerturbationModel, Study, Trial,
};
