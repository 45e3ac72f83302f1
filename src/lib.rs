//! # twopalm
//!
//! Certified planning of nonprehensile two-palm manipulation, after Erdmann's "An Exploration of
//! Nonprehensile Two-Palm Manipulation": two flat palms, gravity and Coulomb friction reorient a
//! convex polygonal part from one resting edge to another, with every decision made in exact
//! arithmetic.
//!
//! ## Conventions
//!
//! - World frame: x to the right, y up, gravity `(0, −g)`. Lengths are millimetres and angles
//!   degrees at the interface; inside, angles are tan-half-angles ([`algebra::Angle`]).
//! - Part frame: vertices counter-clockwise; the pose `(x, y, θ)` maps a part point `v` to
//!   `R(θ)·v + (x, y)`, where `(x, y)` is the centre of mass. [`task::Part`] stores vertices
//!   relative to the centre of mass.
//! - Palm `i ∈ {1, 2}` has orientation `φᵢ`, the angle of its contact normal
//!   `nᵢ = (cos φᵢ, sin φᵢ)`, which points from the palm into the part: a horizontal palm under the
//!   part has φ = 90°. Palm 1 is the left palm, palm 2 the right one.
//! - Edge `k` of the part runs from vertex `k` to vertex `k + 1`.
//!
//! ## Stages
//!
//! See `ARCHITECTURE.md`: [`algebra`] → [`task`] → [`mechanics`] → [`arrangement`] →
//! [`search`] → execution in a physics engine ([`sim`]), the [`zebra`] executive and
//! [`render`]; [`figures`] regenerates the paper's figures from all of them, [`batch`]
//! plans many tasks at once, and [`compare`] measures the exact planner against numeric ones
//! ([`baseline`]).

#![forbid(unsafe_code)]
#![deny(rustdoc::broken_intra_doc_links)]

pub mod algebra;
pub mod arrangement;
pub mod baseline;
pub mod batch;
pub mod check;
pub mod compare;
pub mod figures;
pub mod funnel;
pub mod mechanics;
pub mod plan;
pub mod render;
pub mod search;
pub mod sim;
pub mod task;
pub mod zebra;

/// A hash map with foldhash's fast hasher in place of std's SipHash: the search's caches and
/// the slice stack hash big-integer keys (exact angles, polynomials) by the thousand. Nothing
/// depends on a map's iteration order (std's hasher is seeded at random on every run too).
pub(crate) type HashMap<K, V> = std::collections::HashMap<K, V, foldhash::fast::RandomState>;
