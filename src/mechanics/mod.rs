//! Exact contact mechanics: contacts, friction cones, equilibrium, sliding and falling labels
//! (the paper's sections 5 and 6.1, docs/MECHANICS.md §1–§3).
//!
//! A [`Scene`] is the part at an orientation θ touched by one or two flat surfaces: the palms, or
//! a table and a palm. Each surface touches the vertex (or edge) that is extreme against its
//! contact normal. From there:
//!
//! - [`Scene::static_outcome`] decides, with a [`Kernel`](crate::algebra::Kernel), whether the
//!   weight can be balanced (the upward wrench lies in the cone of the friction-edge wrenches)
//!   and which contacts can slip quasi-statically;
//! - [`Scene::consistent_motions`] enumerates contact modes exactly when it cannot;
//! - [`Scene::label`] and [`Scene::classify`] combine them into a [`Label`];
//! - [`edge_rest`] and [`gravity_release`] judge the part alone on palm 1: resting on an
//!   edge of a tilted palm, and falling onto its goal edge;
//! - [`certify_hold`] decides, for palm 2 pressing with any squeeze of a [`PalmController`]'s
//!   range, that the part held by both palms stays put and nothing else can happen (the
//!   caused-motion certificate, docs/MECHANICS.md §10);
//! - [`certify_rigid_hold`] decides, for both palms driven by position, that the part they
//!   hold can only stay while gravity turns through an arc of its frame (the caused-motion
//!   certificate of a TURN, docs/MECHANICS.md §11);
//! - [`frictionless_holds`] decides whether three contacts balance the weight by normal forces
//!   alone (a frictionless cradle, which holds whatever the friction);
//! - [`Scene::boundary_set`] gives the polynomials whose zeros are the only places the static
//!   label can change inside a vertex-pair rectangle, and [`Scene::flush_boundary_set`] those
//!   along one palm's turn while the other lies flush on an edge.
//!
//! # Label codes
//!
//! A label prints as one character, as in the paper's Figure 20.
//!
//! | code | meaning |
//! |---|---|
//! | `0`–`f` | equilibrium is possible; the hexadecimal digit's bits are the quasi-static slips: bit 0 = the part slips `+t₁` on palm 1, bit 1 = `−t₁`, bit 2 = `+t₂` on palm 2, bit 3 = `−t₂` (`t = (−sin φ, cos φ)`). `0` = held, no slip possible. |
//! | `v` | no equilibrium: every contact separates, the part falls without rotating |
//! | `r` | no equilibrium: the part rotates about a sticking contact and leaves the other surface |
//! | `s` | no equilibrium: the part slides along one surface and leaves the other |
//! | `w` | no equilibrium: the part slides along both surfaces |
//! | `k` | no equilibrium: the part pivots on one contact while slipping on the other |
//! | `t` | the part tracks the surfaces without accelerating (with a contact already sliding) |
//! | `m` | no equilibrium: several motions are consistent (the rigid-body model does not decide) |
//! | `n` | no equilibrium: no motion is consistent (a Painlevé-type inconsistency) |
//!
//! With a table and a palm, "palm 1" reads "surface 1" (the table) and "palm 2" the palm.
//!
//! The hexadecimal part and the equilibrium/no-equilibrium split are certified by
//! [`Scene::boundary_set`]. The motion letters are decided exactly at the configuration they are
//! asked about; their own boundaries (where a contact mode's force or acceleration changes sign)
//! are not in the boundary set.
//!
//! # Conventions
//!
//! A surface's contact normal `n = (cos φ, sin φ)` points into the part and its tangent is
//! `t = (−sin φ, cos φ)`. Its friction-cone edges are `e⁻ = n − μt` (angle φ − atan μ, the paper's
//! "right" edge of a palm under the part) and `e⁺ = n + μt` (the "left" edge). A part slipping
//! along `+t` feels friction along `−t`, so its contact force lies on `e⁻`.

mod boundary;
mod boundary_flush;
mod boundary_poly;
mod caused;
mod cone;
mod contact;
mod controller;
mod cradle;
mod dynamics;
mod file;
mod label;
mod rest;
mod rigid_hold;
mod scene;
mod statics;

pub use boundary::ThetaBoundary;
pub use boundary_poly::{Boundary, BoundaryKind};
pub use caused::{
    certify_hold, competing_modes, squeeze_interval, CompetingMode, HoldCertificate, HoldFailure,
    SqueezeInterval,
};
pub use cone::{ConeEdge, SlipDir};
pub use contact::{flush_angle, vertex_phi_range, ContactKind};
pub use controller::{ControllerError, PalmController};
pub use cradle::{
    frictionless_forces, frictionless_holds, rational_direction, ExactDirection,
    FrictionlessContact,
};
pub use dynamics::{ContactMode, InitialMotion, MotionCode, MotionStart, PointMode};
pub use file::{load_scene, scene_from_json, LoadedScene};
pub use label::{Classification, KeyPoint, Label, StaticLabel, VerticalCrossing};
pub use rest::{
    edge_rest, edge_rest_by, gravity_release, gravity_release_by, EdgeRest, ReleaseFailure,
};
pub use rigid_hold::{
    certify_rigid_hold, HoldContact, HoldPoint, RigidHoldCertificate, RigidHoldFailure,
};
pub use scene::{Scene, SceneError, Support, Surface};
pub use statics::{SlidingModes, StaticOutcome};
