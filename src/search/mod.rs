//! The planner: a search across part orientations for a certified plan, from the start
//! edge to the goal edge (the paper's sections 2 and 6).
//!
//! # The plan's shape
//!
//! 1. **TILT** (`catch.rs`). The part rests on horizontal palm 1 on the start edge. Palm 1
//!    tilts clockwise to its friction angle plus the task's tilt margin, so the part slides
//!    down towards palm 2, which waits at a chosen angle and catches it. The catch must end in
//!    a two-palm equilibrium, decided exactly; the slide itself is dynamic and is marked for
//!    simulation. A part that starts on a table is first pushed onto palm 1 (`pickup.rs`).
//! 2. **Middle** (`best_first.rs`, `successors.rs`). A best-first search (primitives so far
//!    plus a weighted guess of those still needed: the remaining turn, or with
//!    [`PlanOptions::frictionless_preplan`] the length of the paper's zero-friction plan,
//!    [`Frictionless`]) over exact configurations. From each it tries every REGRIP (each
//!    palm, each way, into each region the turn reaches), the ROTATEs to the neighbouring
//!    slices of the [`SliceStack`] (`events.rs`), the TURNs and the SLIDEs (`slide.rs`), each
//!    certified by a [`Certifier`](crate::plan::Certifier) shared by all the motions from one
//!    configuration. A configuration in a slice's equilibrium region stands for the region:
//!    the search enters each region once.
//! 3. **RELEASE** (`release.rs`). Either careful (palm 1 lies flush on the goal edge and
//!    holds the part alone) or by gravity (palm 1 touches one end of the goal edge and the
//!    part falls onto it). Then palm 1 tilts back to horizontal.
//!
//! Robustness margins (`margin.rs`) and the budgets that bound the search (`options.rs`) are
//! applied throughout; when no plan is found, [`PlanError`] says why (`no_plan.rs`). Every
//! step is replayed from its exact data by [`check_plan`](crate::plan::check_plan) before a
//! plan is returned. [`RegionGraph`] (`graph.rs`) is the same decomposition as a graph:
//! equilibrium regions of every slice, joined by certified REGRIP and ROTATE edges.
//!
//! # The numeric twin
//!
//! [`PlanOptions::kernel`] chooses what decides the search's predicates: the exact kernel (the
//! default), or plain f64 ([`KernelChoice::F64`](crate::algebra::KernelChoice::F64)), the
//! numeric planner the exact one is measured against. With f64, every sign the search reads
//! is f64's: the slices' cell labels, the static outcome at every configuration and at every
//! certificate's piece samples, the catch, the rest and release tests. What stays exact is
//! what is not a sign of a predicate: the θ events, the slices' events and curve order, the
//! roots that cut every motion into pieces, and the contact-mode dynamics (the gravity
//! release's pivot test, and [`PlanOptions::unambiguous`]'s contact modes). A plan found with
//! f64 carries certificates whose labels are f64's, so it is a certified plan only once
//! [`check_plan`](crate::plan::check_plan), which is exact whatever the planner used,
//! accepts it.

mod best_first;
mod catch;
mod events;
mod graph;
mod margin;
mod no_plan;
mod node;
mod options;
mod pickup;
mod preplan;
mod release;
mod slide;
mod successors;

pub use best_first::{plan, plan_judged};
pub use catch::{planner_start, Start};
pub use events::{theta_events, EventKind, SliceStack, ThetaEvent};
pub use graph::{GraphError, RegionEdge, RegionGraph, RegionNode};
pub use no_plan::{CatchMiss, CatchMisses, Limit, PlanError};
pub use options::{
    PlanOptions, TurnMargin, DEFAULT_MEMORY_BUDGET_MB, DEFAULT_TIME_BUDGET_S, MEMORY_CHECK_EVERY,
};
pub use preplan::{Frictionless, GOAL_WINDOW_DEG};
pub use release::{closing_steps, landing_angles, release_moves};
pub use slide::{slide_step, slides};
