//! The Zebra ZERO executive: compiling a plan's palm trajectory to joint motions of two planar
//! three-joint arms, or of the paper's four-degree-of-freedom device (docs/MECHANICS.md §8).
//!
//! - [`ZebraCell`]: two arms (shoulder, elbow, wrist pitch) in the vertical plane, bases facing
//!   each other, a flat palm on each wrist. The default, `fixtures/zebra.json`, holds the
//!   design's **approximate** Zebra ZERO figures (no manufacturer data is public): upper arm
//!   300 mm, forearm to wrist 190 mm, wrist to palm centre 85 mm, shoulder −0.2 to 2.2 rad,
//!   elbow −1.6 to 0.4 rad. The wrist range, the velocity and acceleration limits, the
//!   base positions and the way each palm is mounted on its hand (along it, the wrist on the
//!   palm's line, as the paper's Figure 3 draws it) are that file's own assumptions, chosen
//!   so that `twopalm plan --device zebra` finds Figure 3 and Figure 4 plans the cell
//!   executes (`docs/ZEBRA.md`). Replace it with a measured cell.
//! - [`FourDof`]: the paper's section 1.2 device, `fixtures/four_dof.json`: palm 1 rotates
//!   about a fixed point, palm 2 translates and rotates.
//! - [`compile`]: places the plan in the cell (the placement whose worst joint margin is
//!   largest), solves closed-form inverse kinematics at every sample with one elbow branch per
//!   arm for the whole plan (the branches meet only at a straight or folded elbow, so a
//!   motion never flips them), and times the joint path within the velocity and acceleration
//!   limits ([`time_scale`]). When no placement works, the error names the step, the palm and
//!   the joint. For the four-DOF device it names the steps that need more freedom.
//! - Exports: [`JointTrajectory`] (ROS 2 `trajectory_msgs/msg/JointTrajectory`, as JSON and
//!   YAML), CSV, and the device's URDF with palms, whose joint names match the trajectory's.
//! - [`ZebraJudge`] and [`FourDofJudge`]: [`StepJudge`](crate::plan::StepJudge)s that make
//!   the planner build only on steps the device can execute (`twopalm plan --device
//!   zebra|4dof`). The Zebra judge keeps, for each configuration the planner builds on, the
//!   placements of a grid ([`placement_grid`]) at which every step so far is reachable.
//!
//! The plan's palm poses come from its trajectory samples, as the executor in `sim` reads them:
//! a palm that is away (`null`) is held where it last was. Kinematics is f64 (drawing,
//! simulation and execution are f64 stages); nothing here decides a label or a certificate.

mod compile;
mod export;
mod judge;
mod kinematics;
mod model;
mod placement;
mod timing;

pub use compile::{
    compile, placement, reaching_placements, steps_needing_freedom, zebra_reaches, CompileError,
    Compiled, FreedomStep, PalmPath, PalmSample, Unreachable, TRACK_DEG, TRACK_MM,
};
pub use export::{Header, JointTrajectory, JointTrajectoryPoint, Palm2Segment, RosTime, ROOT_LINK};
pub use judge::{FourDofJudge, ZebraJudge};
pub use kinematics::{Elbow, OutOfReach};
pub use model::{Arm, Device, Facing, FourDof, Joint, ZebraCell};
pub use placement::{placement_grid, PLACEMENT_GRID_MM};
pub use timing::{check_limits, time_scale, LimitBreak, Peaks};
